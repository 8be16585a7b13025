"""Each configuration fact is declared once (issue 13) and bad parameters are refused (issue 17).

A chain setting is one dataclass field with unit, range and description in its metadata
(``riser_monitor/settings.py``); from it come the validation, the ROS parameter descriptor, the
shipped YAML default (config/monitor.yaml is checked here) and the offline configuration.
"""
from __future__ import annotations

import dataclasses
import subprocess
from pathlib import Path

import pytest
import yaml

from riser_monitor import settings
from riser_monitor.monitor.alarm_logic import AlarmPolicy
from riser_monitor.monitor.config import (MonitorConfig, configuration_from_record,
                                          effective_configuration)
from riser_monitor.monitor.heave import HeaveEstimatorConfig
from riser_monitor.physics.model.params import RiserParams

ROOT = Path(__file__).resolve().parents[1]
SHIPPED = ROOT / "riser_monitor" / "config" / "monitor.yaml"
SETTINGS = (RiserParams, MonitorConfig, HeaveEstimatorConfig, AlarmPolicy)


def shipped_parameters() -> dict:
    return yaml.safe_load(SHIPPED.read_text())["/**"]["ros__parameters"]


def ros_settings() -> list[tuple[str, dataclasses.Field]]:
    return settings.flat_fields(RiserParams, "riser.") + settings.flat_fields(MonitorConfig)


@pytest.mark.parametrize("cls", SETTINGS, ids=lambda c: c.__name__)
def test_every_setting_field_carries_unit_range_and_description(cls):
    for f in dataclasses.fields(cls):
        if settings.is_nested(f):
            continue
        meta = settings.spec(f)              # KeyError names a field declared without setting()
        assert meta["description"].strip(), f.name
        default = settings.field_default(f)
        if isinstance(default, (int, float)) and not isinstance(default, bool) or default is None:
            assert meta["unit"], f"{cls.__name__}.{f.name}: a number needs a unit"
            assert meta["minimum"] is not None or meta["maximum"] is not None, \
                f"{cls.__name__}.{f.name}: a number needs a range"
        settings.check_value(f.name, default, meta)   # the default is in its own range


def test_shipped_yaml_names_every_setting_with_a_value_of_its_type_and_range():
    shipped = shipped_parameters()
    for name, f in ros_settings():
        assert name in shipped, f"config/monitor.yaml lacks {name}"
        value = shipped[name]
        meta = settings.spec(f)
        if meta.get("optional") and value <= 0:
            continue                                   # ROS spelling of None (eq. 17)
        default = settings.field_default(f)
        if isinstance(default, float):
            assert isinstance(value, (int, float)) and not isinstance(value, bool), name
        elif default is not None:
            assert type(value) is type(default), f"{name}: {value!r} is not a {type(default).__name__}"
        settings.check_value(name, value, meta)
    # and what the YAML says builds valid dataclasses (the shipped riser is extensible)
    values = {n: shipped[n] for n, _ in ros_settings()}
    riser = {n.removeprefix("riser."): v for n, v in values.items() if n.startswith("riser.")}
    riser["compensator_stiffness_n_m"] = riser["compensator_stiffness_n_m"] or None
    assert RiserParams(**riser).tension_model == "extensible"


def test_settings_are_validated_by_one_helper_naming_the_field():
    with pytest.raises(ValueError, match="length_m must be > 0"):
        RiserParams(length_m=0.0)
    with pytest.raises(ValueError, match="tension_model must be one of"):
        RiserParams(tension_model="elastic")
    with pytest.raises(ValueError, match="rise_updates must be an integer"):
        AlarmPolicy(rise_updates=1.5)
    with pytest.raises(ValueError, match="segments must be <= 4000"):
        MonitorConfig(segments=10_000)
    with pytest.raises(ValueError, match="min_quality must be <= 1"):
        HeaveEstimatorConfig(min_quality=2.0)


def test_an_estimator_window_too_short_for_the_lowest_frequency_of_interest_is_refused():
    """issue 17: ``estimator.window_s:=5`` was accepted and the monitor stayed STALE forever."""
    with pytest.raises(ValueError, match="window_s = 5 s is too short.*0.1 rad/s.*125.7 s"):
        MonitorConfig(estimator=HeaveEstimatorConfig(window_s=5.0))
    MonitorConfig(estimator=HeaveEstimatorConfig(window_s=5.0), lowest_frequency_rad_s=2.6)


def test_the_effective_configuration_round_trips_through_its_record():
    params = RiserParams(a1=27000.0, tension_model="extensible")
    config = MonitorConfig(segments=200, heave_point="harmonic", scheme="verlet",
                           estimator=HeaveEstimatorConfig(window_s=300.0),
                           alarm=AlarmPolicy(fall_updates=3))
    record = effective_configuration(params, config, maps={"floquet": {"name": "x.nc"}})
    import json
    back = configuration_from_record(json.loads(json.dumps(record)))
    assert back == (params, config)
    assert record["monitor"]["scheme"] == "verlet"     # an offline replay runs what ran live
    from riser_monitor.monitor.chain import SimulatorStage
    assert SimulatorStage(params, dataclasses.replace(back[1], fatigue=dataclasses.replace(
        back[1].fatigue, enabled=False))).sim.scheme == "verlet"
    with pytest.raises(ValueError, match="scheme"):
        MonitorConfig(scheme="graded")                   # the fatigue stage needs a uniform grid
    record["monitor"]["segmnts"] = 3
    with pytest.raises(ValueError, match="segmnts: no such setting"):
        configuration_from_record(record)


