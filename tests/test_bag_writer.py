"""The bag layer alone (no ROS graph): rosbag2-compatible MCAP out, the same messages back.

Messages are serialized to CDR by an independent implementation (the ``rosbags`` typestore),
written with :class:`riser_monitor.bag.writer.BagWriter` and read back three ways: with
``rosbags`` ``AnyReader`` (types registered from the embedded .msg text), with ``mcap`` +
``mcap_ros2``'s decoder, and with our own :class:`~riser_monitor.bag.reader.BagReader`.
"""
from __future__ import annotations

import os
import shutil
from pathlib import Path

import pytest
import yaml
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
from rosbags.highlevel import AnyReader
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

from riser_monitor.bag.qos import QosRecord, parse_profiles, serialize_profiles
from riser_monitor.bag.reader import (BagReader, MissingTopicError, NotMcapError,
                                      UndecodableTypeError, UnsupportedBagError)
from riser_monitor.bag.schema import DELIMITER, DefinitionSource, msg_dependencies
from riser_monitor.bag.writer import BagWriter, WriterOptions

ROOT = Path(__file__).resolve().parents[1]
INSTALLED = ROOT / "ros2_ws" / "install" / "riser_msgs" / "share" / "riser_msgs"
RISER_SHARE = INSTALLED if (INSTALLED / "msg").is_dir() else ROOT / "riser_msgs"
RISER_TYPES = ["HeaveEstimate", "StabilityAssessment", "RiserState", "RegimeAlarm"]
T0_NS = 1_750_000_000_000_000_000


@pytest.fixture(scope="module")
def definitions() -> DefinitionSource:
    return DefinitionSource(share_dirs={"riser_msgs": RISER_SHARE})


@pytest.fixture(scope="module")
def typestore(definitions):
    """rosbags' Jazzy store plus riser_msgs registered from the .msg text we embed."""
    ts = get_typestore(Stores.ROS2_JAZZY)
    for t in RISER_TYPES:
        name = f"riser_msgs/msg/{t}"
        ts.register(get_types_from_msg(definitions.full_text(name), name))
    return ts


