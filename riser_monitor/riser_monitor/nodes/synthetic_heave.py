"""``synthetic_heave``: a platform heave sensor stand-in publishing ``platform/heave``.

Sources (``source``): ``harmonic`` h = a sin(Omega t) (paper eq. 2, heave positive up),
``harmonic_noise`` (plus Gaussian sensor noise ``noise_std_m``), ``irregular`` (JONSWAP sea
H_s, T_p, gamma through a 1-DOF heave RAO), ``scenario`` (``scenario:=build_up``: stable ->
parametric resonance -> super-critical local buckling, ``scenario_hold_s`` / ``scenario_ramp_s``).
Publishes geometry_msgs/PointStamped (z = heave) or std_msgs/Float64 (``output_type``) at
``rate_hz`` with sensor-data QoS; time is the node clock, so ``use_sim_time:=true`` makes it
follow /clock (t = 0 of the source at the first tick).  Numerics: monitor/synthetic.py.
"""
from __future__ import annotations

import math
import sys

from geometry_msgs.msg import PointStamped
from rclpy.node import Node
from std_msgs.msg import Float64

from ..monitor.synthetic import SCENARIOS, make_source
from . import _common as c

SOURCES = ("harmonic", "harmonic_noise", "irregular", "scenario")


class SyntheticHeaveNode(Node):
    @c.destroyed_on_failure
    def __init__(self, **kwargs):
        super().__init__(kwargs.pop("node_name", "synthetic_heave"), **kwargs)
        kind = c.declare(self, "source", "harmonic", "heave source", read_only=True,
                         choices=SOURCES)
        a = c.declare(self, "amplitude_m", 2.0, "harmonic amplitude a [m]", read_only=True,
                      float_range=(0.0, 50.0))
        om = c.declare(self, "frequency_rad_s", 0.6, "harmonic frequency Omega [rad/s]",
                       read_only=True, float_range=(1e-3, 20.0))
        phase = c.declare(self, "phase_rad", 0.0, "harmonic phase [rad]", read_only=True)
        noise = c.declare(self, "noise_std_m", 0.05, "sensor noise std (harmonic_noise, "
                          "irregular, scenario) [m]", read_only=True, float_range=(0.0, 10.0))
        seed = c.declare(self, "seed", 0, "random seed (noise, irregular phases)", read_only=True)
        hs = c.declare(self, "hs_m", 4.0, "irregular: significant wave height H_s [m]",
                       read_only=True)
        tp = c.declare(self, "tp_s", 12.0, "irregular: peak period T_p [s]", read_only=True)
        gamma = c.declare(self, "gamma", 3.3, "irregular: JONSWAP peak enhancement [-]",
                          read_only=True)
        tn = c.declare(self, "rao_natural_period_s", 25.0,
                       "irregular: platform heave natural period [s]", read_only=True)
        zeta = c.declare(self, "rao_damping_ratio", 0.2, "irregular: heave damping ratio [-]",
                         read_only=True)
        spectrum_file = c.declare(self, "spectrum_file", "",
                                  "irregular: spectrum file (frequency, density), e.g. a buoy's; "
                                  "empty: JONSWAP", read_only=True)
        unit = c.declare(self, "frequency_unit", "hz",
                         "spectrum_file columns: hz (m^2/Hz) or rad_s (m^2 s/rad)",
                         read_only=True, choices=("hz", "rad_s"))
        scenario = c.declare(self, "scenario", "build_up", "scenario name", read_only=True,
                             choices=tuple(SCENARIOS))
        hold = c.declare(self, "scenario_hold_s", 300.0, "scenario: hold of each sea state [s]",
                         read_only=True)
        ramp = c.declare(self, "scenario_ramp_s", 300.0, "scenario: ramp between states [s]",
                         read_only=True)
        rate = c.declare(self, "rate_hz", 10.0, "publication rate [Hz]", read_only=True,
                         float_range=(0.01, 1000.0))
        self.output_type = c.declare(self, "output_type", "pointstamped", "message type",
                                     read_only=True, choices=c.INPUT_TYPES)
        self.frame_id = c.declare(self, "frame_id", "platform", "frame_id of the heave", read_only=True)
        if kind in ("harmonic", "harmonic_noise"):
            self.source = make_source(kind, amplitude_m=a, frequency_rad_s=om, phase_rad=phase,
                                      noise_std_m=noise, seed=seed)
        elif kind == "irregular":
            self.source = make_source(kind, hs_m=hs, tp_s=tp, gamma=gamma,
                                      rao_natural_period_s=tn, rao_damping_ratio=zeta,
                                      noise_std_m=noise, seed=seed, spectrum_file=spectrum_file,
                                      frequency_unit=unit)
        elif scenario == "storm":
            self.source = make_source(kind, scenario=scenario, gamma=gamma, noise_std_m=noise,
                                      seed=seed)
        else:
            self.source = make_source(kind, scenario=scenario, hold_s=hold, ramp_s=ramp,
                                      noise_std_m=noise, seed=seed)
        self.rng = self.source.make_rng()
        self._t0_ns = None
        self.published = 0
        msg_type = PointStamped if self.output_type == "pointstamped" else Float64
        self.pub = self.create_publisher(msg_type, c.HEAVE_TOPIC, c.sensor_qos(10))
        self.create_timer(1.0 / rate, self._tick)
        self.get_logger().info(f"synthetic heave: {self.source} at {rate:g} Hz")

    def heave_at(self, t_s: float) -> float:
        return float(self.source.sample(t_s, self.rng))

    def _tick(self) -> None:
        now = self.get_clock().now()
        if now.nanoseconds == 0:          # use_sim_time before the first /clock
            return
        if self._t0_ns is None:
            self._t0_ns = now.nanoseconds
        t = (now.nanoseconds - self._t0_ns) * 1e-9
        h = self.heave_at(t)
        if not math.isfinite(h):
            return
        if self.output_type == "pointstamped":
            msg = PointStamped()
            msg.header.stamp = now.to_msg()
            msg.header.frame_id = self.frame_id
            msg.point.z = h
        else:
            msg = Float64(data=h)
        self.pub.publish(msg)
        self.published += 1


def main(args=None) -> int:
    return c.run_nodes(lambda: [SyntheticHeaveNode()], args)


if __name__ == "__main__":
    sys.exit(main())
