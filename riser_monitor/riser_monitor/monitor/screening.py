"""Sample screening of the heave stream: what may enter the estimator's window (and the model).

Screening (``SampleScreen.push``), in this order, every rejection counted by reason:

1. non-finite time or heave (NaN/inf)                                -> ``nonfinite``
2. ``|h| > max_abs_heave_m`` (physically impossible heave)            -> ``out_of_range``
3. stamp not later than the newest stamp seen (duplicate/out-of-order) -> ``duplicate`` /
   ``out_of_order``
4. spike: ``|h - median| > spike_threshold * 1.4826 MAD`` over the accepted window
   (robust, Hampel-type) AND a leap there from the last accepted sample of more than half
   that deviation (a building sea state creeps out of the band, a spike leaps).  A *run* of
   at most ``max_spike_samples`` suspects followed by a normal sample is rejected; a longer run is a genuine change of sea state, and the
   suspects are accepted (late, in order).  A sine never trips the test (its largest
   deviation is 1.41 MAD); Gaussian seas trip it once in ~1e9 samples at the default 6.

Rejected samples never enter any fit.  Everything is deterministic (no clocks, no randomness).
"""
from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass
from typing import Any

import numpy as np

REJECT_REASONS = ("nonfinite", "out_of_range", "duplicate", "out_of_order", "spike")


@dataclass
class SampleScreen:
    """Screened sliding window of accepted heave samples.

    ``config`` carries the screening settings of ``HeaveEstimatorConfig`` (``window_s``,
    ``max_abs_heave_m``, ``spike_threshold``, ``max_spike_samples``, ``min_spike_reference``).
    ``push(t_s, h_m)`` returns the samples that became accepted by it.
    """

    config: Any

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
