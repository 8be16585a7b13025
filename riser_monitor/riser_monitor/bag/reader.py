"""Read rosbag2 MCAP bags (a ``.mcap`` file or a rosbag2 directory), tolerating truncation.

A complete file is read through its summary (log-time order).  A file without a valid footer,
as a hard-killed recorder leaves it, is read sequentially (file order, which for a recorder is
arrival order) up to the last record that is whole; the rest is reported in
:attr:`BagReader.warnings` (and logged), never raised.  A record that is whole but damaged (its
chunk fails the CRC or does not decompress) is not a cut: reading it raises
:class:`CorruptBagError`, in a complete file and in a footerless one alike.

Refused with :class:`BagError` subclasses and a message naming the file:

* :class:`NotMcapError`: the file does not start with the MCAP magic;
* :class:`UnsupportedBagError`: a profile other than ``ros2`` or a message encoding other
  than ``cdr``;
* :class:`UndecodableTypeError` (from :meth:`BagReader.decoder`): no ``ros2msg`` schema for
  the topic or one that does not parse.

No rclpy: decoding uses ``mcap_ros2``'s dynamic decoder built from the embedded schema.
"""
from __future__ import annotations

import logging
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Iterable, Iterator, NamedTuple

import yaml
from mcap.reader import make_reader
from mcap.records import Channel, Footer, Header, Message, Metadata, Schema, Statistics
from mcap.data_stream import EndOfFile
from mcap.stream_reader import StreamReader

from .qos import QosRecord, parse_profiles
from .writer import MESSAGE_ENCODING, METADATA_KEY, METADATA_NAME, PROFILE

LOG = logging.getLogger("riser_monitor.bag")
MAGIC = b"\x89MCAP0\r\n"


class BagError(Exception):
    """A bag that cannot be used for what was asked."""


class NotMcapError(BagError):
    pass


class UnsupportedBagError(BagError):
    pass


class MissingTopicError(BagError):
    pass


class UndecodableTypeError(BagError):
    pass


class CorruptBagError(BagError):
    """A bag whose data does not decode (a damaged chunk: its CRC fails or it does not
    decompress), raised when the reading reaches it, indexed or footerless alike."""


def _corrupt(path, last_ns, start_ns, exc) -> CorruptBagError:
    """The error for a damaged record met after the message logged at ``last_ns``."""
    where = ("its start" if last_ns is None or start_ns is None
             else f"{(last_ns - start_ns) * 1e-9:.1f} s")
    return CorruptBagError(f"{str(path)!r} is corrupt after {where}: {type(exc).__name__}: {exc}")


@dataclass(frozen=True)
class BagTopic:
    name: str
    type_name: str
    definition: str
    schema_encoding: str
    message_encoding: str
    offered_qos: tuple[QosRecord, ...]
    type_hash: str
    message_count: int


class BagMessage(NamedTuple):
    topic: str
    type_name: str
    data: bytes
    log_time_ns: int
    publish_time_ns: int
    sequence: int


def _natural_key(p: Path):
    return [int(t) if t.isdigit() else t for t in re.split(r"(\d+)", p.name)]


def bag_files(path: str | Path) -> list[Path]:
    """The ``.mcap`` files of a bag, in recording order."""
    path = Path(path)
    if not path.exists():
        raise BagError(f"{str(path)!r} does not exist")
    if path.is_file():
        return [path]
    meta = path / "metadata.yaml"
    if meta.is_file():
        try:
            info = yaml.safe_load(meta.read_text())["rosbag2_bagfile_information"]
            names = [Path(p).name for p in info["relative_file_paths"]]
            files = [path / n for n in names if (path / n).is_file()]
            if files:
                return files
        except (KeyError, TypeError, yaml.YAMLError) as exc:
            LOG.warning("ignoring unreadable %s: %s", meta, exc)
    files = sorted(path.glob("*.mcap"), key=_natural_key)
    if not files:
        raise BagError(f"{str(path)!r} holds no .mcap file")
    return files


