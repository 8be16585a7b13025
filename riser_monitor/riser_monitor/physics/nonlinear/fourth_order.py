"""Fourth-order differences in space, Stormer-Verlet in time (issue 12): scheme ``"verlet4"``.

Same model, grid (the paper's uniform S segments, dz = L / S), hinged ends, drag, damping, tension
seam, time stepping and API as ``fdm.RiserSimulator`` (scheme ``"verlet"``, second-order
differences, kept as the reference); only the spatial operator is of fourth order:

    w''   ~ u_j = (-w_{j-2} + 16 w_{j-1} - 30 w_j + 16 w_{j+1} - w_{j+2}) / (12 dz^2)
    w'''' ~ (-u_{j-2} + 16 u_{j-1} - 30 u_j + 16 u_{j+1} - u_{j+2}) / (12 dz^2)
    w'    ~ s_{j+1/2} = (w_{j-1} - 27 w_j + 27 w_{j+1} - w_{j+2}) / (24 dz)        (half nodes)
    (T w')' ~ (F_{j-3/2} - 27 F_{j-1/2} + 27 F_{j+1/2} - F_{j+3/2}) / (24 dz),  F = T_{j+1/2} s_{j+1/2}

Hinges (eq. 5, w = w'' = 0): w and u are continued as odd functions about each end
(w_{-k} = -w_k, w_{S+k} = -w_{S-k}, the dummy nodes of the second-order scheme, two deep), the
flux F as an even one (F_{-1/2} = F_{1/2}, F_{S+1/2} = F_{S-1/2}).  With these continuations the
stiffness is K/M = EI/M D2 D2 + 1/M D^T diag(T) D with D2 the (symmetric) interior second
difference and D the half-node slope, i.e. the Euler-Lagrange operator of the discrete energy
(1/2) sum EI u_j^2 dz + (1/2) sum T_{j+1/2} s_{j+1/2}^2 dz: symmetric, and the tension work
(1/2) dT s^2 the kernel accumulates is that energy's exchange, as in ``"verlet"``.

Why (docs/physics-nonlinear.md section 9): the sub-critical buckling pulse is carried by waves a
few buckling lengths (EI/W_a)^(1/3) = 28 m long.  The second-order bending stencil's relative error
for a wave of k dz is ~(k dz)^2 / 6: 19 % of the stiffness at 28 m and dz = 5 m, so at S = 400 the
riser buckles as a softer beam, into a pulse train 48 % below the converged stress.  The
fourth-order operator's error is ~(k dz)^4 / 45 (4 % there), and a smaller share at the longer
waves; the pulse statistic converges from S = 200.

Stability: Verlet needs dt < 2 / omega_max; Gershgorin gives omega_max^2 <= (64/12)^2 EI/(M dz^4)
+ (56/24)^2 T_max/(M dz^2) (the second-order scheme: 16 and 4), so the step is 0.82 of
``"verlet"``'s at S = 400 (the bending term dominates from S = 400 on: 0.75 in the limit).  Stress sigma_b = E u D_o / 2 (eq. 21) with the fourth-order u;
slopes for the validity flag and the tension work from s.
"""
from __future__ import annotations

import math

import numpy as np

from .fdm import (_HAVE_NUMBA, Discretization, RiserSimulator, _axial_step, _record, _tension_at,
                  add_scheme)

try:
    import numba
except ImportError:  # pragma: no cover
    numba = None

#: Gershgorin factors of the fourth-order stencils: (sum |D2 coefficients|)^2 and (sum |D|)^2.
BENDING_BOUND = (64.0 / 12.0) ** 2
TENSION_BOUND = (56.0 / 24.0) ** 2


