"""Dynamic equilibrium of the example cases of paper section 4 (A1 = 13.5e3, k = L W_a / a_c)."""
from __future__ import annotations

import numpy as np
import pytest

from riser_monitor.physics.nonlinear.equilibrium import dynamic_equilibrium, dominant_frequency
from riser_monitor.physics.model.params import RiserParams
from riser_monitor.physics.model.regime import Regime

P = RiserParams()


@pytest.fixture(scope="module")
def cases():
    return {key: dynamic_equilibrium(P, om, a, segments=400)
            for key, (om, a) in {"pr": (1.6, 3.0), "sub": (0.2, 4.5), "super": (1.5, 4.5)}.items()}


def test_sixth_mode_parametric_resonance_responds_at_half_the_heave_frequency(cases):
    """Figs. 6-7: a = 3 m, Omega = 1.6 rad/s (about twice the sixth natural frequency)."""
    r = cases["pr"]
    assert r.regime is Regime.PARAMETRIC_RESONANCE
    assert r.settled and not r.decayed and r.simulated_s < 3000
    assert r.dominant_frequency_rad_s == pytest.approx(0.8, rel=0.03)
    assert r.dominant_mode == 6 and r.modal_content[5] > 0.8
    # amplitude grows with depth (tension falls), Fig. 7
    assert r.max_deflection_depth_m > 0.5 * P.length_m
    assert r.stress_utilization < 0.1          # "insignificant bending stress" (section 5)
    assert not r.validity_exceeded


def test_subcritical_local_buckling_sends_distinct_pulses_and_exceeds_yield(cases):
    """Figs. 8-9, 11 left: a = 4.5 m, Omega = 0.2 rad/s."""
    r = cases["sub"]
    assert r.regime is Regime.SUBCRITICAL_LOCAL_BUCKLING
    assert r.bottom_tension_min_n < 0 and r.statically_unstable_at_set_down
    assert r.silent_fraction_09 > 0.5           # near-zero deflection between pulses at 0.9 L
    assert r.max_deflection_depth_m > 0.95 * P.length_m   # buckling at the sea bed
    assert r.stress_utilization > 1.0           # beyond the yield stress 3.8e8 Pa
    # resolved (fourth-order operator; issue 12), the pulses reach the small-rotation limit
    # (dw/dz)^2 = 0.2 of section 4.1: 0.19-0.21 in successive windows at S = 400 and 800
    # (second order: 0.05-0.08 at S = 400, 0.17-0.20 at S = 1600); docs/physics-nonlinear.md s. 9
    assert 0.15 < r.max_slope_squared_equilibrium < 0.3


def test_supercritical_local_buckling_never_returns_to_rest_and_stresses_far_more(cases):
    """Figs. 10, 11 right: a = 4.5 m, Omega = 1.5 rad/s."""
    r = cases["super"]
    assert r.regime is Regime.SUPERCRITICAL_LOCAL_BUCKLING
    assert r.silent_fraction_09 < 0.05
    assert r.compression_zone_work_share > 0.5   # energy enters where the riser is compressed
    assert r.max_bending_stress_pa > 10 * cases["pr"].max_bending_stress_pa
    assert r.settled


def test_straight_riser_below_the_tongues_returns_to_rest():
    r = dynamic_equilibrium(P, 1.0, 1.0, segments=200)
    assert r.regime is Regime.STABLE and r.decayed and r.settled
    assert r.max_deflection_m < 1e-4
    assert np.isnan(r.dominant_frequency_rad_s)


def test_heave_below_the_static_buckling_set_down_cannot_buckle_locally():
    """a = 3.0 m brings the bed tension to ~0 but not below the buckling load (a_c = 3.214 m)."""
    from riser_monitor.physics.nonlinear.classify import buckling_check
    assert not buckling_check(P, 1.6, 3.0).statically_unstable_at_set_down
    assert buckling_check(P, 1.6, 3.3).statically_unstable_at_set_down


