"""Alarm policy and hysteresis (monitor/alarm_logic.py) and the stability assessment rules."""
from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from riser_monitor.monitor.alarm_logic import AlarmLogic, AlarmPolicy, judge
from riser_monitor.monitor.assessment import (RiserStateSummary, StabilityResult,
                                              amplitude_margin_m, regime_from_floquet)
from riser_monitor.maps.store import GridMap
from riser_monitor.monitor.heave import HeaveEstimate, invalid_estimate
from riser_monitor.physics.model.params import RiserParams
from riser_monitor.physics.model.regime import AlarmLevel, Regime

SIGMA_Y = 3.8e8


def estimate(stamp, a=1.0, om=1.0, quality=1.0, valid=True):
    return HeaveEstimate(stamp_s=stamp, amplitude_m=a, frequency_rad_s=om, period_s=2 * math.pi / om,
                         mean_m=0.0, phase_rad=0.0, significant_amplitude_m=math.sqrt(2) * a,
                         peak_frequency_rad_s=om, window_s=100.0, sample_count=1000, rejected_count=0,
                         rejected_total=0, sample_rate_hz=10.0, gap_s=0.1, coverage=1.0,
                         harmonic_fraction=1.0, quality=quality, valid=valid)


def stability(stamp, regime=Regime.STABLE, mult=0.99, a=1.0, om=1.0, crit=3.1, margin=1.0,
              outside=False):
    return StabilityResult(stamp_s=stamp, amplitude_m=a, frequency_rad_s=om, max_multiplier=mult,
                           growth_rate_per_s=math.log(mult) * om / (2 * math.pi), stable=mult <= 1.0,
                           amplitude_margin_m=margin, critical_set_down_m=crit,
                           static_margin_m=crit - a, regime=regime, outside_map=outside)


def state(stamp, stress=1e6, predicted=math.nan, regime=Regime.UNKNOWN, slope2=0.01,
          sticky=False):
    z = np.zeros(3)
    return RiserStateSummary(stamp_s=stamp, simulated_time_s=stamp, heave_m=0.0, depth_m=z,
                             deflection_m=z, bending_stress_pa=z, max_bending_stress_pa=stress,
                             max_slope_squared=slope2, validity_exceeded=sticky or slope2 > 0.2,
                             validity_limit=0.2, predicted_max_bending_stress_pa=predicted,
                             predicted_regime=regime)


P = AlarmPolicy()


def level(est=None, st=None, sta=None, now=10.0, sim_stress=math.nan):
    return judge(P, SIGMA_Y, now, est, st, sta, sim_stress).level


def test_policy_levels():
    e = estimate(10.0)
    assert level() == AlarmLevel.STALE
    assert level(e, stability(10.0)) == AlarmLevel.OK
    # classical parametric resonance: unstable, low stress (paper section 5) -> WARN
    assert level(e, stability(10.0, Regime.PARAMETRIC_RESONANCE, 1.05)) == AlarmLevel.WARN
    # approaching a boundary while stable -> WARN
    assert level(e, stability(10.0, margin=0.1)) == AlarmLevel.WARN
    # local dynamic buckling predicted -> ALARM
    for r in (Regime.SUBCRITICAL_LOCAL_BUCKLING, Regime.SUPERCRITICAL_LOCAL_BUCKLING):
        assert level(e, stability(10.0, r, 1.5, a=4.5)) == AlarmLevel.ALARM
    # utilization > 0.5 -> ALARM, >= 1 -> CRITICAL
    assert level(e, stability(10.0), state(10.0, predicted=0.6 * SIGMA_Y)) == AlarmLevel.ALARM
    assert level(e, stability(10.0), state(10.0), sim_stress=1.0 * SIGMA_Y) == AlarmLevel.CRITICAL
    assert level(e, stability(10.0, Regime.STATIC_BUCKLING, a=4.0)) == AlarmLevel.CRITICAL
    assert level(e, stability(10.0), state(10.0, slope2=0.3)) == AlarmLevel.CRITICAL
    # an excursion in the past (sticky message flag) does not latch the alarm
    assert level(e, stability(10.0), state(10.0, slope2=0.01, sticky=True)) == AlarmLevel.OK
    # the regime is decided once, by the stability stage: a state's look-ahead regime is not
    # reconciled with it a second time (issue 13); the stage's map look-ahead stress counts
    sta = state(10.0, regime=Regime.SUPERCRITICAL_LOCAL_BUCKLING)
    assert level(e, stability(10.0, Regime.PARAMETRIC_RESONANCE, 1.1), sta) == AlarmLevel.WARN
    assert level(e, stability(10.0, Regime.SUPERCRITICAL_LOCAL_BUCKLING, 1.1), sta) == AlarmLevel.ALARM
    st_map = dataclasses.replace(stability(10.0), predicted_max_bending_stress_pa=0.6 * SIGMA_Y)
    assert level(e, st_map, state(10.0)) == AlarmLevel.ALARM
    # bad input -> STALE
    assert level(estimate(10.0, quality=0.1), stability(10.0)) == AlarmLevel.STALE
    assert level(invalid_estimate(10.0, 100.0, 0, "x"), stability(10.0)) == AlarmLevel.STALE
    assert level(estimate(1.0), stability(1.0), now=10.0) == AlarmLevel.STALE


