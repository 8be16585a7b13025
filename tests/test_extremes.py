"""Short-term extremes of the set-down (physics/model/extremes.py) against Monte-Carlo counts.

Done-when of issue 10: P(deepest trough > a_cr within T) agrees with a Monte-Carlo count over
at least 1000 realizations within its binomial 95 % interval, for a narrow-band and a
broad-band sea.  The figure the monitor publishes for a standard record is itself counted on
random-phase realizations of the estimated spectrum (1000, seeded, with its Clopper-Pearson
interval); the independent count here (other seeds, 2000 realizations) must fall inside that
interval.  The analytic Rice / Vanmarcke figure is checked against the same count with its
measured tolerance (0.07: it runs low by up to 0.05 for these narrow heave spectra).
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from riser_monitor.monitor.synthetic import IrregularHeave, SpectrumHeave
from riser_monitor.physics.model import extremes as ex

A_CR = 3.214
OM = np.linspace(0.05, 3.0, 1500)


def narrow_band():
    return IrregularHeave(hs_m=1.0, tp_s=14.8, gamma=7.0).heave_spectrum(OM)


def broad_band():
    from importlib.resources import files
    path = files("riser_monitor") / "data" / "spectra" / "swell_and_wind_sea.txt"
    return SpectrumHeave.from_file(str(path), hs_m=1.0, through_rao=False).heave_spectrum(OM)


def scaled_to(s, target_p):
    """The spectrum scaled so that the analytic P(3 h) is ``target_p`` (bisection on m0)."""
    m = ex.spectral_moments(OM, s)
    lo, hi = 1e-3, 1e4
    for _ in range(80):
        c = math.sqrt(lo * hi)
        p = ex.trough_extremes(c * m[0], c * m[1], c * m[2], A_CR).probability_in_horizon
        lo, hi = (c, hi) if p < target_p else (lo, c)
    return c * s


@pytest.mark.parametrize("shape", [narrow_band, broad_band], ids=["narrow", "broad"])
def test_published_probability_agrees_with_an_independent_monte_carlo_count(shape):
    s = scaled_to(shape(), 0.45)
    published = ex.simulated_extremes(OM, s, A_CR, realizations=1000, seed=0)
    assert published.realizations == 1000 and published.method == "simulation"
    deepest = ex.simulate_deepest_trough(OM, s, ex.DEFAULT_HORIZON_S, realizations=2000, seed=99)
    count = float(np.mean(deepest > A_CR))
    assert published.probability_lower <= count <= published.probability_upper, \
        (published.probability_in_horizon, count)
    analytic = ex.trough_extremes(*[ex.spectral_moments(OM, s)[k] for k in (0, 1, 2)], A_CR)
    assert analytic.probability_in_horizon == pytest.approx(count, abs=0.07)


def test_rice_rate_counts_the_troughs_beyond_the_level():
    """Expected troughs beyond a_cr per hour (Rice) vs crossings counted on simulated records."""
    s = scaled_to(narrow_band(), 0.9)
    m = ex.spectral_moments(OM, s)
    ana = ex.trough_extremes(m[0], m[1], m[2], A_CR)
    # count down-crossings of -a_cr in 50 simulated 3-h records (dt 0.5 s)
    from scipy import fft
    horizon, dt = ex.DEFAULT_HORIZON_S, 0.5
    n = int(horizon / dt)
    k = np.arange(n // 2 + 1)
    sk = np.interp(2 * math.pi * k / horizon, OM, s, left=0.0, right=0.0)
    rng = np.random.default_rng(5)
    g = rng.standard_normal((50, k.size)) + 1j * rng.standard_normal((50, k.size))
    h = fft.irfft(g * 0.5 * n * np.sqrt(sk * 2 * math.pi / horizon), n=n, axis=1)
    below = h < -A_CR
    crossings = np.count_nonzero(below[:, 1:] & ~below[:, :-1])
    per_hour = crossings / (50 * horizon / 3600.0)
    # Poisson count of ~ rate x 150 h: 3 sigma
    sd = math.sqrt(ana.exceedances_per_hour * 150.0) / 150.0
    assert per_hour == pytest.approx(ana.exceedances_per_hour, abs=3 * sd + 0.02)


def test_most_probable_maximum_is_the_rayleigh_mode_of_t_over_tz_troughs():
    s = narrow_band()
    m = ex.spectral_moments(OM, s)
    e = ex.trough_extremes(m[0], m[1], m[2], A_CR)
    n = ex.DEFAULT_HORIZON_S / e.zero_crossing_period_s
    assert e.most_probable_max_trough_m == pytest.approx(math.sqrt(m[0]) * math.sqrt(2 * math.log(n)))
    assert e.zero_crossing_period_s == pytest.approx(2 * math.pi * math.sqrt(m[0] / m[2]))
    # a calm sea: no trough reaches a_cr, P ~ 0; a huge one: P = 1
    calm = ex.trough_extremes(0.01 * m[0], 0.01 * m[1], 0.01 * m[2], A_CR)
    assert calm.probability_in_horizon < 1e-6
    huge = ex.trough_extremes(100 * m[0], 100 * m[1], 100 * m[2], A_CR)
    assert huge.probability_in_horizon > 0.999


def test_simulation_is_seeded_per_chunk():
    s = scaled_to(narrow_band(), 0.5)
    a = ex.simulate_deepest_trough(OM, s, 3600.0, realizations=300, seed=3, chunk=100)
    b = ex.simulate_deepest_trough(OM, s, 3600.0, realizations=300, seed=3, chunk=100)
    assert np.array_equal(a, b)
    # the deepest trough of a record is about its Rayleigh maximum
    m = ex.spectral_moments(OM, s)
    e = ex.trough_extremes(m[0], m[1], m[2], A_CR, horizon_s=3600.0)
    assert np.median(a) == pytest.approx(e.most_probable_max_trough_m, rel=0.15)


def test_binomial_interval_is_clopper_pearson():
    lo, hi = ex.binomial_interval(0, 1000)
    assert lo == 0.0 and hi == pytest.approx(1 - 0.025 ** (1 / 1000))
    lo, hi = ex.binomial_interval(500, 1000)
    assert lo < 0.5 < hi and hi - lo == pytest.approx(0.063, abs=0.003)
