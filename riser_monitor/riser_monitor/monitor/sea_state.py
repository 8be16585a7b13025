"""Sea-state estimation from the screened heave record, heave classification, verdict basis.

Oceanographic practice (DNV-RP-C205 section 3.5; IAHR list of sea-state parameters): a sea
state is judged on a standard record (``record_s``, default 1200 s = 20 min), long enough
that the estimate of H_s is within a few per cent, short enough that the sea is stationary.
Over the newest ``record_s`` of accepted samples (``monitor/heave.py`` screens them):

* the record is linearly resampled at its median spacing (bridging only spacings shorter
  than the gap threshold); the Welch estimate ``S(omega)`` [m^2 s/rad] averages Hann-windowed
  periodograms of segments of ``segment_s`` (default 200 s: resolution 2 pi / 200 = 0.031
  rad/s) overlapping by ``overlap`` (1/2); a segment that contains a gap is left out (the
  figures say how many segments were used); ``coverage`` is the data-covered share of the
  record; below 1/2 (an outage took most of it) the record RESTARTS after the newest gap,
  provisional as in the first minutes, once that stretch is ``min_record_s`` long (before
  that the estimate is invalid: "coverage .. < 0.50");
* ``m_n = sum omega^n S d omega`` over ``[min_frequency_rad_s, max_frequency_rad_s]``;
  ``H_s = 4 sqrt(m0)``; ``T_z = 2 pi sqrt(m0 / m2)``; ``T_p = 2 pi / omega_p`` with
  ``omega_p`` the peak of S refined by a parabola through ``ln S`` at the peak bin and its
  neighbours (a Gaussian peak is exact); spectral bandwidth ``q = sqrt(1 - m1^2/(m0 m2))``
  (Vanmarcke; ``nu = q / sqrt(1 - q^2)`` of Longuet-Higgins 1975); Goda's peakedness
  ``Q_p = 2 int omega S^2 d omega / m0^2``; the mean heave;
* confidence interval of H_s at ``confidence``: ``m0 dof / chi2_{dof}``, and ``H_s`` its square
  root, with ``dof = 2 m0^2 / var(m0_hat)`` of the Welch estimate itself: the band's m0 of a
  Welch average is the quadratic form ``sum_t G_t x_t^2`` of the record (Parseval; G the
  segments' squared windows), so a Gaussian record has ``var(m0_hat) = 2 sum_tau Gamma(tau)
  R(tau)^2`` (``m0_lag_weights``), R from the Welch spectrum with the window's lag window
  divided out, lags below a quarter segment; 95 % intervals cover 0.93-0.97 of Gaussian
  records (docs/sea-state.md).  The per-bin degrees of freedom of the spectrum are
  ``nu_w = 2 K / (1 + 2 sum_{j<K} (1 - j/K) rho_j^2)`` for K segments (Percival & Walden
  eq. 292b; Hann at 1/2 overlap: rho_1 = 0.167).

Classification (the choice of heave point, replacing a per-window variance rule):

* ``HARMONIC`` (a test rig, a single line: the paper's maps apply as they are): the trend
  window's sine fit (``HeaveEstimate.harmonic_fraction``, R^2 over ``window_s`` = 200 s)
  explained at least ``harmonic_min_share`` (0.9) of its variance at every valid update of the
  last ``harmonic_hold_s`` (30 s); or the record's strongest periodogram line (Hann main lobe,
  +-2 bins of 2 pi / T) carries at least ``harmonic_min_line_share`` (0.9) of the record's
  variance while that R^2 is at least ``harmonic_line_min_share`` (0.5): a sine whose
  amplitude ramps (the build-up scenario) stays one line although a constant-amplitude fit
  explains less.  A random sea's 200-s fit carries ~0.2-0.6 (0.83 the most seen in two hours
  of a gamma = 7 swell) and over 20 min its strongest line < 0.4; a rig sine ~0.98-1.  In the
  first minutes a short random record can look like one line, as it did before (the 50 %
  rule).  Or, third, a sine whose amplitude and frequency CHANGE (a rig's build-up, where the
  200-s fit and the record's line both fail): the local fit over the newest ``local_periods``
  (6) periods with linearly varying amplitude and phase (:func:`local_harmonic_fit`) keeps
  R^2 >= ``local_min_share`` (0.98) at every update of a whole ``harmonic_hold_s``: the class
  is HARMONIC, ``non_stationary``, and its heave point is the local fit's amplitude and
  frequency at the newest sample.  A ramped sine keeps > 0.99; Gaussian seas (JONSWAP
  gamma 1-7 through the RAO, 30 min each) never exceeded 0.97.
* else ``NARROW_BAND`` when ``q <= narrow_max_bandwidth`` (0.3) and the smoothed spectrum
  has one peak (no second local maximum above ``secondary_peak_ratio`` (0.3) of the main
  one, separated by a dip below half the smaller), else ``BROAD_BAND`` (broad or
  multi-modal: swell plus wind sea).

Verdict basis (what the random-sea verdict rests on, so it does not flicker with wave groups):
the first estimate over a full standard record becomes the REFERENCE; it is replaced only
when a newer full-record estimate disagrees beyond the confidence intervals (the two H_s
intervals do not overlap, or T_p differs by more than ``tp_change_fraction``), or when the
class changes between harmonic and random.  Before the first full record the newest estimate
is the basis, marked PROVISIONAL.  A sea state that changes mid-record is seen by the trend
window first: when the trend window's H_s interval does not overlap the record's, the
estimate says ``changing`` and the basis becomes the MORE SEVERE of the two, provisional.

Everything is on data time and deterministic.  Successive updates share work (SpectralCache:
each Welch segment's periodogram once, the record's line-share DFT slid) without changing the
figures (tests/test_sea_state_incremental.py; cost in docs/sea-state.md).
"""
from __future__ import annotations

import enum
import functools
import math
from dataclasses import dataclass, field, replace

import numpy as np
from scipy.fft import next_fast_len
from scipy.linalg.lapack import dgesv
from scipy.special import chdtri

from ..settings import setting, validate_fields
from ..physics.model.extremes import (DEFAULT_HORIZON_S, TroughExtremes, simulated_extremes,
                                      trough_extremes)

#: DNV-RP-C205 / common practice: a sea state is stationary over 20 min to 3 h; 20 min is the
#: standard wave-buoy record.
DEFAULT_RECORD_S = 1200.0


class HeaveClass(enum.IntEnum):
    """What the heave record is (riser_msgs/SeaState CLASS_* constants)."""

    UNKNOWN = 0
    HARMONIC = 1
    NARROW_BAND = 2
    BROAD_BAND = 3

    @property
    def label(self) -> str:
        return self.name.lower()


