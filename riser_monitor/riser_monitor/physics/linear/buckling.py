"""Static buckling of the riser at maximum platform set-down (paper eqs. 18-19).

At the lowest platform position the top tension drops by ``P = k a`` (set-down a,
compensator stiffness k), so the static effective tension is
``T(z) = W_a (f L - z) - P`` and the straight riser buckles when

    EI w'''' - (T(z) w')' = 0,   w = w'' = 0 at z = 0, L          (eq. 18, dimensional)

has a non-trivial solution.  Dimensionless (xi = z/L, eta = w/L, eq. 4 groups):
``eta'''' - ((alpha (f - xi) - kappa) eta')' = 0`` with ``kappa = k a L^2 / EI``.

Two independent methods:

* ``method="airy"`` (eq. 19): with theta = eta', eq. (18) integrates once to
  ``theta'' - T(xi) theta = C``, ``T = alpha (f - xi) - kappa``.  In
  ``psi = T / alpha^(2/3)`` the homogeneous solutions are Ai(psi), Bi(psi); a particular
  solution (variation of parameters, Wronskian W(Ai, Bi) = 1/pi) is
  ``theta_p = -pi C alpha^(-2/3) [Ai(psi) int_{psi_b}^psi Bi + Bi(psi) int_psi^{psi_t} Ai]``.
  The boundary conditions become theta'(0) = theta'(1) = 0 (eta'' = 0) and
  int_0^1 theta dxi = 0 (eta(0) = eta(1) = 0).  The 3 x 3 determinant in (A, B, C)
  vanishes at the critical kappa.  psi reaches ~90 at the top for Table 1, so Ai/Bi are
  evaluated scaled (``scipy.special.airye``) and every column is scaled by its largest
  factor; the nested integrals are accumulated with the exponential factors carried
  analytically (trapezoid rule with Richardson extrapolation).
* ``method="eigen"``: generalized eigenproblem ``K_0 c = P G c`` in the sine basis
  (Rayleigh-Ritz; K_0 = bending + static-tension stiffness, G_jk = int g s_j' s_k'),
  smallest P; set-down ``a = P / k``.  g is the tension model's quasi-static shape
  (g == 1 for the inextensible riser).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import linalg, optimize, special

from .modes import ritz_matrices
from ..model.params import RiserParams
from ..model.tension import tension_model_for

try:  # the recurrence is sequential; numba makes it ~100x faster than a Python loop
    from numba import njit
except ImportError:  # pragma: no cover - numba is a declared dependency
    def njit(*args, **kwargs):
        def deco(fn):
            return fn
        return deco if not (args and callable(args[0])) else args[0]

METHODS = ("auto", "airy", "eigen")
DEFAULT_EIGEN_BASIS = 400


@njit(cache=True)
def _backward_scaled_integral(ai_e, energy, dpsi):
    """J_i = exp(E_i) int_{psi_i}^{psi_end} Ai, trapezoid, with Ai = ai_e exp(-E)."""
    n = ai_e.size
    out = np.zeros(n)
    for i in range(n - 2, -1, -1):
        decay = math.exp(energy[i] - energy[i + 1])
        out[i] = decay * out[i + 1] + 0.5 * dpsi * (ai_e[i] + ai_e[i + 1] * decay)
    return out


def _airy_scaled(psi):
    """(Ai e^E, Ai' e^E, Bi e^-E, Bi' e^-E) with E = 2/3 max(psi, 0)^(3/2), real psi.

    ``scipy.special.airye`` returns NaN for Ai at negative real arguments, where no
    scaling is needed; there ``scipy.special.airy`` is used.
    """
    psi = np.asarray(psi, dtype=float)
    out = [np.empty_like(psi) for _ in range(4)]
    pos = psi >= 0
    for arr, val in zip(out, special.airye(psi[pos])):
        arr[pos] = val
    for arr, val in zip(out, special.airy(psi[~pos])):
        arr[~pos] = val
    return tuple(out)


def _energy(psi):
    """E(psi) = 2/3 psi^(3/2) for psi > 0, else 0 (airye scaling exponent)."""
    return (2.0 / 3.0) * np.maximum(psi, 0.0) ** 1.5


def _airy_determinant_on_grid(psi_b: float, psi_t: float, n: int) -> float:
    """Scaled 3x3 boundary determinant for one uniform psi grid of n points."""
    psi = np.linspace(psi_b, psi_t, n)
    d = psi[1] - psi[0]
    ai_e, aip_e, bi_e, bip_e = _airy_scaled(psi)
    E = _energy(psi)
    Eb, Et = E[0], E[-1]
    # Column scalings: Ai by its value factor at the bottom, Bi by the one at the top.
    # Ai(psi) = ai_e exp(-E);  Bi(psi) = bi_e exp(E)   (real psi)
    ai_s = ai_e * np.exp(Eb - E)        # Ai(psi) exp(Eb)
    bi_s = bi_e * np.exp(E - Et)        # Bi(psi) exp(-Et)
    # int over psi of the columns (trapezoid)
    int_ai = d * (ai_s.sum() - 0.5 * (ai_s[0] + ai_s[-1]))
    int_bi = d * (bi_s.sum() - 0.5 * (bi_s[0] + bi_s[-1]))
    # particular solution with C = alpha^(2/3) (so r = 1): theta_p = -pi [Ai I_B + Bi J_A]
    # I_B(psi) = int_{psi_b}^psi Bi, J_A(psi) = int_psi^{psi_t} Ai; int theta_p = -2 pi int Bi J_A
    j_hat = _backward_scaled_integral(ai_e, E, d)        # exp(E) J_A
    prod = bi_e * j_hat                                   # Bi J_A, bounded
    int_bj = d * (prod.sum() - 0.5 * (prod[0] + prod[-1]))
    total_bi_scaled = int_bi                              # exp(-Et) int_{psi_b}^{psi_t} Bi
    total_ai_scaled = int_ai                              # exp(Eb) int Ai
    # derivatives (in psi; d/dxi = -alpha^(1/3) d/dpsi, a common row factor)
    aip_t = aip_e[-1] * math.exp(Eb - Et)
    aip_b = aip_e[0]
    bip_t = bip_e[-1]
    bip_b = bip_e[0] * math.exp(Eb - Et)
    # theta_p'(psi_t) = -pi Ai'(psi_t) int Bi ;  theta_p'(psi_b) = -pi Bi'(psi_b) int Ai
    # (unscaled: Ai'(t) = aip_e[-1] e^{-Et}, int Bi = total_bi_scaled e^{Et} -> product finite)
    tp_t = -math.pi * aip_e[-1] * total_bi_scaled
    tp_b = -math.pi * bip_e[0] * total_ai_scaled * math.exp(Eb - Eb)
    # bottom row: Bi'(psi_b) int Ai = bip_e[0] e^{Eb} * total_ai_scaled e^{-Eb}
    m = np.array([
        [aip_t, bip_t, tp_t],
        [aip_b, bip_b, tp_b],
        [total_ai_scaled, total_bi_scaled, -2.0 * math.pi * int_bj],
    ])
    # normalise rows so that the determinant is O(1)
    m /= np.maximum(np.abs(m).max(axis=1, keepdims=True), 1e-300)
    return float(np.linalg.det(m))


AIRY_MAX_POINTS = 200_000      # grid points of one determinant (Table 1: 3 573)


def airy_determinant(params: RiserParams, set_down_m: float, points_per_unit: int = 50) -> float:
    """Boundary determinant of eq. (19) at set-down a (Richardson-extrapolated trapezoid)."""
    alpha = params.alpha
    kappa = params.kappa(set_down_m)
    a23 = alpha ** (2.0 / 3.0)
    f = params.pretension_factor
    psi_t = (alpha * f - kappa) / a23
    psi_b = (alpha * (f - 1.0) - kappa) / a23
    n = int(max(points_per_unit * (psi_t - psi_b), 2000))
    if n > AIRY_MAX_POINTS:
        # psi spans L / (EI / W_a)^(1/3): a riser hundreds of times softer than steel in bending
        # needs millions of points per determinant, and the root search hundreds of them
        raise ValueError(f"the Airy method needs {n} grid points for this riser (psi spans "
                         f"{psi_t - psi_b:.3g}, the length over the buckling length); use method='eigen'")
    d1 = _airy_determinant_on_grid(psi_b, psi_t, n)
    d2 = _airy_determinant_on_grid(psi_b, psi_t, 2 * n - 1)
    return (4.0 * d2 - d1) / 3.0


def _critical_airy(params: RiserParams) -> float:
    model = tension_model_for(params)
    if model.name != "inextensible":
        raise ValueError("the Airy method (eq. 19) assumes a depth-uniform tension drop "
                         "(inextensible model); use method='eigen'")
    k = params.k_n_m
    a0 = params.bottom_tension_n / k                       # bottom tension vanishes
    # one unit of psi_b corresponds to a set-down of alpha^(2/3) EI / (k L^2)
    da_unit = params.alpha ** (2.0 / 3.0) * params.bending_stiffness_n_m2 / (k * params.length_m**2)
    step = 0.2 * da_unit
    a_lo, d_lo = a0, airy_determinant(params, a0)
    for _ in range(400):
        a_hi = a_lo + step
        d_hi = airy_determinant(params, a_hi)
        if np.sign(d_hi) != np.sign(d_lo):
            return float(optimize.brentq(lambda a: airy_determinant(params, a), a_lo, a_hi,
                                         xtol=1e-10 * max(a0, 1.0), rtol=1e-12))
        a_lo, d_lo = a_hi, d_hi
    raise RuntimeError("no sign change of the Airy buckling determinant found")


def _eigen_matrices(params: RiserParams, basis_size: int) -> tuple[np.ndarray, np.ndarray]:
    """(K_0, G) of the sine-basis eigenproblem K_0 c = P G c (module docstring, "eigen")."""
    K, _ = ritz_matrices(params, basis_size)
    L = params.length_m
    kj = np.arange(1, basis_size + 1) * np.pi / L
    model = tension_model_for(params)
    if model.name == "inextensible":
        G = np.diag(kj**2 * L / 2.0)
    else:
        x, w = np.polynomial.legendre.leggauss(8)
        edges = np.linspace(0.0, L, 4 * basis_size + 1)
        half, mid = 0.5 * np.diff(edges), 0.5 * (edges[1:] + edges[:-1])
        zq = (mid[:, None] + half[:, None] * x).ravel()
        wq = (half[:, None] * w).ravel()
        g = model.harmonic_shape(zq, 0.0)
        ds = kj[:, None] * np.cos(np.outer(kj, zq))
        G = (ds * (wq * g)) @ ds.T
    return K, G


def critical_compression_eigen_n(params: RiserParams, basis_size: int = DEFAULT_EIGEN_BASIS) -> float:
    """Smallest P [N] with K_0 c = P G c (sine-basis Rayleigh-Ritz), G from the tension model."""
    K, G = _eigen_matrices(params, basis_size)
    p = linalg.eigh(K, G, eigvals_only=True, subset_by_index=(0, 0))
    return float(p[0])


def static_buckling_mode(params: RiserParams, basis_size: int = DEFAULT_EIGEN_BASIS) -> np.ndarray:
    """Sine coefficients c_j of the static buckling mode: ``phi(z) = sum_j c_j sin(j pi z / L)``.

    The eigenvector of the smallest P of ``K_0 c = P G c`` (eq. 18 at the critical set-down,
    method "eigen"): the shape in which the straight riser buckles, localized in the compressed
    zone above the sea bed.  Scaled so that ``max |phi| = 1`` (on a grid of 8 ``basis_size`` + 1
    depths) and positive there.
    """
    K, G = _eigen_matrices(params, basis_size)
    _, vec = linalg.eigh(K, G, subset_by_index=(0, 0))
    c = vec[:, 0]
    xi = np.linspace(0.0, 1.0, 8 * basis_size + 1)
    phi = np.sin(np.pi * np.outer(xi, np.arange(1, basis_size + 1))) @ c
    return c / phi[int(np.argmax(np.abs(phi)))]


def critical_set_down_m(params: RiserParams, method: str = "auto", **options) -> float:
    """Critical platform set-down a_crit [m] beyond which the straight riser buckles (eq. 18).

    ``method``: "airy" (eq. 19, scaled Airy functions; depth-uniform tension drop only),
    "eigen" (discretized eigenproblem, ``basis_size`` option) or "auto" (airy for the
    inextensible riser, eigen otherwise).  The two agree to ~1e-8 for Table 1.
    """
    if method == "auto":
        method = "airy" if tension_model_for(params).name == "inextensible" else "eigen"
    if method == "airy":
        return _critical_airy(params, **options)
    if method == "eigen":
        return critical_compression_eigen_n(params, **options) / params.k_n_m
    raise ValueError(f"unknown buckling method {method!r}; known: {METHODS}")


def critical_kappa(params: RiserParams, set_down_m: float) -> dict:
    """Dimensionless forms of a set-down: kappa (eq. 4), psi at the bottom, and others."""
    alpha = params.alpha
    kappa = params.kappa(set_down_m)
    a23 = alpha ** (2.0 / 3.0)
    f = params.pretension_factor
    return {
        "kappa": kappa,                                          # k a L^2 / EI
        "psi_bottom": (alpha * (f - 1.0) - kappa) / a23,         # Airy argument at xi = 1
        "kappa_minus_bottom_tension": kappa - alpha * (f - 1.0),  # compression at the sea bed [EI/L^2]
        "compressed_length_m": (params.k_n_m * set_down_m - params.bottom_tension_n)
        / params.submerged_weight_n_m,
    }


@dataclass(frozen=True)
class BucklingMap:
    """Critical set-down over a grid of pretension factor f and compensator stiffness k."""

    pretension_factor: np.ndarray          # (nf,) [-]
    compensator_stiffness_n_m: np.ndarray  # (nk,) [N/m]
    critical_set_down_m: np.ndarray        # (nf, nk) [m]
    base_params: RiserParams
    method: str

    def save(self, path):
        """netCDF-3 file: axes, the critical set-down, every base parameter, fingerprint."""
        import datetime as _dt
        import os
        from pathlib import Path

        from scipy.io import netcdf_file

        from ...maps.store import _attr

        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(path.suffix + ".tmp")
        with netcdf_file(tmp, "w", version=2) as nc:
            nc.title = "riser_monitor static buckling map"
            nc.kind = "buckling"
            nc.method = self.method
            nc.fingerprint = self.base_params.fingerprint()
            nc.created_utc = _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")
            nc.note = ("base riser parameters as param_*; f and k of each cell replace "
                       "pretension_factor and compensator_stiffness_n_m")
            for key, value in self.base_params.as_dict().items():
                setattr(nc, f"param_{key}", _attr(value))
            nc.createDimension("pretension_factor", self.pretension_factor.size)
            nc.createDimension("compensator_stiffness", self.compensator_stiffness_n_m.size)
            v = nc.createVariable("pretension_factor", "d", ("pretension_factor",))
            v[:] = self.pretension_factor
            v.units = "1"
            v = nc.createVariable("compensator_stiffness", "d", ("compensator_stiffness",))
            v[:] = self.compensator_stiffness_n_m
            v.units = "N/m"
            v = nc.createVariable("critical_set_down", "d",
                                  ("pretension_factor", "compensator_stiffness"))
            v[:, :] = self.critical_set_down_m
            v.units = "m"
        os.replace(tmp, path)
        return path

    @classmethod
    def load(cls, path) -> "BucklingMap":
        from scipy.io import netcdf_file

        with netcdf_file(path, "r", mmap=False) as nc:
            attrs = {k: (v.decode() if isinstance(v, bytes) else v) for k, v in nc._attributes.items()}
            if attrs.get("kind") != "buckling":
                raise ValueError(f"{path} is not a riser_monitor buckling map")
            base = RiserParams.from_attributes(attrs)
            out = cls(pretension_factor=np.array(nc.variables["pretension_factor"][:]),
                      compensator_stiffness_n_m=np.array(nc.variables["compensator_stiffness"][:]),
                      critical_set_down_m=np.array(nc.variables["critical_set_down"][:, :]),
                      base_params=base, method=str(attrs.get("method", "")))
        if base.fingerprint() != attrs["fingerprint"]:
            raise ValueError(f"{path}: stored fingerprint does not match its stored parameters")
        return out


def static_buckling_map(pretension_factors, stiffnesses_n_m, base_params: RiserParams | None = None,
                        method: str = "airy", progress=None) -> BucklingMap:
    """Critical set-down a_crit(f, k) [m] on a grid (``progress(i, n)`` called per row)."""
    base = base_params or RiserParams()
    fs = np.asarray(pretension_factors, dtype=float)
    ks = np.asarray(stiffnesses_n_m, dtype=float)
    out = np.empty((fs.size, ks.size))
    for i, f in enumerate(fs):
        for j, k in enumerate(ks):
            p = base.replace(pretension_factor=float(f), compensator_stiffness_n_m=float(k))
            out[i, j] = critical_set_down_m(p, method=method)
        if progress is not None:
            progress(i + 1, fs.size)
    return BucklingMap(pretension_factor=fs, compensator_stiffness_n_m=ks,
                       critical_set_down_m=out, base_params=base, method=method)


def critical_set_down_free_sway_m(params: RiserParams, segments: int = 20000) -> float:
    """Critical set-down [m] WITHOUT the condition eta(0) = eta(1) (i.e. C = 0 in eq. 19).

    Explains the paper's 3.14 m (docs/physics-stability.md): dropping the particular
    (C4) part of eq. (19) leaves ``theta'' = T(xi) theta`` with theta'(0) = theta'(1) = 0,
    the buckling of a riser whose ends may sway relative to each other.  Solved here as
    the Sturm-Liouville problem ``-EI theta'' + T_0 theta = P theta`` (Neumann ends) by
    second-order finite differences; for psi_top >> 1 its root is psi_bottom = a'_1 =
    -1.0188 (first zero of Ai').  Not used for any verdict: eq. (18) with the hinged
    conditions (5) is ``critical_set_down_m``.
    """
    from scipy.linalg import eigvalsh_tridiagonal

    L, EI = params.length_m, params.bending_stiffness_n_m2
    h = L / segments
    z = np.linspace(0.0, L, segments + 1)
    w = np.ones(segments + 1)
    w[0] = w[-1] = 0.5                      # trapezoid weights of the Neumann ends
    diag = 2.0 * EI / h**2 * w + params.static_tension_n(z) * w
    off = -EI / h**2 * np.ones(segments)
    # K theta = P W theta  ->  W^-1/2 K W^-1/2 (symmetric tridiagonal)
    s = 1.0 / np.sqrt(w)
    p = eigvalsh_tridiagonal(diag * s * s, off * s[:-1] * s[1:], select="i", select_range=(0, 0))
    return float(p[0]) / params.k_n_m
