"""``analysis modes``: natural frequencies and shapes of operator (7) with hinged ends (5)."""
from __future__ import annotations

import numpy as np

from riser_monitor.cli import common
from riser_monitor.cli._stability_common import (add_tension_model_argument, checked_tension_model,
                                                 positive_int)


MAX_MODES = 1000        # modes a run may ask for
MAX_BASIS = 8000        # sine-basis size (a dense 8000 x 8000 eigen-problem: ~0.5 GB, about a minute)


def add_parser(subparsers):
    p = subparsers.add_parser("modes", help="natural frequencies of the straight riser (eq. 7)")
    common.add_common_arguments(p)
    add_tension_model_argument(p)
    p.add_argument("--count", type=positive_int, default=10, help="number of modes (default 10)")
    p.add_argument("--basis-size", type=positive_int, default=None,
                   help="sine-basis size of the Rayleigh-Ritz solver (default 4*count+40, >= 80)")
    p.add_argument("--check", action="store_true",
                   help="also solve by finite differences (independent method) and report both")
    p.set_defaults(func=run, _parser=p)
    return p


def run(parser, args) -> int:
    from riser_monitor.physics.linear.modes import compute_modes, fd_frequencies

    params = common.params_from_args(parser, args, tension_model=args.tension_model)
    checked_tension_model(parser, params)
    if args.count > MAX_MODES or (args.basis_size or 0) > MAX_BASIS:
        # the dense eigen-solve holds basis^2 numbers: 1e5 asked for 80 GB
        parser.error(f"--count at most {MAX_MODES} and --basis-size at most {MAX_BASIS}")
    if args.basis_size is not None and args.basis_size < args.count:
        parser.error(f"--basis-size ({args.basis_size}) must be >= --count ({args.count})")
    modes = compute_modes(params, args.count, basis_size=args.basis_size)
    result = {
        "omega_rad_s": modes.omega_rad_s,
        "period_s": 2 * np.pi / modes.omega_rad_s,
        "dimensionless_omega": modes.dimensionless_frequencies,
        "method": "rayleigh-ritz sine basis",
        "basis_size": modes.basis_size,
        "normalization": "(1/L) int phi_n phi_m dz = delta_nm",
        "coupling_diagonal_per_m2": np.diag(modes.coupling),
        "bending_stiffness_n_m2": params.bending_stiffness_n_m2,
        "alpha": params.alpha,
        "fingerprint": params.fingerprint(),
    }
    if args.check:
        fd = fd_frequencies(params, args.count, segments=4000)
        result["omega_fd_rad_s"] = fd
        result["max_relative_difference"] = float(np.max(np.abs(fd / modes.omega_rad_s - 1)))
    text = "\n".join(f"mode {n:2d}: omega = {w:.6f} rad/s  (period {2 * np.pi / w:8.2f} s)"
                     for n, w in enumerate(modes.omega_rad_s, start=1))
    if args.check:
        text += (f"\nfinite differences (4000 segments): max relative difference "
                 f"{result['max_relative_difference']:.2e}")
    common.emit(result, args.json, text)
    return 0
