"""Sliding-window estimation of platform heave: the numerics behind ``heave_estimator``.

The monitor looks the riser up in maps over the harmonic-heave plane (Omega, a) of the
paper (section 3.3: 0.1 <= Omega <= 2.2 rad/s, 0 <= a <= 5 m, heave h(t) = a sin(Omega t),
positive UP).  This module turns a stream of raw heave samples ``(t_s, h_m)`` into

* the dominant harmonic ``h(t) ~ mean + a sin(Omega t + phase)``: coarse frequency from the
  peak of a zero-padded, Hann-windowed FFT of the record resampled at its median spacing
  (parabolic sub-bin refinement), then a bounded scalar search of the least-squares sine-fit
  residual over frequency ON THE RAW, possibly uneven samples (gaps and a changed sample
  rate need no resampling there); amplitude, phase and mean from that linear fit;
* the irregular-sea figures: significant amplitude ``2 std(h)`` (= H_s / 2, time-weighted)
  and the peak frequency of the band-smoothed periodogram (parabolic refinement);
* data-quality figures (sample count, rejections, median rate, longest gap, quality).

Sample screening (``HeaveWindow.push``), in this order, every rejection counted by reason:

1. non-finite time or heave (NaN/inf)                                -> ``nonfinite``
2. ``|h| > max_abs_heave_m`` (physically impossible heave)            -> ``out_of_range``
3. stamp not later than the newest stamp seen (duplicate/out-of-order) -> ``duplicate`` /
   ``out_of_order``
4. spike: ``|h - median| > spike_threshold * 1.4826 MAD`` over the accepted window
   (robust, Hampel-type) AND a leap there from the last accepted sample of more than half
   that deviation (a building sea state creeps out of the band, a spike leaps).  A *run* of at most ``max_spike_samples`` suspects followed by a
   normal sample is rejected; a longer run is a genuine change of sea state, and the
   suspects are accepted (late, in order).  A sine never trips the test (its largest
   deviation is 1.41 MAD); Gaussian seas trip it once in ~1e9 samples at the default 6.

Rejected samples never enter any fit, so they cannot bias the estimate; gaps only reduce
coverage and the quality figure.  Everything is deterministic (no clocks, no randomness).
"""
from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import minimize_scalar

from ..settings import setting, validate_fields
from .records import HeaveEstimate  # noqa: F401  (the record lives in records.py)

#: 3 periods of the lowest frequency of interest (paper Fig. 2: 0.1 rad/s -> 62.8 s) is
#: 188.5 s; 200 s keeps >= 3 periods there and a Lomb-Scargle resolution 2 pi / T of
#: 0.031 rad/s, well inside the refinement bracket.
DEFAULT_WINDOW_S = 200.0

REJECT_REASONS = ("nonfinite", "out_of_range", "duplicate", "out_of_order", "spike")


@dataclass(frozen=True, kw_only=True)
class HeaveEstimatorConfig:
    """Settings of the sliding-window heave estimator (SI units)."""

    window_s: float = setting(DEFAULT_WINDOW_S, unit="s", minimum=1.0, maximum=7200.0,
                              description="sliding window; at least min_periods periods of "
                              "the lowest frequency of interest (0.1 rad/s: 3 periods = 188 s)")
    min_frequency_rad_s: float = setting(0.05, unit="rad/s", minimum=0.0, exclusive_minimum=True,
                                         description="lowest heave frequency searched")
    max_frequency_rad_s: float = setting(3.0, unit="rad/s", minimum=0.0, exclusive_minimum=True,
                                         description="highest heave frequency searched "
                                         "(capped at Nyquist)")
    oversampling: float = setting(4.0, unit="-", minimum=0.0, exclusive_minimum=True, ros=False,
                                  description="FFT zero padding: grid spacing <= 2 pi / (T x this)")
    smoothing_bins: int = setting(3, unit="-", integer=True, minimum=1, ros=False,
                                  description="boxcar width, in unpadded FFT bins, of the "
                                  "peak-frequency spectrum")
    max_abs_heave_m: float = setting(50.0, unit="m", minimum=0.0, exclusive_minimum=True,
                                     description="samples with |h| above are rejected as impossible")
    spike_threshold: float = setting(6.0, unit="-", minimum=0.0, exclusive_minimum=True,
                                     description="robust z-score (median/MAD) above which a "
                                     "sample is a spike suspect")
    max_spike_samples: int = setting(3, unit="-", integer=True, minimum=1, maximum=100,
                                     description="longest run of suspects still rejected as a spike")
    min_spike_reference: int = setting(20, unit="-", integer=True, minimum=1, ros=False,
                                       description="accepted samples needed before spikes are tested")
    gap_min_s: float = setting(1.5, unit="s", minimum=0.0, exclusive_minimum=True,
                               description="a spacing above max(gap_min_s, gap_factor x median "
                               "dt) is a gap")
    gap_factor: float = setting(5.0, unit="-", minimum=0.0, exclusive_minimum=True, ros=False,
                                description="gap threshold in median sample spacings")
    min_samples: int = setting(16, unit="-", integer=True, minimum=4, ros=False,
                               description="fewer accepted samples: no estimate")
    min_coverage: float = setting(0.3, unit="-", minimum=0.0, maximum=1.0,
                                  description="data-covered share of the window needed for a "
                                  "valid estimate")
    full_coverage: float = setting(0.9, unit="-", minimum=0.0, maximum=1.0,
                                   description="coverage from which the quality is not reduced")
    min_periods: float = setting(2.0, unit="-", minimum=0.0,
                                 description="fitted periods in the data needed for a valid estimate")
    min_quality: float = setting(0.3, unit="-", minimum=0.0, maximum=1.0,
                                 description="quality below which the estimate is not valid")

    def __post_init__(self) -> None:
        validate_fields(self)
        if self.max_frequency_rad_s <= self.min_frequency_rad_s:
            raise ValueError("max_frequency_rad_s must exceed min_frequency_rad_s")


