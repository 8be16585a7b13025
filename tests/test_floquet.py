"""Floquet stability of eq. (9): exact reformulations, Mathieu limit, paper's qualitative claims."""
import math
from pathlib import Path

import numpy as np
import pytest
from scipy import optimize, special

from riser_monitor.physics.linear import floquet
from riser_monitor.physics.linear.modes import compute_modes
from riser_monitor.physics.model.params import RiserParams
from riser_monitor.physics.nonlinear.scheme_names import DEFAULT_SCHEME

P = RiserParams()


@pytest.mark.parametrize("omega, amplitude, a1", [
    (1.6, 3.0, 13.5e3),      # paper Fig. 6: classical parametric resonance, unstable
    (0.35, 1.2, 6.75e3),
    (0.9, 4.5, 27.0e3),
    (2.1, 0.7, 0.0),         # undamped
])
def test_fast_half_period_method_equals_plain_integration_of_eq_9(omega, amplitude, a1):
    p = P.replace(a1=a1)
    system = floquet.HillSystem(p, 6)
    fast = floquet.max_multiplier(p, omega, amplitude, 6, system=system)
    ref = floquet.max_multiplier(p, omega, amplitude, 6, method="reference", system=system)
    assert fast.max_multiplier == pytest.approx(ref.max_multiplier, rel=1e-7)
    # the whole spectrum, not only its largest member
    assert np.allclose(np.sort(np.abs(fast.multipliers)), np.sort(np.abs(ref.multipliers)),
                       rtol=1e-6, atol=1e-9)


def test_paper_fig6_point_is_unstable_and_a_small_heave_is_stable():
    assert not floquet.max_multiplier(P, 1.6, 3.0, 10).stable
    calm = floquet.max_multiplier(P, 1.6, 0.2, 10)
    assert calm.stable and calm.max_multiplier < 1


def _mathieu_max_multiplier(a_m, q_m):
    # p'' + (a - 2 q cos 2s) p = 0 is the kernel's p'' + (w2 + e cos(Omega s)) p = 0 with
    # Omega = 2, w2 = a, e = -2 q (single mode, G = 1, no damping)
    best, _ = floquet.hill_max_multipliers(np.array([a_m]), np.array([[1.0]]),
                                           np.array([-2.0 * q_m]), 2.0, 400)
    return best[0]


@pytest.mark.parametrize("q", [0.5, 1.0, 2.0])
def test_single_mode_reproduces_mathieu_tongue_boundaries(q):
    """First tongue: b_1(q) < a < a_1(q); second: b_2(q) < a < a_2(q) (scipy.special)."""
    a0 = float(special.mathieu_a(0, q))
    a1, b1 = float(special.mathieu_a(1, q)), float(special.mathieu_b(1, q))
    a2, b2 = float(special.mathieu_a(2, q)), float(special.mathieu_b(2, q))
    b3 = float(special.mathieu_b(3, q))
    # (tongue, stable gap below it, stable gap above it)
    for (lo, hi), below, above in (((b1, a1), a0, b2), ((b2, a2), a1, b3)):
        mid = 0.5 * (lo + hi)
        assert _mathieu_max_multiplier(mid, q) > 1 + 1e-3          # inside: unstable
        assert _mathieu_max_multiplier(0.5 * (below + lo), q) < 1 + 1e-9   # gaps: stable
        assert _mathieu_max_multiplier(0.5 * (hi + above), q) < 1 + 1e-9
        g = lambda a: _mathieu_max_multiplier(a, q) - 1.0 - 1e-6    # noqa: E731
        left = optimize.brentq(g, 0.5 * (below + lo), mid, xtol=1e-12)
        right = optimize.brentq(g, mid, 0.5 * (hi + above), xtol=1e-12)
        assert left == pytest.approx(lo, abs=1e-6)
        assert right == pytest.approx(hi, abs=1e-6)


def _nearest_distance(multipliers, reference):
    """max over ``reference`` of the distance to the nearest of ``multipliers``."""
    return max(float(np.min(np.abs(multipliers - r))) for r in reference)


