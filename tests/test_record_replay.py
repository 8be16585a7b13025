"""``record`` and ``replay`` on a live ROS graph (private Context, loopback, private domain).

The recorder stores what real rclpy publishers sent (raw subscriptions: the CDR bytes as
received); the file is read back with ``rosbags`` AnyReader and with ``mcap`` + ``mcap_ros2``
and must hold the same messages.  Hard kill, SIGTERM and a full disk are exercised on a real
recorder process.  The replayer publishes a bag back with the recorded timing.
"""
from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from rosutil import require_ros  # noqa: E402

require_ros("rclpy")
riser_msgs = require_ros("riser_msgs.msg")

from rclpy.qos import QoSProfile, ReliabilityPolicy  # noqa: E402

# best effort like a sensor, but deep enough that a stall of the test's executor drops nothing
DEEP_BEST_EFFORT = QoSProfile(depth=1000, reliability=ReliabilityPolicy.BEST_EFFORT)
if not hasattr(riser_msgs, "RegimeAlarm"):
    pytest.skip("riser_msgs not built/sourced (source ros2_ws/install/setup.bash)", allow_module_level=True)

from rosbags.highlevel import AnyReader  # noqa: E402

from riser_monitor.bag.reader import BagError, BagReader, UndecodableTypeError  # noqa: E402
from riser_monitor.bag.writer import BagWriter  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


def _heave_msg(i: int):
    from geometry_msgs.msg import PointStamped
    m = PointStamped()
    m.header.stamp.sec, m.header.stamp.nanosec = 1000 + i // 10, (i % 10) * 100_000_000
    m.header.frame_id = "platform"
    m.point.z = 2.5 * math.sin(0.3 * i)
    return m


def _recorder(ros, output, **params):
    from rclpy.parameter import Parameter

    from riser_monitor.nodes.record import RecorderNode
    overrides = [Parameter("output", value=str(output))]
    overrides += [Parameter(k, value=v) for k, v in params.items()]
    return ros.adopt(RecorderNode(context=ros.context, parameter_overrides=overrides))