def invalid_estimate(stamp_s: float, window_s: float, rejected_total: int, reason: str,
                     sample_count: int = 0, rejected_count: int = 0) -> HeaveEstimate:
    """An estimate carrying no usable figures (every number NaN, valid False)."""
    nan = math.nan
    return HeaveEstimate(stamp_s=stamp_s, amplitude_m=nan, frequency_rad_s=nan, period_s=nan,
                         mean_m=nan, phase_rad=nan, significant_amplitude_m=nan,
                         peak_frequency_rad_s=nan, window_s=window_s, sample_count=sample_count,
                         rejected_count=rejected_count, rejected_total=rejected_total,
                         sample_rate_hz=nan, gap_s=nan, coverage=0.0, harmonic_fraction=0.0,
                         quality=0.0, valid=False, reason=reason)


def harmonic_share(amplitude_m: float, significant_amplitude_m: float) -> float:
    """Variance share of the fitted sine, 2 a^2 / H^2 with H = 2 std (a^2/2 of std^2), in [0, 1]."""
    if not (math.isfinite(amplitude_m) and math.isfinite(significant_amplitude_m)) \
            or significant_amplitude_m <= 0.0:
        return 0.0
    return float(min(1.0, 2.0 * amplitude_m**2 / significant_amplitude_m**2))


def sine_fit(t: np.ndarray, h: np.ndarray, omega: float):
    """Linear least squares of h ~ c0 + c1 sin(omega t) + c2 cos(omega t).

    Returns ``(coefficients, residual sum of squares)``.
    """
    x = omega * t
    design = np.column_stack((np.ones_like(t), np.sin(x), np.cos(x)))
    coef, *_ = np.linalg.lstsq(design, h, rcond=None)
    r = h - design @ coef
    return coef, float(r @ r)


def _parabolic_peak(y: np.ndarray, i: int) -> float:
    """Sub-bin offset of a peak at index i from a parabola through its neighbours."""
    if i <= 0 or i >= y.size - 1:
        return 0.0
    den = y[i - 1] - 2.0 * y[i] + y[i + 1]
    if den >= 0.0:
        return 0.0
    return float(np.clip(0.5 * (y[i - 1] - y[i + 1]) / den, -0.5, 0.5))