def test_damping_scales_multipliers_by_exp_minus_c_t_over_2():
    """Reformulation 1 (module docstring): q = exp(-c t/2) p turns eq. (9) into the undamped Hill
    system with omega_n^2 - c^2/4, so the multipliers of (9) are exp(-c T/2) times the Hill
    system's.  Two DOP853 integrations (rtol 1e-10) at A1 = 27e3, N = 4, in the fourth tongue
    (Omega = 2 omega_4, a = 2 m): the Hill system is unstable (|mu| 1.29), (9) stable (0.73), and
    every multiplier of (9) is exp(-c T/2) times one of the Hill system's (1e-9 of it; measured
    5e-12).  Liouville: det Phi(T) = exp(-N c T) (trace of (9)'s state matrix: -N c), 1 for the
    Hill system (measured 5e-12).  The fast method (the Hill system, then the factor) equals (9)."""
    import copy
    p1 = P.replace(a1=27.0e3)
    system = floquet.HillSystem(p1, 4)
    c = p1.linear_damping_per_s
    om, a = 2.0 * float(system.omega_n[3]), 2.0
    period = 2.0 * math.pi / om
    hill_system = copy.copy(system)
    hill_system.omega_n = np.sqrt(system.omega_n**2 - 0.25 * c**2)
    hill_system.damping_per_s = 0.0
    mono = floquet.reference_monodromy(p1, om, a, 4, system=system)
    hill_mono = floquet.reference_monodromy(p1, om, a, 4, system=hill_system)
    assert np.linalg.det(mono) == pytest.approx(math.exp(-4 * c * period), rel=1e-9)
    assert np.linalg.det(hill_mono) == pytest.approx(1.0, rel=1e-9)
    mu, hill = np.linalg.eigvals(mono), np.linalg.eigvals(hill_mono)
    d = math.exp(-0.5 * c * period)
    assert np.max(np.abs(hill)) > 1.2 and np.max(np.abs(mu)) < 0.8       # damping stabilizes the tongue
    assert _nearest_distance(mu, d * hill) < 1e-9 * d
    assert floquet.max_multiplier(p1, om, a, 4, system=system).max_multiplier == pytest.approx(
        np.max(np.abs(mu)), rel=1e-7)


def _coarse_unstable_count(p, n_modes=8):
    om = np.linspace(0.1, 2.2, 43)
    am = np.linspace(0.0, 3.0, 13)          # below static buckling (3.21 m)
    grid = floquet.stability_map(p, om, am, n_modes, progress=False)
    return int(grid.variables["unstable"].sum())


def test_instability_zones_shrink_as_linear_damping_a1_grows():
    counts = [_coarse_unstable_count(P.replace(a1=a1)) for a1 in (6.75e3, 13.5e3, 27.0e3)]
    assert counts[0] > counts[1] > counts[2]


def test_instability_zones_grow_with_compensator_stiffness():
    k0 = P.k_n_m
    counts = [_coarse_unstable_count(P.replace(compensator_stiffness_n_m=f * k0))
              for f in (0.5, 1.0, 2.0)]
    assert counts[0] < counts[1] < counts[2]


def test_first_order_tongues_sit_at_twice_the_natural_frequencies():
    p = P.replace(a1=6.75e3)
    n_modes = 10
    system = floquet.HillSystem(p, n_modes)
    wn = compute_modes(p, n_modes).omega_rad_s
    w2 = system.omega_n**2 - 0.25 * system.damping_per_s**2
    G = system.coupling(1.0)
    for n in range(2, 9):                        # 2 omega_n inside [0.1, 2.2]
        om = np.linspace(1.8 * wn[n - 1], 2.2 * wn[n - 1], 81)
        mm = []
        for o in om:
            best, _ = floquet.hill_max_multipliers(
                w2, G, np.array([system.eps_per_m * 1.0]), o,
                system.steps_per_half_period(o, 1.0, G))
            mm.append(best[0] * math.exp(-math.pi * system.damping_per_s / o))
        mm = np.array(mm)
        peak = om[np.argmax(mm)]
        assert peak == pytest.approx(2 * wn[n - 1], rel=0.01), n
        if n >= 5:      # at a = 1 m the damping threshold is exceeded from mode 5 upwards
            assert mm.max() > 1, n
        if n <= 6:      # the tongue closes within +-10 % (higher ones merge with neighbours)
            assert mm[0] < 1 and mm[-1] < 1, n


def test_step_size_is_accurate_against_adaptive_dop853():
    rng = np.random.default_rng(7)
    system = floquet.HillSystem(P, 8)
    for om, a in zip(rng.uniform(0.1, 2.2, 4), rng.uniform(0.0, 5.0, 4)):
        fast = floquet.max_multiplier(P, om, a, 8, system=system).max_multiplier
        ref = floquet.max_multiplier(P, om, a, 8, method="reference", system=system).max_multiplier
        assert abs(fast - ref) / ref < 1e-6


