"""Why does the step move some FD multipliers so much? The dominant eigenvalue's condition number (issue 12).

For each checked FD cell of a converged chart, ``fd_period_map_conditioning`` builds the dense
one-period map P of the linearized scheme at the chart's step (``--cfl``, default the chart's
0.3) and at a finer one (``--reference-cfl``, default 0.15), and prints:

* |mu| at both steps and the change, against the first-order prediction
  Re(conj(mu_ref) y^H dP x / (y^H x)) / |mu_ref| (x, y: right and left eigenvectors of the fine
  map, dP the difference of the two maps);
* kappa = 1 / |y^H x| (1 for a normal matrix), sigma_max(P) / |mu|, and the frozen-time growth
  exponent Lambda = int sqrt(max(0, lambda_max(A(t)))) dt of the compressed riser;
* whether the verdict changes between the two steps, and whether the chart's verdict is the
  finer step's.

Cells: ``--cells OMEGA,A ...`` (then ``--sample`` and its filters are not used) or ``--sample K`` random FD cells with ``--from-margin`` <=
|ln mu| < ``--margin`` (the chart's value) at Omega <= ``--omega-max``: where kappa is largest
(low Omega: long compressed phase) and the chart's verdict is not protected by the eigen-solve band;
``--min-growth-exponent L``: only cells with Lambda >= L.

    PYTHONPATH=riser_monitor nice -n 10 .venv/bin/python bench/check_fd_conditioning.py MAP.nc [MAP2.nc ...] \\
        [--json OUT.json --tag NAME] [--plot OUT.png] [--from-json OUT.json ...] [--cells 0.19,4.80 ...] [--sample 20 --omega-max 0.35 --from-margin 0.05 --margin 0.3] \\
        [--segments 400] [--cfl 0.3] [--reference-cfl 0.15] [--seed 1]

Cost: two dense monodromies of 2 (S - 1) periods per cell (about 5-10 s at S = 400 on 2 cores).
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "riser_monitor"))

from riser_monitor.maps import stability_maps as sm  # noqa: E402
from riser_monitor.maps.store import GridMap  # noqa: E402
from riser_monitor.physics.linear.floquet import STABILITY_TOLERANCE  # noqa: E402
from riser_monitor.physics.linear.fd_floquet import (fd_period_map_conditioning,  # noqa: E402
                                                      frozen_growth_exponents)


def _cells(chart, args):
    mu, fd = chart.variables["max_multiplier"], chart.variables["fd_cell"] == 1
    if args.cells:
        out = []
        for text in args.cells:
            om, a = (float(x) for x in text.split(","))
            out.append((int(np.argmin(np.abs(chart.omega_rad_s - om))), int(np.argmin(np.abs(chart.amplitude_m - a)))))
        return out
    with np.errstate(divide="ignore", invalid="ignore"):
        margin = np.abs(np.log(mu))
    keep = fd & (chart.omega_rad_s[:, None] <= args.omega_max + 1e-9) & (margin >= args.from_margin) & (margin < args.margin)
    if args.min_growth_exponent > 0:
        keep &= _growth_exponent_grid(chart) >= args.min_growth_exponent
    pool = np.argwhere(keep)
    rng = np.random.default_rng(args.seed)
    return [tuple(c) for c in pool[rng.choice(len(pool), size=min(args.sample, len(pool)), replace=False)]]


def _growth_exponent_grid(chart) -> np.ndarray:
    """Lambda over the chart (``frozen_growth_exponents``: G(a) / Omega, G computed once)."""
    g = frozen_growth_exponents(chart.params, 1.0, chart.amplitude_m, int(chart.metadata["fd_segments"]),
                                scheme=sm.map_fd_scheme(chart.metadata))
    return g[None, :] / chart.omega_rad_s[:, None]


def check_map(path: Path, args) -> list[dict]:
    chart = GridMap.load(path)
    md, v = chart.metadata, chart.variables
    if md.get("map_method") != "converged":
        raise SystemExit(f"{path}: not a converged chart (no FD cells)")
    segments = int(args.segments or md["fd_segments"])
    cfl = float(args.cfl or md["fd_cfl"])
    scheme = sm.map_fd_scheme(md)
    heave = float(chart.amplitude_m.max())
    cells = _cells(chart, args)
    print(f"{path.name}: {scheme} S = {segments}, cfl {cfl} against {args.reference_cfl}; {len(cells)} cells",
          flush=True)
    rows = []
    for i, j in cells:
        om, a = float(chart.omega_rad_s[i]), float(chart.amplitude_m[j])
        t0 = time.perf_counter()
        r = fd_period_map_conditioning(chart.params, om, a, segments, cfl=cfl, reference_cfl=args.reference_cfl,
                                       design_heave_m=heave, scheme=scheme)
        fine = abs(r.reference_multiplier)
        row = dict(map=path.stem, omega_rad_s=om, amplitude_m=a, chart=float(v["max_multiplier"][i, j]),
                   status=int(v["fd_converged"][i, j]), fd_cell=int(v["fd_cell"][i, j]), segments=segments,
                   cfl=cfl, reference_cfl=args.reference_cfl, mu=r.max_multiplier, mu_reference=fine,
                   change=r.max_multiplier - fine, first_order_change=r.first_order_change,
                   kappa=r.condition_number, amplification=r.amplification, growth_exponent=r.compression_exponent,
                   flips=bool((r.max_multiplier > 1.0 + STABILITY_TOLERANCE) != (fine > 1.0 + STABILITY_TOLERANCE)),
                   chart_ok=bool((v["unstable"][i, j] == 1) == (fine > 1.0 + STABILITY_TOLERANCE)),
                   same_eigenvalue=bool(r.same_eigenvalue), sample=args.tag,
                   seconds=time.perf_counter() - t0)
        rows.append(row)
        print(f"  ({om:.2f}, {a:.2f}) chart {row['chart']:.4f} (status {row['status']}, fd cell {row['fd_cell']}):"
              f" cfl {cfl} {row['mu']:.5f}  cfl {args.reference_cfl} {fine:.5f}  change {row['change']:+.5f}"
              f" (first order {row['first_order_change']:+.5f})  kappa {row['kappa']:.3g}"
              f"  sigma_max/|mu| {row['amplification']:.3g}  Lambda {row['growth_exponent']:.2f}"
              f"{'  VERDICT FLIPS' if row['flips'] else ''}{'' if row['chart_ok'] else '  CHART WRONG'}"
              f"{'' if row['same_eigenvalue'] else '  (another eigenvalue dominates at the coarser step)'}"
              f"  ({row['seconds']:.1f} s)", flush=True)
    summarize(path.name, rows)
    return rows


def summarize(name: str, rows: list[dict]) -> None:
    if not rows:
        return
    rel = np.array([abs(r["change"]) / r["mu_reference"] for r in rows])
    kap = np.array([r["kappa"] for r in rows])
    lam = np.array([r["growth_exponent"] for r in rows])
    k = int(np.argmax(rel))
    print(f"{name}: {len(rows)} cells; largest relative step change {rel[k]:.4f} at ({rows[k]['omega_rad_s']:.2f}, "
          f"{rows[k]['amplitude_m']:.2f}), kappa {kap[k]:.3g}; kappa {kap.min():.3g} .. {kap.max():.3g}; "
          f"verdicts that flip with the step: {sum(r['flips'] for r in rows)}; chart verdict not the finer "
          f"step's: {sum(not r['chart_ok'] for r in rows)}", flush=True)
    fo = np.array([abs(r["first_order_change"] - r["change"]) / max(abs(r["change"]), 1e-12) for r in rows])
    big = rel > 1e-4
    if big.any():
        print(f"  first-order prediction: median relative error {np.median(fo[big]):.3f}, largest {fo[big].max():.3f}"
              f" ({int(big.sum())} cells with a change > 1e-4)")
    if len(rows) > 2:
        print(f"  ln kappa - Lambda: median {np.median(np.log(kap) - lam):+.2f}, range "
              f"{np.min(np.log(kap) - lam):+.2f} .. {np.max(np.log(kap) - lam):+.2f}; correlation of ln kappa "
              f"with ln |relative change| {np.corrcoef(np.log(kap), np.log(np.maximum(rel, 1e-12)))[0, 1]:.2f}")


def plot(rows: list[dict], chart_path: Path, out: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    chart = GridMap.load(chart_path)
    fig, ax = plt.subplots(1, 3, figsize=(15, 4.6))
    maps = sorted({r["map"] for r in rows})
    for name in maps:
        sel = [r for r in rows if r["map"] == name]
        lam = np.array([r["growth_exponent"] for r in sel])
        kap = np.array([r["kappa"] for r in sel])
        rel = np.array([max(abs(r["change"]) / r["mu_reference"], 1e-7) for r in sel])
        ax[0].semilogy(lam, kap, "o", label=name)
        ax[1].loglog(kap, rel, "o", label=name)
    lmax = max(r["growth_exponent"] for r in rows)
    ax[0].semilogy([0, lmax], [1, np.exp(lmax)], "k--", lw=1, label="kappa = exp(Lambda)")
    ax[0].set_xlabel("frozen-time buckling growth exponent Lambda [-]")
    ax[0].set_ylabel("condition number kappa of the dominant multiplier [-]")
    ax[0].legend(fontsize=8)
    ax[1].set_xlabel("kappa [-]")
    ax[1].set_ylabel(f"| |mu|(cfl {rows[0]['cfl']}) / |mu|(cfl {rows[0]['reference_cfl']}) - 1 | (floor 1e-7)")
    ax[1].set_title("step sensitivity of |mu| (S = %d)" % rows[0]["segments"])
    # the growth exponent over the chart: Lambda = G(a) / Omega
    v = chart.variables
    lam_grid = _growth_exponent_grid(chart)
    om, am = np.meshgrid(chart.omega_rad_s, chart.amplitude_m, indexing="ij")
    a_cr = float(chart.metadata["fd_critical_set_down_m"])
    ax[2].set_xlim(chart.omega_rad_s.min(), float(chart.metadata["fd_omega_max_rad_s"]))
    ax[2].set_ylim(a_cr - 0.25, float(chart.amplitude_m.max()))
    ax[2].contourf(om, am, v["unstable"], levels=[0.5, 1.5], colors=["#f4b6b6"])
    cs = ax[2].contour(om, am, lam_grid, levels=[1, 2, 5, 10, 20], colors="k", linewidths=0.8)
    spots = []                               # each label where its line crosses a chosen Omega
    for level, om_label in ((1, 0.85), (2, 0.85), (5, 0.3), (10, 0.22), (20, 0.12)):
        i = int(np.argmin(np.abs(chart.omega_rad_s - om_label)))
        spots.append((float(chart.omega_rad_s[i]), float(np.interp(level, lam_grid[i], chart.amplitude_m))))
    ax[2].clabel(cs, fmt="Lambda = %g", fontsize=7, manual=spots)
    ax[2].axhline(a_cr, color="g", ls="-.", lw=1, label=f"a_cr = {a_cr:.3f} m")
    ax[2].legend(fontsize=8, loc="lower right")
    ax[2].set_xlabel("Omega [rad/s]")
    ax[2].set_ylabel("a [m]")
    ax[2].set_title(f"{chart_path.stem}: unstable (shaded), Lambda contours")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("maps", type=Path, nargs="+")
    ap.add_argument("--cells", nargs="*", default=None, help="OMEGA,A pairs (nearest grid cells)")
    ap.add_argument("--sample", type=int, default=20, help="random cells per chart")
    ap.add_argument("--omega-max", type=float, default=0.35)
    ap.add_argument("--from-margin", type=float, default=0.05)
    ap.add_argument("--margin", type=float, default=0.3)
    ap.add_argument("--min-growth-exponent", type=float, default=0.0,
                    help="sample only cells with Lambda >= this (where kappa is largest)")
    ap.add_argument("--segments", type=int, default=None, help="default: the chart's")
    ap.add_argument("--cfl", type=float, default=None, help="default: the chart's")
    ap.add_argument("--reference-cfl", type=float, default=0.15)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--json", type=Path, default=None,
                    help="write every cell's numbers here (with --from-json: the merged cells, each once)")
    ap.add_argument("--tag", default="", help="stored with each cell as 'sample' (e.g. random, high)")
    ap.add_argument("--plot", type=Path, default=None, help="PNG: kappa against Lambda, step change against "
                    "kappa, Lambda over the first chart")
    ap.add_argument("--from-json", type=Path, nargs="+", default=None,
                    help="plot/summarize/merge earlier --json runs instead of computing")
    args = ap.parse_args(argv)
    if args.from_json:
        seen, rows = set(), []
        for row in (row for path in args.from_json for row in json.loads(path.read_text())):
            key = (row["map"], row["omega_rad_s"], row["amplitude_m"], row["segments"], row["cfl"], row["reference_cfl"])
            if key not in seen:                      # a cell drawn by two samples counts once
                seen.add(key)
                rows.append(row)
        for name in sorted({r["map"] for r in rows}):
            summarize(name, [r for r in rows if r["map"] == name])
    else:
        rows = [row for path in args.maps for row in check_map(path, args)]
    if len(args.maps) > 1 or args.from_json:
        summarize("all charts", rows)
    if args.json:
        args.json.write_text(json.dumps(rows, indent=1))
        print(f"wrote {args.json}")
    if args.plot and rows:
        plot(rows, args.maps[0], args.plot)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
