"""Sensor faults that only the ROS graph or start-up shows (issue 17, docs/faults.md).

Real nodes on real DDS (the suite built in-process on a private Context, as in test_nodes.py)
where the row is about the graph; a real process where the row is about start-up.
"""
from __future__ import annotations

import dataclasses
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from rosutil import require_ros, statuses  # noqa: E402

require_ros("rclpy", "riser_msgs")


from riser_monitor.monitor.chain import MapKindError, load_equilibrium, load_floquet  # noqa: E402
from riser_monitor.monitor.graph_checks import input_faults, input_notes, suite_notes  # noqa: E402
from riser_monitor.physics.model.regime import AlarmLevel  # noqa: E402
from test_nodes import PARAMS, HeaveFeeder, alarms_of, build  # noqa: E402

POINT, FLOAT = "geometry_msgs/msg/PointStamped", "std_msgs/msg/Float64"


@pytest.fixture(scope="module")
def maps(tmp_path_factory):
    from riser_monitor.physics.linear.floquet import stability_map
    grid = stability_map(PARAMS, np.linspace(0.1, 2.2, 12), np.linspace(0.0, 5.0, 11),
                         progress=False)
    d = tmp_path_factory.mktemp("maps")
    floquet = grid.save(d / "floquet_small.nc")
    # a file of the other kind for the SAME riser (so only its kind is wrong)
    eq = dataclasses.replace(grid, kind="equilibrium", variables={
        "max_deflection_m": np.zeros_like(grid.variables["max_multiplier"])})
    equilibrium = eq.save(d / "equilibrium_small.nc")
    return str(floquet), str(equilibrium)


def test_graph_checks_name_the_wrong_type_two_sensors_and_a_second_suite():
    assert input_faults("/platform/heave", [("/sensor", POINT)], POINT) == ()
    (wrong,) = input_faults("/platform/heave", [("/sensor", FLOAT)], POINT)
    assert "offered as std_msgs/msg/Float64 by /sensor" in wrong and POINT in wrong
    (wrong,) = input_faults("/platform/heave", [("/sensor", POINT)], FLOAT)
    assert "offered as geometry_msgs/msg/PointStamped" in wrong
    assert input_notes("/platform/heave", [("/sensor", FLOAT)], POINT) == ()
    # another type BESIDE the sensor: DDS never delivers it here, so it blinds nothing
    beside = [("/sensor", POINT), ("/rogue", FLOAT)]
    assert input_faults("/platform/heave", beside, POINT) == ()
    (note,) = input_notes("/platform/heave", beside, POINT)
    assert "also offered as std_msgs/msg/Float64 by /rogue" in note and "from /sensor" in note
    # ... but two sensors of the expected type stay a fault, the rogue a note beside it
    (two,) = input_faults("/platform/heave", beside + [("/mru_b", POINT)], POINT)
    assert "2 publishers of heave" in two
    assert len(input_notes("/platform/heave", beside + [("/mru_b", POINT)], POINT)) == 1
    # two sources with the same name (two suites' synthetic_heave) are still two
    (two,) = input_faults("/platform/heave", [("/synthetic_heave", POINT)] * 2, POINT)
    assert "2 publishers of heave" in two and "mixed" in two
    assert "a restarted sensor" in two           # the same name twice may be a restart
    (two,) = input_faults("/platform/heave", [("/mru_a", POINT), ("/mru_b", POINT)], POINT)
    assert "two sensors would be mixed" in two and "restarted" not in two
    assert suite_notes({"/riser/alarm": ["/alarm"]}) == ()
    (note,) = suite_notes({"/riser/alarm": ["/alarm", "/alarm"]})
    assert note.startswith("ANOTHER MONITOR")


#: a Float64 heave sensor, for 30 s: another process (one process cannot hold two types on
#: one topic)
FLOAT_SENSOR = ("import math, time, rclpy; from std_msgs.msg import Float64; rclpy.init(); "
                "n = rclpy.create_node('float_sensor'); p = n.create_publisher(Float64, "
                "'platform/heave', 10)\nfor k in range(600):\n    p.publish(Float64(data="
                "math.sin(0.1 * k))); time.sleep(0.05)")


def start_float_sensor() -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-c", FLOAT_SENSOR], stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, text=True)