@pytest.mark.parametrize("a1, n_modes, points", [
    (0.0, 8, [(0.135, 1.25), (0.14, 2.0)]),                   # undamped: second tongue of mode 1, unstable
    (13.5e3, 10, [(0.1, 1.0), (0.15, 2.5), (0.2, 1.5)]),     # Table 1 riser: stable, elliptic multipliers
])
def test_step_rule_sets_the_step_at_low_omega_and_is_accurate_against_adaptive_dop853(a1, n_modes, points):
    """At low Omega the half period is long and STEP_PHASE_RAD (0.8 rad of the fastest effective
    frequency per step), not the MIN_STEPS floor, sets the RK8 step: 36-60 steps here.  Against
    eq. (9) integrated by adaptive DOP853 (rtol 1e-10): the undamped riser's |mu|max (> 1, in the
    tongue Omega ~ omega_1 that only the undamped riser has at low Omega) within 1e-6 (measured
    <= 1.7e-7), and every multiplier of the damped riser within 2e-6 of exp(-c T/2) (measured
    <= 5e-7; there |mu|max is exp(-c T/2) for any step, the phases are what the step moves)."""
    p = P.replace(a1=a1)
    system = floquet.HillSystem(p, n_modes)
    for om, a in points:
        fast = floquet.max_multiplier(p, om, a, n_modes, system=system)
        ref = floquet.max_multiplier(p, om, a, n_modes, method="reference", system=system)
        d = math.exp(-0.5 * p.linear_damping_per_s * 2 * math.pi / om)
        assert (ref.max_multiplier > 1.001) if a1 == 0 else (ref.max_multiplier == pytest.approx(d, rel=1e-8))
        assert fast.max_multiplier == pytest.approx(ref.max_multiplier, rel=1e-6), (om, a)
        assert _nearest_distance(fast.multipliers, ref.multipliers) < 2e-6 * d, (om, a)
        assert system.steps_per_half_period(om, a)[0] > 2.5 * floquet.MIN_STEPS, (om, a)


def test_bad_input_is_refused():
    with pytest.raises(ValueError, match="omega_rad_s"):
        floquet.max_multiplier(P, -1.0, 1.0, 4)
    with pytest.raises(ValueError, match="amplitude_m"):
        floquet.max_multiplier(P, 1.0, float("nan"), 4)
    with pytest.raises(ValueError, match="n_modes"):
        floquet.HillSystem(P, 0)


def test_without_damping_tongues_begin_at_the_horizontal_axis():
    """Paper section 3.3: 'In the absence of damping the instability zones would begin at the
    horizontal axis' -- a 2 cm heave destabilizes the undamped riser at Omega = 2 omega_3."""
    undamped, damped = P.replace(a1=0.0), P
    n_modes = 6
    w3 = compute_modes(P, n_modes).omega_rad_s[2]
    om = np.linspace(1.99 * w3, 2.01 * w3, 41)
    system0 = floquet.HillSystem(undamped, n_modes)
    mm0 = [floquet.max_multiplier(undamped, o, 0.02, n_modes, system=system0).max_multiplier
           for o in om]
    assert max(mm0) > 1 + 1e-4
    system1 = floquet.HillSystem(damped, n_modes)
    assert all(floquet.max_multiplier(damped, o, 0.02, n_modes, system=system1).stable for o in om)


def test_depth_varying_tension_model_goes_through_the_seam():
    """For a model with g(z, Omega) != 1, G is rebuilt per Omega; fast == reference still."""
    from riser_monitor.physics.model.tension import tension_model_for
    p = P.replace(tension_model="extensible")
    try:
        tension_model_for(p)
    except ValueError:
        pytest.skip("extensible tension model not available")
    system = floquet.HillSystem(p, 6)
    assert not np.allclose(system.coupling(0.5), system.coupling(2.0))
    fast = floquet.max_multiplier(p, 1.6, 3.0, 6, system=system)
    ref = floquet.max_multiplier(p, 1.6, 3.0, 6, method="reference", system=system)
    assert fast.tension_model == "extensible"
    assert fast.max_multiplier == pytest.approx(ref.max_multiplier, rel=1e-7)


