"""A steady verdict for a steady irregular sea, and today's verdicts for harmonic heave.

Done-when of issue 10, on DATA time through the pure chain (monitor/chain.py MonitorPipeline),
so one hour of sea costs seconds: heave at 2 Hz, an estimate every 10 s, the shipped Floquet
map of the Table 1 riser, no live simulation (its seed shows nothing in these seas; the
simulator is exercised by test_pipeline.py).  After the first standard record (1200 s) the
alarm level changes at most once and the regime not at all; H_s within 10 % of the whole
record's 4 sigma and T_p within 10 % of the spectrum's peak in at least 95 % of the estimates.
"""
from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from riser_monitor.monitor.alarm_logic import AlarmOutput, AlarmPolicy, judge
from riser_monitor.monitor.chain import MonitorConfig, MonitorPipeline
from riser_monitor.monitor.heave import HeaveEstimate
from riser_monitor.monitor.records import StabilityResult
from riser_monitor.monitor.sea_state import HeaveClass, SeaState, SeaStateConfig
from riser_monitor.monitor.synthetic import HarmonicHeave, IrregularHeave, SpectrumHeave
from riser_monitor.physics.model.params import RiserParams
from riser_monitor.physics.model.regime import AlarmLevel, Regime

PARAMS = RiserParams()


def spectrum_file():
    from importlib.resources import files
    return str(files("riser_monitor") / "data" / "spectra" / "swell_and_wind_sea.txt")


def config(**kw):
    base = dict(estimate_period_s=10.0, simulate=False, use_equilibrium_map=False,
                lookahead="none", sea_state=SeaStateConfig(realizations=500))
    base.update(kw)
    return MonitorConfig(**base)


def run_hour(src, duration_s=3600.0, rate_hz=2.0, cfg=None):
    pipe = MonitorPipeline(PARAMS, cfg or config())
    t = np.arange(0.0, duration_s, 1.0 / rate_hz)
    h = src.heave_m(t)
    out = pipe.run(t, h)
    return pipe, h, out


def changes(seq):
    return sum(1 for a, b in zip(seq, seq[1:]) if a != b)


SEAS = {
    "jonswap_hs6_tp14.8_g7": (IrregularHeave(hs_m=6.0, tp_s=14.8, gamma=7.0, seed=11), None),
    "jonswap_hs8_tp12_g3.3": (IrregularHeave(hs_m=8.0, tp_s=12.0, gamma=3.3, seed=12), None),
    "jonswap_hs12_tp10_g1": (IrregularHeave(hs_m=12.0, tp_s=10.0, gamma=1.0, seed=13), None),
    "measured_shape_through_rao": (None, dict(hs_m=9.0, through_rao=True, seed=14)),
    "measured_shape_as_heave_broad": (None, dict(hs_m=4.5, through_rao=False, seed=15)),
}


@pytest.mark.parametrize("name", list(SEAS))
def test_a_steady_irregular_sea_gets_a_steady_verdict(name):
    src, kw = SEAS[name]
    if src is None:
        src = SpectrumHeave.from_file(spectrum_file(), **kw)
    pipe, h, out = run_hour(src)
    pairs = [(s, a) for s, a in zip([o for o in out if isinstance(o, SeaState)],
                                    [o for o in out if isinstance(o, AlarmOutput)])]
    full = [(s, a) for s, a in pairs if s.valid and not s.provisional]
    assert len(full) > 200
    levels = [a.level for _, a in full]
    regimes = [a.regime for _, a in full]
    assert changes(levels) <= 1, [lv.name for lv in levels]
    assert changes(regimes) == 0
    assert all(s.heave_class != HeaveClass.HARMONIC for s, _ in full)
    hs_true = 4.0 * h.std()
    tp_true = 2 * math.pi / src.peak_frequency_rad_s
    hs_ok = np.mean([abs(s.hs_m - hs_true) <= 0.1 * hs_true for s, _ in full])
    tp_ok = np.mean([abs(s.tp_s - tp_true) <= 0.1 * tp_true for s, _ in full])
    assert hs_ok >= 0.95 and tp_ok >= 0.95, (hs_ok, tp_ok)
    # the verdict says what it rests on
    last = full[-1][1]
    assert "sea, H_s" in last.reason and "P(3 h)" in last.reason or "P(trough" in last.reason
    # and the standard record's basis came with its extremes, counted by simulation
    ss = full[-1][0]
    assert ss.extremes.method == "simulation" and ss.extremes.realizations == 500
    assert ss.probability_source == "static_criterion"


