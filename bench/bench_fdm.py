"""Speed of the finite-difference riser simulator (issues 4, 12), ratios against baselines in the same run.

All in one process, CPU seconds of this process (``time.process_time``: on the shared machine the
wall clock measures the other sessions' load as much as the code), medians of ``--repeats``:
the shipped kernel (scheme ``"verlet4"``, fourth-order differences, S = 400, the live monitor's
and the map generators' simulator since issue 12) against the second-order kernel (``"verlet"``)
and that kernel before issue 12's speed work (``"verlet_reference"``, kept byte for byte) at S = 400 and 800 and in 0.1 s / 1 s chunks, with the max |w| and peak-stress
difference between them; scipy.integrate.solve_ivp (RK45, rtol 1e-6, atol 1e-6) on the same
semi-discrete system (``fdm.reference_rhs``), S = 400, a short run; a profile of the step by parts
(each loop of both kernels timed alone, ns per cell per step); the numba compile/cache-load time;
the time of one Fig. 4 panel (22 x 21 points, S = 400, 2 workers), measured on a subset of the grid
and extrapolated (``--panel-fraction 1`` runs the whole panel; ``--no-panel`` skips it).

    PYTHONPATH=riser_monitor .venv/bin/python bench/bench_fdm.py [--repeats 7] [--sim-seconds 200]
        [--no-panel] [--baseline-fdm FILE] [--schemes]

``--schemes`` (issue 12): the graded scheme at its default resolution against the Verlet kernel
(S = 400, the monitor's default, and S = 1600, the uniform grid with the graded grid's bed
spacing) and solve_ivp RK45 (S = 400), all in this process, CPU seconds, medians; and a profile
of the graded step by elimination (the force and the bookkeeping loops timed alone, compiled).

``--baseline-fdm FILE``: also time another version of ``fdm.py`` (e.g. the kernel before a
change: ``git show <commit>:riser_monitor/riser_monitor/physics/nonlinear/fdm.py > /tmp/fdm_old.py``)
in the same process, interleaved with ours, and check that both give the same state.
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
    ap.add_argument("--equilibrium", action="store_true",
                    help="also time dynamic_equilibrium (the map generators' call) at the paper's points, both kernels")
    ap.add_argument("--equal-seconds", type=float, default=1000.0,
                    help="simulated time of the verlet vs verlet_reference comparison at the paper's points")
    ap.add_argument("--baseline-fdm", type=Path, default=None, help="another fdm.py to time beside ours")
    ap.add_argument("--schemes", action="store_true", help="graded vs verlet vs solve_ivp, then stop")
    args = ap.parse_args(argv)
    if args.schemes:
        return bench_schemes(args)

    p = RiserParams()
    omega, amp = 1.5, 4.5
    h = lambda t: amp * np.sin(omega * t)  # noqa: E731
    print(f"configuration: Table 1 riser, inextensible tension, Omega = {omega} rad/s, a = {amp} m "
          f"(super-critical point), dt = cfl 0.5 x the Verlet limit; CPU seconds of this process "
          f"(time.process_time), medians of {args.repeats}; load average {_load()}")
    compile_s = fdm.compile_kernel()
    print(f"numba compile / cache load: {compile_s:.2f} s (first call in this process)")
    speeds = bench_kernels(args, p, h)
    ivp_x = bench_solve_ivp(args, p, h)
    print(f"solve_ivp RK45 rtol 1e-6 atol 1e-6, S=400 (fdm.reference_rhs): {ivp_x:.1f}x real time per CPU s")
    new, ver, ref = speeds[("verlet4", 400)], speeds[("verlet", 400)], speeds[("verlet_reference", 400)]
    print(f"S=400: verlet4 (shipped) {new:.0f}x, verlet {ver:.0f}x, verlet_reference {ref:.0f}x, solve_ivp "
          f"{ivp_x:.1f}x real time per CPU s; verlet4 / verlet {new / ver:.2f}, verlet4 / verlet_reference "
          f"{new / ref:.2f}, verlet4 / solve_ivp {new / ivp_x:.0f}; "
          f"goal 10 000x: {'reached' if new >= 1e4 else f'missed ({new / 1e4:.2f} of it)'}")
    if args.baseline_fdm is not None:
        bench_baseline_fdm(args, p, h)
    equal_at_paper_points(p, args.equal_seconds)
    if args.equilibrium:
        bench_equilibrium(p)
    profile_verlet(p, h)
    print(f"load average at the end: {_load()}")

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


def bench_baseline_fdm(args, p, h) -> None:
    """Another fdm.py (``--baseline-fdm``) against ours, interleaved, CPU s, equal states checked."""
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


def _load() -> str:
    try:
        return " ".join(Path("/proc/loadavg").read_text().split()[:3])
    except OSError:
        return "n/a"


def bench_kernels(args, p, h) -> dict:
    """The shipped kernel (scheme "verlet") against the pre-issue-12-speed kernel
    ("verlet_reference"), interleaved in this process: one long advance at S = 400 and 800, and
    the live monitor's chunked use (0.1 s and 1 s advances) at S = 400.  Checks equal states."""
    speeds = {}
    schemes = ("verlet_reference", "verlet", "verlet4")
    for S in (400, 800):
        sims = {s: fdm.RiserSimulator(p, S, scheme=s) for s in schemes}
        for sim in sims.values():
            sim.advance(1.0, h)
        sim_s = args.sim_seconds if S == 400 else args.sim_seconds / 4
        cpu = {s: [] for s in schemes}
        for _ in range(args.repeats):
            for s, sim in sims.items():
                t = time.process_time()
                sim.advance(sim_s, h)
                cpu[s].append(time.process_time() - t)
        dw = float(np.max(np.abs(sims["verlet"].deflection_m - sims["verlet_reference"].deflection_m)))
        ds = abs(sims["verlet"].peak_bending_stress_pa - sims["verlet_reference"].peak_bending_stress_pa)
        for s in schemes:
            med = statistics.median(cpu[s])
            speeds[(s, S)] = sim_s / med
            print(f"{s:16s} S={S} (dt {sims[s].dt_s * 1e3:.2f} ms): {sim_s / med:7.0f}x real time per CPU s "
                  f"(median of {args.repeats} x {sim_s:.0f} s; best {sim_s / min(cpu[s]):.0f}x)")
        print(f"  S={S}: verlet4 (shipped) / verlet {speeds[('verlet4', S)] / speeds[('verlet', S)]:.2f}; "
              f"verlet / verlet_reference {speeds[('verlet', S)] / speeds[('verlet_reference', S)]:.2f}; "
              f"after {1.0 + args.repeats * sim_s:.0f} s: max |w| difference {dw:.1e} m, peak stress "
              f"difference {ds:.1e} Pa")
    for chunk in (0.1, 1.0):
        sims = {s: fdm.RiserSimulator(p, 400, scheme=s) for s in schemes}
        for sim in sims.values():
            sim.advance(1.0, h)
        cpu = {s: [] for s in schemes}
        for _ in range(args.repeats):
            for s, sim in sims.items():
                t = time.process_time()
                for _ in range(int(round(10.0 / chunk))):
                    sim.advance(chunk, h)
                cpu[s].append(time.process_time() - t)
        print(f"chunks of {chunk} s, S=400: " + ", ".join(
            f"{s} {10.0 / statistics.median(cpu[s]):.0f}x" for s in schemes) + " real time per CPU s")
    return speeds


