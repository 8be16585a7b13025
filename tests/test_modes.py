"""Natural modes of operator (7) with hinged ends (5): paper values, independent checks."""
import numpy as np
import pytest

from riser_monitor.physics.linear.modes import (compute_modes, fd_frequencies,
                                         string_limit_frequencies)
from riser_monitor.physics.model.params import RiserParams

P = RiserParams()


def test_first_and_tenth_natural_frequencies_match_the_paper():
    w = compute_modes(P, 10).omega_rad_s
    # paper section 3.3: 0.137 and 1.38 rad/s (3 significant digits): within 1 %
    assert w[0] == pytest.approx(0.137, rel=0.01)
    assert w[9] == pytest.approx(1.38, rel=0.01)
    assert np.all(np.diff(w) > 0)


def test_rayleigh_ritz_converges_with_basis_size():
    w = [compute_modes(P, 20, basis_size=n).omega_rad_s for n in (40, 80, 160, 320)]
    d = [np.max(np.abs(w[i] / w[-1] - 1)) for i in range(3)]
    assert d[0] > d[1] > d[2]
    assert d[2] < 1e-8
    # the default basis is converged to 1e-7
    wd = compute_modes(P, 20).omega_rad_s
    assert np.max(np.abs(wd / w[-1] - 1)) < 1e-7


def test_finite_differences_agree_and_converge_at_second_order():
    ref = compute_modes(P, 12).omega_rad_s
    e1 = np.abs(fd_frequencies(P, 12, 1000) - ref)
    e2 = np.abs(fd_frequencies(P, 12, 2000) - ref)
    order = np.log2(e1[-1] / e2[-1])
    assert 1.8 < order < 2.2
    assert np.max(e2 / ref) < 3e-5      # 12 modes, h = 1 m


def test_string_limit_matches_the_bessel_eigencondition():
    # EI -> 0: -(W_a (fL - z) w')' = M omega^2 w, J0/Y0 of 2 sqrt(lambda x) (closed form)
    string = P.replace(youngs_modulus_pa=P.youngs_modulus_pa * 1e-8)
    exact = string_limit_frequencies(string, 10)
    ritz = compute_modes(string, 10, basis_size=200).omega_rad_s
    assert np.max(np.abs(ritz / exact - 1)) < 1e-7
    # bending only stiffens: the real riser sits above the string, and not by much
    real = compute_modes(P, 10).omega_rad_s
    assert np.all(real > exact)
    assert np.max(real / exact - 1) < 0.01


def test_shapes_are_orthonormal_and_satisfy_the_hinged_conditions():
    m = compute_modes(P, 8)
    z = np.linspace(0, P.length_m, 40001)
    phi = m.evaluate(z)
    gram = np.trapezoid(phi[:, None, :] * phi[None, :, :], z, axis=-1) / P.length_m
    assert np.allclose(gram, np.eye(8), atol=1e-6)
    ends = np.array([0.0, P.length_m])
    assert np.allclose(m.evaluate(ends), 0, atol=1e-12)
    assert np.allclose(m.curvature(ends), 0, atol=1e-12)
    assert np.allclose(m.shapes, m.evaluate(m.z_m))


def test_coupling_matrix_is_symmetric_and_is_minus_b_of_eq_8():
    m = compute_modes(P, 8)
    G = m.coupling
    assert np.allclose(G, G.T, rtol=0, atol=1e-12 * np.abs(G).max())
    # B_nm = int phi_m'' phi_n dxi / int phi_n^2 dxi (eq. 8), by direct quadrature
    z = np.linspace(0, P.length_m, 40001)
    phi, d2 = m.evaluate(z), m.curvature(z)
    num = np.trapezoid(phi[:, None, :] * d2[None, :, :], z, axis=-1) / P.length_m
    den = np.trapezoid(phi**2, z, axis=-1)[:, None] / P.length_m
    B = num / den * P.length_m**2                  # d/dxi = L d/dz
    assert np.allclose(B, m.b_matrix, rtol=1e-5, atol=1e-5 * np.abs(B).max())
    # quadrature of g == 1 on precomputed slopes reproduces the closed form
    assert np.allclose(m.coupling_from_shape(lambda zz: np.ones_like(zz)), G,
                       atol=1e-12 * np.abs(G).max())
