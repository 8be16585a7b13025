"""Are a converged Floquet chart's FD verdicts converged in S and in the step? (issue 12)

Each checked FD cell of the chart is solved again with ``fd_leading_multipliers`` (ARPACK on the
one-period map) on a refined system, by default the same operator at S = 800 with the step 0.3
of its Verlet limit, and its verdict compared with the chart's.  Cells checked:

* every FD cell whose verdict differs between the chart and ``--against`` (another chart on the
  same grid, e.g. the one shipped before: ``git show REV:riser_monitor/riser_monitor/data/maps/
  floquet_a1_13500.nc > /tmp/old.nc``), counted for both charts: which of the two has the refined
  system's verdict;
* ``--sample`` random FD cells with |ln mu| < ``--near`` where the two agree (or all FD cells
  near 1 without ``--against``).

    PYTHONPATH=riser_monitor nice -n 10 .venv/bin/python bench/check_fd_convergence.py MAP.nc \\
        [--against OLD.nc] [--segments 800] [--cfl 0.3] [--sample 20] [--near 0.1]

Prints one line per cell (chart, other chart, refined |mu|, ARPACK or dense, CPU s) and the
counts; cells within 1 % of 1 in the refined system are marked (the Done-when of issue 12
allows such exceptions).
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
from riser_monitor.physics.linear.fd_floquet import fd_leading_multipliers  # noqa: E402


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("map", type=Path)
    ap.add_argument("--against", type=Path, default=None)
    ap.add_argument("--segments", type=int, default=800)
    ap.add_argument("--cfl", type=float, default=0.3)
    ap.add_argument("--scheme", default=None, help="refined system's scheme (default: the chart's)")
    ap.add_argument("--sample", type=int, default=20)
    ap.add_argument("--near", type=float, default=0.1)
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args(argv)
    chart = GridMap.load(args.map)
    other = GridMap.load(args.against, expected=chart.params) if args.against else None
    scheme = args.scheme or sm.map_fd_scheme(chart.metadata)
    v = chart.variables
    fd = v["fd_cell"] == 1
    mu = v["max_multiplier"]
    unstable = v["unstable"] == 1
    groups = []
    if other is not None:
        if other.omega_rad_s.shape != chart.omega_rad_s.shape or other.amplitude_m.shape != chart.amplitude_m.shape:
            raise SystemExit("the two charts are on different grids")
        ou = other.variables["unstable"] == 1
        groups.append(("changed", np.argwhere(fd & (ou != unstable))))
        same = fd & (ou == unstable)
    else:
        ou, same = None, fd
    pool = np.argwhere(same & (np.abs(np.log(mu)) < args.near))
    rng = np.random.default_rng(args.seed)
    pick = pool[rng.choice(len(pool), size=min(args.sample, len(pool)), replace=False)] if len(pool) else pool
    groups.append(("near 1", pick))
    print(f"{args.map.name}: chart {sm.map_fd_scheme(chart.metadata)} S = {chart.metadata['fd_segments']} "
          f"cfl {chart.metadata['fd_cfl']}; refined: {scheme} S = {args.segments} cfl {args.cfl}", flush=True)
    for name, cells in groups:
        right = right_other = edge = 0
        wrong = []
        for i, j in cells:
            om, a = float(chart.omega_rad_s[i]), float(chart.amplitude_m[j])
            t0 = time.process_time()
            ref = fd_leading_multipliers(chart.params, om, a, args.segments, cfl=args.cfl,
                                         design_heave_m=float(chart.amplitude_m.max()), scheme=scheme)
            ref_unstable = ref.max_multiplier > 1.0 + 1e-6
            ok = ref_unstable == bool(unstable[i, j])
            right += ok
            near = abs(ref.max_multiplier - 1.0) <= 0.01
            edge += (not ok) and near
            line = (f"  {name:7s} ({om:.2f}, {a:.2f}): chart {mu[i, j]:.4f} (status {v['fd_converged'][i, j]})")
            if ou is not None:
                right_other += ref_unstable == bool(ou[i, j])
                line += f"  other {other.variables['max_multiplier'][i, j]:.4f}"
            line += (f"  refined {ref.max_multiplier:.4f} ({ref.method}, {time.process_time() - t0:.1f} CPU s)"
                     f"  chart {'ok' if ok else 'WRONG'}{' (refined within 1 % of 1)' if near else ''}")
            if not ok:
                wrong.append((om, a, mu[i, j], ref.max_multiplier))
            print(line, flush=True)
        summary = f"{name}: {len(cells)} cells, the chart has the refined verdict in {right}"
        if ou is not None:
            summary += f", the other chart in {right_other}"
        summary += f"; chart wrong: {len(wrong)}, of them {edge} with the refined |mu| within 1 % of 1"
        print(summary, flush=True)
        for om, a, m, r in wrong:
            print(f"    wrong ({om:.2f}, {a:.2f}): chart {m:.4f} refined {r:.4f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