def test_linearized_fd_floquet_agrees_with_the_modal_one_where_the_modes_suffice():
    """Floquet of the linearized finite-difference system (no truncation, S = 400, the live
    simulator's fourth-order operator) against the Galerkin system (N = 16), within 0.5 %: the
    Fig. 6 resonance by power iteration (one dominant real multiplier), and a stable point
    (1.0 rad/s, 1.0 m) by the eigen-solve: there every multiplier is elliptic, of modulus exactly
    d = exp(-c T / 2), so no power iteration settles (three block estimates do not agree within
    400 periods) and ARPACK hands over to the dense monodromy; |mu|max = d to 1e-9."""
    from riser_monitor.physics.linear.fd_floquet import fd_leading_multipliers, fd_max_multiplier
    p = RiserParams()
    fd = fd_max_multiplier(p, 1.6, 3.0, 400)
    assert fd.converged and fd.max_multiplier == pytest.approx(
        floquet.max_multiplier(p, 1.6, 3.0).max_multiplier, rel=5e-3)
    assert not fd_max_multiplier(p, 1.0, 1.0, 400).converged
    stable = fd_leading_multipliers(p, 1.0, 1.0, 400)
    assert stable.method == "dense"
    assert stable.max_multiplier == pytest.approx(stable.damping_modulus, rel=1e-9)
    assert stable.max_multiplier == pytest.approx(floquet.max_multiplier(p, 1.0, 1.0).max_multiplier, rel=5e-3)


def test_linearized_fd_floquet_sees_the_local_buckling_instability_that_16_modes_miss():
    """a = 4 m > a_cr, Omega = 0.2 rad/s: the FD system is unstable (|mu| ~ 1.15), N = 16 says
    stable (0.58): the default modal map is a lower bound on instability there (issue 12)."""
    from riser_monitor.physics.linear.fd_floquet import fd_max_multiplier
    p = RiserParams()
    fd = fd_max_multiplier(p, 0.2, 4.0, 400)
    assert fd.converged and not fd.stable and fd.max_multiplier > 1.1
    assert floquet.max_multiplier(p, 0.2, 4.0).max_multiplier < 1.0


@pytest.mark.parametrize("scheme", ["verlet4", "verlet"])
def test_compiled_fd_power_iteration_is_the_simulator_power_iteration(scheme):
    """``fd_max_multipliers`` (compiled linear kernel, many amplitudes at once) runs the same
    steps from the same start as ``fd_max_multiplier`` (through RiserSimulator): same |mu|,
    same number of periods, same stop (S = 100 to keep it cheap; rel. 1e-9), for the default
    fourth-order operator and the paper's second-order one: at 4.0 m three block estimates agree
    (status 1); at 1.0 m every multiplier is elliptic (|mu| = d), so neither settles in 400 periods."""
    from riser_monitor.physics.linear.fd_floquet import fd_max_multiplier, fd_max_multipliers
    p = RiserParams()
    amps = [1.0, 4.0]
    row = fd_max_multipliers(p, 0.4, amps, 100, scheme=scheme)
    assert row.status.tolist() == [0, 1]
    for j, a in enumerate(amps):
        one = fd_max_multiplier(p, 0.4, a, 100, scheme=scheme)
        assert row.max_multiplier[j] == pytest.approx(one.max_multiplier, rel=1e-9)
        assert row.periods[j] == one.periods and bool(row.status[j]) == one.converged


def test_linear_fourth_order_period_is_the_simulators_force_bit_for_bit():
    """The FD cells' fourth-order period map (``_advance_period4``, w kept odd-padded, tension
    formed in the flux loop) does the operations of the simulator's ``fourth_order._force4``
    with the linear Verlet steps on every value in the same order: the same state bit for bit
    after one period (S = 24, Omega = 0.9 rad/s, a = 4.2 m)."""
    from riser_monitor.physics.linear import fd_floquet
    from riser_monitor.physics.nonlinear.fourth_order import _force4
    lin = fd_floquet._LinearScheme.build(RiserParams(), 0.9, 4.2, 24, 0.9, 5.0, 3, "test", "verlet4")
    order, b4, tc, t0h, ssd, damp_half, damp_full, dt, h_unit = lin.coefficients
    assert order == 4
    S = lin.segments
    w, v = lin.w0.copy(), lin.v0.copy()
    fd_floquet._advance_period(*lin.coefficients, 4.2, w, v, np.zeros(S + 1), np.empty(S))
    rw, rv, acc = lin.w0.copy(), lin.v0.copy(), np.zeros(S + 1)
    work = (np.empty(S + 5), np.empty(S + 1), np.empty(S + 5), np.empty(S), np.empty(S + 2))
    _force4(rw, t0h + ssd * (4.2 * h_unit[0]), b4, tc, *work, acc)
    for i in range(h_unit.size - 1):
        de = damp_half if i == 0 else damp_full
        rv[1:S] = rv[1:S] * de + 0.5 * dt * acc[1:S]
        rw[1:S] += dt * rv[1:S]
        _force4(rw, t0h + ssd * (4.2 * h_unit[i + 1]), b4, tc, *work, acc)
        rv[1:S] += 0.5 * dt * acc[1:S]
    rv[1:S] *= damp_half
    assert np.array_equal(w, rw) and np.array_equal(v, rv)
    assert np.max(np.abs(w)) > 0.01                                  # a real state, not zeros


