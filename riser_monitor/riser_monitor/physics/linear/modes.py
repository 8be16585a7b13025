"""Natural modes of the straight riser: eigenproblem of operator (7) with hinged ends (5).

Dimensional form of the operator of eq. (7) (paper: ``d^4 - alpha (f - xi) d^2 + alpha d``,
which equals ``d^4 - d/dxi(alpha (f - xi) d/dxi)``, a self-adjoint operator):

    EI w'''' - (T_0(z) w')' = M omega^2 w,      T_0(z) = W_a (f L - z),
    w(0) = w(L) = 0,  w''(0) = w''(L) = 0                              (eq. 3 / 5)

z is measured down from the top.  Two independent discretizations:

* ``method="ritz"`` (default): Rayleigh-Ritz in the sine basis ``s_j = sin(j pi z / L)``,
  which satisfies all four boundary conditions.  Stiffness integrals are closed form
  for the linear tension:  K_jk = EI (j pi/L)^4 L/2 delta_jk + int T_0 s_j' s_k' dz.
* ``method="fd"``: second-order central finite differences with ghost nodes (the
  discretization used by the nonlinear simulator of section 4.1).

Normalization: ``(1/L) int_0^L phi_n phi_m dz = delta_nm`` (phi dimensionless, a pure
sine would be ``sqrt(2) sin``).  With ``w = sum phi_n(z) q_n(t)`` [q in m], the Galerkin
projection of eq. (1) with ``T_e = T_0 + k h(t) g(z)`` gives

    q_n'' + c q_n' + omega_n^2 q_n + (k h(t) / M) sum_m G_nm q_m = 0,
    G_nm = (1/L) int_0^L g(z) phi_n'(z) phi_m'(z) dz     [1/m^2], symmetric,

(integration by parts; the boundary terms vanish since phi = 0 at both ends).  The
dimensionless B_nm of eq. (8), ``int phi_m'' phi_n dxi / int phi_n^2 dxi``, is therefore
``B_nm = -L^2 G_nm`` for g == 1 (``Modes.b_matrix``).  The paper's ``-k a sin`` (heave
counted down) and our ``+k h`` (heave up) give the same B with opposite sign of forcing,
i.e. a half-period shift for harmonic heave.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy import linalg

from ..model.params import RiserParams
from ..model.tension import tension_model_for

_QUAD_POINTS = 8          # Gauss-Legendre points per panel for coupling quadrature


def default_basis_size(count: int) -> int:
    """Sine-basis size giving frequencies converged to < 1e-7 relative (see tests)."""
    return int(max(4 * count + 40, 80))


def _tension_integrals(n: int, f: float) -> np.ndarray:
    """I_jk = int_0^1 (f - s) cos(j pi s) cos(k pi s) ds for j, k = 1..n (closed form)."""
    j = np.arange(1, n + 1)
    jj, kk = np.meshgrid(j, j, indexing="ij")

    def s_cos(m):
        # int_0^1 s cos(m pi s) ds, m >= 1 integer;  m == 0 -> 1/2
        m = np.asarray(m)
        out = np.empty(m.shape)
        zero = m == 0
        mm = np.where(zero, 1, m)
        out[:] = ((-1.0) ** mm - 1.0) / (mm * np.pi) ** 2
        out[zero] = 0.5
        return out

    def plain_cos(m):
        # int_0^1 cos(m pi s) ds
        return np.where(np.asarray(m) == 0, 1.0, 0.0)

    dm, sm = jj - kk, jj + kk
    int_cc = 0.5 * (plain_cos(np.abs(dm)) + plain_cos(sm))
    int_scc = 0.5 * (s_cos(np.abs(dm)) + s_cos(sm))
    return f * int_cc - int_scc


def ritz_matrices(params: RiserParams, basis_size: int):
    """Stiffness K [N/m] and mass M_b [kg/m] matrices in the sine basis (per unit L)."""
    L = params.length_m
    EI = params.bending_stiffness_n_m2
    j = np.arange(1, basis_size + 1)
    kj = j * np.pi / L
    K = params.submerged_weight_n_m * L * np.outer(kj, kj) * _tension_integrals(basis_size, params.pretension_factor) * L
    K[np.diag_indices(basis_size)] += EI * kj**4 * L / 2.0
    M = np.full(basis_size, params.mass_per_length_kg_m * L / 2.0)
    return K, M


@dataclass(frozen=True)
class Modes:
    """Modes of operator (7): frequencies, sine-series shapes and Galerkin coupling (8).

    ``phi_n(z) = sum_j coefficients[n, j] sin((j+1) pi z / L)``, normalized to
    ``(1/L) int phi_n phi_m dz = delta_nm`` with ``phi_n'(0) > 0``.
    """

    params: RiserParams
    omega_rad_s: np.ndarray      # (count,) natural frequencies [rad/s], ascending
    coefficients: np.ndarray     # (count, basis_size) sine coefficients [-]
    z_m: np.ndarray              # (nz,) grid the shapes are tabulated on [m]
    shapes: np.ndarray           # (count, nz) phi_n(z_m) [-]
    coupling: np.ndarray         # (count, count) G_nm for g == 1 [1/m^2]
    method: str = "ritz"
    _quad: dict = field(default_factory=dict, repr=False, compare=False)

    @property
    def count(self) -> int:
        return int(self.omega_rad_s.size)

    @property
    def basis_size(self) -> int:
        return int(self.coefficients.shape[1])

    @property
    def b_matrix(self) -> np.ndarray:
        """Dimensionless B_nm of eq. (8): ``-L^2 G_nm`` (g == 1)."""
        return -self.params.length_m**2 * self.coupling

    @property
    def dimensionless_frequencies(self) -> np.ndarray:
        """Omega_n of eq. (8): omega_n L^2 sqrt(M/EI)."""
        return self.omega_rad_s * self.params.time_scale_s

    def evaluate(self, z_m, derivative: int = 0) -> np.ndarray:
        """d^k phi_n / dz^k at depths z_m, shape (count, nz) [1/m^k] (k = 0..4)."""
        z = np.atleast_1d(np.asarray(z_m, dtype=float))
        L = self.params.length_m
        kj = np.arange(1, self.basis_size + 1) * np.pi / L
        arg = np.outer(kj, z)
        trig = (np.sin, np.cos, lambda x: -np.sin(x), lambda x: -np.cos(x))[derivative % 4](arg)
        return self.coefficients @ (kj[:, None] ** derivative * trig)

    def slope(self, z_m) -> np.ndarray:
        """phi_n'(z) [1/m]."""
        return self.evaluate(z_m, 1)

    def curvature(self, z_m) -> np.ndarray:
        """phi_n''(z) [1/m^2]."""
        return self.evaluate(z_m, 2)

    def _quadrature(self):
        if not self._quad:
            L = self.params.length_m
            panels = max(4 * self.basis_size, 200)
            x, w = np.polynomial.legendre.leggauss(_QUAD_POINTS)
            edges = np.linspace(0.0, L, panels + 1)
            half = 0.5 * (edges[1:] - edges[:-1])
            mid = 0.5 * (edges[1:] + edges[:-1])
            zq = (mid[:, None] + half[:, None] * x[None, :]).ravel()
            wq = (half[:, None] * w[None, :]).ravel()
            self._quad["z"] = zq
            self._quad["w"] = wq
            self._quad["dphi"] = self.slope(zq)
        return self._quad

    def coupling_from_shape(self, g: np.ndarray | None = None, z_m: np.ndarray | None = None):
        """G_nm = (1/L) int g phi_n' phi_m' dz by Gauss quadrature on precomputed phi'.

        ``g`` is tabulated at ``quadrature_nodes_m`` (or given as a callable of z).
        """
        q = self._quadrature()
        if g is None:
            return self.coupling
        gv = g(q["z"]) if callable(g) else np.asarray(g, dtype=float)
        dphi = q["dphi"]
        return (dphi * (q["w"] * gv)) @ dphi.T / self.params.length_m

    @property
    def quadrature_nodes_m(self) -> np.ndarray:
        return self._quadrature()["z"]

    def coupling_matrix(self, omega_rad_s: float | None = None) -> np.ndarray:
        """G_nm for the params' tension model at heave frequency Omega (g == 1: closed form)."""
        model = tension_model_for(self.params)
        if model.name == "inextensible" or omega_rad_s is None:
            return self.coupling
        zq = self.quadrature_nodes_m
        return self.coupling_from_shape(model.harmonic_shape(zq, float(omega_rad_s)))


