"""Stability assessment at a heave point (the records it fills live in monitor/records.py).

``assess_stability`` answers the monitor's first question for an estimated heave point
(Omega, a): is the straight riser stable (Floquet map, paper section 3, eqs. 9-16), how far
is the nearest boundary along a, how far is static buckling at maximum set-down (eqs. 18-19:
the riser buckles statically when the set-down a exceeds the critical set-down), and which
regime (paper Fig. 5) is to be expected.

Regime rule (documented in docs/nodes.md):

* with a dynamic-equilibrium map (issue 4): its ``regime`` at the point (nearest grid point);
* else from Floquet + static margin, following the paper's findings:
  - Omega below the map and static margin < 0 -> STATIC_BUCKLING (quasi-static heave: the riser
    buckles at each trough, section 3.4 "for frequencies tending to zero");
  - static margin < 0 (set-down beyond the critical set-down, the NECESSARY condition of local
    dynamic buckling, paper section 6): local dynamic buckling.  Super-critical when the
    straight riser is also Floquet-unstable and Omega > 0.5 rad/s (pulses overlap and feed
    each other, section 4.4); otherwise sub-critical (section 4.3: pulses "not amplified by
    the next local buckling", Omega <= 0.5).  A Floquet-stable point can still be sub-critical:
    the linear multiplier over a cycle is < 1, yet each compression phase amplifies whatever
    disturbance is present into a pulse (e.g. Table 1, a = 4.5 m, Omega = 0.2 rad/s: Floquet
    |mu| = 0.55, the paper's Fig. 8 shows the pulses);
  - Floquet-unstable, static margin >= 0    -> PARAMETRIC_RESONANCE (area 1 of Fig. 5);
  - Floquet-stable, static margin >= 0      -> STABLE.
"""
from __future__ import annotations

import math
import numpy as np

from ..physics.model.regime import Regime
from .records import LookAhead, RiserStateSummary, StabilityResult  # noqa: F401

#: Section 4.3: below this frequency local buckling pulses do not amplify each other.
SUBCRITICAL_MAX_FREQUENCY_RAD_S = 0.5


def amplitude_margin_m(grid, omega_rad_s: float, amplitude_m: float,
                       variable: str = "max_multiplier") -> float:
    """Distance along a, at this Omega, to the nearest crossing of |multiplier| = 1 [m].

    The multiplier column is interpolated linearly between the two bracketing Omega
    columns of the map; crossings are located by linear interpolation along a. NaN when
    the column holds no crossing.
    """
    om, am = grid.omega_rad_s, grid.amplitude_m
    arr = grid.variables[variable]
    x = float(np.clip(omega_rad_s, om[0], om[-1]))
    i = int(np.clip(np.searchsorted(om, x) - 1, 0, om.size - 2))
    tx = (x - om[i]) / (om[i + 1] - om[i])
    col = (1.0 - tx) * arr[i] + tx * arr[i + 1] - 1.0
    unstable = col > 0.0
    idx = np.nonzero(unstable[:-1] != unstable[1:])[0]
    if idx.size == 0:
        return math.nan
    a0, a1 = am[idx], am[idx + 1]
    c0, c1 = col[idx], col[idx + 1]
    crossings = a0 - c0 * (a1 - a0) / (c1 - c0)
    return float(np.min(np.abs(crossings - amplitude_m)))


def regime_from_floquet(stable: bool, static_margin_m: float, frequency_rad_s: float,
                        min_map_frequency_rad_s: float,
                        subcritical_max_frequency_rad_s: float = SUBCRITICAL_MAX_FREQUENCY_RAD_S
                        ) -> Regime:
    """Regime from the Floquet verdict and the static margin (rule in the module docstring)."""
    if not (math.isfinite(frequency_rad_s) and math.isfinite(static_margin_m)):
        return Regime.UNKNOWN
    if static_margin_m < 0.0:
        if frequency_rad_s < min_map_frequency_rad_s:
            return Regime.STATIC_BUCKLING
        if not stable and frequency_rad_s > subcritical_max_frequency_rad_s:
            return Regime.SUPERCRITICAL_LOCAL_BUCKLING
        return Regime.SUBCRITICAL_LOCAL_BUCKLING
    return Regime.STABLE if stable else Regime.PARAMETRIC_RESONANCE