def test_random_sea_levels_follow_the_probability_thresholds():
    src = IrregularHeave(hs_m=8.0, tp_s=12.0, gamma=3.3, seed=12)
    pipe, h, out = run_hour(src, duration_s=1300.0)
    ss = [o for o in out if isinstance(o, SeaState)][-1]
    policy = AlarmPolicy()
    est = [o for o in out if isinstance(o, HeaveEstimate)][-1]

    def level(p):
        e = replace(ss.extremes, probability_in_horizon=p)
        return judge(policy, PARAMS.yield_stress_pa, ss.stamp_s, est, None, None,
                     sea_state=replace(ss, extremes=e), last_heave_s=ss.stamp_s)

    assert level(0.001).level == AlarmLevel.OK
    assert level(0.02).level == AlarmLevel.WARN
    v = level(0.5)
    assert v.level == AlarmLevel.ALARM
    assert v.regime in (Regime.SUBCRITICAL_LOCAL_BUCKLING, Regime.SUPERCRITICAL_LOCAL_BUCKLING)
    with pytest.raises(ValueError, match="warn_probability"):
        AlarmPolicy(warn_probability=0.5, alarm_probability=0.1)


def test_a_sea_state_change_mid_record_is_judged_on_the_more_severe_trend_provisionally():
    from riser_monitor.monitor.synthetic import StormHeave, StormKnot
    storm = StormHeave(knots=(StormKnot(0.0, 4.0, 12.0), StormKnot(1500.0, 4.0, 12.0),
                              StormKnot(2100.0, 14.0, 14.0)), seed=21)
    pipe, h, out = run_hour(storm, duration_s=2400.0)
    ss = [o for o in out if isinstance(o, SeaState)]
    al = [o for o in out if isinstance(o, AlarmOutput)]
    changing = [(s, a) for s, a in zip(ss, al) if s.changing and s.trend_hs_m > s.hs_upper_m]
    assert changing
    s, a = changing[0]
    assert s.basis_provisional and "provisional" in a.reason
    # the calm sea was OK; the growing one is judged at least as severe as the old record
    assert al[-1].level >= AlarmLevel.WARN


# ---- harmonic heave: exactly today's verdicts ----------------------------------------------
@pytest.mark.parametrize("a, omega, regime, level", [
    (0.5, 1.0, Regime.STABLE, AlarmLevel.OK),
    (3.0, 1.6, Regime.PARAMETRIC_RESONANCE, AlarmLevel.WARN),
    (4.5, 1.5, Regime.SUPERCRITICAL_LOCAL_BUCKLING, AlarmLevel.ALARM),
])
def test_harmonic_heave_is_classified_harmonic_and_judged_as_before(a, omega, regime, level):
    cfg = config(estimate_period_s=2.0)
    pipe = MonitorPipeline(PARAMS, cfg)
    src = HarmonicHeave(amplitude_m=a, frequency_rad_s=omega, noise_std_m=0.02, seed=1)
    t = np.arange(0.0, 300.0, 0.2)
    out = pipe.run(t, src.sample(t))
    ss = [o for o in out if isinstance(o, SeaState)]
    al = [o for o in out if isinstance(o, AlarmOutput)]
    judged = [(s, x) for s, x in zip(ss, al) if x.level != AlarmLevel.STALE]
    # a harmonic sea is recognised on the trend window: a verdict within about a minute
    assert judged and judged[0][1].stamp_s <= 75.0
    assert all(s.heave_class == HeaveClass.HARMONIC for s, _ in judged)
    assert al[-1].level == level and al[-1].regime == regime
    # the verdict is the one the chain gave before sea-state estimation (no sea state)
    alarm = pipe.alarm
    with_ss = judge(alarm.policy, alarm.yield_stress_pa, al[-1].stamp_s, alarm.estimate,
                    alarm.stability, alarm.state, alarm.simulated_stress_pa(),
                    alarm.last_heave_s, sea_state=alarm.sea_state)
    without = judge(alarm.policy, alarm.yield_stress_pa, al[-1].stamp_s, alarm.estimate,
                    alarm.stability, alarm.state, alarm.simulated_stress_pa(),
                    alarm.last_heave_s, sea_state=None)
    assert with_ss == without
    assert alarm.stability.amplitude_m == alarm.estimate.amplitude_m