def _normalize(coeffs: np.ndarray) -> np.ndarray:
    # (1/L) int (sum c_j sin)^2 = sum c_j^2 / 2 = 1
    c = coeffs / np.sqrt(0.5 * np.sum(coeffs**2, axis=1, keepdims=True))
    # sign: phi'(0) = sum c_j j pi / L > 0
    s = np.sign(c @ np.arange(1, c.shape[1] + 1))
    s[s == 0] = 1.0
    return c * s[:, None]


def compute_modes(params: RiserParams, count: int, basis_size: int | None = None,
                  nz: int = 401) -> Modes:
    """Lowest ``count`` modes of eq. (7) by Rayleigh-Ritz in the sine basis.

    ``basis_size`` sine functions (default ``default_basis_size(count)``); shapes are
    tabulated on ``nz`` equally spaced depths.
    """
    if int(count) != count or count < 1:
        raise ValueError(f"count must be a positive integer, got {count!r}")
    count = int(count)
    basis_size = default_basis_size(count) if basis_size is None else int(basis_size)
    if basis_size < count:
        raise ValueError(f"basis_size ({basis_size}) must be >= count ({count})")
    K, Mb = ritz_matrices(params, basis_size)
    # K c = omega^2 Mb c with Mb = (M L / 2) I
    w2, vec = linalg.eigh(K / Mb[0], subset_by_index=(0, count - 1))
    coeffs = _normalize(vec.T)
    L = params.length_m
    kj = np.arange(1, basis_size + 1) * np.pi / L
    # (1/L) int phi_n' phi_m' dz = (1/2) sum_j c_nj c_mj kj^2
    coupling = 0.5 * (coeffs * kj**2) @ coeffs.T
    z = np.linspace(0.0, L, nz)
    shapes = coeffs @ np.sin(np.outer(kj, z))
    return Modes(params=params, omega_rad_s=np.sqrt(w2), coefficients=coeffs, z_m=z,
                 shapes=shapes, coupling=coupling, method="ritz")