def _heave(ts, i: int):
    T = ts.types
    return T["geometry_msgs/msg/PointStamped"](
        header=T["std_msgs/msg/Header"](stamp=T["builtin_interfaces/msg/Time"](sec=i // 10, nanosec=(i % 10) * 100_000_000),
                                        frame_id="platform"),
        point=T["geometry_msgs/msg/Point"](x=0.0, y=0.0, z=3.0 * (i % 7) - 9.0))


def _alarm(ts, i: int):
    T = ts.types
    return T["riser_msgs/msg/RegimeAlarm"](
        header=T["std_msgs/msg/Header"](stamp=T["builtin_interfaces/msg/Time"](sec=i, nanosec=0), frame_id="riser"),
        level=i % 4, regime=i % 6, regime_label=f"regime {i}", amplitude_m=0.5 * i, frequency_rad_s=1.6,
        max_bending_stress_pa=1e6 * i, yield_stress_pa=4.5e8, stress_utilization=1e6 * i / 4.5e8,
        max_multiplier=1.0 + 0.01 * i, level_since_s=float(i), reason="ok" if i % 2 else "ünïcode reason")


def _write_sample(path, ts, definitions, n_heave=300, n_alarm=30, options=None) -> dict:
    """Write heave at 10 Hz and alarms at 1 Hz; return {topic: [(log_ns, cdr), ...]}."""
    written = {"/platform/heave": [], "/riser/alarm": []}
    with BagWriter(path, options or WriterOptions(), definitions=definitions) as w:
        w.add_topic("/platform/heave", "geometry_msgs/msg/PointStamped",
                    offered_qos=[QosRecord(reliability="best_effort", depth=5)])
        w.add_topic("/riser/alarm", "riser_msgs/msg/RegimeAlarm",
                    offered_qos=[QosRecord(durability="transient_local", depth=1)])
        for i in range(n_heave):
            t = T0_NS + i * 100_000_000
            data = bytes(ts.serialize_cdr(_heave(ts, i), "geometry_msgs/msg/PointStamped"))
            w.write("/platform/heave", data, log_time_ns=t + 1000, publish_time_ns=t, sequence=i)
            written["/platform/heave"].append((t + 1000, data))
            if i % 10 == 0 and i // 10 < n_alarm:
                data = bytes(ts.serialize_cdr(_alarm(ts, i // 10), "riser_msgs/msg/RegimeAlarm"))
                w.write("/riser/alarm", data, log_time_ns=t + 2000, publish_time_ns=t + 1500)
                written["/riser/alarm"].append((t + 2000, data))
    return written


# ----------------------------------------------------------------------------- schema text
#: riser_msgs types that hold another riser_msgs message
NESTED = {"StabilityAssessment": ("SeaResponse",)}


def test_schema_is_the_raw_msg_text_with_dependencies_appended_as_rosbag2_does(definitions):
    """rosbag2's full definition: top-level .msg text, then per dependency 80 '=' + 'MSG: name'."""
    header = (Path(definitions.share_dir("std_msgs")) / "msg" / "Header.msg").read_text()
    time_ = (Path(definitions.share_dir("builtin_interfaces")) / "msg" / "Time.msg").read_text()
    for t in RISER_TYPES:
        own = (RISER_SHARE / "msg" / f"{t}.msg").read_text()
        # a nested message of the package (StabilityAssessment.sea_response) sorts first
        nested = "".join(DELIMITER + f"MSG: riser_msgs/{d}\n" + (RISER_SHARE / "msg" / f"{d}.msg").read_text()
                         + "\n" for d in NESTED.get(t, ()))
        expected = (own + "\n" + nested + DELIMITER + "MSG: std_msgs/Header\n" + header
                    + "\n" + DELIMITER + "MSG: builtin_interfaces/Time\n" + time_)
        assert definitions.full_text(f"riser_msgs/msg/{t}") == expected
    # several dependencies: visited depth-first in std::set (lexicographic) order, each once
    assert definitions.dependency_names("geometry_msgs/msg/PointStamped") == [
        "geometry_msgs/Point", "std_msgs/Header", "builtin_interfaces/Time"]
    assert msg_dependencies("Header h\nfloat64[] x  # Foo y\nuint8 K=1\n", "std_msgs") == ["std_msgs/Header"]


@pytest.mark.parametrize("t", RISER_TYPES)
def test_schema_text_gives_the_rosidl_type_hash(definitions, t):
    """Parsed by rosbags, the embedded text hashes (RIHS01) to the hash rosidl generated.

    The hash covers every field name and type of the message and its dependencies, so the text
    is complete and faithful to the rosidl definition.
    """
    name = f"riser_msgs/msg/{t}"
    ts = get_typestore(Stores.EMPTY)
    ts.register(get_types_from_msg(definitions.full_text(name), name))
    rosidl_hash = definitions.type_hash(name)
    assert rosidl_hash.startswith("RIHS01_")
    assert ts.hash_rihs01(name) == rosidl_hash


def test_schema_fields_match_the_generated_python_message(definitions):
    msg = pytest.importorskip("riser_msgs.msg", reason="riser_msgs not built/sourced")
    if not hasattr(msg, "RegimeAlarm"):  # the source folder seen as a namespace package
        pytest.skip("riser_msgs not built/sourced")
    for t in RISER_TYPES:
        name = f"riser_msgs/msg/{t}"
        ts = get_typestore(Stores.EMPTY)
        ts.register(get_types_from_msg(definitions.full_text(name), name))
        ours = [f[0] for f in ts.fielddefs[name][1]]
        assert ours == list(getattr(msg, t).get_fields_and_field_types())


# ------------------------------------------------------------------------------ round trip
def test_round_trip_rosbags_mcap_and_our_reader_agree(tmp_path, typestore, definitions):
    path = tmp_path / "round.mcap"
    written = _write_sample(path, typestore, definitions)

    # 1. rosbags AnyReader, custom types from the embedded .msg text only
    with AnyReader([path]) as ar:
        got = {}
        for conn, t_ns, raw in ar.messages():
            got.setdefault(conn.topic, []).append((t_ns, bytes(raw), ar.deserialize(raw, conn.msgtype)))
        qos = {c.topic: c.ext.offered_qos_profiles for c in ar.connections}
    for topic, items in written.items():
        assert [(t, d) for t, d, _ in got[topic]] == items
    alarms = [m for _, _, m in got["/riser/alarm"]]
    assert [a.reason for a in alarms[:2]] == ["ünïcode reason", "ok"]
    assert alarms[5].max_bending_stress_pa == 5e6 and alarms[5].level == 1
    assert [m.point.z for _, _, m in got["/platform/heave"][:3]] == [-9.0, -6.0, -3.0]
    assert qos["/platform/heave"][0].depth == 5
    assert qos["/platform/heave"][0].reliability.name == "BEST_EFFORT"
    assert qos["/riser/alarm"][0].durability.name == "TRANSIENT_LOCAL"

    # 2. mcap + mcap_ros2 (a third CDR implementation), log-time order
    with open(path, "rb") as fh:
        reader = make_reader(fh, decoder_factories=[DecoderFactory()])
        header, summary = reader.get_header(), reader.get_summary()
        decoded = {}
        for schema, channel, message, obj in reader.iter_decoded_messages(log_time_order=True):
            decoded.setdefault(channel.topic, []).append((message, obj))
    assert header.profile == "ros2"
    assert {s.encoding for s in summary.schemas.values()} == {"ros2msg"}
    assert {c.message_encoding for c in summary.channels.values()} == {"cdr"}
    assert summary.statistics.message_count == sum(len(v) for v in written.values())
    heave = decoded["/platform/heave"]
    assert [m.data for m, _ in heave] == [d for _, d in written["/platform/heave"]]
    assert [m.publish_time for m, _ in heave[:2]] == [T0_NS, T0_NS + 100_000_000]
    assert [m.sequence for m, _ in heave[:3]] == [0, 1, 2]
    assert heave[13][1].point.z == _heave(typestore, 13).point.z
    assert decoded["/riser/alarm"][3][1].regime_label == "regime 3"

    # 3. our reader (schema-driven decoding, no rclpy)
    r = BagReader(path)
    assert not r.truncated and not r.warnings
    assert r.topics["/riser/alarm"].type_name == "riser_msgs/msg/RegimeAlarm"
    dec = r.decoder("/platform/heave")
    ours = [m for m in r.messages(["/platform/heave"])]
    assert [(m.log_time_ns, m.data) for m in ours] == written["/platform/heave"]
    assert dec(ours[6].data).point.z == _heave(typestore, 6).point.z


def test_channels_carry_offered_qos_and_type_hash_and_file_carries_rosbag2_metadata(
        tmp_path, typestore, definitions):
    path = tmp_path / "meta.mcap"
    _write_sample(path, typestore, definitions, n_heave=20, n_alarm=2)
    with open(path, "rb") as fh:
        reader = make_reader(fh)
        summary = reader.get_summary()
        metadata = list(reader.iter_metadata())
    by_topic = {c.topic: c for c in summary.channels.values()}
    heave = by_topic["/platform/heave"]
    assert parse_profiles(heave.metadata["offered_qos_profiles"]) == [QosRecord(reliability="best_effort", depth=5)]
    assert heave.metadata["topic_type_hash"] == definitions.type_hash("geometry_msgs/msg/PointStamped")
    # rosbag2 version-9 YAML with strings for the policies and {sec, nsec} durations
    item = yaml.safe_load(heave.metadata["offered_qos_profiles"])[0]
    assert item["reliability"] == "best_effort" and item["history"] == "keep_last"
    assert item["deadline"] == {"sec": 9223372036, "nsec": 854775807}
    names = [m.name for m in metadata]
    assert names == ["rosbag2", "rosbag2"]  # declared at start, complete at close
    final = yaml.safe_load(metadata[-1].metadata["serialized_metadata"])
    assert final["version"] == 9 and final["storage_identifier"] == "mcap"
    assert final["message_count"] == 22
    counts = {t["topic_metadata"]["name"]: t["message_count"] for t in final["topics_with_message_count"]}
    assert counts == {"/platform/heave": 20, "/riser/alarm": 2}


def test_qos_yaml_round_trips_and_empty_list_is_empty_string():
    profiles = [QosRecord(), QosRecord(history="keep_all", reliability="best_effort",
                                       deadline_ns=1_500_000_000, durability="transient_local")]
    assert parse_profiles(serialize_profiles(profiles)) == profiles
    assert serialize_profiles([]) == ""
    with pytest.raises(ValueError, match="QosRecord.reliability"):
        QosRecord(reliability="sometimes")


# ----------------------------------------------------------------------------- crash safety
def test_file_cut_mid_chunk_reads_every_message_of_the_whole_chunks_before_the_cut(
        tmp_path, typestore, definitions):
    full = tmp_path / "full.mcap"
    written = _write_sample(full, typestore, definitions, n_heave=400, n_alarm=0,
                            options=WriterOptions(chunk_size_bytes=2048, flush_period_s=0))
    with open(full, "rb") as fh:
        chunks = sorted(make_reader(fh).get_summary().chunk_indexes, key=lambda c: c.chunk_start_offset)
    assert len(chunks) >= 5
    data = full.read_bytes()
    times = [t for t, _ in written["/platform/heave"]]
    for k in (0, 2, len(chunks) // 2, len(chunks) - 1):
        c = chunks[k]
        cut = c.chunk_start_offset + c.chunk_length // 2  # inside chunk k
        part = tmp_path / f"cut_{k}.mcap"
        part.write_bytes(data[:cut])
        r = BagReader(part)
        assert r.truncated and "truncated" in r.warnings[0]
        got = [m.log_time_ns for m in r.messages()]
        expected = [t for t in times if t <= (chunks[k - 1].message_end_time if k else -1)]
        assert got == expected, f"cut inside chunk {k}"


def test_a_damaged_chunk_is_an_error_in_a_whole_file_and_in_a_cut_one_never_data(
        tmp_path, typestore, definitions):
    """A cut is where a recorder died; a damaged chunk before it is not a cut: its messages
    must not be read as data (a footerless file used to read them unchecked)."""
    from riser_monitor.bag.reader import CorruptBagError
    full = tmp_path / "full.mcap"
    written = _write_sample(full, typestore, definitions, n_heave=400, n_alarm=0,
                            options=WriterOptions(chunk_size_bytes=2048, flush_period_s=0))
    with open(full, "rb") as fh:
        chunks = sorted(make_reader(fh).get_summary().chunk_indexes, key=lambda c: c.chunk_start_offset)
    c = chunks[2]
    data = bytearray(full.read_bytes())
    mid = c.chunk_start_offset + c.chunk_length // 2
    data[mid:mid + 16] = bytes(b ^ 0xFF for b in data[mid:mid + 16])
    cut_at = chunks[-2].chunk_start_offset + chunks[-2].chunk_length // 2
    times = [t for t, _ in written["/platform/heave"]]
    before = [t for t in times if t <= chunks[1].message_end_time]
    for name, raw in (("damaged.mcap", data), ("damaged_cut.mcap", data[:cut_at])):
        path = tmp_path / name
        path.write_bytes(bytes(raw))
        r = BagReader(path)
        got = []
        with pytest.raises(CorruptBagError, match="is corrupt after .*CRCValidationError"):
            for m in r.messages():
                got.append(m.log_time_ns)
        assert got == before, name
        assert not r.warnings, name       # not reported as a cut


def test_unflushed_writer_file_is_readable_up_to_the_last_flush(tmp_path, typestore, definitions):
    """A writer that is never closed (as after SIGKILL) leaves what it flushed."""
    path = tmp_path / "killed.mcap"
    w = BagWriter(path, WriterOptions(chunk_size_bytes=1 << 20, flush_period_s=0), definitions=definitions)
    w.add_topic("/platform/heave", "geometry_msgs/msg/PointStamped")
    for i in range(50):
        w.write("/platform/heave", bytes(typestore.serialize_cdr(_heave(typestore, i), "geometry_msgs/msg/PointStamped")),
                log_time_ns=T0_NS + i)
        if i == 29:
            w.flush()
    snapshot = tmp_path / "snapshot.mcap"
    shutil.copyfile(path, snapshot)  # the bytes on disk at "kill" time
    w.close()
    r = BagReader(snapshot)
    assert r.truncated
    assert [m.log_time_ns - T0_NS for m in r.messages()] == list(range(30))
    assert r.rosbag2_metadata()[0]["version"] == 9  # declared before the first chunk


# -------------------------------------------------------------------------------- splitting
def test_split_by_size_and_by_duration_gives_a_rosbag2_directory(tmp_path, typestore, definitions):
    bag = tmp_path / "by_size"
    written = _write_sample(bag, typestore, definitions, n_heave=600, n_alarm=60,
                            options=WriterOptions(split_size_bytes=8192, chunk_size_bytes=2048))
    files = sorted(bag.glob("*.mcap"))
    assert len(files) >= 3
    # fixed cost of a file (header, schemas, metadata, summary): a bag of one message each
    one = _write_sample(tmp_path / "one.mcap", typestore, definitions, n_heave=1, n_alarm=1)
    assert one
    overhead = (tmp_path / "one.mcap").stat().st_size
    for f in files:  # every piece is a complete standalone file, split near the limit
        assert f.stat().st_size < 8192 + 2048 + overhead
        assert not BagReader(f).truncated
    meta = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert meta["version"] == 9 and len(meta["relative_file_paths"]) == len(files)
    assert meta["message_count"] == 660
    with AnyReader([bag]) as ar:  # rosbags reads the directory through metadata.yaml
        got = [(c.topic, t, bytes(raw)) for c, t, raw in ar.messages()]
    assert sorted((t, d) for topic, t, d in got if topic == "/riser/alarm") == written["/riser/alarm"]
    assert len(got) == 660

    bag = tmp_path / "by_time"
    _write_sample(bag, typestore, definitions, n_heave=600, n_alarm=0,
                  options=WriterOptions(split_duration_s=20.0))
    r = BagReader(bag)
    assert len(r.files) == 3  # 60 s of log time in 20 s pieces
    for f in r.files:
        one = BagReader(f)
        assert one.duration_s < 20.0
    assert r.message_count == 600


def test_options_are_validated_with_the_field_named(tmp_path):
    with pytest.raises(ValueError, match="chunk_size_bytes"):
        WriterOptions(chunk_size_bytes=0)
    with pytest.raises(ValueError, match="split_size_bytes"):
        WriterOptions(split_size_bytes=10)
    with pytest.raises(ValueError, match="directory bag"):
        BagWriter(tmp_path / "x.mcap", WriterOptions(split_duration_s=5.0))


# ----------------------------------------------------------------------------- bad outputs
def test_unwritable_path_and_full_disk_raise_oserror(tmp_path, definitions, typestore):
    blocker = tmp_path / "a_file"
    blocker.write_text("not a directory")
    with pytest.raises(OSError):
        BagWriter(blocker / "bag.mcap", definitions=definitions)
    if not os.path.exists("/dev/full"):
        pytest.skip("no /dev/full")
    full = tmp_path / "full.mcap"
    full.symlink_to("/dev/full")
    with pytest.raises(OSError) as err:
        w = BagWriter(full, definitions=definitions)
        w.add_topic("/platform/heave", "geometry_msgs/msg/PointStamped")
        for i in range(10):
            w.write("/platform/heave", b"\0" * 64, log_time_ns=T0_NS + i)
        w.close()
    assert err.value.errno == 28  # ENOSPC


# ---------------------------------------------------------------------------- refusals
def test_reader_refuses_non_mcap_non_ros2_and_undecodable(tmp_path, definitions):
    junk = tmp_path / "junk.mcap"
    junk.write_bytes(b"this is not an mcap file at all" * 4)
    with pytest.raises(NotMcapError, match="not an MCAP file"):
        BagReader(junk)

    from mcap.writer import Writer
    other = tmp_path / "other.mcap"
    with open(other, "wb") as fh:
        w = Writer(fh)
        w.start(profile="protobuf")
        w.finish()
    with pytest.raises(UnsupportedBagError, match="profile"):
        BagReader(other)

    broken = tmp_path / "broken.mcap"
    with BagWriter(broken, definitions=definitions) as w:
        w.add_topic("/platform/heave", "geometry_msgs/msg/PointStamped",
                    definition="std_msgs/Header header\nNotAType point\n")
        w.write("/platform/heave", b"\0\1\0\0" + b"\0" * 40, log_time_ns=T0_NS)
    r = BagReader(broken)
    first = next(r.messages())
    with pytest.raises(UndecodableTypeError, match="geometry_msgs/msg/PointStamped"):
        r.decoder("/platform/heave")(first.data)
    with pytest.raises(MissingTopicError, match="no topic '/nope'"):
        r.require_topic("/nope")


def test_bag_layer_imports_no_rclpy():
    """physics <- bag <- nodes: the writer, reader and offline analysis work without ROS."""
    import subprocess
    import sys
    code = ("import sys; import riser_monitor.bag.writer, riser_monitor.bag.reader, "
            "riser_monitor.bag.offline, riser_monitor.bag.schema, riser_monitor.bag.qos; "
            "print('rclpy' in sys.modules)")
    env = dict(os.environ, PYTHONPATH=str(ROOT / "riser_monitor"))
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=60)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip().splitlines()[-1] == "False"


def test_an_existing_recording_is_never_overwritten(tmp_path, definitions):
    path = tmp_path / "kept.mcap"
    path.write_bytes(b"earlier recording")
    with pytest.raises(FileExistsError, match="not overwriting"):
        BagWriter(path, definitions=definitions).add_topic("/platform/heave", "geometry_msgs/msg/PointStamped")
    assert path.read_bytes() == b"earlier recording"
    with BagWriter(path, definitions=definitions, overwrite=True) as w:  # derived outputs may be replaced
        w.add_topic("/platform/heave", "geometry_msgs/msg/PointStamped")
    assert path.read_bytes()[:8] != b"earlier "
