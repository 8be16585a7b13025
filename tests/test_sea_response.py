"""Live use of the random-heave maps (issue 11, monitor/sea_response.py): map look-up, and an on-demand
ensemble in the background that never blocks the caller."""
from __future__ import annotations

import math
import time
from concurrent.futures import ThreadPoolExecutor

import pytest

from riser_monitor.maps.sea_maps import SeaMapConfig, generate_sea_maps
from riser_monitor.monitor.sea_response import OnDemandConfig, SeaResponseStage
from riser_monitor.physics.model.params import RiserParams

P = RiserParams(a1=13.5e3)


@pytest.fixture(scope="module")
def small_map(tmp_path_factory):
    cfg = SeaMapConfig(params=P, hs_m=(2.0, 8.0), tp_s=(8.0, 12.0), realizations=2, horizon_s=120.0,
                       segments=40, seed=4)
    (m,), _ = generate_sea_maps([cfg], [tmp_path_factory.mktemp("sea") / "m.nc"], None, progress=False)
    return m


def test_a_sea_state_inside_the_map_is_answered_from_the_map(small_map):
    stage = SeaResponseStage(P, small_map, on_demand=None)
    r = stage.update(8.0, 12.0)
    v = small_map.variables
    assert r.status == "map" and not r.outside_map and r.realizations == 2 and r.horizon_s == 120.0
    assert r.p_buckling == v["p_buckling"][1, 1] and r.p_yield_high == v["p_yield_exact_high"][1, 1]
    assert r.p_buckling_low <= r.p_buckling <= r.p_buckling_high
    assert stage.update(20.0, 12.0).status == "unavailable"          # outside, on-demand switched off
    with pytest.raises(ValueError, match="another riser"):
        SeaResponseStage(P.replace(a1=27e3), small_map)


def test_outside_the_map_an_on_demand_ensemble_runs_in_the_background_and_says_computing(small_map):
    cfg = OnDemandConfig(realizations=2, horizon_s=120.0, segments=40)
    with ThreadPoolExecutor(max_workers=1) as pool:
        stage = SeaResponseStage(P, small_map, on_demand=cfg, executor=pool)
        t = time.perf_counter()
        first = stage.update(10.3, 15.2)
        assert time.perf_counter() - t < 0.5                       # never waits for the ensemble
        assert first.status == "computing" and math.isnan(first.p_buckling) and first.outside_map
        deadline = time.monotonic() + 60.0
        r = first
        while r.status == "computing" and time.monotonic() < deadline:
            time.sleep(0.05)
            r = stage.update(10.3, 15.2)
        assert r.status == "on_demand", r
        assert r.realizations == 2 and r.p_buckling_low <= r.p_buckling <= r.p_buckling_high
        assert r.p_buckling == 1.0            # Hs 10.25 m: troughs far beyond a_cr = 3.214 m
        assert "Hs 10.25 m, Tp 15 s" in r.detail
        assert stage.update(10.35, 15.1).status == "on_demand"        # same rounded sea state: reused


def test_no_sea_state_is_unavailable_not_a_number():
    stage = SeaResponseStage(P, None, on_demand=None)
    assert stage.update(float("nan"), 10.0).status == "unavailable"
    assert stage.update(5.0, 10.0).status == "unavailable"
