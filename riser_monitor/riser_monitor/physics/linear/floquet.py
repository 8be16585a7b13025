"""Floquet stability of the straight riser under harmonic heave (paper eqs. 9-16).

Galerkin system (eq. 8-9, dimensional; see ``modes`` for the normalization):

    q'' + c q' + Lambda q + (k h(t) / M) G q = 0,    h(t) = a sin(Omega t),

with Lambda = diag(omega_n^2), c = mu A1 / M (uniform linear damping, eq. 1) and
``G_nm = (1/L) int g phi_n' phi_m' dz`` (``B_nm = -L^2 G_nm`` of eq. 8 for g == 1).
The state transition matrix over one period T = 2 pi / Omega (eqs. 12-14) is the
monodromy; the riser is stable if all its eigenvalues (Floquet multipliers) satisfy
|mu_i| <= 1 (eq. 16).

Fast method (``method="fast"``), exact reformulations of eq. (9):

1. Damping: q = exp(-c t / 2) p turns (9) into the undamped Hill system
   ``p'' + (Lambda - c^2/4 + (k h / M) G) p = 0``; the multipliers of (9) are
   exp(-c T / 2) times those of this Hamiltonian system.
2. Time reversal: with s = t - T/4, sin(Omega t) = cos(Omega s) is even in s, so the
   solution matrix obeys U(-s) = R U(s) R, R = diag(I, -I).  The monodromy over
   [-T/2, T/2] is U(T/2) R U(T/2)^{-1} R, and with U(T/2) = [[A, B], [C, D]] one has
   (Mono + Mono^{-1}) / 2 = diag(X, X^T), X = A D^T + B C^T.  Each eigenvalue lambda of
   the N x N matrix X gives the multiplier pair lambda +- sqrt(lambda^2 - 1).  Only half a
   period is integrated.
3. The half period is integrated by a fixed-step 8th-order Runge-Kutta scheme (the
   12-stage DOP853 tableau of Dormand & Prince / Hairer, coefficients as in
   scipy.integrate) batched over all amplitudes of one Omega (numba, parallel over
   amplitudes).  Steps per half period follow from the fastest effective frequency
   (``STEP_PHASE_RAD`` radians per step); ``tests/test_floquet.py`` checks the result
   against the plain integration of eq. (9) by scipy's adaptive DOP853 at rtol 1e-10.
   Two compiled kernels (``KERNELS``): ``"fast"`` (default) and ``"reference"`` (the kernel
   before issue 12's layout pass) give the same numbers bit for bit (docs/physics-stability.md
   section 6).

Reference method (``method="reference"``): eq. (9) as written, damped, over a full
period from t = 0, by ``scipy.integrate.solve_ivp`` (DOP853), all 2N columns at once.

Heave sign: h positive up (project convention); the paper's ``-k a sin`` is a
half-period shift of ours, which leaves the multipliers unchanged.
"""
from __future__ import annotations

import math
import sys
import time
import types
from dataclasses import dataclass

import numpy as np
from numba import njit, prange

from ...maps.store import GridMap
from .modes import compute_modes
from ..model.params import RiserParams
from ..model.tension import tension_model_for

DEFAULT_N_MODES = 16          # converged choice: verdicts for a < a_crit unchanged from N = 16 to 20 (docs)
STABILITY_TOLERANCE = 1e-6    # unstable if max |mu| > 1 + tol (undamped maps sit at |mu| = 1)
STEP_PHASE_RAD = 0.8          # fixed RK8 step: h * omega_eff (rel. error < 1e-7, see tests)
MIN_STEPS = 12

