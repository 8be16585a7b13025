"""Fatigue of the simulated riser (issue 15): hot-spot stress from samples the simulator's
kernel records into the stage's buffers, counted in the monitor chain (one compiled pass that
agrees with the readable numpy path), published as a FatigueSummary, judged by the alarm
policy."""
from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from riser_monitor.monitor.alarm_logic import AlarmPolicy, judge
from riser_monitor.monitor.chain import MonitorConfig, SimulatorStage
from riser_monitor.monitor.fatigue import FatigueConfig, FatigueCounter, FatigueSummary
from riser_monitor.physics.model.params import RiserParams
from riser_monitor.physics.nonlinear.fdm import ProbeRecorder, RiserSimulator

INEXT = RiserParams()
EXT = RiserParams(tension_model="extensible")


def drive(stage: SimulatorStage, a_m: float, omega: float, t0: float, t1: float, rate_hz=10.0):
    """Feed harmonic heave in 1 s chunks as the pipeline does; returns the fatigue summaries."""
    out = []
    t = np.arange(t0, t1, 1.0 / rate_hz)
    for k in range(0, t.size, int(rate_hz)):
        tb = t[k:k + int(rate_hz)]
        stage.add_samples(list(zip(tb, a_m * np.sin(omega * tb))))
        stage.advance()
        f = stage.pop_fatigue()
        if f is not None:
            out.append(f)
    return out


def test_observer_hook_leaves_the_simulation_unchanged():
    a = RiserSimulator(EXT, segments=100)
    b = RiserSimulator(EXT, segments=100)
    seen = []

    def heave(t):
        return 2.0 * np.sin(1.6 * np.asarray(t))

    for _ in range(5):
        a.advance(1.0, heave)
        b.advance(1.0, heave, observer=lambda s: seen.append(s.time_s), observe_every_s=0.1)
    np.testing.assert_allclose(b.deflection_m, a.deflection_m, rtol=0, atol=1e-12)
    np.testing.assert_allclose(b.axial_state, a.axial_state, rtol=1e-12, atol=1e-9)
    assert b.time_s == a.time_s
    assert len(seen) >= 50 and np.all(np.diff(seen) > 0)
    assert np.max(np.diff(seen)) <= 0.1 + a.dt_s


def test_kernel_recorder_leaves_the_simulation_unchanged_and_records_what_advance_recorded_does():
    a = RiserSimulator(EXT, segments=100)
    b = RiserSimulator(EXT, segments=100)
    nodes = np.array([3, 4, 5, 50, 99])
    rec = ProbeRecorder(nodes, 0.1, b.disc.n_axial_states, capacity=2)   # grows on the way
    ref_w, ref_t = [], []

    def heave(t):
        return 2.0 * np.sin(1.6 * np.asarray(t))

    for _ in range(5):
        r = a.advance_recorded(1.0, heave, nodes * a.disc.dz_m, record_every_s=0.1)
        ref_w.append(r["deflection_m"])
        ref_t.append(r["time_s"])
        b.advance(1.0, heave, recorder=rec)
    assert np.array_equal(b.deflection_m, a.deflection_m) and b.time_s == a.time_s
    # the same instants within the first chunk; across chunks the recorder keeps its step
    # count (evenly spaced), advance_recorded restarts it per call
    k = ref_t[0].size
    np.testing.assert_array_equal(rec.w[:k], ref_w[0])
    np.testing.assert_allclose(rec.t[:k], ref_t[0], rtol=0, atol=1e-9)
    steps = np.diff(rec.t[:rec.rows])
    assert rec.rows >= 5 * k and np.ptp(steps) < 1e-9 and abs(steps[0] - 0.1) <= a.dt_s / 2
    with pytest.raises(ValueError, match="recorder cannot be combined"):
        b.advance(1.0, heave, recorder=rec, observer=lambda s: None)


