"""Nonlinear finite-difference riser simulator (paper section 4.1, eqs. 1, 4, 5, 20, 21).

Model (eq. 1, dimensional; z DOWN from the top, w transverse deflection [m])::

    M w_tt + mu A1 w_t + (rho_f D_o A2 / 2) |w_t| w_t + EI w_zzzz - d/dz( T_e(z,t) w_z ) = 0,
    T_e(z, t) = T_0(z) + T_d(z, t),   T_0(z) = W_a (f L - z),

with hinged ends (eqs. 3/5): w = w_zz = 0 at z = 0 and z = L.  Heave h(t) is positive UP, so
for the paper's inextensible riser T_d = k h(t) (eq. 2 writes -k a sin(Omega t) with heave
counted down: half a period of phase).  T_d comes ONLY from the tension seam
(``tension_model_for(params).axial_state_space``): x' = A x + b h, T_d = C x + D h.

Discretization (the paper's: second-order central differences, S segments, S + 1 nodes
z_j = j dz, one dummy node at each end):

* bending: EI (w_{j-2} - 4 w_{j-1} + 6 w_j - 4 w_{j+1} + w_{j+2}) / dz^4, with the dummy
  nodes w_{-1} = -w_1 and w_{S+1} = -w_{S-1} (w'' = 0 at the hinges) and w_0 = w_S = 0;
* tension, conservative form (T_d may vary with depth for the extensible model):
  [T_{j+1/2} (w_{j+1} - w_j) - T_{j-1/2} (w_j - w_{j-1})] / dz^2, T at the half nodes.

The semi-discrete system is  w'' = a(w, t) - c w' - q |w'| w'  with  c = mu A1 / M  and
q = rho_f D_o A2 / (2 M), and ``a`` symmetric-operator linear in w.

Scheme ``"verlet4"`` (``DEFAULT_SCHEME``, module ``fourth_order``) keeps everything below but
the stencils, which are of fourth order (the sub-critical buckling stress converges at S = 400
with them and not with these; issue 12).  Scheme ``"verlet"`` is the paper's second-order
discretization described here, kept as the reference.

Time stepping, scheme ``"verlet"``: Strang splitting of the drag from the
conservative part,

    D(dt/2) o V(dt) o D(dt/2),

where D is the EXACT flow of v' = -c v - q |v| v (closed form,
v(t) = v0 e^{-ct} / (1 + (q/c) |v0| (1 - e^{-ct})), unconditionally stable) and V is the
Stormer-Verlet (kick-drift-kick) step of w'' = a(w, t) with the forces at t_n and t_{n+1}.
The composition is symmetric, hence second order; it costs one force evaluation per step.
Kernels: ``"verlet"`` runs ``_verlet_steps_simd_py`` (loops laid out so that numba emits SIMD
code), ``"verlet_reference"`` the same steps in the reference layout ``_verlet_steps_py`` (compiled;
``"verlet_python"`` interpreted).  Both do the same operations on every value in the same order, so
they give the same numbers bit for bit (tests/test_fdm.py); docs/physics-nonlinear.md section 11.
Stability: Verlet needs dt < 2 / omega_max, with omega_max^2 bounded (Gershgorin) by
16 EI / (M dz^4) + 4 T_max / (M dz^2).  At S = 400 (dz = 5 m) with the Table 1 riser the
bending part is 3.0e3 s^-2 and the tension part 2.2e3 s^-2 (static top tension), so
omega_max ~ 72 rad/s and dt_max ~ 0.028 s; S = 800 gives ~0.008 s (the bending term
scales with dz^-4).  The default step is ``cfl`` (0.5) times the limit computed with
the top tension raised by k * ``design_heave_m`` (2 a_c = 20 m); a chunk whose heave
exceeds that gets a smaller step automatically.

The axial states (extensible model: modes up to ~10^2 rad/s) are advanced EXACTLY for a
piecewise-linear heave between step times (first-order-hold discretization with a matrix
exponential), so their eigenfrequencies never limit the step.

Output: bending stress sigma_b = E w'' D_o / 2 (eq. 21); the model's small-rotation validity
limit (w_z)^2 <= 0.2 (section 4.1) is kept as a sticky flag; the simulator keeps running.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Callable

import numpy as np
from scipy.linalg import expm

from ..model.params import RiserParams
from ..model.registry import registrar
from ..model.tension import tension_model_for
from .scheme_names import DEFAULT_SCHEME
from .imperfection import DEFAULT_INITIAL_SHAPE, initial_shape_values, parse_initial_shape

try:  # numba is optional: the numpy scheme gives the same numbers, slower
    import numba
    _HAVE_NUMBA = True
except ImportError:  # pragma: no cover
    _HAVE_NUMBA = False

#: Small-rotation limit of eq. (4): (dw/dz)^2 above this is outside the model (section 4.1).
VALIDITY_SLOPE_SQUARED = 0.2
#: Initial amplitude of eq. (20): eta_hat = w / L.
DEFAULT_INITIAL_AMPLITUDE = 0.01

SCHEMES: dict[str, type] = {}
_NO_PROBES = np.zeros(0, dtype=np.int64)
_NO_POS = np.zeros(2, dtype=np.int64)       # recording off: the kernel leaves it alone
_NO_AUX = np.zeros((0, 2))


#: ``@add_scheme("name")``: register a time-stepping kernel class (dedalus-style registry)
add_scheme = registrar(SCHEMES)


# ---------------------------------------------------------------------------------------
# spatial operator (built once)
# ---------------------------------------------------------------------------------------
def seam_fields(params: RiserParams, z_half_m: np.ndarray) -> dict:
    """The fields every discretization takes from the riser and the tension seam at its half
    nodes: T_0, damping constants, the axial state space (A, b, C, D) and the kernels' layout of C."""
    ss = tension_model_for(params).axial_state_space(z_half_m)
    c_cols = np.flatnonzero(np.any(np.asarray(ss.c) != 0.0, axis=0)).astype(np.int64)
    return dict(t0_half_n=np.asarray(params.static_tension_n(z_half_m), dtype=float),
                lin_damp=params.linear_damping_per_s, quad_damp=params.quadratic_damping_per_m,
                ss_a=np.ascontiguousarray(ss.a, dtype=float), ss_b=np.ascontiguousarray(ss.b, dtype=float),
                ss_c=np.ascontiguousarray(ss.c, dtype=float), ss_d=np.ascontiguousarray(ss.d, dtype=float),
                ss_c_cols=c_cols,
                ss_c_sel_t=np.ascontiguousarray(np.asarray(ss.c, dtype=float)[:, c_cols].T))