def estimate_window(t: np.ndarray, h: np.ndarray, cfg: HeaveEstimatorConfig,
                    rejected_count: int = 0, rejected_total: int = 0) -> HeaveEstimate:
    """Estimate heave figures from accepted, strictly increasing samples ``(t, h)``."""
    n = t.size
    stamp = float(t[-1]) if n else math.nan
    if n < cfg.min_samples:
        return invalid_estimate(stamp, cfg.window_s, rejected_total,
                                f"{n} samples in window, need {cfg.min_samples}",
                                sample_count=n, rejected_count=rejected_count)
    tr = t - t[-1]                       # relative time, newest sample at 0 (conditioning)
    dt = np.diff(tr)
    median_dt = float(np.median(dt))
    rate = 1.0 / median_dt
    gap_threshold = max(cfg.gap_min_s, cfg.gap_factor * median_dt)
    is_gap = dt > gap_threshold
    longest_gap = float(dt.max())
    span = float(tr[-1] - tr[0])
    covered = span - float(dt[is_gap].sum())
    coverage = float(np.clip(covered / cfg.window_s, 0.0, 1.0))

    # time weights for mean / std: each sample represents half the spacing to each neighbour,
    # gaps capped at the gap threshold so that a lone sample after a gap does not dominate
    dtc = np.minimum(dt, gap_threshold)
    w = np.zeros(n)
    w[:-1] += 0.5 * dtc
    w[1:] += 0.5 * dtc
    w /= w.sum()
    mean_w = float(w @ h)
    std_w = float(math.sqrt(max(w @ (h - mean_w) ** 2, 0.0)))

    # coarse spectrum: zero-padded, Hann-windowed FFT of the record linearly resampled at
    # the median spacing (interpolation bridges gaps here only; the fit below uses raw samples)
    nyquist = math.pi * rate
    om_hi = min(cfg.max_frequency_rad_s, 0.95 * nyquist)
    n_u = max(int(round(span / median_dt)) + 1, 8)
    tu = np.linspace(tr[0], 0.0, n_u)
    du = span / (n_u - 1) if n_u > 1 else median_dt
    hu = np.interp(tu, tr, h) - mean_w
    nfft = 1 << int(math.ceil(math.log2(cfg.oversampling * n_u)))
    spec = np.abs(np.fft.rfft(hu * np.hanning(n_u), nfft)) ** 2
    omegas = 2.0 * math.pi * np.fft.rfftfreq(nfft, du)
    d_om = float(omegas[1])
    band = (omegas >= max(cfg.min_frequency_rad_s, d_om)) & (omegas <= om_hi)
    if band.sum() < 3 or std_w <= 0.0:
        return invalid_estimate(stamp, cfg.window_s, rejected_total,
                                "flat record or sample rate too low for the frequency band",
                                sample_count=n, rejected_count=rejected_count)
    omegas, power = omegas[band], spec[band]
    k = int(np.argmax(power))
    om0 = float(omegas[k] + _parabolic_peak(power, k) * d_om)

    # refine: minimize the residual of the sine fit on the raw samples near the peak
    lo, hi = max(om0 - 2.0 * d_om, 0.5 * float(omegas[0])), min(om0 + 2.0 * d_om, om_hi)
    res = minimize_scalar(lambda om: sine_fit(tr, h, om)[1], bounds=(lo, hi), method="bounded",
                          options={"xatol": 1e-7 * om0})
    omega = float(res.x)
    coef, rss = sine_fit(tr, h, omega)
    amp = float(math.hypot(coef[1], coef[2]))
    phase = float(math.atan2(coef[2], coef[1]))
    tss = float(((h - h.mean()) ** 2).sum())
    r2 = float(np.clip(1.0 - rss / tss, 0.0, 1.0)) if tss > 0 else 0.0

    # peak frequency of the band-smoothed periodogram (Welch-like variance reduction)
    nb = max(1, int(round(cfg.smoothing_bins * cfg.oversampling))) | 1
    smooth = np.convolve(power, np.ones(nb) / nb, mode="same") if power.size >= nb else power
    ks = int(np.argmax(smooth))
    peak = float(omegas[ks] + _parabolic_peak(smooth, ks) * d_om)

    clean = n / (n + rejected_count)
    periods = span * omega / (2.0 * math.pi)
    # 1 = clean harmonic record filling the window; an irregular sea (R^2 ~ 0.1-0.3) scores
    # ~0.55-0.65, a window a third full ~0.37
    quality = float(np.clip(min(1.0, coverage / cfg.full_coverage) * clean * (0.5 + 0.5 * r2),
                            0.0, 1.0))
    reasons = []
    if coverage < cfg.min_coverage:
        reasons.append(f"coverage {coverage:.2f} < {cfg.min_coverage:.2f}")
    if periods < cfg.min_periods:
        reasons.append(f"{periods:.1f} periods in window < {cfg.min_periods:.1f}")
    if quality < cfg.min_quality:
        reasons.append(f"quality {quality:.2f} < {cfg.min_quality:.2f}")
    return HeaveEstimate(
        stamp_s=stamp, amplitude_m=amp, frequency_rad_s=omega, period_s=2.0 * math.pi / omega,
        mean_m=float(coef[0]), phase_rad=phase, significant_amplitude_m=2.0 * std_w,
        peak_frequency_rad_s=peak, window_s=cfg.window_s, sample_count=n,
        rejected_count=rejected_count, rejected_total=rejected_total, sample_rate_hz=rate,
        gap_s=longest_gap, coverage=coverage, harmonic_fraction=r2, quality=quality,
        valid=not reasons, reason="; ".join(reasons))


