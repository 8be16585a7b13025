"""Full ``ros2msg`` message definitions, built the way rosbag2 builds them.

rosbag2 (``rosbag2_cpp/message_definitions/local_message_definition_source.cpp``, the same
algorithm as ``rosbag2_storage_mcap``'s ``message_definition_cache.cpp``) stores, as the MCAP
schema of a topic, the *raw* text of the type's ``.msg`` file (comments and constants kept)
followed, for each dependency, by a two-line delimiter

    ================================================================================   (80 '=')
    MSG: <dependency name exactly as written in the field, e.g. std_msgs/Header>

and that dependency's raw text.  Dependencies are found with a regular expression on the field
types (primitive types skipped, a bare ``Type`` means ``<same package>/Type``), visited
depth-first in lexicographic order (a ``std::set``), each one once.  The ``.msg`` files are read
from ``<prefix>/share/<package>/msg/<Type>.msg`` of the packages found through the ament index.

This module reads files only: no rclpy, no generated message packages.
"""
from __future__ import annotations

import json
import os
import re
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Mapping

DELIMITER = "=" * 80 + "\n"

# Same expressions as rosbag2 (ECMAScript regex; '^' only at the start of the text).
_MSG_FIELD_TYPE_RE = re.compile(r"(?:\A|\n)\s*([a-zA-Z0-9_/]+)(?:\[[^\]]*\])?\s+")
_ROS_NAME = r"[a-zA-Z][a-zA-Z0-9_]*"
_NO_NAMESPACE_RE = re.compile(rf"^({_ROS_NAME})/({_ROS_NAME})$")
_WITH_NAMESPACE_RE = re.compile(rf"^({_ROS_NAME})/({_ROS_NAME})/({_ROS_NAME})$")
_PRIMITIVE_TYPES = frozenset({
    "bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16",
    "int32", "uint32", "int64", "uint64", "string"})
_MAX_DEPTH = 50
_SOURCE_ROOT = Path(__file__).resolve().parents[3]  # <repo>/riser_monitor/riser_monitor/bag


class DefinitionNotFoundError(LookupError):
    """No ``.msg`` file for a type in any searched prefix."""


def split_type_name(type_name: str) -> tuple[str, str, str]:
    """``pkg/msg/Type`` or ``pkg/Type`` -> (pkg, namespace, Type); ValueError otherwise."""
    m = _NO_NAMESPACE_RE.match(type_name)
    if m:
        return m.group(1), "msg", m.group(2)
    m = _WITH_NAMESPACE_RE.match(type_name)
    if m:
        return m.group(1), m.group(2), m.group(3)
    raise ValueError(f"invalid message type name {type_name!r} (expected pkg/msg/Type)")


def normalize_type_name(type_name: str) -> str:
    """``pkg/Type`` -> ``pkg/msg/Type`` (the form used as schema name and topic type)."""
    pkg, ns, typ = split_type_name(type_name)
    return f"{pkg}/{ns}/{typ}"


def msg_dependencies(text: str, package: str) -> list[str]:
    """Non-primitive field types of a ``.msg`` text, sorted as rosbag2's ``std::set`` sorts."""
    deps: set[str] = set()
    for m in _MSG_FIELD_TYPE_RE.finditer(text):
        typ = m.group(1)
        if typ in _PRIMITIVE_TYPES:
            continue
        deps.add(typ if "/" in typ else f"{package}/{typ}")
    return sorted(deps)


def ament_prefixes() -> list[Path]:
    """Install prefixes to search: ``AMENT_PREFIX_PATH`` first, then this interpreter's prefix.

    The PyPI ROS wheels install their share/ tree into the virtual environment's root and do not
    set ``AMENT_PREFIX_PATH``; ``sys.prefix`` covers them.
    """
    prefixes = [Path(p) for p in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep) if p]
    for extra in (sys.prefix, "/opt/ros/jazzy"):
        p = Path(extra)
        if p not in prefixes:
            prefixes.append(p)
    return prefixes


