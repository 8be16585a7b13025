"""``stability``: Floquet-map and static-buckling verdict at the estimated heave point.

Subscribes ``heave/estimate``; for each valid estimate publishes riser_msgs/StabilityAssessment
on ``riser/stability``: largest Floquet multiplier (paper eq. 16) interpolated in the map,
growth rate, stable or not, distance along a to the nearest boundary, critical set-down of
static buckling (eqs. 18-19) and the margin to it, the regime (equilibrium map when present,
else Floquet + static margin: monitor/assessment.py), the equilibrium map's look-ahead at the
same point (the chain's one lookup of that map), which map answered, outside-map flag, and for
a random sea (``heave/sea_state``) the random-heave response at the sea state's basis
(``sea_response``: map, or an on-demand ensemble in a background process pool / Dask scheduler,
``sea_response.*`` parameters; the callback never waits for it: "computing" until it is back).
The heave point (a, Omega) is chosen here, and only here (``heave_point``).

A managed node (nodes/_lifecycle.py): configure freezes the riser parameters (``riser.*``,
read-only while configured) into RiserParams and loads the maps for THEM: a map computed for
another riser (fingerprint differs) refuses the configuration with a clear error (logged, on
/diagnostics as ``stability: maps`` ERROR); the node stays unconfigured, and the executable
(autostart) exits with code 1.  Cleanup, set another riser, configure: maps for that riser.
``riser/stability`` is transient local, depth 1.
Stage: ``riser_monitor.monitor.chain.StabilityStage``.
"""
from __future__ import annotations

import sys

from .. import conversions
from ..monitor import health
from ..monitor.chain import StabilityStage
from . import _common as c
from ._lifecycle import ManagedNode


class StabilityNode(ManagedNode):
    TASK = "maps"
    CONFIG_NODE = "stability"

    def __init__(self, **kwargs):
        super().__init__(kwargs.pop("node_name", "stability"), **kwargs)

    def configure(self) -> None:
        """Riser and maps for THIS riser (MapMismatchError refuses the configuration)."""
        self.params = c.declare_riser(self)
        self.config = c.declare_monitor_config(self, self.CONFIG_NODE)
        self.monitor_config = self.config
        self.frame_id = c.declare(self, "frame_id", "riser", "frame_id of the assessments",
                                  read_only=True)
        self.stage = st = StabilityStage.from_config(self.params, self.config)
        # transient local, depth 1: a late joiner gets the current assessment at once
        self.pub = self.publisher(conversions.StabilityAssessmentMsg, c.STABILITY_TOPIC,
                                  c.latched_qos())
        self.sea_state = None
        self.subscription(conversions.SeaStateMsg, c.SEA_STATE_TOPIC, self._on_sea_state,
                          c.reliable_qos())
        self.subscription(conversions.HeaveEstimateMsg, c.ESTIMATE_TOPIC, self._on_estimate,
                          c.reliable_qos())
        note = st.equilibrium_note
        self.get_logger().info(
            f"stability: map {st.map_name} (fingerprint {st.floquet_map.fingerprint}, "
            f"{st.floquet_map.omega_rad_s.size} x {st.floquet_map.amplitude_m.size}), "
            f"critical set-down {st.critical_set_down_m:.3f} m; regime from "
            + (f"equilibrium map {note}" if st.equilibrium_map is not None
               else "Floquet + static margin" + (f" ({note})" if note else "")))
        sea = st.sea_response
        self.get_logger().info(
            "stability: random seas from "
            + (f"random-heave map {sea.map_name}" if sea.sea_map is not None else
               f"no random-heave map ({sea.note})")
            + (f"; on-demand ensembles on {sea.config.scheduler or 'a local process pool'}"
               if sea.config.on_demand else "; on-demand ensembles off"))

    def health(self):
        st = self.stage
        return health.maps_health(map_name=st.map_name, fingerprint=st.floquet_map.fingerprint,
                                  equilibrium=st.equilibrium_map is not None,
                                  note=st.equilibrium_note)

    def _on_sea_state(self, msg) -> None:
        self.sea_state = conversions.msg_to_sea_state(msg)

    def _on_estimate(self, msg) -> None:
        st = self.stage.assess(conversions.msg_to_heave_estimate(msg), self.sea_state)
        if st is not None:
            self.pub.publish(conversions.stability_to_msg(st, self.frame_id))

    def release(self) -> None:
        self.stage.close()               # background ensembles (cleanup, shutdown, destroy)


def main(args=None) -> int:
    return c.run_nodes(lambda: [StabilityNode()], args)


if __name__ == "__main__":
    sys.exit(main())
