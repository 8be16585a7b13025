"""Regime of the dynamic equilibrium (paper sections 4.2-4.4, Fig. 5) from a simulated response.

Criteria, applied in this order (thresholds in ``RegimeCriteria``):

1. **stable** - the response envelope decays: the window maximum of |w| over the riser fell
   below ``decay_tol_m`` and was still falling (the straight riser is reached again).
2. **static buckling** - the frozen operator EI d^4/dz^4 - d/dz(T_0 d/dz) with the MEAN
   tension (no heave) is not positive definite: the riser buckles without any heave (only
   possible with overridden parameters, e.g. f <= ~1.0x).
3. **local dynamic buckling** - necessary condition: tension turns into compression at the
   sea bed during part of the cycle, T_0(L) + min_t T_d(L, t) < 0 (section 4.3), and, as the
   paper's conclusion states, the riser is *statically unstable at the moment of maximum set
   down*: the frozen operator with T_e(z) = T_0(z) + T_d(z) at the extreme of the heave cycle
   has a negative eigenvalue (for the Table 1 riser this happens for a > 3.214 m, the static
   buckling set-down of section 3.4, which the paper gives as 3.14 m; physics.buckling finds
   3.2142 m by two independent methods and this finite-difference operator 3.2141 m; a little
   compression at the bed, 3.0 m < a < 3.214 m, is held by bending stiffness), and the energy that sustains the motion is put in
   locally: at least ``work_share_min`` of the work of the tension fluctuation over the
   equilibrium windows, W(z) = integral of (1/2) dT_d/dt (dw/dz)^2 dt (the energy balance of
   eq. 1 multiplied by w_t), is done inside the zone that is compressive at set-down.
   Classical parametric resonance, in contrast, "gains energy along its entire length"
   (section 4.2), so a resonance that merely coexists with a little compression at the bed is
   not called buckling.  Then:
   * **sub-critical** if the motion at z = 0.9 L has *silent time*: the normalised phase
     point (w / max|w|, w_t / max|w_t|) stays within ``silent_radius`` of the origin for at
     least ``silent_fraction_min`` of the analysed time (Fig. 11 left, Fig. 8: distinct pulses
     separated by near-zero deflection);
   * **super-critical** otherwise (Fig. 11 right: the trajectory never returns to the origin,
     each pulse is generated before the previous one has died out).
4. **classical parametric resonance** - the response neither decays nor comes from local
   buckling: energy is pumped by the tension fluctuation along the whole length (section
   4.2).  For the first-order tongues the dominant response frequency is near Omega / 2
   (reported as ``frequency_ratio``); higher-order and combination tongues respond at other
   ratios and are classified here too.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import eigvals_banded

from .fdm import DEFAULT_SCHEME, Discretization, discretization_for
from ..model.params import RiserParams
from ..model.regime import Regime
from ..model.tension import tension_model_for


@dataclass(frozen=True, kw_only=True)
class RegimeCriteria:
    """Thresholds of the regime classification (see module docstring)."""

    decay_tol_m: float = 1e-4          # [m] window max |w| below this and falling -> stable
    silent_radius: float = 0.1         # [-] normalised phase-space radius counted as "silent"
    silent_fraction_min: float = 0.2   # [-] silent share of time needed for sub-critical
    work_share_min: float = 0.5        # [-] share of the T_d work done in the compression zone

    def __post_init__(self):
        for name in ("decay_tol_m", "silent_radius", "silent_fraction_min", "work_share_min"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and np.isfinite(v) and v > 0):
                raise ValueError(f"{name} must be a finite number > 0, got {v!r}")


def lowest_eigenvalue_per_s2(disc: Discretization, tension_half_n: np.ndarray) -> float:
    """Smallest eigenvalue of the frozen stiffness K/M [1/s^2] for the tension profile T_e.

    Negative means the riser with that (frozen) tension is statically unstable.
    """
    ab = disc.stiffness_matrix_banded(tension_half_n)
    return float(eigvals_banded(ab, lower=False, select="i", select_range=(0, 0))[0])


@dataclass(frozen=True, eq=False)
class BucklingCheck:
    """Static (frozen-tension) stability at the extremes of a harmonic heave cycle."""

    bottom_tension_min_n: float          # T_0(L) + min_t T_d(L, t) [N] (negative: compression)
    compression_at_sea_bed: bool
    lowest_eigenvalue_mean_per_s2: float     # no heave
    lowest_eigenvalue_set_down_per_s2: float  # at the most unfavourable extreme of the cycle
    statically_unstable_mean: bool
    statically_unstable_at_set_down: bool
    z_half_m: np.ndarray                 # half-node depths of the check [m]
    set_down_tension_half_n: np.ndarray  # min over the two extremes of T_e at the half nodes [N]

    def compression_zone_mask(self, z_half_m: np.ndarray) -> np.ndarray:
        """True where the effective tension is compressive at the extreme of the cycle."""
        return np.interp(z_half_m, self.z_half_m, self.set_down_tension_half_n) < 0.0


def buckling_check(params: RiserParams, omega_rad_s: float, amplitude_m: float,
                   segments: int = 400, scheme: str = DEFAULT_SCHEME) -> BucklingCheck:
    """Frozen-tension check for h = a sin(Omega t) with T_d = k a g(z, Omega) sin(Omega t).

    ``g`` from the tension seam (``harmonic_shape``); both extremes sin = -1 (set-down for
    g > 0) and sin = +1 are checked, so a model with a phase-reversed g is covered as well.
    The operator is that of ``scheme`` (``fdm.discretization_for``).
    """
    disc = discretization_for(params, segments, scheme)
    model = tension_model_for(params)
    g = np.asarray(model.harmonic_shape(disc.z_half_m, omega_rad_s), dtype=float)
    amp = params.k_n_m * amplitude_m * g
    lam_mean = lowest_eigenvalue_per_s2(disc, disc.t0_half_n)
    lam_lo = lowest_eigenvalue_per_s2(disc, disc.t0_half_n - amp)
    lam_hi = lowest_eigenvalue_per_s2(disc, disc.t0_half_n + amp)
    lam = min(lam_lo, lam_hi)
    g_bed = float(model.harmonic_shape(np.array([params.length_m]), omega_rad_s)[0])
    tb = float(params.bottom_tension_n - params.k_n_m * amplitude_m * abs(g_bed))
    return BucklingCheck(bottom_tension_min_n=tb, compression_at_sea_bed=tb < 0.0,
                         lowest_eigenvalue_mean_per_s2=lam_mean,
                         lowest_eigenvalue_set_down_per_s2=lam,
                         statically_unstable_mean=lam_mean < 0.0,
                         statically_unstable_at_set_down=lam < 0.0, z_half_m=disc.z_half_m,
                         set_down_tension_half_n=np.minimum(disc.t0_half_n - amp, disc.t0_half_n + amp))


def silent_fraction(deflection_m: np.ndarray, velocity_m_s: np.ndarray, radius: float = 0.1) -> float:
    """Share of samples whose normalised phase point (w/max|w|, v/max|v|) lies within ``radius``."""
    w = np.asarray(deflection_m, dtype=float)
    v = np.asarray(velocity_m_s, dtype=float)
    if w.size == 0:
        return float("nan")
    ws = np.max(np.abs(w))
    vs = np.max(np.abs(v))
    if ws == 0.0 or vs == 0.0:
        return 1.0
    r = np.hypot(w / ws, v / vs)
    return float(np.mean(r < radius))


def classify_regime(*, decayed: bool, statically_unstable_mean: bool, compression_at_sea_bed: bool,
                    statically_unstable_at_set_down: bool, silent_fraction_09: float,
                    compression_zone_work_share: float,
                    criteria: RegimeCriteria = RegimeCriteria()) -> Regime:
    """Regime from the evidence of one run (criteria in the module docstring)."""
    if decayed:
        return Regime.STABLE
    if statically_unstable_mean:
        return Regime.STATIC_BUCKLING
    if (compression_at_sea_bed and statically_unstable_at_set_down
            and compression_zone_work_share >= criteria.work_share_min):
        if np.isfinite(silent_fraction_09) and silent_fraction_09 >= criteria.silent_fraction_min:
            return Regime.SUBCRITICAL_LOCAL_BUCKLING
        return Regime.SUPERCRITICAL_LOCAL_BUCKLING
    return Regime.PARAMETRIC_RESONANCE
