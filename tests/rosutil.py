"""Launch-free ROS 2 test helpers: a private rclpy Context, an executor the test owns, spin_until().

Nothing here imports rclpy at module level, so a physics-only test run (``PYTHONPATH=riser_monitor``,
no ROS environment) can import this module and the conftest that uses it.

Typical use in a test (the ``ros`` fixture of ``tests/conftest.py`` builds the harness)::

    def test_heave_arrives(ros):
        from riser_msgs.msg import HeaveEstimate
        node = ros.create_node("probe")
        received = ros.collect(node, HeaveEstimate, "heave/estimate")
        pub = node.create_publisher(HeaveEstimate, "heave/estimate", 10)
        assert ros.spin_until(lambda: pub.get_subscription_count() >= 1, timeout_s=5.0)
        pub.publish(HeaveEstimate(amplitude_m=2.0))
        assert ros.spin_until(lambda: received, timeout_s=5.0)

DDS stays on loopback: :func:`configure_ros_environment` sets ``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST``
and a ``ROS_DOMAIN_ID`` that no other test run on this machine holds at the same time
(:func:`claim_private_domain_id`, an advisory file lock per domain id).
"""
from __future__ import annotations

import contextlib
import fcntl
import gc
import os
import tempfile
import time
from typing import Any, Callable, Iterator

#: Domain ids a test run may claim.  0 is the ROS default (left to users); ids up to 101 keep
#: Fast DDS's ports below Linux's ephemeral range (ROS 2 docs, "The ROS_DOMAIN_ID").
DOMAIN_ID_RANGE = range(1, 102)

_claimed: dict[str, Any] = {}  # keeps the lock file open (and so the lock held) for the process lifetime


def claim_private_domain_id(start_hint: int | None = None) -> int:
    """Return a ROS domain id that no other process on this machine has claimed through this function.

    Each id is an advisory lock on ``<tmp>/riser-ros-domain-<id>.lock`` held until this process ends,
    so parallel test runs (several checkouts, several developers) never share a DDS domain.
    Calling it again in the same process returns the same id.
    """
    if "id" in _claimed:
        return _claimed["id"]
    ids = list(DOMAIN_ID_RANGE)
    offset = (os.getpid() if start_hint is None else start_hint) % len(ids)
    lock_dir = tempfile.gettempdir()
    for domain_id in ids[offset:] + ids[:offset]:
        path = os.path.join(lock_dir, f"riser-ros-domain-{domain_id}.lock")
        fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o666)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            os.close(fd)
            continue
        os.ftruncate(fd, 0)
        os.write(fd, f"{os.getpid()}\n".encode())
        _claimed.update(id=domain_id, fd=fd)
        return domain_id
    raise RuntimeError(f"all ROS domain ids {DOMAIN_ID_RANGE.start}..{DOMAIN_ID_RANGE.stop - 1} "
                       f"are claimed by other test runs (lock files in {lock_dir})")


def configure_ros_environment() -> int:
    """Keep DDS on loopback and on a test-private domain; returns the domain id.

    Must run before any rclpy.init() in this process (the variables are read at init) and before any
    ROS subprocess is spawned (they inherit os.environ).  ``RISER_TEST_DOMAIN_ID`` forces an id.
    """
    os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    os.environ.pop("ROS_STATIC_PEERS", None)
    forced = os.environ.get("RISER_TEST_DOMAIN_ID")
    domain_id = int(forced) if forced else claim_private_domain_id()
    os.environ["ROS_DOMAIN_ID"] = str(domain_id)
    return domain_id


def spin_until(executor, predicate: Callable[[], Any], timeout_s: float, *, step_s: float = 0.05) -> bool:
    """Spin ``executor`` until ``predicate()`` is truthy or ``timeout_s`` seconds have passed.

    No sleeps: each ``spin_once`` blocks in the middleware wait set for at most ``step_s`` and returns
    as soon as any callback ran, so the predicate is rechecked right after every callback.
    Returns True when the predicate became true, False on timeout (assert on it in the test).
    """
    if timeout_s < 0:
        raise ValueError(f"timeout_s must be >= 0, got {timeout_s}")
    deadline = time.monotonic() + timeout_s
    while True:
        if predicate():
            return True
        remaining = deadline - time.monotonic()
        if remaining <= 0:
            return bool(predicate())
        executor.spin_once(timeout_sec=min(step_s, remaining))


