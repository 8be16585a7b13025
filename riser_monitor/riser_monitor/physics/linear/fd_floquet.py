"""Floquet multiplier of the linearized finite-difference system (no modal truncation; issue 12).

The finite-difference system of ``nonlinear.fdm`` (paper section 4.1, eqs. 1, 5) with the
quadratic drag removed (A2 = 0) is linear with T-periodic coefficients under h = a sin(Omega t),
T = 2 pi / Omega:

    M w'' + mu A1 w' + K(t) w = 0,   K(t) = K_bend - d/dz((T_0 + T_d(t)) d/dz)   (discrete).

Its Floquet multipliers (eq. 16) are those of the monodromy of the discrete scheme over one
period (a whole number of equal Verlet steps, so every period applies the same linear map P).
The largest |mu| is found by power iteration: x_{k+1} = P x_k / ||P x_k|| from a seeded random
state, with ||x||^2 = sum w^2 + sum (w_t / Omega)^2; the estimate after k periods is the
geometric mean of the norm growth over the last ``block`` periods (a complex pair of dominant
multipliers makes single-period ratios oscillate; their geometric mean over a block converges).
It stops when two successive block estimates agree within ``rtol``, but not before
``min_periods`` = ln(1e4) / ln(1/d) periods, d = exp(-c T / 2) (c = mu A1 / M): with uniform
linear damping every non-resonant multiplier of this conformally symplectic scheme has modulus
exactly d, so a random start first shows a steady decay at d, which block agreement alone would
take for converged; a mode with |mu| >= 1 rises over that bulk by at least 1/d per period and
has gained a factor 1e4 after ``min_periods``.  At most ``max_periods`` (A1 = 0: d = 1, never
converged).

Unlike the Galerkin system (``floquet``, N global modes) nothing is truncated but the grid: the
localized buckling shape at the sea bed (length (EI/W_a)^(1/3) = 28 m) is represented as far as
the grid resolves it.  The rate still depends on S there (docs/physics-nonlinear.md section 10).
Cost: one linear simulation of a few tens of periods per cell (~0.5 s at Omega = 0.2 rad/s,
S = 400), so it checks single cells, not whole charts.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..model.params import RiserParams
from ..nonlinear.fdm import RiserSimulator


@dataclass(frozen=True)
class FdFloquetResult:
    """Largest Floquet multiplier of the linearized finite-difference system."""

    omega_rad_s: float        # heave frequency Omega [rad/s]
    amplitude_m: float        # heave amplitude a [m]
    segments: int             # S
    max_multiplier: float     # |mu|max estimate [-]
    periods: int              # heave periods run
    converged: bool           # two block estimates within rtol
    stable: bool              # max_multiplier <= 1


def fd_max_multiplier(params: RiserParams, omega_rad_s: float, amplitude_m: float,
                      segments: int = 400, *, block: int = 6, rtol: float = 1e-3,
                      max_periods: int = 400, seed: int = 0) -> FdFloquetResult:
    """|mu|max of the linearized (A2 = 0) finite-difference system by power iteration."""
    if not (math.isfinite(omega_rad_s) and omega_rad_s > 0):
        raise ValueError(f"omega_rad_s must be finite and > 0, got {omega_rad_s!r}")
    if not (math.isfinite(amplitude_m) and amplitude_m >= 0):
        raise ValueError(f"amplitude_m must be finite and >= 0, got {amplitude_m!r}")
    if block < 1 or max_periods < 2 * block:
        raise ValueError(f"need block >= 1 and max_periods >= 2 block, got {block}, {max_periods}")
    sim = RiserSimulator(params.replace(a2=0.0), segments, initial_amplitude=0.0)
    rng = np.random.default_rng(seed)
    S = sim.segments
    # the state lives in the simulator (linear system: any scale); set and renormalize it there
    sim._w[1:S] = rng.standard_normal(S - 1)
    sim._v[1:S] = omega_rad_s * rng.standard_normal(S - 1)

    def norm():
        return math.sqrt(float(np.dot(sim._w, sim._w)) + float(np.dot(sim._v, sim._v)) / omega_rad_s**2)

    n0 = norm()
    sim._w /= n0
    sim._v /= n0
    period = 2.0 * math.pi / omega_rad_s
    om, a = float(omega_rad_s), float(amplitude_m)

    def heave(t):
        return a * np.sin(om * t)

    c = params.linear_damping_per_s
    min_periods = (int(math.ceil(math.log(1e4) / (0.5 * c * period))) if c > 0 else max_periods)
    logs = []
    estimates = []
    converged = False
    for k in range(max_periods):
        sim.advance(period, heave)
        g = norm()
        if not (math.isfinite(g) and g > 0):
            raise FloatingPointError(f"linearized FD system overflowed at period {k + 1}")
        logs.append(math.log(g))
        sim._w /= g
        sim._v /= g
        if (k + 1) % block == 0:
            estimates.append(math.exp(sum(logs[-block:]) / block))
            if (len(estimates) >= 2 and k + 1 >= min_periods
                    and abs(estimates[-1] / estimates[-2] - 1.0) <= rtol):
                converged = True
                break
    mu = estimates[-1]
    return FdFloquetResult(omega_rad_s=om, amplitude_m=a, segments=S, max_multiplier=float(mu),
                           periods=len(logs), converged=converged, stable=bool(mu <= 1.0))
