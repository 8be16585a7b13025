"""The ``./riser`` entry point a newcomer uses: ``shell -c`` runs its command inside the
environment (venv, ROS, workspace) and returns its exit status, instead of opening a prompt."""
from __future__ import annotations

import os
import subprocess
from pathlib import Path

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
