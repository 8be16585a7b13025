"""Finite-difference simulator of eq. (1)/(4) with hinged ends (eq. 5), paper section 4.1."""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from riser_monitor.physics.nonlinear.fdm import (RiserSimulator, Discretization, reference_acceleration,
                                       reference_rhs)
from riser_monitor.physics.nonlinear.fourth_order import reference_acceleration4
from riser_monitor.physics.model.params import RiserParams

P = RiserParams()
#: (scheme, its readable force): the paper's second-order differences and the default fourth-order ones
SCHEMES_WITH_FORCE = [("verlet", reference_acceleration), ("verlet4", reference_acceleration4)]


def harmonic(a, om):
    return lambda t: a * np.sin(om * t)


def test_discrete_natural_frequencies_match_the_papers_first_and_tenth():
    """Section 3.3: the first natural frequency is 0.137 rad/s, the tenth 1.38 rad/s."""
    from riser_monitor.physics.nonlinear.equilibrium import static_modes
    freqs, _ = static_modes(Discretization.build(P, 400), 10)
    assert freqs[0] == pytest.approx(0.137, rel=5e-3)
    assert freqs[9] == pytest.approx(1.38, rel=5e-3)


@pytest.mark.parametrize("scheme, force", SCHEMES_WITH_FORCE)
def test_compiled_kernel_equals_the_python_kernel_and_the_readable_force(scheme, force):
    sims = [RiserSimulator(P, 40, scheme=s) for s in (scheme, scheme + "_python")]
    for s in sims:
        s.advance(s.dt_s * 60, harmonic(4.5, 1.5))
    np.testing.assert_allclose(sims[0].deflection_m, sims[1].deflection_m, rtol=0, atol=1e-12)
    np.testing.assert_allclose(sims[0].velocity_m_s, sims[1].velocity_m_s, rtol=0, atol=1e-12)
    # the kernel's force: one step from rest equals w + dt^2/2 a(w) (no drag at v = 0)
    s = RiserSimulator(P, 40, scheme=scheme)
    w0 = s.deflection_m
    a0 = force(s.disc, w0, s.disc.tension_half_n(np.zeros(0), 0.0))
    s.advance(s.dt_s, 0.0)
    np.testing.assert_allclose(s.deflection_m, w0 + 0.5 * s.dt_s**2 * a0, rtol=1e-12, atol=1e-15)