def test_converged_map_says_unstable_where_sixteen_modes_say_stable_above_a_cr():
    """Issue 12's cell (0.2 rad/s, 4.5 m, A1 = 13.5e3): N = 16 gives |mu| = 0.987 (stable),
    the linearized FD system 3.45-3.48 (unstable; fourth order, S = 400, power iteration to rtol
    1e-3 at cfl 0.2-0.9, docs/physics-stability.md section 5); the default (converged) chart uses
    FD there and the modal value below a_cr (Fig. 6 point, 1.297).  The chart's power iteration
    stops at the verdict (status 2, once |ln mu| is FD_VERDICT_FACTOR = 10 times its last block
    changes): the shipped chart's 3.58, within a tenth of ln mu of the converged value."""
    from riser_monitor.maps.stability_maps import FD_VERDICT_FACTOR, converged_floquet_map
    g = converged_floquet_map(RiserParams(), [0.2, 1.6], [3.0, 4.5], progress=False)
    v = g.variables
    assert v["fd_cell"].tolist() == [[0, 1], [0, 0]]          # a > a_cr and Omega <= 1 only
    assert v["max_multiplier_modal"][0, 1] < 1.0 and v["unstable"][0, 1] == 1
    assert v["fd_converged"][0, 1] == 2                       # verdict-stopped
    assert abs(math.log(v["max_multiplier"][0, 1] / 3.47)) < math.log(3.47) / FD_VERDICT_FACTOR
    assert v["max_multiplier"][0, 1] == pytest.approx(3.58, rel=2e-3)      # the shipped chart's value
    assert v["max_multiplier"][1, 0] == pytest.approx(1.297, rel=2e-3) and v["unstable"][1, 0] == 1
    assert g.metadata["map_method"] == "converged" and g.metadata["fd_segments"] == 400
    assert g.metadata["fd_scheme"] == DEFAULT_SCHEME == "verlet4"     # the live simulator's operator


def test_the_converged_chart_does_not_depend_on_how_many_worker_processes_compute_it():
    """Issue 12 (speed): each FD row (its power iteration, then its cells' eigen-solves) is
    computed whole by one spawned worker held to one thread, so 1 and 2 workers give the same
    chart bit for bit, power-iteration and eigen-solved cells alike.  In this process
    (workers = 0, its own BLAS threads under ARPACK) the verdicts and statuses are the same and
    |mu| within rel. 1e-9.  Every worker, also one started for a later job, sees the one-thread
    settings, and they do not leak into this process's environment."""
    import os
    from riser_monitor.maps.stability_maps import (_WORKER_THREAD_VARIABLES, converged_floquet_map,
                                                   in_fd_workers)
    before = {k: os.environ.get(k) for k in _WORKER_THREAD_VARIABLES}
    seen = list(in_fd_workers(os.getenv, list(_WORKER_THREAD_VARIABLES) * 3, 2))
    assert seen == ["1"] * (3 * len(_WORKER_THREAD_VARIABLES))
    om, am = [0.2, 0.36, 0.85, 1.6], [3.0, 3.4, 3.75, 4.45]
    charts = {w: converged_floquet_map(RiserParams(), om, am, progress=False, workers=w) for w in (0, 1, 2)}
    one = charts[1].variables
    status = one["fd_converged"][one["fd_cell"] == 1]
    assert {1, 2, 3} <= set(status.tolist())        # both power-iteration stops and the eigen-solve
    for name, values in one.items():
        assert np.array_equal(charts[2].variables[name], values), name
        if name != "max_multiplier":
            assert np.array_equal(charts[0].variables[name], values), name
    assert np.allclose(charts[0].variables["max_multiplier"], one["max_multiplier"], rtol=1e-9, atol=0)
    for key in ("fd_eigen_cells", "fd_verdict_only_cells", "fd_unconverged_cells"):
        assert charts[0].metadata[key] == charts[1].metadata[key] == charts[2].metadata[key], key
    assert charts[1].metadata["fd_eigen_cells"] > 0 and charts[2].metadata["fd_workers"] == 2
    assert {k: os.environ.get(k) for k in _WORKER_THREAD_VARIABLES} == before
    with pytest.raises(ValueError, match="workers"):
        converged_floquet_map(RiserParams(), om, am, progress=False, workers=-1)


