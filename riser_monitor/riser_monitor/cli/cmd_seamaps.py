"""``analysis seamaps``: random-heave response maps over (H_s, T_p) by Monte Carlo, on Dask (issue 11).

    analysis seamaps --n-hs 6 --n-tp 5 --realizations 20 --horizon 1800            # LocalCluster
    analysis seamaps ... --scheduler none                                             # serial
    analysis seamaps ... --scheduler tcp://127.0.0.1:8786                             # a running cluster
    analysis seamaps --a1 6750 --a1 13500 --a1 27000 ...                              # a fleet, one run

Resumable: the output file is the store; run the same command again after a kill and only the
missing cells are computed.  Results are the same for every scheduler and number of workers.
"""
from __future__ import annotations

import math
import sys
import time
from pathlib import Path

import numpy as np

from riser_monitor.cli import common


def add_parser(subparsers):
    p = subparsers.add_parser("seamaps", help="random-heave response maps over (Hs, Tp) by Monte Carlo, on Dask")
    common.add_common_arguments(p)
    p.add_argument("--a1", type=float, action="append", default=None,
                   help="linear drag constant A1 (repeatable: one map per value, all in one run; default 13.5e3)")
    p.add_argument("--tension-model", choices=("inextensible", "extensible"), default=None,
                   help="tension model (default: the riser's, inextensible unless --param says otherwise)")
    p.add_argument("--hs-range", type=float, nargs=2, default=(0.5, 10.0), metavar=("MIN", "MAX"),
                   help="significant heave height range [m] (default 0.5 10)")
    p.add_argument("--n-hs", type=int, default=6, help="Hs points (default 6)")
    p.add_argument("--tp-range", type=float, nargs=2, default=(5.0, 25.0), metavar=("MIN", "MAX"),
                   help="peak period range [s] (default 5 25)")
    p.add_argument("--n-tp", type=int, default=5, help="Tp points (default 5)")
    p.add_argument("--gamma", type=float, default=3.3, help="JONSWAP peak enhancement (default 3.3)")
    p.add_argument("--realizations", type=int, default=20, help="realizations R per cell (default 20)")
    p.add_argument("--horizon", type=float, default=3600.0, help="horizon T per realization [s] (default 3600)")
    p.add_argument("--segments", type=int, default=400, help="finite-difference segments S (default 400)")
    p.add_argument("--seed", type=int, default=0, help="base seed (default 0)")
    p.add_argument("--initial-amplitude", type=float, default=None,
                   help="seed eta = w(L/2)/L of eq. (20) (default 1e-5: 2 cm)")
    p.add_argument("--scheduler", default="local",
                   help="'local' (LocalCluster, one worker per core; default), 'none' (serial) or a "
                        "scheduler address such as tcp://127.0.0.1:8786")
    p.add_argument("--workers", type=int, default=None, help="LocalCluster workers (default: the cores)")
    p.add_argument("--connect-timeout", type=float, default=5.0,
                   help="seconds to wait for a --scheduler address (default 5)")
    p.add_argument("--out", action="append", default=None,
                   help="output .nc (one per --a1; default data/maps/seamap_A1_<A1>_<model>_S<S>_<fingerprint>.nc)")
    p.add_argument("--overwrite", action="store_true", help="start afresh even if the output holds another map")
    p.add_argument("--img-dir", default=None, help="also plot the maps into this folder")
    p.set_defaults(func=run, _parser=p)
    return p


def _grid(lo, hi, n):
    return tuple(float(x) for x in np.round(np.linspace(lo, hi, n), 10))


