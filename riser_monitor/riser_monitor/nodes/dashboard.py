"""``dashboard``: the operator's page over HTTP (issue 16, docs/dashboard.md).

Subscribes, for each riser shown (``dashboard.risers``: namespaces, default this node's own),
``riser/alarm``, ``riser/alarm_state``, ``riser/stability``, ``riser/state``, ``riser/fatigue``,
``heave/estimate``, ``heave/sea_state``, ``heave/screened`` and ``riser/config``, converts each
message to the monitor's record and hands it to ``dashboard.model.Dashboard``; the
``dashboard.server.DashboardServer`` thread serves the page and its server-sent events.  The
page's Acknowledge / Shelve buttons call the alarm node's ``riser/acknowledge_alarm`` service.

    ros2 run riser_monitor dashboard                                   # http://127.0.0.1:8765/
    ros2 run riser_monitor monitor --ros-args -p dashboard:=true        # inside the monitor
    ros2 run riser_monitor dashboard --ros-args -p dashboard.risers:=/riser_a,/riser_b

Bound to 127.0.0.1 by default; with ``dashboard.host`` beyond loopback every request needs the
token (``dashboard.token``, or one generated and logged at start-up).
"""
from __future__ import annotations

import json
import math
import secrets
import sys
import threading

from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from riser_msgs.srv import AcknowledgeAlarm
from std_msgs.msg import String

from .. import conversions
from ..bag import config as bag_config
from ..dashboard.chart import riser_charts
from ..dashboard.config import DashboardConfig
from ..dashboard.model import Dashboard
from ..dashboard.server import DashboardServer
from ..monitor.alarm_states import AlarmAction
from ..monitor.config import configuration_from_record
from . import _common as c
from ._alarm_handling import ACKNOWLEDGE_SERVICE, ALARM_STATE_TOPIC

SERVICE_TIMEOUT_S = 10.0