@dataclass(frozen=True)
class Discretization:
    """Constants of the semi-discrete system for one riser and S segments (SI units)."""

    params: RiserParams
    segments: int
    z_m: np.ndarray            # (S+1,) node depths [m]
    z_half_m: np.ndarray       # (S,) half-node depths z_{j+1/2} [m]
    dz_m: float                # segment length L / S [m]
    t0_half_n: np.ndarray      # (S,) static tension T_0 at the half nodes [N]
    bend_coef: float           # EI / (M dz^4) [1/s^2]
    tens_coef: float           # 1 / (M dz^2) [1/(kg m)]
    lin_damp: float            # c = mu A1 / M [1/s]
    quad_damp: float           # q = rho_f D_o A2 / (2 M) [1/m]
    ss_a: np.ndarray           # axial state space (tension seam) at the half nodes
    ss_b: np.ndarray
    ss_c: np.ndarray
    ss_d: np.ndarray
    ss_c_cols: np.ndarray      # (m,) int64: columns of ss_c that are not all zero
    ss_c_sel_t: np.ndarray     # (m, S): ss_c[:, ss_c_cols].T, contiguous (the kernel's layout)

    @classmethod
    def build(cls, params: RiserParams, segments: int) -> "Discretization":
        if isinstance(segments, bool) or not isinstance(segments, (int, np.integer)) or segments < 4:
            raise ValueError(f"segments must be an integer >= 4, got {segments!r}")
        S = int(segments)
        L = params.length_m
        dz = L / S
        z = np.linspace(0.0, L, S + 1)
        zh = (np.arange(S) + 0.5) * dz
        M = params.mass_per_length_kg_m
        return cls(params=params, segments=S, z_m=z, z_half_m=zh, dz_m=dz,
                   bend_coef=params.bending_stiffness_n_m2 / (M * dz**4),
                   tens_coef=1.0 / (M * dz**2), **seam_fields(params, zh))

    @property
    def n_axial_states(self) -> int:
        return int(self.ss_a.shape[0])

    @property
    def segment_lengths_m(self) -> np.ndarray:
        """The length each half node stands for (dz everywhere) [m]."""
        return np.full(self.segments, self.dz_m)

    @property
    def mode_weights(self) -> np.ndarray:
        """Weights making the interior nodes' coordinates those of ``stiffness_matrix_banded``'s
        orthonormal modes (all 1 on the uniform grid) [-]."""
        return np.ones(self.segments - 1)

    def curvature_stencil(self) -> tuple[tuple[int, ...], tuple[float, ...]]:
        """(node offsets, weights) of dz^2 w'' at a node (what the read-outs and the fatigue
        stage use): the second-order (w_{j-1} - 2 w_j + w_{j+1})."""
        return (-1, 0, 1), (1.0, -2.0, 1.0)

    def tension_half_n(self, x: np.ndarray, heave_m: float) -> np.ndarray:
        """T_e = T_0 + T_d at the half nodes [N] for axial state x and heave h."""
        td = self.ss_d * heave_m
        if self.n_axial_states:
            td = td + self.ss_c @ x
        return self.t0_half_n + td

    def omega_max_bound(self, tension_max_n: float) -> float:
        """Gershgorin bound on the highest frequency of the undamped system [rad/s]."""
        return math.sqrt(16.0 * self.bend_coef + 4.0 * abs(tension_max_n) * self.tens_coef)

    def stiffness_matrix_banded(self, tension_half_n: np.ndarray) -> np.ndarray:
        """K / M (interior nodes 1..S-1) in scipy's symmetric banded 'upper' form (3 rows).

        K w = EI w'''' - (T w')' discretized as above; symmetric, so eigvalsh_banded applies.
        """
        S = self.segments
        n = S - 1
        b4 = self.bend_coef
        tc = self.tens_coef
        T = np.asarray(tension_half_n, dtype=float)
        main = np.full(n, 6.0 * b4)
        main[0] -= b4          # dummy node w_{-1} = -w_1
        main[-1] -= b4         # dummy node w_{S+1} = -w_{S-1}
        main += tc * (T[:-1] + T[1:])
        off1 = -4.0 * b4 - tc * T[1:-1]
        off2 = np.full(n - 2, b4)
        ab = np.zeros((3, n))
        ab[2, :] = main
        ab[1, 1:] = off1
        ab[0, 2:] = off2
        return ab


def discretization_for(params: RiserParams, segments: int, scheme: str = DEFAULT_SCHEME) -> "Discretization":
    """The uniform-grid operator of ``scheme``: what the frozen-tension checks (static buckling,
    modes) use beside that scheme's simulator.  Graded schemes get the uniform second-order grid
    (their own grid needs a GradedGrid)."""
    if scheme not in SCHEMES:
        raise ValueError(f"scheme must be one of {sorted(SCHEMES)}, got {scheme!r}")
    cls = getattr(getattr(SCHEMES[scheme], "simulator", None), "discretization", Discretization)
    return cls.build(params, segments)


def reference_acceleration(disc: Discretization, w: np.ndarray, tension_half_n: np.ndarray) -> np.ndarray:
    """Readable numpy version of the conservative force a(w, t) / M at all S+1 nodes [m/s^2]."""
    S = disc.segments
    g = np.empty(S + 3)                      # ghost-padded: g[k] = w_{k-1}
    g[1:-1] = w
    g[1] = 0.0
    g[-2] = 0.0
    g[0] = -w[1]
    g[-1] = -w[S - 1]
    d4 = g[:-4] - 4 * g[1:-3] + 6 * g[2:-2] - 4 * g[3:-1] + g[4:]     # nodes 1..S-1
    flux = tension_half_n * np.diff(g[1:-1])                           # T_{j+1/2}(w_{j+1}-w_j)
    acc = np.zeros(S + 1)
    acc[1:S] = -disc.bend_coef * d4 + disc.tens_coef * (flux[1:] - flux[:-1])
    return acc


def reference_rhs(disc: Discretization, heave: Callable[[float], float], acceleration: Callable | None = None):
    """f(t, y) of the first-order semi-discrete system, y = [w_1..w_{S-1}, v_1..v_{S-1}, x].

    The same system the fast stepper integrates, written plainly, for scipy's solvers
    (``acceleration(disc, w, T_half)``: the readable force of another grid, e.g.
    ``graded.graded_acceleration``; default ``reference_acceleration``).
    """
    accel = reference_acceleration if acceleration is None else acceleration
    S = disc.segments
    n = S - 1
    ns = disc.n_axial_states
    c, q = disc.lin_damp, disc.quad_damp
    w = np.zeros(S + 1)

    def rhs(t, y):
        w[1:S] = y[:n]
        v = y[n:2 * n]
        x = y[2 * n:]
        h = float(heave(t))
        acc = accel(disc, w, disc.tension_half_n(x, h))[1:S]
        out = np.empty_like(y)
        out[:n] = v
        out[n:2 * n] = acc - c * v - q * np.abs(v) * v
        if ns:
            out[2 * n:] = disc.ss_a @ x + disc.ss_b * h
        return out

    return rhs


def axial_hold_matrices(a: np.ndarray, b: np.ndarray, dt: float):
    """Exact first-order-hold discretization of x' = A x + b h(t) over one step dt.

    x_{n+1} = Phi x_n + g0 h_n + g1 h_{n+1} for h linear between t_n and t_{n+1}.
    """
    n = a.shape[0]
    if n == 0:
        return np.zeros((0, 0)), np.zeros(0), np.zeros(0)
    big = np.zeros((n + 2, n + 2))
    big[:n, :n] = a * dt
    big[:n, n] = b * dt
    big[n, n + 1] = 1.0
    e = expm(big)
    phi = e[:n, :n]
    gam1 = e[:n, n]          # integral of e^{A s} b over the step (zero-order hold)
    gam2 = e[:n, n + 1]      # integral weighted by the ramp
    g1 = gam2
    g0 = gam1 - gam2
    return np.ascontiguousarray(phi), np.ascontiguousarray(g0), np.ascontiguousarray(g1)


