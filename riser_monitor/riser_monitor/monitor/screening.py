"""Sample screening of the heave stream: what may enter the estimator's window (and the model).

A heave sensor misbehaves in a few recognisable ways (docs/faults.md lists them with the
monitor's behaviour): non-finite values, impossible values, spikes, level steps (a bias that
changes), repeated / reversed / far-off / zero stamps, clock jumps.  ``SampleScreen.push``
screens one raw sample ``(t_s, h_m)``, in this order, every rejection counted by reason:

1. non-finite time or heave (NaN/inf)                                -> ``nonfinite``
2. a negative stamp, or a zero stamp repeated (an unset sensor clock)  -> ``bad_stamp``
3. ``|h| > max_abs_heave_m`` (physically impossible heave)            -> ``out_of_range``
4. stamp not later than the newest stamp seen: ``duplicate`` / ``out_of_order``.  A run of
   ``clock_jump_samples`` consecutive out-of-order samples that are consistent among
   themselves (increasing, spaced at most ``max_stamp_jump_s``) is a clock that jumped BACK:
   the window restarts on the new clock (a discontinuity, see below).
5. stamp more than ``max_stamp_jump_s`` after the newest: held.  If the next samples continue
   from it (``clock_jump_samples`` consistent samples) the jump is real (a clock jump or the end
   of an outage) and they are accepted; if the stream goes on at the old clock instead, the far
   stamp was an outlier                                             -> ``stamp_outlier``
5a. the heave value repeated EXACTLY (bit for bit) for more than ``stuck_after_s`` (20 s) and
   ``STUCK_MIN_SAMPLES`` samples: a frozen sensor (its driver resends the last value)
                                                                      -> ``stuck``
   A quantized sensor repeats values where the heave turns: a 1 cm step holds for
   2 sqrt(step / (a Omega^2)) at a crest, ~4 s for a 0.5 m swell at 0.1 rad/s, 20 s only for
   a Omega^2 < 1e-4 m/s^2 (2 cm at 0.07 rad/s).  The run's first ``stuck_after_s`` are
   accepted as heave (they cannot be told apart yet); after that the stream is an outage whose
   reason names the frozen value.  (Dropping every repeat as no new value was tried: it made
   quantized small or slow seas look like a slow sensor and STALE, review of 2026-12-24.)
6. physically bounded motion, against the last accepted samples ``(t0, h0), (t1, h1)``
   (platform heave cannot jump metres in 0.1 s):

   * rate: ``|h - h1| <= v_max dt + eps``                              -> ``rate``
   * acceleration: ``|h - h1 - (h1 - h0) dt / dt0| <= a_max dt (dt + dt0) / 2 + eps (1 + 2 dt/dt0)``
     (the linear extrapolation misses a motion of acceleration <= a_max by at most that)
                                                                      -> ``acceleration``

   with ``v_max = max_heave_rate_m_s``, ``a_max = max_heave_accel_m_s2`` and the noise
   allowance ``eps = max(heave_noise_m, 4 sigma)``, sigma the robust noise of the recent
   extrapolation residuals (``noise_m``).
7. spike against the LOCAL signal (Hampel filter on a short window): the extrapolation residual
   as an acceleration, ``q = miss / (dt (dt + dt0) / 2)``, above ``hampel_threshold`` times the
   robust scale (1.4826 median |q|) of the last ``hampel_window`` accepted samples' q, plus
   the noise allowance ``eps (1 + 2 dt/dt0) / (dt (dt + dt0) / 2)``  -> ``spike``;
   and against the sea's overall spread (the former screen): ``|h - median| >
   spike_threshold * 1.4826 MAD`` over the window AND a leap there    -> ``spike``.

An outage longer than ``restart_gap_s`` (no accepted sample) restarts the window, a
discontinuity like a level step (a fit across a long hole is not trustworthy).

A *run* of at most ``max_spike_samples`` suspects (6-7) followed by a normal sample is
rejected.  A longer run is not a spike: if its samples violated the physical bounds
(6) but are consistent among themselves, the signal stepped (a bias step, a re-zeroed sensor):
a **discontinuity**, the window restarts at the run (old samples carry the old bias) and
``epoch`` is incremented, so the model can be held until a new mean is known.  A longer run of
merely unusual samples (7, the overall band) is a genuine change of sea state: accepted, late,
in order.  A sine never trips 6-7 (its extrapolation residual is a Omega^2 dt^2, far inside the
bounds); Gaussian seas trip the overall band once in ~1e9 samples at the default 6.

Rejected samples never enter any fit or the model.  ``stamp_note()`` names a stamp fault
(zero, repeated, reversed stamps) for the estimate's reason.  Everything is deterministic (no
clocks, no randomness).
"""
from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass
from typing import Any

