"""``analysis nlmaps``: regenerate the dynamic-equilibrium maps (Figs. 4, 5, 12) and plot them."""
from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

from riser_monitor.cli import common
from riser_monitor.physics.nonlinear.scheme_names import DEFAULT_SCHEME, PUBLIC_SCHEMES

PAPER_A1 = (6.75e3, 13.5e3, 27.0e3)


def add_parser(subparsers):
    p = subparsers.add_parser(
        "nlmaps", help="regenerate the nonlinear dynamic-equilibrium maps (paper Figs. 4, 5, 12) and plot them")
    common.add_common_arguments(p)
    p.add_argument("--a1", type=float, action="append", default=None,
                   help="linear drag constant A1 (repeatable; default: the paper's 6.75e3, 13.5e3, 27e3)")
    p.add_argument("--segments", type=int, default=400, help="finite-difference segments S (default 400)")
    p.add_argument("--n-omega", type=int, default=22, help="frequency points over 0.1-2.2 rad/s (default 22)")
    p.add_argument("--n-amplitude", type=int, default=21, help="amplitude points over 0-5 m (default 21)")
    p.add_argument("--omega-range", type=float, nargs=2, default=(0.1, 2.2), metavar=("MIN", "MAX"),
                   help="heave frequency range [rad/s] (default 0.1 2.2)")
    p.add_argument("--amplitude-range", type=float, nargs=2, default=(0.0, 5.0), metavar=("MIN", "MAX"),
                   help="heave amplitude range [m] (default 0 5)")
    p.add_argument("--workers", type=int, default=2, help="worker processes (default 2)")
    p.add_argument("--scheme", default=DEFAULT_SCHEME, choices=PUBLIC_SCHEMES,
                   help="finite-difference scheme (docs/physics-nonlinear.md section 3b; default "
                        f"{DEFAULT_SCHEME}, fourth-order differences)")
    p.add_argument("--max-duration", type=float, default=None, help="max simulated time per point [s]")
    p.add_argument("--out-dir", default=None, help="where the .nc maps go (default: the package's data/maps)")
    p.add_argument("--img-dir", default="docs/img", help="where the plots go (default docs/img)")
    p.add_argument("--plots-only", action="store_true", help="plot the existing maps, compute nothing")
    p.add_argument("--no-plots", action="store_true", help="compute the maps, plot nothing")
    p.add_argument("--examples", action="store_true",
                   help="also run and plot the paper's example cases (Figs. 6-11)")
    p.set_defaults(func=run, _parser=p)
    return p


def run(parser, args) -> int:
    from riser_monitor.maps import equilibrium_maps as em
    from riser_monitor.physics.nonlinear.equilibrium import DEFAULT_MAX_DURATION_S

    if args.segments < 4:
        parser.error(f"--segments must be >= 4, got {args.segments}")
    if args.n_omega < 2 or args.n_amplitude < 2:
        parser.error("--n-omega and --n-amplitude must be >= 2")
    if args.workers < 1:
        parser.error("--workers must be >= 1")
    if args.omega_range[0] <= 0 or args.omega_range[1] <= args.omega_range[0]:
        parser.error("--omega-range needs 0 < MIN < MAX")
    if args.amplitude_range[0] < 0 or args.amplitude_range[1] <= args.amplitude_range[0]:
        parser.error("--amplitude-range needs 0 <= MIN < MAX")
    if args.max_duration is not None and not args.max_duration > 0:   # 0 is not "the default"
        parser.error(f"--max-duration must be > 0 s, got {args.max_duration:g}")
    common.ensure_dir(parser, "--img-dir", None if args.no_plots else args.img_dir)
    a1s = args.a1 or list(PAPER_A1)
    om = np.round(np.linspace(*args.omega_range, args.n_omega), 10)
    am = np.round(np.linspace(*args.amplitude_range, args.n_amplitude), 10)
    out_dir = Path(args.out_dir) if args.out_dir else em.MAP_DIR
    maps, files = {}, []
    for a1 in a1s:
        params = common.params_from_args(parser, args, a1=a1)
        path = out_dir / em.default_map_path(params, args.segments).name
        if args.plots_only:
            if not path.is_file():
                parser.error(f"--plots-only: no map {path}")
            maps[a1] = em.load_equilibrium_map(params, path)
        else:
            t = time.perf_counter()
            try:
                g = em.equilibrium_map(params, om, am, segments=args.segments, workers=args.workers,
                                       progress=True, scheme=args.scheme,
                                       max_duration_s=(DEFAULT_MAX_DURATION_S if args.max_duration is None
                                                       else args.max_duration))
            except ValueError as exc:          # settings the settling rule refuses (before any cell)
                parser.error(str(exc))
            g.save(path)
            print(f"nlmaps: A1={a1:g}: {path} ({time.perf_counter() - t:.0f} s)", file=sys.stderr)
            maps[a1] = g
        files.append(str(path))
    images, extra = [], {}
    if not args.no_plots:
        images = plot_maps(maps, Path(args.img_dir))
        ref = maps.get(13.5e3, next(iter(maps.values())))
        img, cmp = plot_floquet_comparison(ref, Path(args.img_dir))
        extra["floquet_comparison"] = cmp
        if img:
            images.append(img)
    if args.examples:
        ex_files, ex = plot_examples(Path(args.img_dir), args.segments, common.params_from_args(parser, args))
        images += ex_files
        extra["examples"] = {k: {n: v[n] for n in ("omega_rad_s", "amplitude_m", "regime", "max_deflection_m",
                                                   "max_bending_stress_pa", "dominant_frequency_rad_s")}
                             for k, v in ex.items()}
    common.emit({"maps": files, "images": images,
                 "wall_s": {f"{a1:g}": maps[a1].metadata.get("wall_s") for a1 in maps}, **extra}, args.json)
    return 0


