"""Shipped maps are found by the riser's fingerprint (issue 7: one riser, two tension models).

The loaders pick, without a path, the file in data/maps whose stored fingerprint equals
params.fingerprint(); a map of the other tension model is never handed out, and an explicit
path to one is refused.
"""
import numpy as np
import pytest

from riser_monitor.physics.linear import floquet
from riser_monitor.maps.equilibrium_maps import (MAP_DIR, PAPER_AMPLITUDE_GRID, PAPER_OMEGA_GRID,
                                                    find_equilibrium_map_path, load_equilibrium_map)
from riser_monitor.maps.store import GridMap, MapMismatchError
from riser_monitor.physics.nonlinear.scheme_names import DEFAULT_SCHEME
from riser_monitor.maps.catalogue import map_index
from riser_monitor.physics.model.params import RiserParams
from riser_monitor.maps.stability_maps import (MAPS_DIR, find_floquet_map_path, load_floquet_map,
                                                  shipped_map_path)

INEXT = RiserParams()
EXT = RiserParams(tension_model="extensible")


def test_extensible_params_find_the_extensible_maps():
    fl = load_floquet_map(EXT)
    assert fl.params.tension_model == "extensible" and fl.fingerprint == EXT.fingerprint()
    assert find_floquet_map_path(EXT).name == "floquet_a1_13500_extensible.nc"
    eq = load_equilibrium_map(EXT)
    assert eq.params.tension_model == "extensible" and eq.fingerprint == EXT.fingerprint()
    assert find_equilibrium_map_path(EXT).name == f"equilibrium_A1_13500_S400_extensible_{EXT.fingerprint()}.nc"
    assert eq.metadata["segments"] == 400
    for a1 in (6.75e3, 27.0e3):        # the other Fig. 2 panels have extensible Floquet maps too
        assert find_floquet_map_path(EXT.replace(a1=a1)).name == f"floquet_a1_{a1:.0f}_extensible.nc"


def test_inextensible_params_find_the_papers_maps():
    fl = load_floquet_map(INEXT)
    assert fl.params.tension_model == "inextensible" and fl.fingerprint == INEXT.fingerprint()
    assert find_floquet_map_path(INEXT) == shipped_map_path("floquet_a1_13500")
    eq = load_equilibrium_map(INEXT)
    assert eq.params.tension_model == "inextensible" and eq.fingerprint == INEXT.fingerprint()


def test_the_two_models_maps_share_grid_and_resolution():
    fi, fe = load_floquet_map(INEXT), load_floquet_map(EXT)
    np.testing.assert_array_equal(fi.omega_rad_s, fe.omega_rad_s)
    np.testing.assert_array_equal(fi.amplitude_m, fe.amplitude_m)
    assert fi.metadata["n_modes"] == fe.metadata["n_modes"]
    ei, ee = load_equilibrium_map(INEXT), load_equilibrium_map(EXT)
    np.testing.assert_allclose(ee.omega_rad_s, PAPER_OMEGA_GRID)
    np.testing.assert_allclose(ee.amplitude_m, PAPER_AMPLITUDE_GRID)
    np.testing.assert_array_equal(ei.omega_rad_s, ee.omega_rad_s)
    assert ei.metadata["segments"] == ee.metadata["segments"]
    # the models differ (the comparison of docs/extensible.md), but not everywhere
    changed = np.mean(fi.variables["unstable"] != fe.variables["unstable"])
    assert 0.0 < changed < 0.5


def test_shipped_equilibrium_maps_record_scheme_resolution_and_the_current_settling_rule():
    """Issue 12: every shipped equilibrium map was made with the settling rule in force (its
    version in the metadata), and says which scheme, S and time step made it."""
    from riser_monitor.physics.nonlinear.equilibrium import MIN_NOISE_WINDOWS, SETTLING_RULE_VERSION
    paths = sorted(MAP_DIR.glob("equilibrium_*.nc"))
    assert len(paths) == 4          # A1 = 6.75e3 / 13.5e3 / 27e3 inextensible, 13.5e3 extensible
    for path in paths:
        md = GridMap.load(path).metadata
        assert md["settling_rule_version"] == SETTLING_RULE_VERSION, path.name
        assert md["settling_min_noise_windows"] == MIN_NOISE_WINDOWS, path.name
        assert md["scheme"] == DEFAULT_SCHEME and md["cfl"] == 0.5, path.name
        assert f"_S{md['segments']}_" in path.name and md["segments"] == 400, path.name


