"""Offline analysis: the monitor pipeline on a bag's heave topic, as fast as the CPU allows.

No ROS graph and no rclpy: heave messages (``geometry_msgs/msg/PointStamped``, z = heave [m],
positive up) are decoded from the bag's own schema (``mcap_ros2``), pushed through
:class:`riser_monitor.monitor.chain.MonitorPipeline` on data time (the header stamps, as the live
nodes do), and the outputs are written as ``riser_msgs`` CDR (serialized by ``rosbags`` from
the installed ``.msg`` definitions) to an output bag, each with the log time of the heave
message that produced it:

    /heave/estimate   riser_msgs/msg/HeaveEstimate
    /riser/stability  riser_msgs/msg/StabilityAssessment
    /riser/state      riser_msgs/msg/RiserState
    /riser/alarm      riser_msgs/msg/RegimeAlarm

The :class:`OfflineSummary` tells the regimes seen, the worst alarm (and when it was first
reached), the largest simulated bending stress (when and where), and the speed as a multiple
of real time.  A progress bar goes to stderr.
"""
from __future__ import annotations

import enum
import math
import os
import sys
import time
import dataclasses
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Iterable, TextIO

import numpy as np

from .reader import BagError, BagReader, MissingTopicError, UndecodableTypeError
from .schema import DefinitionSource
from .writer import BagWriter, WriterOptions

HEAVE_TYPE = "geometry_msgs/msg/PointStamped"
OUTPUT_TOPICS = {
    "HeaveEstimate": ("/heave/estimate", "riser_msgs/msg/HeaveEstimate"),
    "SeaState": ("/heave/sea_state", "riser_msgs/msg/SeaState"),
    "StabilityResult": ("/riser/stability", "riser_msgs/msg/StabilityAssessment"),
    "RiserStateSummary": ("/riser/state", "riser_msgs/msg/RiserState"),
    "AlarmOutput": ("/riser/alarm", "riser_msgs/msg/RegimeAlarm"),
    "FatigueSummary": ("/riser/fatigue", "riser_msgs/msg/Fatigue"),
}
LEVEL_NAMES = {0: "ok", 1: "warn", 2: "alarm", 3: "critical", 4: "stale"}
SEVERITY = {0: 0, 4: 1, 1: 2, 2: 3, 3: 4}  # stale ranks above ok, below warn


def find_heave_topic(reader: BagReader, topic: str | None = None) -> str:
    """The heave topic: the one named, else ``.../platform/heave``, else the only PointStamped."""
    if topic:
        reader.require_topic(topic, (HEAVE_TYPE,))
        return topic
    candidates = [t for t, i in reader.topics.items() if i.type_name == HEAVE_TYPE]
    named = [t for t in candidates if t.endswith("platform/heave")]
    if len(named) == 1:
        return named[0]
    if len(candidates) == 1:
        return candidates[0]
    raise MissingTopicError(
        f"{str(reader.path)!r}: no heave topic ({HEAVE_TYPE} on .../platform/heave) among "
        f"{ {t: i.type_name for t, i in reader.topics.items()} }"
        + ("; several PointStamped topics: name one" if len(candidates) > 1 else ""))


def stamp_seconds(header) -> float:
    return float(header.stamp.sec) + 1e-9 * float(header.stamp.nanosec)


class ProgressBar:
    """``[#####.....]  45%  1234/5000  120x real time`` on one stderr line, at most 5 per second."""

    def __init__(self, total: int, *, stream: TextIO | None = None, enabled: bool = True,
                 label: str = "offline"):
        self.total = max(int(total), 1)
        self.stream = stream or sys.stderr
        self.enabled = enabled
        self.label = label
        self._last = 0.0
        self._t0 = time.perf_counter()

    def update(self, done: int, data_s: float = 0.0, force: bool = False) -> None:
        if not self.enabled:
            return
        now = time.perf_counter()
        if not force and now - self._last < 0.2:
            return
        self._last = now
        frac = min(done / self.total, 1.0)
        bar = "#" * int(30 * frac) + "." * (30 - int(30 * frac))
        wall = max(now - self._t0, 1e-9)
        speed = f"  {data_s / wall:7.0f}x real time" if data_s > 0 else ""
        self.stream.write(f"\r{self.label} [{bar}] {100 * frac:5.1f}%  {done}/{self.total}{speed}")
        self.stream.flush()

    def close(self, done: int, data_s: float = 0.0) -> None:
        if self.enabled:
            self.update(done, data_s, force=True)
            self.stream.write("\n")
            self.stream.flush()


