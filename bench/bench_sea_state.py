#!/usr/bin/env python3
"""Cost of one sea-state update (monitor/sea_state.py) at 10 Hz heave with 1200-s records.

Configuration: a JONSWAP heave record (H_s 6 m, T_p 14.8 s, gamma 7 through the RAO) at 10 Hz,
12 000 samples in the standard record, default SeaStateConfig (200-s Welch segments, 1/2
overlap).  Measured per update, in the same process:

* ``sea_state``  SeaStateStage.update (ring buffer, Welch, moments, CI, classification, basis;
                 the basis unchanged, i.e. the steady-sea case: no new extremes);
* ``trend_fit``  the 200-s harmonic fit of monitor/heave.py (the estimator that ran before this
                 issue, 2000 samples): the BASELINE;
* ``new_basis``  an update that replaces the verdict basis (1000 simulated 3-h records; happens
                 once per sea-state change, not per update).

Prints medians [ms] and the ratio to the baseline.

    python bench/bench_sea_state.py              (venv + ros2_ws sourced, or ./riser exec python ...)
"""
from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "riser_monitor"))

from riser_monitor.monitor.heave import HeaveEstimatorConfig, HeaveWindow  # noqa: E402
from riser_monitor.monitor.sea_state import SeaStateConfig, SeaStateStage  # noqa: E402
from riser_monitor.monitor.synthetic import IrregularHeave  # noqa: E402


def main() -> None:
    rate = 10.0
    src = IrregularHeave(hs_m=6.0, tp_s=14.8, gamma=7.0, seed=1)
    t = np.arange(0.0, 1500.0, 1.0 / rate)
    h = src.heave_m(t)
    win = HeaveWindow(HeaveEstimatorConfig())
    stage = SeaStateStage(SeaStateConfig(), 3.214, 1.0)
    i = 0
    while t[i] < 1250.0:                  # fill a full standard record, basis latched
        stage.add_samples(win.push(t[i], h[i]))
        i += 1
    stage.update(win.estimate())
    sea, fit = [], []
    for _ in range(200):
        for _ in range(int(rate)):        # one second of samples between updates
            stage.add_samples(win.push(t[i], h[i]))
            i += 1
        a = time.perf_counter()
        est = win.estimate()
        b = time.perf_counter()
        stage.update(est)
        c = time.perf_counter()
        fit.append(b - a)
        sea.append(c - b)
    nb = []
    for _ in range(3):
        stage._basis = None               # force a new basis (simulated extremes)
        a = time.perf_counter()
        stage.update(win.estimate())
        nb.append(time.perf_counter() - a)
    med = statistics.median
    print(f"samples in the record: {stage._ring.arrays()[0].size}")
    print(f"sea_state update   median {med(sea) * 1e3:7.2f} ms   ratio to baseline "
          f"{med(sea) / med(fit):5.2f}")
    print(f"trend_fit baseline median {med(fit) * 1e3:7.2f} ms")
    print(f"new_basis update   median {med(nb) * 1e3:7.1f} ms (1000 simulated 3-h records)")


if __name__ == "__main__":
    main()
