"""Generate the shipped extensible-riser maps (issue 7) with the project's own generators.

    PYTHONPATH=riser_monitor .venv/bin/python bench/generate_extensible_maps.py floquet [--a1 6750 13500 27000]
    PYTHONPATH=riser_monitor .venv/bin/python bench/generate_extensible_maps.py equilibrium   # minutes

Same grids, N and S as the shipped inextensible floquet_a1_<A1>.nc and
equilibrium_A1_13500_S400_<fp>.nc; Table 1, k = L W_a / a_c (the total quasi-static
stiffness), tension_model = "extensible"; Floquet maps for the given A1 (default 13.5e3),
the equilibrium map for A1 = 13.5e3.  Files go to data/maps/ with the
model in the name.  Progress on stderr.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from riser_monitor.physics.linear import floquet
from riser_monitor.physics.linear.buckling import critical_set_down_m
from riser_monitor.maps.equilibrium_maps import (MAP_DIR, PAPER_AMPLITUDE_GRID, PAPER_OMEGA_GRID,
                                                    equilibrium_map)
from riser_monitor.physics.model.params import RiserParams
from riser_monitor.maps.stability_maps import (AMPLITUDE_RANGE_M, N_AMPLITUDE, N_OMEGA,
                                                  OMEGA_RANGE_RAD_S)

PARAMS = RiserParams(a1=13.5e3, tension_model="extensible")


def floquet_map(out_dir: Path, a1: float = 13.5e3) -> Path:
    params = PARAMS.replace(a1=float(a1))
    name = f"floquet_a1_{params.a1:.0f}_extensible"
    om = np.linspace(*OMEGA_RANGE_RAD_S, N_OMEGA)
    am = np.linspace(*AMPLITUDE_RANGE_M, N_AMPLITUDE)
    floquet.warm_up()
    grid = floquet.stability_map(params, om, am, floquet.DEFAULT_N_MODES, progress=True, label=name)
    grid.metadata["figure"] = "Fig. 2 with the extensible riser (issue 7)"
    grid.metadata["label"] = f"A1 = {params.a1:g}, k = L W_a/a_c, extensible"
    grid.metadata["static_critical_set_down_m"] = critical_set_down_m(params, "eigen")
    return grid.save(out_dir / f"{name}.nc")


def equilibrium(out_dir: Path, segments: int, workers: int) -> Path:
    grid = equilibrium_map(PARAMS, PAPER_OMEGA_GRID, PAPER_AMPLITUDE_GRID, segments=segments,
                           workers=workers, progress=True)
    name = f"equilibrium_A1_{PARAMS.a1:.0f}_S{segments}_extensible_{PARAMS.fingerprint()}.nc"
    return grid.save(out_dir / name)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("which", choices=("floquet", "equilibrium"))
    ap.add_argument("--out-dir", type=Path, default=MAP_DIR)
    ap.add_argument("--segments", type=int, default=400)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--a1", type=float, nargs="+", default=[13.5e3], help="Floquet maps: A1 values")
    a = ap.parse_args(argv)
    a.out_dir.mkdir(parents=True, exist_ok=True)
    paths = ([floquet_map(a.out_dir, a1) for a1 in a.a1] if a.which == "floquet"
             else [equilibrium(a.out_dir, a.segments, a.workers)])
    for path in paths:
        print(f"wrote {path}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
