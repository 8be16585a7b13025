"""Sliding-window heave estimation (monitor/heave.py): accuracy and robustness to real sensors."""
from __future__ import annotations

import math

import numpy as np
import pytest

from riser_monitor.monitor.heave import (DEFAULT_WINDOW_S, REJECT_REASONS, HeaveEstimatorConfig, HeaveWindow,
                                         estimate_window)
from riser_monitor.monitor.synthetic import HarmonicHeave, IrregularHeave


def _fill(window, t, h):
    for ti, hi in zip(t, h):
        window.push(ti, hi)
    return window.estimate()


def test_default_window_holds_three_periods_of_the_lowest_frequency():
    # paper Fig. 2 starts at 0.1 rad/s: three periods are 188.5 s
    assert DEFAULT_WINDOW_S >= 3 * 2 * math.pi / 0.1


@pytest.mark.parametrize("a, omega", [(3.0, 1.6), (4.5, 0.2), (4.5, 1.5), (0.5, 0.1), (2.0, 2.2)])
def test_harmonic_heave_estimated_within_two_percent_after_one_window(a, omega):
    cfg = HeaveEstimatorConfig()
    src = HarmonicHeave(amplitude_m=a, frequency_rad_s=omega, phase_rad=0.7, mean_m=0.2)
    t = np.arange(0.0, cfg.window_s + 1e-9, 0.1)
    est = _fill(HeaveWindow(cfg), t, src.heave_m(t))
    assert est.valid, est.reason
    assert est.amplitude_m == pytest.approx(a, rel=0.02)
    assert est.frequency_rad_s == pytest.approx(omega, rel=0.02)
    assert est.period_s == pytest.approx(2 * math.pi / omega, rel=0.02)
    assert est.mean_m == pytest.approx(0.2, abs=0.02 * a)
    # a sine's significant amplitude is 2 std = sqrt(2) a; its spectral peak is Omega
    assert est.significant_amplitude_m == pytest.approx(math.sqrt(2) * a, rel=0.02)
    assert est.peak_frequency_rad_s == pytest.approx(omega, rel=0.02)
    assert est.quality > 0.95
    assert est.rejected_count == 0 and est.sample_count == t.size


@pytest.mark.parametrize("drift_m_s", [0.002, 0.01, -0.02])
def test_a_drifting_sensor_gives_the_sine_it_carries(drift_m_s):
    """A linear drift (sensor drift, tide, a draft change) is detrended, as oceanographers
    detrend a record: the sine's amplitude, frequency and variance share are those without it
    (0.5 m at 1.6 rad/s on +0.01 m/s had R^2 0.3 and was judged as a 1.44 m sea)."""
    cfg = HeaveEstimatorConfig()
    t = np.arange(0.0, cfg.window_s + 1e-9, 0.1)
    clean = HarmonicHeave(amplitude_m=0.5, frequency_rad_s=1.6, phase_rad=0.7).heave_m(t)
    plain = _fill(HeaveWindow(cfg), t, clean)
    est = _fill(HeaveWindow(cfg), t, clean + drift_m_s * t)
    assert est.valid, est.reason
    assert est.amplitude_m == pytest.approx(0.5, rel=1e-6)
    assert est.frequency_rad_s == pytest.approx(1.6, rel=1e-6)
    assert est.harmonic_fraction > 0.999
    assert est.significant_amplitude_m == pytest.approx(plain.significant_amplitude_m, rel=1e-3)
    # the mean is the window's mean level, as without the trend term
    assert est.mean_m == pytest.approx(float(np.mean(clean + drift_m_s * t)), abs=1e-3)


def test_noisy_harmonic_within_two_percent():
    src = HarmonicHeave(amplitude_m=3.0, frequency_rad_s=1.6, noise_std_m=0.3, seed=4)
    cfg = HeaveEstimatorConfig(window_s=120.0)
    t = np.arange(0.0, 120.0, 0.1)
    est = _fill(HeaveWindow(cfg), t, src.sample(t))
    assert est.valid
    assert est.amplitude_m == pytest.approx(3.0, rel=0.02)
    assert est.frequency_rad_s == pytest.approx(1.6, rel=0.02)
    assert 0.9 < est.harmonic_fraction < 1.0


def test_fit_is_the_least_squares_sine_on_uneven_samples():
    """Jittered stamps: the estimate equals the closed-form answer for an exact sine."""
    rng = np.random.default_rng(1)
    t = np.sort(rng.uniform(0.0, 100.0, 800))
    h = 1.5 * np.sin(0.9 * t + 0.3)
    est = estimate_window(t, h, HeaveEstimatorConfig(window_s=100.0))
    assert est.amplitude_m == pytest.approx(1.5, rel=1e-6)
    assert est.frequency_rad_s == pytest.approx(0.9, rel=1e-6)
    assert np.allclose(est.heave_at(t), h, atol=1e-5)


