"""Fatigue damage-rate maps (issue 15, item 6): damage per hour over (Omega, a) and over (H_s, T_p).

Each cell runs the nonlinear simulator (``physics/nonlinear/fdm.py``, S segments) with the
monitor's fatigue stage (``monitor/fatigue.py``: hot-spot stress SCF (T_e / A +- E w'' D_o / 2)
at the output stations, both sides, rainflow, DNV-RP-C203 Miner sum) and reports the damage rate
of the worst hot spot::

    dD/dt = D_closed(count span) / (count span) * 3600        [1/hour]

where D_closed is the Miner sum of the cycles the rainflow count closed during the count span
(the residue, at most a few half cycles, is left out: it does not grow with the span).

* Harmonic heave h = a sin(Omega t) (``harmonic_damage_map``): the riser is first run for
  ``settle_s`` (the transient and the growth of a parametric resonance to its equilibrium
  level; the monitor's equilibrium runs settle within ~300-3000 s), then counted for
  ``count_s``.  The count span is split in two halves; ``rate_change`` = second-half rate /
  first-half rate - 1 says how settled the cell was (|rate_change| > 0.2 is flagged
  ``settled = 0``).  This is a fixed settling span, not ``equilibrium.dynamic_equilibrium``'s
  settling rule (which records no stress history); cells near a tongue's edge, where the
  equilibrium is reached late, show up as not settled.
* Random heave (``sea_damage_map``): JONSWAP heave spectra (``ensemble.JonswapHeaveSpectrum``,
  H_s and T_p of the heave), R random-phase realizations per cell synthesised exactly as the
  random-sea maps do (``ensemble.heave_coefficients`` / ``synthesize_heave`` with the seed
  ``realization_seed(seed, cell, r)``), each run for its horizon; the first ``spin_up_s`` are
  not counted.  The cell value is the mean rate over the realizations, with a 95 % normal
  confidence interval of the mean (t quantile, R - 1 degrees of freedom).

Maps are ``store.GridMap`` files (kind ``damage_rate`` / ``sea_damage_rate``) carrying the riser
fingerprint and the fatigue settings (S-N curve, SCF, thickness, DFF) in their metadata, so a
map is never read for another riser.  Cells are independent: ``workers`` processes share them.
"""
from __future__ import annotations

import math
import multiprocessing as mp
import sys
import time
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from ..monitor.fatigue import HISTOGRAM_EDGES_PA, FatigueConfig, FatigueStage
from ..physics.model.params import RiserParams
from ..physics.nonlinear.scheme_names import DEFAULT_SCHEME
from ..physics.nonlinear.ensemble import (JonswapHeaveSpectrum, heave_coefficients,
                                          realization_seed, synthesize_heave)
from ..physics.nonlinear.fdm import (DEFAULT_INITIAL_AMPLITUDE, VALIDITY_SLOPE_SQUARED,
                                    RiserSimulator, compile_kernel)
from .store import GridMap

MAP_DIR = Path(__file__).resolve().parent.parent / "data" / "maps"
SECONDS_PER_HOUR = 3600.0
#: |second-half rate / first-half rate - 1| above this: the cell is flagged not settled
SETTLED_RTOL = 0.2

HARMONIC_VARIABLES = {
    "damage_per_hour": "1/h",             # worst hot spot, closed cycles over the count span
    "worst_depth_m": "m",                 # depth of the worst hot spot
    "range_bin_pa": "Pa",                 # lower edge of the worst spot's highest occupied range bin
    "rate_change": "1",                   # second-half / first-half rate - 1
    "settled": "1",                       # |rate_change| <= SETTLED_RTOL
    "validity_exceeded": "1",             # (dw/dz)^2 > 0.2 during the count: outside the model
}
SEA_VARIABLES = {
    "damage_per_hour": "1/h",             # mean over realizations
    "damage_per_hour_ci_low": "1/h",      # 95 % confidence interval of the mean
    "damage_per_hour_ci_high": "1/h",
    "worst_depth_m": "m",                 # depth of the hot spot with the largest mean rate
    "realizations": "1",
}


