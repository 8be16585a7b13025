"""``heave_estimator``: screening and the sliding-window heave estimate (the chain's EstimatorStage).

Subscribes ``platform/heave`` (geometry_msgs/PointStamped, z = heave [m] positive up, or
std_msgs/Float64 with ``input_type:=float64``, stamped on arrival with the node clock),
sensor-data QoS.  Publishes

* every accepted (screened) sample on ``heave/screened`` (riser_msgs/HeaveSample with the
  screening epoch, reliable): the samples
  that drive the simulator, so a sample is screened once, here;
* riser_msgs/SeaState on ``heave/sea_state`` (reliable; the standard-record sea state, heave
  class, verdict basis and set-down extremes, monitor/sea_state.py; needs the riser for a_cr),
  then
* riser_msgs/HeaveEstimate on ``heave/estimate`` (reliable), both every ``estimate_period_s`` of DATA
  time (sample stamps), computed in the callback of the sample that makes it due, so the
  latency is one fit (~ms).

When samples stop, a timer keeps publishing estimates at the data clock (``DataClock``: newest
stamp + time since it arrived): the window drains and the estimate turns invalid.
Numerics: ``riser_monitor.monitor.heave``; stage: ``riser_monitor.monitor.chain.EstimatorStage``.
A managed node (nodes/_lifecycle.py); /diagnostics task ``heave_estimator: input``
(monitor/health.py ``input_health``).
"""
from __future__ import annotations

import sys

from geometry_msgs.msg import PointStamped
from std_msgs.msg import Float64

from .. import conversions
from ..monitor import health
from ..monitor.chain import DataClock, EstimatorStage
from ..monitor.sea_state import SeaStateStage
from ..physics.linear.buckling import critical_set_down_m
from . import _common as c
from ._lifecycle import ManagedNode


class HeaveEstimatorNode(ManagedNode):
    TASK = "input"
    CONFIG_NODE = "heave_estimator"

    def __init__(self, **kwargs):
        super().__init__(kwargs.pop("node_name", "heave_estimator"), **kwargs)

    def configure(self) -> None:
        config = c.declare_monitor_config(self, self.CONFIG_NODE)
        self.monitor_config = config
        self.config = config.estimator
        self.period_s = config.estimate_period_s
        self.input_type = c.declare(self, "input_type", "pointstamped",
                                    "heave message type on platform/heave",
                                    read_only=True, choices=c.INPUT_TYPES)
        self.frame_id = c.declare(self, "frame_id", "platform",
                                  "frame_id of the published estimates and screened samples",
                                  read_only=True)
        depth = c.declare(self, "heave_qos_depth", 500, "history depth of the heave subscription",
                          read_only=True, int_range=(1, 10000))
        self.stage = EstimatorStage(self.config, self.period_s)
        self.clock = DataClock()
        self.params = c.declare_riser(self)
        self.sea_config = config.sea_state
        self.sea = SeaStateStage(self.sea_config, critical_set_down_m(self.params), self.period_s)
        self.sea_pub = self.publisher(conversions.SeaStateMsg, c.SEA_STATE_TOPIC,
                                      c.reliable_qos())
        self.received = 0
        self.pub = self.publisher(conversions.HeaveEstimateMsg, c.ESTIMATE_TOPIC,
                                  c.reliable_qos())
        self.screened_pub = self.publisher(conversions.HeaveSampleMsg, c.SCREENED_TOPIC,
                                           c.reliable_qos(1000))
        if self.input_type == "pointstamped":
            self.subscription(PointStamped, c.HEAVE_TOPIC, self._on_point, c.sensor_qos(depth))
        else:
            self.subscription(Float64, c.HEAVE_TOPIC, self._on_float, c.sensor_qos(depth))
        self.timer(self.period_s, self._on_timer)
        self.latest = None
        self.get_logger().info(
            f"heave estimator: window {self.config.window_s:g} s, estimate every "
            f"{self.period_s:g} s, input {self.input_type} on {self.resolve_topic_name(c.HEAVE_TOPIC)}")

    def _now_s(self) -> float:
        return self.get_clock().now().nanoseconds * 1e-9

    def _on_point(self, msg: PointStamped) -> None:
        self._push(*conversions.heave_from_point_stamped(msg))

    def _on_float(self, msg: Float64) -> None:
        self._push(self._now_s(), float(msg.data))

    def _push(self, t_s: float, h_m: float) -> None:
        self.received += 1
        accepted = self.stage.push(t_s, h_m)
        epoch = self.stage.window.epoch
        for t, h in accepted:
            self.screened_pub.publish(conversions.heave_sample_to_msg(t, h, epoch, self.frame_id))
        if accepted:
            self.sea.add_samples(accepted)
            self.clock.saw(accepted[-1][0], self._now_s(), epoch)
        if self.stage.due():
            self._publish(self.stage.estimate())

    def _on_timer(self) -> None:
        """No fresh sample for more than a period: estimate at the extrapolated data clock."""
        now = self._now_s()
        if self.clock.seen and self.clock.silent_s(now) > 1.5 * self.period_s:
            self._publish(self.stage.estimate(self.clock.now_s(now)))

    def health(self):
        """STALE when no accepted sample for 1.5 estimate periods (when the timer steps in)."""
        return health.input_health(received=self.received,
                                   silent_s=self.clock.silent_s(self._now_s()),
                                   stale_after_s=1.5 * self.period_s,
                                   estimate=self.latest,
                                   topic=self.resolve_topic_name(c.HEAVE_TOPIC))

    def _publish(self, est) -> None:
        self.latest = est
        ss = self.sea.update(est)
        self.sea_pub.publish(conversions.sea_state_to_msg(ss, self.frame_id))
        self.pub.publish(conversions.heave_estimate_to_msg(est, self.frame_id))


def main(args=None) -> int:
    return c.run_nodes(lambda: [HeaveEstimatorNode()], args)


if __name__ == "__main__":
    sys.exit(main())