# ---------------------------------------------------------------------------------------
# kernels
# ---------------------------------------------------------------------------------------
def _tension_at_py(x, hv, t0h, ssd, csel, cols, out):
    """out = T at the half nodes for axial state x and heave hv: T_0 + D h + (C x), the C columns
    in ``cols`` (order of the full C x, so the numbers are the same)."""
    S = out.shape[0]
    for j in range(S):
        out[j] = t0h[j] + ssd[j] * hv
    for ci in range(cols.shape[0]):
        xc = x[cols[ci]]
        for j in range(S):
            out[j] += csel[ci, j] * xc


def _axial_step_py(x, xn, phi, g0, g1, h0, h1):
    """x <- Phi x + g0 h0 + g1 h1 (exact first-order hold over one step; xn scratch)."""
    ns = x.shape[0]
    for a_ in range(ns):
        sacc = g0[a_] * h0 + g1[a_] * h1
        for b_ in range(ns):
            sacc += phi[a_, b_] * x[b_]
        xn[a_] = sacc
    for a_ in range(ns):
        x[a_] = xn[a_]


def _record_py(w, v, th, t0h, x, probes, damp_e, damp_q, rec_out, td_bottom_out, x_out, rec_aux, t_rec,
               h_rec, nrec):
    """One recording row (the graded kernel's; the Verlet kernel inlines the same): w at the
    probes, v beside it (after the closing half drag flow: at the step's time) when ``rec_out``
    has 2 P columns, T_d at the bottom half node, the axial state, (t, h) in ``rec_aux``.
    Returns the next row index."""
    npr = probes.shape[0]
    S = th.shape[0]
    for p in range(npr):
        rec_out[nrec, p] = w[probes[p]]
    if rec_out.shape[1] >= 2 * npr:
        for p in range(npr):
            vp = v[probes[p]]
            rec_out[nrec, npr + p] = vp * damp_e / (1.0 + damp_q * abs(vp))   # v at t_{i+1}
    td_bottom_out[nrec] = th[S - 1] - t0h[S - 1]
    for a_ in range(x.shape[0]):
        x_out[nrec, a_] = x[a_]
    rec_aux[nrec, 0] = t_rec
    rec_aux[nrec, 1] = h_rec
    return nrec + 1


def _slope_work_py(w, ih, th, thp, peak_s2, e_in):
    """Per half node: running max of s^2, s = (w_{j+1} - w_j) ih_j, and the tension work
    e_in += (T_new - T_old) s^2 / 2; thp <- th.  (Verlet passes ih = 1: raw differences.)"""
    for j in range(th.shape[0]):
        d = (w[j + 1] - w[j]) * ih[j]
        d2 = d * d
        peak_s2[j] = max(peak_s2[j], d2)
        e_in[j] += 0.5 * (th[j] - thp[j]) * d2
        thp[j] = th[j]


def _close_chunk_py(w, v, ih, damp_e, damp_q, peak_s2, state, nsteps):
    """End of a chunk: the closing half drag flow (v at the chunk's end time) and
    state = [max s^2 since reset, max s^2 now].  Returns the former."""
    S = w.shape[0] - 1
    for j in range(1, S):
        v[j] = v[j] * damp_e / (1.0 + damp_q * abs(v[j]))
    slope2max = state[0]
    if nsteps > 0:
        s2now = 0.0
        for j in range(S):
            d = (w[j + 1] - w[j]) * ih[j]
            s2now = max(s2now, d * d)
            slope2max = max(slope2max, peak_s2[j])
        state[0] = slope2max
        state[1] = s2now
    return slope2max


def _verlet_steps_py(w, v, acc, x, h, dt, nsteps, b4, tc, t0h, csel, ssd, cols, phi, g0, g1,
                     damp_e, damp_q, damp_e2, damp_q2, peak_w, peak_curv, state, probes, rec_every,
                     rec_out, prof_every, prof_out, td_bottom_out, e_in, x_out, rec_pos, rec_aux,
                     t_start):
    """n Strang-split Verlet steps, D(dt/2) V(dt) D(dt/2) each.

    Between two steps the two half drag flows are applied as one exact D(dt) (the flow is
    autonomous, so D(dt/2) D(dt/2) = D(dt)): (damp_e, damp_q) are the half-step factors,
    (damp_e2, damp_q2) the full-step ones.  w, v, acc: (S+1,) updated in place; acc must hold
    a(w) at h[0] on entry; v is the velocity at the chunk's start/end time.
    h: (nsteps+1,) heave at the step times.  T_d = C x + D h uses only the columns of C that
    are not all zero (the axial velocity states do not enter T_d): ``cols`` (m,) their indices,
    ``csel`` (m, S) = C[:, cols].T, contiguous per column so that the depth loop vectorizes;
    the sum is taken in the same order as the full C x, so the numbers are the same.  ``state`` = [max_slope2_since_reset, slope2_now]
    (raw (w_{j+1} - w_j)^2).  e_in: (S,) accumulates 0.5 (T_d(t_{n+1}) - T_d(t_n)) (w_{j+1} - w_j)^2
    per half node (work of the tension fluctuation, eq. 1 multiplied by w_t, times dz^2).
    Recording (every ``rec_every`` steps, counted across calls: ``rec_pos`` = [next row, steps
    since the last record], updated): w at ``probes`` (and v beside it when ``rec_out`` has
    2 P columns), T_d at the bottom half node, the axial state x (``x_out`` (n_rec, m): T_d
    anywhere = C x + D h follows from it) and (t_start + t, h) in ``rec_aux``; rows stop at the
    buffers' end.
    """
    S = w.shape[0] - 1
    ns = x.shape[0]
    th = np.empty(S)
    thp = np.empty(S)
    xn = np.empty(ns)
    ncol = cols.shape[0]
    for j in range(S):
        thp[j] = t0h[j] + ssd[j] * h[0]
    for ci in range(ncol):
        xc = x[cols[ci]]
        for j in range(S):
            thp[j] += csel[ci, j] * xc
    nrec = rec_pos[0]
    since = rec_pos[1]
    npr = probes.shape[0]
    with_v = rec_out.shape[1] >= 2 * npr
    nprof = 0
    slope2max = state[0]
    half = 0.5 * dt
    s2now = state[1]
    # max of (w_{j+1} - w_j)^2 over the chunk per half node: an elementwise maximum vectorizes,
    # a per-step max reduction over the riser does not (it cost ~25 % of the step); the
    # maxima are the same numbers
    peak_s2 = np.zeros(S)
    for i in range(nsteps):
        de = damp_e if i == 0 else damp_e2
        dq = damp_q if i == 0 else damp_q2
        # drag flow, kick, drift
        for j in range(1, S):
            vj = v[j] * de / (1.0 + dq * abs(v[j])) + half * acc[j]
            v[j] = vj
            w[j] += dt * vj
        # axial state (exact first-order hold) and tension at t_{i+1}
        hn = h[i + 1]
        if ns > 0:
            for a_ in range(ns):
                sacc = g0[a_] * h[i] + g1[a_] * hn
                for b_ in range(ns):
                    sacc += phi[a_, b_] * x[b_]
                xn[a_] = sacc
            for a_ in range(ns):
                x[a_] = xn[a_]
            for j in range(S):
                th[j] = t0h[j] + ssd[j] * hn
            for ci in range(ncol):
                xc = x[cols[ci]]
                for j in range(S):
                    th[j] += csel[ci, j] * xc
        else:
            for j in range(S):
                th[j] = t0h[j] + ssd[j] * hn
        # force at the new position; dummy nodes w_{-1} = -w_1, w_{S+1} = -w_{S-1}
        acc[1] = (-b4 * (-w[1] - 4.0 * w[0] + 6.0 * w[1] - 4.0 * w[2] + w[3])
                  + tc * (th[1] * (w[2] - w[1]) - th[0] * (w[1] - w[0])))
        for j in range(2, S - 1):
            acc[j] = (-b4 * (w[j - 2] - 4.0 * w[j - 1] + 6.0 * w[j] - 4.0 * w[j + 1] + w[j + 2])
                      + tc * (th[j] * (w[j + 1] - w[j]) - th[j - 1] * (w[j] - w[j - 1])))
        k = S - 1
        acc[k] = (-b4 * (w[k - 2] - 4.0 * w[k - 1] + 6.0 * w[k] - 4.0 * w[k + 1] - w[k])
                  + tc * (th[k] * (w[k + 1] - w[k]) - th[k - 1] * (w[k] - w[k - 1])))
        # kick; running maxima
        for j in range(1, S):
            v[j] += half * acc[j]
            peak_w[j] = max(peak_w[j], abs(w[j]))
            peak_curv[j] = max(peak_curv[j], abs(w[j + 1] - 2.0 * w[j] + w[j - 1]))
        for j in range(S):
            d = w[j + 1] - w[j]
            d2 = d * d
            peak_s2[j] = max(peak_s2[j], d2)
            e_in[j] += 0.5 * (th[j] - thp[j]) * d2
            thp[j] = th[j]
        since += 1
        if rec_every > 0 and since >= rec_every and nrec < rec_out.shape[0]:
            since = 0
            for p in range(npr):
                rec_out[nrec, p] = w[probes[p]]
            if with_v:
                for p in range(npr):
                    vp = v[probes[p]]
                    rec_out[nrec, npr + p] = vp * damp_e / (1.0 + damp_q * abs(vp))   # v at t_{i+1}
            td_bottom_out[nrec] = th[S - 1] - t0h[S - 1]
            for a_ in range(ns):
                x_out[nrec, a_] = x[a_]
            rec_aux[nrec, 0] = t_start + dt * (i + 1)
            rec_aux[nrec, 1] = hn
            nrec += 1
        if prof_every > 0 and (i + 1) % prof_every == 0 and nprof < prof_out.shape[0]:
            for j in range(S + 1):
                prof_out[nprof, j] = w[j]
            nprof += 1
    # closing half drag flow: v at the chunk's end time
    for j in range(1, S):
        v[j] = v[j] * damp_e / (1.0 + damp_q * abs(v[j]))
    if nsteps > 0:
        s2now = 0.0
        for j in range(S):
            d = w[j + 1] - w[j]
            s2now = max(s2now, d * d)
            slope2max = max(slope2max, peak_s2[j])
    state[0] = slope2max
    state[1] = s2now
    if rec_every > 0:
        rec_pos[0] = nrec
        rec_pos[1] = since
    return slope2max