def make_encoder(definitions: DefinitionSource, frame_id: str = ""):
    """The live nodes' own conversions when rclpy and riser_msgs are importable, else rosbags."""
    try:
        return ConversionsEncoder(frame_id)
    except ImportError:
        return OutputEncoder(definitions, frame_id)


class ConversionsEncoder:
    """Pipeline outputs -> riser_msgs CDR through ``riser_monitor.conversions`` (what the nodes
    publish) and ``rclpy.serialization.serialize_message`` (works without a running graph)."""

    backend = "rclpy"

    def __init__(self, frame_id: str = ""):
        from rclpy.serialization import serialize_message

        from riser_monitor import conversions as c

        self.frame_id = frame_id
        self._serialize = serialize_message
        self._convert = {"HeaveEstimate": c.heave_estimate_to_msg, "SeaState": c.sea_state_to_msg,
                         "StabilityResult": c.stability_to_msg,
                         "RiserStateSummary": c.state_to_msg, "AlarmOutput": c.alarm_to_msg,
                         "FatigueSummary": c.fatigue_to_msg}

    def encode(self, out) -> tuple[str, str, bytes] | None:
        name = type(out).__name__
        fn = self._convert.get(name)
        if fn is None:
            return None
        topic, type_name = OUTPUT_TOPICS[name]
        return topic, type_name, self._serialize(fn(out, frame_id=self.frame_id))


class OutputEncoder:
    """Pipeline outputs -> riser_msgs CDR bytes, with rosbags' serializer built from the .msg text
    (no rclpy needed).

    Every message field takes the output attribute of the same name (enums as their integer
    value, arrays as float64); ``header.stamp`` is the output's ``stamp_s``.
    """

    backend = "rosbags"

    def __init__(self, definitions: DefinitionSource, frame_id: str = ""):
        from rosbags.typesys import Stores, get_types_from_msg, get_typestore

        self.definitions = definitions
        self.frame_id = frame_id
        self.store = get_typestore(Stores.ROS2_JAZZY)
        for _, type_name in OUTPUT_TOPICS.values():
            self.store.register(get_types_from_msg(definitions.full_text(type_name), type_name))
        T = self.store.types
        self._time = T["builtin_interfaces/msg/Time"]
        self._header = T["std_msgs/msg/Header"]
        self._fields = {tn: [f[0] for f in self.store.fielddefs[tn][1]]
                        for _, tn in OUTPUT_TOPICS.values()}

    def header(self, stamp_s: float):
        if not math.isfinite(stamp_s):
            stamp_s = 0.0
        ns = int(round(stamp_s * 1e9))
        return self._header(stamp=self._time(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000),
                            frame_id=self.frame_id)

    def encode(self, out) -> tuple[str, str, bytes] | None:
        key = OUTPUT_TOPICS.get(type(out).__name__)
        if key is None:
            return None
        topic, type_name = key
        cls = self.store.types[type_name]
        values = {}
        flat = out.message_fields() if hasattr(out, "message_fields") else None
        for name in self._fields[type_name]:
            if name == "header":
                values[name] = self.header(getattr(out, "stamp_s", math.nan))
                continue
            v = flat[name] if flat is not None else getattr(out, name)
            if isinstance(v, list):
                v = np.asarray(v, dtype=np.float64)
            if isinstance(v, enum.Enum):
                v = int(v.value)
            elif isinstance(v, np.ndarray):
                v = np.ascontiguousarray(v, dtype=np.float64 if v.dtype.kind == "f" else v.dtype)
            elif isinstance(v, (np.floating,)):
                v = float(v)
            elif isinstance(v, (np.integer,)):
                v = int(v)
            elif isinstance(v, np.bool_):
                v = bool(v)
            values[name] = v
        return topic, type_name, bytes(self.store.serialize_cdr(cls(**values), type_name))


