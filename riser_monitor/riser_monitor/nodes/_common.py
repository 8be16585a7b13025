"""Shared pieces of the riser_monitor nodes: parameter declaration, QoS, heave input, main().

Chain settings are not written here: each is one field of ``RiserParams`` (``riser.<field>``),
``MonitorConfig``, ``HeaveEstimatorConfig`` (``estimator.<field>``) or ``AlarmPolicy``
(``alarm.<field>``) declared with ``riser_monitor.settings.setting`` (unit, range, description,
owner node), and :func:`declare_fields` generates the typed, read-only ``ParameterDescriptor``
from it and freezes the values back into the dataclass (validated there).
``riser.compensator_stiffness_n_m <= 0`` means eq. (17), k = L W_a / a_c.  A value of the wrong
type, or a name no node of the process declares (:func:`check_overrides`), is refused at start-up
with a message naming it.
"""
from __future__ import annotations

import contextlib
import dataclasses
import functools
import math
import sys
import time
from pathlib import Path

from rcl_interfaces.msg import (FloatingPointRange, IntegerRange, ParameterDescriptor,
                                ParameterType)
from rcl_interfaces.msg import SetParametersResult
from rclpy.exceptions import InvalidParameterTypeException, InvalidParameterValueException
from rclpy.parameter import Parameter
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from .. import settings
from ..monitor.alarm_logic import AlarmPolicy
from ..monitor.config import MonitorConfig
from ..monitor.heave import HeaveEstimatorConfig
from ..physics.model.params import RiserParams

#: Topic names (relative: ``-r __ns:=/riser_a`` relocates the suite; /diagnostics is absolute)
HEAVE_TOPIC = "platform/heave"
SCREENED_TOPIC = "heave/screened"      # the estimator's accepted samples (drive the simulator)
ESTIMATE_TOPIC = "heave/estimate"
SEA_STATE_TOPIC = "heave/sea_state"
STABILITY_TOPIC = "riser/stability"
STATE_TOPIC = "riser/state"
ALARM_TOPIC = "riser/alarm"
FATIGUE_TOPIC = "riser/fatigue"
MARKER_TOPIC = "riser/markers"
DIAGNOSTICS_TOPIC = "/diagnostics"

INPUT_TYPES = ("pointstamped", "float64")


def destroy_node_entities(node) -> None:
    """Destroy what rclpy made for ``node`` (its rcl node, topics, services, timers; for a
    lifecycle node also the state machine that owns <node>/change_state, get_state, ...), even
    for a node whose constructor did not finish.  rclpy's LifecycleNode (jazzy) leaves that state
    machine to the garbage collector, and a node whose constructor raised is destroyed by nobody:
    left so, the node stays in the graph, answers discovery, and a later collection tears its
    services down at any moment (in the test suite: in the middle of another test)."""
    from rclpy.node import Node
    with contextlib.suppress(Exception):
        Node.destroy_node(node)
    destroy_lifecycle_state_machine(node)


def destroy_lifecycle_state_machine(node) -> None:
    """End the rcl_lifecycle state machine of a lifecycle node (none: nothing to do)."""
    machine = getattr(node, "_state_machine", None)
    if machine is not None:
        with contextlib.suppress(Exception):
            machine.destroy_when_not_in_use()


def destroyed_on_failure(init):
    """For a node class's ``__init__``: if it raises, the node is destroyed
    (``destroy_node_entities``) before the exception goes on, so that a refused node leaves
    the graph at once."""
    @functools.wraps(init)
    def wrapped(self, *args, **kwargs):
        try:
            init(self, *args, **kwargs)
        except BaseException:
            destroy_node_entities(self)
            raise
    return wrapped


def reliable_qos(depth: int = 10) -> QoSProfile:
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=depth,
                      reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE)


def latched_qos() -> QoSProfile:
    """The current verdict (riser/alarm, riser/stability): reliable, transient local, depth 1,
    so a subscriber that joins late (a display, rqt) gets the latest message at once."""
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1,
                      reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL)


def sensor_qos(depth: int = 50) -> QoSProfile:
    """rclpy's qos_profile_sensor_data (best effort, volatile) with a deeper history, so a burst
    of samples between two executor turns is not overwritten."""
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=depth,
                      reliability=ReliabilityPolicy.BEST_EFFORT,
                      durability=DurabilityPolicy.VOLATILE)


