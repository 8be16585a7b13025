"""``simulator``: the nonlinear finite-difference riser (paper eq. 4) driven by the MEASURED heave.

Subscribes ``platform/heave`` (screened by the same rules as the estimator: NaN, spikes,
duplicate/out-of-order stamps never reach the model), buffers the accepted samples and, at
``state_rate_hz``, advances ``physics.fdm.RiserSimulator`` to the newest sample time (heave
linearly interpolated between samples; gaps longer than ``max_bridge_s`` hold the model still).
Publishes riser_msgs/RiserState on ``riser/state`` (profiles at ``stations`` depths, maxima
over all nodes, validity flag) and, with ``markers:=true``, a visualization_msgs/MarkerArray
of the riser shape coloured by stress on ``riser/markers``.

Look-ahead (``lookahead``): the dynamic equilibrium predicted if the current sea state
persists, from the equilibrium map at the estimated (Omega, a) (``map``), or from a
faster-than-real-time forward run of a copy of the model under the fitted harmonic heave
(``forward``: ``lookahead_horizon_s`` every ``lookahead_period_s``, prediction = peaks of the
second half), ``auto`` (map when present, else forward) or ``none``.

Fatigue (issue 15, ``fatigue.*``, monitor/fatigue.py): the hot-spot stress at the stations is
sampled every ``fatigue.sample_period_s`` recorded inside the simulator's kernel,
rainflow-counted, and the Miner damage (DNV-RP-C203 ``fatigue.sn_curve``) accumulated in an
SQLite store (``fatigue.store_path``; default ``$XDG_STATE_HOME/riser_monitor/
fatigue_<namespace>_<riser fingerprint>.sqlite``), committed every
``fatigue.commit_interval_s`` of data time and at shutdown; published as riser_msgs/Fatigue on
``riser/fatigue`` every ``fatigue.count_period_s``.  The node keeps its own
sliding-window estimate of the heave for the mean and the forward run (same code as the
estimator node, so the same numbers).
"""
from __future__ import annotations

import math
import sys

from geometry_msgs.msg import PointStamped
from rclpy.node import Node
from std_msgs.msg import Float64
from visualization_msgs.msg import MarkerArray

from .. import conversions
from ..monitor.chain import (EstimatorStage, MonitorConfig, SimulatorStage, heave_point,
                        load_equilibrium)
from . import _common as c