# ---- DOP853 8th-order tableau (12 stages), coefficients as in scipy.integrate ------------
_C = (0.0, 0.05260015195876773, 0.0789002279381516, 0.1183503419072274, 0.2816496580927726, 0.3333333333333333, 0.25, 0.3076923076923077, 0.6512820512820513, 0.6, 0.8571428571428571, 1.0,)
_B = (0.054293734116568765, 0.0, 0.0, 0.0, 0.0, 4.450312892752409, 1.8915178993145003, -5.801203960010585, 0.3111643669578199, -0.1521609496625161, 0.20136540080403034, 0.04471061572777259,)
_A = (
    (),
    (0.05260015195876773,),
    (0.0197250569845379, 0.0591751709536137),
    (0.02958758547680685, 0.0, 0.08876275643042054),
    (0.2413651341592667, 0.0, -0.8845494793282861, 0.924834003261792),
    (0.037037037037037035, 0.0, 0.0, 0.17082860872947386, 0.12546768756682242),
    (0.037109375, 0.0, 0.0, 0.17025221101954405, 0.06021653898045596, -0.017578125),
    (0.03709200011850479, 0.0, 0.0, 0.17038392571223998, 0.10726203044637328, -0.015319437748624402, 0.008273789163814023),
    (0.6241109587160757, 0.0, 0.0, -3.3608926294469414, -0.868219346841726, 27.59209969944671, 20.154067550477894, -43.48988418106996),
    (0.47766253643826434, 0.0, 0.0, -2.4881146199716677, -0.590290826836843, 21.230051448181193, 15.279233632882423, -33.28821096898486, -0.020331201708508627),
    (-0.9371424300859873, 0.0, 0.0, 5.186372428844064, 1.0914373489967295, -8.149787010746927, -18.52006565999696, 22.739487099350505, 2.4936055526796523, -3.0467644718982196),
    (2.273310147516538, 0.0, 0.0, -10.53449546673725, -2.0008720582248625, -17.9589318631188, 27.94888452941996, -2.8589982771350235, -8.87285693353063, 12.360567175794303, 0.6433927460157636),
)

_RK_A = np.zeros((12, 12))
for _i, _row in enumerate(_A):
    _RK_A[_i, :len(_row)] = _row
_RK_B = np.array(_B)
_RK_C = np.array(_C)
_RK_ABAR = _RK_A @ _RK_A          # Nystrom form of the same scheme
_RK_BBAR = _RK_B @ _RK_A


@dataclass(frozen=True)
class FloquetResult:
    """Floquet multipliers of eq. (9) for one heave (Omega, a)."""

    omega_rad_s: float           # heave frequency Omega [rad/s]
    amplitude_m: float           # heave amplitude a [m]
    max_multiplier: float        # max |mu_i| [-] (eq. 16: stable if <= 1)
    multipliers: np.ndarray      # (2N,) complex Floquet multipliers of the damped system
    stable: bool                 # max_multiplier <= 1 + STABILITY_TOLERANCE
    n_modes: int
    tension_model: str
    method: str
    damping_factor: float        # exp(-c T / 2) [-]


class HillSystem:
    """The Galerkin system (9) for one riser and N modes, built once.

    ``coupling(Omega)`` returns G (N x N) for the tension model at frequency Omega
    (independent of Omega for the inextensible riser).
    """

    def __init__(self, params: RiserParams, n_modes: int = DEFAULT_N_MODES, basis_size=None):
        if int(n_modes) != n_modes or n_modes < 1:
            raise ValueError(f"n_modes must be a positive integer, got {n_modes!r}")
        self.params = params
        self.n_modes = int(n_modes)
        self.modes = compute_modes(params, self.n_modes, basis_size=basis_size)
        self.model = tension_model_for(params)
        self.omega_n = self.modes.omega_rad_s
        self.damping_per_s = params.linear_damping_per_s          # c = mu A1 / M
        self.eps_per_m = params.k_n_m / params.mass_per_length_kg_m  # k / M  [N/(m kg/m)]
        self._g_uniform = self.model.name == "inextensible"

    def coupling(self, omega_rad_s: float) -> np.ndarray:
        if self._g_uniform:
            return self.modes.coupling
        return self.modes.coupling_matrix(omega_rad_s)

    def steps_per_half_period(self, omega_rad_s: float, amplitude_m, G=None,
                              step_phase_rad: float = STEP_PHASE_RAD,
                              min_steps: int = MIN_STEPS) -> np.ndarray:
        """RK8 steps over T/2: ``step_phase_rad`` radians of the fastest effective frequency
        sqrt(max(omega_n^2) + (k a / M) ||G||) (or of Omega, if faster) per step, at least
        ``min_steps`` (a number-changing option for benches; maps use MIN_STEPS)."""
        G = self.coupling(omega_rad_s) if G is None else G
        w2 = self.omega_n**2 - 0.25 * self.damping_per_s**2
        g_norm = float(np.max(np.abs(np.linalg.eigvalsh(G))))
        a = np.abs(np.atleast_1d(np.asarray(amplitude_m, dtype=float)))
        w_eff = np.sqrt(max(float(w2.max()), 0.0) + self.eps_per_m * a * g_norm)
        w_eff = np.maximum(w_eff, omega_rad_s)
        half = math.pi / omega_rad_s
        return np.maximum(int(min_steps), np.ceil(w_eff * half / step_phase_rad)).astype(np.int64)


