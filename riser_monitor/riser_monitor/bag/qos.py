"""Offered QoS profiles in rosbag2's channel-metadata form (bag metadata version 9).

rosbag2 (``rosbag2_storage/src/rosbag2_storage/qos.cpp``) stores, in the MCAP channel metadata
key ``offered_qos_profiles``, a YAML sequence with one map per publisher that was offering the
topic when it was recorded.  From metadata version 9 on (ROS 2 Jazzy) the policies are strings
(``keep_last``, ``reliable``, ``volatile``, ``automatic``, ...), durations are ``{sec, nsec}``
maps.  Version 8 readers expect integers instead; that is why every file we write also carries
the ``rosbag2`` Metadata record declaring version 9 (see :mod:`riser_monitor.bag.writer`).

No rclpy here: :func:`profile_from_rclpy` reads the attributes of an ``rclpy.qos.QoSProfile``
without importing rclpy.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable

import yaml

METADATA_VERSION = 9

# rmw_qos_*_policy_to_str strings (rmw/src/qos_string_conversions.c)
HISTORY = ("system_default", "keep_last", "keep_all", "unknown")
RELIABILITY = ("system_default", "reliable", "best_effort", "unknown", "best_available")
DURABILITY = ("system_default", "transient_local", "volatile", "unknown", "best_available")
LIVELINESS = ("system_default", "automatic", "manual_by_node", "manual_by_topic", "unknown",
              "best_available")

# RMW_DURATION_INFINITE and RMW_DURATION_UNSPECIFIED in nanoseconds
DURATION_INFINITE_NS = 9223372036854775807
DURATION_UNSPECIFIED_NS = 0


@dataclass(frozen=True, kw_only=True)
class QosRecord:
    """One offered QoS profile as rosbag2 records it."""

    history: str = "keep_last"               # HISTORY
    depth: int = 10                          # [messages]
    reliability: str = "reliable"            # RELIABILITY
    durability: str = "volatile"             # DURABILITY
    deadline_ns: int = DURATION_INFINITE_NS  # [ns]
    lifespan_ns: int = DURATION_INFINITE_NS  # [ns]
    liveliness: str = "automatic"            # LIVELINESS
    liveliness_lease_duration_ns: int = DURATION_INFINITE_NS  # [ns]
    avoid_ros_namespace_conventions: bool = False

    def __post_init__(self):
        for name, allowed in (("history", HISTORY), ("reliability", RELIABILITY),
                              ("durability", DURABILITY), ("liveliness", LIVELINESS)):
            if getattr(self, name) not in allowed:
                raise ValueError(f"QosRecord.{name} must be one of {allowed}, "
                                 f"got {getattr(self, name)!r}")
        if self.depth < 0:
            raise ValueError(f"QosRecord.depth must be >= 0, got {self.depth}")

    def to_yaml_dict(self) -> dict:
        def dur(ns: int) -> dict:
            ns = int(ns)
            return {"sec": ns // 1_000_000_000, "nsec": ns % 1_000_000_000}

        return {
            "history": self.history,
            "depth": int(self.depth),
            "reliability": self.reliability,
            "durability": self.durability,
            "deadline": dur(self.deadline_ns),
            "lifespan": dur(self.lifespan_ns),
            "liveliness": self.liveliness,
            "liveliness_lease_duration": dur(self.liveliness_lease_duration_ns),
            "avoid_ros_namespace_conventions": bool(self.avoid_ros_namespace_conventions),
        }

    @classmethod
    def from_yaml_dict(cls, d: dict) -> "QosRecord":
        def ns(v) -> int:
            return int(v["sec"]) * 1_000_000_000 + int(v["nsec"])

        def enum(value, table):  # version 8 stored integers
            return table[value] if isinstance(value, int) else str(value)

        return cls(
            history=enum(d["history"], HISTORY), depth=int(d.get("depth", 0)),
            reliability=enum(d["reliability"], RELIABILITY),
            durability=enum(d["durability"], DURABILITY),
            deadline_ns=ns(d["deadline"]), lifespan_ns=ns(d["lifespan"]),
            liveliness=enum(d["liveliness"], LIVELINESS),
            liveliness_lease_duration_ns=ns(d["liveliness_lease_duration"]),
            avoid_ros_namespace_conventions=bool(d.get("avoid_ros_namespace_conventions", False)))


def serialize_profiles(profiles: Iterable[QosRecord]) -> str:
    """YAML text for ``offered_qos_profiles`` ('' for none, which players read as default QoS)."""
    items = [p.to_yaml_dict() for p in profiles]
    if not items:
        return ""
    return yaml.safe_dump(items, sort_keys=False, default_flow_style=False)


def parse_profiles(text: str) -> list[QosRecord]:
    if not text or not text.strip():
        return []
    data = yaml.safe_load(text)
    if not isinstance(data, list):
        raise ValueError("offered_qos_profiles is not a YAML sequence")
    return [QosRecord.from_yaml_dict(d) for d in data]


def _duration_ns(value) -> int:
    if value is None:
        return DURATION_UNSPECIFIED_NS
    if hasattr(value, "nanoseconds"):
        return int(value.nanoseconds)
    return int(value)


def profile_from_rclpy(qos) -> QosRecord:
    """Convert an ``rclpy.qos.QoSProfile`` (e.g. ``TopicEndpointInfo.qos_profile``)."""
    def name(policy, table):
        label = getattr(policy, "name", str(policy)).lower()
        return label if label in table else "unknown"

    return QosRecord(
        history=name(qos.history, HISTORY), depth=int(qos.depth),
        reliability=name(qos.reliability, RELIABILITY),
        durability=name(qos.durability, DURABILITY),
        deadline_ns=_duration_ns(qos.deadline), lifespan_ns=_duration_ns(qos.lifespan),
        liveliness=name(qos.liveliness, LIVELINESS),
        liveliness_lease_duration_ns=_duration_ns(qos.liveliness_lease_duration),
        avoid_ros_namespace_conventions=bool(qos.avoid_ros_namespace_conventions))