@pytest.mark.parametrize("tension_model", ["inextensible", "extensible"])
def test_shipped_kernel_equals_the_reference_kernel_bit_for_bit(tension_model):
    """Scheme "verlet" (loops laid out for SIMD, issue 12) does the reference kernel's operations
    ("verlet_reference", the kernel before the speed work): the same numbers, not merely close.
    Covered: S = 150 and the smallest grid (S = 4, end stencils meet), long advances, chunks,
    probe and profile recording at odd intervals, a ProbeRecorder across calls, an observer."""
    from riser_monitor.physics.nonlinear.fdm import ProbeRecorder
    p = P.replace(tension_model=tension_model)
    h = harmonic(4.5, 1.5)

    def run(scheme, S):
        s = RiserSimulator(p, S, scheme=scheme)
        r = s.advance_recorded(s.dt_s * 300, h, (0.3 * p.length_m, 0.9 * p.length_m), 7, 11)
        s.advance(0.37, 2.0)                      # a chunk that is not whole steps, constant heave
        rec = ProbeRecorder(np.array([1, S // 2]), 5.5 * s.dt_s, s.disc.n_axial_states, capacity=2)
        for _ in range(3):
            s.advance(s.dt_s * 13, h, recorder=rec)
        seen = []
        s.advance(s.dt_s * 40, h, observer=lambda sim: seen.append(sim.deflection_m), observe_every_s=9 * s.dt_s)
        out = [s.deflection_m, s.velocity_m_s, s.peak_deflection_profile_m, s.peak_bending_stress_profile_pa,
               s.tension_work_profile_j_m, np.array([s.peak_slope_squared, s.max_slope_squared]), s.axial_state,
               rec.w[:rec.rows], rec.x[:rec.rows], rec.aux[:rec.rows], np.array(seen)]
        return out + [r[k] for k in ("deflection_m", "velocity_m_s", "td_bottom_n", "profiles_m", "axial_state",
                                     "heave_m", "time_s")]

    for S in (150, 4):
        fast, ref = run("verlet", S), run("verlet_reference", S)
        assert all(len(a) for a in fast[7:8] + fast[10:12] + fast[14:15])    # rows were recorded
        for a, b in zip(fast, ref):
            assert a.shape == b.shape
            np.testing.assert_array_equal(a, b)


def test_readable_force_is_the_hinged_string_beam_operator_on_a_sine():
    """For w = sin(pi z/L) and constant T the operator gives -(EI k^4 + T k^2)/M w (to O(dz^2))."""
    d = Discretization.build(P, 800)
    w = np.sin(np.pi * d.z_m / P.length_m)
    T = np.full(d.segments, 1.0e6)
    kk = np.pi / P.length_m
    exact = -(P.bending_stiffness_n_m2 * kk**4 + 1.0e6 * kk**2) / P.mass_per_length_kg_m * w
    np.testing.assert_allclose(reference_acceleration(d, w, T), exact, rtol=0, atol=1e-5 * np.max(abs(exact)))  # O(dz^2): 1.3e-6


@pytest.mark.parametrize("scheme, force", SCHEMES_WITH_FORCE)
@pytest.mark.parametrize("omega, amp", [(1.6, 3.0), (0.2, 4.5), (1.5, 4.5)])
def test_max_deflection_agrees_with_dop853_within_1_percent(omega, amp, scheme, force):
    """Reference: scipy DOP853 (rtol 1e-9) on the same semi-discrete system, S = 400.

    Maximum |w| over the riser in the window 50-90 s (after the initial 20 m of eq. 20
    has gone; the 0.2 rad/s case includes a local-buckling event in compression)."""
    S, t1, t2 = 400, 50.0, 90.0
    h = harmonic(amp, omega)
    sim = RiserSimulator(P, S, scheme=scheme)
    sim.advance(t1, h)
    sim.reset_peaks()
    sim.advance(t2 - t1, h)
    n = S - 1
    sim2 = RiserSimulator(P, S, scheme=scheme)
    y0 = np.concatenate([sim2.deflection_m[1:S], np.zeros(n)])
    sol = solve_ivp(reference_rhs(sim2.disc, h, force), (0, t2), y0, method="DOP853", rtol=1e-9, atol=1e-9,
                    t_eval=np.arange(t1, t2, 0.005))
    ref = np.max(np.abs(sol.y[:n]))
    assert sim.peak_deflection_m == pytest.approx(ref, rel=0.01)


@pytest.mark.parametrize("scheme, force", SCHEMES_WITH_FORCE)
def test_time_stepping_is_second_order(scheme, force):
    """Errors against DOP853 fall 4x per halving of dt (measured order 1.8-2.2)."""
    S, T = 60, 20.0
    h = harmonic(4.5, 1.5)
    base = RiserSimulator(P, S, scheme=scheme)
    y0 = np.concatenate([base.deflection_m[1:S], np.zeros(S - 1)])
    sol = solve_ivp(reference_rhs(base.disc, h, force), (0, T), y0, method="DOP853", rtol=1e-12, atol=1e-12)
    ref = sol.y[:S - 1, -1]
    errs = []
    for dt in (base.dt_s, base.dt_s / 2, base.dt_s / 4):
        s = RiserSimulator(P, S, scheme=scheme, dt_s=dt)
        s.advance(T, h)
        errs.append(np.max(np.abs(s.deflection_m[1:S] - ref)))
    orders = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    assert np.all((orders > 1.8) & (orders < 2.2)), orders


@pytest.mark.parametrize("scheme, force", SCHEMES_WITH_FORCE)
def test_extensible_axial_states_are_integrated_exactly_beside_the_riser(scheme, force):
    """Tension from the extensible model's state space (axial modes 3.5-24 rad/s):
    the simulator, whose step is set by the bending term only, matches DOP853."""
    pe = P.replace(tension_model="extensible")
    S, T = 100, 60.0
    h = harmonic(3.0, 1.6)
    sim = RiserSimulator(pe, S, scheme=scheme)
    assert sim.disc.n_axial_states > 0
    sim.advance(T, h)
    ref0 = RiserSimulator(pe, S, scheme=scheme)
    ns = ref0.disc.n_axial_states
    y0 = np.concatenate([ref0.deflection_m[1:S], np.zeros(S - 1), np.zeros(ns)])
    sol = solve_ivp(reference_rhs(ref0.disc, h, force), (0, T), y0, method="DOP853", rtol=1e-10, atol=1e-10)
    w_ref = sol.y[:S - 1, -1]
    # O(dt^2) of the transverse scheme on a growing resonance (a = 3 m, 1.6 rad/s reaches ~0.94 m
    # with the extensible riser): measured 4.7e-3 at the default step, 1.2e-3 at half of it
    assert np.max(np.abs(sim.deflection_m[1:S] - w_ref)) < 6e-3 * np.max(np.abs(w_ref))
    td_ref = ref0.disc.ss_c @ sol.y[2 * (S - 1):, -1] + ref0.disc.ss_d * h(T)
    td = sim.disc.tension_half_n(sim._x, sim.heave_m) - sim.disc.t0_half_n
    # first-order hold: exact for piecewise-linear heave, O((Omega dt)^2) for a sine
    np.testing.assert_allclose(td, td_ref, rtol=0, atol=2e-3 * P.k_n_m * 3.0)


def test_exact_drag_flow_matches_the_ode():
    """D(dt) of the splitting: v' = -c v - q |v| v solved in closed form."""
    c, q = P.linear_damping_per_s, P.quadratic_damping_per_m
    dt = 0.7
    for v0 in (3.0, -1.5, 0.01):
        e = math.exp(-c * dt)
        closed = v0 * e / (1.0 + q * (1.0 - e) / c * abs(v0))
        sol = solve_ivp(lambda t, v: -c * v - q * np.abs(v) * v, (0, dt), [v0], rtol=1e-12, atol=1e-14)
        assert closed == pytest.approx(sol.y[0, -1], rel=1e-9)


@pytest.mark.parametrize("scheme, force", SCHEMES_WITH_FORCE)
def test_energy_lost_in_free_decay_is_the_work_of_eq1_drag_with_table1_coefficients(scheme, force):
    """Eq. (1) without heave: d/dt [sum M v^2/2 + w.K w/2] dz = -sum (mu A1 v^2 + rho_f D_o A2/2 |v|^3) dz,
    M the mass per length with added mass (Table 1), the coefficients computed here from the
    riser's fields.  Free decay from the eq. (20) shape, S = 100, 10 s, every step observed: the
    energy lost (58 % of the initial energy; 2/3 of it by the quadratic term) equals the drag work
    (trapezoidal in time) within 1e-3 (measured 1.1e-4 / 1.5e-4, the O(dt^2) of the scheme).
    The potential energy is -w.a(w)/2 with the readable force, tested against the closed form."""
    M = P.mass_per_length_kg_m
    c = P.water_viscosity_pa_s * P.a1 / M                                      # [1/s]
    q = 0.5 * P.water_density_kg_m3 * P.outer_diameter_m * P.a2 / M            # [1/m]
    sim = RiserSimulator(P, 100, scheme=scheme)
    assert sim.disc.lin_damp == pytest.approx(c, rel=1e-12)
    assert sim.disc.quad_damp == pytest.approx(q, rel=1e-12)
    t_static = sim.disc.tension_half_n(np.zeros(0), 0.0)
    t, energy, power = [], [], []

    def observe(s):          # per unit M dz
        w, v = s.deflection_m, s.velocity_m_s
        t.append(s.time_s)
        energy.append(0.5 * np.dot(v, v) - 0.5 * np.dot(w, force(s.disc, w, t_static)))
        power.append((c * np.sum(v**2), q * np.sum(np.abs(v) ** 3)))

    observe(sim)
    sim.advance(10.0, 0.0, observer=observe, observe_every_s=sim.dt_s)
    lost = energy[0] - energy[-1]
    work_lin, work_quad = np.trapezoid(np.array(power), np.array(t), axis=0)
    assert work_lin + work_quad == pytest.approx(lost, rel=1e-3)
    assert lost > 0.5 * energy[0] and work_quad > 0.6 * lost          # the quadratic drag matters


def test_chunked_advances_equal_one_long_advance():
    h = harmonic(4.5, 1.5)
    a = RiserSimulator(P, 200)
    b = RiserSimulator(P, 200)
    a.advance(a.dt_s * 3000, h)
    for _ in range(300):
        b.advance(b.dt_s * 10, h)
    assert a.time_s == pytest.approx(b.time_s, rel=1e-12)
    np.testing.assert_allclose(b.deflection_m, a.deflection_m, rtol=0, atol=1e-9)
    assert b.peak_deflection_m == pytest.approx(a.peak_deflection_m, rel=1e-12)
    # chunks that are not whole steps: same answer to the scheme's accuracy
    c = RiserSimulator(P, 200)
    while c.time_s < a.time_s - 1e-9:
        c.advance(min(0.123, a.time_s - c.time_s), h)
    assert np.max(np.abs(c.deflection_m - a.deflection_m)) < 1e-2 * np.max(np.abs(a.deflection_m))


def test_measured_heave_samples_and_callable_give_the_same_answer():
    """A heave record sampled at the step times (both ends included) == the callable."""
    h = harmonic(3.0, 1.6)
    a = RiserSimulator(P, 200)
    b = RiserSimulator(P, 200)
    chunk = 0.5
    n, dt = b.plan_steps(chunk)
    for _ in range(120):
        a.advance(chunk, h)
        ts = b.time_s + dt * np.arange(n + 1)
        b.advance(chunk, h(ts))
    np.testing.assert_allclose(b.deflection_m, a.deflection_m, rtol=0, atol=1e-9)
    # a coarser record (0.1 s samples, linear interpolation) is close, and a constant is held
    c = RiserSimulator(P, 200)
    for _ in range(120):
        c.advance(chunk, h(c.time_s + np.linspace(0, chunk, 6)))
    assert np.max(np.abs(c.deflection_m - a.deflection_m)) < 0.05 * np.max(np.abs(a.deflection_m))
    d1, d2 = RiserSimulator(P, 50), RiserSimulator(P, 50)
    d1.advance(10.0, 0.7)
    d2.advance(10.0, lambda t: 0.7 + 0.0 * t)
    np.testing.assert_array_equal(d1.deflection_m, d2.deflection_m)


def test_validity_flag_is_sticky_and_the_simulator_stays_usable():
    """(dw/dz)^2 > 0.2 (section 4.1) flags the run; the run goes on, no display value is substituted
    (the paper's 7.5 m and 5e8 Pa): the peaks are the largest |w| and |sigma_b| (eq. 21) of the
    states visited (observed at every step, equal to rounding)."""
    sim = RiserSimulator(P, 200)
    h = harmonic(5.0, 0.3)
    visited = [np.max(np.abs(sim.deflection_m)), np.max(np.abs(sim.bending_stress_pa))]

    def observe(s):
        visited[0] = max(visited[0], np.max(np.abs(s.deflection_m)))
        visited[1] = max(visited[1], np.max(np.abs(s.bending_stress_pa)))

    while not sim.validity_exceeded and sim.time_s < 600:
        sim.advance(5.0, h, observer=observe, observe_every_s=sim.dt_s)
    assert sim.validity_exceeded
    assert sim.peak_slope_squared > 0.2
    peak = sim.peak_deflection_m
    assert peak == pytest.approx(visited[0], rel=1e-12)
    assert sim.peak_bending_stress_pa == pytest.approx(visited[1], rel=1e-12)
    sim.reset_peaks()
    sim.advance(300.0, 0.0)            # heave stops: the riser calms down, the flag stays
    assert sim.validity_exceeded
    assert sim.max_slope_squared < 0.2
    assert np.all(np.isfinite(sim.deflection_m)) and sim.peak_deflection_m < peak
    sim.reset()
    assert not sim.validity_exceeded and sim.time_s == 0.0


def test_initial_condition_is_eq20_and_stress_is_eq21():
    sim = RiserSimulator(P, 400)
    z = sim.z_m
    np.testing.assert_allclose(sim.deflection_m, 0.01 * P.length_m * np.sin(np.pi * z / P.length_m), atol=1e-12)
    kk = np.pi / P.length_m
    exact = -P.youngs_modulus_pa * 0.01 * P.length_m * kk**2 * np.sin(kk * z) * P.outer_diameter_m / 2
    np.testing.assert_allclose(sim.bending_stress_pa, exact, rtol=0, atol=1e-5 * np.max(abs(exact)))
    assert sim.bending_stress_pa[0] == 0.0 and sim.bending_stress_pa[-1] == 0.0


@pytest.mark.parametrize("scheme", ["verlet4", "verlet"])
def test_peak_bending_stress_is_the_largest_eq21_stress_of_the_states_visited(scheme):
    """The peak stress (what maps, alarms and EquilibriumResult report) is eq. (21) of the peak
    curvature: at t = 0 it is E (eta_hat L)(pi/L)^2 sin(pi z/L) D_o/2 of the eq. (20) shape (closed
    form, O(dz^2): 5e-6 at S = 400); after a run, at every node the largest |sigma_b| = |E w'' D_o/2|
    of the states visited (an observer at every step sees them all: equal to rounding), and the
    same in a run without the observer (the same steps: rel. 1e-9).  Super-critical case
    (1.5 rad/s, 4.5 m), S = 100, 20 s after 30 s."""
    sim = RiserSimulator(P, 400, scheme=scheme)
    kk = np.pi / P.length_m
    exact0 = P.youngs_modulus_pa * 0.01 * P.length_m * kk**2 * np.sin(kk * sim.z_m) * P.outer_diameter_m / 2
    np.testing.assert_allclose(sim.peak_bending_stress_profile_pa, exact0, rtol=0, atol=1e-4 * exact0.max())
    assert sim.peak_bending_stress_pa == pytest.approx(exact0.max(), rel=1e-4)
    h = harmonic(4.5, 1.5)
    runs = []
    for observe in (True, False):
        sim = RiserSimulator(P, 100, scheme=scheme)
        sim.advance(30.0, h)
        sim.reset_peaks()
        seen = [np.abs(sim.bending_stress_pa)]
        if observe:
            sim.advance(20.0, h, observer=lambda s: seen.append(np.abs(s.bending_stress_pa)),
                        observe_every_s=sim.dt_s)
            assert len(seen) == sim.plan_steps(20.0)[0] + 1          # every step seen
        else:
            sim.advance(20.0, h)
        runs.append((sim.peak_bending_stress_profile_pa, sim.peak_bending_stress_pa, np.max(seen, axis=0)))
    (profile, peak, visited), (profile_plain, peak_plain, _) = runs
    assert visited.max() > 5e7                                     # a real buckling stress, not the seed's
    np.testing.assert_allclose(profile, visited, rtol=1e-12, atol=0)
    assert peak == pytest.approx(visited.max(), rel=1e-12)
    np.testing.assert_allclose(profile_plain, profile, rtol=1e-9, atol=1e-9 * peak)
    assert peak_plain == pytest.approx(peak, rel=1e-9)


def test_dynamic_tension_comes_from_the_tension_seam():
    sim = RiserSimulator(P, 100)
    sim.advance(1.0, 2.0)
    np.testing.assert_allclose(sim.dynamic_tension_n, P.k_n_m * 2.0)
    np.testing.assert_allclose(sim.effective_tension_n, P.static_tension_n(sim.z_m) + P.k_n_m * 2.0)


def test_bad_input_is_refused_with_a_message():
    with pytest.raises(ValueError, match="segments"):
        RiserSimulator(P, 2)
    with pytest.raises(ValueError, match="scheme"):
        RiserSimulator(P, 100, scheme="euler")
    sim = RiserSimulator(P, 100)
    with pytest.raises(ValueError, match="dt_s"):
        RiserSimulator(P, 100, dt_s=2 * sim.dt_stable_s)
    with pytest.raises(ValueError, match="duration_s"):
        sim.advance(-1.0, 0.0)
    with pytest.raises(ValueError, match="non-finite"):
        sim.advance(1.0, [0.0, float("nan")])


def test_large_heave_beyond_the_design_value_reduces_the_step_and_stays_stable():
    sim = RiserSimulator(P, 200, design_heave_m=1.0)
    n_small, _ = sim.plan_steps(10.0)
    n_big, _ = sim.plan_steps(10.0, heave_abs_max_m=30.0)
    assert n_big > n_small
    sim.advance(20.0, harmonic(30.0, 0.05))
    assert np.all(np.isfinite(sim.deflection_m))


def _linear_growth_rate(params, omega, amp, segments=400, windows=12):
    """Growth rate [1/s] of the linearised (A2 = 0) system from a tiny initial deflection."""
    sim = RiserSimulator(params.replace(a2=0.0), segments, initial_amplitude=1e-8)
    h = harmonic(amp, omega)
    period = 2 * np.pi / omega
    n = 6 * max(1, int(np.ceil(30 / period)))          # windows of 6 periods (covers period-3 patterns)
    peaks = []
    for _ in range(windows):
        sim.reset_peaks()
        sim.advance(n * period, h)
        peaks.append(sim.peak_deflection_m)
    return np.log(peaks[-1] / peaks[-4]) / (3 * n * period)


def test_linearised_growth_rate_agrees_with_floquet_theory():
    """Second method: Floquet multiplier of eq. (9) (physics.floquet, 16 modes) vs the growth of
    the linearised finite-difference system, a = 3 m, Omega = 1.6 rad/s: within 3 %."""
    floquet = pytest.importorskip("riser_monitor.physics.linear.floquet")
    mu = floquet.max_multiplier(P, 1.6, 3.0).max_multiplier
    rate_floquet = np.log(mu) / (2 * np.pi / 1.6)
    assert _linear_growth_rate(P, 1.6, 3.0) == pytest.approx(rate_floquet, rel=0.03)


def test_local_buckling_instability_needs_more_galerkin_modes_than_resonance():
    """a = 4 m, Omega = 0.2 rad/s: the finite-difference system grows (S = 400), Floquet with
    16 modes says stable, with 40 modes unstable (the buckling shape is ~100 m long at the bed)."""
    floquet = pytest.importorskip("riser_monitor.physics.linear.floquet")
    assert _linear_growth_rate(P, 0.2, 4.0) > 0.002
    assert floquet.max_multiplier(P, 0.2, 4.0, n_modes=16).max_multiplier < 1.0
    assert floquet.max_multiplier(P, 0.2, 4.0, n_modes=40).max_multiplier > 1.0


# ---- scheme "graded" (issue 12): graded grid, trapezoidal step implicit in the stiffness ------
def _graded(segments=100, **kw):
    from riser_monitor.physics.nonlinear.graded import GradedDiscretization, GradedGrid
    return GradedDiscretization.build(P, segments, GradedGrid(**kw) if kw else None)



@pytest.mark.parametrize("segments", [4, 5, 8, 150, 400])
def test_compiled_force_equals_the_readable_force_bit_for_bit(segments):
    """``_acceleration_nb`` (the start-of-chunk force and the FD Floquet period map's force) does
    ``reference_acceleration``'s operations in the same order: equal to the last bit, end nodes
    included (its interior loop is written with non-negative offsets for speed)."""
    from riser_monitor.physics.nonlinear.fdm import _acceleration_nb
    d = Discretization.build(P, segments)
    rng = np.random.default_rng(segments)
    w = rng.standard_normal(segments + 1)
    w[0] = w[-1] = 0.0
    T = d.t0_half_n - 2.0e5 * rng.random(segments)
    acc = np.full(segments + 1, np.nan)
    _acceleration_nb(w, T, d.bend_coef, d.tens_coef, acc)
    assert np.array_equal(acc, reference_acceleration(d, w, T))

def test_graded_operator_on_a_uniform_grid_is_the_verlet_operator():
    """Conservative non-uniform differences reduce to the paper's stencil when h is constant;
    the compiled force, the banded stiffness and the readable force are one operator."""
    from riser_monitor.physics.nonlinear.graded import _graded_force, graded_acceleration
    d = Discretization.build(P, 40)
    g = _graded(40, fine_ratio=1.0)
    assert g.segments == 40 and np.ptp(g.seg_m) < 1e-9
    w = np.random.default_rng(1).standard_normal(41)
    w[0] = w[-1] = 0.0
    T = d.t0_half_n - 2.0e5
    ref = reference_acceleration(d, w, T)
    np.testing.assert_allclose(graded_acceleration(g, w, T), ref, rtol=0, atol=1e-11 * np.max(abs(ref)))
    g = _graded(100, fine_ratio=8.0, fine_length_m=200.0)   # 1/8 of the spacing at the bed
    assert g.seg_m[-1] == pytest.approx(g.seg_m[0] / 8, rel=1e-3)
    w = np.random.default_rng(2).standard_normal(g.segments + 1)
    w[0] = w[-1] = 0.0
    T = g.t0_half_n - 2.0e5
    ref = graded_acceleration(g, w, T)
    acc, kap = np.zeros_like(w), np.zeros_like(w)
    _graded_force(w, T / P.mass_per_length_kg_m / g.seg_m, 1.0 / g.seg_m,
                  np.concatenate([[0.0], 1.0 / g.ctrl_m[1:-1], [0.0]]), g.ei_over_m, kap, acc)
    np.testing.assert_allclose(acc, ref, rtol=0, atol=1e-12 * np.max(abs(ref)))
    d0, d1, d2 = g.stiffness_bands(T)
    K = np.diag(d0) + np.diag(d1, 1) + np.diag(d1, -1) + np.diag(d2, 2) + np.diag(d2, -2)
    np.testing.assert_allclose(-K @ w[1:-1] / g.ctrl_m[1:-1], ref[1:-1], rtol=0, atol=1e-12 * np.max(abs(ref)))


def test_graded_operator_buckles_at_the_airy_set_down_and_has_the_ritz_frequencies():
    """Second methods for the graded operator: its frozen-tension static buckling set-down equals
    physics.buckling's Airy solution (eq. 19) within 0.1 %, its lowest ten frequencies equal the
    Ritz modes of operator (7) (physics.linear.modes) within 0.3 %."""
    from scipy.linalg import eigvals_banded
    from scipy.optimize import brentq
    from riser_monitor.physics.linear.buckling import critical_set_down_m
    from riser_monitor.physics.linear.modes import compute_modes
    g = _graded(200)

    def lowest(a):
        ab = g.stiffness_matrix_banded(g.t0_half_n - P.k_n_m * a)
        return eigvals_banded(ab, lower=False, select="i", select_range=(0, 0))[0]
    a_fd = brentq(lowest, 3.0, 3.5, xtol=1e-5)
    assert a_fd == pytest.approx(critical_set_down_m(P, "airy"), rel=1e-3)
    ab = g.stiffness_matrix_banded(g.t0_half_n)
    om = np.sqrt(eigvals_banded(ab, lower=False, select="i", select_range=(0, 9)))
    np.testing.assert_allclose(om, compute_modes(P, 10).omega_rad_s, rtol=3e-3)


def test_graded_compiled_kernel_equals_the_python_kernel():
    sims = [RiserSimulator(P, 16, scheme=s) for s in ("graded", "graded_python")]
    for s in sims:
        s.advance(1.0, harmonic(4.5, 1.5))
    assert type(sims[0]).__name__ == "GradedRiserSimulator"
    np.testing.assert_allclose(sims[0].deflection_m, sims[1].deflection_m, rtol=0, atol=1e-12)
    np.testing.assert_allclose(sims[0].velocity_m_s, sims[1].velocity_m_s, rtol=0, atol=1e-12)


def test_graded_time_stepping_is_second_order():
    """Errors against DOP853 on the same (graded) semi-discrete system fall 4x per halving of dt
    (measured 0.064 / 0.017 / 0.0043 / 0.0011 m at dt = 0.04 ... 0.005 s: orders 1.9-2.0)."""
    from riser_monitor.physics.nonlinear.graded import graded_acceleration
    S, T = 30, 20.0
    h = harmonic(4.5, 1.5)
    base = RiserSimulator(P, S, scheme="graded")
    d = base.disc
    n = d.segments - 1
    y0 = np.concatenate([base.deflection_m[1:-1], np.zeros(n)])
    sol = solve_ivp(reference_rhs(d, h, graded_acceleration), (0, T), y0, method="DOP853",
                    rtol=1e-11, atol=1e-11)
    ref = sol.y[:n, -1]
    errs = []
    for dt in (0.04, 0.02, 0.01):
        s = RiserSimulator(P, S, scheme="graded", dt_s=dt)
        s.advance(T, h)
        errs.append(np.max(np.abs(s.deflection_m[1:-1] - ref)))
    orders = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    assert np.all((orders > 1.8) & (orders < 2.2)), orders


@pytest.mark.parametrize("omega, amp", [(1.6, 3.0), (1.5, 4.5)])
def test_graded_scheme_agrees_with_the_uniform_reference_where_both_are_converged(omega, amp):
    """Resonance and super-critical cases, max |w| over 50-90 s: graded (S = 200: 10 m spacing,
    1.25 m in the last 200 m; a step 5x the Verlet limit of the finest cell) vs Verlet on the
    uniform S = 400 grid within 1 %."""
    from riser_monitor.physics.nonlinear.graded import GradedGrid
    h = harmonic(amp, omega)
    grid = GradedGrid(fine_ratio=8.0, fine_length_m=200.0, transition_length_m=150.0)
    g = RiserSimulator(P, 200, scheme="graded", grid=grid)
    fine = Discretization.build(P, int(round(P.length_m / g.disc.seg_m.min())))
    dt = 5 * 2.0 / fine.omega_max_bound(P.top_tension_n + P.k_n_m * amp)
    out = []
    for kw in ({"segments": 200, "scheme": "graded", "grid": grid, "dt_s": dt}, {"segments": 400}):
        sim = RiserSimulator(P, **kw)
        sim.advance(50.0, h)
        sim.reset_peaks()
        sim.advance(40.0, h)
        out.append(sim.peak_deflection_m)
    assert out[0] == pytest.approx(out[1], rel=0.01)
