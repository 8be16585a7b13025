"""Extensible riser (issue 7): axial waves between the compensator spring and the fixed well head.

Oracles: the closed form is checked against its own ODE and boundary conditions (finite
differences and quadrature), against an independent boundary-value solution
(scipy.integrate.solve_bvp), and the modal time-domain model against the closed form after
integrating it with scipy.integrate.solve_ivp.  Heave positive up, z down from the top.
"""
import math

import numpy as np
import pytest
from scipy.integrate import solve_bvp, solve_ivp

from riser_monitor.physics.model.extensible import ExtensibleTension, axial_mode_roots
from riser_monitor.maps.store import GridMap, MapMismatchError
from riser_monitor.physics.model.params import RiserParams
from riser_monitor.physics.model.tension import InextensibleTension, tension_model_for

TABLE1 = RiserParams()
EXT = TABLE1.replace(tension_model="extensible")


def _ea_and_mass(p: RiserParams):
    """EA and axial mass per metre computed here from the diameters (independent of the model)."""
    area = math.pi / 4.0 * (p.outer_diameter_m**2 - p.inner_diameter_m**2)
    mass = p.steel_density_kg_m3 * area + p.internal_fluid_density_kg_m3 * math.pi / 4.0 * p.inner_diameter_m**2
    return p.youngs_modulus_pa * area, mass


def _compensator_spring(p: RiserParams) -> float:
    """k_c from 1/k = 1/k_c + L/EA: k (eq. 17) is compensator and riser in series."""
    ea, _ = _ea_and_mass(p)
    return 1.0 / (1.0 / p.k_n_m - p.length_m / ea)


# ---- the issue's figures ------------------------------------------------------------------
def test_axial_wave_speed_and_bottom_amplification_match_the_issue():
    model = tension_model_for(EXT)
    ea, mass = _ea_and_mass(EXT)
    assert model.wave_speed_m_s == pytest.approx(math.sqrt(ea / mass), rel=1e-12)
    assert model.wave_speed_m_s == pytest.approx(4300.0, rel=0.01)        # issue: c ~ 4300 m/s
    beta_l = 1.65 * EXT.length_m / model.wave_speed_m_s
    assert beta_l == pytest.approx(0.77, abs=0.005)                       # issue: beta L ~ 0.77
    g = model.harmonic_shape(np.array([0.0, EXT.length_m]), 1.65)
    assert g[1] / g[0] == pytest.approx(1.0 / math.cos(beta_l), rel=1e-12)
    assert g[1] / g[0] == pytest.approx(1.39, abs=0.005)                  # issue: ~1.39x at the bottom
    # relative to the paper's uniform k a: the top sees 3 % less, the sea bed 35 % more
    assert g[0] == pytest.approx(0.968, abs=0.001)
    assert g[1] == pytest.approx(1.346, abs=0.001)


def test_first_axial_resonance_lies_above_the_papers_frequency_range():
    model = tension_model_for(EXT)
    w1 = model.first_resonance_rad_s
    assert 2.2 < w1 < 4.0                     # 3.56 rad/s: 1.6x the top of the paper's range
    x = w1 * EXT.length_m / model.wave_speed_m_s
    ea, _ = _ea_and_mass(EXT)
    eps_c = _compensator_spring(EXT) * EXT.length_m / ea     # the compensator's own spring holds the top
    assert x * math.cos(x) + eps_c * math.sin(x) == pytest.approx(0.0, abs=1e-12)
    z = np.array([EXT.length_m])
    assert abs(model.harmonic_shape(z, w1 * (1 - 1e-6))[0]) > 1e4   # the standing wave blows up
    with pytest.raises(ValueError, match="axial resonance"):
        model.harmonic_shape(z, w1)


def test_mode_roots_are_the_roots_and_are_ordered():
    eps = 0.3
    x = axial_mode_roots(eps, 6)
    assert np.all(np.abs(x * np.cos(x) + eps * np.sin(x)) < 1e-11)
    assert np.all(np.diff(x) > 0)
    assert np.all((x > (np.arange(1, 7) - 0.5) * math.pi) & (x < np.arange(1, 7) * math.pi))


