"""``record``: write the suite's topics to a rosbag2-compatible MCAP bag.

Subscribes with raw subscriptions (``create_subscription(..., raw=True)``), so the CDR bytes
are stored exactly as received; log time = receive time, publish time = the publisher's source
timestamp (both ns since the epoch, from rmw's message info).  A topic is subscribed as soon as
it has a publisher, with the QoS adapted to the publishers' offers as ``ros2 bag record`` does
(reliable only if every publisher is reliable, transient-local only if every publisher is),
and those offers are written to the channel's ``offered_qos_profiles``.  File format, chunking
and splitting: :mod:`riser_monitor.bag.writer`.

I/O errors (unwritable path, disk full) are logged once per episode (until recording works
again; the same kind of error on the next retry file is not logged again), with the path and
the reason, the file is abandoned (what was flushed stays readable), messages are counted as
dropped, and a new bag is tried every ``retry_period_s``: the process, and a monitor hosting
this node in its executor, keeps running.  A retry file that got no message (the disk was
still full) is removed, so a long full-disk episode leaves no trail of empty files.

Use from another process's executor (the monitor)::

    from riser_monitor.nodes.record import RecorderNode
    recorder = RecorderNode(context=ctx, parameter_overrides=[Parameter("output", value="run1")])
    executor.add_node(recorder)
    ...
    recorder.destroy_node()     # finishes the bag (summary, footer, metadata.yaml)

Parameters (all read-only after start): ``output`` (bag directory, or a ``.mcap`` file when
not splitting; default ``riser_<UTC time>``), ``topics`` (names, relative ones resolve in the
node's namespace), ``types`` (``topic=pkg/msg/Type`` entries for topics without publishers yet;
the suite's own topics are known), ``split_size_mb``, ``split_duration_s``, ``chunk_size_kb``,
``flush_period_s``, ``compression``, ``fsync``, ``discovery_period_s``, ``retry_period_s``,
``use_node_clock`` (log time from the node clock, i.e. /clock under ``use_sim_time``).
"""
from __future__ import annotations

import importlib
import sys
import threading
import time
from datetime import datetime, timezone
from pathlib import Path

from rclpy.node import Node
from rcl_interfaces.msg import ParameterDescriptor
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from riser_monitor.bag import config as bag_config
from riser_monitor.bag.config import CONFIG_TOPIC, CONFIG_TYPE
from riser_monitor.bag.qos import profile_from_rclpy
from riser_monitor.bag.schema import DefinitionSource, normalize_type_name
from riser_monitor.bag.writer import BagWriter, WriterOptions
from riser_monitor.nodes._common import destroyed_on_failure

DEFAULT_TOPICS = ["platform/heave", "heave/estimate", "heave/sea_state", "riser/stability", "riser/state",
                  "riser/alarm", "riser/fatigue", "/diagnostics", CONFIG_TOPIC]
#: Types of the suite's own topics (relative names), so they need no graph lookup.
SUITE_TYPES = {
    "platform/heave": "geometry_msgs/msg/PointStamped",
    "heave/estimate": "riser_msgs/msg/HeaveEstimate",
    "heave/sea_state": "riser_msgs/msg/SeaState",
    "riser/stability": "riser_msgs/msg/StabilityAssessment",
    "riser/state": "riser_msgs/msg/RiserState",
    "riser/alarm": "riser_msgs/msg/RegimeAlarm",
    "riser/fatigue": "riser_msgs/msg/Fatigue",
    "/diagnostics": "diagnostic_msgs/msg/DiagnosticArray",
    CONFIG_TOPIC: CONFIG_TYPE,
}


def message_class(type_name: str):
    """Import the generated Python class of ``pkg/msg/Type``."""
    pkg, ns, typ = normalize_type_name(type_name).split("/")
    try:
        return getattr(importlib.import_module(f"{pkg}.{ns}"), typ)
    except (ImportError, AttributeError) as exc:
        raise LookupError(f"message type {type_name} is not available ({exc}); "
                          "is its package built and sourced?") from None


