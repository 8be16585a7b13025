"""``analysis buckling``: critical static set-down (eqs. 18-19) by two independent methods."""
from __future__ import annotations

from riser_monitor.cli import common
from riser_monitor.cli._stability_common import add_tension_model_argument, checked_tension_model


def add_parser(subparsers):
    p = subparsers.add_parser("buckling", help="critical set-down for static buckling (eq. 18)")
    common.add_common_arguments(p)
    add_tension_model_argument(p)
    p.add_argument("--method", choices=("airy", "eigen", "both"), default="both",
                   help="airy (eq. 19, scaled Airy functions), eigen (sine-basis eigenproblem) "
                        "or both (default; the reported value is the Airy one)")
    p.set_defaults(func=run, _parser=p)
    return p


def run(parser, args) -> int:
    from riser_monitor.physics.linear.buckling import critical_kappa, critical_set_down_m

    params = common.params_from_args(parser, args, tension_model=args.tension_model)
    model = checked_tension_model(parser, params)
    methods = ("airy", "eigen") if args.method == "both" else (args.method,)
    if model.name != "inextensible" and "airy" in methods:
        if args.method == "airy":
            parser.error("--method airy needs the inextensible tension model; use --method eigen")
        methods = ("eigen",)
    try:
        values = {m: critical_set_down_m(params, method=m) for m in methods}
    except ValueError as exc:                  # e.g. a riser the Airy grid cannot resolve
        parser.error(str(exc))
    a = values[methods[0]]
    result = {
        "critical_set_down_m": a,
        "methods": values,
        "relative_difference": (abs(values["airy"] - values["eigen"]) / values["eigen"]
                                if len(values) == 2 else None),
        "bottom_tension_zero_set_down_m": params.bottom_tension_n / params.k_n_m,
        "compensator_stiffness_n_m": params.k_n_m,
        "tension_model": model.name,
        "fingerprint": params.fingerprint(),
    }
    text = (f"critical set-down a_crit = {a:.6f} m  "
            + "  ".join(f"[{m}: {v:.9f} m]" for m, v in values.items()))
    if model.name == "inextensible":      # these groups assume a depth-uniform tension drop k a
        result.update(critical_kappa(params, a))
        text += (f"\nkappa = k a L^2/EI = {result['kappa']:.6g}, psi(bottom) = "
                 f"{result['psi_bottom']:.4f}, compressed length {result['compressed_length_m']:.2f} m")
    common.emit(result, args.json, text)
    return 0