import numpy as np

REJECT_REASONS = ("nonfinite", "bad_stamp", "out_of_range", "duplicate", "out_of_order",
                  "stamp_outlier", "rate", "acceleration", "spike", "stuck")

#: rejections that are an ABSENCE of heave, not wrong heave: a NaN placeholder, a second
#: sample under one stamp (bursts).  They do not lower the estimate's quality (a 1 Hz sensor
#: whose nine in-between samples were NaN had quality 0.10 and was STALE for ever until
#: 2026-12-24).
ABSENCE_REASONS = ("nonfinite", "duplicate")

#: samples of one repeated value, at least, before a run counts as a frozen sensor
STUCK_MIN_SAMPLES = 10

#: reasons that say the STAMPS are wrong (named in the estimate's reason)
STAMP_REASONS = ("bad_stamp", "duplicate", "out_of_order", "stamp_outlier")

#: residuals kept for the Hampel scale
_HAMPEL_MIN = 8


@dataclass
class SampleScreen:
    """Screened sliding window of accepted heave samples.

    ``config`` carries the screening settings of ``HeaveEstimatorConfig`` (``window_s``,
    ``max_abs_heave_m``, ``spike_threshold``, ``max_spike_samples``, ``min_spike_reference``,
    ``max_heave_rate_m_s``, ``max_heave_accel_m_s2``, ``heave_noise_m``, ``hampel_window``,
    ``hampel_threshold``, ``max_stamp_jump_s``, ``clock_jump_samples``).
    ``push(t_s, h_m)`` returns the samples that became accepted by it.
    """

    config: Any

    def __post_init__(self):
        self._t: deque = deque()
        self._h: deque = deque()
        self._rejected: deque = deque()          # stamps (or newest stamp) of rejected samples
        self._suspects: list = []                # [(t, h, physical?)] run of spike suspects
        self._ahead: list = []                   # [(t, h)] held far-future stamps
        self._behind: list = []                  # [(t, h)] consistent run of out-of-order stamps
        self._resid: deque = deque(maxlen=max(_HAMPEL_MIN, int(self.config.hampel_window)))
        self._miss: deque = deque(maxlen=self._resid.maxlen)   # the same residuals in metres
        self._noise = self.config.heave_noise_m
        self._noise_age = 1 << 30
        self._newest_t = -math.inf               # newest stamp seen (accepted or suspect)
        self._robust = (math.nan, math.nan)      # (median, scale) cache
        self._robust_age = 1 << 30
        self.rejected_total = 0
        self.rejected_by_reason = dict.fromkeys(REJECT_REASONS, 0)
        self.rejected_since_accept = dict.fromkeys(REJECT_REASONS, 0)
        self.last_rejected_stamp_s = math.nan
        self.epoch = 0                           # incremented at every discontinuity
        self.discontinuities: list = []          # [(t_s, description)] newest last (<= 20)
        self._same = (math.nan, math.nan, 0)     # (value, first stamp, count) of the last run

    # ---- screening -----------------------------------------------------------
    def _reject(self, reason: str, t_s: float) -> None:
        self.rejected_total += 1
        self.rejected_by_reason[reason] += 1
        self.rejected_since_accept[reason] += 1
        self.last_rejected_stamp_s = t_s
        if reason in ABSENCE_REASONS:
            return          # no heave, but no wrong heave either: the quality is not lowered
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
        if len(self._t) >= 2:
            q = self._curvature(t_s, h_m)
            self._resid.append(abs(q))
            dt0, dt = self._t[-1] - self._t[-2], t_s - self._t[-1]
            self._miss.append(abs(q) * 0.5 * dt * (dt + dt0))
            self._noise_age += 1
        self._t.append(t_s)
        self._h.append(h_m)
        self._robust_age += 1
        for k in self.rejected_since_accept:
            self.rejected_since_accept[k] = 0
        self._trim(t_s)

    def _trim(self, newest: float) -> None:
        start = newest - self.config.window_s
        while self._t and self._t[0] < start:
            self._t.popleft()
            self._h.popleft()
        while self._rejected and self._rejected[0] < start:
            self._rejected.popleft()

    def _restart(self, t_s: float, why: str) -> None:
        """A discontinuity: forget the window (it belongs to the old bias / clock)."""
        self._t.clear()
        self._h.clear()
        self._rejected.clear()
        self._resid.clear()
        self._miss.clear()
        self._noise = self.config.heave_noise_m
        self._suspects = []
        self._robust_age = 1 << 30
        self.epoch += 1
        self.discontinuities.append((t_s, why))
        del self.discontinuities[:-20]

    def _curvature(self, t_s: float, h_m: float) -> float:
        """The extrapolation residual as an acceleration [m/s^2]: (h minus the linear
        extrapolation of the last two accepted samples) / (dt (dt + dt0) / 2), a divided
        second difference, so residuals at different sample spacings compare."""
        t1, h1 = self._t[-1], self._h[-1]
        t0, h0 = self._t[-2], self._h[-2]
        dt0, dt = t1 - t0, t_s - t1
        return (h_m - h1 - (h1 - h0) * dt / dt0) / (0.5 * dt * (dt + dt0))

    def noise_m(self) -> float:
        """eps: the noise allowance [m], ``max(heave_noise_m, 4 sigma)`` with sigma the robust
        per-sample noise 1.4826 median|miss| / sqrt(6) of the recent extrapolation residuals
        (a second difference of white noise sigma has std sqrt(6) sigma)."""
        if self._noise_age >= 16 and len(self._miss) >= _HAMPEL_MIN:
            sigma = 1.4826 * float(np.median(np.fromiter(self._miss, float, len(self._miss))))
            self._noise = max(self.config.heave_noise_m, 4.0 * sigma / math.sqrt(6.0))
            self._noise_age = 0
        return self._noise

    def _physical(self, t_s: float, h_m: float, t1: float, h1: float, t0: float | None,
                  h0: float | None) -> str:
        """'' when (t, h) is a possible continuation of the accepted motion, else the reason."""
        cfg = self.config
        dt = t_s - t1
        eps = self.noise_m()
        if abs(h_m - h1) > cfg.max_heave_rate_m_s * dt + eps:
            return "rate"
        if t0 is not None:
            dt0 = t1 - t0
            r = dt / dt0
            miss = abs(h_m - h1 - (h1 - h0) * r)
            if miss > cfg.max_heave_accel_m_s2 * dt * (dt + dt0) / 2.0 + eps * (1.0 + 2.0 * r):
                return "acceleration"
        return ""

    def _suspicion(self, t_s: float, h_m: float) -> tuple[str, bool]:
        """(reason, physical?) when the sample is a spike suspect, ('', False) when normal."""
        cfg = self.config
        n = len(self._t)
        if n >= 1:
            if n >= 2:
                why = self._physical(t_s, h_m, self._t[-1], self._h[-1], self._t[-2], self._h[-2])
            else:
                why = self._physical(t_s, h_m, self._t[-1], self._h[-1], None, None)
            if why:
                return why, True
        if n >= 2 and len(self._resid) >= _HAMPEL_MIN:
            scale = 1.4826 * float(np.median(np.fromiter(self._resid, float, len(self._resid))))
            dt0, dt = self._t[-1] - self._t[-2], t_s - self._t[-1]
            noise = self.noise_m() * (1.0 + 2.0 * dt / dt0) / (0.5 * dt * (dt + dt0))
            if abs(self._curvature(t_s, h_m)) > cfg.hampel_threshold * scale + noise:
                return "spike", False
        if n >= cfg.min_spike_reference:
            med, scale = self._robust_band()
            scale = max(scale, 1e-6)
            dev = abs(h_m - med)
            # outside the robust band AND jumped there in one step from the last accepted
            # sample (a growing sea state creeps out of the band; a spike leaps)
            if dev > cfg.spike_threshold * scale and abs(h_m - self._h[-1]) > 0.5 * dev:
                return "spike", False
        return "", False

    def _run_is_consistent(self, run: list) -> bool:
        """The samples of a run continue one another within the physical bounds."""
        for k in range(1, len(run)):
            t0, h0 = (run[k - 2][0], run[k - 2][1]) if k >= 2 else (None, None)
            if self._physical(run[k][0], run[k][1], run[k - 1][0], run[k - 1][1], t0, h0):
                return False
        return True

    def push(self, t_s: float, h_m: float) -> list:
        """Screen one raw sample; return the list of samples accepted by this call."""
        t_s, h_m = float(t_s), float(h_m)
        cfg = self.config
        if not (math.isfinite(t_s) and math.isfinite(h_m)):
            self._reject("nonfinite", t_s)
            return []
        if t_s < 0.0 or (t_s == 0.0 and self._newest_t >= 0.0):
            self._reject("bad_stamp", t_s)
            return []
        if abs(h_m) > cfg.max_abs_heave_m:
            self._reject("out_of_range", t_s)
            return []
        if t_s <= self._newest_t:
            return self._push_behind(t_s, h_m)
        self._behind_flush()
        if math.isfinite(self._newest_t) and t_s - self._newest_t > cfg.max_stamp_jump_s \
                or self._ahead:
            return self._push_ahead(t_s, h_m)
        return self._push_in_order(t_s, h_m)

    def _push_behind(self, t_s: float, h_m: float) -> list:
        """A stamp not later than the newest: rejected, unless a consistent run says the clock
        jumped back (then the window restarts on the new clock)."""
        cfg = self.config
        if t_s == self._newest_t:
            self._behind_flush()
            self._reject("duplicate", t_s)
            return []
        if self._behind and not (0.0 < t_s - self._behind[-1][0] <= cfg.max_stamp_jump_s):
            self._behind_flush()
        self._behind.append((t_s, h_m))
        if len(self._behind) < cfg.clock_jump_samples:
            return []
        run, self._behind = self._behind, []
        back = self._newest_t - run[0][0]
        self._restart(run[0][0], f"clock jumped back {back:.1f} s")
        self._ahead = []
        self._newest_t = -math.inf
        out = []
        for t, h in run:
            out.extend(self._push_in_order(t, h))
        return out

    def _behind_flush(self) -> None:
        for t, _ in self._behind:
            self._reject("out_of_order", t)
        self._behind = []

    def _push_ahead(self, t_s: float, h_m: float) -> list:
        """Far-future stamps are held until ``clock_jump_samples`` consistent ones confirm."""
        cfg = self.config
        if self._ahead:
            last_t = self._ahead[-1][0]
            if t_s <= last_t:
                if t_s - self._newest_t <= cfg.max_stamp_jump_s:
                    # the stream went on at the old clock: the far stamps were outliers
                    for t, _ in self._ahead:
                        self._reject("stamp_outlier", t)
                    self._ahead = []
                    return self._push_in_order(t_s, h_m)
                self._reject("out_of_order", t_s)
                return []
            if t_s - last_t > cfg.max_stamp_jump_s:
                # another far stamp, not a continuation: the held one was an outlier
                for t, _ in self._ahead:
                    self._reject("stamp_outlier", t)
                self._ahead = []
        self._ahead.append((t_s, h_m))
        if len(self._ahead) < cfg.clock_jump_samples:
            return []
        run, self._ahead = self._ahead, []
        jump = run[0][0] - self._newest_t
        if jump > cfg.window_s:
            self._restart(run[0][0], f"stamps jumped ahead {jump:.1f} s (outage or clock jump)")
            self._newest_t = -math.inf
        out = []
        for t, h in run:
            out.extend(self._push_in_order(t, h))
        return out

    def _stuck(self, t_s: float, h_m: float) -> bool:
        """The run of one repeated value (5a) is longer than a real sea makes it."""
        value, since, count = self._same
        if h_m != value:
            self._same = (h_m, t_s, 1)
            return False
        self._same = (value, since, count + 1)
        return count + 1 >= STUCK_MIN_SAMPLES and t_s - since > self.config.stuck_after_s

    def _push_in_order(self, t_s: float, h_m: float) -> list:
        cfg = self.config
        if self._stuck(t_s, h_m):
            self._newest_t = t_s
            self._reject("stuck", t_s)
            return []
        if self._t and t_s - self._t[-1] > cfg.restart_gap_s:
            # a long outage: a fit across the hole is not trustworthy, start afresh
            stuck = self.rejected_since_accept["stuck"]
            self._restart(t_s, f"outage of {t_s - self._t[-1]:.1f} s" + (
                f" ({stuck} samples of a frozen sensor rejected)" if stuck else ""))
        self._newest_t = t_s
        why, physical = self._suspicion(t_s, h_m)
        if why:
            self._suspects.append((t_s, h_m, why, physical))
            if len(self._suspects) <= cfg.max_spike_samples:
                return []
            run = [(t, h) for t, h, _, _ in self._suspects]
            if any(p for *_, p in self._suspects):
                if not self._run_is_consistent(run):
                    # garbage, not a step: keep rejecting, oldest first
                    t0, _, why0, _ = self._suspects.pop(0)
                    self._reject(why0, t0)
                    return []
                step = float(np.median([h for _, h in run])) - self._h[-1]
                self._restart(run[0][0], f"heave stepped {step:+.2f} m (sensor bias step?)")
            # a long run is a real change (of sea state, or of the sensor's level): accept it
            self._suspects = []
            for t, h in run:
                self._accept(t, h)
            self._robust_age = 1 << 30
            return run
        for t, _, why0, _ in self._suspects:
            self._reject(why0, t)
        self._suspects = []
        self._accept(t_s, h_m)
        return [(t_s, h_m)]

    # ---- queries -------------------------------------------------------------
    @property
    def newest_stamp_s(self) -> float:
        return self._newest_t

    @property
    def newest_accepted_s(self) -> float:
        return self._t[-1] if self._t else math.nan

    @property
    def sample_count(self) -> int:
        return len(self._t)

    def samples(self):
        """Accepted samples in the window as two arrays (t [s], h [m])."""
        return (np.fromiter(self._t, float, len(self._t)),
                np.fromiter(self._h, float, len(self._h)))

    def rejected_counts(self) -> tuple:
        """((reason, count), ...) of the rejections since start, non-zero ones only."""
        return tuple((k, v) for k, v in self.rejected_by_reason.items() if v)

    def sensor_note(self) -> str:
        """Faults of the VALUES seen since the last accepted sample, in words ('' when none):
        a frozen sensor, NaN/inf, impossible heave, physically impossible motion."""
        bad = self.rejected_since_accept
        notes = []
        value, since, _ = self._same
        if bad["stuck"]:
            notes.append(f"heave stuck at {value:.3f} m since {since:.1f} s ({bad['stuck']} "
                         "samples rejected: sensor frozen?)")
        if bad["nonfinite"]:
            notes.append(f"{bad['nonfinite']} samples NaN/inf")
        if bad["out_of_range"]:
            notes.append(f"{bad['out_of_range']} samples beyond +-{self.config.max_abs_heave_m:g} m"
                         " (units?)")
        motion = sum(bad[k] for k in ("rate", "acceleration", "spike"))
        if motion:
            notes.append(f"{motion} samples of impossible motion (rate, acceleration, spike)")
        return "; ".join(notes)

    def stamp_note(self) -> str:
        """A stamp fault seen since the last accepted sample, in words ('' when none)."""
        bad = {k: self.rejected_since_accept[k] for k in STAMP_REASONS
               if self.rejected_since_accept[k]}
        notes = []
        if bad.get("bad_stamp"):
            notes.append(f"{bad['bad_stamp']} samples stamped zero (sensor clock not set?)")
        if bad.get("duplicate"):
            notes.append(f"{bad['duplicate']} samples repeat stamp "
                         f"{self.last_rejected_stamp_s:.3f} s (stamps not advancing)")
        if bad.get("out_of_order"):
            notes.append(f"{bad['out_of_order']} samples stamped before the newest "
                         f"({self._newest_t:.3f} s)")
        if bad.get("stamp_outlier"):
            notes.append(f"{bad['stamp_outlier']} far-off stamps rejected")
        if self._ahead:
            notes.append(f"{len(self._ahead)} samples stamped {self._ahead[0][0] - self._newest_t:.1f}"
                         " s ahead held until the clock jump is confirmed")
        return "; ".join(notes)


