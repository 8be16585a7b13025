"""Shared pieces of the riser_monitor nodes: parameter declaration, QoS, heave input, main().

Parameters are declared once, each with a ``ParameterDescriptor`` (description with the unit,
ranges where they help, ``read_only`` for structural ones), then frozen into the physics
dataclasses (``RiserParams``, ``HeaveEstimatorConfig``, ``AlarmPolicy``, ``MonitorConfig``).
The riser itself is ``riser.<field>`` (fields of RiserParams, SI units, Table 1 defaults),
read-only; ``riser.compensator_stiffness_n_m <= 0`` means eq. (17), k = L W_a / a_c.
"""
from __future__ import annotations

import dataclasses
import math
import sys
from pathlib import Path

from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
from rclpy.qos import (DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy)

from ..monitor.alarm_logic import AlarmPolicy
from ..monitor.heave import HeaveEstimatorConfig
from ..physics.model.params import RiserParams

#: Topic names (relative: ``-r __ns:=/riser_a`` relocates the suite; /diagnostics is absolute)
HEAVE_TOPIC = "platform/heave"
ESTIMATE_TOPIC = "heave/estimate"
STABILITY_TOPIC = "riser/stability"
STATE_TOPIC = "riser/state"
ALARM_TOPIC = "riser/alarm"
FATIGUE_TOPIC = "riser/fatigue"
MARKER_TOPIC = "riser/markers"
DIAGNOSTICS_TOPIC = "/diagnostics"

INPUT_TYPES = ("pointstamped", "float64")

_RISER_DOC = {
    "youngs_modulus_pa": "E, Young's modulus [Pa]",
    "length_m": "L, riser length = water depth [m]",
    "outer_diameter_m": "D_o, outer diameter [m]",
    "inner_diameter_m": "D_i, inner diameter [m]",
    "mass_per_length_kg_m": "M, mass per length incl. internal fluid and added mass [kg/m]",
    "submerged_weight_n_m": "W_a, submerged weight per length [N/m]",
    "pretension_factor": "f, top tension = f W_a L [-]",
    "water_density_kg_m3": "rho_f, sea water density [kg/m^3]",
    "water_viscosity_pa_s": "mu, dynamic viscosity of water [kg/(m s)]",
    "a1": "A1, linear (viscous) drag constant [-]",
    "a2": "A2, quadratic drag constant [-]",
    "critical_amplitude_m": "a_c, compensator design heave of eq. (17) [m]",
    "compensator_stiffness_n_m": "k, heave compensator stiffness [N/m]; <= 0: L W_a / a_c (eq. 17)",
    "yield_stress_pa": "sigma_y, steel yield stress [Pa]",
    "steel_density_kg_m3": "rho_s, steel density (axial dynamics only) [kg/m^3]",
    "internal_fluid_density_kg_m3": "rho_i, internal fluid density (axial dynamics only) [kg/m^3]",
    "tension_model": "inextensible (paper eq. 2) or extensible (issue 7)",
}


def reliable_qos(depth: int = 10) -> QoSProfile:
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=depth,
                      reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE)


def sensor_qos(depth: int = 50) -> QoSProfile:
    """rclpy's qos_profile_sensor_data (best effort, volatile) with a deeper history, so a burst
    of samples between two executor turns is not overwritten."""
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=depth,
                      reliability=ReliabilityPolicy.BEST_EFFORT,
                      durability=DurabilityPolicy.VOLATILE)


def declare(node, name: str, default, description: str, *, read_only: bool = False,
            float_range: tuple | None = None, int_range: tuple | None = None,
            choices: tuple | None = None):
    """Declare one parameter with a descriptor; return its value (validated for ``choices``)."""
    d = ParameterDescriptor(description=description, read_only=read_only)
    if float_range is not None:
        d.floating_point_range = [FloatingPointRange(from_value=float(float_range[0]),
                                                     to_value=float(float_range[1]), step=0.0)]
    if int_range is not None:
        d.integer_range = [IntegerRange(from_value=int(int_range[0]), to_value=int(int_range[1]),
                                        step=1)]
    if choices:
        d.additional_constraints = "one of: " + ", ".join(choices)
    numeric = isinstance(default, (int, float)) and not isinstance(default, bool)
    if numeric:
        d.dynamic_typing = True          # YAML "13500" and "13500.0" are both fine
    value = node.declare_parameter(name, default, d).value
    if numeric:
        try:
            value = float(value) if isinstance(default, float) else int(value)
        except (TypeError, ValueError):
            raise ValueError(f"parameter {name!r} needs a number, got {value!r}") from None
        if isinstance(default, int) and float(node.get_parameter(name).value) != value:
            raise ValueError(f"parameter {name!r} needs an integer, got "
                             f"{node.get_parameter(name).value!r}")
    if choices and value not in choices:
        raise ValueError(f"parameter {name!r} must be one of {choices}, got {value!r}")
    return value