def test_a_harmonic_on_a_slow_drift_is_still_judged_as_the_harmonic():
    """+0.01 m/s of drift under 0.5 m at 1.6 rad/s: classified harmonic and judged at the sine's
    0.5 m (until 2026-12-24: a "narrow-band sea, H_s 1.44 m" judged at a = 0.72 m)."""
    pipe = MonitorPipeline(PARAMS, config(estimate_period_s=2.0))
    t = np.arange(0.0, 400.0, 0.2)
    src = HarmonicHeave(amplitude_m=0.5, frequency_rad_s=1.6, noise_std_m=0.02, seed=1)
    out = pipe.run(t, src.sample(t) + 0.01 * t)
    ss = [o for o in out if isinstance(o, SeaState)]
    al = [o for o in out if isinstance(o, AlarmOutput)]
    judged = [(s, x) for s, x in zip(ss, al) if x.level != AlarmLevel.STALE]
    assert judged and judged[0][1].stamp_s <= 75.0
    assert all(s.heave_class == HeaveClass.HARMONIC for s, _ in judged)
    assert al[-1].level == AlarmLevel.OK and al[-1].regime == Regime.STABLE
    assert pipe.alarm.stability.amplitude_m == pytest.approx(0.5, rel=0.02)


# ---- a harmonic whose amplitude and frequency ramp (the build_up bag) ----------------------
def test_a_ramping_harmonic_stays_harmonic_and_is_judged_at_its_current_amplitude():
    """build_up (0.5 -> 3.0 m at 1.6 rad/s -> 4.5 m at 1.5 rad/s, holds 120 s, ramps 60 s):
    the 200-s sine fit fails during the frequency ramp (R^2 down to 0.1), yet the heave is one
    sine throughout.  It must stay HARMONIC (non-stationary while it ramps), never be judged
    as a random sea, and its heave point must follow the sine (the local fit), not the
    harmonic equivalent 2 sigma of a window that mixes two amplitudes."""
    from riser_monitor.monitor.synthetic import build_up_scenario
    src = build_up_scenario(hold_s=120.0, ramp_s=60.0)
    pipe = MonitorPipeline(PARAMS, config(estimate_period_s=2.0))
    t = np.arange(0.0, 600.0, 0.2)
    out = pipe.run(t, src.heave_m(t))
    ss = [o for o in out if isinstance(o, SeaState) and o.valid]
    st = [o for o in out if isinstance(o, StabilityResult)]
    assert ss and all(s.heave_class == HeaveClass.HARMONIC for s in ss), \
        sorted({(s.heave_class.name, round(s.stamp_s)) for s in ss
                if s.heave_class != HeaveClass.HARMONIC})[:5]
    ramp = [s for s in ss if 320.0 <= s.stamp_s <= 420.0]
    assert any(s.non_stationary for s in ramp) and "non-stationary" in \
        next(s for s in ramp if s.non_stationary).reason
    # the heave point is the sine now: never beyond the largest amplitude the heave reaches
    a_max = 4.5
    assert max(x.amplitude_m for x in st) <= 1.03 * a_max
    ramping = {s.stamp_s for s in ss if s.non_stationary}
    for x in st:
        if x.stamp_s in ramping:           # judged on the local fit: the sine's amplitude now
            a_now, om_now = src.sea_state(x.stamp_s)
            assert abs(x.amplitude_m - a_now) <= 0.05 * a_now, (x.stamp_s, x.amplitude_m)
            assert abs(x.frequency_rad_s - om_now) <= 0.02 * om_now
    final = pipe.latest_alarm
    assert final.level == AlarmLevel.ALARM and final.regime == Regime.SUPERCRITICAL_LOCAL_BUCKLING


