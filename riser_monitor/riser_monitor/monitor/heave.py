"""Sliding-window estimation of platform heave: the numerics behind ``heave_estimator``.

The monitor looks the riser up in maps over the harmonic-heave plane (Omega, a) of the
paper (section 3.3: 0.1 <= Omega <= 2.2 rad/s, 0 <= a <= 5 m, heave h(t) = a sin(Omega t),
positive UP).  This module turns a stream of raw heave samples ``(t_s, h_m)`` into

* the dominant harmonic ``h(t) ~ mean + b t + a sin(Omega t + phase)``: coarse frequency from
  the peak of a zero-padded, Hann-windowed FFT of the detrended record resampled at its
  median spacing (parabolic sub-bin refinement), then a bounded scalar search of the
  least-squares sine-fit residual over frequency ON THE RAW, possibly uneven samples (gaps and
  a changed sample rate need no resampling there); amplitude, phase and mean from that linear
  fit.  The linear trend ``b t`` (a slow drift of the sensor, the tide, a draft change) is
  part of the fit, as oceanographers detrend a record before its analysis: a 0.5 m sine on
  a +0.01 m/s drift was a "narrow-band sea, H_s 1.44 m" judged at a = 0.72 m until
  2026-12-24 (R^2 0.3 of a sine fit about a constant);
* the irregular-sea figures: significant amplitude ``2 std(h)`` (= H_s / 2, time-weighted,
  about the record's linear trend) and the peak frequency of the band-smoothed periodogram
  (parabolic refinement);
* data-quality figures (sample count, rejections, median rate, longest gap, quality).

Sample screening (``HeaveWindow.push``) lives in :mod:`.screening`; every rejection is counted
by reason there.

Rejected samples never enter any fit, so they cannot bias the estimate; gaps only reduce
coverage and the quality figure.  Everything is deterministic (no clocks, no randomness).
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import minimize_scalar

from ..settings import setting, validate_fields
from .records import HeaveEstimate  # noqa: F401  (the record lives in records.py)
from .screening import REJECT_REASONS, SampleScreen  # noqa: F401  (re-exported)

#: 3 periods of the lowest frequency of interest (paper Fig. 2: 0.1 rad/s -> 62.8 s) is
#: 188.5 s; 200 s keeps >= 3 periods there and a Lomb-Scargle resolution 2 pi / T of
#: 0.031 rad/s, well inside the refinement bracket.
DEFAULT_WINDOW_S = 200.0

#: a record whose scatter about its trend line is below this is flat [m] (no sensor resolves a
#: micrometre; a detrended straight line leaves ~1e-16 of rounding, which "fitted" a sine)
FLAT_STD_M = 1e-6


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
    max_heave_rate_m_s: float = setting(15.0, unit="m/s", minimum=0.0, exclusive_minimum=True,
                                        description="fastest physical heave (5 m at 2.2 rad/s: 11 m/s)")
    max_heave_accel_m_s2: float = setting(30.0, unit="m/s^2", minimum=0.0, exclusive_minimum=True,
                                          description="largest physical heave acceleration (5 m at "
                                          "2.2 rad/s: 24 m/s^2)")
    heave_noise_m: float = setting(0.25, unit="m", minimum=0.0, exclusive_minimum=True,
                                   description="sensor noise allowed on top of the rate and "
                                   "acceleration bounds")
    hampel_window: int = setting(32, unit="-", integer=True, minimum=1,
                                 description="accepted samples of the local (Hampel) spike scale")
    hampel_threshold: float = setting(6.0, unit="-", minimum=0.0, exclusive_minimum=True,
                                      description="local robust z-score above which a sample is "
                                      "a spike")
    max_stamp_jump_s: float = setting(5.0, unit="s", minimum=0.0, exclusive_minimum=True,
                                      description="stamps further ahead are held until confirmed")
    clock_jump_samples: int = setting(5, unit="-", integer=True, minimum=1,
                                      description="consistent samples that confirm a clock jump")
    restart_gap_s: float = setting(20.0, unit="s", minimum=0.0, exclusive_minimum=True,
                                   description="an outage longer than this restarts the window")
    stuck_after_s: float = setting(20.0, unit="s", minimum=0.0, exclusive_minimum=True,
                                   description="heave repeating one value exactly for longer "
                                   "is a frozen sensor: rejected (stuck) until it changes")
    max_input_rate_hz: float = setting(25.0, unit="Hz", minimum=0.0, exclusive_minimum=True,
                                       description="faster heave is thinned to this rate before "
                                       "screening (first sample per bin: no added latency)")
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
    """Linear least squares of h ~ c0 + c1 sin(omega t) + c2 cos(omega t) + c3 t.

    ``t`` relative to a point of the record (the estimator passes t - t_newest, so ``c0`` is
    the trend line's level at the newest sample and ``c3`` its slope [m/s]).  Solved through
    the 4 x 4 normal equations (the fit runs ~20 times per estimate; ~5x faster than
    ``lstsq`` on the design matrix); ``lstsq`` takes over when they are ill-conditioned (less
    than about a period in the record).  Returns ``(coefficients, residual sum of squares)``,
    the residual summed explicitly (no cancellation).
    """
    x = omega * t
    sn, cs = np.sin(x), np.cos(x)
    scale = float(np.abs(t).max()) if t.size else 0.0
    u = t / scale if scale > 0 else t              # the trend column of order 1 (conditioning)
    ss, sc = float(sn @ sn), float(sn @ cs)
    s1, c1 = float(sn.sum()), float(cs.sum())
    u1, uu, us, uc = float(u.sum()), float(u @ u), float(u @ sn), float(u @ cs)
    gram = np.array([[float(t.size), s1, c1, u1], [s1, ss, sc, us],
                     [c1, sc, float(t.size) - ss, uc], [u1, us, uc, uu]])
    rhs = np.array([float(h.sum()), float(sn @ h), float(cs @ h), float(u @ h)])
    if np.linalg.cond(gram) < 1e8:
        coef = np.linalg.solve(gram, rhs)
    else:
        coef, *_ = np.linalg.lstsq(np.column_stack((np.ones_like(t), sn, cs, u)), h,
                                   rcond=None)
    r = h - coef[0] - coef[1] * sn - coef[2] * cs - coef[3] * u
    if scale > 0:
        coef[3] /= scale
    return coef, float(r @ r)


def _trend(t: np.ndarray, h: np.ndarray, w: np.ndarray) -> tuple[float, float]:
    """(level at t = 0, slope) of the weighted least-squares line through ``(t, h)``."""
    tm, hm = float(w @ t), float(w @ h)
    var_t = float(w @ (t - tm) ** 2)
    slope = float(w @ ((t - tm) * (h - hm))) / var_t if var_t > 0 else 0.0
    return hm - slope * tm, slope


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
    level0, slope = _trend(tr, h, w)                 # the record's linear trend (detrending)
    line = level0 + slope * tr
    std_w = float(math.sqrt(max(w @ (h - line) ** 2, 0.0)))

    # coarse spectrum: zero-padded, Hann-windowed FFT of the record linearly resampled at
    # the median spacing (interpolation bridges gaps here only; the fit below uses raw samples)
    nyquist = math.pi * rate
    om_hi = min(cfg.max_frequency_rad_s, 0.95 * nyquist)
    n_u = max(int(round(span / median_dt)) + 1, 8)
    tu = np.linspace(tr[0], 0.0, n_u)
    du = span / (n_u - 1) if n_u > 1 else median_dt
    hu = np.interp(tu, tr, h) - (level0 + slope * tu)
    nfft = 1 << int(math.ceil(math.log2(cfg.oversampling * n_u)))
    spec = np.abs(np.fft.rfft(hu * np.hanning(n_u), nfft)) ** 2
    omegas = 2.0 * math.pi * np.fft.rfftfreq(nfft, du)
    d_om = float(omegas[1])
    band = (omegas >= max(cfg.min_frequency_rad_s, d_om)) & (omegas <= om_hi)
    # a record that is its trend line (a pure drift) leaves only rounding: flat
    if band.sum() < 3 or std_w <= FLAT_STD_M:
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
    # R^2 of the sine among what the trend line leaves (the record detrended)
    tss = float(((h - line) ** 2).sum())
    r2 = float(np.clip(1.0 - rss / tss, 0.0, 1.0)) if tss > 0 else 0.0
    # the mean: the fitted trend's level averaged over the window (time-weighted), i.e. the
    # window's mean level as before the trend term; it sets the offset the model is driven by
    mean = float(coef[0] + coef[3] * float(w @ tr))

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
    if nyquist < cfg.max_frequency_rad_s:
        # heave above the Nyquist frequency folds onto a false lower one (1.6 rad/s sampled
        # at 0.2 Hz reads 0.34 rad/s, judged confidently as a static-buckling margin)
        reasons.append(f"sample rate {rate:.2f} Hz too low: its Nyquist frequency "
                       f"{nyquist:.2f} rad/s is below the heave band's {cfg.max_frequency_rad_s:.2f}"
                       f" rad/s (max_frequency_rad_s), heave above it would alias")
    if quality < cfg.min_quality:
        reasons.append(f"quality {quality:.2f} < {cfg.min_quality:.2f}")
    return HeaveEstimate(
        stamp_s=stamp, amplitude_m=amp, frequency_rad_s=omega, period_s=2.0 * math.pi / omega,
        mean_m=mean, phase_rad=phase, significant_amplitude_m=2.0 * std_w,
        peak_frequency_rad_s=peak, window_s=cfg.window_s, sample_count=n,
        rejected_count=rejected_count, rejected_total=rejected_total, sample_rate_hz=rate,
        gap_s=longest_gap, coverage=coverage, harmonic_fraction=r2, quality=quality,
        valid=not reasons, reason="; ".join(reasons))


@dataclass
class HeaveWindow(SampleScreen):
    """Screened sliding window of heave samples (the stateful part of the estimator).

    ``push(t_s, h_m)`` screens one raw sample (:class:`.screening.SampleScreen`) and returns
    the samples that became accepted by it (usually ``[(t, h)]``, ``[]`` when rejected or held
    as a spike suspect, several when a run of suspects turned out to be a change of sea state).
    ``estimate()`` fits the current window.
    """

    config: HeaveEstimatorConfig = field(default_factory=HeaveEstimatorConfig)

    def estimate(self, now_s: float | None = None) -> HeaveEstimate:
        """Fit the window. With ``now_s`` (a clock ahead of the newest sample) the window
        is first slid to end at ``now_s``, so a sensor that stops drains the window."""
        newest = self.newest_accepted_s
        if now_s is not None and math.isfinite(now_s):
            self._trim(max(now_s, self._newest_t))
        t, h = self.samples()
        est = estimate_window(t, h, self.config, rejected_count=len(self._rejected),
                              rejected_total=self.rejected_total)
        return self.annotate(est, now_s, newest)

    def annotate(self, est: HeaveEstimate, now_s: float | None, newest_s: float) -> HeaveEstimate:
        """The estimate with the screening's figures: age, rejections by reason, stamp faults
        and the latest discontinuity in the reason.  The age runs from the newest ACCEPTED
        sample to ``now_s``, or without it to the newest in-order stamp (samples rejected at
        later stamps, e.g. a frozen sensor's, are data time passing without heave)."""
        age = 0.0
        if now_s is None and math.isfinite(self._newest_t):
            now_s = self._newest_t
        if now_s is not None and math.isfinite(now_s) and math.isfinite(newest_s):
            age = max(0.0, now_s - newest_s)
        notes = [est.reason] if est.reason else []
        sensor = self.sensor_note()
        if sensor:
            notes.append("sensor: " + sensor)
        stamp = self.stamp_note()
        if stamp:
            notes.append("stamps: " + stamp)
        if self.discontinuities and est.sample_count and \
                est.stamp_s - self.discontinuities[-1][0] < self.config.window_s and not est.valid:
            t_d, why = self.discontinuities[-1]
            notes.append(f"{why} at {t_d:.1f} s: re-estimating")
        return dataclasses.replace(est, age_s=age, rejected_by_reason=self.rejected_counts(),
                                   epoch=self.epoch, reason="; ".join(notes))