@njit(cache=True, parallel=True)
def _half_period_multipliers_reference(w2, G, eps, omega, n_steps, rk_abar, rk_b, rk_bbar, rk_c):
    """Reference kernel (the one the shipped maps were made with): max |mu| of the undamped
    Hill system p'' + (diag(w2) + eps_j cos(Omega s) G) p = 0.

    One row per amplitude ``eps[j]`` (= k a_j / M), with its own step count
    ``n_steps[j]``; the RK8 scheme in Nystrom form (exactly the DOP853 tableau applied
    to (p, p')): Y_i = Q + c_i h V + h^2 sum_l Abar_il F_l, F_i = -(w2 + e cos G) Y_i,
    Q += h V + h^2 sum bbar_l F_l, V += h sum b_l F_l, with Abar = A^2, bbar = b A.
    Returns (max_abs (na,), lam (na, N) complex eigenvalues of X = A D^T + B C^T).
    """
    n = w2.size
    m = 2 * n
    na = eps.size
    half = math.pi / omega
    out = np.empty(na)
    lams = np.empty((na, n), dtype=np.complex128)
    stages = rk_b.size
    for j in prange(na):
        h = half / n_steps[j]
        h2 = h * h
        Q = np.zeros((n, m))
        V = np.zeros((n, m))
        for i in range(n):
            Q[i, i] = 1.0
            V[i, n + i] = 1.0
        F = np.zeros((stages, n, m))
        Y = np.empty((n, m))
        e = eps[j]
        for step in range(n_steps[j]):
            s0 = step * h
            for st in range(stages):
                ch = rk_c[st] * h
                for r in range(n):
                    for col in range(m):
                        Y[r, col] = Q[r, col] + ch * V[r, col]
                for l in range(st):
                    a = rk_abar[st, l] * h2
                    if a != 0.0:
                        Fl = F[l]
                        for r in range(n):
                            for col in range(m):
                                Y[r, col] += a * Fl[r, col]
                ec = e * math.cos(omega * (s0 + ch))
                Fs = F[st]
                for r in range(n):
                    wr = w2[r]
                    for col in range(m):
                        Fs[r, col] = -wr * Y[r, col]
                    for k in range(n):
                        gk = ec * G[r, k]
                        for col in range(m):
                            Fs[r, col] -= gk * Y[k, col]
            for r in range(n):
                for col in range(m):
                    Q[r, col] += h * V[r, col]
            for st in range(stages):
                bb = rk_bbar[st] * h2
                b = rk_b[st] * h
                Fs = F[st]
                for r in range(n):
                    for col in range(m):
                        Q[r, col] += bb * Fs[r, col]
                        V[r, col] += b * Fs[r, col]
        A = np.ascontiguousarray(Q[:, :n])
        B = np.ascontiguousarray(Q[:, n:])
        C = np.ascontiguousarray(V[:, :n])
        D = np.ascontiguousarray(V[:, n:])
        X = A @ D.T + B @ C.T
        if not np.all(np.isfinite(X)):
            # overflow (absurd forcing): unbounded growth, never "stable"
            out[j] = np.inf
            continue
        lam = np.linalg.eigvals(X.astype(np.complex128))
        best = 0.0
        for i in range(n):
            root = np.sqrt(lam[i] * lam[i] - 1.0)
            v = max(abs(lam[i] + root), abs(lam[i] - root))
            if not v <= best:  # also takes a NaN, which then reads as unstable below
                best = v
            lams[j, i] = lam[i]
        out[j] = best if np.isfinite(best) else np.inf
    return out, lams