@dataclass(frozen=True, kw_only=True)
class DamageMapConfig:
    """How one damage-rate cell is computed (SI units)."""

    segments: int = 200                   # [-] finite-difference segments S
    stations: int = 101                   # [-] output stations (the monitor's default)
    settle_s: float = 1200.0              # [s] run before counting (harmonic heave)
    count_s: float = 1200.0               # [s] counting span (harmonic heave)
    spin_up_s: float = 300.0              # [s] not counted at the start of a random realization
    chunk_s: float = 10.0                 # [s] simulator chunk between counts
    fatigue: FatigueConfig = field(default_factory=FatigueConfig)   # curve, SCF, sampling

    def __post_init__(self):
        for name in ("segments", "stations"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < 4:
                raise ValueError(f"{name} must be an integer >= 4, got {v!r}")
        for name in ("settle_s", "spin_up_s"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v >= 0):
                raise ValueError(f"{name} must be a finite number >= 0, got {v!r}")
        for name in ("count_s", "chunk_s"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise ValueError(f"{name} must be a finite number > 0, got {v!r}")
        if not isinstance(self.fatigue, FatigueConfig):
            raise ValueError("fatigue must be a FatigueConfig")

    def metadata(self) -> dict:
        f = self.fatigue
        return {"segments": int(self.segments), "scheme": DEFAULT_SCHEME, "stations": int(self.stations),
                "sn_curve": f.sn_curve, "scf": float(f.scf), "thickness_m": float(f.thickness_m),
                "mean_stress": f.mean_stress, "design_fatigue_factor": float(f.design_fatigue_factor),
                "sample_period_s": float(f.sample_period_s)}


class _Cell:
    """One simulator with the fatigue stage at the stations (the monitor's layout)."""

    def __init__(self, params: RiserParams, config: DamageMapConfig):
        # the equilibrium maps' start (eq. 20, eta = 0.01): parametric growth is not waited for
        self.sim = RiserSimulator(params, config.segments, initial_amplitude=DEFAULT_INITIAL_AMPLITUDE)
        S = self.sim.segments
        self.station_index = np.unique(np.round(np.linspace(0, S, min(config.stations, S + 1)))
                                       .astype(int))
        cfg = replace(config.fatigue, enabled=True, store_path=":memory:", count_period_s=1e9)
        self.stage = FatigueStage(params, cfg, self.sim.disc, self.station_index, store_name="map")
        self.chunk_s = config.chunk_s

    def run(self, heave, duration_s: float, count: bool) -> None:
        end = self.sim.time_s + duration_s
        while self.sim.time_s < end - 1e-9:
            d = min(self.chunk_s, end - self.sim.time_s)
            self.sim.advance(d, heave, recorder=self.stage.recorder_at(0.0) if count else None)
            if count:
                self.stage.flush_record()

    def closed_damage(self) -> np.ndarray:
        return self.stage.counter.damage.copy()

    def per_station(self, d: np.ndarray) -> np.ndarray:
        n = self.station_index.size
        return np.maximum(d[:n], d[n:])

    def close(self) -> None:
        self.stage.counter.store.close()


def harmonic_damage_rate(params: RiserParams, omega_rad_s: float, amplitude_m: float,
                         config: DamageMapConfig = DamageMapConfig()) -> dict:
    """One harmonic cell: the HARMONIC_VARIABLES of h = a sin(Omega t) (module docstring)."""
    om, a = float(omega_rad_s), float(amplitude_m)

    def heave(t):
        return a * np.sin(om * np.asarray(t))

    cell = _Cell(params, config)
    try:
        cell.run(heave, config.settle_s, count=False)
        cell.sim.reset_peaks()                 # the peak slope of the counted span only
        cell.run(heave, 0.5 * config.count_s, count=True)
        d1 = cell.closed_damage()
        cell.run(heave, 0.5 * config.count_s, count=True)
        d2 = cell.closed_damage()
        hist = cell.stage.counter.histograms
        slope2 = cell.sim.peak_slope_squared
    finally:
        cell.close()
    half_h = 0.5 * config.count_s / SECONDS_PER_HOUR
    rate = cell.per_station(d2) / (2.0 * half_h)
    r1, r2 = float(np.max(d1)) / half_h, float(np.max(d2 - d1)) / half_h
    worst_spot = int(np.argmax(d2))
    worst = int(np.argmax(rate))
    bins = np.flatnonzero(hist[worst_spot] > 0)
    max_range = float(HISTOGRAM_EDGES_PA[bins[-1]]) if bins.size else 0.0
    change = (r2 / r1 - 1.0) if r1 > 0 else (0.0 if r2 == 0 else math.inf)
    return {"damage_per_hour": float(rate[worst]),
            "worst_depth_m": float(cell.sim.disc.z_m[cell.station_index[worst]]),
            "range_bin_pa": max_range, "rate_change": float(change),
            "settled": int(abs(change) <= SETTLED_RTOL),
            "validity_exceeded": int(slope2 > VALIDITY_SLOPE_SQUARED)}


def sea_damage_rates(params: RiserParams, hs_m: float, tp_s: float, realizations: int,
                     horizon_s: float, config: DamageMapConfig = DamageMapConfig(), *,
                     gamma: float = 3.3, seed: int = 0, cell: int = 0) -> np.ndarray:
    """(R, n_stations) damage per hour of R random-phase JONSWAP heave realizations."""
    if horizon_s <= config.spin_up_s:
        raise ValueError(f"horizon_s ({horizon_s}) must exceed spin_up_s ({config.spin_up_s})")
    spec = JonswapHeaveSpectrum(hs_m=float(hs_m), tp_s=float(tp_s), gamma=float(gamma))
    out = []
    for r in range(int(realizations)):
        k, amp, phase = heave_coefficients(spec, float(horizon_s), realization_seed(seed, cell, r))
        n = max(4096, 2 * int(k[-1]) + 2)
        t = np.linspace(0.0, float(horizon_s), n + 1)
        h = synthesize_heave(k, amp, phase, n)

        def heave(tt, t=t, h=h):
            return np.interp(np.asarray(tt), t, h)

        c = _Cell(params, config)
        try:
            c.run(heave, config.spin_up_s, count=False)
            c.run(heave, float(horizon_s) - config.spin_up_s, count=True)
            d = c.per_station(c.closed_damage())
        finally:
            c.close()
        out.append(d / ((float(horizon_s) - config.spin_up_s) / SECONDS_PER_HOUR))
    return np.array(out)


def _t95(dof: int) -> float:
    from scipy.stats import t as student_t
    return float(student_t.ppf(0.975, dof)) if dof >= 1 else math.inf


def _sea_cell(rates: np.ndarray, depth_m: np.ndarray) -> dict:
    mean = rates.mean(axis=0)
    worst = int(np.argmax(mean))
    x = rates[:, worst]
    half = _t95(x.size - 1) * float(np.std(x, ddof=1)) / math.sqrt(x.size) if x.size > 1 else math.inf
    return {"damage_per_hour": float(mean[worst]),
            "damage_per_hour_ci_low": max(0.0, float(mean[worst]) - half),
            "damage_per_hour_ci_high": float(mean[worst]) + half,
            "worst_depth_m": float(depth_m[worst]), "realizations": int(x.size)}


# ---- maps ---------------------------------------------------------------------------------
def _harmonic_job(job):
    i, j, params, om, a, config = job
    return i, j, harmonic_damage_rate(params, om, a, config)


def _sea_job(job):
    i, j, params, hs, tp, R, horizon, config, gamma, seed, cell = job
    rates = sea_damage_rates(params, hs, tp, R, horizon, config, gamma=gamma, seed=seed, cell=cell)
    c = _Cell(params, config)
    depth = c.sim.disc.z_m[c.station_index]
    c.close()
    return i, j, _sea_cell(rates, depth)


def _run(jobs, fn, workers: int, label: str, progress: bool):
    compile_kernel()            # compile / load the numba caches once, before forking
    t0 = time.perf_counter()
    if workers == 1:
        results, pool = map(fn, jobs), None
    else:
        ctx = mp.get_context("fork" if "fork" in mp.get_all_start_methods() else "spawn")
        pool = ctx.Pool(workers)
        results = pool.imap_unordered(fn, jobs, chunksize=1)
    out = []
    try:
        for k, res in enumerate(results, 1):
            out.append(res)
            if progress:
                print(f"\r{label}: {k}/{len(jobs)} cells, {time.perf_counter() - t0:6.0f} s elapsed",
                      end="", file=sys.stderr, flush=True)
    finally:
        if pool is not None:
            pool.close()
            pool.join()
    if progress:
        print(file=sys.stderr)
    return out, time.perf_counter() - t0


def _fill(results, shape, variables, integer_names) -> dict:
    """The map's arrays from the cells' (i, j, {name: value})."""
    data = {name: np.zeros(shape, dtype=np.int32 if name in integer_names else float)
            for name in variables}
    for i, j, out in results:
        for name, v in out.items():
            data[name][i, j] = v
    return data


def _grid_axis(name, values, minimum):
    v = np.asarray(values, dtype=float)
    if v.ndim != 1 or v.size < 2 or np.any(np.diff(v) <= 0) or np.any(v < minimum):
        raise ValueError(f"{name} must be 1-D, ascending, with at least 2 points >= {minimum}")
    return v


def harmonic_damage_map(params: RiserParams, omega_grid, amplitude_grid,
                        config: DamageMapConfig = DamageMapConfig(), *, workers: int = 1,
                        progress: bool = True) -> GridMap:
    """Damage per hour at (settled) harmonic heave over the (Omega, a) grid (module docstring)."""
    om = _grid_axis("omega_grid", omega_grid, 1e-9)
    am = _grid_axis("amplitude_grid", amplitude_grid, 0.0)
    jobs = [(i, j, params, float(om[i]), float(am[j]), config)
            for i in range(om.size) for j in range(am.size)]
    results, wall = _run(jobs, _harmonic_job, workers, f"damage map S={config.segments}", progress)
    data = _fill(results, (om.size, am.size), HARMONIC_VARIABLES, ("settled", "validity_exceeded"))
    meta = dict(config.metadata(), settle_s=float(config.settle_s), count_s=float(config.count_s),
                heave="h = a sin(Omega t), positive up", wall_s=float(wall), workers=int(workers),
                rate="closed-cycle Miner damage of the worst hot spot per hour of the count span")
    return GridMap(kind="damage_rate", omega_rad_s=om, amplitude_m=am, variables=data,
                   params=params, metadata=meta, units=dict(HARMONIC_VARIABLES))


def sea_damage_map(params: RiserParams, hs_grid, tp_grid, *, realizations: int = 4,
                   horizon_s: float = 1800.0, config: DamageMapConfig = DamageMapConfig(),
                   gamma: float = 3.3, seed: int = 0, workers: int = 1,
                   progress: bool = True) -> GridMap:
    """Mean damage per hour of random JONSWAP heave over the (H_s, T_p) grid (module docstring)."""
    hs = _grid_axis("hs_grid", hs_grid, 1e-9)
    tp = _grid_axis("tp_grid", tp_grid, 1e-9)
    if isinstance(realizations, bool) or not isinstance(realizations, int) or realizations < 2:
        raise ValueError(f"realizations must be an integer >= 2, got {realizations!r}")
    jobs = [(i, j, params, float(hs[i]), float(tp[j]), realizations, float(horizon_s), config,
             float(gamma), int(seed), i * tp.size + j) for i in range(hs.size) for j in range(tp.size)]
    results, wall = _run(jobs, _sea_job, workers, f"sea damage map S={config.segments}", progress)
    data = _fill(results, (hs.size, tp.size), SEA_VARIABLES, ("realizations",))
    meta = dict(config.metadata(), horizon_s=float(horizon_s), spin_up_s=float(config.spin_up_s),
                gamma=float(gamma), seed=int(seed), wall_s=float(wall), workers=int(workers),
                heave="random-phase JONSWAP heave (H_s, T_p of the heave), positive up",
                rate="mean over realizations of the worst station's closed-cycle damage per hour; "
                     "95 % t interval of the mean")
    return GridMap(kind="sea_damage_rate", omega_rad_s=hs, amplitude_m=tp, variables=data,
                   params=params, metadata=meta, units=dict(SEA_VARIABLES), axes=("hs", "tp"),
                   axis_units=("m", "s"),
                   axis_long_names=("significant heave height H_s", "peak period T_p"))


def fatigue_tag(fatigue=None) -> str:
    """'' for the default S-N curve and SCF (the shipped maps' names), else
    '_<curve>_scf<SCF>': maps of other fatigue settings are other files, never the shipped ones."""
    from ..monitor.fatigue import FatigueConfig
    default, f = FatigueConfig(), fatigue or FatigueConfig()
    if f.sn_curve == default.sn_curve and float(f.scf) == float(default.scf):
        return ""
    return f"_{f.sn_curve}_scf{float(f.scf):g}"


def default_map_path(kind: str, params: RiserParams, segments: int, fatigue=None) -> Path:
    """data/maps/<kind>_<tension model>_S<S>_<fingerprint>[_<curve>_scf<SCF>].nc (the suffix
    only for other than the default S-N curve and SCF, :func:`fatigue_tag`)"""
    return MAP_DIR / (f"{kind}_{params.tension_model}_S{segments}_{params.fingerprint()}"
                      f"{fatigue_tag(fatigue)}.nc")


def plot_damage_map(grid: GridMap, out_png) -> Path:
    """log10 damage per hour (colour), the worst depth noted, unsettled cells hatched."""
    from .plotting import _pyplot, save_figure
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    x, y = grid.omega_rad_s, grid.amplitude_m
    d = np.asarray(grid.variables["damage_per_hour"], dtype=float)
    with np.errstate(divide="ignore"):
        logd = np.where(d > 0, np.log10(np.where(d > 0, d, 1.0)), np.nan)
    finite = logd[np.isfinite(logd)]
    lo = float(finite.min()) if finite.size else -12.0
    hi = float(finite.max()) if finite.size else -6.0
    m = ax.pcolormesh(x, y, logd.T, shading="nearest", cmap="magma_r", vmin=lo, vmax=hi)
    fig.colorbar(m, ax=ax, label="log10 damage per hour [1/h]")
    for name, marker, colour in (("validity_exceeded", "o", "tab:green"), ("settled", "x", "tab:cyan")):
        if name in grid.variables:
            flag = np.asarray(grid.variables[name]) == (1 if name == "validity_exceeded" else 0)
            for i, j in zip(*np.nonzero(flag)):
                ax.plot(x[i], y[j], marker=marker, color=colour, ms=5, mew=1.2, mfc="none")
    harmonic = grid.axes[0] == "omega"
    ax.set_xlabel("heave frequency $\\Omega$ [rad/s]" if harmonic else "significant heave height $H_s$ [m]")
    ax.set_ylabel("heave amplitude a [m]" if harmonic else "peak period $T_p$ [s]")
    md = grid.metadata
    ax.set_title(f"fatigue damage rate, {md.get('sn_curve')}, SCF {md.get('scf')}, "
                 f"{grid.params.tension_model}, S = {md.get('segments')}"
                 + ("" if harmonic else f", R = {int(np.max(grid.variables['realizations']))}"),
                 fontsize=9)
    per_year = d * 24 * 365.25
    worst = np.unravel_index(int(np.nanargmax(d)), d.shape) if np.any(d > 0) else None
    if worst is not None:
        ax.text(0.01, 0.01, f"max {d[worst]:.3g}/h = {per_year[worst]:.3g}/year at "
                f"{grid.variables['worst_depth_m'][worst]:.0f} m depth"
                + ("\nx: not settled; o: (dw/dz)^2 > 0.2 (outside the model)" if harmonic else ""),
                transform=ax.transAxes, fontsize=8, color="0.2")
    return save_figure(plt, fig, out_png)