@dataclass
class Decimator:
    """High-rate heave (motion reference units send 100-1000 Hz) thinned before screening.

    When the stream is faster than ``max_rate_hz`` (the median of its recent spacings is
    shorter than ``1 / max_rate_hz``), the first sample of every ``1 / max_rate_hz`` bin of
    data time passes at once (no added latency) and the others are counted as ``decimated``;
    a slower stream passes whole (so bad samples between good ones are still screened).  Samples missing from the stream (lost in transport: a stamp gap of k
    nominal periods, the nominal period the median of the recent spacings) are counted as
    ``lost``.  Heave lives below 0.5 Hz, so 25 Hz keeps every feature the estimator and the
    model use, and a node's callback stays cheap at 1000 Hz.

    A stamp that jumps by more than ``JUMP_S`` (forward or back) is passed to the screen but
    not followed until ``JUMP_CONFIRM`` samples continue from it: one far-future stamp (a bad
    clock) would otherwise hold the data clock there, every later sample would look out of
    order and pass unthinned for the rest of the run, and the jump would count as millions of
    ``lost`` samples.  A real outage or clock jump is followed once the samples after it agree.
    """

    JUMP_S = 10.0               # [s] a stamp this far from the last one is held until confirmed
    JUMP_CONFIRM = 8            # samples continuing from a jump that make it the stream's time
    RATE_CHANGE_SAMPLES = 8     # equal long spacings in a row that make a new nominal rate

    max_rate_hz: float = 25.0

    def __post_init__(self):
        if not (math.isfinite(self.max_rate_hz) and self.max_rate_hz > 0):
            raise ValueError(f"max_rate_hz must be a finite number > 0, got {self.max_rate_hz!r}")
        self.bin_s = 1.0 / self.max_rate_hz
        self.received = 0
        self.decimated = 0
        self.lost = 0
        self._bin_end = -math.inf
        self._last_t = math.nan
        self._dts: deque = deque(maxlen=64)
        self._nominal = math.nan
        self._age = 0
        self._jump: list = []                             # stamps continuing from a jump
        self._long: deque = deque(maxlen=self.RATE_CHANGE_SAMPLES)  # long gaps in a row

    def _held_jump(self, t_s: float) -> bool:
        """True while ``t_s`` is part of an unconfirmed jump (module docstring)."""
        if not math.isfinite(self._last_t) or abs(t_s - self._last_t) <= self.JUMP_S:
            self._jump.clear()
            return False
        if self._jump and not 0.0 < t_s - self._jump[-1] <= self.JUMP_S:
            self._jump.clear()                            # not a continuation: a new candidate
        self._jump.append(t_s)
        if len(self._jump) < self.JUMP_CONFIRM:
            return True
        # confirmed: the stream's time is now there (an outage forward counts its lost samples)
        first = self._jump[0]
        if first > self._last_t and math.isfinite(self._nominal):
            self.lost += int(round((first - self._last_t) / self._nominal)) - 1
        self._last_t = self._jump[-2]
        self._bin_end = -math.inf
        self._jump.clear()
        return False

    def push(self, t_s: float, h_m: float) -> bool:
        """True when the sample is to be screened, False when it is thinned out."""
        self.received += 1
        if not math.isfinite(t_s):
            return True                                   # the screen counts it
        if self._held_jump(t_s):
            return True                                   # the screen judges it
        newer = not math.isfinite(self._last_t) or t_s > self._last_t
        if math.isfinite(self._last_t) and t_s > self._last_t:
            dt = t_s - self._last_t
            if math.isfinite(self._nominal) and dt > 1.5 * self._nominal:
                k = int(round(dt / self._nominal)) - 1
                self.lost += k
                self._long.append((dt, k))                # (the last RATE_CHANGE_SAMPLES)
                spacings = [d for d, _ in self._long]
                if len(self._long) == self.RATE_CHANGE_SAMPLES and \
                        max(spacings) <= 1.2 * min(spacings):
                    # as many equal long spacings in a row: the stream slowed down (a sensor
                    # switched from 1000 Hz to 10 Hz), not lost samples; its new nominal spacing
                    self.lost -= sum(k for _, k in self._long)
                    self._nominal = float(np.median(spacings))
                    self._dts.clear()
                    self._dts.extend(spacings)
                    self._age = 0
                    self._long.clear()
            else:
                self._long.clear()
                self._dts.append(dt)
                self._age += 1
                if self._age >= 16 or not math.isfinite(self._nominal) and len(self._dts) >= 8:
                    self._nominal = float(np.median(np.fromiter(self._dts, float, len(self._dts))))
                    self._age = 0
        if newer:
            self._last_t = t_s
        else:
            return True                                   # duplicate / out of order: screened
        fast = math.isfinite(self._nominal) and self._nominal < self.bin_s
        if fast and self._bin_end - self.bin_s < t_s < self._bin_end and math.isfinite(h_m):
            self.decimated += 1
            return False
        if t_s >= self._bin_end:
            self._bin_end = t_s + self.bin_s
        return True

    def counts(self) -> tuple:
        """(('decimated', n), ('lost', n)) of the non-zero ones."""
        return tuple((k, v) for k, v in (("decimated", self.decimated), ("lost", self.lost)) if v)


