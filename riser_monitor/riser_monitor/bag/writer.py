"""rosbag2-compatible MCAP writer: serialized (CDR) messages in, ``.mcap`` files out.

What a file holds (MCAP spec, appendix "ros2" profile; rosbag2_storage_mcap ``mcap_storage.cpp``):

* Header profile ``ros2``;
* one Schema per message type: name ``pkg/msg/Type``, encoding ``ros2msg``, data the full
  definition text (:mod:`riser_monitor.bag.schema`);
* one Channel per topic: message encoding ``cdr``, metadata ``offered_qos_profiles`` (rosbag2
  version-9 YAML, :mod:`riser_monitor.bag.qos`) and ``topic_type_hash`` (RIHS01, from rosidl's
  generated ``.json`` when installed);
* Messages with ``log_time`` = receive time and ``publish_time`` = send time [ns since epoch];
* a Metadata record ``rosbag2`` / ``serialized_metadata`` (the bag's YAML metadata, version 9)
  right after the header and again, complete, when the file is closed;
* chunk indexes, message indexes, statistics and summary offsets (``mcap.writer.Writer``).

Crash safety: messages are grouped in chunks that are closed and pushed to the operating system
when they exceed ``chunk_size_bytes`` or every ``flush_period_s`` seconds, whichever comes first
(``fsync`` optionally forces them to disk).  A process killed hard (SIGKILL, power loss with
``fsync``) leaves a file without summary and footer whose chunks up to the last flush are intact;
:mod:`riser_monitor.bag.reader` reads such a file with a warning.

Splitting: a writer opened on a directory writes ``<dir>/<dir name>_<i>.mcap`` files, starting
a new one when the current file exceeds ``split_size_bytes`` or covers ``split_duration_s`` of
log time, and keeps ``<dir>/metadata.yaml`` (rosbag2 version 9) up to date, so that
``ros2 bag play <dir>`` and ``rosbags`` open the directory.  A writer opened on a ``*.mcap``
path writes that single file.

Errors: ``OSError`` (unwritable path, disk full) propagates from the call that hit it; the file
is then abandoned (:meth:`BagWriter.abort`) and nothing already flushed is lost.
"""
from __future__ import annotations

import math
import os
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Iterable

import yaml
from mcap.writer import CompressionType, Writer

from .qos import METADATA_VERSION, QosRecord, serialize_profiles
from .schema import DefinitionSource, normalize_type_name

PROFILE = "ros2"
SCHEMA_ENCODING = "ros2msg"
MESSAGE_ENCODING = "cdr"
METADATA_NAME = "rosbag2"
METADATA_KEY = "serialized_metadata"
LIBRARY = "riser_monitor.bag"

_COMPRESSION = {"zstd": CompressionType.ZSTD, "lz4": CompressionType.LZ4,
                "none": CompressionType.NONE}
_RECORD_OVERHEAD = 31  # opcode + length + channel id + sequence + log/publish times [bytes]


@dataclass(frozen=True, kw_only=True)
class WriterOptions:
    """How a :class:`BagWriter` chunks, flushes and splits."""

    chunk_size_bytes: int = 256 * 1024     # close a chunk when its messages exceed this [bytes]
    flush_period_s: float = 1.0            # close and flush a chunk at least this often [s]; 0 = only by size
    compression: str = "zstd"              # chunk compression: "zstd", "lz4" or "none"
    split_size_bytes: int = 0              # start a new file beyond this size [bytes]; 0 = never
    split_duration_s: float = 0.0          # start a new file after this much log time [s]; 0 = never
    fsync: bool = False                    # fsync the file after every flush
    ros_distro: str = "jazzy"              # written to the rosbag2 metadata

    def __post_init__(self):
        if self.chunk_size_bytes <= 0:
            raise ValueError(f"WriterOptions.chunk_size_bytes must be > 0, got {self.chunk_size_bytes}")
        if not (self.flush_period_s >= 0 and math.isfinite(self.flush_period_s)):
            raise ValueError(f"WriterOptions.flush_period_s must be >= 0 and finite, got {self.flush_period_s}")
        if self.compression not in _COMPRESSION:
            raise ValueError(f"WriterOptions.compression must be one of {sorted(_COMPRESSION)}, "
                             f"got {self.compression!r}")
        if self.split_size_bytes < 0:
            raise ValueError(f"WriterOptions.split_size_bytes must be >= 0, got {self.split_size_bytes}")
        if 0 < self.split_size_bytes < 1024:
            raise ValueError("WriterOptions.split_size_bytes must be 0 or at least 1024 bytes "
                             f"(rosbag2's minimum split size), got {self.split_size_bytes}")
        if not (self.split_duration_s >= 0 and math.isfinite(self.split_duration_s)):
            raise ValueError(f"WriterOptions.split_duration_s must be >= 0 and finite, got {self.split_duration_s}")


