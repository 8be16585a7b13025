"""The riser model's drive limited to the band a platform can heave in.

A floating platform's heave has no energy above ~2.5 rad/s (wave periods above ~2.5 s, and
its heave RAO falls off faster still), while a sensor's noise, its quantization steps and the
corners of straight-line bridging over a dropout reach the sample rate (10 Hz: 31 rad/s).
Fed to the model as heave, that high-frequency content is parametric excitation of the
riser's high modes that no sea makes: white noise of 1 m on a 0.5 m sea drove the model to
1008 MPa (CRITICAL, 2026-12-24), 0.3 m of noise to a fatigue WARN, 1 m quantization steps on a
3 m sea to 424 MPa.  The drive is therefore passed through a Butterworth low-pass,

    H(s) = 1 / B_n(s / omega_c),   B_n the Butterworth polynomial of order n (4),

cutoff ``omega_c`` = ``drive_cutoff_rad_s`` (8 rad/s by default): |H| = 1 - 3e-4 at 3 rad/s
(the estimator's band), 4.4e-3 at 31 rad/s.  It delays the drive by its group delay (0.33 s
at the heave band for n = 4, 8 rad/s), which shifts the simulated response in time and
changes no amplitude statistic.

The filter is the continuous one, advanced EXACTLY from sample to sample for an input that
is linear between samples (the model's own interpolation of the drive; first-order hold):
with the state-space form x' = A x + B u, y = C x (``scipy.signal.butter(..., analog=True,
output="zpk")`` through ``zpk2ss``) and u' = (u_1 - u_0) / dt on the interval,

    [x; u; u'](t + dt) = expm(M dt) [x; u; u'](t),   M = [[A, B, 0], [0, 0, 1], [0, 0, 0]],

so uneven stamps, gaps and rate changes need no resampling (expm cached per spacing).  A
(re)start puts the state at rest on the first value (x = -A^-1 B u).  Offline and live run the
same samples through it (monitor/chain.py ``SimulatorStage``).
"""
from __future__ import annotations

import math
from collections import OrderedDict

import numpy as np
from scipy.linalg import expm
from scipy.signal import butter, zpk2ss

#: order of the Butterworth drive filter
DRIVE_FILTER_ORDER = 4


class DriveFilter:
    """Butterworth low-pass of order ``order`` at ``cutoff_rad_s`` on irregular samples."""

    def __init__(self, cutoff_rad_s: float, order: int = DRIVE_FILTER_ORDER):
        if not (math.isfinite(cutoff_rad_s) and cutoff_rad_s > 0.0):
            raise ValueError(f"cutoff_rad_s must be a finite number > 0, got {cutoff_rad_s!r}")
        self.cutoff_rad_s = float(cutoff_rad_s)
        a, b, c, d = zpk2ss(*butter(int(order), self.cutoff_rad_s, btype="low", analog=True,
                                    output="zpk"))
        self.a, self.b, self.c, self.d = a, b[:, 0], c[0], float(d[0, 0])
        n = a.shape[0]
        m = np.zeros((n + 2, n + 2))
        m[:n, :n] = a
        m[:n, n] = self.b
        m[n, n + 1] = 1.0
        self._m = m
        self._rest = -np.linalg.solve(a, self.b)        # state at rest per unit input
        self._steps: OrderedDict = OrderedDict()         # spacing -> (Phi, G0, G1)
        self.x = np.zeros(n)
        self.t = math.nan
        self.u = 0.0

    def gain(self, omega_rad_s: float) -> complex:
        """H(i omega) of the continuous filter (for checks)."""
        s = 1j * float(omega_rad_s)
        return complex(self.c @ np.linalg.solve(s * np.eye(self.a.shape[0]) - self.a, self.b)
                       + self.d)

    def reset(self, t_s: float, u: float) -> float:
        """Restart at rest on value ``u`` at time ``t_s``; returns the output (= u)."""
        self.x = self._rest * float(u)
        self.t, self.u = float(t_s), float(u)
        return float(self.c @ self.x + self.d * self.u)

    def _step(self, dt: float):
        key = round(dt, 9)
        got = self._steps.get(key)
        if got is None:
            e = expm(self._m * key)
            n = self.x.size
            got = (e[:n, :n], e[:n, n], e[:n, n + 1])
            self._steps[key] = got
            if len(self._steps) > 256:
                self._steps.popitem(last=False)
        return got

    def push(self, t_s: float, u: float) -> float:
        """The output at ``t_s`` for input ``u`` there (linear from the previous sample)."""
        t_s, u = float(t_s), float(u)
        if not math.isfinite(self.t):
            return self.reset(t_s, u)
        dt = t_s - self.t
        if dt > 0.0:
            phi, g0, g1 = self._step(dt)
            self.x = phi @ self.x + g0 * self.u + g1 * ((u - self.u) / dt)
        self.t, self.u = t_s, u
        return float(self.c @ self.x + self.d * u)
