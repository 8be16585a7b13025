"""Dynamic equilibrium of the riser under harmonic heave (paper section 4, eqs. 20-21).

``dynamic_equilibrium`` runs the finite-difference simulator (``fdm.RiserSimulator``) from
the initial condition of eq. (20) under h(t) = a sin(Omega t) (heave positive up), window by
window, until the response envelope has settled or decayed, then reports the equilibrium:
maximum deflection along the riser and where, maximum bending stress sigma_b = E w'' D_o / 2
(eq. 21) and its utilisation against the yield stress, dominant response frequency, modal
content, and the regime (``classify``).

Settling detection (issue 12: it must not stop on a transient).  A window is a whole, even
number of heave periods, at least 60 s.  For every window the simulator's running maxima are
reset, so P_k = max over the window and over the riser of |w|.  The slowest time scale of the
approach to the dynamic equilibrium is

    T_slow = max(2 pi / omega_1,  tau),   tau = 1 / |ln|mu| Omega / (2 pi)|,

with omega_1 the lowest natural frequency and mu the largest Floquet multiplier of the
straight riser (``floquet.max_multiplier``, eq. 16): near a limit cycle that grows out of the
straight riser the envelope approaches its limit like exp(-t / tau) (Landau equation
dA/dt = sigma A - beta A^2 relaxes at the rate sigma).  Where the riser is statically
unstable at maximum set-down (local buckling) the modal multiplier is not converged (docs,
physics-stability section 5) and does not describe the pulse train: there tau is replaced by
the heave period.  The *settling span* is ``span_time_constants`` x T_slow (at least
``min_span_s``).  The last windows covering the span are split into ``blocks`` equal blocks
of whole windows (at least 2 each); the run is

* *settled* when the block means of P_k agree within the tolerance
  max(``settle_rtol``, z s_w sqrt(2 / n_b)) of the largest (s_w: pooled within-block relative
  standard deviation of P_k, n_b windows per block, z = ``noise_z``: an irregular pulse train
  settles in the statistical sense; a regular envelope (s_w ~ 0) must be flat to
  ``settle_rtol``).  The statistical allowance needs n_b >= ``MIN_NOISE_WINDOWS`` (4) windows
  per block (an irregular sequence is judged over at least 3 x 4 windows) and no significant
  linear trend over them (|slope| <= z x its standard error; ``envelope_trend``): with 2
  windows per block an irregular but still decaying train passed (issue 12, extensible
  A1 = 13.5e3 at (0.6 rad/s, 4.25 m), "settled" at 440 s).  For an exponential approach a span of 2 tau flat to 1 % leaves the
  envelope within 1.2 % of its limit.  A drift always shows as a spread of the block means
  larger than the within-block scatter, and a turning envelope (decay of the initial shape,
  then growth, the case of issue 12) as a middle block off the outer two;
* *decayed* when P_k < ``decay_tol_m`` and P_k < P_{k-1}, and the Floquet multiplier does not
  say the straight riser is unstable (a growing mode may still be hidden below the tolerance;
  this guard, like the one below, is not applied where the riser buckles statically at
  set-down, where the modal multiplier is not converged);
* at ``max_duration_s`` with ``settled = False`` otherwise (slow growth or decay near a
  stability boundary); if the envelope is then still falling (block mean down by more than
  1 % and the last window the smallest of the last 2 x ``tail_windows``) the regime is
  *stable*, unless the Floquet multiplier says the straight riser is unstable (a slowly growing
  mode, tau > max_duration_s, has not emerged from the decaying transient yet).

The equilibrium values are maxima over the last ``tail_windows`` windows (the initial
20 m deflection of eq. 20 never enters them).
"""
from __future__ import annotations

import functools
import math
import sys
from dataclasses import dataclass, field

import numpy as np
from scipy.linalg import eig_banded

from .classify import RegimeCriteria, buckling_check, classify_regime, silent_fraction
from .fdm import (DEFAULT_INITIAL_AMPLITUDE, DEFAULT_SCHEME, VALIDITY_SLOPE_SQUARED, Discretization,
                  RiserSimulator)
from ..model.params import RiserParams
from ..model.regime import Regime
from ..linear import floquet

DEFAULT_MAX_DURATION_S = 3000.0
DEFAULT_MODES = 20


