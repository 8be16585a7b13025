"""``analysis floquet``: largest Floquet multiplier of eq. (9) for one heave (Omega, a)."""
from __future__ import annotations

import numpy as np

from riser_monitor.cli import common
from riser_monitor.cli._stability_common import (add_tension_model_argument, checked_tension_model,
                                                 finite_float, positive_int)


def add_parser(subparsers):
    p = subparsers.add_parser("floquet", help="Floquet stability of the straight riser (eqs. 9-16)")
    common.add_common_arguments(p)
    add_tension_model_argument(p)
    p.add_argument("--omega", type=finite_float, required=True, help="heave frequency Omega [rad/s], 0.01-50")
    p.add_argument("--amplitude", type=finite_float, required=True, help="heave amplitude a [m]")
    p.add_argument("--a1", type=finite_float, default=None, help="linear drag constant A1 [-]")
    p.add_argument("--modes", type=positive_int, default=None,
                   help="number of Galerkin modes N (default: the converged choice)")
    p.add_argument("--method", choices=("fast", "reference"), default="fast",
                   help="fast (half-period RK8, the default) or reference (solve_ivp DOP853 of eq. 9)")
    p.set_defaults(func=run, _parser=p)
    return p


def run(parser, args) -> int:
    from riser_monitor.physics.linear import buckling, floquet

    if not 0.01 <= args.omega <= 50.0:
        # the integration costs steps in proportion to 1/Omega; below 0.01 rad/s it would run for
        # minutes and the heave is quasi-static anyway (see `analysis buckling`)
        parser.error(f"--omega must lie in [0.01, 50] rad/s, got {args.omega}")
    if args.amplitude < 0:
        parser.error(f"--amplitude must be >= 0, got {args.amplitude}")
    params = common.params_from_args(parser, args, a1=args.a1, tension_model=args.tension_model)
    checked_tension_model(parser, params)
    res = floquet.max_multiplier(params, args.omega, args.amplitude, n_modes=args.modes,
                                 method=args.method)
    order = np.argsort(-np.abs(res.multipliers))
    a_crit = buckling.critical_set_down_m(params)
    beyond = bool(args.amplitude >= a_crit)
    result = {
        "max_multiplier": res.max_multiplier,
        "stable": res.stable,
        "tension_model": res.tension_model,
        "n_modes": res.n_modes,
        "omega_rad_s": res.omega_rad_s,
        "amplitude_m": res.amplitude_m,
        "a1": params.a1,
        "compensator_stiffness_n_m": params.k_n_m,
        "damping_factor": res.damping_factor,
        "multipliers_abs": np.abs(res.multipliers[order]),
        "method": res.method,
        "stability_tolerance": floquet.STABILITY_TOLERANCE,
        "critical_set_down_m": a_crit,
        # beyond the static critical set-down the riser buckles locally at every trough; N modes
        # cannot resolve that short-waved bottom segment, so the modal verdict is then only a
        # lower bound on the instability (docs/physics-stability.md)
        "beyond_critical_set_down": beyond,
        "modal_verdict_reliable": not beyond,
        "fingerprint": params.fingerprint(),
    }
    text = (f"max |mu| = {res.max_multiplier:.9f} -> {'stable' if res.stable else 'UNSTABLE'} "
            f"(N = {res.n_modes}, {res.tension_model}, Omega = {res.omega_rad_s} rad/s, "
            f"a = {res.amplitude_m} m)")
    if beyond:
        text += (f"\nwarning: a >= critical set-down {a_crit:.3f} m: local buckling at every trough; "
                 f"the {res.n_modes}-mode verdict is only a lower bound on the instability")
    common.emit(result, args.json, text)
    return 0
