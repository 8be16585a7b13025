"""Index of the shipped maps by riser fingerprint (issue 7: one riser, two tension models).

``data/maps/*.nc`` holds maps of several risers and tension models.  The loaders
(``stability_maps.load_floquet_map``, ``equilibrium_maps.load_equilibrium_map``) pick the
file whose stored ``fingerprint`` attribute equals ``params.fingerprint()``.  Only the
global attributes of each file are read (``scipy.io.netcdf_file`` with ``mmap=True``: the
header, no variable data); the index is cached per directory and rebuilt when a file in it
is added, removed or rewritten (names, sizes and modification times are the cache key).
"""
from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

from scipy.io import netcdf_file


@dataclass(frozen=True)
class MapEntry:
    """What the global attributes of one shipped map say about it."""

    path: Path
    kind: str                  # "floquet", "equilibrium", ...
    fingerprint: str           # RiserParams.fingerprint() of the riser it was made for
    tension_model: str
    a1: float
    k_n_m: float
    segments: int              # equilibrium maps: S (0 if not stored)
    n_modes: int               # Floquet maps: N (0 if not stored)

    def describe(self) -> str:
        extra = f", S = {self.segments}" if self.segments else (f", N = {self.n_modes}" if self.n_modes else "")
        return (f"{self.path.name} ({self.kind}, fingerprint {self.fingerprint}, {self.tension_model}, "
                f"A1 = {self.a1:g}, k = {self.k_n_m:.6g} N/m{extra})")


_CACHE: dict[str, tuple[tuple, list[MapEntry]]] = {}


def _text(v) -> str:
    return v.decode() if isinstance(v, bytes) else str(v)


def _number(v, default=0.0) -> float:
    try:
        return float(getattr(v, "ravel", lambda: [v])()[0])
    except (TypeError, ValueError, IndexError):
        return default


def _read_entry(path: Path) -> MapEntry | None:
    try:
        nc = netcdf_file(path, "r", mmap=True)
    except Exception:          # not netCDF-3 (or unreadable): not a map of ours
        return None
    try:
        attrs = dict(nc._attributes)
    finally:
        nc.close()
    if "kind" not in attrs or "fingerprint" not in attrs:
        return None
    return MapEntry(path=path, kind=_text(attrs["kind"]), fingerprint=_text(attrs["fingerprint"]),
                    tension_model=_text(attrs.get("param_tension_model", "inextensible")),
                    a1=_number(attrs.get("param_a1")),
                    k_n_m=_number(attrs.get("param_compensator_stiffness_n_m")),
                    segments=int(_number(attrs.get("meta_segments"))),
                    n_modes=int(_number(attrs.get("meta_n_modes"))))


def map_index(maps_dir: str | os.PathLike) -> list[MapEntry]:
    """All riser_monitor maps in ``maps_dir`` (sorted by file name), from their headers."""
    d = Path(maps_dir)
    files = sorted(d.glob("*.nc")) if d.is_dir() else []
    key = tuple((f.name, f.stat().st_size, f.stat().st_mtime_ns) for f in files)
    cached = _CACHE.get(str(d.resolve()) if d.exists() else str(d))
    if cached is not None and cached[0] == key:
        return cached[1]
    entries = [e for e in (_read_entry(f) for f in files) if e is not None]
    _CACHE[str(d.resolve()) if d.exists() else str(d)] = (key, entries)
    return entries


def find_maps(maps_dir: str | os.PathLike, kind: str, fingerprint: str) -> list[MapEntry]:
    """Maps of ``kind`` made for the riser with this ``fingerprint`` (file-name order)."""
    return [e for e in map_index(maps_dir) if e.kind == kind and e.fingerprint == fingerprint]


def shipped_listing(maps_dir: str | os.PathLike, kind: str) -> str:
    """One line per shipped map of ``kind``, for error messages."""
    entries = [e for e in map_index(maps_dir) if e.kind == kind]
    if not entries:
        return f"no {kind} maps in {maps_dir}"
    return "; ".join(e.describe() for e in entries)