def _verlet_steps_simd_py(w, v, acc, x, h, dt, nsteps, b4, tc, t0h, csel, ssd, cols, phi, g0, g1,
                          damp_e, damp_q, damp_e2, damp_q2, peak_w, peak_curv, state, probes, rec_every,
                          rec_out, prof_every, prof_out, td_bottom_out, e_in, x_out, rec_pos, rec_aux,
                          t_start):
    """The steps of ``_verlet_steps_py`` (same arguments, the same operations on every value in
    the same order, so the same numbers bit for bit), laid out so that the compiler emits SIMD
    code for every depth loop (scheme ``"verlet"``; issue 12, docs/physics-nonlinear.md section 11):

    * every depth loop runs ``for k in range(n)`` from 0 with non-negative offsets (``g[k + 4]``),
      not ``range(2, S - 1)`` with ``w[j - 2]``: numba's negative-index wrap-around on ``j - 2``
      kept the reference's stencil scalar;
    * compiled with ``error_model="numpy"``: the drag flow's division then carries no Python
      zero-division check, which kept that loop scalar (its divisor is >= 1);
    * w lives in a ghost-padded copy g (g[k + 1] = w_k, g[0] = w_{-1} = -w_1,
      g[S + 2] = w_{S+1} = -w_{S-1}), so the end nodes take the interior stencil (x + (-y) is
      x - y exactly: the reference's end-node formulas) and no loop has a special case;
    * T_d at the previous step is kept by swapping the two tension buffers, not copying;
    * the steps between two recording rows run in an inner loop free of the recording tests;
    * two loops over the depth per step after the drift (force + kick; maxima + slope + work):
      one fused loop over all arrays ran 2.5x slower (too many arrays for the vectorizer's
      overlap checks).
    """
    S = w.shape[0] - 1
    ns = x.shape[0]
    g = np.empty(S + 3)
    for k in range(S + 1):
        g[k + 1] = w[k]
    g[0] = -g[2]
    g[S + 2] = -g[S]
    th = np.empty(S)
    thp = np.empty(S)
    xn = np.empty(ns)
    ncol = cols.shape[0]
    for j in range(S):
        th[j] = t0h[j] + ssd[j] * h[0]
    for ci in range(ncol):
        xc = x[cols[ci]]
        for j in range(S):
            th[j] += csel[ci, j] * xc
    nrec = rec_pos[0]
    since = rec_pos[1]
    npr = probes.shape[0]
    with_v = rec_out.shape[1] >= 2 * npr
    nprof = 0
    slope2max = state[0]
    half = 0.5 * dt
    s2now = state[1]
    peak_s2 = np.zeros(S)
    n_in = S - 1          # interior nodes 1..S-1: node k + 1 is g[k + 2]
    i = 0
    while i < nsteps:
        # steps up to the next recording row or profile (the reference tests after every step)
        m = nsteps - i
        if rec_every > 0 and nrec < rec_out.shape[0]:
            m = min(m, max(1, rec_every - since))
        if prof_every > 0 and nprof < prof_out.shape[0]:
            m = min(m, prof_every - i % prof_every)
        for i2 in range(i, i + m):
            de = damp_e if i2 == 0 else damp_e2
            dq = damp_q if i2 == 0 else damp_q2
            # drag flow, kick, drift; the dummy nodes follow
            for k in range(n_in):
                vj = v[k + 1] * de / (1.0 + dq * abs(v[k + 1])) + half * acc[k + 1]
                v[k + 1] = vj
                g[k + 2] += dt * vj
            g[0] = -g[2]
            g[S + 2] = -g[S]
            # axial state (exact first-order hold) and tension at t_{i+1} (thp: at t_i)
            th, thp = thp, th
            hn = h[i2 + 1]
            if ns > 0:
                for a_ in range(ns):
                    sacc = g0[a_] * h[i2] + g1[a_] * hn
                    for b_ in range(ns):
                        sacc += phi[a_, b_] * x[b_]
                    xn[a_] = sacc
                for a_ in range(ns):
                    x[a_] = xn[a_]
                for j in range(S):
                    th[j] = t0h[j] + ssd[j] * hn
                for ci in range(ncol):
                    xc = x[cols[ci]]
                    for j in range(S):
                        th[j] += csel[ci, j] * xc
            else:
                for j in range(S):
                    th[j] = t0h[j] + ssd[j] * hn
            # force at the new position and kick, nodes 1..S-1
            for k in range(n_in):
                a = (-b4 * (g[k] - 4.0 * g[k + 1] + 6.0 * g[k + 2] - 4.0 * g[k + 3] + g[k + 4])
                     + tc * (th[k + 1] * (g[k + 3] - g[k + 2]) - th[k] * (g[k + 2] - g[k + 1])))
                acc[k + 1] = a
                v[k + 1] += half * a
            # running maxima of |w| and |w_{j+1} - 2 w_j + w_{j-1}| (nodes 1..S-1), of the slope^2
            # and the tension work (half nodes 1..S-1; half node 0 after the loop)
            for k in range(n_in):
                peak_w[k + 1] = max(peak_w[k + 1], abs(g[k + 2]))
                peak_curv[k + 1] = max(peak_curv[k + 1], abs(g[k + 3] - 2.0 * g[k + 2] + g[k + 1]))
            for k in range(n_in):
                d = g[k + 3] - g[k + 2]
                d2 = d * d
                peak_s2[k + 1] = max(peak_s2[k + 1], d2)
                e_in[k + 1] += 0.5 * (th[k + 1] - thp[k + 1]) * d2
            d = g[2] - g[1]
            d2 = d * d
            peak_s2[0] = max(peak_s2[0], d2)
            e_in[0] += 0.5 * (th[0] - thp[0]) * d2
        i += m
        since += m
        if rec_every > 0 and since >= rec_every and nrec < rec_out.shape[0]:
            since = 0
            for p in range(npr):
                rec_out[nrec, p] = g[probes[p] + 1]
            if with_v:
                for p in range(npr):
                    vp = v[probes[p]]
                    rec_out[nrec, npr + p] = vp * damp_e / (1.0 + damp_q * abs(vp))   # v at t_i
            td_bottom_out[nrec] = th[S - 1] - t0h[S - 1]
            for a_ in range(ns):
                x_out[nrec, a_] = x[a_]
            rec_aux[nrec, 0] = t_start + dt * i
            rec_aux[nrec, 1] = h[i]
            nrec += 1
        if prof_every > 0 and i % prof_every == 0 and nprof < prof_out.shape[0]:
            for j in range(S + 1):
                prof_out[nprof, j] = g[j + 1]
            nprof += 1
    for k in range(S + 1):
        w[k] = g[k + 1]
    # closing half drag flow: v at the chunk's end time
    for k in range(n_in):
        v[k + 1] = v[k + 1] * damp_e / (1.0 + damp_q * abs(v[k + 1]))
    if nsteps > 0:
        s2now = 0.0
        for j in range(S):
            d = w[j + 1] - w[j]
            s2now = max(s2now, d * d)
            slope2max = max(slope2max, peak_s2[j])
    state[0] = slope2max
    state[1] = s2now
    if rec_every > 0:
        rec_pos[0] = nrec
        rec_pos[1] = since
    return slope2max


