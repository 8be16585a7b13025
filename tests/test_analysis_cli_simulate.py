"""`analysis simulate`: nonlinear run of one heave case from the command line (issue 4, point 8)."""
from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from riser_monitor.cli import analysis

REPO = Path(__file__).resolve().parent.parent
KEYS = {"max_deflection_m", "max_bending_stress_pa", "regime", "dominant_frequency_rad_s",
        "validity_exceeded", "tension_model"}


def run_json(capsys, *argv):
    assert analysis.main(["simulate", *argv, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_harmonic_case_prints_the_equilibrium(capsys):
    out = run_json(capsys, "--omega", "1.6", "--amplitude", "3.0", "--a1", "13500", "--segments", "200")
    assert KEYS <= set(out)
    assert out["regime"] == "parametric_resonance"
    assert out["dominant_frequency_rad_s"] == pytest.approx(0.8, rel=0.03)
    assert out["tension_model"] == "inextensible" and out["validity_exceeded"] is False
    assert out["settled"] is True


def test_graded_scheme_is_selectable_and_gives_the_same_resonance(capsys):
    """--scheme graded (issue 12, docs/physics-nonlinear.md 3a): the Fig. 6 case as with Verlet."""
    out = run_json(capsys, "--omega", "1.6", "--amplitude", "3.0", "--segments", "100", "--scheme", "graded",
                   "--duration", "300")
    assert out["scheme"] == "graded" and out["regime"] == "parametric_resonance"
    ref = run_json(capsys, "--omega", "1.6", "--amplitude", "3.0", "--segments", "200", "--duration", "300")
    assert out["max_deflection_m"] == pytest.approx(ref["max_deflection_m"], rel=0.01)


def test_param_override_and_duration_cap(capsys):
    out = run_json(capsys, "--omega", "1.6", "--amplitude", "3.0", "--segments", "100",
                   "--duration", "130", "--param", "A1=27000")
    assert out["simulated_s"] <= 130.0 + 1e-9


def test_heave_file_runs_a_measured_record(tmp_path, capsys):
    t = np.arange(0.0, 700.0, 0.1)
    f = tmp_path / "heave.csv"
    np.savetxt(f, np.c_[t, 3.0 * np.sin(1.6 * t)], delimiter=",", header="time_s,heave_m", comments="")
    out = run_json(capsys, "--heave-file", str(f), "--segments", "200")
    assert KEYS <= set(out)
    assert out["regime"] == "parametric_resonance"
    assert out["heave_peak_frequency_rad_s"] == pytest.approx(1.6, rel=0.01)
    harmonic = run_json(capsys, "--omega", "1.6", "--amplitude", "3.0", "--segments", "200")
    # the same heave: same regime and the deflection within 10 % (the record has not fully settled)
    assert out["max_deflection_m"] == pytest.approx(harmonic["max_deflection_m"], rel=0.1)


def test_a_record_too_short_for_the_start_up_to_die_away_has_no_regime(tmp_path, capsys):
    """200 s of zero heave: the maxima are the decaying seed of eq. (20), not a resonance."""
    f = tmp_path / "calm.csv"
    t = np.arange(0.0, 200.0, 0.5)
    np.savetxt(f, np.c_[t, np.zeros_like(t)], delimiter=",", header="time_s,heave_m", comments="")
    assert analysis.main(["simulate", "--heave-file", str(f), "--segments", "100", "--json"]) == 0
    cap = capsys.readouterr()
    out = json.loads(cap.out)
    assert out["transient_decaying"] is True and out["regime"] == "unknown"
    assert "still decaying" in cap.err


def test_extensible_tension_model_is_selectable(capsys):
    out = run_json(capsys, "--omega", "1.6", "--amplitude", "3.0", "--segments", "100",
                   "--tension-model", "extensible", "--duration", "130")
    assert out["tension_model"] == "extensible"


@pytest.mark.parametrize("text, message", [
    ("time_s,heave_m\n0,0\nfoo,bar\n1,0.1\n2,0.2\n3,0.3\n", "row(s) [3] hold no number"),
    ("time_s;heave_m\n0;0\n1;0.1\n2;0.2\n3;0.3\n", "need comma-separated"),
])
def test_a_heave_file_with_text_rows_or_another_separator_is_refused_not_thinned(tmp_path, text, message):
    f = tmp_path / "heave.csv"
    f.write_text(text)
    env = dict(os.environ, PYTHONPATH=str(REPO / "riser_monitor"))
    p = subprocess.run([sys.executable, "-m", "riser_monitor.cli.analysis", "simulate", "--heave-file",
                        str(f)], capture_output=True, text=True, env=env, timeout=60)
    assert p.returncode == 2 and message in p.stderr.strip().splitlines()[-1]


@pytest.mark.parametrize("argv, message", [
    (["--omega", "1.6"], "--omega and --amplitude"),
    (["--omega", "-1", "--amplitude", "3"], "--omega must lie in (0, 50] rad/s"),
    (["--omega", "1", "--amplitude", "3", "--param", "A1=abc"], "needs a number"),
    (["--heave-file", "/nonexistent.csv"], "no such file"),
])
def test_bad_arguments_exit_2_with_one_line(argv, message):
    env = dict(os.environ, PYTHONPATH=str(REPO / "riser_monitor"))
    p = subprocess.run([sys.executable, "-m", "riser_monitor.cli.analysis", "simulate", *argv],
                       capture_output=True, text=True, env=env, timeout=60)
    assert p.returncode == 2
    assert message in p.stderr.strip().splitlines()[-1]
