"""``monitor``: the whole suite in one process, one executor.

Nodes: heave_estimator, stability, simulator, alarm, this ``monitor`` node (status line), and,
with ``synthetic:=true`` (the coded default and the shipped config/monitor.yaml's, so that the
README's run command shows something real with no sensor attached), synthetic_heave; with
``record:=true`` also the MCAP recorder (issue 6).

Parameters (issue 14): no file is loaded implicitly.  Without ``--params-file`` every node runs
on its coded defaults (inextensible tension model, fatigue store in memory); ``./riser run`` and
the launch files pass the shipped config/monitor.yaml (extensible riser, durable fatigue store).
rcl applies ``--params-file`` and ``-p name:=value`` in the order given: several files are
MERGED (a later file's value wins for the names it holds, the rest keep the earlier file's), and
a ``-p`` after a file beats it (the shipped file has only a ``/**`` section; rclpy lets a per-node
section of a file beat ``/**`` values, ``-p`` ones included).

    ros2 launch riser_monitor monitor.launch.py                        # shipped YAML, synthetic heave
    ros2 run riser_monitor monitor --ros-args --params-file \
        $(ros2 pkg prefix riser_monitor)/share/riser_monitor/config/monitor.yaml
    ros2 run riser_monitor monitor --ros-args -p synthetic:=false      # coded defaults, real sensor
    ros2 run riser_monitor monitor --ros-args -r __ns:=/riser_a        # another riser

Status line (logged when level or regime changes, and every ``status_period_s``)::

    [WARN] parametric_resonance | a 3.00 m, Omega 1.600 rad/s | max stress 12 MPa (0.03 sigma_y)
"""
from __future__ import annotations

import dataclasses
import json
import math
import sys

from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import String

from .. import conversions
from ..bag import config as bag_config
from ..monitor.config import MonitorConfig, effective_configuration
from ..physics.model.regime import AlarmLevel
from . import _common as c
from .alarm import AlarmNode
from .heave_estimator import HeaveEstimatorNode
from .simulator import SimulatorNode
from .stability import StabilityNode
from .synthetic_heave import SyntheticHeaveNode


#: admissible status_period_s [s]
STATUS_PERIOD_RANGE_S = (0.1, 3600.0)


class MonitorNode(Node):
    """The status line: subscribes riser/alarm and riser/state, logs a concise summary."""

    @c.destroyed_on_failure
    def __init__(self, **kwargs):
        super().__init__(kwargs.pop("node_name", "monitor"), **kwargs)
        self.synthetic = c.declare(self, "synthetic", True,
                                   "also run the synthetic heave publisher", read_only=True)
        self.record = c.declare(self, "record", False, "also run the MCAP recorder",
                                read_only=True)
        self.dashboard = c.declare(self, "dashboard", False, "also run the operator's page "
                                   "(dashboard node, dashboard.* parameters)", read_only=True)
        self.monitor_config = c.declare_monitor_config(self, "monitor")
        self.simulate = self.monitor_config.simulate
        self.executor_kind = c.declare(self, "executor", "single", "executor of the process",
                                       read_only=True, choices=("single", "multi"))
        self.status_period_s = c.declare(self, "status_period_s", 10.0,
                                         "status line at least this often [s]; tunable",
                                         float_range=STATUS_PERIOD_RANGE_S)
        self.alarm = None
        self.state = None
        self.last_line = ""
        self._last_key = None
        self._last_log_s = -math.inf
        self.lines: list = []              # logged status lines (tests, bench)
        self.create_subscription(conversions.RegimeAlarmMsg, c.ALARM_TOPIC, self._on_alarm,
                                 c.reliable_qos())
        self.create_subscription(conversions.RiserStateMsg, c.STATE_TOPIC, self._on_state,
                                 c.reliable_qos())
        self.create_timer(1.0, self._on_timer)
        self.configuration: dict | None = None
        c.tuning(self, {"status_period_s": c.period_handler(
            "status_period_s", *STATUS_PERIOD_RANGE_S,
            lambda v: setattr(self, "status_period_s", v))})
        self.config_pub = self.create_publisher(
            String, bag_config.CONFIG_TOPIC,
            QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                       durability=DurabilityPolicy.TRANSIENT_LOCAL))

    def publish_configuration(self, nodes) -> dict:
        """The suite's effective configuration on riser/config (latched; recorded in bags)."""
        self.configuration = suite_configuration(nodes)
        self.config_pub.publish(String(data=json.dumps(self.configuration, sort_keys=True)))
        return self.configuration

    def _on_state(self, msg) -> None:
        self.state = msg

    def _on_alarm(self, msg) -> None:
        self.alarm = msg
        key = (msg.level, msg.regime)
        if key != self._last_key:
            self._last_key = key
            self._log()

    def _on_timer(self) -> None:
        now = self.get_clock().now().nanoseconds * 1e-9
        if now - self._last_log_s >= self.status_period_s:
            self._log()

    def status_line(self) -> str:
        a = self.alarm
        if a is None:
            return "[STALE] waiting for heave on " + self.resolve_topic_name(c.HEAVE_TOPIC)
        try:
            level = AlarmLevel(a.level).name
        except ValueError:
            level = str(a.level)
        if level == "STALE":
            return f"[STALE] {a.reason}"
        stress = a.max_bending_stress_pa
        sim = ""
        if self.state is not None:
            sim = f" | sim {self.state.max_deflection_m:.2f} m"
        stress_txt = (f"{stress / 1e6:.1f} MPa ({a.stress_utilization:.2f} sigma_y)"
                      if math.isfinite(stress) else "n/a")
        return (f"[{level}] {a.regime_label} | a {a.amplitude_m:.2f} m, Omega "
                f"{a.frequency_rad_s:.3f} rad/s | max stress {stress_txt}{sim} | {a.reason}")

    def _log(self) -> None:
        line = self.status_line()
        self._last_log_s = self.get_clock().now().nanoseconds * 1e-9
        self.last_line = line
        self.lines.append(line)
        del self.lines[:-100]
        level = self.alarm.level if self.alarm is not None else AlarmLevel.STALE
        log = self.get_logger()
        # one call site per severity (rclpy refuses a severity change at one call site)
        if level in (AlarmLevel.WARN, AlarmLevel.STALE):
            log.warning(line)
        elif level in (AlarmLevel.ALARM, AlarmLevel.CRITICAL):
            log.error(line)
        else:
            log.info(line)


