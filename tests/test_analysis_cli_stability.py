"""``analysis modes|buckling|floquet|maps``: JSON outputs and exit code 2 on bad arguments."""
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def run_analysis(*args, timeout=300):
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT / "riser_monitor"), env.get("PYTHONPATH", "")])
    return subprocess.run([sys.executable, "-m", "riser_monitor.cli.analysis", *args],
                          capture_output=True, text=True, timeout=timeout, env=env, cwd=ROOT)


def json_of(*args):
    proc = run_analysis(*args, "--json")
    assert proc.returncode == 0, proc.stderr
    return json.loads(proc.stdout)


def test_modes_json_lists_the_requested_frequencies():
    out = json_of("modes", "--count", "12")
    w = out["omega_rad_s"]
    assert len(w) == 12
    assert w[0] == pytest.approx(0.137, rel=0.01) and w[9] == pytest.approx(1.38, rel=0.01)


def test_modes_take_parameter_overrides():
    base = json_of("modes", "--count", "2")["omega_rad_s"][0]
    stiffer = json_of("modes", "--count", "2", "--param", "f=1.6")["omega_rad_s"][0]
    assert stiffer > base                      # more pretension, higher frequency


def test_buckling_json_reports_both_methods():
    out = json_of("buckling")
    m = out["methods"]
    assert set(m) == {"airy", "eigen"}
    assert out["critical_set_down_m"] == pytest.approx(3.214, abs=1e-3)
    assert out["relative_difference"] < 0.005
    soft = json_of("buckling", "--param", "k=73530", "--method", "eigen")
    assert soft["critical_set_down_m"] == pytest.approx(2 * out["critical_set_down_m"], rel=1e-6)


def test_floquet_json_verdicts():
    out = json_of("floquet", "--omega", "1.6", "--amplitude", "3.0", "--a1", "13500")
    assert out["stable"] is False and out["max_multiplier"] > 1
    assert out["tension_model"] == "inextensible"
    calm = json_of("floquet", "--omega", "1.6", "--amplitude", "0.2", "--modes", "8")
    assert calm["stable"] is True and calm["n_modes"] == 8
    soft = json_of("floquet", "--omega", "1.6", "--amplitude", "3.0", "--param", "k=73530")
    assert soft["max_multiplier"] < out["max_multiplier"]


@pytest.mark.parametrize("args", [
    ("floquet", "--omega", "abc", "--amplitude", "1"),
    ("floquet", "--omega", "-1", "--amplitude", "1"),
    ("floquet", "--omega", "1", "--amplitude", "-2"),
    ("floquet", "--omega", "1", "--amplitude", "1", "--modes", "0"),
    ("floquet", "--amplitude", "1"),
    ("modes", "--param", "nosuch=1"),
    ("modes", "--param", "f=0.9"),
    ("modes", "--param", "D_i=0.3"),
    ("buckling", "--param", "k"),
    ("maps", "--only", "nosuch"),
    ("maps", "--method", "modal"),          # would overwrite the shipped converged maps
    ("maps", "--workers", "0"),
    ("modes", "--count", "100000"),
    ("buckling", "--param", "E=1"),           # the Airy grid would need 2e7 points (ran > 120 s)          # a dense 4e5-square eigen-problem: refused, not a MemoryError
    ("seamaps", "--connect-timeout", "-1"),
    ("seamaps", "--connect-timeout", "nan"),
])
def test_bad_arguments_exit_with_code_2_and_an_error_line(args):
    proc = run_analysis(*args)
    assert proc.returncode == 2
    assert proc.stdout == ""
    last = proc.stderr.strip().splitlines()[-1]
    assert "error:" in last


def test_maps_regenerates_a_small_map_with_progress(tmp_path):
    proc = run_analysis("maps", "--out-dir", str(tmp_path), "--only", "floquet_k_half",
                        "--n-omega", "5", "--n-amplitude", "4", "--modes", "4", "--no-plots",
                        "--json")
    assert proc.returncode == 0, proc.stderr
    assert "floquet_k_half" in proc.stderr            # progress on stderr
    written = json.loads(proc.stdout)["maps"]
    from riser_monitor.maps.store import GridMap
    from riser_monitor.maps.stability_maps import floquet_map_specs
    spec = {s.name: s for s in floquet_map_specs()}["floquet_k_half"]
    grid = GridMap.load(written["floquet_k_half"], expected=spec.params)
    assert grid.variables["unstable"].shape == (5, 4)
    assert grid.metadata["n_modes"] == 4
    assert grid.metadata["map_method"] == "converged"     # k/2: a_cr > 5 m, no FD cells
    assert grid.metadata["fd_cells"] == 0


def test_maps_computes_the_fd_cells_in_the_worker_processes_asked_for(tmp_path):
    """Issue 12 (speed): ``--workers`` sets the processes of the converged maps' FD rows; the map
    records the count (capped at the number of FD rows; here 2: Omega = 0.1 and 0.8 rad/s at
    a = 5 m > a_cr)."""
    proc = run_analysis("maps", "--out-dir", str(tmp_path), "--only", "floquet_a1_13500",
                        "--n-omega", "4", "--n-amplitude", "3", "--modes", "4", "--workers", "2",
                        "--no-plots", "--json")
    assert proc.returncode == 0, proc.stderr
    assert "2 worker processes" in proc.stderr
    from riser_monitor.maps.store import GridMap
    grid = GridMap.load(json.loads(proc.stdout)["maps"]["floquet_a1_13500"])
    assert grid.metadata["fd_cells"] == 2 and grid.metadata["fd_workers"] == 2
    assert grid.variables["fd_cell"][:2, 2].tolist() == [1, 1]


@pytest.mark.parametrize("args, message", [
    (("damagemaps", "--hs-range", "0", "8"), "--hs-range"),
    (("damagemaps", "--horizon", "100"), "--horizon must exceed the spin-up"),
    (("damagemaps", "--img-dir", "/proc/img"), "--img-dir"),
    (("nlmaps", "--max-duration", "0"), "--max-duration must be > 0"),
    (("nlmaps", "--max-duration", "10"), "shorter than one window"),
    (("nlmaps", "--img-dir", "/proc/img"), "--img-dir"),
])
def test_map_options_are_refused_before_any_map_is_computed(tmp_path, args, message):
    """A wrong option of the second map must not cost the first one's minutes nor replace it."""
    small = {"damagemaps": ("--n-omega", "2", "--n-amplitude", "2", "--segments", "20",
                            "--settle", "30", "--count", "30", "--n-hs", "2", "--n-tp", "2"),
             "nlmaps": ("--n-omega", "2", "--n-amplitude", "2", "--segments", "20", "--a1", "13500")}
    proc = run_analysis(*args, *small[args[0]], "--out-dir", str(tmp_path / "maps"))
    assert proc.returncode == 2, proc.stderr
    last = proc.stderr.strip().splitlines()[-1]
    assert "error:" in last and message in last
    assert not list(tmp_path.rglob("*.nc"))
