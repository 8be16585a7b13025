"""Cost of the fatigue stage (issue 15) per simulated second, against the simulator alone.

Baseline (same process, same heave, same chunks): ``SimulatorStage`` without fatigue, S = 400,
101 stations, the shipped extensible riser, 1 s chunks of 10 Hz heave (what the live node and
the offline analysis do).  Ours: the same with ``FatigueConfig()`` defaults (stress sampled
every 0.1 s, recorded inside the simulator's kernel at the w'' stencil nodes, 202 hot spots,
the compiled rainflow every 60 s), store in memory, in an SQLite file (WAL, synchronous FULL, a
commit every 60 s), and counting every 10 s and 30 s.  Repeats are interleaved; medians
reported.  Also the parts: the kernel recording alone, one hot-spot sample, one count of 10 s.

    PYTHONPATH=riser_monitor .venv/bin/python bench/bench_fatigue.py [--seconds 300] [--repeats 5]
"""
from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
import time
import timeit
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "riser_monitor"))

from riser_monitor.monitor.chain import MonitorConfig, SimulatorStage  # noqa: E402
from riser_monitor.monitor.fatigue import FatigueConfig  # noqa: E402
from riser_monitor.physics.model.params import RiserParams  # noqa: E402
from riser_monitor.physics.nonlinear.fdm import compile_kernel  # noqa: E402


def run(params, fatigue: FatigueConfig, seconds: float, a_m: float, omega: float) -> tuple[float, float, SimulatorStage]:
    """(wall s, process CPU s, stage) of one run."""
    st = SimulatorStage(params, MonitorConfig(lookahead="none", subtract_mean=False,
                                              fatigue=fatigue))
    t = np.arange(0.0, seconds, 0.1)
    h = a_m * np.sin(omega * t)
    st.add_samples(list(zip(t[:10], h[:10])))
    st.advance()
    w0, c0 = time.perf_counter(), time.process_time()
    for k in range(10, t.size, 10):
        st.add_samples(list(zip(t[k:k + 10], h[k:k + 10])))
        st.advance()
        st.pop_fatigue()
    wall, cpu = time.perf_counter() - w0, time.process_time() - c0
    st.close()
    return wall, cpu, st


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=300.0, help="simulated seconds per run")
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--amplitude", type=float, default=3.0, help="heave amplitude [m]")
    ap.add_argument("--omega", type=float, default=1.6, help="heave frequency [rad/s]")
    args = ap.parse_args(argv)
    compile_kernel()
    p = RiserParams(tension_model="extensible")
    tmp = tempfile.mkdtemp(prefix="bench_fatigue_")
    configs = {"simulator only": FatigueConfig(enabled=False),
               "fatigue, store in memory": FatigueConfig(store_path=":memory:"),
               "fatigue, SQLite file": FatigueConfig(store_path=tmp),
               "fatigue, count every 30 s": FatigueConfig(count_period_s=30.0),
               "fatigue, count every 10 s": FatigueConfig(count_period_s=10.0)}
    walls = {k: [] for k in configs}
    cpus = {k: [] for k in configs}
    stage = None
    for r in range(args.repeats):
        for name, cfg in configs.items():
            if name == "fatigue, SQLite file":   # a fresh store each repeat
                cfg = FatigueConfig(store_path=str(Path(tmp) / f"r{r}.sqlite"))
            wall, cpu, st = run(p, cfg, args.seconds, args.amplitude, args.omega)
            walls[name].append(wall)
            cpus[name].append(cpu)
            if st.fatigue is not None:
                stage = st
    base = statistics.median(walls["simulator only"])
    cbase = statistics.median(cpus["simulator only"])
    print(f"configuration: extensible Table 1 riser, S = 400, 101 stations (202 hot spots), "
          f"heave {args.amplitude} m at {args.omega} rad/s, {args.seconds:.0f} s simulated in "
          f"1 s chunks, {args.repeats} interleaved repeats, medians")
    for name, w in walls.items():
        med = statistics.median(w)
        extra = "" if name == "simulator only" else \
            f", fatigue adds {(med - base) / args.seconds * 1e3:.3f} ms per simulated s = " \
            f"{(med - base) / base * 100:.1f} % of the simulator"
        print(f"  {name:27s} {med:7.3f} s wall ({args.seconds / med:6.0f}x real time, "
              f"{med / args.seconds * 1e3:.3f} ms per simulated s){extra}")
    print("  process CPU time (less sensitive to other jobs on a shared machine):")
    for name, c in cpus.items():
        med = statistics.median(c)
        extra = "" if name == "simulator only" else \
            f", fatigue adds {(med - cbase) / cbase * 100:.1f} % of the simulator"
        print(f"  {name:27s} {med:7.3f} s CPU ({med / args.seconds * 1e3:.3f} ms per simulated s){extra}")
    f = stage.fatigue
    n = 200
    hs = timeit.timeit(lambda: f.hot_spot_stress_pa(stage.sim), number=n) / n
    c = f.counter
    t0 = c.last_stamp_s + 0.1
    block = np.repeat(f.hot_spot_stress_pa(stage.sim)[None, :], 100, axis=0) * \
        (1 + 0.1 * np.sin(1.6 * 0.1 * np.arange(100)))[:, None]
    c.closed = False
    c.push_block(t0 + 0.1 * np.arange(100), block)     # 10 s of samples
    w0 = time.perf_counter()
    c.count()
    cnt = time.perf_counter() - w0
    # the recording alone: the same simulator, advance vs advance_recorded at the stencil nodes
    from riser_monitor.physics.nonlinear.fdm import RiserSimulator
    hook = {"none": [], "recorded": []}
    depths = f.probe_depths_m
    for _ in range(args.repeats):
        for name in hook:
            sim = RiserSimulator(p, 400, initial_amplitude=1e-5)
            w0 = time.process_time()
            for k in range(int(args.seconds)):
                heave = lambda t: args.amplitude * np.sin(args.omega * np.asarray(t))  # noqa: E731
                if name == "none":
                    sim.advance(1.0, heave)
                else:
                    sim.advance_recorded(1.0, heave, depths, record_every_s=0.1)
            hook[name].append(time.process_time() - w0)
    h0, h1 = statistics.median(hook["none"]), statistics.median(hook["recorded"])
    print(f"  kernel recording alone (RiserSimulator.advance -> advance_recorded at "
          f"{depths.size} stencil nodes every 0.1 s, 1 s chunks): {h0:.3f} s -> {h1:.3f} s CPU"
          f", +{(h1 - h0) / h0 * 100:.1f} %")
    print(f"  parts: one hot-spot stress vector formed alone (202 stresses) {hs * 1e6:.1f} us; "
          f"one rainflow count of 10 s x 202 signals {cnt * 1e3:.2f} ms")
    return 0


if __name__ == "__main__":
    sys.exit(main())