#: the node class that owns each MonitorConfig field's "node" name
_OWNER_CLASS = {"heave_estimator": "HeaveEstimatorNode", "stability": "StabilityNode",
                "simulator": "SimulatorNode", "alarm": "AlarmNode", "monitor": "MonitorNode"}


def suite_configuration(nodes) -> dict:
    """The MonitorConfig the suite's nodes run with (each field from the node that owns it),
    with the riser and the maps: what ``replay --offline`` needs to judge as live."""
    by_kind = {type(n).__name__: n for n in nodes}
    changes = {}
    for f in dataclasses.fields(MonitorConfig):
        node = by_kind.get(_OWNER_CLASS.get(f.metadata.get("node", ""), ""))
        if node is not None:
            changes[f.name] = getattr(node.monitor_config, f.name)
    config = dataclasses.replace(MonitorConfig(), **changes)
    stab = by_kind["StabilityNode"]
    return effective_configuration(stab.params, config, maps=stab.stage.maps_used())


def build_suite(*, synthetic: bool | None = None, record: bool | None = None,
                overrides: dict | None = None, **node_kwargs) -> list:
    """All nodes of one riser. ``node_kwargs`` (context=, namespace=, ...) go to every node;
    ``overrides`` maps a node name to its ``parameter_overrides`` list."""
    overrides = overrides or {}

    def kw(name, **extra):
        d = dict(node_kwargs, **extra)
        if name in overrides:
            d["parameter_overrides"] = list(overrides[name])
        return d

    def managed(name):       # the suite's lifecycle nodes are always configured and activated
        return kw(name, autostart=True)

    monitor = MonitorNode(**kw("monitor"))
    nodes = [monitor]
    try:
        use_synth = monitor.synthetic if synthetic is None else synthetic
        use_record = monitor.record if record is None else record
        if use_synth:
            nodes.append(SyntheticHeaveNode(**kw("synthetic_heave")))
        nodes.append(HeaveEstimatorNode(**managed("heave_estimator")))
        nodes.append(StabilityNode(**managed("stability")))
        if monitor.simulate:
            nodes.append(SimulatorNode(**managed("simulator")))
        nodes.append(AlarmNode(**managed("alarm")))
        if use_record:
            from .record import RecorderNode
            nodes.append(RecorderNode(**kw("record")))
        if monitor.dashboard:
            from .dashboard import DashboardNode
            nodes.append(DashboardNode(**kw("dashboard")))
        monitor.publish_configuration(nodes)
    except Exception:
        for n in reversed(nodes):
            n.destroy_node()
        raise
    return nodes


def _announce(nodes, multi: bool) -> None:
    nodes[0].get_logger().info(
        f"monitor: {len(nodes)} nodes in one {'multi' if multi else 'single'}-threaded "
        f"executor, namespace {nodes[0].get_namespace()}")


def main(args=None) -> int:
    return c.run_nodes(build_suite, args, multithreaded=lambda nodes: nodes[0].executor_kind == "multi",
                       on_start=_announce, refusal="monitor refused to start")


if __name__ == "__main__":
    sys.exit(main())