# ---- ROS: descriptors generated from the fields; refusals at start-up --------------------------
def test_nodes_declare_typed_ranged_described_parameters_from_the_fields(ros, tmp_path):
    from rcl_interfaces.msg import ParameterType
    from rclpy.parameter import Parameter

    from riser_monitor.nodes._common import check_overrides, shipped_parameter_names
    from riser_monitor.nodes.monitor import build_suite
    # every node gets every name of the shipped file (its /** section) and no name is unknown
    shipped = [Parameter(k, value=v) for k, v in shipped_parameters().items()]
    names = ("monitor", "synthetic_heave", "heave_estimator", "stability", "simulator", "alarm")
    nodes = build_suite(synthetic=True, record=False, context=ros.context,
                        overrides={n: shipped for n in names})
    for n in nodes:
        ros.adopt(n)
    check_overrides(nodes)                               # all shipped names are declared
    assert shipped_parameter_names() == set(shipped_parameters())
    by = {n.get_name(): n for n in nodes}
    d = by["simulator"].describe_parameter("segments")
    assert d.type == ParameterType.PARAMETER_INTEGER
    # structural: read-only while the (managed) simulator is configured (docs/nodes.md)
    assert "segments" in by["simulator"].structural and "read-only while" in d.description
    assert not by["simulator"].set_parameters([Parameter("segments", value=200)])[0].successful
    assert d.integer_range[0].from_value == 8 and d.integer_range[0].to_value == 4000
    assert "[-]" in d.description and "section 4.1" in d.description
    d = by["stability"].describe_parameter("riser.length_m")
    assert "[m]" in d.description and "> 0" in d.additional_constraints
    d = by["stability"].describe_parameter("heave_point")
    assert d.type == ParameterType.PARAMETER_STRING and "harmonic" in d.additional_constraints
    # heave_point is declared by the stability node only (the one place the point is chosen)
    assert [n.get_name() for n in nodes if n.has_parameter("heave_point")] == ["stability"]
    # the simulator no longer subscribes the raw heave (it takes heave/screened)
    assert not by["simulator"].has_parameter("input_type")
    # the suite's effective configuration is the shipped one
    cfg = by["monitor"].configuration
    assert cfg["tension_model"] == "extensible" and cfg["monitor"]["state_period_s"] == 0.5
    assert cfg["maps"]["floquet"]["name"] == "floquet_a1_13500_extensible.nc"


def test_a_wrong_type_or_an_undeclared_name_is_refused_naming_it(ros):
    from rclpy.parameter import Parameter

    from riser_monitor.nodes._common import check_overrides
    from riser_monitor.nodes.heave_estimator import HeaveEstimatorNode
    with pytest.raises(ValueError, match="'estimator.max_spike_samples'.*INTEGER"):
        HeaveEstimatorNode(context=ros.context, parameter_overrides=[
            Parameter("estimator.max_spike_samples", value="three")])
    with pytest.raises(ValueError, match="'estimator.window_s' needs a real number"):
        HeaveEstimatorNode(context=ros.context, parameter_overrides=[
            Parameter("estimator.window_s", value="abc")])
    node = ros.adopt(HeaveEstimatorNode(context=ros.context, parameter_overrides=[
        Parameter("estimator.windw_s", value=300.0)]))
    with pytest.raises(ValueError, match="unknown parameter 'estimator.windw_s'"):
        check_overrides([node])


def _monitor(*ros_args, timeout_s=60.0):
    """The installed monitor with the shipped parameter file, as ./riser run starts it."""
    cmd = [str(ROOT / "riser"), "exec", "monitor", "--ros-args", "--params-file", str(SHIPPED),
           *ros_args]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout_s)


def test_the_installed_monitor_refuses_bad_parameters_at_start_up():
    """The rows of issue 17 through the real command line: rcl itself drops
    ``riser.length_m:=abc`` without a word (its type differs from the shipped file's 2000.0),
    and the misspelt name rode along unnoticed."""
    from rosutil import require_ros
    require_ros("rclpy", "riser_msgs")
    r = _monitor("-p", "riser.length_m:=abc", "-p", "synthetic:=false")
    assert r.returncode == 1, r.stderr[-2000:]
    assert "monitor refused to start" in r.stderr
    assert "'riser.length_m': -p riser.length_m:=abc was not applied" in r.stderr, r.stderr[-2000:]
    r = _monitor("-p", "riser.lenght_m:=2100.0", "-p", "estimator.window_s:=5.0")
    assert r.returncode == 1 and "monitor refused to start" in r.stderr, r.stderr[-2000:]
    assert "estimator.window_s = 5 s is too short for the lowest frequency" in r.stderr