def test_recorded_bytes_are_what_the_publishers_sent_and_both_readers_decode_them(ros, tmp_path):
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory
    from rclpy.qos import qos_profile_sensor_data
    from rclpy.serialization import deserialize_message
    from riser_msgs.msg import HeaveEstimate, RegimeAlarm, RiserState

    out = tmp_path / "live.mcap"
    rec = _recorder(ros, out)
    node = ros.create_node("suite_stand_in")
    pubs = {
        "/platform/heave": node.create_publisher(type(_heave_msg(0)), "platform/heave", qos_profile_sensor_data),
        "/heave/estimate": node.create_publisher(HeaveEstimate, "heave/estimate", 10),
        "/riser/state": node.create_publisher(RiserState, "riser/state", 10),
        "/riser/alarm": node.create_publisher(RegimeAlarm, "riser/alarm", 10),
        "/diagnostics": node.create_publisher(DiagnosticArray, "/diagnostics", 10),
    }
    assert ros.spin_until(lambda: set(rec.recorded_topics) == set(pubs), 10.0), rec.recorded_topics
    assert ros.spin_until(lambda: all(p.get_subscription_count() >= 1 for p in pubs.values()), 10.0)

    sent: dict[str, list] = {t: [] for t in pubs}

    def send(topic, msg):
        pubs[topic].publish(msg)
        sent[topic].append(msg)

    for i in range(40):
        send("/platform/heave", _heave_msg(i))
        if i % 10 == 0:
            send("/heave/estimate", HeaveEstimate(amplitude_m=2.5, frequency_rad_s=3.0, sample_count=i,
                                                  quality=math.nan if i == 0 else 0.5, valid=True))
            st = RiserState(depth_m=[0.0, 1000.0, 2000.0], deflection_m=[0.0, 0.1 * i, 0.0],
                            bending_stress_pa=[0.0, 1e6, 0.0], max_bending_stress_pa=1e6 + i)
            send("/riser/state", st)
            send("/riser/alarm", RegimeAlarm(level=2, regime=1, regime_label="parametric_resonance",
                                             reason=f"step {i}"))
            send("/diagnostics", DiagnosticArray(status=[DiagnosticStatus(level=b"\x01", name="riser", message="warn")]))
        ros.spin_for(0.01)
    total = sum(len(v) for v in sent.values())
    assert ros.spin_until(lambda: rec.written >= total, 10.0), (rec.written, total)
    rec.close()

    # the stored bytes deserialize to exactly the messages sent (CDR padding bytes are not
    # specified, so bytes are compared through the generated types; NaN compared apart)
    r = BagReader(out)
    stored: dict[str, list[bytes]] = {}
    for m in r.messages():
        stored.setdefault(m.topic, []).append(m.data)
    assert {t: len(v) for t, v in stored.items()} == {t: len(v) for t, v in sent.items()}
    for topic, msgs in sent.items():
        cls = type(msgs[0])
        back = [deserialize_message(b, cls) for b in stored[topic]]
        if topic == "/heave/estimate":
            assert math.isnan(back[0].quality)
            back, msgs = back[1:], msgs[1:]
        assert back == msgs, topic

    # rosbags, types registered from the embedded .msg text
    with AnyReader([out]) as ar:
        got: dict[str, list] = {}
        for conn, _, raw in ar.messages():
            got.setdefault(conn.topic, []).append((bytes(raw), ar.deserialize(raw, conn.msgtype)))
    assert {t: [b for b, _ in v] for t, v in got.items()} == stored
    assert [m.point.z for _, m in got["/platform/heave"]] == [_heave_msg(i).point.z for i in range(40)]
    assert math.isnan(got["/heave/estimate"][0][1].quality)
    assert list(got["/riser/state"][2][1].deflection_m) == [0.0, 2.0, 0.0]
    assert got["/riser/alarm"][3][1].reason == "step 30"

    # mcap + mcap_ros2
    with open(out, "rb") as fh:
        reader = make_reader(fh, decoder_factories=[DecoderFactory()])
        dec = {}
        for _, channel, message, obj in reader.iter_decoded_messages(log_time_order=True):
            dec.setdefault(channel.topic, []).append((message, obj))
        channels = {c.topic: c for c in reader.get_summary().channels.values()}
    assert {t: [m.data for m, _ in v] for t, v in dec.items()} == stored
    assert dec["/diagnostics"][0][1].status[0].message == "warn"
    heave = dec["/platform/heave"]
    # log time = receive time >= publish time = source time, both ns since the epoch
    assert all(m.log_time >= m.publish_time > 1.6e18 for m, _ in heave)
    assert "best_effort" in channels["/platform/heave"].metadata["offered_qos_profiles"]
    assert "reliable" in channels["/riser/alarm"].metadata["offered_qos_profiles"]
    assert channels["/riser/alarm"].metadata["topic_type_hash"].startswith("RIHS01_")


def _start_recorder_process(tmp_path, output, *extra):
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT / "riser_monitor"), env.get("PYTHONPATH", "")])
    cmd = [sys.executable, "-m", "riser_monitor.nodes.record", "--ros-args",
           "-p", f"output:={output}", "-p", "flush_period_s:=0.2",
           "-p", "topics:=[platform/heave]", *extra]
    log = open(tmp_path / "record.log", "w")
    return subprocess.Popen(cmd, env=env, stdout=log, stderr=subprocess.STDOUT, cwd=ROOT), log


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGKILL])
def test_recorder_process_finishes_on_sigterm_and_keeps_flushed_chunks_on_sigkill(ros, tmp_path, sig):
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    out = tmp_path / "proc.mcap"
    proc, log = _start_recorder_process(tmp_path, out)
    try:
        node = ros.create_node("heave_source")
        # reliable, so that a sample sent before the recorder's reader finished matching is repaired
        pub = node.create_publisher(type(_heave_msg(0)), "platform/heave", QoSProfile(
            depth=50, reliability=ReliabilityPolicy.RELIABLE))
        assert ros.spin_until(lambda: pub.get_subscription_count() >= 1, 20.0), \
            (tmp_path / "record.log").read_text()
        for i in range(30):
            pub.publish(_heave_msg(i))
            ros.spin_for(0.02)
        ros.spin_for(1.0)  # > flush period: everything so far is in closed chunks
        proc.send_signal(sig)
        proc.wait(timeout=15)
    finally:
        if proc.poll() is None:
            proc.kill()
        log.close()
    r = BagReader(out)
    zs = [r.decoder("/platform/heave")(m.data).point.z for m in r.messages()]
    assert zs == [_heave_msg(i).point.z for i in range(30)]
    if sig == signal.SIGTERM:
        assert proc.returncode == 0 and not r.truncated and not r.warnings
        with AnyReader([out]) as ar:
            assert ar.message_count == 30
        text = (tmp_path / "record.log").read_text()   # the closing line, after the context
        assert "closed: 30 messages in 1 file(s)" in text and "rosout" not in text, text[-2000:]
    else:
        assert r.truncated and "truncated" in r.warnings[0]


