"""Benchmark: Floquet stability maps (paper Fig. 2 set) against a solve_ivp baseline.

    PYTHONPATH=riser_monitor .venv/bin/python bench/bench_floquet.py [--cold] [--quick]
        [--baseline-points 24] [--repeat 1] [--no-converged] [--fd-baseline inprocess|verlet|none]

* compile: first call of the numba kernel (``--cold``: with an empty numba cache, i.e. a
  real JIT compile; otherwise the cached machine code is loaded);
* baseline: one monodromy per grid point by scipy.integrate.solve_ivp (DOP853, rtol 1e-10,
  eq. 9 as written, N = 10), timed on ``--baseline-points`` random grid points and
  extrapolated to the 3 x 211 x 101 cells (mean time per sampled point);
* fast: the three-panel Fig. 2 set (A1 = 6.75e3, 13.5e3, 27.0e3; 211 x 101) with N = 10 and
  with DEFAULT_N_MODES (modal only), measured whole (median of ``--repeat`` runs), with the
  shipped kernel (``kernel="fast"``) and the reference kernel (``kernel="reference"``, the one
  before issue 12) interleaved in this process; the two maps must be equal bit for bit (checked);
  with ``--quick`` the 211 x 101 figure is extrapolated by the RK8 step count (said so);
* converged default (``stability_maps.converged_floquet_map``: modal N = 16 plus the linearized
  FD cells a > a_cr, Omega <= 1 rad/s; ``--no-converged`` skips it: it is the long one), with
  its FD rows in ``--workers`` one-thread worker processes (``analysis maps``' default: one per
  CPU) and, interleaved, a baseline (``--fd-baseline``): ``inprocess`` (default: the same chart
  with its FD rows in this process, ``workers=0``, the path before the workers), ``verlet`` (the
  same settings with the paper's second-order operator, the charts' FD operator before issue 12's
  last pass, in the same workers) or ``none``; wall seconds only (the workers' CPU is not this
  process's);
* profile by operation count (where the time of the modal kernel goes): RK8 steps over the
  grid, the share of cells where MIN_STEPS binds, multiply-adds per step in the force
  (diag(w2) + e cos G) Y, in the stage sums and in the update.
All timings in one process, on this machine, wall and process CPU seconds; the ratio is what to
compare.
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
    ap.add_argument("--no-converged", action="store_true", help="skip the converged default set")
    ap.add_argument("--fd-baseline", choices=("inprocess", "verlet", "none"), default="inprocess",
                    help="what the converged default set is timed against (module docstring)")
    ap.add_argument("--workers", type=int, default=None,
                    help="worker processes for the converged set's FD rows (default: one per CPU)")
    ap.add_argument("--min-steps-option", type=int, default=None, metavar="K",
                    help="also time the NUMBER-CHANGING option MIN_STEPS -> K and count its verdict "
                         "differences against the reference kernel's maps (not the default)")
    args = ap.parse_args(argv)
    if args.cold:
        os.environ["NUMBA_CACHE_DIR"] = tempfile.mkdtemp(prefix="numba_cold_")

    import numpy as np
    load0 = os.getloadavg()[0]

    from riser_monitor.physics.linear import floquet
    from riser_monitor.physics.model.params import RiserParams

    t0 = time.perf_counter()
    compile_s = floquet.warm_up()
    ref_compile_s = floquet.warm_up("reference")
    print(f"kernel first call ({'cold compile' if args.cold else 'numba cache'}): {compile_s:.2f} s"
          f" (reference kernel {ref_compile_s:.2f} s)  (import+warm-up {time.perf_counter() - t0:.2f} s)")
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

    abar = floquet._RK_ABAR
    stage_terms = int(sum((np.abs(abar[i, :i]) > 0).sum() for i in range(abar.shape[0])))
    for n_modes in (10, floquet.DEFAULT_N_MODES):
        hs = floquet.HillSystem(panels[1], n_modes)
        steps = np.array([hs.steps_per_half_period(o, am) for o in om])
        n, m = n_modes, 2 * n_modes
        force = 12 * (n * m + n * n * m)
        stage = stage_terms * n * m + 12 * n * m
        update = n * m + 2 * 12 * n * m
        tot = force + stage + update
        print(f"profile N = {n_modes} (A1 = 13.5e3): {int(steps.sum())} RK8 steps per panel, MIN_STEPS "
              f"= {floquet.MIN_STEPS} binds in {np.mean(steps == floquet.MIN_STEPS) * 100:.0f} % of "
              f"cells; multiply-adds per step: force {force} ({force / tot * 100:.0f} %), stage sums "
              f"{stage} ({stage / tot * 100:.0f} %), update {update} ({update / tot * 100:.0f} %); "
              f"{steps.sum() * tot * 3 / 1e9:.1f} GMAC for the three panels")

    def total_steps(n_modes, omega, amp):
        return sum(int(sum(hs.steps_per_half_period(o, amp).sum() for o in omega))
                   for hs in (floquet.HillSystem(p, n_modes) for p in panels))

    full_om, full_am = np.linspace(0.1, 2.2, 211), np.linspace(0.0, 5.0, 101)
    for n_modes in (10, floquet.DEFAULT_N_MODES):
        res = {"fast": ([], []), "reference": ([], [])}
        maps = {}
        for _ in range(args.repeat):       # interleaved: fast, reference, fast, reference, ...
            for kern in res:
                t, c = time.perf_counter(), time.process_time()
                maps[kern] = [floquet.stability_map(p, om, am, n_modes, progress=False, kernel=kern)
                              for p in panels]
                res[kern][0].append(time.perf_counter() - t)
                res[kern][1].append(time.process_time() - c)
        same = all(np.array_equal(a.variables["max_multiplier"], b.variables["max_multiplier"])
                   for a, b in zip(maps["fast"], maps["reference"]))
        med = {k: (statistics.median(w), statistics.median(c)) for k, (w, c) in res.items()}
        (tf, cf), (tr, cr) = med["fast"], med["reference"]
        line = (f"three-panel Fig. 2 set {n_om} x {n_a}, N = {n_modes}, medians of {args.repeat}: shipped "
                f"kernel {tf:.2f} s wall / {cf:.2f} s CPU, reference kernel {tr:.2f} s wall / {cr:.2f} s "
                f"CPU; speed-up {tr / tf:.2f}x wall, {cr / cf:.2f}x CPU; maps bit-identical: {same}")
        if n_modes == 10:
            line += f"; over the solve_ivp baseline {baseline / tf:.0f}x wall"
        print(line, flush=True)
        if args.quick:
            ratio = total_steps(n_modes, full_om, full_am) / total_steps(n_modes, om, am)
            cpu_full = cf * ratio
            quiet = cpu_full / (os.cpu_count() or 1)
            print(f"  211 x 101 EXTRAPOLATED by the RK8 step count (x{ratio:.1f}): shipped {cpu_full:.1f} "
                  f"CPU s (reference {cr * ratio:.1f}), i.e. ~{quiet:.1f} s wall on {os.cpu_count()} "
                  f"unshared cores", flush=True)
        else:
            quiet = tf
            print(f"  211 x 101 MEASURED: {tf:.2f} s wall, {cf:.2f} s CPU", flush=True)
        if args.min_steps_option is not None:
            k = args.min_steps_option
            walls, cpus = [], []
            for _ in range(args.repeat):
                t, c = time.perf_counter(), time.process_time()
                opt = [floquet.stability_map(p, om, am, n_modes, progress=False, min_steps=k) for p in panels]
                walls.append(time.perf_counter() - t)
                cpus.append(time.process_time() - c)
            flips = sum(int((a.variables["unstable"] != b.variables["unstable"]).sum())
                        for a, b in zip(opt, maps["reference"]))
            rel = max(float(np.max(np.abs(a.variables["max_multiplier"] / b.variables["max_multiplier"] - 1)))
                      for a, b in zip(opt, maps["reference"]))
            print(f"  option MIN_STEPS {floquet.MIN_STEPS} -> {k} (changes the numbers; NOT the default): "
                  f"{statistics.median(walls):.2f} s wall / {statistics.median(cpus):.2f} s CPU (x"
                  f"{cr / statistics.median(cpus):.2f} CPU vs the reference kernel); verdicts differing from "
                  f"the reference in {flips} of {cells} cells; max rel. |mu| difference {rel:.1e}", flush=True)
        goal = 5.0 if n_modes == 10 else 30.0
        what = "N = 10 set" if n_modes == 10 else "modal part of the converged default"
        print(f"  goal ({what} within {goal:.0f} s): {'MET' if quiet <= goal else 'MISSED'} "
              f"({quiet:.1f} s, {quiet / goal:.1f}x the goal)", flush=True)
    if not args.no_converged:
        from riser_monitor.maps.stability_maps import converged_floquet_map, default_workers
        workers = args.workers or default_workers()
        runs = {"shipped": dict(workers=workers)}
        if args.fd_baseline == "inprocess":
            runs["baseline"] = dict(workers=0)
        elif args.fd_baseline == "verlet":
            runs["baseline"] = dict(workers=workers, scheme="verlet")
        res, charts = {k: [] for k in runs}, {}
        for _ in range(args.repeat):       # interleaved: the shipped configuration, the baseline, ...
            for k, kw in runs.items():
                t = time.perf_counter()
                charts[k] = [converged_floquet_map(p, om, am, progress=False, **kw) for p in panels]
                res[k].append(time.perf_counter() - t)
        tw = statistics.median(res["shipped"])
        line = (f"converged default set {n_om} x {n_a} (modal N = {floquet.DEFAULT_N_MODES} + FD cells, "
                f"{charts['shipped'][0].metadata['fd_scheme']} S = {charts['shipped'][0].metadata['fd_segments']}, "
                f"cfl {charts['shipped'][0].metadata['fd_cfl']}), medians of {args.repeat}: FD rows in {workers} "
                f"one-thread worker processes (analysis maps) {tw:.2f} s wall")
        if "baseline" in runs:
            t0 = statistics.median(res["baseline"])
            flips = sum(int((a.variables["unstable"] != b.variables["unstable"]).sum())
                        for a, b in zip(charts["shipped"], charts["baseline"]))
            same = all(np.array_equal(a.variables["max_multiplier"], b.variables["max_multiplier"])
                       for a, b in zip(charts["shipped"], charts["baseline"]))
            what = ("in this process (workers = 0, the path before the worker rows)" if args.fd_baseline == "inprocess"
                    else "with the second-order operator (scheme verlet, same settings and workers)")
            line += (f"; baseline {what} {t0:.2f} s wall; ratio baseline / shipped {t0 / tw:.2f}; "
                     f"verdicts differing {flips}, |mu| bit-identical: {same}")
        print(line, flush=True)
        print(f"  goal (converged default within 30 s): {'MET' if tw <= 30.0 else 'MISSED'} "
              f"({tw:.1f} s, {tw / 30.0:.1f}x the goal)", flush=True)
    print(f"cpu count {os.cpu_count()}, numba threads {__import__('numba').get_num_threads()}, "
          f"load average at start {load0:.1f}, at end {os.getloadavg()[0]:.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
