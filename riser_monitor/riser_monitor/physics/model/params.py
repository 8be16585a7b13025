"""Riser parameters (paper Table 1) and the dimensionless groups of eq. (4).

Sign convention used throughout the project: heave ``h(t)`` is the platform's
vertical displacement, positive UP (REP 103). A rising platform stretches the
heave compensator, so the effective tension is

    T_e(z, t) = W_a (f L - z) + k h(t) * g(z, t)

with ``z`` measured downward from the top (z = 0 at the compensator, z = L at
the sea bed) and ``g == 1`` for the paper's inextensible riser.  The paper's
eq. (2) writes ``- k a sin(Omega t)`` because it counts heave downward; for
harmonic heave the two differ by half a period only.
"""
from __future__ import annotations

import dataclasses
import hashlib
import json
import math
from dataclasses import dataclass

from ...settings import setting, validate_fields

TENSION_MODELS = ("inextensible", "extensible")


@dataclass(frozen=True, kw_only=True)
class RiserParams:
    """Physical description of one top-tensioned riser (SI units).

    Defaults are the paper's Table 1 with ``A1 = 13.5e3`` and
    ``k = L W_a / a_c`` (eq. 17).
    """

    youngs_modulus_pa: float = setting(2.1e11, unit="Pa", description="E, Young's modulus",
                                       minimum=0.0, exclusive_minimum=True)
    length_m: float = setting(2000.0, unit="m", description="L, riser length = water depth",
                              minimum=0.0, exclusive_minimum=True)
    outer_diameter_m: float = setting(0.25, unit="m", description="D_o, outer diameter",
                                      minimum=0.0, exclusive_minimum=True)
    inner_diameter_m: float = setting(0.22, unit="m", description="D_i, inner diameter (< D_o)",
                                      minimum=0.0, exclusive_minimum=True)
    mass_per_length_kg_m: float = setting(
        136.7, unit="kg/m", description="M, mass per length incl. internal fluid and added mass",
        minimum=0.0, exclusive_minimum=True)
    submerged_weight_n_m: float = setting(735.3, unit="N/m",
                                          description="W_a, submerged weight per length",
                                          minimum=0.0, exclusive_minimum=True)
    pretension_factor: float = setting(1.3, unit="-", description="f, top tension = f W_a L",
                                       minimum=1.0, exclusive_minimum=True)
    water_density_kg_m3: float = setting(1025.0, unit="kg/m^3",
                                         description="rho_f, sea water density",
                                         minimum=0.0, exclusive_minimum=True)
    water_viscosity_pa_s: float = setting(1.0e-3, unit="Pa s",
                                          description="mu, dynamic viscosity of water",
                                          minimum=0.0)
    a1: float = setting(13.5e3, unit="-", description="A1, linear (viscous) drag constant",
                        minimum=0.0)
    a2: float = setting(0.24, unit="-", description="A2, quadratic drag constant", minimum=0.0)
    critical_amplitude_m: float = setting(10.0, unit="m",
                                          description="a_c, compensator design heave of eq. (17)",
                                          minimum=0.0, exclusive_minimum=True)
    compensator_stiffness_n_m: float | None = setting(
        None, unit="N/m", optional=True, minimum=0.0, exclusive_minimum=True,
        description="k, heave compensator stiffness; None (ROS: <= 0) -> L W_a / a_c (eq. 17)")
    yield_stress_pa: float = setting(3.8e8, unit="Pa",
                                     description="sigma_y, steel yield stress (section 5)",
                                     minimum=0.0, exclusive_minimum=True)
    steel_density_kg_m3: float = setting(7850.0, unit="kg/m^3",
                                         description="rho_s, steel density (axial dynamics only)",
                                         minimum=0.0, exclusive_minimum=True)
    internal_fluid_density_kg_m3: float = setting(
        1025.0, unit="kg/m^3", description="rho_i, internal fluid density (axial dynamics only)",
        minimum=0.0)
    tension_model: str = setting("inextensible", unit="", choices=TENSION_MODELS,
                                 description="inextensible (paper eq. 2) or extensible (issue 7)")

    def __post_init__(self) -> None:
        validate_fields(self)
        if self.inner_diameter_m >= self.outer_diameter_m:
            raise ValueError(
                f"inner_diameter_m ({self.inner_diameter_m}) must be smaller than "
                f"outer_diameter_m ({self.outer_diameter_m})")

    # ---- derived quantities -------------------------------------------------
    @property
    def k_n_m(self) -> float:
        """Compensator stiffness k [N/m]; eq. (17) k = L W_a / a_c unless given."""
        if self.compensator_stiffness_n_m is not None:
            return float(self.compensator_stiffness_n_m)
        return self.length_m * self.submerged_weight_n_m / self.critical_amplitude_m

    @property
    def second_moment_m4(self) -> float:
        """I = pi (D_o^4 - D_i^4) / 64 [m^4]."""
        return math.pi * (self.outer_diameter_m**4 - self.inner_diameter_m**4) / 64.0

    @property
    def bending_stiffness_n_m2(self) -> float:
        """EI [N m^2]."""
        return self.youngs_modulus_pa * self.second_moment_m4

    @property
    def steel_area_m2(self) -> float:
        """A = pi (D_o^2 - D_i^2) / 4 [m^2]."""
        return math.pi * (self.outer_diameter_m**2 - self.inner_diameter_m**2) / 4.0

    @property
    def axial_mass_kg_m(self) -> float:
        """Mass moving axially [kg/m]: steel plus internal fluid, no added mass."""
        return (self.steel_density_kg_m3 * self.steel_area_m2
                + self.internal_fluid_density_kg_m3 * math.pi * self.inner_diameter_m**2 / 4.0)

    @property
    def linear_damping_per_s(self) -> float:
        """c = mu A1 / M [1/s]: coefficient of dw/dt in eq. (1) divided by M."""
        return self.water_viscosity_pa_s * self.a1 / self.mass_per_length_kg_m

    @property
    def quadratic_damping_per_m(self) -> float:
        """rho_f D_o A2 / (2 M) [1/m]: coefficient of |w_t| w_t in eq. (1) divided by M."""
        return (self.water_density_kg_m3 * self.outer_diameter_m * self.a2
                / (2.0 * self.mass_per_length_kg_m))

    @property
    def top_tension_n(self) -> float:
        """Static top tension f W_a L [N]."""
        return self.pretension_factor * self.submerged_weight_n_m * self.length_m

    @property
    def bottom_tension_n(self) -> float:
        """Static bottom tension (f - 1) W_a L [N]."""
        return (self.pretension_factor - 1.0) * self.submerged_weight_n_m * self.length_m

    def static_tension_n(self, z_m):
        """Static effective tension T_0(z) = W_a (f L - z) [N], z downward from the top."""
        return self.submerged_weight_n_m * (self.pretension_factor * self.length_m - z_m)

    # dimensionless groups of eq. (4)
    @property
    def time_scale_s(self) -> float:
        """t = tau * L^2 sqrt(M / EI): seconds per unit of dimensionless time tau."""
        return self.length_m**2 * math.sqrt(self.mass_per_length_kg_m / self.bending_stiffness_n_m2)

    @property
    def alpha(self) -> float:
        """alpha = W_a L^3 / EI."""
        return self.submerged_weight_n_m * self.length_m**3 / self.bending_stiffness_n_m2

    def kappa(self, amplitude_m: float) -> float:
        """kappa = k a L^2 / EI for heave amplitude a [m]."""
        return self.k_n_m * amplitude_m * self.length_m**2 / self.bending_stiffness_n_m2

    @property
    def varsigma(self) -> float:
        """varsigma = mu L^2 / sqrt(M EI)."""
        return (self.water_viscosity_pa_s * self.length_m**2
                / math.sqrt(self.mass_per_length_kg_m * self.bending_stiffness_n_m2))

    @property
    def gamma(self) -> float:
        """gamma = rho_f D_o L / (2 M)."""
        return self.water_density_kg_m3 * self.outer_diameter_m * self.length_m / (
            2.0 * self.mass_per_length_kg_m)

    def dimensionless_frequency(self, omega_rad_s: float) -> float:
        """Omega~ = Omega sqrt(M/EI) L^2."""
        return omega_rad_s * self.time_scale_s

    # ---- identity -------------------------------------------------------------
    def as_dict(self) -> dict:
        """All fields, with k resolved to its numeric value."""
        d = dataclasses.asdict(self)
        d["compensator_stiffness_n_m"] = self.k_n_m
        return d

    def fingerprint(self) -> str:
        """SHA-256 (first 16 hex digits) of every physical parameter, k resolved.

        Two parameter sets with the same fingerprint describe the same riser and
        tension model; maps carry it so that a map is never used for another riser.
        """
        d = self.as_dict()
        canon = {key: (repr(float(v)) if isinstance(v, (int, float)) else str(v))
                 for key, v in sorted(d.items())}
        return hashlib.sha256(json.dumps(canon, sort_keys=True).encode()).hexdigest()[:16]

    @classmethod
    def from_attributes(cls, attrs: dict) -> "RiserParams":
        """The riser stored in a map file's ``param_<field>`` attributes (netCDF)."""
        import numpy as np
        names = {f.name for f in dataclasses.fields(cls)}
        raw = {}
        for key, value in attrs.items():
            if key.startswith("param_") and key[6:] in names:
                name = key[6:]
                raw[name] = str(value) if name == "tension_model" else float(np.asarray(value).ravel()[0])
        return cls(**raw)

    def replace(self, **changes) -> "RiserParams":
        """A copy with some fields changed (validated again)."""
        return dataclasses.replace(self, **changes)


