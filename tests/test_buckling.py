"""Static buckling at maximum set-down (eqs. 18-19): two independent methods."""
import numpy as np
import pytest

from riser_monitor.physics.linear.buckling import (BucklingMap, airy_determinant, critical_kappa,
                                            critical_set_down_m, static_buckling_map)
from riser_monitor.physics.model.params import RiserParams

P = RiserParams()


@pytest.fixture(scope="module")
def table1():
    return {m: critical_set_down_m(P, method=m) for m in ("airy", "eigen")}


def test_airy_and_eigen_methods_agree_to_half_a_percent(table1):
    a, e = table1["airy"], table1["eigen"]
    assert abs(a - e) / e < 0.005
    # in fact they agree far better (observed ~5e-9): a loose bound that still catches a bug
    assert abs(a - e) / e < 1e-6


def test_critical_set_down_lies_just_beyond_zero_bottom_tension(table1):
    # bottom tension (f - 1) W_a L = 441 kN vanishes at a0 = 3.0 m for k = L W_a / a_c;
    # bending stiffness carries a short compressed segment beyond that.
    a0 = P.bottom_tension_n / P.k_n_m
    assert a0 == pytest.approx(3.0, rel=1e-9)
    assert a0 < table1["airy"] < a0 + 0.5
    # the paper quotes 3.14 m (kappa = 14.3); eq. (18) with hinged ends gives 3.214 m:
    # documented in docs/physics-stability.md, not tuned
    assert table1["airy"] == pytest.approx(3.2142, abs=2e-4)


def test_eigen_method_converges_with_basis_size():
    a = [critical_set_down_m(P, method="eigen", basis_size=n) for n in (150, 300, 600)]
    assert abs(a[1] - a[2]) < abs(a[0] - a[2])
    assert abs(a[1] - a[2]) / a[2] < 1e-7


def test_determinant_changes_sign_at_the_critical_set_down(table1):
    a = table1["airy"]
    assert np.sign(airy_determinant(P, a - 0.01)) != np.sign(airy_determinant(P, a + 0.01))


def test_set_down_scales_inversely_with_stiffness_and_grows_with_pretension():
    k0 = P.k_n_m
    a1 = critical_set_down_m(P, method="eigen")
    a2 = critical_set_down_m(P.replace(compensator_stiffness_n_m=2 * k0), method="eigen")
    assert a2 * 2 == pytest.approx(a1, rel=1e-9)       # same critical drop of top tension
    bmap = static_buckling_map([1.2, 1.5], [0.5 * k0, k0, 2 * k0], P, method="eigen")
    c = bmap.critical_set_down_m
    assert c.shape == (2, 3)
    assert np.all(np.diff(c, axis=0) > 0)             # more pretension: more set-down allowed
    assert np.all(np.diff(c, axis=1) < 0)             # stiffer compensator: less


def test_buckling_map_round_trip(tmp_path):
    k0 = P.k_n_m
    bmap = static_buckling_map([1.3, 1.4], [k0, 2 * k0], P, method="eigen")
    back = BucklingMap.load(bmap.save(tmp_path / "b.nc"))
    assert np.array_equal(back.critical_set_down_m, bmap.critical_set_down_m)
    assert back.base_params.fingerprint() == P.fingerprint()
    assert back.critical_set_down_m[0, 0] == pytest.approx(critical_set_down_m(P, "airy"), rel=1e-6)


def test_paper_value_3_14_m_is_the_free_sway_variant():
    """Dropping eta(0) = eta(1) (C = 0 in eq. 19) gives psi_bottom = a'_1 (zero of Ai')."""
    from scipy import special

    from riser_monitor.physics.linear.buckling import critical_set_down_free_sway_m
    a_sway = critical_set_down_free_sway_m(P)
    ap1 = special.ai_zeros(1)[1][0]
    assert critical_kappa(P, a_sway)["psi_bottom"] == pytest.approx(ap1, abs=1e-4)
    assert a_sway == pytest.approx(3.14, abs=0.005)            # the paper's number
    assert a_sway < critical_set_down_m(P, "eigen")            # restrained ends are stiffer


def test_scaled_airy_determinant_never_overflows_or_goes_nan():
    # psi reaches ~93 at the top: unscaled Bi would be ~1e258 and overflow for stiffer risers
    with np.errstate(over="raise", invalid="raise", divide="raise"):
        for f in (1.3, 3.0):
            d = airy_determinant(P.replace(pretension_factor=f), 3.2)
            assert np.isfinite(d)
