"""Speed of the finite-difference riser simulator (issue 4), ratios against a baseline in the same run.

Baseline: scipy.integrate.solve_ivp (RK45, rtol 1e-6, atol 1e-6) on the same semi-discrete
system (``fdm.reference_rhs``), S = 400, a short run.  Ours: ``RiserSimulator.advance``
(numba Strang-split Verlet), median of several runs.  Reported: multiple of real time
(simulated s / wall s) of each, their ratio, the numba compile/cache-load time, and the time
of one Fig. 4 panel (22 x 21 points, S = 400, 2 workers), measured on a subset of the
grid and extrapolated (``--panel-fraction 1`` runs the whole panel).

    PYTHONPATH=riser_monitor .venv/bin/python bench/bench_fdm.py [--repeats 5] [--panel-fraction 0.15]
        [--baseline-fdm FILE]

``--baseline-fdm FILE``: also time another version of ``fdm.py`` (e.g. the kernel before a
change: ``git show <commit>:riser_monitor/riser_monitor/physics/nonlinear/fdm.py > /tmp/fdm_old.py``)
in the same process, interleaved with ours, and check that both give the same state.  Times
are CPU seconds of this process (``time.process_time``) as well as wall seconds: on the shared
machine the wall clock measures the other sessions' load as much as the code.
"""
from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "riser_monitor"))

from riser_monitor.physics.nonlinear import fdm  # noqa: E402
from riser_monitor.physics.model.params import RiserParams  # noqa: E402


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--sim-seconds", type=float, default=600.0, help="simulated time per run of ours")
    ap.add_argument("--baseline-seconds", type=float, default=20.0, help="simulated time of the baseline")
    ap.add_argument("--panel-fraction", type=float, default=0.15, help="share of the 22 x 21 panel to time")
    ap.add_argument("--no-panel", action="store_true")
    ap.add_argument("--baseline-fdm", type=Path, default=None, help="another fdm.py to time beside ours")
    args = ap.parse_args(argv)

    p = RiserParams()
    omega, amp = 1.5, 4.5
    h = lambda t: amp * np.sin(omega * t)  # noqa: E731
    t = time.perf_counter()
    compile_s = fdm.compile_kernel()
    print(f"numba compile / cache load: {compile_s:.2f} s (first call in this process)")

    from scipy.integrate import solve_ivp
    S = 400
    sim = fdm.RiserSimulator(p, S)
    n = S - 1
    y0 = np.concatenate([sim.deflection_m[1:S], np.zeros(n)])
    rhs = fdm.reference_rhs(sim.disc, h)
    t = time.perf_counter()
    sol = solve_ivp(rhs, (0, args.baseline_seconds), y0, method="RK45", rtol=1e-6, atol=1e-6)
    base_wall = time.perf_counter() - t
    base_x = args.baseline_seconds / base_wall
    print(f"baseline solve_ivp RK45 rtol 1e-6, S={S}: {args.baseline_seconds:.0f} s simulated in "
          f"{base_wall:.2f} s -> {base_x:.0f}x real time (nfev {sol.nfev})")

    if args.baseline_fdm is not None:
        import importlib.util
        spec = importlib.util.spec_from_file_location("riser_monitor.physics.nonlinear._fdm_baseline",
                                                      args.baseline_fdm)
        old = importlib.util.module_from_spec(spec)
        sys.modules[spec.name] = old          # dataclasses look their module up while defining
        spec.loader.exec_module(old)
        old.compile_kernel()
        for S in (400, 800):
            cpu = {"baseline": [], "ours": []}
            state = {}
            for _ in range(args.repeats):
                for name, mod in (("baseline", old), ("ours", fdm)):
                    sim = mod.RiserSimulator(p, S)
                    sim.advance(1.0, h)
                    t = time.process_time()
                    sim.advance(args.sim_seconds, h)
                    cpu[name].append(time.process_time() - t)
                    state[name] = sim.deflection_m
            mb, mo = statistics.median(cpu["baseline"]), statistics.median(cpu["ours"])
            same = float(np.max(np.abs(state["baseline"] - state["ours"])))
            print(f"kernel A/B S={S}, {args.sim_seconds:.0f} s simulated, CPU s median of {args.repeats}: "
                  f"baseline {mb:.3f} s ({args.sim_seconds / mb:.0f}x real time per CPU s), ours {mo:.3f} s "
                  f"({args.sim_seconds / mo:.0f}x); ours / baseline speed {mb / mo:.2f}; max |w| difference {same:.1e} m")
        for chunk in (0.1, 1.0):
            for name, mod in (("baseline", old), ("ours", fdm)):
                sim = mod.RiserSimulator(p, 400)
                sim.advance(1.0, h)
                t = time.process_time()
                for _ in range(int(round(20.0 / chunk))):
                    sim.advance(chunk, h)
                el = time.process_time() - t
                print(f"chunks of {chunk} s, S=400, {name}: {20.0 / el:.0f}x real time per CPU s")

    results = {}
    for S in (200, 400, 800):
        walls = []
        for _ in range(args.repeats if S == 400 else max(1, args.repeats // 2)):
            sim = fdm.RiserSimulator(p, S)
            sim.advance(1.0, h)
            t = time.perf_counter()
            sim.advance(args.sim_seconds, h)
            walls.append(time.perf_counter() - t)
        med = statistics.median(walls)
        results[S] = args.sim_seconds / med
        print(f"ours verlet S={S} (dt {sim.dt_s * 1e3:.2f} ms): median {med:.3f} s for {args.sim_seconds:.0f} s "
              f"-> {results[S]:.0f}x real time")
    print(f"ratio ours / baseline at S=400: {results[400] / base_x:.0f}x")

    if not args.no_panel:
        from riser_monitor.maps.equilibrium_maps import (PAPER_AMPLITUDE_GRID, PAPER_OMEGA_GRID, _point)
        import multiprocessing as mp
        jobs = [(i, j, p, PAPER_OMEGA_GRID[i], PAPER_AMPLITUDE_GRID[j], 400, 3000.0)
                for i in range(22) for j in range(21)]
        rng = np.random.default_rng(0)
        k = max(2, int(round(args.panel_fraction * len(jobs))))
        pick = [jobs[i] for i in rng.choice(len(jobs), size=k, replace=False)]
        t = time.perf_counter()
        with mp.get_context("fork").Pool(2) as pool:
            cpu = sum(r[3] for r in pool.imap_unordered(_point, pick, chunksize=1))
        wall = time.perf_counter() - t
        print(f"Fig. 4 panel subset: {k}/{len(jobs)} random points, 2 workers: {wall:.1f} s wall, "
              f"{cpu:.1f} s CPU -> full 22 x 21 panel ~ {wall * len(jobs) / k:.0f} s wall (extrapolated)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
