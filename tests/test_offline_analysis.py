"""Offline analysis of the sample bags: the verdicts the live suite reached, without a ROS graph.

The sample bags (``bags/*.mcap``, ``bags/generate.py``) hold the heave AND what the live suite
said about it (estimates, stability, states, alarms recorded at generation).  The offline
pipeline, run on the heave alone, must go through the same alarm states in the same order,
each change within one estimate period (1 s) of the live one, and end where the paper puts the
scenario (Figs. 5-10).  The output bag must be a rosbag2 MCAP that ``rosbags`` decodes from its
embedded schema.
"""
from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from riser_monitor.bag.offline import analyze_bag, find_heave_topic
from riser_monitor.bag.reader import BagReader, MissingTopicError, UndecodableTypeError
from riser_monitor.bag.writer import BagWriter

ROOT = Path(__file__).resolve().parents[1]
BAGS = ROOT / "bags"
MANIFEST = json.loads((BAGS / "manifest.json").read_text()) if (BAGS / "manifest.json").exists() else {}
SAMPLE_BAGS = sorted(n for n, e in MANIFEST.items() if (BAGS / e["file"]).exists())
LEVEL = {"ok": 0, "warn": 1, "alarm": 2, "critical": 3, "stale": 4}
ESTIMATE_PERIOD_S = 1.0

pytestmark = pytest.mark.skipif(not SAMPLE_BAGS, reason="no sample bags (run bags/generate.py)")


def transitions(levels):
    """[(t, (level, regime)), ...] where the (level, regime) pair changes."""
    out, last = [], None
    for t, level, regime in levels:
        if (level, regime) != last:
            out.append((t, (level, regime)))
            last = (level, regime)
    return out


def recorded_alarms(bag: Path):
    r = BagReader(bag)
    dec = r.decoder("/riser/alarm")
    out = []
    for m in r.messages(["/riser/alarm"]):
        a = dec(m.data)
        out.append((a.header.stamp.sec + 1e-9 * a.header.stamp.nanosec, int(a.level), int(a.regime)))
    return out


def assert_same_verdicts(live, offline, last_heave_s: float):
    live = [x for x in live if x[0] <= last_heave_s + ESTIMATE_PERIOD_S]
    tl, to = transitions(live), transitions(offline)
    assert [s for _, s in tl] == [s for _, s in to], (tl, to)
    for (t1, s), (t2, _) in zip(tl[1:], to[1:]):  # the first is the start-up state
        assert abs(t1 - t2) <= ESTIMATE_PERIOD_S + 0.15, f"{s}: live {t1:.2f}, offline {t2:.2f}"


@pytest.fixture(scope="module")
def analyses(tmp_path_factory):
    out = {}
    tmp = tmp_path_factory.mktemp("offline")
    for name in SAMPLE_BAGS:
        bag = BAGS / MANIFEST[name]["file"]
        out[name] = analyze_bag(bag, output=tmp / f"{name}_out.mcap", progress=False)
    return out


@pytest.mark.parametrize("name", SAMPLE_BAGS)
def test_offline_analysis_goes_through_the_live_suites_verdicts(analyses, name):
    s = analyses[name]
    live = recorded_alarms(BAGS / MANIFEST[name]["file"])
    assert s.samples == MANIFEST[name]["topics"]["/platform/heave"]["messages"]
    assert_same_verdicts(live, s.levels, s.data_end_s)


@pytest.mark.parametrize("name", [n for n in SAMPLE_BAGS if MANIFEST[n]["paper_regime"]])
def test_offline_verdict_is_the_papers_regime(analyses, name):
    """Final regime = the paper's area for the heave (stable, area 1, 2 or 3 of Fig. 5).

    The irregular-sea bag has no single paper point, so it is not among the cases.
    """
    s = analyses[name]
    expected = MANIFEST[name]["paper_regime"]
    assert s.final_regime == expected
    assert expected in s.regimes_seen
    if expected == "stable":
        assert s.final_level == "ok"
    else:
        assert LEVEL[s.final_level] in (1, 2, 3)  # warn or worse, never ok
    assert math.isfinite(s.max_stress_pa) and s.data_start_s <= s.max_stress_s <= s.data_end_s