@pytest.mark.parametrize("params", [INEXT, EXT], ids=["inextensible", "extensible"])
def test_compiled_count_forms_and_counts_the_stresses_of_the_numpy_reference(params):
    """The stage forms the hot-spot stresses and counts them in one compiled pass; the readable
    numpy form of the stresses fed through the counter's general path gives the same
    newest stresses, cycles, damage and histograms."""
    cfg = MonitorConfig(segments=100, stations=21, lookahead="none", subtract_mean=False,
                        fatigue=FatigueConfig(count_period_s=1e9, mean_stress="dnv_base_material"))
    st = SimulatorStage(params, cfg)
    f = st.fatigue
    ref = FatigueCounter(f.config, identity={"x": 1}, depths_m=f.depth_m,
                         hotspots=2 * f.n_stations, thickness_m=f.counter.thickness_m,
                         store_path=":memory:")
    rec = f.recorder
    f._next_count_s = math.inf             # the test flushes: no count of the stage's own
    for k in range(4):                     # four counts of 20 s of recorded samples
        drive(st, 3.0, 1.6, 20.0 * k, 20.0 * (k + 1))
        rows = rec.rows
        stress = f.stress_from_record(rec.w[:rows], rec.x[:rows], rec.h[:rows])
        ref.push_block(rec.t[:rows].copy(), stress)
        ref.count()
        f.flush_record()
        np.testing.assert_allclose(f.counter.rainflow.last_values, stress[-1], rtol=1e-12, atol=1e-3)
    assert ref.cycles.sum() > 100 and np.array_equal(f.counter.cycles, ref.cycles)
    np.testing.assert_array_equal(f.counter.histograms, ref.histograms)
    np.testing.assert_allclose(f.counter.damage, ref.damage, rtol=1e-9)
    np.testing.assert_allclose(f.counter.total_damage(), ref.total_damage(), rtol=1e-9)


@pytest.mark.parametrize("params", [INEXT, EXT], ids=["inextensible", "extensible"])
def test_hot_spot_stress_is_tension_over_area_plus_and_minus_eq_21_bending(params):
    cfg = MonitorConfig(segments=100, stations=21, lookahead="none", subtract_mean=False,
                        fatigue=FatigueConfig(scf=1.2))
    st = SimulatorStage(params, cfg)
    drive(st, 3.0, 1.6, 0.0, 30.0)
    sim, f = st.sim, st.fatigue
    idx = st.station_index
    hs = f.hot_spot_stress_pa(sim)
    n = idx.size
    axial = 1.2 * sim.effective_tension_n[idx] / params.steel_area_m2
    bend = 1.2 * sim.bending_stress_pa[idx]
    np.testing.assert_allclose(hs[:n], axial + bend, rtol=1e-12, atol=1e-3)
    np.testing.assert_allclose(hs[n:], axial - bend, rtol=1e-12, atol=1e-3)


def test_chain_counts_damage_that_grows_like_the_stress_range_to_the_slope():
    """Heave -> T_d = k h (inextensible, a stable point): the axial range 2 k a / A dominates;
    doubling a on the m = 5 slope multiplies the damage rate by ~2^5 = 32."""
    rates = {}
    for a in (0.5, 1.0):
        # a rate window of ~32 cycles: one half cycle in or out of it is 1.6 % of the rate (the
        # drive filter's 0.33 s delay moved a 100 s window's rate by 7 %)
        cfg = MonitorConfig(segments=100, stations=11, lookahead="none", subtract_mean=False,
                            fatigue=FatigueConfig(rate_window_s=200.0, count_period_s=5.0))
        st = SimulatorStage(INEXT, cfg)
        out = drive(st, a, 1.0, 0.0, 220.0)
        assert out and isinstance(out[-1], FatigueSummary)
        last = out[-1]
        assert last.max_damage > 0 and math.isfinite(last.max_damage_rate_per_year)
        assert last.damage.shape == last.depth_m.shape == (11,)
        rates[a] = last.max_damage_rate_per_year
        # independent estimate: cycles x 1 / N(2 k a / A) with the D-cp m = 5 slope.  The damage
        # so far is that of the closed cycles: 220 s / T = 35.0 periods, the last one open and
        # the first from rest (measured 33.7 cycles' worth)
        rng_mpa = 2 * INEXT.k_n_m * a / INEXT.steel_area_m2 / 1e6
        per_cycle = 1.0 / 10 ** (15.606 - 5 * math.log10(rng_mpa))
        assert 33.0 < last.max_damage / per_cycle < 35.0
        # the rate over the window counts whole closed cycles inside it (one of ~32 is 3 %;
        # the drive filter's 0.33 s delay moves which): within 15 % of cycles per year / N
        per_year = 365.25 * 86400 * 1.0 / (2 * math.pi)
        assert last.max_damage_rate_per_year == pytest.approx(per_year * per_cycle, rel=0.15)
    assert rates[1.0] / rates[0.5] == pytest.approx(32.0, rel=0.1)


