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

Measured spectrum (``SpectrumHeave``): the same random-phase sum over a spectrum read from a
file of (frequency, density) pairs, e.g. a wave buoy's spectral file (``read_spectrum_file``:
frequency [Hz] and density [m^2/Hz] by default, or [rad/s] and [m^2 s/rad]), optionally scaled
to a significant height and passed through the RAO.

Storm (``StormHeave``): H_s(t) and T_p(t) build up and decay (piecewise linear knots over
hours); the components keep their frequencies and phases and their amplitudes follow the
local JONSWAP spectrum, ``h(t) = sum_i A_i(t) sin(omega_i t + phi_i)``,
``A_i(t) = sqrt(2 S_hh(omega_i; H_s(t), T_p(t)) d omega)``: locally stationary as long as the
sea changes slowly against the record length.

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


def read_spectrum_file(path, *, frequency_unit: str = "hz") -> tuple[np.ndarray, np.ndarray]:
    """(omega [rad/s], S [m^2 s/rad]) from a text file of two columns: frequency, density.

    Whitespace or comma separated, ``#`` comments and a non-numeric header line skipped.
    ``frequency_unit``: ``hz`` (density per Hz, the buoy convention: S_omega = S_f / 2 pi) or
    ``rad_s`` (already per rad/s).  Frequencies must increase strictly, densities be >= 0.
    """
    if frequency_unit not in ("hz", "rad_s"):
        raise ValueError(f"frequency_unit must be 'hz' or 'rad_s', got {frequency_unit!r}")
    rows = []
    with open(path, encoding="utf-8") as f:
        for lineno, line in enumerate(f, 1):
            line = line.split("#", 1)[0].strip()
            if not line:
                continue
            parts = line.replace(",", " ").split()
            try:
                vals = [float(x) for x in parts[:2]]
            except ValueError:
                if not rows:
                    continue                  # a header line
                raise ValueError(f"{path}:{lineno}: not two numbers: {line!r}") from None
            if len(vals) < 2:
                raise ValueError(f"{path}:{lineno}: need two columns (frequency, density)")
            rows.append(vals)
    if len(rows) < 3:
        raise ValueError(f"{path}: need at least 3 (frequency, density) rows, got {len(rows)}")
    arr = np.asarray(rows)
    f, d = arr[:, 0], arr[:, 1]
    if not (np.all(np.isfinite(arr)) and np.all(np.diff(f) > 0) and f[0] >= 0 and np.all(d >= 0)):
        raise ValueError(f"{path}: frequencies must increase strictly from >= 0 and densities be "
                         "finite and >= 0")
    if frequency_unit == "hz":
        return 2.0 * math.pi * f, d / (2.0 * math.pi)
    return f, d


