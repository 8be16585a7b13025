"""The suite as a ROS 2 engineer drives it (issue 14): parameters set live through the
SetParameters service, /diagnostics and riser/alarm from start-up, late joiners, lifecycle
transitions through the lifecycle services.  Real nodes on real DDS, in-process (``ros``)."""
from __future__ import annotations

import contextlib
import gc
import time

import numpy as np
import pytest

from rosutil import require_ros, statuses  # noqa: E402

require_ros("rclpy", "riser_msgs")

from rcl_interfaces.msg import ParameterType, ParameterValue  # noqa: E402
from rclpy.parameter import Parameter  # noqa: E402

from riser_monitor.physics.model.params import RiserParams  # noqa: E402
from riser_monitor.physics.model.regime import AlarmLevel, Regime  # noqa: E402


def P(name, value):
    return Parameter(name, value=value)


def call(ros, client, request, timeout_s=10.0):
    # discovery of a service can take seconds on a loaded machine (seen once in CI with 10 s):
    # wait up to 30 s for it, spinning meanwhile, before calling it
    assert ros.spin_until(client.service_is_ready, max(timeout_s, 30.0)), client.srv_name
    future = client.call_async(request)
    assert ros.spin_until(future.done, timeout_s), f"no answer from {client.srv_name}"
    return future.result()


def set_params(ros, probe, node_name, **values):
    """The SetParameters service of ``node_name`` (what ``ros2 param set`` calls), one request;
    values given as Python int/float/str keep their ROS type (an int stays INTEGER)."""
    from rcl_interfaces.msg import Parameter as ParameterMsg
    from rcl_interfaces.srv import SetParameters
    client = probe.create_client(SetParameters, f"/{node_name}/set_parameters")
    req = SetParameters.Request()
    for name, v in values.items():
        name = name.replace("__", ".")
        if isinstance(v, bool):
            pv = ParameterValue(type=ParameterType.PARAMETER_BOOL, bool_value=v)
        elif isinstance(v, int):
            pv = ParameterValue(type=ParameterType.PARAMETER_INTEGER, integer_value=v)
        elif isinstance(v, float):
            pv = ParameterValue(type=ParameterType.PARAMETER_DOUBLE, double_value=v)
        else:
            pv = ParameterValue(type=ParameterType.PARAMETER_STRING, string_value=v)
        req.parameters.append(ParameterMsg(name=name, value=pv))
    return call(ros, client, req).results


@pytest.fixture
def alarm(ros):
    from riser_monitor.nodes.alarm import AlarmNode
    return ros.adopt(AlarmNode(context=ros.context))


# ---- live-tunable policy ------------------------------------------------------------------
def test_alarm_thresholds_change_live_through_the_set_parameters_service(ros, alarm):
    probe = ros.create_node("param_probe")
    (r,) = set_params(ros, probe, "alarm", alarm__warn_utilization=0.3)
    assert r.successful, r.reason
    assert alarm.logic.policy.warn_utilization == 0.3
    assert alarm.monitor_config.alarm.warn_utilization == 0.3
    # an integer for a real parameter is that real, typed DOUBLE and range-checked
    (r,) = set_params(ros, probe, "alarm", alarm__stale_after_s=2)
    assert r.successful, r.reason
    assert alarm.get_parameter("alarm.stale_after_s").type_ == Parameter.Type.DOUBLE
    assert alarm.logic.policy.stale_after_s == 2.0
    (r,) = set_params(ros, probe, "alarm", alarm__fall_updates=7)
    assert r.successful and alarm.logic.policy.fall_updates == 7
    # the period of /diagnostics and of the staleness check
    (r,) = set_params(ros, probe, "alarm", diagnostics_period_s=0.3)
    assert r.successful, r.reason
    assert alarm.diagnostics.timer.timer_period_ns == alarm.staleness.timer_period_ns == 300_000_000


