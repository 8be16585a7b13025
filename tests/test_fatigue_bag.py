"""riser/fatigue in bags (issue 15): the offline analysis writes /riser/fatigue (decoded by rosbags
from the embedded schema) and counts into a store of its own beside the output bag, replaced on
a re-run like the bag; never the live monitor's store."""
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
    from riser_monitor.bag.offline import offline_fatigue_config
    from riser_monitor.monitor.chain import MonitorConfig, MonitorPipeline
    from riser_monitor.monitor.heave import HeaveEstimatorConfig
    from riser_monitor.physics.model.params import RiserParams
    data = (BAGS / MANIFEST["stable"]["file"]).read_bytes()
    bag = tmp_path / "stable_first_third.mcap"          # ~80 s of heave (a truncated bag)
    bag.write_bytes(data[: len(data) // 3])
    out = tmp_path / "stable_out.mcap"
    cfg = MonitorConfig(segments=100, stations=11, lookahead="none",
                        estimator=HeaveEstimatorConfig(window_s=20.0), lowest_frequency_rad_s=0.65)

    def analyze():
        # analyze_bag's own pipeline, built here only to skip the 8 s Airy critical set-down
        pipe = MonitorPipeline(RiserParams(tension_model="extensible"),
                               offline_fatigue_config(cfg, out), critical_set_down_m=3.214)
        try:
            return analyze_bag(bag, output=out, pipeline=pipe, progress=False,
                               on_warning=lambda w: None)
        finally:
            pipe.close()

    s = analyze()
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
