"""Streaming rainflow counting: chunk by chunk, the residue carried over, the same cycles as
counting the whole record at once.

The counting itself is the four-point rainflow method of the ``fatpack`` library
(``fatpack.find_rainflow_cycles``, the stack algorithm; for a closed history it counts the
same cycles as ASTM E1049-85 section 5.4.4).  fatpack was chosen over the ``rainflow``
package because it returns the residue (the open reversals left on the stack) next to the
closed cycles: that residue IS the state of the count, so feeding ``residue + new reversals``
continues the count exactly where it stopped.  ``rainflow`` exposes only the cycles of a whole
record (the residue as half cycles), so a stream would have to re-implement its stack.

What this module adds is the exact reversal extraction across chunk borders: the newest
sample is not yet known to be a reversal (the signal may go on in the same direction), so it
is held back with the direction of the run that ended in it (``last_value``, ``trend``), and
plateaus (equal samples) do not make reversals.  The whole record's reversals are its first
sample, every interior point where the direction of change flips, and its last sample; the
stream has counted exactly the whole record's closed cycles after any chunk, and
``flush_cycles`` adds those that closing the record (its last sample as a reversal) would
close.  The residue left is counted as half cycles where damage is reported (ASTM E1049
5.4.4 (d)).  Tested: tests/test_fatigue_rainflow.py.
"""
from __future__ import annotations

import numpy as np
from fatpack import find_rainflow_cycles

_EMPTY = np.zeros((0, 2))


def reversals_of(y) -> np.ndarray:
    """Reversals of a whole record: first sample, direction changes (plateaus ignored), last."""
    y = np.asarray(y, dtype=float)
    if y.size == 0:
        return y.copy()
    d = np.diff(y)
    nz = np.flatnonzero(d)
    if nz.size == 0:
        return y[:1].copy()
    s = np.sign(d[nz])
    flips = nz[1:][s[1:] != s[:-1]]
    return np.concatenate([y[:1], y[flips], y[nz[-1] + 1:nz[-1] + 2]])


def count_whole_record(y) -> tuple[np.ndarray, np.ndarray]:
    """(closed cycles (n, 2) [from, to], residue) of a whole record (the reference)."""
    rev = reversals_of(y)
    if rev.size < 2:
        return _EMPTY.copy(), rev
    cyc, res = find_rainflow_cycles(rev)
    return (np.asarray(cyc, dtype=float).reshape(-1, 2), np.asarray(res, dtype=float))


class StreamingRainflow:
    """Rainflow counts of ``n_signals`` signals fed together in sample blocks (rows = samples);
    see the module docstring.

    State per signal (everything a durable store must keep): ``residues[j]`` (reversals on
    the stack), ``last_values[j]`` (newest sample, NaN before the first) and ``trends[j]``
    (+1/-1 direction of the run ending there, 0 unknown).  The reversal search runs on the
    whole block at once (numpy); fatpack then runs once per signal that has new reversals.
    """

    def __init__(self, n_signals: int = 1, residues=None, last_values=None, trends=None):
        self.n_signals = int(n_signals)
        m = self.n_signals
        self.residues = [np.asarray(r, dtype=float).reshape(-1) for r in residues] \
            if residues is not None else [np.zeros(0) for _ in range(m)]
        self.last_values = np.full(m, np.nan) if last_values is None else \
            np.asarray(last_values, dtype=float).reshape(m).copy()
        self.trends = np.zeros(m, dtype=np.int8) if trends is None else \
            np.asarray(trends, dtype=np.int8).reshape(m).copy()
        if len(self.residues) != m:
            raise ValueError(f"residues: {len(self.residues)} given for {m} signals")

    def push(self, y) -> list:
        """Feed a block (n samples, n_signals) (1-D: one signal); returns, per signal, the
        cycles (k, 2) [from, to] it closed."""
        y = np.asarray(y, dtype=float)
        if y.ndim == 1:
            y = y.reshape(-1, 1) if self.n_signals == 1 else y.reshape(1, -1)
        m = self.n_signals
        if y.shape[1] != m:
            raise ValueError(f"block has {y.shape[1]} signals, expected {m}")
        if y.shape[0] == 0:
            return [_EMPTY] * m
        if not np.all(np.isfinite(y)):
            raise ValueError("stress samples must be finite")
        started = np.isfinite(self.last_values)
        if not (started.all() or not started.any()):
            raise ValueError("all signals of a bank start together")
        first = not started.any()
        z = y if first else np.vstack((self.last_values, y))
        sg = np.sign(np.diff(z, axis=0)).astype(np.int8)           # (n', m)
        k = np.arange(sg.shape[0])[:, None]
        idx = np.maximum.accumulate(np.where(sg != 0, k, -1), axis=0)
        cols = np.arange(m)[None, :]
        filled = np.where(idx >= 0, sg[np.maximum(idx, 0), cols], self.trends[None, :])
        prev = np.vstack((self.trends[None, :], filled))[:-1]
        rev = (sg != 0) & (prev != 0) & (sg != prev)               # reversal at z[k]
        if first:
            rev = np.vstack((rev, np.zeros((1, m), dtype=bool)))
            rev[0, :] = True                                       # a record starts with one
        if len(filled):
            self.trends = filled[-1].astype(np.int8)
        self.last_values = z[-1].copy()
        jj, kk = np.nonzero(rev.T)                                 # sorted by signal
        vals = z[kk, jj]
        bounds = np.searchsorted(jj, np.arange(m + 1))
        out = []
        for j in range(m):
            a, b = bounds[j], bounds[j + 1]
            if a == b:
                out.append(_EMPTY)
                continue
            stack = np.concatenate((self.residues[j], vals[a:b]))
            if stack.size < 4:
                self.residues[j] = stack
                out.append(_EMPTY)
                continue
            cyc, res = find_rainflow_cycles(stack)
            self.residues[j] = np.asarray(res, dtype=float)
            out.append(np.asarray(cyc, dtype=float).reshape(-1, 2) if len(cyc) else _EMPTY)
        return out

    def closed_residue(self, j: int = 0) -> np.ndarray:
        """Signal j's residue with the held-back newest sample appended as the record's end."""
        res, last = self.residues[j], self.last_values[j]
        if not np.isfinite(last) or (res.size and res[-1] == last):
            return res.copy()
        return np.concatenate((res, [last]))

    def flush_cycles(self, j: int = 0) -> tuple[np.ndarray, np.ndarray]:
        """(cycles, residue) closing signal j's record now would give (state unchanged)."""
        stack = self.closed_residue(j)
        if stack.size < 4:
            return _EMPTY, stack
        cyc, res = find_rainflow_cycles(stack)
        return (np.asarray(cyc, dtype=float).reshape(-1, 2) if len(cyc) else _EMPTY,
                np.asarray(res, dtype=float))