@dataclass
class OfflineSummary:
    """What the offline analysis saw (times are data time = heave stamps [s since epoch])."""

    bag: str
    heave_topic: str
    samples: int = 0
    data_start_s: float = math.nan
    data_end_s: float = math.nan
    wall_s: float = 0.0
    estimates: int = 0
    states: int = 0
    alarms: int = 0
    regimes_seen: list[str] = field(default_factory=list)         # alarm verdicts, in order seen
    map_regimes_seen: list[str] = field(default_factory=list)     # stability-map regimes
    worst_level: str = "ok"
    worst_level_value: int = 0
    worst_level_first_s: float = math.nan
    worst_regime: str = ""
    worst_reason: str = ""
    final_level: str = ""
    final_regime: str = ""
    max_stress_pa: float = math.nan
    max_stress_s: float = math.nan
    max_stress_depth_m: float = math.nan
    fatigue_max_damage: float = math.nan      # [-] largest Miner damage at the end (issue 15)
    fatigue_worst_depth_m: float = math.nan   # [m] where
    fatigue_store: str = ""                   # the offline analysis's own store
    truncated: bool = False
    output: str = ""
    configuration_source: str = ""   # where the riser and chain settings came from
    configuration: dict = field(default_factory=dict, repr=False)
    levels: list[tuple[float, int, int]] = field(default_factory=list, repr=False)  # (t, level, regime)

    @property
    def duration_s(self) -> float:
        return (self.data_end_s - self.data_start_s) if self.samples > 1 else 0.0

    @property
    def real_time_factor(self) -> float:
        return self.duration_s / self.wall_s if self.wall_s > 0 else math.inf

    def as_dict(self) -> dict:
        def rel(t):
            return t - self.data_start_s if math.isfinite(t) else math.nan

        return {
            "bag": self.bag, "heave_topic": self.heave_topic, "samples": self.samples,
            "duration_s": self.duration_s, "wall_s": self.wall_s,
            "real_time_factor": self.real_time_factor, "truncated": self.truncated,
            "estimates": self.estimates, "states": self.states, "alarms": self.alarms,
            "regimes_seen": self.regimes_seen, "map_regimes_seen": self.map_regimes_seen,
            "worst_alarm": {"level": self.worst_level, "regime": self.worst_regime,
                            "first_at_s": rel(self.worst_level_first_s), "reason": self.worst_reason},
            "final_alarm": {"level": self.final_level, "regime": self.final_regime},
            "max_bending_stress": {"stress_pa": self.max_stress_pa, "at_s": rel(self.max_stress_s),
                                   "depth_m": self.max_stress_depth_m},
            "fatigue": {"max_damage": self.fatigue_max_damage,
                        "worst_depth_m": self.fatigue_worst_depth_m, "store": self.fatigue_store},
            "output": self.output,
            "configuration_source": self.configuration_source,
            "configuration": self.configuration,
        }

    def text(self) -> str:
        d = self.as_dict()
        w, s = d["worst_alarm"], d["max_bending_stress"]
        lines = [
            f"bag            {self.bag}{' (TRUNCATED: read up to the cut)' if self.truncated else ''}",
            f"configuration  {self.configuration_source}",
            f"heave topic    {self.heave_topic}: {self.samples} samples over {self.duration_s:.1f} s",
            f"speed          {self.wall_s:.2f} s wall = {self.real_time_factor:.0f}x real time",
            f"regimes seen   {', '.join(self.regimes_seen) or 'none'}"
            f" (maps: {', '.join(self.map_regimes_seen) or 'none'})",
            f"worst alarm    {w['level'].upper()} ({w['regime']}) first at t = {w['first_at_s']:.1f} s: {w['reason']}",
            f"final alarm    {self.final_level.upper()} ({self.final_regime})",
            (f"max stress     {s['stress_pa'] / 1e6:.2f} MPa at t = {s['at_s']:.1f} s, z = {s['depth_m']:.0f} m"
             if math.isfinite(self.max_stress_pa) else "max stress     (no simulated state)"),
        ]
        if math.isfinite(self.fatigue_max_damage):
            lines.append(f"fatigue        max damage {self.fatigue_max_damage:.3g} at z = "
                         f"{self.fatigue_worst_depth_m:.0f} m (store {self.fatigue_store})")
        if self.output:
            lines.append(f"output bag     {self.output}")
        return "\n".join(lines)


