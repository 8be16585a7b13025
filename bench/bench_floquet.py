"""Benchmark: Floquet stability maps (paper Fig. 2 set) against a solve_ivp baseline.

    PYTHONPATH=riser_monitor .venv/bin/python bench/bench_floquet.py [--cold] [--quick]
        [--baseline-points 24] [--repeat 1]

* compile: first call of the numba kernel (``--cold``: with an empty numba cache, i.e. a
  real JIT compile; otherwise the cached machine code is loaded);
* baseline: one monodromy per grid point by scipy.integrate.solve_ivp (DOP853, rtol 1e-10,
  eq. 9 as written, N = 10), timed on ``--baseline-points`` random grid points and
  extrapolated to the 3 x 211 x 101 cells (mean time per sampled point);
* fast: the three-panel Fig. 2 set (A1 = 6.75e3, 13.5e3, 27.0e3; 211 x 101) with N = 10 and
  with the converged DEFAULT_N_MODES, measured whole (median of ``--repeat`` runs).
All timings in one process, on this machine; the ratio is what to compare.
"""
from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import time


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    ap.add_argument("--cold", action="store_true", help="compile the kernel with an empty numba cache")
    ap.add_argument("--quick", action="store_true", help="41 x 21 grid instead of 211 x 101")
    ap.add_argument("--baseline-points", type=int, default=24)
    ap.add_argument("--repeat", type=int, default=1)
    args = ap.parse_args(argv)
    if args.cold:
        os.environ["NUMBA_CACHE_DIR"] = tempfile.mkdtemp(prefix="numba_cold_")

    import numpy as np

    from riser_monitor.physics.linear import floquet
    from riser_monitor.physics.model.params import RiserParams

    t0 = time.perf_counter()
    compile_s = floquet.warm_up()
    print(f"kernel first call ({'cold compile' if args.cold else 'numba cache'}): {compile_s:.2f} s"
          f"  (import+warm-up {time.perf_counter() - t0:.2f} s)")
    n_om, n_a = (41, 21) if args.quick else (211, 101)
    om = np.linspace(0.1, 2.2, n_om)
    am = np.linspace(0.0, 5.0, n_a)
    panels = [RiserParams(a1=a1) for a1 in (6.75e3, 13.5e3, 27.0e3)]
    cells = len(panels) * n_om * n_a

    rng = np.random.default_rng(0)
    per_point = []
    systems = {p.a1: floquet.HillSystem(p, 10) for p in panels}
    for _ in range(args.baseline_points):
        p = panels[rng.integers(0, 3)]
        o, a = float(rng.choice(om)), float(rng.choice(am))
        t = time.perf_counter()
        floquet.reference_monodromy(p, o, a, 10, system=systems[p.a1])
        per_point.append(time.perf_counter() - t)
    # the cost varies ~1/Omega over the grid: the sample MEAN extrapolates the grid total
    base_point = statistics.fmean(per_point)
    baseline = base_point * cells
    print(f"baseline solve_ivp DOP853 rtol 1e-10, N = 10: mean {base_point * 1e3:.1f} ms/point "
          f"(median {statistics.median(per_point) * 1e3:.1f}) over {len(per_point)} random grid "
          f"points -> {baseline:.0f} s extrapolated for {cells} cells")

    def run_set(n_modes):
        times = []
        for _ in range(args.repeat):
            t = time.perf_counter()
            for p in panels:
                floquet.stability_map(p, om, am, n_modes, progress=False)
            times.append(time.perf_counter() - t)
        return statistics.median(times)

    for n_modes in (10, floquet.DEFAULT_N_MODES):
        t = run_set(n_modes)
        line = f"fast, three-panel Fig. 2 set {n_om} x {n_a}, N = {n_modes}: {t:.2f} s"
        if n_modes == 10:
            line += f"  (speed-up over baseline: {baseline / t:.0f}x)"
        print(line, flush=True)
    print(f"cpu count {os.cpu_count()}, numba threads {__import__('numba').get_num_threads()}, "
          f"load average {os.getloadavg()[0]:.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