@dataclass(frozen=True, kw_only=True)
class SeaStateConfig:
    """Settings of the sea-state estimator (SI units); ROS parameters ``sea_state.*`` of the
    heave_estimator node (MonitorConfig.sea_state)."""

    record_s: float = setting(DEFAULT_RECORD_S, unit="s", minimum=0.0, exclusive_minimum=True,
                              description="standard record the verdict rests on")
    segment_s: float = setting(200.0, unit="s", minimum=0.0, exclusive_minimum=True,
                               description="Welch segment length (Hann)")
    overlap: float = setting(0.5, unit="-", minimum=0.0, maximum=0.9,
                             description="Welch segment overlap fraction")
    min_record_s: float = setting(60.0, unit="s", minimum=0.0, exclusive_minimum=True,
                                  description="shortest record estimated at all (provisional)")
    min_frequency_rad_s: float = setting(0.05, unit="rad/s", minimum=0.0, exclusive_minimum=True,
                                         description="band of the spectral moments: lower end")
    max_frequency_rad_s: float = setting(3.0, unit="rad/s", minimum=0.0, exclusive_minimum=True,
                                         description="band of the spectral moments: upper end")
    confidence: float = setting(0.95, unit="-", minimum=0.0, exclusive_minimum=True, maximum=0.999,
                                description="level of the H_s chi-square interval")
    gap_s: float = setting(1.5, unit="s", minimum=0.0, exclusive_minimum=True,
                           description="a sample spacing longer than this is a gap (Welch "
                           "segments holding one are left out)")
    harmonic_min_share: float = setting(0.9, unit="-", minimum=0.0, exclusive_minimum=True,
                                        maximum=0.999, description="trend-window sine-fit R^2 "
                                        "needed for HARMONIC at every update of the hold")
    harmonic_hold_s: float = setting(30.0, unit="s", minimum=0.0,
                                     description="hold of the harmonic tests")
    harmonic_min_line_share: float = setting(0.9, unit="-", minimum=0.0, exclusive_minimum=True,
                                             maximum=0.999, description="or: record variance "
                                             "share of its strongest line for HARMONIC ...")
    harmonic_line_min_share: float = setting(0.5, unit="-", minimum=0.0, exclusive_minimum=True,
                                             maximum=0.999, description="... while the trend "
                                             "R^2 is at least this")
    local_periods: float = setting(6.0, unit="-", minimum=2.0, maximum=50.0,
                                   description="periods of the local (ramp-following) sine fit")
    local_min_share: float = setting(0.98, unit="-", minimum=0.0, exclusive_minimum=True,
                                     maximum=0.999, description="or: local-fit R^2 over the hold "
                                     "for HARMONIC, non-stationary")
    narrow_max_bandwidth: float = setting(0.3, unit="-", minimum=0.0, exclusive_minimum=True,
                                          maximum=0.999, description="bandwidth q at most this: "
                                          "narrow-band")
    secondary_peak_ratio: float = setting(0.3, unit="-", minimum=0.0, exclusive_minimum=True,
                                          maximum=0.999, description="a second spectral peak "
                                          "above this share of the main one: multi-modal")
    tp_change_fraction: float = setting(0.15, unit="-", minimum=0.0, exclusive_minimum=True,
                                        description="relative T_p change that replaces the "
                                        "verdict basis")
    horizon_s: float = setting(DEFAULT_HORIZON_S, unit="s", minimum=0.0, exclusive_minimum=True,
                               description="T of the set-down extreme statistics")
    simulate_extremes: bool = setting(True, unit="", description="count P(trough > a_cr in T) "
                                      "by simulation for each new standard-record basis")
    realizations: int = setting(1000, unit="-", integer=True, minimum=100,
                                description="simulated records per basis")
    seed: int = setting(0, unit="-", integer=True, minimum=0,
                        description="seed of the extremes simulation")

    def __post_init__(self):
        validate_fields(self)
        for name in ("record_s", "segment_s", "min_record_s", "min_frequency_rad_s",
                     "max_frequency_rad_s", "gap_s", "horizon_s", "tp_change_fraction"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) \
                    or v <= 0:
                raise ValueError(f"{name} must be a finite number > 0, got {v!r}")
        if not 0.0 <= self.overlap <= 0.9:
            raise ValueError(f"overlap must lie in [0, 0.9], got {self.overlap!r}")
        if self.max_frequency_rad_s <= self.min_frequency_rad_s:
            raise ValueError("max_frequency_rad_s must exceed min_frequency_rad_s")
        if self.segment_s > self.record_s:
            raise ValueError(f"segment_s ({self.segment_s}) must not exceed record_s "
                             f"({self.record_s})")
        if self.min_record_s > self.record_s:
            raise ValueError("min_record_s must not exceed record_s")
        if not (math.isfinite(self.harmonic_hold_s) and self.harmonic_hold_s >= 0):
            raise ValueError(f"harmonic_hold_s must be a finite number >= 0, got "
                             f"{self.harmonic_hold_s!r}")
        for name in ("confidence", "harmonic_min_share", "harmonic_min_line_share",
                     "harmonic_line_min_share", "local_min_share",
                     "narrow_max_bandwidth", "secondary_peak_ratio"):
            v = getattr(self, name)
            if not 0.0 < v < 1.0:
                raise ValueError(f"{name} must lie in (0, 1), got {v!r}")
        if not (math.isfinite(self.local_periods) and 2.0 <= self.local_periods <= 50.0):
            raise ValueError(f"local_periods must lie in [2, 50], got {self.local_periods!r}")
        if not isinstance(self.realizations, int) or self.realizations < 100:
            raise ValueError(f"realizations must be an integer >= 100, got {self.realizations!r}")


@dataclass(frozen=True, kw_only=True)
class Spectrum:
    """A one-sided heave spectrum estimate over the band [rad/s, m^2 s/rad]."""

    omega_rad_s: np.ndarray = field(repr=False)
    density_m2_s_rad: np.ndarray = field(repr=False)
    segments: int                      # [-] Welch segments averaged
    segments_skipped: int              # [-] segments left out for a gap
    dof_per_bin: float                 # [-] nu_w
    #: c_tau of var(m0_hat) = 2 sum_tau c_tau R_W(tau)^2 over the lags tau = 0, dt, ... below a
    #: quarter segment (``m0_lag_weights``)
    m0_lag_weights: np.ndarray = field(repr=False)