def test_static_buckling_set_down_agrees_with_the_airy_solution():
    """Frozen finite-difference operator vs physics.buckling (eq. 19, Airy functions): 0.1 %."""
    from scipy.optimize import brentq
    from riser_monitor.physics.linear.buckling import critical_set_down_m
    from riser_monitor.physics.nonlinear.classify import buckling_check
    a_fd = brentq(lambda a: buckling_check(P, 1.0, a, 400).lowest_eigenvalue_set_down_per_s2, 3.0, 3.5,
                  xtol=1e-5)
    assert a_fd == pytest.approx(critical_set_down_m(P, "airy"), rel=1e-3)


@pytest.mark.parametrize("omega, amp", [(1.6, 3.0), (1.5, 4.5)])
def test_equilibrium_is_converged_in_segments(omega, amp):
    """S = 200, 400, 800: max deflection within 1 % (400 vs 800) and 3 % (200 vs 800),
    max stress within 3 % (400 vs 800).  (The sub-critical pulse needs S >= 800: see docs.)"""
    res = {S: dynamic_equilibrium(P, omega, amp, segments=S) for S in (200, 400, 800)}
    w = {S: r.max_deflection_m for S, r in res.items()}
    s = {S: r.max_bending_stress_pa for S, r in res.items()}
    assert abs(w[400] / w[800] - 1) < 0.01
    assert abs(w[200] / w[800] - 1) < 0.03
    assert abs(s[400] / s[800] - 1) < 0.03
    assert len({r.regime for r in res.values()}) == 1


def test_dominant_frequency_of_a_pure_tone():
    t = np.arange(0, 200, 0.05)
    assert dominant_frequency(t, np.sin(0.8 * t) + 0.2 * np.sin(2.4 * t)) == pytest.approx(0.8, abs=0.005)


def test_bad_input_is_refused():
    with pytest.raises(ValueError, match="omega_rad_s"):
        dynamic_equilibrium(P, 0.0, 1.0)
    with pytest.raises(ValueError, match="amplitude_m"):
        dynamic_equilibrium(P, 1.0, -1.0)
    with pytest.raises(ValueError, match="window"):
        dynamic_equilibrium(P, 1.0, 1.0, max_duration_s=10.0)


# ---- settling detection (issue 12): never stop on a transient -----------------------------
# References: long direct runs (>= 5 growth times, 6000 s) of RiserSimulator at S = 200 (the
# default fourth-order scheme), max over the last 3 windows; reproduce with bench/verify_settling.py
# (docs/physics-nonlinear.md section 6).  The second-order scheme's long runs: 0.093281, 0.097601,
# 0.107284 m.
LONG_RUN_LIMIT_CYCLES_S200 = [
    # (A1, Omega [rad/s], a [m], max |w| [m] of the long run)
    (6750.0, 1.3722, 1.04, 0.093292),    # 5th tongue, |mu| = 1.020 (growth time 231 s)
    (13500.0, 1.6473, 1.57, 0.097739),   # 6th tongue, |mu| = 1.020 (196 s)
    (27000.0, 1.9227, 2.33, 0.106504),   # 7th tongue, |mu| = 1.021 (160 s)
]


def test_undamped_first_tongue_reaches_the_long_run_limit_cycle_not_the_transient():
    """Issue 12: A1 = 0, a = 1 m, first tongue, S = 200.  The envelope decays from the
    initial 20 m, turns near 736 s (where the old block test stopped at 0.24 m) and grows to
    the limit cycle; the reported equilibrium must equal a direct 6000 s run within 2 %."""
    from riser_monitor.physics.nonlinear.equilibrium import window_length_s
    from riser_monitor.physics.nonlinear.fdm import RiserSimulator
    p = P.replace(a1=0.0)
    om, a = 0.2732, 1.0
    r = dynamic_equilibrium(p, om, a, segments=200)
    sim = RiserSimulator(p, 200)
    win, _ = window_length_s(om)
    peaks = []
    while sim.time_s < 6000.0:
        sim.reset_peaks()
        sim.advance(win, lambda t: a * np.sin(om * t))
        peaks.append(sim.peak_deflection_m)
    ref = max(peaks[-3:])
    assert ref == pytest.approx(0.4555, rel=0.005)       # the independent figure 0.456 m
    assert r.settled and r.max_deflection_m == pytest.approx(ref, rel=0.02)
    assert r.simulated_s > 1500.0                         # the turn of the envelope is not an equilibrium
    assert r.slow_time_s == pytest.approx(182.0, rel=0.02)  # 1 / (ln|mu| Omega / 2 pi), |mu| = 1.135