def test_heave_of_the_wrong_type_is_named_in_the_alarm_and_on_diagnostics(ros, maps):
    from diagnostic_msgs.msg import DiagnosticArray
    build(ros, maps[0])
    alarms = alarms_of(ros)
    diags = ros.collect(ros.create_node("diag_probe"), DiagnosticArray, "/diagnostics")
    # a Float64 sensor where PointStamped is expected
    sensor = start_float_sensor()
    try:
        assert ros.spin_until(lambda: alarms and "offered as std_msgs/msg/Float64 by "
                              "/float_sensor" in alarms[-1].reason, timeout_s=12.0), \
            alarms[-1].reason if alarms else "no alarm"
    finally:
        sensor.kill()
        sensor.wait(timeout=10)
    assert alarms[-1].level == AlarmLevel.STALE
    assert "/float_sensor" in alarms[-1].reason and "input_type" in alarms[-1].reason
    assert ros.spin_until(lambda: statuses(diags, "alarm")
                          and "offered as" in statuses(diags, "alarm")[-1].message, timeout_s=5.0)
    assert statuses(diags, "alarm")[-1].level == b"\x03"


def test_a_publisher_of_another_type_beside_the_sensor_does_not_blind_the_monitor(ros, maps):
    """A Float64 publisher on platform/heave while the PointStamped sensor keeps publishing:
    the suite judges the sensor's heave as it would without it (it made the alarm STALE
    "no heave received" until 2026-12-24), names the other publisher in every reason and
    raises /diagnostics to WARN."""
    from diagnostic_msgs.msg import DiagnosticArray
    nodes = build(ros, maps[0])
    alarms = alarms_of(ros)
    diags = ros.collect(ros.create_node("diag_probe"), DiagnosticArray, "/diagnostics")
    feed = HeaveFeeder(ros, input_node=nodes["heave_estimator"])
    feed.wait_matched(chain=True)
    rogue = start_float_sensor()
    try:
        assert ros.spin_until(lambda: alarms and "also offered as std_msgs/msg/Float64 by "
                              "/float_sensor" in alarms[-1].reason, timeout_s=12.0), \
            alarms[-1].reason if alarms else "no alarm"
        feed.harmonic(0.5, 1.0, 0.0, 50.0, rate_hz=5.0)      # a calm sea: OK without it
        assert ros.spin_until(lambda: alarms[-1].level != AlarmLevel.STALE, timeout_s=10.0), \
            alarms[-1].reason
        judged = alarms[-1]
        assert judged.level == AlarmLevel.OK, judged.reason
        assert "/float_sensor" in judged.reason and "no heave received" not in judged.reason
        assert judged.amplitude_m == pytest.approx(0.5, rel=0.05)
        assert ros.spin_until(lambda: statuses(diags, "alarm")
                              and statuses(diags, "alarm")[-1].message.startswith("OK")
                              and "also offered" in statuses(diags, "alarm")[-1].message,
                              timeout_s=5.0)
        assert statuses(diags, "alarm")[-1].level == b"\x01"          # WARN: look at it
    finally:
        rogue.kill()
        rogue.wait(timeout=10)


def test_a_frozen_sensor_makes_the_live_alarm_stale_and_says_so(ros, maps):
    """The real nodes: heave, then its last value resent for 30 s of data time.  The alarm
    turns STALE with the frozen value in its reason (the rejected samples are data time
    passing without heave: the estimate's age grows with their stamps)."""
    nodes = build(ros, maps[0])
    alarms = alarms_of(ros)
    feed = HeaveFeeder(ros, input_node=nodes["heave_estimator"])
    feed.wait_matched(chain=True)
    feed.harmonic(0.5, 1.0, 0.0, 50.0, rate_hz=5.0)
    assert ros.spin_until(lambda: alarms and alarms[-1].level == AlarmLevel.OK, timeout_s=10.0)
    frozen = 0.5 * np.sin(1.0 * 49.8)
    for t in np.arange(50.0, 80.0, 0.2):
        feed.send(t, frozen)
    assert ros.spin_until(lambda: alarms[-1].level == AlarmLevel.STALE
                          and "heave stuck at" in alarms[-1].reason, timeout_s=10.0), \
        alarms[-1].reason
    assert f"heave stuck at {frozen:.3f} m" in alarms[-1].reason and "no heave for" in \
        alarms[-1].reason
    assert all(a.level in (AlarmLevel.OK, AlarmLevel.STALE) for a in alarms)


