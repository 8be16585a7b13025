"""Console entry points of the package's executables (``setup.py``).

Each imports its module only once a Ctrl-C can stop the import quietly: numpy, numba, scipy and
rclpy take about a second to import, and a Ctrl-C in that second printed a KeyboardInterrupt
traceback through them.  Now it exits with status 130 and one line, as the set-up and the
running nodes do.  After the import the module's ``main`` runs with the signal handling it
had (rclpy's own once ``rclpy.init`` runs).
"""
from __future__ import annotations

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


def monitor():
    return _main("riser_monitor.nodes.monitor")


def analysis():
    return _main("riser_monitor.cli.analysis")


def heave_estimator():
    return _main("riser_monitor.nodes.heave_estimator")


def stability():
    return _main("riser_monitor.nodes.stability")


def simulator():
    return _main("riser_monitor.nodes.simulator")


def alarm():
    return _main("riser_monitor.nodes.alarm")


def synthetic_heave():
    return _main("riser_monitor.nodes.synthetic_heave")


def record():
    return _main("riser_monitor.nodes.record")


def replay():
    return _main("riser_monitor.nodes.replay")


def dashboard():
    return _main("riser_monitor.nodes.dashboard")