def is_complete(path: Path) -> bool:
    """True when the file ends with a footer and the closing magic."""
    size = path.stat().st_size
    if size < 8 + 37:
        return False
    with open(path, "rb") as fh:
        fh.seek(-37, 2)
        tail = fh.read(37)
    return tail[-8:] == MAGIC and tail[0] == 0x02


class _FileIndex:
    """What one file declares: header, schemas, channels, counts, metadata, truncation."""

    def __init__(self, path: Path):
        self.path = path
        self.schemas: dict[int, Schema] = {}
        self.channels: dict[int, Channel] = {}
        self.counts: dict[int, int] = {}
        self.metadata: list[Metadata] = []
        self.start_ns: int | None = None
        self.end_ns: int | None = None
        self.truncated = False
        self.truncation: str = ""
        self.damage: str = ""            # a footerless file with a damaged record before its end
        with open(path, "rb") as fh:
            magic = fh.read(8)
        if magic != MAGIC:
            raise NotMcapError(f"{str(path)!r} is not an MCAP file (bad magic {magic[:8]!r})")
        self.complete = is_complete(path)
        if self.complete:
            try:
                self._from_summary()
                return
            except Exception as exc:  # a footer that lies: fall back to a scan
                LOG.warning("%s: summary unreadable (%s); scanning", path, exc)
                self.complete = False
        self._from_scan()

    def _from_summary(self) -> None:
        with open(self.path, "rb") as fh:
            reader = make_reader(fh)
            self.header: Header = reader.get_header()
            summary = reader.get_summary()
            if summary is None or summary.statistics is None:
                raise ValueError("no summary/statistics")
            self.schemas = dict(summary.schemas)
            self.channels = dict(summary.channels)
            stats: Statistics = summary.statistics
            self.counts = dict(stats.channel_message_counts)
            if stats.message_count:
                self.start_ns, self.end_ns = stats.message_start_time, stats.message_end_time
            self.metadata = list(reader.iter_metadata())

    def _from_scan(self) -> None:
        self.header = Header(profile="", library="")
        with open(self.path, "rb") as fh:
            records = StreamReader(fh, validate_crcs=True).records
            n_msgs = 0
            while True:
                try:
                    rec = next(records)
                except StopIteration:
                    break
                except EndOfFile as exc:  # cut inside a record or a chunk
                    self.truncated = True
                    self.truncation = f"{type(exc).__name__}: {exc}"
                    break
                except Exception as exc:  # a whole record that fails its CRC or does not parse
                    self.truncated = True
                    self.damage = self.truncation = f"{type(exc).__name__}: {exc}"
                    break
                if isinstance(rec, Header):
                    self.header = rec
                elif isinstance(rec, Schema):
                    self.schemas[rec.id] = rec
                elif isinstance(rec, Channel):
                    self.channels[rec.id] = rec
                elif isinstance(rec, Message):
                    n_msgs += 1
                    self.counts[rec.channel_id] = self.counts.get(rec.channel_id, 0) + 1
                    t = rec.log_time
                    self.start_ns = t if self.start_ns is None else min(self.start_ns, t)
                    self.end_ns = t if self.end_ns is None else max(self.end_ns, t)
                elif isinstance(rec, Metadata):
                    self.metadata.append(rec)
                elif isinstance(rec, Footer):
                    break
        if not self.truncated:
            # no footer magic but every record whole: cut exactly between records
            self.truncated = True
            self.truncation = "file ends without footer"