def equal_at_paper_points(p, seconds: float) -> None:
    """Max |w| and stress difference, "verlet" vs "verlet_reference", S = 400, over ``seconds``
    at the paper's points: resonance (1.6 rad/s, 3.0 m), super-critical (1.5, 4.5) and the
    chaotic sub-critical pulse train (0.2, 4.5) (where any rounding difference would grow)."""
    for name, (om, a) in (("resonance", (1.6, 3.0)), ("super-critical", (1.5, 4.5)),
                          ("sub-critical", (0.2, 4.5))):
        hh = lambda t, om=om, a=a: a * np.sin(om * t)  # noqa: E731
        sims = {s: fdm.RiserSimulator(p, 400, scheme=s) for s in ("verlet", "verlet_reference")}
        dw = ds = 0.0
        for _ in range(int(round(seconds / 50.0))):
            for s in sims.values():
                s.reset_peaks()
                s.advance(50.0, hh)
            a_, b_ = sims["verlet"], sims["verlet_reference"]
            dw = max(dw, float(np.max(np.abs(a_.deflection_m - b_.deflection_m))))
            ds = max(ds, float(np.max(np.abs(a_.bending_stress_pa - b_.bending_stress_pa))),
                     float(np.max(np.abs(a_.peak_bending_stress_profile_pa - b_.peak_bending_stress_profile_pa))))
        peak = sims["verlet"].peak_bending_stress_pa
        print(f"verlet vs verlet_reference, {name} ({om}, {a}), {seconds:.0f} s in 50 s chunks: max |w| difference "
              f"{dw:.1e} m, max stress difference {ds:.1e} Pa (last window's peak stress {peak / 1e6:.1f} MPa)")


