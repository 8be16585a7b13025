"""Checks of the FD Floquet eigen-solve (issue 12): ARPACK on the one-period map against the dense
monodromy, against the power iteration where that converged, and on a converged map's cells.

    PYTHONPATH=riser_monitor nice -n 10 .venv/bin/python bench/check_fd_eigen_solve.py \\
        [--checks dense,power,verdict,map] [--map FILE] [--sample 10] [--margin 0.15] [--from-margin 0]

* ``dense``: |mu|max of ``fd_leading_multipliers`` (ARPACK) and of the dense monodromy
  (2 (S - 1) periods, LAPACK) at S = 60 and 100, A1 = 13.5e3, cells where the power iteration of
  the shipped chart did not settle (and two it did); also the conformal-symplectic identity of
  the scheme: sum ln|mu_i| = 2 (S - 1) ln d, d = exp(-c T / 2) (det of the period map).
* ``power``: a seeded sample of the map's power-iteration cells (status 1 and 2, |ln mu| < 0.25)
  at the map's S: ln(mu_power / mu_eigen) per status (the power estimate's error).
* ``verdict``: every verdict-stopped cell (status 2) with |ln mu| < ``--margin`` against the
  eigen-solve (does a verdict flip?);
* ``map``: the map's status counts, cells solved densely, and the cells within 1 % of 1.
"""
from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "riser_monitor"))

from riser_monitor.maps import stability_maps as sm  # noqa: E402
from riser_monitor.maps.store import GridMap  # noqa: E402
from riser_monitor.physics.linear.fd_floquet import (  # noqa: E402
    fd_leading_multipliers, fd_max_multipliers)

CELLS = [(0.6, 4.25), (0.29, 4.65), (0.14, 4.10), (0.53, 4.00), (0.18, 3.75), (0.2, 4.5),
         (0.4, 3.5)]


def check_dense(params, segments_list=(60, 100)) -> float:
    worst = 0.0
    for S in segments_list:
        for om, a in CELLS:
            t0 = time.process_time()
            e = fd_leading_multipliers(params, om, a, S, cfl=sm.FD_CFL, design_heave_m=5.0)
            t1 = time.process_time()
            d = fd_leading_multipliers(params, om, a, S, cfl=sm.FD_CFL, design_heave_m=5.0,
                                       dense=True, n_multipliers=2 * (S - 1))
            t2 = time.process_time()
            pi = fd_max_multipliers(params, om, [a], S, block=sm.FD_BLOCK, rtol=sm.FD_RTOL,
                                    max_periods=sm.FD_MAX_PERIODS, verdict_factor=sm.FD_VERDICT_FACTOR,
                                    cfl=sm.FD_CFL, design_heave_m=5.0)
            rel = e.max_multiplier / d.max_multiplier - 1.0
            det = np.sum(np.log(np.abs(d.multipliers))) / (2 * (S - 1) * math.log(d.damping_modulus)) - 1
            worst = max(worst, abs(rel))
            top = ", ".join(f"{m.real:+.4f}{m.imag:+.4f}j" for m in e.multipliers[:4])
            print(f"S={S} ({om}, {a}): arnoldi {e.max_multiplier:.8f} ({e.periods} periods, "
                  f"{t1 - t0:.2f} CPU s)  dense {d.max_multiplier:.8f} ({d.periods}, {t2 - t1:.2f} s)"
                  f"  rel {rel:+.1e}  det rel {det:+.1e}  power {pi.max_multiplier[0]:.6f} "
                  f"(status {pi.status[0]}, {pi.periods[0]} periods)  top: {top}", flush=True)
    print(f"dense: worst |rel| arnoldi vs dense {worst:.1e}")
    return worst


def check_power(grid: GridMap, sample: int) -> None:
    v = grid.variables
    mm = v["max_multiplier"]
    rng = np.random.default_rng(1)
    for status in (1, 2):
        cand = np.argwhere((v["fd_cell"] == 1) & (v["fd_converged"] == status)
                           & (np.abs(np.log(mm)) < 0.25))
        if not len(cand):
            continue
        errs = []
        for i, j in cand[rng.choice(len(cand), min(sample, len(cand)), replace=False)]:
            e = fd_leading_multipliers(grid.params, float(grid.omega_rad_s[i]), float(grid.amplitude_m[j]),
                                       int(grid.metadata["fd_segments"]), cfl=float(grid.metadata["fd_cfl"]),
                                       design_heave_m=float(grid.amplitude_m.max()),
                                       scheme=sm.map_fd_scheme(grid.metadata))
            errs.append(math.log(mm[i, j] / e.max_multiplier))
            print(f"status {status} ({grid.omega_rad_s[i]:.2f}, {grid.amplitude_m[j]:.2f}): power "
                  f"{mm[i, j]:.5f} eigen {e.max_multiplier:.5f} ln ratio {errs[-1]:+.4f}", flush=True)
        errs = np.array(errs)
        print(f"power status {status}: {len(errs)} cells, ln(power/eigen) min {errs.min():+.4f} "
              f"max {errs.max():+.4f}, max |.| {np.abs(errs).max():.4f} (band {sm.FD_EIGEN_BAND})")


