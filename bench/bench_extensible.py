"""Speed cost of the extensible tension model (issue 7), as ratios against the inextensible
model measured in the same process (medians of repeated runs; the machine is shared and noisy).

    PYTHONPATH=riser_monitor .venv/bin/python bench/bench_extensible.py [--repeats 3] [--skip-floquet] [--skip-fdm]

Parts
-----
* axial model alone: building the model, g(z, Omega) at 400 depths, the state space at 400 half nodes;
* nonlinear simulator (physics/nonlinear/fdm.py RiserSimulator, S = 400): seconds of riser time per
  wall second, both models, harmonic heave a = 3 m, Omega = 1.6 rad/s;
* Floquet map (physics/linear/floquet.py): one A1 = 13.5e3 panel (211 x 101), N = 10 and 16, both models.
Progress on stderr, a JSON summary on stdout.
"""
from __future__ import annotations

import argparse
import json
import statistics
import sys
import time

import numpy as np

from riser_monitor.physics.model.params import RiserParams
from riser_monitor.physics.model.tension import tension_model_for

MODELS = ("inextensible", "extensible")


def progress(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)


def timed(fn, repeats: int) -> float:
    """Median wall time of ``fn()`` over ``repeats`` calls [s]."""
    out = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t)
    return statistics.median(out)


def bench_axial(repeats: int) -> dict:
    z = np.linspace(0.0, 2000.0, 400)
    res = {}
    for name in MODELS:
        p = RiserParams(tension_model=name)
        model = tension_model_for(p)
        res[name] = {
            "build_s": timed(lambda: tension_model_for(p), 20 * repeats),
            "harmonic_shape_400_s": timed(lambda: model.harmonic_shape(z, 1.6), 50 * repeats),
            "state_space_400_s": timed(lambda: model.axial_state_space(z), 20 * repeats),
        }
    return res


def bench_fdm(repeats: int, sim_seconds: float) -> dict:
    from riser_monitor.physics.nonlinear.fdm import RiserSimulator, compile_kernel
    progress(f"fdm: numba compile {compile_kernel():.2f} s")
    a, om = 3.0, 1.6
    heave = lambda t: a * np.sin(om * np.asarray(t))  # noqa: E731
    res = {}
    for name in MODELS:
        p = RiserParams(tension_model=name)
        sim = RiserSimulator(p, segments=400)

        def run():
            sim.reset()
            sim.advance(sim_seconds, heave)

        wall = timed(run, repeats)
        res[name] = {"wall_s": wall, "real_time_factor": sim_seconds / wall, "dt_s": sim.dt_s,
                     "axial_states": int(sim.disc.n_axial_states)}
        progress(f"fdm {name}: {sim_seconds:.0f} s simulated in {wall:.3f} s "
                 f"({sim_seconds / wall:.0f}x real time, dt {sim.dt_s:.4g} s)")
    res["ratio_wall_extensible_over_inextensible"] = res["extensible"]["wall_s"] / res["inextensible"]["wall_s"]
    return res


def bench_floquet(repeats: int, n_omega: int, n_amp: int, n_modes: int) -> dict:
    from riser_monitor.physics.linear import floquet
    omega = np.linspace(0.1, 2.2, n_omega)
    amp = np.linspace(0.0, 5.0, n_amp)
    res = {"grid": [n_omega, n_amp], "n_modes": n_modes}
    for name in MODELS:
        p = RiserParams(tension_model=name)
        run = lambda: floquet.stability_map(p, omega, amp, n_modes=n_modes, progress=False)  # noqa: E731
        run()                                          # warm-up (numba compile / cache load)
        wall = timed(run, repeats)
        # the extensible model's only extra work: G(Omega) for every frequency
        system = floquet.HillSystem(p, n_modes)
        g_s = timed(lambda: [system.coupling(o) for o in omega], repeats)
        # deterministic cost proxy: RK8 steps over the grid (the step follows ||G(Omega)||)
        steps = sum(int(np.sum(system.steps_per_half_period(o, amp))) for o in omega)
        res[name] = {"wall_s": wall, "coupling_all_omegas_s": g_s, "rk_steps_total": int(steps)}
        progress(f"floquet {name}: {n_omega}x{n_amp} map, N = {n_modes}, in {wall:.3f} s "
                 f"(of which G(Omega) {g_s:.3f} s)")
    res["ratio_wall_extensible_over_inextensible"] = res["extensible"]["wall_s"] / res["inextensible"]["wall_s"]
    res["ratio_rk_steps_extensible_over_inextensible"] = (res["extensible"]["rk_steps_total"]
                                                          / res["inextensible"]["rk_steps_total"])
    return res


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--sim-seconds", type=float, default=300.0)
    ap.add_argument("--n-omega", type=int, default=211)
    ap.add_argument("--n-amp", type=int, default=101)
    ap.add_argument("--modes", type=int, nargs="+", default=[10, 16])
    ap.add_argument("--skip-floquet", action="store_true")
    ap.add_argument("--skip-fdm", action="store_true")
    args = ap.parse_args(argv)
    if args.repeats < 1:
        ap.error("--repeats must be >= 1")
    out = {"axial": bench_axial(args.repeats)}
    progress("axial model timed")
    if not args.skip_fdm:
        out["fdm_S400"] = bench_fdm(args.repeats, args.sim_seconds)
    if not args.skip_floquet:
        out["floquet"] = [bench_floquet(args.repeats, args.n_omega, args.n_amp, n) for n in args.modes]
    print(json.dumps(out, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
