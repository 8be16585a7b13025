"""Shipped stability maps (paper Figs. 2-3 and the static-buckling limit) and their loaders.

Files live in ``riser_monitor/data/maps/`` (package data), one netCDF-3 file per map
(``physics.gridstore`` format): the Omega and a axes, ``max_multiplier`` and
``unstable`` over them, every riser parameter, N and the parameter fingerprint.

* Fig. 2: k = L W_a / a_c, A1 in {6.75e3, 13.5e3, 27.0e3}
* Fig. 3: A1 = 13.5e3, k in {L W_a/(2 a_c), L W_a/a_c, 2 L W_a/a_c}
  (the middle panel of Fig. 3 is the middle panel of Fig. 2: one file)
* ``buckling_f_k.nc``: critical static set-down over pretension factor f and stiffness k.

Default method (issue 12, ``converged_floquet_map``): the modal Floquet map (N = 16) where the
straight riser does not buckle statically at maximum set-down (a <= a_cr, eqs. 18-19), and the
linearized finite-difference Floquet multiplier (``fd_floquet``, no modal truncation) where it
does (a > a_cr): there the localized buckling shape needs far more global modes than any N the
chart can afford (docs/physics-stability.md section 5).  ``method="modal"`` (``analysis maps
--method modal --modes 10``) gives the paper's pure Galerkin chart.

``load_floquet_map(params)`` returns the shipped map computed for exactly this riser:
the file in ``data/maps/`` whose stored fingerprint equals ``params.fingerprint()``
(``map_index``; e.g. ``floquet_a1_13500_extensible.nc`` for the extensible riser), and
otherwise refuses with ``MapMismatchError`` listing what is shipped and naming the
parameters that differ from the default map.  ``generate_maps`` (``analysis maps``)
recomputes the paper's five; ``bench/generate_extensible_maps.py`` the extensible one.
"""
from __future__ import annotations

import contextlib
import functools
import multiprocessing as mp
import os
import signal
import sys
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..physics.linear.buckling import BucklingMap, critical_set_down_m, static_buckling_map
from ..physics.linear.fd_floquet import (FD_FLOQUET_SCHEME, RTOL_ESTIMATES as FD_RTOL_ESTIMATES,
                                         fd_leading_multipliers, fd_max_multipliers, linear_kernel_order)
from .store import GridMap, MapMismatchError, load_for_riser
from .catalogue import find_maps, shipped_listing
from ..physics.model.params import RiserParams

MAPS_DIR = Path(__file__).resolve().parents[1] / "data" / "maps"
OMEGA_RANGE_RAD_S = (0.1, 2.2)        # paper section 3.3
AMPLITUDE_RANGE_M = (0.0, 5.0)
N_OMEGA = 211                         # 0.01 rad/s spacing
N_AMPLITUDE = 101                     # 0.05 m spacing
DEFAULT_MAP = "floquet_a1_13500"
BUCKLING_MAP = "buckling_f_k"
BUCKLING_F_GRID = np.round(np.linspace(1.1, 2.0, 19), 6)
BUCKLING_K_FACTORS = np.round(np.linspace(0.25, 3.0, 23), 6)   # k / (L W_a / a_c)
MAP_METHODS = ("converged", "modal")
FD_SEGMENTS = 400                     # S of the linearized FD Floquet cells (the simulator's default)
FD_RTOL = 1e-3                        # power iteration: three successive block estimates within this
FD_BLOCK = 6                          # periods per block estimate
FD_MAX_PERIODS = 120
FD_OMEGA_MAX_RAD_S = 1.0              # FD cells: a > a_cr and Omega <= this (see converged_floquet_map)
FD_CFL = 0.3                          # Verlet step: 0.3 of the limit at the chart's largest heave (the
                                      # verdicts at tongue edges move with the step: section 5 of
                                      # docs/physics-stability.md; 0.9, the charts' until issue 12's last
                                      # pass, was 0.3 off in ln mu at (0.19 rad/s, 4.8 m, A1 = 27e3))
FD_VERDICT_FACTOR = 10.0              # stop once |ln mu| > 10 x the last two block changes
FD_EIGEN_MULTIPLIERS = 6              # cells the power iteration leaves unconverged: ARPACK, 6 largest
FD_EIGEN_TOL = 1e-8                   # ARPACK relative residual
FD_EIGEN_KRYLOV = 30                  # ARPACK Krylov space (ncv)
FD_STATUS_EIGEN = 3                   # fd_converged of a cell solved by fd_leading_multipliers
FD_EIGEN_BAND = 0.05                  # ... and where the power iteration's |ln mu| < this (5 %)

