"""Fatigue damage-rate maps (issue 15, item 6), on tiny grids: the damage rate per hour over
(Omega, a) follows the S-N slope, the random-heave map is reproducible from its seed and
carries a confidence interval, both are GridMaps bound to their riser."""
from __future__ import annotations

import numpy as np
import pytest

from riser_monitor.maps.damage_maps import (DamageMapConfig, harmonic_damage_map,
                                            plot_damage_map, sea_damage_map)
from riser_monitor.maps.store import GridMap, MapMismatchError
from riser_monitor.monitor.fatigue import FatigueConfig
from riser_monitor.physics.model.params import RiserParams

EXT = RiserParams(tension_model="extensible")
TINY = DamageMapConfig(segments=16, stations=17, settle_s=60.0, count_s=120.0, spin_up_s=30.0,
                       fatigue=FatigueConfig(sn_curve="D-fc"))


def test_harmonic_damage_rate_grows_as_the_amplitude_to_the_slope_and_is_bound_to_its_riser(tmp_path):
    # far below resonance the stress is the axial k h / A: ranges scale with a, so on the
    # one-slope free-corrosion curve (m = 3) doubling a multiplies the damage rate by 2^3
    grid = harmonic_damage_map(EXT, [0.3, 0.4], [1.0, 2.0], TINY, progress=False)
    d = grid.variables["damage_per_hour"]
    assert np.all(d > 0)
    np.testing.assert_allclose(d[:, 1] / d[:, 0], 8.0, rtol=0.1)
    assert np.all(np.isfinite(grid.variables["rate_change"]))    # halves of a short span: a few cycles
    assert grid.kind == "damage_rate" and grid.metadata["sn_curve"] == "D-fc"
    path = grid.save(tmp_path / "d.nc")
    back = GridMap.load(path, expected=EXT)
    np.testing.assert_array_equal(back.variables["damage_per_hour"], d)
    with pytest.raises(MapMismatchError):
        GridMap.load(path, expected=RiserParams())
    assert plot_damage_map(back, tmp_path / "d.png").stat().st_size > 1000


def test_sea_damage_map_is_reproducible_from_its_seed_and_brackets_its_mean():
    a = sea_damage_map(EXT, [1.0, 2.0], [8.0, 12.0], realizations=2, horizon_s=150.0,
                       config=TINY, seed=3, progress=False)
    b = sea_damage_map(EXT, [1.0, 2.0], [8.0, 12.0], realizations=2, horizon_s=150.0,
                       config=TINY, seed=3, workers=2, progress=False)
    d = a.variables["damage_per_hour"]
    np.testing.assert_array_equal(d, b.variables["damage_per_hour"])   # any number of workers
    assert a.axes == ("hs", "tp") and np.all(a.variables["realizations"] == 2)
    assert np.all(a.variables["damage_per_hour_ci_low"] <= d)
    assert np.all(d <= a.variables["damage_per_hour_ci_high"])
    assert np.all(d[1] > d[0])                                         # higher seas, more damage


def test_maps_of_other_fatigue_settings_are_other_files_never_the_shipped_ones():
    from riser_monitor.maps.damage_maps import MAP_DIR, default_map_path
    shipped = {p.name for p in MAP_DIR.glob("*damage_rate_*.nc")}
    assert shipped, "the shipped damage maps"
    for kind in ("damage_rate", "sea_damage_rate"):
        assert default_map_path(kind, EXT, 200).name in shipped          # D-cp, SCF 1
        for other in (FatigueConfig(sn_curve="F1-cp"), FatigueConfig(scf=1.5)):
            assert default_map_path(kind, EXT, 200, other).name not in shipped
    assert default_map_path("damage_rate", EXT, 200, FatigueConfig(sn_curve="F1-cp", scf=1.5)).name \
        == f"damage_rate_extensible_S200_{EXT.fingerprint()}_F1-cp_scf1.5.nc"