# ---- closed form ------------------------------------------------------------------------------
@pytest.mark.parametrize("omega", [0.3, 1.65, 2.2, 3.0])
def test_closed_form_satisfies_the_axial_wave_equation_and_its_boundary_conditions(omega):
    """T = k a g obeys T'' + beta^2 T = 0, T'(L) = 0 (u(L) = 0 => u_tt = EA u_zz / m = 0 there)
    and the spring top T(0) = k_c (a - u(0)) with u(0) = int_0^L T / EA dz (u = 0 at the bottom)."""
    model = tension_model_for(EXT)
    ea, _ = _ea_and_mass(EXT)
    L, k, kc = EXT.length_m, EXT.k_n_m, _compensator_spring(EXT)
    beta = omega / model.wave_speed_m_s
    z = np.linspace(0.0, L, 4001)
    dz = z[1] - z[0]
    g = model.harmonic_shape(z, omega)
    g_zz = (g[2:] - 2 * g[1:-1] + g[:-2]) / dz**2
    assert np.max(np.abs(g_zz + beta**2 * g[1:-1])) < 1e-6 * beta**2 * np.max(np.abs(g))
    g_z_bottom = (3 * g[-1] - 4 * g[-2] + g[-3]) / (2 * dz)
    assert abs(g_z_bottom) < 1e-6 * beta * np.max(np.abs(g))
    top_displacement_per_a = k / ea * np.trapezoid(g, z)       # u(0) / a
    assert k * g[0] == pytest.approx(kc * (1.0 - top_displacement_per_a), rel=1e-7)


@pytest.mark.parametrize("omega", [0.5, 1.65, 2.2])
def test_closed_form_matches_an_independent_boundary_value_solution(omega):
    """solve_bvp on U'' + beta^2 U = 0, U(L) = 0, -EA U'(0) = k_c (a - U(0)) (compensator spring k_c)."""
    ea, mass = _ea_and_mass(EXT)
    L, k, a = EXT.length_m, EXT.k_n_m, 1.0
    kc = _compensator_spring(EXT)
    beta2 = omega**2 * mass / ea

    def rhs(z, y):
        return np.vstack([y[1], -beta2 * y[0]])

    def bc(y0, yl):
        return np.array([-ea * y0[1] - kc * (a - y0[0]), yl[0]])

    z = np.linspace(0.0, L, 201)
    sol = solve_bvp(rhs, bc, z, np.zeros((2, z.size)), tol=1e-10, max_nodes=100000)
    assert sol.success
    tension = -ea * sol.sol(z)[1]                               # T_d = EA * strain = -EA u_z
    g = tension_model_for(EXT).harmonic_shape(z, omega)
    assert np.max(np.abs(tension - k * a * g)) < 1e-6 * k * a


# ---- limits -------------------------------------------------------------------------------
def test_extensible_tends_to_inextensible_as_ea_grows():
    z = np.linspace(0.0, TABLE1.length_m, 101)
    errors = []
    for scale in (1e2, 1e4, 1e6):
        p = EXT.replace(youngs_modulus_pa=TABLE1.youngs_modulus_pa * scale)
        model = tension_model_for(p)
        errors.append(max(np.max(np.abs(model.harmonic_shape(z, om) - 1.0)) for om in (0.1, 1.0, 2.2)))
    assert errors[-1] < 1e-6                  # EA x 1e6: |g - 1| < 1e-6 over 0.1..2.2 rad/s
    # first order in 1/EA: each factor 100 in EA gains a factor ~100
    assert errors[0] / errors[1] == pytest.approx(100.0, rel=0.05)
    assert errors[1] / errors[2] == pytest.approx(100.0, rel=0.05)