@pytest.mark.parametrize("values, needle", [
    ({"alarm__warn_utilization": 0.6}, "warn_utilization <= alarm_utilization"),   # > alarm 0.5
    ({"alarm__alarm_probability": 0.001}, "warn_probability <= alarm_probability"),
    ({"alarm__stale_after_s": 0}, "alarm.stale_after_s must be > 0"),            # integer 0
    ({"alarm__min_quality": 1.5}, "alarm.min_quality"),
    ({"alarm__stale_after_s": "soon"}, "type"),
    ({"alarm__rise_updates": 1.5}, "type"),
    ({"riser__a1": 6750.0}, "read-only"),
    ({"frame_id": "elsewhere"}, "read-only"),
    ({"diagnostics_period_s": 0}, "diagnostics_period_s"),
])
def test_invalid_or_structural_changes_are_refused_with_a_reason(ros, alarm, values, needle):
    probe = ros.create_node("param_probe")
    before = alarm.logic.policy
    results = set_params(ros, probe, "alarm", **values)
    assert not any(r.successful for r in results)
    assert needle in " ".join(r.reason for r in results)
    assert alarm.logic.policy is before
    name = next(iter(values)).replace("__", ".")
    assert alarm.get_parameter(name).value != values[next(iter(values))]


def test_both_thresholds_in_one_request_are_checked_together(ros, alarm):
    probe = ros.create_node("param_probe")
    from rcl_interfaces.msg import Parameter as ParameterMsg
    from rcl_interfaces.srv import SetParametersAtomically
    client = probe.create_client(SetParametersAtomically, "/alarm/set_parameters_atomically")
    req = SetParametersAtomically.Request(parameters=[
        ParameterMsg(name="alarm.alarm_utilization",
                     value=ParameterValue(type=ParameterType.PARAMETER_DOUBLE, double_value=0.8)),
        ParameterMsg(name="alarm.warn_utilization",
                     value=ParameterValue(type=ParameterType.PARAMETER_DOUBLE, double_value=0.6))])
    r = call(ros, client, req).result
    assert r.successful, r.reason       # 0.6 <= 0.8 < 1 holds for the pair, not for 0.6 alone
    assert (alarm.logic.policy.warn_utilization, alarm.logic.policy.alarm_utilization) == (0.6, 0.8)


def test_diagnostics_and_status_periods_are_tunable(ros):
    from riser_monitor.nodes.monitor import MonitorNode
    monitor = ros.adopt(MonitorNode(context=ros.context))
    probe = ros.create_node("param_probe")
    (r,) = set_params(ros, probe, "monitor", status_period_s=2)
    assert r.successful and monitor.status_period_s == 2.0
    (r,) = set_params(ros, probe, "monitor", status_period_s=0.0)
    assert not r.successful and "status_period_s" in r.reason


def test_an_integer_start_up_value_cannot_skip_a_declared_range(ros):
    from riser_monitor.nodes.synthetic_heave import SyntheticHeaveNode
    with pytest.raises(ValueError, match="rate_hz"):
        SyntheticHeaveNode(context=ros.context, parameter_overrides=[P("rate_hz", 0)])
    node = ros.adopt(SyntheticHeaveNode(context=ros.context, parameter_overrides=[
        P("rate_hz", 5)]))
    assert node.get_parameter("rate_hz").type_ == Parameter.Type.DOUBLE


# ---- diagnostics and the alarm from start-up ----------------------------------------------
def test_a_monitor_without_heave_is_stale_on_diagnostics_and_the_alarm_within_a_period(ros, maps):
    from diagnostic_msgs.msg import DiagnosticArray
    from riser_msgs.msg import RegimeAlarm
    from riser_monitor.nodes._common import latched_qos
    from riser_monitor.nodes.monitor import build_suite
    probe = ros.create_node("diag_probe")
    diags = ros.collect(probe, DiagnosticArray, "/diagnostics")
    overrides = {name: [P("diagnostics_period_s", 0.5)] for name in
                 ("heave_estimator", "stability", "simulator", "alarm")}
    overrides["stability"].append(P("floquet_map_path", maps["table1"]))
    overrides["simulator"].append(P("segments", 100))
    for n in build_suite(synthetic=False, record=False, context=ros.context,
                         overrides=overrides):
        ros.adopt(n)
    t0 = time.monotonic()                    # the suite is up
    alarms = ros.collect(probe, RegimeAlarm, "riser/alarm", latched_qos())
    tasks = {"input", "maps", "simulator", "alarm"}

    def stale_seen():
        return all(any(s.level == b"\x03" for s in statuses(diags, t)) for t in
                   ("input", "alarm", "simulator"))
    assert ros.spin_until(lambda: stale_seen() and alarms, timeout_s=10.0)
    # one diagnostics period after start-up, plus DDS discovery (< 2 s on loopback)
    assert time.monotonic() - t0 < 0.5 + 3.0
    assert alarms[0].level == AlarmLevel.STALE and alarms[0].reason == "no heave estimate yet"
    assert np.isnan(alarms[0].amplitude_m) and np.isnan(alarms[0].max_bending_stress_pa)
    assert ros.spin_until(lambda: {s.name for t in tasks for s in statuses(diags, t)} == {
        "heave_estimator: input", "stability: maps", "simulator: simulator", "alarm: alarm"},
        timeout_s=5.0)
    assert {s.hardware_id for t in tasks for s in statuses(diags, t)} == {"riser"}
    # the map loaded (OK; WARN: no equilibrium map serves this riser)
    assert statuses(diags, "maps")[-1].level in (b"\x00", b"\x01")
    assert "no heave received on /platform/heave yet" in statuses(diags, "input")[-1].message