def _acceleration_py(w, th, b4, tc, acc):
    """a(w, t) / M at the interior nodes into ``acc`` (the kernel's force, the formula of
    ``reference_acceleration``, same operation order); ends stay 0."""
    S = w.shape[0] - 1
    acc[0] = 0.0
    acc[S] = 0.0
    acc[1] = (-b4 * (-w[1] - 4.0 * w[0] + 6.0 * w[1] - 4.0 * w[2] + w[3])
              + tc * (th[1] * (w[2] - w[1]) - th[0] * (w[1] - w[0])))
    # j = k + 2, written with non-negative offsets only: with ``w[j - 2]`` numba's negative-index
    # wrap-around kept the loop scalar (4x slower here); the same operations in the same order
    for k in range(S - 3):
        acc[k + 2] = (-b4 * (w[k] - 4.0 * w[k + 1] + 6.0 * w[k + 2] - 4.0 * w[k + 3] + w[k + 4])
                      + tc * (th[k + 2] * (w[k + 3] - w[k + 2]) - th[k + 1] * (w[k + 2] - w[k + 1])))
    k = S - 1
    acc[k] = (-b4 * (w[k - 2] - 4.0 * w[k - 1] + 6.0 * w[k] - 4.0 * w[k + 1] - w[k])
              + tc * (th[k] * (w[k + 1] - w[k]) - th[k - 1] * (w[k] - w[k - 1])))


if _HAVE_NUMBA:
    _acceleration_nb = numba.njit(cache=True, fastmath=False)(_acceleration_py)
    _tension_at = numba.njit(cache=True)(_tension_at_py)
    _axial_step = numba.njit(cache=True)(_axial_step_py)
    _record = numba.njit(cache=True)(_record_py)
    _slope_work = numba.njit(cache=True)(_slope_work_py)
    _close_chunk = numba.njit(cache=True)(_close_chunk_py)
    _verlet_steps_nb = numba.njit(cache=True, fastmath=False)(_verlet_steps_py)
    # no fastmath (same numbers); the numpy error model drops the division's zero check
    _verlet_steps_simd_nb = numba.njit(cache=True, fastmath=False, error_model="numpy")(_verlet_steps_simd_py)
else:  # pragma: no cover
    _acceleration_nb = _acceleration_py
    _tension_at, _axial_step, _record = _tension_at_py, _axial_step_py, _record_py
    _slope_work, _close_chunk = _slope_work_py, _close_chunk_py
    _verlet_steps_nb = _verlet_steps_py
    _verlet_steps_simd_nb = _verlet_steps_simd_py


@add_scheme("verlet")
class VerletScheme:
    """Strang-split drag (exact) + Stormer-Verlet, numba-compiled, loops laid out for SIMD
    (``_verlet_steps_simd_py``: the reference's numbers bit for bit, ~1.5x faster)."""

    kernel = staticmethod(_verlet_steps_simd_nb)


@add_scheme("verlet_reference")
class VerletReferenceScheme:
    """The Verlet kernel as it was before issue 12's speed work (``_verlet_steps_py``, compiled):
    the reference the fast kernel is checked against (tests/test_fdm.py, bench/bench_fdm.py)."""

    kernel = staticmethod(_verlet_steps_nb)


@add_scheme("verlet_python")
class VerletPythonScheme:
    """The same algorithm run by the Python interpreter (reference for the compiled kernel; slow)."""

    kernel = staticmethod(_verlet_steps_py)


# ---------------------------------------------------------------------------------------
# heave input
# ---------------------------------------------------------------------------------------
def heave_at_times(heave_m, t0: float, duration_s: float, times: np.ndarray) -> np.ndarray:
    """Heave [m] at ``times`` from a callable h(t_abs), or samples equally spaced over
    [t0, t0 + duration] inclusive (linear interpolation), or a single value (held)."""
    if callable(heave_m):
        try:
            out = np.asarray(heave_m(times), dtype=float)
            if out.shape != times.shape:
                raise ValueError
        except Exception:
            out = np.array([float(heave_m(float(t))) for t in times])
    else:
        arr = np.asarray(heave_m, dtype=float)
        if arr.ndim == 0 or arr.size == 1:
            out = np.full(times.shape, float(arr.reshape(-1)[0]))
        elif arr.ndim != 1:
            raise ValueError(f"heave_m must be a callable, a number or a 1-D array, got shape {arr.shape}")
        else:
            ts = np.linspace(t0, t0 + duration_s, arr.size)
            out = np.interp(times, ts, arr)
    if not np.all(np.isfinite(out)):
        raise ValueError("heave_m contains non-finite values")
    return out