@njit(cache=True, parallel=True, error_model="numpy")
def _half_period_multipliers(w2, G, eps, omega, n_steps, rk_abar, rk_b, rk_bbar, rk_c):
    """Shipped kernel: the reference's floating-point operations on every value in the same
    order (no fastmath, no contraction), so the results are bit for bit the reference's; laid
    out for the compiler: ``error_model="numpy"``, the stage sums and the update as flat loops
    over the n x 2n state, the step's coefficients formed once per amplitude (the same products),
    and the force -(diag(w2) + e cos G) Y summed with k outside r (each element still gets
    -w2_r Y_rc first, then the k terms in ascending k).  Profile: docs/physics-stability.md
    section 6.
    """
    n = w2.size
    m = 2 * n
    nm = n * m
    na = eps.size
    half = math.pi / omega
    out = np.empty(na)
    lams = np.empty((na, n), dtype=np.complex128)
    stages = rk_b.size
    for j in prange(na):
        h = half / n_steps[j]
        h2 = h * h
        # the step's coefficients, the same products the reference forms every step
        ch_s = np.empty(stages)
        bb_s = np.empty(stages)
        b_s = np.empty(stages)
        a_s = np.zeros((stages, stages))
        l_s = np.zeros((stages, stages), dtype=np.int64)
        n_s = np.zeros(stages, dtype=np.int64)
        for st in range(stages):
            ch_s[st] = rk_c[st] * h
            bb_s[st] = rk_bbar[st] * h2
            b_s[st] = rk_b[st] * h
            cnt = 0
            for l in range(st):
                a = rk_abar[st, l] * h2
                if a != 0.0:
                    a_s[st, cnt] = a
                    l_s[st, cnt] = l
                    cnt += 1
            n_s[st] = cnt
        Q = np.zeros((n, m))
        V = np.zeros((n, m))
        for i in range(n):
            Q[i, i] = 1.0
            V[i, n + i] = 1.0
        F = np.zeros((stages, n, m))
        Y = np.empty((n, m))
        EG = np.empty((n, n))
        Qf = Q.reshape(nm)
        Vf = V.reshape(nm)
        Yf = Y.reshape(nm)
        Ff = F.reshape((stages, nm))
        e = eps[j]
        for step in range(n_steps[j]):
            s0 = step * h
            for st in range(stages):
                ch = ch_s[st]
                for p in range(nm):
                    Yf[p] = Qf[p] + ch * Vf[p]
                for q in range(n_s[st]):
                    a = a_s[st, q]
                    l = l_s[st, q]
                    for p in range(nm):
                        Yf[p] += a * Ff[l, p]
                ec = e * math.cos(omega * (s0 + ch))
                for r in range(n):
                    for k in range(n):
                        EG[r, k] = ec * G[r, k]
                Fs = F[st]
                for r in range(n):
                    wr = w2[r]
                    for col in range(m):
                        Fs[r, col] = -wr * Y[r, col]
                for k in range(n):
                    for r in range(n):
                        gk = EG[r, k]
                        for col in range(m):
                            Fs[r, col] -= gk * Y[k, col]
            for p in range(nm):
                Qf[p] += h * Vf[p]
            for st in range(stages):
                bb = bb_s[st]
                b = b_s[st]
                for p in range(nm):
                    Qf[p] += bb * Ff[st, p]
                    Vf[p] += b * Ff[st, p]
        A = np.ascontiguousarray(Q[:, :n])
        B = np.ascontiguousarray(Q[:, n:])
        C = np.ascontiguousarray(V[:, :n])
        D = np.ascontiguousarray(V[:, n:])
        X = A @ D.T + B @ C.T
        if not np.all(np.isfinite(X)):
            out[j] = np.inf
            continue
        lam = np.linalg.eigvals(X.astype(np.complex128))
        best = 0.0
        for i in range(n):
            root = np.sqrt(lam[i] * lam[i] - 1.0)
            v = max(abs(lam[i] + root), abs(lam[i] - root))
            if not v <= best:
                best = v
            lams[j, i] = lam[i]
        out[j] = best if np.isfinite(best) else np.inf
    return out, lams