@dataclass(frozen=True, kw_only=True)
class SeaState:
    """One sea-state estimate and the basis of the random-sea verdict (NaN = unknown).

    Mirrors riser_msgs/SeaState.
    """

    stamp_s: float                     # [s] newest sample used
    record_s: float                    # [s] span of the record used
    standard_record_s: float           # [s] configured standard record
    provisional: bool                  # record shorter than the standard record
    sample_count: int                  # [-] accepted samples in the record
    rejected_count: int                # [-] samples rejected in the record's time span
    coverage: float                    # [-] data-covered fraction of the record span
    sample_rate_hz: float              # [Hz] median
    segment_s: float                   # [s]
    overlap: float                     # [-]
    segments: int                      # [-] Welch segments used
    segments_skipped: int              # [-] left out for gaps
    dof: float                         # [-] equivalent degrees of freedom of m0
    mean_m: float                      # [m]
    hs_m: float                        # [m] 4 sqrt(m0)
    hs_lower_m: float                  # [m] confidence interval of H_s
    hs_upper_m: float                  # [m]
    confidence: float = 0.95           # [-] level of that interval (SeaStateConfig.confidence)
    tp_s: float                        # [s]
    peak_frequency_rad_s: float        # [rad/s] 2 pi / T_p
    tz_s: float                        # [s] 2 pi sqrt(m0 / m2)
    bandwidth_q: float                 # [-] sqrt(1 - m1^2 / (m0 m2))
    peakedness_qp: float               # [-] Goda
    m0_m2: float                       # [m^2]
    m1_m2_rad_s: float                 # [m^2 rad/s]
    m2_m2_rad2_s2: float               # [m^2 (rad/s)^2]
    heave_class: HeaveClass
    harmonic_share: float              # [-] trend-window sine-fit R^2, least over the hold (evidence)
    line_share: float                  # [-] record variance in its strongest line (evidence)
    secondary_peak: float              # [-] second peak / main peak of S (0 = single peak)
    trend_hs_m: float                  # [m] H_s of the trend window (4 std)
    #: local sine fit over the newest ``local_periods`` periods (amplitude and phase varying
    #: linearly): its R^2 (least over the hold) and the amplitude / frequency at the newest sample
    local_share: float = math.nan      # [-]
    local_amplitude_m: float = math.nan  # [m]
    local_frequency_rad_s: float = math.nan  # [rad/s]
    #: HARMONIC by the local fit only (the 200-s fit and the record's line fail: the sine's
    #: amplitude or frequency is changing); its heave point is the local fit's
    non_stationary: bool = False
    changing: bool                     # trend window disagrees with the record beyond the CIs
    valid: bool
    reason: str                        # why not valid / what the basis is
    # ---- the basis of the verdict (reference sea state) and its extremes ----------------
    basis_stamp_s: float = math.nan    # [s] when the basis was estimated
    basis_provisional: bool = True
    basis_hs_m: float = math.nan       # [m]
    basis_tp_s: float = math.nan       # [s]
    basis_class: HeaveClass = HeaveClass.UNKNOWN
    extremes: TroughExtremes | None = None
    #: where the stability probabilities come from: "static_criterion" (extremes of the
    #: set-down against a_cr + harmonic-equivalent Floquet point for narrow-band seas) until
    #: random-heave response maps (issue 11) provide them, then their name
    probability_source: str = "static_criterion"
    spectrum: Spectrum | None = field(default=None, repr=False)

    @property
    def significant_amplitude_m(self) -> float:
        """H_s / 2 of the basis: the amplitude of the harmonic-equivalent heave point [m]."""
        return 0.5 * self.basis_hs_m

    @property
    def basis_peak_frequency_rad_s(self) -> float:
        return 2.0 * math.pi / self.basis_tp_s if self.basis_tp_s > 0 else math.nan

    def message_fields(self) -> dict:
        """The riser_msgs/SeaState fields (all but the header) as plain Python values."""
        e = self.extremes
        nan = math.nan
        d = {name: float(getattr(self, name)) for name in _MSG_FLOATS}
        d.update(provisional=bool(self.provisional), sample_count=int(self.sample_count),
                 rejected_count=int(self.rejected_count), segments=int(self.segments),
                 segments_skipped=int(self.segments_skipped),
                 heave_class=int(self.heave_class), basis_class=int(self.basis_class),
                 changing=bool(self.changing), non_stationary=bool(self.non_stationary),
                 valid=bool(self.valid), reason=self.reason,
                 basis_provisional=bool(self.basis_provisional),
                 probability_source=self.probability_source,
                 horizon_s=e.horizon_s if e else nan,
                 critical_set_down_m=e.critical_set_down_m if e else nan,
                 exceedance_probability=e.probability_in_horizon if e else nan,
                 exceedance_probability_lower=e.probability_lower if e else nan,
                 exceedance_probability_upper=e.probability_upper if e else nan,
                 exceedances_per_hour=e.exceedances_per_hour if e else nan,
                 most_probable_max_trough_m=e.most_probable_max_trough_m if e else nan,
                 extremes_method=e.method if e else "",
                 realizations=int(e.realizations) if e else 0,
                 frequency_rad_s=[], density_m2_s_rad=[])
        if self.spectrum is not None and self.spectrum.density_m2_s_rad.size:
            # the bins that carry the spectrum: from the first to the last above 1e-4 of the peak
            sp = np.asarray(self.spectrum.density_m2_s_rad, dtype=float)
            live = np.nonzero(sp >= 1e-4 * sp.max())[0]
            sl = slice(int(live[0]), int(live[-1]) + 1) if live.size else slice(0, 0)
            d["frequency_rad_s"] = np.asarray(self.spectrum.omega_rad_s, dtype=float)[sl].tolist()
            d["density_m2_s_rad"] = sp[sl].tolist()
        return d


#: float fields of riser_msgs/SeaState named as in SeaState
_MSG_FLOATS = ("record_s", "standard_record_s", "coverage", "sample_rate_hz", "segment_s",
               "overlap", "dof", "mean_m", "hs_m", "hs_lower_m", "hs_upper_m", "confidence", "tp_s",
               "peak_frequency_rad_s", "tz_s", "bandwidth_q", "peakedness_qp", "harmonic_share",
               "line_share", "secondary_peak", "trend_hs_m", "local_share", "local_amplitude_m",
               "local_frequency_rad_s", "basis_stamp_s", "basis_hs_m", "basis_tp_s")


# ---------------------------------------------------------------------------------------
# spectral estimate
# ---------------------------------------------------------------------------------------
def _overlap_correlation(win: np.ndarray, shift: int) -> float:
    """rho of two windows ``shift`` samples apart (Percival & Walden eq. 292c)."""
    if shift >= win.size:
        return 0.0
    num = float(win[:-shift] @ win[shift:]) if shift > 0 else float(win @ win)
    return (num / float(win @ win)) ** 2


@functools.lru_cache(maxsize=16)
def hann(n: int) -> np.ndarray:
    """``np.hanning(n)``, built once per length (read-only)."""
    w = np.hanning(n)
    w.flags.writeable = False
    return w


@functools.lru_cache(maxsize=64)
def _hann_dof(n: int, step: int, segments: int) -> float:
    return welch_dof(hann(n), step, segments)


def welch_dof(win: np.ndarray, step: int, segments: int) -> float:
    """Equivalent degrees of freedom per bin of a Welch average (Percival & Walden 292b)."""
    k = segments
    s = sum((1.0 - j / k) * _overlap_correlation(win, j * step) for j in range(1, k))
    return 2.0 * k / (1.0 + 2.0 * s)


@functools.lru_cache(maxsize=8)
def _countdown(n: int) -> np.ndarray:
    """``np.arange(n - 1, -1, -1)`` (read-only, built once per length)."""
    a = np.arange(n - 1, -1, -1)
    a.flags.writeable = False
    return a


def uniform_record(tr: np.ndarray, h: np.ndarray, dt: float):
    """The record linearly resampled at spacing ``dt``, ending at its newest sample."""
    span = float(tr[-1] - tr[0])
    n_u = int(math.floor(span / dt + 1e-9)) + 1
    tu = tr[-1] - dt * _countdown(n_u)
    if n_u == tr.size and float(np.abs(tu - tr).max()) <= 1e-9 * max(1.0, abs(span)):
        return tu, h                         # already uniform: nothing to resample
    return tu, np.interp(tu, tr, h)


#: np.hanning's three exponentials: X_w = 0.5 A(nu) - 0.25 A(nu - beta) - 0.25 A(nu + beta)
_HANN_TERMS = np.array([0.5, -0.25, -0.25], dtype=complex)


