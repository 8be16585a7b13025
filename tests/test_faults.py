"""Sensor faults (issue 17, docs/faults.md): never a false alarm, never a blind monitor.

Every row of the fault table is a test.  The correct verdict for the clean sea, a harmonic
heave of 3.0 m at 1.6 rad/s, is WARN (classical parametric resonance, paper section 4.2).
Through each fault the monitor either keeps that verdict or says STALE with the right reason,
returns to WARN within the documented time after the fault ends, and never says ALARM or
CRITICAL because of the fault.

Rows about the chain feed the pure chain (monitor/chain.py) on data time: the shipped
(extensible) tension model, a 22 x 21 Floquet map computed here, a 100-segment simulator
(one bad sample drives it to ALARM when it is not screened: the first test shows that the
rows can fail).  Rows about the ROS graph and start-up use real nodes on DDS (test_nodes.py
style) or a real process.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from riser_monitor.monitor.alarm_logic import AlarmOutput, AlarmPolicy
from riser_monitor.monitor.assessment import RiserStateSummary
from riser_monitor.monitor.chain import MonitorConfig, MonitorPipeline
from riser_monitor.monitor.heave import HeaveEstimate, HeaveEstimatorConfig, HeaveWindow, estimate_window
from riser_monitor.physics.model.params import RiserParams
from riser_monitor.physics.model.regime import AlarmLevel, Regime

PARAMS = RiserParams(tension_model="extensible")
A_M, OMEGA = 3.0, 1.6                      # the correct verdict: WARN, parametric resonance
RATE_HZ = 10.0
WINDOW_S = 100.0
PERIOD_S = 1.0                             # estimate / alarm update period (data time)
STALE_AFTER_S = 5.0
EXIT_UPDATES = 3
#: documented recovery after a fault that restarts the window (a level step): coverage
#: min_coverage * window (30 s here, 60 s shipped) plus the STALE exit updates, plus one period
RESTART_RECOVERY_S = 0.3 * WINDOW_S + (EXIT_UPDATES + 1) * PERIOD_S
#: documented recovery after an outage shorter than restart_gap_s: the STALE exit updates
RESUME_RECOVERY_S = (EXIT_UPDATES + 1) * PERIOD_S


@pytest.fixture(scope="module")
def floquet_map():
    from riser_monitor.physics.linear.floquet import stability_map
    return stability_map(PARAMS, np.linspace(0.1, 2.2, 22), np.linspace(0.0, 5.0, 21),
                         progress=False)


@pytest.fixture(scope="module")
def critical():
    from riser_monitor.physics.linear.buckling import critical_set_down_m
    return critical_set_down_m(PARAMS)


def pipeline(floquet_map, critical, **estimator):
    cfg = MonitorConfig(estimator=HeaveEstimatorConfig(window_s=WINDOW_S, **estimator),
                        lowest_frequency_rad_s=13.0 / WINDOW_S, estimate_period_s=PERIOD_S, state_period_s=PERIOD_S, segments=100,
                        lookahead="none", use_equilibrium_map=False,
                        alarm=AlarmPolicy(stale_after_s=STALE_AFTER_S,
                                          stale_exit_updates=EXIT_UPDATES))
    return MonitorPipeline(PARAMS, cfg, floquet_map=floquet_map, critical_set_down_m=critical)


def clean(t):
    return A_M * np.sin(OMEGA * t)


def feed(pipe, t, h, tick_until_s=None, arrival=None):
    """Push samples (stamps ``t``, arriving at ``arrival``, default the stamps); during silences
    of the arrivals longer than a period tick the chain once per period (as the nodes' timers
    do).  Returns (alarms, states)."""
    out = []
    arrival = t if arrival is None else arrival
    last = None
    for ti, hi, ai in zip(t, h, arrival):
        if last is not None and ai - last > 1.5 * PERIOD_S:
            for now in np.arange(last + PERIOD_S, ai, PERIOD_S):
                out.extend(pipe.tick(now))
        out.extend(pipe.push_heave(ti, hi))
        last = ai
    if tick_until_s is not None:
        for now in np.arange(last + PERIOD_S, tick_until_s, PERIOD_S):
            out.extend(pipe.tick(now))
    return ([o for o in out if isinstance(o, AlarmOutput)],
            [o for o in out if isinstance(o, RiserStateSummary)])


def first_warn_s(alarms):
    return next(a.stamp_s for a in alarms if a.level == AlarmLevel.WARN)


def assert_no_false_alarm(alarms):
    bad = [(round(a.stamp_s, 1), a.level.name, a.reason) for a in alarms
           if a.level in (AlarmLevel.ALARM, AlarmLevel.CRITICAL)]
    assert not bad, bad[:3]


def assert_correct_verdict(alarm):
    assert alarm.level == AlarmLevel.WARN and alarm.regime == Regime.PARAMETRIC_RESONANCE, \
        (alarm.level.name, alarm.regime_label, alarm.reason)


def transitions(alarms):
    out, prev = [], None
    for a in alarms:
        if a.level != prev:
            out.append((a.stamp_s, a.level, a.reason))
            prev = a.level
    return out


T = np.arange(0.05, 240.0, 1.0 / RATE_HZ)


@pytest.fixture(scope="module")
def clean_run(floquet_map, critical):
    alarms, states = feed(pipeline(floquet_map, critical), T, clean(T))
    return alarms, states


def test_clean_sea_gives_warn_parametric_resonance(clean_run):
    alarms, states = clean_run
    assert_no_false_alarm(alarms)
    assert_correct_verdict(alarms[-1])
    assert [lv for _, lv, _ in transitions(alarms)] == [AlarmLevel.STALE, AlarmLevel.WARN]


def test_one_unscreened_spike_would_raise_a_false_alarm(floquet_map, critical, clean_run):
    """The rows can fail: with the physical bounds and the Hampel test switched off (the old
    screen: the robust band of the whole window, ~19 m for this sea) a +10 m burst of half a
    second reaches the model and its bending stress says ALARM.  (One +10 m sample did so
    until the model's drive was low-passed to the heave band, 2026-12-24.)"""
    h = clean(T)
    i = int(np.argmin(np.abs(T - 150.0)))
    h[i:i + 5] += 10.0
    pipe = pipeline(floquet_map, critical, max_heave_rate_m_s=1e6, max_heave_accel_m_s2=1e6,
                    hampel_threshold=1e6)
    alarms, states = feed(pipe, T, h)
    assert max(a.level for a in alarms if a.level != AlarmLevel.STALE) >= AlarmLevel.ALARM
    clean_peak = max(s.max_bending_stress_pa for s in clean_run[1])
    assert max(s.max_bending_stress_pa for s in states) > 3.0 * clean_peak


@pytest.mark.parametrize("spikes", ["single_10m", "two_percent_5_and_10m"])
def test_spikes_never_reach_the_model(floquet_map, critical, clean_run, spikes):
    h = clean(T)
    if spikes == "single_10m":
        hit = np.array([np.argmin(np.abs(T - 150.0))])
        h[hit] += 10.0
    else:
        rng = np.random.default_rng(17)
        hit = np.flatnonzero((rng.random(T.size) < 0.02) & (T > 100.0) & (T < 200.0))
        h[hit] += rng.choice([5.0, 10.0], hit.size)
    pipe = pipeline(floquet_map, critical)
    alarms, states = feed(pipe, T, h)
    assert_no_false_alarm(alarms)
    assert_correct_verdict(alarms[-1])
    # the verdict held through the spikes (no STALE, no flicker), the model never saw them
    assert [lv for _, lv, _ in transitions(alarms)] == [AlarmLevel.STALE, AlarmLevel.WARN]
    clean_peak = max(s.max_bending_stress_pa for s in clean_run[1])
    assert max(s.max_bending_stress_pa for s in states) == pytest.approx(clean_peak, rel=0.02)
    by = pipe.estimator.window.rejected_by_reason
    assert by["rate"] + by["acceleration"] + by["spike"] == hit.size
    est = pipe.estimator.latest
    assert dict(est.rejected_by_reason) == {k: v for k, v in by.items() if v}


def test_bias_from_the_start_waits_for_the_mean_then_warns(floquet_map, critical, clean_run):
    pipe = pipeline(floquet_map, critical)
    alarms, states = feed(pipe, T, clean(T) + 20.0)
    assert_no_false_alarm(alarms)
    assert_correct_verdict(alarms[-1])
    assert first_warn_s(alarms) == pytest.approx(first_warn_s(clean_run[0]), abs=PERIOD_S)
    # the model waited for the mean: it was never driven by the 20 m offset
    assert pipe.simulator.waited_samples > 0
    assert max(abs(s.heave_m) for s in states) < A_M + 0.1
    assert pipe.estimator.latest.mean_m == pytest.approx(20.0, abs=0.05)


def test_bias_step_mid_run_is_stale_with_its_reason_then_warns_again(floquet_map, critical):
    step_s = 150.0
    pipe = pipeline(floquet_map, critical)
    alarms, states = feed(pipe, T, clean(T) + np.where(T >= step_s, 20.0, 0.0))
    assert_no_false_alarm(alarms)
    tr = transitions(alarms)
    assert [lv for _, lv, _ in tr] == [AlarmLevel.STALE, AlarmLevel.WARN, AlarmLevel.STALE,
                                       AlarmLevel.WARN]
    t_stale, _, why = tr[2]
    assert step_s <= t_stale <= step_s + 2 * PERIOD_S
    assert "stepped +20" in why and "bias step" in why
    assert tr[3][0] - step_s <= RESTART_RECOVERY_S
    assert_correct_verdict(alarms[-1])
    assert max(abs(s.heave_m) for s in states) < A_M + 0.1


@pytest.mark.parametrize("outage_s, recovery_s, holds", [
    (15.0, RESUME_RECOVERY_S, 0),     # < restart_gap_s and max_bridge_s: bridged, window kept
    (60.0, RESTART_RECOVERY_S, 1),    # > both: the model is held, the window restarts
])
def test_outage_is_one_stale_episode_and_the_resumption_is_no_load(floquet_map, critical,
                                                                  clean_run, outage_s,
                                                                  recovery_s, holds):
    end_s = 120.0 + outage_s
    gap = (T > 120.0) & (T < end_s)
    pipe = pipeline(floquet_map, critical)
    alarms, states = feed(pipe, T[~gap], clean(T[~gap]))
    assert_no_false_alarm(alarms)
    tr = transitions(alarms)
    assert [lv for _, lv, _ in tr] == [AlarmLevel.STALE, AlarmLevel.WARN, AlarmLevel.STALE,
                                       AlarmLevel.WARN]
    last_s = T[T <= 120.0][-1]
    assert STALE_AFTER_S < tr[2][0] - last_s <= STALE_AFTER_S + PERIOD_S
    assert "no heave for" in tr[2][2]
    # an outage longer than restart_gap_s restarts the window (a fit across a long hole is
    # not trustworthy): the verdict returns once the new window is valid
    assert tr[3][0] - end_s <= recovery_s
    assert_correct_verdict(alarms[-1])
    # a long outage: the model was held, then ramped; either way the resumption is no load
    assert pipe.simulator.holds == holds
    clean_peak = max(s.max_bending_stress_pa for s in clean_run[1])
    assert max(s.max_bending_stress_pa for s in states) < 1.2 * clean_peak


def test_a_sensor_that_stops_is_stale_from_the_documented_time_without_flicker(floquet_map,
                                                                                critical):
    t = T[T < 150.0]
    pipe = pipeline(floquet_map, critical)
    alarms, _ = feed(pipe, t, clean(t), tick_until_s=400.0)
    tr = transitions(alarms)
    assert [lv for _, lv, _ in tr] == [AlarmLevel.STALE, AlarmLevel.WARN, AlarmLevel.STALE]
    t_stale, _, why = tr[2]
    assert STALE_AFTER_S < t_stale - t[-1] <= STALE_AFTER_S + PERIOD_S
    # the reason measures the silence from the last accepted sample, on the same clock
    late = alarms[-1]
    assert f"no heave for {late.stamp_s - t[-1]:.1f} s" in late.reason


def test_one_far_future_stamp_is_an_outlier_not_the_new_clock(floquet_map, critical):
    t = T.copy()
    t[np.argmin(np.abs(T - 150.0))] += 86400.0
    pipe = pipeline(floquet_map, critical)
    alarms, _ = feed(pipe, t, clean(T), arrival=T)
    assert [lv for _, lv, _ in transitions(alarms)] == [AlarmLevel.STALE, AlarmLevel.WARN]
    assert pipe.estimator.window.rejected_by_reason["stamp_outlier"] == 1
    assert_correct_verdict(alarms[-1])


def test_all_stamps_zero_is_stale_and_the_reason_names_the_stamps(floquet_map, critical):
    pipe = pipeline(floquet_map, critical)
    out = []
    for k in range(200):
        out.extend(pipe.push_heave(0.0, clean(0.1 * k)))
        if k % 10 == 9:
            out.extend(pipe.tick(0.1 * k))
    alarms = [o for o in out if isinstance(o, AlarmOutput)]
    assert alarms and all(a.level == AlarmLevel.STALE for a in alarms)
    assert "stamped zero" in alarms[-1].reason and "sensor clock not set" in alarms[-1].reason
    assert pipe.estimator.window.rejected_by_reason["bad_stamp"] == 199


def test_a_persistent_clock_jump_is_accepted_after_consistent_samples():
    cfg = HeaveEstimatorConfig(window_s=WINDOW_S)
    w = HeaveWindow(cfg)
    t = np.arange(0.05, 60.0, 0.1)
    for ti in t:
        w.push(ti, clean(ti))
    # the sensor clock jumps back 30 s and stays there: held, then accepted after 5 samples
    back = t[-1] + 0.1 - 30.0 + np.arange(0.0, 3.0, 0.1)
    accepted = [w.push(ti, clean(ti + 30.0)) for ti in back]
    assert all(a == [] for a in accepted[:cfg.clock_jump_samples - 1])
    assert len(accepted[cfg.clock_jump_samples - 1]) == cfg.clock_jump_samples
    assert w.epoch == 1 and "clock jumped back" in w.discontinuities[-1][1]
    assert w.newest_stamp_s == pytest.approx(back[-1])
    # and forward: a +1000 s jump that persists restarts the window on the new clock
    ahead = back[-1] + 1000.0 + np.arange(0.1, 1.0, 0.1)
    for ti in ahead:
        w.push(ti, 0.0)
    assert w.epoch == 2 and w.newest_stamp_s == pytest.approx(ahead[-1])
    assert w.rejected_by_reason["out_of_order"] == 0 and w.rejected_by_reason["stamp_outlier"] == 0


def test_a_sensor_restarted_with_its_clock_an_hour_back_is_judged_again_after_a_window_restart(
        floquet_map, critical):
    """A sensor that restarts with its clock set back an hour: the window restarts on the new
    clock (epoch + 1) and the chain judges again within the restart recovery.  The estimate
    schedule of the old clock held every estimate until the new clock caught up with it, and
    the estimator node's data clock (DataClock) kept the old clock's newest stamp: blind for an
    hour (seen live, 2026-12-24)."""
    from riser_monitor.monitor.chain import DataClock
    pipe = pipeline(floquet_map, critical)
    t0 = 1.7e9 + np.arange(0.05, 150.0, 0.1)                     # a UTC clock (no bad stamps)
    alarms, _ = feed(pipe, t0, clean(t0))
    assert_correct_verdict(alarms[-1])
    t1 = t0[-1] + 0.1 - 3600.0 + np.arange(0.0, 120.0, 0.1)      # the new, earlier clock
    after, _ = feed(pipe, t1, clean(t1))
    assert_no_false_alarm(after)
    assert pipe.estimator.window.epoch == 1
    assert after and after[-1].stamp_s == pytest.approx(t1[-1], abs=PERIOD_S + 0.1)
    assert first_warn_s(after) - t1[0] <= RESTART_RECOVERY_S + 1.0
    assert_correct_verdict(after[-1])
    # the node's data clock follows the restarted window back, and only then
    clock = DataClock()
    clock.saw(t0[-1], 10.0, epoch=0)
    clock.saw(t0[-300], 10.5, epoch=0)               # an old stamp of the same window: ignored
    assert clock.now_s(11.0) == pytest.approx(t0[-1] + 1.0)
    clock.saw(t1[0], 12.0, epoch=1)                  # the restart on the earlier clock
    assert clock.now_s(13.0) == pytest.approx(t1[0] + 1.0)


def test_rejections_and_age_are_reported_in_the_estimate():
    w = HeaveWindow(HeaveEstimatorConfig(window_s=WINDOW_S))
    for ti in np.arange(0.05, 80.0, 0.1):
        w.push(ti, clean(ti))
    w.push(80.05, math.nan)
    w.push(80.1, clean(80.1) + 10.0)
    w.push(80.15, clean(80.15))
    est = w.estimate(now_s=90.15)
    assert isinstance(est, HeaveEstimate)
    assert dict(est.rejected_by_reason) == {"nonfinite": 1, "rate": 1}
    assert est.age_s == pytest.approx(10.0)


def test_heave_at_1000_hz_is_thinned_counted_and_still_warns(floquet_map, critical):
    """Motion reference units send 100-1000 Hz: the chain thins to max_input_rate_hz (25 Hz)
    before screening, counts what it thinned and what the stamps say was lost, and judges as
    at 10 Hz."""
    t = np.arange(0.0005, 60.0, 0.001)
    keep = np.ones(t.size, bool)
    keep[30000:30100] = False                      # 100 samples lost in transport
    pipe = pipeline(floquet_map, critical)
    alarms, _ = feed(pipe, t[keep], clean(t[keep]))
    assert_no_false_alarm(alarms)
    assert_correct_verdict(alarms[-1])
    d = pipe.estimator.decimator
    assert d.received == keep.sum()
    assert d.lost == 100
    est = pipe.estimator.latest
    counts = dict(est.rejected_by_reason)
    # 39 of every 40 received samples thinned (1 kept per 40 ms bin; counted up to its stamp)
    assert counts["lost"] == 100
    assert counts["decimated"] == pytest.approx(0.975 * (est.stamp_s / 0.001 - 100), rel=0.01)
    assert est.sample_rate_hz == pytest.approx(25.0, rel=0.05)


def test_one_far_future_stamp_does_not_switch_the_high_rate_thinning_off():
    """A single +1 day stamp in a 100 Hz stream: thinning goes on, nothing counted as lost; a
    persistent clock jump back by 30 s is followed after a few samples."""
    from riser_monitor.monitor.screening import Decimator
    d = Decimator(25.0)
    t = np.arange(0.0, 20.0, 0.01)
    passed = [d.push(float(x), 0.0) for x in t[:1000]]
    d.push(10.0 + 86400.0, 0.0)                     # the bad stamp
    passed += [d.push(float(x), 0.0) for x in t[1000:]]
    assert d.lost == 0
    after = np.array(passed[1000:])
    assert 0.18 < after.mean() <= 0.26          # 1 of 4-5 (25 of 100 Hz) still; without: all
    back = np.arange(-10.0, 0.0, 0.01)              # the clock jumped back 30 s and stays there
    kept = np.array([d.push(float(x), 0.0) for x in back])
    assert 0.18 < kept[Decimator.JUMP_CONFIRM + 10:].mean() <= 0.26
    assert d.lost == 0


def test_a_burst_at_1000_hz_then_10_hz_again_is_not_counted_as_lost_samples():
    """After 20 s at 1000 Hz the stream returns to 10 Hz: a new nominal spacing, not 99 samples
    lost per 0.1 s (the count climbed ~990 per second for ever, live 2026-12-24); a real loss at
    the new rate is still counted."""
    from riser_monitor.monitor.screening import Decimator
    d = Decimator(25.0)
    for x in np.arange(0.0, 60.0, 0.1):
        d.push(float(x), 0.0)
    for x in 60.0 + np.arange(0.0, 20.0, 0.001):
        d.push(float(x), 0.0)
    slow = 80.0 + np.arange(0.0, 60.0, 0.1)
    for x in np.delete(slow, range(300, 303)):     # 3 samples lost in transport
        d.push(float(x), 0.0)
    assert d.lost == 3


def test_diagnostics_of_the_heave_input_count_what_the_screen_rejected_by_reason():
    from riser_monitor.monitor.health import input_health
    from riser_monitor.monitor.records import HeaveEstimate
    est = HeaveEstimate(stamp_s=100.0, amplitude_m=0.5, frequency_rad_s=1.6, period_s=3.93,
                        mean_m=0.0, phase_rad=0.0, significant_amplitude_m=0.7,
                        peak_frequency_rad_s=1.6, window_s=200.0, sample_count=2000,
                        rejected_count=7, rejected_total=9, sample_rate_hz=10.0, gap_s=0.1,
                        coverage=1.0, harmonic_fraction=0.98, quality=0.98, valid=True,
                        rejected_by_reason=(("rate", 7), ("stamp", 2)))
    h = input_health(received=2009, silent_s=0.1, stale_after_s=5.0, estimate=est,
                     topic="/platform/heave")
    values = dict(h.values)
    assert h.level == 0 and values["rejected_total"] == "9" and values["rejected_in_window"] == "7"
    assert values["rejected_rate"] == "7" and values["rejected_stamp"] == "2"


def test_the_simulator_follows_one_suites_screened_samples_when_a_second_monitor_publishes_too():
    """heave/screened carries a second monitor's copy of the same sensor; at another window epoch
    (either suite saw a step, a jump or an outage) the interleaved copies held the riser model
    at every sample, frozen for as long as both ran (live, 2026-12-24).  The simulator node's
    ScreenedFollower keeps one stream, and still follows its own suite's restarts."""
    from riser_monitor.monitor.screening import ScreenedFollower
    t = 1.7e9 + np.arange(600) * 0.1
    f = ScreenedFollower()
    taken = []
    for k, tk in enumerate(t):                    # this suite at epoch 1, the other at epoch 0
        for epoch in ((1, 0) if k % 3 else (0, 1)):   # arrival order varies
            if f.take(tk, epoch, wall_s=k * 0.1):
                taken.append((tk, epoch))
    first = taken[0][1]
    assert [e for _, e in taken] == [first] * len(t) and [s for s, _ in taken] == list(t)
    # this suite's own restart (its old epoch stops): followed after 2 s of wall time (live,
    # 10 Hz: 20 samples) or 50 samples (a fast replay, 1 ms of wall time per sample)
    for wall_per_sample, adopted_at in ((0.1, 320), (0.001, 349)):
        for shift in (0.0, -3600.0):              # stamps going on, or a clock an hour back
            f = ScreenedFollower()
            stamps = np.concatenate([t[:300], t[300:] + shift])
            got = [f.take(tk, 0 if k < 300 else 1, wall_s=k * wall_per_sample)
                   for k, tk in enumerate(stamps)]
            assert all(got[:300]) and not any(got[300:adopted_at]) and all(got[adopted_at:])
    # both suites at one epoch: each sample once
    f = ScreenedFollower()
    assert [f.take(tk, 0, 0.0) for tk in np.repeat(t[:50], 2)] == [True, False] * 50


# ---- a frozen sensor (its driver resends the last value) ------------------------------------
def test_a_frozen_sensor_is_stale_with_its_reason_never_an_alarm_then_warns_again(floquet_map,
                                                                                 critical):
    """The sensor repeats its last value from 120 s to 180 s, then recovers.  Its first
    ``stuck_after_s`` are heave still; then it is an outage whose reason names the frozen
    value.  Before the screen knew a frozen sensor, the window judged the half-flat record: a
    fading amplitude, then, its sine fit explaining too little, a "narrow-band sea" of the
    sine's H_s (8.3 m), which made ALARM "local dynamic buckling possible" at 164 s here (and
    at ~400 s in the shipped configuration)."""
    frozen = (T >= 120.0) & (T < 180.0)
    h = clean(T)
    h[frozen] = clean(T[frozen][0])
    pipe = pipeline(floquet_map, critical)
    alarms, _ = feed(pipe, T, h)
    assert_no_false_alarm(alarms)
    tr = transitions(alarms)
    assert [lv for _, lv, _ in tr] == [AlarmLevel.STALE, AlarmLevel.WARN, AlarmLevel.STALE,
                                       AlarmLevel.WARN]
    cfg = HeaveEstimatorConfig()
    t_stale, _, why = tr[2]
    assert t_stale - 120.0 <= cfg.stuck_after_s + STALE_AFTER_S + PERIOD_S
    assert "heave stuck at" in why and "sensor frozen" in why
    assert f"{clean(T[frozen][0]):.3f} m" in why
    # 60 s frozen > restart_gap_s: the window restarts when it recovers
    assert tr[3][0] - 180.0 <= RESTART_RECOVERY_S
    assert_correct_verdict(alarms[-1])
    assert pipe.estimator.window.rejected_by_reason["stuck"] > 0


@pytest.mark.parametrize("a, omega, step_m", [(0.5, 0.1, 0.01), (3.0, 1.6, 0.001),
                                              (0.02, 0.5, 0.01), (0.05, 0.1, 0.01),
                                              (0.15, 0.1, 0.01)])
def test_a_quantized_sensor_on_a_real_sea_is_never_taken_for_a_frozen_one(a, omega, step_m):
    """A sensor that reports in steps of 1 cm or 1 mm repeats values near the crests (a 0.5 m
    swell at 0.1 rad/s: ~4 s at 1 cm), never for ``stuck_after_s`` (20 s), and the estimate
    is the sine's, also for a 2 cm sea in 1 cm steps."""
    w = HeaveWindow(HeaveEstimatorConfig())
    t = np.arange(0.0, 600.0, 0.1)
    for ti, hi in zip(t, step_m * np.round(a * np.sin(omega * t) / step_m)):
        w.push(ti, hi)
    assert w.rejected_by_reason["stuck"] == 0
    est = w.estimate()
    assert est.valid, est.reason
    assert est.amplitude_m == pytest.approx(a, rel=0.05, abs=step_m / 2)
    assert est.frequency_rad_s == pytest.approx(omega, rel=0.02)



def test_a_sensor_sending_only_nonsense_is_stale_and_the_reason_says_what_it_sent():
    """NaN and heave in millimetres (beyond 50 m): nothing is accepted, and the estimate says
    what came instead of heave."""
    w = HeaveWindow(HeaveEstimatorConfig())
    for k in range(300):
        w.push(0.1 * k, math.sin(0.16 * k))
    for k in range(300, 330):
        w.push(0.1 * k, math.nan if k % 2 else 1000.0 * (1.5 + math.sin(0.16 * k)))
    est = w.estimate(now_s=33.0)
    assert "sensor: 15 samples NaN/inf; 15 samples beyond +-50 m (units?)" in est.reason
    assert est.age_s == pytest.approx(33.0 - 29.9)


# ---- the model's drive: sensor noise and dropouts are not heave (shipped configuration) ------
def shipped_pipeline():
    """The chain as ``./riser run`` builds it: the riser of config/monitor.yaml (extensible
    tension model), its shipped maps, the simulator at the shipped settings."""
    import dataclasses as dc
    from riser_monitor.monitor.chain import load_equilibrium, load_floquet
    params = dc.replace(RiserParams(), tension_model="extensible")
    return MonitorPipeline(params, MonitorConfig(), floquet_map=load_floquet(params)[0],
                           equilibrium_map=load_equilibrium(params)[0])


def drive(pipe, t, h):
    alarms, states = [], []
    for ti, hi in zip(t, h):
        for o in pipe.push_heave(float(ti), float(hi)):
            if isinstance(o, AlarmOutput):
                alarms.append(o)
            elif isinstance(o, RiserStateSummary):
                states.append(o)
    return alarms, states


def test_sensor_noise_on_a_calm_sea_does_not_drive_the_model_to_a_false_warning():
    """0.5 m at 1.0 rad/s (OK) read with 0.3 m of white noise at 10 Hz.  Fed to the model as
    heave, the noise excited the riser's high modes: a fatigue WARN ("damage rate 2.3/year")
    from 190 s on (2026-12-24).  The drive is low-passed to the heave band now."""
    t = np.arange(0.0, 400.0, 0.1)
    h = 0.5 * np.sin(1.0 * t) + np.random.default_rng(11).normal(0.0, 0.3, t.size)
    alarms, states = drive(shipped_pipeline(), t, h)
    judged = [a for a in alarms if a.level != AlarmLevel.STALE]
    assert judged and all(a.level == AlarmLevel.OK for a in judged), \
        [(round(a.stamp_s), a.level.name, a.reason[:80]) for a in judged if a.level != AlarmLevel.OK][:3]


@pytest.mark.parametrize("missing_s", [1.0, 2.0])
def test_dropouts_every_ten_seconds_are_bridged_by_the_sine_not_by_straight_lines(missing_s):
    """3 m at 1.6 rad/s (WARN) with ``missing_s`` of every 10 s missing.  Straight lines over
    a quarter to half a period put corners into the drive: CRITICAL at 107 s / 143 s (421 /
    1050 MPa) on the shipped riser until 2026-12-24.  In a harmonic sea the gaps are bridged
    by the estimator's sine fit: WARN throughout, the stress of the clean run."""
    t = np.arange(0.0, 400.0, 0.1)
    keep = (t % 10.0) < 10.0 - missing_s - 1e-9
    pipe = shipped_pipeline()
    alarms, states = drive(pipe, t[keep], 3.0 * np.sin(1.6 * t[keep]))
    _, clean_states = drive(shipped_pipeline(), t, 3.0 * np.sin(1.6 * t))
    assert_no_false_alarm(alarms)
    assert alarms[-1].level == AlarmLevel.WARN
    peak = max(s.max_bending_stress_pa for s in states if s.stamp_s > 60.0)
    clean_peak = max(s.max_bending_stress_pa for s in clean_states if s.stamp_s > 60.0)
    assert peak < 1.25 * clean_peak, (peak / 1e6, clean_peak / 1e6)
    assert pipe.simulator.bridged > 0


@pytest.mark.parametrize("a, omega", [(0.15, 0.12), (0.05, 0.2)])
def test_a_quantized_sensor_on_a_small_slow_sea_is_never_stale_once_judged(a, omega):
    """1 cm steps on a small, slow swell hold each value for seconds at the crests: still heave
    (dropping repeats as "no new value", tried on 2026-12-24, made these STALE: "sample rate
    0.4 Hz too low", "no heave for 5.1 s")."""
    from riser_monitor.monitor.chain import load_floquet
    params = RiserParams()
    pipe = MonitorPipeline(params, MonitorConfig(simulate=False),
                           floquet_map=load_floquet(params)[0])
    t = np.arange(0.0, 500.0, 0.1)
    alarms, _ = drive(pipe, t, 0.01 * np.round(a * np.sin(omega * t) / 0.01))
    judged = [k for k, x in enumerate(alarms) if x.level != AlarmLevel.STALE]
    assert judged, alarms[-1].reason
    assert all(x.level == AlarmLevel.OK for x in alarms[judged[0]:]), \
        [(round(x.stamp_s), x.level.name, x.reason[:80]) for x in alarms[judged[0]:]
         if x.level != AlarmLevel.OK][:3]


def test_the_sine_fit_bridges_no_dropout_it_does_not_meet():
    """3 m with 2 s of every 10 s missing; at 200 s the sea turns (phase-continuously) from 1.6
    to 1.4 rad/s, and the 200 s window's fit lags it by ~100 s.  A bridge through the old fit
    had to absorb metres of mismatch at its ends and drove the model to 1080 MPa (review of
    2026-12-24); the fit bridges only where it meets both ends, else a straight line."""
    t = np.arange(0.0, 450.0, 0.1)
    t = t[(t % 10.0) < 8.0 - 1e-9]
    phase = np.where(t < 200.0, 1.6 * t, 1.6 * 200.0 + 1.4 * (t - 200.0))
    pipe = shipped_pipeline()
    _, states = drive(pipe, t, 3.0 * np.sin(phase))
    peak = max(s.max_bending_stress_pa for s in states if s.stamp_s > 200.0)
    assert peak < 100e6, peak / 1e6           # the clean run: 23 MPa
    assert pipe.simulator.bridged > 0         # before the change the fit bridged


def test_a_record_that_is_a_straight_line_is_flat_not_a_sine():
    """Pure drift, no heave: after detrending only rounding is left (~1e-16 m), which the fit
    turned into a 'valid' sine at a random frequency (review of 2026-12-24)."""
    cfg = HeaveEstimatorConfig()
    t = np.arange(0.0, cfg.window_s, 0.1)
    for slope, offset in ((0.01, 0.5), (-0.003, 0.0), (0.05, -2.0)):
        est = estimate_window(t, offset + slope * t, cfg)
        assert not est.valid and "flat record" in est.reason


def test_nan_placeholders_between_good_samples_do_not_make_a_good_sensor_stale(floquet_map,
                                                                              critical):
    """A 1 Hz sensor inside a 10 Hz stream whose driver fills the nine samples between with NaN:
    judged as the clean 1 Hz stream (quality 0.10 and STALE for ever until 2026-12-24: the NaN
    counted as wrong heave)."""
    h = clean(T)
    h[np.arange(T.size) % 10 != 0] = np.nan
    alarms, _ = feed(pipeline(floquet_map, critical), T, h)
    assert_no_false_alarm(alarms)
    assert [lv for _, lv, _ in transitions(alarms)] == [AlarmLevel.STALE, AlarmLevel.WARN]
    assert_correct_verdict(alarms[-1])
