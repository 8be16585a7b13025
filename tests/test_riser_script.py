"""The ``./riser`` entry point a newcomer uses: ``shell -c`` runs its command inside the
environment (venv, ROS, workspace) and returns its exit status, instead of opening a prompt;
Ctrl-C at any moment of ``./riser run``'s start stops it quietly."""
from __future__ import annotations

import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def test_shell_with_a_command_runs_it_in_the_environment_and_returns_its_status():
    env = {k: v for k, v in os.environ.items() if k != "ROS_AUTOMATIC_DISCOVERY_RANGE"}
    script = ('python -c "import rclpy, riser_msgs.msg, riser_monitor; print(\'IMPORTED\')"; '
              'echo "range=$ROS_AUTOMATIC_DISCOVERY_RANGE"; exit 7')
    r = subprocess.run([str(ROOT / "riser"), "shell", "-c", script], cwd=ROOT, env=env,
                       stdin=subprocess.DEVNULL, capture_output=True, text=True, timeout=120)
    assert r.returncode == 7, r.stderr[-2000:]
    assert "IMPORTED" in r.stdout and "range=LOCALHOST" in r.stdout
    assert "(riser)" not in r.stdout + r.stderr          # no interactive prompt


@pytest.mark.parametrize("delay_s", [0.05, 0.6, 3.0])
def test_ctrl_c_at_any_moment_of_the_start_stops_quietly(delay_s, tmp_path):
    """Ctrl-C (SIGINT to the process group, as a terminal sends it) during the set-up check
    (0.05 s), while the executable imports numpy/numba/rclpy (0.6 s) or once the nodes run
    (3 s): a stop, never a traceback, a 'set-up failed' or a refusal (it was, at the first two)."""
    import signal
    import time
    env = dict(os.environ, XDG_STATE_HOME=str(tmp_path))
    p = subprocess.Popen([str(ROOT / "riser"), "run"], cwd=ROOT, env=env, stdin=subprocess.DEVNULL,
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, start_new_session=True,
                         preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    try:
        time.sleep(delay_s)
        os.killpg(p.pid, signal.SIGINT)
        out = p.communicate(timeout=60)[0].decode()
    finally:
        if p.poll() is None:
            os.killpg(p.pid, signal.SIGKILL)
            p.communicate()
    assert p.returncode in (0, 130, -signal.SIGINT), out[-3000:]
    for word in ("Traceback", "FAILED", "set-up failed", "ERROR", "FATAL", "refused", "rosout"):
        assert word not in out, out[-3000:]


def test_the_readmes_real_sensor_command_starts_the_monitor_without_synthetic_heave(tmp_path):
    """``./riser run --ros-args -p synthetic:=false`` (README): the user's -p comes after the
    embedded default's ``-p synthetic:=true`` and wins, as rcl applies them; it was refused as
    'not applied'."""
    import signal
    import time
    env = dict(os.environ, XDG_STATE_HOME=str(tmp_path))
    p = subprocess.Popen([str(ROOT / "riser"), "run", "--ros-args", "-p", "synthetic:=false"],
                         cwd=ROOT, env=env, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                         stderr=subprocess.STDOUT, start_new_session=True, text=True,
                         preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    lines = []
    try:
        deadline = time.monotonic() + 60.0
        while time.monotonic() < deadline:
            line = p.stdout.readline()
            if not line:
                break
            lines.append(line)
            if "nodes in one" in line:
                break
        os.killpg(p.pid, signal.SIGINT)
        lines.append(p.communicate(timeout=30)[0])
    finally:
        if p.poll() is None:
            os.killpg(p.pid, signal.SIGKILL)
            p.communicate()
    out = "".join(lines)
    assert "5 nodes in one single-threaded executor" in out, out[-3000:]   # no synthetic_heave
    assert "synthetic heave:" not in out and "FATAL" not in out and "refused" not in out, out[-3000:]
    assert p.returncode == 0, out[-3000:]


def test_every_console_script_starts_through_the_quiet_entry_of_its_own_name():
    import ast

    from riser_monitor.entry import EXECUTABLES
    tree = ast.parse((ROOT / "riser_monitor" / "setup.py").read_text())
    scripts = next(ast.literal_eval(v) for node in ast.walk(tree) if isinstance(node, ast.Dict)
                   for k, v in zip(node.keys, node.values)
                   if isinstance(k, ast.Constant) and k.value == "console_scripts")
    targets = dict(tuple(part.strip() for part in s.split("=")) for s in scripts)
    assert targets == {name: f"riser_monitor.entry:{name}" for name in EXECUTABLES}
