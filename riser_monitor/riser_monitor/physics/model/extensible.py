"""Extensible riser on the heave-compensator spring: depth-varying tension fluctuation (issue 7).

The paper (section 2, eq. 2) takes the riser inextensible, so that the compensator force
``k h(t)`` appears at once and uniformly along the whole length.  Here the pipe is an
elastic rod that carries axial waves.

Model (see docs/extensible.md for the derivation)
-------------------------------------------------
``z`` runs DOWN from the top (z = 0 at the compensator, z = L at the sea bed); heave
``h(t)`` and the axial displacement ``u(z, t)`` of the pipe are positive UP.

* Axial wave equation ``m u_tt = EA u_zz`` with ``EA = E A_steel`` and
  ``m = params.axial_mass_kg_m`` (steel plus internal fluid; the internal fluid is taken to
  move with the pipe, the transverse added mass does not move axially).  Axial hydrodynamic
  drag and added mass (skin friction on the outer wall) are neglected.  The static part
  (weight, pretension) is linear and is carried by ``T_0(z)``; only the heave-induced part is
  modelled here.
* Dynamic tension ``T_d = EA * strain = -EA u_z`` (z points down, u up).
* Bottom (well head) fixed: ``u(L, t) = 0``.
* Top on the compensator: a massless, undamped linear spring of stiffness ``k_c`` between
  the platform and the riser top, so ``T_d(0, t) = k_c (h(t) - u(0, t))``.
* ``k`` (``params.k_n_m``, eq. 17: ``k = L W_a / a_c``) is read as the TOTAL quasi-static
  heave-to-tension stiffness of compensator and riser in series: the compensator is tuned
  so that a slow heave ``a_c`` changes the riser tension by ``L W_a``.  The compensator's
  own spring is therefore ``k_c = k / (1 - k L / EA)`` (1/k = 1/k_c + L/EA); a ``k >= EA/L``
  has no positive ``k_c`` and is refused.

Frequency domain (``harmonic_shape``), exact for ``h = a sin(Omega t)``; ``g`` is defined
relative to ``k`` as in the seam (``T_d = k a g sin(Omega t)``)::

    g(z, Omega) = cos(beta (L - z)) / ((1 - eps) cos(beta L) + eps sin(beta L) / (beta L)),

with ``beta = Omega / c``, ``c = sqrt(EA / m)``, ``eps = k L / EA``.  ``g(z, 0) = 1``
exactly (the paper's quasi-static tension change), ``|g - 1| <= (beta L)^2 / 2`` to leading
order for small ``beta L``, and ``g -> 1`` as ``EA -> inf``.  The denominator vanishes at
the axial resonances of the spring-top / fixed-bottom rod, ``x cos x + eps_c sin x = 0``
with ``x = beta L`` and ``eps_c = k_c L / EA = eps / (1 - eps)``.

Time domain (``axial_state_space``), any heave history: the displacement is split into
the exact quasi-static response and a truncated modal series (mode-acceleration /
static-correction method)::

    u(z, t) = h(t) [psi(z) - sum_j Gamma_j phi_j(z)] + sum_j r_j(t) phi_j(z),
    r_j'' + 2 zeta omega_j r_j' + omega_j^2 r_j = omega_j^2 Gamma_j h(t),

with ``psi(z) = k_c (L - z) / (EA + k_c L) = k (L - z) / EA`` the static shape,
``phi_j = sin(beta_j (L - z))`` the axial modes and ``Gamma_j`` the modal coordinates of
``psi``.  A static or slowly varying heave is therefore exact (``T_d = k h``) with any
number of modes; dynamics converge like ``sum_{j>N} Gamma_j (Omega / omega_j)^2``.
``zeta`` is a light modal damping ratio (the model above has none) so that start-up
transients die out; its effect on the steady amplitude is below 0.1 % for
Omega <= 2.2 rad/s with the default 0.02.
"""
from __future__ import annotations

import math

import numpy as np
from scipy.optimize import brentq

from .params import RiserParams
from .tension import AxialStateSpace, TensionModel, register_tension_model

#: Default number of axial modes in the time-domain model (max tension error over the depth
#: 7.7e-4 at 1.65 rad/s, 1.0e-3 at 2.2 rad/s, relative to the maximum, for the Table 1 riser;
#: see tests/test_extensible.py and docs/extensible.md).
DEFAULT_AXIAL_MODES = 4
#: Default modal damping ratio of the axial modes [-] (numerical: lets transients decay).
DEFAULT_AXIAL_DAMPING_RATIO = 0.02