def test_an_explicit_path_of_the_other_model_is_refused():
    with pytest.raises(MapMismatchError, match="tension_model"):
        load_floquet_map(EXT, shipped_map_path("floquet_a1_13500"))
    with pytest.raises(MapMismatchError, match="tension_model"):
        load_floquet_map(INEXT, find_floquet_map_path(EXT))
    with pytest.raises(MapMismatchError, match="tension_model"):
        load_equilibrium_map(INEXT, find_equilibrium_map_path(EXT))
    with pytest.raises(MapMismatchError, match="tension_model"):
        load_equilibrium_map(EXT, find_equilibrium_map_path(INEXT))


def test_no_match_is_refused_listing_what_is_shipped():
    other = EXT.replace(a1=20.0e3)
    with pytest.raises(MapMismatchError) as exc:
        load_floquet_map(other)
    msg = str(exc.value)
    assert "floquet_a1_13500.nc" in msg and "floquet_a1_13500_extensible.nc" in msg
    assert "a1" in msg and other.fingerprint() in msg
    with pytest.raises(MapMismatchError) as exc:
        load_equilibrium_map(other)
    assert f"extensible_{EXT.fingerprint()}.nc" in str(exc.value)


def test_shipped_extensible_floquet_map_is_current():
    """A few grid points recomputed with today's code (floquet.py, extensible.py) agree."""
    grid = load_floquet_map(EXT)
    system = floquet.HillSystem(grid.params, grid.metadata["n_modes"])
    for i, j in ((30, 40), (150, 60), (200, 90)):
        fresh = floquet.max_multiplier(grid.params, grid.omega_rad_s[i], grid.amplitude_m[j],
                                       system=system).max_multiplier
        assert grid.variables["max_multiplier"][i, j] == pytest.approx(fresh, rel=1e-9)
    # static buckling is the paper's (k is the total quasi-static stiffness): 3.214 m
    assert grid.metadata["static_critical_set_down_m"] == pytest.approx(3.214, abs=0.005)


def test_index_reads_headers_follows_changes_and_ignores_foreign_files(tmp_path):
    om, am = np.array([0.5, 1.0]), np.array([0.0, 1.0])
    (tmp_path / "notes.nc").write_text("not a netCDF file")
    GridMap(kind="floquet", omega_rad_s=om, amplitude_m=am, variables={"unstable": np.zeros((2, 2), int)},
            params=INEXT).save(tmp_path / "a.nc")
    assert [e.path.name for e in map_index(tmp_path)] == ["a.nc"]
    assert load_floquet_map(INEXT, maps_dir=tmp_path).fingerprint == INEXT.fingerprint()
    with pytest.raises(MapMismatchError, match="a.nc"):
        load_floquet_map(EXT, maps_dir=tmp_path)
    # a new file is seen (the cached index is rebuilt)
    GridMap(kind="floquet", omega_rad_s=om, amplitude_m=am, variables={"unstable": np.ones((2, 2), int)},
            params=EXT).save(tmp_path / "b.nc")
    entry = {e.path.name: e for e in map_index(tmp_path)}["b.nc"]
    assert entry.tension_model == "extensible" and entry.fingerprint == EXT.fingerprint()
    assert load_floquet_map(EXT, maps_dir=tmp_path).variables["unstable"].sum() == 4
    with pytest.raises(FileNotFoundError):
        load_equilibrium_map(EXT, maps_dir=tmp_path)      # no equilibrium maps there at all


def test_default_maps_directories_agree():
    assert MAPS_DIR.resolve() == MAP_DIR.resolve()


def test_the_shipped_monitor_config_selects_the_extensible_riser_and_its_maps_exist():
    """config/monitor.yaml: the monitor predicts the field (extensible); every map it needs is
    shipped for exactly that riser (read like nodes/_common.declare_riser: k <= 0 -> eq. 17)."""
    import dataclasses
    from pathlib import Path

    import yaml

    cfg = Path(__file__).resolve().parents[1] / "riser_monitor" / "config" / "monitor.yaml"
    section = yaml.safe_load(cfg.read_text())["/**"]["ros__parameters"]
    fields = {f.name for f in dataclasses.fields(RiserParams)}
    # (PyYAML reads "2.1e11" as text; the ROS parameter parser as a double)
    values = {k[6:]: (v if k == "riser.tension_model" else float(v))
              for k, v in section.items() if k.startswith("riser.") and k[6:] in fields}
    if values.get("compensator_stiffness_n_m", 0.0) <= 0.0:
        values["compensator_stiffness_n_m"] = None
    params = RiserParams(**values)
    assert params.tension_model == "extensible"
    assert params.fingerprint() == EXT.fingerprint()
    assert load_floquet_map(params).fingerprint == params.fingerprint()
    assert load_equilibrium_map(params).fingerprint == params.fingerprint()
