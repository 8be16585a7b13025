"""Random-heave response maps over (H_s, T_p) of the heave (issue 11), generated on Dask.

Each cell (H_s, T_p) is one Monte-Carlo ensemble (``physics.nonlinear.ensemble``): R
random-phase realizations of a JONSWAP heave spectrum (gamma) of horizon T through the
nonlinear simulator at S segments, reduced to probabilities within T (with 95 % Wilson and
Clopper-Pearson intervals) and max-stress / max-deflection quantiles (bootstrap intervals).

Storage: one ``store.GridMap(kind="seamap")`` netCDF file with the axes ("hs", "tp"), the riser
fingerprint, the configuration (spectrum family, gamma, R, T, base seed, S, seed eta, criteria)
and a ``done`` flag per cell.  The file is the run's store: it is rewritten atomically after
every finished cell, so a killed run continues where it stopped (``generate_sea_maps`` loads it,
checks that the configuration is the same, and computes only the missing cells).

Execution: ``client=None`` runs every realization in this process, in order; with a
``distributed.Client`` every (cell, realization) is one task.  A realization's numbers depend
only on (riser, spectrum, T, S, seed, cell, realization) and the summary sorts realizations by
index, so serial, one worker and N workers give the same map bit for bit; a task whose worker
dies is run again by the scheduler and gives the same numbers.
"""
from __future__ import annotations

import hashlib
import json
import math
import os
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..physics.model.params import RiserParams
from ..physics.nonlinear.classify import RegimeCriteria
from ..physics.nonlinear.scheme_names import DEFAULT_SCHEME
from ..physics.nonlinear.ensemble import (
    DEFAULT_ENSEMBLE_INITIAL_AMPLITUDE, QUANTILES, EnsembleSetup, JonswapHeaveSpectrum, run_realization,
    summarize)
from .catalogue import find_maps, shipped_listing
from .store import GridMap, MapMismatchError

MAP_DIR = Path(__file__).resolve().parent.parent / "data" / "maps"
KIND = "seamap"
FORMAT = 1

PROBABILITIES = {
    "buckling": "P(at least one local-buckling event within T)",
    "yield": "P(max |sigma_b| > sigma_y within T)",
    "validity": "P((dw/dz)^2 > 0.2 at some time within T)",
    "trough_beyond_critical": "P(a heave trough deeper than a_cr within T)",
}


def _q(q: float) -> str:
    return f"q{int(round(q * 100)):02d}"


def variable_units() -> dict:
    """Every variable of a sea map and its unit."""
    out = {"done": "1"}
    for name in PROBABILITIES:
        out[f"p_{name}"] = "1"
        out[f"{name}_count"] = "1"
        for b in ("wilson_low", "wilson_high", "exact_low", "exact_high"):
            out[f"p_{name}_{b}"] = "1"
    for q in QUANTILES:
        for b in ("", "_low", "_high"):
            out[f"stress_{_q(q)}{b}_pa"] = "Pa"
            out[f"deflection_{_q(q)}{b}_m"] = "m"
    out.update({"mean_buckling_events": "1", "mean_troughs_beyond_critical": "1",
                "max_stress_depth_median_m": "m", "mean_validity_exceeded_s": "s",
                "max_bending_stress_pa": "Pa"})
    return out


_INT_VARS = ("done",) + tuple(f"{n}_count" for n in PROBABILITIES)