def _descriptor(description: str, *, read_only: bool, ptype=None, float_range=None,
                int_range=None, choices=None, constraints: str = "") -> ParameterDescriptor:
    d = ParameterDescriptor(description=description, read_only=read_only)
    if ptype is not None:
        d.type = ptype
    if float_range is not None:
        d.floating_point_range = [FloatingPointRange(from_value=float(float_range[0]),
                                                     to_value=float(float_range[1]), step=0.0)]
    if int_range is not None:
        d.integer_range = [IntegerRange(from_value=int(int_range[0]), to_value=int(int_range[1]),
                                        step=1)]
    if choices:
        constraints = "one of: " + ", ".join(choices)
    d.additional_constraints = constraints
    return d


def _declare(node, name: str, default, d: ParameterDescriptor):
    """declare_parameter with a clear, named refusal of a value of the wrong type; a name
    already declared (a lifecycle node configured again) keeps its current value."""
    if node.has_parameter(name):
        return node.get_parameter(name).value
    if d.read_only and getattr(node, "structural_until_cleanup", False):
        # a managed node: structural, set while unconfigured (nodes/_lifecycle.py)
        d.read_only = False
        d.description += " (structural: read-only while the node is configured)"
        node.structural.add(name)
    try:
        return node.declare_parameter(name, default, d).value
    except InvalidParameterTypeException as exc:
        raise ValueError(f"parameter {name!r} needs {_TYPE_WORD.get(d.type, 'another type')}: "
                         f"{exc}") from None
    except InvalidParameterValueException as exc:
        raise ValueError(f"parameter {name!r}: {exc}") from None


_TYPE_WORD = {ParameterType.PARAMETER_DOUBLE: "a real number",
              ParameterType.PARAMETER_INTEGER: "an integer",
              ParameterType.PARAMETER_BOOL: "true or false",
              ParameterType.PARAMETER_STRING: "a string"}


def _as_double(node, name: str) -> None:
    """An integer override of a real-number parameter (YAML ``13500``, ``-p rate_hz:=0``) becomes
    that real before the parameter is declared, so the parameter is a DOUBLE, typed and
    range-checked by rclpy like any other (no ``dynamic_typing``: nothing skips the range)."""
    # rclpy (Jazzy) has no public accessor for the overrides a node received
    given = getattr(node, "_parameter_overrides", {}).get(name)
    if given is not None and given.type_ == Parameter.Type.INTEGER:
        node._parameter_overrides[name] = Parameter(name, Parameter.Type.DOUBLE, float(given.value))


def integers_as_reals(node, params: list) -> list:
    """``add_pre_set_parameters_callback`` of every node: an INTEGER set on a DOUBLE parameter
    (``ros2 param set /alarm alarm.warn_utilization 1``) is that real, then range-checked."""
    out = []
    for p in params:
        if (p.type_ == Parameter.Type.INTEGER and node.has_parameter(p.name)
                and node.describe_parameter(p.name).type == ParameterType.PARAMETER_DOUBLE):
            p = Parameter(p.name, Parameter.Type.DOUBLE, float(p.value))
        out.append(p)
    return out


def declare(node, name: str, default, description: str, *, read_only: bool = False,
            float_range: tuple | None = None, int_range: tuple | None = None,
            choices: tuple | None = None):
    """Declare one node-local parameter (not a chain setting) with a typed descriptor.

    A real-number parameter given an integer takes it as that real (:func:`_as_double`);
    every type is enforced by rclpy and a wrong one refused by name.  Declaring a name the node
    already has returns its current value (a lifecycle node configured again).
    """
    if isinstance(default, float):
        _as_double(node, name)
        d = _descriptor(description, read_only=read_only, ptype=ParameterType.PARAMETER_DOUBLE,
                        float_range=float_range)
    else:
        ptype = (ParameterType.PARAMETER_BOOL if isinstance(default, bool) else
                 ParameterType.PARAMETER_INTEGER if isinstance(default, int) else
                 ParameterType.PARAMETER_STRING if isinstance(default, str) else None)
        d = _descriptor(description, read_only=read_only, ptype=ptype, int_range=int_range,
                        choices=choices)
    value = _declare(node, name, default, d)
    if choices and value not in choices:
        raise ValueError(f"parameter {name!r} must be one of {choices}, got {value!r}")
    return value