def axial_wave_speed_m_s(params: RiserParams) -> float:
    """c = sqrt(EA / m) [m/s], m = steel + internal fluid per metre."""
    return math.sqrt(params.youngs_modulus_pa * params.steel_area_m2 / params.axial_mass_kg_m)


def compliance_ratio(params: RiserParams) -> float:
    """epsilon = k L / EA [-]: total quasi-static stiffness k over the riser's axial stiffness EA/L."""
    return params.k_n_m * params.length_m / (params.youngs_modulus_pa * params.steel_area_m2)


def compensator_spring_n_m(params: RiserParams) -> float:
    """k_c = k / (1 - k L / EA) [N/m]: the compensator's own spring.

    ``params.k_n_m`` is the total quasi-static heave-to-tension stiffness of compensator and
    riser in series (1/k = 1/k_c + L/EA; eq. 17 tunes it to L W_a / a_c).  Raises ValueError
    naming ``compensator_stiffness_n_m`` if k >= EA / L (no positive k_c exists).
    """
    ea = params.youngs_modulus_pa * params.steel_area_m2
    eps = compliance_ratio(params)
    if not eps < 1.0:
        raise ValueError(
            f"compensator_stiffness_n_m = {params.k_n_m:.6g} N/m is not below the riser's own "
            f"axial stiffness EA/L = {ea / params.length_m:.6g} N/m: with the extensible model k is "
            f"the total (compensator + riser in series) quasi-static stiffness, so no positive "
            f"compensator spring k_c = k / (1 - k L / EA) exists")
    return params.k_n_m / (1.0 - eps)


def axial_mode_roots(epsilon: float, n_modes: int) -> np.ndarray:
    """First ``n_modes`` roots x_j = beta_j L of x cos x + epsilon sin x = 0, x > 0.

    Root j lies in ((j - 1/2) pi, j pi): f changes sign there (f = epsilon (-1)^(j+1) at the
    left end, j pi (-1)^j at the right end) and has no other root.
    """
    if n_modes < 0:
        raise ValueError(f"n_modes must be >= 0, got {n_modes}")
    f = lambda x: x * math.cos(x) + epsilon * math.sin(x)  # noqa: E731
    return np.array([brentq(f, (j - 0.5) * math.pi, j * math.pi, xtol=1e-14, rtol=1e-15)
                     for j in range(1, n_modes + 1)])