def bench_equilibrium(p) -> None:
    """One map cell each (``dynamic_equilibrium``, S = 400, the Fig. 4 generators' call) at the
    paper's three points with both kernels: CPU s and the results they report (equal expected)."""
    from riser_monitor.physics.nonlinear.equilibrium import dynamic_equilibrium
    for om, a in ((1.6, 3.0), (1.5, 4.5), (0.2, 4.5)):
        cpu, res = {}, {}
        for s in ("verlet_reference", "verlet"):
            t = time.process_time()
            res[s] = dynamic_equilibrium(p, om, a, 400, scheme=s)
            cpu[s] = time.process_time() - t
        r, q = res["verlet"], res["verlet_reference"]
        same = (r.regime == q.regime and r.max_deflection_m == q.max_deflection_m
                and r.max_bending_stress_pa == q.max_bending_stress_pa and r.simulated_s == q.simulated_s)
        print(f"dynamic_equilibrium ({om}, {a}): verlet_reference {cpu['verlet_reference']:.2f} s CPU, verlet "
              f"{cpu['verlet']:.2f} s CPU ({cpu['verlet_reference'] / cpu['verlet']:.2f}x); {getattr(r.regime, 'name', r.regime)}, max w "
              f"{r.max_deflection_m:.4f} m, max sigma_b {r.max_bending_stress_pa / 1e6:.2f} MPa after {r.simulated_s:.0f} s; "
              f"identical results: {same}")


def bench_solve_ivp(args, p, h) -> float:
    from scipy.integrate import solve_ivp
    from riser_monitor.physics.nonlinear.fourth_order import reference_acceleration4
    sim = fdm.RiserSimulator(p, 400, scheme="verlet4")   # the shipped scheme's semi-discrete system
    y0 = np.concatenate([sim.deflection_m[1:400], np.zeros(399)])
    rhs = fdm.reference_rhs(sim.disc, h, reference_acceleration4)
    t = time.process_time()
    solve_ivp(rhs, (0, args.baseline_seconds), y0, method="RK45", rtol=1e-6, atol=1e-6)
    return args.baseline_seconds / (time.process_time() - t)