@dataclass(frozen=True, kw_only=True)
class SeaMapConfig:
    """What one random-heave map is (everything that changes its numbers)."""

    params: RiserParams
    hs_m: tuple                       # [m] significant heave heights, ascending
    tp_s: tuple                       # [s] peak periods, ascending
    gamma: float = 3.3                # [-] JONSWAP peak enhancement
    realizations: int = 20            # [-] R per cell
    horizon_s: float = 3600.0         # [s] T per realization
    segments: int = 400               # [-] finite-difference segments S
    seed: int = 0                     # [-] base seed
    initial_amplitude: float = DEFAULT_ENSEMBLE_INITIAL_AMPLITUDE   # [-] eta of eq. (20)
    criteria: RegimeCriteria = field(default_factory=RegimeCriteria)

    def __post_init__(self):
        for name in ("hs_m", "tp_s"):
            v = np.asarray(getattr(self, name), dtype=float)
            if v.ndim != 1 or v.size < 2 or not np.all(np.isfinite(v)) or np.any(v <= 0) or np.any(np.diff(v) <= 0):
                raise ValueError(f"{name} must hold at least 2 positive, strictly ascending values")
            object.__setattr__(self, name, tuple(float(x) for x in v))
        # one cell validates the rest (spectrum, R, T, S, seed, eta)
        self.setup(0)

    @property
    def shape(self) -> tuple[int, int]:
        return len(self.hs_m), len(self.tp_s)

    @property
    def cells(self) -> int:
        return self.shape[0] * self.shape[1]

    def cell_index(self, i: int, j: int) -> int:
        return i * len(self.tp_s) + j

    def setup(self, cell: int) -> EnsembleSetup:
        i, j = divmod(int(cell), len(self.tp_s))
        return EnsembleSetup(params=self.params,
                             spectrum=JonswapHeaveSpectrum(hs_m=self.hs_m[i], tp_s=self.tp_s[j], gamma=self.gamma),
                             horizon_s=float(self.horizon_s), realizations=int(self.realizations),
                             segments=int(self.segments), seed=int(self.seed), cell=int(cell),
                             initial_amplitude=float(self.initial_amplitude), criteria=self.criteria)

    def metadata(self) -> dict:
        c = self.criteria
        meta = {"format": FORMAT, "spectrum_family": JonswapHeaveSpectrum.family, "gamma": float(self.gamma),
                "realizations": int(self.realizations), "horizon_s": float(self.horizon_s),
                "segments": int(self.segments), "seed": int(self.seed),
                "initial_amplitude_eta": float(self.initial_amplitude), "scheme": DEFAULT_SCHEME,
                "seeding": "SeedSequence((seed, cell, realization)), cell = i_hs * n_tp + i_tp",
                "heave": "JONSWAP heave spectrum by heave Hs, Tp; random phases; positive up",
                "criteria": json.dumps({"decay_tol_m": c.decay_tol_m, "work_share_min": c.work_share_min,
                                        "silent_radius": c.silent_radius,
                                        "silent_fraction_min": c.silent_fraction_min}, sort_keys=True),
                "confidence": 0.95, "intervals": "Wilson score and Clopper-Pearson exact; "
                                                 "percentile bootstrap (2000 resamples) for quantiles"}
        meta["config_key"] = self.key(meta)
        return meta

    def key(self, meta: dict | None = None) -> str:
        """Hash of the riser, the grid and everything in ``metadata`` (resume check)."""
        meta = dict(meta or self.metadata())
        meta.pop("config_key", None)
        blob = json.dumps({"fingerprint": self.params.fingerprint(), "hs": self.hs_m, "tp": self.tp_s,
                           **meta}, sort_keys=True)
        return hashlib.sha256(blob.encode()).hexdigest()[:16]


class SeaMap:
    """A random-heave map: a ``GridMap`` with axes (hs, tp) and its configuration."""

    def __init__(self, grid: GridMap, path: Path | None = None):
        if grid.kind != KIND or tuple(grid.axes) != ("hs", "tp"):
            raise ValueError(f"not a random-heave map (kind {grid.kind!r}, axes {grid.axes!r})")
        self.grid = grid
        self.path = Path(path) if path is not None else None    # the file it was loaded from

    @property
    def hs_m(self) -> np.ndarray:
        return self.grid.omega_rad_s

    @property
    def tp_s(self) -> np.ndarray:
        return self.grid.amplitude_m

    @property
    def params(self) -> RiserParams:
        return self.grid.params

    @property
    def metadata(self) -> dict:
        return self.grid.metadata

    @property
    def variables(self) -> dict:
        return self.grid.variables

    @property
    def complete(self) -> bool:
        return bool(np.all(self.grid.variables["done"] == 1))

    def lookup(self, hs_m: float, tp_s: float, names=None):
        """Bilinear interpolation in (H_s, T_p) (``GridMap.lookup``; outside: clamped and flagged)."""
        return self.grid.lookup(hs_m, tp_s, names)

    def save(self, path) -> Path:
        return self.grid.save(path)


def empty_map(config: SeaMapConfig) -> SeaMap:
    units = variable_units()
    data = {name: (np.zeros(config.shape, dtype=np.int32) if name in _INT_VARS
                   else np.full(config.shape, np.nan)) for name in units}
    return SeaMap(GridMap(kind=KIND, omega_rad_s=np.array(config.hs_m), amplitude_m=np.array(config.tp_s),
                          variables=data, params=config.params, metadata=config.metadata(), units=units,
                          axes=("hs", "tp"), axis_units=("m", "s"),
                          axis_long_names=("significant heave height Hs = 4 sqrt(m0)",
                                           "peak period Tp of the heave spectrum")))


