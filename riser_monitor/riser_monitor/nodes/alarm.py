"""``alarm``: the operator's verdict, riser_msgs/RegimeAlarm on ``riser/alarm`` and ``/diagnostics``.

Combines ``heave/estimate``, ``riser/stability`` and ``riser/state`` with the level policy and
hysteresis of ``monitor.alarm_logic`` (OK / WARN / ALARM / CRITICAL / STALE; see docs/nodes.md).
One update per heave estimate, exactly as the offline pipeline does: on the stability
assessment that answers a valid estimate, or on the invalid estimate itself.  A timer turns
the alarm STALE when no estimate arrives: the data clock then runs on as ``newest stamp +
time since it arrived`` (so sensor and monitor clocks need not agree).  /diagnostics carries
the task ``alarm: alarm`` (monitor/health.py ``alarm_health``: level OK/WARN/ERROR/STALE,
key-values), published on every update and at ``diagnostics_period_s``.

Input faults seen on the ROS graph (monitor/graph_checks.py, every ``diagnostics_period_s``):
``platform/heave`` offered only with another type than ``input_type``, or by two publishers
-> STALE with that reason; a publisher of another type beside the sensor -> named in every
reason, /diagnostics at least WARN, the verdict unchanged (DDS never delivers it); another
publisher of ``riser/alarm`` (a second suite in the namespace) -> every reason says so and
/diagnostics is ERROR.  From start-up, before any heave estimate
arrives, the node publishes STALE ("no heave estimate yet" or the input fault): at once, then
on its timer.  ``riser/alarm`` is transient local with depth 1: a late subscriber gets the
current verdict at once.  Tunable at run time: ``alarm.*`` (thresholds, hysteresis; checked by
AlarmPolicy, relations included) and ``diagnostics_period_s``.  The data clock
is the newest estimate's ``stamp + age_s`` (its newest accepted sample plus the silence after it)
plus the time since that estimate arrived, so STALE is measured from the last accepted sample.
"""
from __future__ import annotations

import dataclasses
import math
import sys

from .. import conversions, settings
from ..monitor import health
from ..monitor.alarm_logic import AlarmLogic
from ..monitor.chain import DataClock
from ..monitor.graph_checks import HEAVE_TYPES, input_faults, input_notes, suite_notes
from . import _common as c
from ._alarm_handling import AlarmHandling
from ._diagnostics import DIAGNOSTICS_PERIOD_RANGE_S
from ._lifecycle import ManagedNode


