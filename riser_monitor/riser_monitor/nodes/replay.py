"""``replay``: play a recorded bag into the ROS graph, or analyse it offline.

ROS replay (default)::

    replay bags/parametric_resonance.mcap [--rate 2] [--start-offset 60] [--loop]
           [--clock [HZ]] [--topics /platform/heave ...]

publishes every selected topic's recorded CDR bytes (no re-serialization) with the recorded
timing: a message logged ``dt`` after the first (after the start offset) goes out ``dt / rate``
of wall time after playback starts.  Each topic's publisher offers the QoS recorded in the bag
when all recorded publishers agreed (rosbag2 ``adapt_offer_to_recorded_offers``), else the
default (reliable, volatile).  With ``--clock`` a ``rosgraph_msgs/Clock`` on ``/clock`` carries
the bag time (log time) at HZ (default 40), so nodes with ``use_sim_time`` run on the recorded
timeline.  The same settings are ROS parameters of :class:`ReplayNode` (``bag``, ``rate``,
``start_offset_s``, ``loop``, ``clock``, ``clock_rate_hz``, ``topics``, ``start_delay_s``).

Offline analysis::

    replay --offline bags/parametric_resonance.mcap [--output out.mcap] [--heave-topic T]
           [--param NAME=VALUE ...] [--json] [--no-progress]

runs the monitor pipeline on the heave topic without a ROS graph (:mod:`riser_monitor.bag.offline`).

Both refuse, with one line on stderr and exit code 2, a file that is not MCAP, a bag without a
heave topic (``.../platform/heave``, ``geometry_msgs/msg/PointStamped``) and a message type they
cannot decode (no schema / no generated package); a truncated bag plays up to the cut with a
warning.
"""
from __future__ import annotations

import argparse
import math
import sys
import threading
import time

from riser_monitor.bag.qos import QosRecord
from riser_monitor.bag.reader import BagError, BagReader, UndecodableTypeError

HEAVE_TOPIC_SUFFIX = "platform/heave"
HEAVE_TYPE = "geometry_msgs/msg/PointStamped"


def publisher_qos_record(offers: tuple[QosRecord, ...]) -> QosRecord | None:
    """The recorded offer to reuse: the first one when all agree on the compatibility policies."""
    if not offers:
        return None
    ref = offers[0]
    same = all((o.reliability, o.durability, o.deadline_ns, o.liveliness,
                o.liveliness_lease_duration_ns) == (ref.reliability, ref.durability, ref.deadline_ns,
                                                    ref.liveliness, ref.liveliness_lease_duration_ns)
               for o in offers)
    return ref if same else None


def replay_qos(rec: QosRecord | None):
    """The rclpy QoSProfile that offers what the recorded publisher offered (reliability,
    durability, deadline); a latched topic (transient local) keeps a depth of 1 (rosbag2 records
    depth 0: history is not discovered), so a late joiner gets the current verdict."""
    from rclpy.duration import Duration
    from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

    qos = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=10)
    if rec is None:
        return qos
    qos.depth = (max(1, rec.depth) if rec.durability == "transient_local"
                 else max(10, rec.depth))
    qos.reliability = (ReliabilityPolicy.BEST_EFFORT if rec.reliability == "best_effort"
                       else ReliabilityPolicy.RELIABLE)
    qos.durability = (DurabilityPolicy.TRANSIENT_LOCAL if rec.durability == "transient_local"
                      else DurabilityPolicy.VOLATILE)
    if 0 < rec.deadline_ns < (1 << 62):
        qos.deadline = Duration(nanoseconds=rec.deadline_ns)
    return qos