__all__ = ["MapSpec", "floquet_map_specs", "converged_floquet_map", "eigen_solve_unconverged_cells",
           "in_fd_workers", "default_workers",
           "MAP_METHODS", "shipped_map_path", "load_floquet_map", "find_floquet_map_path",
           "load_buckling_map", "generate_maps", "MapMismatchError", "MAPS_DIR"]


@dataclass(frozen=True)
class MapSpec:
    name: str                 # file stem in data/maps
    params: RiserParams
    figure: str               # which paper panel(s) it stands beside
    label: str                # short legend text


def floquet_map_specs(base: RiserParams | None = None) -> list[MapSpec]:
    """The five distinct Floquet maps of Figs. 2 and 3."""
    base = base or RiserParams()
    k0 = base.length_m * base.submerged_weight_n_m / base.critical_amplitude_m
    return [
        MapSpec("floquet_a1_6750", base.replace(a1=6.75e3, compensator_stiffness_n_m=None),
                "Fig. 2(1)", "A1 = 6.75e3, k = L W_a/a_c"),
        MapSpec("floquet_a1_13500", base.replace(a1=13.5e3, compensator_stiffness_n_m=None),
                "Fig. 2(2), Fig. 3(2)", "A1 = 13.5e3, k = L W_a/a_c"),
        MapSpec("floquet_a1_27000", base.replace(a1=27.0e3, compensator_stiffness_n_m=None),
                "Fig. 2(3)", "A1 = 27.0e3, k = L W_a/a_c"),
        MapSpec("floquet_k_half", base.replace(a1=13.5e3, compensator_stiffness_n_m=0.5 * k0),
                "Fig. 3(1)", "A1 = 13.5e3, k = L W_a/(2 a_c)"),
        MapSpec("floquet_k_double", base.replace(a1=13.5e3, compensator_stiffness_n_m=2.0 * k0),
                "Fig. 3(3)", "A1 = 13.5e3, k = 2 L W_a/a_c"),
    ]


def shipped_map_path(name: str = DEFAULT_MAP, maps_dir: Path | None = None) -> Path:
    """Path of a shipped map file by name (``floquet_a1_13500``, ``buckling_f_k``, ...)."""
    maps_dir = Path(maps_dir) if maps_dir is not None else MAPS_DIR
    known = [s.name for s in floquet_map_specs()] + [BUCKLING_MAP]
    stem = name[:-3] if name.endswith(".nc") else name
    if stem not in known:
        raise ValueError(f"unknown shipped map {name!r}; known: {known}")
    path = maps_dir / f"{stem}.nc"
    if not path.is_file():
        raise FileNotFoundError(f"shipped map {path} is missing; regenerate with `analysis maps`")
    return path


def find_floquet_map_path(params: RiserParams, maps_dir: Path | None = None) -> Path | None:
    """The shipped Floquet map file made for exactly this riser (fingerprint), or None.

    Several matches (same riser, other N): the one with the most Galerkin modes.
    """
    found = find_maps(Path(maps_dir) if maps_dir is not None else MAPS_DIR, "floquet",
                      params.fingerprint())
    return max(found, key=lambda e: e.n_modes).path if found else None


def load_floquet_map(params: RiserParams, path=None, maps_dir: Path | None = None) -> GridMap:
    """The Floquet map for exactly this riser.

    With ``path``: load it, refusing another riser (``MapMismatchError`` names the
    differing parameters).  Without: the shipped map whose stored fingerprint equals
    ``params.fingerprint()`` (riser and tension model); if none does, ``MapMismatchError``
    listing the shipped Floquet maps and the differences from the default map (Table 1,
    A1 = 13.5e3, k = L W_a / a_c, inextensible).
    """
    maps_dir = Path(maps_dir) if maps_dir is not None else MAPS_DIR
    grid = load_for_riser(params, path, maps_dir, find_floquet_map_path)
    if grid is not None:
        return grid
    detail = ""
    try:
        GridMap.load(maps_dir / f"{DEFAULT_MAP}.nc", expected=params)
    except MapMismatchError as exc:
        detail = f"; against the default map: {exc}"
    except (FileNotFoundError, ValueError):
        pass
    raise MapMismatchError(
        f"no shipped Floquet map was computed for this riser (fingerprint {params.fingerprint()}, "
        f"tension model {params.tension_model}); shipped: {shipped_listing(maps_dir, 'floquet')}"
        f"{detail}. Compute one with `analysis maps` (or give its path)")


