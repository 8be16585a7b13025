"""Durable fatigue damage: an embedded SQLite store per riser (fingerprint) and hot spot.

One file per riser: ``meta`` (schema version, riser fingerprint, S-N curve, SCF, thickness,
DFF, station depths, created), ``hotspot`` (one row per station and side of the section: the
accumulated Miner damage of closed cycles, their count, the range histogram, and the rainflow
state: residue, newest sample, trend) and ``progress`` (the data stamp of the newest stress
sample counted, the data time counted).

Durability: WAL journal, ``synchronous = FULL`` (a commit is on disk when ``commit``
returns), exclusive locking (a second process opening the same store is refused instead of
counting twice).  The caller commits every ``commit_interval_s`` of data time, so a SIGKILL
loses at most that interval of counting: restarting resumes from the last commit, and stress
samples stamped at or before the committed stamp are skipped (replayed data are not counted
twice).  A store of another riser or made with other S-N settings is refused
(:class:`FatigueStoreMismatchError`); a corrupt file raises :class:`FatigueStoreError` naming
it and is never reset.
"""
from __future__ import annotations

import json
import math
import os
import sqlite3
import time
from pathlib import Path

import numpy as np

SCHEMA_VERSION = 1
MEMORY = ":memory:"


def _blob(values) -> bytes:
    """Float array as little-endian float64 bytes (histograms and residues; JSON text cost
    ~30 ms per commit of 202 hot spots, bench/bench_fatigue.py)."""
    return np.ascontiguousarray(values, dtype="<f8").tobytes()


def _floats(value) -> np.ndarray:
    """Inverse of :func:`_blob`; JSON text (stores written before the blobs) is read too."""
    if isinstance(value, (bytes, memoryview)):
        if len(value) % 8:
            raise FatigueStoreError(f"fatigue store: a float array of {len(value)} bytes (corrupt)")
        return np.frombuffer(value, dtype="<f8").astype(float)
    return np.asarray(json.loads(value), dtype=float)


class FatigueStoreError(RuntimeError):
    """The store cannot be used (corrupt, locked, unwritable); nothing was reset."""


class FatigueStoreMismatchError(FatigueStoreError):
    """The store holds the damage of another riser or other S-N settings."""


def default_store_dir() -> Path:
    """$XDG_STATE_HOME/riser_monitor, else ~/.local/state/riser_monitor."""
    base = os.environ.get("XDG_STATE_HOME") or str(Path.home() / ".local" / "state")
    return Path(base) / "riser_monitor"


def resolve_store_path(store_path: str, fingerprint: str, name: str = "riser") -> str:
    """``""`` -> the default dir; a directory -> ``fatigue_<name>_<fingerprint>.sqlite`` in it;
    ``:memory:`` -> not kept; anything else: that file."""
    if store_path == MEMORY:
        return MEMORY
    p = Path(store_path) if store_path else default_store_dir()
    if not store_path or p.is_dir() or store_path.endswith(os.sep):
        safe = "".join(ch if ch.isalnum() or ch in "-_" else "_" for ch in name.strip("/")) or "riser"
        p = p / f"fatigue_{safe}_{fingerprint}.sqlite"
    return str(p)