@pytest.mark.parametrize("a1, omega, amp, ref", LONG_RUN_LIMIT_CYCLES_S200)
def test_lightly_damped_tongues_settle_on_the_long_run_limit_cycle(a1, omega, amp, ref):
    """Near the tongue boundaries (|mu| ~ 1.02, growth times 160-230 s) of the three Fig. 2
    dampings: the equilibrium equals the long direct run within 2 %."""
    r = dynamic_equilibrium(P.replace(a1=a1), omega, amp, segments=200)
    assert r.settled and not r.decayed
    assert r.max_deflection_m == pytest.approx(ref, rel=0.02)
    assert r.settling_span_s >= 2.0 * r.slow_time_s


def test_envelope_block_test_rejects_turns_and_drifts_and_accepts_a_scattered_stationary_train():
    from riser_monitor.physics.nonlinear.equilibrium import envelope_settled
    t = np.arange(40.0)
    turn = 0.3 + 0.2 * ((t - 20.0) / 20.0) ** 2            # decay, then growth again
    drift = 0.3 * (1.0 + 0.002 * t)                        # 0.2 % per window
    flat = np.full(40, 0.3)
    rng = np.random.default_rng(1)
    train = 4.0 * (1.0 + 0.3 * rng.standard_normal(40))    # sub-critical pulse train scatter
    kw = dict(window_s=60.0, span_s=1800.0, rtol=0.01)     # 3 blocks of 10 windows
    assert not envelope_settled(turn, **kw)[0]
    assert not envelope_settled(drift, **kw)[0]
    assert envelope_settled(flat, **kw)[0]
    assert envelope_settled(train, **kw)[0]
    assert not envelope_settled(flat[:30], **kw)[0]        # span not yet covered (first window excluded)


def test_noise_allowance_needs_four_windows_per_block_and_no_trend():
    """Issue 12: with 2 windows per block an irregular, still decaying train passed the block
    test.  The statistical allowance now needs >= 4 windows per block and no significant trend."""
    from riser_monitor.physics.nonlinear.equilibrium import MIN_NOISE_WINDOWS, envelope_settled
    rng = np.random.default_rng(0)
    t = np.arange(40.0)
    # 10 % scatter; the decay (e-folding 25 windows) passed the old rule at 12 of these 33 lengths
    decaying = 0.05 * np.exp(-t / 25.0) * (1.0 + 0.1 * rng.standard_normal(40))
    stationary = 0.05 * (1.0 + 0.1 * rng.standard_normal(40))
    kw = dict(window_s=60.0, span_s=300.0, rtol=0.01)      # the span alone asks for 2 per block
    assert MIN_NOISE_WINDOWS >= 4
    for n in range(8, 41):
        assert not envelope_settled(decaying[:n], **kw)[0], n
    assert not envelope_settled(stationary[:3 * MIN_NOISE_WINDOWS], **kw)[0]   # 12 + 1 needed
    assert envelope_settled(stationary, **kw)[0]


def test_extensible_decaying_pulse_train_is_not_taken_for_a_settled_one():
    """Issue 12: extensible riser, A1 = 13.5e3, (0.6 rad/s, 4.25 m).  With the noise allowance
    on 2 windows per block the irregular, still decaying train "settled" at 440 s as a 0.048 m
    sub-critical train; with >= 4 windows per block and the trend test it decays to rest
    (stable, < 1e-3 m after ~3000 s, as the pre-issue-12 shipped map had it)."""
    r = dynamic_equilibrium(P.replace(tension_model="extensible"), 0.6, 4.25, segments=400, scheme="verlet")
    assert r.regime is Regime.STABLE
    assert r.decayed and r.simulated_s > 2000.0 and r.max_deflection_m < 1e-3