class ScreenedFollower:
    """One stream of screened samples out of ``heave/screened``, for the simulator node.

    A second monitor in the namespace publishes its own screened copy of the same sensor on the
    same topic.  Its window ``epoch`` differs as soon as either suite has seen a discontinuity
    (a level step, a clock jump, an outage), and every epoch change holds the model and forgets
    its mean, so the interleaved copies froze this suite's riser model for as long as both ran
    (seen live, 2026-12-24).  The follower keeps the epoch it follows.  Another epoch is taken
    once the followed one has gone quiet: ``adopt_after_samples`` samples of other epochs in a
    row, or ``adopt_after_s`` of wall time without a followed sample (this suite's own restart:
    its old epoch stops at once; a second suite's copies stay interleaved with it).  Within the
    epoch only samples later than the last one taken pass (a second copy, a late one).
    """

    def __init__(self, adopt_after_samples: int = 50, adopt_after_s: float = 2.0):
        self.adopt_after_samples = int(adopt_after_samples)
        self.adopt_after_s = float(adopt_after_s)
        self.epoch: int | None = None
        self.last_t_s = -math.inf        # newest stamp taken in the followed epoch
        self.last_wall_s = -math.inf     # wall time it arrived
        self.others_in_a_row = 0
        self.ignored = 0                 # samples of another stream, or repeated (diagnostics)

    def take(self, t_s: float, epoch: int, wall_s: float) -> bool:
        """Whether the sample (stamp ``t_s`` of window ``epoch``, arrived at wall time
        ``wall_s``, monotonic) is the followed stream's next one."""
        if epoch != self.epoch and self.epoch is not None:
            self.others_in_a_row += 1
            if self.others_in_a_row < self.adopt_after_samples and \
                    wall_s - self.last_wall_s <= self.adopt_after_s:
                self.ignored += 1
                return False
        if epoch != self.epoch:
            self.epoch, self.last_t_s = epoch, -math.inf
        self.others_in_a_row = 0
        if not t_s > self.last_t_s:
            self.ignored += 1
            return False
        self.last_t_s, self.last_wall_s = t_s, wall_s
        return True
