"""Project-wide pytest set-up.

* DDS stays on loopback and on a domain private to this test run: ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST
  and ROS_DOMAIN_ID are put into os.environ here, at collection time, before any test can call
  rclpy.init() or spawn a ROS subprocess (children inherit them).
* rclpy is NOT imported here: pure-physics tests run with ``PYTHONPATH=riser_monitor`` and no ROS
  environment at all.  The ROS fixtures import it lazily.

Fixtures
--------
ros           a :class:`rosutil.RosHarness`: private rclpy Context, a SingleThreadedExecutor the test
              owns, ``create_node()``, ``collect()``, ``spin_until()``; shut down after the test.
ros_context   the harness's rclpy Context.
ros_executor  the harness's executor.
ros_domain_id the private ROS_DOMAIN_ID of this test run.
fp_raise      floating-point overflow, division by zero and invalid operations raise
              (``np.errstate(over/divide/invalid='raise')``; underflow to zero is harmless):
              applied automatically to the physics tests (PHYSICS_TESTS), where a silent inf or
              NaN would hide a bug; code that means a NaN says so with its own np.errstate.
"""
from __future__ import annotations

import os
import sys

import pytest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import rosutil  # noqa: E402  (tests/ helper; imports no ROS module at import time)

_DOMAIN_ID = rosutil.configure_ros_environment()


def pytest_report_header(config):
    return (f"ROS test environment: ROS_DOMAIN_ID={_DOMAIN_ID}, "
            f"ROS_AUTOMATIC_DISCOVERY_RANGE={os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE']}")


#: test modules of the physics core (riser_monitor.physics): run under fp_raise
PHYSICS_TESTS = {"test_params", "test_modes", "test_buckling", "test_floquet", "test_fdm",
                 "test_equilibrium", "test_extensible", "test_regimes"}


@pytest.fixture
def fp_raise():
    import numpy as np
    with np.errstate(over="raise", divide="raise", invalid="raise"):
        yield


@pytest.fixture(autouse=True)
def _physics_fp_raise(request):
    if request.module.__name__.rsplit(".", 1)[-1] in PHYSICS_TESTS:
        request.getfixturevalue("fp_raise")
    yield


@pytest.fixture
def ros_domain_id() -> int:
    return _DOMAIN_ID


@pytest.fixture
def ros():
    with rosutil.ros_harness() as harness:
        yield harness


@pytest.fixture
def ros_context(ros):
    return ros.context


@pytest.fixture
def ros_executor(ros):
    return ros.executor


@pytest.fixture(autouse=True)
def _private_fatigue_state(tmp_path_factory, monkeypatch):
    """Every test gets its own $XDG_STATE_HOME, so the default fatigue store (issue 15) of a
    node or pipeline built by a test never touches the user's and never leaks between tests."""
    monkeypatch.setenv("XDG_STATE_HOME", str(tmp_path_factory.mktemp("state")))
