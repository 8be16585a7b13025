"""Monte-Carlo response of the riser to random heave (issue 11): R random-phase realizations of a
heave spectrum run through the nonlinear simulator (``fdm.RiserSimulator``, eq. 1) over a horizon T.

Heave realization (random-phase model, DNV-RP-C205 section 3.3): on the frequency grid
omega_k = k d_omega, d_omega = 2 pi / T, k = 1..K (K: the spectrum's cut-off),

    h(t) = sum_k A_k cos(omega_k t + phi_k),   A_k = sqrt(2 integral_{bin k} S_hh d_omega),

phi_k independent uniform on [0, 2 pi) drawn from ``numpy.random.SeedSequence((seed, cell,
realization))``: realization i of cell c gets the same heave on any worker, in any order.  The
bin integral (not S at the bin centre) keeps m0 exact even for a spectrum narrower than
d_omega (the harmonic limit: one bin, h = a cos(Omega t + phi), a = sqrt(2 m0) = H_s / (2 sqrt 2)).
The sum is evaluated by one inverse real FFT on the simulator's own time grid (t_n = n T / N,
N steps of the Verlet scheme), so the heave is exact at every step and the realization
does not repeat within T.  Heave positive UP (T_d = k h for the inextensible model).

Per realization the run is cut into zero-up-crossing waves (a wave: from one up-crossing of
h through 0 to the next; the first and last partial waves count too).  For every wave the
simulator's running maxima are read and restarted, which gives

* max |sigma_b| (eq. 21) over the riser and T, and where; max |w| and where;
* time with (dw/dz)^2 > 0.2 (the model's validity limit, section 4.1): the summed duration of
  the waves in which the limit was exceeded (resolution: one wave, an upper bound);
* troughs beyond a_cr: waves whose trough depth exceeds the static buckling set-down a_cr
  (the frozen operator with T_0 - k a has a negative eigenvalue: 3.214 m for the Table 1
  riser; the quantity of issue 10's extreme statistics);
* local-buckling events: waves that meet the regime classifier's local-buckling criterion
  (``classify.classify_regime``, paper sections 4.3 and 6) applied to that wave as one cycle
  of harmonic heave with the wave's trough depth a and period: (a) compression at the sea bed,
  T_0(L) - k a |g(L, omega)| < 0; (b) statically unstable at set-down (a > a_cr(omega), the
  same frozen operator as ``classify.buckling_check``); (c) at least ``work_share_min`` (0.5) of
  the work of the tension fluctuation during the wave, integral of (1/2) dT_d/dt (w_z)^2 dt,
  done in the zone compressive at set-down; and the response not decayed (max |w| in the wave
  >= ``decay_tol_m``).  Thresholds are ``classify.RegimeCriteria``, the classifier's own.

The ensemble is reduced to probabilities with 95 % intervals (Wilson score and Clopper-Pearson
exact) and quantiles (50, 90, 99 %) of the max stress and max deflection with percentile
bootstrap intervals (resamples seeded from the cell's seed, so they too are reproducible).
A 99 % quantile of R < 100 realizations is an interpolation between the largest values: its
interval says how little it rests on.

Initial condition: eq. (20) with ``initial_amplitude`` eta = w(L/2)/L (default 1e-5, 2 cm,
the monitor's simulator seed); the straight riser without any seed never leaves w = 0.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np
from scipy.optimize import brentq
from scipy.stats import beta as beta_dist, norm

from .classify import RegimeCriteria, lowest_eigenvalue_per_s2
from .fdm import VALIDITY_SLOPE_SQUARED, RiserSimulator, discretization_for
from ..model.params import RiserParams
from ..model.spectra import jonswap_spectrum
from ..model.tension import tension_model_for

#: Default seed of eq. (20) for ensembles: eta = 1e-5 (w(L/2) = 2 cm), the monitor's simulator seed.
DEFAULT_ENSEMBLE_INITIAL_AMPLITUDE = 1.0e-5
QUANTILES = (0.5, 0.9, 0.99)
CONFIDENCE = 0.95


# ---------------------------------------------------------------------------------------
# heave spectra
# ---------------------------------------------------------------------------------------
def _check_positive(name, v):
    if isinstance(v, bool) or not isinstance(v, (int, float, np.floating)) or not math.isfinite(v) or v <= 0:
        raise ValueError(f"{name} must be a finite number > 0, got {v!r}")


@dataclass(frozen=True, kw_only=True)
class JonswapHeaveSpectrum:
    """Parametric heave spectrum: JONSWAP shape (``spectra.jonswap_spectrum``) with m0 = H_s^2 / 16.

    H_s and T_p are those of the heave (not of the waves: no RAO is applied here).
    """

    hs_m: float                 # [m] significant heave height 4 sqrt(m0)
    tp_s: float                 # [s] peak period
    gamma: float = 3.3          # [-] peak enhancement factor
    cutoff_factor: float = 8.0  # [-] no energy above cutoff_factor * omega_p (JONSWAP normalization range)

    family = "jonswap"

    def __post_init__(self):
        for name in ("hs_m", "tp_s", "gamma", "cutoff_factor"):
            _check_positive(name, getattr(self, name))
        if self.gamma < 1.0:
            raise ValueError(f"gamma must be >= 1, got {self.gamma!r}")

    @property
    def peak_frequency_rad_s(self) -> float:
        return 2.0 * math.pi / self.tp_s

    @property
    def cutoff_rad_s(self) -> float:
        return self.cutoff_factor * self.peak_frequency_rad_s

    def density(self, omega_rad_s) -> np.ndarray:
        """S_hh(omega) [m^2 s/rad], zero above the cut-off."""
        om = np.asarray(omega_rad_s, dtype=float)
        s = jonswap_spectrum(om, self.hs_m, self.tp_s, self.gamma)
        return np.where((om > 0) & (om <= self.cutoff_rad_s), s, 0.0)

    def bin_variance(self, edges_rad_s: np.ndarray) -> np.ndarray:
        """integral of S over each [edges[i], edges[i+1]] [m^2] (trapezoid on 8 sub-points per bin)."""
        e = np.asarray(edges_rad_s, dtype=float)
        sub = 8
        fine = (e[:-1, None] + (e[1:] - e[:-1])[:, None] * np.linspace(0.0, 1.0, sub + 1)[None, :])
        s = self.density(fine)
        return np.trapezoid(s, fine, axis=1)

    def describe(self) -> dict:
        return {"spectrum_family": self.family, "hs_m": float(self.hs_m), "tp_s": float(self.tp_s),
                "gamma": float(self.gamma), "cutoff_factor": float(self.cutoff_factor)}


@dataclass(frozen=True, kw_only=True)
class TabulatedHeaveSpectrum:
    """Measured (tabulated) heave spectrum, linear between the table points, zero outside."""

    frequency_rad_s: tuple      # [rad/s] strictly ascending, >= 0
    density_m2_s_rad: tuple     # [m^2 s/rad] >= 0, same length

    family = "tabulated"

    def __post_init__(self):
        f = np.asarray(self.frequency_rad_s, dtype=float)
        s = np.asarray(self.density_m2_s_rad, dtype=float)
        if f.ndim != 1 or f.size < 2 or not np.all(np.isfinite(f)) or np.any(np.diff(f) <= 0) or f[0] < 0:
            raise ValueError("frequency_rad_s must be >= 0, finite, strictly ascending, at least 2 points")
        if s.shape != f.shape or not np.all(np.isfinite(s)) or np.any(s < 0) or not np.any(s > 0):
            raise ValueError("density_m2_s_rad must be finite, >= 0, not all zero, one value per frequency")
        object.__setattr__(self, "frequency_rad_s", tuple(float(x) for x in f))
        object.__setattr__(self, "density_m2_s_rad", tuple(float(x) for x in s))

    @property
    def cutoff_rad_s(self) -> float:
        return self.frequency_rad_s[-1]

    @property
    def m0_m2(self) -> float:
        return float(np.trapezoid(self.density_m2_s_rad, self.frequency_rad_s))

    @property
    def hs_m(self) -> float:
        return 4.0 * math.sqrt(self.m0_m2)

    @property
    def peak_frequency_rad_s(self) -> float:
        return self.frequency_rad_s[int(np.argmax(self.density_m2_s_rad))]

    @property
    def tp_s(self) -> float:
        return 2.0 * math.pi / self.peak_frequency_rad_s

    def density(self, omega_rad_s) -> np.ndarray:
        return np.interp(np.asarray(omega_rad_s, dtype=float), self.frequency_rad_s,
                         self.density_m2_s_rad, left=0.0, right=0.0)

    def _cumulative(self, x: np.ndarray) -> np.ndarray:
        """Exact integral of the piecewise-linear density from 0 to x [m^2]."""
        f = np.asarray(self.frequency_rad_s)
        s = np.asarray(self.density_m2_s_rad)
        c = np.concatenate([[0.0], np.cumsum(0.5 * (s[1:] + s[:-1]) * np.diff(f))])
        xc = np.clip(x, f[0], f[-1])
        i = np.clip(np.searchsorted(f, xc, side="right") - 1, 0, f.size - 2)
        dx = xc - f[i]
        slope = (s[i + 1] - s[i]) / (f[i + 1] - f[i])
        return c[i] + s[i] * dx + 0.5 * slope * dx**2

    def bin_variance(self, edges_rad_s: np.ndarray) -> np.ndarray:
        return np.diff(self._cumulative(np.asarray(edges_rad_s, dtype=float)))

    def describe(self) -> dict:
        return {"spectrum_family": self.family, "hs_m": self.hs_m, "tp_s": self.tp_s,
                "table_points": len(self.frequency_rad_s)}


def narrow_band_spectrum(omega_rad_s: float, amplitude_m: float,
                         half_width_rad_s: float = 1e-3) -> TabulatedHeaveSpectrum:
    """Triangle of half-width ``half_width_rad_s`` at Omega with m0 = a^2 / 2 (the harmonic limit)."""
    _check_positive("omega_rad_s", omega_rad_s)
    _check_positive("amplitude_m", amplitude_m)
    _check_positive("half_width_rad_s", half_width_rad_s)
    peak = 0.5 * amplitude_m**2 / half_width_rad_s
    return TabulatedHeaveSpectrum(
        frequency_rad_s=(omega_rad_s - half_width_rad_s, omega_rad_s, omega_rad_s + half_width_rad_s),
        density_m2_s_rad=(0.0, peak, 0.0))


def realization_seed(seed: int, cell: int, realization: int) -> np.random.SeedSequence:
    """The seed of realization ``realization`` of cell ``cell`` (independent of worker and order)."""
    for name, v in (("seed", seed), ("cell", cell), ("realization", realization)):
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < 0:
            raise ValueError(f"{name} must be an integer >= 0, got {v!r}")
    return np.random.SeedSequence((int(seed), int(cell), int(realization)))


def heave_coefficients(spectrum, horizon_s: float, seed_seq: np.random.SeedSequence):
    """(k, A_k, phi_k) of the random-phase sum on omega_k = 2 pi k / T (module docstring)."""
    _check_positive("horizon_s", horizon_s)
    d_om = 2.0 * math.pi / horizon_s
    kmax = max(1, int(math.ceil(spectrum.cutoff_rad_s / d_om)) + 1)
    k = np.arange(1, kmax + 1)
    edges = np.concatenate([[0.5 * d_om], (k + 0.5) * d_om])
    var = np.maximum(spectrum.bin_variance(edges), 0.0)
    amp = np.sqrt(2.0 * var)
    phase = np.random.default_rng(seed_seq).uniform(0.0, 2.0 * math.pi, k.size)
    return k, amp, phase


def synthesize_heave(k: np.ndarray, amp: np.ndarray, phase: np.ndarray, n_steps: int) -> np.ndarray:
    """h at t_n = n T / N, n = 0..N (inclusive; h(T) = h(0)), by one inverse real FFT [m]."""
    n = int(n_steps)
    if n < 2 * int(k[-1]) + 2:
        raise ValueError(f"{n} steps cannot carry frequency index {int(k[-1])} (need > 2 k_max)")
    spec = np.zeros(n // 2 + 1, dtype=complex)
    spec[k] = 0.5 * n * amp * np.exp(1j * phase)
    h = np.fft.irfft(spec, n)
    return np.concatenate([h, h[:1]])


# ---------------------------------------------------------------------------------------
# the classifier's local-buckling criterion, per wave
# ---------------------------------------------------------------------------------------
class WaveBucklingCriterion:
    """Criteria (a) and (b) of ``classify`` for one wave of trough depth a and frequency omega.

    (b) the frozen operator with T_0 - k a |g(z, omega)| (``classify.buckling_check``'s set-down
    tension) loses definiteness for a > a_cr(omega); its lowest eigenvalue falls monotonically with
    a, so a_cr is found once by root finding.  Inextensible: g = 1, one a_cr.  Other tension models:
    a_cr on frequency nodes 0.02 rad/s apart (computed when first needed), linear in between.
    """

    OMEGA_STEP_RAD_S = 0.02

    def __init__(self, params: RiserParams, segments: int):
        self.params = params
        self.disc = discretization_for(params, segments)      # the simulator scheme's operator
        self.model = tension_model_for(params)
        self.uniform = self.params.tension_model == "inextensible"
        self._nodes: dict[int, float] = {}

    def shape(self, omega_rad_s: float) -> np.ndarray:
        """|g| at the half nodes (inf where omega is an axial resonance)."""
        if self.uniform:
            return np.ones_like(self.disc.z_half_m)
        try:
            return np.abs(np.asarray(self.model.harmonic_shape(self.disc.z_half_m, max(omega_rad_s, 1e-6)),
                                     dtype=float))
        except ValueError:
            return np.full_like(self.disc.z_half_m, np.inf)

    def _acr_exact(self, omega_rad_s: float) -> float:
        g = self.shape(omega_rad_s)
        if not np.all(np.isfinite(g)):
            return 0.0
        k = self.params.k_n_m
        t0 = self.disc.t0_half_n

        def lam(a):
            return lowest_eigenvalue_per_s2(self.disc, t0 - k * a * g)

        if lam(0.0) < 0.0:
            return 0.0
        hi = 1.0
        while lam(hi) >= 0.0:
            hi *= 2.0
            if hi > 1e4:
                return math.inf
        return float(brentq(lam, 0.0, hi, xtol=1e-6, rtol=1e-10))

    def critical_set_down_m(self, omega_rad_s: float) -> float:
        """a_cr(omega) [m]: trough depth beyond which the frozen riser is statically unstable."""
        if self.uniform:
            key = 0
            if key not in self._nodes:
                self._nodes[key] = self._acr_exact(0.0)
            return self._nodes[key]
        x = max(omega_rad_s, 0.0) / self.OMEGA_STEP_RAD_S
        i0 = int(math.floor(x))
        vals = []
        for i in (i0, i0 + 1):
            if i not in self._nodes:
                self._nodes[i] = self._acr_exact(i * self.OMEGA_STEP_RAD_S)
            vals.append(self._nodes[i])
        t = x - i0
        if not all(math.isfinite(v) for v in vals):
            return min(vals)
        return (1.0 - t) * vals[0] + t * vals[1]

    def set_down_compression_mask(self, omega_rad_s: float, trough_m: float) -> np.ndarray:
        """True at the half nodes where T_0 - k a |g| < 0 (the zone compressive at set-down)."""
        return self.disc.t0_half_n - self.params.k_n_m * trough_m * self.shape(omega_rad_s) < 0.0

    def bed_compression(self, omega_rad_s: float, trough_m: float) -> bool:
        """(a): T_0(L) - k a |g(L, omega)| < 0."""
        if self.uniform:
            gb = 1.0
        else:
            try:
                gb = abs(float(self.model.harmonic_shape(np.array([self.params.length_m]),
                                                          max(omega_rad_s, 1e-6))[0]))
            except ValueError:
                gb = math.inf
        return self.params.bottom_tension_n - self.params.k_n_m * trough_m * gb < 0.0


@lru_cache(maxsize=8)
def _criterion(params: RiserParams, segments: int) -> WaveBucklingCriterion:
    return WaveBucklingCriterion(params, segments)


@lru_cache(maxsize=4)
def _simulator(params: RiserParams, segments: int, initial_amplitude: float) -> RiserSimulator:
    return RiserSimulator(params, segments, initial_amplitude=initial_amplitude)


# ---------------------------------------------------------------------------------------
# one realization
# ---------------------------------------------------------------------------------------
@dataclass(frozen=True, kw_only=True)
class EnsembleSetup:
    """What an ensemble (one map cell) is: riser, heave spectrum, horizon, resolution, seeds."""

    params: RiserParams
    spectrum: object                    # JonswapHeaveSpectrum | TabulatedHeaveSpectrum
    horizon_s: float                    # [s] simulated time T per realization
    realizations: int                   # [-] R
    segments: int = 400                 # [-] finite-difference segments S
    seed: int = 0                       # [-] base seed of the map / ensemble
    cell: int = 0                       # [-] cell index (map cells get different phases)
    initial_amplitude: float = DEFAULT_ENSEMBLE_INITIAL_AMPLITUDE   # [-] eta of eq. (20)
    criteria: RegimeCriteria = field(default_factory=RegimeCriteria)

    def __post_init__(self):
        if not isinstance(self.params, RiserParams):
            raise ValueError(f"params must be RiserParams, got {type(self.params).__name__}")
        if not hasattr(self.spectrum, "bin_variance"):
            raise ValueError("spectrum must be a JonswapHeaveSpectrum or TabulatedHeaveSpectrum")
        _check_positive("horizon_s", self.horizon_s)
        for name in ("realizations", "segments"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < 1:
                raise ValueError(f"{name} must be an integer >= 1, got {v!r}")
        if self.segments < 4:
            raise ValueError(f"segments must be >= 4, got {self.segments!r}")
        for name in ("seed", "cell"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < 0:
                raise ValueError(f"{name} must be an integer >= 0, got {v!r}")
        if not (math.isfinite(self.initial_amplitude) and self.initial_amplitude >= 0):
            raise ValueError(f"initial_amplitude must be finite and >= 0, got {self.initial_amplitude!r}")


@dataclass(frozen=True, kw_only=True)
class RealizationResult:
    """Reductions of one realization over the horizon (SI units)."""

    realization: int                    # [-] index i
    max_bending_stress_pa: float        # [Pa] max |sigma_b| over riser and T (eq. 21)
    max_bending_stress_depth_m: float   # [m] z of it (down from the top)
    max_deflection_m: float             # [m] max |w| over riser and T
    max_deflection_depth_m: float       # [m]
    validity_exceeded_s: float          # [s] duration of the waves with (dw/dz)^2 > 0.2
    buckling_events: int                # [-] waves meeting the local-buckling criterion
    troughs_beyond_critical: int        # [-] waves with trough depth > a_cr (static, omega -> 0)
    deepest_trough_m: float             # [m] max over the waves of -min h
    waves: int                          # [-] zero-up-crossing waves (partial ends included)
    heave_std_m: float                  # [m] standard deviation of the realized heave (H_s / 4)
    simulated_s: float                  # [s]
    wall_s: float = field(default=0.0, compare=False)   # [s] compute time (not part of the result)

    @property
    def buckled(self) -> bool:
        return self.buckling_events > 0


def run_realization(setup: EnsembleSetup, realization: int) -> RealizationResult:
    """Simulate realization ``realization`` of ``setup`` and reduce it (module docstring)."""
    t_wall = time.perf_counter()
    if isinstance(realization, bool) or not isinstance(realization, (int, np.integer)) or realization < 0:
        raise ValueError(f"realization must be an integer >= 0, got {realization!r}")
    p = setup.params
    crit = setup.criteria
    k, amp, phase = heave_coefficients(setup.spectrum, setup.horizon_s,
                                       realization_seed(setup.seed, setup.cell, int(realization)))
    sim = _simulator(p, int(setup.segments), float(setup.initial_amplitude))
    sim.reset()
    T = float(setup.horizon_s)
    n, _ = sim.plan_steps(T)
    n = max(n, 2 * int(k[-1]) + 2)
    h = synthesize_heave(k, amp, phase, n)
    hmax = float(np.max(np.abs(h)))
    if hmax > sim.design_heave_m:
        n2, _ = sim.plan_steps(T, hmax)
        if n2 > n:
            n = n2
            h = synthesize_heave(k, amp, phase, n)
    dt = T / n
    wb = _criterion(p, int(setup.segments))
    dz = sim.disc.dz_m
    # zero-up-crossing waves: boundaries where h goes from < 0 to >= 0
    up = np.flatnonzero((h[:-1] < 0.0) & (h[1:] >= 0.0)) + 1
    bounds = np.unique(np.concatenate([[0], up, [n]]))
    peak_w = np.zeros(sim.disc.segments + 1)
    peak_s = np.zeros(sim.disc.segments + 1)
    over_s = 0.0
    events = beyond = 0
    deepest = 0.0
    fallback_omega = getattr(setup.spectrum, "peak_frequency_rad_s", 2.0 * math.pi / 10.0)
    acr_static = wb.critical_set_down_m(0.0)
    for i0, i1 in zip(bounds[:-1], bounds[1:]):
        m = int(i1 - i0)
        if m <= 0:
            continue
        sim.reset_peaks()
        sim.advance_recorded(m * dt, h[i0:i1 + 1], (), 0, 0, n_steps=m)
        pw = sim.peak_deflection_profile_m
        np.maximum(peak_w, pw, out=peak_w)
        np.maximum(peak_s, sim.peak_bending_stress_profile_pa, out=peak_s)
        if sim.peak_slope_squared > VALIDITY_SLOPE_SQUARED:
            over_s += m * dt
        trough = -float(np.min(h[i0:i1 + 1]))
        deepest = max(deepest, trough)
        if trough <= 0.0:
            continue
        if trough > acr_static:
            beyond += 1
        full_wave = i0 > 0 and i1 < n
        omega = 2.0 * math.pi / (m * dt) if full_wave else fallback_omega
        if trough <= wb.critical_set_down_m(omega) or not wb.bed_compression(omega, trough):
            continue
        work = sim.tension_work_profile_j_m * dz
        total = float(np.sum(work))
        zone = wb.set_down_compression_mask(omega, trough)
        share = float(np.sum(work[zone]) / total) if (total > 0 and np.any(zone)) else 0.0
        if share >= crit.work_share_min and float(np.max(pw)) >= crit.decay_tol_m:
            events += 1
    iw = int(np.argmax(peak_w))
    i_s = int(np.argmax(peak_s))
    z = sim.disc.z_m
    return RealizationResult(
        realization=int(realization), max_bending_stress_pa=float(peak_s[i_s]),
        max_bending_stress_depth_m=float(z[i_s]), max_deflection_m=float(peak_w[iw]),
        max_deflection_depth_m=float(z[iw]), validity_exceeded_s=float(over_s),
        buckling_events=int(events), troughs_beyond_critical=int(beyond), deepest_trough_m=float(deepest),
        waves=int(bounds.size - 1), heave_std_m=float(np.std(h[:-1])), simulated_s=T,
        wall_s=time.perf_counter() - t_wall)


# ---------------------------------------------------------------------------------------
# ensemble statistics
# ---------------------------------------------------------------------------------------
def wilson_interval(count: int, n: int, confidence: float = CONFIDENCE) -> tuple[float, float]:
    """Wilson score interval for a binomial proportion (Wilson 1927).  Its bounds are exactly
    0 for count = 0 and 1 for count = n (centre - half is 0 there only up to rounding)."""
    _binomial_args(count, n, confidence)
    z = float(norm.ppf(0.5 + 0.5 * confidence))
    p = count / n
    den = 1.0 + z * z / n
    centre = (p + z * z / (2 * n)) / den
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / den
    return (0.0 if count == 0 else max(0.0, centre - half),
            1.0 if count == n else min(1.0, centre + half))


def clopper_pearson_interval(count: int, n: int, confidence: float = CONFIDENCE) -> tuple[float, float]:
    """Exact (Clopper-Pearson 1934) interval: beta quantiles; coverage >= confidence for every p."""
    _binomial_args(count, n, confidence)
    alpha = 1.0 - confidence
    lo = 0.0 if count == 0 else float(beta_dist.ppf(alpha / 2, count, n - count + 1))
    hi = 1.0 if count == n else float(beta_dist.ppf(1 - alpha / 2, count + 1, n - count))
    return lo, hi


def _binomial_args(count, n, confidence):
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
        raise ValueError(f"n must be an integer >= 1, got {n!r}")
    if isinstance(count, bool) or not isinstance(count, (int, np.integer)) or not 0 <= count <= n:
        raise ValueError(f"count must be an integer in [0, n={n}], got {count!r}")
    if not 0.0 < confidence < 1.0:
        raise ValueError(f"confidence must be in (0, 1), got {confidence!r}")


@dataclass(frozen=True, kw_only=True)
class ProbabilityEstimate:
    """count / n with its 95 % intervals."""

    count: int                  # [-]
    n: int                      # [-]
    probability: float          # [-] count / n
    wilson_low: float           # [-]
    wilson_high: float          # [-]
    exact_low: float            # [-] Clopper-Pearson
    exact_high: float           # [-]

    @classmethod
    def of(cls, count: int, n: int, confidence: float = CONFIDENCE) -> "ProbabilityEstimate":
        wl, wh = wilson_interval(count, n, confidence)
        el, eh = clopper_pearson_interval(count, n, confidence)
        return cls(count=int(count), n=int(n), probability=count / n, wilson_low=wl, wilson_high=wh,
                   exact_low=el, exact_high=eh)


def bootstrap_quantile(values, q: float, rng: np.random.Generator, resamples: int = 2000,
                       confidence: float = CONFIDENCE) -> tuple[float, float, float]:
    """(estimate, low, high): np.quantile (linear) and its percentile-bootstrap interval."""
    x = np.asarray(values, dtype=float)
    if x.ndim != 1 or x.size < 1:
        raise ValueError("values must be a non-empty 1-D array")
    if not 0.0 <= q <= 1.0:
        raise ValueError(f"q must be in [0, 1], got {q!r}")
    est = float(np.quantile(x, q))
    idx = rng.integers(0, x.size, size=(int(resamples), x.size))
    boot = np.quantile(x[idx], q, axis=1)
    a = 0.5 * (1.0 - confidence)
    return est, float(np.quantile(boot, a)), float(np.quantile(boot, 1.0 - a))


@dataclass(frozen=True, kw_only=True)
class EnsembleSummary:
    """The ensemble of one cell reduced (probabilities within the horizon T)."""

    realizations: int                       # [-] R
    horizon_s: float                        # [s] T
    p_buckling: ProbabilityEstimate         # P(at least one local-buckling event within T)
    p_yield: ProbabilityEstimate            # P(max |sigma_b| > sigma_y within T)
    p_validity: ProbabilityEstimate         # P((dw/dz)^2 > 0.2 at some time within T)
    p_trough_beyond_critical: ProbabilityEstimate   # P(a trough deeper than a_cr within T)
    stress_quantiles_pa: dict               # q -> (estimate, low, high) [Pa] of max |sigma_b|
    deflection_quantiles_m: dict            # q -> (estimate, low, high) [m] of max |w|
    mean_buckling_events: float             # [-] per realization (horizon T)
    mean_troughs_beyond_critical: float     # [-] per realization
    max_stress_depth_median_m: float        # [m] median over realizations of the depth of max stress
    mean_validity_exceeded_s: float         # [s]
    max_bending_stress_pa: float            # [Pa] over the whole ensemble

    def as_dict(self) -> dict:
        out = {"realizations": self.realizations, "horizon_s": self.horizon_s,
               "mean_buckling_events": self.mean_buckling_events,
               "mean_troughs_beyond_critical": self.mean_troughs_beyond_critical,
               "max_stress_depth_median_m": self.max_stress_depth_median_m,
               "mean_validity_exceeded_s": self.mean_validity_exceeded_s,
               "max_bending_stress_pa": self.max_bending_stress_pa}
        for name in ("p_buckling", "p_yield", "p_validity", "p_trough_beyond_critical"):
            e = getattr(self, name)
            out[name] = {"count": e.count, "n": e.n, "probability": e.probability,
                         "wilson_95": [e.wilson_low, e.wilson_high], "exact_95": [e.exact_low, e.exact_high]}
        out["stress_quantiles_pa"] = {f"{q:g}": list(v) for q, v in self.stress_quantiles_pa.items()}
        out["deflection_quantiles_m"] = {f"{q:g}": list(v) for q, v in self.deflection_quantiles_m.items()}
        return out


def summarize(results, params: RiserParams, *, seed: int = 0, cell: int = 0,
              resamples: int = 2000) -> EnsembleSummary:
    """Reduce realizations (any order: sorted by index first) to an ``EnsembleSummary``."""
    rs = sorted(results, key=lambda r: r.realization)
    if not rs:
        raise ValueError("no realizations to summarize")
    if len({r.realization for r in rs}) != len(rs):
        raise ValueError("duplicate realization indices")
    n = len(rs)
    stress = np.array([r.max_bending_stress_pa for r in rs])
    defl = np.array([r.max_deflection_m for r in rs])
    # bootstrap seeded by the cell: spawn key 2**31 keeps it apart from every realization's phases
    rng = np.random.default_rng(np.random.SeedSequence((int(seed), int(cell), 2**31)))
    sq = {q: bootstrap_quantile(stress, q, rng, resamples) for q in QUANTILES}
    dq = {q: bootstrap_quantile(defl, q, rng, resamples) for q in QUANTILES}
    return EnsembleSummary(
        realizations=n, horizon_s=float(rs[0].simulated_s),
        p_buckling=ProbabilityEstimate.of(sum(r.buckled for r in rs), n),
        p_yield=ProbabilityEstimate.of(int(np.sum(stress > params.yield_stress_pa)), n),
        p_validity=ProbabilityEstimate.of(sum(r.validity_exceeded_s > 0 for r in rs), n),
        p_trough_beyond_critical=ProbabilityEstimate.of(sum(r.troughs_beyond_critical > 0 for r in rs), n),
        stress_quantiles_pa=sq, deflection_quantiles_m=dq,
        mean_buckling_events=float(np.mean([r.buckling_events for r in rs])),
        mean_troughs_beyond_critical=float(np.mean([r.troughs_beyond_critical for r in rs])),
        max_stress_depth_median_m=float(np.median([r.max_bending_stress_depth_m for r in rs])),
        mean_validity_exceeded_s=float(np.mean([r.validity_exceeded_s for r in rs])),
        max_bending_stress_pa=float(np.max(stress)))


def run_ensemble(setup: EnsembleSetup, progress=None) -> tuple[EnsembleSummary, list[RealizationResult]]:
    """All R realizations of ``setup`` in this process, in order, and their summary."""
    results = []
    for i in range(setup.realizations):
        results.append(run_realization(setup, i))
        if progress is not None:
            progress(i + 1, setup.realizations)
    return summarize(results, setup.params, seed=setup.seed, cell=setup.cell), results
