"""riser/fatigue in bags (issue 15): the offline analysis writes /riser/fatigue (decoded by rosbags
from the embedded schema) and counts into a store of its own beside the output bag, replaced on
a re-run that completes, like the bag, and kept by one that fails; never the live monitor's store."""
from __future__ import annotations

import json
import os
from pathlib import Path

import pytest

from riser_monitor.bag.offline import analyze_bag

BAGS = Path(__file__).resolve().parents[1] / "bags"
MANIFEST = json.loads((BAGS / "manifest.json").read_text()) if (BAGS / "manifest.json").exists() else {}


@pytest.mark.skipif("stable" not in MANIFEST, reason="no sample bags (run bags/generate.py)")
def test_offline_analysis_writes_riser_fatigue_and_its_own_store(tmp_path):
    from rosbags.highlevel import AnyReader
    from riser_monitor.monitor.chain import MonitorConfig
    from riser_monitor.monitor.heave import HeaveEstimatorConfig
    from riser_monitor.physics.model.params import RiserParams
    data = (BAGS / MANIFEST["stable"]["file"]).read_bytes()
    bag = tmp_path / "stable_first_third.mcap"          # ~80 s of heave (a truncated bag)
    bag.write_bytes(data[: len(data) // 3])
    out = tmp_path / "stable_out.mcap"
    cfg = MonitorConfig(segments=100, stations=11, lookahead="none",
                        estimator=HeaveEstimatorConfig(window_s=20.0), lowest_frequency_rad_s=0.65)

    def analyze(source=bag):
        return analyze_bag(source, output=out, params=RiserParams(tension_model="extensible"),
                           config=cfg, progress=False, on_warning=lambda w: None)

    s = analyze()
    # the summary is of everything counted: the last stretch (less than one count period) too,
    # so counting once at the end gives the same damage as every 60 s
    import dataclasses
    once = dataclasses.replace(cfg, fatigue=dataclasses.replace(cfg.fatigue, count_period_s=1e6))
    at_end = analyze_bag(bag, output=tmp_path / "once.mcap",
                         params=RiserParams(tension_model="extensible"), config=once,
                         progress=False, on_warning=lambda w: None)
    assert at_end.fatigue_max_damage == pytest.approx(s.fatigue_max_damage, rel=1e-9)
    (tmp_path / "once.mcap").unlink()
    Path(at_end.fatigue_store).unlink()
    assert s.fatigue_store == str(out) + ".fatigue.sqlite" and Path(s.fatigue_store).exists()
    assert s.fatigue_max_damage > 0
    with AnyReader([out]) as ar:
        msgs = [ar.deserialize(raw, c.msgtype) for c, _, raw in ar.messages()
                if c.topic == "/riser/fatigue"]
    assert msgs and msgs[-1].sn_curve == "D-cp"
    assert len(msgs[-1].damage) == len(msgs[-1].depth_m) == 11
    assert msgs[-1].max_damage == pytest.approx(s.fatigue_max_damage, rel=1e-12)
    # a re-run replaces the derived store (counts the bag again, the same numbers) and the
    # user's state dir was never touched
    again = analyze()
    assert again.fatigue_max_damage == pytest.approx(s.fatigue_max_damage, rel=1e-12)
    assert not (Path(os.environ["XDG_STATE_HOME"]) / "riser_monitor").exists()
    # a re-run that fails (a damaged chunk) keeps the earlier store and bag as they were
    from mcap.reader import make_reader

    from riser_monitor.bag.reader import CorruptBagError
    store = Path(again.fatigue_store)
    before = {p: p.read_bytes() for p in (store, out)}
    with open(BAGS / MANIFEST["stable"]["file"], "rb") as fh:   # (the cut copy has no index)
        chunk = make_reader(fh).get_summary().chunk_indexes[1]
    assert chunk.chunk_start_offset + chunk.chunk_length < bag.stat().st_size
    damaged = tmp_path / "damaged.mcap"
    raw = bytearray(bag.read_bytes())
    mid = chunk.chunk_start_offset + chunk.chunk_length // 2
    raw[mid:mid + 32] = bytes(b ^ 0xFF for b in raw[mid:mid + 32])
    damaged.write_bytes(bytes(raw))
    with pytest.raises(CorruptBagError):
        analyze(damaged)
    assert {p: p.read_bytes() for p in before} == before
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(
        [bag.name, damaged.name, out.name, store.name])