def _twin(fn, suffix: str):
    """A copy of the Python function ``fn`` under its own (qualified) name.

    numba's on-disk cache files an entry under the Python function (module, qualified name, line)
    and keys it by the signature and the bytecode, not by the compile options: a serial and a
    parallel compile of one function share one entry, and whichever is compiled first is then
    loaded for both.  Measured before this twin: the parallel map kernel ran the serial code (no
    speed-up from the second core), or, with the other order, worker processes ran the threaded
    one.  ``tests/test_floquet.py::test_serial_and_parallel_kernels_are_compiled_apart``."""
    twin = types.FunctionType(fn.__code__, fn.__globals__, fn.__name__ + suffix, fn.__defaults__,
                              fn.__closure__)
    twin.__qualname__ = fn.__qualname__ + suffix
    twin.__doc__ = fn.__doc__
    return twin


#: The same kernels compiled without threads (their own cache entries, ``_twin``): for single
#: points inside worker processes (a forked child must not touch numba's thread pool, which is not
#: fork-safe).
_half_period_multipliers_serial = njit(cache=True, error_model="numpy")(
    _twin(_half_period_multipliers.py_func, "_serial"))
_half_period_multipliers_reference_serial = njit(cache=True)(
    _twin(_half_period_multipliers_reference.py_func, "_serial"))

#: Modal kernels by name: ``"fast"`` (default) and ``"reference"`` give identical numbers.
KERNELS = {"fast": (_half_period_multipliers, _half_period_multipliers_serial),
           "reference": (_half_period_multipliers_reference, _half_period_multipliers_reference_serial)}


def hill_max_multipliers(w2, G, eps, omega, n_steps, parallel: bool = True, kernel: str = "fast"):
    """Fast kernel entry: max |mu| of p'' + (diag(w2) + eps cos(Omega s) G) p = 0 per eps.

    ``n_steps``: RK8 steps over the half period, one integer or one per eps.  ``parallel``:
    amplitudes in parallel threads (maps) or in this thread (single points, worker processes).
    ``kernel``: a name in ``KERNELS`` (``"reference"``: the kernel before the issue-12 layout).
    """
    if kernel not in KERNELS:
        raise ValueError(f"unknown Floquet kernel {kernel!r}; known: {tuple(KERNELS)}")
    w2 = np.ascontiguousarray(w2, dtype=float)
    G = np.ascontiguousarray(G, dtype=float)
    eps = np.ascontiguousarray(np.atleast_1d(eps), dtype=float)
    steps = np.ascontiguousarray(np.broadcast_to(np.asarray(n_steps, dtype=np.int64), eps.shape))
    compiled = KERNELS[kernel][0 if parallel else 1]
    return compiled(w2, G, eps, float(omega), steps, _RK_ABAR, _RK_B, _RK_BBAR, _RK_C)