def profile_verlet(p, h, nsteps: int = 4000, repeats: int = 9) -> None:
    """Where a Verlet step's time goes (S = 400), by parts: each loop of the kernel timed alone in
    a compiled loop of the same form, for the shipped kernel's layout (0-based loops, numpy error
    model) and the reference's (``range(1, S)`` / ``range(2, S - 1)`` with ``w[j - 2]``, Python
    error model); medians of interleaved repeats, ns per cell per step.  The rest is the end
    nodes, the recording test and the loop control."""
    import numba
    S = 400
    sim = fdm.RiserSimulator(p, S)
    sim.advance(50.0, h)
    d = sim.disc
    dt = sim.dt_s
    jit_new = numba.njit(error_model="numpy")

    def drag_new(w, v, acc, de, dq, half, dt, n):
        S = w.shape[0] - 1
        for _ in range(n):
            for k in range(S - 1):
                vj = v[k + 1] * de / (1.0 + dq * abs(v[k + 1])) + half * acc[k + 1]
                v[k + 1] = vj
                w[k + 1] += dt * vj

    def drag_ref(w, v, acc, de, dq, half, dt, n):
        S = w.shape[0] - 1
        for _ in range(n):
            for j in range(1, S):
                vj = v[j] * de / (1.0 + dq * abs(v[j])) + half * acc[j]
                v[j] = vj
                w[j] += dt * vj

    def tension(th, t0h, ssd, hh, n):
        S = th.shape[0]
        for i in range(n):
            hn = hh[i]
            for j in range(S):
                th[j] = t0h[j] + ssd[j] * hn

    def force_new(w, v, th, b4, tc, acc, half, n):
        S = w.shape[0] - 1
        for _ in range(n):
            for k in range(S - 3):
                a = (-b4 * (w[k] - 4.0 * w[k + 1] + 6.0 * w[k + 2] - 4.0 * w[k + 3] + w[k + 4])
                     + tc * (th[k + 2] * (w[k + 3] - w[k + 2]) - th[k + 1] * (w[k + 2] - w[k + 1])))
                acc[k + 2] = a
                v[k + 2] += half * a

    def force_ref(w, v, th, b4, tc, acc, half, n):
        S = w.shape[0] - 1
        for _ in range(n):
            for j in range(2, S - 1):
                acc[j] = (-b4 * (w[j - 2] - 4.0 * w[j - 1] + 6.0 * w[j] - 4.0 * w[j + 1] + w[j + 2])
                          + tc * (th[j] * (w[j + 1] - w[j]) - th[j - 1] * (w[j] - w[j - 1])))
            for j in range(1, S):
                v[j] += half * acc[j]

    def maxima_new(w, th, thp, pw, pc, ps, e, n):
        S = w.shape[0] - 1
        for _ in range(n):
            for k in range(S - 3):
                pw[k + 2] = max(pw[k + 2], abs(w[k + 2]))
                pc[k + 2] = max(pc[k + 2], abs(w[k + 3] - 2.0 * w[k + 2] + w[k + 1]))
                dd = w[k + 3] - w[k + 2]
                d2 = dd * dd
                ps[k + 2] = max(ps[k + 2], d2)
                e[k + 2] += 0.5 * (th[k + 2] - thp[k + 2]) * d2
                thp[k + 2] = th[k + 2]

    def maxima_ref(w, th, thp, pw, pc, ps, e, n):
        S = w.shape[0] - 1
        for _ in range(n):
            for j in range(1, S):
                pw[j] = max(pw[j], abs(w[j]))
                pc[j] = max(pc[j], abs(w[j + 1] - 2.0 * w[j] + w[j - 1]))
            for j in range(S):
                dd = w[j + 1] - w[j]
                d2 = dd * dd
                ps[j] = max(ps[j], d2)
                e[j] += 0.5 * (th[j] - thp[j]) * d2
                thp[j] = th[j]

    w = sim.deflection_m
    v = sim.velocity_m_s
    acc = np.zeros(S + 1)
    th = d.t0_half_n.copy()
    hh = 4.5 * np.sin(1.5 * dt * np.arange(nsteps + 1))
    z = lambda n: np.zeros(n)  # noqa: E731
    loops = {
        "drag flow + kick + drift": (drag_new, drag_ref, (w, v, acc, 0.999, 1e-4, 0.5 * dt, dt)),
        "tension T_0 + k h": (tension, tension, (th, d.t0_half_n, d.ss_d, hh)),
        "force + kick": (force_new, force_ref, (w, v, th, d.bend_coef, d.tens_coef, acc, 0.5 * dt)),
        "maxima |w|, |w''|, slope^2 + work": (maxima_new, maxima_ref, (w, th, th.copy(), z(S + 1), z(S + 1), z(S), z(S))),
    }
    compiled = {name: (jit_new(fn), numba.njit(fr), a) for name, (fn, fr, a) in loops.items()}
    for fn, fr, a in compiled.values():
        fn(*a, 2)
        fr(*a, 2)
    w0, v0 = w.copy(), v.copy()
    sims = {s: fdm.RiserSimulator(p, S, scheme=s) for s in ("verlet", "verlet_reference")}
    for s in sims.values():
        s.advance(50.0, h)
    part = {(name, k): [] for name in compiled for k in ("verlet", "verlet_reference")}
    whole = {k: [] for k in sims}
    for _ in range(repeats):
        for name, (fn, fr, a) in compiled.items():
            for k, f in (("verlet", fn), ("verlet_reference", fr)):
                w[:] = w0
                v[:] = v0
                t = time.process_time()
                f(*a, nsteps)
                part[(name, k)].append((time.process_time() - t) / nsteps)
        for k, s in sims.items():
            t = time.process_time()
            s.advance(nsteps * s.dt_s, h)
            whole[k].append((time.process_time() - t) / nsteps)
    ns_cell = 1e9 / S
    for k in ("verlet_reference", "verlet"):
        step = statistics.median(whole[k])
        print(f"profile {k}, S={S}: {step * 1e9:.0f} ns per step = {step * ns_cell:.2f} ns per cell per step "
              f"({dt / step:.0f}x real time per CPU s)")
        rest = step
        for name in compiled:
            m = statistics.median(part[(name, k)])
            rest -= m
            print(f"    {name:36s} {m * ns_cell:5.2f} ns/cell  {100 * m / step:3.0f} %")
        print(f"    {'rest (end nodes, recording test, loop control)':36s} {rest * ns_cell:5.2f} ns/cell  "
              f"{100 * rest / step:3.0f} %")