def resolve_configuration(reader: BagReader, params=None, config=None,
                          riser_overrides: dict | None = None,
                          use_recorded: bool = True) -> tuple[object, object, str]:
    """(RiserParams, MonitorConfig, where they came from) for an offline analysis.

    By default the configuration the live monitor recorded in the bag (``bag/config.py``);
    ``params`` / ``config`` given replace it; ``riser_overrides`` (``--param NAME=VALUE``)
    change riser fields on top.  Without a record: the defaults (the paper's riser).
    """
    from riser_monitor.bag.config import read_configuration
    from riser_monitor.monitor.config import MonitorConfig, configuration_from_record
    from riser_monitor.physics.model.params import RiserParams, params_with_overrides

    record = read_configuration(reader) if use_recorded else None
    if record is not None:
        rec_params, rec_config = configuration_from_record(record)
        # the live monitor's fatigue store is its own: offline counts into one of its own
        from riser_monitor.monitor.fatigue_store import MEMORY
        rec_config = dataclasses.replace(
            rec_config, fatigue=dataclasses.replace(rec_config.fatigue, store_path=MEMORY))
        source = (f"recorded in the bag by the live monitor (riser {rec_params.fingerprint()}, "
                  f"{rec_params.tension_model} tension model)")
    else:
        rec_params, rec_config = RiserParams(), MonitorConfig()
        source = ("defaults (the paper's riser, inextensible): "
                  + ("the bag holds no configuration record" if use_recorded
                     else "recorded configuration ignored"))
    if params is not None:
        rec_params, source = params, "given by the caller"
    if config is not None:
        rec_config = config
    if riser_overrides:
        rec_params = params_with_overrides(rec_params, riser_overrides)
        source += "; riser overridden by --param " + ", ".join(
            f"{k}={v}" for k, v in riser_overrides.items())
    return rec_params, rec_config, source


class OutputRefusedError(BagError):
    """``--output`` names the input bag, a recording, or a file that is not an analysis output."""


def check_output_replaceable(bag: str | Path, output: str | Path) -> None:
    """Refuse an ``output`` that the analysis must not replace: the input bag itself, or an
    existing file or directory that is not an earlier analysis output (a bag whose topics are
    all ``OUTPUT_TOPICS``): re-runs replace their own derived data, never a recording."""
    out, src = Path(output), Path(bag)
    if out.exists() and src.exists() and out.resolve() == src.resolve():
        raise OutputRefusedError(f"--output {str(output)!r} is the input bag; name another file")
    if not out.exists():
        return
    try:
        topics = set(BagReader(out).topics)
    except BagError as exc:
        raise OutputRefusedError(f"--output {str(output)!r} exists and is not an analysis output "
                                 f"({exc}); it was left untouched") from None
    ours = {t for t, _ in OUTPUT_TOPICS.values()}
    if not topics <= ours:
        raise OutputRefusedError(
            f"--output {str(output)!r} holds a recording (topics {sorted(topics - ours)}); it was "
            "left untouched: the analysis replaces only its own outputs")