def plot_maps(maps: dict, img_dir: Path) -> list[str]:
    """Fig. 4 (deflection, one panel per A1), Fig. 5 (regimes) and Fig. 12 (stress) style charts."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import BoundaryNorm, ListedColormap

    from riser_monitor.maps.plotting import save_figure
    from riser_monitor.physics.model.regime import Regime

    img_dir.mkdir(parents=True, exist_ok=True)
    out = []
    a1s = sorted(maps)
    fig, axes = plt.subplots(1, len(a1s), figsize=(5.2 * len(a1s), 4.2), squeeze=False)
    for ax, a1 in zip(axes[0], a1s):
        g = maps[a1]
        w = g.variables["max_deflection_m"]
        pcm = ax.pcolormesh(g.omega_rad_s, g.amplitude_m, w.T, shading="nearest", cmap="viridis",
                            vmin=0, vmax=8.0)
        bad = g.variables["validity_exceeded_in_equilibrium"].T.astype(bool)
        oo, aa = np.meshgrid(g.omega_rad_s, g.amplitude_m)
        ax.plot(oo[bad], aa[bad], "rx", ms=4, label="(dw/dz)^2 > 0.2 in equilibrium")
        ax.set_title(f"max deflection, A1 = {a1:g}, S = {g.metadata.get('segments')}")
        ax.set_xlabel("Omega [rad/s]")
        ax.set_ylabel("a [m]")
        fig.colorbar(pcm, ax=ax, label="max |w| [m] (clipped at 8)")
        ax.legend(loc="lower right", fontsize=7)
    fig.tight_layout()
    p = img_dir / "nonlinear_fig4_max_deflection.png"
    fig.savefig(p, dpi=110)
    plt.close(fig)
    out.append(str(p))

    ref = maps.get(13.5e3, maps[a1s[0]])
    colors = ["#ffffff", "#4c72b0", "#dd8452", "#c44e52", "#8172b2", "#999999"]
    cmap = ListedColormap(colors)
    norm = BoundaryNorm(np.arange(-0.5, 6.5, 1.0), cmap.N)
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    pcm = ax.pcolormesh(ref.omega_rad_s, ref.amplitude_m, ref.variables["regime"].T, shading="nearest",
                        cmap=cmap, norm=norm, edgecolors="#dddddd", linewidth=0.3)
    cb = fig.colorbar(pcm, ax=ax, ticks=range(6))
    cb.ax.set_yticklabels([r.label.replace("_", " ") for r in Regime], fontsize=7)
    ax.axhline(3.214, color="k", ls="--", lw=0.8)
    ax.text(2.15, 3.26, "static buckling set-down 3.214 m (paper: 3.14)", ha="right", fontsize=7)
    ax.set_title(f"regimes (A1 = {ref.params.a1:g}, S = {ref.metadata.get('segments')}), cf. Fig. 5")
    ax.set_xlabel("Omega [rad/s]")
    ax.set_ylabel("a [m]")
    out.append(str(save_figure(plt, fig, img_dir / "nonlinear_fig5_regimes.png")))

    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    s = ref.variables["max_bending_stress_pa"] / 1e6
    pcm = ax.pcolormesh(ref.omega_rad_s, ref.amplitude_m, s.T, shading="nearest", cmap="magma_r",
                        vmin=0, vmax=800)
    ax.contour(ref.omega_rad_s, ref.amplitude_m, s.T, levels=[ref.params.yield_stress_pa / 1e6],
               colors="c", linewidths=1.2)
    fig.colorbar(pcm, ax=ax, label="max |sigma_b| [MPa] (clipped at 800; cyan: yield 380)")
    ax.set_title(f"max bending stress (A1 = {ref.params.a1:g}, S = {ref.metadata.get('segments')}), cf. Fig. 12")
    ax.set_xlabel("Omega [rad/s]")
    ax.set_ylabel("a [m]")
    out.append(str(save_figure(plt, fig, img_dir / "nonlinear_fig12_max_stress.png")))
    return out


EXAMPLES = {"pr": (1.6, 3.0), "sub": (0.2, 4.5), "super": (1.5, 4.5)}


def plot_examples(img_dir: Path, segments: int = 400, params=None) -> tuple[list[str], dict]:
    """The paper's example cases: Figs. 6-11 style plots; returns (files, summaries)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from riser_monitor.physics.nonlinear.equilibrium import dynamic_equilibrium
    from riser_monitor.physics.model.params import RiserParams

    params = params or RiserParams()
    img_dir.mkdir(parents=True, exist_ok=True)
    res = {k: dynamic_equilibrium(params, om, a, segments=segments) for k, (om, a) in EXAMPLES.items()}
    files = []
    L = params.length_m

    def save(fig, name):
        p = img_dir / name
        fig.tight_layout()
        fig.savefig(p, dpi=110)
        plt.close(fig)
        files.append(str(p))

    r = res["pr"]
    fig, ax = plt.subplots(figsize=(6.4, 3.2))
    ax.plot(r.time_s, r.deflection_mid_m, lw=0.8)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("w(0.5 L) [m]")
    ax.set_title(f"a = 3.0 m, Omega = 1.6 rad/s: midpoint (cf. Fig. 6); dominant "
                 f"{r.dominant_frequency_rad_s:.3f} rad/s", fontsize=9)
    save(fig, "nonlinear_fig6_midpoint.png")

    def shapes(r, name, title, idx=None):
        fig, ax = plt.subplots(figsize=(4.2, 5.6))
        if idx is None:
            idx = [int(np.argmax(np.max(np.abs(r.profiles_m), axis=1)))]
        for i in idx:
            ax.plot(r.profiles_m[i], r.z_m, lw=0.9, label=f"t = {r.profile_time_s[i]:.0f} s")
        ax.plot(r.envelope_m, r.z_m, "k--", lw=0.7, label="envelope")
        ax.plot(-r.envelope_m, r.z_m, "k--", lw=0.7)
        ax.invert_yaxis()
        ax.set_xlabel("w [m]")
        ax.set_ylabel("z [m] (down from the top)")
        ax.set_title(title, fontsize=9)
        ax.legend(fontsize=7)
        save(fig, name)

    shapes(res["pr"], "nonlinear_fig7_shape_pr.png", "a = 3.0 m, Omega = 1.6: equilibrium shape (cf. Fig. 7)")
    r = res["sub"]
    fig, ax = plt.subplots(figsize=(6.4, 3.2))
    ax.plot(r.time_s, r.deflection_09_m, lw=0.8)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("w(0.9 L) [m]")
    ax.set_title("a = 4.5 m, Omega = 0.2 rad/s: pulses at z = 0.9 L (cf. Fig. 8)", fontsize=9)
    save(fig, "nonlinear_fig8_pulses.png")
    # Fig. 9: buckling near the bed, then the pulse travelling up
    bed = np.max(np.abs(r.profiles_m[:, r.z_m > 0.9 * L]), axis=1)
    i0 = int(np.argmax(bed))
    dt_p = float(r.profile_time_s[1] - r.profile_time_s[0])
    step = max(1, int(round(6.0 / dt_p)))
    idx = [i for i in (i0, i0 + step, i0 + 2 * step) if i < len(r.profile_time_s)]
    shapes(r, "nonlinear_fig9_shapes_sub.png", "a = 4.5 m, Omega = 0.2: successive shapes (cf. Fig. 9)", idx)
    shapes(res["super"], "nonlinear_fig10_shape_super.png",
           "a = 4.5 m, Omega = 1.5: equilibrium shape (cf. Fig. 10)")
    fig, axes = plt.subplots(1, 2, figsize=(8.4, 3.8))
    for ax, key, lab in zip(axes, ("sub", "super"), ("sub-critical, 0.2 rad/s", "super-critical, 1.5 rad/s")):
        rr = res[key]
        ax.plot(rr.deflection_09_m, rr.velocity_09_m_s, lw=0.5)
        ax.set_xlabel("w(0.9 L) [m]")
        ax.set_ylabel("w_t(0.9 L) [m/s]")
        ax.set_title(f"{lab}; silent share {rr.silent_fraction_09:.2f}", fontsize=9)
    fig.suptitle("phase portraits at z = 0.9 L, a = 4.5 m (cf. Fig. 11)", fontsize=9)
    save(fig, "nonlinear_fig11_phase.png")
    return files, {k: v.summary() for k, v in res.items()}