def declare_setting(node, name: str, f, *, read_only: bool | None = None):
    """Declare the ROS parameter generated from one ``settings.setting`` field; its value.
    Read-only unless the setting is ``tunable`` (or ``read_only`` says otherwise)."""
    m = settings.spec(f)
    if read_only is None:
        read_only = not m.get("tunable")
    default = settings.field_default(f)
    if m.get("optional") and default is None:
        default = 0.0                                    # ROS has no None: <= 0 means None
    lo, hi = m.get("minimum"), m.get("maximum")
    both = lo is not None and hi is not None
    constraints = ("" if both else
                   f"{'>' if m.get('exclusive_minimum') else '>='} {lo:g}" if lo is not None else
                   f"<= {hi:g}" if hi is not None else "")
    text = settings.describe(f)
    if m.get("integer"):
        d = _descriptor(text, read_only=read_only, ptype=ParameterType.PARAMETER_INTEGER,
                        int_range=(lo, hi) if both else None, constraints=constraints)
        value = _declare(node, name, int(default), d)
    elif isinstance(default, bool):
        value = _declare(node, name, default, _descriptor(
            text, read_only=read_only, ptype=ParameterType.PARAMETER_BOOL))
    elif isinstance(default, str):
        value = _declare(node, name, default, _descriptor(
            text, read_only=read_only, ptype=ParameterType.PARAMETER_STRING,
            choices=m.get("choices")))
    else:
        _as_double(node, name)           # an integer is an exact real (YAML 13500)
        d = _descriptor(text, read_only=read_only, ptype=ParameterType.PARAMETER_DOUBLE,
                        float_range=(lo, hi) if both else None, constraints=constraints)
        value = _declare(node, name, float(default), d)
        if m.get("optional") and value <= 0.0:
            value = None
    try:
        settings.check_value(name, value, m)
    except ValueError as exc:
        raise ValueError(f"parameter {exc}") from None
    return value


def declare_fields(node, cls, prefix: str = "", *, node_name: str | None = None,
                   base=None) -> dict:
    """Declare the parameters generated from the settings dataclass ``cls`` (fields owned by
    ``node_name``, or all); returns ``{field: value}`` for the fields declared, nested
    dataclasses built.  Undeclared fields keep ``base``'s (default: cls()) values."""
    values = {}
    for f in dataclasses.fields(cls):
        if settings.is_nested(f):
            owner = f.metadata.get("node", "")
            sub_node = None if (node_name is None or owner == node_name) else node_name
            sub = declare_fields(node, f.default_factory, f"{prefix}{f.name}.",
                                 node_name=sub_node)
            if sub:
                try:
                    values[f.name] = f.default_factory(**sub)
                except ValueError as exc:
                    raise ValueError(f"{prefix}{f.name} parameter: {exc}") from None
            continue
        if not f.metadata.get("ros", True):
            continue
        if node_name is not None and f.metadata.get("node", "") != node_name:
            continue
        values[f.name] = declare_setting(node, prefix + f.name, f)
    return values


def tuning(node, handlers: dict, *, guard=None):
    """Make ``node``'s tunable parameters settable at run time (``ros2 param set``).

    ``handlers`` maps a parameter name, or a prefix ending in ``.``, to ``prepare(changes)``:
    it gets ``{name: value}`` of the parameters it owns in one request, raises ValueError (the
    refusal's reason) or returns ``commit()``, called only when every handler accepted.  The
    checks themselves live in the core (``settings.replace_checked``: ranges, then the
    dataclass' relations such as warn <= alarm).  Read-only (structural) parameters are refused
    by rclpy before this runs; an integer for a real is that real (:func:`integers_as_reals`).
    ``guard(params)``: a SetParametersResult refusing the request first, or None.
    """
    def owner(name):
        for key in handlers:
            if name == key or key.endswith(".") and name.startswith(key):
                return key
        return None

    def on_set(params):
        refused = guard(params) if guard is not None else None
        if refused is not None:
            node.get_logger().warning(f"parameter change refused: {refused.reason}")
            return refused
        groups = {}
        for p in params:
            key = owner(p.name)
            if key is not None:
                groups.setdefault(key, {})[p.name] = p.value
        try:
            commits = [handlers[key](changes) for key, changes in groups.items()]
        except ValueError as exc:
            node.get_logger().warning(f"parameter change refused: {exc}")
            return SetParametersResult(successful=False, reason=str(exc))
        for commit in commits:
            commit()
        return SetParametersResult(successful=True)

    node.add_pre_set_parameters_callback(lambda params: integers_as_reals(node, params))
    node.add_on_set_parameters_callback(on_set)
    return on_set