def check_verdict_stop(grid: GridMap, margin: float, from_margin: float = 0.0) -> None:
    """Every FD cell that the verdict stop ended (status 2) with ``from_margin`` <= |ln mu| < ``margin`` against the
    eigen-solve: a verdict flips only if the power estimate is on the wrong side of 1."""
    v = grid.variables
    mm = v["max_multiplier"]
    ln = np.abs(np.log(mm))
    cells = np.argwhere((v["fd_cell"] == 1) & (v["fd_converged"] == 2) & (ln < margin) & (ln >= from_margin))
    flips, worst, t0 = 0, 0.0, time.process_time()
    for i, j in cells:
        e = fd_leading_multipliers(grid.params, float(grid.omega_rad_s[i]), float(grid.amplitude_m[j]),
                                   int(grid.metadata["fd_segments"]), cfl=float(grid.metadata["fd_cfl"]),
                                   design_heave_m=float(grid.amplitude_m.max()),
                                   scheme=sm.map_fd_scheme(grid.metadata))
        worst = max(worst, abs(math.log(mm[i, j] / e.max_multiplier)))
        if (mm[i, j] > 1.0) != (e.max_multiplier > 1.0):
            flips += 1
            print(f"  flip ({grid.omega_rad_s[i]:.2f}, {grid.amplitude_m[j]:.2f}): power {mm[i, j]:.5f} "
                  f"eigen {e.max_multiplier:.5f}", flush=True)
    print(f"verdict stop: {len(cells)} status-2 cells with {from_margin} <= |ln mu| < {margin}: {flips} verdicts differ "
          f"from the eigen-solve, max |ln(power/eigen)| {worst:.4f}; {time.process_time() - t0:.0f} CPU s")


def check_map(grid: GridMap) -> None:
    v, md = grid.variables, grid.metadata
    fd = v["fd_cell"] == 1
    st = v["fd_converged"]
    counts = {k: int(np.sum(fd & (st == k))) for k in range(4)}
    near = fd & (np.abs(v["max_multiplier"] - 1.0) <= 0.01)
    print(f"map: FD cells {int(fd.sum())}, status counts {counts} (0 not converged, 1 power rtol, "
          f"2 verdict stop, 3 eigen-solve), dense {md.get('fd_eigen_dense_cells')}, "
          f"unstable {v['unstable'].mean() * 100:.2f} %")
    print(f"map: cells within 1 % of 1: {int(near.sum())}")
    for i, j in np.argwhere(near):
        print(f"  ({grid.omega_rad_s[i]:.2f}, {grid.amplitude_m[j]:.2f}): {v['max_multiplier'][i, j]:.5f} "
              f"status {st[i, j]}")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--checks", default="dense,power,map")
    ap.add_argument("--map", type=Path, default=None, help="a converged map (default: the shipped one)")
    ap.add_argument("--sample", type=int, default=10)
    ap.add_argument("--margin", type=float, default=0.15, help="verdict check: status-2 cells with |ln mu| below")
    ap.add_argument("--from-margin", type=float, default=0.0, help="verdict check: ... and not below")
    args = ap.parse_args(argv)
    checks = set(args.checks.split(","))
    spec = {s.name: s for s in sm.floquet_map_specs()}["floquet_a1_13500"]
    grid = GridMap.load(args.map) if args.map else GridMap.load(sm.shipped_map_path(spec.name), expected=spec.params)
    if "dense" in checks:
        check_dense(spec.params)
    if "power" in checks:
        check_power(grid, args.sample)
    if "verdict" in checks:
        check_verdict_stop(grid, args.margin, args.from_margin)
    if "map" in checks:
        check_map(grid)
    return 0


if __name__ == "__main__":
    sys.exit(main())
