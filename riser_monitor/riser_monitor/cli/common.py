"""Shared pieces of the ``analysis`` command line: riser overrides, JSON output, errors."""
from __future__ import annotations

import argparse
import json
import math
import os
import sys
from pathlib import Path

import numpy as np

from riser_monitor.physics.model.params import ALIASES, RiserParams, params_with_overrides


def add_common_arguments(parser: argparse.ArgumentParser) -> None:
    """``--param NAME=VALUE`` (repeatable) and ``--json`` for every subcommand."""
    parser.add_argument(
        "--param", action="append", default=[], metavar="NAME=VALUE",
        help="override a riser parameter (field name or short name such as k, A1, f); repeatable")
    parser.add_argument("--json", action="store_true", help="print one JSON object on stdout")


def overrides_from_args(parser: argparse.ArgumentParser, args: argparse.Namespace) -> dict:
    """``{name: value}`` of the ``--param NAME=VALUE`` pairs (names checked, values later)."""
    overrides = {}
    for item in args.param:
        if "=" not in item:
            parser.error(f"--param needs NAME=VALUE, got {item!r}")
        name, value = item.split("=", 1)
        overrides[name.strip()] = value.strip()
    return overrides


def params_from_args(parser: argparse.ArgumentParser, args: argparse.Namespace,
                     **extra: float | str | None) -> RiserParams:
    """Build RiserParams from ``--param`` pairs plus subcommand options (None = not given).

    A bad value ends the program through ``parser.error`` (one line, exit code 2).
    """
    overrides = overrides_from_args(parser, args)
    given = {ALIASES.get(name, name) for name in overrides}
    for key, value in extra.items():
        if value is None:
            continue
        if key in given:
            parser.error(f"{key} is given both by its own option and by --param; give it once")
        overrides[key] = value
    try:
        return params_with_overrides(RiserParams(), overrides)
    except ValueError as exc:
        parser.error(str(exc))
    raise AssertionError("unreachable")


def _jsonable(value):
    if isinstance(value, dict):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_jsonable(v) for v in value]
    if isinstance(value, np.ndarray):
        return _jsonable(value.tolist())
    if isinstance(value, (np.bool_,)):
        return bool(value)
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, (float, np.floating)):
        value = float(value)
        return value if math.isfinite(value) else None
    return value


def emit(result: dict, as_json: bool, text: str | None = None) -> None:
    """Print ``result`` as JSON (non-finite numbers become null) or as readable text."""
    if as_json:
        json.dump(_jsonable(result), sys.stdout)
        sys.stdout.write("\n")
    else:
        if text is None:
            text = "\n".join(f"{k}: {v}" for k, v in _jsonable(result).items())
        print(text)


def ensure_dir(parser: argparse.ArgumentParser, option: str, path) -> None:
    """Create the output directory ``path`` of ``option`` now (None: not used), or stop with
    one line before any work if it cannot be made (read-only or system places)."""
    if path is None:
        return
    try:
        Path(path).mkdir(parents=True, exist_ok=True)
        if not os.access(path, os.W_OK):
            raise PermissionError(f"{str(path)!r} is not writable")
    except OSError as exc:
        parser.error(f"{option} {str(path)!r}: cannot write there ({exc})")
