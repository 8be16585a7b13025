"""Options shared by the stability subcommands (modes, buckling, floquet, maps)."""
from __future__ import annotations

import argparse

from riser_monitor.physics.model.params import TENSION_MODELS


def add_tension_model_argument(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--tension-model", choices=TENSION_MODELS, default=None,
                        help="tension fluctuation model (default: inextensible, paper eq. 2)")


def positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"needs a positive integer, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"needs a positive integer, got {text!r}")
    return value


def finite_float(text: str) -> float:
    import math
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"needs a number, got {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"needs a finite number, got {text!r}")
    return value


def checked_tension_model(parser, params):
    """The tension model object, or a one-line error (exit 2) if it is not available."""
    from riser_monitor.physics.model.tension import tension_model_for
    try:
        return tension_model_for(params)
    except ValueError as exc:
        parser.error(str(exc))