def test_low_frequency_limit_is_the_papers_quasi_static_tension():
    """Omega -> 0: g -> 1 (k = L W_a / a_c is the tuned total stiffness of compensator and riser).

    Expanding the closed form for small x = beta L:
    g - 1 = x^2 [(1/2 - eps/3) - (1 - z/L)^2 / 2] + O(x^4), so max_z |g - 1| <= x^2 / 2.
    Table 1: x = 4.65e-3 at 0.01 rad/s, bound 1.08e-5 (the brief's 1e-3 is far looser)."""
    ea, mass = _ea_and_mass(EXT)
    model = tension_model_for(EXT)
    z = np.linspace(0.0, EXT.length_m, 51)
    assert np.max(np.abs(model.harmonic_shape(z, 0.0) - 1.0)) < 1e-15          # exact at rest
    errors = []
    for omega in (1e-2, 1e-3):
        x = omega * EXT.length_m * math.sqrt(mass / ea)
        err = np.max(np.abs(model.harmonic_shape(z, omega) - 1.0))
        assert err <= 0.5 * x**2 * (1.0 + 1e-3)
        errors.append(err)
    assert errors[0] < 1e-3
    assert errors[0] / errors[1] == pytest.approx(100.0, rel=1e-3)             # O(Omega^2)
    # a stiffer compensator (larger k L / EA) keeps the limit: g(., 0) = 1 for any k < EA / L
    stiff = tension_model_for(EXT.replace(compensator_stiffness_n_m=0.5 * ea / EXT.length_m))
    assert np.max(np.abs(stiff.harmonic_shape(z, 1e-3) - 1.0)) < 1e-6


def test_compensator_spring_from_the_total_stiffness_and_refusal_without_one():
    model = tension_model_for(EXT)
    ea, _ = _ea_and_mass(EXT)
    kc = _compensator_spring(EXT)
    assert model.compensator_spring_n_m == pytest.approx(kc, rel=1e-12)
    assert kc / EXT.k_n_m == pytest.approx(1.145, abs=0.001)               # Table 1: 1 / (1 - 0.1265)
    for k in (ea / EXT.length_m, 2.0 * ea / EXT.length_m):
        with pytest.raises(ValueError, match="compensator_stiffness_n_m"):
            tension_model_for(EXT.replace(compensator_stiffness_n_m=k))


def test_static_buckling_with_the_extensible_riser_equals_the_papers():
    """Quasi-statically both models carry T_d = k h, so the static-buckling set-down is the
    same (paper section 3: 3.14 m; the eigen method of buckling.py gives 3.214 m)."""
    from riser_monitor.physics.linear.buckling import critical_set_down_m

    ext = critical_set_down_m(EXT, method="eigen")
    inext = critical_set_down_m(TABLE1, method="eigen")
    assert ext == pytest.approx(inext, rel=0.005)
    assert inext == pytest.approx(3.214, abs=0.005)


# ---- time domain ----------------------------------------------------------------------------
def test_quasi_static_heave_is_exact_with_any_number_of_modes():
    z = np.linspace(0.0, EXT.length_m, 41)
    for n in (0, 1, 3):
        ss = ExtensibleTension(EXT, n_modes=n).axial_state_space(z)
        h = 2.5
        x_static = np.linalg.solve(ss.a, -ss.b * h) if n else np.zeros(0)
        tension = ss.tension_n(x_static, h)
        expected = EXT.k_n_m * h          # the quasi-static tension change is the paper's k h
        assert np.max(np.abs(tension / expected - 1.0)) < 1e-12


def test_modal_truncation_converges_to_the_closed_form():
    z = np.linspace(0.0, EXT.length_m, 201)
    g = tension_model_for(EXT).harmonic_shape(z, 2.2)
    errors = []
    for n in (1, 2, 4, 8, 16):
        series = ExtensibleTension(EXT, n_modes=n).steady_state_shape(z, 2.2)
        errors.append(np.max(np.abs(series - g)) / np.max(np.abs(g)))
    assert all(e1 > e2 for e1, e2 in zip(errors, errors[1:]))
    assert errors[2] < 1.1e-3                  # the default 4 modes: 0.1 % at 2.2 rad/s
    order = math.log(errors[3] / errors[4]) / math.log(2.0)
    assert 1.7 < order < 2.3                   # tail of the series ~ N^-2