# ---------------------------------------------------------------------------------------
# recording into caller-owned buffers
# ---------------------------------------------------------------------------------------
class ProbeRecorder:
    """Preallocated buffers the compiled kernel appends samples to (``advance(recorder=)``).

    Every ``every_s`` of simulated time (whole steps, at least one, counted across calls) one
    row: ``w[row]`` = w at ``nodes`` [m], ``x[row]`` = the axial state, ``t[row]`` =
    ``time_offset_s`` + simulated time [s], ``h[row]`` = heave [m].  ``rows`` are filled;
    the owner reads ``[:rows]`` and calls :meth:`clear`.  Grows (doubling) when a call needs
    more room than is left, so no sample is dropped.
    """

    def __init__(self, nodes, every_s: float, n_axial_states: int, capacity: int = 1024):
        self.nodes = np.ascontiguousarray(nodes, dtype=np.int64)
        if not (every_s > 0):
            raise ValueError(f"every_s must be > 0, got {every_s!r}")
        self.every_s = float(every_s)
        self.time_offset_s = 0.0         # [s] added to the simulated time in ``t``
        self._pos = np.zeros(2, dtype=np.int64)   # [next row, steps since the last record]
        self._steps = (math.nan, 1)
        rows = max(1, int(capacity))
        self._w = np.zeros((rows, self.nodes.size))
        self._x = np.zeros((rows, int(n_axial_states)))
        self._aux = np.zeros((rows, 2))
        self._td = np.zeros(rows)

    def steps_per_record(self, dt_s: float) -> int:
        if self._steps[0] != dt_s:
            self._steps = (dt_s, max(1, int(round(self.every_s / dt_s))))
        return self._steps[1]

    def reserve(self, rows: int) -> None:
        """Make room for ``rows`` more samples (the buffers double when they must grow)."""
        need = self.rows + rows
        if need > self._w.shape[0]:
            k, cap = self.rows, 2 * need
            for name in ("_w", "_x", "_aux"):
                old = getattr(self, name)
                new = np.zeros((cap,) + old.shape[1:])
                new[:k] = old[:k]
                setattr(self, name, new)
            self._td = np.zeros(cap)

    def kernel_buffers(self):
        return self.nodes, self._w, self._td, self._x, self._pos, self._aux

    @property
    def rows(self) -> int:
        return int(self._pos[0])

    @property
    def w(self) -> np.ndarray:
        return self._w

    @property
    def x(self) -> np.ndarray:
        return self._x

    @property
    def aux(self) -> np.ndarray:
        """(capacity, 2): t and h of each row."""
        return self._aux

    @property
    def t(self) -> np.ndarray:
        return self._aux[:, 0]

    @property
    def h(self) -> np.ndarray:
        return self._aux[:, 1]

    def clear(self) -> None:
        """Forget the rows (the step count to the next record is kept)."""
        self._pos[0] = 0


