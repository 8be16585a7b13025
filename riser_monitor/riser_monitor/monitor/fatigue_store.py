"""Durable fatigue damage: an embedded SQLite store per riser (fingerprint) and hot spot.

One file per riser: ``meta`` (schema version, riser fingerprint, S-N curve, SCF, thickness,
DFF, station depths, created), ``bank`` (one row holding, per hot spot, i.e. per station and
side of the section, in station order: the accumulated Miner damage of closed cycles, their
count, the range histogram, and the rainflow state: residue, newest sample, trend; each a
little-endian float64 / int64 array, so a commit is one UPDATE of a few blobs, ~0.1 ms, where
one row per hot spot cost ~5 ms: bench/bench_fatigue.py) and ``progress`` (the data stamp of
the newest stress sample counted, the data time counted).  A store of schema 1 (one
``hotspot`` row per hot spot, written before) is converted to schema 2 when it is opened, in
one transaction, its numbers unchanged.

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

SCHEMA_VERSION = 2
MEMORY = ":memory:"
_TABLES = {1: {"meta", "hotspot", "progress"}, 2: {"meta", "bank", "progress"}}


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


def _ints(values) -> bytes:
    """Integer array as little-endian int64 bytes (residue sizes, trends)."""
    return np.ascontiguousarray(values, dtype="<i8").tobytes()


def _int_array(value) -> np.ndarray:
    if not isinstance(value, (bytes, memoryview)) or len(value) % 8:
        raise FatigueStoreError("fatigue store: an integer array that is not int64 bytes (corrupt)")
    return np.frombuffer(value, dtype="<i8").astype(np.int64)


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
            # read before anything is written (the journal mode is written into the header):
            # a file that is not a fatigue store is refused exactly as it was
            tables = {r[0] for r in self.db.execute(
                "SELECT name FROM sqlite_master WHERE type = 'table'")}
            if existed and tables and tables not in _TABLES.values():
                raise sqlite3.DatabaseError(f"not a fatigue store (tables {sorted(tables)})")
            if self.path != MEMORY:
                mode = self.db.execute("PRAGMA journal_mode = WAL").fetchone()[0]
                if str(mode).lower() != "wal":
                    raise sqlite3.OperationalError(f"journal mode {mode}, WAL refused")
            self.db.execute("PRAGMA synchronous = FULL")
            self.db.execute("BEGIN IMMEDIATE")         # takes the exclusive lock now
            check = self.db.execute("PRAGMA quick_check").fetchone()[0]
            if check != "ok":
                raise sqlite3.DatabaseError(f"integrity check: {check}")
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
        self._create_bank()
        db.execute("CREATE TABLE progress (id INTEGER PRIMARY KEY CHECK (id = 1), "
                   "last_stamp_s REAL NOT NULL, counted_s REAL NOT NULL, updated TEXT)")
        # the identity's own depths where it has them (``FatigueStage`` rounds them to 1 um):
        # ``_check_identity`` compares with those, so storing the unrounded ones made a new store
        # refuse itself at any depth with more than 6 decimals (S = 300, 8 stations: 285.714 m)
        meta = {"depth_m": [float(d) for d in depths_m], **self.identity,
                "schema_version": SCHEMA_VERSION, "hotspots": self.hotspots,
                "created": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())}
        db.executemany("INSERT INTO meta VALUES (?, ?)",
                       [(k, json.dumps(v)) for k, v in meta.items()])
        n = self.hotspots
        db.execute("INSERT INTO bank VALUES (1, ?, ?, ?, ?, ?, ?, ?)",
                   (_blob(np.zeros(n)), _blob(np.zeros(n)), _blob(np.zeros(0)),
                    _ints(np.zeros(n)), _blob(np.zeros(0)), _blob(np.full(n, math.nan)),
                    _ints(np.zeros(n))))
        db.execute("INSERT INTO progress VALUES (1, ?, 0.0, NULL)", (-math.inf,))

    def _create_bank(self) -> None:
        self.db.execute("CREATE TABLE bank (id INTEGER PRIMARY KEY CHECK (id = 1), "
                        "damage BLOB NOT NULL, cycles BLOB NOT NULL, histograms BLOB NOT NULL, "
                        "residue_sizes BLOB NOT NULL, residues BLOB NOT NULL, "
                        "last_values BLOB NOT NULL, trends BLOB NOT NULL)")

    def _migrate_from_1(self) -> None:
        """Schema 1 (one ``hotspot`` row per hot spot) -> 2 (one ``bank`` row), one transaction."""
        rows = self.db.execute("SELECT idx, damage, cycles, histogram, residue, last_value, trend "
                               "FROM hotspot ORDER BY idx").fetchall()
        hist = [_floats(r[3]) for r in rows]
        res = [_floats(r[4]) for r in rows]
        nb = max((h.size for h in hist), default=0)
        try:
            self.db.execute("BEGIN IMMEDIATE")
            self._create_bank()
            self.db.execute("INSERT INTO bank VALUES (1, ?, ?, ?, ?, ?, ?, ?)", (
                _blob([r[1] for r in rows]), _blob([r[2] for r in rows]),
                _blob(np.array([h if h.size == nb else np.zeros(nb) for h in hist]).reshape(-1)),
                _ints([r.size for r in res]), _blob(np.concatenate(res) if res else []),
                _blob([math.nan if r[5] is None else r[5] for r in rows]),
                _ints([r[6] for r in rows])))
            self.db.execute("DROP TABLE hotspot")
            self.db.execute("UPDATE meta SET value = ? WHERE key = 'schema_version'",
                            (json.dumps(SCHEMA_VERSION),))
            self.db.execute("COMMIT")
        except sqlite3.Error as exc:
            self.db.execute("ROLLBACK")
            raise FatigueStoreError(f"fatigue store {self.path!r}: converting schema 1 failed "
                                    f"({exc}); left as it was") from None
        self.meta["schema_version"] = SCHEMA_VERSION

    def _check_identity(self) -> None:
        try:
            meta = {k: json.loads(v) for k, v in self.db.execute("SELECT key, value FROM meta")}
        except (ValueError, TypeError, sqlite3.Error) as exc:
            self.close()
            raise FatigueStoreError(f"fatigue store {self.path!r}: its settings do not read "
                                    f"({type(exc).__name__}: {exc}; corrupt); it was left "
                                    "untouched") from None
        if meta.get("schema_version") not in _TABLES:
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
        if meta["schema_version"] == 1:
            self._migrate_from_1()

    # ---- read / write -------------------------------------------------------------------
    def load(self) -> dict:
        """Everything stored: damage, cycles (n,), histograms (n, bins), residues (list of n
        arrays), last values, trends (n,), last_stamp_s, counted_s."""
        row = self.db.execute("SELECT damage, cycles, histograms, residue_sizes, residues, "
                              "last_values, trends FROM bank WHERE id = 1").fetchone()
        progress = self.db.execute(
            "SELECT last_stamp_s, counted_s FROM progress WHERE id = 1").fetchone()
        if row is None or progress is None:
            raise FatigueStoreError(
                f"fatigue store {self.path!r}: its {'bank' if row is None else 'progress'} row "
                "is missing (corrupt); it was left untouched: move it away to start counting "
                "anew, or restore a copy")
        last_stamp, counted = progress
        n = self.hotspots
        damage, cycles, hist, last = (_floats(row[i]) for i in (0, 1, 2, 5))
        sizes, trends = _int_array(row[3]), _int_array(row[6])
        flat = _floats(row[4])
        if not (damage.size == cycles.size == last.size == sizes.size == trends.size == n
                and hist.size % max(n, 1) == 0 and flat.size == int(sizes.sum())):
            raise FatigueStoreError(f"fatigue store {self.path!r}: arrays of inconsistent sizes "
                                    "(corrupt); it was left untouched")
        return {"damage": damage, "cycles": cycles, "histograms": hist.reshape(n, -1),
                "residues": np.split(flat, np.cumsum(sizes)[:-1]) if n else [],
                "last_values": last, "trends": trends,
                "last_stamp_s": float(last_stamp), "counted_s": float(counted)}

    def commit(self, damage, cycles, histograms, rainflow, last_stamp_s: float,
               counted_s: float) -> None:
        """Write the whole state in one transaction (durable when this returns); ``rainflow``
        is the StreamingRainflow of all hot spots."""
        sizes, flat = rainflow.residue_flat()
        try:
            self.db.execute("BEGIN IMMEDIATE")
            self.db.execute("UPDATE bank SET damage = ?, cycles = ?, histograms = ?, "
                            "residue_sizes = ?, residues = ?, last_values = ?, trends = ? "
                            "WHERE id = 1",
                            (_blob(damage), _blob(cycles), _blob(histograms), _ints(sizes),
                             _blob(flat), _blob(rainflow.last_values), _ints(rainflow.trends)))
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
