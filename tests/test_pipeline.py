"""The monitor chain as plain Python (riser_monitor.monitor.chain): paper example points -> regime and alarm.

Real physics in small configurations: a 22 x 21 Floquet map over the paper's range computed
here (N = default modes), the Airy critical set-down, a 100-segment simulator.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from riser_monitor.monitor.alarm_logic import AlarmOutput, AlarmPolicy
from riser_monitor.monitor.assessment import RiserStateSummary, StabilityResult
from riser_monitor.maps.store import MapMismatchError
from riser_monitor.monitor.heave import HeaveEstimate, HeaveEstimatorConfig
from riser_monitor.physics.model.params import RiserParams
from riser_monitor.physics.model.regime import AlarmLevel, Regime
from riser_monitor.monitor.synthetic import HarmonicHeave
from riser_monitor.monitor.chain import MonitorConfig, MonitorPipeline

PARAMS = RiserParams()


@pytest.fixture(scope="module")
def floquet_map():
    from riser_monitor.physics.linear.floquet import stability_map
    return stability_map(PARAMS, np.linspace(0.1, 2.2, 22), np.linspace(0.0, 5.0, 21),
                         progress=False)


@pytest.fixture(scope="module")
def critical():
    from riser_monitor.physics.linear.buckling import critical_set_down_m
    return critical_set_down_m(PARAMS)


def config(window_s=60.0, **kw):
    # a short window for speed: the monitor then judges only frequencies whose min_periods
    # periods fit in it (lowest_frequency_rad_s, refused otherwise)
    base = dict(estimator=HeaveEstimatorConfig(window_s=window_s), estimate_period_s=2.0,
                lowest_frequency_rad_s=13.0 / window_s,
                state_period_s=2.0, segments=100, lookahead="none", use_equilibrium_map=False,
                alarm=AlarmPolicy(rise_updates=2, fall_updates=2, fall_hold_s=2.0))
    base.update(kw)
    return MonitorConfig(**base)


def run(pipe, a, omega, duration_s, rate_hz=5.0, t0=0.0):
    src = HarmonicHeave(amplitude_m=a, frequency_rad_s=omega)
    t = t0 + np.arange(0.0, duration_s, 1.0 / rate_hz)
    return pipe.run(t, src.heave_m(t))


def last(outputs, kind):
    found = [o for o in outputs if isinstance(o, kind)]
    assert found, f"no {kind.__name__} produced"
    return found[-1]


@pytest.mark.parametrize("a, omega, window_s, regime, level", [
    (0.5, 1.0, 60.0, Regime.STABLE, AlarmLevel.OK),
    # paper section 4.2, Figs. 6-7: classical parametric resonance, low stress
    (3.0, 1.6, 60.0, Regime.PARAMETRIC_RESONANCE, AlarmLevel.WARN),
    # section 4.4, Fig. 10: super-critical local dynamic buckling
    (4.5, 1.5, 60.0, Regime.SUPERCRITICAL_LOCAL_BUCKLING, AlarmLevel.ALARM),
    # section 4.3, Figs. 8-9: sub-critical local dynamic buckling (two periods of 31 s in 80 s)
    (4.5, 0.2, 80.0, Regime.SUBCRITICAL_LOCAL_BUCKLING, AlarmLevel.ALARM),
])
def test_paper_points_give_their_regime_and_alarm_level(floquet_map, critical, a, omega,
                                                        window_s, regime, level):
    pipe = MonitorPipeline(PARAMS, config(window_s), floquet_map=floquet_map,
                           critical_set_down_m=critical)
    out = run(pipe, a, omega, window_s + 20.0)
    est = last(out, HeaveEstimate)
    assert est.valid
    assert est.amplitude_m == pytest.approx(a, rel=0.02)
    assert est.frequency_rad_s == pytest.approx(omega, rel=0.02)
    st = last(out, StabilityResult)
    assert st.regime == regime
    assert st.critical_set_down_m == pytest.approx(critical)
    assert st.static_margin_m == pytest.approx(critical - est.amplitude_m)
    alarm = last(out, AlarmOutput)
    assert alarm.level == level, alarm.reason
    assert alarm.regime == regime


def test_parametric_resonance_point_is_floquet_unstable_and_the_stable_point_is_not(floquet_map,
                                                                                      critical):
    pipe = MonitorPipeline(PARAMS, config(), floquet_map=floquet_map, critical_set_down_m=critical)
    st = last(run(pipe, 3.0, 1.6, 80.0), StabilityResult)
    assert not st.stable and st.max_multiplier > 1.0
    assert st.growth_rate_per_s == pytest.approx(math.log(st.max_multiplier) * 1.6 / (2 * math.pi),
                                                 rel=0.03)
    assert st.map_fingerprint == PARAMS.fingerprint() and st.tension_model == "inextensible"
    pipe = MonitorPipeline(PARAMS, config(), floquet_map=floquet_map, critical_set_down_m=critical)
    st = last(run(pipe, 0.5, 1.0, 80.0), StabilityResult)
    assert st.stable and st.max_multiplier < 1.0 and not st.outside_map


def test_simulator_is_driven_by_the_measured_heave(floquet_map, critical):
    pipe = MonitorPipeline(PARAMS, config(subtract_mean=False), floquet_map=floquet_map,
                           critical_set_down_m=critical)
    out = run(pipe, 1.0, 0.8, 60.0)
    states = [o for o in out if isinstance(o, RiserStateSummary)]
    assert len(states) >= 20
    # the drive is the measured heave through the heave-band low-pass (monitor/drive_filter.py),
    # computed here independently: scipy's lsim of the same Butterworth, linear input between
    # the samples (5 Hz)
    from scipy.signal import butter, lsim
    t = np.arange(0.0, 60.0, 0.2)
    _, want, _ = lsim(butter(4, MonitorConfig().drive_cutoff_rad_s, analog=True),
                      np.sin(0.8 * t), t, interp=True)
    for s in states:
        # model time runs with the data time, and the heave it saw is the measured sample,
        # band-limited: the same amplitude (|H| = 1 - 1e-5 at 0.8 rad/s), 0.33 s later
        assert s.simulated_time_s == pytest.approx(s.stamp_s, abs=1e-9)
        k = int(round(s.stamp_s / 0.2))
        assert s.heave_m == pytest.approx(1.0 * want[k], abs=1e-9)
        assert s.depth_m.size == 101 and s.depth_m[0] == 0.0 and s.depth_m[-1] == PARAMS.length_m
        assert s.max_bending_stress_pa >= np.max(np.abs(s.bending_stress_pa)) - 1e-6


def test_stopped_heave_turns_stale(floquet_map, critical):
    pipe = MonitorPipeline(PARAMS, config(), floquet_map=floquet_map, critical_set_down_m=critical)
    out = run(pipe, 0.5, 1.0, 80.0)
    assert last(out, AlarmOutput).level == AlarmLevel.OK
    t_end = 80.0
    alarm = last(pipe.tick(t_end + 2.0), AlarmOutput)
    assert alarm.level == AlarmLevel.OK                  # 2 s silence: still inside stale_after_s
    alarm = last(pipe.tick(t_end + 10.0), AlarmOutput)
    assert alarm.level == AlarmLevel.STALE and "no heave" in alarm.reason


def test_bad_samples_survive_the_chain_and_are_counted(floquet_map, critical):
    pipe = MonitorPipeline(PARAMS, config(), floquet_map=floquet_map, critical_set_down_m=critical)
    src = HarmonicHeave(amplitude_m=0.5, frequency_rad_s=1.0)
    t = np.arange(0.0, 80.0, 0.2)
    h = src.heave_m(t)
    h[::37] = np.nan                                     # 11 NaN samples
    h[45::40] = 40.0                                     # 9 spikes, one of them at index 205 ...
    t = t.copy()
    t[200:210] = t[199]                                  # ... which is among 10 duplicated stamps
    out = pipe.run(t, h)
    est = last(out, HeaveEstimate)
    by_reason = pipe.estimator.window.rejected_by_reason
    assert by_reason["nonfinite"] == 11
    assert by_reason["duplicate"] == 10
    assert by_reason["rate"] == 8                        # 40 m in 0.2 s: no platform moves so
    assert est.rejected_total == 29
    assert est.amplitude_m == pytest.approx(0.5, rel=1e-3)
    assert last(out, AlarmOutput).level == AlarmLevel.OK


def test_a_map_for_another_riser_is_refused(floquet_map, critical):
    other = PARAMS.replace(compensator_stiffness_n_m=2 * PARAMS.k_n_m)
    with pytest.raises(MapMismatchError, match="another riser"):
        MonitorPipeline(other, config(), floquet_map=floquet_map, critical_set_down_m=critical)


def test_pipeline_is_deterministic(floquet_map, critical):
    runs = []
    for _ in range(2):
        pipe = MonitorPipeline(PARAMS, config(), floquet_map=floquet_map,
                               critical_set_down_m=critical)
        out = run(pipe, 3.0, 1.6, 70.0)
        runs.append([(o.stamp_s, o.level, o.regime, o.reason) for o in out
                     if isinstance(o, AlarmOutput)])
    assert runs[0] == runs[1]


def test_forward_lookahead_predicts_stress(floquet_map, critical):
    cfg = config(lookahead="forward", lookahead_horizon_s=60.0, lookahead_period_s=30.0)
    pipe = MonitorPipeline(PARAMS, cfg, floquet_map=floquet_map, critical_set_down_m=critical)
    out = run(pipe, 0.5, 1.0, 80.0)
    s = last(out, RiserStateSummary)
    assert pipe.simulator.look.source == "forward_run"
    assert math.isfinite(s.predicted_max_bending_stress_pa) and s.predicted_max_bending_stress_pa > 0
    # the forward copy left the real-time model untouched (its data time is the newest state's)
    assert pipe.simulator.sim_data_time_s == pytest.approx(s.stamp_s, abs=1e-9)


def test_a_long_dropout_holds_the_model_still_instead_of_inventing_heave(floquet_map, critical):
    pipe = MonitorPipeline(PARAMS, config(max_bridge_s=10.0, subtract_mean=False),
                           floquet_map=floquet_map, critical_set_down_m=critical)
    src = HarmonicHeave(amplitude_m=0.5, frequency_rad_s=1.0)
    t = np.concatenate((np.arange(0.0, 30.0, 0.2), np.arange(90.0, 120.0, 0.2)))
    out = pipe.run(t, src.heave_m(t))
    s = last(out, RiserStateSummary)
    gap = 90.0 - t[t < 30.0][-1]
    # the model's clock skipped the 60 s dropout; it saw every sample before and after it
    assert s.simulated_time_s == pytest.approx(s.stamp_s - gap, abs=1e-9)
    # 30 s after the resumption (its 10 s ramp and the drive filter's transient are over) the
    # drive is the measured sine through the heave-band filter, in steady state: |H| and arg H
    # of the same Butterworth from scipy's freqs
    from scipy.signal import butter, freqs
    _, hw = freqs(*butter(4, MonitorConfig().drive_cutoff_rad_s, analog=True), worN=[1.0])
    want = 0.5 * abs(hw[0]) * math.sin(1.0 * s.stamp_s + float(np.angle(hw[0])))
    # within the straight-line interpolation of 5 Hz samples (a (Omega dt)^2 / 8 = 2.5e-3 m)
    assert s.heave_m == pytest.approx(want, abs=2.5e-3)


def test_build_up_scenario_raises_the_alarm_step_by_step(floquet_map, critical):
    from riser_monitor.monitor.synthetic import build_up_scenario
    pipe = MonitorPipeline(PARAMS, config(window_s=40.0), floquet_map=floquet_map,
                           critical_set_down_m=critical)
    src = build_up_scenario(hold_s=80.0, ramp_s=40.0, noise_std_m=0.05, seed=2)
    t = np.arange(0.0, 360.0, 0.2)
    out = pipe.run(t, src.sample(t))
    alarms = [o for o in out if isinstance(o, AlarmOutput)]
    at = {round(a.stamp_s): a for a in alarms}

    def level_near(t_s):
        return at[min(at, key=lambda k: abs(k - t_s))]

    assert level_near(78).level == AlarmLevel.OK                      # 0.5 m, 1.6 rad/s held
    assert level_near(198).level == AlarmLevel.WARN                   # 3.0 m, 1.6 rad/s held
    assert level_near(198).regime == Regime.PARAMETRIC_RESONANCE
    assert level_near(355).level == AlarmLevel.ALARM                  # 4.5 m, 1.5 rad/s held
    assert level_near(355).regime == Regime.SUPERCRITICAL_LOCAL_BUCKLING
    # the levels only rise along a building sea state (hysteresis: no flicker back)
    levels = [int(a.level) for a in alarms if a.level != AlarmLevel.STALE]
    assert levels == sorted(levels)


def test_the_pipeline_fits_once_per_estimate(floquet_map, critical):
    """issue 13: each decision once; the chain's estimator is its only fit."""
    pipe = MonitorPipeline(PARAMS, config(), floquet_map=floquet_map,
                           critical_set_down_m=critical)
    out = run(pipe, 3.0, 1.6, 80.0)
    n_est = sum(isinstance(o, HeaveEstimate) for o in out)
    assert n_est == pipe.estimator.fits > 30
    assert sum(isinstance(o, AlarmOutput) for o in out) == n_est   # one judgement per estimate
