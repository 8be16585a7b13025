"""Floquet multiplier of the linearized finite-difference system (no modal truncation; issue 12).

The finite-difference system of ``nonlinear.fdm`` (paper section 4.1, eqs. 1, 5) with the
quadratic drag removed (A2 = 0) is linear with T-periodic coefficients under h = a sin(Omega t),
T = 2 pi / Omega:

    M w'' + mu A1 w' + K(t) w = 0,   K(t) = K_bend - d/dz((T_0 + T_d(t)) d/dz)   (discrete).

Its Floquet multipliers (eq. 16) are those of the monodromy of the discrete scheme over one
period (a whole number of equal Verlet steps, so every period applies the same linear map P).
The largest |mu| is found by power iteration: x_{k+1} = P x_k / ||P x_k|| from a seeded random
state, with ||x||^2 = sum w^2 + sum (w_t / Omega)^2; the estimate after k periods is the
geometric mean of the norm growth over the last ``block`` periods (a complex pair of dominant
multipliers makes single-period ratios oscillate; their geometric mean over a block converges).
It stops when three successive block estimates agree within ``rtol`` (both changes; two
estimates alone can agree by chance while a dominant mode is still rising over slower-decaying
ones: at (0.76 rad/s, 4.70 m, A1 = 27e3) the first two 6-period blocks gave 0.9496 and 0.9491,
the multiplier is 1.0207), but not before ``min_periods`` = ln(1e4) / ln(1/d) periods, d = exp(-c T / 2) (c = mu A1 / M): with uniform
linear damping every non-resonant multiplier of this conformally symplectic scheme has modulus
exactly d, so a random start first shows a steady decay at d, which block agreement alone would
take for converged; a mode with |mu| >= 1 rises over that bulk by at least 1/d per period and
has gained a factor 1e4 after ``min_periods``.  At most ``max_periods`` (A1 = 0: d = 1, never
converged).

Unlike the Galerkin system (``floquet``, N global modes) nothing is truncated but the grid: the
localized buckling shape at the sea bed (length (EI/W_a)^(1/3) = 28 m) is represented as far as
the grid resolves it.  The rate still depends on S there (docs/physics-nonlinear.md section 10).
Cost: one linear simulation of a few tens of periods per cell (~0.5 s at Omega = 0.2 rad/s,
S = 400), so it checks single cells, not whole charts.

``fd_max_multipliers`` is the same power iteration for many amplitudes of one Omega at once, on
a compiled linear kernel (no drag flow division, no running maxima, no axial states: models
whose tension fluctuation is k h(t) g(z) with g independent of time, i.e. the inextensible
riser), parallel over amplitudes; the charts use it in the local-buckling region
(``maps.stability_maps.converged_floquet_map``).  Same steps (``RiserSimulator.plan_steps``),
same start, same stopping rule; ``fd_max_multiplier`` (through the simulator itself) is the
check of it (tests/test_floquet.py).

Why the verdict needs a fine step at low Omega above a_cr: the one-period map is strongly
non-normal there (the compressed riser's frozen buckling shapes grow by about exp(Lambda) per
period, ``frozen_growth_exponents``), so its dominant eigenvalue is ill-conditioned, with a condition
number of about exp(Lambda), and the step's error moves it accordingly
(``fd_period_map_conditioning``; docs/physics-stability.md section 5).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg
from numba import njit, prange
from scipy.sparse.linalg import ArpackNoConvergence, LinearOperator, eigs

from ..model.params import RiserParams
from ..nonlinear.classify import lowest_eigenvalue_per_s2
from ..nonlinear.fdm import RiserSimulator, _acceleration_nb as _force, discretization_for  # the one second-order stencil
from ..nonlinear.scheme_names import DEFAULT_SCHEME
from .floquet import _twin


@dataclass(frozen=True)
class FdFloquetResult:
    """Largest Floquet multiplier of the linearized finite-difference system."""

    omega_rad_s: float        # heave frequency Omega [rad/s]
    amplitude_m: float        # heave amplitude a [m]
    segments: int             # S
    max_multiplier: float     # |mu|max estimate [-]
    periods: int              # heave periods run
    converged: bool           # three successive block estimates within rtol
    stable: bool              # max_multiplier <= 1


#: Spatial order of the compiled linear kernels per simulator scheme (``_advance_period``: the
#: scheme's own force stencil, ``fdm._acceleration_nb``, or ``fourth_order._force4``'s expressions
#: in ``_force4_padded``).
LINEAR_KERNEL_ORDER = {"verlet": 2, "verlet4": 4}


def linear_kernel_order(scheme: str, who: str) -> int:
    """The compiled linear kernels' spatial order for ``scheme``; ``ValueError`` naming ``who``
    for a scheme they do not have (``fd_max_multiplier``, through the simulator, runs any)."""
    if scheme not in LINEAR_KERNEL_ORDER:
        raise ValueError(f"{who}: no compiled linear kernel for scheme {scheme!r}; "
                         f"known: {tuple(LINEAR_KERNEL_ORDER)} (fd_max_multiplier runs any)")
    return LINEAR_KERNEL_ORDER[scheme]

#: The FD Floquet cells run the nonlinear simulator's default operator (``scheme_names.DEFAULT_SCHEME``:
#: fourth-order differences, docs/physics-nonlinear.md section 3b); ``"verlet"`` (the paper's
#: second-order operator, the charts' until issue 12's last pass) stays selectable as the reference.
#: Verdicts against S = 800 and against the second order: docs/physics-stability.md section 5.
FD_FLOQUET_SCHEME = DEFAULT_SCHEME

#: Status 1 (converged) needs this many successive block estimates within ``rtol`` (the power
#: iterations below; two agreed by chance at (0.76 rad/s, 4.70 m, A1 = 27e3): module docstring).
RTOL_ESTIMATES = 3


def _check_cell(omega_rad_s: float, amplitude_m: float) -> None:
    """ValueError unless Omega is finite and > 0 and a finite and >= 0 (one chart cell)."""
    if not (math.isfinite(omega_rad_s) and omega_rad_s > 0):
        raise ValueError(f"omega_rad_s must be finite and > 0, got {omega_rad_s!r}")
    if not (math.isfinite(amplitude_m) and amplitude_m >= 0):
        raise ValueError(f"amplitude_m must be finite and >= 0, got {amplitude_m!r}")


def _cell_amplitudes(omega_rad_s: float, amplitudes_m) -> np.ndarray:
    """The amplitudes of one Omega as a contiguous 1-D float array, checked as ``_check_cell``."""
    _check_cell(omega_rad_s, 0.0)
    amps = np.ascontiguousarray(np.atleast_1d(np.asarray(amplitudes_m, dtype=float)))
    if amps.ndim != 1 or not np.all(np.isfinite(amps)) or np.any(amps < 0):
        raise ValueError("amplitudes_m must be finite and >= 0")
    return amps


def fd_max_multiplier(params: RiserParams, omega_rad_s: float, amplitude_m: float,
                      segments: int = 400, *, block: int = 6, rtol: float = 1e-3,
                      max_periods: int = 400, seed: int = 0, cfl: float = 0.5,
                      design_heave_m: float | None = None, scheme: str = FD_FLOQUET_SCHEME) -> FdFloquetResult:
    """|mu|max of the linearized (A2 = 0) finite-difference system by power iteration.

    ``cfl``, ``design_heave_m``: the simulator's step rule (``RiserSimulator``); ``scheme``: its
    spatial operator (any simulator scheme; default the live simulator's, ``FD_FLOQUET_SCHEME``)."""
    _check_cell(omega_rad_s, amplitude_m)
    if block < 1 or max_periods < 2 * block:
        raise ValueError(f"need block >= 1 and max_periods >= 2 block, got {block}, {max_periods}")
    sim = RiserSimulator(params.replace(a2=0.0), segments, scheme=scheme, initial_amplitude=0.0, cfl=cfl,
                         design_heave_m=design_heave_m)
    rng = np.random.default_rng(seed)
    S = sim.segments
    # the state lives in the simulator (linear system: any scale); set and renormalize it there
    sim._w[1:S] = rng.standard_normal(S - 1)
    sim._v[1:S] = omega_rad_s * rng.standard_normal(S - 1)

    def norm():
        return math.sqrt(float(np.dot(sim._w, sim._w)) + float(np.dot(sim._v, sim._v)) / omega_rad_s**2)

    n0 = norm()
    sim._w /= n0
    sim._v /= n0
    period = 2.0 * math.pi / omega_rad_s
    om, a = float(omega_rad_s), float(amplitude_m)

    def heave(t):
        return a * np.sin(om * t)

    c = params.linear_damping_per_s
    min_periods = (int(math.ceil(math.log(1e4) / (0.5 * c * period))) if c > 0 else max_periods)
    logs = []
    estimates = []
    converged = False
    for k in range(max_periods):
        sim.advance(period, heave)
        g = norm()
        if not (math.isfinite(g) and g > 0):
            raise FloatingPointError(f"linearized FD system overflowed at period {k + 1}")
        logs.append(math.log(g))
        sim._w /= g
        sim._v /= g
        if (k + 1) % block == 0:
            estimates.append(math.exp(sum(logs[-block:]) / block))
            if (len(estimates) >= RTOL_ESTIMATES and k + 1 >= min_periods
                    and all(abs(estimates[-m] / estimates[-m - 1] - 1.0) <= rtol
                            for m in range(1, RTOL_ESTIMATES))):
                converged = True
                break
    mu = estimates[-1]
    return FdFloquetResult(omega_rad_s=om, amplitude_m=a, segments=S, max_multiplier=float(mu),
                           periods=len(logs), converged=converged, stable=bool(mu <= 1.0))


@njit(cache=True)
def _advance_period(order, b4, tc, t0h, ssd, damp_half, damp_full, dt, h_unit, a_amp, w, v, acc, th):
    """One heave period of the linear Verlet scheme (A2 = 0) on (w, v) in place: ``h_unit.size - 1``
    Strang steps D(dt/2) V(dt) D(dt/2) of w'' = -(K_bend + K_T(t)) w / M - c w' with the simulator
    scheme's own operator, ``order`` 4 (``"verlet4"``: ``_advance_period4``) or 2 (``"verlet"``),
    w'' = -b4 D4 w + tc [T_{j+1/2}(w_{j+1} - w_j) - T_{j-1/2}(w_j - w_{j-1})] - c w'
    (``fdm._acceleration_nb``), T = t0h + ssd a h_unit(t), the steps of ``nonlinear.fdm`` (between
    two steps the two half drag flows exp(-c dt/2) make one exp(-c dt)).  ``acc``, ``th``: work
    arrays (S + 1, S)."""
    if order == 4:
        _advance_period4(b4, tc, t0h, ssd, damp_half, damp_full, dt, h_unit, a_amp, w, v, acc)
        return
    S = w.size - 1
    half = 0.5 * dt
    nsteps = h_unit.size - 1
    for j in range(S):
        th[j] = t0h[j] + ssd[j] * (a_amp * h_unit[0])
    _force(w, th, b4, tc, acc)
    for i in range(nsteps):
        de = damp_half if i == 0 else damp_full
        for j in range(1, S):
            v[j] = v[j] * de + half * acc[j]
            w[j] += dt * v[j]
        hn = a_amp * h_unit[i + 1]
        for j in range(S):
            th[j] = t0h[j] + ssd[j] * hn
        _force(w, th, b4, tc, acc)
        for j in range(1, S):
            v[j] += half * acc[j]
    for j in range(1, S):
        v[j] *= damp_half


@njit(cache=True, error_model="numpy")
def _force4_padded(g, up, f, t0h, ssd, hn, b4, tc, acc):
    """acc = a(w) / M at the interior nodes with the fourth-order operator of
    ``fourth_order._force4`` (the same expressions on every value in the same order, so the same
    numbers bit for bit) for the linear kernel: w lives in its odd-padded copy ``g`` (S + 5,
    g[k + 2] = w_k) for the whole period, the tension T = t0h + ssd hn is formed inside the flux
    loop, and the curvature is written straight into its padded copy ``up``: four passes over
    the riser instead of seven (1.4-1.5x faster per step at S = 400, measured)."""
    S = g.size - 5
    g[1] = -g[3]
    g[0] = -g[4]
    g[S + 3] = -g[S + 1]
    g[S + 4] = -g[S]
    for k in range(S - 1):
        up[k + 3] = (-g[k + 1] + 16.0 * g[k + 2] - 30.0 * g[k + 3] + 16.0 * g[k + 4] - g[k + 5]) * (1.0 / 12.0)
    up[2] = 0.0
    up[S + 2] = 0.0
    up[1] = -up[3]
    up[0] = -up[4]
    up[S + 3] = -up[S + 1]
    up[S + 4] = -up[S]
    for k in range(S):
        sk = (g[k + 1] - 27.0 * g[k + 2] + 27.0 * g[k + 3] - g[k + 4]) * (1.0 / 24.0)
        f[k + 1] = (t0h[k] + ssd[k] * hn) * sk
    f[0] = f[1]
    f[S + 1] = f[S]
    for k in range(S - 1):
        bend = (-up[k + 1] + 16.0 * up[k + 2] - 30.0 * up[k + 3] + 16.0 * up[k + 4] - up[k + 5]) * (1.0 / 12.0)
        div = (f[k] - 27.0 * f[k + 1] + 27.0 * f[k + 2] - f[k + 3]) * (1.0 / 24.0)
        acc[k + 1] = -b4 * bend + tc * div


@njit(cache=True, error_model="numpy")
def _advance_period4(b4, tc, t0h, ssd, damp_half, damp_full, dt, h_unit, a_amp, w, v, acc):
    """``_advance_period`` with the fourth-order operator (``_force4_padded``): the same steps
    and operations as the second-order body, on the padded copy of w (copied in and out once
    per period)."""
    S = w.size - 1
    half = 0.5 * dt
    nsteps = h_unit.size - 1
    g = np.zeros(S + 5)
    up = np.zeros(S + 5)
    f = np.empty(S + 2)
    for k in range(S - 1):
        g[k + 3] = w[k + 1]                    # g[2] = g[S + 2] = 0: the hinges
    _force4_padded(g, up, f, t0h, ssd, a_amp * h_unit[0], b4, tc, acc)
    for i in range(nsteps):
        de = damp_half if i == 0 else damp_full
        for k in range(S - 1):
            vk = v[k + 1] * de + half * acc[k + 1]
            v[k + 1] = vk
            g[k + 3] += dt * vk
        _force4_padded(g, up, f, t0h, ssd, a_amp * h_unit[i + 1], b4, tc, acc)
        for k in range(S - 1):
            v[k + 1] += half * acc[k + 1]
    for k in range(S - 1):
        v[k + 1] *= damp_half
        w[k + 1] = g[k + 3]


@njit(cache=True, parallel=True)
def _period_map_columns(order, b4, tc, t0h, ssd, damp_half, damp_full, dt, h_unit, a_amp, omega, X):
    """One period applied to each column of X (2 (S - 1), m), state x = (w_1..w_{S-1},
    w_t,1..w_t,{S-1} / Omega), in place; columns in parallel."""
    n1 = X.shape[0] // 2
    S = n1 + 1
    for c in prange(X.shape[1]):
        w = np.zeros(S + 1)
        v = np.zeros(S + 1)
        acc = np.zeros(S + 1)
        th = np.empty(S)
        for j in range(n1):
            w[j + 1] = X[j, c]
            v[j + 1] = omega * X[n1 + j, c]
        _advance_period(order, b4, tc, t0h, ssd, damp_half, damp_full, dt, h_unit, a_amp, w, v, acc, th)
        for j in range(n1):
            X[j, c] = w[j + 1]
            X[n1 + j, c] = v[j + 1] / omega


@njit(cache=True, parallel=True)
def _power_iteration_kernel(order, b4, tc, t0h, ssd, damp_half, damp_full, dt, h_unit, amplitudes,
                            omega, w0, v0, block, rtol, min_periods, max_periods, verdict_factor):
    """Power iteration of the linear Verlet scheme (A2 = 0) per amplitude (module docstring).

    One period: ``_advance_period``.  Stops per amplitude when three successive
    block estimates agree within ``rtol`` (both changes; status 1), or, if ``verdict_factor`` > 0, when the
    last two block changes are both smaller than |ln mu| / ``verdict_factor`` (status 2: the
    estimate still moves, but the verdict mu <> 1 no longer can: the changes of a power
    iteration shrink geometrically, so what is left is below ~verdict_factor x the last change
    for a convergence ratio up to 1 - 1/verdict_factor per block).  Not before ``min_periods``.
    Returns (mu, periods, status) per amplitude (status 0: max_periods reached).
    """
    na = amplitudes.size
    S = w0.size - 1
    mu = np.empty(na)
    periods = np.zeros(na, dtype=np.int64)
    conv = np.zeros(na, dtype=np.int64)
    inv_om2 = 1.0 / (omega * omega)
    for ja in prange(na):
        a_amp = amplitudes[ja]
        w = w0.copy()
        v = v0.copy()
        acc = np.zeros(S + 1)
        th = np.empty(S)
        logs = np.empty(max_periods)
        last = -1.0
        change_prev = np.inf
        rel_prev = np.inf
        n_est = 0
        mu[ja] = np.nan
        for k in range(max_periods):
            _advance_period(order, b4, tc, t0h, ssd, damp_half, damp_full, dt, h_unit, a_amp, w, v, acc, th)
            g2 = 0.0
            for j in range(S + 1):
                g2 += w[j] * w[j] + v[j] * v[j] * inv_om2
            g = math.sqrt(g2)
            periods[ja] = k + 1
            if not (g > 0.0 and g < 1e300):
                mu[ja] = np.inf
                break
            for j in range(S + 1):
                w[j] /= g
                v[j] /= g
            logs[k] = math.log(g)
            if (k + 1) % block == 0:
                sacc = 0.0
                for b in range(k + 1 - block, k + 1):
                    sacc += logs[b]
                prev = last
                last = math.exp(sacc / block)
                n_est += 1
                mu[ja] = last
                if n_est >= 2:
                    change = abs(math.log(last / prev))
                    rel = abs(last / prev - 1.0)
                    if k + 1 >= min_periods:
                        if rel <= rtol and rel_prev <= rtol:      # RTOL_ESTIMATES = 3
                            conv[ja] = 1
                            break
                        margin = abs(math.log(last))
                        if (verdict_factor > 0.0 and n_est >= 3
                                and max(change, change_prev) * verdict_factor < margin):
                            conv[ja] = 2
                            break
                    change_prev = change
                    rel_prev = rel
    return mu, periods, conv


#: The same kernels compiled without threads (their own numba cache entries, ``floquet._twin``),
#: for worker processes that each take whole rows of a chart (``maps.stability_maps``): the same
#: operations per amplitude or column in the same order, so the same numbers as the threaded ones.
_power_iteration_kernel_serial = njit(cache=True)(_twin(_power_iteration_kernel.py_func, "_serial"))
_period_map_columns_serial = njit(cache=True)(_twin(_period_map_columns.py_func, "_serial"))


@dataclass(frozen=True)
class FdFloquetRow:
    """``fd_max_multipliers`` for the amplitudes of one Omega."""

    omega_rad_s: float          # heave frequency Omega [rad/s]
    amplitude_m: np.ndarray     # (na,) heave amplitudes a [m]
    segments: int               # S
    max_multiplier: np.ndarray  # (na,) |mu|max estimates [-]
    periods: np.ndarray         # (na,) heave periods run
    status: np.ndarray          # (na,) 1: block estimates within rtol, 2: verdict settled, 0: neither

    @property
    def converged(self) -> np.ndarray:
        """(na,) bool: |mu| converged (status 1) or its verdict settled (status 2)."""
        return self.status > 0


def fd_max_multipliers(params: RiserParams, omega_rad_s: float, amplitudes_m, segments: int = 400,
                       *, block: int = 6, rtol: float = 1e-3, max_periods: int = 400,
                       seed: int = 0, verdict_factor: float = 0.0, cfl: float = 0.5,
                       design_heave_m: float | None = None, parallel: bool = True,
                       scheme: str = FD_FLOQUET_SCHEME) -> FdFloquetRow:
    """``fd_max_multiplier`` for many amplitudes of one Omega on the compiled linear kernel.

    ``verdict_factor`` > 0 also stops where the verdict is settled (``_power_iteration_kernel``):
    the maps use 10, which leaves |mu| less accurate than ``rtol`` where the iteration
    converges slowly, but not on the wrong side of 1.  ``cfl``, ``design_heave_m``: the
    simulator's step rule (the maps: 0.3 of the Verlet limit at the chart's largest heave,
    6.1 ms at S = 400 against the simulator's 8.7 ms: at tongue edges the multiplier moves with
    the step, docs/physics-stability.md section 5).
    ``parallel``: amplitudes in numba threads, or all in this thread (worker processes; the same
    numbers).  ``scheme``: the simulator scheme whose operator the kernel runs (``LINEAR_KERNEL_ORDER``)."""
    amps = _cell_amplitudes(omega_rad_s, amplitudes_m)
    if block < 1 or max_periods < 2 * block:
        raise ValueError(f"need block >= 1 and max_periods >= 2 block, got {block}, {max_periods}")
    lin = _LinearScheme.build(params, omega_rad_s, float(amps.max(initial=0.0)), segments, cfl,
                              design_heave_m, seed, "fd_max_multipliers", scheme)
    period = 2.0 * math.pi / omega_rad_s
    c = params.linear_damping_per_s
    min_periods = (int(math.ceil(math.log(1e4) / (0.5 * c * period))) if c > 0 else max_periods)
    kernel = _power_iteration_kernel if parallel else _power_iteration_kernel_serial
    mu, periods, conv = kernel(
        *lin.coefficients, amps, float(omega_rad_s), lin.w0, lin.v0, int(block), float(rtol),
        int(min_periods), int(max_periods), float(verdict_factor))
    S = lin.segments
    return FdFloquetRow(omega_rad_s=float(omega_rad_s), amplitude_m=amps, segments=S,
                        max_multiplier=mu, periods=periods, status=conv)


@dataclass(frozen=True)
class _LinearScheme:
    """The compiled linear scheme's coefficients for one Omega (``_advance_period``'s first nine
    arguments) and the seeded start of ``fd_max_multiplier``."""

    segments: int               # S
    coefficients: tuple         # (order, b4, tc, t0h, ssd, damp_half, damp_full, dt, h_unit)
    w0: np.ndarray              # (S + 1,) start displacement [m], unit norm with v0
    v0: np.ndarray              # (S + 1,) start velocity [m/s]

    @classmethod
    def build(cls, params, omega_rad_s, amplitude_max_m, segments, cfl, design_heave_m, seed, who,
              scheme=FD_FLOQUET_SCHEME):
        order = linear_kernel_order(scheme, who)
        sim = RiserSimulator(params.replace(a2=0.0), segments, scheme=scheme, initial_amplitude=0.0, cfl=cfl,
                             design_heave_m=design_heave_m)
        d = sim.disc
        if d.n_axial_states:
            raise ValueError(f"{who} needs a tension fluctuation without axial states "
                             f"(tension model {params.tension_model!r}); use fd_max_multiplier")
        S = sim.segments
        rng = np.random.default_rng(seed)
        w0 = np.zeros(S + 1)
        v0 = np.zeros(S + 1)
        w0[1:S] = rng.standard_normal(S - 1)        # the start of fd_max_multiplier
        v0[1:S] = omega_rad_s * rng.standard_normal(S - 1)
        n0 = math.sqrt(float(np.dot(w0, w0)) + float(np.dot(v0, v0)) / omega_rad_s**2)
        n, dt = sim.plan_steps(2.0 * math.pi / omega_rad_s, float(amplitude_max_m))
        c = params.linear_damping_per_s
        coef = (order, d.bend_coef, d.tens_coef, d.t0_half_n, np.ascontiguousarray(d.ss_d, dtype=float),
                math.exp(-0.5 * c * dt), math.exp(-c * dt), dt,
                np.sin(omega_rad_s * dt * np.arange(n + 1)))
        return cls(segments=S, coefficients=coef, w0=w0 / n0, v0=v0 / n0)

    def apply_period(self, X, amplitude_m: float, omega_rad_s: float, parallel: bool = True) -> np.ndarray:
        """One period of the scheme applied to each column of X (state (w, w_t / Omega) at the S - 1
        inner nodes, 2 (S - 1) rows): a new C-ordered (2 (S - 1), m) array; columns in numba
        threads or, ``parallel=False``, in this thread (the same numbers)."""
        X = np.array(X, dtype=float, order="C").reshape(2 * (self.segments - 1), -1)
        kernel = _period_map_columns if parallel else _period_map_columns_serial
        kernel(*self.coefficients, float(amplitude_m), float(omega_rad_s), X)
        return X


@dataclass(frozen=True)
class FdFloquetSpectrum:
    """Leading Floquet multipliers of the linearized finite-difference system (one cell)."""

    omega_rad_s: float          # heave frequency Omega [rad/s]
    amplitude_m: float          # heave amplitude a [m]
    segments: int               # S
    multipliers: np.ndarray     # (k,) complex leading multipliers, by decreasing modulus [-]
    max_multiplier: float       # |mu|max [-]
    damping_modulus: float      # d = exp(-c T / 2): modulus of every elliptic multiplier [-]
    periods: int                # one-period maps applied (Arnoldi matrix-vector products or columns)
    method: str                 # "arnoldi" (ARPACK) or "dense" (monodromy column by column)

    @property
    def stable(self) -> bool:
        return bool(self.max_multiplier <= 1.0)


def fd_leading_multipliers(params: RiserParams, omega_rad_s: float, amplitude_m: float,
                           segments: int = 400, *, n_multipliers: int = 6, tol: float = 1e-8,
                           krylov_size: int = 30, max_restarts: int = 100, dense: bool = False,
                           seed: int = 0, cfl: float = 0.5, design_heave_m: float | None = None,
                           parallel: bool = True, scheme: str = FD_FLOQUET_SCHEME) -> FdFloquetSpectrum:
    """Largest Floquet multipliers of the linearized (A2 = 0) FD system by an eigen-solve of the
    one-period map P (the monodromy of the scheme, ``_advance_period``) instead of power iteration.

    Power iteration x_{k+1} = P x_k converges like |mu_2 / mu_1|^k and does not settle where the
    dominant multipliers are a complex pair (the norm growth oscillates at arg mu) or two of
    nearly equal modulus.  Here the eigenvalues themselves are computed:

    * ``dense=False``: implicitly restarted Arnoldi (ARPACK ``eigs``, which = "LM") on the
      ``LinearOperator`` x -> P x, state x = (w_1..w_{S-1}, w_t / Omega), the ``n_multipliers``
      largest |mu| to relative residual ``tol``, Krylov space ``krylov_size``, seeded start of
      ``fd_max_multiplier``.  Where ARPACK does not converge in ``max_restarts`` restarts
      (e.g. all multipliers elliptic, |mu| = d, hundreds of equal modulus), the dense solve;
    * ``dense=True``: the monodromy matrix column by column (2 (S - 1) periods, columns in
      parallel) and all its eigenvalues (LAPACK), the reference at small S.

    The scheme is conformally symplectic (Verlet kicks and drifts, exact uniform drag), so the
    multipliers come in pairs mu mu' = d^2, d = exp(-c T / 2), and |mu|max >= d.
    ``cfl``, ``design_heave_m``: the simulator's step rule (``fd_max_multipliers``); ``parallel``:
    the columns of one product in numba threads (the dense solve) or in this thread; ``scheme``:
    the operator (``fd_max_multipliers``)."""
    _check_cell(omega_rad_s, amplitude_m)
    if (n_multipliers < 1 or max_restarts < 1 or not tol > 0
            or (not dense and krylov_size < n_multipliers + 2)):
        raise ValueError(f"need n_multipliers >= 1, krylov_size >= n_multipliers + 2 (Arnoldi), "
                         f"max_restarts >= 1, tol > 0; got {n_multipliers}, {krylov_size}, "
                         f"{max_restarts}, {tol}")
    om, a = float(omega_rad_s), float(amplitude_m)
    lin = _LinearScheme.build(params, om, a, segments, cfl,
                              design_heave_m, seed, "fd_leading_multipliers", scheme)
    S = lin.segments
    n = 2 * (S - 1)
    count = [0]

    def apply(X):
        X = lin.apply_period(X, a, om, parallel)
        count[0] += X.shape[1]
        return X

    mu = None
    method = "dense"
    if not dense and n_multipliers < n - 1 and krylov_size < n:
        op = LinearOperator((n, n), matvec=lambda x: apply(x)[:, 0], matmat=apply, dtype=float)
        x0 = np.concatenate([lin.w0[1:S], lin.v0[1:S] / om])
        try:
            mu = eigs(op, k=n_multipliers, which="LM", v0=x0, ncv=krylov_size, tol=tol,
                      maxiter=max_restarts, return_eigenvectors=False)
            method = "arnoldi"
        except ArpackNoConvergence:
            mu = None
    if mu is None:
        mu = scipy.linalg.eigvals(apply(np.eye(n)))
    mu = mu[np.argsort(-np.abs(mu), kind="stable")][:n_multipliers]
    c = params.linear_damping_per_s
    return FdFloquetSpectrum(omega_rad_s=om, amplitude_m=a, segments=S, multipliers=mu,
                             max_multiplier=float(np.abs(mu[0])),
                             damping_modulus=math.exp(-c * math.pi / om), periods=count[0],
                             method=method)


def _growth_exponents(params: RiserParams, segments: int, scheme: str, omega_rad_s: float,
                      amplitudes_m: np.ndarray, samples: int, table: int = 401) -> np.ndarray:
    """Lambda per amplitude (``frozen_growth_exponents``): the frozen stiffness K/M of the
    scheme's operator (``fdm.discretization_for``; the compiled kernels' force is -K w, tested in
    tests/test_fourth_order.py) with T = T_0 + k h g, its lowest eigenvalue
    (``classify.lowest_eigenvalue_per_s2``, banded) tabulated at ``table`` heaves over
    [-a_max, a_max] and interpolated linearly (lambda_max(A) = -lambda_min(K/M) is convex in h:
    the largest eigenvalue of an affine symmetric family)."""
    disc = discretization_for(params, int(segments), scheme)
    if disc.n_axial_states:
        raise ValueError(f"frozen growth exponents need a tension fluctuation without axial states "
                         f"(tension model {params.tension_model!r})")
    amax = float(np.max(amplitudes_m, initial=0.0))
    h = np.linspace(-amax, amax, int(table)) if amax > 0 else np.zeros(1)
    ssd = np.asarray(disc.ss_d, dtype=float)
    rate = np.array([math.sqrt(max(0.0, -lowest_eigenvalue_per_s2(disc, disc.t0_half_n + ssd * hi))) for hi in h])
    theta = np.linspace(0.0, 2.0 * math.pi, int(samples) + 1)
    r = np.interp(np.multiply.outer(amplitudes_m, np.sin(theta)), h, rate)     # (na, samples + 1)
    return np.trapezoid(r, theta, axis=1) / omega_rad_s


def frozen_growth_exponents(params: RiserParams, omega_rad_s: float, amplitudes_m, segments: int = 400, *,
                            scheme: str = FD_FLOQUET_SCHEME, samples: int = 400) -> np.ndarray:
    """Lambda(Omega, a) = int_0^T sqrt(max(0, lambda_max(A0 + h(t) A1))) dt, h = a sin(Omega t),
    T = 2 pi / Omega, for each amplitude: the growth exponent of the locally buckling shapes of
    the frozen linearized FD operator (w'' + c w' = A w with A = A0 + h A1 = -K(T_0 + k h g) / M,
    damping left out) summed over the
    compressed part of one period; 0 where the riser is never compressed enough to buckle
    (a <= a_cr).  It is (1 / Omega) x a function of a alone.  Measured (issue 12,
    docs/physics-stability.md section 5): the condition number kappa of the dominant Floquet
    multiplier (``fd_period_map_conditioning``) is of the order of exp(Lambda), so Lambda says
    where a chart's FD verdict is sensitive to the step and the grid.  Cost: one symmetric
    banded eigen-solve of size S - 1 per tabulated heave (401), shared by all amplitudes."""
    amps = _cell_amplitudes(omega_rad_s, amplitudes_m)
    if samples < 2:
        raise ValueError(f"samples must be >= 2, got {samples!r}")
    linear_kernel_order(scheme, "frozen_growth_exponents")
    return _growth_exponents(params, segments, scheme, float(omega_rad_s), amps, samples)


@dataclass(frozen=True)
class FdPeriodMapConditioning:
    """How sensitive the dominant Floquet multiplier of one FD cell is (one cell, dense P)."""

    omega_rad_s: float            # heave frequency Omega [rad/s]
    amplitude_m: float            # heave amplitude a [m]
    segments: int                 # S
    cfl: float                    # step: this fraction of the Verlet limit (``fd_max_multipliers``)
    multiplier: complex           # dominant multiplier mu of the one-period map P [-]
    condition_number: float       # kappa(mu) = 1 / |y^H x|, unit right / left eigenvectors x, y [-]
    amplification: float          # sigma_max(P) / |mu|: largest growth of a state over one period, relative [-]
    compression_exponent: float   # Lambda (``frozen_growth_exponents``) [-]
    reference_cfl: float | None   # the second step, if asked for
    reference_multiplier: complex | None   # dominant multiplier at reference_cfl
    first_order_change: float | None       # predicted |mu| - |mu_ref| (see the function)
    same_eigenvalue: bool | None           # P's eigenvalue nearest mu_ref is P's dominant one

    @property
    def max_multiplier(self) -> float:
        return float(abs(self.multiplier))


def fd_period_map_conditioning(params: RiserParams, omega_rad_s: float, amplitude_m: float,
                               segments: int = 400, *, cfl: float = 0.5, reference_cfl: float | None = None,
                               design_heave_m: float | None = None, scheme: str = FD_FLOQUET_SCHEME,
                               samples: int = 400) -> FdPeriodMapConditioning:
    """Why the dominant multiplier of a low-Omega FD cell moves with the step (issue 12).

    The one-period map P of the linearized scheme (the dense monodromy, 2 (S - 1) periods) is
    strongly non-normal where part of the riser is compressed at maximum set-down: while
    T_e < 0 near the bed the frozen operator A(t) = A0 + h(t) A1 (w'' + c w' = A w) has positive
    eigenvalues lambda, i.e. locally buckling shapes that grow like exp(sqrt(lambda) t), and the
    largest growth over a period, sigma_max(P), is of the order exp(Lambda) with
    Lambda = int_0^T sqrt(max(0, lambda_max(A(t)))) dt, while the dominant multiplier mu stays
    near 1 (the tensile phase carries the grown shape back onto nearly decaying ones).  An
    eigenvalue of such a matrix is ill-conditioned: a change dP of the map moves it by
    dmu = y^H dP x / (y^H x) to first order (x, y its right and left eigenvectors), amplified by
    kappa = 1 / |y^H x| >= 1 (kappa = 1 for a normal matrix).  The step's O(dt^2) error is such a
    dP, so kappa says where the verdict needs a fine step (and, the same way, a fine grid).

    ``reference_cfl``: P is also built at that step, and ``first_order_change`` is the predicted
    |mu| - |mu_ref| = Re(conj(mu_ref) dmu) / |mu_ref| with dP = P(cfl) - P(reference_cfl) and the
    eigenvectors of P(reference_cfl): it should match the actual difference where the
    first-order theory holds, and if ``same_eigenvalue`` (the dominant multipliers of the two maps are
    one eigenvalue moved, not two that swapped order).  ``samples``: quadrature points for Lambda
    over one period.
    Cost: one or two dense monodromies (2 (S - 1) periods each, columns in numba threads) and a
    dense eigen-decomposition with left eigenvectors."""
    _check_cell(omega_rad_s, amplitude_m)
    if samples < 2:
        raise ValueError(f"samples must be >= 2, got {samples!r}")
    om, a = float(omega_rad_s), float(amplitude_m)

    def period_map(step_cfl):
        lin = _LinearScheme.build(params, om, a, segments, step_cfl, design_heave_m, 0,
                                  "fd_period_map_conditioning", scheme)
        return lin, lin.apply_period(np.eye(2 * (lin.segments - 1)), a, om)

    def dominant(P):
        mu, yl, xr = scipy.linalg.eig(P, left=True, right=True)
        i = int(np.argmax(np.abs(mu)))
        x = xr[:, i] / np.linalg.norm(xr[:, i])
        y = yl[:, i] / np.linalg.norm(yl[:, i])
        return complex(mu[i]), x, y, mu

    lin, P = period_map(float(cfl))
    mu, x, y, spectrum = dominant(P)
    kappa = 1.0 / abs(np.vdot(y, x))
    sigma = float(scipy.linalg.svdvals(P)[0])
    lam = float(_growth_exponents(params, lin.segments, scheme, om, np.array([a]), samples)[0])
    mu_ref = change = same = None
    if reference_cfl is not None:
        _, P_ref = period_map(float(reference_cfl))
        mu_ref, xr, yr, _ = dominant(P_ref)
        dmu = np.vdot(yr, (P - P_ref) @ xr) / np.vdot(yr, xr)
        change = float((np.conj(mu_ref) * dmu).real / abs(mu_ref))
        nearest = spectrum[int(np.argmin(np.abs(spectrum - mu_ref)))]
        same = bool(nearest == mu or nearest == np.conj(mu))      # a complex pair's members: one multiplier
    return FdPeriodMapConditioning(omega_rad_s=om, amplitude_m=a, segments=lin.segments, cfl=float(cfl),
                                   multiplier=mu, condition_number=float(kappa),
                                   amplification=sigma / abs(mu), compression_exponent=lam,
                                   reference_cfl=None if reference_cfl is None else float(reference_cfl),
                                   reference_multiplier=mu_ref, first_order_change=change,
                                   same_eigenvalue=same)