@pytest.mark.parametrize("omega", [1.65, 2.2])
def test_time_domain_steady_state_equals_the_frequency_domain_solution(omega):
    """Integrate x' = A x + b a sin(Omega t) from rest until the transient (zeta = 0.02) has died,
    fit T_d(z, t) = P sin + Q cos over the last periods.  The amplitude |P + iQ| equals the
    undamped closed form k a |g| within 1 %; P and Q equal the damped state-space frequency
    response C (i Omega - A)^-1 b + D within 1e-5 (the damping lag: Q is a few % of P)."""
    model = tension_model_for(EXT)
    z = np.linspace(0.0, EXT.length_m, 21)
    ss = model.axial_state_space(z)
    a = 3.0
    t_end = 250.0                               # mode 1 decays as exp(-zeta w1 t) = exp(-17.7)
    period = 2 * math.pi / omega
    t_eval = np.linspace(t_end - 5 * period, t_end, 400)
    sol = solve_ivp(lambda t, x: ss.a @ x + ss.b * a * math.sin(omega * t), (0.0, t_end),
                    np.zeros(ss.n_states), method="DOP853", rtol=1e-9, atol=1e-12, t_eval=t_eval)
    assert sol.success
    tension = ss.c @ sol.y + np.outer(ss.d, a * np.sin(omega * sol.t))       # (nz, nt)
    basis = np.vstack([np.sin(omega * sol.t), np.cos(omega * sol.t)]).T
    (p_sin, q_cos), *_ = np.linalg.lstsq(basis, tension.T, rcond=None)
    expected = EXT.k_n_m * a * model.harmonic_shape(z, omega)
    scale = np.max(np.abs(expected))
    assert np.max(np.abs(np.hypot(p_sin, q_cos) - np.abs(expected))) < 0.01 * scale
    response = ss.c @ np.linalg.solve(1j * omega * np.eye(ss.n_states) - ss.a, ss.b) + ss.d
    assert np.max(np.abs(p_sin - a * response.real)) < 1e-5 * scale
    assert np.max(np.abs(q_cos - a * response.imag)) < 1e-5 * scale


def test_time_domain_tends_to_the_inextensible_state_space_as_ea_grows():
    z = np.linspace(0.0, TABLE1.length_m, 11)
    stiff = ExtensibleTension(EXT.replace(youngs_modulus_pa=2.1e17), n_modes=4).axial_state_space(z)
    x_static = np.linalg.solve(stiff.a, -stiff.b * 1.0)
    rigid = InextensibleTension(TABLE1).axial_state_space(z)
    assert np.max(np.abs(stiff.tension_n(x_static, 1.0) / rigid.tension_n(np.zeros(0), 1.0) - 1)) < 1e-6


# ---- registry and maps ------------------------------------------------------------------------
def test_registered_model_is_picked_from_the_parameters():
    model = tension_model_for(TABLE1.replace(tension_model="extensible"))
    assert isinstance(model, ExtensibleTension)
    assert model.name == "extensible"
    assert isinstance(tension_model_for(TABLE1), InextensibleTension)


def test_maps_carry_the_tension_model_and_are_refused_for_the_other(tmp_path):
    assert TABLE1.fingerprint() != EXT.fingerprint()
    om, am = np.array([0.5, 1.0]), np.array([0.0, 1.0, 2.0])
    grid = GridMap(kind="floquet", omega_rad_s=om, amplitude_m=am,
                   variables={"x": np.zeros((2, 3))}, params=EXT)
    path = grid.save(tmp_path / "ext.nc")
    loaded = GridMap.load(path, expected=EXT)
    assert loaded.params.tension_model == "extensible"
    with pytest.raises(MapMismatchError, match="tension_model"):
        GridMap.load(path, expected=TABLE1)
    GridMap(kind="floquet", omega_rad_s=om, amplitude_m=am, variables={"x": np.zeros((2, 3))},
            params=TABLE1).save(tmp_path / "inext.nc")
    with pytest.raises(MapMismatchError):
        GridMap.load(tmp_path / "inext.nc", expected=EXT)


def test_bad_model_options_are_rejected_with_their_name():
    with pytest.raises(ValueError, match="n_modes"):
        ExtensibleTension(EXT, n_modes=-1)
    with pytest.raises(ValueError, match="damping_ratio"):
        ExtensibleTension(EXT, damping_ratio=1.5)


def _heave(t):
    """An irregular, smoothly started heave [m]: three components, ramped in over 20 s."""
    ramp = np.where(t < 20.0, np.sin(0.5 * np.pi * np.minimum(t, 20.0) / 20.0) ** 2, 1.0)
    return ramp * (1.5 * np.sin(0.6 * t) + 1.0 * np.sin(1.3 * t + 0.4) + 0.6 * np.sin(2.1 * t + 1.1))


