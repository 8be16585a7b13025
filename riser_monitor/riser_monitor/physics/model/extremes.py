"""Short-term extreme statistics of the set-down (the deepest heave trough) of a Gaussian sea.

The platform heave of a stationary sea state is a zero-mean Gaussian process (about its mean)
with the one-sided spectrum ``S(omega)`` [m^2 s/rad] and spectral moments
``m_n = int omega^n S d omega``.  The set-down is ``x = mean - h``; the riser buckles
statically once the set-down passes the critical set-down ``a_cr`` (paper eqs. 18-19), the
necessary condition of local dynamic buckling (paper section 6).  Asked here: how likely is a
trough deeper than ``a_cr`` within a horizon ``T`` (default 3 h, the offshore short-term
design convention, DNV-RP-C205 section 3.5.11)?

* Rice (1944): the mean rate of down-crossings of the level ``-x`` (up-crossings of ``x`` by
  the set-down) is ``nu(x) = nu_0 exp(-x^2 / (2 m0))``, ``nu_0 = sqrt(m2 / m0) / (2 pi)`` =
  ``1 / T_z``.  At high levels every trough beyond ``x`` comes with one such crossing, so
  ``nu(x)`` is the expected number of troughs beyond ``x`` per second, for any bandwidth
  (the Rayleigh law of narrow-band troughs, ``P(trough > x) = exp(-x^2 / 2 m0)`` per wave
  with ``T / T_z`` waves, is the same figure).
* Bandwidth correction (Vanmarcke 1975, single barrier): the crossings of a narrow-band
  process come in clusters (wave groups), and only the first crossing of a cluster starts a
  new excursion.  The envelope crosses ``r sigma`` at ``nu_A = sqrt(2 pi) q r nu(x)`` (Rice),
  so the first-passage rate is
  ``nu*(x) = nu(x) (1 - exp(-sqrt(2 pi) q r)) / (1 - exp(-r^2 / 2))``, ``r = x / sigma``,
  with the spectral bandwidth ``q = sqrt(1 - m1^2 / (m0 m2))`` (no empirical exponent: the
  simulations below agree better without Vanmarcke's ``q^1.2``, which halved the rate of
  these narrow heave spectra).  For a broad-band sea ``q r`` is large and ``nu* -> nu``.
* Deepest trough in ``T`` (Poisson first passages):
  ``P(max x > x_c within T) = 1 - Phi(r) exp(-nu*(x_c) T)`` (``Phi(r)``: the set-down starts
  below ``x_c``), its most probable value ``x_mpm = sigma sqrt(2 ln(nu_0 T))`` (narrow-band
  Rayleigh mode of the maximum of ``T / T_z`` troughs).
* Random-phase simulation (``simulate_deepest_trough``): realizations of the spectrum as
  periodic Gaussian processes (FFT synthesis with complex Gaussian coefficients, i.e.
  uniform random phases and Rayleigh amplitudes), vectorized over realizations; the check
  of the analytic figures, and the figure itself for broad-band or multi-modal seas.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.special import ndtr
from scipy.stats import beta as _beta

#: the offshore short-term design horizon (DNV-RP-C205: 3-hour sea states) [s]
DEFAULT_HORIZON_S = 3.0 * 3600.0


def spectral_moments(omega_rad_s, density_m2_s_rad, orders=(0, 1, 2, 4)) -> dict:
    """``m_n = int omega^n S(omega) d omega`` (trapezoid) for each order n [m^2 (rad/s)^n]."""
    om = np.asarray(omega_rad_s, dtype=float)
    s = np.asarray(density_m2_s_rad, dtype=float)
    return {n: float(np.trapezoid(om**n * s, om)) for n in orders}


@dataclass(frozen=True, kw_only=True)
class TroughExtremes:
    """Short-term statistics of the deepest set-down trough (NaN = unknown)."""

    horizon_s: float                   # [s] T
    critical_set_down_m: float         # [m] a_cr
    sigma_m: float                     # [m] sqrt(m0)
    zero_crossing_period_s: float      # [s] T_z = 2 pi sqrt(m0 / m2)
    bandwidth_q: float                 # [-] Vanmarcke q = sqrt(1 - m1^2 / (m0 m2))
    exceedances_per_hour: float        # [1/h] expected troughs deeper than a_cr (Rice rate)
    probability_in_horizon: float      # [-] P(deepest trough > a_cr within T)
    most_probable_max_trough_m: float  # [m] sigma sqrt(2 ln(T / T_z))
    method: str                        # "rice_vanmarcke" or "simulation"
    probability_lower: float = math.nan  # [-] 95 % interval of a simulated probability
    probability_upper: float = math.nan  # [-]
    realizations: int = 0              # [-] simulated realizations (0 = analytic)

    @property
    def minutes_between_exceedances(self) -> float:
        """Mean time between troughs beyond a_cr [min] (inf when none are expected)."""
        r = self.exceedances_per_hour
        return 60.0 / r if r > 0 else math.inf


def trough_extremes(m0: float, m1: float, m2: float, critical_set_down_m: float,
                    horizon_s: float = DEFAULT_HORIZON_S) -> TroughExtremes:
    """Rice rate, Vanmarcke first passage and most probable maximum (module docstring)."""
    if not (m0 > 0 and m2 > 0 and horizon_s > 0 and math.isfinite(critical_set_down_m)):
        nan = math.nan
        return TroughExtremes(horizon_s=horizon_s, critical_set_down_m=critical_set_down_m,
                              sigma_m=nan, zero_crossing_period_s=nan, bandwidth_q=nan,
                              exceedances_per_hour=nan, probability_in_horizon=nan,
                              most_probable_max_trough_m=nan, method="rice_vanmarcke")
    sigma = math.sqrt(m0)
    nu0 = math.sqrt(m2 / m0) / (2.0 * math.pi)
    q = math.sqrt(max(0.0, 1.0 - m1 * m1 / (m0 * m2)))
    r = critical_set_down_m / sigma
    nu = nu0 * math.exp(-0.5 * r * r)
    if r > 0:
        clustering = (1.0 - math.exp(-math.sqrt(2.0 * math.pi) * q * r)) / \
            (-math.expm1(-0.5 * r * r))
        nu_star = nu * min(1.0, clustering)
        p = 1.0 - float(ndtr(r)) * math.exp(-nu_star * horizon_s)
    else:
        p = 1.0
    n_waves = nu0 * horizon_s
    mpm = sigma * math.sqrt(2.0 * math.log(n_waves)) if n_waves > 1.0 else math.nan
    return TroughExtremes(horizon_s=horizon_s, critical_set_down_m=critical_set_down_m,
                          sigma_m=sigma, zero_crossing_period_s=1.0 / nu0, bandwidth_q=q,
                          exceedances_per_hour=3600.0 * nu, probability_in_horizon=p,
                          most_probable_max_trough_m=mpm, method="rice_vanmarcke")


def binomial_interval(successes: int, trials: int, confidence: float = 0.95) -> tuple:
    """Clopper-Pearson interval of a binomial probability (exact, conservative)."""
    alpha = 1.0 - confidence
    lo = 0.0 if successes == 0 else float(_beta.ppf(alpha / 2, successes, trials - successes + 1))
    hi = 1.0 if successes == trials else float(_beta.ppf(1 - alpha / 2, successes + 1,
                                                         trials - successes))
    return lo, hi


def simulate_deepest_trough(omega_rad_s, density_m2_s_rad, horizon_s: float, *,
                            realizations: int = 1000, dt_s: float = 0.5, seed: int = 0,
                            chunk: int = 100) -> np.ndarray:
    """Deepest set-down ``max(-h)`` [m] of each of ``realizations`` Gaussian records of ``T``.

    Each record is the periodic Gaussian process of period ``T`` with the one-sided spectrum
    interpolated onto the FFT grid ``omega_k = 2 pi k / T``: ``h(t_j) = sum_k A_k cos(omega_k
    t_j + phi_k)`` with ``E[A_k^2] = 2 S_k d omega``, i.e. FFT coefficients ``(n / 2) sqrt(S_k
    d omega) (g1 + i g2)`` with standard normal ``g`` (a uniform random phase and a Rayleigh
    amplitude per component), inverse real FFT in single precision.  Sampled at ``dt_s``
    (rounded so that a power of two of samples spans ``T``); the deepest sample is refined by a
    parabola through its neighbours.  Seeded per chunk (``[seed, chunk index]``), so the
    numbers do not depend on how the work is split.
    """
    from scipy import fft as _fft

    om = np.asarray(omega_rad_s, dtype=float)
    s = np.asarray(density_m2_s_rad, dtype=float)
    n = int(2 ** math.ceil(math.log2(horizon_s / dt_s)))
    k = np.arange(n // 2 + 1)
    omk = 2.0 * math.pi * k / horizon_s
    sk = np.interp(omk, om, s, left=0.0, right=0.0)
    sk[0] = 0.0
    d_om = 2.0 * math.pi / horizon_s
    live = np.nonzero(sk > 0.0)[0]
    kmax = int(live[-1]) + 1 if live.size else 1
    scale = (0.5 * n * np.sqrt(sk[:kmax] * d_om)).astype(np.float32)
    out = np.empty(realizations)
    rows = np.arange(chunk)
    for i0 in range(0, realizations, chunk):
        m = min(chunk, realizations - i0)
        rng = np.random.default_rng([seed, i0 // chunk])
        g = np.zeros((m, k.size), dtype=np.complex64)
        g.real[:, :kmax] = rng.standard_normal((m, kmax), dtype=np.float32) * scale
        g.imag[:, :kmax] = rng.standard_normal((m, kmax), dtype=np.float32) * scale
        x = -_fft.irfft(g, n=n, axis=1)               # set-down of each record
        j = np.argmax(x, axis=1)
        r = rows[:m]
        y0, y1, y2 = x[r, j - 1], x[r, j], x[r, (j + 1) % n]
        den = y0 - 2.0 * y1 + y2
        with np.errstate(divide="ignore", invalid="ignore"):
            peak = np.where(den < 0, y1 - 0.125 * (y0 - y2) ** 2 / den, y1)
        out[i0:i0 + m] = peak
    return out


def simulated_extremes(omega_rad_s, density_m2_s_rad, critical_set_down_m: float,
                       horizon_s: float = DEFAULT_HORIZON_S, *, realizations: int = 1000,
                       seed: int = 0, dt_s: float = 0.5,
                       confidence: float = 0.95) -> TroughExtremes:
    """The figures of ``trough_extremes`` with P counted over simulated realizations."""
    mom = spectral_moments(omega_rad_s, density_m2_s_rad)
    ana = trough_extremes(mom[0], mom[1], mom[2], critical_set_down_m, horizon_s)
    deepest = simulate_deepest_trough(omega_rad_s, density_m2_s_rad, horizon_s,
                                      realizations=realizations, seed=seed, dt_s=dt_s)
    hits = int(np.count_nonzero(deepest > critical_set_down_m))
    lo, hi = binomial_interval(hits, realizations, confidence)
    return TroughExtremes(horizon_s=horizon_s, critical_set_down_m=critical_set_down_m,
                          sigma_m=ana.sigma_m, zero_crossing_period_s=ana.zero_crossing_period_s,
                          bandwidth_q=ana.bandwidth_q,
                          exceedances_per_hour=ana.exceedances_per_hour,
                          probability_in_horizon=hits / realizations,
                          most_probable_max_trough_m=ana.most_probable_max_trough_m,
                          method="simulation", probability_lower=lo, probability_upper=hi,
                          realizations=realizations)
