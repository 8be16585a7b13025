"""Regenerate shipped Floquet maps as converged maps (issue 12) reusing their modal part.

The converged map (``stability_maps.converged_floquet_map``) is the modal map (N = 16) plus the
linearized FD cells (a > a_cr, Omega <= 1 rad/s).  The modal part of a shipped N = 16 map is
exactly what ``floquet.stability_map`` would recompute (same code, grid and N), so this script
takes it from the shipped file (its ``max_multiplier_modal`` if that is already a converged map)
and computes only the FD cells; ``analysis maps`` recomputes everything.  Writes ``OUT_DIR/<name>.nc`` (default: a temporary directory, copy by hand).
The Omega axis is cut into slices of ``--chunk-rows`` FD rows (the modal rows above 1 rad/s go
with the last), computed by ``--workers`` processes; each finished slice is saved as
``OUT_DIR/parts/<name>_<lo>_<hi>.nc`` and reused by a rerun, so an interrupted run resumes
(a slice saved before the eigen-solve of its unconverged cells gets it then, and is saved again).

    PYTHONPATH=riser_monitor nice -n 10 .venv/bin/python bench/regenerate_converged_floquet.py \\
        floquet_a1_13500 [floquet_a1_6750 ...] [--out-dir DIR] [--workers 2]
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "riser_monitor"))

from riser_monitor.maps import stability_maps as sm  # noqa: E402
from riser_monitor.maps.store import GridMap  # noqa: E402
from riser_monitor.physics.linear.buckling import critical_set_down_m  # noqa: E402


def _chunk(job):
    """Converged map of one Omega slice in a worker process (``stability_maps.in_fd_workers``:
    spawned, one thread); saved to ``part`` (reused if it exists)."""
    name, lo, hi, part = job
    if part.is_file():
        grid = GridMap.load(part)
        md = grid.metadata
        if (sm.map_fd_scheme(md) != sm.FD_FLOQUET_SCHEME or md.get("fd_cfl") != sm.FD_CFL
                or md.get("fd_segments") != sm.FD_SEGMENTS
                or md.get("fd_rtol_estimates") != sm.FD_RTOL_ESTIMATES):
            raise SystemExit(f"{part} was made with other FD settings (scheme {sm.map_fd_scheme(md)}, "
                             f"cfl {md.get('fd_cfl')}, S {md.get('fd_segments')}); delete it or use "
                             f"another --out-dir")
        solved = sm.eigen_solve_unconverged_cells(grid, label=f"{name}[{lo}:{hi}]")
        if solved is not grid:                # saved before (all of) its eigen-solve
            solved.save(part)
        return solved
    spec = {s.name: s for s in sm.floquet_map_specs()}[name]
    modal = _modal_part(GridMap.load(sm.shipped_map_path(name), expected=spec.params))
    sl = GridMap(kind=modal.kind, omega_rad_s=modal.omega_rad_s[lo:hi], amplitude_m=modal.amplitude_m,
                 variables={k: v[lo:hi] for k, v in modal.variables.items()}, params=modal.params,
                 metadata=dict(modal.metadata), units=dict(modal.units))
    grid = sm.converged_floquet_map(spec.params, sl.omega_rad_s, sl.amplitude_m,
                                    int(modal.metadata["n_modes"]), label=f"{name}[{lo}:{hi}]", modal=sl,
                                    workers=0)
    grid.save(part)
    return grid


def _modal_part(grid: GridMap) -> GridMap:
    """The modal map itself, or the modal part of a shipped converged map (``max_multiplier_modal``)."""
    if grid.metadata.get("map_method") != "converged":
        return grid
    from riser_monitor.physics.linear.floquet import STABILITY_TOLERANCE
    mm = grid.variables["max_multiplier_modal"]
    meta = dict(grid.metadata, method=grid.metadata["modal_method"], map_method="modal")
    return GridMap(kind=grid.kind, omega_rad_s=grid.omega_rad_s, amplitude_m=grid.amplitude_m,
                   variables={"max_multiplier": mm,
                              "unstable": (mm > 1.0 + STABILITY_TOLERANCE).astype(np.int32)},
                   params=grid.params, metadata=meta,
                   units={"max_multiplier": "1", "unstable": "1"})


def _merge(parts: list[GridMap]) -> GridMap:
    meta = dict(parts[0].metadata)
    for key in ("fd_cells", "fd_unconverged_cells", "fd_verdict_only_cells", "fd_eigen_cells",
                "fd_eigen_dense_cells"):
        meta[key] = int(sum(int(p.metadata[key]) for p in parts))
    meta["compute_seconds"] = round(max(float(p.metadata["compute_seconds"]) for p in parts), 3)
    return GridMap(kind="floquet", omega_rad_s=np.concatenate([p.omega_rad_s for p in parts]),
                   amplitude_m=parts[0].amplitude_m,
                   variables={k: np.concatenate([p.variables[k] for p in parts])
                              for k in parts[0].variables},
                   params=parts[0].params, metadata=meta, units=dict(parts[0].units))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    specs = {s.name: s for s in sm.floquet_map_specs()}
    ap.add_argument("names", nargs="+", choices=sorted(specs))
    ap.add_argument("--out-dir", type=Path, default=Path("/tmp/converged_floquet_maps"))
    ap.add_argument("--workers", type=int, default=sm.default_workers(),
                    help="worker processes, one thread each (default: one per CPU)")
    ap.add_argument("--chunk-rows", type=int, default=4, help="FD rows (Omega values) per slice")
    args = ap.parse_args(argv)
    args.out_dir.mkdir(parents=True, exist_ok=True)
    for name in args.names:
        spec = specs[name]
        t0 = time.perf_counter()
        modal = _modal_part(GridMap.load(sm.shipped_map_path(name), expected=spec.params))
        n_fd = int(np.sum(modal.omega_rad_s <= sm.FD_OMEGA_MAX_RAD_S + 1e-9))
        cuts = (list(range(0, n_fd, max(1, args.chunk_rows))) or [0]) + [modal.omega_rad_s.size]
        (args.out_dir / "parts").mkdir(exist_ok=True)
        jobs = [(name, cuts[k], cuts[k + 1], args.out_dir / "parts" / f"{name}_{cuts[k]}_{cuts[k + 1]}.nc")
                for k in range(len(cuts) - 1)]
        # one thread per worker (numba's and OpenBLAS's pools per worker made it 7x slower)
        parts = sorted(sm.in_fd_workers(_chunk, jobs, args.workers), key=lambda g: g.omega_rad_s[0])
        grid = _merge(parts)
        grid.metadata["figure"] = spec.figure
        grid.metadata["label"] = spec.label
        grid.metadata["static_critical_set_down_m"] = critical_set_down_m(spec.params, "eigen")
        path = grid.save(args.out_dir / f"{name}.nc")
        v = grid.variables
        changed = int(((v["max_multiplier_modal"] > 1.0 + 1e-6).astype(int) != v["unstable"]).sum())
        print(f"{name}: {changed} cells changed verdict against the modal map, "
              f"{grid.metadata['fd_cells']} FD cells ({grid.metadata['fd_eigen_cells']} by eigen-solve, "
              f"{grid.metadata['fd_unconverged_cells']} not converged), {time.perf_counter() - t0:.0f} s -> {path}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