def test_eigen_solve_of_the_period_map_settles_where_power_iteration_does_not():
    """Issue 12: at (0.2 rad/s, 3.75 m, A1 = 13.5e3, S = 40) the two dominant multipliers of the
    linearized FD scheme have equal modulus (a complex pair, 0.449), so the power iteration has
    not settled after 120 periods; ARPACK on the one-period map gives |mu|max equal to the
    eigenvalues of the dense monodromy (rel. 1e-9), and where the power iteration does converge
    ((0.6, 4.25): 1.504) it agrees within its rtol.  The scheme is conformally symplectic:
    sum ln|mu_i| = 2 (S - 1) ln d, d = exp(-c T / 2) (rel. 1e-9), with either operator (both
    symmetric).  The cells' numbers are the paper's second-order operator's."""
    from riser_monitor.physics.linear.fd_floquet import fd_leading_multipliers, fd_max_multipliers
    p = RiserParams()
    four = fd_leading_multipliers(p, 0.2, 3.75, 40, dense=True, n_multipliers=78, cfl=0.9,
                                  design_heave_m=5.0, scheme="verlet4")
    assert np.sum(np.log(np.abs(four.multipliers))) == pytest.approx(
        78 * math.log(four.damping_modulus), rel=1e-9)
    kw = dict(cfl=0.9, design_heave_m=5.0, scheme="verlet")
    slow = fd_max_multipliers(p, 0.2, [3.75], 40, max_periods=120, **kw)
    assert slow.status[0] == 0 and slow.periods[0] == 120
    arnoldi = fd_leading_multipliers(p, 0.2, 3.75, 40, **kw)
    dense = fd_leading_multipliers(p, 0.2, 3.75, 40, dense=True, n_multipliers=78, **kw)
    assert arnoldi.method == "arnoldi" and dense.method == "dense" and dense.periods == 78
    assert arnoldi.max_multiplier == pytest.approx(dense.max_multiplier, rel=1e-9)
    assert abs(arnoldi.multipliers[1]) == pytest.approx(arnoldi.max_multiplier, rel=1e-6)
    assert arnoldi.stable and 0.4 < arnoldi.max_multiplier < 0.5
    log_det = np.sum(np.log(np.abs(dense.multipliers)))
    assert log_det == pytest.approx(78 * math.log(dense.damping_modulus), rel=1e-9)
    fast = fd_max_multipliers(p, 0.6, [4.25], 40, **kw)
    assert fast.status[0] == 1
    assert fd_leading_multipliers(p, 0.6, 4.25, 40, **kw).max_multiplier == pytest.approx(
        fast.max_multiplier[0], rel=1e-3)