def test_a_late_subscriber_gets_the_current_alarm_at_once(ros):
    from riser_msgs.msg import RegimeAlarm
    from riser_monitor.nodes._common import latched_qos
    from riser_monitor.nodes.alarm import AlarmNode
    # no timer-driven republication within the test: only the start-up alarm exists
    ros.adopt(AlarmNode(context=ros.context, parameter_overrides=[
        P("diagnostics_period_s", 600.0)]))
    ros.spin_for(1.0)
    late = ros.collect(ros.create_node("late_display"), RegimeAlarm, "riser/alarm", latched_qos())
    t0 = time.monotonic()
    assert ros.spin_until(lambda: late, timeout_s=5.0)
    assert time.monotonic() - t0 < 5.0 and len(late) == 1
    assert late[0].level == AlarmLevel.STALE


def test_the_recorder_keeps_the_latched_qos_of_the_alarm(ros, tmp_path):
    from riser_monitor.bag.reader import BagReader
    from riser_monitor.nodes.alarm import AlarmNode
    from riser_monitor.nodes.record import RecorderNode
    from rclpy.qos import DurabilityPolicy
    from riser_monitor.nodes.replay import publisher_qos_record, replay_qos
    ros.adopt(AlarmNode(context=ros.context, parameter_overrides=[
        P("diagnostics_period_s", 0.2)]))
    out = tmp_path / "latched.mcap"
    rec = ros.adopt(RecorderNode(context=ros.context, parameter_overrides=[
        P("output", str(out)), P("topics", ["riser/alarm"])]))
    assert ros.spin_until(lambda: rec.written >= 2, 10.0)
    rec.close()
    offers = BagReader(out).topics["/riser/alarm"].offered_qos
    assert [(o.durability, o.reliability) for o in offers] == [("transient_local", "reliable")]
    # the replayer offers it again: transient local, depth 1 (discovery carries no depth)
    qos = replay_qos(publisher_qos_record(tuple(offers)))
    assert (qos.durability, qos.depth) == (DurabilityPolicy.TRANSIENT_LOCAL, 1)


PARAMS = RiserParams()
OTHER = RiserParams(a1=6750.0)          # another riser: another fingerprint, another map


@pytest.fixture(scope="module")
def maps(tmp_path_factory):
    """Small Floquet maps of two risers (computed here, ~1 s each)."""
    from riser_monitor.physics.linear.floquet import stability_map
    out = {}
    for key, params in (("table1", PARAMS), ("other", OTHER)):
        grid = stability_map(params, np.linspace(0.2, 2.2, 11), np.linspace(0.0, 5.0, 11),
                             progress=False)
        out[key] = str(grid.save(tmp_path_factory.mktemp("maps") / f"floquet_{key}.nc"))
    return out


class Lifecycle:
    """The lifecycle services of one node, as ``ros2 lifecycle set/get`` call them."""

    def __init__(self, ros, probe, node_name):
        from lifecycle_msgs.srv import ChangeState, GetState
        self.ros = ros
        self.change = probe.create_client(ChangeState, f"/{node_name}/change_state")
        self.get = probe.create_client(GetState, f"/{node_name}/get_state")

    def state(self) -> str:
        from lifecycle_msgs.srv import GetState
        return call(self.ros, self.get, GetState.Request()).current_state.label

    def set(self, transition: str) -> bool:
        from lifecycle_msgs.msg import Transition
        from lifecycle_msgs.srv import ChangeState
        tid = getattr(Transition, f"TRANSITION_{transition.upper()}")
        return call(self.ros, self.change,
                    ChangeState.Request(transition=Transition(id=tid))).success


