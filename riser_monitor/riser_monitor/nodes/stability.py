"""``stability``: Floquet-map and static-buckling verdict at the estimated heave point.

Subscribes ``heave/estimate``; for each valid estimate publishes riser_msgs/StabilityAssessment
on ``riser/stability``: largest Floquet multiplier (paper eq. 16) interpolated in the map,
growth rate, stable or not, distance along a to the nearest boundary, critical set-down of
static buckling (eqs. 18-19) and the margin to it, the regime (equilibrium map when present,
else Floquet + static margin: monitor/assessment.py), which map answered, outside-map flag.

At start-up the riser parameters (``riser.*``, read-only) are frozen into RiserParams and the
map is loaded for THEM: a map computed for another riser (fingerprint differs) is refused with
a clear error, logged, and the executable exits with code 1.
"""
from __future__ import annotations

import sys

from rclpy.node import Node

from .. import conversions
from ..monitor.chain import StabilityStage, load_equilibrium, load_floquet
from . import _common as c


class StabilityNode(Node):
    def __init__(self, **kwargs):
        super().__init__(kwargs.pop("node_name", "stability"), **kwargs)
        self.params = c.declare_riser(self)
        floquet_path = c.declare(self, "floquet_map_path", "",
                                 "Floquet map file (netCDF); empty: the shipped map for this riser",
                                 read_only=True)
        eq_path = c.declare(self, "equilibrium_map_path", "",
                            "dynamic-equilibrium map file; empty: the shipped one if any",
                            read_only=True)
        use_eq = c.declare(self, "use_equilibrium_map", True,
                           "take the regime from the equilibrium map when one exists",
                           read_only=True)
        mode = c.declare(self, "heave_point", "auto",
                         "(a, Omega) looked up: harmonic fit, spectral (H_s/2, peak), or auto",
                         read_only=True, choices=("auto", "harmonic", "spectral"))
        thr = c.declare(self, "min_harmonic_fraction", 0.5,
                        "auto: harmonic fit when it explains this share of the variance [-]",
                        read_only=True, float_range=(0.0, 1.0))
        self.frame_id = c.declare(self, "frame_id", "riser", "frame_id of the assessments", read_only=True)
        log = self.get_logger()
        try:
            grid, name = load_floquet(self.params, floquet_path)
            eq_grid, note = (load_equilibrium(self.params, eq_path) if use_eq else (None, "disabled"))
        except Exception as exc:
            log.fatal(f"refusing to start: {exc}")
            raise
        from ..physics.linear.buckling import critical_set_down_m
        crit = critical_set_down_m(self.params)
        self.stage = StabilityStage(self.params, grid, crit, equilibrium_map=eq_grid,
                                    map_name=name, heave_point_mode=mode,
                                    min_harmonic_fraction=thr)
        self.pub = self.create_publisher(conversions.StabilityAssessmentMsg, c.STABILITY_TOPIC,
                                         c.reliable_qos())
        self.create_subscription(conversions.HeaveEstimateMsg, c.ESTIMATE_TOPIC, self._on_estimate,
                                 c.reliable_qos())
        log.info(f"stability: map {name} (fingerprint {grid.fingerprint}, "
                 f"{grid.omega_rad_s.size} x {grid.amplitude_m.size}), critical set-down "
                 f"{crit:.3f} m; regime from "
                 f"{'equilibrium map ' + note if eq_grid is not None else 'Floquet + static margin'}"
                 + ("" if eq_grid is not None else f" ({note})" if note else ""))

    def _on_estimate(self, msg) -> None:
        st = self.stage.assess(conversions.msg_to_heave_estimate(msg))
        if st is not None:
            self.pub.publish(conversions.stability_to_msg(st, self.frame_id))


def main(args=None) -> int:
    return c.run_nodes(lambda: [StabilityNode()], args)


if __name__ == "__main__":
    sys.exit(main())