def warm_up(kernel: str = "fast") -> float:
    """Compile (or load from the numba cache) the kernel; returns seconds spent."""
    t0 = time.perf_counter()
    hill_max_multipliers(np.array([1.0]), np.array([[1.0]]), np.array([0.1]), 2.0, 4, kernel=kernel)
    return time.perf_counter() - t0


def _multipliers_from_lambda(lam: np.ndarray, factor: float) -> np.ndarray:
    root = np.sqrt(lam.astype(complex) ** 2 - 1.0)
    return factor * np.concatenate([lam + root, lam - root])


def reference_monodromy(params: RiserParams, omega_rad_s: float, amplitude_m: float,
                        n_modes: int = DEFAULT_N_MODES, rtol: float = 1e-10, atol: float = 1e-12,
                        system: HillSystem | None = None) -> np.ndarray:
    """State transition matrix Phi(T, 0) of eq. (9) by solve_ivp (DOP853), eqs. (12-14)."""
    from scipy.integrate import solve_ivp

    sys_ = system or HillSystem(params, n_modes)
    n = sys_.n_modes
    G = sys_.coupling(omega_rad_s)
    w2 = sys_.omega_n**2
    c = sys_.damping_per_s
    eps = sys_.eps_per_m * amplitude_m

    def rhs(t, y):
        Y = y.reshape(2 * n, 2 * n)
        q, v = Y[:n], Y[n:]
        acc = -c * v - w2[:, None] * q - eps * math.sin(omega_rad_s * t) * (G @ q)
        return np.concatenate([v, acc]).ravel()

    period = 2.0 * math.pi / omega_rad_s
    sol = solve_ivp(rhs, (0.0, period), np.eye(2 * n).ravel(), method="DOP853",
                    rtol=rtol, atol=atol)
    if not sol.success:
        raise RuntimeError(f"reference integration failed: {sol.message}")
    return sol.y[:, -1].reshape(2 * n, 2 * n)


def max_multiplier(params: RiserParams, omega_rad_s: float, amplitude_m: float,
                   n_modes: int | None = None, method: str = "fast",
                   system: HillSystem | None = None, parallel: bool = True) -> FloquetResult:
    """Largest Floquet multiplier |mu| of eq. (9) for heave a sin(Omega t).

    ``parallel=False`` keeps the fast kernel in the calling thread (worker processes)."""
    n_modes = DEFAULT_N_MODES if n_modes is None else n_modes
    if not (math.isfinite(omega_rad_s) and omega_rad_s > 0):
        raise ValueError(f"omega_rad_s must be finite and > 0, got {omega_rad_s!r}")
    if not (math.isfinite(amplitude_m) and amplitude_m >= 0):
        raise ValueError(f"amplitude_m must be finite and >= 0, got {amplitude_m!r}")
    sys_ = system or HillSystem(params, n_modes)
    period = 2.0 * math.pi / omega_rad_s
    factor = math.exp(-0.5 * sys_.damping_per_s * period)
    if method == "fast":
        G = sys_.coupling(omega_rad_s)
        w2 = sys_.omega_n**2 - 0.25 * sys_.damping_per_s**2
        steps = sys_.steps_per_half_period(omega_rad_s, amplitude_m, G)
        best, lam = hill_max_multipliers(w2, G, np.array([sys_.eps_per_m * amplitude_m]),
                                         omega_rad_s, steps, parallel=parallel)
        mults = _multipliers_from_lambda(lam[0], factor)
        mmax = float(best[0] * factor)
    elif method == "reference":
        mono = reference_monodromy(params, omega_rad_s, amplitude_m, n_modes, system=sys_)
        mults = np.linalg.eigvals(mono)
        mmax = float(np.max(np.abs(mults)))
    else:
        raise ValueError(f"unknown Floquet method {method!r}; known: ('fast', 'reference')")
    return FloquetResult(omega_rad_s=float(omega_rad_s), amplitude_m=float(amplitude_m),
                         max_multiplier=mmax, multipliers=mults,
                         stable=bool(mmax <= 1.0 + STABILITY_TOLERANCE), n_modes=sys_.n_modes,
                         tension_model=sys_.model.name, method=method, damping_factor=factor)


