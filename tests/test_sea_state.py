"""Sea-state estimation (monitor/sea_state.py): H_s, T_p, confidence intervals, classification.

Synthetic records of known spectra (monitor/synthetic.py), sampled at 2 Hz to keep the tests
cheap (the estimator is rate-agnostic: it resamples at the median spacing).
"""
from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from riser_monitor.monitor.sea_state import (HeaveClass, SeaStateConfig, SeaStateStage,
                                             estimate_sea_state, hs_interval, welch_dof)
from riser_monitor.monitor.synthetic import (HarmonicHeave, IrregularHeave, SpectrumHeave,
                                             StormHeave, StormKnot, read_spectrum_file,
                                             storm_scenario)

CFG = SeaStateConfig()
RATE_HZ = 2.0


def record(src, duration_s=1200.0, t0=0.0, rate_hz=RATE_HZ):
    t = t0 + np.arange(0.0, duration_s, 1.0 / rate_hz)
    return t, src.heave_m(t)


@pytest.mark.parametrize("hs, tp, gamma", [(6.0, 14.8, 7.0), (4.0, 10.0, 3.3), (8.0, 12.0, 1.0)])
def test_hs_is_four_root_m0_and_tp_the_peak_of_the_heave_spectrum(hs, tp, gamma):
    src = IrregularHeave(hs_m=hs, tp_s=tp, gamma=gamma, seed=1)
    t, h = record(src)
    ss = estimate_sea_state(t, h, CFG)
    assert ss.valid and not ss.provisional
    assert ss.hs_m == pytest.approx(4.0 * h.std(), rel=0.05)
    assert ss.hs_lower_m < ss.hs_m < ss.hs_upper_m
    assert ss.tp_s == pytest.approx(2 * math.pi / src.peak_frequency_rad_s, rel=0.10)
    om = np.linspace(CFG.min_frequency_rad_s, CFG.max_frequency_rad_s, 4000)
    s = src.heave_spectrum(om)
    tz = 2 * math.pi * math.sqrt(np.trapezoid(s, om) / np.trapezoid(om**2 * s, om))
    assert ss.tz_s == pytest.approx(tz, rel=0.10)
    # 1200 s with 200-s Hann segments at 1/2 overlap: 11 segments
    assert ss.segments == 11 and ss.segments_skipped == 0
    assert ss.sample_count == t.size


def test_welch_degrees_of_freedom_follow_percival_and_walden():
    # Hann at 1/2 overlap: rho_1 = 0.1667 (squared 0.0278); K = 11 -> 2K / (1 + 2 (10/11) 0.0278)
    nu = welch_dof(np.hanning(4000), 2000, 11)
    assert nu == pytest.approx(22.0 / (1.0 + 2.0 * (10.0 / 11.0) * 0.02778), rel=0.01)


@pytest.mark.parametrize("tp, gamma, duration_s", [(12.0, 3.3, 1200.0), (20.0, 7.0, 1200.0),
                                                  (16.0, 3.3, 300.0)])
def test_hs_confidence_interval_covers_the_true_hs_at_its_level(tp, gamma, duration_s):
    """95 % intervals cover the process's H_s in 95 +- 2 % of Gaussian records: a standard
    record, a long narrow swell and a provisional 300-s record (docs/sea-state.md: 0.93-0.97
    over 1500-2000 records each).  The degrees of freedom of a plain variance over the
    record, 2 T m0^2 / int S^2, gave about 0.92 / 0.89 / 0.82 in such records: a Welch
    average weighs the record unevenly and its smoothed spectrum under-estimates int S^2."""
    om = np.linspace(0.05, 3.0, 600)
    src = IrregularHeave(hs_m=6.0, tp_s=tp, gamma=gamma)
    s = src.heave_spectrum(om)
    hs_true = 4.0 * math.sqrt(np.trapezoid(s, om))
    n = 600
    from riser_monitor.physics.model import extremes as ex
    recs = _gaussian_records(om, s, n, duration_s, 1.0 / RATE_HZ)
    t = np.arange(recs.shape[1]) / RATE_HZ
    covered = 0
    for h in recs:
        ss = estimate_sea_state(t, h, CFG)
        covered += ss.hs_lower_m <= hs_true <= ss.hs_upper_m
    lo, hi = ex.binomial_interval(covered, n)
    assert lo <= 0.97 and hi >= 0.93, f"coverage {covered / n:.3f} [{lo:.3f}, {hi:.3f}]"


