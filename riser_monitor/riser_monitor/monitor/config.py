"""The monitor chain's settings: one dataclass field per fact (unit, range, meaning, owner node).

:class:`MonitorConfig` is what the chain (``monitor/chain.py``) is built from, live and
offline.  Each field names the ROS node that declares it (``node`` in its metadata): the
nodes generate their parameter descriptors from these fields (``nodes/_common.py``
``declare_fields``), ``config/monitor.yaml`` is checked against them
(tests/test_config_once.py), and a recorded bag stores the effective configuration
(:func:`effective_configuration`) so that ``replay --offline`` judges it as it was judged live.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

from ..physics.model.params import RiserParams
from ..physics.nonlinear.imperfection import DEFAULT_INITIAL_SHAPE, parse_initial_shape
from ..physics.nonlinear.scheme_names import DEFAULT_SCHEME, MONITOR_SCHEMES
from ..settings import as_plain_dict, from_plain_dict, nested, setting, validate_fields
from .alarm_logic import AlarmPolicy
from .fatigue import FatigueConfig
from .heave import HeaveEstimatorConfig
from .sea_response import SeaResponseConfig
from .sea_state import SeaStateConfig

HEAVE_POINTS = ("auto", "harmonic", "spectral")
LOOKAHEADS = ("auto", "map", "forward", "none")

#: version of the configuration record written into bags (bump when its shape changes)
CONFIG_RECORD_VERSION = 1


@dataclass(frozen=True, kw_only=True)
class MonitorConfig:
    """Settings of the monitor chain (SI units); each field is one ROS parameter of one node."""

    estimator: HeaveEstimatorConfig = nested(HeaveEstimatorConfig, node="heave_estimator",
                                             description="sliding-window estimator")
    alarm: AlarmPolicy = nested(AlarmPolicy, node="alarm", description="alarm policy")
    sea_state: SeaStateConfig = nested(SeaStateConfig, node="heave_estimator",
                                       description="standard-record sea state and set-down "
                                       "extremes (issue 10)")
    sea_response: SeaResponseConfig = nested(
        SeaResponseConfig, node="stability", description="random-heave response of a random "
        "sea: map look-up, on-demand ensembles (issue 11)")
    fatigue: FatigueConfig = nested(FatigueConfig, node="simulator",
                                    description="rainflow + Miner damage (issue 15)")
    lowest_frequency_rad_s: float = setting(
        0.1, unit="rad/s", minimum=0.0, exclusive_minimum=True, node="heave_estimator",
        description="lowest heave frequency the monitor must judge (paper section 3.3 maps: "
        "0.1 rad/s); the window must hold estimator.min_periods periods of it")
    estimate_period_s: float = setting(1.0, unit="s", minimum=0.01, maximum=3600.0,
                                       node="heave_estimator",
                                       description="data time between estimates (and alarm updates)")
    heave_point: str = setting("auto", unit="", choices=HEAVE_POINTS, node="stability",
                               description="(a, Omega) looked up: harmonic fit, spectral "
                               "(H_s/2, peak frequency), or auto")
    min_harmonic_fraction: float = setting(0.5, unit="-", minimum=0.0, maximum=1.0,
                                           node="stability",
                                           description="auto: the harmonic fit when it explains "
                                           "at least this share of the variance, else spectral")
    floquet_map_path: str = setting("", unit="", node="stability",
                                    description="Floquet map file (netCDF); empty: the shipped "
                                    "map for this riser")
    equilibrium_map_path: str = setting("", unit="", node="stability",
                                        description="dynamic-equilibrium map file; empty: the "
                                        "shipped one for this riser, if any")
    use_equilibrium_map: bool = setting(True, unit="", node="stability",
                                        description="regime and look-ahead from the equilibrium "
                                        "map when one exists")
    simulate: bool = setting(True, unit="", node="monitor",
                             description="run the real-time nonlinear simulator")
    state_period_s: float = setting(0.5, unit="s", minimum=0.01, maximum=3600.0,
                                    node="simulator",
                                    description="data time between simulator advances (RiserState)")
    segments: int = setting(400, unit="-", integer=True, minimum=8, maximum=4000,
                            node="simulator",
                            description="finite-difference segments S (paper section 4.1)")
    scheme: str = setting(DEFAULT_SCHEME, unit="", choices=MONITOR_SCHEMES, node="simulator",
                          description="finite-difference scheme: verlet4 (fourth-order "
                          "differences, the maps'), verlet (the paper's second order; "
                          "docs/physics-nonlinear.md section 3)")
    initial_amplitude: float = setting(1.0e-5, unit="-", minimum=0.0, exclusive_minimum=True,
                                       node="simulator",
                                       description="eta_hat of eq. (20): seed w = eta_hat L "
                                       "phi(z), max |phi| = 1 (phi: initial_shape)")
    initial_shape: str = setting(DEFAULT_INITIAL_SHAPE, unit="", node="simulator",
                                 description="seed shape phi: first_mode (eq. 20, sin(pi z / "
                                 "L)), mode:N (sin(N pi z / L)), static_buckling (the static "
                                 "buckling mode, localized above the sea bed)")
    stations: int = setting(101, unit="-", integer=True, minimum=4, maximum=4001,
                            node="simulator", description="depth stations published in RiserState")
    subtract_mean: bool = setting(True, unit="", node="simulator",
                                  description="drive the model with heave minus the estimated mean")
    max_bridge_s: float = setting(30.0, unit="s", minimum=0.0, exclusive_minimum=True,
                                  node="simulator",
                                  description="longer sample gaps hold the model still")
    resume_ramp_s: float = setting(10.0, unit="s", minimum=0.0, exclusive_minimum=True,
                                   node="simulator",
                                   description="after a hold the drive ramps (raised cosine) to "
                                   "the measured heave over this long")
    drive_cutoff_rad_s: float = setting(8.0, unit="rad/s", minimum=0.0, exclusive_minimum=True,
                                        node="simulator",
                                        description="the model's drive is low-passed here "
                                        "(Butterworth, 4th order; monitor/drive_filter.py): "
                                        "sensor noise is not heave")
    lookahead: str = setting("auto", unit="", choices=LOOKAHEADS, node="simulator",
                             description="look-ahead: equilibrium map (from the stability "
                             "result), forward run, auto (map when present, else forward), none")
    lookahead_horizon_s: float = setting(600.0, unit="s", minimum=0.0, exclusive_minimum=True,
                                         node="simulator",
                                         description="forward-run length (prediction = peaks of "
                                         "its second half)")
    lookahead_period_s: float = setting(60.0, unit="s", minimum=0.0, exclusive_minimum=True,
                                        node="simulator",
                                        description="data time between forward runs")

    def __post_init__(self):
        validate_fields(self)
        parse_initial_shape(self.initial_shape)
        est = self.estimator
        needed_s = est.min_periods * 2.0 * math.pi / self.lowest_frequency_rad_s
        if est.window_s < needed_s:
            raise ValueError(
                f"estimator.window_s = {est.window_s:g} s is too short for the lowest frequency "
                f"of interest, lowest_frequency_rad_s = {self.lowest_frequency_rad_s:g} rad/s: a "
                f"valid estimate needs estimator.min_periods = {est.min_periods:g} periods, "
                f"{needed_s:.1f} s (the monitor would stay STALE there); lengthen the window or "
                "raise lowest_frequency_rad_s")


def effective_configuration(params: RiserParams, config: MonitorConfig, *,
                            maps: dict | None = None) -> dict:
    """What a bag needs to be judged again as it was live: riser, tension model, chain settings,
    and the maps used (``{"floquet": {"name", "fingerprint"}, "equilibrium": ...}``)."""
    return {"version": CONFIG_RECORD_VERSION, "riser": as_plain_dict(params),
            "riser_fingerprint": params.fingerprint(), "tension_model": params.tension_model,
            "monitor": as_plain_dict(config), "maps": dict(maps or {})}


def configuration_from_record(record: dict) -> tuple[RiserParams, MonitorConfig]:
    """Inverse of :func:`effective_configuration` (ValueError naming a bad entry)."""
    if int(record.get("version", -1)) != CONFIG_RECORD_VERSION:
        raise ValueError(f"configuration record version {record.get('version')!r}, this "
                         f"version reads {CONFIG_RECORD_VERSION}")
    params = from_plain_dict(RiserParams, record["riser"], where="riser.")
    config = from_plain_dict(MonitorConfig, record["monitor"])
    return params, config


def with_overrides(config: MonitorConfig, **changes) -> MonitorConfig:
    return dataclasses.replace(config, **changes)