def period_handler(name: str, lo: float, hi: float, apply):
    """``tuning`` handler of one period parameter [s] in [lo, hi]: ``apply(period_s)``."""
    def prepare(changes):
        value = settings.coerce_value(name, changes[name], {"unit": "s", "minimum": lo,
                                                            "maximum": hi})
        return lambda: apply(value)
    return prepare


def declare_riser(node) -> RiserParams:
    """Declare ``riser.<field>`` (read-only) and freeze them into RiserParams (validated)."""
    values = declare_fields(node, RiserParams, "riser.")
    try:
        return RiserParams(**values)
    except ValueError as exc:
        raise ValueError(f"riser parameter: {exc}") from None


def declare_monitor_config(node, node_name: str) -> MonitorConfig:
    """The MonitorConfig fields ``node_name`` owns declared as parameters; the rest default."""
    values = declare_fields(node, MonitorConfig, node_name=node_name)
    try:
        return MonitorConfig(**values)
    except ValueError as exc:
        raise ValueError(f"parameter: {exc}") from None


def declare_estimator(node) -> HeaveEstimatorConfig:
    """``estimator.*`` (read-only), frozen into HeaveEstimatorConfig."""
    return declare_monitor_config(node, "heave_estimator").estimator


def declare_alarm_policy(node) -> AlarmPolicy:
    """``alarm.*`` (read-only), frozen into AlarmPolicy."""
    return declare_monitor_config(node, "alarm").alarm


def check_overrides(nodes, extra_known=()) -> None:
    """Refuse a parameter given to the process that no node of it declares (a misspelt name).

    The shipped config/monitor.yaml names every parameter of the suite; a node started alone
    ignores the names other suite nodes declare (``extra_known``), never an unknown one.
    """
    declared = set(extra_known)
    given = {}
    for n in nodes:
        declared.update(n.list_parameters([], 0).names)
        # rclpy (Jazzy) has no public accessor for the overrides a node received
        for name in getattr(n, "_parameter_overrides", {}):
            given.setdefault(name, n.get_name())
    unknown = sorted(name for name in given if name not in declared)
    if unknown:
        raise ValueError(f"unknown parameter{'s' if len(unknown) > 1 else ''} "
                         f"{', '.join(repr(u) for u in unknown)}: no node of this process "
                         "declares it (misspelt? see config/monitor.yaml)")


def command_line_parameters(argv) -> list[tuple[str, str]]:
    """The ``-p name:=value`` rules of ``argv``'s ``--ros-args`` sections, as (name, text)."""
    out, in_ros, it = [], False, iter(argv)
    for arg in it:
        if arg == "--ros-args":
            in_ros = True
        elif arg == "--":
            in_ros = False
        elif in_ros and arg in ("-p", "--param"):
            rule = next(it, "")
            if ":=" in rule:
                name, text = rule.split(":=", 1)
                out.append((name.split(":")[-1], text))
    return out


def _same(given, actual) -> bool:
    if isinstance(given, bool) or isinstance(actual, bool):
        return given is actual or given == actual and type(given) is type(actual)
    if isinstance(given, (int, float)) and isinstance(actual, (int, float)):
        return float(given) == float(actual)
    if isinstance(given, (list, tuple)) and isinstance(actual, (list, tuple)):
        return len(given) == len(actual) and all(_same(a, b) for a, b in zip(given, actual))
    return given == actual


def check_command_line(nodes, argv) -> None:
    """Refuse a ``-p name:=value`` the nodes did not get.

    rcl drops a command-line value whose type differs from the same name's value in a
    parameters file (``riser.length_m:=abc`` against the shipped ``2000.0``) without a word,
    and the file's value would win: compare each rule with what the declaring nodes hold.
    """
    import yaml
    final = dict(command_line_parameters(argv))   # a later -p of the same name wins, as in rcl
    for name, text in final.items():
        try:
            given = yaml.safe_load(text)
        except yaml.YAMLError:
            given = text
        for n in nodes:
            if not n.has_parameter(name):
                continue
            actual = n.get_parameter(name).value
            if not _same(given, actual):
                kind = n.describe_parameter(name).type
                raise ValueError(
                    f"parameter {name!r}: -p {name}:={text} was not applied ({n.get_name()} "
                    f"holds {actual!r}); it needs {_TYPE_WORD.get(kind, 'another type')}")


