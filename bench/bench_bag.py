#!/usr/bin/env python3
"""Benchmarks of the bag layer (issue 6).  Medians of repeated runs; nothing is asserted.

1. Offline analysis throughput on the sample bags, as a multiple of real time (goal >= 100x),
   against a baseline run in the same process: the bare ``MonitorPipeline`` on the same
   heave samples, already decoded (so the ratio is the cost of reading, decoding and writing
   the bag on top of the monitor itself).
2. Writer cost per message (``BagWriter.write``, PointStamped and RiserState sizes).
3. Recorder overhead on a live graph: CPU time per message of the raw subscription + write
   path (``RecorderNode``) against a baseline raw subscription that discards the bytes, both
   fed by the same publisher in the same process; and the CPU share this means at the suite's
   message rates (10 Hz heave, 1 Hz estimate, stability, state, alarm, diagnostics).

    python bench/bench_bag.py [--bags bags/*.mcap] [--repeat 3] [--skip-ros]
"""
from __future__ import annotations

import argparse
import glob
import statistics
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "riser_monitor"))
sys.path.insert(0, str(ROOT / "tests"))

SUITE_RATES_HZ = {"platform/heave": 10.0, "heave/estimate": 1.0, "riser/stability": 1.0,
                  "riser/state": 1.0, "riser/alarm": 1.0, "/diagnostics": 1.0}


def bench_offline(bags: list[str], repeat: int) -> None:
    from riser_monitor.bag.offline import analyze_bag, find_heave_topic, stamp_seconds
    from riser_monitor.bag.reader import BagReader
    from riser_monitor.monitor.chain import MonitorConfig, MonitorPipeline
    from riser_monitor.physics.model.params import RiserParams

    print("1. offline analysis (x real time; baseline = bare MonitorPipeline on decoded samples)")
    print(f"   {'bag':28s} {'data s':>7s} {'offline x':>10s} {'bare x':>9s} {'offline/bare':>12s}")
    params, config = RiserParams(), MonitorConfig()
    for bag in bags:
        r = BagReader(bag)
        topic = find_heave_topic(r)
        dec = r.decoder(topic)
        samples = [(stamp_seconds(m.header), float(m.point.z))
                   for m in (dec(x.data) for x in r.messages([topic]))]
        data_s = samples[-1][0] - samples[0][0]
        off, bare = [], []
        for _ in range(repeat):
            with tempfile.TemporaryDirectory() as tmp:
                pipe = MonitorPipeline(params, config)
                t = time.perf_counter()
                analyze_bag(bag, output=Path(tmp) / "out.mcap", pipeline=pipe, progress=False)
                off.append(time.perf_counter() - t)
            pipe = MonitorPipeline(params, config)
            t = time.perf_counter()
            for ts, h in samples:
                pipe.push_heave(ts, h)
            bare.append(time.perf_counter() - t)
        mo, mb = statistics.median(off), statistics.median(bare)
        print(f"   {Path(bag).name:28s} {data_s:7.0f} {data_s / mo:10.0f} {data_s / mb:9.0f} {mo / mb:12.2f}")


def bench_writer(repeat: int) -> None:
    import numpy as np
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore

    from riser_monitor.bag.schema import DefinitionSource
    from riser_monitor.bag.writer import BagWriter, WriterOptions

    ds = DefinitionSource(share_dirs={"riser_msgs": ROOT / "ros2_ws/install/riser_msgs/share/riser_msgs"}
                          if (ROOT / "ros2_ws/install/riser_msgs/share/riser_msgs").is_dir() else {})
    ts = get_typestore(Stores.ROS2_JAZZY)
    ts.register(get_types_from_msg(ds.full_text("riser_msgs/msg/RiserState"), "riser_msgs/msg/RiserState"))
    T = ts.types
    hdr = T["std_msgs/msg/Header"](stamp=T["builtin_interfaces/msg/Time"](sec=1, nanosec=2), frame_id="riser")
    heave = bytes(ts.serialize_cdr(T["geometry_msgs/msg/PointStamped"](
        header=hdr, point=T["geometry_msgs/msg/Point"](x=0.0, y=0.0, z=1.5)), "geometry_msgs/msg/PointStamped"))
    z = np.linspace(0, 2000, 101)
    fields = {n: 0.0 for n, _ in ts.fielddefs["riser_msgs/msg/RiserState"][1]}
    fields.update(header=hdr, depth_m=z, deflection_m=np.sin(z), bending_stress_pa=1e6 * np.cos(z),
                  validity_exceeded=False, predicted_regime=0)
    state = bytes(ts.serialize_cdr(T["riser_msgs/msg/RiserState"](**fields), "riser_msgs/msg/RiserState"))
    print("2. BagWriter.write (zstd chunks of 64 KiB, flush every 1 s)")
    for label, data, type_name in (("PointStamped", heave, "geometry_msgs/msg/PointStamped"),
                                   ("RiserState(101)", state, "riser_msgs/msg/RiserState")):
        n = 20000 if len(data) < 500 else 5000
        per = []
        for _ in range(repeat):
            with tempfile.TemporaryDirectory() as tmp:
                w = BagWriter(Path(tmp) / "w.mcap", WriterOptions(chunk_size_bytes=64 * 1024), definitions=ds)
                w.add_topic("/t", type_name)
                t = time.perf_counter()
                for i in range(n):
                    w.write("/t", data, log_time_ns=i)
                w.close()
                per.append((time.perf_counter() - t) / n)
        print(f"   {label:16s} {len(data):6d} B  {1e6 * statistics.median(per):6.1f} us/message")