def _gaussian_records(om, s, n, duration_s, dt_s, oversample=8):
    """n Gaussian records (seeded) of ``duration_s`` with one-sided spectrum s(om): the first
    part of periodic records ``oversample`` times as long, so they are not periodic themselves."""
    m = int(round(oversample * duration_s / dt_s))
    k = np.arange(m // 2 + 1)
    omk = 2 * math.pi * k / (m * dt_s)
    sk = np.interp(omk, om, s, left=0.0, right=0.0)
    rng = np.random.default_rng(42)
    g = rng.standard_normal((n, k.size)) + 1j * rng.standard_normal((n, k.size))
    x = np.fft.irfft(g * 0.5 * m * np.sqrt(sk * 2 * math.pi / (m * dt_s)), n=m, axis=1)
    return x[:, :int(round(duration_s / dt_s))]


def test_harmonic_narrow_band_and_multimodal_heave_are_told_apart():
    t, h = record(HarmonicHeave(amplitude_m=3.0, frequency_rad_s=1.6, noise_std_m=0.05, seed=2))
    ss = estimate_sea_state(t, h, CFG, harmonic_share=0.99)
    assert ss.heave_class == HeaveClass.HARMONIC and ss.line_share > 0.9
    t, h = record(IrregularHeave(hs_m=6.0, tp_s=14.8, gamma=7.0, seed=3))
    ss = estimate_sea_state(t, h, CFG, harmonic_share=0.6)
    assert ss.heave_class == HeaveClass.NARROW_BAND
    assert ss.line_share < 0.5
    assert ss.bandwidth_q <= CFG.narrow_max_bandwidth
    path = _spectrum_file()
    # a swell + wind-sea spectrum taken as the heave spectrum (no RAO: it would filter the wind sea)
    src = SpectrumHeave.from_file(path, hs_m=6.0, through_rao=False, seed=4)
    t, h = record(src)
    ss = estimate_sea_state(t, h, CFG, harmonic_share=0.3)
    assert ss.heave_class == HeaveClass.BROAD_BAND
    assert ss.secondary_peak >= CFG.secondary_peak_ratio or ss.bandwidth_q > CFG.narrow_max_bandwidth


def _spectrum_file():
    from importlib.resources import files
    return str(files("riser_monitor") / "data" / "spectra" / "swell_and_wind_sea.txt")


def test_spectrum_file_reads_hz_and_converts_to_rad_s(tmp_path):
    p = tmp_path / "s.txt"
    p.write_text("# a buoy file\nfreq dens\n0.05 1.0\n0.10, 4.0\n0.15 2.0\n")
    om, s = read_spectrum_file(p)
    assert om == pytest.approx(2 * math.pi * np.array([0.05, 0.10, 0.15]))
    assert s == pytest.approx(np.array([1.0, 4.0, 2.0]) / (2 * math.pi))
    p.write_text("0.1 1\n0.05 2\n0.2 1\n")
    with pytest.raises(ValueError, match="increase strictly"):
        read_spectrum_file(p)
    p.write_text("0.1 1\n0.2 x\n0.3 1\n")
    with pytest.raises(ValueError, match=":2:"):
        read_spectrum_file(p)


def test_gaps_leave_segments_out_and_say_so():
    t, h = record(IrregularHeave(hs_m=6.0, tp_s=12.0, seed=5))
    keep = (t < 400.0) | (t > 520.0)
    ss = estimate_sea_state(t[keep], h[keep], CFG)
    assert ss.valid
    assert ss.segments_skipped >= 2 and ss.segments + ss.segments_skipped == 11
    assert ss.coverage == pytest.approx(1.0 - 120.0 / 1200.0, abs=0.01)
    assert ss.hs_m == pytest.approx(4.0 * h.std(), rel=0.10)
    assert ss.hs_upper_m - ss.hs_lower_m > 0


def test_short_record_is_provisional_and_too_short_not_valid():
    t, h = record(IrregularHeave(hs_m=6.0, tp_s=12.0, seed=6), duration_s=300.0)
    ss = estimate_sea_state(t, h, CFG)
    assert ss.valid and ss.provisional
    ss = estimate_sea_state(t[:80], h[:80], CFG)
    assert not ss.valid and "record" in ss.reason


def test_flat_record_is_not_valid():
    t = np.arange(0.0, 600.0, 0.5)
    ss = estimate_sea_state(t, np.full(t.size, 0.3), CFG)
    assert not ss.valid and "flat" in ss.reason


def test_a_record_with_a_nan_or_inf_sample_is_refused_saying_so_not_called_flat():
    import warnings
    t, h = record(IrregularHeave(hs_m=6.0, tp_s=12.0, seed=6), duration_s=600.0)
    for bad in (math.nan, math.inf):
        hb = h.copy()
        hb[100] = bad
        with warnings.catch_warnings():
            warnings.simplefilter("error")               # no numpy RuntimeWarning either
            ss = estimate_sea_state(t, hb, CFG)
        assert not ss.valid and "1 samples not finite" in ss.reason


def _stage_run(src, duration_s, cfg=None, period_s=10.0):
    """Feed a SeaStateStage as the chain does, with a minimal trend estimate per update."""
    from riser_monitor.monitor.heave import HeaveEstimatorConfig, HeaveWindow
    cfg = cfg or replace(CFG, simulate_extremes=False)
    stage = SeaStateStage(cfg, 3.214, period_s)
    win = HeaveWindow(HeaveEstimatorConfig())
    t, h = record(src, duration_s)
    out = []
    next_s = period_s
    for ti, hi in zip(t, h):
        stage.add_samples(win.push(ti, hi))
        if ti >= next_s:
            next_s += period_s
            out.append(stage.update(win.estimate()))
    return stage, out


def test_the_verdict_basis_stays_put_in_a_steady_sea_and_moves_when_the_sea_changes():
    steady, out = _stage_run(IrregularHeave(hs_m=6.0, tp_s=12.0, seed=7), 3600.0)
    full = [s for s in out if not s.provisional]
    assert steady.basis_changes == 1
    assert len({s.basis_hs_m for s in full}) == 1
    # a storm that doubles H_s within 20 minutes moves the basis, and the trend window sees it first
    storm = StormHeave(knots=(StormKnot(0.0, 3.0, 10.0), StormKnot(1500.0, 3.0, 10.0),
                              StormKnot(2700.0, 8.0, 12.0)), seed=8)
    stage, out = _stage_run(storm, 3600.0)
    assert stage.basis_changes >= 2
    assert any(s.changing for s in out)
    changing = [s for s in out if s.changing and s.trend_hs_m > s.hs_upper_m]
    assert changing and all(s.basis_provisional for s in changing)
    assert "changing" in changing[0].reason


def test_storm_scenario_builds_and_decays():
    storm = storm_scenario(build_s=3600.0, hold_s=1800.0, decay_s=3600.0)
    hs, tp = storm.sea_state([0.0, 3600.0, 4500.0, 9000.0])
    assert hs == pytest.approx([2.0, 8.0, 8.0, 2.0]) and tp == pytest.approx([9.0, 14.0, 14.0, 9.0])
    std = storm.heave_std_m([0.0, 4500.0])
    assert std[1] > 2.0 * std[0]
    t = np.arange(3600.0, 4800.0, 0.5)
    assert 4.0 * storm.heave_m(t).std() == pytest.approx(4.0 * std[1], rel=0.15)


def test_hs_interval_is_the_chi_square_interval():
    lo, hi = hs_interval(1.0, 100.0, 0.95)
    from scipy.stats import chi2
    assert lo == pytest.approx(4 * math.sqrt(100 / chi2.ppf(0.975, 100)))
    assert hi == pytest.approx(4 * math.sqrt(100 / chi2.ppf(0.025, 100)))


def test_config_rejects_nonsense_naming_the_field():
    with pytest.raises(ValueError, match="record_s"):
        SeaStateConfig(record_s=-1.0)
    with pytest.raises(ValueError, match="segment_s"):
        SeaStateConfig(segment_s=2000.0)
    with pytest.raises(ValueError, match="overlap"):
        SeaStateConfig(overlap=0.95)
    with pytest.raises(ValueError, match="realizations"):
        SeaStateConfig(realizations=10)


def test_irregular_source_takes_a_spectrum_file_and_the_storm_is_a_scenario():
    from riser_monitor.monitor.synthetic import make_source
    src = make_source("irregular", hs_m=6.0, tp_s=12.0, gamma=3.3, seed=1,
                      spectrum_file=_spectrum_file(), frequency_unit="hz")
    assert isinstance(src, SpectrumHeave) and src.through_rao
    assert isinstance(make_source("irregular", hs_m=6.0, spectrum_file=""), IrregularHeave)
    assert isinstance(make_source("scenario", scenario="storm"), StormHeave)


def test_the_sea_state_carries_the_level_of_its_interval_into_its_message():
    """A configured 80 % interval is labelled 80 % wherever the estimate goes (live node, offline
    bag: both take the message fields from the estimate itself)."""
    cfg = replace(CFG, confidence=0.80)
    t, h = record(IrregularHeave(hs_m=4.0, tp_s=10.0, gamma=3.3, seed=1))
    ss = estimate_sea_state(t, h, cfg)
    assert ss.confidence == 0.80 and ss.message_fields()["confidence"] == 0.80
    lo, hi = hs_interval(ss.m0_m2, ss.dof, 0.80)
    assert (ss.hs_lower_m, ss.hs_upper_m) == (lo, hi)
    wide = estimate_sea_state(t, h, CFG)
    assert wide.hs_lower_m < ss.hs_lower_m and ss.hs_upper_m < wide.hs_upper_m