def assess_stability(floquet_map, critical_set_down_m: float, stamp_s: float, omega_rad_s: float,
                     amplitude_m: float, *, equilibrium_map=None, map_name: str = "",
                     subcritical_max_frequency_rad_s: float = SUBCRITICAL_MAX_FREQUENCY_RAD_S
                     ) -> StabilityResult:
    """Look up the Floquet map (and the equilibrium map when given) at (Omega, a)."""
    params = floquet_map.params
    if not (math.isfinite(omega_rad_s) and math.isfinite(amplitude_m) and omega_rad_s > 0):
        return StabilityResult(stamp_s=stamp_s, amplitude_m=amplitude_m,
                               frequency_rad_s=omega_rad_s, max_multiplier=math.nan,
                               growth_rate_per_s=math.nan, stable=False,
                               amplitude_margin_m=math.nan,
                               critical_set_down_m=critical_set_down_m,
                               static_margin_m=critical_set_down_m - amplitude_m,
                               regime=Regime.UNKNOWN, map_name=map_name,
                               map_fingerprint=floquet_map.fingerprint,
                               tension_model=params.tension_model, outside_map=True)
    look = floquet_map.lookup(omega_rad_s, amplitude_m, names=["max_multiplier"])
    mult = float(look.values["max_multiplier"])
    stable = bool(mult <= 1.0)
    growth = math.log(mult) * omega_rad_s / (2.0 * math.pi) if mult > 0 else math.nan
    margin = amplitude_margin_m(floquet_map, omega_rad_s, amplitude_m)
    static_margin = critical_set_down_m - amplitude_m
    outside = look.outside_map
    regime = None
    look = LookAhead()
    if equilibrium_map is not None:
        # the chain's one lookup of the equilibrium map: regime and look-ahead together
        look = look_ahead_from_map(equilibrium_map, omega_rad_s, amplitude_m)
        if "regime" in equilibrium_map.variables:
            regime = look.regime
            outside = outside or look.outside_map
            # the static override, applied here and nowhere else
            if omega_rad_s < equilibrium_map.omega_rad_s[0] and static_margin < 0.0:
                regime = Regime.STATIC_BUCKLING
    if regime is None:
        regime = regime_from_floquet(stable, static_margin, omega_rad_s,
                                     float(floquet_map.omega_rad_s[0]),
                                     subcritical_max_frequency_rad_s)
    return StabilityResult(stamp_s=stamp_s, amplitude_m=amplitude_m, frequency_rad_s=omega_rad_s,
                           max_multiplier=mult, growth_rate_per_s=growth, stable=stable,
                           amplitude_margin_m=margin, critical_set_down_m=critical_set_down_m,
                           static_margin_m=static_margin, regime=regime, map_name=map_name,
                           map_fingerprint=floquet_map.fingerprint,
                           tension_model=params.tension_model, outside_map=bool(outside),
                           predicted_max_deflection_m=look.max_deflection_m,
                           predicted_max_bending_stress_pa=look.max_bending_stress_pa,
                           predicted_validity_exceeded=look.validity_exceeded)


def look_ahead_from_map(equilibrium_map, omega_rad_s: float, amplitude_m: float) -> LookAhead:
    """Predicted dynamic equilibrium from a precomputed equilibrium map (issue 4)."""
    if equilibrium_map is None or not (math.isfinite(omega_rad_s) and math.isfinite(amplitude_m)):
        return LookAhead()
    look = equilibrium_map.lookup(omega_rad_s, amplitude_m)
    v = look.values
    regime = Regime(int(v["regime"])) if "regime" in v else Regime.UNKNOWN
    # the equilibrium's own flag when the map has it (the any-time flag includes the start-up
    # transient of eq. 20, which says nothing about the sea state)
    validity = bool(v.get("validity_exceeded_in_equilibrium", v.get("validity_exceeded", 0)))
    return LookAhead(max_deflection_m=float(v.get("max_deflection_m", math.nan)),
                     max_bending_stress_pa=float(v.get("max_bending_stress_pa", math.nan)),
                     regime=regime, validity_exceeded=validity, source="equilibrium_map",
                     outside_map=bool(look.outside_map))