@dataclass(frozen=True, eq=False)
class EquilibriumResult:
    """Dynamic equilibrium of one (Omega, a) case (SI units; equilibrium = last tail windows)."""

    omega_rad_s: float
    amplitude_m: float
    segments: int
    max_deflection_m: float             # max |w| over the riser in equilibrium
    max_deflection_depth_m: float       # z of that maximum (down from the top)
    max_bending_stress_pa: float        # max |sigma_b|, eq. (21)
    max_bending_stress_depth_m: float
    stress_utilization: float           # max_bending_stress_pa / params.yield_stress_pa
    dominant_frequency_rad_s: float     # spectral peak of w(0.5 L, t) in equilibrium (nan if decayed)
    frequency_ratio: float              # dominant_frequency / Omega (1/2 for first-order parametric)
    modal_content: tuple                # share of sum w^2 per mode 1..n_modes of the static operator
    dominant_mode: int                  # 1-based; 0 if decayed
    regime: Regime
    validity_exceeded: bool             # (dw/dz)^2 > 0.2 at any time of the run (sticky)
    validity_exceeded_in_equilibrium: bool
    max_slope_squared_equilibrium: float
    settled: bool                       # envelope settled (or decayed) before max_duration_s
    decayed: bool
    simulated_s: float
    window_s: float
    window_peaks_m: np.ndarray          # P_k for every window
    silent_fraction_09: float           # share of "silent" time at z = 0.9 L (sub/super-critical)
    slow_time_s: float                  # T_slow of the settling test [s] (module docstring)
    settling_span_s: float              # span over which the envelope had to be flat [s]
    floquet_multiplier: float           # max |mu| of the straight riser (default N) [-]
    compression_zone_work_share: float  # share of the tension-fluctuation work done where T_e < 0 at set-down
    bottom_tension_min_n: float         # T_0(L) + min T_d(L, t) over the cycle [N]
    statically_unstable_at_set_down: bool
    lowest_eigenvalue_set_down_per_s2: float
    # time series over the equilibrium span (for Figs. 6, 8, 11)
    time_s: np.ndarray = field(repr=False)
    deflection_mid_m: np.ndarray = field(repr=False)      # w(0.5 L, t)
    deflection_09_m: np.ndarray = field(repr=False)       # w(0.9 L, t)
    velocity_09_m_s: np.ndarray = field(repr=False)       # w_t(0.9 L, t)
    profile_time_s: np.ndarray = field(repr=False)        # profile snapshots (Figs. 7, 9, 10)
    profiles_m: np.ndarray = field(repr=False)
    z_m: np.ndarray = field(repr=False)
    envelope_m: np.ndarray = field(repr=False)            # max |w(z)| in equilibrium
    tension_work_j: np.ndarray = field(repr=False)        # work of T_d per segment (half nodes) [J]
    stress_envelope_pa: np.ndarray = field(repr=False)    # max |sigma_b(z)| in equilibrium

    def summary(self) -> dict:
        """Scalars only (for JSON / maps)."""
        return {
            "omega_rad_s": self.omega_rad_s, "amplitude_m": self.amplitude_m, "segments": self.segments,
            "max_deflection_m": self.max_deflection_m, "max_deflection_depth_m": self.max_deflection_depth_m,
            "max_bending_stress_pa": self.max_bending_stress_pa,
            "max_bending_stress_depth_m": self.max_bending_stress_depth_m,
            "stress_utilization": self.stress_utilization,
            "dominant_frequency_rad_s": self.dominant_frequency_rad_s,
            "frequency_ratio": self.frequency_ratio, "dominant_mode": self.dominant_mode,
            "modal_content": list(self.modal_content),
            "regime": self.regime.label, "regime_code": int(self.regime),
            "validity_exceeded": self.validity_exceeded,
            "validity_exceeded_in_equilibrium": self.validity_exceeded_in_equilibrium,
            "max_slope_squared_equilibrium": self.max_slope_squared_equilibrium,
            "settled": self.settled, "decayed": self.decayed, "simulated_s": self.simulated_s,
            "silent_fraction_09": self.silent_fraction_09,
            "slow_time_s": self.slow_time_s, "settling_span_s": self.settling_span_s,
            "floquet_multiplier": self.floquet_multiplier,
            "compression_zone_work_share": self.compression_zone_work_share,
            "bottom_tension_min_n": self.bottom_tension_min_n,
            "statically_unstable_at_set_down": self.statically_unstable_at_set_down,
        }