def test_a_split_into_a_single_file_is_refused_at_start_and_a_kept_file_is_named_right(ros, tmp_path):
    """Options that can never record are refused (not retried every 5 s, recording nothing); a
    recorder that keeps an existing file says where it records."""
    from riser_monitor.nodes.record import RecorderNode
    from rclpy.parameter import Parameter
    with pytest.raises(ValueError, match="names a single .mcap file"):
        RecorderNode(context=ros.context, parameter_overrides=[
            Parameter("output", value=str(tmp_path / "r.mcap")), Parameter("split_size_mb", value=10.0)])
    from riser_monitor.nodes.record import default_output
    assert default_output("/riser_a").startswith("riser_riser_a_2") and default_output("/") != \
        default_output("/riser_b")                    # two risers' recorders in one directory
    kept = tmp_path / "run1.mcap"
    kept.write_bytes(b"an earlier recording")
    rec = _recorder(ros, kept, topics=["platform/heave"])
    assert rec.current_path == str(tmp_path / "run1_retry1.mcap") and rec.writer is not None
    rec.close()
    assert kept.read_bytes() == b"an earlier recording"


def test_unwritable_output_is_reported_the_node_keeps_running_and_recording_resumes(ros, tmp_path):
    from rclpy.qos import qos_profile_sensor_data
    if not os.path.exists("/dev/full"):
        pytest.skip("no /dev/full")
    target = tmp_path / "full.mcap"
    target.symlink_to("/dev/full")  # every write: ENOSPC
    rec = _recorder(ros, target, flush_period_s=0.05, retry_period_s=2.0, topics=["platform/heave"])
    assert "No space left on device" in rec.failed_reason and rec.writer is None
    node = ros.create_node("heave_source")
    seen = ros.collect(node, type(_heave_msg(0)), "platform/heave", qos_profile_sensor_data)
    pub = node.create_publisher(type(_heave_msg(0)), "platform/heave", qos_profile_sensor_data)
    assert ros.spin_until(lambda: pub.get_subscription_count() >= 2, 10.0)
    for i in range(10):
        pub.publish(_heave_msg(i))
        ros.spin_for(0.02)
    assert ros.spin_until(lambda: rec.received == 10, 5.0)
    assert rec.dropped == 10 and rec.written == 0
    # the retry opens a new bag beside the broken one; recording resumes
    assert ros.spin_until(lambda: rec.writer is not None, 5.0)
    for i in range(10, 20):
        pub.publish(_heave_msg(i))
        ros.spin_for(0.02)
    assert ros.spin_until(lambda: len(seen) == 20 and rec.written == 10, 5.0)  # the other node went on
    rec.close()
    r = BagReader(tmp_path / "full_retry1.mcap")
    dec = r.decoder("/platform/heave")
    assert [dec(m.data).point.z for m in r.messages()] == [_heave_msg(i).point.z for i in range(10, 20)]


def test_a_full_disk_episode_is_logged_once_and_leaves_no_empty_retry_files(ros, tmp_path):
    """Issue 17: retries on a disk that stays full must not leave 0-byte files nor repeat the
    error on every retry (each retry file here is /dev/full: ENOSPC at the first write)."""
    if not os.path.exists("/dev/full"):
        pytest.skip("no /dev/full")
    target = tmp_path / "full.mcap"
    for name in ("full.mcap", "full_retry1.mcap", "full_retry2.mcap", "full_retry3.mcap"):
        (tmp_path / name).symlink_to("/dev/full")
    rec = _recorder(ros, target, flush_period_s=0.05, retry_period_s=0.1, topics=["platform/heave"])
    # three retries fail on the still-full disk, the fourth file opens
    assert ros.spin_until(lambda: rec.writer is not None, 10.0), rec.failed_reason
    assert rec.errors_logged == 1
    assert sorted(Path(p).name for p in rec.removed_empty) == [
        "full_retry1.mcap", "full_retry2.mcap", "full_retry3.mcap"]
    assert not any((tmp_path / f"full_retry{k}.mcap").exists() for k in (1, 2, 3))
    assert (tmp_path / "full.mcap").is_symlink()          # the first target is the user's: kept
    rec.close()
    assert (tmp_path / "full_retry4.mcap").is_file()