def test_hysteresis_rises_after_n_updates_and_falls_slower():
    pol = AlarmPolicy(rise_updates=2, rise_hold_s=0.0, fall_updates=3, fall_hold_s=5.0)
    logic = AlarmLogic(pol, SIGMA_Y)
    seq = []
    for t in range(0, 30):
        bad = 5 <= t < 12 or t == 20        # one isolated bad update at t = 20
        logic.on_estimate(estimate(float(t)))
        logic.on_stability(stability(float(t), Regime.SUPERCRITICAL_LOCAL_BUCKLING if bad else
                                     Regime.STABLE, 1.5 if bad else 0.9, a=4.5 if bad else 1.0))
        seq.append(logic.update(float(t)).level)
    assert seq[0] == AlarmLevel.OK                       # leaving STALE: immediate
    assert seq[5] == AlarmLevel.OK and seq[6] == AlarmLevel.ALARM   # 2 updates to rise
    # falls only after 3 updates AND 5 s of OK: raw OK from t = 12, output OK at t = 17
    assert all(s == AlarmLevel.ALARM for s in seq[6:17]) and seq[17] == AlarmLevel.OK
    assert seq[20] == AlarmLevel.OK                      # one bad update does not flicker
    assert seq[21] == AlarmLevel.OK


def test_rise_goes_to_the_lowest_level_held_during_the_run():
    pol = AlarmPolicy(rise_updates=2, fall_updates=1, fall_hold_s=0.0)
    logic = AlarmLogic(pol, SIGMA_Y)
    logic.on_estimate(estimate(0.0))
    logic.on_stability(stability(0.0))
    assert logic.update(0.0).level == AlarmLevel.OK
    logic.on_estimate(estimate(1.0))
    logic.on_stability(stability(1.0, Regime.SUPERCRITICAL_LOCAL_BUCKLING, 1.5, a=4.5))
    assert logic.update(1.0).level == AlarmLevel.OK
    logic.on_estimate(estimate(2.0))
    logic.on_stability(stability(2.0, Regime.PARAMETRIC_RESONANCE, 1.1))
    out = logic.update(2.0)
    assert out.level == AlarmLevel.WARN and out.raw_level == AlarmLevel.WARN


def test_stopped_heave_turns_stale_and_recovers_after_fresh_updates():
    logic = AlarmLogic(AlarmPolicy(stale_after_s=3.0, stale_exit_updates=3), SIGMA_Y)
    logic.on_estimate(estimate(0.0))
    logic.on_stability(stability(0.0))
    assert logic.update(0.0).level == AlarmLevel.OK
    assert logic.update(2.0).level == AlarmLevel.OK
    out = logic.update(4.0)
    assert out.level == AlarmLevel.STALE and "no heave for 4.0 s" in out.reason
    # a late update with the old stamp does not make the heave look fresh (no flicker)
    assert logic.update(0.0).level == AlarmLevel.STALE
    levels = []
    for t in (5.0, 6.0, 7.0):
        logic.on_estimate(estimate(t))
        logic.on_stability(stability(t))
        levels.append(logic.update(t).level)
    assert levels == [AlarmLevel.STALE, AlarmLevel.STALE, AlarmLevel.OK]


