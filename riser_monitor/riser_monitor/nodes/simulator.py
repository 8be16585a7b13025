"""``simulator``: the nonlinear finite-difference riser (paper eq. 4) driven by the MEASURED heave.

Subscribes ``heave/screened`` (riser_msgs/HeaveSample: the estimator's accepted samples and
its screening epoch; NaN, spikes, duplicate and
out-of-order stamps never reach the model, and no sample is screened twice), buffers them and,
every ``state_period_s`` of data time, advances ``physics.nonlinear.fdm.RiserSimulator`` to the
newest sample (heave linearly interpolated between samples; gaps longer than ``max_bridge_s``
hold the model still).  Publishes riser_msgs/RiserState on ``riser/state`` (profiles at
``stations`` depths, maxima over all nodes, validity flag) and, with ``markers:=true``, a
visualization_msgs/MarkerArray of the riser shape coloured by stress on ``riser/markers``.

Also subscribes ``heave/estimate`` (the mean subtracted from the heave, the harmonic fit of the
forward run) and ``riser/stability`` (the equilibrium map's look-ahead at the one heave point).
Look-ahead (``lookahead``): ``map`` (from the stability result), ``forward`` (a
faster-than-real-time run of a copy of the model under the fitted harmonic heave,
``lookahead_horizon_s`` every ``lookahead_period_s``, prediction = peaks of the second half),
``auto`` (map when the stability results carry one, else forward) or ``none``.
Stage: ``riser_monitor.monitor.chain.SimulatorStage``.

Fatigue (issue 15, ``fatigue.*``, monitor/fatigue.py): the hot-spot stress at the stations is
sampled every ``fatigue.sample_period_s`` recorded inside the simulator's kernel,
rainflow-counted, and the Miner damage (DNV-RP-C203 ``fatigue.sn_curve``) accumulated in an
SQLite store (``fatigue.store_path``; default ``$XDG_STATE_HOME/riser_monitor/
fatigue_<namespace>_<riser fingerprint>.sqlite``), committed every
``fatigue.commit_interval_s`` of data time and at shutdown; published as riser_msgs/Fatigue on
``riser/fatigue`` every ``fatigue.count_period_s``.
A managed node (nodes/_lifecycle.py): cleanup commits and closes the fatigue store;
/diagnostics task ``simulator: simulator`` (monitor/health.py ``simulator_health``).
"""
from __future__ import annotations

import sys
import time

from visualization_msgs.msg import MarkerArray

from .. import conversions
from ..monitor import health
from ..monitor.chain import SimulatorStage
from ..monitor.screening import ScreenedFollower
from . import _common as c
from ._lifecycle import ManagedNode