def _make_node_class():
    """Build ReplayNode lazily so that ``replay --offline`` never imports rclpy."""
    from rcl_interfaces.msg import ParameterDescriptor
    from rclpy.node import Node
    from rosgraph_msgs.msg import Clock

    from riser_monitor.nodes._common import destroyed_on_failure
    from riser_monitor.nodes.record import message_class

    class ReplayNode(Node):
        """Publish a bag's messages on their topics with the recorded timing."""

        @destroyed_on_failure
        def __init__(self, node_name: str = "replay", **kwargs):
            super().__init__(node_name, **kwargs)

            def p(name, default, description):
                return self.declare_parameter(
                    name, default, ParameterDescriptor(description=description, read_only=True)).value

            self.bag = str(p("bag", "", "bag to play (.mcap file or rosbag2 directory)"))
            self.rate = float(p("rate", 1.0, "playback speed factor (2 = twice as fast)"))
            self.start_offset_s = float(p("start_offset_s", 0.0, "skip this much bag time [s]"))
            self.loop = bool(p("loop", False, "start over at the end"))
            self.publish_clock = bool(p("clock", False, "publish bag time on /clock"))
            self.clock_rate_hz = float(p("clock_rate_hz", 40.0, "/clock rate [Hz]"))
            topics = [t for t in p("topics", [""], "topics to play; empty = all") if t]
            self.start_delay_s = float(p("start_delay_s", 0.5, "wait before the first message (discovery) [s]"))
            require_heave = bool(p("require_heave", True, "refuse a bag without a heave topic"))
            if not self.bag:
                raise ValueError("parameter 'bag' is empty: give the bag to play")
            if not 0 < self.rate < math.inf:
                raise ValueError(f"parameter 'rate' must be > 0 and finite, got {self.rate}")
            for name in ("start_offset_s", "start_delay_s"):
                if not 0 <= getattr(self, name) < math.inf:
                    raise ValueError(f"parameter {name!r} must be >= 0 and finite, "
                                     f"got {getattr(self, name)}")
            if not self.clock_rate_hz > 0:
                raise ValueError(f"parameter 'clock_rate_hz' must be > 0, got {self.clock_rate_hz}")
            self.reader = BagReader(self.bag, on_warning=lambda w: self.get_logger().warning(w))
            heave = [t for t, i in self.reader.topics.items()
                     if t.endswith(HEAVE_TOPIC_SUFFIX) and i.type_name == HEAVE_TYPE]
            if require_heave and not heave:
                raise BagError(f"{self.bag!r} has no heave topic (.../{HEAVE_TOPIC_SUFFIX}, "
                               f"{HEAVE_TYPE}); it has {sorted(self.reader.topics)}")
            if self.start_offset_s > 0 and self.start_offset_s >= self.reader.duration_s:
                raise ValueError(f"parameter 'start_offset_s' ({self.start_offset_s:g} s) skips the "
                                 f"whole bag ({self.reader.duration_s:.1f} s)")
            selected = topics or sorted(self.reader.topics)
            self.publishers_ = {}
            for topic in selected:
                info = self.reader.require_topic(topic)
                try:
                    cls = message_class(info.type_name)
                except (LookupError, ValueError) as exc:
                    raise UndecodableTypeError(f"cannot replay {topic!r}: {exc}") from None
                self.publishers_[topic] = self.create_publisher(
                    cls, topic, replay_qos(publisher_qos_record(info.offered_qos)))
            self.clock_pub = self.create_publisher(Clock, "/clock", 10) if self.publish_clock else None
            self._Clock = Clock
            self.published = 0
            self.loops_done = 0
            self.failure = ""                   # why playing stopped early ("" = it did not)
            self.done = threading.Event()
            self._stop = threading.Event()
            self._thread = threading.Thread(target=self._play, name="replay", daemon=True)
            self.get_logger().info(
                f"replaying {self.bag}: {len(self.publishers_)} topic(s), "
                f"{self.reader.message_count} messages, {self.reader.duration_s:.1f} s at rate "
                f"{self.rate:g}{' with /clock' if self.clock_pub else ''}")
            self._thread.start()

        def _publish_clock(self, bag_ns: int) -> None:
            if self.clock_pub is not None:
                msg = self._Clock()
                msg.clock.sec, msg.clock.nanosec = bag_ns // 1_000_000_000, bag_ns % 1_000_000_000
                self.clock_pub.publish(msg)

        def _play(self) -> None:
            try:
                if self._stop.wait(self.start_delay_s):
                    return
                start_ns = self.reader.start_ns
                if start_ns is None:
                    self.get_logger().warning("the bag holds no message")
                    return
                t0_ns = start_ns + int(self.start_offset_s * 1e9)
                period = 1.0 / self.clock_rate_hz
                while not self._stop.is_set():
                    published_before = self.published
                    wall0 = time.monotonic()
                    next_clock = wall0
                    self._publish_clock(t0_ns)
                    for m in self.reader.messages(self.publishers_):
                        if m.log_time_ns < t0_ns:
                            continue
                        due = wall0 + (m.log_time_ns - t0_ns) * 1e-9 / self.rate
                        while True:
                            now = time.monotonic()
                            if self.clock_pub is not None and now >= next_clock:
                                self._publish_clock(t0_ns + int((now - wall0) * self.rate * 1e9))
                                next_clock += period
                            if now >= due:
                                break
                            wait = due - now
                            if self.clock_pub is not None:
                                wait = min(wait, max(next_clock - now, 0.0))
                            if self._stop.wait(wait):
                                return
                        self.publishers_[m.topic].publish(m.data)
                        self.published += 1
                    self.loops_done += 1
                    if not self.loop:
                        break
                    if self.published == published_before:     # would spin, publishing nothing
                        self.failure = "a whole pass of the bag published no message"
                        self.get_logger().error(f"replay stopped: {self.failure}")
                        break
            except Exception as exc:  # report, never kill the executor's process silently
                self.failure = f"{type(exc).__name__}: {exc}"
                self.get_logger().error(f"replay stopped: {self.failure}")
            finally:
                self.done.set()

        def destroy_node(self):
            self._stop.set()
            if self._thread.is_alive():
                self._thread.join(timeout=2.0)
            return super().destroy_node()

    return ReplayNode


