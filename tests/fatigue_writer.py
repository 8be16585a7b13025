"""Helper process of tests/test_fatigue_store.py: counts a deterministic stress record into a
fatigue store, printing ``committed <stamp>`` after each durable commit, until it is killed or
the record ends.  Usage: python fatigue_writer.py STORE END_S SLEEP_PER_BLOCK_S"""
from __future__ import annotations

import sys
import time

import numpy as np

from riser_monitor.monitor.fatigue import FatigueConfig, FatigueCounter

HOTSPOTS = 4
DT_S = 0.1
CONFIG = FatigueConfig(sn_curve="E-cp", commit_interval_s=20.0, count_period_s=5.0)


def record(t_s: np.ndarray) -> np.ndarray:
    """A seeded random-phase stress record (n, HOTSPOTS) [Pa], the same in every process."""
    rng = np.random.default_rng(42)
    w = rng.uniform(0.3, 2.0, size=(12, HOTSPOTS))
    a = rng.uniform(2e6, 2e7, size=(12, HOTSPOTS))
    ph = rng.uniform(0, 2 * np.pi, size=(12, HOTSPOTS))
    return np.sum(a[None] * np.sin(w[None] * t_s[:, None, None] + ph[None]), axis=1)


def open_counter(path: str) -> FatigueCounter:
    return FatigueCounter(CONFIG, identity={"riser_fingerprint": "test0001"},
                          depths_m=np.arange(HOTSPOTS, dtype=float), hotspots=HOTSPOTS,
                          thickness_m=0.02, store_path=path)


def run(counter: FatigueCounter, end_s: float, sleep_s: float = 0.0, on_commit=None) -> None:
    """Feed [0, end_s) in count-period blocks (replayed samples are skipped by the counter)."""
    block = int(round(CONFIG.count_period_s / DT_S))
    t = np.arange(int(round(end_s / DT_S))) * DT_S
    for i in range(0, t.size, block):
        tb = t[i:i + block]
        counter.push_block(tb, record(tb))
        counter.count()
        if counter.commit_due():
            counter.commit()
            if on_commit:
                on_commit(counter.last_stamp_s)
        if sleep_s:
            time.sleep(sleep_s)


if __name__ == "__main__":
    store, end_s, sleep_s = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
    c = open_counter(store)
    print(f"opened {c.last_stamp_s!r}", flush=True)
    run(c, end_s, sleep_s, on_commit=lambda s: print(f"committed {s!r}", flush=True))
    c.close()
    print("done", flush=True)