@dataclass
class DefinitionSource:
    """Finds ``.msg`` files and builds full definitions (cached per type).

    ``share_dirs`` maps a package name to its share directory and wins over the prefixes (used
    to point at a source tree, e.g. ``{"riser_msgs": Path("riser_msgs")}``).  A package found in
    no prefix is looked for last in this repository's source tree (``<repo>/<package>/msg``),
    so offline analysis works in a checkout that is not built; rosidl installs those files
    unchanged.
    """

    prefixes: list[Path] = field(default_factory=ament_prefixes)
    share_dirs: Mapping[str, Path] = field(default_factory=dict)
    _texts: dict[str, str] = field(default_factory=dict, init=False, repr=False)

    def share_dir(self, package: str) -> Path:
        if package in self.share_dirs:
            return Path(self.share_dirs[package])
        for prefix in self.prefixes:
            # ament index marker first (what ament_index_python does), then the bare share dir
            marker = prefix / "share" / "ament_index" / "resource_index" / "packages" / package
            candidate = prefix / "share" / package
            if marker.exists() and candidate.is_dir():
                return candidate
        for prefix in self.prefixes:
            candidate = prefix / "share" / package
            if candidate.is_dir():
                return candidate
        # not installed: a source checkout of this repository (riser_msgs/ beside riser_monitor/)
        source = _SOURCE_ROOT / package
        if (source / "package.xml").is_file() and (source / "msg").is_dir():
            return source
        raise DefinitionNotFoundError(
            f"package {package!r} not found in the ament prefixes "
            f"{[str(p) for p in self.prefixes]} (is the workspace sourced?)")

    def definition_file(self, type_name: str, extension: str = ".msg") -> Path:
        pkg, ns, typ = split_type_name(type_name)
        path = self.share_dir(pkg) / ns / f"{typ}{extension}"
        if not path.is_file():
            raise DefinitionNotFoundError(f"no definition file {path} for {type_name!r}")
        return path

    def msg_text(self, type_name: str) -> str:
        """Raw text of the type's ``.msg`` file, unchanged."""
        if type_name not in self._texts:
            # bytes -> str without newline translation, exactly as std::ifstream reads it
            self._texts[type_name] = self.definition_file(type_name).read_bytes().decode("utf-8")
        return self._texts[type_name]

    def full_text(self, type_name: str) -> str:
        """The complete ``ros2msg`` definition of ``type_name`` as rosbag2 writes it."""
        seen: set[str] = set()

        def append(name: str, depth: int) -> str:
            if depth <= 0:
                raise RecursionError(f"max recursion depth resolving definition of {type_name}")
            text = self.msg_text(name)
            pkg = split_type_name(name)[0]
            out = text
            for dep in msg_dependencies(text, pkg):
                if dep not in seen:
                    seen.add(dep)
                    out += "\n" + DELIMITER + f"MSG: {dep}\n" + append(dep, depth - 1)
            return out

        return append(type_name, _MAX_DEPTH)

    def dependency_names(self, type_name: str) -> list[str]:
        """All dependency type names, in the order they appear in :meth:`full_text`."""
        return [line[5:] for line in self.full_text(type_name).split("\n")
                if line.startswith("MSG: ")]

    def type_hash(self, type_name: str) -> str:
        """RIHS01 type hash from rosidl's generated ``<Type>.json`` ('' where there is none)."""
        try:
            path = self.definition_file(type_name, ".json")
            data = json.loads(path.read_text())
        except (DefinitionNotFoundError, OSError, ValueError):
            return ""
        want = normalize_type_name(type_name)
        for entry in data.get("type_hashes", []):
            if entry.get("type_name") == want:
                return str(entry.get("hash_string", ""))
        return ""


def split_full_text(text: str) -> list[tuple[str, str]]:
    """Inverse of :meth:`DefinitionSource.full_text`: [(name or '', text), ...].

    The first entry is the top-level definition (name '').
    """
    parts = text.split("\n" + DELIMITER)
    out = [("", parts[0])]
    for part in parts[1:]:
        header, _, body = part.partition("\n")
        if not header.startswith("MSG: "):
            raise ValueError(f"malformed ros2msg definition: expected 'MSG: ', got {header!r}")
        out.append((header[5:].strip(), body))
    return out

