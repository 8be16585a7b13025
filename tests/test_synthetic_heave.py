"""Synthetic heave sources (monitor/synthetic.py): harmonic, noise, JONSWAP through an RAO, scenarios."""
from __future__ import annotations

import math

import numpy as np
import pytest

from riser_monitor.monitor.synthetic import (HarmonicHeave, IrregularHeave, ScenarioHeave,
                                            ScenarioKnot, build_up_scenario, heave_rao,
                                            jonswap_spectrum, make_source)


def test_harmonic_is_paper_eq2_with_heave_positive_up():
    src = HarmonicHeave(amplitude_m=3.0, frequency_rad_s=1.6)
    t = np.linspace(0.0, 20.0, 101)
    assert np.allclose(src.heave_m(t), 3.0 * np.sin(1.6 * t), atol=1e-12)


def test_noise_is_seeded_and_has_the_requested_std():
    src = HarmonicHeave(amplitude_m=0.0, frequency_rad_s=1.0, noise_std_m=0.2, seed=3)
    t = np.arange(0.0, 2000.0, 0.1)
    a, b = src.sample(t), src.sample(t)
    assert np.array_equal(a, b)
    assert a.std() == pytest.approx(0.2, rel=0.03)


def test_jonswap_zeroth_moment_is_hs_squared_over_16_and_peaks_at_tp():
    om = np.linspace(0.01, 6.0, 60001)
    for gamma in (1.0, 3.3, 7.0):
        s = jonswap_spectrum(om, hs_m=5.0, tp_s=11.0, gamma=gamma)
        assert np.trapezoid(s, om) == pytest.approx(25.0 / 16.0, rel=2e-3)
        assert om[np.argmax(s)] == pytest.approx(2 * math.pi / 11.0, rel=2e-3)


def test_rao_follows_long_waves_and_filters_short_ones():
    assert heave_rao(1e-4, 25.0, 0.2) == pytest.approx(1.0, abs=1e-6)
    wn = 2 * math.pi / 25.0
    assert heave_rao(wn, 25.0, 0.2) == pytest.approx(1.0 / (2 * 0.2))   # resonance: 1 / (2 zeta)
    assert heave_rao(10 * wn, 25.0, 0.2) < 0.011


def test_irregular_record_has_the_spectrum_variance_and_does_not_repeat():
    src = IrregularHeave(hs_m=4.0, tp_s=12.0, rao_natural_period_s=8.0, seed=2)
    om = np.linspace(src.min_frequency_rad_s, src.max_frequency_rad_s, 40001)
    m0 = np.trapezoid(src.heave_spectrum(om), om)
    assert src.heave_std_m == pytest.approx(math.sqrt(m0), rel=0.03)
    t = np.arange(0.0, 7200.0, 0.5)
    h = src.heave_m(t)
    assert h.std() == pytest.approx(src.heave_std_m, rel=0.05)
    assert np.corrcoef(h[:7200], h[7200:])[0, 1] < 0.1


def test_scenario_is_phase_continuous_and_reaches_its_knots():
    src = build_up_scenario(hold_s=100.0, ramp_s=100.0)
    t = np.arange(0.0, 800.0, 0.01)
    h = src.heave_m(t)
    # no jumps: successive samples differ by at most a max Omega dt
    assert np.max(np.abs(np.diff(h))) <= 4.5 * 1.6 * 0.01 * 1.01
    a, om = src.sea_state(np.array([50.0, 250.0, 700.0]))
    assert np.allclose(a, [0.5, 3.0, 4.5]) and np.allclose(om, [1.6, 1.6, 1.5])
    late = t > 600.0
    assert np.max(np.abs(h[late])) == pytest.approx(4.5, rel=1e-3)


def test_scenario_phase_is_the_integral_of_the_frequency():
    # Omega ramps 1 -> 2 rad/s over 10 s: theta(10) = 15 rad
    src = ScenarioHeave(knots=(ScenarioKnot(0.0, 1.0, 1.0), ScenarioKnot(10.0, 1.0, 2.0)))
    assert src.heave_m(10.0) == pytest.approx(math.sin(15.0), abs=1e-12)
    assert src.heave_m(12.0) == pytest.approx(math.sin(19.0), abs=1e-12)


def test_bad_sources_are_refused_with_the_field_named():
    with pytest.raises(ValueError, match="frequency_rad_s"):
        HarmonicHeave(frequency_rad_s=0.0)
    with pytest.raises(ValueError, match="hs_m"):
        IrregularHeave(hs_m=-1.0)
    with pytest.raises(ValueError, match="unknown heave source"):
        make_source("tsunami")
    with pytest.raises(ValueError, match="increasing"):
        ScenarioHeave(knots=(ScenarioKnot(5.0, 1.0, 1.0), ScenarioKnot(5.0, 1.0, 1.0)))