def test_output_bag_decodes_with_rosbags_and_matches_the_summary(analyses, tmp_path):
    from rosbags.highlevel import AnyReader
    name = SAMPLE_BAGS[0]
    s = analyses[name]
    out = Path(s.output)
    with AnyReader([out]) as ar:
        counts: dict[str, int] = {}
        stresses, alarms = [], []
        for conn, _, raw in ar.messages():
            counts[conn.topic] = counts.get(conn.topic, 0) + 1
            if conn.topic == "/riser/state":
                stresses.append(ar.deserialize(raw, conn.msgtype).max_bending_stress_pa)
            elif conn.topic == "/riser/alarm":
                a = ar.deserialize(raw, conn.msgtype)
                alarms.append((a.level, a.regime))
    assert counts["/heave/estimate"] == s.estimates
    assert counts["/riser/alarm"] == s.alarms and counts["/riser/state"] == s.states
    assert max(stresses) == pytest.approx(s.max_stress_pa, rel=1e-12)
    assert alarms == [(lv, rg) for _, lv, rg in s.levels]


def test_truncated_sample_bag_is_analysed_up_to_the_cut_with_a_warning(tmp_path):
    name = SAMPLE_BAGS[0]
    data = (BAGS / MANIFEST[name]["file"]).read_bytes()
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(data[: len(data) // 2])
    warnings: list[str] = []
    s = analyze_bag(cut, progress=False, on_warning=warnings.append)
    assert s.truncated and warnings and "truncated" in warnings[0]
    full = MANIFEST[name]["topics"]["/platform/heave"]["messages"]
    assert 0 < s.samples < full
    # the heave that is there is analysed exactly as in the whole bag (a prefix)
    whole = analyze_bag(BAGS / MANIFEST[name]["file"], progress=False)
    assert s.levels == whole.levels[: len(s.levels)]


def test_offline_refuses_bags_it_cannot_analyse(tmp_path):
    from rosbags.typesys import Stores, get_typestore
    ts = get_typestore(Stores.ROS2_JAZZY)
    not_point = tmp_path / "float_heave.mcap"
    with BagWriter(not_point) as w:
        w.add_topic("/platform/heave", "std_msgs/msg/Float64")
        w.write("/platform/heave", bytes(ts.serialize_cdr(ts.types["std_msgs/msg/Float64"](data=1.0),
                                                          "std_msgs/msg/Float64")), log_time_ns=1)
    with pytest.raises(MissingTopicError, match="no heave topic"):
        analyze_bag(not_point, progress=False)
    with pytest.raises(UndecodableTypeError, match="expected one of"):
        find_heave_topic(BagReader(not_point), "/platform/heave")
    empty = tmp_path / "empty_heave.mcap"
    with BagWriter(empty) as w:
        w.add_topic("/platform/heave", "geometry_msgs/msg/PointStamped")
    with pytest.raises(MissingTopicError, match="holds no message"):
        analyze_bag(empty, progress=False)


def test_output_never_replaces_the_input_or_a_recording_only_an_earlier_analysis(tmp_path):
    import shutil

    from riser_monitor.bag.offline import OutputRefusedError
    bag = tmp_path / "in.mcap"
    shutil.copy(BAGS / MANIFEST[SAMPLE_BAGS[0]]["file"], bag)
    recording = tmp_path / "other_recording.mcap"
    shutil.copy(bag, recording)
    notes = tmp_path / "notes.txt"
    notes.write_text("keep me")
    before = {p: p.read_bytes() for p in (bag, recording, notes)}
    for target, words in ((bag, "is the input bag"), (recording, "holds a recording"),
                          (notes, "not an analysis output")):
        with pytest.raises(OutputRefusedError, match=words):
            analyze_bag(bag, output=target, progress=False)
    assert {p: p.read_bytes() for p in before} == before          # nothing lost
    assert not list(tmp_path.glob("*.fatigue.sqlite"))
    out = tmp_path / "analysis.mcap"
    analyze_bag(bag, output=out, progress=False)
    analyze_bag(bag, output=out, progress=False)                   # its own output: replaced
    assert BagReader(out).topics
