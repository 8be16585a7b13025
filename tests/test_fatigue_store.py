"""Durable fatigue damage (issue 15), with real processes: a SIGKILL loses at most one commit
interval, a restart resumes, replayed data are not counted twice, another riser's store is
refused, a corrupt store is an error and is left untouched, a store in use is refused."""
from __future__ import annotations

import math
import os
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import fatigue_writer as fw  # noqa: E402

from riser_monitor.monitor.fatigue import FatigueCounter  # noqa: E402
from riser_monitor.monitor.fatigue_store import (FatigueStoreError,  # noqa: E402
                                                 FatigueStoreMismatchError, resolve_store_path)

END_S = 400.0


def reference_damage() -> np.ndarray:
    c = fw.open_counter(":memory:")
    fw.run(c, END_S)
    c.count()
    return c.total_damage()


def test_sigkill_loses_at_most_one_commit_interval_and_restart_plus_replay_counts_once(tmp_path):
    store = str(tmp_path / "kill.sqlite")
    proc = subprocess.Popen([sys.executable, fw.__file__, store, str(END_S), "0.05"],
                            stdout=subprocess.PIPE, text=True, env=os.environ.copy())
    committed = []
    try:
        for line in proc.stdout:
            if line.startswith("committed"):
                committed.append(float(line.split()[1]))
                if len(committed) == 3:
                    proc.send_signal(signal.SIGKILL)      # no cleanup, no close, mid-run
                    break
    finally:
        proc.wait(timeout=30)
    assert proc.returncode == -signal.SIGKILL
    # the store holds the last commit printed, or the one after it (killed between commit and
    # print): at most one commit interval (plus the count block in flight) is lost
    c = fw.open_counter(store)
    assert c.resumed
    assert c.last_stamp_s in (committed[-1],) or \
        0 < c.last_stamp_s - committed[-1] <= fw.CONFIG.commit_interval_s + fw.CONFIG.count_period_s
    # restart: the whole record is fed again from t = 0 (a replay); what was committed is
    # skipped, the rest is counted once, and the damage equals one uninterrupted count
    fw.run(c, END_S)
    c.close()
    c = fw.open_counter(store)
    np.testing.assert_allclose(c.total_damage(), reference_damage(), rtol=1e-9)
    assert c.last_stamp_s == pytest.approx(END_S - fw.DT_S)
    # a third replay of the same record counts nothing
    before = c.total_damage()
    fw.run(c, END_S)
    assert np.array_equal(c.total_damage(), before)
    c.close()


def test_a_clean_process_exit_commits_everything(tmp_path):
    store = str(tmp_path / "clean.sqlite")
    out = subprocess.run([sys.executable, fw.__file__, store, "95.0", "0"], capture_output=True,
                         text=True, timeout=60, env=os.environ.copy())
    assert out.returncode == 0, out.stderr
    c = fw.open_counter(store)
    assert c.last_stamp_s == pytest.approx(95.0 - fw.DT_S)     # not only up to the last commit
    c.close()


def test_store_of_another_riser_or_curve_is_refused(tmp_path):
    store = str(tmp_path / "a.sqlite")
    fw.open_counter(store).close()
    with pytest.raises(FatigueStoreMismatchError, match="riser_fingerprint"):
        FatigueCounter(fw.CONFIG, identity={"riser_fingerprint": "other"}, depths_m=range(4),
                       hotspots=4, thickness_m=0.02, store_path=store)
    with pytest.raises(FatigueStoreMismatchError, match="hotspots"):
        FatigueCounter(fw.CONFIG, identity={"riser_fingerprint": "test0001"}, depths_m=range(5),
                       hotspots=5, thickness_m=0.02, store_path=store)


def test_corrupt_store_is_a_clear_error_and_is_never_reset(tmp_path):
    store = tmp_path / "corrupt.sqlite"
    c = fw.open_counter(str(store))
    fw.run(c, 60.0)
    c.close()
    data = bytearray(store.read_bytes())
    data[:16] = b"garbage garbage!"                # the SQLite header
    store.write_bytes(bytes(data))
    with pytest.raises(FatigueStoreError, match="corrupt.*left untouched"):
        fw.open_counter(str(store))
    assert store.read_bytes() == bytes(data)
    text = tmp_path / "notes.sqlite"
    text.write_text("not a database\n" * 100)
    with pytest.raises(FatigueStoreError, match="corrupt"):
        fw.open_counter(str(text))
    assert text.read_text() == "not a database\n" * 100