class AlarmNode(ManagedNode):
    TASK = "alarm"
    CONFIG_NODE = "alarm"

    def __init__(self, **kwargs):
        super().__init__(kwargs.pop("node_name", "alarm"), **kwargs)

    def configure(self) -> None:
        self.params = c.declare_riser(self)
        self.monitor_config = c.declare_monitor_config(self, self.CONFIG_NODE)
        self.policy = self.monitor_config.alarm
        self.frame_id = c.declare(self, "frame_id", "riser", "frame_id of the alarms", read_only=True)
        self.input_type = c.declare(self, "input_type", "pointstamped",
                                    "heave message type expected on platform/heave",
                                    read_only=True, choices=c.INPUT_TYPES)
        self.logic = AlarmLogic(self.policy, self.params.yield_stress_pa)
        self.latest = None
        self.clock = DataClock()          # newest data time seen (stamp + age) and its arrival
        # transient local, depth 1: a display that joins late gets the current verdict at once
        self.pub = self.publisher(conversions.RegimeAlarmMsg, c.ALARM_TOPIC, c.latched_qos())
        q = c.reliable_qos()
        self.subscription(conversions.HeaveEstimateMsg, c.ESTIMATE_TOPIC, self._on_estimate, q)
        self.subscription(conversions.StabilityAssessmentMsg, c.STABILITY_TOPIC,
                          self._on_stability, q)
        self.subscription(conversions.RiserStateMsg, c.STATE_TOPIC, self._on_state, q)
        self.subscription(conversions.SeaStateMsg, c.SEA_STATE_TOPIC, self._on_sea_state, q)
        self.subscription(conversions.FatigueMsg, c.FATIGUE_TOPIC, self._on_fatigue, q)
        self.period_s = self.get_parameter("diagnostics_period_s").value
        self.diagnostics.set_period(self.period_s)
        self.staleness = self.timer(self.period_s, self._on_timer)
        self.current = self.logic.waiting(self._clock_s())
        self.handling = AlarmHandling(self, self.frame_id)     # ISA-18.2 states, acknowledge service

    def activated(self) -> None:
        self._publish(self.logic.waiting(self._clock_s()) if self.latest is None
                      else self.current)        # STALE from start-up: "no heave estimate yet"

    def deactivated(self) -> None:
        out = dataclasses.replace(self.logic.waiting(self._clock_s()),
                                  reason="alarm node inactive (deactivated): no verdict")
        self.pub.publish(conversions.alarm_to_msg(out, self.frame_id))   # the latched one

    def tunables(self) -> dict:
        return {"alarm.": self._tune_policy,
                "diagnostics_period_s": c.period_handler(
                    "diagnostics_period_s", *DIAGNOSTICS_PERIOD_RANGE_S, self._set_period)}

    def _tune_policy(self, changes: dict):
        """alarm.* set at run time: ranges and relations checked by the policy itself."""
        policy = settings.replace_checked(self.policy, {k.removeprefix("alarm."): v
                                                        for k, v in changes.items()},
                                          prefix="alarm.")

        def commit():
            self.policy = self.logic.policy = policy
            self.monitor_config = dataclasses.replace(self.monitor_config, alarm=policy)
            self.get_logger().info("alarm policy tuned: " + ", ".join(
                f"{k} = {v}" for k, v in sorted(changes.items())))
        return commit

    def _set_period(self, period_s: float) -> None:
        self.period_s = period_s
        self.diagnostics.set_period(period_s)
        self.staleness.timer_period_ns = int(round(period_s * 1e9))
        if self.active:
            self.staleness.reset()

    def health(self):
        return health.alarm_health(self.current, another_suite=bool(self.logic.notes),
                                   input_note=bool(self.logic.input_notes))

    def _clock_s(self) -> float:
        return self.get_clock().now().nanoseconds * 1e-9

    def check_graph(self) -> None:
        """Heave type / second sensor / second suite, from the graph (monitor/graph_checks.py)."""
        heave = self.resolve_topic_name(c.HEAVE_TOPIC)
        alarm = self.resolve_topic_name(c.ALARM_TOPIC)

        def fqn(info):
            if info.node_name == "_NODE_NAME_UNKNOWN_":      # discovery not complete yet
                return "an unknown node"
            return f"{info.node_namespace.rstrip('/')}/{info.node_name}"

        pubs = [(fqn(i), i.topic_type) for i in self.get_publishers_info_by_topic(heave)]
        expected = HEAVE_TYPES[self.input_type]
        faults = input_faults(heave, pubs, expected)
        heave_notes = input_notes(heave, pubs, expected)
        notes = suite_notes({alarm: [fqn(i) for i in self.get_publishers_info_by_topic(alarm)]})
        if (faults, heave_notes, notes) != (self.logic.input_faults, self.logic.input_notes,
                                            self.logic.notes):
            for line in faults + notes:
                self.get_logger().error(line)
            for line in heave_notes:
                self.get_logger().warning(line)
        self.logic.input_faults = faults
        self.logic.input_notes = heave_notes
        self.logic.notes = notes

    def data_now_s(self) -> float:
        return self.clock.now_s(self._clock_s())

    def _on_estimate(self, msg) -> None:
        est = conversions.msg_to_heave_estimate(msg)
        if not est.valid and not self.logic.notes:
            # a second suite's first (not yet valid) estimates can arrive before the 1 s graph
            # check has seen it: look now, so that they do not displace this suite's valid one
            # (they made a running suite STALE for 1-2 s when another started, live 2026-12-24)
            self.check_graph()
        if est.sample_count > 0:
            self.clock.saw(est.stamp_s + (est.age_s if math.isfinite(est.age_s) else 0.0),
                           self._clock_s(), est.epoch)
        self.logic.on_estimate(est)
        if not est.valid:
            self._update(est.stamp_s)

    def _on_stability(self, msg) -> None:
        st = conversions.msg_to_stability(msg)
        self.logic.on_stability(st)
        self._update(st.stamp_s)

    def _on_sea_state(self, msg) -> None:
        self.logic.on_sea_state(conversions.msg_to_sea_state(msg))

    def _on_state(self, msg) -> None:
        self.logic.on_state(conversions.msg_to_state(msg))

    def _on_fatigue(self, msg) -> None:
        self.logic.on_fatigue(conversions.msg_to_fatigue(msg))

    def _on_timer(self) -> None:
        self.check_graph()
        now = self.data_now_s()
        if not math.isfinite(now):
            # no heave yet: say so (and why, when the graph tells) without starting the data
            # clock on the node clock (the sensor's clock may differ)
            self._publish(self.logic.waiting(self._clock_s()))
            return
        heave_age = now - self.logic.last_heave_s if math.isfinite(self.logic.last_heave_s) \
            else math.inf
        if (self.latest is None or heave_age > self.policy.stale_after_s or self.logic.input_faults
                or self.logic.stability_lag_s() > self.policy.stale_after_s):
            self._update(now)
        elif self.latest is not None:
            self._publish(self.latest, alarm=False)

    def _update(self, stamp_s: float) -> None:
        now = stamp_s if math.isfinite(stamp_s) else self.data_now_s()
        if not math.isfinite(now):
            return
        out = self.logic.update(now)
        self.latest = out
        self._publish(out)

    def _publish(self, out, alarm: bool = True) -> None:
        self.current = out
        if alarm:
            self.pub.publish(conversions.alarm_to_msg(out, self.frame_id))
        self.handling.on_alarm(out)
        self.diagnostics.update()


def main(args=None) -> int:
    return c.run_nodes(lambda: [AlarmNode()], args)


if __name__ == "__main__":
    sys.exit(main())
