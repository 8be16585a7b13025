"""Monte-Carlo ensembles of random heave through the nonlinear model (issue 11, physics/nonlinear/ensemble.py)."""
from __future__ import annotations

import math
import random

import numpy as np
import pytest

from riser_monitor.maps.equilibrium_maps import load_equilibrium_map
from riser_monitor.physics.model.params import RiserParams
from riser_monitor.physics.model.regime import Regime
from riser_monitor.physics.nonlinear.classify import buckling_check
from riser_monitor.physics.nonlinear.ensemble import (
    EnsembleSetup, JonswapHeaveSpectrum, ProbabilityEstimate, TabulatedHeaveSpectrum, WaveBucklingCriterion,
    bootstrap_quantile, clopper_pearson_interval, heave_coefficients, narrow_band_spectrum, realization_seed,
    run_ensemble, run_realization, summarize, synthesize_heave, wilson_interval)

P = RiserParams(a1=13.5e3)
HARMONIC_T = 200.0 * math.pi     # whole periods of 0.2, 1.0, 1.5 and 1.6 rad/s: Omega sits on a bin


def test_realization_heave_carries_the_spectrums_variance_and_its_seed_alone_fixes_it():
    sp = JonswapHeaveSpectrum(hs_m=6.0, tp_s=12.0, gamma=3.3)
    k, a, ph = heave_coefficients(sp, 10800.0, realization_seed(7, 3, 11))
    m0 = 0.5 * float(np.sum(a**2))
    assert 4.0 * math.sqrt(m0) == pytest.approx(6.0, rel=2e-3)       # bins integrate S: m0 = Hs^2/16
    h = synthesize_heave(k, a, ph, 2**20)
    assert 4.0 * np.std(h[:-1]) == pytest.approx(6.0, rel=2e-3)      # Parseval on the grid
    k2, a2, ph2 = heave_coefficients(sp, 10800.0, realization_seed(7, 3, 11))
    assert np.array_equal(ph, ph2) and np.array_equal(a, a2)
    _, _, ph3 = heave_coefficients(sp, 10800.0, realization_seed(7, 3, 12))
    _, _, ph4 = heave_coefficients(sp, 10800.0, realization_seed(7, 4, 11))
    assert not np.array_equal(ph, ph3) and not np.array_equal(ph, ph4)


def test_a_spectrum_narrower_than_a_bin_gives_a_sine_of_amplitude_sqrt_2_m0():
    sp = narrow_band_spectrum(1.5, 4.5)
    assert sp.hs_m == pytest.approx(4.5 * 2.0 * math.sqrt(2.0), rel=1e-12)
    k, a, ph = heave_coefficients(sp, HARMONIC_T, realization_seed(0, 0, 0))
    assert np.count_nonzero(a > 1e-9) == 1 and a.max() == pytest.approx(4.5, rel=1e-12)
    h = synthesize_heave(k, a, ph, 4096)
    t = np.linspace(0.0, HARMONIC_T, 4097)
    i = int(np.argmax(a))
    np.testing.assert_allclose(h, 4.5 * np.cos(k[i] * 2 * math.pi / HARMONIC_T * t + ph[i]), atol=1e-9)


def test_tabulated_spectrum_is_integrated_exactly_and_bad_tables_are_refused():
    sp = TabulatedHeaveSpectrum(frequency_rad_s=(0.3, 0.5, 0.9), density_m2_s_rad=(0.0, 2.0, 0.0))
    assert sp.m0_m2 == pytest.approx(0.5 * 0.6 * 2.0)
    assert float(np.sum(sp.bin_variance(np.linspace(0.0, 1.0, 7)))) == pytest.approx(sp.m0_m2, rel=1e-12)
    with pytest.raises(ValueError, match="frequency_rad_s"):
        TabulatedHeaveSpectrum(frequency_rad_s=(0.5, 0.3), density_m2_s_rad=(1.0, 1.0))
    with pytest.raises(ValueError, match="density_m2_s_rad"):
        TabulatedHeaveSpectrum(frequency_rad_s=(0.3, 0.5), density_m2_s_rad=(1.0, -1.0))
    with pytest.raises(ValueError, match="hs_m"):
        JonswapHeaveSpectrum(hs_m=-1.0, tp_s=10.0)
    with pytest.raises(ValueError, match="realizations"):
        EnsembleSetup(params=P, spectrum=sp, horizon_s=60.0, realizations=0)


def test_wave_criterion_is_the_classifiers_frozen_operator_check():
    for params in (P, P.replace(tension_model="extensible")):
        wb = WaveBucklingCriterion(params, 100)
        for om, a in ((0.2, 3.0), (0.2, 3.3), (1.5, 4.5), (1.0, 3.1), (0.6, 3.25)):
            bc = buckling_check(params, om, a, segments=100)
            acr = wb.critical_set_down_m(om)
            if abs(a - acr) > 0.02:      # interpolation between 0.02 rad/s nodes (extensible) is exact to ~mm
                assert (a > acr) == bc.statically_unstable_at_set_down, (params.tension_model, om, a, acr)
            assert wb.bed_compression(om, a) == bc.compression_at_sea_bed
    # the static buckling set-down of the Table 1 riser (docs/physics-nonlinear.md section 7: 3.214 m)
    assert WaveBucklingCriterion(P, 400).critical_set_down_m(0.5) == pytest.approx(3.214, abs=1e-3)


