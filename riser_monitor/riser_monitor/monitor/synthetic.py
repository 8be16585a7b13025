"""Synthetic platform heave: harmonic, harmonic + noise, irregular (JONSWAP) and scenarios
(the sources of the synthetic_heave node, the demo, the sample bags and the tests).

Heave ``h(t)`` is positive UP [m] (REP 103); the paper's harmonic heave (eq. 2) is
``h(t) = a sin(Omega t)`` in this convention.  Every source is a deterministic function of
time (``heave_m(t)``, vectorized), so a publisher, a test and a benchmark that sample the
same times get the same numbers; measurement noise is added by ``sample(t)`` from a seeded
generator.

Irregular sea: the JONSWAP wave-elevation spectrum (Hasselmann et al. 1973; DNV-RP-C205
section 3.5.5) with significant wave height H_s, peak period T_p and peak enhancement
gamma, passed through the heave response amplitude operator (RAO) of a floating platform
modelled as a damped single-degree-of-freedom oscillator,

    |RAO(omega)| = 1 / sqrt((1 - r^2)^2 + (2 zeta r)^2),   r = omega / omega_n,

which tends to 1 (the platform follows long waves) below its heave natural frequency and
filters short waves above it.  The heave record is a random-phase sum of components,
``h(t) = sum_i A_i sin(omega_i t + phi_i)`` with ``A_i = sqrt(2 S_hh(omega_i) d omega)``.

Scenario: a piecewise-linear schedule of (a, Omega) knots; the phase
``theta(t) = int Omega dt`` is integrated exactly, so frequency ramps never jump in phase.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..physics.model.spectra import heave_rao, jonswap_spectrum


def _check_positive(obj, *names):
    for name in names:
        v = getattr(obj, name)
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or v <= 0:
            raise ValueError(f"{name} must be a finite number > 0, got {v!r}")


def _check_non_negative(obj, *names):
    for name in names:
        v = getattr(obj, name)
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or v < 0:
            raise ValueError(f"{name} must be a finite number >= 0, got {v!r}")


class HeaveSource:
    """Base class: a deterministic heave history ``heave_m(t)`` plus seeded sensor noise."""

    noise_std_m: float = 0.0
    seed: int = 0

    def heave_m(self, t_s):
        raise NotImplementedError

    def make_rng(self) -> np.random.Generator:
        return np.random.default_rng(self.seed)

    def sample(self, t_s, rng: np.random.Generator | None = None):
        """Measured heave at ``t_s``: the true heave plus Gaussian noise of ``noise_std_m``."""
        h = np.asarray(self.heave_m(t_s), dtype=float)
        if self.noise_std_m > 0.0:
            rng = rng if rng is not None else self.make_rng()
            h = h + rng.normal(0.0, self.noise_std_m, size=h.shape)
        return h


@dataclass(frozen=True, kw_only=True)
class HarmonicHeave(HeaveSource):
    """h(t) = mean + a sin(Omega t + phase) (paper eq. 2 with heave positive up)."""

    amplitude_m: float = 1.0          # a [m]
    frequency_rad_s: float = 1.0      # Omega [rad/s]
    phase_rad: float = 0.0            # [rad]
    mean_m: float = 0.0               # [m]
    noise_std_m: float = 0.0          # [m] sensor noise std (0 = clean)
    seed: int = 0                     # [-] noise generator seed

    def __post_init__(self):
        _check_non_negative(self, "amplitude_m", "noise_std_m")
        _check_positive(self, "frequency_rad_s")

    def heave_m(self, t_s):
        t = np.asarray(t_s, dtype=float)
        return self.mean_m + self.amplitude_m * np.sin(self.frequency_rad_s * t + self.phase_rad)


@dataclass(frozen=True, kw_only=True)
class IrregularHeave(HeaveSource):
    """Irregular heave: JONSWAP sea through a 1-DOF heave RAO, random-phase superposition."""

    hs_m: float = 4.0                 # H_s [m], significant wave height of the SEA
    tp_s: float = 12.0                # T_p [s], spectral peak period
    gamma: float = 3.3                # [-] JONSWAP peak enhancement
    rao_natural_period_s: float = 25.0   # [s] platform heave natural period (deep-draft semi/spar)
    rao_damping_ratio: float = 0.2    # [-]
    components: int = 256             # [-] number of harmonic components
    min_frequency_rad_s: float = 0.1  # [rad/s]
    max_frequency_rad_s: float = 2.5  # [rad/s]
    noise_std_m: float = 0.0          # [m]
    seed: int = 0                     # [-] seeds phases, frequency jitter and noise
    _omega: np.ndarray = field(init=False, repr=False, compare=False)
    _amp: np.ndarray = field(init=False, repr=False, compare=False)
    _phase: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        _check_positive(self, "hs_m", "tp_s", "gamma", "rao_natural_period_s",
                        "min_frequency_rad_s", "max_frequency_rad_s")
        _check_non_negative(self, "rao_damping_ratio", "noise_std_m")
        if not isinstance(self.components, int) or self.components < 8:
            raise ValueError(f"components must be an integer >= 8, got {self.components!r}")
        if self.max_frequency_rad_s <= self.min_frequency_rad_s:
            raise ValueError("max_frequency_rad_s must exceed min_frequency_rad_s")
        rng = np.random.default_rng([self.seed, 1])
        n = self.components
        d_om = (self.max_frequency_rad_s - self.min_frequency_rad_s) / n
        # one component per band, at a jittered frequency: the record does not repeat
        omega = self.min_frequency_rad_s + (np.arange(n) + rng.uniform(0.1, 0.9, n)) * d_om
        s_hh = self.heave_spectrum(omega)
        object.__setattr__(self, "_omega", omega)
        object.__setattr__(self, "_amp", np.sqrt(2.0 * s_hh * d_om))
        object.__setattr__(self, "_phase", rng.uniform(0.0, 2.0 * math.pi, n))

    def heave_spectrum(self, omega_rad_s):
        """S_hh(omega) = |RAO|^2 S_eta(omega) [m^2 s/rad]."""
        return (heave_rao(omega_rad_s, self.rao_natural_period_s, self.rao_damping_ratio) ** 2
                * jonswap_spectrum(omega_rad_s, self.hs_m, self.tp_s, self.gamma))

    @property
    def heave_std_m(self) -> float:
        """Standard deviation of the synthesized heave [m] (exact for the component sum)."""
        return float(math.sqrt(0.5 * float(self._amp @ self._amp)))

    @property
    def peak_frequency_rad_s(self) -> float:
        """Peak of the heave spectrum S_hh [rad/s] (differs from 2 pi / T_p through the RAO)."""
        grid = np.linspace(self.min_frequency_rad_s, self.max_frequency_rad_s, 20001)
        return float(grid[np.argmax(self.heave_spectrum(grid))])

    def heave_m(self, t_s):
        t = np.asarray(t_s, dtype=float)
        flat = t.reshape(-1)
        out = np.empty(flat.size)
        step = 4096
        for i in range(0, flat.size, step):     # bounded memory for long records
            blk = flat[i:i + step]
            out[i:i + step] = np.sin(np.outer(blk, self._omega) + self._phase) @ self._amp
        return out.reshape(t.shape) if t.ndim else float(out[0])


@dataclass(frozen=True)
class ScenarioKnot:
    """Sea state reached at ``time_s`` (linear ramps between knots, held after the last)."""

    time_s: float            # [s]
    amplitude_m: float       # a [m]
    frequency_rad_s: float   # Omega [rad/s]


@dataclass(frozen=True, kw_only=True)
class ScenarioHeave(HeaveSource):
    """h(t) = a(t) sin(theta(t)), theta' = Omega(t); a and Omega piecewise linear in t."""

    knots: tuple = ()                 # ScenarioKnot, strictly increasing time_s
    noise_std_m: float = 0.0          # [m]
    seed: int = 0

    def __post_init__(self):
        if len(self.knots) < 1:
            raise ValueError("knots must hold at least one ScenarioKnot")
        times = [k.time_s for k in self.knots]
        if any(b <= a for a, b in zip(times, times[1:])):
            raise ValueError("knots: time_s must be strictly increasing")
        for k in self.knots:
            if k.amplitude_m < 0 or k.frequency_rad_s <= 0:
                raise ValueError(f"knot at {k.time_s} s: amplitude_m must be >= 0 and "
                                 "frequency_rad_s > 0")
        _check_non_negative(self, "noise_std_m")

    def _arrays(self):
        t = np.array([k.time_s for k in self.knots], dtype=float)
        a = np.array([k.amplitude_m for k in self.knots], dtype=float)
        w = np.array([k.frequency_rad_s for k in self.knots], dtype=float)
        # phase at the knots: exact integral of the piecewise-linear Omega
        theta = np.concatenate(([0.0], np.cumsum(0.5 * (w[1:] + w[:-1]) * np.diff(t))))
        return t, a, w, theta

    def sea_state(self, t_s):
        """(a(t) [m], Omega(t) [rad/s]) of the schedule."""
        t, a, w, _ = self._arrays()
        tt = np.asarray(t_s, dtype=float)
        return np.interp(tt, t, a), np.interp(tt, t, w)

    def heave_m(self, t_s):
        t, a, w, theta = self._arrays()
        tt = np.asarray(t_s, dtype=float)
        i = np.clip(np.searchsorted(t, tt, side="right") - 1, 0, t.size - 1)
        tau = tt - t[i]
        slope = np.zeros_like(w)
        if t.size > 1:
            slope[:-1] = np.diff(w) / np.diff(t)
        before = tt < t[0]
        slope_i = np.where(before | (i == t.size - 1), 0.0, slope[i])
        th = theta[i] + w[i] * tau + 0.5 * slope_i * tau**2
        return np.interp(tt, t, a) * np.sin(th)