def analyze_bag(bag: str | Path, *, output: str | Path | None = None, heave_topic: str | None = None,
                params=None, config=None, pipeline=None, progress: bool = True,
                definitions: DefinitionSource | None = None,
                on_warning: Callable[[str], None] | None = None,
                writer_options: WriterOptions | None = None,
                riser_overrides: dict | None = None,
                use_recorded_config: bool = True) -> OfflineSummary:
    """Run the monitor pipeline on ``bag``'s heave topic; optionally write ``output`` bag.

    The chain is built from the configuration recorded in the bag (the live monitor's), unless
    ``params``/``config``/``pipeline`` are given (:func:`resolve_configuration`).

    Raises :class:`~riser_monitor.bag.reader.BagError` subclasses for a file that is not MCAP,
    a bag without a heave topic or a heave message that does not decode; a truncated bag is
    analysed up to the cut (``summary.truncated``; a warning through ``on_warning``).
    """
    if output is not None:
        check_output_replaceable(bag, output)
    reader = BagReader(bag, on_warning=on_warning)
    topic = find_heave_topic(reader, heave_topic)
    decode = reader.decoder(topic)
    messages = reader.messages([topic])
    first = next(messages, None)
    if first is None:
        raise MissingTopicError(f"{str(bag)!r}: topic {topic!r} holds no message")
    msg0 = decode(first.data)  # refuse an undecodable heave topic before any work
    if not hasattr(msg0, "point") or not hasattr(msg0, "header"):
        raise UndecodableTypeError(f"{str(bag)!r}: {topic!r} does not carry PointStamped heave")

    source = "given pipeline"
    own_pipeline = pipeline is None
    earlier_store = None        # an earlier run's derived store: set aside, restored on failure
    if own_pipeline:
        params, config, source = resolve_configuration(reader, params, config, riser_overrides,
                                                       use_recorded_config)
        run_config = offline_fatigue_config(config, output)
        if run_config is not config:
            earlier_store = EarlierStore(run_config.fatigue.store_path)
    from riser_monitor.monitor.config import effective_configuration

    done = False
    encoder = writer = None
    partial = None              # a single-file output is written beside it, moved on success
    bar = None
    try:
        if own_pipeline:
            from riser_monitor.monitor.chain import MonitorPipeline
            pipeline = MonitorPipeline(params, run_config)
        definitions = definitions or DefinitionSource()
        if output is not None:
            encoder = make_encoder(definitions)
            target = Path(output)
            if target.suffix == ".mcap":
                partial = target.with_name(target.stem + ".partial.mcap")
            writer = BagWriter(partial or output, writer_options or WriterOptions(flush_period_s=0),
                               definitions=definitions, overwrite=True)  # derived data: re-runs replace it
            for t, ty in OUTPUT_TOPICS.values():
                writer.add_topic(t, ty, definition=definitions.full_text(ty))

        summary = OfflineSummary(bag=str(bag), heave_topic=topic, truncated=reader.truncated,
                                 output=str(output) if output is not None else "",
                                 configuration_source=source,
                                 configuration=effective_configuration(
                                     pipeline.params, pipeline.config,
                                     maps=pipeline.stability.maps_used()))
        if writer is not None:   # the output bag says how it was judged, as a recording does
            from riser_monitor.bag.config import METADATA_NAME, to_metadata
            writer.add_metadata(METADATA_NAME, to_metadata(summary.configuration))
        total = reader.topics[topic].message_count
        bar = ProgressBar(total, enabled=progress)
        t_wall0 = time.perf_counter()

        def handle(outs, log_ns: int):
            for out in outs:
                name = type(out).__name__
                if name == "HeaveEstimate":
                    summary.estimates += 1
                elif name == "StabilityResult":
                    label = out.regime.name.lower()
                    if label not in summary.map_regimes_seen:
                        summary.map_regimes_seen.append(label)
                elif name == "RiserStateSummary":
                    summary.states += 1
                    if not (out.max_bending_stress_pa <= summary.max_stress_pa):  # NaN-safe max
                        summary.max_stress_pa = float(out.max_bending_stress_pa)
                        summary.max_stress_s = float(out.stamp_s)
                        summary.max_stress_depth_m = float(out.max_bending_stress_depth_m)
                elif name == "FatigueSummary":
                    summary.fatigue_max_damage = float(out.max_damage)
                    summary.fatigue_worst_depth_m = float(out.worst_depth_m)
                    summary.fatigue_store = out.store_path
                elif name == "AlarmOutput":
                    summary.alarms += 1
                    level, regime = int(out.level), int(out.regime)
                    summary.levels.append((float(out.stamp_s), level, regime))
                    label = out.regime.name.lower()
                    if label not in summary.regimes_seen:
                        summary.regimes_seen.append(label)
                    if summary.alarms == 1 or \
                            SEVERITY.get(level, 0) > SEVERITY.get(summary.worst_level_value, 0):
                        summary.worst_level_value = level
                        summary.worst_level = LEVEL_NAMES.get(level, str(level))
                        summary.worst_level_first_s = float(out.stamp_s)
                        summary.worst_regime = label
                        summary.worst_reason = out.reason
                    summary.final_level = LEVEL_NAMES.get(level, str(level))
                    summary.final_regime = label
                if writer is not None:
                    enc = encoder.encode(out)
                    if enc is not None:
                        writer.write(enc[0], enc[2], log_time_ns=log_ns)

        def samples():
            yield first, msg0
            for m in messages:
                yield m, decode(m.data)

        log_ns = first.log_time_ns
        for m, msg in samples():
            log_ns = m.log_time_ns
            t = stamp_seconds(msg.header)
            if summary.samples == 0:
                summary.data_start_s = t
            summary.samples += 1
            summary.data_end_s = t if not math.isfinite(summary.data_end_s) else max(summary.data_end_s, t)
            handle(pipeline.push_heave(t, float(msg.point.z)), log_ns)
            if progress and summary.samples % 64 == 0:
                bar.update(summary.samples, summary.data_end_s - summary.data_start_s)
        handle(pipeline.finish(), log_ns)   # the fatigue of the last stretch, as the store has it
        done = True
    finally:
        if own_pipeline:
            try:
                if pipeline is not None:
                    pipeline.close()
            finally:
                if earlier_store is not None:
                    earlier_store.commit() if done else earlier_store.restore()
        if bar is not None:
            summary.wall_s = time.perf_counter() - t_wall0
            bar.close(summary.samples, summary.duration_s)
        if writer is not None:
            writer.close()
            if partial is not None:    # a failed run (a damaged chunk) keeps the earlier output
                if done:
                    os.replace(partial, output)
                else:
                    partial.unlink(missing_ok=True)
    return summary


