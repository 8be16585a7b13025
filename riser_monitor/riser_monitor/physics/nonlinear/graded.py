"""Graded-grid, bending-implicit simulator of eq. (1) (issue 12): scheme ``"graded"``.

Same model, ends, damping, drag, tension seam and API as ``fdm.RiserSimulator`` (scheme
``"verlet"``, the uniform-grid reference), on a grid that is fine near the sea bed, where the
local buckling pulse forms (buckling length (EI/W_a)^(1/3) = 28 m), and coarse above, with a
time step that is not bound by the finest cell.

Grid.  Node depths z_0 = 0 < z_1 < ... < z_N = L are the image of a uniform grid under a fixed
smooth map: the local spacing is h(z) = (L / S) g(z), with g = 1 above and 1/``fine_ratio`` in
the last ``fine_length_m`` above the bed, blended in log space by a tanh over
``transition_length_m``; N = round(integral dz / h).  Doubling S halves every spacing of the
same map, so an S-sequence is a proper refinement sequence (Richardson).

Conservative differences (finite volumes) on the non-uniform grid, h_j = z_{j+1} - z_j
(segment j, half node j+1/2), Delta_j = (h_{j-1} + h_j) / 2 (control width of node j):

    s_j      = (w_{j+1} - w_j) / h_j                              slope at the half nodes
    kappa_j  = (s_j - s_{j-1}) / Delta_j,  kappa_0 = kappa_N = 0   curvature (w'' = 0: hinges)
    M Delta_j w_j'' = -EI [(kappa_{j+1} - kappa_j)/h_j - (kappa_j - kappa_{j-1})/h_{j-1}]
                      + T_j s_j - T_{j-1} s_{j-1}               - drag

with T_j = T_0 + T_d at the half nodes from the tension seam.  This is the Euler-Lagrange
equation of the discrete energy (1/2) sum Delta_j EI kappa_j^2 + (1/2) sum h_j T_j s_j^2 with
the lumped mass M Delta_j, so the stiffness K is symmetric (pentadiagonal) and, on a uniform
grid, it is exactly the Verlet scheme's operator (``test_graded_operator_on_a_uniform_grid_is_the_verlet_operator``).

Time stepping: the same Strang splitting as ``"verlet"``, D(dt/2) o L(dt) o D(dt/2), D the exact
drag flow, but L(dt) is the trapezoidal rule (Newmark beta = 1/4, gamma = 1/2, "average
acceleration") of  M Delta w'' = -K(t) w, implicit in ALL the linear stiffness (bending and
tension, K at t_{n+1}):

    (M Delta + dt^2/4 K_{n+1}) w_{n+1} = M Delta (w_n + dt v_n + dt^2/4 a_n),
    a_{n+1} = -(M Delta)^{-1} K_{n+1} w_{n+1},   v_{n+1} = v_n + dt/2 (a_n + a_{n+1}).

Symmetric (hence second order with the symmetric splitting) and unconditionally stable for a
frozen positive K: the step is chosen for accuracy, not by the finest cell.  The matrix
changes with the heave every step; it is factored (banded LDL^T, bandwidth 2, no pivoting:
positive definite while dt^2/4 |lambda_min| < 1, checked) and solved in O(N) per step.
The axial states of the extensible model are advanced exactly (first-order hold) as in ``fdm``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..model.params import RiserParams
from .imperfection import DEFAULT_INITIAL_SHAPE, parse_initial_shape
from .fdm import (_HAVE_NUMBA, SCHEMES, RiserSimulator, _axial_step, _close_chunk, _record, _slope_work,
                  _tension_at, add_scheme, seam_fields)

if _HAVE_NUMBA:
    import numba

#: Default grid (see docs/physics-nonlinear.md section 9 for the measurements behind it): spacing L/S
#: above, L/(2 S) in the last 1000 m, 200 m blend; step 0.01 s; S = 400.
DEFAULT_FINE_RATIO = 2.0
DEFAULT_FINE_LENGTH_M = 1000.0
DEFAULT_TRANSITION_LENGTH_M = 200.0
DEFAULT_GRADED_DT_S = 0.01
DEFAULT_IMPLICIT_DT_S = 0.01
#: resolution S of the graded scheme's map (coarse spacing L/S)
DEFAULT_GRADED_RESOLUTION = 400


@dataclass(frozen=True, kw_only=True)
class GradedGrid:
    """The spacing map h(z) = (L/S) g(z) of the graded grid (see module docstring)."""

    fine_ratio: float = DEFAULT_FINE_RATIO                    # [-] coarse / fine spacing
    fine_length_m: float = DEFAULT_FINE_LENGTH_M              # [m] fine zone above the sea bed
    transition_length_m: float = DEFAULT_TRANSITION_LENGTH_M  # [m] width of the log-space blend

    def __post_init__(self) -> None:
        if not (math.isfinite(self.fine_ratio) and self.fine_ratio >= 1.0):
            raise ValueError(f"fine_ratio must be >= 1, got {self.fine_ratio!r}")
        if not (math.isfinite(self.fine_length_m) and self.fine_length_m >= 0.0):
            raise ValueError(f"fine_length_m must be >= 0, got {self.fine_length_m!r}")
        if not (math.isfinite(self.transition_length_m) and self.transition_length_m > 0.0):
            raise ValueError(f"transition_length_m must be > 0, got {self.transition_length_m!r}")

    def spacing_factor(self, z_m: np.ndarray, length_m: float) -> np.ndarray:
        """g(z): 1 above, 1/fine_ratio in the fine zone, tanh blend in log space [-]."""
        z_mid = length_m - self.fine_length_m - 0.5 * self.transition_length_m
        u = (np.asarray(z_m, dtype=float) - z_mid) / (0.25 * self.transition_length_m)
        return np.exp(-math.log(self.fine_ratio) * 0.5 * (1.0 + np.tanh(u)))

    def nodes_m(self, length_m: float, segments: int) -> np.ndarray:
        """Node depths: z_k = Phi^{-1}(k Phi(L) / N), Phi(z) = integral_0^z dz' / h(z')."""
        zq = np.linspace(0.0, length_m, 200001)
        inv_h = segments / length_m / self.spacing_factor(zq, length_m)
        phi = np.concatenate([[0.0], np.cumsum(0.5 * (inv_h[1:] + inv_h[:-1]) * np.diff(zq))])
        n = max(4, int(round(phi[-1])))
        z = np.interp(np.linspace(0.0, phi[-1], n + 1), phi, zq)
        z[0], z[-1] = 0.0, length_m
        return z


@dataclass(frozen=True)
class GradedDiscretization:
    """Constants of the graded semi-discrete system (module docstring), built once."""

    params: RiserParams
    grid: GradedGrid
    resolution: int            # S of the map: coarse spacing L/S [-]
    segments: int              # N, number of cells [-]
    z_m: np.ndarray            # (N+1,) node depths [m]
    z_half_m: np.ndarray       # (N,) half-node depths [m]
    seg_m: np.ndarray          # (N,) h_j [m]
    ctrl_m: np.ndarray         # (N+1,) Delta_j (ends: half cells) [m]
    t0_half_n: np.ndarray      # (N,) static tension at the half nodes [N]
    ei_over_m: float           # EI / M [m^4/s^2]
    inv_m: float               # 1 / M [m/kg]
    lin_damp: float            # c [1/s]
    quad_damp: float           # q [1/m]
    ss_a: np.ndarray
    ss_b: np.ndarray
    ss_c: np.ndarray
    ss_d: np.ndarray
    ss_c_cols: np.ndarray
    ss_c_sel_t: np.ndarray

    @classmethod
    def build(cls, params: RiserParams, segments: int, grid: GradedGrid | None = None) -> "GradedDiscretization":
        if isinstance(segments, bool) or not isinstance(segments, (int, np.integer)) or segments < 4:
            raise ValueError(f"segments must be an integer >= 4, got {segments!r}")
        grid = GradedGrid() if grid is None else grid
        L = params.length_m
        z = grid.nodes_m(L, int(segments))
        hseg = np.diff(z)
        ctrl = np.empty(z.size)
        ctrl[1:-1] = 0.5 * (hseg[1:] + hseg[:-1])
        ctrl[0], ctrl[-1] = 0.5 * hseg[0], 0.5 * hseg[-1]
        zh = 0.5 * (z[1:] + z[:-1])
        M = params.mass_per_length_kg_m
        return cls(params=params, grid=grid, resolution=int(segments), segments=int(hseg.size),
                   z_m=z, z_half_m=zh, seg_m=hseg, ctrl_m=ctrl,
                   ei_over_m=params.bending_stiffness_n_m2 / M, inv_m=1.0 / M, **seam_fields(params, zh))

    @property
    def n_axial_states(self) -> int:
        return int(self.ss_a.shape[0])

    @property
    def segment_lengths_m(self) -> np.ndarray:
        """h_j, the length each half node stands for [m]."""
        return self.seg_m

    @property
    def mode_weights(self) -> np.ndarray:
        """sqrt(Delta_j / mean Delta) at the interior nodes: w * weights is the coordinate in
        which the symmetric ``stiffness_matrix_banded`` has orthonormal modes [-]."""
        c = self.ctrl_m[1:-1]
        return np.sqrt(c / np.mean(c))

    def tension_half_n(self, x: np.ndarray, heave_m: float) -> np.ndarray:
        td = self.ss_d * heave_m
        if self.n_axial_states:
            td = td + self.ss_c @ x
        return self.t0_half_n + td

    def curvature_matrix_bands(self):
        """kappa = C w at interior nodes: C tridiagonal, (sub a_j, diag b_j, super c_j) [1/m^2]."""
        h = self.seg_m
        dlt = self.ctrl_m[1:-1]
        a = 1.0 / (h[:-1] * dlt)
        c = 1.0 / (h[1:] * dlt)
        return a, -(a + c), c

    def stiffness_bands(self, tension_half_n: np.ndarray):
        """K / M (interior nodes 1..N-1, force = -K w) as (diag, first super, second super) [1/s^2 m]."""
        a, b, c = self.curvature_matrix_bands()
        dlt = self.ctrl_m[1:-1]
        n = dlt.size
        e = self.ei_over_m
        # K_b = EI C^T diag(Delta) C
        d0 = e * dlt * b * b
        d0[1:] += e * dlt[:-1] * c[:-1] ** 2
        d0[:-1] += e * dlt[1:] * a[1:] ** 2
        d1 = e * (dlt[:-1] * b[:-1] * c[:-1] + dlt[1:] * a[1:] * b[1:])
        d2 = e * dlt[1:-1] * a[1:-1] * c[1:-1]
        T = np.asarray(tension_half_n, dtype=float) * self.inv_m
        th = T / self.seg_m
        d0 = d0 + th[:-1] + th[1:]
        d1 = d1 - th[1:-1]
        assert d0.size == n and d1.size == n - 1 and d2.size == n - 2
        return d0, d1, d2

    def stiffness_matrix_banded(self, tension_half_n: np.ndarray) -> np.ndarray:
        """Delta^{-1/2} (K/M) Delta^{-1/2} (interior nodes) in scipy's symmetric banded 'upper'
        form: its eigenvalues are omega^2 of M Delta w'' = -K w (what the modal analysis and the
        frozen-tension buckling check read; modes are Delta^{1/2} phi)."""
        d0, d1, d2 = self.stiffness_bands(tension_half_n)
        s = 1.0 / np.sqrt(self.ctrl_m[1:-1])
        ab = np.zeros((3, d0.size))
        ab[2, :] = d0 * s * s
        ab[1, 1:] = d1 * s[:-1] * s[1:]
        ab[0, 2:] = d2 * s[:-2] * s[2:]
        return ab


def graded_acceleration(disc: GradedDiscretization, w: np.ndarray, tension_half_n: np.ndarray) -> np.ndarray:
    """Readable numpy version of the conservative force / (M Delta) at all nodes [m/s^2]."""
    h = disc.seg_m
    s = np.diff(w) / h
    kap = np.zeros(w.size)
    kap[1:-1] = np.diff(s) / disc.ctrl_m[1:-1]
    dk = np.diff(kap) / h
    acc = np.zeros(w.size)
    acc[1:-1] = (-disc.ei_over_m * np.diff(dk) + disc.inv_m * np.diff(tension_half_n * s)) / disc.ctrl_m[1:-1]
    return acc


# ---------------------------------------------------------------------------------------
# kernel
# ---------------------------------------------------------------------------------------
def _graded_force_py(w, tg, ih, ictrl, eim, kap, acc):
    """acc = force / (M Delta) (module docstring) at the interior nodes; ``kap`` (N+1) gets the
    curvature (0 at the ends).  tg = T / (M h) at the half nodes [1/s^2]; ih = 1/h [1/m];
    ictrl = 1/Delta [1/m]; eim = EI/M [m^4/s^2]."""
    N = w.shape[0] - 1
    kap[0] = 0.0
    kap[N] = 0.0
    for j in range(1, N):
        kap[j] = ((w[j + 1] - w[j]) * ih[j] - (w[j] - w[j - 1]) * ih[j - 1]) * ictrl[j]
    acc[0] = 0.0
    acc[N] = 0.0
    for j in range(1, N):
        acc[j] = (-eim * ((kap[j + 1] - kap[j]) * ih[j] - (kap[j] - kap[j - 1]) * ih[j - 1])
                  + tg[j] * (w[j + 1] - w[j]) - tg[j - 1] * (w[j] - w[j - 1])) * ictrl[j]


def _graded_steps_py(w, v, acc, x, h, dt, nsteps, ih, ctrl, ictrl, kb0, kb1, kb2, eim, invm, t0h, csel, ssd,
                     cols, phi, g0, g1, damp_e, damp_q, damp_e2, damp_q2, peak_w, peak_curv, state, probes,
                     rec_every, rec_out, prof_every, prof_out, td_bottom_out, e_in, x_out, rec_pos, rec_aux,
                     t_start):
    """n steps D(dt/2) L(dt) D(dt/2) (module docstring); same arguments and outputs as
    ``fdm._verlet_steps_py`` except the grid (ih = 1/h (N,), ctrl = Delta and ictrl = 1/Delta (N+1,),
    the constant bending part
    of K/M as bands kb0 (N-1), kb1 (N-2), kb2 (N-3)) and physical units: peak_curv [1/m],
    state = [max slope^2, slope^2 now] [-], e_in per metre [J/m]."""
    N = w.shape[0] - 1
    n = N - 1
    ns = x.shape[0]
    th = np.empty(N)
    thp = np.empty(N)
    tg = np.empty(N)      # T / (M h)
    xn = np.empty(ns)
    kap = np.empty(N + 1)
    dk = np.empty(n)      # LDL^T: D
    di = np.empty(n)      # 1 / D
    l1 = np.empty(n)
    l2 = np.empty(n)
    y = np.empty(n)
    q4 = 0.25 * dt * dt
    half = 0.5 * dt
    _tension_at(x, h[0], t0h, ssd, csel, cols, thp)
    nrec = rec_pos[0]
    since = rec_pos[1]
    nprof = 0
    peak_s2 = np.zeros(N)
    for i in range(nsteps):
        de = damp_e if i == 0 else damp_e2
        dq = damp_q if i == 0 else damp_q2
        # axial state and tension at t_{i+1}
        if ns > 0:
            _axial_step(x, xn, phi, g0, g1, h[i], h[i + 1])
        _tension_at(x, h[i + 1], t0h, ssd, csel, cols, th)
        for j in range(N):
            tg[j] = invm * th[j] * ih[j]
        # drag flow, then the trapezoidal step: factor (Delta + dt^2/4 K) = L D L^T and solve
        # L y = r in the same pass (row k = node k + 1; l1, l2: the two sub-diagonals of L)
        for k in range(n):
            j = k + 1
            vj = v[j] * de / (1.0 + dq * abs(v[j]))
            v[j] = vj
            r = ctrl[j] * (w[j] + dt * vj + q4 * acc[j])
            d0 = ctrl[j] + q4 * (kb0[k] + tg[j - 1] + tg[j])
            e1 = q4 * (kb1[k] - tg[j]) if k < n - 1 else 0.0
            if k >= 1:
                d0 -= l1[k - 1] * l1[k - 1] * dk[k - 1]
                r -= l1[k - 1] * y[k - 1]
                e1 -= l1[k - 1] * l2[k - 1] * dk[k - 1]
            if k >= 2:
                d0 -= l2[k - 2] * l2[k - 2] * dk[k - 2]
                r -= l2[k - 2] * y[k - 2]
            if not d0 > 0.0:
                state[1] = -1.0       # not positive definite (or NaN): the caller raises
                return -1.0
            dinv = 1.0 / d0
            dk[k] = d0
            di[k] = dinv
            y[k] = r
            l1[k] = e1 * dinv
            l2[k] = q4 * kb2[k] * dinv if k < n - 2 else 0.0
        # back substitution x_k = y_k / D_k - l1_k x_{k+1} - l2_k x_{k+2}: w_{n+1} into w
        xk1 = 0.0
        xk2 = 0.0
        for k in range(n - 1, -1, -1):
            xk = y[k] * di[k] - l1[k] * xk1 - l2[k] * xk2
            w[k + 1] = xk
            xk2 = xk1
            xk1 = xk
        # a_{n+1} = -(M Delta)^{-1} K w_{n+1}; v_{n+1} = v + dt/2 (a_n + a_{n+1}); maxima
        for j in range(1, N):
            v[j] += half * acc[j]
        _graded_force(w, tg, ih, ictrl, eim, kap, acc)
        for j in range(1, N):
            v[j] += half * acc[j]
            peak_w[j] = max(peak_w[j], abs(w[j]))
            peak_curv[j] = max(peak_curv[j], abs(kap[j]))
        _slope_work(w, ih, th, thp, peak_s2, e_in)
        since += 1
        if rec_every > 0 and since >= rec_every and nrec < rec_out.shape[0]:
            since = 0
            nrec = _record(w, v, th, t0h, x, probes, damp_e, damp_q, rec_out, td_bottom_out, x_out, rec_aux,
                           t_start + dt * (i + 1), h[i + 1], nrec)
        if prof_every > 0 and (i + 1) % prof_every == 0 and nprof < prof_out.shape[0]:
            for j in range(N + 1):
                prof_out[nprof, j] = w[j]
            nprof += 1
    if rec_every > 0:
        rec_pos[0] = nrec
        rec_pos[1] = since
    return _close_chunk(w, v, ih, damp_e, damp_q, peak_s2, state, nsteps)


if _HAVE_NUMBA:
    _graded_force = numba.njit(cache=True)(_graded_force_py)
    _graded_steps_nb = numba.njit(cache=True)(_graded_steps_py)
else:  # pragma: no cover
    _graded_force = _graded_force_py
    _graded_steps_nb = _graded_steps_py


# ---------------------------------------------------------------------------------------
# simulator
# ---------------------------------------------------------------------------------------
class GradedRiserSimulator(RiserSimulator):
    """``RiserSimulator`` on the graded grid with the bending-implicit step (module docstring).

    ``segments`` is the resolution S of the spacing map (coarse spacing L/S, fine
    L/(fine_ratio S) near the bed); the number of cells is ``disc.segments``.  ``dt_s`` (the
    scheme's default, 0.01 s) is an
    accuracy choice; there is no stability limit (``cfl`` and ``design_heave_m`` are accepted
    for the common signature and not used).  Built by ``RiserSimulator(..., scheme="graded")``.
    """

    def __init__(self, params: RiserParams, segments: int = 400, scheme: str = "graded",
                 initial_amplitude: float = 0.01, *, dt_s: float | None = None,
                 cfl: float = 0.5, design_heave_m: float | None = None, grid: GradedGrid | None = None,
                 initial_shape: str = DEFAULT_INITIAL_SHAPE):
        if scheme not in SCHEMES or getattr(SCHEMES[scheme], "simulator", None) is not GradedRiserSimulator:
            raise ValueError(f"scheme must be a graded scheme, got {scheme!r}")
        if not math.isfinite(initial_amplitude):
            raise ValueError(f"initial_amplitude must be finite, got {initial_amplitude!r}")
        self.params = params
        self.scheme = scheme
        self._kernel = SCHEMES[scheme].kernel
        self.disc = GradedDiscretization.build(params, segments, SCHEMES[scheme].grid if grid is None else grid)
        self.initial_amplitude = float(initial_amplitude)
        parse_initial_shape(initial_shape)
        self.initial_shape = initial_shape
        self._seed_shape = None            # phi(z) of the seed, built once by reset()
        self.cfl = float(cfl)
        self.design_heave_m = (2.0 * params.critical_amplitude_m if design_heave_m is None
                               else float(design_heave_m))
        self.dt_stable_s = math.inf
        dt = SCHEMES[scheme].dt_s if dt_s is None else dt_s
        if not (isinstance(dt, (int, float)) and math.isfinite(dt) and dt > 0):
            raise ValueError(f"dt_s must be a finite number > 0, got {dt_s!r}")
        self.dt_s = float(dt)
        d = self.disc
        kb0, kb1, kb2 = d.stiffness_bands(np.zeros(d.segments))
        self._kb = (np.ascontiguousarray(kb0), np.ascontiguousarray(kb1), np.ascontiguousarray(kb2))
        self._kap = np.zeros(d.segments + 1)
        self._ih = 1.0 / d.seg_m
        self._ictrl = np.concatenate([[0.0], 1.0 / d.ctrl_m[1:-1], [0.0]])
        self._hold_cache: dict = {}
        self.reset()

    # ---- grid-specific hooks of RiserSimulator -------------------------------------
    def _dt_stable_for(self, heave_abs_max_m: float) -> float:
        return math.inf

    def _curv_raw(self) -> np.ndarray:
        d = self.disc
        kap = np.zeros(d.segments + 1)
        kap[1:-1] = np.diff(np.diff(self._w) / d.seg_m) / d.ctrl_m[1:-1]
        return kap

    def _slope2_now(self) -> float:
        return float(np.max((np.diff(self._w) / self.disc.seg_m) ** 2))

    def _raw_scale(self) -> float:
        return 1.0            # the kernel keeps physical curvature, slope^2 and work

    def _nearest_nodes(self, depths: np.ndarray) -> np.ndarray:
        z = self.disc.z_m
        i = np.clip(np.searchsorted(z, depths), 1, z.size - 1)
        return np.where(np.abs(z[i - 1] - depths) <= np.abs(z[i] - depths), i - 1, i).astype(np.int64)

    def _prepare_chunk(self, h0: float) -> None:
        d = self.disc
        _graded_force(self._w, d.tension_half_n(self._x, h0) * d.inv_m * self._ih, self._ih, self._ictrl,
                      d.ei_over_m, self._kap, self._acc)

    def _run_kernel(self, h, dt, n, damp, probes, rec_every, rec, prof_every, prof, tdb, xrec, pos, aux,
                    t_start):
        d = self.disc
        phi, g0, g1 = self._hold(dt)
        r = self._kernel(self._w, self._v, self._acc, self._x, h, dt, n, self._ih, d.ctrl_m, self._ictrl, *self._kb,
                         d.ei_over_m, d.inv_m, d.t0_half_n, d.ss_c_sel_t, d.ss_d, d.ss_c_cols, phi, g0, g1,
                         *damp, self._peak_w, self._peak_curv, self._state, probes, int(rec_every), rec,
                         int(prof_every), prof, tdb, self._e_in, xrec, pos, aux, t_start)
        if r < 0:
            raise FloatingPointError(f"graded step matrix not positive definite at t = {self.time_s:.3f} s "
                                     f"(dt = {dt:.4g} s too large for the compression)")


@add_scheme("graded")
class GradedScheme:
    """Graded grid + trapezoidal (stiffness-implicit) step, numba-compiled (module docstring)."""

    kernel = staticmethod(_graded_steps_nb)
    simulator = GradedRiserSimulator
    grid = GradedGrid()
    dt_s = DEFAULT_GRADED_DT_S


@add_scheme("graded_python")
class GradedPythonScheme(GradedScheme):
    """The same algorithm run by the Python interpreter (reference for the compiled kernel; slow)."""

    kernel = staticmethod(_graded_steps_py)


@add_scheme("implicit")
class ImplicitUniformScheme(GradedScheme):
    """The trapezoidal step on the paper's uniform grid (fine_ratio 1: L/S everywhere)."""

    grid = GradedGrid(fine_ratio=1.0)
    dt_s = DEFAULT_IMPLICIT_DT_S