class FourthOrderDiscretization(Discretization):
    """The uniform grid of ``Discretization`` with the fourth-order operator (module docstring)."""

    def omega_max_bound(self, tension_max_n: float) -> float:
        """Gershgorin bound on the highest frequency of the undamped system [rad/s]."""
        return math.sqrt(BENDING_BOUND * self.bend_coef + TENSION_BOUND * abs(tension_max_n) * self.tens_coef)

    def curvature_stencil(self) -> tuple[tuple[int, ...], tuple[float, ...]]:
        """(node offsets, weights) of dz^2 w'' at a node: the fourth-order u_j."""
        return (-2, -1, 0, 1, 2), (-1.0 / 12.0, 16.0 / 12.0, -30.0 / 12.0, 16.0 / 12.0, -1.0 / 12.0)

    def operators(self) -> tuple[np.ndarray, np.ndarray]:
        """(D2, D): the raw interior second difference dz^2 w'' (n x n, n = S - 1, symmetric) and
        the raw half-node slope dz w' (S x n), hinge continuations folded in."""
        S = self.segments
        n = S - 1
        ext = np.zeros((S + 5, n))          # rows: nodes -2 .. S+2; ext @ w_interior = padded w
        idx = np.arange(n)
        ext[idx + 3, idx] = 1.0             # node j = idx + 1 at row j + 2
        ext[1] = -ext[3]                    # w_{-1} = -w_1
        ext[0] = -ext[4]                    # w_{-2} = -w_2
        ext[S + 3] = -ext[S + 1]            # w_{S+1} = -w_{S-1}
        ext[S + 4] = -ext[S]                # w_{S+2} = -w_{S-2}
        c2 = np.array([-1.0, 16.0, -30.0, 16.0, -1.0]) / 12.0
        d2 = sum(c2[m] * ext[m + 1:m + 1 + n] for m in range(5))          # nodes 1..S-1
        c1 = np.array([1.0, -27.0, 27.0, -1.0]) / 24.0
        d1 = sum(c1[m] * ext[m + 1:m + 1 + S] for m in range(4))          # half nodes 1/2..S-1/2
        return d2, d1

    def stiffness_matrix(self, tension_half_n: np.ndarray) -> np.ndarray:
        """K / M on the interior nodes (dense, symmetric) [1/s^2]."""
        d2, d1 = self.operators()
        T = np.asarray(tension_half_n, dtype=float)
        return self.bend_coef * (d2 @ d2) + self.tens_coef * (d1.T @ (T[:, None] * d1))

    def stiffness_matrix_banded(self, tension_half_n: np.ndarray) -> np.ndarray:
        """K / M in scipy's symmetric banded 'upper' form (5 rows: bandwidth 4)."""
        k = self.stiffness_matrix(tension_half_n)
        n = k.shape[0]
        ab = np.zeros((5, n))
        for b in range(5):
            ab[4 - b, b:] = np.diagonal(k, b)
        return ab


def odd_padded(w: np.ndarray) -> np.ndarray:
    """w (S+1 nodes, hinged) padded two nodes deep with the odd continuations: g[k + 2] = w_k,
    w_{-k} = -w_k, w_{S+k} = -w_{S-k}."""
    S = w.shape[0] - 1
    g = np.zeros(S + 5)
    g[2:S + 3] = w
    g[2] = g[S + 2] = 0.0
    g[1], g[0], g[S + 3], g[S + 4] = -g[3], -g[4], -g[S + 1], -g[S]
    return g


def half_node_slopes(g: np.ndarray) -> np.ndarray:
    """Raw fourth-order slopes dz w' at the S half nodes from ``odd_padded`` values."""
    S = g.shape[0] - 5
    return (g[1:S + 1] - 27.0 * g[2:S + 2] + 27.0 * g[3:S + 3] - g[4:S + 4]) / 24.0


def reference_acceleration4(disc: Discretization, w: np.ndarray, tension_half_n: np.ndarray) -> np.ndarray:
    """Readable numpy version of the fourth-order force a(w, t) / M at all S+1 nodes [m/s^2]
    (``fdm.reference_rhs(disc, heave, reference_acceleration4)`` for scipy's solvers)."""
    S = disc.segments
    g = odd_padded(np.asarray(w, dtype=float))
    u = np.zeros(S + 5)
    u[3:S + 2] = (-g[1:S] + 16 * g[2:S + 1] - 30 * g[3:S + 2] + 16 * g[4:S + 3] - g[5:S + 4]) / 12.0
    u[1], u[0], u[S + 3], u[S + 4] = -u[3], -u[4], -u[S + 1], -u[S]
    bend = (-u[1:S] + 16 * u[2:S + 1] - 30 * u[3:S + 2] + 16 * u[4:S + 3] - u[5:S + 4]) / 12.0
    s = half_node_slopes(g)
    f = np.empty(S + 2)
    f[1:S + 1] = np.asarray(tension_half_n) * s
    f[0], f[S + 1] = f[1], f[S]
    div = (f[0:S - 1] - 27 * f[1:S] + 27 * f[2:S + 1] - f[3:S + 2]) / 24.0
    acc = np.zeros(S + 1)
    acc[1:S] = -disc.bend_coef * bend + disc.tens_coef * div
    return acc