@dataclass
class TopicRecord:
    """A topic as written: name, type, schema text, offered QoS and type hash."""

    name: str
    type_name: str                     # pkg/msg/Type
    definition: str                    # full ros2msg text
    offered_qos: tuple[QosRecord, ...] = ()
    type_hash: str = ""
    message_count: int = 0             # in the current file
    total_count: int = 0               # in the whole bag

    @property
    def qos_yaml(self) -> str:
        return serialize_profiles(self.offered_qos)


@dataclass
class _FileStats:
    path: Path
    start_ns: int | None = None
    end_ns: int | None = None
    message_count: int = 0

    def add(self, t_ns: int) -> None:
        self.start_ns = t_ns if self.start_ns is None else min(self.start_ns, t_ns)
        self.end_ns = t_ns if self.end_ns is None else max(self.end_ns, t_ns)
        self.message_count += 1


@dataclass
class _OpenFile:
    stats: _FileStats
    stream: object
    writer: Writer
    schema_ids: dict[str, int] = field(default_factory=dict)
    channel_ids: dict[str, int] = field(default_factory=dict)
    open_chunk_bytes: int = 0
    last_flush_s: float = 0.0


class BagWriter:
    """Write serialized messages to a rosbag2-compatible MCAP bag.

    >>> w = BagWriter("run_1")                      # directory bag, split by options
    >>> w.add_topic("/platform/heave", "geometry_msgs/msg/PointStamped")
    >>> w.write("/platform/heave", cdr_bytes, log_time_ns=t_ns)
    >>> w.close()
    """

    def __init__(self, path: str | os.PathLike, options: WriterOptions | None = None, *,
                 definitions: DefinitionSource | None = None,
                 clock: Callable[[], float] = time.monotonic, overwrite: bool = False):
        """``overwrite``: replace an existing single ``.mcap`` file (derived outputs only); by
        default an existing file is refused (FileExistsError), so no recording is ever lost."""
        self.options = options or WriterOptions()
        self.overwrite = bool(overwrite)
        self.definitions = definitions or DefinitionSource()
        self._clock = clock
        path = Path(path)
        self.single_file = path.suffix == ".mcap"
        if self.single_file:
            if self.options.split_size_bytes or self.options.split_duration_s:
                raise ValueError("WriterOptions.split_size_bytes/split_duration_s need a directory "
                                 f"bag, but {str(path)!r} names a single .mcap file")
            self.directory = path.parent
            self.path = path
        else:
            if path.exists() and (not path.is_dir() or any(path.iterdir())):
                raise FileExistsError(f"bag directory {str(path)!r} already exists and is not empty")
            path.mkdir(parents=True, exist_ok=True)
            self.directory = path
            self.path = path
        self.topics: dict[str, TopicRecord] = {}
        self.extra_metadata: dict[str, dict[str, str]] = {}   # written into every file
        self.files: list[_FileStats] = []
        self._file: _OpenFile | None = None
        self._closed = False
        self._open_next_file()

    # ------------------------------------------------------------------ topics
    def add_topic(self, topic: str, type_name: str, *, offered_qos: Iterable[QosRecord] = (),
                  definition: str | None = None, type_hash: str | None = None) -> TopicRecord:
        """Declare a topic (idempotent for the same type); builds its schema text once."""
        type_name = normalize_type_name(type_name)
        known = self.topics.get(topic)
        if known is not None:
            if known.type_name != type_name:
                raise ValueError(f"topic {topic!r} already recorded as {known.type_name}, "
                                 f"not {type_name}")
            return known
        if definition is None:
            definition = self.definitions.full_text(type_name)
        if type_hash is None:
            type_hash = self.definitions.type_hash(type_name)
        rec = TopicRecord(topic, type_name, definition, tuple(offered_qos), type_hash)
        self.topics[topic] = rec
        if self._file is not None:
            self._channel_id(rec)  # listed in the file even before its first message (as rosbag2)
        return rec

    def _channel_id(self, rec: TopicRecord) -> int:
        f = self._require_file()
        cid = f.channel_ids.get(rec.name)
        if cid is None:
            sid = f.schema_ids.get(rec.type_name)
            if sid is None:
                sid = f.writer.register_schema(rec.type_name, SCHEMA_ENCODING,
                                               rec.definition.encode("utf-8"))
                f.schema_ids[rec.type_name] = sid
            metadata = {"offered_qos_profiles": rec.qos_yaml, "topic_type_hash": rec.type_hash}
            cid = f.writer.register_channel(rec.name, MESSAGE_ENCODING, sid, metadata)
            f.channel_ids[rec.name] = cid
            f.open_chunk_bytes += len(rec.definition) + 200
        return cid

    # ---------------------------------------------------------------- messages
    def write(self, topic: str, data: bytes, log_time_ns: int, publish_time_ns: int | None = None,
              sequence: int = 0) -> None:
        """Append one serialized message; may close a chunk, flush, or start the next file."""
        if self._closed:
            raise ValueError("write() on a closed BagWriter")
        rec = self.topics.get(topic)
        if rec is None:
            raise KeyError(f"topic {topic!r} was not added (call add_topic first)")
        log_time_ns = int(log_time_ns)
        publish_time_ns = log_time_ns if publish_time_ns is None else int(publish_time_ns)
        self._maybe_split(log_time_ns)
        f = self._require_file()
        cid = self._channel_id(rec)
        f.writer.add_message(cid, log_time_ns, bytes(data), publish_time_ns, int(sequence) & 0xFFFFFFFF)
        f.stats.add(log_time_ns)
        rec.message_count += 1
        rec.total_count += 1
        f.open_chunk_bytes += len(data) + _RECORD_OVERHEAD
        if f.open_chunk_bytes >= self.options.chunk_size_bytes:
            self.flush()
        else:
            self.flush_if_due()

    def flush_if_due(self) -> bool:
        """Flush when the open chunk is older than ``flush_period_s`` (call from a timer too)."""
        f = self._file
        if f is None or f.open_chunk_bytes == 0 or self.options.flush_period_s <= 0:
            return False
        if self._clock() - f.last_flush_s >= self.options.flush_period_s:
            self.flush()
            return True
        return False

    def flush(self) -> None:
        """Close the open chunk and hand it to the operating system (and disk with ``fsync``)."""
        f = self._file
        if f is None:
            return
        f.writer.flush()
        f.stream.flush()
        if self.options.fsync:
            os.fsync(f.stream.fileno())
        f.open_chunk_bytes = 0
        f.last_flush_s = self._clock()

    @property
    def message_count(self) -> int:
        return sum(s.message_count for s in self.files)

    @property
    def current_file(self) -> Path | None:
        return self._file.stats.path if self._file else None

    # ------------------------------------------------------------------- files
    def _require_file(self) -> _OpenFile:
        if self._file is None:
            self._open_next_file()
        assert self._file is not None
        return self._file

    def _next_path(self) -> Path:
        if self.single_file:
            return self.path
        return self.directory / f"{self.directory.name}_{len(self.files)}.mcap"

    def _open_next_file(self) -> None:
        path = self._next_path()
        if self.single_file and not self.overwrite and path.is_file():
            # a regular file holds a recording: refuse (a device such as /dev/full is no recording)
            raise FileExistsError(f"bag file {str(path)!r} already exists; not overwriting it")
        stream = open(path, "wb" if self.single_file else "xb")
        try:
            writer = Writer(stream, chunk_size=1 << 40,  # chunk closing is ours (flush())
                            compression=_COMPRESSION[self.options.compression])
            writer.start(profile=PROFILE, library=LIBRARY)
            stats = _FileStats(path)
            self.files.append(stats)
            for rec in self.topics.values():
                rec.message_count = 0
            self._file = _OpenFile(stats, stream, writer, last_flush_s=self._clock())
            for rec in self.topics.values():
                self._channel_id(rec)
            # declare metadata version 9 up front, so that a file cut short still says it
            writer.add_metadata(METADATA_NAME, {METADATA_KEY: self._metadata_yaml(stats)})
            for name, record in self.extra_metadata.items():
                writer.add_metadata(name, record)
            stream.flush()
        except BaseException:
            stream.close()
            raise

    def add_metadata(self, name: str, record: dict[str, str]) -> None:
        """An MCAP Metadata record (string keys and values) in the current and every later file
        (the monitor's effective configuration: ``riser_monitor.bag.config``)."""
        record = {str(k): str(v) for k, v in record.items()}
        self.extra_metadata[name] = record
        f = self._require_file()
        f.writer.add_metadata(name, record)

    def _maybe_split(self, log_time_ns: int) -> None:
        f = self._file
        if f is None or self.single_file or f.stats.message_count == 0:
            return
        o = self.options
        too_long = (o.split_duration_s > 0 and f.stats.start_ns is not None
                    and log_time_ns - f.stats.start_ns >= o.split_duration_s * 1e9)
        too_big = (o.split_size_bytes > 0
                   and f.stream.tell() + f.open_chunk_bytes >= o.split_size_bytes)
        if too_long or too_big:
            self._close_file()
            self._write_directory_metadata()
            self._open_next_file()

    def _close_file(self) -> None:
        f = self._file
        if f is None:
            return
        self._file = None
        try:
            f.writer.flush()
            f.writer.add_metadata(METADATA_NAME, {METADATA_KEY: self._metadata_yaml(f.stats)})
            f.writer.finish()
            f.stream.flush()
            if self.options.fsync:
                os.fsync(f.stream.fileno())
        finally:
            f.stream.close()

    def close(self) -> None:
        """Finish the file properly (summary, indexes, footer) and write metadata.yaml."""
        if self._closed:
            return
        self._closed = True
        self._close_file()
        self._write_directory_metadata()

    def abort(self) -> None:
        """Give up after an I/O error: close the stream without writing more.

        The file keeps what was flushed before the error and reads as truncated.
        """
        self._closed = True
        f, self._file = self._file, None
        if f is not None:
            try:
                f.stream.close()
            except OSError:
                pass

    def __enter__(self) -> "BagWriter":
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        if exc_type is None:
            self.close()
        else:
            try:
                self.close()
            except OSError:
                self.abort()

    # ---------------------------------------------------------------- metadata
    def _topics_metadata(self, per_file: bool) -> list[dict]:
        return [{
            "topic_metadata": {
                "name": rec.name,
                "type": rec.type_name,
                "serialization_format": MESSAGE_ENCODING,
                "offered_qos_profiles": [q.to_yaml_dict() for q in rec.offered_qos],
                "type_description_hash": rec.type_hash,
            },
            "message_count": rec.message_count if per_file else rec.total_count,
        } for rec in self.topics.values()]

    @staticmethod
    def _file_info(s: _FileStats) -> dict:
        start = s.start_ns or 0
        return {"path": s.path.name, "starting_time": {"nanoseconds_since_epoch": start},
                "duration": {"nanoseconds": (s.end_ns - start) if s.end_ns is not None else 0},
                "message_count": s.message_count}

    def _bag_metadata(self, files: list[_FileStats], per_file: bool) -> dict:
        starts = [s.start_ns for s in files if s.start_ns is not None]
        ends = [s.end_ns for s in files if s.end_ns is not None]
        start = min(starts) if starts else 0
        return {
            "version": METADATA_VERSION,
            "storage_identifier": "mcap",
            "duration": {"nanoseconds": (max(ends) - start) if ends else 0},
            "starting_time": {"nanoseconds_since_epoch": start},
            "message_count": sum(s.message_count for s in files),
            "topics_with_message_count": self._topics_metadata(per_file),
            "compression_format": "",
            "compression_mode": "",
            "relative_file_paths": [s.path.name for s in files],
            "files": [self._file_info(s) for s in files],
            "custom_data": None,
            "ros_distro": self.options.ros_distro,
        }

    def _metadata_yaml(self, stats: _FileStats) -> str:
        return yaml.safe_dump(self._bag_metadata([stats], per_file=True), sort_keys=False)

    def _write_directory_metadata(self) -> None:
        if self.single_file:
            return
        meta = {"rosbag2_bagfile_information": self._bag_metadata(self.files, per_file=False)}
        tmp = self.directory / "metadata.yaml.tmp"
        tmp.write_text(yaml.safe_dump(meta, sort_keys=False))
        os.replace(tmp, self.directory / "metadata.yaml")