@dataclass
class HeaveWindow:
    """Screened sliding window of heave samples (the stateful part of the estimator).

    ``push(t_s, h_m)`` screens one raw sample and returns the samples that became
    accepted by it (usually ``[(t, h)]``, ``[]`` when rejected or held as a spike suspect,
    several when a run of suspects turned out to be a change of sea state).
    ``estimate()`` fits the current window.
    """

    config: HeaveEstimatorConfig = field(default_factory=HeaveEstimatorConfig)

    def __post_init__(self):
        self._t: deque = deque()
        self._h: deque = deque()
        self._rejected: deque = deque()          # stamps (or newest stamp) of rejected samples
        self._suspects: list = []
        self._newest_t = -math.inf               # newest stamp seen (accepted or suspect)
        self._robust = (math.nan, math.nan)      # (median, scale) cache
        self._robust_age = 1 << 30
        self.rejected_total = 0
        self.rejected_by_reason = dict.fromkeys(REJECT_REASONS, 0)

    # ---- screening -----------------------------------------------------------
    def _reject(self, reason: str, t_s: float) -> None:
        self.rejected_total += 1
        self.rejected_by_reason[reason] += 1
        # counted at the newest stamp of the stream, so the record stays in time order
        self._rejected.append(self._newest_t if math.isfinite(self._newest_t) else -math.inf)

    def _robust_band(self):
        """(median, 1.4826 MAD) of the accepted window, recomputed every 32 samples."""
        if self._robust_age >= 32:
            h = np.fromiter(self._h, float, len(self._h))
            med = float(np.median(h))
            mad = float(np.median(np.abs(h - med)))
            self._robust = (med, 1.4826 * mad)
            self._robust_age = 0
        return self._robust

    def _accept(self, t_s: float, h_m: float) -> None:
        self._t.append(t_s)
        self._h.append(h_m)
        self._robust_age += 1
        self._trim(t_s)

    def _trim(self, newest: float) -> None:
        start = newest - self.config.window_s
        while self._t and self._t[0] < start:
            self._t.popleft()
            self._h.popleft()
        while self._rejected and self._rejected[0] < start:
            self._rejected.popleft()

    def push(self, t_s: float, h_m: float) -> list:
        """Screen one raw sample; return the list of samples accepted by this call."""
        t_s, h_m = float(t_s), float(h_m)
        cfg = self.config
        if not (math.isfinite(t_s) and math.isfinite(h_m)):
            self._reject("nonfinite", t_s)
            return []
        if abs(h_m) > cfg.max_abs_heave_m:
            self._reject("out_of_range", t_s)
            return []
        if t_s <= self._newest_t:
            self._reject("duplicate" if t_s == self._newest_t else "out_of_order", t_s)
            return []
        self._newest_t = t_s
        suspect = False
        if len(self._h) >= cfg.min_spike_reference:
            med, scale = self._robust_band()
            scale = max(scale, 1e-6)
            dev = abs(h_m - med)
            # outside the robust band AND jumped there in one step from the last accepted
            # sample (a growing sea state creeps out of the band; a spike leaps)
            suspect = dev > cfg.spike_threshold * scale and abs(h_m - self._h[-1]) > 0.5 * dev
        if suspect:
            self._suspects.append((t_s, h_m))
            if len(self._suspects) <= cfg.max_spike_samples:
                return []
            # a long run is a real change of sea state: accept the run in order
            run, self._suspects = self._suspects, []
            for t, h in run:
                self._accept(t, h)
            self._robust_age = 1 << 30
            return run
        for t, _ in self._suspects:
            self._reject("spike", t)
        self._suspects = []
        self._accept(t_s, h_m)
        return [(t_s, h_m)]

    # ---- queries -------------------------------------------------------------
    @property
    def newest_stamp_s(self) -> float:
        return self._newest_t

    @property
    def sample_count(self) -> int:
        return len(self._t)

    def samples(self):
        """Accepted samples in the window as two arrays (t [s], h [m])."""
        return (np.fromiter(self._t, float, len(self._t)),
                np.fromiter(self._h, float, len(self._h)))

    def estimate(self, now_s: float | None = None) -> HeaveEstimate:
        """Fit the window. With ``now_s`` (a clock ahead of the newest sample) the window
        is first slid to end at ``now_s``, so a sensor that stops drains the window."""
        if now_s is not None and math.isfinite(now_s):
            self._trim(max(now_s, self._newest_t))
        t, h = self.samples()
        est = estimate_window(t, h, self.config, rejected_count=len(self._rejected),
                              rejected_total=self.rejected_total)
        return est