class SimulatorNode(Node):
    def __init__(self, **kwargs):
        super().__init__(kwargs.pop("node_name", "simulator"), **kwargs)
        self.params = c.declare_riser(self)
        est_cfg = c.declare_estimator(self)
        d = MonitorConfig()
        kw = dict(
            estimator=est_cfg,
            segments=c.declare(self, "segments", d.segments,
                               "finite-difference segments S (paper section 4.1)", read_only=True,
                               int_range=(8, 4000)),
            stations=c.declare(self, "stations", d.stations, "depth stations published",
                               read_only=True, int_range=(4, 4001)),
            initial_amplitude=c.declare(self, "initial_amplitude", d.initial_amplitude,
                                        "eta_hat of eq. (20): seed deflection / L [-]",
                                        read_only=True),
            subtract_mean=c.declare(self, "subtract_mean", d.subtract_mean,
                                    "drive the model with heave minus its estimated mean",
                                    read_only=True),
            max_bridge_s=c.declare(self, "max_bridge_s", d.max_bridge_s,
                                   "sample gaps longer than this hold the model still [s]",
                                   read_only=True),
            lookahead=c.declare(self, "lookahead", d.lookahead, "look-ahead source",
                                read_only=True, choices=("auto", "map", "forward", "none")),
            lookahead_horizon_s=c.declare(self, "lookahead_horizon_s", d.lookahead_horizon_s,
                                          "forward-run length [s]", read_only=True),
            lookahead_period_s=c.declare(self, "lookahead_period_s", d.lookahead_period_s,
                                         "data time between forward runs [s]", read_only=True),
            heave_point=c.declare(self, "heave_point", d.heave_point,
                                  "(a, Omega) for the map look-ahead", read_only=True,
                                  choices=("auto", "harmonic", "spectral")),
            min_harmonic_fraction=c.declare(self, "min_harmonic_fraction", d.min_harmonic_fraction,
                                            "auto: harmonic when its variance share >= this [-]",
                                            read_only=True),
            fatigue=c.declare_fatigue(self),
        )
        self.config = MonitorConfig(**kw)
        rate = c.declare(self, "state_rate_hz", 2.0, "RiserState publication rate [Hz]",
                         read_only=True, float_range=(0.01, 1000.0))
        eq_path = c.declare(self, "equilibrium_map_path", "", "equilibrium map for the look-ahead",
                            read_only=True)
        self.markers = c.declare(self, "markers", True, "publish riser/markers for RViz/Foxglove", read_only=True)
        self.marker_scale = c.declare(self, "marker_deflection_scale", 20.0,
                                      "exaggeration of the deflection in the markers [-]", read_only=True)
        self.frame_id = c.declare(self, "frame_id", "riser", "frame_id of states and markers", read_only=True)
        input_type = c.declare(self, "input_type", "pointstamped", "heave message type",
                               read_only=True, choices=c.INPUT_TYPES)
        eq_grid = None
        if self.config.lookahead in ("auto", "map"):
            eq_grid, note = load_equilibrium(self.params, eq_path)
            if eq_grid is None:
                self.get_logger().info(f"no equilibrium map for the look-ahead ({note})")
        ns = self.get_namespace().strip("/").replace("/", "_") or "riser"
        self.sim = SimulatorStage(self.params, self.config, eq_grid, fatigue_store_name=ns)
        self.estimator = EstimatorStage(est_cfg, 1.0)
        self.pub = self.create_publisher(conversions.RiserStateMsg, c.STATE_TOPIC, c.reliable_qos())
        self.marker_pub = self.create_publisher(MarkerArray, c.MARKER_TOPIC, c.reliable_qos(1))
        self.fatigue_pub = self.create_publisher(conversions.FatigueMsg, c.FATIGUE_TOPIC,
                                                 c.reliable_qos())
        if input_type == "pointstamped":
            self.create_subscription(PointStamped, c.HEAVE_TOPIC, self._on_point, c.sensor_qos(500))
        else:
            self.create_subscription(Float64, c.HEAVE_TOPIC, self._on_float, c.sensor_qos(500))
        self.create_timer(1.0 / rate, self._on_timer)
        self.received = 0                 # heave messages taken (tests)
        self.advance_cpu_s = 0.0          # wall time spent in the model (bench: real-time margin)
        self.advanced_s = 0.0             # simulated seconds
        self.get_logger().info(
            f"simulator: S = {self.config.segments}, dt = {self.sim.sim.dt_s * 1e3:.2f} ms, "
            f"states at {rate:g} Hz, look-ahead {self.sim.lookahead_mode}")
        fat = self.sim.fatigue
        if fat is not None:
            ctr = fat.counter
            self.get_logger().info(
                f"fatigue: {self.config.fatigue.sn_curve}, SCF {self.config.fatigue.scf:g}, "
                f"store {fat.store_path} ("
                + (f"resumed: max damage {float(ctr.total_damage().max()):.3g}, "
                   f"{ctr.counted_s:.0f} s counted, last stamp {ctr.last_stamp_s:.1f}"
                   if ctr.resumed else "new") + ")")

    def _on_point(self, msg: PointStamped) -> None:
        self._push(*conversions.heave_from_point_stamped(msg))

    def _on_float(self, msg: Float64) -> None:
        self._push(self.get_clock().now().nanoseconds * 1e-9, float(msg.data))

    def _push(self, t_s: float, h_m: float) -> None:
        self.received += 1
        accepted = self.estimator.push(t_s, h_m)
        if accepted:
            self.sim.add_samples(accepted)
        if self.estimator.due():
            est = self.estimator.estimate()
            a, om = heave_point(est, self.config.heave_point, self.config.min_harmonic_fraction) \
                if est.valid else (math.nan, math.nan)
            self.sim.set_estimate(est, a, om)

    def _on_timer(self) -> None:
        import time
        before = self.sim.sim.time_s
        t = time.perf_counter()
        state = self.sim.advance()
        self.advance_cpu_s += time.perf_counter() - t
        if state is None:
            return
        self.advanced_s += self.sim.sim.time_s - before
        self.pub.publish(conversions.state_to_msg(state, self.frame_id))
        fat = self.sim.pop_fatigue()
        if fat is not None:
            self.fatigue_pub.publish(conversions.fatigue_to_msg(fat, self.frame_id))
        if self.markers:
            self.marker_pub.publish(conversions.state_to_markers(
                state, self.params.yield_stress_pa, self.frame_id,
                deflection_scale=self.marker_scale))


    def destroy_node(self):
        """Count and commit the fatigue simulated so far, close the store, then destroy."""
        try:
            self.sim.close()
        except Exception as exc:   # never lose the node's shutdown over the store
            self.get_logger().error(f"fatigue store not closed cleanly: {exc}")
        return super().destroy_node()


def main(args=None) -> int:
    return c.run_nodes(lambda: [SimulatorNode()], args)


if __name__ == "__main__":
    sys.exit(main())
