"""Dynamic-equilibrium maps over (Omega, a): paper Figs. 4 (max deflection), 5 (regimes), 12 (stress).

Each grid point is one ``equilibrium.dynamic_equilibrium`` run (settling detection, S
segments).  Maps are ``gridstore.GridMap(kind="equilibrium")`` files carrying the riser
fingerprint, so ``load_equilibrium_map`` never hands a map of another riser to the monitor.

Unlike the paper (which stopped a run once (dw/dz)^2 > 0.2 and plotted 7.5 m / 5e8 Pa as a
display value), every point is run to its equilibrium and the validity flags are stored as
data: ``validity_exceeded`` (any time of the run, the paper's criterion, the initial
transient included) and ``validity_exceeded_in_equilibrium`` (in the analysed windows).
"""
from __future__ import annotations

import inspect
import multiprocessing as mp
import os
import sys
import time
from pathlib import Path

import numpy as np

from ..physics.nonlinear.equilibrium import (DEFAULT_MAX_DURATION_S, MIN_NOISE_WINDOWS, SETTLING_RULE,
                                             SETTLING_RULE_VERSION, dynamic_equilibrium)
from ..physics.nonlinear.scheme_names import DEFAULT_SCHEME
from .store import GridMap, MapMismatchError, load_for_riser
from .catalogue import find_maps, shipped_listing
from ..physics.model.params import RiserParams

MAP_DIR = Path(__file__).resolve().parent.parent / "data" / "maps"

#: Paper's range (section 3.3): 0.1 <= Omega <= 2.2 rad/s, 0 <= a <= 5 m; 22 x 21 points.
PAPER_OMEGA_GRID = np.round(np.linspace(0.1, 2.2, 22), 10)
PAPER_AMPLITUDE_GRID = np.round(np.linspace(0.0, 5.0, 21), 10)

VARIABLES = {
    "max_deflection_m": "m",
    "max_deflection_depth_m": "m",
    "max_bending_stress_pa": "Pa",
    "stress_utilization": "1",
    "regime": "1",
    "validity_exceeded": "1",
    "validity_exceeded_in_equilibrium": "1",
    "dominant_frequency_rad_s": "rad/s",
    "settled": "1",
    "simulated_s": "s",
    "silent_fraction_09": "1",
    "compression_zone_work_share": "1",
}
_INT_VARS = ("regime", "validity_exceeded", "validity_exceeded_in_equilibrium", "settled")
#: Time step as a fraction of the Verlet stability limit (dynamic_equilibrium's default).
_CFL = float(inspect.signature(dynamic_equilibrium).parameters["cfl"].default)


def default_map_path(params: RiserParams, segments: int) -> Path:
    """data/maps/equilibrium_A1_<A1>_S<S>_<fingerprint>.nc"""
    return MAP_DIR / f"equilibrium_A1_{params.a1:.0f}_S{segments}_{params.fingerprint()}.nc"


def _point(job):
    i, j, params, omega, amp, segments, max_duration_s, scheme = job
    t = time.perf_counter()
    r = dynamic_equilibrium(params, float(omega), float(amp), segments=segments,
                            max_duration_s=max_duration_s, scheme=scheme)
    s = r.summary()
    out = {name: s[name] if name != "regime" else int(r.regime) for name in VARIABLES}
    return i, j, out, time.perf_counter() - t