def fd_frequencies(params: RiserParams, count: int, segments: int = 2000) -> np.ndarray:
    """Lowest ``count`` natural frequencies [rad/s] by central finite differences.

    Nodes z_i = i h, i = 0..S; hinged ends via ghost nodes (w_{-1} = -w_1), which makes
    D4 = D2 @ D2 on the interior with D2 the Dirichlet second difference; the tension
    term uses T_0 at the half nodes: -(T w')' ~ -(T_{i+1/2}(w_{i+1}-w_i) - T_{i-1/2}(w_i-w_{i-1}))/h^2.
    Independent second method for the Ritz solver.
    """
    L = params.length_m
    h = L / segments
    n = segments - 1
    z_half = (np.arange(segments) + 0.5) * h
    T = params.static_tension_n(z_half)
    # tension operator (symmetric tridiagonal)
    diag_t = (T[:-1] + T[1:]) / h**2
    off_t = -T[1:-1] / h**2
    # D2 Dirichlet: (1, -2, 1)/h^2 ; D2 @ D2 pentadiagonal
    EI = params.bending_stiffness_n_m2
    d0 = np.full(n, 6.0)
    d0[0] = d0[-1] = 5.0
    d1 = np.full(n - 1, -4.0)
    d2 = np.full(n - 2, 1.0)
    band = np.zeros((3, n))
    band[0, 2:] = EI * d2 / h**4
    band[1, 1:] = EI * d1 / h**4 + off_t
    band[2, :] = EI * d0 / h**4 + diag_t
    w2 = linalg.eig_banded(band, lower=False, eigvals_only=True, select="i",
                           select_range=(0, count - 1))
    return np.sqrt(w2 / params.mass_per_length_kg_m)


def string_limit_frequencies(params: RiserParams, count: int) -> np.ndarray:
    """Closed-form natural frequencies of the tensioned string (EI -> 0) [rad/s].

    -(W_a (f L - z) w')' = M omega^2 w; with x = f L - z and lambda = M omega^2 / W_a,
    (x w_x)_x + lambda w = 0 has w = A J0(2 sqrt(lambda x)) + B Y0(2 sqrt(lambda x)).
    w = 0 at x0 = (f-1) L and x1 = f L gives the eigencondition
    J0(u0) Y0(u1) - J0(u1) Y0(u0) = 0,  u = 2 sqrt(lambda x), solved by bracketing.
    """
    from scipy.optimize import brentq
    from scipy.special import j0, y0

    Wa, M, L, f = (params.submerged_weight_n_m, params.mass_per_length_kg_m,
                   params.length_m, params.pretension_factor)
    x0, x1 = (f - 1.0) * L, f * L

    def det(omega):
        lam = M * omega**2 / Wa
        u0, u1 = 2 * np.sqrt(lam * x0), 2 * np.sqrt(lam * x1)
        return j0(u0) * y0(u1) - j0(u1) * y0(u0)

    # WKB spacing: omega_n ~ n pi / int dz / c(z)
    travel = 2.0 * np.sqrt(M / Wa) * (np.sqrt(x1) - np.sqrt(x0))
    d_omega = np.pi / travel
    grid = np.linspace(1e-6, (count + 2) * d_omega, 40 * (count + 2))
    vals = det(grid)
    roots = []
    for i in np.nonzero(np.sign(vals[:-1]) * np.sign(vals[1:]) < 0)[0]:
        roots.append(brentq(det, grid[i], grid[i + 1], xtol=1e-14, rtol=1e-14))
        if len(roots) == count:
            break
    return np.array(roots)