@dataclass(frozen=True, kw_only=True)
class SpectrumHeave(HeaveSource):
    """Irregular heave from a given (e.g. measured) spectrum, random-phase superposition."""

    omega_rad_s: tuple = ()           # [rad/s] increasing
    density_m2_s_rad: tuple = ()      # [m^2 s/rad] wave (through_rao) or heave spectrum
    hs_m: float = 0.0                 # [m] scale the given spectrum to this H_s (0 = as given)
    through_rao: bool = False         # [-] the spectrum is of waves: apply the heave RAO
    rao_natural_period_s: float = 25.0   # [s]
    rao_damping_ratio: float = 0.2    # [-]
    components: int = 256             # [-]
    noise_std_m: float = 0.0          # [m]
    seed: int = 0                     # [-]
    _omega: np.ndarray = field(init=False, repr=False, compare=False)
    _amp: np.ndarray = field(init=False, repr=False, compare=False)
    _phase: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        om = np.asarray(self.omega_rad_s, dtype=float)
        dens = np.asarray(self.density_m2_s_rad, dtype=float)
        if om.size < 3 or om.shape != dens.shape or np.any(np.diff(om) <= 0) or np.any(dens < 0):
            raise ValueError("omega_rad_s (increasing) and density_m2_s_rad (>= 0) must be "
                             "arrays of equal length >= 3")
        _check_non_negative(self, "hs_m", "noise_std_m", "rao_damping_ratio")
        _check_positive(self, "rao_natural_period_s")
        if not isinstance(self.components, int) or self.components < 8:
            raise ValueError(f"components must be an integer >= 8, got {self.components!r}")
        rng = np.random.default_rng([self.seed, 2])
        n = self.components
        lo, hi = float(om[0]), float(om[-1])
        d_om = (hi - lo) / n
        omega = lo + (np.arange(n) + rng.uniform(0.1, 0.9, n)) * d_om
        amp = np.sqrt(2.0 * np.interp(omega, om, dens) * d_om)
        if self.hs_m > 0:                   # H_s of the given spectrum (the sea's, before the RAO)
            m0 = 0.5 * float(amp @ amp)
            if m0 <= 0:
                raise ValueError("the spectrum carries no variance")
            amp = amp * (self.hs_m / (4.0 * math.sqrt(m0)))
        if self.through_rao:
            amp = amp * heave_rao(omega, self.rao_natural_period_s, self.rao_damping_ratio)
        object.__setattr__(self, "_omega", omega)
        object.__setattr__(self, "_amp", amp)
        object.__setattr__(self, "_phase", rng.uniform(0.0, 2.0 * math.pi, n))

    @classmethod
    def from_file(cls, path, *, frequency_unit: str = "hz", **kw) -> "SpectrumHeave":
        om, dens = read_spectrum_file(path, frequency_unit=frequency_unit)
        return cls(omega_rad_s=tuple(om), density_m2_s_rad=tuple(dens), **kw)

    @property
    def heave_std_m(self) -> float:
        return float(math.sqrt(0.5 * float(self._amp @ self._amp)))

    @property
    def peak_frequency_rad_s(self) -> float:
        """Peak of the (scaled, RAO-filtered) heave spectrum on the given grid [rad/s]."""
        om = np.asarray(self.omega_rad_s, dtype=float)
        grid = np.linspace(om[0], om[-1], 20001)
        s = np.interp(grid, om, np.asarray(self.density_m2_s_rad, dtype=float))
        if self.through_rao:
            s = s * heave_rao(grid, self.rao_natural_period_s, self.rao_damping_ratio) ** 2
        return float(grid[np.argmax(s)])

    def heave_spectrum(self, omega_rad_s):
        """One-sided heave spectrum of the synthesized record (scaled, through the RAO) [m^2 s/rad]."""
        om = np.asarray(self.omega_rad_s, dtype=float)
        w = np.asarray(omega_rad_s, dtype=float)
        s = np.interp(w, om, np.asarray(self.density_m2_s_rad, dtype=float), left=0.0, right=0.0)
        if self.hs_m > 0:
            s = s * (self.hs_m / 4.0) ** 2 / float(np.trapezoid(
                np.asarray(self.density_m2_s_rad, dtype=float), om))
        if self.through_rao:
            s = s * heave_rao(w, self.rao_natural_period_s, self.rao_damping_ratio) ** 2
        return s

    def heave_m(self, t_s):
        t = np.asarray(t_s, dtype=float)
        flat = t.reshape(-1)
        out = np.empty(flat.size)
        for i in range(0, flat.size, 4096):
            blk = flat[i:i + 4096]
            out[i:i + 4096] = np.sin(np.outer(blk, self._omega) + self._phase) @ self._amp
        return out.reshape(t.shape) if t.ndim else float(out[0])


@dataclass(frozen=True)
class StormKnot:
    """Sea state reached at ``time_s`` of a storm (linear between knots, held after the last)."""

    time_s: float            # [s]
    hs_m: float              # [m] significant wave height of the SEA
    tp_s: float              # [s] peak period