class SpectralCache:
    """Spectra one update leaves for the next (SeaStateStage keeps one; raw records only).

    A record that needs no resampling is a run of the stream's samples, named by the absolute
    index of its first one; what depends only on those samples is computed once:

    * Welch: each segment's band periodogram, keyed by the absolute index of its first sample.
      The grid ends at the newest sample, so it lands on the same segments again every
      ``step / advance`` updates (200-s segments at 1/2 overlap, 10 Hz, an update per second:
      every 100 updates); a segment is then reused by each of the record's ~11 positions and
      one segment FFT per update is left instead of 11.  Evicted when it leaves the record.
      The numbers are those of the full computation (the same operations on the same samples).
    * Line share: the Hann-windowed DFT of the whole record at the band's bins, slid by the
      samples that left and came.  ``np.hanning(n)`` is ``w_m = 0.5 - 0.5 cos(beta m)``,
      ``beta = 2 pi / (n - 1)``, so ``X_w(nu) = 0.5 A(nu) - 0.25 A(nu - beta)
      - 0.25 A(nu + beta) - mean W(nu)`` with ``A(nu) = sum_m h_m e^{-i nu m}`` over the record
      and ``W`` the window's DFT; moving the record by ``d`` samples,
      ``A' = e^{i nu d} (A - sum_{m<d} h_m e^{-i nu m} + sum_{m<d} h_{n+m} e^{-i nu (n+m)})``.
      Rebuilt from scratch (three FFTs) when the record's length, FFT length or band changed,
      when it moved by more than ``max_slide`` samples, and every ``refresh_slides`` slides,
      so rounding stays ~1e-12 of the figures.  While the record still grows (its first
      ``record_s``) the full periodogram is computed, as without a cache.
    """

    def __init__(self, max_slide: int = 127, refresh_slides: int = 600,
                 max_segments: int = 4096):
        self.max_slide = int(max_slide)            # [samples]
        self.refresh_slides = int(refresh_slides)  # [-]
        self.max_segments = int(max_segments)      # [-]
        self._seg_key = None
        self._segments: dict = {}                  # absolute start -> band periodogram row
        self._line_keys: list = []                 # (n, nfft, lo, hi) of the last records seen
        self._lines: dict = {}                     # key -> sliding state (dict)
        self.counts = dict(segments_computed=0, segments_reused=0, line_full=0,
                           line_rebuilt=0, line_slid=0)

    # ---- Welch segments ------------------------------------------------------------------
    def segment_power(self, hu: np.ndarray, starts: np.ndarray, nseg: int, lo: int, hi: int,
                      first_index: int) -> np.ndarray:
        """Band bins ``[lo, hi)`` of ``_segment_power`` for each of ``starts``, one row each."""
        key = (nseg, lo, hi)
        segs = self._segments
        if key != self._seg_key or len(segs) > self.max_segments:
            segs.clear()
            self._seg_key = key
        while segs:                                # evict what left the record (oldest first)
            a = next(iter(segs))
            if a >= first_index:
                break
            del segs[a]
        absolute = (starts + first_index).tolist()
        missing = [i for i, a in enumerate(absolute) if a not in segs]
        if missing:
            rows = np.ascontiguousarray(_segment_power(hu, starts[missing], nseg)[:, lo:hi])
            for i, r in zip(missing, rows):
                segs[absolute[i]] = r
        self.counts["segments_computed"] += len(missing)
        self.counts["segments_reused"] += len(absolute) - len(missing)
        return np.stack([segs[a] for a in absolute])

    # ---- line share ----------------------------------------------------------------------
    def line_power(self, h: np.ndarray, nfft: int, lo: int, hi: int, first_index: int,
                   mean: float) -> np.ndarray:
        """``|rfft(Hann (h - mean h), nfft)|^2`` at the bins ``[lo, hi)`` (class docstring).

        One sliding state per record length recently seen: at a steady rate the record holds
        n or n + 1 samples as the stamps round, and each length slides from where it was
        last (by ``d`` samples: in one step up to 32, else in chunks of powers of two).
        ``mean`` is ``h.mean()``.
        """
        n = h.size
        key = (n, nfft, lo, hi)
        seen = key in self._line_keys
        self._line_keys = [k for k in self._line_keys if k != key][-3:] + [key]
        st = self._lines.get(key)
        d = first_index - st["first"] if st is not None else -1
        if st is not None and d == 0 and np.array_equal(st["h"], h):
            pass                                   # the same record again (a tick)
        elif st is not None and 0 < d <= self.max_slide \
                and st["slides"] < self.refresh_slides and np.array_equal(st["h"][d:], h[:n - d]):
            a = st["a"]
            old, new = st["h"][:d], h[n - d:]
            o, c = 0, (d if d <= 32 else 1 << (d.bit_length() - 1))
            while o < d:                           # slide by c samples at a time
                if d - o >= c:
                    table, rot = self._phasor_table(c, st)
                    # real BLAS on interleaved (Re, Im) rows: new minus old samples' phasors
                    a = rot * (a + (table @ np.concatenate((-old[o:o + c], new[o:o + c])))
                               .view(complex))
                    o += c
                c >>= 1
            st.update(a=a, h=h.copy(), first=first_index, slides=st["slides"] + 1)
            self.counts["line_slid"] += 1
        elif seen:                                 # a length seen before: (re)build its state
            if len(self._lines) >= 3 and key not in self._lines:
                self._lines.pop(next(iter(self._lines)))
            st = self._lines[key] = self._line_state(h, nfft, lo, hi, first_index)
            self.counts["line_rebuilt"] += 1
        else:                                      # a new length (the record still grows)
            self.counts["line_full"] += 1
            p = np.abs(np.fft.rfft((h - mean) * hann(n), nfft)) ** 2
            return p[lo:hi]
        x = _HANN_TERMS @ st["a"].reshape(3, hi - lo) - mean * st["w"]
        return x.real ** 2 + x.imag ** 2

    def _line_state(self, h, nfft, lo, hi, first_index) -> dict:
        n = h.size
        beta = 2.0 * math.pi / (n - 1)
        e = np.exp(1j * beta * np.arange(n))
        a = np.concatenate((np.fft.rfft(h, nfft)[lo:hi],          # A(nu_k)
                            np.fft.fft(h * e, nfft)[lo:hi],         # A(nu_k - beta)
                            np.fft.fft(h * e.conj(), nfft)[lo:hi]))  # A(nu_k + beta)
        nu = 2.0 * math.pi * np.arange(lo, hi) / nfft
        return dict(key=(n, nfft, lo, hi), first=first_index, h=h.copy(), a=a, slides=0,
                    nu=np.concatenate((nu, nu - beta, nu + beta)),
                    w=np.fft.rfft(hann(n), nfft)[lo:hi], tables={})

    @staticmethod
    def _phasor_table(c: int, st: dict):
        """Rows (Re, Im interleaved) of ``[e^{-i nu m} | e^{-i nu (n + m)}]``, m < c (applied
        to ``[-old, new]``), and ``e^{i nu c}``: a slide by ``c`` samples."""
        tab = st["tables"].get(c)
        if tab is None:
            n = st["key"][0]
            m = np.concatenate((np.arange(c), n + np.arange(c)))
            e = np.exp(-1j * st["nu"][:, None] * m[None, :])
            table = np.empty((2 * e.shape[0], m.size))
            table[0::2], table[1::2] = e.real, e.imag
            tab = st["tables"][c] = (table, np.exp(1j * st["nu"] * c))
        return tab


def welch_spectrum(tr: np.ndarray, tu: np.ndarray, hu: np.ndarray, cfg: SeaStateConfig,
                   dt: float, gap_threshold: float, *, cache: SpectralCache | None = None,
                   first_index: int = 0, diffs: np.ndarray | None = None):
    """Welch estimate of the uniform record ``(tu, hu)`` of the raw stamps ``tr``.

    Returns ``(Spectrum, mean, segments skipped)``; ``Spectrum`` is None when no segment is
    free of gaps.  With ``cache`` (only for a record that is its raw samples, ``first_index``
    the absolute index of its first one), a segment's periodogram is computed once and reused
    while the segment grid lands on it again: the same numbers as without.
    ``diffs``: ``np.diff(tr)`` when the caller has it.
    """
    n_u = hu.size
    mean = float(hu.mean())
    nseg = min(n_u, max(8, int(round(cfg.segment_s / dt))))
    step = max(1, int(round(nseg * (1.0 - cfg.overlap))))
    starts = np.arange(n_u - nseg, -1, -step)[::-1]        # newest segment ends at the newest sample
    # gap positions on the uniform grid: a segment containing one is skipped
    gaps = np.nonzero((np.diff(tr) if diffs is None else diffs) > gap_threshold)[0]
    if gaps.size:
        gap_idx = np.searchsorted(tu, tr[gaps]), np.searchsorted(tu, tr[gaps + 1])
        ok = np.ones(starts.size, bool)
        for a, b in zip(*gap_idx):
            ok &= ~((starts < b) & (starts + nseg > a))
        skipped = int((~ok).sum())
        if not ok.any():
            masked = _masked_welch(tr, tu, hu, cfg, dt, gaps, starts, nseg, step)
            if masked is not None:
                return masked, mean, 0
        starts = starts[ok]
    else:
        skipped = 0
    if starts.size == 0:
        return None, mean, skipped
    omega_band, band, lo, hi, scale = _welch_grid(nseg, dt, cfg.min_frequency_rad_s,
                                                  cfg.max_frequency_rad_s)
    if cache is None:
        spec = _segment_power(hu, starts, nseg)
        pxx = spec.mean(axis=0)
        dens = pxx * scale
        dens[0] *= 0.5
        dens = dens[band]
    else:
        dens = cache.segment_power(hu, starts, nseg, lo, hi, first_index).mean(axis=0) * scale
        if lo == 0 and hi > 0:
            dens[0] *= 0.5
    dof = _hann_dof(nseg, step, int(starts.size))
    if skipped:
        lag_w = m0_lag_weights(hann(nseg) ** 2, starts, n_u)
    else:
        lag_w = _regular_lag_weights(nseg, step, int(starts.size))
    return (Spectrum(omega_rad_s=omega_band, density_m2_s_rad=dens,
                     segments=int(starts.size), segments_skipped=skipped, dof_per_bin=dof,
                     m0_lag_weights=lag_w),
            mean, skipped)