def bench_schemes(args) -> int:
    """Graded (default resolution) vs Verlet S = 400 / 1600 vs solve_ivp, CPU s, same process."""
    from scipy.integrate import solve_ivp
    from riser_monitor.physics.nonlinear import graded
    p = RiserParams()
    omega, amp = 0.2, 4.5                      # the sub-critical pulse train (issue 12's case)
    h = lambda t: amp * np.sin(omega * t)  # noqa: E731
    fdm.compile_kernel()
    cases = {"verlet S=400": dict(segments=400), "verlet S=1600": dict(segments=1600),
             f"graded S={graded.DEFAULT_GRADED_RESOLUTION}": dict(segments=graded.DEFAULT_GRADED_RESOLUTION,
                                                                 scheme="graded")}
    for kw in cases.values():
        fdm.RiserSimulator(p, **kw).advance(1.0, h)            # compile / load
    sims = {name: fdm.RiserSimulator(p, **kw) for name, kw in cases.items()}
    for sim in sims.values():
        sim.advance(200.0, h)                                   # into the pulse train
    sim_s = {name: (args.sim_seconds / 10 if "1600" in name else args.sim_seconds) for name in cases}
    cpu = {name: [] for name in cases}
    for _ in range(args.repeats):
        for name, sim in sims.items():
            t = time.process_time()
            sim.advance(sim_s[name], h)
            cpu[name].append(time.process_time() - t)
    base = fdm.RiserSimulator(p, 400)
    n = 399
    y0 = np.concatenate([base.deflection_m[1:400], np.zeros(n)])
    t = time.process_time()
    sol = solve_ivp(fdm.reference_rhs(base.disc, h), (0, args.baseline_seconds), y0, method="RK45",
                    rtol=1e-6, atol=1e-6)
    ivp_x = args.baseline_seconds / (time.process_time() - t)
    print(f"solve_ivp RK45 rtol 1e-6, S=400: {ivp_x:.1f}x real time per CPU s (nfev {sol.nfev})")
    speed = {}
    for name, sim in sims.items():
        med = statistics.median(cpu[name])
        speed[name] = sim_s[name] / med
        print(f"{name:16s} cells {sim.disc.segments:5d}, dt {sim.dt_s * 1e3:6.2f} ms: {speed[name]:8.0f}x real time "
              f"per CPU s (median of {args.repeats} x {sim_s[name]:.0f} s)")
    g = [k for k in cases if k.startswith("graded")][0]
    print(f"graded / verlet S=400: {speed[g] / speed['verlet S=400']:.2f}; graded / verlet S=1600: "
          f"{speed[g] / speed['verlet S=1600']:.1f}; graded / solve_ivp: {speed[g] / ivp_x:.0f}")
    profile_graded(sims[g])
    return 0