# ---------------------------------------------------------------------------------------
# kernel
# ---------------------------------------------------------------------------------------
def _pad_odd_py(src, dst):
    """dst (S+5) <- src (S+1 nodes) padded two deep with the odd continuations about both hinges
    (dst[k + 2] = src_k, src_{-k} = -src_k, src_{S+k} = -src_{S-k})."""
    S = src.shape[0] - 1
    for k in range(S + 1):
        dst[k + 2] = src[k]
    dst[1] = -dst[3]
    dst[0] = -dst[4]
    dst[S + 3] = -dst[S + 1]
    dst[S + 4] = -dst[S]


def _curvature4_py(w, g, u):
    """g (S+5) <- w padded with the odd continuations (``_pad_odd``); u (S+1) <- raw
    dz^2 w'' at the nodes (0 at the hinges)."""
    S = w.shape[0] - 1
    _pad_odd(w, g)
    u[0] = 0.0
    u[S] = 0.0
    for j in range(1, S):
        u[j] = (-g[j] + 16.0 * g[j + 1] - 30.0 * g[j + 2] + 16.0 * g[j + 3] - g[j + 4]) * (1.0 / 12.0)


def _force4_py(w, th, b4, tc, g, u, up, s, f, acc):
    """acc = a(w) / M at the interior nodes (module docstring; raw units as ``fdm``); also
    u (raw curvature at the nodes) and s (raw slope dz w' at the half nodes).  Scratch: g, up
    (S+5), f (S+2)."""
    S = w.shape[0] - 1
    _curvature4(w, g, u)
    _pad_odd(u, up)
    for j in range(S):
        sj = (g[j + 1] - 27.0 * g[j + 2] + 27.0 * g[j + 3] - g[j + 4]) * (1.0 / 24.0)
        s[j] = sj
        f[j + 1] = th[j] * sj
    f[0] = f[1]
    f[S + 1] = f[S]
    acc[0] = 0.0
    acc[S] = 0.0
    for j in range(1, S):
        bend = (-up[j] + 16.0 * up[j + 1] - 30.0 * up[j + 2] + 16.0 * up[j + 3] - up[j + 4]) * (1.0 / 12.0)
        div = (f[j - 1] - 27.0 * f[j] + 27.0 * f[j + 1] - f[j + 2]) * (1.0 / 24.0)
        acc[j] = -b4 * bend + tc * div


def _verlet4_steps_py(w, v, acc, x, h, dt, nsteps, b4, tc, t0h, csel, ssd, cols, phi, g0, g1,
                      damp_e, damp_q, damp_e2, damp_q2, peak_w, peak_curv, state, probes, rec_every,
                      rec_out, prof_every, prof_out, td_bottom_out, e_in, x_out, rec_pos, rec_aux,
                      t_start):
    """n Strang-split Verlet steps D(dt/2) V(dt) D(dt/2) with the fourth-order force; the
    arguments, buffers and raw units of ``fdm._verlet_steps_py`` (peak_curv: max |dz^2 w''|,
    state and e_in from the fourth-order half-node slopes)."""
    S = w.shape[0] - 1
    ns = x.shape[0]
    th = np.empty(S)
    thp = np.empty(S)
    xn = np.empty(ns)
    g = np.empty(S + 5)
    up = np.empty(S + 5)
    u = np.empty(S + 1)
    s = np.empty(S)
    f = np.empty(S + 2)
    _tension_at(x, h[0], t0h, ssd, csel, cols, thp)
    nrec = rec_pos[0]
    since = rec_pos[1]
    nprof = 0
    half = 0.5 * dt
    peak_s2 = np.zeros(S)
    for i in range(nsteps):
        de = damp_e if i == 0 else damp_e2
        dq = damp_q if i == 0 else damp_q2
        for j in range(1, S):
            vj = v[j] * de / (1.0 + dq * abs(v[j])) + half * acc[j]
            v[j] = vj
            w[j] += dt * vj
        if ns > 0:
            _axial_step(x, xn, phi, g0, g1, h[i], h[i + 1])
        _tension_at(x, h[i + 1], t0h, ssd, csel, cols, th)
        _force4(w, th, b4, tc, g, u, up, s, f, acc)
        # running maxima by np.maximum: numba's scalar max() compiled to a loop 2.3x slower here
        # (the same values: the arguments are never NaN in a run that has not diverged)
        for j in range(1, S):
            v[j] += half * acc[j]
            peak_w[j] = np.maximum(peak_w[j], np.abs(w[j]))
            peak_curv[j] = np.maximum(peak_curv[j], np.abs(u[j]))
        for j in range(S):
            d2 = s[j] * s[j]
            peak_s2[j] = np.maximum(peak_s2[j], d2)
            e_in[j] += 0.5 * (th[j] - thp[j]) * d2
        # recording rows inline (as the other kernels): a helper call for them cost 6-7 % at S = 400
        since += 1
        if rec_every > 0 and since >= rec_every and nrec < rec_out.shape[0]:
            since = 0
            nrec = _record(w, v, th, t0h, x, probes, damp_e, damp_q, rec_out, td_bottom_out, x_out, rec_aux,
                           t_start + dt * (i + 1), h[i + 1], nrec)
        if prof_every > 0 and (i + 1) % prof_every == 0 and nprof < prof_out.shape[0]:
            for j in range(S + 1):
                prof_out[nprof, j] = w[j]
            nprof += 1
        th, thp = thp, th          # this step's tension is the next step's previous one (no copy)
    if rec_every > 0:
        rec_pos[0] = nrec
        rec_pos[1] = since
    # closing half drag flow (v at the chunk's end time); slope maxima
    for j in range(1, S):
        v[j] = v[j] * damp_e / (1.0 + damp_q * abs(v[j]))
    slope2max = state[0]
    if nsteps > 0:
        s2now = 0.0
        for j in range(S):
            s2now = max(s2now, s[j] * s[j])
            slope2max = max(slope2max, peak_s2[j])
        state[0] = slope2max
        state[1] = s2now
    return slope2max