def test_another_sqlite_file_or_a_store_missing_its_rows_is_refused_and_left_as_it_was(tmp_path):
    import shutil
    import sqlite3
    foreign = tmp_path / "foreign.db"
    db = sqlite3.connect(foreign)
    db.execute("CREATE TABLE foo (x)")
    db.execute("INSERT INTO foo VALUES (1)")
    db.commit()
    db.close()
    before = foreign.read_bytes()
    with pytest.raises(FatigueStoreError, match="not a fatigue store.*left untouched"):
        fw.open_counter(str(foreign))
    assert foreign.read_bytes() == before         # not even switched to WAL
    good = tmp_path / "good.sqlite"
    c = fw.open_counter(str(good))
    fw.run(c, 60.0)
    c.close()
    for name, sql, words in (("no_bank.sqlite", "DELETE FROM bank", "bank row is missing"),
                             ("no_progress.sqlite", "DELETE FROM progress",
                              "progress row is missing"),
                             ("bad_meta.sqlite", "UPDATE meta SET value = '{' WHERE key = 'hotspots'",
                              "settings do not read")):
        store = tmp_path / name
        shutil.copy(good, store)
        db = sqlite3.connect(store)
        db.execute(sql)
        db.commit()
        db.close()
        with pytest.raises(FatigueStoreError, match=f"{name}.*{words}.*left untouched"):
            fw.open_counter(str(store))


def test_a_store_in_use_by_another_counter_is_refused(tmp_path):
    store = str(tmp_path / "busy.sqlite")
    first = fw.open_counter(store)
    try:
        with pytest.raises(FatigueStoreError, match="in use"):
            fw.open_counter(store)
    finally:
        first.close()
    fw.open_counter(store).close()                  # free again after close


def test_default_store_is_per_riser_in_the_user_state_dir(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_STATE_HOME", str(tmp_path))
    p = Path(resolve_store_path("", "abcd1234", "/riser_a"))
    assert p == tmp_path / "riser_monitor" / "fatigue_riser_a_abcd1234.sqlite"
    assert resolve_store_path(":memory:", "x") == ":memory:"
    assert resolve_store_path(str(tmp_path), "f00d") == str(tmp_path / "fatigue_riser_f00d.sqlite")
    assert math.isinf(fw.open_counter(":memory:").last_stamp_s)


def test_a_store_of_schema_1_is_converted_with_its_numbers(tmp_path):
    """Stores written before (schema 1: one row per hot spot, JSON or float64 blobs) open, are
    converted to one bank row in one transaction, and count on from where they were."""
    import json
    import sqlite3
    store = str(tmp_path / "old.sqlite")
    c = fw.open_counter(store)
    fw.run(c, 60.0)
    c.close()
    c = fw.open_counter(store)
    want = (c.damage.copy(), c.histograms.copy(), [r.copy() for r in c.rainflow.residues],
            c.last_stamp_s, c.counted_s)
    c.close()
    db = sqlite3.connect(store)                       # rewrite it as schema 1 had it
    bank = db.execute("SELECT damage, cycles, histograms, residue_sizes, residues, last_values, "
                      "trends FROM bank").fetchone()
    n = fw.HOTSPOTS
    dmg, cyc = np.frombuffer(bank[0]), np.frombuffer(bank[1])
    hist = np.frombuffer(bank[2]).reshape(n, -1)
    sizes = np.frombuffer(bank[3], dtype="<i8")
    res = np.split(np.frombuffer(bank[4]), np.cumsum(sizes)[:-1])
    last, trends = np.frombuffer(bank[5]), np.frombuffer(bank[6], dtype="<i8")
    db.execute("DROP TABLE bank")
    db.execute("CREATE TABLE hotspot (idx INTEGER PRIMARY KEY, damage REAL NOT NULL, cycles REAL "
               "NOT NULL, histogram TEXT NOT NULL, residue TEXT NOT NULL, last_value REAL, "
               "trend INTEGER NOT NULL)")
    db.executemany("INSERT INTO hotspot VALUES (?, ?, ?, ?, ?, ?, ?)",
                   [(i, float(dmg[i]), float(cyc[i]), json.dumps(hist[i].tolist()),
                     res[i].astype("<f8").tobytes(), float(last[i]), int(trends[i]))
                    for i in range(n)])
    db.execute("UPDATE meta SET value = '1' WHERE key = 'schema_version'")
    db.commit()
    db.close()
    c = fw.open_counter(store)                         # converted on open
    assert np.array_equal(c.damage, want[0]) and np.array_equal(c.histograms, want[1])
    assert all(np.array_equal(a, b) for a, b in zip(c.rainflow.residues, want[2]))
    assert (c.last_stamp_s, c.counted_s) == want[3:]
    fw.run(c, 400.0)
    c.close()
    c = fw.open_counter(store)
    np.testing.assert_allclose(c.total_damage(), reference_damage(), rtol=1e-9)
    c.close()                       # an open counter holds the store: close it before looking in
    tables = {r[0] for r in sqlite3.connect(store).execute(
        "SELECT name FROM sqlite_master WHERE type = 'table'")}
    assert tables == {"meta", "bank", "progress"}