# ---------------------------------------------------------------------------------------
# simulator
# ---------------------------------------------------------------------------------------
class RiserSimulator:
    """Incremental time-domain simulator of eq. (1) with hinged ends (eq. 5).

    Create once, then ``advance(duration_s, heave_m)`` repeatedly; read the current profile
    (deflection, velocity, curvature, bending stress, dynamic tension) at any time.  The
    state after chunked advances equals one long advance when the chunk lengths are whole
    multiples of ``dt_s`` (otherwise each chunk is split into equal steps no longer than the
    default step, a difference of the scheme's O(dt^2) error).
    """

    #: the grid and operator class of this simulator (a scheme's simulator may bring its own)
    discretization = Discretization

    def __new__(cls, params=None, segments=400, scheme=DEFAULT_SCHEME, *args, **kwargs):
        # the scheme's simulator class (a graded-grid scheme has its own grid and read-outs)
        target = getattr(SCHEMES.get(scheme), "simulator", cls)
        return super().__new__(target if issubclass(target, cls) else cls)

    def __init__(self, params: RiserParams, segments: int = 400, scheme: str = DEFAULT_SCHEME,
                 initial_amplitude: float = DEFAULT_INITIAL_AMPLITUDE, *, dt_s: float | None = None,
                 cfl: float = 0.5, design_heave_m: float | None = None,
                 initial_shape: str = DEFAULT_INITIAL_SHAPE):
        if scheme not in SCHEMES or getattr(SCHEMES[scheme], "simulator", RiserSimulator) is not type(self):
            raise ValueError(f"scheme must be one of {sorted(SCHEMES)}, got {scheme!r}")
        if not (0.0 < cfl <= 0.95):
            raise ValueError(f"cfl must be in (0, 0.95], got {cfl!r}")
        if not math.isfinite(initial_amplitude):
            raise ValueError(f"initial_amplitude must be finite, got {initial_amplitude!r}")
        self.params = params
        self.scheme = scheme
        self._kernel = SCHEMES[scheme].kernel
        self.disc = type(self).discretization.build(params, segments)
        self.initial_amplitude = float(initial_amplitude)
        parse_initial_shape(initial_shape)
        self.initial_shape = initial_shape
        self._seed_shape = None            # phi(z) of the seed, built once by reset()
        self.cfl = float(cfl)
        self.design_heave_m = (2.0 * params.critical_amplitude_m if design_heave_m is None
                               else float(design_heave_m))
        d = self.disc
        self._td_gain = float(np.max(np.abs(d.ss_d))) if d.ss_d.size else params.k_n_m
        self._td_factor = 1.0 if d.n_axial_states == 0 else 2.0
        self.dt_stable_s = self._dt_stable_for(self.design_heave_m)
        if dt_s is None:
            self.dt_s = self.cfl * self.dt_stable_s
        else:
            if not (0.0 < dt_s < self.dt_stable_s):
                raise ValueError(f"dt_s must be in (0, {self.dt_stable_s:.4g}) s (Verlet limit), got {dt_s!r}")
            self.dt_s = float(dt_s)
        self._hold_cache: dict = {}
        self.reset()

    # ---- setup --------------------------------------------------------------------
    def _dt_stable_for(self, heave_abs_max_m: float) -> float:
        tmax = float(np.max(np.abs(self.disc.t0_half_n))) + self._td_factor * self._td_gain * heave_abs_max_m
        return 2.0 / self.disc.omega_max_bound(tmax)

    def reset(self) -> None:
        """Back to eq. (20): w = eta_hat L phi(z) (phi = sin(pi z / L) unless ``initial_shape``
        says otherwise: physics/nonlinear/imperfection.py), w_t = 0, t = 0; peaks and flag cleared."""
        d = self.disc
        S = d.segments
        self.time_s = 0.0
        if self._seed_shape is None:
            self._seed_shape = initial_shape_values(self.params, d.z_m, self.initial_shape)
        self._w = self.initial_amplitude * self.params.length_m * self._seed_shape
        self._w[0] = 0.0
        self._w[S] = 0.0
        self._v = np.zeros(S + 1)
        self._acc = np.zeros(S + 1)
        self._x = np.zeros(d.n_axial_states)
        self._heave_now = 0.0
        self._probe_cache = (b"", _NO_PROBES)   # (depths bytes, nodes) of the last probes
        self._state = np.zeros(2)
        self._validity = False
        self._state[1] = self._slope2_now()
        self._state[0] = self._state[1]
        self.reset_peaks()

    def reset_peaks(self) -> None:
        """Restart the running maxima (deflection, curvature) from the current state."""
        self._peak_w = np.abs(self._w).copy()
        self._peak_curv = np.abs(self._curv_raw())
        self._state[0] = self._state[1]
        self._e_in = np.zeros(self.disc.segments)

    def _curv_raw(self) -> np.ndarray:
        w = self._w
        c = np.zeros_like(w)
        c[1:-1] = w[2:] - 2.0 * w[1:-1] + w[:-2]
        return c

    def _slope2_now(self) -> float:
        """max (w_{j+1} - w_j)^2 (raw, not divided by dz^2), the kernel's unit."""
        return float(np.max(np.diff(self._w) ** 2))

    def _raw_scale(self) -> float:
        """Kernel units -> physical: raw curvature, slope^2 and work carry a factor dz^2."""
        return 1.0 / self.disc.dz_m**2

    def _nearest_nodes(self, depths: np.ndarray) -> np.ndarray:
        # nearest nodes (rint rounds half to even, as round() did), vectorised
        return np.clip(np.rint(depths / self.disc.dz_m), 0, self.disc.segments).astype(np.int64)

    def _prepare_chunk(self, h0: float) -> None:
        """acc = a(w) at the chunk's first heave sample (the kernels' entry condition)."""
        d = self.disc
        _acceleration_nb(self._w, d.tension_half_n(self._x, h0), d.bend_coef, d.tens_coef, self._acc)

    def _run_kernel(self, h, dt, n, damp, probes, rec_every, rec, prof_every, prof, tdb, xrec, pos, aux,
                    t_start):
        d = self.disc
        phi, g0, g1 = self._hold(dt)
        self._kernel(self._w, self._v, self._acc, self._x, h, dt, n, d.bend_coef, d.tens_coef,
                     d.t0_half_n, d.ss_c_sel_t, d.ss_d, d.ss_c_cols, phi, g0, g1, *damp, self._peak_w,
                     self._peak_curv, self._state, probes, int(rec_every), rec, int(prof_every), prof,
                     tdb, self._e_in, xrec, pos, aux, t_start)

    # ---- stepping -----------------------------------------------------------------
    def _hold(self, dt):
        key = float(dt)
        if key not in self._hold_cache:
            if len(self._hold_cache) > 64:
                self._hold_cache.clear()
            self._hold_cache[key] = axial_hold_matrices(self.disc.ss_a, self.disc.ss_b, key)
        return self._hold_cache[key]

    def plan_steps(self, duration_s: float, heave_abs_max_m: float = 0.0) -> tuple[int, float]:
        """(number of steps, step [s]) this simulator uses for a chunk of ``duration_s``."""
        dt_max = self.dt_s
        if heave_abs_max_m > self.design_heave_m:
            dt_max = min(dt_max, self.cfl * self._dt_stable_for(heave_abs_max_m))
        n = max(1, int(math.ceil(duration_s / dt_max * (1.0 - 1e-9))))
        return n, duration_s / n

    def advance(self, duration_s: float, heave_m, *, observer: Callable | None = None,
                observe_every_s: float = 0.0, recorder: "ProbeRecorder | None" = None) -> None:
        """Advance by ``duration_s`` under heave h (positive up, m).

        ``heave_m``: a callable h(t_abs_s) -> m (vectorized or scalar), a 1-D array of samples
        equally spaced over [t, t + duration_s] inclusive of both ends (linear interpolation),
        or a single number (held constant).

        ``observer``: called as ``observer(self)`` every ``observe_every_s`` (rounded to whole
        steps, at least one) and at the chunk's end, with the state at that instant (the
        fatigue stage samples the stress this way).  The steps are the same as without an
        observer (the kernel is only entered once per observation: D(dt/2) D(dt/2) = D(dt)).

        ``recorder``: a :class:`ProbeRecorder`; the compiled kernel appends its samples (w at the
        recorder's nodes, the axial state, t and h, every ``every_s`` counted across calls) to
        the recorder's own buffers: no arrays are made per call (the fatigue stage's cost).
        """
        self._advance(duration_s, heave_m, observer=observer, observe_every_s=observe_every_s,
                      recorder=recorder)

    def advance_recorded(self, duration_s: float, heave_m, probe_depths_m=(), record_every: int = 0,
                         profile_every: int = 0, n_steps: int | None = None, *,
                         record_every_s: float = 0.0):
        """As ``advance`` and also record, every ``record_every`` steps (or, when
        ``record_every_s`` > 0, every that many seconds rounded to whole steps, at least one),
        w and w_t at the nodes nearest ``probe_depths_m``, T_d at the bottom half node and the
        axial state, and every ``profile_every`` steps the whole deflection profile.

        Returns dict(time_s, deflection_m (n, P), velocity_m_s (n, P), td_bottom_n (n,),
        heave_m (n,), axial_state (n, m), profile_time_s, profiles_m (k, S+1), probe_nodes).
        """
        return self._advance(duration_s, heave_m, probe_depths_m, record_every, profile_every, n_steps,
                             record_every_s=record_every_s)

    def _advance(self, duration_s, heave_m, probe_depths_m=(), record_every=0, profile_every=0,
                 n_steps=None, observer=None, observe_every_s=0.0, record_every_s=0.0, recorder=None):
        if not (isinstance(duration_s, (int, float, np.floating)) and math.isfinite(duration_s)
                and duration_s > 0):
            raise ValueError(f"duration_s must be a finite number > 0, got {duration_s!r}")
        d = self.disc
        t0 = self.time_s
        if n_steps is None:
            # plan with the nominal step, check the heave, re-plan if it is larger than designed
            n, dt = self.plan_steps(duration_s)
            times = t0 + dt * np.arange(n + 1)
            h = heave_at_times(heave_m, t0, duration_s, times)
            hmax = float(np.max(np.abs(h)))
            if hmax > self.design_heave_m:
                n, dt = self.plan_steps(duration_s, hmax)
                times = t0 + dt * np.arange(n + 1)
                h = heave_at_times(heave_m, t0, duration_s, times)
        else:
            n = int(n_steps)
            dt = duration_s / n
            times = t0 + dt * np.arange(n + 1)
            h = heave_at_times(heave_m, t0, duration_s, times)
            if dt >= self._dt_stable_for(float(np.max(np.abs(h)))):
                raise ValueError(f"n_steps={n} gives dt={dt:.4g} s beyond the Verlet limit")
        if record_every_s > 0:
            record_every = max(1, int(round(float(record_every_s) / dt)))
        c, q = d.lin_damp, d.quad_damp
        damp_e = math.exp(-0.5 * c * dt)
        damp_q = q * (1.0 - damp_e) / c if c > 0 else 0.5 * q * dt
        damp_e2 = math.exp(-c * dt)
        damp_q2 = q * (1.0 - damp_e2) / c if c > 0 else q * dt
        # force at the current state with this chunk's first heave sample
        # (compiled: in numpy this and the probe set-up cost ~1 ms per call, which made 0.1 s
        # chunks run 6x slower than long ones; bench/bench_fdm.py reports the chunk speeds)
        self._prepare_chunk(float(h[0]))
        if len(probe_depths_m):
            # nearest nodes (rint rounds half to even, as round() did), vectorised, and kept for
            # the next call with the same depths: the fatigue stage records ~300 stencil nodes
            # every chunk (the set-up cost ~50 us per call, ~10 % of a 1 s chunk)
            depths = np.asarray(probe_depths_m, dtype=float)
            key = depths.tobytes()
            if self._probe_cache[0] != key:
                self._probe_cache = (key, self._nearest_nodes(depths))
            probes = self._probe_cache[1]
        else:
            probes = _NO_PROBES
        nrec = n // record_every if record_every > 0 else 0
        nprof = n // profile_every if profile_every > 0 else 0
        t_start = t0
        if recorder is not None:       # the recorder's own buffers, appended to in the kernel
            if record_every or profile_every or observer is not None:
                raise ValueError("a recorder cannot be combined with other recording or an observer")
            record_every = recorder.steps_per_record(dt)
            recorder.reserve(n // record_every + 1)
            probes, rec, tdb, xrec, pos, aux = recorder.kernel_buffers()
            t_start = recorder.time_offset_s + t0
            prof = _NO_AUX
        else:
            rec = np.zeros((nrec, 2 * probes.size))
            tdb = np.zeros(nrec)
            xrec = np.zeros((nrec, d.n_axial_states))
            prof = np.zeros((nprof, d.segments + 1))
            pos, aux = (np.zeros(2, dtype=np.int64), np.zeros((nrec, 2))) if nrec else (_NO_POS, _NO_AUX)
        damp = (damp_e, damp_q, damp_e2, damp_q2)
        if observer is None:
            self._run_kernel(h, dt, n, damp, probes, record_every, rec, profile_every, prof, tdb, xrec, pos,
                             aux, t_start)
        else:  # observation hook: the same steps, the kernel entered once per observation
            if record_every or profile_every:
                raise ValueError("observer and recording cannot be combined")
            every = max(1, int(round(float(observe_every_s) / dt)))
            for i0 in range(0, n, every):
                m = min(every, n - i0)
                self._run_kernel(h[i0:i0 + m + 1], dt, m, damp, probes, 0, rec, 0, prof, tdb, xrec, _NO_POS,
                                 _NO_AUX, 0.0)
                self.time_s = t0 + dt * (i0 + m)
                self._heave_now = float(h[i0 + m])
                observer(self)
        self.time_s = t0 + duration_s
        self._heave_now = float(h[-1])
        if self._state[0] * self._raw_scale() > VALIDITY_SLOPE_SQUARED:
            self._validity = True
        if not np.all(np.isfinite(self._w)):
            raise FloatingPointError(f"simulation diverged at t = {self.time_s:.3f} s (dt = {dt:.4g} s)")
        if (record_every or profile_every) and recorder is None:
            npr = probes.size
            return {"time_s": t0 + dt * record_every * np.arange(1, nrec + 1) if nrec else np.zeros(0),
                    "deflection_m": rec[:, :npr], "velocity_m_s": rec[:, npr:], "td_bottom_n": tdb,
                    "profile_time_s": (t0 + dt * profile_every * np.arange(1, nprof + 1)
                                       if nprof else np.zeros(0)),
                    "profiles_m": prof, "probe_nodes": probes.copy(), "dt_s": dt,
                    "heave_m": h[record_every * np.arange(1, nrec + 1)], "axial_state": xrec}
        return None

    # ---- read-out -----------------------------------------------------------------
    @property
    def segments(self) -> int:
        return self.disc.segments

    @property
    def z_m(self) -> np.ndarray:
        """Node depths, z = 0 at the top, z = L at the sea bed [m] (S+1 nodes)."""
        return self.disc.z_m.copy()

    @property
    def deflection_m(self) -> np.ndarray:
        return self._w.copy()

    @property
    def velocity_m_s(self) -> np.ndarray:
        return self._v.copy()

    @property
    def curvature_per_m(self) -> np.ndarray:
        """w'' at the nodes (central differences; 0 at the hinges by eq. 5) [1/m]."""
        return self._curv_raw() * self._raw_scale()

    @property
    def bending_stress_pa(self) -> np.ndarray:
        """sigma_b = E w'' D_o / 2 (eq. 21), signed, at the nodes [Pa]."""
        p = self.params
        return p.youngs_modulus_pa * self.curvature_per_m * p.outer_diameter_m / 2.0

    @property
    def max_slope_squared(self) -> float:
        """max over the riser of (dw/dz)^2 now (segment differences) [-]."""
        return float(self._state[1]) * self._raw_scale()

    @property
    def validity_exceeded(self) -> bool:
        """True once (dw/dz)^2 > 0.2 anywhere at any step since the last reset() (sticky)."""
        return bool(self._validity)

    @property
    def peak_deflection_m(self) -> float:
        """max |w| over the riser and over time since start / reset_peaks() [m]."""
        return float(np.max(self._peak_w))

    @property
    def peak_deflection_profile_m(self) -> np.ndarray:
        """max |w| over time at each node since start / reset_peaks() [m]."""
        return self._peak_w.copy()

    @property
    def peak_bending_stress_pa(self) -> float:
        """max |sigma_b| over the riser and over time since start / reset_peaks() [Pa]."""
        return float(np.max(self.peak_bending_stress_profile_pa))

    @property
    def peak_bending_stress_profile_pa(self) -> np.ndarray:
        p = self.params
        return self._peak_curv * self._raw_scale() * p.youngs_modulus_pa * p.outer_diameter_m / 2.0

    @property
    def peak_slope_squared(self) -> float:
        """max (dw/dz)^2 since start / reset_peaks() [-]."""
        return float(self._state[0]) * self._raw_scale()

    @property
    def tension_work_profile_j_m(self) -> np.ndarray:
        """Work done by the tension fluctuation since start / reset_peaks(), per metre, at the
        half nodes [J/m]: integral of (1/2) dT_d/dt (dw/dz)^2 dt (energy balance of eq. 1)."""
        return self._e_in * self._raw_scale()

    @property
    def heave_m(self) -> float:
        """Heave at the current time (last sample used) [m]."""
        return self._heave_now

    @property
    def axial_state(self) -> np.ndarray:
        """x of the tension seam's axial state space, T_d = C x + D h at the half nodes (a view:
        read, do not modify; empty for the inextensible model)."""
        return self._x

    @property
    def dynamic_tension_n(self) -> np.ndarray:
        """T_d at the nodes now [N] (half-node values averaged; end nodes take the end half node)."""
        d = self.disc
        th = d.tension_half_n(self._x, self._heave_now) - d.t0_half_n
        out = np.empty(d.segments + 1)
        out[1:-1] = 0.5 * (th[1:] + th[:-1])
        out[0] = th[0]
        out[-1] = th[-1]
        return out

    @property
    def effective_tension_n(self) -> np.ndarray:
        """T_e = T_0 + T_d at the nodes now [N]."""
        return self.params.static_tension_n(self.disc.z_m) + self.dynamic_tension_n


def compile_kernel(scheme: str = DEFAULT_SCHEME) -> float:
    """Compile (or load from cache) the numba kernel of ``scheme``; returns the seconds it took."""
    t = time.perf_counter()
    sim = RiserSimulator(RiserParams(), segments=8, scheme=scheme)
    sim.advance(sim.dt_s * 2, 0.0)
    return time.perf_counter() - t


VerletScheme.simulator = RiserSimulator
VerletReferenceScheme.simulator = RiserSimulator
VerletPythonScheme.simulator = RiserSimulator

from . import graded as _graded  # noqa: E402,F401  (registers the "graded" schemes)
from . import fourth_order as _fourth_order  # noqa: E402,F401  (registers "verlet4", the default)
