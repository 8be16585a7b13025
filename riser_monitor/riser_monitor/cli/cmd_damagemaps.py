"""``analysis damagemaps``: fatigue damage-rate maps over (Omega, a) and (H_s, T_p) (issue 15).

    analysis damagemaps                                              # both maps, shipped riser
    analysis damagemaps --only harmonic --segments 100 --n-omega 8 --n-amplitude 6
    analysis damagemaps --only sea --realizations 8 --horizon 3600
    analysis damagemaps --tension-model inextensible --sn-curve F1-cp --scf 1.3

Writes ``GridMap`` files (kind ``damage_rate`` / ``sea_damage_rate``, the riser fingerprint and
the fatigue settings inside) to the package's data/maps (or ``--out-dir``) and PNGs to
docs/img (``--img-dir``); progress on stderr.  See maps/damage_maps.py and docs/fatigue.md.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from riser_monitor.cli import common


def add_parser(subparsers):
    p = subparsers.add_parser("damagemaps", help="fatigue damage per hour over (Omega, a) and (Hs, Tp)")
    common.add_common_arguments(p)
    p.add_argument("--only", choices=("harmonic", "sea"), default=None, help="compute one of the two maps")
    p.add_argument("--tension-model", choices=("inextensible", "extensible"), default="extensible",
                   help="tension model (default extensible: the monitor's shipped riser)")
    p.add_argument("--segments", type=int, default=200, help="finite-difference segments S (default 200)")
    p.add_argument("--omega-range", type=float, nargs=2, default=(0.2, 2.2), metavar=("MIN", "MAX"),
                   help="harmonic: heave frequency range [rad/s] (default 0.2 2.2)")
    p.add_argument("--n-omega", type=int, default=9, help="frequency points (default 9)")
    p.add_argument("--amplitude-range", type=float, nargs=2, default=(0.5, 5.0), metavar=("MIN", "MAX"),
                   help="harmonic: heave amplitude range [m] (default 0.5 5)")
    p.add_argument("--n-amplitude", type=int, default=7, help="amplitude points (default 7)")
    p.add_argument("--settle", type=float, default=900.0, help="harmonic: run before counting [s] (default 900)")
    p.add_argument("--count", type=float, default=900.0, help="harmonic: counting span [s] (default 900)")
    p.add_argument("--hs-range", type=float, nargs=2, default=(1.0, 8.0), metavar=("MIN", "MAX"),
                   help="significant heave height range [m] (default 1 8)")
    p.add_argument("--n-hs", type=int, default=6, help="Hs points (default 6)")
    p.add_argument("--tp-range", type=float, nargs=2, default=(5.0, 20.0), metavar=("MIN", "MAX"),
                   help="peak period range [s] (default 5 20)")
    p.add_argument("--n-tp", type=int, default=5, help="Tp points (default 5)")
    p.add_argument("--realizations", type=int, default=3, help="random realizations R per cell (default 3)")
    p.add_argument("--horizon", type=float, default=1200.0, help="horizon per realization [s], more than the 300-s spin-up (default 1200)")
    p.add_argument("--seed", type=int, default=0, help="base seed (default 0)")
    p.add_argument("--sn-curve", default="D-cp", help="DNV-RP-C203 curve (default D-cp)")
    p.add_argument("--scf", type=float, default=1.0, help="stress concentration factor (default 1)")
    p.add_argument("--workers", type=int, default=2, help="worker processes (default 2)")
    p.add_argument("--out-dir", default=None, help="where the .nc maps go (default: the package's data/maps)")
    p.add_argument("--img-dir", default="docs/img", help="where the plots go (default docs/img)")
    p.add_argument("--no-plots", action="store_true", help="compute the maps, plot nothing")
    p.set_defaults(func=run, _parser=p)
    return p


def _axis(parser, name, lo_hi, n, minimum):
    lo, hi = lo_hi
    if n < 2 or not (minimum <= lo < hi):
        parser.error(f"--{name}: needs {minimum} <= MIN < MAX and at least 2 points")
    return np.round(np.linspace(lo, hi, n), 10)


def run(parser, args) -> int:
    from riser_monitor.maps import damage_maps as dm
    from riser_monitor.monitor.fatigue import FatigueConfig

    if args.segments < 4:
        parser.error(f"--segments must be >= 4, got {args.segments}")
    if args.workers < 1 or args.realizations < 2:
        parser.error("--workers must be >= 1 and --realizations >= 2")
    try:
        fatigue = FatigueConfig(sn_curve=args.sn_curve, scf=args.scf)
        config = dm.DamageMapConfig(segments=args.segments, settle_s=args.settle, count_s=args.count,
                                    fatigue=fatigue)
    except ValueError as exc:
        parser.error(str(exc))
    params = common.params_from_args(parser, args, tension_model=args.tension_model)
    out_dir = Path(args.out_dir) if args.out_dir else dm.MAP_DIR
    written, plots = {}, []
    harmonic, sea = args.only in (None, "harmonic"), args.only in (None, "sea")
    # every option is checked before any map is computed (the harmonic map takes ~10 min)
    if harmonic:
        om = _axis(parser, "omega-range", args.omega_range, args.n_omega, 1e-6)
        am = _axis(parser, "amplitude-range", args.amplitude_range, args.n_amplitude, 0.0)
    if sea:
        hs = _axis(parser, "hs-range", args.hs_range, args.n_hs, 1e-6)
        tp = _axis(parser, "tp-range", args.tp_range, args.n_tp, 1e-6)
        if args.horizon <= config.spin_up_s:
            parser.error(f"--horizon must exceed the spin-up of {config.spin_up_s:g} s")
    common.ensure_dir(parser, "--img-dir", None if args.no_plots else args.img_dir)
    common.ensure_dir(parser, "--out-dir", args.out_dir)
    if harmonic:
        grid = dm.harmonic_damage_map(params, om, am, config, workers=args.workers)
        path = grid.save(out_dir / dm.default_map_path("damage_rate", params, args.segments,
                                                       fatigue).name)
        written["harmonic"] = str(path)
        if not args.no_plots:
            plots.append(str(dm.plot_damage_map(grid, Path(args.img_dir) / f"fatigue_damage_rate_{params.tension_model}{dm.fatigue_tag(fatigue)}.png")))
    if sea:
        grid = dm.sea_damage_map(params, hs, tp, realizations=args.realizations, horizon_s=args.horizon,
                                 config=config, seed=args.seed, workers=args.workers)
        path = grid.save(out_dir / dm.default_map_path("sea_damage_rate", params, args.segments,
                                                       fatigue).name)
        written["sea"] = str(path)
        if not args.no_plots:
            plots.append(str(dm.plot_damage_map(grid, Path(args.img_dir) / f"fatigue_sea_damage_rate_{params.tension_model}{dm.fatigue_tag(fatigue)}.png")))
    common.emit({"maps": written, "plots": plots}, args.json,
                text="\n".join([f"map  {v}" for v in written.values()] + [f"plot {p}" for p in plots]))
    return 0