def test_a_simulated_stress_beyond_yield_is_critical_whatever_the_heave_class():
    """The live simulation on the measured heave is the model's ground truth: at or beyond
    yield it is CRITICAL for a random sea exactly as for a harmonic one."""
    src = IrregularHeave(hs_m=1.5, tp_s=12.0, gamma=3.3, seed=12)
    pipe, h, out = run_hour(src, duration_s=300.0)
    ss = [o for o in out if isinstance(o, SeaState)][-1]
    est = [o for o in out if isinstance(o, HeaveEstimate)][-1]
    assert ss.valid and ss.basis_class in (HeaveClass.NARROW_BAND, HeaveClass.BROAD_BAND)
    policy = AlarmPolicy()
    y = PARAMS.yield_stress_pa

    def level(stress_pa, sea_state):
        return judge(policy, y, ss.stamp_s, est, pipe.alarm.stability, None, stress_pa,
                     last_heave_s=ss.stamp_s, sea_state=sea_state).level

    for sea in (ss, None):          # random-sea path, and the harmonic path
        assert level(1.02 * y, sea) == AlarmLevel.CRITICAL
        assert level(0.6 * y, sea) >= AlarmLevel.ALARM
    assert level(0.01 * y, ss) < AlarmLevel.ALARM


def test_after_a_long_outage_the_record_restarts_instead_of_the_sine_fit_fallback():
    """Issue 10, bad input: a sensor outage of 800 s in the middle of a steady swell.  The
    record restarts after the outage (provisional, as in the first minutes: a record of a
    few periods may still look like one line) instead of leaving the verdict to the 200-s
    window's sine-fit rule without a valid sea state until the old data has left the 1200-s
    record (OK "stable (multiplier 0.47)" for 300 s, where the sea state says WARN)."""
    src = IrregularHeave(hs_m=6.0, tp_s=14.8, gamma=7.0, seed=11)
    t = np.arange(0.0, 3000.0, 0.5)
    keep = ~((t > 1500.0) & (t < 2300.0))
    pipe = MonitorPipeline(PARAMS, config())
    out = pipe.run(t[keep], src.heave_m(t[keep]))
    sea, after = None, []
    for o in out:
        if isinstance(o, SeaState):
            sea = o
        elif isinstance(o, AlarmOutput) and o.stamp_s > 2300.0 and o.level != AlarmLevel.STALE:
            after.append((sea, o))
    assert len(after) > 50
    assert all(s.valid for s, _ in after), [(a.stamp_s, s.reason) for s, a in after if not s.valid]
    first = after[0][0]
    assert first.provisional and first.record_s < 200.0 and "restarted after a 8" in first.reason
    random = [(s, a) for s, a in after if s.basis_class != HeaveClass.HARMONIC]
    assert len(random) > 0.8 * len(after)
    assert all("-band sea" in a.reason for _, a in random)