def test_step_moves_a_low_omega_multiplier_as_far_as_its_condition_number_lets_it():
    """Issue 12: why the FD verdicts need a fine step at low Omega.  At (0.19 rad/s, 4.80 m,
    A1 = 27e3) the riser near the bed is compressed for a quarter of the period and the frozen
    buckling shapes grow by exp(Lambda), Lambda > 10; the one-period map then amplifies some state by
    sigma_max / |mu| > 1e5 while |mu| stays near 1, and the dominant eigenvalue is ill-conditioned
    (kappa = 1 / |y^H x| > 1e5).  Halving the step (cfl 0.3 -> 0.15, S = 200) moves |mu| by more
    than 2 % there, as the first-order perturbation y^H dP x / (y^H x) predicts (within 20 %).  At
    (0.80, 4.50), Lambda < 3 and kappa < 10: the same change of step moves |mu| by < 5e-4, again as
    predicted (within 5 %).  At S = 60 the dominant multiplier of the first cell is complex (about
    8i): a 5 % shorter step moves it as predicted within 5 % (the conjugations of y^H and of the
    projection on |mu| matter there)."""
    from riser_monitor.physics.linear.fd_floquet import fd_period_map_conditioning
    p = RiserParams().replace(a1=27.0e3)
    kw = dict(cfl=0.3, reference_cfl=0.15, design_heave_m=5.0)
    edge = fd_period_map_conditioning(p, 0.19, 4.80, 200, **kw)
    calm = fd_period_map_conditioning(p, 0.80, 4.50, 200, **kw)
    moved = edge.max_multiplier - abs(edge.reference_multiplier)
    assert edge.compression_exponent > 10 and edge.amplification > 1e5 and edge.condition_number > 1e5
    assert 0.5 < edge.max_multiplier < 2 and abs(moved) > 0.02 * edge.max_multiplier and edge.same_eigenvalue
    assert edge.first_order_change == pytest.approx(moved, rel=0.2)
    still = calm.max_multiplier - abs(calm.reference_multiplier)
    assert calm.compression_exponent < 3 and calm.condition_number < 10 and abs(still) < 5e-4
    assert calm.first_order_change == pytest.approx(still, rel=0.05)
    coarse = fd_period_map_conditioning(p, 0.19, 4.80, 60, cfl=0.3, reference_cfl=0.285, design_heave_m=5.0)
    assert abs(coarse.multiplier.imag) > 5 * abs(coarse.multiplier.real) and coarse.same_eigenvalue
    assert coarse.first_order_change == pytest.approx(coarse.max_multiplier - abs(coarse.reference_multiplier),
                                                      rel=0.05)
    with pytest.raises(ValueError, match="samples"):
        fd_period_map_conditioning(p, 0.8, 4.5, 20, samples=1)


@pytest.mark.parametrize("scheme", ["verlet4", "verlet"])
def test_frozen_buckling_growth_starts_at_the_static_buckling_amplitude_of_eq_18(scheme):
    """The frozen growth exponent Lambda (issue 12) is zero while the riser at maximum set-down is
    statically stable and positive once it buckles: it switches on between 0.99 and 1.01 a_cr
    (eq. 18, the Airy solution), for either FD operator at S = 100.  At 1.5 a_cr it equals its
    definition, int_0^T sqrt(max(0, -lambda_min(K/M))) dt with K/M the frozen stiffness at
    T_e = T_0 + k a sin(Omega t), integrated here over 1000 steps of the period (scipy's banded
    eigen-solver, no tabulation), within 5e-4 (measured 6e-5), at Omega = 1 and 0.25 rad/s (T 4x longer)."""
    from scipy.linalg import eigvals_banded
    from riser_monitor.physics.linear.buckling import critical_set_down_m
    from riser_monitor.physics.linear.fd_floquet import frozen_growth_exponents
    from riser_monitor.physics.nonlinear.fdm import discretization_for
    p = RiserParams()
    a_cr = critical_set_down_m(p)
    lam = frozen_growth_exponents(p, 1.0, [0.0, 0.99 * a_cr, 1.01 * a_cr, 1.5 * a_cr], 100, scheme=scheme)
    assert lam[0] == 0.0 and lam[1] == 0.0 and 0.0 < lam[2] < lam[3]
    d = discretization_for(p, 100, scheme)
    k_static = d.stiffness_matrix_banded(p.static_tension_n(d.z_half_m))
    k_heave = d.stiffness_matrix_banded(np.full(d.segments, p.k_n_m)) - d.stiffness_matrix_banded(np.zeros(d.segments))
    phase = np.linspace(0.0, 2.0 * math.pi, 1001)                 # Omega t over one period
    rate = [math.sqrt(max(0.0, -eigvals_banded(k_static + 1.5 * a_cr * math.sin(x) * k_heave, lower=False,
                                               select="i", select_range=(0, 0))[0]))
            for x in phase]                                       # K is linear in T; the same heaves at either Omega
    for om in (1.0, 0.25):
        direct = np.trapezoid(rate, phase / om)                   # dt over t = phase / Omega
        assert direct > 1.0
        assert frozen_growth_exponents(p, om, [1.5 * a_cr], 100, scheme=scheme)[0] == pytest.approx(direct, rel=5e-4)
    with pytest.raises(ValueError, match="amplitudes_m"):
        frozen_growth_exponents(p, 1.0, [-1.0], 100)