def test_modal_model_matches_a_finite_difference_rod_for_irregular_heave():
    """Second method: the axial rod discretized by finite differences (S = 50 segments; the
    top node carries half a cell and the spring), both undamped, driven by the same irregular
    heave from rest for 60 s.  Tension at the cell midpoints agrees within 0.2 % of its maximum
    (measured 5.2e-4 with the default 4 modes, 1.4e-4 with 8; S = 200 changes it by < 1e-5)."""
    p = EXT
    ea, mass = _ea_and_mass(p)
    L, k, S = p.length_m, p.k_n_m, 50
    kc = _compensator_spring(p)
    dz = L / S
    # unknowns u_0..u_{S-1} (u_S = 0 at the well head), upward
    def rhs(t, y):
        u, v = y[:S], y[S:]
        up = np.append(u[1:], 0.0)
        acc = np.empty(S)
        acc[1:] = ea * (up[1:] - 2 * u[1:] + u[:-1]) / dz**2 / mass
        acc[0] = (kc * (_heave(t) - u[0]) + ea * (u[1] - u[0]) / dz) / (0.5 * mass * dz)
        return np.concatenate([v, acc])

    t_eval = np.linspace(30.0, 60.0, 301)
    fd = solve_ivp(rhs, (0.0, 60.0), np.zeros(2 * S), method="DOP853", rtol=1e-8, atol=1e-10,
                   t_eval=t_eval)
    assert fd.success
    u = np.vstack([fd.y[:S], np.zeros((1, t_eval.size))])
    tension_fd = -ea * np.diff(u, axis=0) / dz                     # at z_{i+1/2}
    z_mid = (np.arange(S) + 0.5) * dz
    ss = ExtensibleTension(p, damping_ratio=0.0).axial_state_space(z_mid)
    modal = solve_ivp(lambda t, x: ss.a @ x + ss.b * _heave(t), (0.0, 60.0), np.zeros(ss.n_states),
                      method="DOP853", rtol=1e-9, atol=1e-12, t_eval=t_eval)
    tension_modal = ss.c @ modal.y + np.outer(ss.d, _heave(t_eval))
    scale = np.max(np.abs(tension_fd))
    assert np.max(np.abs(tension_modal - tension_fd)) < 0.002 * scale
    # and both differ clearly from the inextensible k h(t) (the effect is not below the tolerance)
    assert np.max(np.abs(tension_fd - k * _heave(t_eval))) > 0.1 * scale


def test_nonlinear_simulator_carries_the_depth_varying_tension():
    """Through the seam, physics/nonlinear/fdm.py's simulator sees T_d(z, t) = k a g(z) sin(Omega t):
    after the axial transient, its dynamic-tension profile has the closed-form amplitude (1 %)
    and grows toward the sea bed as 1 / cos(beta L) (not uniform as for the paper's riser)."""
    from riser_monitor.physics.nonlinear.fdm import RiserSimulator

    a, omega = 2.0, 1.65
    sim = RiserSimulator(EXT, segments=50, initial_amplitude=0.0)
    heave = lambda t: a * np.sin(omega * np.asarray(t))  # noqa: E731
    sim.advance(200.0, heave)
    period = 2 * math.pi / omega
    ts, td = [], []
    for _ in range(60):
        sim.advance(period / 20, heave)
        ts.append(sim.time_s)
        td.append(sim.dynamic_tension_n)
    ts, td = np.array(ts), np.array(td)
    basis = np.vstack([np.sin(omega * ts), np.cos(omega * ts)]).T
    coef, *_ = np.linalg.lstsq(basis, td, rcond=None)
    amplitude = np.hypot(coef[0], coef[1])
    z = sim.z_m
    expected = EXT.k_n_m * a * np.abs(tension_model_for(EXT).harmonic_shape(z, omega))
    # the end nodes report the end half-node value (dz / 2 away)
    assert np.max(np.abs(amplitude[1:-1] - expected[1:-1])) < 0.01 * np.max(expected)
    assert amplitude[-2] / amplitude[1] == pytest.approx(
        expected[-2] / expected[1], rel=0.01)
    assert amplitude[-2] / amplitude[1] > 1.3