def bench_recorder(repeat: int, n_msgs: int = 3000) -> None:
    import rosutil
    from rclpy.node import Node
    from rclpy.parameter import Parameter
    from rclpy.qos import QoSProfile, ReliabilityPolicy

    from riser_monitor.nodes.record import RecorderNode

    print("3. recorder on a live graph (CPU time per message, publisher in the same process)")
    results = {"discard": [], "record": []}
    with rosutil.ros_harness() as ros:
        from geometry_msgs.msg import PointStamped
        qos = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
        msg = PointStamped()
        for rnd in range(repeat):
            for mode in ("discard", "record"):
                with tempfile.TemporaryDirectory() as tmp:
                    if mode == "record":
                        node = RecorderNode(context=ros.context, parameter_overrides=[
                            Parameter("output", value=str(Path(tmp) / "r.mcap")),
                            Parameter("topics", value=["bench/heave"])])
                        count = lambda: node.written  # noqa: E731
                    else:
                        node = Node(f"discard_{rnd}", context=ros.context)
                        got = [0]
                        node.create_subscription(PointStamped, "bench/heave",
                                                 lambda data, info: got.__setitem__(0, got[0] + 1), qos, raw=True)
                        count = lambda: got[0]  # noqa: E731
                    ros.executor.add_node(node)
                    # a fresh publisher each run: no reliable writer still waiting on a gone reader
                    pub_node = Node(f"bench_pub_{rnd}_{mode}", context=ros.context)
                    pub = pub_node.create_publisher(PointStamped, "bench/heave", qos)
                    ros.executor.add_node(pub_node)
                    assert ros.spin_until(lambda: pub.get_subscription_count() >= 1, 10.0)
                    ros.spin_for(0.3)
                    c0 = time.process_time()
                    for i in range(n_msgs):
                        msg.point.z = float(i)
                        pub.publish(msg)
                        if i % 50 == 49:
                            ros.spin_until(lambda: count() >= i - 40, 2.0)
                    ros.spin_until(lambda: count() >= n_msgs, 10.0)
                    results[mode].append((time.process_time() - c0) / max(count(), 1))
                    for n in (pub_node, node):
                        ros.executor.remove_node(n)
                        n.destroy_node()  # the recorder finishes its bag here
                    ros.spin_for(0.5)
    d, r = statistics.median(results["discard"]), statistics.median(results["record"])
    rate = sum(SUITE_RATES_HZ.values())
    print(f"   baseline raw subscription (discard): {1e6 * d:7.1f} us CPU/message (incl. publish)")
    print(f"   RecorderNode (raw + MCAP write):     {1e6 * r:7.1f} us CPU/message (incl. publish)")
    print(f"   recorder overhead: {1e6 * (r - d):7.1f} us/message = {100 * (r - d) * rate:.3f} % of one core "
          f"at the suite's {rate:g} messages/s (ratio record/discard {r / d:.2f})")


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--bags", nargs="+", default=sorted(glob.glob(str(ROOT / "bags" / "*.mcap"))))
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--skip-ros", action="store_true", help="skip the live-graph recorder benchmark")
    p.add_argument("--skip-offline", action="store_true")
    args = p.parse_args(argv)
    if not args.skip_offline:
        if args.bags:
            bench_offline(args.bags, args.repeat)
        else:
            print("1. offline analysis: no bags (run bags/generate.py)")
    bench_writer(args.repeat)
    if not args.skip_ros:
        bench_recorder(args.repeat)
    return 0


if __name__ == "__main__":
    sys.exit(main())