@functools.lru_cache(maxsize=32)
def _welch_grid(nseg: int, dt: float, min_rad_s: float, max_rad_s: float):
    """(omega of the band [rad/s], band mask, its bins [lo, hi), density scale) of a Welch
    estimate with ``nseg``-sample segments at spacing ``dt`` (read-only arrays)."""
    win = hann(nseg)
    omega = 2.0 * math.pi * np.fft.rfftfreq(nseg, dt)
    band = (omega >= min_rad_s) & (omega <= min(max_rad_s, 0.95 * math.pi / dt))
    k = np.nonzero(band)[0]
    lo, hi = (int(k[0]), int(k[-1]) + 1) if k.size else (0, 0)
    # one-sided density per rad/s: 2 |X|^2 dt / (2 pi sum w^2)
    scale = 2.0 * dt / (2.0 * math.pi * float(win @ win))
    omega = omega[band]
    omega.flags.writeable = False
    band.flags.writeable = False
    return omega, band, lo, hi, scale


@functools.lru_cache(maxsize=32)
def _line_bins(nfft: int, dt: float, min_rad_s: float, max_rad_s: float) -> tuple[int, int]:
    """Bins ``[lo, hi)`` of an ``nfft``-point rfft at spacing ``dt`` inside the band."""
    om = 2.0 * math.pi * np.fft.rfftfreq(nfft, dt)
    k = np.nonzero((om >= min_rad_s) & (om <= max_rad_s))[0]
    return (int(k[0]), int(k[-1]) + 1) if k.size else (0, 0)


def _median(x: np.ndarray) -> float:
    """``np.median`` of a 1-D array without NaN (the same number, fewer calls)."""
    n = x.size
    m = n // 2
    if n % 2:
        return float(np.partition(x, m)[m])
    part = np.partition(x, (m - 1, m))
    return float((part[m - 1] + part[m]) / 2.0)


#: the least data-covered share of a segment the masked Welch estimate takes
MASKED_MIN_SEGMENT_COVERAGE = 0.8


def _masked_welch(tr, tu, hu, cfg: SeaStateConfig, dt: float, gaps, starts, nseg: int,
                  step: int) -> Spectrum | None:
    """Welch estimate of a record in which EVERY segment holds a gap (a sensor that drops out
    every few tens of seconds): the bridged samples get zero weight, each segment's
    periodogram ``|rfft(w m (x - mean_m x))|^2`` is scaled by its own ``sum (w m)^2``
    (``m`` the 0/1 data mask, ``mean_m`` the masked mean), so a Gaussian record's variance is
    unbiased; segments covered less than ``MASKED_MIN_SEGMENT_COVERAGE`` are left out.  The
    mask's own spectrum smears the estimate a little (2-s gaps every 30 s: H_s and T_p within
    a few per cent, tests/test_random_sea_verdict.py); ``segments_skipped`` counts what was
    left out and the degrees of freedom are scaled by the covered share.
    """
    mask = np.ones(hu.size)
    for g in gaps:
        mask[np.searchsorted(tu, tr[g], side="right"):np.searchsorted(tu, tr[g + 1], side="left")] = 0.0
    idx = starts[:, None] + np.arange(nseg)[None, :]
    m = mask[idx]
    cover = m.mean(axis=1)
    use = cover >= MASKED_MIN_SEGMENT_COVERAGE
    if not use.any():
        return None
    seg, m = hu[idx[use]], m[use]
    seg = seg - (seg * m).sum(axis=1, keepdims=True) / m.sum(axis=1, keepdims=True)
    win = hann(nseg)
    wm = win * m
    # the grid's scale is for sum w^2; each masked segment has its own sum (w m)^2
    omega_band, band, _, _, scale = _welch_grid(nseg, dt, cfg.min_frequency_rad_s,
                                                cfg.max_frequency_rad_s)
    power = np.abs(np.fft.rfft(seg * wm, axis=1)) ** 2 \
        * (float(win @ win) / (wm * wm).sum(axis=1, keepdims=True))
    dens = power.mean(axis=0) * scale
    dens[0] *= 0.5
    used = int(use.sum())
    dof = _hann_dof(nseg, step, used) * float(cover[use].mean())
    return Spectrum(omega_rad_s=omega_band, density_m2_s_rad=dens[band], segments=used,
                    segments_skipped=int((~use).sum()), dof_per_bin=dof,
                    m0_lag_weights=m0_lag_weights(wm * wm, starts[use], hu.size))


