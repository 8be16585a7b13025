"""Wave and heave spectra (one-sided, per rad/s), the input of every random-sea computation.

JONSWAP wave-elevation spectrum (Hasselmann et al. 1973; DNV-RP-C205 section 3.5.5) and the heave
response amplitude operator of a floating platform modelled as a damped single-degree-of-freedom
oscillator, ``|RAO(omega)| = 1 / sqrt((1 - r^2)^2 + (2 zeta r)^2)``, ``r = omega / omega_n``. The
heave spectrum is ``S_hh = |RAO|^2 S_eta``.

Pure numpy: the synthetic heave sources (``monitor.synthetic``), the sea-state estimation and the
Monte-Carlo ensembles share these functions.
"""
from __future__ import annotations

import math

import numpy as np


def jonswap_spectrum(omega_rad_s, hs_m: float, tp_s: float, gamma: float = 3.3):
    """JONSWAP wave-elevation spectrum S(omega) [m^2 s/rad], normalized to m0 = H_s^2 / 16.

    S = alpha g^2 omega^-5 exp(-5/4 (omega_p/omega)^4) gamma^exp(-(omega-omega_p)^2 /
    (2 sigma^2 omega_p^2)), sigma = 0.07 (omega <= omega_p) or 0.09; alpha fixed by the
    normalization (computed numerically, so any gamma is exact).
    """
    om = np.asarray(omega_rad_s, dtype=float)
    wp = 2.0 * math.pi / tp_s

    def shape(w):
        w = np.maximum(w, 1e-9)
        sigma = np.where(w <= wp, 0.07, 0.09)
        r = np.exp(-((w - wp) ** 2) / (2.0 * sigma**2 * wp**2))
        return w**-5.0 * np.exp(-1.25 * (wp / w) ** 4) * gamma**r

    grid = np.linspace(0.2 * wp, 8.0 * wp, 8001)
    m0 = np.trapezoid(shape(grid), grid)
    return (hs_m**2 / 16.0) * shape(om) / m0


def heave_rao(omega_rad_s, natural_period_s: float, damping_ratio: float):
    """|RAO| of a damped 1-DOF heave oscillator [m heave per m wave amplitude]."""
    r = np.asarray(omega_rad_s, dtype=float) * natural_period_s / (2.0 * math.pi)
    return 1.0 / np.sqrt((1.0 - r**2) ** 2 + (2.0 * damping_ratio * r) ** 2)