if _HAVE_NUMBA:
    _pad_odd = numba.njit(cache=True)(_pad_odd_py)
    _curvature4 = numba.njit(cache=True)(_curvature4_py)
    _force4 = numba.njit(cache=True)(_force4_py)
    _verlet4_steps_nb = numba.njit(cache=True, error_model="numpy")(_verlet4_steps_py)
else:  # pragma: no cover
    _pad_odd, _curvature4, _force4, _verlet4_steps_nb = _pad_odd_py, _curvature4_py, _force4_py, _verlet4_steps_py


# ---------------------------------------------------------------------------------------
# simulator
# ---------------------------------------------------------------------------------------
class FourthOrderRiserSimulator(RiserSimulator):
    """``RiserSimulator`` with the fourth-order spatial operator (module docstring); same grid,
    step rule (``cfl`` times the Verlet limit of this operator), read-outs and API.  Built by
    ``RiserSimulator(..., scheme="verlet4")`` (the default scheme)."""

    discretization = FourthOrderDiscretization

    _work = None                   # the force's scratch arrays (g, u, up, s, f), made once

    def _scratch(self):
        if self._work is None:
            S = self.disc.segments
            self._work = (np.empty(S + 5), np.empty(S + 1), np.empty(S + 5), np.empty(S), np.empty(S + 2))
        return self._work

    def _curv_raw(self) -> np.ndarray:
        u = np.zeros(self.disc.segments + 1)
        _curvature4(self._w, self._scratch()[0], u)
        return u

    def _slope2_now(self) -> float:
        """max s^2 over the half nodes (raw: dz^2 (dw/dz)^2, the kernel's unit)."""
        return float(np.max(half_node_slopes(odd_padded(self._w)) ** 2))

    def _prepare_chunk(self, h0: float) -> None:
        d = self.disc
        g, u, up, s, f = self._scratch()
        _force4(self._w, d.tension_half_n(self._x, h0), d.bend_coef, d.tens_coef, g, u, up, s, f, self._acc)


@add_scheme("verlet4")
class Verlet4Scheme:
    """Strang-split drag (exact) + Stormer-Verlet with fourth-order differences in space,
    numba-compiled (module docstring)."""

    kernel = staticmethod(_verlet4_steps_nb)
    simulator = FourthOrderRiserSimulator


@add_scheme("verlet4_python")
class Verlet4PythonScheme(Verlet4Scheme):
    """The same algorithm run by the Python interpreter (reference for the compiled kernel; slow)."""

    kernel = staticmethod(_verlet4_steps_py)