def profile_graded(sim) -> None:
    """Where the graded step's time goes, by elimination: the whole step vs the force alone and the
    per-node bookkeeping alone (each in a compiled loop of the same length); the rest is the drag
    flow, the factorization and the two substitutions."""
    import numba
    from riser_monitor.physics.nonlinear import graded

    @numba.njit(cache=False)
    def force_only(w, tg, ih, ictrl, eim, kap, acc, n):
        for _ in range(n):
            graded._graded_force(w, tg, ih, ictrl, eim, kap, acc)
            w[1] += 1e-300 * acc[1]

    @numba.njit(cache=False)
    def bookkeeping_only(w, kap, ih, pw, pc, ps, e, th, thp, n):
        N = w.shape[0] - 1
        for _ in range(n):
            for j in range(1, N):
                pw[j] = max(pw[j], abs(w[j]))
                pc[j] = max(pc[j], abs(kap[j]))
            for j in range(N):
                s = (w[j + 1] - w[j]) * ih[j]
                s2 = s * s
                ps[j] = max(ps[j], s2)
                e[j] += 0.5 * (th[j] - thp[j]) * s2
                thp[j] = th[j]
    d = sim.disc
    nsteps = 20000
    w = sim.deflection_m
    N = d.segments
    tg = d.t0_half_n / p_mass(d) / d.seg_m
    args_f = (w, tg, 1.0 / d.seg_m, np.concatenate([[0.0], 1.0 / d.ctrl_m[1:-1], [0.0]]), d.ei_over_m,
              np.zeros(N + 1), np.zeros(N + 1))
    force_only(*args_f, 10)
    bookkeeping_only(w, np.zeros(N + 1), 1.0 / d.seg_m, np.zeros(N + 1), np.zeros(N + 1), np.zeros(N),
                     np.zeros(N), d.t0_half_n.copy(), d.t0_half_n.copy(), 10)
    h = 4.5 * np.sin(0.2 * np.arange(nsteps + 1) * sim.dt_s)
    t = time.process_time()
    sim.advance(nsteps * sim.dt_s, h)
    step = (time.process_time() - t) / nsteps
    t = time.process_time()
    force_only(*args_f, nsteps)
    force = (time.process_time() - t) / nsteps
    t = time.process_time()
    bookkeeping_only(w, np.zeros(N + 1), 1.0 / d.seg_m, np.zeros(N + 1), np.zeros(N + 1), np.zeros(N),
                     np.zeros(N), d.t0_half_n.copy(), d.t0_half_n.copy(), nsteps)
    book = (time.process_time() - t) / nsteps
    rest = step - force - book
    print(f"profile (graded, {N} cells): step {step * 1e6:.1f} us = {step / N * 1e9:.1f} ns per cell; force "
          f"{100 * force / step:.0f} %, running maxima + slope + tension work {100 * book / step:.0f} %, drag flow + "
          f"LDL^T factorization + substitutions + tension update (rest) {100 * rest / step:.0f} %")


def p_mass(d) -> float:
    return d.params.mass_per_length_kg_m


if __name__ == "__main__":
    sys.exit(main())