def test_fatigue_rate_above_the_policy_threshold_warns():
    from riser_monitor.monitor.assessment import StabilityResult
    from riser_monitor.monitor.heave import HeaveEstimate
    from riser_monitor.physics.model.regime import AlarmLevel, Regime
    est = HeaveEstimate(stamp_s=10.0, amplitude_m=1.0, frequency_rad_s=1.0, period_s=6.28,
                        mean_m=0.0, phase_rad=0.0, significant_amplitude_m=1.0,
                        peak_frequency_rad_s=1.0, window_s=60.0, sample_count=600,
                        rejected_count=0, rejected_total=0, sample_rate_hz=10.0, gap_s=0.0,
                        coverage=1.0, harmonic_fraction=1.0, quality=1.0, valid=True)
    st = StabilityResult(stamp_s=10.0, amplitude_m=1.0, frequency_rad_s=1.0, max_multiplier=0.5,
                         growth_rate_per_s=-0.1, stable=True, amplitude_margin_m=2.0,
                         critical_set_down_m=3.2, static_margin_m=2.2, regime=Regime.STABLE,
                         map_name="m", map_fingerprint="f", tension_model="inextensible",
                         outside_map=False)
    fat = FatigueSummary(stamp_s=10.0, sn_curve="D-cp", stress_concentration_factor=1.0,
                         design_fatigue_factor=10.0, depth_m=np.array([0.0, 2000.0]),
                         damage=np.array([1e-3, 2e-3]), damage_rate_per_year=np.array([0.1, 2.0]),
                         worst_station=1, worst_depth_m=2000.0, max_damage=2e-3,
                         max_damage_rate_per_year=2.0, remaining_life_years=0.05,
                         counted_time_s=600.0, store_path=":memory:")
    policy = AlarmPolicy()
    ok = judge(policy, 3.8e8, 10.0, est, st, None, 1e6, 10.0)
    assert ok.level == AlarmLevel.OK
    v = judge(policy, 3.8e8, 10.0, est, st, None, 1e6, 10.0, fatigue=fat)
    assert v.level == AlarmLevel.WARN and "fatigue damage rate 2/year" in v.reason
    calm = dataclasses.replace(fat, max_damage_rate_per_year=0.5)
    assert judge(policy, 3.8e8, 10.0, est, st, None, 1e6, 10.0, fatigue=calm).level == AlarmLevel.OK
    early = dataclasses.replace(fat, max_damage_rate_per_year=math.nan)
    assert judge(policy, 3.8e8, 10.0, est, st, None, 1e6, 10.0, fatigue=early).level == AlarmLevel.OK


def test_pipeline_restart_resumes_the_damage_and_skips_replayed_heave(tmp_path):
    from riser_monitor.monitor.chain import MonitorPipeline
    from riser_monitor.physics.linear.floquet import stability_map
    grid = stability_map(INEXT, np.linspace(0.5, 2.0, 4), np.linspace(0.0, 2.0, 3), n_modes=6,
                         progress=False)
    from riser_monitor.monitor.heave import HeaveEstimatorConfig
    cfg = MonitorConfig(segments=100, stations=11, lookahead="none", use_equilibrium_map=False,
                        estimator=HeaveEstimatorConfig(window_s=20.0), lowest_frequency_rad_s=0.65,
                        fatigue=FatigueConfig(store_path=str(tmp_path), count_period_s=5.0))

    def run(t0, t1):
        pipe = MonitorPipeline(INEXT, cfg, floquet_map=grid, critical_set_down_m=3.2)
        t = np.arange(t0, t1, 0.1)
        out = pipe.run(t, 1.0 * np.sin(1.0 * t))
        pipe.close()                             # counts what is buffered, commits
        final = pipe.simulator.fatigue.summary()
        return [o for o in out if isinstance(o, FatigueSummary)], final

    _, first = run(0.0, 60.0)
    assert first.max_damage > 0
    again, final = run(0.0, 60.0)                # the same heave replayed: nothing new
    assert again and all(f.max_damage == first.max_damage for f in again)
    assert final.max_damage == first.max_damage and final.counted_time_s == first.counted_time_s
    _, more = run(60.0, 120.0)                   # new data: counted on
    assert more.max_damage > 1.5 * first.max_damage
    # counted on once the new pipeline's simulator runs (after its first valid heave estimate)
    assert first.counted_time_s + 40.0 < more.counted_time_s <= first.counted_time_s + 60.1
    assert more.store_path.startswith(str(tmp_path))


@pytest.mark.parametrize("segments, stations", [(300, 8), (450, 101)])
def test_a_file_store_opens_and_reopens_where_the_station_depths_are_not_whole_metres(
        tmp_path, segments, stations):
    """Depths such as 285.714 m (S = 300, 8 stations) or 17.778 m (S = 450): the store's identity
    holds them rounded to 1 um, and the store must compare with what it wrote itself."""
    cfg = MonitorConfig(segments=segments, stations=stations,
                        fatigue=FatigueConfig(store_path=str(tmp_path)))
    stage = SimulatorStage(INEXT, cfg, fatigue_store_name="odd")
    depths = stage.depth_m.copy()
    assert np.any(np.abs(depths - np.round(depths)) > 1e-3)
    stage.fatigue.close()
    again = SimulatorStage(INEXT, cfg, fatigue_store_name="odd")     # the same store, reopened
    assert np.array_equal(again.depth_m, depths)
    again.fatigue.close()