class RosHarness:
    """A private rclpy Context with a SingleThreadedExecutor and the nodes a test created.

    Use :func:`ros_harness` (context manager) or the ``ros`` pytest fixture; both shut everything
    down at the end, even when the test failed.
    """

    def __init__(self, context, executor, domain_id: int) -> None:
        self.context = context
        self.executor = executor
        self.domain_id = domain_id
        self._nodes: list = []

    def create_node(self, name: str, **kwargs):
        """A node on this harness's context, already added to its executor."""
        from rclpy.node import Node

        node = Node(name, context=self.context, **kwargs)
        self.adopt(node)
        return node

    def adopt(self, node):
        """Add a node the test built itself (e.g. a project node class given ``context=``)."""
        self.executor.add_node(node)
        self._nodes.append(node)
        return node

    def spin_until(self, predicate: Callable[[], Any], timeout_s: float, *, step_s: float = 0.05) -> bool:
        return spin_until(self.executor, predicate, timeout_s, step_s=step_s)

    def spin_for(self, duration_s: float) -> None:
        """Process callbacks for ``duration_s`` (for tests that must show that nothing arrives)."""
        spin_until(self.executor, lambda: False, duration_s)

    @staticmethod
    def collect(node, msg_type, topic: str, qos=10) -> list:
        """Subscribe ``node`` to ``topic`` and return the list the received messages are appended to."""
        received: list = []
        node.create_subscription(msg_type, topic, received.append, qos)
        return received

    def wait_for_subscribers(self, publisher, count: int = 1, timeout_s: float = 5.0) -> bool:
        """Spin until ``publisher`` has matched ``count`` subscriptions (DDS discovery done)."""
        return self.spin_until(lambda: publisher.get_subscription_count() >= count, timeout_s)

    def close(self) -> None:
        for node in reversed(self._nodes):
            with contextlib.suppress(Exception):
                self.executor.remove_node(node)
            with contextlib.suppress(Exception):
                node.destroy_node()
        self._nodes.clear()
        with contextlib.suppress(Exception):
            self.executor.shutdown(timeout_sec=1.0)
        # anything of this test's that only the garbage collector frees (a node object in a
        # reference cycle that the test made but did not adopt) goes now, while its context is
        # still valid, not at a random moment of a later test
        gc.collect()


@contextlib.contextmanager
def ros_harness() -> Iterator[RosHarness]:
    """Init a private Context (loopback, private domain), yield a :class:`RosHarness`, then shut it down."""
    domain_id = configure_ros_environment()
    try:
        import rclpy
        from rclpy.context import Context
        from rclpy.executors import SingleThreadedExecutor
        from rclpy.signals import SignalHandlerOptions
    except ImportError as exc:  # pragma: no cover - message for a missing ROS environment
        raise ImportError(
            f"ROS 2 test needs rclpy ({exc}); run ./riser test, or source .venv/bin/activate and "
            "ros2_ws/install/setup.bash first"
        ) from exc

    context = Context()
    # No signal handlers: Ctrl-C stays with pytest, and several contexts may live in one process.
    rclpy.init(context=context, domain_id=domain_id,
               signal_handler_options=SignalHandlerOptions.NO)
    executor = SingleThreadedExecutor(context=context)
    harness = RosHarness(context, executor, domain_id)
    try:
        yield harness
    finally:
        harness.close()
        with contextlib.suppress(Exception):
            rclpy.shutdown(context=context)


def require_ros(*modules: str):
    """Import ROS modules for a ROS test module; skip it when ROS is absent, unless required.

    ``./riser test`` exports ``RISER_REQUIRE_ROS=1``: there a missing rclpy or riser_msgs is a
    broken environment and must fail the run, not skip half of it.  Returns the last module.
    """
    import importlib

    import pytest

    module = None
    for name in modules:
        try:
            module = importlib.import_module(name)
        except ImportError as exc:
            if os.environ.get("RISER_REQUIRE_ROS") == "1":
                raise ImportError(f"{name} is required by ./riser test but cannot be imported: {exc}") from exc
            pytest.skip(f"{name} not importable (ROS not sourced): {exc}", allow_module_level=True)
    return module


def statuses(diagnostic_arrays, task: str) -> list:
    """The DiagnosticStatus entries of the task ``task`` (``"<node>: <task>"``, any namespace)
    in a list of received DiagnosticArray messages, oldest first."""
    return [s for arr in diagnostic_arrays for s in arr.status if s.name.endswith(f": {task}")]