@pytest.mark.parametrize("n_modes", [5, 8])
def test_fast_kernel_equals_the_reference_kernel_bit_for_bit(n_modes):
    """Issue 12: the shipped modal kernel does the reference's floating-point operations in the
    same order, so multipliers and eigenvalues are identical (not merely close), threaded and
    serial, on a small chart that crosses tongues and the MIN_STEPS regime."""
    p = P.replace(a1=13.5e3)
    om, am = np.linspace(0.15, 2.2, 7), np.linspace(0.0, 5.0, 6)
    fast = floquet.stability_map(p, om, am, n_modes, progress=False)
    ref = floquet.stability_map(p, om, am, n_modes, progress=False, kernel="reference")
    assert np.array_equal(fast.variables["max_multiplier"], ref.variables["max_multiplier"])
    assert 0 < fast.variables["unstable"].sum() < fast.variables["unstable"].size
    hs = floquet.HillSystem(p, n_modes)
    w2 = hs.omega_n**2 - 0.25 * hs.damping_per_s**2
    G, eps = hs.coupling(0.4), hs.eps_per_m * am
    steps = hs.steps_per_half_period(0.4, am, G)
    for parallel in (True, False):
        a = floquet.hill_max_multipliers(w2, G, eps, 0.4, steps, parallel=parallel)
        b = floquet.hill_max_multipliers(w2, G, eps, 0.4, steps, parallel=parallel, kernel="reference")
        assert np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1])
    with pytest.raises(ValueError, match="kernel"):
        floquet.hill_max_multipliers(w2, G, eps, 0.4, steps, kernel="nope")


_COMPILED_APART = r"""
import glob, os, sys
import numba
import numpy as np
from riser_monitor.physics.linear import fd_floquet, floquet
from riser_monitor.physics.model.params import RiserParams

w2, G, eps = np.array([1.0, 4.0]), np.eye(2), np.array([0.1, 0.2, 0.3])


def fd_kernels(parallel):      # the power iteration and the period map (dense monodromy)
    fd_floquet.fd_max_multipliers(RiserParams(), 0.5, [3.5], 12, max_periods=12, parallel=parallel)
    fd_floquet.fd_leading_multipliers(RiserParams(), 0.5, 3.5, 6, dense=True, n_multipliers=2,
                                      parallel=parallel)


for kernel in ("fast", "reference"):
    floquet.hill_max_multipliers(w2, G, eps, 2.0, 12, parallel=False, kernel=kernel)
fd_kernels(parallel=False)
try:
    numba.threading_layer()
    sys.exit("the serial kernels started numba's thread pool")
except ValueError:
    pass                                   # not initialized: no parallel region ran
for kernel in ("fast", "reference"):
    floquet.hill_max_multipliers(w2, G, eps, 2.0, 12, parallel=True, kernel=kernel)
fd_kernels(parallel=True)
print("layer", numba.threading_layer())
index = sorted(os.path.basename(f) for f in glob.glob(os.path.join(os.environ["NUMBA_CACHE_DIR"], "**", "*.nbi"),
                                                     recursive=True))
print("index", " ".join(index))
"""


def test_serial_and_parallel_kernels_are_compiled_apart(tmp_path):
    """numba's disk cache keys an entry by function and signature, not by ``parallel``: one Python
    function compiled both ways shared an entry, and the first compile served both (the map
    kernel then ran on one core; worker processes could get the threaded one).  Fresh cache,
    serial first: the serial kernels (modal and FD) must not start a thread pool, the parallel
    ones must, and each has its own index file."""
    import os
    import subprocess
    import sys

    pkg_root = Path(floquet.__file__).resolve().parents[3]
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path),
           "PYTHONPATH": os.pathsep.join([str(pkg_root), os.environ.get("PYTHONPATH", "")])}
    out = subprocess.run([sys.executable, "-c", _COMPILED_APART], env=env, capture_output=True,
                         text=True, timeout=600)
    assert out.returncode == 0, out.stdout + out.stderr
    assert "layer " in out.stdout
    index = out.stdout.split("index ", 1)[1].split()
    for name in ("floquet._half_period_multipliers", "floquet._half_period_multipliers_serial",
                 "floquet._half_period_multipliers_reference",
                 "floquet._half_period_multipliers_reference_serial",
                 "fd_floquet._power_iteration_kernel", "fd_floquet._power_iteration_kernel_serial",
                 "fd_floquet._period_map_columns", "fd_floquet._period_map_columns_serial"):
        assert sum(f.startswith(f"{name}-") for f in index) == 1, index