def fill_cell(sea_map: SeaMap, config: SeaMapConfig, cell: int, results) -> None:
    """Write the summary of one cell's realizations into the map (and mark it done)."""
    i, j = divmod(int(cell), len(config.tp_s))
    s = summarize(results, config.params, seed=config.seed, cell=int(cell))
    v = sea_map.grid.variables
    for name in PROBABILITIES:
        e = getattr(s, f"p_{name}")
        v[f"p_{name}"][i, j] = e.probability
        v[f"{name}_count"][i, j] = e.count
        v[f"p_{name}_wilson_low"][i, j] = e.wilson_low
        v[f"p_{name}_wilson_high"][i, j] = e.wilson_high
        v[f"p_{name}_exact_low"][i, j] = e.exact_low
        v[f"p_{name}_exact_high"][i, j] = e.exact_high
    for q in QUANTILES:
        for prefix, table, unit in (("stress", s.stress_quantiles_pa, "pa"), ("deflection", s.deflection_quantiles_m, "m")):
            est, lo, hi = table[q]
            v[f"{prefix}_{_q(q)}_{unit}"][i, j] = est
            v[f"{prefix}_{_q(q)}_low_{unit}"][i, j] = lo
            v[f"{prefix}_{_q(q)}_high_{unit}"][i, j] = hi
    v["mean_buckling_events"][i, j] = s.mean_buckling_events
    v["mean_troughs_beyond_critical"][i, j] = s.mean_troughs_beyond_critical
    v["max_stress_depth_median_m"][i, j] = s.max_stress_depth_median_m
    v["mean_validity_exceeded_s"][i, j] = s.mean_validity_exceeded_s
    v["max_bending_stress_pa"][i, j] = s.max_bending_stress_pa
    v["done"][i, j] = 1


def open_store(config: SeaMapConfig, path, overwrite: bool = False) -> SeaMap:
    """The map at ``path`` to continue (same configuration), or a fresh one.

    A file made with another configuration is refused (ValueError naming what differs) unless
    ``overwrite``.
    """
    path = Path(path)
    if path.is_file() and not overwrite:
        sm = SeaMap(GridMap.load(path, expected=config.params))
        want = config.metadata()
        if (sm.metadata.get("config_key") != want["config_key"] or tuple(sm.hs_m) != config.hs_m
                or tuple(sm.tp_s) != config.tp_s):
            diffs = [f"{k}: file {sm.metadata.get(k)!r} vs requested {v!r}" for k, v in want.items()
                     if k != "config_key" and sm.metadata.get(k) != v]
            if tuple(sm.hs_m) != config.hs_m or tuple(sm.tp_s) != config.tp_s:
                diffs.append("grid differs")
            raise ValueError(f"{path} holds a random-heave map of another configuration "
                             f"({'; '.join(diffs) or 'configuration key differs'}); "
                             "use another output file or overwrite it")
        return sm
    return empty_map(config)


@dataclass
class RunReport:
    """What ``generate_sea_maps`` did (wall time, cells computed / resumed, realizations run)."""

    wall_s: float = 0.0
    cells_computed: int = 0
    cells_resumed: int = 0
    realizations_run: int = 0
    compute_s: float = 0.0            # sum of the realizations' own compute times


def _store_timing(sea_map: SeaMap, report: RunReport, workers: int):
    sea_map.grid.metadata["last_run_wall_s"] = float(report.wall_s)
    sea_map.grid.metadata["last_run_workers"] = int(workers)