def static_modes(disc: Discretization, n_modes: int = DEFAULT_MODES):
    """Lowest natural frequencies [rad/s] and orthonormal mode vectors (interior nodes) of the
    straight riser with the static tension T_0 (discrete version of operator (7))."""
    ab = disc.stiffness_matrix_banded(disc.t0_half_n)
    n = min(n_modes, disc.segments - 1)
    lam, vec = eig_banded(ab, lower=False, select="i", select_range=(0, n - 1))
    return np.sqrt(np.maximum(lam, 0.0)), vec


def dominant_frequency(time_s: np.ndarray, signal: np.ndarray) -> float:
    """Frequency [rad/s] of the largest spectral peak (Hann window, 8x zero padding, no DC)."""
    x = np.asarray(signal, dtype=float)
    if x.size < 16 or not np.any(x):
        return float("nan")
    x = x - x.mean()
    dt = float(time_s[1] - time_s[0])
    nfft = 8 * x.size
    spec = np.abs(np.fft.rfft(x * np.hanning(x.size), nfft))
    freq = 2.0 * np.pi * np.fft.rfftfreq(nfft, dt)
    spec[freq < 2.0 * np.pi / (x.size * dt)] = 0.0
    return float(freq[int(np.argmax(spec))])


def window_length_s(omega_rad_s: float) -> tuple[float, int]:
    """(window [s], heave periods per window): an even number of periods, at least 60 s."""
    period = 2.0 * np.pi / omega_rad_s
    n = max(2, int(math.ceil(60.0 / period)))
    n += n % 2
    return n * period, n


@functools.lru_cache(maxsize=16)
def _hill_system(params: RiserParams) -> "floquet.HillSystem":
    return floquet.HillSystem(params)


@dataclass(frozen=True)
class SlowTimeScale:
    """Slowest time scale of the approach to the dynamic equilibrium (module docstring)."""

    lowest_mode_period_s: float          # 2 pi / omega_1 [s]
    floquet_multiplier: float            # max |mu| of the straight riser [-]
    growth_time_s: float                 # 1 / |ln|mu| Omega / 2 pi| [s] (inf at |mu| = 1)
    statically_unstable_at_set_down: bool
    slow_time_s: float                   # T_slow [s]


def slow_time_scale(params: RiserParams, omega_rad_s: float, amplitude_m: float,
                    statically_unstable_at_set_down: bool) -> SlowTimeScale:
    """T_slow = max(2 pi / omega_1, tau), tau from the Floquet multiplier of eq. (16); the heave
    period replaces tau where the riser buckles statically at set-down (module docstring)."""
    hs = _hill_system(params)
    mu = floquet.max_multiplier(params, omega_rad_s, amplitude_m, system=hs,
                                parallel=False).max_multiplier
    period = 2.0 * math.pi / omega_rad_s
    rate = abs(math.log(mu)) / period if (math.isfinite(mu) and mu > 0) else math.inf
    tau = 1.0 / rate if rate > 0 else math.inf
    t1 = 2.0 * math.pi / float(hs.omega_n[0])
    slow = max(t1, period if statically_unstable_at_set_down else tau)
    return SlowTimeScale(lowest_mode_period_s=t1, floquet_multiplier=float(mu), growth_time_s=tau,
                         statically_unstable_at_set_down=bool(statically_unstable_at_set_down),
                         slow_time_s=slow)


#: Windows per block the statistical (noise) allowance of the settling test needs (issue 12).
MIN_NOISE_WINDOWS = 4

#: Version of the settling rule (recorded in every equilibrium map's metadata).  1: the first
#: issue-12 rule (block means flat over 2 T_slow, noise allowance from 2 windows per block);
#: 2: the noise allowance needs >= ``MIN_NOISE_WINDOWS`` windows per block and no significant
#: linear trend (``envelope_trend``).  Maps made before version 1 carry no version.
SETTLING_RULE_VERSION = 2
SETTLING_RULE = ("window maxima in 3 blocks over max(300 s, 2 T_slow), T_slow = max(lowest mode "
                 "period, Floquet growth time; heave period where statically buckled at set-down): "
                 "block means agree within 1 %; irregular sequences: allowance 2 s_w sqrt(2/n_b) "
                 f"only with n_b >= {MIN_NOISE_WINDOWS} windows per block and no significant "
                 "linear trend (issue 12)")


