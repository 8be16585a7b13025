"""``analysis maps``: regenerate the shipped Floquet / buckling maps and their PNG charts."""
from __future__ import annotations

import sys
from pathlib import Path

from riser_monitor.cli import common
from riser_monitor.cli._stability_common import positive_int


def _default_img_dir() -> Path:
    """docs/img of the source checkout (symlink installs resolve there), else ./docs/img."""
    root = Path(__file__).resolve().parents[3]
    if (root / "docs").is_dir() and (root / "riser_monitor" / "setup.py").is_file():
        return root / "docs" / "img"
    return Path.cwd() / "docs" / "img"


def add_parser(subparsers):
    p = subparsers.add_parser("maps", help="regenerate the stability maps (Figs. 2-3) and plots")
    common.add_common_arguments(p)
    p.add_argument("--out-dir", type=Path, default=None,
                   help="where to write the .nc maps (default: the package's data/maps)")
    p.add_argument("--img-dir", type=Path, default=None, help="where to write PNGs (default docs/img)")
    p.add_argument("--modes", type=positive_int, default=None, help="Galerkin modes N (default: converged)")
    p.add_argument("--method", choices=("converged", "modal"), default="converged",
                   help="converged (default: modal where a <= a_cr, linearized FD Floquet above) or "
                        "modal (Galerkin only; --method modal --modes 10 reproduces the paper)")
    p.add_argument("--n-omega", type=positive_int, default=211, help="frequency points (default 211)")
    p.add_argument("--n-amplitude", type=positive_int, default=101, help="amplitude points (default 101)")
    p.add_argument("--only", action="append", default=None, metavar="NAME",
                   help="regenerate only this map (repeatable): floquet_a1_6750, floquet_a1_13500, "
                        "floquet_a1_27000, floquet_k_half, floquet_k_double, buckling_f_k")
    p.add_argument("--workers", type=positive_int, default=None,
                   help="worker processes for the converged maps' FD rows (default: one per CPU; "
                        "the maps' numbers do not depend on it)")
    p.add_argument("--plots-only", action="store_true", help="only redraw the PNGs from existing maps")
    p.add_argument("--no-plots", action="store_true", help="do not draw PNGs")
    p.set_defaults(func=run, _parser=p)
    return p


def run(parser, args) -> int:
    from riser_monitor.maps import stability_maps as sm

    if args.param:
        parser.error("maps are generated for the paper's riser; --param is not accepted here "
                     "(use the Python API generate_maps(base=...) for another riser)")
    known = [s.name for s in sm.floquet_map_specs()] + [sm.BUCKLING_MAP]
    for name in args.only or []:
        if name not in known:
            parser.error(f"unknown map {name!r}; known: {', '.join(known)}")
    if args.method == "modal" and args.out_dir is None and not args.plots_only:
        parser.error("--method modal writes the paper's Galerkin-only charts; give --out-dir (the "
                     "shipped maps in data/maps are the converged ones)")
    if args.n_omega < 2 or args.n_amplitude < 2:
        parser.error("--n-omega and --n-amplitude must be >= 2")
    out_dir = args.out_dir or sm.MAPS_DIR
    written = {}
    if not args.plots_only:
        written = sm.generate_maps(out_dir=out_dir, n_modes=args.modes, n_omega=args.n_omega,
                                   n_amplitude=args.n_amplitude, names=args.only, progress=True,
                                   method=args.method, workers=args.workers)
    pngs = []
    if not args.no_plots:
        try:
            pngs = plot_all(out_dir, args.img_dir or _default_img_dir())
        except (FileNotFoundError, ValueError) as exc:    # no map, not a map, another riser's
            print(f"analysis maps: cannot plot: {exc}", file=sys.stderr)
            return 1
    common.emit({"maps": {k: str(v) for k, v in written.items()}, "plots": [str(p) for p in pngs]},
                args.json)
    return 0


def plot_all(maps_dir: Path, img_dir: Path) -> list[Path]:
    """Draw docs/img/stability_fig2.png, stability_fig3.png and stability_buckling.png."""
    from riser_monitor.maps import plotting, stability_maps as sm
    from riser_monitor.physics.linear.buckling import critical_set_down_m
    from riser_monitor.maps.store import GridMap
    from riser_monitor.physics.linear.modes import compute_modes

    specs = {s.name: s for s in sm.floquet_map_specs()}

    def grid(name):
        return GridMap.load(Path(maps_dir) / f"{name}.nc", expected=specs[name].params)

    base = specs["floquet_a1_13500"].params
    wn = compute_modes(base, 16).omega_rad_s
    out = []
    fig2 = ["floquet_a1_6750", "floquet_a1_13500", "floquet_a1_27000"]
    out.append(plotting.plot_floquet_panels(
        [grid(n) for n in fig2], [f"({i}) {specs[n].label}" for i, n in enumerate(fig2, 1)],
        Path(img_dir) / "stability_fig2.png", suptitle="cf. paper Fig. 2",
        omega_n_rad_s=wn, critical_set_down_m=critical_set_down_m(base, "eigen")))
    fig3 = ["floquet_k_half", "floquet_a1_13500", "floquet_k_double"]
    maps3 = [grid(n) for n in fig3]
    out.append(plotting.plot_floquet_panels(
        maps3, [f"({i}) {specs[n].label}" for i, n in enumerate(fig3, 1)],
        Path(img_dir) / "stability_fig3.png", suptitle="cf. paper Fig. 3", omega_n_rad_s=wn))
    bpath = Path(maps_dir) / f"{sm.BUCKLING_MAP}.nc"
    if bpath.is_file():
        out.append(plotting.plot_buckling_map(sm.load_buckling_map(bpath),
                                              Path(img_dir) / "stability_buckling.png",
                                              k_reference_n_m=base.k_n_m))
    return out