@dataclass(frozen=True, kw_only=True)
class StormHeave(HeaveSource):
    """A storm that builds and decays: locally JONSWAP heave with H_s(t), T_p(t) (module doc)."""

    knots: tuple = ()                 # StormKnot, strictly increasing time_s
    gamma: float = 3.3                # [-]
    rao_natural_period_s: float = 25.0   # [s]
    rao_damping_ratio: float = 0.2    # [-]
    components: int = 256             # [-]
    min_frequency_rad_s: float = 0.1  # [rad/s]
    max_frequency_rad_s: float = 2.5  # [rad/s]
    knot_step_s: float = 60.0         # [s] spacing of the amplitude table (interpolated between)
    noise_std_m: float = 0.0          # [m]
    seed: int = 0                     # [-]
    _omega: np.ndarray = field(init=False, repr=False, compare=False)
    _phase: np.ndarray = field(init=False, repr=False, compare=False)
    _table_t: np.ndarray = field(init=False, repr=False, compare=False)
    _table_amp: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        if len(self.knots) < 1:
            raise ValueError("knots must hold at least one StormKnot")
        times = [k.time_s for k in self.knots]
        if any(b <= a for a, b in zip(times, times[1:])):
            raise ValueError("knots: time_s must be strictly increasing")
        for k in self.knots:
            if not (k.hs_m >= 0 and k.tp_s > 0):
                raise ValueError(f"knot at {k.time_s} s: hs_m must be >= 0 and tp_s > 0")
        _check_positive(self, "gamma", "rao_natural_period_s", "knot_step_s",
                        "min_frequency_rad_s", "max_frequency_rad_s")
        _check_non_negative(self, "rao_damping_ratio", "noise_std_m")
        rng = np.random.default_rng([self.seed, 3])
        n = self.components
        d_om = (self.max_frequency_rad_s - self.min_frequency_rad_s) / n
        omega = self.min_frequency_rad_s + (np.arange(n) + rng.uniform(0.1, 0.9, n)) * d_om
        tt = np.arange(times[0], times[-1] + self.knot_step_s, self.knot_step_s)
        hs, tp = self.sea_state(tt)
        rao2 = heave_rao(omega, self.rao_natural_period_s, self.rao_damping_ratio) ** 2
        amp = np.array([np.sqrt(2.0 * rao2 * jonswap_spectrum(omega, max(h, 1e-9), p, self.gamma)
                                * d_om) for h, p in zip(hs, tp)])
        object.__setattr__(self, "_omega", omega)
        object.__setattr__(self, "_phase", rng.uniform(0.0, 2.0 * math.pi, n))
        object.__setattr__(self, "_table_t", tt)
        object.__setattr__(self, "_table_amp", amp)

    def sea_state(self, t_s):
        """(H_s(t) [m], T_p(t) [s]) of the schedule."""
        t = np.array([k.time_s for k in self.knots])
        tt = np.asarray(t_s, dtype=float)
        return (np.interp(tt, t, [k.hs_m for k in self.knots]),
                np.interp(tt, t, [k.tp_s for k in self.knots]))

    def heave_std_m(self, t_s) -> np.ndarray:
        """Standard deviation of the local sea state's heave at ``t_s`` [m]."""
        a = self._amplitudes(np.atleast_1d(np.asarray(t_s, dtype=float)))
        return np.sqrt(0.5 * (a * a).sum(axis=1))

    def _amplitudes(self, t: np.ndarray) -> np.ndarray:
        tt = self._table_t
        x = np.clip((t - tt[0]) / self.knot_step_s, 0.0, tt.size - 1.0)
        i = np.minimum(x.astype(int), tt.size - 2) if tt.size > 1 else np.zeros(t.size, int)
        w = (x - i)[:, None] if tt.size > 1 else np.zeros((t.size, 1))
        j = np.minimum(i + 1, tt.size - 1)
        return (1.0 - w) * self._table_amp[i] + w * self._table_amp[j]

    def heave_m(self, t_s):
        t = np.asarray(t_s, dtype=float)
        flat = t.reshape(-1)
        out = np.empty(flat.size)
        for i in range(0, flat.size, 2048):
            blk = flat[i:i + 2048]
            out[i:i + 2048] = (np.sin(np.outer(blk, self._omega) + self._phase)
                               * self._amplitudes(blk)).sum(axis=1)
        return out.reshape(t.shape) if t.ndim else float(out[0])


def storm_scenario(*, peak_hs_m: float = 8.0, build_s: float = 4 * 3600.0,
                   hold_s: float = 2 * 3600.0, decay_s: float = 6 * 3600.0, calm_hs_m: float = 2.0,
                   calm_tp_s: float = 9.0, peak_tp_s: float = 14.0, gamma: float = 3.3,
                   noise_std_m: float = 0.0, seed: int = 0) -> StormHeave:
    """A storm: calm sea -> peak (H_s, T_p rising) over ``build_s``, held, decays over ``decay_s``."""
    k = (StormKnot(0.0, calm_hs_m, calm_tp_s), StormKnot(build_s, peak_hs_m, peak_tp_s),
         StormKnot(build_s + hold_s, peak_hs_m, peak_tp_s),
         StormKnot(build_s + hold_s + decay_s, calm_hs_m, calm_tp_s))
    return StormHeave(knots=k, gamma=gamma, noise_std_m=noise_std_m, seed=seed)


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


SCENARIOS = {"build_up": build_up_scenario, "storm": storm_scenario}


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
        path = kw.pop("spectrum_file", "")
        if path:
            unit = kw.pop("frequency_unit", "hz")
            keep = {k: v for k, v in kw.items() if k in ("hs_m", "rao_natural_period_s",
                                                          "rao_damping_ratio", "components",
                                                          "noise_std_m", "seed")}
            return SpectrumHeave.from_file(path, frequency_unit=unit, through_rao=True, **keep)
        kw.pop("frequency_unit", None)
        return IrregularHeave(**kw)
    if kind == "scenario":
        name = kw.pop("scenario", "build_up")
        if name not in SCENARIOS:
            raise ValueError(f"unknown scenario {name!r}; known: {sorted(SCENARIOS)}")
        return SCENARIOS[name](**kw)
    raise ValueError(f"unknown heave source {kind!r}; known: harmonic, harmonic_noise, "
                     "irregular, scenario")