def test_a_silent_stability_stage_is_stale_not_its_last_verdict_repeated():
    """Valid estimates keep coming, the stability node has stopped: after stale_after_s of them
    the verdict is STALE (not the last OK forever); the simulated stress still raises CRITICAL."""
    logic = AlarmLogic(AlarmPolicy(stale_after_s=3.0, stale_exit_updates=3), SIGMA_Y)
    logic.on_estimate(estimate(0.0))
    logic.on_stability(stability(0.0))
    assert logic.update(0.0).level == AlarmLevel.OK
    logic.on_estimate(estimate(1.0))             # one unanswered estimate: normally in flight
    assert logic.update(1.0).level == AlarmLevel.OK
    for t in (2.0, 3.0):
        logic.on_estimate(estimate(t))
        assert logic.update(t).level == AlarmLevel.OK
    logic.on_estimate(estimate(4.0))
    out = logic.update(4.0)
    assert out.level == AlarmLevel.STALE and "the stability stage is silent" in out.reason
    logic.on_state(state(4.0, stress=1.2 * SIGMA_Y))
    for t in (5.0, 6.0, 7.0):                    # out of STALE after stale_exit_updates updates
        logic.on_estimate(estimate(t))
        out = logic.update(t)
    assert out.level == AlarmLevel.CRITICAL and "no stability assessment for 7.0 s" in out.reason


def test_simulated_stress_is_remembered_for_the_stress_memory_only():
    logic = AlarmLogic(AlarmPolicy(stress_memory_s=10.0, rise_updates=1, fall_updates=1,
                                   fall_hold_s=0.0), SIGMA_Y)
    logic.on_state(state(0.0, stress=0.7 * SIGMA_Y))
    for t in (1.0, 5.0, 11.0):
        logic.on_state(state(t, stress=1e6))
    assert logic.simulated_stress_pa() == 1e6


def test_regime_rule_follows_the_paper():
    assert regime_from_floquet(True, 0.5, 1.0, 0.1) == Regime.STABLE
    assert regime_from_floquet(False, 0.5, 1.6, 0.1) == Regime.PARAMETRIC_RESONANCE
    # local buckling needs static instability at max set-down (paper section 6)
    assert regime_from_floquet(False, -1.4, 0.2, 0.1) == Regime.SUBCRITICAL_LOCAL_BUCKLING
    assert regime_from_floquet(False, -1.4, 1.5, 0.1) == Regime.SUPERCRITICAL_LOCAL_BUCKLING
    # Floquet-stable beyond the static set-down: pulses that do not feed each other (section 4.3)
    assert regime_from_floquet(True, -1.4, 0.2, 0.1) == Regime.SUBCRITICAL_LOCAL_BUCKLING
    assert regime_from_floquet(True, -1.4, 1.5, 0.1) == Regime.SUBCRITICAL_LOCAL_BUCKLING
    # quasi-static heave below the map's frequencies
    assert regime_from_floquet(True, -1.0, 0.05, 0.1) == Regime.STATIC_BUCKLING
    assert regime_from_floquet(True, math.nan, 1.0, 0.1) == Regime.UNKNOWN


def test_amplitude_margin_is_the_distance_to_the_nearest_unit_multiplier_crossing():
    om = np.array([1.0, 2.0])
    am = np.linspace(0.0, 5.0, 11)
    mult = np.tile(0.9 + 0.05 * am, (2, 1))     # |mu| = 1 at a = 2.0 m
    grid = GridMap(kind="floquet", omega_rad_s=om, amplitude_m=am,
                   variables={"max_multiplier": mult}, params=RiserParams())
    assert amplitude_margin_m(grid, 1.5, 1.2) == pytest.approx(0.8)
    assert amplitude_margin_m(grid, 1.5, 3.0) == pytest.approx(1.0)
    flat = GridMap(kind="floquet", omega_rad_s=om, amplitude_m=am,
                   variables={"max_multiplier": np.full((2, 11), 0.5)}, params=RiserParams())
    assert math.isnan(amplitude_margin_m(flat, 1.5, 1.0))


def test_a_second_monitor_filling_its_window_does_not_blind_this_one():
    """Another suite in the namespace (graph notes) starts: its invalid estimates interleave with
    this suite's valid ones; the verdict stays judged (it went STALE for a window fill)."""
    logic = AlarmLogic(AlarmPolicy(stale_after_s=3.0, stale_exit_updates=3), SIGMA_Y)
    for t in (0.0, 1.0, 2.0):
        logic.on_estimate(estimate(t))
        logic.on_stability(stability(t))
        assert logic.update(t).level == AlarmLevel.OK
    logic.notes = ("ANOTHER MONITOR in this namespace: ...",)
    for t in (3.0, 4.0, 5.0, 6.0):
        logic.on_estimate(estimate(t - 0.5, valid=False))      # the other suite's
        assert logic.update(t - 0.5).level == AlarmLevel.OK
        logic.on_estimate(estimate(t))
        logic.on_stability(stability(t))
        assert logic.update(t).level == AlarmLevel.OK
    logic.notes = ()                                            # alone again: invalid counts
    logic.on_estimate(estimate(7.0, valid=False))
    assert logic.update(7.0).level == AlarmLevel.STALE
