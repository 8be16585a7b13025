"""Console entry points of the package's executables (``setup.py``).

Each imports its module only once a Ctrl-C can stop the import quietly: numpy, numba, scipy and
rclpy take about a second to import, and a Ctrl-C in that second printed a KeyboardInterrupt
traceback through them.  Now it exits with status 130 and one line, as the set-up and the
running nodes do.  After the import the module's ``main`` runs with the signal handling it
had (rclpy's own once ``rclpy.init`` runs).
"""
from __future__ import annotations

import functools
import importlib
import signal
import sys


class _Interrupted(BaseException):
    pass


def _interrupted(signum, frame):
    raise _Interrupted


def _main(module: str, name: str = "main"):
    """Import ``module`` (a Ctrl-C meanwhile: exit 130 quietly), then return its ``main()``."""
    quiet = signal.getsignal(signal.SIGINT) is signal.default_int_handler
    if quiet:
        signal.signal(signal.SIGINT, _interrupted)
    try:
        target = getattr(importlib.import_module(module), name)
    except _Interrupted:
        print(f"{sys.argv[0].rsplit('/', 1)[-1]}: interrupted while starting", file=sys.stderr)
        raise SystemExit(130) from None
    finally:
        if quiet:
            signal.signal(signal.SIGINT, signal.default_int_handler)
    return target()


#: executable -> the module whose ``main`` it runs (``setup.py`` names ``riser_monitor.entry:<executable>``)
EXECUTABLES = {
    "monitor": "riser_monitor.nodes.monitor",
    "analysis": "riser_monitor.cli.analysis",
    "heave_estimator": "riser_monitor.nodes.heave_estimator",
    "stability": "riser_monitor.nodes.stability",
    "simulator": "riser_monitor.nodes.simulator",
    "alarm": "riser_monitor.nodes.alarm",
    "synthetic_heave": "riser_monitor.nodes.synthetic_heave",
    "record": "riser_monitor.nodes.record",
    "replay": "riser_monitor.nodes.replay",
    "dashboard": "riser_monitor.nodes.dashboard",
}
globals().update({name: functools.partial(_main, module) for name, module in EXECUTABLES.items()})