class DashboardNode(Node):
    @c.destroyed_on_failure
    def __init__(self, **kwargs):
        super().__init__(kwargs.pop("node_name", "dashboard"), **kwargs)
        values = c.declare_fields(self, DashboardConfig, "dashboard.", node_name="dashboard")
        try:
            self.config = DashboardConfig(**values)
        except ValueError as exc:
            raise ValueError(f"dashboard parameter: {exc}") from None
        self.params = c.declare_riser(self)      # the chart's riser until riser/config says
        names = self.config.riser_namespaces(self.get_namespace().rstrip("/"))
        self.dashboard = Dashboard(names, self.config)
        self._riser_params = {n: self.params for n in names}
        self._charts: dict = {}
        self._charts_lock = threading.Lock()
        self.ack_clients = {}
        for ns in names:
            self._subscribe(ns)
        token = self.config.token
        from ..dashboard.server import is_loopback
        if not is_loopback(self.config.host) and not token:
            token = secrets.token_urlsafe(18)
        try:
            self.server = DashboardServer(self.dashboard, self.config.host, self.config.port,
                                          token=token, act=self.act, chart=self.charts,
                                          push_period_s=self.config.push_period_s).start()
        except OSError as exc:
            raise ValueError(f"dashboard.host/port {self.config.host}:{self.config.port}: {exc}"
                             ) from None
        # the charts (map files, a_cr) are built now, not on the first page request
        threading.Thread(target=lambda: [self.charts(n) for n in names], name="dashboard-charts",
                         daemon=True).start()
        where = self.server.url + (f"?token={token}" if self.server.token_required else "")
        self.get_logger().info(f"dashboard on {where} (risers: {', '.join(n or '/' for n in names)})")

    # ---- ROS inputs -------------------------------------------------------------------
    def _subscribe(self, ns: str) -> None:
        q = c.reliable_qos()
        feed = self.dashboard.feed

        def sub(msg_type, topic, convert, method, qos=q):
            self.create_subscription(msg_type, f"{ns}/{topic}",
                                     lambda m: feed(ns, method, convert(m)), qos)

        # riser/alarm, riser/stability and riser/alarm_state are latched: the page has the
        # current verdict as soon as it subscribes
        sub(conversions.RegimeAlarmMsg, c.ALARM_TOPIC, conversions.msg_to_alarm, "on_alarm",
            c.latched_qos())
        sub(conversions.AlarmStateMsg, ALARM_STATE_TOPIC, conversions.msg_to_alarm_state,
            "on_alarm_state", c.latched_qos())
        sub(conversions.StabilityAssessmentMsg, c.STABILITY_TOPIC, conversions.msg_to_stability,
            "on_stability", c.latched_qos())
        sub(conversions.RiserStateMsg, c.STATE_TOPIC, conversions.msg_to_state, "on_state")
        sub(conversions.FatigueMsg, c.FATIGUE_TOPIC, conversions.msg_to_fatigue, "on_fatigue")
        sub(conversions.HeaveEstimateMsg, c.ESTIMATE_TOPIC, conversions.msg_to_heave_estimate,
            "on_estimate")
        sub(conversions.SeaStateMsg, c.SEA_STATE_TOPIC, conversions.msg_to_sea_state,
            "on_sea_state")
        self.create_subscription(conversions.HeaveSampleMsg, f"{ns}/{c.SCREENED_TOPIC}",
                                 lambda m: feed(ns, "on_heave", *conversions.msg_to_heave_sample(m)[:2]),
                                 c.reliable_qos(100))
        self.create_subscription(
            String, f"{ns}/{bag_config.CONFIG_TOPIC}", lambda m: self._on_config(ns, m),
            QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1,
                       reliability=ReliabilityPolicy.RELIABLE,
                       durability=DurabilityPolicy.TRANSIENT_LOCAL))
        self.ack_clients[ns] = self.create_client(AcknowledgeAlarm, f"{ns}/{ACKNOWLEDGE_SERVICE}")

    def _on_config(self, ns: str, msg) -> None:
        """The suite's effective configuration: the riser its charts are drawn for."""
        try:
            params, _ = configuration_from_record(json.loads(msg.data))
        except (ValueError, KeyError, TypeError) as exc:
            self.get_logger().warning(f"{ns or '/'}: unreadable riser/config ({exc}); the chart "
                                      "stays on this node's riser.* parameters")
            return
        with self._charts_lock:
            if params != self._riser_params.get(ns):
                self._riser_params[ns] = params
                self._charts.pop(ns, None)

    # ---- called from the HTTP threads -----------------------------------------------------
    def charts(self, ns: str) -> dict:
        with self._charts_lock:
            if ns not in self._charts:
                self._charts[ns] = riser_charts(self._riser_params[ns])
            return self._charts[ns]

    def act(self, ns: str, action: str, duration_s: float, operator: str) -> dict:
        """An operator action through the alarm node's service (waits at most a few seconds)."""
        client = self.ack_clients[ns]
        if not client.wait_for_service(timeout_sec=5.0):
            return {"accepted": False, "message": f"the alarm node's {client.srv_name} is not "
                    "available"}
        req = AcknowledgeAlarm.Request()
        req.action = int(AlarmAction[action.upper()])
        req.shelve_duration_s = float(duration_s) if math.isfinite(duration_s) else 0.0
        req.operator_name = operator or "dashboard operator"
        req.comment = "from the dashboard page"
        done = threading.Event()
        future = client.call_async(req)
        future.add_done_callback(lambda _: done.set())
        if not done.wait(SERVICE_TIMEOUT_S):
            future.cancel()
            return {"accepted": False, "message": f"no answer from {client.srv_name} within "
                    f"{SERVICE_TIMEOUT_S:g} s"}
        res = future.result()
        return {"accepted": bool(res.accepted), "message": res.message, "state": int(res.state)}

    def destroy_node(self):
        server = getattr(self, "server", None)
        if server is not None:
            server.stop()
        return super().destroy_node()


def main(args=None) -> int:
    return c.run_nodes(lambda: [DashboardNode()], args)


if __name__ == "__main__":
    sys.exit(main())