# Short names accepted by ``--param NAME=VALUE`` and by the ROS parameter files.
ALIASES = {
    "E": "youngs_modulus_pa",
    "L": "length_m",
    "D_o": "outer_diameter_m", "Do": "outer_diameter_m",
    "D_i": "inner_diameter_m", "Di": "inner_diameter_m",
    "M": "mass_per_length_kg_m",
    "W_a": "submerged_weight_n_m", "Wa": "submerged_weight_n_m",
    "f": "pretension_factor",
    "rho_f": "water_density_kg_m3",
    "mu": "water_viscosity_pa_s",
    "A1": "a1", "A2": "a2",
    "a_c": "critical_amplitude_m", "ac": "critical_amplitude_m",
    "k": "compensator_stiffness_n_m",
    "sigma_y": "yield_stress_pa",
}


def params_with_overrides(base: RiserParams | None = None, overrides: dict | None = None) -> RiserParams:
    """Apply ``{name: value}`` overrides (full field names or ALIASES) to ``base``.

    Raises ValueError naming the offending parameter.
    """
    base = base or RiserParams()
    fields = {f.name: f for f in dataclasses.fields(RiserParams)}
    changes = {}
    for raw_name, raw_value in (overrides or {}).items():
        name = ALIASES.get(raw_name, raw_name)
        if name not in fields:
            known = ", ".join(sorted(set(fields) | set(ALIASES)))
            raise ValueError(f"unknown riser parameter {raw_name!r}; known: {known}")
        if name == "tension_model":
            changes[name] = str(raw_value)
            continue
        try:
            changes[name] = float(raw_value)
        except (TypeError, ValueError):
            raise ValueError(f"parameter {raw_name!r} needs a number, got {raw_value!r}") from None
    return dataclasses.replace(base, **changes)