_NODE_CLASS = None


def __getattr__(name):  # ``from riser_monitor.nodes.replay import ReplayNode`` builds it on demand
    global _NODE_CLASS
    if name == "ReplayNode":
        if _NODE_CLASS is None:
            _NODE_CLASS = _make_node_class()
        return _NODE_CLASS
    raise AttributeError(name)


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="replay", description="Replay a rosbag2 MCAP bag into ROS, or analyse it offline.")
    p.add_argument("bag", nargs="?", help="bag: .mcap file or rosbag2 directory")
    p.add_argument("--offline", action="store_true",
                   help="run the monitor pipeline on the heave topic without ROS, as fast as possible")
    g = p.add_argument_group("ROS replay")
    g.add_argument("--rate", type=float, default=None, help="speed factor (default 1)")
    g.add_argument("--start-offset", type=float, default=None, metavar="S",
                   help="skip S s of bag time (default 0)")
    g.add_argument("--loop", action="store_true", default=None, help="start over at the end")
    g.add_argument("--clock", nargs="?", type=float, const=40.0, default=None, metavar="HZ",
                   help="publish bag time on /clock at HZ (default 40) for use_sim_time")
    g.add_argument("--topics", nargs="+", default=[], metavar="T", help="play only these topics")
    g.add_argument("--delay", type=float, default=None, metavar="S",
                   help="wait S s before the first message (discovery), default 0.5")
    o = p.add_argument_group("offline analysis")
    o.add_argument("--output", metavar="OUT", help="write the pipeline outputs to this bag (.mcap or directory)")
    o.add_argument("--heave-topic", metavar="T", help="heave topic (default: .../platform/heave)")
    o.add_argument("--no-progress", action="store_true", help="no progress bar on stderr")
    o.add_argument("--ignore-recorded-config", action="store_true",
                   help="judge with the defaults (plus --param), not with the monitor "
                   "configuration recorded in the bag")
    from riser_monitor.cli.common import add_common_arguments
    add_common_arguments(o)  # --param NAME=VALUE, --json
    return p