def m0_lag_weights(weights: np.ndarray, starts: np.ndarray, n: int) -> np.ndarray:
    """Lag weights ``c_tau`` of the variance of a Welch estimate's m0 (``estimate_sea_state``).

    The band's m0 of a Welch average is, by Parseval, the quadratic form
    ``m0_hat = sum_t G_t x_t^2`` of the record, ``G_t = (1/K) sum_j u_j(t - s_j) / sum u_j``
    (``u_j`` the squared window of segment j starting at ``s_j``: one row of ``weights`` per
    segment, or one row for all), ``sum_t G_t = 1``.  For a Gaussian record with
    autocovariance R: ``var(m0_hat) = 2 sum_{t,t'} G_t G_t' R(t - t')^2
    = 2 sum_tau Gamma(tau) R(tau)^2``, ``Gamma`` the autocorrelation of G.  R is read from the
    Welch spectrum itself, whose transform is ``R_W(tau) = lambda(tau) R(tau)`` with lambda the
    window's lag window (its autocorrelation over its value at 0), so
    ``c_tau = (2 - delta_tau0) Gamma(tau) / lambda(tau)^2`` for the lags below a quarter
    segment.  Beyond, 1/lambda^2 amplifies the estimate's noise more than R^2 adds: the cut
    is where Monte Carlo coverage of Gaussian seas came out right (docs/sea-state.md).
    """
    u = np.atleast_2d(np.asarray(weights, dtype=float))
    nseg = u.shape[1]
    g = np.zeros(n)
    for j, s0 in enumerate(starts):
        row = u[j if u.shape[0] > 1 else 0]
        g[s0:s0 + nseg] += row / row.sum()
    g /= max(len(starts), 1)
    nlag = max(1, nseg // 4)
    gamma = _autocorrelation(g, nlag)
    lam = _autocorrelation(np.sqrt(u.mean(axis=0)), nlag)   # of the (mean) window
    c = gamma / (lam / lam[0]) ** 2
    c[1:] *= 2.0
    c.flags.writeable = False
    return c


def _autocorrelation(x: np.ndarray, nlag: int) -> np.ndarray:
    """``sum_t x_t x_{t+tau}`` for tau = 0 .. nlag - 1 (FFT, zero-padded: no wrap-around)."""
    m = 1 << int(math.ceil(math.log2(2 * x.size)))
    return np.fft.irfft(np.abs(np.fft.rfft(x, m)) ** 2, m)[:nlag]


@functools.lru_cache(maxsize=32)
def _regular_lag_weights(nseg: int, step: int, segments: int) -> np.ndarray:
    """``m0_lag_weights`` of ``segments`` Hann segments ``step`` apart (no gap: built once)."""
    starts = np.arange(segments) * step
    return m0_lag_weights(hann(nseg) ** 2, starts, int(starts[-1]) + nseg)


@functools.lru_cache(maxsize=32)
def _lag_cosines(omega_key: tuple, dt: float, nlag: int) -> np.ndarray:
    """cos(omega_k tau) for the lags tau = 0, dt, ... (nlag) and the band's omega_k (read-only)."""
    om = np.asarray(omega_key)
    c = np.cos(np.outer(np.arange(nlag) * dt, om))
    c.flags.writeable = False
    return c


def _segment_power(hu: np.ndarray, starts: np.ndarray, nseg: int) -> np.ndarray:
    """``|rfft(Hann (x - mean x))|^2`` of the segments ``hu[s:s + nseg]``, one row each."""
    seg = hu[starts[:, None] + np.arange(nseg)[None, :]]
    seg = seg - seg.mean(axis=1, keepdims=True)
    return np.abs(np.fft.rfft(seg * hann(nseg), axis=1)) ** 2


def _peak(omega: np.ndarray, s: np.ndarray) -> float:
    """Peak frequency with a parabola through ln S at the peak bin and its neighbours."""
    k = int(np.argmax(s))
    if 0 < k < s.size - 1 and np.all(s[k - 1:k + 2] > 0):
        y0, y1, y2 = np.log(s[k - 1:k + 2])
        den = y0 - 2.0 * y1 + y2
        if den < 0:
            off = float(np.clip(0.5 * (y0 - y2) / den, -0.5, 0.5))
            return float(omega[k] + off * (omega[1] - omega[0]))
    return float(omega[k])


def secondary_peak_ratio(s: np.ndarray) -> float:
    """Largest secondary peak / main peak of S (3-bin smoothed), 0 for a single peak.

    A secondary peak counts when the spectrum dips between it and the main peak below half of
    the smaller of the two (a real second sea, not a ripple on one).
    """
    if s.size < 5:
        return 0.0
    sm = np.convolve(s, np.ones(3) / 3.0, mode="same")
    k = int(np.argmax(sm))
    peaks = np.nonzero((sm[1:-1] > sm[:-2]) & (sm[1:-1] >= sm[2:]))[0] + 1
    peaks = peaks[peaks != k]
    if peaks.size == 0:
        return 0.0
    # the least of S between each peak and the main one: running minima outward from k
    right = np.minimum.accumulate(sm[k:])
    left = np.minimum.accumulate(sm[k::-1])
    dip = np.where(peaks > k, right[np.clip(peaks - k, 0, None)],
                   left[np.clip(k - peaks, 0, None)])
    real = dip < 0.5 * sm[peaks]
    return float((sm[peaks[real]] / sm[k]).max()) if real.any() else 0.0


def line_share(hu: np.ndarray, dt: float, cfg: SeaStateConfig, *,
               cache: SpectralCache | None = None, first_index: int = 0,
               mean: float | None = None) -> float:
    """Share of the record's variance (in the band) in its strongest periodogram line.

    Hann-windowed periodogram of the whole uniform record ``hu`` (zero-padded to a fast FFT
    length, at most 1 % longer): the main lobe of a sine spans +-2 bins of 2 pi / T.  With
    ``cache`` (a record that is its raw samples, ``first_index`` the absolute index of its
    first one) the band's bins are slid from the previous update's (SpectralCache.line_power):
    the same numbers to rounding.  ``mean``: ``hu.mean()`` when the caller has it.
    """
    n = hu.size
    nfft = next_fast_len(n, real=True)
    lo, hi = _line_bins(nfft, dt, cfg.min_frequency_rad_s, cfg.max_frequency_rad_s)
    mean = float(hu.mean()) if mean is None else mean
    if cache is None:
        x = hu - mean
        p = np.abs(np.fft.rfft(x * hann(n), nfft)) ** 2
        p = p[lo:hi]
    else:
        p = cache.line_power(hu, nfft, lo, hi, first_index, mean)
    total = float(p.sum())
    if p.size < 5 or total <= 0:
        return math.nan
    k = int(np.argmax(p))
    return float(p[max(0, k - 2):k + 3].sum() / total)


def local_harmonic_fit(t: np.ndarray, h: np.ndarray, frequency_rad_s: float,
                       periods: float) -> tuple[float, float, float]:
    """(R^2, amplitude [m], frequency [rad/s]) of a sine whose amplitude and phase vary
    linearly over the newest ``periods`` periods of ``(t, h)``.

    ``h ~ m + (c0 + c1 tau) sin(omega tau) + (d0 + d1 tau) cos(omega tau)``, tau = t - t_newest,
    least squares; ``z = c + i d = A exp(i (phi + delta tau))`` so ``delta = Im(z1 / z0)``
    refines omega (two refinements).  A sine that ramps in amplitude and frequency (a rig's
    build-up) keeps R^2 > 0.99; a Gaussian sea's wave groups do not (< 0.97 in 30 min of
    JONSWAP gamma 1-7 heave, docs/sea-state.md).  The amplitude is |z0|, at the newest sample.
    """
    nan = math.nan
    if not (math.isfinite(frequency_rad_s) and frequency_rad_s > 0) or t.size < 16:
        return nan, nan, nan
    om = float(frequency_rad_s)
    start = int(np.searchsorted(t, t[-1] - periods * 2.0 * math.pi / om, side="left"))
    # at most ~32 samples per period (every stride-th, counted back from the newest)
    stride = max(1, (t.size - start) // int(32 * periods))
    tau = t[t.size - 1:start - 1 if start > 0 else None:-stride][::-1] - t[-1]
    y = h[h.size - 1:start - 1 if start > 0 else None:-stride][::-1]
    if tau.size < 16 or -tau[0] < 0.9 * (periods - 0.5) * 2.0 * math.pi / om:
        return nan, nan, nan
    var = _var(y)
    if not var > 0:
        return nan, nan, nan
    x = np.empty((5, tau.size))
    x[0] = 1.0
    for it in range(3):
        np.sin(om * tau, out=x[1])
        np.multiply(tau, x[1], out=x[2])
        np.cos(om * tau, out=x[3])
        np.multiply(tau, x[3], out=x[4])
        # normal equations (5 x 5; LAPACK dgesv as np.linalg.solve), lstsq if singular
        _, _, coef, info = dgesv(x @ x.T, x @ y)
        if info != 0:
            coef = np.linalg.lstsq(x.T, y, rcond=None)[0]
        z0, z1 = complex(coef[1], coef[3]), complex(coef[2], coef[4])
        if it < 2 and abs(z0) > 0:
            om_new = om + (z1 / z0).imag
            if not (0.5 * om < om_new < 2.0 * om):
                break
            om = om_new
    r = y - coef @ x
    return float(1.0 - _var(r) / var), float(abs(z0)), float(om)


def _var(y: np.ndarray) -> float:
    """``y.var()`` as numpy computes it (mean, then the mean square of the deviations)."""
    x = y - y.sum() / y.size
    return float((x * x).sum() / y.size)


def hs_interval(m0: float, dof: float, confidence: float) -> tuple[float, float]:
    """Chi-square interval of H_s = 4 sqrt(m0) for ``dof`` degrees of freedom [m]."""
    if not (m0 > 0 and dof > 0):
        return math.nan, math.nan
    a = 1.0 - confidence
    lo = dof * m0 / float(chdtri(dof, a / 2))          # chi2 quantile 1 - a/2
    hi = dof * m0 / float(chdtri(dof, 1.0 - a / 2))    # chi2 quantile a/2
    return 4.0 * math.sqrt(lo), 4.0 * math.sqrt(hi)


def estimate_sea_state(t: np.ndarray, h: np.ndarray, cfg: SeaStateConfig, *,
                       harmonic_share: float = math.nan, trend_std_m: float = math.nan,
                       trend_record_s: float = math.nan, rejected_count: int = 0,
                       local: tuple = (math.nan, math.nan, math.nan),
                       cache: SpectralCache | None = None, first_index: int = 0) -> SeaState:
    """Sea state of the accepted, strictly increasing samples ``(t, h)`` (module docstring).

    ``cache`` (SeaStateStage keeps one) carries spectra from one update to the next; it is
    used only when the record needs no resampling (``first_index``: absolute index of
    ``t[0]`` in the stream the cache has seen) and gives the same figures as without.
    """
    n = t.size
    stamp = float(t[-1]) if n else math.nan
    nan = math.nan

    def invalid(reason, **kw):
        d = dict(stamp_s=stamp, record_s=float(t[-1] - t[0]) if n > 1 else 0.0,
                 standard_record_s=cfg.record_s, provisional=True, sample_count=n,
                 rejected_count=rejected_count, coverage=0.0, sample_rate_hz=nan,
                 segment_s=cfg.segment_s, overlap=cfg.overlap, segments=0, segments_skipped=0,
                 dof=nan, mean_m=nan, hs_m=nan, hs_lower_m=nan, hs_upper_m=nan,
                 confidence=cfg.confidence, tp_s=nan,
                 peak_frequency_rad_s=nan, tz_s=nan, bandwidth_q=nan, peakedness_qp=nan,
                 m0_m2=nan, m1_m2_rad_s=nan, m2_m2_rad2_s2=nan, heave_class=HeaveClass.UNKNOWN,
                 harmonic_share=harmonic_share, line_share=nan, secondary_peak=nan,
                 trend_hs_m=4.0 * trend_std_m, changing=False, valid=False, reason=reason)
        d.update(kw)
        return SeaState(**d)

    if n < 16:
        return invalid(f"{n} samples in the record")
    if not (np.isfinite(t).all() and np.isfinite(h).all()):
        # (the chain screens samples first; a direct caller is told, not shown a flat record)
        return invalid(f"{int(np.count_nonzero(~(np.isfinite(t) & np.isfinite(h))))} samples "
                       "not finite (NaN or inf in t or h); screen the record first")
    tr = t - t[-1]
    span = float(-tr[0])
    if span < cfg.min_record_s:
        return invalid(f"record {span:.0f} s < {cfg.min_record_s:.0f} s")
    alld = np.diff(tr)
    dt = _median(alld[-min(n - 1, 2048):])  # = np.median(np.diff(tr[-min(n, 2049):]))
    rate = 1.0 / dt
    gap_threshold = max(cfg.gap_s, 5.0 * dt)
    covered = span - float(alld[alld > gap_threshold].sum())
    coverage = float(np.clip(covered / min(cfg.record_s, max(span, 1e-9)), 0.0, 1.0))
    if coverage < 0.5:
        # an outage took more than half the record: the record restarts after the newest
        # gap, provisional (like the first minutes), rather than leave the verdict to the
        # trend window's sine fit until the old data has left the standard record
        k = int(np.nonzero(alld > gap_threshold)[0][-1]) + 1
        if float(-tr[k]) >= cfg.min_record_s:
            restarted = estimate_sea_state(
                t[k:], h[k:], cfg, harmonic_share=harmonic_share, trend_std_m=trend_std_m,
                trend_record_s=trend_record_s, rejected_count=rejected_count, local=local,
                cache=cache, first_index=first_index + k)
            if restarted.valid:
                return replace(restarted, reason=(
                    f"record restarted after a {float(alld[k - 1]):.0f}-s outage (coverage "
                    f"{coverage:.2f} of the record before it)"))
    tu, hu = uniform_record(tr, h, dt)
    if hu is not h:                       # resampled: nothing carries over exactly
        cache = None
    spec, mean, skipped = welch_spectrum(tr, tu, hu, cfg, dt, gap_threshold, cache=cache,
                                         first_index=first_index, diffs=alld)
    if spec is None:
        return invalid(f"every Welch segment holds a gap ({skipped} skipped)",
                       segments_skipped=skipped, coverage=coverage, sample_rate_hz=rate)
    om, s = spec.omega_rad_s, spec.density_m2_s_rad
    if om.size < 5:
        return invalid("sample rate too low for the frequency band", sample_rate_hz=rate)
    d_om = float(om[1] - om[0])
    m0 = float(s.sum() * d_om)
    m1 = float((om * s).sum() * d_om)
    m2 = float((om**2 * s).sum() * d_om)
    if not m0 > 1e-10:                   # sigma below 10 um: nothing but rounding
        return invalid("flat record (no variance in the band)", sample_rate_hz=rate,
                       coverage=coverage)
    used_s = min(span, spec.segments * cfg.segment_s * (1.0 - cfg.overlap)
                 + cfg.overlap * cfg.segment_s)
    lag_w = spec.m0_lag_weights
    r_w = (_lag_cosines(tuple(om.tolist()), dt, lag_w.size) @ s) * d_om   # R_W(tau), R_W(0) = m0
    var_m0 = 2.0 * float(lag_w @ (r_w * r_w))
    dof = 2.0 * m0 * m0 / var_m0 if var_m0 > 0 else nan
    hs = 4.0 * math.sqrt(m0)
    lo, hi = hs_interval(m0, dof, cfg.confidence)
    wp = _peak(om, s)
    q = math.sqrt(max(0.0, 1.0 - m1 * m1 / (m0 * m2)))
    qp = 2.0 * float((om * s * s).sum() * d_om) / (m0 * m0)
    ls = line_share(hu, dt, cfg, cache=cache, first_index=first_index, mean=mean)
    sec = secondary_peak_ratio(s)
    local_r2 = local[0]
    steady = math.isfinite(harmonic_share) and (
        harmonic_share >= cfg.harmonic_min_share
        or (harmonic_share >= cfg.harmonic_line_min_share
            and math.isfinite(ls) and ls >= cfg.harmonic_min_line_share))
    ramping = not steady and math.isfinite(local_r2) and local_r2 >= cfg.local_min_share
    if steady or ramping:
        cls = HeaveClass.HARMONIC
    elif q <= cfg.narrow_max_bandwidth and sec < cfg.secondary_peak_ratio:
        cls = HeaveClass.NARROW_BAND
    else:
        cls = HeaveClass.BROAD_BAND
    provisional = span < cfg.record_s * 0.999
    # a change of sea state mid-record: the trend window's H_s outside the record's interval
    # by more than both intervals (chi-square of the trend window with the same bandwidth)
    trend_hs = 4.0 * trend_std_m
    changing = False
    if math.isfinite(trend_hs) and trend_hs > 0 and math.isfinite(trend_record_s) \
            and not provisional and cls != HeaveClass.HARMONIC:
        tdof = dof * min(1.0, trend_record_s / used_s)
        tlo, thi = hs_interval(trend_hs**2 / 16.0, tdof, cfg.confidence)
        changing = bool(tlo > hi or thi < lo)
    return SeaState(
        stamp_s=stamp, record_s=span, standard_record_s=cfg.record_s, provisional=provisional,
        sample_count=n, rejected_count=rejected_count, coverage=coverage, sample_rate_hz=rate,
        segment_s=min(cfg.segment_s, span), overlap=cfg.overlap, segments=spec.segments,
        segments_skipped=spec.segments_skipped, dof=dof, mean_m=mean, hs_m=hs, hs_lower_m=lo,
        hs_upper_m=hi, confidence=cfg.confidence, tp_s=2.0 * math.pi / wp, peak_frequency_rad_s=wp,
        tz_s=2.0 * math.pi * math.sqrt(m0 / m2), bandwidth_q=q, peakedness_qp=qp, m0_m2=m0,
        m1_m2_rad_s=m1, m2_m2_rad2_s2=m2, heave_class=cls, harmonic_share=harmonic_share,
        line_share=ls, secondary_peak=sec, trend_hs_m=trend_hs, local_share=local_r2,
        local_amplitude_m=local[1], local_frequency_rad_s=local[2], non_stationary=ramping,
        changing=changing,
        valid=coverage >= 0.5, reason="" if coverage >= 0.5 else
        f"coverage {coverage:.2f} < 0.50", spectrum=spec)


# ---------------------------------------------------------------------------------------
# the stage: record buffer, estimates, verdict basis
# ---------------------------------------------------------------------------------------
class _Ring:
    """Accepted samples of the newest ``span_s`` (amortized O(1) append, array views)."""

    def __init__(self, capacity: int = 1 << 14):
        self._t = np.empty(capacity)
        self._h = np.empty(capacity)
        self._lo = 0
        self._hi = 0
        self._base = 0                    # absolute index (samples ever appended) of slot 0

    @property
    def first_index(self) -> int:
        """Absolute index of the oldest sample kept (0 = the first ever appended)."""
        return self._base + self._lo

    def append(self, t: float, h: float) -> None:
        if self._hi == self._t.size:
            n = self._hi - self._lo
            if n > self._t.size // 2:                     # grow
                self._t = np.concatenate((self._t[self._lo:self._hi], np.empty(self._t.size)))
                self._h = np.concatenate((self._h[self._lo:self._hi], np.empty(self._h.size)))
            else:                                         # compact
                self._t[:n] = self._t[self._lo:self._hi]
                self._h[:n] = self._h[self._lo:self._hi]
            self._base += self._lo
            self._lo, self._hi = 0, n
        self._t[self._hi] = t
        self._h[self._hi] = h
        self._hi += 1

    def trim(self, start_s: float) -> None:
        self._lo += int(np.searchsorted(self._t[self._lo:self._hi], start_s, side="left"))

    def arrays(self):
        return self._t[self._lo:self._hi], self._h[self._lo:self._hi]


class SeaStateStage:
    """Standard-record sea state every ``period_s`` of data time, with the verdict basis.

    ``add_samples`` takes the samples the screening accepted; ``update(estimate)`` takes the
    trend window's HeaveEstimate (its R^2, std and rejected counts are the trend evidence).
    ``incremental`` (default) carries spectra from update to update (SpectralCache, the same
    figures); False computes every update from scratch (the reference a test compares with).
    """

    def __init__(self, config: SeaStateConfig, critical_set_down_m: float,
                 period_s: float = 1.0, *, incremental: bool = True):
        self.config = config
        self.spectra = SpectralCache() if incremental else None
        self.critical_set_down_m = float(critical_set_down_m)
        self.period_s = float(period_s)
        self._ring = _Ring()
        self._rejected: list = []          # (stamp, rejected_total) per update, oldest first
        self._r2: list = []                # (stamp, trend R^2) of the last harmonic_hold_s
        self._local: list = []             # (stamp, local-fit R^2) of the last harmonic_hold_s
        self._basis: SeaState | None = None
        self._basis_extremes: TroughExtremes | None = None
        self.latest: SeaState | None = None
        self.basis_changes = 0

    def add_samples(self, samples) -> None:
        for t, h in samples:
            self._ring.append(t, h)

    def update(self, est) -> SeaState:
        """A new sea-state estimate at the trend estimate ``est`` (a HeaveEstimate)."""
        cfg = self.config
        stamp = est.stamp_s
        if math.isfinite(stamp):
            self._ring.trim(stamp - cfg.record_s)
        t, h = self._ring.arrays()
        self._rejected.append((stamp, est.rejected_total))
        while len(self._rejected) > 1 and self._rejected[1][0] <= stamp - cfg.record_s:
            self._rejected.pop(0)
        rejected = est.rejected_total - self._rejected[0][1] if self._rejected else 0
        self._r2.append((stamp, est.harmonic_fraction if est.valid else math.nan))
        while len(self._r2) > 1 and self._r2[1][0] <= stamp - cfg.harmonic_hold_s:
            self._r2.pop(0)
        held = [r for s_, r in self._r2 if s_ >= stamp - cfg.harmonic_hold_s and math.isfinite(r)]
        r2 = min(held) if held else math.nan          # over the valid trend estimates held
        loc = (local_harmonic_fit(t, h, est.frequency_rad_s, cfg.local_periods)
               if est.valid else (math.nan,) * 3)
        self._local.append((stamp, loc[0]))
        while len(self._local) > 1 and self._local[1][0] <= stamp - cfg.harmonic_hold_s:
            self._local.pop(0)
        # the least over a whole hold (the oldest entry kept is at or before its start); NaN
        # (not known) at any update of it, or a hold not yet covered, counts as failing
        lheld = [r for _, r in self._local]
        covered = self._local[0][0] <= stamp - cfg.harmonic_hold_s
        lr2 = min(lheld) if covered and all(math.isfinite(r) for r in lheld) else math.nan
        ss = estimate_sea_state(
            t, h, cfg, harmonic_share=r2,
            trend_std_m=0.5 * est.significant_amplitude_m, trend_record_s=est.window_s,
            rejected_count=int(rejected), local=(lr2, loc[1], loc[2]), cache=self.spectra,
            first_index=self._ring.first_index)
        ss = self._with_basis(ss)
        self.latest = ss
        return ss

    # ---- verdict basis -----------------------------------------------------------------
    def _disagrees(self, ref: SeaState, new: SeaState) -> bool:
        if (ref.heave_class == HeaveClass.HARMONIC) != (new.heave_class == HeaveClass.HARMONIC):
            return True
        if new.hs_lower_m > ref.hs_upper_m or new.hs_upper_m < ref.hs_lower_m:
            return True
        return abs(new.tp_s - ref.tp_s) > self.config.tp_change_fraction * ref.tp_s

    def _extremes(self, ss: SeaState, simulate: bool) -> TroughExtremes:
        cfg = self.config
        if simulate and cfg.simulate_extremes and ss.spectrum is not None \
                and ss.heave_class in (HeaveClass.NARROW_BAND, HeaveClass.BROAD_BAND):
            return simulated_extremes(ss.spectrum.omega_rad_s, ss.spectrum.density_m2_s_rad,
                                      self.critical_set_down_m, cfg.horizon_s,
                                      realizations=cfg.realizations, seed=cfg.seed)
        return trough_extremes(ss.m0_m2, ss.m1_m2_rad_s, ss.m2_m2_rad2_s2,
                               self.critical_set_down_m, cfg.horizon_s)

    def _with_basis(self, ss: SeaState) -> SeaState:
        if not ss.valid:
            return ss
        basis = self._basis
        if ss.provisional:
            basis, ext = ss, self._extremes(ss, simulate=False)
            why = "; ".join(w for w in (ss.reason, f"provisional: record {ss.record_s:.0f} s of "
                                        f"{ss.standard_record_s:.0f} s") if w)
            self._basis = None
        else:
            if basis is None or self._disagrees(basis, ss):
                self._basis = basis = ss
                self._basis_extremes = self._extremes(ss, simulate=True)
                self.basis_changes += 1
            ext = self._basis_extremes
            why = ""
            if ss.changing:
                # the trend window sees another sea: judge the more severe, provisionally
                trend_m0 = (ss.trend_hs_m / 4.0) ** 2
                if ss.trend_hs_m > basis.hs_m:
                    scale = trend_m0 / basis.m0_m2
                    ext = trough_extremes(trend_m0, basis.m1_m2_rad_s * scale,
                                          basis.m2_m2_rad2_s2 * scale,
                                          self.critical_set_down_m, self.config.horizon_s)
                    why = (f"sea state changing: trend H_s {ss.trend_hs_m:.2f} m beyond the "
                           f"record's [{ss.hs_lower_m:.2f}, {ss.hs_upper_m:.2f}] m; judged "
                           "on the trend window, provisional")
                    return replace(ss, reason=why, basis_stamp_s=ss.stamp_s,
                                   basis_provisional=True, basis_hs_m=ss.trend_hs_m,
                                   basis_tp_s=basis.tp_s, basis_class=basis.heave_class,
                                   extremes=ext)
                why = (f"sea state changing: trend H_s {ss.trend_hs_m:.2f} m below the "
                       "record's interval; judged on the record")
        if ss.non_stationary:
            why = "; ".join(w for w in (why, (
                f"harmonic, non-stationary (amplitude or frequency changing): local fit "
                f"a {ss.local_amplitude_m:.2f} m, Omega {ss.local_frequency_rad_s:.3f} rad/s"))
                if w)
        return replace(ss, reason=why, basis_stamp_s=basis.stamp_s,
                       basis_provisional=basis.provisional, basis_hs_m=basis.hs_m,
                       basis_tp_s=basis.tp_s, basis_class=basis.heave_class, extremes=ext)