def _progress_line(label: str, done: int, total: int, t0: float) -> None:
    el = time.perf_counter() - t0
    print(f"\r{label}: {done}/{total} frequencies, {el:.1f} s", end="" if done < total else "\n",
          file=sys.stderr, flush=True)


def stability_map(params: RiserParams, omega_grid, amplitude_grid, n_modes: int | None = None,
                  progress: bool = True, step_phase_rad: float = STEP_PHASE_RAD,
                  label: str = "floquet map", kernel: str = "fast",
                  min_steps: int = MIN_STEPS) -> GridMap:
    """Floquet stability chart over (Omega, a) (paper Figs. 2-3) as a GridMap.

    ``kernel``: ``"fast"`` or ``"reference"`` (``KERNELS``; the same numbers bit for bit).
    ``min_steps``: RK8 steps per half period at least (MIN_STEPS; fewer changes the numbers).

    Variables: ``max_multiplier`` (float, eq. 16 |mu|max) and ``unstable`` (int 0/1).
    """
    n_modes = DEFAULT_N_MODES if n_modes is None else int(n_modes)
    om = np.asarray(omega_grid, dtype=float)
    am = np.asarray(amplitude_grid, dtype=float)
    if om.ndim != 1 or am.ndim != 1 or om.size < 2 or am.size < 2:
        raise ValueError("omega_grid and amplitude_grid must be 1-D with at least 2 points")
    if np.any(om <= 0) or np.any(am < 0) or not np.all(np.isfinite(om)) or not np.all(np.isfinite(am)):
        raise ValueError("omega_grid must be > 0 and amplitude_grid >= 0 (finite)")
    sys_ = HillSystem(params, n_modes)
    w2 = sys_.omega_n**2 - 0.25 * sys_.damping_per_s**2
    eps = sys_.eps_per_m * am
    mm = np.empty((om.size, am.size))
    t0 = time.perf_counter()
    every = max(1, om.size // 20)
    # all G(Omega) first: the quadrature's BLAS matmul leaves OpenBLAS threads spinning for a
    # while, which, interleaved with the numba-parallel kernel, halved its speed on 2 cores
    # (extensible model, docs/extensible.md section 6); same matrices, same results
    couplings = [sys_.coupling(omega) for omega in om]
    for i, omega in enumerate(om):
        G = couplings[i]
        steps = sys_.steps_per_half_period(omega, am, G, step_phase_rad, min_steps)
        best, _ = hill_max_multipliers(w2, G, eps, omega, steps, kernel=kernel)
        mm[i] = best * math.exp(-math.pi * sys_.damping_per_s / omega)
        if progress and ((i + 1) % every == 0 or i + 1 == om.size):
            _progress_line(label, i + 1, om.size, t0)
    unstable = (mm > 1.0 + STABILITY_TOLERANCE).astype(np.int32)
    extra = {} if int(min_steps) == MIN_STEPS else {"min_steps": int(min_steps)}
    meta = {**extra,
        "n_modes": n_modes,
        "basis_size": sys_.modes.basis_size,
        "tension_model": sys_.model.name,
        "method": "half-period RK8 (DOP853 tableau), Hamiltonian + damping factor",
        "step_phase_rad": float(step_phase_rad),
        "stability_tolerance": STABILITY_TOLERANCE,
        "omega_1_rad_s": float(sys_.omega_n[0]),
        "omega_N_rad_s": float(sys_.omega_n[-1]),
        "heave_convention": "h = a sin(Omega t), positive up",
        "compute_seconds": round(time.perf_counter() - t0, 3),
    }
    return GridMap(kind="floquet", omega_rad_s=om, amplitude_m=am,
                   variables={"max_multiplier": mm, "unstable": unstable}, params=params,
                   metadata=meta, units={"max_multiplier": "1", "unstable": "1"})
