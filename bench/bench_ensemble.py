"""Throughput of random-heave ensembles (issue 11): serial vs a 2-worker Dask LocalCluster, in one run.

Workload: R realizations of T seconds of JONSWAP heave (Hs 6 m, Tp 12 s, gamma 3.3) through
``ensemble.run_realization`` at S segments (default S = 400, the monitor's resolution).

Reported (medians where repeated; all ratios measured in this process, on this machine):
* bare kernel: one ``RiserSimulator.advance`` over the same heave (no per-wave reductions), x real time;
* serial ensemble: simulated hours per wall minute, x real time, and its ratio to the bare kernel
  (the cost of cutting the run into waves and reducing each);
* Dask, 2 workers (processes, 1 thread each, warmed up): the same, and the scaling efficiency
  serial_wall / (2 x dask_wall);
* Dask overhead per task: wall per no-op task submitted in bulk (and per realization result);
* the issue's goal, 100 realizations of 3 h at S = 400 within 60 s: the wall time it takes at
  the measured 2-worker throughput (extrapolated unless ``--goal`` runs it).

    PYTHONPATH=riser_monitor .venv/bin/python bench/bench_ensemble.py [--realizations 8] [--horizon 900]
"""
from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path


sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "riser_monitor"))

from riser_monitor.physics.model.params import RiserParams  # noqa: E402
from riser_monitor.physics.nonlinear import ensemble as en  # noqa: E402
from riser_monitor.physics.nonlinear.fdm import RiserSimulator  # noqa: E402


def _noop(x):
    return x


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--realizations", type=int, default=8)
    ap.add_argument("--horizon", type=float, default=900.0, help="simulated seconds per realization")
    ap.add_argument("--segments", type=int, default=400)
    ap.add_argument("--noop-tasks", type=int, default=300)
    ap.add_argument("--goal", action="store_true", help="run the goal workload (100 x 3 h) on 2 workers too")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)

    p = RiserParams(a1=13.5e3)
    sp = en.JonswapHeaveSpectrum(hs_m=6.0, tp_s=12.0, gamma=3.3)
    setup = en.EnsembleSetup(params=p, spectrum=sp, horizon_s=args.horizon, realizations=args.realizations,
                             segments=args.segments, seed=1)
    R, T = args.realizations, args.horizon
    import os
    out = {"load_average_at_start": os.getloadavg(), "cpus": os.cpu_count(), "configuration": {"hs_m": 6.0, "tp_s": 12.0, "gamma": 3.3, "segments": args.segments,
                             "realizations": R, "horizon_s": T, "a1": p.a1, "tension_model": p.tension_model}}

    # warm-up (numba cache load) with a short realization
    en.run_realization(en.EnsembleSetup(params=p, spectrum=sp, horizon_s=60.0, realizations=1,
                                        segments=args.segments), 0)
    # bare kernel on realization 0's heave
    k, a, ph = en.heave_coefficients(sp, T, en.realization_seed(1, 0, 0))
    sim = RiserSimulator(p, args.segments, initial_amplitude=en.DEFAULT_ENSEMBLE_INITIAL_AMPLITUDE)
    n, _ = sim.plan_steps(T)
    h = en.synthesize_heave(k, a, ph, n)
    bare = []
    for _ in range(3):
        sim.reset()
        t = time.perf_counter()
        sim.advance_recorded(T, h, (), 0, 0, n_steps=n)
        bare.append(time.perf_counter() - t)
    out["bare_kernel_x_real_time"] = T / statistics.median(bare)

    t = time.perf_counter()
    serial = [en.run_realization(setup, i) for i in range(R)]
    serial_wall = time.perf_counter() - t
    sim_h = R * T / 3600.0
    out["serial"] = {"wall_s": serial_wall, "sim_hours_per_wall_minute": sim_h / (serial_wall / 60.0),
                     "x_real_time": R * T / serial_wall,
                     "ensemble_vs_bare_kernel": (R * T / serial_wall) / out["bare_kernel_x_real_time"]}
    print(f"serial: {serial_wall:.1f} s for {R} x {T:.0f} s", file=sys.stderr)

    from distributed import Client, LocalCluster, wait
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                      host="127.0.0.1") as cluster, Client(cluster) as client:
        warm = en.EnsembleSetup(params=p, spectrum=sp, horizon_s=60.0, realizations=2, segments=args.segments)
        wait([client.submit(en.run_realization, warm, i, pure=False) for i in range(4)])
        t = time.perf_counter()
        futs = [client.submit(en.run_realization, setup, i, pure=False) for i in range(R)]
        dres = client.gather(futs)
        dask_wall = time.perf_counter() - t
        assert dres == serial, "Dask results differ from the serial ones"
        out["dask_2_workers"] = {"wall_s": dask_wall, "sim_hours_per_wall_minute": sim_h / (dask_wall / 60.0),
                                 "x_real_time": R * T / dask_wall,
                                 "speed_up": serial_wall / dask_wall,
                                 "scaling_efficiency": serial_wall / (2.0 * dask_wall),
                                 "identical_to_serial": True}
        print(f"dask 2 workers: {dask_wall:.1f} s", file=sys.stderr)
        nt = args.noop_tasks
        per = []
        for rep in range(3):
            t = time.perf_counter()
            client.gather([client.submit(_noop, i, pure=False) for i in range(nt)])
            per.append((time.perf_counter() - t) / nt)
        out["dask_overhead_per_noop_task_ms"] = 1e3 * statistics.median(per)
        out["dask_overhead_share_per_realization"] = statistics.median(per) / (dask_wall * 2.0 / R)
        goal_real = 100 * 3 * 3600.0
        out["goal"] = {"workload": "100 realizations x 3 h at S = 400, 2 workers", "target_wall_s": 60.0,
                       "extrapolated_wall_s": goal_real / (R * T / dask_wall) if args.segments == 400 else None,
                       "needed_x_real_time_per_core": goal_real / 60.0 / 2.0,
                       "measured_x_real_time_per_core": R * T / dask_wall / 2.0}
        if args.goal:
            gs = en.EnsembleSetup(params=p, spectrum=sp, horizon_s=10800.0, realizations=100, segments=400, seed=1)
            t = time.perf_counter()
            client.gather([client.submit(en.run_realization, gs, i, pure=False) for i in range(100)])
            out["goal"]["measured_wall_s"] = time.perf_counter() - t
    out["load_average_at_end"] = os.getloadavg()
    text = json.dumps(out, indent=1)
    print(text if args.json else text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
