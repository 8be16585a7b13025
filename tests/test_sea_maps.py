"""Random-heave maps on Dask (issue 11, maps/sea_maps.py, `analysis seamaps`): the same numbers for any
scheduler and number of workers, a killed worker or a killed run costs time, never a hole."""
from __future__ import annotations

import os
import signal
import socket
import time

import distributed
import numpy as np
import pytest

from riser_monitor.cli import analysis
from riser_monitor.maps.sea_maps import (
    SeaMap, SeaMapConfig, generate_sea_maps, load_sea_map, open_store)
from riser_monitor.maps.store import GridMap, MapMismatchError
from riser_monitor.physics.model.params import RiserParams

P = RiserParams(a1=13.5e3)
# small: 2 x 2 cells, 3 realizations of 600 s at S = 60 (about 0.1-0.3 s each)
CONFIG = SeaMapConfig(params=P, hs_m=(4.0, 9.0), tp_s=(8.0, 14.0), realizations=3, horizon_s=600.0,
                      segments=60, seed=11)


def local_cluster(n_workers: int):
    return distributed.LocalCluster(n_workers=n_workers, threads_per_worker=1, processes=True,
                                    dashboard_address=None, host="127.0.0.1", memory_limit="800MiB")


def assert_same_map(a: SeaMap, b: SeaMap):
    assert set(a.variables) == set(b.variables)
    for name in a.variables:
        assert np.array_equal(a.variables[name], b.variables[name], equal_nan=True), name
    assert a.metadata["config_key"] == b.metadata["config_key"]


@pytest.fixture(scope="module")
def serial_map(tmp_path_factory):
    path = tmp_path_factory.mktemp("serial") / "serial.nc"
    (m,), report = generate_sea_maps([CONFIG], [path], None, progress=False)
    assert m.complete and report.cells_computed == 4 and report.realizations_run == 12
    return m


@pytest.fixture(scope="module")
def client():
    with local_cluster(2) as cluster, distributed.Client(cluster) as c:
        yield c


def test_serial_one_worker_and_two_workers_give_the_same_map_bit_for_bit(tmp_path, serial_map, client):
    assert serial_map.variables["p_trough_beyond_critical"][1].tolist() == [1.0, 1.0]   # Hs 9 m: troughs > 3.2 m
    one = sorted(client.scheduler_info()["workers"])[:1]
    for name, workers in (("two", None), ("one", one)):
        (m,), report = generate_sea_maps([CONFIG], [tmp_path / f"{name}.nc"], client, progress=False,
                                         workers=workers)
        assert report.realizations_run == 12
        assert_same_map(m, serial_map)
        assert_same_map(SeaMap(GridMap.load(tmp_path / f"{name}.nc", expected=P)), serial_map)


def test_a_worker_killed_mid_run_costs_a_retry_never_a_hole_or_another_number(tmp_path, serial_map, client):
    pids = client.run(os.getpid)
    victim = sorted(pids.values())[0]
    killed = []

    def kill_after_first_cell(_map, _cell):
        if not killed:
            os.kill(victim, signal.SIGKILL)
            killed.append(time.monotonic())

    (m,), report = generate_sea_maps([CONFIG], [tmp_path / "killed.nc"], client, progress=False,
                                     on_cell=kill_after_first_cell)
    assert killed and report.cells_computed == 4 and report.realizations_run == 12
    assert m.complete
    assert_same_map(m, serial_map)
    client.wait_for_workers(2, timeout=60)
    assert victim not in client.run(os.getpid).values()     # the nanny started a new worker process


def test_a_killed_run_resumes_to_the_uninterrupted_map(tmp_path, serial_map):
    path = tmp_path / "resume.nc"

    def stop_after_two(_map, cell):
        if cell == 1:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        generate_sea_maps([CONFIG], [path], None, progress=False, on_cell=stop_after_two)
    partial = SeaMap(GridMap.load(path, expected=P))
    assert partial.variables["done"].ravel().tolist() == [1, 1, 0, 0]
    (m,), report = generate_sea_maps([CONFIG], [path], None, progress=False)
    assert report.cells_resumed == 2 and report.cells_computed == 2 and report.realizations_run == 6
    assert_same_map(m, serial_map)


def test_a_store_of_another_configuration_or_riser_is_refused(tmp_path, serial_map):
    path = tmp_path / "m.nc"
    serial_map.save(path)
    other = SeaMapConfig(params=P, hs_m=CONFIG.hs_m, tp_s=CONFIG.tp_s, realizations=4,
                         horizon_s=CONFIG.horizon_s, segments=CONFIG.segments, seed=CONFIG.seed)
    with pytest.raises(ValueError, match="realizations: file 3 vs requested 4"):
        open_store(other, path)
    assert open_store(other, path, overwrite=True).variables["done"].sum() == 0
    assert load_sea_map(P, path=path).complete
    with pytest.raises(MapMismatchError, match="another riser"):
        load_sea_map(P.replace(a1=27e3), path=path)
    with pytest.raises(MapMismatchError, match="seamaps"):
        load_sea_map(P.replace(a1=27e3), maps_dir=tmp_path)


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _analysis(capsys, *args):
    code = analysis.main(["seamaps", *args])
    out, err = capsys.readouterr()
    return code, out, err


def test_cli_says_in_one_line_when_the_scheduler_cannot_be_reached(tmp_path, capsys):
    addr = f"tcp://127.0.0.1:{_free_port()}"
    code, _, err = _analysis(capsys, "--scheduler", addr, "--connect-timeout", "1", "--out", str(tmp_path / "x.nc"),
                             "--n-hs", "2", "--n-tp", "2")
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"analysis seamaps: cannot reach the Dask scheduler at {addr}")
    assert not (tmp_path / "x.nc").exists()


def test_cli_serial_run_writes_a_loadable_map_and_its_plot(tmp_path, capsys):
    out = tmp_path / "cli.nc"
    code, _, err = _analysis(capsys, "--scheduler", "none", "--out", str(out), "--hs-range", "2", "8", "--n-hs", "2",
                  "--tp-range", "8", "12", "--n-tp", "2", "--realizations", "2", "--horizon", "120",
                             "--segments", "40", "--img-dir", str(tmp_path), "--json")
    assert code == 0, err
    assert "seamaps: 4/4 cells" in err                          # progress shown
    m = load_sea_map(P, path=out)
    assert m.complete and m.metadata["realizations"] == 2 and m.metadata["spectrum_family"] == "jonswap"
    assert list(tmp_path.glob("seamap_*.png"))


def test_cli_refuses_a_directory_as_out_before_any_cell_and_leaves_nothing(tmp_path, capsys):
    d = tmp_path / "maps"
    d.mkdir()
    for given in (str(d), str(d) + "/", str(tmp_path / "new_dir") + "/"):
        with pytest.raises(SystemExit) as exc:
            _analysis(capsys, "--scheduler", "none", "--out", given, "--n-hs", "2", "--n-tp", "2")
        assert exc.value.code == 2
        assert "is a directory; name the map's .nc file" in capsys.readouterr().err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["maps"] and not list(d.iterdir())