def declare_riser(node) -> RiserParams:
    """Declare ``riser.<field>`` (read-only) and freeze them into RiserParams (validated)."""
    base = RiserParams()
    values = {}
    for f in dataclasses.fields(RiserParams):
        default = getattr(base, f.name)
        if f.name == "compensator_stiffness_n_m":
            default = 0.0 if default is None else float(default)
        elif f.name != "tension_model":
            default = float(default)
        values[f.name] = declare(node, f"riser.{f.name}", default,
                                 _RISER_DOC.get(f.name, f.name), read_only=True)
    k = values["compensator_stiffness_n_m"]
    values["compensator_stiffness_n_m"] = None if k is None or k <= 0.0 else float(k)
    try:
        return RiserParams(**values)
    except ValueError as exc:
        raise ValueError(f"riser parameter: {exc}") from None


def declare_estimator(node) -> HeaveEstimatorConfig:
    """Sliding-window estimator settings (read-only)."""
    c = HeaveEstimatorConfig()
    kw = dict(
        window_s=declare(node, "estimator.window_s", c.window_s,
                         "sliding window [s]; >= 3 periods of the lowest frequency of interest "
                         "(0.1 rad/s -> 188 s)", read_only=True, float_range=(1.0, 7200.0)),
        min_frequency_rad_s=declare(node, "estimator.min_frequency_rad_s", c.min_frequency_rad_s,
                                    "lowest heave frequency searched [rad/s]", read_only=True),
        max_frequency_rad_s=declare(node, "estimator.max_frequency_rad_s", c.max_frequency_rad_s,
                                    "highest heave frequency searched [rad/s]", read_only=True),
        max_abs_heave_m=declare(node, "estimator.max_abs_heave_m", c.max_abs_heave_m,
                                "samples with |h| above are rejected as impossible [m]",
                                read_only=True),
        spike_threshold=declare(node, "estimator.spike_threshold", c.spike_threshold,
                                "robust z-score (median/MAD) above which a sample is a spike "
                                "suspect [-]", read_only=True),
        max_spike_samples=declare(node, "estimator.max_spike_samples", c.max_spike_samples,
                                  "longest run of suspects still rejected as a spike [-]",
                                  read_only=True, int_range=(1, 100)),
        max_input_rate_hz=declare(node, "estimator.max_input_rate_hz", c.max_input_rate_hz,
                                  "faster heave is thinned to this rate before screening [Hz]",
                                  read_only=True),
        gap_min_s=declare(node, "estimator.gap_min_s", c.gap_min_s,
                          "shortest spacing counted as a gap [s]", read_only=True),
        full_coverage=declare(node, "estimator.full_coverage", c.full_coverage,
                              "coverage from which the quality is not reduced [-]",
                              read_only=True, float_range=(0.0, 1.0)),
        min_coverage=declare(node, "estimator.min_coverage", c.min_coverage,
                             "data-covered share of the window needed for a valid estimate [-]",
                             read_only=True, float_range=(0.0, 1.0)),
        min_periods=declare(node, "estimator.min_periods", c.min_periods,
                            "fitted periods in the data needed for a valid estimate [-]",
                            read_only=True),
        min_quality=declare(node, "estimator.min_quality", c.min_quality,
                            "quality below which the estimate is not valid [-]", read_only=True,
                            float_range=(0.0, 1.0)),
    )
    try:
        return HeaveEstimatorConfig(**kw)
    except ValueError as exc:
        raise ValueError(f"estimator parameter: {exc}") from None