class BagReader:
    """Messages and topics of a bag; see the module docstring for what is refused."""

    def __init__(self, path: str | Path, *, on_warning: Callable[[str], None] | None = None):
        self.path = Path(path)
        self.warnings: list[str] = []
        self._on_warning = on_warning
        self.files = bag_files(self.path)
        self._index = [_FileIndex(p) for p in self.files]
        for ix in self._index:
            if ix.header.profile != PROFILE:
                raise UnsupportedBagError(
                    f"{str(ix.path)!r}: MCAP profile {ix.header.profile!r}, expected {PROFILE!r} "
                    "(not a ROS 2 bag)")
            for ch in ix.channels.values():
                if ch.message_encoding != MESSAGE_ENCODING:
                    raise UnsupportedBagError(
                        f"{str(ix.path)!r}: topic {ch.topic!r} has message encoding "
                        f"{ch.message_encoding!r}, expected {MESSAGE_ENCODING!r}")
            if ix.truncated and not ix.damage:   # (a damaged one raises when it is reached)
                self._warn(f"{ix.path}: truncated bag ({ix.truncation}); reading the "
                           f"{sum(ix.counts.values())} messages before the cut")
        self.topics: dict[str, BagTopic] = self._collect_topics()

    def _warn(self, text: str) -> None:
        """To ``on_warning`` when the caller reports warnings itself, else to the log (once)."""
        self.warnings.append(text)
        if self._on_warning is not None:
            self._on_warning(text)
        else:
            LOG.warning("%s", text)

    @property
    def truncated(self) -> bool:
        return any(ix.truncated for ix in self._index)

    @property
    def message_count(self) -> int:
        return sum(sum(ix.counts.values()) for ix in self._index)

    @property
    def start_ns(self) -> int | None:
        v = [ix.start_ns for ix in self._index if ix.start_ns is not None]
        return min(v) if v else None

    @property
    def end_ns(self) -> int | None:
        v = [ix.end_ns for ix in self._index if ix.end_ns is not None]
        return max(v) if v else None

    @property
    def duration_s(self) -> float:
        if self.start_ns is None:
            return 0.0
        return (self.end_ns - self.start_ns) * 1e-9

    def rosbag2_metadata(self) -> list[dict]:
        """The decoded ``rosbag2`` Metadata records of every file (latest last)."""
        out = []
        for ix in self._index:
            for md in ix.metadata:
                if md.name == METADATA_NAME and METADATA_KEY in md.metadata:
                    out.append(yaml.safe_load(md.metadata[METADATA_KEY]))
        return out

    def metadata_records(self, name: str) -> list[dict[str, str]]:
        """Every MCAP Metadata record called ``name``, in file order (latest last)."""
        return [dict(md.metadata) for ix in self._index for md in ix.metadata if md.name == name]

    def _collect_topics(self) -> dict[str, BagTopic]:
        topics: dict[str, BagTopic] = {}
        for ix in self._index:
            for cid, ch in ix.channels.items():
                schema = ix.schemas.get(ch.schema_id)
                name = schema.name if schema else ""
                count = ix.counts.get(cid, 0)
                prev = topics.get(ch.topic)
                if prev is not None:
                    if prev.type_name != name:
                        raise UnsupportedBagError(
                            f"topic {ch.topic!r} changes type from {prev.type_name} to {name} "
                            f"in {ix.path}")
                    topics[ch.topic] = BagTopic(**{**prev.__dict__,
                                                   "message_count": prev.message_count + count})
                    continue
                try:
                    qos = tuple(parse_profiles(ch.metadata.get("offered_qos_profiles", "")))
                except (ValueError, KeyError, TypeError, yaml.YAMLError) as exc:
                    self._warn(f"{ix.path}: topic {ch.topic!r}: unreadable offered_qos_profiles ({exc})")
                    qos = ()
                topics[ch.topic] = BagTopic(
                    name=ch.topic, type_name=name,
                    definition=schema.data.decode("utf-8", "replace") if schema else "",
                    schema_encoding=schema.encoding if schema else "",
                    message_encoding=ch.message_encoding, offered_qos=qos,
                    type_hash=ch.metadata.get("topic_type_hash", ""), message_count=count)
        return topics

    def require_topic(self, topic: str, type_names: Iterable[str] = ()) -> BagTopic:
        info = self.topics.get(topic)
        if info is None:
            raise MissingTopicError(
                f"{str(self.path)!r} has no topic {topic!r}; it has {sorted(self.topics)}")
        allowed = tuple(type_names)
        if allowed and info.type_name not in allowed:
            raise UndecodableTypeError(
                f"{str(self.path)!r}: topic {topic!r} is {info.type_name}, expected one of {allowed}")
        return info

    def decoder(self, topic: str) -> Callable[[bytes], object]:
        """A function that decodes the topic's CDR bytes from its embedded schema."""
        from mcap_ros2.decoder import DecoderFactory

        info = self.require_topic(topic)
        if info.schema_encoding != "ros2msg" or not info.definition:
            raise UndecodableTypeError(
                f"{str(self.path)!r}: topic {topic!r} ({info.type_name or 'no type'}) has no "
                f"ros2msg schema (encoding {info.schema_encoding!r}); cannot decode it")
        try:
            fn = DecoderFactory().decoder_for(
                MESSAGE_ENCODING, Schema(id=1, name=info.type_name, encoding="ros2msg",
                                         data=info.definition.encode("utf-8")))
            if fn is None:
                raise ValueError("no decoder")
        except Exception as exc:
            raise UndecodableTypeError(
                f"{str(self.path)!r}: cannot decode {info.type_name} on {topic!r}: {exc}") from exc

        def decode(data: bytes):
            try:
                return fn(data)
            except Exception as exc:
                raise UndecodableTypeError(
                    f"{str(self.path)!r}: a message on {topic!r} does not decode as "
                    f"{info.type_name}: {exc}") from exc

        return decode

    def messages(self, topics: Iterable[str] | None = None) -> Iterator[BagMessage]:
        """Messages of the selected topics (all by default), file by file."""
        wanted = None if topics is None else set(topics)
        for ix in self._index:
            if ix.complete:
                yield from self._messages_indexed(ix, wanted)
            else:
                yield from self._messages_scan(ix, wanted)

    def _messages_indexed(self, ix: _FileIndex, wanted) -> Iterator[BagMessage]:
        with open(ix.path, "rb") as fh:
            reader = make_reader(fh, validate_crcs=True)   # a damaged chunk is an error, not data
            topic_list = None if wanted is None else sorted(wanted)
            items = reader.iter_messages(topics=topic_list, log_time_order=True)
            last_ns = None                 # log time of the last message read
            while True:
                try:
                    schema, channel, msg = next(items)
                except StopIteration:
                    return
                except Exception as exc:   # a chunk that does not decompress or parse
                    raise _corrupt(ix.path, last_ns, self.start_ns, exc) from None
                last_ns = msg.log_time
                yield BagMessage(channel.topic, schema.name if schema else "", msg.data,
                                 msg.log_time, msg.publish_time, msg.sequence)

    def _messages_scan(self, ix: _FileIndex, wanted) -> Iterator[BagMessage]:
        channels: dict[int, tuple[str, str]] = {}
        schemas: dict[int, str] = {}
        with open(ix.path, "rb") as fh:
            records = StreamReader(fh, validate_crcs=True).records
            last_ns = None
            while True:
                try:
                    rec = next(records)
                except StopIteration:
                    return
                except EndOfFile:
                    return  # the cut; already reported when the bag was opened
                except Exception as exc:   # damaged before the cut: an error, not data
                    raise _corrupt(ix.path, last_ns, ix.start_ns, exc) from None
                if isinstance(rec, Schema):
                    schemas[rec.id] = rec.name
                elif isinstance(rec, Channel):
                    channels[rec.id] = (rec.topic, schemas.get(rec.schema_id, ""))
                elif isinstance(rec, Message):
                    last_ns = rec.log_time
                    topic, type_name = channels.get(rec.channel_id, ("", ""))
                    if wanted is None or topic in wanted:
                        yield BagMessage(topic, type_name, rec.data, rec.log_time,
                                         rec.publish_time, rec.sequence)
                elif isinstance(rec, Footer):
                    return