def offline_fatigue_config(config, output):
    """The offline analysis counts fatigue into a store of its own, unless the configuration
    names one (``fatigue.store_path`` other than the default ``:memory:``):
    ``<output>.fatigue.sqlite`` beside the output bag (derived data: replaced on a re-run, like
    the bag), else in memory (not kept).  Never the live monitor's store by default.

    Returns ``config`` itself when it keeps its own store.  The path is only named here; an
    earlier run's store there is the caller's to set aside (:class:`EarlierStore`), as
    :func:`analyze_bag` does, so that a failed re-run keeps it."""
    from riser_monitor.monitor.fatigue_store import MEMORY
    fat = config.fatigue
    if not fat.enabled or fat.store_path != MEMORY or output is None:
        return config           # told otherwise, or nothing to keep it beside (in memory)
    path = str(output) + ".fatigue.sqlite"
    return dataclasses.replace(config, fatigue=dataclasses.replace(fat, store_path=path))


class EarlierStore:
    """An earlier offline run's SQLite store (with its ``-wal``/``-shm`` files), moved aside to
    ``<path>.previous`` so that this run counts from zero, and put back if this run fails:
    a re-run replaces its derived data only when it completes, like the output bag."""

    SUFFIXES = ("", "-wal", "-shm")

    def __init__(self, path: str):
        self.path = str(path)
        self.aside = self.path + ".previous"
        self._drop(self.aside)                   # a leftover of a run that was killed
        self.moved = []
        for suffix in self.SUFFIXES:
            if os.path.lexists(self.path + suffix):
                os.replace(self.path + suffix, self.aside + suffix)
                self.moved.append(suffix)

    @classmethod
    def _drop(cls, path: str) -> None:
        for suffix in cls.SUFFIXES:
            Path(path + suffix).unlink(missing_ok=True)

    def commit(self) -> None:
        """This run completed: the earlier store is gone."""
        self._drop(self.aside)
        self.moved = []

    def restore(self) -> None:
        """This run failed: its partial store is removed and the earlier one put back."""
        self._drop(self.path)
        for suffix in self.moved:
            os.replace(self.aside + suffix, self.path + suffix)
        self.moved = []


def verdict_at(levels: Iterable[tuple[float, int, int]], t_s: float) -> tuple[int, int] | None:
    """(level, regime) in force at data time ``t_s`` from a list of (stamp, level, regime)."""
    last = None
    for stamp, level, regime in levels:
        if stamp <= t_s + 1e-9:
            last = (level, regime)
        else:
            break
    return last