def declare_alarm_policy(node) -> AlarmPolicy:
    c = AlarmPolicy()
    doc = {
        "warn_utilization": "stress utilization above which WARN [-]",
        "alarm_utilization": "stress utilization above which ALARM [-]",
        "critical_utilization": "stress utilization at which CRITICAL [-]",
        "warn_amplitude_margin_m": "WARN when a stable point is closer than this to a boundary [m]",
        "warn_static_margin_m": "WARN when the static buckling margin is below this [m]",
        "min_quality": "heave quality below which STALE [-]",
        "stale_after_s": "no heave for this long -> STALE [s]",
        "stress_memory_s": "window of the simulated max stress [s]",
        "rise_updates": "updates a higher level must persist before the alarm rises [-]",
        "rise_hold_s": "seconds a higher level must persist before the alarm rises [s]",
        "fall_updates": "updates a lower level must persist before the alarm falls [-]",
        "fall_hold_s": "seconds a lower level must persist before the alarm falls [s]",
        "stale_exit_updates": "judged updates on fresh heave needed to leave STALE [-]",
        "warn_fatigue_rate_per_year": "fatigue damage rate above which WARN [1/year]",
    }
    kw = {}
    for f in dataclasses.fields(AlarmPolicy):
        default = getattr(c, f.name)
        kw[f.name] = declare(node, f"alarm.{f.name}", default, doc[f.name], read_only=True)
    try:
        return AlarmPolicy(**kw)
    except ValueError as exc:
        raise ValueError(f"alarm parameter: {exc}") from None


def declare_fatigue(node):
    """Fatigue counting settings ``fatigue.*`` (read-only), frozen into FatigueConfig."""
    from ..monitor.fatigue import FatigueConfig
    c = FatigueConfig()
    doc = {
        "enabled": "count fatigue damage of the simulated riser",
        "sn_curve": "DNV-RP-C203 S-N curve <class>[-cp|-fc], e.g. D-cp",
        "scf": "stress concentration factor on the hot-spot stress [-]",
        "thickness_m": "wall thickness of the thickness effect [m]; 0 = the riser's",
        "mean_stress": "none (welded) or dnv_base_material (DNV-RP-C203 2.5)",
        "design_fatigue_factor": "DFF [-]: allowed damage 1/DFF over the life",
        "sample_period_s": "hot-spot stress sampled this often [s]",
        "count_period_s": "data time between rainflow counts and riser/fatigue [s]",
        "commit_interval_s": "data time between durable commits (lost at most on SIGKILL) [s]",
        "rate_window_s": "window of the damage rate [s]",
        "store_path": "SQLite store (file or directory); '' = $XDG_STATE_HOME/riser_monitor "
                      "(the shipped monitor.yaml); :memory: = not kept",
    }
    kw = {}
    for f in dataclasses.fields(FatigueConfig):
        default = getattr(c, f.name)
        kw[f.name] = declare(node, f"fatigue.{f.name}", default, doc[f.name], read_only=True)
    try:
        return FatigueConfig(**kw)
    except ValueError as exc:
        raise ValueError(f"fatigue parameter: {exc}") from None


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


def with_default_params(argv: list) -> list:
    """argv with ``--params-file <shipped monitor.yaml>`` put first: files given by the user
    come later and override it, and ``-p`` overrides both."""
    argv = list(argv)
    path = default_params_file()
    if not path:
        return argv
    return argv[:1] + ["--ros-args", "--params-file", path, "--"] + argv[1:]


def run_nodes(factory, args=None, *, multithreaded=False, on_start=None,
              refusal: str = "start-up refused") -> int:
    """main() body: init, build nodes with ``factory()``, spin, clean Ctrl-C, shut down.

    ``multithreaded``: a bool, or a callable taking the built nodes (the executor kind may be
    one of their parameters); ``on_start(nodes, multithreaded)`` runs just before spinning.
    A start-up error (bad parameter, mismatched map) is logged as ``refusal`` and returns 1.
    """
    import rclpy
    from rclpy.executors import (ExternalShutdownException, MultiThreadedExecutor,
                                 SingleThreadedExecutor)

    rclpy.init(args=with_default_params(sys.argv if args is None else args))
    nodes = []
    try:
        try:
            nodes = list(factory())
        except Exception as exc:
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


def finite_or_nan(x) -> float:
    x = float(x)
    return x if math.isfinite(x) else math.nan