def envelope_trend(values) -> tuple[float, float]:
    """(slope, standard error) of the least-squares line through ``values`` against their
    index (per window); standard error from the residuals (n - 2 degrees of freedom)."""
    y = np.asarray(values, dtype=float)
    n = y.size
    if n < 3:
        return 0.0, math.inf
    x = np.arange(n, dtype=float) - 0.5 * (n - 1)
    sxx = float(np.dot(x, x))
    slope = float(np.dot(x, y - y.mean())) / sxx
    resid = y - y.mean() - slope * x
    se = math.sqrt(float(np.dot(resid, resid)) / (n - 2) / sxx)
    return slope, se


def envelope_settled(peaks, window_s: float, span_s: float, *, rtol: float, blocks: int = 3,
                     noise_z: float = 2.0) -> tuple[bool, float, float]:
    """Block test of the window maxima P_k over the last ``span_s`` (module docstring).

    Returns (settled, spread, tolerance): spread = (max - min) / max of the block means.
    Not settled while fewer windows than the span needs have been run; an irregular sequence
    gets the statistical allowance only with >= ``MIN_NOISE_WINDOWS`` windows per block and
    no significant trend over them.
    """
    if not math.isfinite(span_s):
        return False, math.inf, rtol
    per_block = max(2, int(math.ceil(span_s / (blocks * window_s) - 1e-9)))
    need = per_block * blocks
    if len(peaks) < need + 1:            # the first window holds the initial shape (eq. 20)
        return False, math.inf, rtol
    irregular = irregular_sequence(peaks[-need:])
    if irregular and per_block < MIN_NOISE_WINDOWS:
        per_block = MIN_NOISE_WINDOWS
        need = per_block * blocks
        if len(peaks) < need + 1:
            return False, math.inf, rtol
        irregular = irregular_sequence(peaks[-need:])
    seq = np.asarray(peaks[-need:], dtype=float)
    tail = seq.reshape(blocks, per_block)
    means = tail.mean(axis=1)
    top = float(means.max())
    if top <= 0.0:
        return False, math.inf, rtol
    spread = float(means.max() - means.min()) / top
    tol = rtol
    if irregular:
        slope, se = envelope_trend(seq)
        if abs(slope) * need > rtol * top and abs(slope) > noise_z * se:
            return False, spread, rtol        # a significant drift over the span: not settled
        within = math.sqrt(float(np.mean(tail.var(axis=1, ddof=1)))) / top
        tol = max(rtol, noise_z * within * math.sqrt(2.0 / per_block))
    return spread <= tol, spread, tol


def irregular_sequence(values, min_turning_share: float = 0.4) -> bool:
    """True if the sequence turns (local max or min) at >= ``min_turning_share`` of its inner
    points: scatter (an i.i.d. sequence turns at 2/3 of them), not a transient (a decay, a
    growth or one turn of the envelope turns at most once)."""
    d = np.diff(np.asarray(values, dtype=float))
    if d.size < 3:
        return False
    turns = int(np.sum(d[:-1] * d[1:] < 0.0))
    return turns >= min_turning_share * (d.size - 1)