def plot_floquet_comparison(eq_map, img_dir: Path) -> tuple[str | None, dict]:
    """Regime map vs the shipped Floquet map (stable straight riser or not)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    try:
        from riser_monitor.maps.stability_maps import load_floquet_map
        fl = load_floquet_map(eq_map.params)
    except Exception as exc:  # map not shipped yet / other riser
        return None, {"error": f"no Floquet map: {exc}"}
    name = next((n for n in ("max_multiplier", "max_abs_multiplier", "multiplier") if n in fl.variables), None)
    unstable_var = next((n for n in ("unstable",) if n in fl.variables), None)
    om, am = eq_map.omega_rad_s, eq_map.amplitude_m
    fl_unstable = np.zeros((om.size, am.size), dtype=bool)
    for i, o in enumerate(om):
        for j, a in enumerate(am):
            v = fl.lookup(o, a).values
            if unstable_var:
                fl_unstable[i, j] = bool(v[unstable_var])
            else:
                fl_unstable[i, j] = v[name] > 1.0
    nl_unstable = eq_map.variables["regime"] != 0
    both = nl_unstable & fl_unstable
    only_nl = nl_unstable & ~fl_unstable
    only_fl = fl_unstable & ~nl_unstable
    code = np.zeros_like(eq_map.variables["regime"])
    code[both] = 1
    code[only_nl] = 2
    code[only_fl] = 3
    from matplotlib.colors import BoundaryNorm, ListedColormap
    cmap = ListedColormap(["#ffffff", "#8fbc8f", "#c44e52", "#4c72b0"])
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    pcm = ax.pcolormesh(om, am, code.T, shading="nearest", cmap=cmap, norm=BoundaryNorm([-.5, .5, 1.5, 2.5, 3.5], 4),
                        edgecolors="#dddddd", linewidth=0.3)
    cb = fig.colorbar(pcm, ax=ax, ticks=range(4))
    cb.ax.set_yticklabels(["both stable", "both unstable", "nonlinear only", "Floquet only"], fontsize=7)
    ax.set_xlabel("Omega [rad/s]")
    ax.set_ylabel("a [m]")
    ax.set_title("nonlinear equilibrium (S=400) vs Floquet stability", fontsize=9)
    p = img_dir / "nonlinear_vs_floquet.png"
    fig.tight_layout()
    fig.savefig(p, dpi=110)
    plt.close(fig)
    cells = lambda m: [(float(om[i]), float(am[j])) for i, j in np.argwhere(m)]  # noqa: E731
    return str(p), {"both_unstable": int(both.sum()), "both_stable": int((~nl_unstable & ~fl_unstable).sum()),
                    "nonlinear_only": cells(only_nl), "floquet_only": cells(only_fl),
                    "floquet_variable": unstable_var or name}