def test_nan_inf_spikes_duplicates_and_out_of_order_are_counted_and_do_not_bias():
    cfg = HeaveEstimatorConfig(window_s=60.0)
    a, om = 2.0, 1.2
    t = np.arange(0.0, 60.0, 0.1)
    h = a * np.sin(om * t)
    w = HeaveWindow(cfg)
    expected = dict.fromkeys(REJECT_REASONS, 0)
    for i, (ti, hi) in enumerate(zip(t, h)):
        w.push(ti, hi)
        if i % 50 == 10:
            w.push(ti + 0.01, math.nan)
            w.push(math.inf, 1.0)
            expected["nonfinite"] += 2
        if i % 50 == 20:
            w.push(ti, hi + 0.5)                  # duplicate stamp
            expected["duplicate"] += 1
        if i % 50 == 30:
            w.push(ti - 2.5, hi)                  # stale, out of order
            expected["out_of_order"] += 1
        if i % 50 == 40:
            w.push(ti + 0.05, 25.0 * (1 if i % 100 else -1))   # single-sample spike
            expected["rate"] += 1                 # ~25 m in 0.05 s: faster than any platform
        if i == 300:
            w.push(ti + 0.02, 1e6)                # impossible heave
            expected["out_of_range"] += 1
    w.push(60.0, a * np.sin(om * 60.0))           # a normal sample closes the last spike run
    est = w.estimate()
    assert w.rejected_by_reason == expected
    assert est.rejected_total == sum(expected.values())
    # NaN placeholders and duplicate stamps are an absence of heave, not wrong heave: they do
    # not count against the window's quality
    assert est.rejected_count == sum(v for k, v in expected.items()
                                     if k not in ("nonfinite", "duplicate"))
    assert est.sample_count == t.size + 1
    assert est.amplitude_m == pytest.approx(a, rel=1e-6)
    assert est.frequency_rad_s == pytest.approx(om, rel=1e-6)


def test_a_step_up_of_the_sea_state_is_accepted_not_rejected_as_spikes():
    cfg = HeaveEstimatorConfig(window_s=60.0)
    w = HeaveWindow(cfg)
    t = np.arange(0.0, 120.0, 0.1)
    h = np.where(t < 60.0, 0.2, 4.0) * np.sin(1.0 * t)
    est = _fill(w, t, h)
    assert w.rejected_total == 0
    assert est.amplitude_m == pytest.approx(4.0, rel=0.02)


def test_gaps_are_reported_and_do_not_bias_the_fit():
    cfg = HeaveEstimatorConfig(window_s=100.0)
    t = np.arange(0.0, 100.0, 0.2)
    keep = ~((t > 30.0) & (t < 42.0)) & ~((t > 70.0) & (t < 73.0))
    t = t[keep]
    est = _fill(HeaveWindow(cfg), t, 1.0 * np.sin(0.7 * t))
    assert est.gap_s == pytest.approx(12.0, abs=1e-6)
    assert est.coverage == pytest.approx((99.8 - 12.0 - 3.0) / 100.0, abs=1e-6)
    assert est.amplitude_m == pytest.approx(1.0, rel=1e-6)
    assert est.frequency_rad_s == pytest.approx(0.7, rel=1e-6)
    assert est.valid


def test_changed_sample_rate_is_handled():
    cfg = HeaveEstimatorConfig(window_s=100.0)
    t = np.concatenate((np.arange(0.0, 50.0, 0.1), np.arange(50.0, 100.0, 1.0)))
    est = _fill(HeaveWindow(cfg), t, 2.5 * np.sin(0.5 * t))
    assert est.amplitude_m == pytest.approx(2.5, rel=1e-6)
    assert est.frequency_rad_s == pytest.approx(0.5, rel=1e-6)
    assert est.rejected_total == 0


def test_sensor_that_stops_drains_the_window():
    cfg = HeaveEstimatorConfig(window_s=30.0)
    w = HeaveWindow(cfg)
    t = np.arange(0.0, 30.0, 0.1)
    est = _fill(w, t, np.sin(1.0 * t))
    assert est.valid
    assert not w.estimate(now_s=52.0).valid          # 8 s of data left in a 30 s window
    late = w.estimate(now_s=100.0)
    assert not late.valid and late.sample_count == 0


def test_too_short_record_is_not_valid():
    w = HeaveWindow(HeaveEstimatorConfig(window_s=100.0))
    t = np.arange(0.0, 10.0, 0.1)
    est = _fill(w, t, np.sin(1.0 * t))
    assert not est.valid and "coverage" in est.reason


def test_irregular_sea_significant_amplitude_and_peak_frequency():
    src = IrregularHeave(hs_m=6.0, tp_s=14.0, rao_natural_period_s=8.0, seed=7)
    cfg = HeaveEstimatorConfig(window_s=1200.0)
    t = np.arange(0.0, 1200.0, 0.25)
    est = _fill(HeaveWindow(cfg), t, src.heave_m(t))
    assert est.significant_amplitude_m == pytest.approx(2.0 * src.heave_std_m, rel=0.1)
    assert est.peak_frequency_rad_s == pytest.approx(src.peak_frequency_rad_s, rel=0.15)
    assert est.harmonic_fraction < 0.5               # not a harmonic record
    assert est.valid                                 # yet a trustworthy spectral estimate


def test_config_rejects_nonsense_naming_the_field():
    with pytest.raises(ValueError, match="window_s"):
        HeaveEstimatorConfig(window_s=-1.0)
    with pytest.raises(ValueError, match="min_quality"):
        HeaveEstimatorConfig(min_quality=2.0)


@pytest.mark.parametrize("rate_hz", [0.2, 0.33, 0.5])
def test_a_sensor_too_slow_for_the_heave_band_is_not_valid_instead_of_aliased(rate_hz):
    """3 m at 1.6 rad/s sampled at 0.2 Hz folds onto 0.34 rad/s: the estimate was valid with
    quality up to 1.00 and judged (a static-buckling margin) until 2026-12-24."""
    cfg = HeaveEstimatorConfig()
    t = np.arange(0.0, cfg.window_s, 1.0 / rate_hz)
    est = estimate_window(t, 3.0 * np.sin(1.6 * t), cfg)
    assert not est.valid and "sample rate" in est.reason and "alias" in est.reason
    ok = estimate_window(np.arange(0.0, cfg.window_s, 1.0), 3.0 * np.sin(1.6 * np.arange(
        0.0, cfg.window_s, 1.0)), cfg)                   # 1 Hz: Nyquist pi > 3 rad/s
    assert ok.valid and ok.frequency_rad_s == pytest.approx(1.6, rel=1e-3)