def valid_estimate_msg(stamp_s, a_m=0.5, omega=1.0):
    from riser_monitor.conversions import heave_estimate_to_msg
    from riser_monitor.monitor.records import HeaveEstimate
    est = HeaveEstimate(stamp_s=stamp_s, amplitude_m=a_m, frequency_rad_s=omega,
                        period_s=2 * np.pi / omega, mean_m=0.0, phase_rad=0.0,
                        significant_amplitude_m=a_m, peak_frequency_rad_s=omega, window_s=40.0,
                        sample_count=200, rejected_count=0, rejected_total=0, sample_rate_hz=5.0,
                        gap_s=0.2, coverage=1.0, harmonic_fraction=1.0, quality=1.0, valid=True)
    return heave_estimate_to_msg(est, "platform")


def test_configure_with_a_map_of_another_riser_fails_with_a_reason_and_stays_unconfigured(
        ros, maps):
    from diagnostic_msgs.msg import DiagnosticArray
    from riser_monitor.nodes.stability import StabilityNode
    node = ros.adopt(StabilityNode(context=ros.context, autostart=False, parameter_overrides=[
        P("floquet_map_path", maps["table1"]), P("riser.a1", OTHER.a1),
        P("diagnostics_period_s", 0.2)]))
    probe = ros.create_node("lifecycle_probe")
    diags = ros.collect(probe, DiagnosticArray, "/diagnostics")
    lc = Lifecycle(ros, probe, "stability")
    assert lc.state() == "unconfigured"
    assert lc.set("configure") is False
    assert lc.state() == "unconfigured"
    assert "another riser" in node.refusal and "a1" in node.refusal
    assert ros.spin_until(lambda: any(s.level == b"\x02" and "another riser" in s.message
                                      for s in statuses(diags, "maps")), timeout_s=5.0)
    # the riser may still be corrected while unconfigured, and then it configures
    (r,) = set_params(ros, probe, "stability", riser__a1=PARAMS.a1)
    assert r.successful, r.reason
    assert lc.set("configure") and lc.state() == "inactive"


def test_cleanup_and_configure_with_another_riser_without_restarting(ros, maps):
    from riser_msgs.msg import HeaveEstimate, StabilityAssessment
    from riser_monitor.nodes._common import latched_qos
    from riser_monitor.nodes.stability import StabilityNode
    node = ros.adopt(StabilityNode(context=ros.context, autostart=False, parameter_overrides=[
        P("floquet_map_path", maps["table1"]), P("use_equilibrium_map", False)]))
    probe = ros.create_node("lifecycle_probe")
    est_pub = probe.create_publisher(HeaveEstimate, "heave/estimate", 10)
    got = ros.collect(probe, StabilityAssessment, "riser/stability", latched_qos())
    lc = Lifecycle(ros, probe, "stability")
    # unconfigured from the start (autostart false): the structural parameters are there to set
    assert lc.state() == "unconfigured"
    (r,) = set_params(ros, probe, "stability", riser__a1=OTHER.a1)
    assert r.successful, r.reason
    (r,) = set_params(ros, probe, "stability", riser__a1=RiserParams().a1)
    assert r.successful, r.reason
    assert lc.set("configure") and lc.set("activate") and lc.state() == "active"
    assert ros.wait_for_subscribers(est_pub, 1, timeout_s=10.0)
    est_pub.publish(valid_estimate_msg(10.0))
    assert ros.spin_until(lambda: len(got) == 1, timeout_s=5.0)
    mu_table1 = got[0].max_multiplier
    # while configured the riser is read-only
    (r,) = set_params(ros, probe, "stability", riser__a1=OTHER.a1)
    assert not r.successful and "read-only while stability is configured" in r.reason
    # deactivate pauses: an estimate is not assessed
    assert lc.set("deactivate") and lc.state() == "inactive"
    est_pub.publish(valid_estimate_msg(11.0))
    ros.spin_for(0.5)
    assert len(got) == 1
    # cleanup, another riser and its map, configure, activate: same process, same node
    assert lc.set("cleanup") and lc.state() == "unconfigured"
    results = set_params(ros, probe, "stability", riser__a1=OTHER.a1,
                         floquet_map_path=maps["other"])
    assert all(r.successful for r in results), [r.reason for r in results]
    assert lc.set("configure") and lc.set("activate") and lc.state() == "active"
    assert node.params.a1 == OTHER.a1
    assert node.stage.floquet_map.fingerprint == OTHER.fingerprint()
    est_pub.publish(valid_estimate_msg(12.0))
    assert ros.spin_until(lambda: len(got) == 2, timeout_s=5.0)
    # half the damping coefficient A1: another multiplier at the same heave point
    assert got[1].max_multiplier != pytest.approx(mu_table1, rel=1e-6)