def equilibrium_map(params: RiserParams, omega_grid=PAPER_OMEGA_GRID, amplitude_grid=PAPER_AMPLITUDE_GRID,
                    segments: int = 400, workers: int = 2, progress: bool = True,
                    max_duration_s: float = DEFAULT_MAX_DURATION_S, scheme: str = DEFAULT_SCHEME) -> GridMap:
    """Compute the equilibrium map (parallel over ``workers`` processes; progress on stderr)."""
    om = np.asarray(omega_grid, dtype=float)
    am = np.asarray(amplitude_grid, dtype=float)
    if om.ndim != 1 or am.ndim != 1 or om.size < 2 or am.size < 2:
        raise ValueError("omega_grid and amplitude_grid must be 1-D with at least 2 points")
    if np.any(om <= 0) or np.any(am < 0):
        raise ValueError("omega_grid must be > 0 and amplitude_grid >= 0")
    if workers < 1:
        raise ValueError(f"workers must be >= 1, got {workers!r}")
    jobs = [(i, j, params, om[i], am[j], int(segments), float(max_duration_s), scheme)
            for i in range(om.size) for j in range(am.size)]
    # expensive points (large a, low Omega: long windows, long settling) first for load balance
    jobs.sort(key=lambda jb: (-jb[4], jb[3]))
    data = {name: np.zeros((om.size, am.size), dtype=np.int32 if name in _INT_VARS else float)
            for name in VARIABLES}
    t0 = time.perf_counter()
    cpu = 0.0
    from ..physics.nonlinear.fdm import compile_kernel
    compile_kernel(scheme)  # compile / fill the numba cache once, before the workers load it
    if workers == 1:
        results = map(_point, jobs)
        pool = None
    else:
        # spawn, not fork: once a numba-parallel kernel has run in this process (e.g.
        # floquet.max_multiplier), a forked child that enters a parallel region is terminated by
        # numba's OpenMP layer ("fork() called from a process already using GNU OpenMP") and a
        # fork pool waits for ever.  The children call the serial Floquet kernel, which since
        # issue 12 is compiled apart from the parallel one (floquet._twin: before, the numba cache
        # could hand them the parallel code); spawn stays, it does not depend on that
        pool = mp.get_context("spawn").Pool(workers)
        results = pool.imap_unordered(_point, jobs, chunksize=1)
    try:
        for k, (i, j, out, el) in enumerate(results, 1):
            cpu += el
            for name, v in out.items():
                data[name][i, j] = v
            if progress:
                print(f"\requilibrium map S={segments}: {k}/{len(jobs)} points, "
                      f"{time.perf_counter() - t0:6.0f} s elapsed", end="", file=sys.stderr, flush=True)
    finally:
        if pool is not None:
            pool.close()
            pool.join()
    if progress:
        print(file=sys.stderr)
    wall = time.perf_counter() - t0
    return GridMap(kind="equilibrium", omega_rad_s=om, amplitude_m=am, variables=data, params=params,
                   metadata={"segments": int(segments), "scheme": scheme, "cfl": _CFL,
                             "max_duration_s": float(max_duration_s),
                             "initial_amplitude_eta": 0.01,
                             "settling": SETTLING_RULE, "settling_rule_version": SETTLING_RULE_VERSION,
                             "settling_min_noise_windows": MIN_NOISE_WINDOWS,
                             "wall_s": float(wall), "cpu_s": float(cpu),
                             "workers": int(workers),
                             "heave": "h = a sin(Omega t), positive up"},
                   units=dict(VARIABLES))


def find_equilibrium_map_path(params: RiserParams, maps_dir: str | os.PathLike | None = None) -> Path | None:
    """The shipped equilibrium map file made for exactly this riser (fingerprint), or None.

    Several matches (same riser, other S): the one with the most segments.
    """
    found = find_maps(Path(maps_dir) if maps_dir is not None else MAP_DIR, "equilibrium",
                      params.fingerprint())
    return max(found, key=lambda e: e.segments).path if found else None


def load_equilibrium_map(params: RiserParams, path: str | os.PathLike | None = None,
                         maps_dir: str | os.PathLike | None = None) -> GridMap:
    """The shipped equilibrium map for this riser (or the map at ``path``).

    Without ``path``: the file in ``maps_dir`` (default data/maps) whose stored fingerprint
    equals ``params.fingerprint()`` (riser and tension model; the largest S if several).
    Raises MapMismatchError if the map at ``path`` (or every shipped map) was made for
    another riser, listing what is shipped; FileNotFoundError if there is none at all.
    """
    maps_dir = Path(maps_dir) if maps_dir is not None else MAP_DIR
    grid = load_for_riser(params, path, maps_dir, find_equilibrium_map_path)
    if grid is not None:
        return grid
    if not any(e.kind == "equilibrium" for e in _index(maps_dir)):
        raise FileNotFoundError(f"no equilibrium maps shipped in {maps_dir}")
    raise MapMismatchError(
        f"none of the shipped equilibrium maps was computed for this riser (fingerprint "
        f"{params.fingerprint()}, tension model {params.tension_model}); shipped: "
        f"{shipped_listing(maps_dir, 'equilibrium')}. Run `analysis nlmaps` with its parameters")


def _index(maps_dir):
    from .catalogue import map_index
    return map_index(maps_dir)