def test_two_suites_in_one_namespace_are_reported_loudly(ros, maps):
    from diagnostic_msgs.msg import DiagnosticArray
    first = build(ros, maps[0])
    build(ros, maps[0])
    alarms = alarms_of(ros)
    diags = ros.collect(ros.create_node("diag_probe"), DiagnosticArray, "/diagnostics")
    feed = HeaveFeeder(ros, input_node=first["heave_estimator"])
    feed.wait_matched(2)          # the two estimators (the simulators take heave/screened)
    feed.harmonic(3.0, 1.6, 0.0, 50.0, rate_hz=5.0)
    assert ros.spin_until(lambda: alarms and "ANOTHER MONITOR" in alarms[-1].reason,
                          timeout_s=10.0), alarms[-1].reason if alarms else "no alarm"
    assert "2 publishers of /riser/alarm" in alarms[-1].reason
    assert ros.spin_until(lambda: statuses(diags, "alarm")
                          and statuses(diags, "alarm")[-1].level == b"\x02"
                          and "ANOTHER MONITOR" in statuses(diags, "alarm")[-1].message,
                          timeout_s=5.0)
    # a second heave source (the other suite's synthetic heave, say) is not averaged in
    from geometry_msgs.msg import PointStamped
    ros.create_node("second_sensor").create_publisher(PointStamped, "platform/heave", 10)
    assert ros.spin_until(lambda: "2 publishers of heave" in alarms[-1].reason, timeout_s=10.0)
    assert alarms[-1].level == AlarmLevel.STALE


def test_a_map_of_the_wrong_kind_is_refused_at_start_up_in_one_line(maps):
    floquet, equilibrium = maps
    with pytest.raises(MapKindError, match="holds a Floquet map, not an equilibrium map"):
        load_equilibrium(PARAMS, floquet)
    with pytest.raises(MapKindError, match="holds an equilibrium map, not a Floquet map"):
        load_floquet(PARAMS, equilibrium)
    # the real executable: exit code 1, the reason on one line, no traceback
    src = str(Path(__file__).resolve().parents[1] / "riser_monitor")
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([src, os.environ.get("PYTHONPATH", "")]))
    code = "import sys; from riser_monitor.nodes.stability import main; sys.exit(main(sys.argv))"
    r = subprocess.run([sys.executable, "-c", code, "--ros-args", "-p",
                        f"floquet_map_path:={equilibrium}", "-p", "riser.tension_model:="
                        f"{PARAMS.tension_model}"],
                       capture_output=True, text=True, timeout=120, env=env)
    assert r.returncode == 1, r.stderr[-2000:]
    assert "holds an equilibrium map, not a Floquet map" in r.stderr, r.stderr[-2000:]
    assert "Traceback" not in r.stderr and "KeyError" not in r.stderr


def test_a_stopped_sensor_is_stale_measured_from_its_last_sample_without_flicker(ros, maps):
    """The alarm node's data clock runs from the newest ACCEPTED sample (the estimate carries
    its age), so "no heave for X s" is the real silence, and STALE stays STALE (no flicker
    back to a judged level while no fresh heave comes)."""
    import re
    import time
    nodes = build(ros, maps[0])
    alarms = alarms_of(ros)
    feed = HeaveFeeder(ros, input_node=nodes["heave_estimator"])
    feed.wait_matched(chain=True)
    feed.harmonic(3.0, 1.6, 0.0, 50.0, rate_hz=5.0)
    last_sent = time.monotonic()
    assert ros.spin_until(lambda: alarms and alarms[-1].level == AlarmLevel.STALE, timeout_s=10.0)
    n_stale = len(alarms)
    ros.spin_for(4.0)                                   # estimator and alarm timers keep running
    after = alarms[n_stale - 1:]
    assert all(a.level == AlarmLevel.STALE for a in after), [a.reason for a in after]
    silence = time.monotonic() - last_sent
    x = float(re.search(r"no heave for ([0-9.]+) s", after[-1].reason).group(1))
    # stale_after_s 1 s, diagnostics_period_s 0.2 s in the test suite: X within a period or two
    assert silence - 1.0 <= x <= silence + 0.1, (x, silence, after[-1].reason)