class FatigueStore:
    """Open (or create) the store at ``path`` for ``identity`` (dict of the riser fingerprint
    and the S-N settings that must match) with ``hotspots`` rows."""

    def __init__(self, path: str, identity: dict, hotspots: int, depths_m):
        self.path = str(path)
        self.identity = {k: identity[k] for k in sorted(identity)}
        self.hotspots = int(hotspots)
        if self.path != MEMORY:
            try:
                Path(self.path).parent.mkdir(parents=True, exist_ok=True)
            except OSError as exc:
                raise FatigueStoreError(f"fatigue store {self.path!r}: cannot create its "
                                        f"directory ({exc})") from None
        existed = self.path != MEMORY and Path(self.path).exists() and Path(self.path).stat().st_size > 0
        try:
            self.db = sqlite3.connect(self.path, isolation_level=None, timeout=0.5)
            self.db.execute("PRAGMA locking_mode = EXCLUSIVE")
            if self.path != MEMORY:
                mode = self.db.execute("PRAGMA journal_mode = WAL").fetchone()[0]
                if str(mode).lower() != "wal":
                    raise sqlite3.OperationalError(f"journal mode {mode}, WAL refused")
            self.db.execute("PRAGMA synchronous = FULL")
            self.db.execute("BEGIN IMMEDIATE")         # takes the exclusive lock now
            check = self.db.execute("PRAGMA quick_check").fetchone()[0]
            if check != "ok":
                raise sqlite3.DatabaseError(f"integrity check: {check}")
            tables = {r[0] for r in self.db.execute(
                "SELECT name FROM sqlite_master WHERE type = 'table'")}
            if existed and tables != {"meta", "hotspot", "progress"}:
                raise sqlite3.DatabaseError(f"not a fatigue store (tables {sorted(tables)})")
            if not existed or not tables:
                self._create(depths_m)
            self.db.execute("COMMIT")
        except sqlite3.OperationalError as exc:
            self._close_quietly()
            if "locked" in str(exc):
                raise FatigueStoreError(f"fatigue store {self.path!r} is in use by another "
                                        "process (one counter per riser)") from None
            raise FatigueStoreError(f"fatigue store {self.path!r}: {exc}") from None
        except sqlite3.DatabaseError as exc:
            self._close_quietly()
            raise FatigueStoreError(
                f"fatigue store {self.path!r} is corrupt or not a fatigue store ({exc}); it was "
                "left untouched: move it away to start counting anew, or restore a copy") from None
        self._check_identity()

    def _close_quietly(self):
        try:
            self.db.close()
        except Exception:
            pass

    # ---- schema -------------------------------------------------------------------------
    def _create(self, depths_m) -> None:
        db = self.db
        db.execute("CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL)")
        db.execute("CREATE TABLE hotspot (idx INTEGER PRIMARY KEY, damage REAL NOT NULL, "
                   "cycles REAL NOT NULL, histogram TEXT NOT NULL, residue TEXT NOT NULL, "
                   "last_value REAL, trend INTEGER NOT NULL)")
        db.execute("CREATE TABLE progress (id INTEGER PRIMARY KEY CHECK (id = 1), "
                   "last_stamp_s REAL NOT NULL, counted_s REAL NOT NULL, updated TEXT)")
        meta = dict(self.identity, schema_version=SCHEMA_VERSION, hotspots=self.hotspots,
                    depth_m=[float(d) for d in depths_m],
                    created=time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()))
        db.executemany("INSERT INTO meta VALUES (?, ?)",
                       [(k, json.dumps(v)) for k, v in meta.items()])
        db.executemany("INSERT INTO hotspot VALUES (?, 0.0, 0.0, '[]', '[]', NULL, 0)",
                       [(i,) for i in range(self.hotspots)])
        db.execute("INSERT INTO progress VALUES (1, ?, 0.0, NULL)", (-math.inf,))

    def _check_identity(self) -> None:
        meta = {k: json.loads(v) for k, v in self.db.execute("SELECT key, value FROM meta")}
        if meta.get("schema_version") != SCHEMA_VERSION:
            raise FatigueStoreError(f"fatigue store {self.path!r} has schema "
                                    f"{meta.get('schema_version')!r}, expected {SCHEMA_VERSION}")
        differ = {k: (meta.get(k), v) for k, v in self.identity.items() if meta.get(k) != v}
        if meta.get("hotspots") != self.hotspots:
            differ["hotspots"] = (meta.get("hotspots"), self.hotspots)
        if differ:
            self.close()
            txt = ", ".join(f"{k}: store {a!r} vs configured {b!r}" for k, (a, b) in differ.items())
            raise FatigueStoreMismatchError(
                f"fatigue store {self.path!r} belongs to another riser or other fatigue settings "
                f"({txt}); refused: configure another store path")
        self.meta = meta

    # ---- read / write -------------------------------------------------------------------
    def load(self) -> dict:
        """Everything stored: damage, cycles (n,), histograms (n, bins), residues, last values,
        trends, last_stamp_s, counted_s."""
        rows = self.db.execute("SELECT idx, damage, cycles, histogram, residue, last_value, trend "
                               "FROM hotspot ORDER BY idx").fetchall()
        last_stamp, counted = self.db.execute(
            "SELECT last_stamp_s, counted_s FROM progress WHERE id = 1").fetchone()
        return {
            "damage": np.array([r[1] for r in rows], dtype=float),
            "cycles": np.array([r[2] for r in rows], dtype=float),
            "histograms": [_floats(r[3]) for r in rows],
            "residues": [_floats(r[4]) for r in rows],
            "last_values": [math.nan if r[5] is None else float(r[5]) for r in rows],
            "trends": [int(r[6]) for r in rows],
            "last_stamp_s": float(last_stamp), "counted_s": float(counted),
        }

    def commit(self, damage, cycles, histograms, rainflow, last_stamp_s: float,
               counted_s: float) -> None:
        """Write the whole state in one transaction (durable when this returns); ``rainflow``
        is the StreamingRainflow of all hot spots."""
        lv, tr, residues = rainflow.last_values, rainflow.trends, rainflow.residues
        rows = [(float(damage[i]), float(cycles[i]), _blob(histograms[i]), _blob(residues[i]),
                 None if not math.isfinite(lv[i]) else float(lv[i]), int(tr[i]), i)
                for i in range(self.hotspots)]
        try:
            self.db.execute("BEGIN IMMEDIATE")
            self.db.executemany("UPDATE hotspot SET damage = ?, cycles = ?, histogram = ?, "
                                "residue = ?, last_value = ?, trend = ? WHERE idx = ?", rows)
            self.db.execute("UPDATE progress SET last_stamp_s = ?, counted_s = ?, updated = ? "
                            "WHERE id = 1", (float(last_stamp_s), float(counted_s),
                                             time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())))
            self.db.execute("COMMIT")
        except sqlite3.Error as exc:
            try:
                self.db.execute("ROLLBACK")
            except sqlite3.Error:
                pass
            raise FatigueStoreError(f"fatigue store {self.path!r}: commit failed ({exc})") from None

    def close(self) -> None:
        try:
            self.db.close()
        except sqlite3.Error:
            pass