class SimulatorNode(ManagedNode):
    TASK = "simulator"
    CONFIG_NODE = "simulator"

    def __init__(self, **kwargs):
        super().__init__(kwargs.pop("node_name", "simulator"), **kwargs)

    def configure(self) -> None:
        self.params = c.declare_riser(self)
        self.config = c.declare_monitor_config(self, self.CONFIG_NODE)
        self.monitor_config = self.config
        self.markers = c.declare(self, "markers", True, "publish riser/markers for RViz/Foxglove",
                                 read_only=True)
        self.marker_scale = c.declare(self, "marker_deflection_scale", 20.0,
                                      "exaggeration of the deflection in the markers [-]",
                                      read_only=True)
        self.frame_id = c.declare(self, "frame_id", "riser", "frame_id of states and markers",
                                  read_only=True)
        ns = self.get_namespace().strip("/").replace("/", "_") or "riser"
        self.sim = SimulatorStage(self.params, self.config, fatigue_store_name=ns)
        self._estimate = None
        self.pub = self.publisher(conversions.RiserStateMsg, c.STATE_TOPIC, c.reliable_qos())
        self.marker_pub = self.publisher(MarkerArray, c.MARKER_TOPIC, c.reliable_qos(1))
        self.fatigue_pub = self.publisher(conversions.FatigueMsg, c.FATIGUE_TOPIC,
                                          c.reliable_qos())
        q = c.reliable_qos()
        self.subscription(conversions.HeaveSampleMsg, c.SCREENED_TOPIC, self._on_sample,
                          c.reliable_qos(1000))
        self.subscription(conversions.HeaveEstimateMsg, c.ESTIMATE_TOPIC, self._on_estimate, q)
        self.subscription(conversions.StabilityAssessmentMsg, c.STABILITY_TOPIC,
                          self._on_stability, q)
        self.received = 0                 # screened samples taken (tests)
        self.follower = ScreenedFollower()  # one suite's stream of heave/screened
        self.advance_cpu_s = 0.0          # wall time spent in the model (bench: real-time margin)
        self.advanced_s = 0.0             # simulated seconds
        self.last_state = None
        self.get_logger().info(
            f"simulator: S = {self.config.segments}, dt = {self.sim.sim.dt_s * 1e3:.2f} ms, "
            f"a state every {self.config.state_period_s:g} s of data time, look-ahead "
            f"{self.config.lookahead}")
        fat = self.sim.fatigue
        if fat is not None:
            ctr = fat.counter
            self.get_logger().info(
                f"fatigue: {self.config.fatigue.sn_curve}, SCF {self.config.fatigue.scf:g}, "
                f"store {fat.store_path} ("
                + (f"resumed: max damage {float(ctr.total_damage().max()):.3g}, "
                   f"{ctr.counted_s:.0f} s counted, last stamp {ctr.last_stamp_s:.1f}"
                   if ctr.resumed else "new") + ")")

    def _on_sample(self, msg) -> None:
        self.received += 1
        t, h, epoch = conversions.msg_to_heave_sample(msg)
        if not self.follower.take(t, epoch, time.monotonic()):
            return                        # another suite's copy (a second monitor), or repeated
        self.sim.add_samples([(t, h)], epoch)
        if not self.sim.due():
            return
        before = self.sim.sim.time_s
        t = time.perf_counter()
        state = self.sim.advance()
        self.advance_cpu_s += time.perf_counter() - t
        if state is None:
            return
        self.advanced_s += self.sim.sim.time_s - before
        self.last_state = state
        self.pub.publish(conversions.state_to_msg(state, self.frame_id))
        fat = self.sim.pop_fatigue()
        if fat is not None:
            self.fatigue_pub.publish(conversions.fatigue_to_msg(fat, self.frame_id))
        if self.markers:
            self.marker_pub.publish(conversions.state_to_markers(
                state, self.params.yield_stress_pa, self.frame_id,
                deflection_scale=self.marker_scale))

    def _on_estimate(self, msg) -> None:
        self._estimate = conversions.msg_to_heave_estimate(msg)
        self.sim.observe(self._estimate, None)

    def _on_stability(self, msg) -> None:
        if self._estimate is not None:
            self.sim.observe(self._estimate, conversions.msg_to_stability(msg))

    def health(self):
        return health.simulator_health(state=self.last_state, advanced_s=self.advanced_s)

    def release(self) -> None:
        """Count and commit the fatigue simulated so far, close the store (cleanup, shutdown,
        destroy); the last stretch's fatigue summary is published first where it can be."""
        try:
            fat = self.sim.finish()
            if fat is not None:
                self.fatigue_pub.publish(conversions.fatigue_to_msg(fat, self.frame_id))
        except Exception as exc:   # (the context may already be down at shutdown)
            self.get_logger().debug(f"last fatigue summary not published: {exc}")
        try:
            self.sim.close()
        except Exception as exc:   # never lose the node's shutdown over the store
            self.get_logger().error(f"fatigue store not closed cleanly: {exc}")


def main(args=None) -> int:
    return c.run_nodes(lambda: [SimulatorNode()], args)


if __name__ == "__main__":
    sys.exit(main())