def test_disk_full_while_recording_keeps_the_process_alive_and_what_was_flushed(ros, tmp_path):
    """A file-size limit (RLIMIT_FSIZE, EFBIG) stands in for a disk that fills up mid-recording."""

    from rclpy.qos import qos_profile_sensor_data

    out = tmp_path / "limited.mcap"
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT / "riser_monitor"), env.get("PYTHONPATH", "")])
    # the limit is set by a tiny exec wrapper, not preexec_fn (unsafe in this multithreaded process)
    wrapper = ("import os, resource, signal, sys; signal.signal(signal.SIGXFSZ, signal.SIG_IGN); "
               "resource.setrlimit(resource.RLIMIT_FSIZE, (6000, 6000)); os.execv(sys.executable, [sys.executable, *sys.argv[1:]])")
    cmd = [sys.executable, "-c", wrapper, "-m", "riser_monitor.nodes.record", "--ros-args", "-p", f"output:={out}",
           "-p", "flush_period_s:=0.1", "-p", "compression:=none", "-p", "retry_period_s:=600.0",
           "-p", "topics:=[platform/heave]"]
    proc = subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, cwd=ROOT,
                            text=True)
    try:
        node = ros.create_node("heave_source")
        pub = node.create_publisher(type(_heave_msg(0)), "platform/heave", qos_profile_sensor_data)
        assert ros.spin_until(lambda: pub.get_subscription_count() >= 1, 20.0)
        for i in range(200):
            pub.publish(_heave_msg(i))
            ros.spin_for(0.01)
        ros.spin_for(0.5)
        assert proc.poll() is None  # still running after the error
        proc.send_signal(signal.SIGTERM)
        output, _ = proc.communicate(timeout=15)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 0
    assert "File too large" in output and "keeps running" in output
    r = BagReader(out)
    assert r.truncated
    zs = [r.decoder("/platform/heave")(m.data).point.z for m in r.messages()]
    assert 0 < len(zs) < 200
    assert zs == [_heave_msg(i).point.z for i in range(len(zs))]  # a clean prefix


def test_replay_keeps_recorded_timing_scaled_by_rate_and_publishes_clock(ros, tmp_path):
    from rclpy.parameter import Parameter
    from rclpy.serialization import serialize_message
    from rosgraph_msgs.msg import Clock

    from riser_monitor.nodes.replay import ReplayNode
    bag = tmp_path / "timed.mcap"
    t0 = 1_700_000_000_000_000_000
    with BagWriter(bag) as w:
        w.add_topic("/platform/heave", "geometry_msgs/msg/PointStamped")
        for i in range(21):  # 0.1 s apart in bag time: 2.0 s of bag
            w.write("/platform/heave", serialize_message(_heave_msg(i)), log_time_ns=t0 + i * 100_000_000)
    node = ros.create_node("listener")
    arrivals, clocks = [], []
    node.create_subscription(type(_heave_msg(0)), "/platform/heave",
                             lambda m: arrivals.append((time.monotonic(), m.point.z)), DEEP_BEST_EFFORT)
    node.create_subscription(Clock, "/clock", lambda m: clocks.append(m.clock.sec * 10**9 + m.clock.nanosec), 10)
    rp = ros.adopt(ReplayNode(context=ros.context, parameter_overrides=[
        Parameter("bag", value=str(bag)), Parameter("rate", value=4.0), Parameter("clock", value=True),
        Parameter("clock_rate_hz", value=50.0), Parameter("start_delay_s", value=1.0)]))
    assert ros.spin_until(lambda: rp.done.is_set() and len(arrivals) == 21, 10.0), len(arrivals)
    assert [z for _, z in arrivals] == [_heave_msg(i).point.z for i in range(21)]
    span = arrivals[-1][0] - arrivals[0][0]
    # 2 s of bag at rate 4 = 0.5 s: never faster; slower only by scheduling stalls (bound loose
    # enough for a loaded machine, tight enough to catch a replay that ignores the rate: 2 s)
    assert 0.5 - 0.05 <= span < 1.5
    assert clocks and clocks == sorted(clocks)
    assert t0 <= clocks[0] and clocks[-1] <= t0 + 2_100_000_000