def shipped_parameter_names() -> set:
    """The parameter names in the shipped config/monitor.yaml (every suite node's)."""
    path = default_params_file()
    if not path:
        return set()
    import yaml
    with open(path) as fh:
        data = yaml.safe_load(fh) or {}
    names = set()
    for section in data.values():
        names.update((section or {}).get("ros__parameters", {}))
    return names


def declare_fatigue(node):
    """``fatigue.*`` (read-only), frozen into FatigueConfig (declared by the simulator)."""
    return declare_monitor_config(node, "simulator").fatigue


def default_params_file() -> str:
    """The shipped config/monitor.yaml (installed share/ or the source tree)."""
    try:
        from ament_index_python.packages import get_package_share_directory
        path = Path(get_package_share_directory("riser_monitor")) / "config" / "monitor.yaml"
        if path.is_file():
            return str(path)
    except Exception:   # not installed through the ament index: use the source tree
        pass
    path = Path(__file__).resolve().parents[2] / "config" / "monitor.yaml"
    return str(path) if path.is_file() else ""


def run_nodes(factory, args=None, *, multithreaded=False, on_start=None,
              refusal: str = "start-up refused") -> int:
    """main() body: init, build nodes with ``factory()``, spin, clean Ctrl-C, shut down.

    The nodes run on their coded defaults unless the command line gives a parameter file
    (``--ros-args --params-file config/monitor.yaml``: ``./riser run`` and the launch files pass
    the shipped one).  rcl applies ``--params-file`` and ``-p`` in the order given, the later
    winning for the names it sets (a second file changes only what it names); rclpy then lets a
    per-node section beat ``/**`` (the shipped file has only ``/**``).

    ``multithreaded``: a bool, or a callable taking the built nodes (the executor kind may be
    one of their parameters); ``on_start(nodes, multithreaded)`` runs just before spinning.
    A start-up error (bad parameter, mismatched map) is logged as ``refusal`` and returns 1.
    """
    import rclpy
    from rclpy.executors import (ExternalShutdownException, MultiThreadedExecutor,
                                 SingleThreadedExecutor)

    argv = list(sys.argv if args is None else args)   # no implicit parameter file (issue 14)
    rclpy.init(args=argv)
    nodes = []
    try:
        try:
            nodes = list(factory())
            check_overrides(nodes, shipped_parameter_names())
            check_command_line(nodes, argv)
        except Exception as exc:
            if not rclpy.ok():            # SIGTERM / Ctrl-C during start-up: a stop, not a refusal
                return 0
            rclpy.logging.get_logger("riser_monitor").fatal(f"{refusal}: {exc}")
            return 1
        multi = bool(multithreaded(nodes) if callable(multithreaded) else multithreaded)
        executor = MultiThreadedExecutor() if multi else SingleThreadedExecutor()
        for n in nodes:
            executor.add_node(n)
        if on_start is not None:
            on_start(nodes, multi)
        executor.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except Exception:
        if rclpy.ok():
            raise
        # Ctrl-C shut the context down while the executor was building its wait set (rclpy's
        # signal handler races the executor: "RCLError: failed to initialize wait set: the
        # given context is not valid", seen on ./riser run): a clean stop, not an error
    finally:
        for n in reversed(nodes):
            n.destroy_node()
        rclpy.try_shutdown()
    return 0


def log_at_shutdown(node, level: str, text: str) -> None:
    """Log from a node that may outlive its context (Ctrl-C shuts the context down before the
    nodes are destroyed): through its logger while the context is valid, else the same console
    line on stderr, instead of rcl's "Failed to publish log message to rosout"."""
    if node.context.ok():
        getattr(node.get_logger(), level)(text)
        return
    print(f"[{level.upper()}] [{time.time():.9f}] [{node.get_name()}]: {text}", file=sys.stderr,
          flush=True)


def finite_or_nan(x) -> float:
    x = float(x)
    return x if math.isfinite(x) else math.nan
