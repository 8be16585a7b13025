"""Scheme "verlet4" (issue 12, physics/nonlinear/fourth_order.py): fourth-order differences in
space make the sub-critical local-buckling stress converge at the monitor's resolution S = 400,
where the paper's second-order differences are ~48 % low (docs/physics-nonlinear.md section 9)."""
from __future__ import annotations

import numpy as np
import pytest
from scipy.linalg import eigvals_banded
from scipy.optimize import brentq

from riser_monitor.physics.linear.buckling import critical_set_down_m
from riser_monitor.physics.linear.modes import compute_modes
from riser_monitor.physics.model.params import RiserParams
from riser_monitor.physics.nonlinear.fdm import (DEFAULT_SCHEME, Discretization, RiserSimulator,
                                                 discretization_for, reference_acceleration)
from riser_monitor.physics.nonlinear.fourth_order import (FourthOrderDiscretization, _force4,
                                                          reference_acceleration4)

P = RiserParams()


def test_the_default_scheme_is_the_fourth_order_one_and_verlet_stays_selectable():
    assert DEFAULT_SCHEME == "verlet4"
    assert type(RiserSimulator(P, 40).disc) is FourthOrderDiscretization
    assert type(RiserSimulator(P, 40, scheme="verlet").disc) is Discretization
    assert type(discretization_for(P, 40)) is FourthOrderDiscretization
    assert type(discretization_for(P, 40, "verlet")) is Discretization


def test_compiled_force_readable_force_and_symmetric_stiffness_are_one_operator():
    """K/M = EI/M D2 D2 + D^T T D / M (module docstring) is symmetric, and the kernel's force,
    the readable force and -K w agree to rounding, with a tension that is compressive at the bed."""
    d = FourthOrderDiscretization.build(P, 40)
    w = np.random.default_rng(3).standard_normal(41)
    w[0] = w[-1] = 0.0
    T = d.t0_half_n - 3.0e5
    K = d.stiffness_matrix(T)
    np.testing.assert_allclose(K, K.T, rtol=0, atol=1e-14 * np.max(abs(K)))
    ref = reference_acceleration4(d, w, T)
    np.testing.assert_allclose(-K @ w[1:-1], ref[1:-1], rtol=0, atol=1e-12 * np.max(abs(ref)))
    acc = np.zeros(41)
    _force4(w, T, d.bend_coef, d.tens_coef, np.empty(45), np.empty(41), np.empty(45), np.empty(40),
            np.empty(42), acc)
    np.testing.assert_allclose(acc, ref, rtol=0, atol=1e-12 * np.max(abs(ref)))
    ab = d.stiffness_matrix_banded(T)
    assert ab.shape == (5, 39)
    lam_band = eigvals_banded(ab, lower=False)
    np.testing.assert_allclose(np.sort(lam_band), np.linalg.eigvalsh(K), rtol=0, atol=1e-9 * np.max(abs(lam_band)))


def test_the_operator_is_fourth_order_accurate_where_the_second_order_one_is_not():
    """For w = sin(n pi z / L) and the static tension T_0(z) = W_a (f L - z) the exact force is
    -[EI k^4 w + T_0 k^2 w + W_a k cos(k z)] / M (k = n pi / L).  With a wave of 10 cells (n = 40,
    S = 400, the buckling-pulse scale), halving dz cuts the fourth-order error 16x and the
    second-order one 4x; at S = 400 the fourth-order error is 90x smaller (measured 9.5e-5 and
    8.5e-3 of max |force|, away from the hinges: the end nodes carry the reaction)."""
    n = 40
    kk = n * np.pi / P.length_m
    EI, M, Wa = P.bending_stiffness_n_m2, P.mass_per_length_kg_m, P.submerged_weight_n_m

    def errors(cls, force, S):
        d = cls.build(P, S)
        z = d.z_m
        w = np.sin(kk * z)
        exact = -(EI * kk**4 * w + P.static_tension_n(z) * kk**2 * w + Wa * kk * np.cos(kk * z)) / M
        inner = slice(3, S - 2)             # the stencils' interior
        return np.max(np.abs(force(d, w, d.t0_half_n)[inner] - exact[inner])) / np.max(np.abs(exact))

    e4 = [errors(FourthOrderDiscretization, reference_acceleration4, S) for S in (400, 800)]
    e2 = [errors(Discretization, reference_acceleration, S) for S in (400, 800)]
    assert e4[0] < 2e-4 and e2[0] > 5e-3
    assert 13.0 < e4[0] / e4[1] < 17.0
    assert 3.5 < e2[0] / e2[1] < 4.3


def test_frozen_operator_buckles_at_the_airy_set_down_and_has_the_ritz_frequencies():
    """Second methods: the static buckling set-down of the frozen fourth-order operator equals the
    Airy solution of eq. (19) (physics.linear.buckling) within 0.05 % already at S = 200 (the
    second-order operator at S = 400: within 0.1 %, test_equilibrium), and its lowest ten
    frequencies equal the Ritz modes of operator (7) (physics.linear.modes) within 0.1 %."""
    d = FourthOrderDiscretization.build(P, 200)

    def lowest(a):
        ab = d.stiffness_matrix_banded(d.t0_half_n - P.k_n_m * a)
        return eigvals_banded(ab, lower=False, select="i", select_range=(0, 0))[0]

    a_fd = brentq(lowest, 3.0, 3.5, xtol=1e-6)
    assert a_fd == pytest.approx(critical_set_down_m(P, "airy"), rel=5e-4)
    om = np.sqrt(eigvals_banded(d.stiffness_matrix_banded(d.t0_half_n), lower=False, select="i",
                                select_range=(0, 9)))
    ritz = compute_modes(P, 10).omega_rad_s[:10]
    np.testing.assert_allclose(om, ritz, rtol=1e-3)


def _pulse_stress_mpa(scheme, segments, windows=12):
    """Median over windows of 2 heave periods (after 400 s) of max |sigma_b|, sub-critical case
    (Omega = 0.2 rad/s, a = 4.5 m; bench/pulse_train_stats.py, section 9's statistic)."""
    sim = RiserSimulator(P, segments, scheme=scheme)
    h = lambda t: 4.5 * np.sin(0.2 * t)  # noqa: E731
    sim.advance(400.0, h)
    out = []
    for _ in range(windows):
        sim.reset_peaks()
        sim.advance(4 * np.pi / 0.2, h)
        out.append(sim.peak_bending_stress_pa / 1e6)
    return float(np.median(out))


def test_subcritical_buckling_stress_is_converged_at_the_default_resolution():
    """Issue 12's goal: the sub-critical pulse stress at S = 400 within 5 % of the fine-grid value
    (measured, 40 windows: 718 / 712 / 711 MPa at S = 400 / 800 / 1600, extrapolated 711; the
    second-order scheme 376 / 620 / 690, extrapolated 719: both methods converge to one value).
    The paper's second-order differences at the same S are far below it."""
    s400, s800 = _pulse_stress_mpa("verlet4", 400), _pulse_stress_mpa("verlet4", 800)
    assert abs(s400 / s800 - 1.0) < 0.05
    assert _pulse_stress_mpa("verlet", 400) < 0.7 * s800
