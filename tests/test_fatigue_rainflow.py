"""Streaming rainflow (issue 15): counting chunk by chunk with the residue carried over gives
exactly the cycles and residue of counting the whole record (fatpack's four-point method)."""
from __future__ import annotations

import numpy as np
import pytest

from riser_monitor.monitor.rainflow_stream import StreamingRainflow, count_whole_record


def stream_count(y: np.ndarray, rng, max_chunk=60):
    m = y.shape[1]
    rf = StreamingRainflow(m)
    got = [[] for _ in range(m)]
    i = 0
    while i < len(y):
        k = int(rng.integers(1, max_chunk))
        for j, c in enumerate(rf.push(y[i:i + k])):
            got[j].append(c)
        i += k
    return rf, got


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_streaming_count_equals_whole_record_count_on_random_records(seed):
    rng = np.random.default_rng(seed)
    y = np.cumsum(rng.normal(size=(4000, 5)), axis=0)
    y[:, 1] = np.round(y[:, 1])                 # repeated values
    y[500:540, 2] = y[500, 2]                   # a plateau
    y[:, 3] = rng.normal(size=4000)             # white noise: a reversal at almost every sample
    rf, got = stream_count(y, rng)
    for j in range(y.shape[1]):
        closed = np.vstack(got[j]) if got[j] else np.zeros((0, 2))
        whole_cycles, whole_residue = count_whole_record(y[:, j])
        # the stream has closed exactly the whole record's cycles but those that need the end
        flush_cycles, flush_residue = rf.flush_cycles(j)
        assert np.array_equal(np.vstack((closed, flush_cycles)), whole_cycles)
        assert np.array_equal(flush_residue, whole_residue)
        assert len(whole_cycles) > 100


def test_state_round_trip_continues_the_count_exactly():
    """A bank rebuilt from (residues, last values, trends), as the store does, counts on as if
    never stopped."""
    rng = np.random.default_rng(7)
    y = np.cumsum(rng.normal(size=(3000, 3)), axis=0)
    a = StreamingRainflow(3)
    a.push(y[:1234])
    b = StreamingRainflow(3, [r.tolist() for r in a.residues], a.last_values.tolist(),
                          a.trends.tolist())
    ca, cb = a.push(y[1234:]), b.push(y[1234:])
    for j in range(3):
        assert np.array_equal(ca[j], cb[j])
        assert np.array_equal(a.residues[j], b.residues[j])


def test_one_sample_at_a_time_and_non_finite_input():
    y = [0.0, 2.0, 2.0, 1.0, 3.0, -1.0, 4.0, 4.0, 0.5, 2.5, 1.5, 5.0]
    rf = StreamingRainflow(1)
    closed = [rf.push([v])[0] for v in y]
    whole, residue = count_whole_record(y)
    flush, res = rf.flush_cycles(0)
    assert np.array_equal(np.vstack(closed + [flush]), whole)
    assert np.array_equal(res, residue)
    assert len(whole) == 3
    with pytest.raises(ValueError, match="finite"):
        rf.push([np.nan])


def test_compiled_bank_of_many_signals_counts_bitwise_as_fatpack():
    """The compiled loop over 64 hot spots at once (push_flat, the counter's form) closes, signal
    after signal, exactly fatpack's cycles of each whole record, and keeps exactly its residue
    (the held-back newest sample aside)."""
    rng = np.random.default_rng(11)
    y = np.cumsum(rng.normal(size=(1500, 64)), axis=0)
    y[:, ::3] = np.round(y[:, ::3])
    rf = StreamingRainflow(64)
    got = [[] for _ in range(64)]
    i = 0
    while i < len(y):
        k = int(rng.integers(1, 200))
        a, b, counts = rf.push_flat(y[i:i + k])
        bounds = np.concatenate(([0], np.cumsum(counts)))
        for j in range(64):
            got[j].append(np.column_stack((a, b))[bounds[j]:bounds[j + 1]])
        i += k
    residues = rf.residues
    for j in range(64):
        whole_cycles, whole_residue = count_whole_record(y[:, j])
        flush_cycles, flush_residue = rf.flush_cycles(j)
        assert np.array_equal(np.vstack(got[j] + [flush_cycles]), whole_cycles)
        assert np.array_equal(flush_residue, whole_residue)
        assert np.array_equal(residues[j], rf.closed_residue(j)[:residues[j].size])