def test_replay_and_offline_refuse_bad_bags_with_a_clear_message(ros, tmp_path, capsys):
    from rclpy.parameter import Parameter
    from rclpy.serialization import serialize_message
    from riser_msgs.msg import RegimeAlarm

    from riser_monitor.nodes import replay
    junk = tmp_path / "junk.mcap"
    junk.write_bytes(b"\x00" * 100)
    no_heave = tmp_path / "alarms_only.mcap"
    with BagWriter(no_heave) as w:
        w.add_topic("/riser/alarm", "riser_msgs/msg/RegimeAlarm")
        w.write("/riser/alarm", serialize_message(RegimeAlarm()), log_time_ns=1)
    unknown = tmp_path / "unknown_type.mcap"
    with BagWriter(unknown) as w:
        w.add_topic("/platform/heave", "geometry_msgs/msg/PointStamped")
        w.add_topic("/x", "not_a_pkg/msg/Thing", definition="float64 x\n")
        w.write("/platform/heave", serialize_message(_heave_msg(0)), log_time_ns=1)
        w.write("/x", b"\0\1\0\0" + b"\0" * 8, log_time_ns=2)

    for path, pattern in ((junk, "not an MCAP file"), (no_heave, "no heave topic")):
        with pytest.raises(BagError, match=pattern):
            replay.ReplayNode(context=ros.context, parameter_overrides=[Parameter("bag", value=str(path))])
        with pytest.raises(SystemExit) as exc:
            replay.main(["--offline", "--no-progress", str(path)])
        assert exc.value.code == 2
        err = capsys.readouterr().err
        assert "replay: error:" in err and pattern in err and len(err.strip().splitlines()) == 1
    with pytest.raises(UndecodableTypeError, match="not_a_pkg/msg/Thing"):
        replay.ReplayNode(context=ros.context, parameter_overrides=[Parameter("bag", value=str(unknown))])