def run_offline(parser: argparse.ArgumentParser, args) -> int:
    from riser_monitor.bag.offline import analyze_bag
    from riser_monitor.cli.common import emit, overrides_from_args
    from riser_monitor.monitor.fatigue_store import FatigueStoreError

    overrides = overrides_from_args(parser, args)
    warnings: list[str] = []
    try:
        summary = analyze_bag(args.bag, output=args.output, heave_topic=args.heave_topic,
                              riser_overrides=overrides,
                              use_recorded_config=not args.ignore_recorded_config,
                              progress=not args.no_progress,
                              on_warning=lambda w: (warnings.append(w),
                                                    print(f"replay: warning: {w}", file=sys.stderr)))
    except (BagError, ValueError, OSError, FatigueStoreError) as exc:
        parser.exit(2, f"replay: error: {exc}\n")
    print(f"replay: configuration {summary.configuration_source}", file=sys.stderr)
    result = summary.as_dict()
    result["warnings"] = warnings
    emit(result, args.json, summary.text())
    return 0


def run_ros(parser: argparse.ArgumentParser, args, ros_args) -> int:
    import rclpy
    from rclpy.executors import ExternalShutdownException
    from rclpy.parameter import Parameter

    # only the options given: the rest stay what --ros-args -p (or the defaults) set
    given = {"rate": args.rate, "start_offset_s": args.start_offset, "loop": args.loop,
             "start_delay_s": args.delay}
    overrides = [Parameter(name, value=(bool(v) if name == "loop" else float(v)))
                 for name, v in given.items() if v is not None]
    if args.bag:
        overrides.append(Parameter("bag", value=args.bag))
    if args.clock is not None:
        overrides += [Parameter("clock", value=True), Parameter("clock_rate_hz", value=float(args.clock))]
    if args.topics:
        overrides.append(Parameter("topics", value=list(args.topics)))
    rclpy.init(args=ros_args)
    node = None
    try:
        cls = __getattr__("ReplayNode")
        try:
            node = cls(parameter_overrides=overrides)
        except (BagError, ValueError) as exc:
            print(f"replay: error: {exc}", file=sys.stderr)
            return 2
        while rclpy.ok() and not node.done.is_set():
            rclpy.spin_once(node, timeout_sec=0.1)
        node.get_logger().info(f"replay finished: {node.published} messages published")
        if node.failure:
            return 1
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    return 0


def main(argv=None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    ros_args: list[str] = []
    if "--ros-args" in argv:
        i = argv.index("--ros-args")
        argv, ros_args = argv[:i], argv[i:]
    parser = build_parser()
    args = parser.parse_args(argv)
    ros_only = {"--rate": args.rate, "--start-offset": args.start_offset, "--loop": args.loop,
                "--delay": args.delay, "--clock": args.clock, "--topics": args.topics or None}
    offline_only = {"--output": args.output, "--heave-topic": args.heave_topic,
                    "--no-progress": args.no_progress or None,
                    "--ignore-recorded-config": args.ignore_recorded_config or None,
                    "--param": args.param or None, "--json": args.json or None}
    if args.offline:
        if not args.bag:
            parser.error("--offline needs a bag")
        wrong = [k for k, v in ros_only.items() if v is not None]
        if wrong:
            parser.error(f"{', '.join(wrong)}: ROS replay options, not for --offline")
        return run_offline(parser, args)
    wrong = [k for k, v in offline_only.items() if v is not None]
    if wrong:
        parser.error(f"{', '.join(wrong)}: offline analysis options, they need --offline")
    if not args.bag and "bag:=" not in " ".join(ros_args):
        parser.error("give a bag (positional) or --ros-args -p bag:=PATH")
    if args.rate is not None and not 0 < args.rate < math.inf:
        parser.error(f"--rate must be > 0 and finite, got {args.rate}")
    for name in ("start_offset", "delay"):
        v = getattr(args, name)
        if v is not None and not 0 <= v < math.inf:
            parser.error(f"--{name.replace('_', '-')} must be >= 0 and finite, got {v}")
    return run_ros(parser, args, ["replay"] + ros_args)


if __name__ == "__main__":
    sys.exit(main())