def build_up_scenario(*, hold_s: float = 300.0, ramp_s: float = 300.0, noise_std_m: float = 0.0,
                      seed: int = 0) -> ScenarioHeave:
    """A sea state that builds up from safe to local buckling (paper Figs. 5, 6-10):

    stable (a = 0.5 m, Omega = 1.6 rad/s) -> classical parametric resonance (3.0 m, 1.6 rad/s,
    Fig. 6) -> super-critical local dynamic buckling (4.5 m, 1.5 rad/s, Fig. 10); each state
    held ``hold_s`` after a ``ramp_s`` linear ramp.
    """
    k = [ScenarioKnot(0.0, 0.5, 1.6), ScenarioKnot(hold_s, 0.5, 1.6),
         ScenarioKnot(hold_s + ramp_s, 3.0, 1.6), ScenarioKnot(2 * hold_s + ramp_s, 3.0, 1.6),
         ScenarioKnot(2 * hold_s + 2 * ramp_s, 4.5, 1.5)]
    return ScenarioHeave(knots=tuple(k), noise_std_m=noise_std_m, seed=seed)


SCENARIOS = {"build_up": build_up_scenario}


def make_source(kind: str, **kw) -> HeaveSource:
    """Source by name: ``harmonic``, ``harmonic_noise``, ``irregular`` or ``scenario``.

    Keyword arguments are the fields of the matching dataclass; ``scenario`` takes
    ``scenario=<name in SCENARIOS>`` plus that function's keywords.
    """
    if kind == "harmonic":
        kw.pop("noise_std_m", None)
        return HarmonicHeave(**kw)
    if kind == "harmonic_noise":
        return HarmonicHeave(**kw)
    if kind == "irregular":
        return IrregularHeave(**kw)
    if kind == "scenario":
        name = kw.pop("scenario", "build_up")
        if name not in SCENARIOS:
            raise ValueError(f"unknown scenario {name!r}; known: {sorted(SCENARIOS)}")
        return SCENARIOS[name](**kw)
    raise ValueError(f"unknown heave source {kind!r}; known: harmonic, harmonic_noise, "
                     "irregular, scenario")