def test_truncated_bag_replays_up_to_the_cut_with_a_warning(ros, tmp_path):
    from rclpy.parameter import Parameter
    from rclpy.serialization import serialize_message

    from riser_monitor.bag.writer import WriterOptions
    from riser_monitor.nodes.replay import ReplayNode
    full = tmp_path / "full.mcap"
    with BagWriter(full, WriterOptions(chunk_size_bytes=600, flush_period_s=0)) as w:
        w.add_topic("/platform/heave", "geometry_msgs/msg/PointStamped")
        for i in range(60):
            w.write("/platform/heave", serialize_message(_heave_msg(i)), log_time_ns=1_000 + i * 20_000_000)
    data = full.read_bytes()
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(data[: len(data) // 2])
    expected = [m.log_time_ns for m in BagReader(cut).messages()]
    assert 0 < len(expected) < 60

    node = ros.create_node("listener")
    got = ros.collect(node, type(_heave_msg(0)), "/platform/heave", DEEP_BEST_EFFORT)
    rp = ros.adopt(ReplayNode(context=ros.context, parameter_overrides=[
        Parameter("bag", value=str(cut)), Parameter("rate", value=2.0)]))
    assert rp.reader.truncated and "truncated" in rp.reader.warnings[0]
    assert ros.spin_until(lambda: rp.done.is_set() and len(got) == len(expected), 10.0)
    assert [m.point.z for m in got] == [_heave_msg(i).point.z for i in range(len(expected))]


def test_a_damaged_chunk_is_one_error_line_offline_and_a_failed_exit_live(ros, tmp_path, capsys):
    """The index is whole, a chunk in the middle does not decompress: offline, one line and exit
    2; the live replay publishes up to it, says why it stopped and exits 1 (not 0)."""
    from rclpy.serialization import serialize_message

    from riser_monitor.bag.writer import WriterOptions
    from riser_monitor.nodes import replay
    bag = tmp_path / "damaged.mcap"
    with BagWriter(bag, WriterOptions(chunk_size_bytes=4000, flush_period_s=0)) as w:
        w.add_topic("/platform/heave", "geometry_msgs/msg/PointStamped")
        for i in range(2000):
            w.write("/platform/heave", serialize_message(_heave_msg(i)), log_time_ns=1_000 + i * 20_000_000)
    from mcap.reader import make_reader
    with open(bag, "rb") as fh:
        chunks = make_reader(fh).get_summary().chunk_indexes
    ci = chunks[len(chunks) // 2]
    data = bytearray(bag.read_bytes())
    mid = ci.chunk_start_offset + ci.chunk_length // 2
    data[mid:mid + 32] = bytes(b ^ 0xFF for b in data[mid:mid + 32])   # inside a compressed chunk
    bag.write_bytes(bytes(data))
    earlier = tmp_path / "analysis.mcap"
    earlier.write_bytes(b"an earlier analysis")
    with pytest.raises(SystemExit) as exc:     # (not a bag: refused before anything is read)
        replay.main(["--offline", "--no-progress", str(bag), "--output", str(earlier)])
    assert exc.value.code == 2 and earlier.read_bytes() == b"an earlier analysis"
    capsys.readouterr()
    with pytest.raises(SystemExit) as exc:
        replay.main(["--offline", "--no-progress", str(bag)])
    assert exc.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "is corrupt after" in err[0]
    from riser_monitor.bag.offline import analyze_bag
    good = tmp_path / "good_analysis.mcap"
    analyze_bag(BAGS / "stable.mcap", output=good, progress=False)
    before = good.read_bytes()
    with pytest.raises(BagError, match="is corrupt after"):
        analyze_bag(bag, output=good, progress=False)          # an earlier output of ours
    assert good.read_bytes() == before and not list(tmp_path.glob("*.partial.mcap"))
    assert replay.main([str(bag), "--rate", "1000", "--delay", "0"]) == 1
    from rclpy.parameter import Parameter
    with pytest.raises(ValueError, match="skips the whole bag"):       # nothing would be played
        replay.ReplayNode(context=ros.context, parameter_overrides=[
            Parameter("bag", value=str(bag)), Parameter("start_offset_s", value=99999.0)])


@pytest.mark.parametrize("argv, words", [
    (["--offline", "BAG", "--rate", "3"], "--rate: ROS replay options, not for --offline"),
    (["BAG", "--output", "x.mcap"], "--output: offline analysis options, they need --offline"),
    (["BAG", "--start-offset", "nan"], "--start-offset must be >= 0 and finite"),
])
def test_replay_options_of_the_other_mode_or_out_of_range_are_refused(argv, words, capsys):
    from riser_monitor.nodes import replay
    bag = str(BAGS / "stable.mcap")
    with pytest.raises(SystemExit) as exc:
        replay.main([bag if a == "BAG" else a for a in argv])
    assert exc.value.code == 2 and words in capsys.readouterr().err


def test_ros_parameters_of_the_replay_are_not_overridden_by_the_command_line_defaults(tmp_path):
    """`replay BAG --ros-args -p rate:=1000.0` plays at 1000 (the CLI's defaults no longer win)."""
    env = dict(os.environ, ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST")
    proc = subprocess.run([sys.executable, "-m", "riser_monitor.nodes.replay", str(BAGS / "stable.mcap"),
                           "--ros-args", "-p", "rate:=1000.0", "-p", "start_delay_s:=0.0",
                           "-p", "start_offset_s:=200.0"],
                          capture_output=True, text=True, timeout=120, env=env, cwd=ROOT)
    assert proc.returncode == 0, proc.stderr
    assert "at rate 1000" in proc.stderr and "replay finished" in proc.stderr


# ------------------------------------------------------------------ sample bags, live nodes
BAGS = ROOT / "bags"
_MANIFEST = (json.loads((BAGS / "manifest.json").read_text())
             if (BAGS / "manifest.json").exists() else {})
SAMPLE_BAGS = sorted(n for n, e in _MANIFEST.items() if (BAGS / e["file"]).exists())
LEVEL_NAMES = {0: "ok", 1: "warn", 2: "alarm", 3: "critical", 4: "stale"}
REPLAY_RATE = 25.0          # the fastest replay (what an idle machine gets)
MIN_REPLAY_RATE = 2.0
RATE_HEADROOM = 0.5         # replay at half the rate the chain can judge this bag on this machine


def replay_rate(duration_s: float, offline_wall_s: float) -> float:
    """A replay rate the live nodes can keep up with: RATE_HEADROOM x the offline chain's own
    real-time factor on this bag (measured just before), within [MIN_REPLAY_RATE, REPLAY_RATE]."""
    return min(REPLAY_RATE, max(MIN_REPLAY_RATE, RATE_HEADROOM * duration_s / max(offline_wall_s, 1e-9)))


@pytest.mark.skipif(not SAMPLE_BAGS, reason="no sample bags (run bags/generate.py)")
@pytest.mark.parametrize("name", SAMPLE_BAGS)
def test_replaying_a_sample_bag_drives_the_live_nodes_to_its_verdict(ros, name):
    """Heave + /clock from the bag into fresh live nodes (use_sim_time), faster than real time:
    the alarm they reach is the one recorded for the scenario, and the offline pipeline agrees.

    The rate is physical, not a constant: the live nodes share one single-threaded executor,
    and a replay faster than the chain can judge makes it fall behind, the best-effort heave
    queue overflow and the record lose seconds of samples at a time.  The sea-state estimator
    then rightly refuses the record (a Welch segment holding a gap > sea_state.gap_s is left
    out; seen at 25x on a loaded machine: "every Welch segment holds a gap", the random-sea
    verdict gone), so the test would measure the machine.  The offline chain's real-time
    factor on the same bag, measured first, bounds what the live nodes can sustain; the
    replay runs at half of it, at most 25x (harmonic bags, idle machine: as before).

    (The full alarm sequence live vs offline is compared in test_offline_analysis.py against
    the lock-step recording, where no sample is dropped.)"""
    from rclpy.parameter import Parameter
    from riser_msgs.msg import RegimeAlarm

    from riser_monitor.bag.offline import analyze_bag
    from riser_monitor.nodes.alarm import AlarmNode
    from riser_monitor.nodes.heave_estimator import HeaveEstimatorNode
    from riser_monitor.nodes.replay import ReplayNode
    from riser_monitor.nodes.simulator import SimulatorNode
    from riser_monitor.nodes.stability import StabilityNode

    entry = _MANIFEST[name]
    bag = BAGS / entry["file"]
    t0 = time.perf_counter()
    offline = analyze_bag(bag, progress=False)
    rate = replay_rate(entry["duration_s"], time.perf_counter() - t0)
    sim = [Parameter("use_sim_time", value=True)]
    for cls in (HeaveEstimatorNode, StabilityNode, SimulatorNode, AlarmNode):
        ros.adopt(cls(context=ros.context, parameter_overrides=list(sim)))
    probe = ros.create_node("alarm_probe")
    alarms = ros.collect(probe, RegimeAlarm, "riser/alarm")
    rp = ros.adopt(ReplayNode(context=ros.context, parameter_overrides=[
        Parameter("bag", value=str(bag)), Parameter("topics", value=["/platform/heave"]),
        Parameter("rate", value=rate), Parameter("clock", value=True),
        Parameter("clock_rate_hz", value=4.0 * rate), Parameter("start_delay_s", value=1.0)]))
    assert ros.spin_until(rp.done.is_set, entry["duration_s"] / rate * 3 + 30.0)
    ros.spin_for(0.5)
    assert alarms, "no alarm from the live nodes"
    final = alarms[-1]
    expected = entry["live_final_alarm"]
    assert (LEVEL_NAMES[final.level], final.regime_label) == (expected["level"], expected["regime"]), \
        f"at {rate:.1f}x: {final.reason}"
    if entry["paper_regime"]:
        assert final.regime_label == entry["paper_regime"]
    assert (offline.final_level, offline.final_regime) == (LEVEL_NAMES[final.level], final.regime_label)
    # even so a shared machine may stall the single-threaded executor and drop a few
    # best-effort heave samples (sensor-data QoS, as from a real sensor); the verdict above must
    # hold regardless, so how many arrived is not asserted (it measures the machine, not the code)