def generate_sea_maps(configs, paths, client=None, *, overwrite: bool = False, progress: bool = True,
                      on_cell=None, workers=None) -> tuple[list[SeaMap], RunReport]:
    """Compute (or finish) the maps ``configs`` into ``paths``, in one run on ``client``.

    ``client``: None (serial, this process) or a ``distributed.Client``; ``workers``: worker
    addresses to restrict the tasks to (default: any worker of the cluster).  ``on_cell(map_index,
    cell)`` is called after each finished cell has been stored.  Returns the maps and a report.
    """
    configs = list(configs)
    paths = [Path(p) for p in paths]
    if len(configs) != len(paths) or not configs:
        raise ValueError("give one output path per map configuration (at least one)")
    if len(set(paths)) != len(paths):
        raise ValueError("two maps would share one output file")
    t0 = time.perf_counter()
    report = RunReport()
    maps = [open_store(c, p, overwrite) for c, p in zip(configs, paths)]
    todo = []
    for m, (c, sm) in enumerate(zip(configs, maps)):
        done = sm.grid.variables["done"].ravel()
        for cell in range(c.cells):
            if done[cell]:
                report.cells_resumed += 1
            else:
                todo.append((m, cell))
    total_cells = sum(c.cells for c in configs)
    total_real = sum(configs[m].realizations for m, _ in todo)
    restrict = list(workers) if workers else None
    workers = 0 if client is None else (len(restrict) if restrict else
                                        len(client.scheduler_info().get("workers", {})))
    pending: dict[tuple, list] = {key: [] for key in todo}

    def show():
        if progress:
            print(f"\rseamaps: {report.cells_resumed + report.cells_computed}/{total_cells} cells "
                  f"({report.cells_resumed} resumed), {report.realizations_run}/{total_real} realizations, "
                  f"{time.perf_counter() - t0:6.0f} s", end="", file=sys.stderr, flush=True)

    def finish(key):
        m, cell = key
        fill_cell(maps[m], configs[m], cell, pending.pop(key))
        report.cells_computed += 1
        report.wall_s = time.perf_counter() - t0
        _store_timing(maps[m], report, workers)
        maps[m].save(paths[m])
        if on_cell is not None:
            on_cell(m, cell)

    def take(key, result):
        pending[key].append(result)
        report.realizations_run += 1
        report.compute_s += result.wall_s
        if len(pending[key]) == configs[key[0]].realizations:
            finish(key)
        show()

    show()
    if client is None:
        for key in todo:
            setup = configs[key[0]].setup(key[1])
            for r in range(setup.realizations):
                take(key, run_realization(setup, r))
    else:
        from distributed import as_completed

        futures = []
        for key in todo:
            setup = configs[key[0]].setup(key[1])
            ckey = configs[key[0]].key()
            for r in range(setup.realizations):
                futures.append(client.submit(run_realization, setup, r, key=f"seamap-{ckey}-{key[1]}-{r}",
                                             pure=False, retries=2, workers=restrict,
                                             allow_other_workers=False))
        owner = {f.key: key for f, key in zip(futures, (k for k in todo
                                                        for _ in range(configs[k[0]].realizations)))}
        try:
            for fut in as_completed(futures):
                take(owner[fut.key], fut.result())
        finally:
            for f in futures:
                f.release()
    report.wall_s = time.perf_counter() - t0
    for sm, path in zip(maps, paths):
        if report.cells_computed:
            _store_timing(sm, report, workers)
            sm.save(path)
    if progress:
        print(file=sys.stderr)
    return maps, report


# ---------------------------------------------------------------------------------------
# shipped maps
# ---------------------------------------------------------------------------------------
def default_map_path(config: SeaMapConfig) -> Path:
    """data/maps/seamap_A1_<A1>_<tension model>_S<S>_<fingerprint>.nc"""
    p = config.params
    return MAP_DIR / f"seamap_A1_{p.a1:.0f}_{p.tension_model}_S{config.segments}_{p.fingerprint()}.nc"


def load_sea_map(params: RiserParams, path=None, maps_dir=None) -> SeaMap:
    """The shipped random-heave map for this riser (fingerprint), or the one at ``path``.

    Raises MapMismatchError if the map was made for another riser (or none shipped matches),
    FileNotFoundError if there is none at all.  Several matches: most realizations x horizon.
    """
    if path is not None:
        return SeaMap(GridMap.load(path, expected=params), path)
    maps_dir = Path(maps_dir) if maps_dir is not None else MAP_DIR
    found = find_maps(maps_dir, KIND, params.fingerprint())
    if found:
        maps = [SeaMap(GridMap.load(e.path, expected=params), e.path) for e in found]
        return max(maps, key=lambda m: float(m.metadata.get("realizations", 0)) * float(m.metadata.get("horizon_s", 0)))
    listing = shipped_listing(maps_dir, KIND)
    if listing.startswith("no "):
        raise FileNotFoundError(f"no random-heave maps in {maps_dir}")
    raise MapMismatchError(f"none of the random-heave maps was computed for this riser (fingerprint "
                           f"{params.fingerprint()}, tension model {params.tension_model}); shipped: {listing}. "
                           "Run `analysis seamaps` with its parameters")


def harmonic_equivalent(hs_m: float, tp_s: float) -> tuple[float, float]:
    """(Omega, a) of the harmonic heave with the same peak frequency and significant amplitude H_s / 2."""
    return 2.0 * math.pi / tp_s, 0.5 * hs_m


def cpu_count() -> int:
    return max(1, len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1))
