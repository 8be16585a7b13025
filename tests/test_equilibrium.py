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
    assert not r.validity_exceeded_in_equilibrium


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