def connect(scheduler: str, workers: int | None, timeout_s: float = 5.0):
    """(client, cluster) for ``scheduler``; (None, None) for 'none'. Raises ConnectionError (one line)."""
    if scheduler == "none":
        return None, None
    try:
        from distributed import Client, LocalCluster
    except ImportError as exc:  # pragma: no cover - pinned in requirements.txt
        raise ConnectionError(f"dask.distributed is not installed ({exc}); ./riser setup installs it") from None
    if scheduler == "local":
        from riser_monitor.maps.sea_maps import cpu_count
        n = workers or cpu_count()
        cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None,
                               host="127.0.0.1")
        return Client(cluster), cluster
    if not scheduler.startswith(("tcp://", "tls://", "inproc://", "ws://", "wss://")):
        raise ConnectionError(f"--scheduler must be 'local', 'none' or an address such as tcp://HOST:8786, "
                              f"got {scheduler!r}")
    try:
        return Client(scheduler, timeout=f"{timeout_s}s"), None
    except (OSError, TimeoutError) as exc:
        reason = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise ConnectionError(f"cannot reach the Dask scheduler at {scheduler}: {reason}") from None


def run(parser, args) -> int:
    from riser_monitor.maps import sea_maps as sm
    from riser_monitor.physics.nonlinear.ensemble import DEFAULT_ENSEMBLE_INITIAL_AMPLITUDE

    for name in ("n_hs", "n_tp"):
        if getattr(args, name) < 2:
            parser.error(f"--{name.replace('_', '-')} must be >= 2")
    if not (0 < args.hs_range[0] < args.hs_range[1]) or not (0 < args.tp_range[0] < args.tp_range[1]):
        parser.error("--hs-range and --tp-range need 0 < MIN < MAX")
    if args.realizations < 1 or args.horizon <= 0 or args.segments < 4 or args.seed < 0:
        parser.error("--realizations >= 1, --horizon > 0, --segments >= 4 and --seed >= 0 are needed")
    if args.workers is not None and args.workers < 1:
        parser.error("--workers must be >= 1")
    if not 0 < args.connect_timeout < math.inf:
        parser.error(f"--connect-timeout must be > 0 s and finite, got {args.connect_timeout}")
    a1s = args.a1 or [None]
    if args.out and len(args.out) != len(a1s):
        parser.error(f"give one --out per map ({len(a1s)} maps, {len(args.out)} --out)")
    configs = []
    for a1 in a1s:
        params = common.params_from_args(parser, args, a1=a1, tension_model=args.tension_model)
        try:
            configs.append(sm.SeaMapConfig(
                params=params, hs_m=_grid(*args.hs_range, args.n_hs), tp_s=_grid(*args.tp_range, args.n_tp),
                gamma=args.gamma, realizations=args.realizations, horizon_s=args.horizon,
                segments=args.segments, seed=args.seed,
                initial_amplitude=(DEFAULT_ENSEMBLE_INITIAL_AMPLITUDE if args.initial_amplitude is None
                                   else args.initial_amplitude)))
        except ValueError as exc:
            parser.error(str(exc))
    paths = [Path(p) for p in args.out] if args.out else [sm.default_map_path(c) for c in configs]
    for given, path in zip(args.out or [None] * len(paths), paths):   # before the first cell
        if path.is_dir() or (given is not None and given.endswith(("/", "\\"))):
            parser.error(f"--out {str(given or path)!r} is a directory; name the map's .nc file "
                         "(e.g. DIR/seamap.nc)")
        common.ensure_dir(parser, "--out", path.parent)
    try:
        client, cluster = connect(args.scheduler, args.workers, args.connect_timeout)
    except ConnectionError as exc:
        print(f"analysis seamaps: {exc}", file=sys.stderr)
        return 2
    t = time.perf_counter()
    try:
        maps, report = sm.generate_sea_maps(configs, paths, client, overwrite=args.overwrite)
    except ValueError as exc:
        print(f"analysis seamaps: {exc}", file=sys.stderr)
        return 2
    finally:
        if client is not None:
            client.close()
        if cluster is not None:
            cluster.close()
    images = []
    if args.img_dir:
        from riser_monitor.maps.sea_plots import plot_sea_map
        for m in maps:
            images += plot_sea_map(m, Path(args.img_dir))
    out = {"maps": [str(p) for p in paths], "scheduler": args.scheduler, "wall_s": time.perf_counter() - t,
           "cells_computed": report.cells_computed, "cells_resumed": report.cells_resumed,
           "realizations_run": report.realizations_run, "compute_s": report.compute_s, "images": images}
    common.emit(out, args.json)
    return 0
