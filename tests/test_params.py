"""Riser parameters: Table 1 defaults, derived quantities of eq. (4), validation messages."""
import math

import pytest

from riser_monitor.physics.model.params import RiserParams, params_with_overrides


def test_defaults_are_table_1():
    p = RiserParams()
    assert p.youngs_modulus_pa == 2.1e11
    assert p.length_m == 2000.0
    assert (p.outer_diameter_m, p.inner_diameter_m) == (0.25, 0.22)
    assert p.mass_per_length_kg_m == 136.7
    assert p.submerged_weight_n_m == 735.3
    assert p.pretension_factor == 1.3
    assert p.water_density_kg_m3 == 1.025e3
    assert p.water_viscosity_pa_s == 1.0e-3
    assert p.a2 == 0.24
    assert p.critical_amplitude_m == 10.0
    assert p.a1 == 13.5e3


def test_derived_bending_stiffness_and_eq17_stiffness():
    p = RiserParams()
    # EI = E pi (Do^4 - Di^4) / 64 = 1.612e7 N m^2
    assert p.bending_stiffness_n_m2 == pytest.approx(1.612e7, rel=1e-3)
    assert p.k_n_m == pytest.approx(2000 * 735.3 / 10)          # eq. (17)
    assert p.alpha == pytest.approx(735.3 * 2000**3 / p.bending_stiffness_n_m2)
    assert p.kappa(1.0) == pytest.approx(p.k_n_m * 2000**2 / p.bending_stiffness_n_m2)
    assert p.linear_damping_per_s == pytest.approx(1e-3 * 13.5e3 / 136.7)
    assert p.time_scale_s == pytest.approx(2000**2 * math.sqrt(136.7 / p.bending_stiffness_n_m2))


@pytest.mark.parametrize("field, value, needle", [
    ("length_m", -1.0, "length_m"),
    ("outer_diameter_m", 0.0, "outer_diameter_m"),
    ("mass_per_length_kg_m", -5.0, "mass_per_length_kg_m"),
    ("inner_diameter_m", 0.25, "inner_diameter_m"),       # D_i >= D_o
    ("inner_diameter_m", 0.30, "inner_diameter_m"),
    ("pretension_factor", 1.0, "pretension_factor"),      # f <= 1
    ("pretension_factor", 0.8, "pretension_factor"),
    ("youngs_modulus_pa", float("nan"), "youngs_modulus_pa"),
    ("submerged_weight_n_m", float("inf"), "submerged_weight_n_m"),
    ("a1", -1.0, "a1"),
    ("compensator_stiffness_n_m", -3.0, "compensator_stiffness_n_m"),
    ("tension_model", "elastic", "tension_model"),
])
def test_non_physical_input_is_refused_naming_the_parameter(field, value, needle):
    with pytest.raises(ValueError, match=needle):
        RiserParams(**{field: value})


def test_overrides_accept_short_names_and_refuse_unknown_ones():
    p = params_with_overrides(RiserParams(), {"k": "2e5", "A1": 6750, "f": 1.5})
    assert p.k_n_m == 2e5 and p.a1 == 6750 and p.pretension_factor == 1.5
    with pytest.raises(ValueError, match="nosuch"):
        params_with_overrides(RiserParams(), {"nosuch": 1})
    with pytest.raises(ValueError, match="'f'"):
        params_with_overrides(RiserParams(), {"f": "abc"})


def test_fingerprint_tells_risers_apart():
    a, b = RiserParams(), RiserParams(a1=6.75e3)
    assert a.fingerprint() == RiserParams().fingerprint()
    assert a.fingerprint() != b.fingerprint()
    # k left at its default and k given explicitly as L W_a / a_c describe the same riser
    assert RiserParams(compensator_stiffness_n_m=147060.0).fingerprint() == a.fingerprint()