def test_a_sensor_dropping_out_every_30_s_keeps_the_sea_state_and_its_verdict():
    """Issue 10, bad input: 4-s gaps every 30 s (87 % of the data) leave no gap-free Welch
    segment; the masked Welch estimate keeps the sea state valid and the verdict that of the
    gap-free record (before: invalid sea state, the sine-fit rule, OK where the sea is WARN)."""
    src = IrregularHeave(hs_m=6.0, tp_s=14.8, gamma=7.0, seed=11)
    t = np.arange(0.0, 2400.0, 0.5)
    results = {}
    for gap in (0.0, 4.0):
        keep = (t % 30.0) >= gap
        pipe = MonitorPipeline(PARAMS, config())
        out = pipe.run(t[keep], src.heave_m(t[keep]))
        seas = [o for o in out if isinstance(o, SeaState)]
        alarms = [o for o in out if isinstance(o, AlarmOutput)]
        full = [s for s in seas if s.valid and not s.provisional]
        results[gap] = (seas, alarms, full)
    seas, alarms, full = results[4.0]
    assert len(full) > 100 and all(s.valid for s in seas if s.stamp_s > 120.0)
    assert all(s.segments_skipped == 0 and s.segments >= 8 for s in full)
    _, clean_alarms, clean_full = results[0.0]
    hs = np.array([s.hs_m for s in full])
    hs_clean = np.array([s.hs_m for s in clean_full[-hs.size:]])
    assert np.all(abs(hs / hs_clean - 1.0) < 0.05)
    assert np.all([abs(a.tp_s / b.tp_s - 1.0) < 0.05 for a, b in zip(full, clean_full[-hs.size:])])
    late = [a.level for a in alarms if a.stamp_s > 1300.0]
    late_clean = [a.level for a in clean_alarms if a.stamp_s > 1300.0]
    assert changes(late) <= 1 and set(late) == set(late_clean)


# ---- local-buckling events without teeth (the extensible riser's riding waves) ---------------
def test_events_of_shallow_troughs_with_a_small_response_are_an_early_warning_not_an_alarm():
    """The shipped (extensible) riser in a 1.5 m heave sea at T_p 6.3 s: its random-heave map
    counts local-buckling events in ~1/3 of the realizations (short riding waves near the first
    axial resonance meet the per-wave criterion), with a 99 % max stress of ~20 MPa and troughs
    far above a_cr.  That read ALARM "local dynamic buckling possible" until 2026-12-24; it is
    WARN, saying why.  The same events with a large response, or with troughs beyond a_cr to
    be expected, stay ALARM."""
    params = replace(PARAMS, tension_model="extensible")
    pipe = MonitorPipeline(params, config(estimate_period_s=10.0))
    t = np.arange(0.0, 700.0, 0.5)
    src = IrregularHeave(hs_m=1.5, tp_s=6.3, gamma=1.0, seed=5, rao_natural_period_s=1.0,
                         rao_damping_ratio=0.7)
    out = pipe.run(t, src.heave_m(t))
    last = [o for o in out if isinstance(o, AlarmOutput)][-1]
    alarm = pipe.alarm
    r = alarm.stability.sea_response
    assert r.answered and r.p_buckling >= AlarmPolicy().alarm_probability
    assert r.stress_q99_pa < 0.25 * params.yield_stress_pa
    assert last.level == AlarmLevel.WARN and "early warning, not local buckling" in last.reason

    def level(**response):
        st = replace(alarm.stability, sea_response=replace(r, **response))
        return judge(alarm.policy, alarm.yield_stress_pa, last.stamp_s, alarm.estimate, st,
                     None, last_heave_s=last.stamp_s, sea_state=alarm.sea_state)
    assert level().level == AlarmLevel.WARN
    big = level(stress_q99_pa=0.3 * params.yield_stress_pa)
    assert big.level == AlarmLevel.ALARM and "local dynamic buckling possible" in big.reason
    deep = replace(alarm.sea_state, extremes=replace(alarm.sea_state.extremes,
                                                     probability_in_horizon=0.5))
    st = alarm.stability
    v = judge(alarm.policy, alarm.yield_stress_pa, last.stamp_s, alarm.estimate, st, None,
              last_heave_s=last.stamp_s, sea_state=deep)
    assert v.level == AlarmLevel.ALARM