def load_buckling_map(path=None) -> BucklingMap:
    """The shipped static-buckling map (critical set-down over f and k)."""
    return BucklingMap.load(path if path is not None else shipped_map_path(BUCKLING_MAP))


def _stderr(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)


def converged_floquet_map(params: RiserParams, omega_grid, amplitude_grid,
                          n_modes: int | None = None, segments: int = FD_SEGMENTS,
                          progress: bool = True, label: str = "floquet map",
                          modal: GridMap | None = None, workers: int = 0,
                          scheme: str = FD_FLOQUET_SCHEME) -> GridMap:
    """Floquet chart with a converged verdict in every cell (issue 12).

    Cells with a <= a_cr (no static buckling at maximum set-down, eq. 18) or Omega >
    ``FD_OMEGA_MAX_RAD_S``: the modal map (``floquet.stability_map``, N modes; its verdicts
    there do not change from N = 16 to 24 but at isolated boundary cells, docs/physics-stability.md
    section 5: all cells that change with N above a_cr lie at Omega <= 0.92 rad/s).  Cells with
    a > a_cr and Omega <= ``FD_OMEGA_MAX_RAD_S``: |mu|max of the linearized finite-difference
    system (``fd_max_multipliers``, S segments, power iteration); where the power iteration
    has not settled after ``FD_MAX_PERIODS`` (dominant multipliers of equal or nearly equal
    modulus: mu, -mu, complex pairs) or its |ln mu| < ``FD_EIGEN_BAND``, the leading multipliers
    by an eigen-solve of the one-period map (``fd_leading_multipliers``: ARPACK, dense if that
    fails).  Extra variables: ``fd_cell`` (1 where the FD value is used),
    ``max_multiplier_modal`` (the modal value everywhere), ``fd_converged`` (FD cells: 1 |mu|
    within ``FD_RTOL``, 2 verdict settled (``FD_VERDICT_FACTOR``), 3 eigen-solve; 1 in modal
    cells).  ``modal``: an already computed modal map of this riser on these axes with these N
    (e.g. the shipped one: the same numbers) instead of recomputing it.

    ``workers`` >= 1: the FD rows (one Omega each: its power iteration, then its cells'
    eigen-solves) go to that many spawned worker processes with one thread each
    (``in_fd_workers``; ``generate_maps`` and ``analysis maps`` use one per CPU), so the numbers
    do not depend on how many there are, nor on the BLAS threads of this process (ARPACK's last
    bits do); rows are independent, each is computed whole by one worker.  ``workers=0`` (the
    default): in this process, with its numba threads over a row's amplitudes and its BLAS
    threads; verdicts the same, |mu| possibly not in the last bits.  ``scheme``, ``segments``:
    the FD operator and grid (default the live simulator's: fourth-order operator, S = 400;
    ``"verlet"``, the paper's second order, the reference; metadata ``fd_scheme``, ``fd_segments``).
    """
    from ..physics.linear import floquet

    if int(workers) < 0:
        raise ValueError(f"workers must be >= 0, got {workers!r}")
    linear_kernel_order(scheme, "converged_floquet_map")       # before the modal part, not after
    n_req = floquet.DEFAULT_N_MODES if n_modes is None else int(n_modes)
    if modal is None:
        grid = floquet.stability_map(params, omega_grid, amplitude_grid, n_modes, progress=progress,
                                     label=f"{label} (modal)")
    else:
        if (modal.fingerprint != params.fingerprint() or int(modal.metadata.get("n_modes", -1)) != n_req
                or not np.array_equal(modal.omega_rad_s, np.asarray(omega_grid, dtype=float))
                or not np.array_equal(modal.amplitude_m, np.asarray(amplitude_grid, dtype=float))):
            raise ValueError("modal map: another riser, N or grid than asked for")
        grid = modal
    a_cr = critical_set_down_m(params)
    am = grid.amplitude_m
    fd_cols = np.flatnonzero(am > a_cr)
    modal = grid.variables["max_multiplier"]
    mm = modal.copy()
    fd_cell = np.zeros(modal.shape, dtype=np.int32)
    fd_conv = np.ones(modal.shape, dtype=np.int32)
    t0 = time.perf_counter()
    fd_rows = np.flatnonzero(grid.omega_rad_s <= FD_OMEGA_MAX_RAD_S + 1e-9) if fd_cols.size else []
    jobs = [(int(i), params, float(grid.omega_rad_s[i]), am[fd_cols], int(segments), float(am.max()),
             str(scheme)) for i in fd_rows]
    n_eigen = n_dense = n_verdict_only = 0
    n_workers = min(int(workers), len(jobs))
    with contextlib.ExitStack() as stack:
        if n_workers:
            rows = stack.enter_context(contextlib.closing(in_fd_workers(_fd_row, jobs, n_workers)))
        else:
            rows = map(functools.partial(_fd_row, parallel=True), jobs)
        for count, (i, mu, status, dense, verdict_only) in enumerate(rows, 1):
            mm[i, fd_cols] = mu
            fd_cell[i, fd_cols] = 1
            fd_conv[i, fd_cols] = status
            n_eigen += int(np.sum(status == FD_STATUS_EIGEN))
            n_dense += dense
            n_verdict_only += verdict_only
            if progress:
                print(f"\r{label} (FD, a > {a_cr:.3f} m, {n_workers or 'no'} worker processes): "
                      f"{count}/{len(jobs)} frequencies, {n_eigen} eigen-solved cells, "
                      f"{time.perf_counter() - t0:.1f} s", end="" if count < len(jobs) else "\n",
                      file=sys.stderr, flush=True)
    unstable = (mm > 1.0 + floquet.STABILITY_TOLERANCE).astype(np.int32)
    meta = {k: v for k, v in grid.metadata.items() if k in (
        "n_modes", "basis_size", "tension_model", "method", "step_phase_rad", "stability_tolerance",
        "omega_1_rad_s", "omega_N_rad_s", "heave_convention", "compute_seconds")}
    meta.update({
        "method": "converged: modal (half-period RK8, N modes) where a <= a_cr or Omega > "
                  "fd_omega_max_rad_s; linearized FD (scheme fd_scheme, S segments, power iteration, "
                  "ARPACK eigen-solve of the one-period map where it does not settle) where "
                  "a > a_cr and Omega <= fd_omega_max_rad_s",
        "map_method": "converged",
        "modal_method": grid.metadata["method"],
        "fd_region": f"a > a_cr (static buckling at maximum set-down, eq. 18) and Omega <= "
                     f"{FD_OMEGA_MAX_RAD_S} rad/s",
        "fd_omega_max_rad_s": FD_OMEGA_MAX_RAD_S,
        "fd_critical_set_down_m": float(a_cr),
        "fd_segments": int(segments),
        "fd_scheme": str(scheme),
        "fd_step": "the simulator scheme fd_scheme with A2 = 0, step of RiserSimulator.plan_steps "
                   "with cfl = fd_cfl at the largest heave of the chart",
        "fd_cfl": FD_CFL,
        "fd_rtol": FD_RTOL,
        "fd_rtol_estimates": FD_RTOL_ESTIMATES,        # successive block estimates within fd_rtol
        "fd_block_periods": FD_BLOCK,
        "fd_max_periods": FD_MAX_PERIODS,
        "fd_verdict_factor": FD_VERDICT_FACTOR,
        "fd_min_growth": 1e4,
        "fd_cells": int(fd_cell.sum()),
        "fd_unconverged_cells": int(np.sum((fd_cell == 1) & (fd_conv == 0))),
        "fd_verdict_only_cells": n_verdict_only,       # status 2 before the eigen-solve
        **_EIGEN_METADATA,
        "fd_eigen_cells": n_eigen,
        "fd_eigen_dense_cells": n_dense,
        "fd_workers": n_workers,
        "compute_seconds": round(float(grid.metadata["compute_seconds"]) + time.perf_counter() - t0, 3),
    })
    return GridMap(kind="floquet", omega_rad_s=grid.omega_rad_s, amplitude_m=am,
                   variables={"max_multiplier": mm, "unstable": unstable, "fd_cell": fd_cell,
                              "max_multiplier_modal": modal, "fd_converged": fd_conv},
                   params=params, metadata=meta,
                   units={"max_multiplier": "1", "unstable": "1", "fd_cell": "1",
                          "max_multiplier_modal": "1", "fd_converged": "1"})