def test_interval_formulas_agree_with_closed_forms():
    z2 = 1.959963984540054**2
    lo, hi = wilson_interval(0, 10)
    assert lo == 0.0 and hi == pytest.approx(z2 / (10 + z2), rel=1e-12)
    for n in range(1, 60):                  # exactly 0 and 1 at the ends, not 5.6e-17 (n = 3)
        assert wilson_interval(0, n)[0] == 0.0 and wilson_interval(n, n)[1] == 1.0
    lo, hi = clopper_pearson_interval(0, 10)
    assert lo == 0.0 and hi == pytest.approx(1.0 - 0.025 ** (1 / 10), rel=1e-10)
    lo, hi = clopper_pearson_interval(10, 10)
    assert hi == 1.0 and lo == pytest.approx(0.025 ** (1 / 10), rel=1e-10)
    e = ProbabilityEstimate.of(3, 20)
    assert e.exact_low < e.wilson_low < 0.15 < e.wilson_high < e.exact_high
    with pytest.raises(ValueError, match="count"):
        wilson_interval(11, 10)


def test_binomial_intervals_cover_the_true_probability_at_their_level():
    rng = np.random.default_rng(1)
    n, p, trials = 40, 0.1, 2000
    counts = rng.binomial(n, p, trials)
    cp = [clopper_pearson_interval(int(c), n) for c in counts]
    wi = [wilson_interval(int(c), n) for c in counts]
    cov_cp = np.mean([lo <= p <= hi for lo, hi in cp])
    cov_w = np.mean([lo <= p <= hi for lo, hi in wi])
    assert cov_cp >= 0.95                 # exact: never below the level
    assert 0.92 <= cov_w <= 0.99          # Wilson: close to the level


def test_bootstrap_quantile_interval_covers_the_true_median_about_95_percent():
    rng = np.random.default_rng(2)
    hits = 0
    trials = 300
    for _ in range(trials):
        x = rng.normal(10.0, 2.0, 60)
        est, lo, hi = bootstrap_quantile(x, 0.5, rng, resamples=400)
        assert lo <= est <= hi
        hits += lo <= 10.0 <= hi
    assert 0.89 <= hits / trials <= 0.99


@pytest.fixture(scope="module")
def equilibrium_map():
    return load_equilibrium_map(P)


@pytest.mark.parametrize("omega, amplitude", [(1.6, 3.0), (0.2, 4.5), (1.5, 4.5), (1.0, 1.0)])
def test_in_the_harmonic_limit_the_ensemble_agrees_with_the_equilibrium_maps_regime(equilibrium_map, omega, amplitude):
    """Paper's example points (section 5): resonance, sub- and super-critical local buckling, stable."""
    i = int(np.argmin(np.abs(equilibrium_map.omega_rad_s - omega)))
    j = int(np.argmin(np.abs(equilibrium_map.amplitude_m - amplitude)))
    regime = Regime(int(equilibrium_map.variables["regime"][i, j]))
    setup = EnsembleSetup(params=P, spectrum=narrow_band_spectrum(omega, amplitude), horizon_s=HARMONIC_T,
                          realizations=1, segments=400, seed=5)
    summary, (r,) = run_ensemble(setup)
    buckling = regime in (Regime.SUBCRITICAL_LOCAL_BUCKLING, Regime.SUPERCRITICAL_LOCAL_BUCKLING)
    assert (summary.p_buckling.probability == 1.0) == buckling
    assert (r.troughs_beyond_critical > 0) == (amplitude > 3.214)
    if buckling:     # nearly every trough is an event once the pulse train runs (about 1 wave to grow)
        assert r.buckling_events >= 0.8 * r.waves
    elif regime is Regime.PARAMETRIC_RESONANCE:   # grows from the 2 cm seed to the map's equilibrium
        assert r.max_deflection_m == pytest.approx(equilibrium_map.variables["max_deflection_m"][i, j], rel=0.1)
    else:
        assert regime is Regime.STABLE and r.max_deflection_m <= 0.02 + 1e-9   # never above the seed


def test_results_are_deterministic_and_the_summary_ignores_completion_order():
    sp = JonswapHeaveSpectrum(hs_m=7.0, tp_s=11.0)
    setup = EnsembleSetup(params=P, spectrum=sp, horizon_s=240.0, realizations=4, segments=100, seed=3, cell=2)
    results = [run_realization(setup, i) for i in range(4)]
    again = run_realization(setup, 2)
    assert again == results[2]
    assert results[0] != results[1]
    s1 = summarize(results, P, seed=3, cell=2)
    shuffled = results[:]
    random.Random(0).shuffle(shuffled)
    assert summarize(shuffled, P, seed=3, cell=2) == s1
    with pytest.raises(ValueError, match="duplicate"):
        summarize(results + results[:1], P)
    assert s1.p_trough_beyond_critical.count == sum(r.troughs_beyond_critical > 0 for r in results)
    q50, lo, hi = s1.stress_quantiles_pa[0.5]
    assert lo <= q50 <= hi