def test_the_executables_and_the_monitor_start_active(ros, maps):
    from riser_monitor.nodes.monitor import build_suite
    nodes = build_suite(synthetic=False, record=False, context=ros.context, overrides={
        "stability": [P("floquet_map_path", maps["table1"])]})
    for n in nodes:
        ros.adopt(n)
    managed = [n for n in nodes if hasattr(n, "trigger_configure")]
    assert {n.get_name() for n in managed} == {"heave_estimator", "stability", "simulator",
                                               "alarm"}
    probe = ros.create_node("lifecycle_probe")
    assert all(Lifecycle(ros, probe, n.get_name()).state() == "active" for n in managed)


@contextlib.contextmanager
def garbage_collection_held_off():
    """No cyclic garbage collection inside (what frees a node nobody destroyed, at a random time)."""
    was_enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was_enabled:
            gc.enable()


def node_names(node) -> list:
    return sorted(n for n, _ in node.get_node_names_and_namespaces())


def test_a_destroyed_managed_node_leaves_the_graph_at_once_not_at_the_next_garbage_collection(
        ros, maps):
    """rclpy's LifecycleNode leaves its state machine (which owns <node>/change_state ...) to the
    garbage collector.  Left so, a destroyed monitor node stayed in the graph, answered discovery
    and was torn down by a later collection in the middle of another test (the service then
    looked unavailable for 30 s: a CI failure).  With collection held off, it must still go."""
    from riser_monitor.nodes.alarm import AlarmNode
    from riser_monitor.nodes.stability import StabilityNode
    observer = ros.create_node("graph_observer")
    nodes = [StabilityNode(context=ros.context, parameter_overrides=[
                 P("floquet_map_path", maps["table1"]), P("use_equilibrium_map", False)]),
             AlarmNode(context=ros.context)]
    for node in nodes:
        ros.executor.add_node(node)
    assert ros.spin_until(lambda: {"stability", "alarm"} <= set(node_names(observer)), 10.0)
    ros.spin_for(0.3)                    # the lifecycle services have been waited on
    with garbage_collection_held_off():
        for node in nodes:
            ros.executor.remove_node(node)
            node.destroy_node()
        gone = ros.spin_until(lambda: not {"stability", "alarm"} & set(node_names(observer)), 10.0)
        assert gone, node_names(observer)


@pytest.mark.parametrize("which", ["stability, map of another riser", "replay, no bag"])
def test_a_node_refused_at_construction_leaves_no_trace_in_the_graph(ros, maps, which):
    """A constructor that raises (autostart refused, a bad parameter) destroys the node it made:
    nobody else could (the caller never gets the object), and left to the garbage collector the
    node stayed in the graph with its services (the same failure as above)."""
    from riser_monitor.nodes.replay import ReplayNode
    from riser_monitor.nodes.stability import StabilityNode
    observer = ros.create_node("graph_observer")
    name, build = {
        "stability, map of another riser": ("stability", lambda: StabilityNode(
            context=ros.context, parameter_overrides=[P("floquet_map_path", maps["table1"]),
                                                      P("riser.a1", OTHER.a1)])),
        "replay, no bag": ("replay", lambda: ReplayNode(context=ros.context)),
    }[which]
    with garbage_collection_held_off():
        # the exception is kept (as a caller that reports it keeps it): its traceback holds
        # the half-built node, which must be gone all the same
        with pytest.raises(ValueError) as refused:        # MapMismatchError is a ValueError
            build()
        ros.spin_for(0.5)
        gone = ros.spin_until(lambda: name not in node_names(observer), 10.0)
        assert gone, (node_names(observer), str(refused.value))