_EIGEN_METADATA = {
    "fd_eigen_method": "ARPACK eigs (implicitly restarted Arnoldi, which=LM) on the one-period "
                       "map of the linear Verlet scheme (fd_scheme), dense monodromy eigenvalues if it "
                       "does not converge; cells where the power iteration did not settle "
                       "or |ln mu| < fd_eigen_band",
    "fd_eigen_band": FD_EIGEN_BAND,
    "fd_eigen_multipliers": FD_EIGEN_MULTIPLIERS,
    "fd_eigen_tol": FD_EIGEN_TOL,
    "fd_eigen_krylov": FD_EIGEN_KRYLOV,
}

#: Thread pools a worker of ``in_fd_workers`` holds to one thread (numba's, OpenMP's, BLAS's).
_WORKER_THREAD_VARIABLES = ("NUMBA_NUM_THREADS", "OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS",
                            "MKL_NUM_THREADS")


def default_workers() -> int:
    """Worker processes for the FD rows by default: one per CPU this process may run on (its
    affinity mask, so a CPU-limited container counts its own CPUs, not the host's)."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:                      # no affinity on this platform
        return os.cpu_count() or 1


def in_fd_workers(fn, jobs, workers: int):
    """``fn(job)`` for every job, yielded as they finish, computed by ``workers`` spawned
    processes each held to one thread (``fn`` and the jobs must pickle; the caller's script needs
    the ``if __name__ == "__main__"`` guard that spawning requires, else the pool breaks).

    Spawned, not forked: numba's thread pool is not fork-safe once a parallel kernel has run here
    (the modal chart).  One thread each: a worker with numba's and OpenBLAS's default pools of
    one thread per core, times the workers, oversubscribes the cores (measured: 267 s against
    40 s for the FD cells of the A1 = 13.5e3 chart with 2 workers on 2 cores), and the BLAS
    thread count changes ARPACK's last bits.  The variables are set in this process's
    environment only while the jobs are submitted (the workers start then and inherit it; a
    ``ProcessPoolExecutor`` starts no replacement later: a worker that dies raises
    ``BrokenProcessPool`` here instead of leaving its job waiting).  The workers ignore SIGINT:
    Ctrl-C stops this process, which cancels the jobs not started and waits for the running ones."""
    jobs = list(jobs)
    saved = {k: os.environ.get(k) for k in _WORKER_THREAD_VARIABLES}
    os.environ.update({k: "1" for k in _WORKER_THREAD_VARIABLES})
    try:
        pool = ProcessPoolExecutor(max_workers=int(workers), mp_context=mp.get_context("spawn"),
                                   initializer=signal.signal, initargs=(signal.SIGINT, signal.SIG_IGN))
        try:
            futures = [pool.submit(fn, job) for job in jobs]
        except BaseException:
            pool.shutdown(wait=True, cancel_futures=True)
            raise
    finally:
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v
    try:
        for done in as_completed(futures):
            yield done.result()
    finally:
        pool.shutdown(wait=True, cancel_futures=True)


def _fd_row(job, parallel: bool = False):
    """The converged chart's FD cells of one Omega (a worker's job: serial kernels; ``parallel``:
    numba threads over the amplitudes): the power iteration (``fd_max_multipliers`` with the
    map's settings), then the eigen-solve (``_eigen_solve_cell``) of the cells it left
    unconverged or within ``FD_EIGEN_BAND`` of |mu| = 1.  ``job``: (row index i, params, Omega,
    amplitudes, S, design heave, scheme).  Returns (i, |mu| (na,), status (na,) int32, number of dense
    solves, number of cells the power iteration stopped at the verdict (status 2, counted before
    the eigen-solve: metadata ``fd_verdict_only_cells``))."""
    i, params, omega_rad_s, amplitudes_m, segments, design_heave_m, scheme = job
    row = fd_max_multipliers(params, omega_rad_s, amplitudes_m, segments, block=FD_BLOCK,
                             rtol=FD_RTOL, max_periods=FD_MAX_PERIODS,
                             verdict_factor=FD_VERDICT_FACTOR, cfl=FD_CFL,
                             design_heave_m=design_heave_m, parallel=parallel, scheme=scheme)
    mu = np.array(row.max_multiplier, dtype=float)
    status = row.status.astype(np.int32)
    verdict_only = int(np.sum(status == 2))
    dense = 0
    for j in np.flatnonzero(_needs_eigen_solve(mu, status)):
        spec = _eigen_solve_cell(params, omega_rad_s, float(row.amplitude_m[j]), segments, FD_CFL,
                                 design_heave_m, scheme, parallel)
        mu[j] = spec.max_multiplier
        status[j] = FD_STATUS_EIGEN
        dense += spec.method == "dense"
    return i, mu, status, dense, verdict_only


def map_fd_scheme(metadata: dict) -> str:
    """The FD scheme a converged map was made with: its ``fd_scheme`` (maps made before the
    fourth-order FD cells described the second-order scheme ``"verlet"`` in words there)."""
    name = str(metadata.get("fd_scheme", "verlet"))
    return name if " " not in name else "verlet"


def _needs_eigen_solve(mu, status):
    """FD cells to eigen-solve: power iteration unconverged (status 0) or |ln mu| < the band
    (its estimate, biased low by up to ~10 % (0.104 in ln mu measured) where the verdict stop
    or a slow convergence ratio ended it, could sit on the wrong side of 1); NaN counts as near.  Not those solved already."""
    with np.errstate(divide="ignore", invalid="ignore"):
        near_one = ~(np.abs(np.log(mu)) >= FD_EIGEN_BAND)
    return (status != FD_STATUS_EIGEN) & ((status == 0) | near_one)


def _eigen_solve_cell(params, omega_rad_s, amplitude_m, segments, cfl, design_heave_m, scheme,
                      parallel=True):
    return fd_leading_multipliers(params, float(omega_rad_s), float(amplitude_m), int(segments),
                                  n_multipliers=FD_EIGEN_MULTIPLIERS, tol=FD_EIGEN_TOL,
                                  krylov_size=FD_EIGEN_KRYLOV, cfl=float(cfl),
                                  design_heave_m=float(design_heave_m), parallel=parallel,
                                  scheme=scheme)


def eigen_solve_unconverged_cells(grid: GridMap, progress: bool = True,
                                  label: str = "floquet map") -> GridMap:
    """The FD cells of a converged map that the power iteration left unconverged
    (``fd_converged`` 0) or within ``FD_EIGEN_BAND`` of |mu| = 1 (``_needs_eigen_solve``),
    solved by ``fd_leading_multipliers`` (ARPACK on the one-period map, ``FD_EIGEN_MULTIPLIERS``
    largest |mu| to ``FD_EIGEN_TOL``; the map's S, cfl and step): ``max_multiplier`` there is
    |mu|max, ``fd_converged`` 3, ``unstable`` recomputed.  ``converged_floquet_map`` solves them
    row by row already; this is for a map saved before (``bench/regenerate_converged_floquet.py``
    resumes such slices) or made with an older band.  Metadata: ``fd_eigen_cells`` (how many),
    ``fd_eigen_dense_cells`` (of them, where ARPACK failed and the dense monodromy was solved),
    the settings.  Cells already solved (status 3) are kept, so a map is solved once."""
    from ..physics.linear import floquet

    md = grid.metadata
    if md.get("map_method") != "converged":
        raise ValueError("eigen_solve_unconverged_cells needs a converged map (map_method)")
    v = {k: np.array(a) for k, a in grid.variables.items()}
    cells = np.argwhere((v["fd_cell"] == 1) & _needs_eigen_solve(v["max_multiplier"], v["fd_converged"]))
    if cells.size == 0 and md.get("fd_eigen_band") == FD_EIGEN_BAND:
        return grid
    t0 = time.perf_counter()
    dense = 0
    for count, (i, j) in enumerate(cells, 1):
        spec = _eigen_solve_cell(grid.params, grid.omega_rad_s[i], grid.amplitude_m[j],
                                 md["fd_segments"], md["fd_cfl"], grid.amplitude_m.max(),
                                 map_fd_scheme(md))
        v["max_multiplier"][i, j] = spec.max_multiplier
        v["fd_converged"][i, j] = FD_STATUS_EIGEN
        dense += spec.method == "dense"
        if progress:
            print(f"\r{label} (FD eigen-solve): {count}/{len(cells)} cells, "
                  f"{time.perf_counter() - t0:.1f} s", end="" if count < len(cells) else "\n",
                  file=sys.stderr, flush=True)
    v["unstable"] = (v["max_multiplier"] > 1.0 + floquet.STABILITY_TOLERANCE).astype(np.int32)
    meta = {k: val for k, val in md.items() if k != "fd_eigen_solved"}
    meta.update({
        **_EIGEN_METADATA,
        "fd_eigen_cells": int(len(cells)) + int(md.get("fd_eigen_cells", 0)),
        "fd_eigen_dense_cells": dense + int(md.get("fd_eigen_dense_cells", 0)),
        "fd_unconverged_cells": int(np.sum((v["fd_cell"] == 1) & (v["fd_converged"] == 0))),
        "compute_seconds": round(float(md.get("compute_seconds", 0.0)) + time.perf_counter() - t0, 3),
    })
    return GridMap(kind=grid.kind, omega_rad_s=grid.omega_rad_s, amplitude_m=grid.amplitude_m,
                   variables=v, params=grid.params, metadata=meta, units=dict(grid.units))


def generate_maps(out_dir: Path | None = None, n_modes: int | None = None,
                  n_omega: int = N_OMEGA, n_amplitude: int = N_AMPLITUDE,
                  names: list[str] | None = None, base: RiserParams | None = None,
                  progress: bool = True, buckling: bool = True, method: str = "converged",
                  workers: int | None = None) -> dict:
    """(Re)compute the shipped maps; returns {name: path}.  Progress lines on stderr.

    ``method``: "converged" (default, ``converged_floquet_map``) or "modal" (the Galerkin chart
    alone, e.g. N = 10 to reproduce the paper's figures).  ``workers``: processes for the FD rows
    of the converged maps (``converged_floquet_map``; default ``default_workers()``, one per CPU;
    the maps' numbers are the same for any count >= 1)."""
    from ..physics.linear import floquet

    if method not in MAP_METHODS:
        raise ValueError(f"method must be one of {MAP_METHODS}, got {method!r}")

    out_dir = Path(out_dir) if out_dir is not None else MAPS_DIR
    n_modes = floquet.DEFAULT_N_MODES if n_modes is None else int(n_modes)
    om = np.linspace(*OMEGA_RANGE_RAD_S, n_omega)
    am = np.linspace(*AMPLITUDE_RANGE_M, n_amplitude)
    specs = [s for s in floquet_map_specs(base) if names is None or s.name in names]
    written = {}
    if progress:
        _stderr(f"analysis maps: numba kernel ready in {floquet.warm_up():.1f} s")
    for spec in specs:
        t0 = time.perf_counter()
        if method == "converged":
            grid = converged_floquet_map(spec.params, om, am, n_modes, progress=progress,
                                         label=spec.name,
                                         workers=default_workers() if workers is None else workers)
        else:
            grid = floquet.stability_map(spec.params, om, am, n_modes, progress=progress,
                                         label=spec.name)
            grid.metadata["map_method"] = "modal"
        grid.metadata["figure"] = spec.figure
        grid.metadata["label"] = spec.label
        grid.metadata["static_critical_set_down_m"] = critical_set_down_m(spec.params, "eigen")
        written[spec.name] = grid.save(out_dir / f"{spec.name}.nc")
        if progress:
            _stderr(f"{spec.name}: {grid.variables['unstable'].mean() * 100:.1f}% unstable, "
                    f"{time.perf_counter() - t0:.1f} s -> {written[spec.name]}")
    if buckling and (names is None or BUCKLING_MAP in names):
        base_p = base or RiserParams()
        k0 = base_p.length_m * base_p.submerged_weight_n_m / base_p.critical_amplitude_m

        def report(i, n):
            if progress:
                print(f"\r{BUCKLING_MAP}: {i}/{n} pretension factors", end="" if i < n else "\n",
                      file=sys.stderr, flush=True)

        bmap = static_buckling_map(BUCKLING_F_GRID, BUCKLING_K_FACTORS * k0, base_p,
                                   method="eigen", progress=report)
        written[BUCKLING_MAP] = bmap.save(out_dir / f"{BUCKLING_MAP}.nc")
    return written


def count_changed_cells(a: GridMap, b: GridMap) -> int:
    """Number of cells whose stability verdict differs between two maps on one grid."""
    if a.omega_rad_s.shape != b.omega_rad_s.shape or a.amplitude_m.shape != b.amplitude_m.shape:
        raise ValueError("maps are on different grids")
    return int(np.sum(a.variables["unstable"] != b.variables["unstable"]))