def adapt_qos(offers) -> QoSProfile:
    """The subscription QoS that matches every publisher (rosbag2 ``adapt_request_to_offers``)."""
    qos = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=100)
    if offers and all(p.reliability == ReliabilityPolicy.RELIABLE for p in offers):
        qos.reliability = ReliabilityPolicy.RELIABLE
    else:
        qos.reliability = ReliabilityPolicy.BEST_EFFORT
    if offers and all(p.durability == DurabilityPolicy.TRANSIENT_LOCAL for p in offers):
        qos.durability = DurabilityPolicy.TRANSIENT_LOCAL
    else:
        qos.durability = DurabilityPolicy.VOLATILE
    return qos


def default_output(namespace: str = "/") -> str:
    """``riser_<UTC time>``, with the node's namespace when it has one (two risers recording
    from one directory in the same second got the same name: ``riser_riser_a_20261224_...``)."""
    ns = namespace.strip("/").replace("/", "_")
    return datetime.now(timezone.utc).strftime(f"riser_{ns + '_' if ns else ''}%Y%m%d_%H%M%S")


class RecorderNode(Node):
    """Record topics to MCAP; see the module docstring."""

    @destroyed_on_failure
    def __init__(self, node_name: str = "record", **kwargs):
        super().__init__(node_name, **kwargs)
        def p(name, default, description):
            d = ParameterDescriptor(description=description, read_only=True)
            return self.declare_parameter(name, default, d).value

        self.output = str(p("output", "", "bag directory (or .mcap file); '' = riser_[<namespace>_]"
                              "<UTC time>")) or default_output(self.get_namespace())
        topics = list(p("topics", DEFAULT_TOPICS, "topics to record"))
        type_entries = list(p("types", [""], "topic=pkg/msg/Type for topics not yet published"))
        split_size_mb = float(p("split_size_mb", 0.0, "new file beyond this size [MB]; 0 = never"))
        split_duration_s = float(p("split_duration_s", 0.0, "new file after this long [s]; 0 = never"))
        chunk_size_kb = int(p("chunk_size_kb", 64, "close a chunk beyond this size [KiB]"))
        flush_period_s = float(p("flush_period_s", 1.0, "close and flush a chunk at least this often [s]"))
        compression = str(p("compression", "zstd", "chunk compression: zstd, lz4 or none"))
        fsync = bool(p("fsync", False, "fsync after every flush (survives power loss)"))
        discovery_period_s = float(p("discovery_period_s", 0.25, "graph polling period [s]"))
        self.retry_period_s = float(p("retry_period_s", 5.0, "after an I/O error, retry a new bag this often [s]"))
        self.use_node_clock = bool(p("use_node_clock", False,
                                     "log time from the node clock (sim time) instead of receive time"))
        self.options = WriterOptions(
            chunk_size_bytes=chunk_size_kb * 1024, flush_period_s=flush_period_s,
            compression=compression, split_size_bytes=int(split_size_mb * 1e6),
            split_duration_s=split_duration_s, fsync=fsync)
        self.definitions = DefinitionSource()

        self.wanted: dict[str, str | None] = {}   # resolved topic -> type (None = from graph)
        explicit = {}
        for entry in type_entries:
            if entry.strip():
                if "=" not in entry:
                    raise ValueError(f"types entry {entry!r} must be topic=pkg/msg/Type")
                t, ty = entry.split("=", 1)
                explicit[self.resolve_topic_name(t.strip())] = normalize_type_name(ty.strip())
        for t in topics:
            full = self.resolve_topic_name(t)
            self.wanted[full] = explicit.get(full) or SUITE_TYPES.get(t)
        self._lock = threading.Lock()
        self._config_topic = self.resolve_topic_name(CONFIG_TOPIC)
        self._config_record: dict | None = None   # the monitor's configuration, as metadata
        self._subs: dict[str, object] = {}
        self.writer: BagWriter | None = None
        self.failed_reason = ""
        self._failed_kind = ""
        self.received = 0
        self.written = 0
        self.dropped = 0
        self._retry_at = 0.0
        self._attempt = 0
        self.errors_logged = 0            # I/O error episodes logged
        self.removed_empty: list = []     # empty retry files removed
        self._closed = False
        if (self.options.split_size_bytes or self.options.split_duration_s) \
                and Path(self.output).suffix == ".mcap":   # refused now, not retried forever
            raise ValueError(f"split_size_mb / split_duration_s write a directory bag, but output "
                             f"{self.output!r} names a single .mcap file: drop the suffix or the split")
        self.current_path = self.output        # the bag written to now (a retry has its own name)
        self._open_writer()
        self.create_timer(discovery_period_s, self._discover)
        self.create_timer(max(0.05, min(flush_period_s, 1.0) / 2.0), self._periodic)
        self.get_logger().info(
            f"recording {sorted(self.wanted)} to {self.current_path} "
            f"(chunks {chunk_size_kb} KiB / {flush_period_s:g} s, {compression})")
        self._discover()

    # ---------------------------------------------------------------------- bag file
    def _bag_path(self) -> str:
        if self._attempt == 0:
            return self.output
        p = Path(self.output)
        if p.suffix == ".mcap":
            return str(p.with_name(f"{p.stem}_retry{self._attempt}.mcap"))
        return f"{self.output}_retry{self._attempt}"

    def _open_writer(self) -> None:
        path = self._bag_path()
        while Path(path).suffix == ".mcap" and Path(path).is_file():  # never overwrite a recording
            self.get_logger().warning(f"{path} exists and is kept; recording to the next free name")
            self._attempt += 1
            path = self._bag_path()
        self.current_path = path
        try:
            self.writer = BagWriter(path, self.options, definitions=self.definitions)
            for topic, rec in list(self._subs.items()):
                self.writer.add_topic(topic, rec["type"], offered_qos=rec["offers"])
            if self._config_record is not None:
                self.writer.add_metadata(bag_config.METADATA_NAME, self._config_record)
            if self.failed_reason:
                self.get_logger().info(f"recording again, to {path}")
            self.failed_reason = ""
            self._failed_kind = ""
        except (OSError, ValueError) as exc:
            self._fail(path, exc)

    def _fail(self, path, exc: Exception) -> None:
        reason = f"{type(exc).__name__}: {exc}"
        kind = f"{type(exc).__name__} {getattr(exc, 'errno', '')}"   # not the path
        written = 0
        if self.writer is not None:
            written = self.writer.message_count
            self.writer.abort()
        self.writer = None
        if self._attempt > 0 and written == 0:
            self._remove_empty(path)
        self._attempt += 1
        self._retry_at = time.monotonic() + self.retry_period_s
        if kind != self._failed_kind:
            self.errors_logged += 1
            self.get_logger().error(
                f"recording to {path} stopped: {reason}. Everything flushed before stays "
                f"readable; messages are dropped until a new bag opens (retry every "
                f"{self.retry_period_s:g} s, logged again only once it worked). The rest of "
                "the process keeps running.")
        self._failed_kind = kind
        self.failed_reason = reason

    def _remove_empty(self, path) -> None:
        """Remove a retry file that holds no message (a still-full disk), never a recording."""
        p = Path(path) if path else None
        if p is None or not (p.is_symlink() or p.exists()):
            return
        try:
            if p.is_symlink() or not p.is_dir():
                p.unlink()
                self.removed_empty.append(str(p))
        except OSError:
            pass

    # ---------------------------------------------------------------------- topics
    def _discover(self) -> None:
        if self._closed:
            return
        pending = [t for t in self.wanted if t not in self._subs]
        if not pending:
            return
        graph = dict(self.get_topic_names_and_types())
        for topic in pending:
            infos = self.get_publishers_info_by_topic(topic)
            if not infos:
                continue  # subscribe when someone publishes: the QoS adapts to the offers
            type_name = self.wanted[topic] or (graph.get(topic) or [None])[0]
            if type_name is None:
                continue
            self._subscribe(topic, normalize_type_name(type_name), [i.qos_profile for i in infos])

    def _subscribe(self, topic: str, type_name: str, offers) -> None:
        try:
            cls = message_class(type_name)
        except LookupError as exc:
            self.get_logger().error(f"cannot record {topic}: {exc}")
            self.wanted.pop(topic, None)
            return
        records = [profile_from_rclpy(q) for q in offers]
        with self._lock:
            if self.writer is not None:
                try:
                    self.writer.add_topic(topic, type_name, offered_qos=records)
                except (OSError, LookupError, ValueError) as exc:
                    self.get_logger().error(f"cannot record {topic} ({type_name}): {exc}")
                    self.wanted.pop(topic, None)
                    return

        sub = self.create_subscription(cls, topic, self._callback_for(topic), adapt_qos(offers),
                                       raw=True)
        self._subs[topic] = {"type": type_name, "offers": records, "sub": sub}
        self.get_logger().info(f"recording {topic} [{type_name}]")

    def _callback_for(self, topic: str):
        def callback(data, info):  # two arguments: rclpy passes the message info too
            self._on_message(topic, data, info)
        return callback

    def _on_message(self, topic: str, data: bytes, info: dict) -> None:
        self.received += 1
        recv = int(info.get("received_timestamp") or time.time_ns())
        if self.use_node_clock:
            recv = self.get_clock().now().nanoseconds
        sent = int(info.get("source_timestamp") or recv)
        seq = int(info.get("publication_sequence_number") or 0)
        with self._lock:
            w = self.writer
            if w is None:
                self.dropped += 1
                return
            try:
                if topic == self._config_topic:
                    self._config_record = self._config_metadata(data)
                    if self._config_record is not None:
                        w.add_metadata(bag_config.METADATA_NAME, self._config_record)
                w.write(topic, data, recv, sent, seq)
                self.written += 1
            except OSError as exc:
                self.dropped += 1
                self._fail(w.current_file or self._bag_path(), exc)

    def _config_metadata(self, data: bytes) -> dict | None:
        """riser/config (std_msgs/String JSON) -> the bag's riser_monitor_config record."""
        import json

        from rclpy.serialization import deserialize_message
        from std_msgs.msg import String
        try:
            return bag_config.to_metadata(json.loads(deserialize_message(data, String).data))
        except (ValueError, TypeError) as exc:
            self.get_logger().error(f"{self._config_topic}: not a configuration ({exc}); the "
                                    "bag will carry no configuration record")
            return None

    def _periodic(self) -> None:
        with self._lock:
            if self._closed:
                return
            if self.writer is None:
                if time.monotonic() >= self._retry_at:
                    self._open_writer()
                return
            try:
                self.writer.flush_if_due()
            except OSError as exc:
                self._fail(self.writer.current_file or self._bag_path(), exc)

    @property
    def recorded_topics(self) -> list[str]:
        return sorted(self._subs)

    # ---------------------------------------------------------------------- shutdown
    def close(self) -> None:
        """Finish the bag properly (idempotent)."""
        with self._lock:
            if self._closed:
                return
            self._closed = True
            w, self.writer = self.writer, None
            if w is None:
                return
            from ._common import log_at_shutdown
            try:
                w.close()
                log_at_shutdown(self, "info", f"bag {w.path} closed: {w.message_count} messages "
                                              f"in {len(w.files)} file(s)")
            except OSError as exc:
                w.abort()
                log_at_shutdown(self, "error",
                                f"closing {w.path} failed: {exc}; the file reads as truncated")

    def destroy_node(self):
        self.close()
        return super().destroy_node()


def main(args=None) -> int:
    from ._common import run_nodes   # init (SIGINT/SIGTERM shut down), spin, clean shut-down
    return run_nodes(lambda: [RecorderNode()], args, refusal="record refused to start")


if __name__ == "__main__":
    sys.exit(main())