def test_shutting_down_an_active_alarm_leaves_a_stale_verdict_latched_not_the_last_ok(ros):
    from riser_msgs.msg import RegimeAlarm

    from riser_monitor.nodes._common import latched_qos
    from riser_monitor.nodes.alarm import AlarmNode
    node = ros.adopt(AlarmNode(context=ros.context, node_name="alarm_sd",
                               parameter_overrides=[P("diagnostics_period_s", 600.0)]))
    probe = ros.create_node("probe_sd")
    lc = Lifecycle(ros, probe, "alarm_sd")
    display = ros.collect(ros.create_node("display_sd"), RegimeAlarm, "riser/alarm", latched_qos())
    assert lc.state() == "active" and ros.spin_until(lambda: display, timeout_s=5.0)
    n_before = len(display)
    assert lc.set("active_shutdown") and lc.state() == "finalized"
    assert node.finalized and node._health().message == "finalized (shut down)"
    # a display (the monitor node) keeps the last message it received: a STALE, not the old verdict
    assert ros.spin_until(lambda: len(display) > n_before, timeout_s=5.0)
    assert display[-1].level == AlarmLevel.STALE and "no verdict" in display[-1].reason


def test_the_live_alarm_turns_stale_when_the_stability_node_falls_silent(ros):
    """Valid estimates keep arriving, no assessment follows them: STALE within a few periods
    (before, the last OK was repeated as long as the heave was fresh)."""
    from riser_msgs.msg import HeaveEstimate as HeaveEstimateMsg
    from riser_msgs.msg import RegimeAlarm

    from riser_monitor.conversions import stability_to_msg
    from riser_monitor.monitor.records import StabilityResult
    from riser_monitor.nodes._common import latched_qos, reliable_qos
    from riser_monitor.nodes.alarm import AlarmNode
    ros.adopt(AlarmNode(context=ros.context, node_name="alarm_silent", parameter_overrides=[
        P("diagnostics_period_s", 0.2), P("alarm.stale_after_s", 2.0)]))
    src = ros.create_node("silent_src")
    est_pub = src.create_publisher(HeaveEstimateMsg, "heave/estimate", reliable_qos())
    from riser_msgs.msg import StabilityAssessment
    st_pub = src.create_publisher(StabilityAssessment, "riser/stability", reliable_qos())
    got = ros.collect(ros.create_node("silent_watch"), RegimeAlarm, "riser/alarm", latched_qos())
    assert ros.spin_until(lambda: est_pub.get_subscription_count() >= 1
                          and st_pub.get_subscription_count() >= 1, 10.0)

    def assessment(t):
        return stability_to_msg(StabilityResult(
            stamp_s=t, amplitude_m=0.5, frequency_rad_s=1.0, max_multiplier=0.8,
            growth_rate_per_s=-0.03, stable=True, amplitude_margin_m=1.0, critical_set_down_m=3.2,
            static_margin_m=2.7, regime=Regime.STABLE))

    t = 100.0
    for _ in range(6):                        # estimates answered: the verdict becomes OK
        est_pub.publish(valid_estimate_msg(t))
        ros.spin_for(0.05)
        st_pub.publish(assessment(t))
        ros.spin_for(0.3)
        t += 1.0
    assert ros.spin_until(lambda: got and got[-1].level == AlarmLevel.OK, 5.0), [m.reason for m in got]
    for _ in range(8):                        # the stability node has stopped answering
        est_pub.publish(valid_estimate_msg(t))
        ros.spin_for(0.3)
        t += 1.0
    assert ros.spin_until(lambda: got[-1].level == AlarmLevel.STALE, 5.0), got[-1].reason
    assert "the stability stage is silent" in got[-1].reason


def test_a_stop_signal_during_start_up_is_a_stop_not_a_refusal():
    """SIGTERM while the nodes are still being built invalidates the context; their failure is
    then a clean exit 0, not "refused to start" with 1 (a real bad parameter still gives 1)."""
    import os
    import subprocess
    import sys
    code = ("import sys, rclpy\n"
            "from riser_monitor.nodes._common import run_nodes\n"
            "def stopped():\n"
            "    rclpy.shutdown()          # what the SIGTERM handler does\n"
            "    raise RuntimeError('Failed to create publisher: context is invalid')\n"
            "def refused():\n"
            "    raise ValueError('bad parameter')\n"
            "sys.exit(10 * run_nodes(stopped, ['x']) + run_nodes(refused, ['x']))\n")
    env = dict(os.environ, ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env,
                       timeout=60)
    assert p.returncode == 1, p.stderr            # 10 * 0 + 1
    assert "refused" in p.stderr and "context is invalid" not in p.stderr