def test_extensible_train_that_lasts_with_the_fourth_order_operator_is_reported_at_its_long_run_level():
    """The same point with the default fourth-order operator (issue 12) does not decay: 250-s window
    maxima 0.1774 m (S = 400) and 0.1778 m (S = 800), unchanged to 4 digits from 1000 s to 6000 s;
    the second-order operator at S = 400 (test above) is what decayed.  The detector reports the
    train within 2 % of a 6000-s direct run."""
    from riser_monitor.physics.nonlinear.fdm import RiserSimulator
    pe = P.replace(tension_model="extensible")
    r = dynamic_equilibrium(pe, 0.6, 4.25, segments=400)
    assert r.regime is Regime.SUBCRITICAL_LOCAL_BUCKLING
    assert r.settled and not r.decayed
    sim = RiserSimulator(pe, 400)
    h = lambda t: 4.25 * np.sin(0.6 * t)  # noqa: E731
    sim.advance(5000.0, h)
    sim.reset_peaks()
    sim.advance(1000.0, h)
    assert r.max_deflection_m == pytest.approx(sim.peak_deflection_m, rel=0.02)


def _period_two_scatter(n, rel):
    """1 + rel (-1)^k: the most irregular envelope (it turns at every window), mean 1."""
    return 1.0 + rel * (-1.0) ** np.arange(float(n))


def _block_statistics(peaks, per_block, blocks=3):
    """(spread of the block means / the largest, pooled within-block relative std s_w), computed
    here from the definition (docs/physics-nonlinear.md section 6)."""
    tail = np.asarray(peaks[-per_block * blocks:], dtype=float).reshape(blocks, per_block)
    means = tail.mean(axis=1)
    s_w = np.sqrt(np.mean(tail.var(axis=1, ddof=1))) / means.max()
    return (means.max() - means.min()) / means.max(), s_w


def test_a_drift_hidden_in_scatter_is_not_settled_although_the_block_means_agree():
    """Section 6: an irregular envelope gets the noise allowance only with no significant linear
    trend.  10 % period-2 scatter on a drift of 0.43 % per window (13 % over the span of 3 blocks
    of 10 windows): the block means agree within the allowance 2 s_w sqrt(2/10), but the
    least-squares slope is 2.3 standard errors and 13 % of the level over the span (> 2 and
    > 1 %): not settled.  Without the drift the same scatter settles."""
    from riser_monitor.physics.nonlinear.equilibrium import envelope_settled, envelope_trend, irregular_sequence
    kw = dict(window_s=60.0, span_s=1800.0, rtol=0.01)          # 3 blocks of 10 windows
    drifting = _period_two_scatter(31, 0.10) + 0.0043 * (np.arange(31.0) - 15.0)
    spread, s_w = _block_statistics(drifting, 10)
    slope, se = envelope_trend(drifting[-30:])
    assert irregular_sequence(drifting[-30:])
    assert spread < 0.9 * 2.0 * s_w * np.sqrt(2.0 / 10)           # the blocks alone would pass
    assert slope > 2.2 * se and 30 * slope > 0.1 * np.max(drifting[-30:])
    assert not envelope_settled(drifting, **kw)[0]
    assert envelope_settled(_period_two_scatter(31, 0.10), **kw)[0]


@pytest.mark.parametrize("offset, settled", [(0.07, True), (0.14, False)])
def test_noise_allowance_is_two_standard_errors_of_a_difference_of_block_means(offset, settled):
    """Section 6: block means of n_b windows with relative scatter s_w differ by a standard error
    s_w sqrt(2/n_b); the allowance is z = 2 of them, no more.  10 % period-2 scatter (3 blocks of
    10 windows, no trend) with the middle block raised: by 0.74 of the allowance it settles, by
    1.49 of it (within twice the allowance) it does not; the tolerance returned is
    2 s_w sqrt(2/10) computed here."""
    from riser_monitor.physics.nonlinear.equilibrium import envelope_settled, envelope_trend
    peaks = _period_two_scatter(31, 0.10)
    peaks[11:21] += offset                                        # the middle block of the last 30
    spread, s_w = _block_statistics(peaks, 10)
    allowance = 2.0 * s_w * np.sqrt(2.0 / 10)
    slope, se = envelope_trend(peaks[-30:])
    assert abs(slope) < 0.5 * se                                  # no trend: only the allowance decides
    assert (0.7 < spread / allowance < 0.8) if settled else (1.4 < spread / allowance < 1.6)
    ok, spread_f, tol = envelope_settled(peaks, window_s=60.0, span_s=1800.0, rtol=0.01)
    assert ok is settled
    assert spread_f == pytest.approx(spread, rel=1e-12)
    assert tol == pytest.approx(allowance, rel=1e-12)