@register_tension_model("extensible")
class ExtensibleTension(TensionModel):
    """Axial dynamics of the pipe between the compensator spring and the fixed well head.

    Parameters
    ----------
    params : RiserParams
        ``youngs_modulus_pa``, ``steel_area_m2``, ``axial_mass_kg_m``, ``length_m`` and
        ``k_n_m`` define the axial problem; ``k_n_m`` is the total quasi-static stiffness
        (compensator spring ``k_c`` and riser ``EA / L`` in series).
    n_modes : int
        Axial modes in the time-domain model (the quasi-static part is always exact).
    damping_ratio : float
        Modal damping ratio zeta of those modes [-] (time domain only; the frequency-domain
        shape is the undamped exact solution).
    """

    def __init__(self, params: RiserParams, *, n_modes: int = DEFAULT_AXIAL_MODES,
                 damping_ratio: float = DEFAULT_AXIAL_DAMPING_RATIO):
        super().__init__(params)
        if isinstance(n_modes, bool) or not isinstance(n_modes, (int, np.integer)) or n_modes < 0:
            raise ValueError(f"n_modes must be an integer >= 0, got {n_modes!r}")
        if not (math.isfinite(damping_ratio) and 0.0 <= damping_ratio < 1.0):
            raise ValueError(f"damping_ratio must be in [0, 1), got {damping_ratio!r}")
        self.n_modes = int(n_modes)
        self.damping_ratio = float(damping_ratio)
        self.axial_stiffness_n = params.youngs_modulus_pa * params.steel_area_m2   # EA [N]
        self.wave_speed_m_s = axial_wave_speed_m_s(params)                         # c [m/s]
        self.epsilon = compliance_ratio(params)                                    # k L / EA [-]
        self.compensator_spring_n_m = compensator_spring_n_m(params)               # k_c [N/m]
        self.compensator_compliance = (self.compensator_spring_n_m * params.length_m
                                       / self.axial_stiffness_n)                   # k_c L / EA [-]
        self._x = axial_mode_roots(self.compensator_compliance, max(self.n_modes, 1))
        L = params.length_m
        self.mode_wavenumbers_per_m = self._x[: self.n_modes] / L                  # beta_j [1/m]
        self.mode_frequencies_rad_s = self.mode_wavenumbers_per_m * self.wave_speed_m_s
        # Gamma_j = int psi phi_j dz / int phi_j^2 dz, psi = k_c (L - z) / (EA + k_c L) = k (L - z) / EA
        b = self.mode_wavenumbers_per_m
        x = self._x[: self.n_modes]
        psi_slope = params.k_n_m / self.axial_stiffness_n                           # -psi'(z) [1/m]
        num = np.sin(x) / b**2 - L * np.cos(x) / b
        den = L / 2.0 - np.sin(2.0 * x) / (4.0 * b)
        self.mode_participation = psi_slope * num / den      # Gamma_j [-]: static r_j = Gamma_j h

    # ---- frequency domain ----------------------------------------------------
    @property
    def first_resonance_rad_s(self) -> float:
        """Lowest axial natural frequency of the spring-top / fixed-bottom rod [rad/s]."""
        return float(self._x[0] * self.wave_speed_m_s / self.params.length_m)

    @property
    def static_shape_value(self) -> float:
        """g(z, 0) = 1: k is the quasi-static stiffness of compensator and riser in series."""
        return 1.0

    def harmonic_shape(self, z_m, omega_rad_s: float) -> np.ndarray:
        """g(z, Omega) [-], exact undamped standing wave: T_d = k a g sin(Omega t).

        g = cos(beta (L - z)) / ((1 - eps) cos(beta L) + eps sinc(beta L)), beta = |Omega| / c,
        eps = k L / EA (the spring-top condition with k_c = k / (1 - eps), divided by k);
        g(z, 0) = 1.  Raises ValueError at an axial resonance (denominator ~ 0).
        """
        z = np.asarray(z_m, dtype=float)
        L = self.params.length_m
        x = abs(float(omega_rad_s)) * L / self.wave_speed_m_s           # beta L
        eps = self.epsilon
        den = (1.0 - eps) * math.cos(x) + eps * np.sinc(x / math.pi)    # np.sinc(t) = sin(pi t)/(pi t)
        if abs(den) < 1e-12:
            raise ValueError(
                f"Omega = {omega_rad_s} rad/s is an axial resonance of the riser "
                f"(first at {self.first_resonance_rad_s:.4f} rad/s): the undamped tension "
                f"fluctuation is unbounded")
        return np.cos(x * (L - z) / L) / den

    # ---- time domain ---------------------------------------------------------
    def axial_state_space(self, z_m) -> AxialStateSpace:
        """x = [r_1..r_N, r_1'..r_N'] (modal displacements [m] and velocities [m/s]).

        x' = A x + b h;  T_d(z_j) = C[j] x + D[j] h with
        C[j, i] = EA beta_i cos(beta_i (L - z_j)) (on r_i), and
        D[j] = k - sum_i Gamma_i EA beta_i cos(beta_i (L - z_j))  (static heave: T_d = k h).
        """
        z = np.atleast_1d(np.asarray(z_m, dtype=float))
        n, L = self.n_modes, self.params.length_m
        w = self.mode_frequencies_rad_s
        a = np.zeros((2 * n, 2 * n))
        a[:n, n:] = np.eye(n)
        a[n:, :n] = -np.diag(w**2)
        a[n:, n:] = -np.diag(2.0 * self.damping_ratio * w)
        b = np.zeros(2 * n)
        b[n:] = w**2 * self.mode_participation
        strain = self.axial_stiffness_n * self.mode_wavenumbers_per_m * np.cos(
            np.outer(L - z, self.mode_wavenumbers_per_m))                   # (nz, n): -EA phi_i'
        c = np.zeros((z.size, 2 * n))
        c[:, :n] = strain
        d = np.full(z.size, self.params.k_n_m) - strain @ self.mode_participation
        return AxialStateSpace(a=a, b=b, c=c, d=d)

    def steady_state_shape(self, z_m, omega_rad_s: float) -> np.ndarray:
        """Amplitude of T_d / (k a) of the truncated modal model, undamped steady state.

        The modal series of ``harmonic_shape``: D + sum_i C_i omega_i^2 Gamma_i / (omega_i^2 - Omega^2).
        Used to measure the truncation error without time integration.
        """
        ss = self.axial_state_space(z_m)
        n = self.n_modes
        w = self.mode_frequencies_rad_s
        resp = w**2 * self.mode_participation / (w**2 - float(omega_rad_s) ** 2)
        return (ss.d + ss.c[:, :n] @ resp) / self.params.k_n_m