def dynamic_equilibrium(params: RiserParams, omega_rad_s: float, amplitude_m: float,
                        segments: int = 400, max_duration_s: float = DEFAULT_MAX_DURATION_S,
                        progress: bool = False, *, min_duration_s: float = 300.0,
                        settle_rtol: float = 0.01, tail_windows: int = 3,
                        span_time_constants: float = 2.0, min_span_s: float = 300.0,
                        noise_z: float = 2.0, settle_blocks: int = 3,
                        n_modes: int = DEFAULT_MODES, criteria: RegimeCriteria = RegimeCriteria(),
                        scheme: str = DEFAULT_SCHEME, cfl: float = 0.5,
                        initial_amplitude: float = DEFAULT_INITIAL_AMPLITUDE) -> EquilibriumResult:
    """Run h = a sin(Omega t) until the dynamic equilibrium is reached (module docstring)."""
    for name, v in (("omega_rad_s", omega_rad_s), ("amplitude_m", amplitude_m),
                    ("max_duration_s", max_duration_s)):
        if not (isinstance(v, (int, float, np.floating)) and math.isfinite(v)):
            raise ValueError(f"{name} must be a finite number, got {v!r}")
    if omega_rad_s <= 0:
        raise ValueError(f"omega_rad_s must be > 0, got {omega_rad_s!r}")
    if amplitude_m < 0:
        raise ValueError(f"amplitude_m must be >= 0, got {amplitude_m!r}")
    if tail_windows < 1:
        raise ValueError(f"tail_windows must be >= 1, got {tail_windows!r}")
    if not (span_time_constants > 0 and settle_rtol > 0 and settle_blocks >= 2):
        raise ValueError("span_time_constants and settle_rtol must be > 0, settle_blocks >= 2")
    sim = RiserSimulator(params, segments, scheme=scheme, cfl=cfl, initial_amplitude=initial_amplitude)
    bc = buckling_check(params, float(omega_rad_s), float(amplitude_m), segments, scheme)
    ts_slow = slow_time_scale(params, float(omega_rad_s), float(amplitude_m),
                              bc.statically_unstable_at_set_down)
    span = max(min_span_s, span_time_constants * ts_slow.slow_time_s)
    # the modal verdict guards the decay rules only where it is converged (not in the local
    # buckling area, where N = 16 misses instabilities and finds spurious ones: issue 12)
    floquet_unstable = (ts_slow.floquet_multiplier > 1.0 + floquet.STABILITY_TOLERANCE
                        and not bc.statically_unstable_at_set_down)
    L = params.length_m
    window, _ = window_length_s(omega_rad_s)
    if max_duration_s < window:
        raise ValueError(f"max_duration_s ({max_duration_s}) is shorter than one window ({window:.1f} s)")
    n, _dt = sim.plan_steps(window, amplitude_m)
    dt_nom = window / n
    rec_every = max(1, int(round(min(0.05, 2.0 * np.pi / omega_rad_s / 64.0) / dt_nom)))
    prof_every = rec_every * max(1, int(round(window / 64.0 / (rec_every * dt_nom))))
    n = int(math.ceil(n / prof_every)) * prof_every
    om, a = float(omega_rad_s), float(amplitude_m)

    def heave(t):
        return a * np.sin(om * t)

    peaks, stress_peaks, slopes = [], [], []
    env, senv, series, work = [], [], [], []
    decayed = settled = False
    max_windows = int(max_duration_s // window)
    keep = 2 * tail_windows
    td_min = math.inf
    for k in range(max_windows):
        sim.reset_peaks()
        rec = sim.advance_recorded(window, heave, (0.5 * L, 0.9 * L), rec_every, prof_every, n_steps=n)
        peaks.append(sim.peak_deflection_m)
        stress_peaks.append(sim.peak_bending_stress_pa)
        slopes.append(sim.peak_slope_squared)
        env.append(sim.peak_deflection_profile_m)
        senv.append(sim.peak_bending_stress_profile_pa)
        work.append(sim.tension_work_profile_j_m)
        series.append(rec)
        td_min = min(td_min, float(np.min(rec["td_bottom_n"])) if rec["td_bottom_n"].size else td_min)
        env, senv, series, work = env[-keep:], senv[-keep:], series[-keep:], work[-keep:]
        if progress:
            print(f"\requilibrium Omega={om:.3f} rad/s a={a:.2f} m: t={sim.time_s:7.0f} s "
                  f"window max |w|={peaks[-1]:.4g} m", end="", file=sys.stderr, flush=True)
        if (k >= 1 and peaks[-1] < criteria.decay_tol_m and peaks[-1] < peaks[-2]
                and not floquet_unstable):
            decayed = True
            break
        if sim.time_s >= min_duration_s and peaks[-1] >= criteria.decay_tol_m:
            ok, _spread, _tol = envelope_settled(peaks, window, span, rtol=settle_rtol,
                                                 blocks=settle_blocks, noise_z=noise_z)
            if ok:
                settled = True
                break
    if progress:
        print(file=sys.stderr)
    # ran out of time: still decaying (block mean falling by more than 1 %) counts as stable
    decaying = False
    if not (settled or decayed) and len(peaks) >= 2 * tail_windows:
        A = float(np.mean(peaks[-tail_windows:]))
        B = float(np.mean(peaks[-2 * tail_windows:-tail_windows]))
        decaying = (A < 0.99 * B and peaks[-1] <= min(peaks[-2 * tail_windows:])
                    and not floquet_unstable)   # a growing mode may not have emerged yet
    tail = 1 if decayed else min(tail_windows, len(env))
    envelope = np.max(np.array(env[-tail:]), axis=0)
    senvelope = np.max(np.array(senv[-tail:]), axis=0)
    z = sim.z_m
    i_w = int(np.argmax(envelope))
    i_s = int(np.argmax(senvelope))
    ts = np.concatenate([r["time_s"] for r in series[-tail:]])
    wd = np.concatenate([r["deflection_m"] for r in series[-tail:]])
    vd = np.concatenate([r["velocity_m_s"] for r in series[-tail:]])
    pt = np.concatenate([r["profile_time_s"] for r in series[-tail:]])
    pr = np.concatenate([r["profiles_m"] for r in series[-tail:]])
    # modal content of the equilibrium profiles
    freqs, vec = static_modes(sim.disc, n_modes)
    pw = pr[:, 1:-1] * sim.disc.mode_weights                      # 1 on the uniform grid
    q = pw @ vec
    total = float(np.sum(pw ** 2))
    modal = tuple(float(x) for x in (np.sum(q**2, axis=0) / total)) if total > 0 else tuple(
        0.0 for _ in range(vec.shape[1]))
    dom_mode = int(np.argmax(modal)) + 1 if total > 0 and not decayed else 0
    fdom = float("nan") if decayed else dominant_frequency(ts, wd[:, 0])
    sf = silent_fraction(wd[:, 1], vd[:, 1], criteria.silent_radius)
    wk = np.sum(np.array(work[-tail:]), axis=0) * sim.disc.segment_lengths_m   # J per segment
    zone = bc.compression_zone_mask(sim.disc.z_half_m)
    w_tot = float(np.sum(wk))
    bed_share = float(np.sum(wk[zone]) / w_tot) if (w_tot > 0 and np.any(zone)) else 0.0
    regime = classify_regime(decayed=decayed or decaying, statically_unstable_mean=bc.statically_unstable_mean,
                             compression_at_sea_bed=bc.compression_at_sea_bed,
                             statically_unstable_at_set_down=bc.statically_unstable_at_set_down,
                             silent_fraction_09=sf, compression_zone_work_share=bed_share,
                             criteria=criteria)
    slope_eq = float(np.max(slopes[-tail:]))
    max_stress = float(senvelope[i_s])
    return EquilibriumResult(
        omega_rad_s=om, amplitude_m=a, segments=int(segments),
        max_deflection_m=float(envelope[i_w]), max_deflection_depth_m=float(z[i_w]),
        max_bending_stress_pa=max_stress, max_bending_stress_depth_m=float(z[i_s]),
        stress_utilization=max_stress / params.yield_stress_pa,
        dominant_frequency_rad_s=fdom, frequency_ratio=fdom / om,
        modal_content=modal, dominant_mode=dom_mode, regime=regime,
        validity_exceeded=sim.validity_exceeded,
        validity_exceeded_in_equilibrium=slope_eq > VALIDITY_SLOPE_SQUARED,
        max_slope_squared_equilibrium=slope_eq,
        settled=bool(settled or decayed), decayed=bool(decayed), simulated_s=float(sim.time_s),
        window_s=float(window), window_peaks_m=np.array(peaks), silent_fraction_09=sf,
        slow_time_s=float(ts_slow.slow_time_s), settling_span_s=float(span),
        floquet_multiplier=float(ts_slow.floquet_multiplier),
        compression_zone_work_share=bed_share, tension_work_j=wk,
        bottom_tension_min_n=float(params.static_tension_n(sim.disc.z_half_m[-1]) + td_min)
        if math.isfinite(td_min) else bc.bottom_tension_min_n,
        statically_unstable_at_set_down=bc.statically_unstable_at_set_down,
        lowest_eigenvalue_set_down_per_s2=bc.lowest_eigenvalue_set_down_per_s2,
        time_s=ts, deflection_mid_m=wd[:, 0], deflection_09_m=wd[:, 1], velocity_09_m_s=vd[:, 1],
        profile_time_s=pt, profiles_m=pr, z_m=z, envelope_m=envelope, stress_envelope_pa=senvelope)
