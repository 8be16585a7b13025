"""Health of each concern of the suite, as diagnostic_updater tasks report it (no ROS here).

One :class:`Health` per concern, judged by the node that owns it and published on
``/diagnostics`` by ``nodes/_diagnostics.py`` as the task ``<node>: <task>``:

=================  ==================  =====================================================
node               task                level
=================  ==================  =====================================================
heave_estimator    ``input``           STALE: no heave yet, or none accepted for
                                       ``stale_after_s``; WARN: estimate not valid; OK
stability          ``maps``            ERROR: configuration refused (a map of another riser);
                                       WARN: an equilibrium map was not used; OK
simulator          ``simulator``       STALE: not advanced yet; WARN: model validity exceeded
                                       ((dw/dz)^2 > 0.2, sec. 4.1); OK
alarm              ``alarm``           the alarm level (OK, WARN, ALARM/CRITICAL -> ERROR,
                                       STALE), ERROR when another suite shares the namespace
=================  ==================  =====================================================

Every task first says "Node starting up" (OK), as diagnostic_updater does when a task is added.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from ..physics.model.regime import AlarmLevel
from .alarm_logic import DIAGNOSTIC_LEVEL

#: diagnostic_msgs/DiagnosticStatus levels
OK, WARN, ERROR, STALE = 0, 1, 2, 3

STARTING_UP = "Node starting up"


@dataclass(frozen=True, kw_only=True)
class Health:
    """One DiagnosticStatus' content."""

    level: int                 # OK / WARN / ERROR / STALE (diagnostic_msgs levels) [-]
    message: str               # one line for the operator [-]
    values: tuple = ()         # ((key, text), ...) key-values [-]

    def __post_init__(self):
        if self.level not in (OK, WARN, ERROR, STALE):
            raise ValueError(f"Health.level must be 0..3, got {self.level!r}")


def starting_up() -> Health:
    return Health(level=OK, message=STARTING_UP)


def _fmt(x: float, spec: str) -> str:
    return format(x, spec) if math.isfinite(x) else "nan"


def input_health(*, received: int, silent_s: float, stale_after_s: float, estimate,
                 topic: str) -> Health:
    """The heave input: ``received`` samples so far, ``silent_s`` [s] since the newest accepted
    one (node clock; inf when none), the newest ``estimate`` (HeaveEstimate or None)."""
    values = (("received", str(received)), ("silent_s", _fmt(silent_s, ".1f")))
    if estimate is not None:
        values += (("valid", str(bool(estimate.valid))), ("quality", _fmt(estimate.quality, ".2f")),
                   ("amplitude_m", _fmt(estimate.amplitude_m, ".3f")),
                   ("frequency_rad_s", _fmt(estimate.frequency_rad_s, ".4f")),
                   # what the screen took out (spikes, bad stamps, ...) and thinned, by reason
                   ("rejected_in_window", str(int(estimate.rejected_count))),
                   ("rejected_total", str(int(estimate.rejected_total))))
        values += tuple((f"rejected_{reason}", str(int(n))) for reason, n in estimate.rejected_by_reason)
    if received == 0:
        return Health(level=STALE, message=f"no heave received on {topic} yet", values=values)
    if not silent_s <= stale_after_s:
        return Health(level=STALE, message=f"no accepted heave for {_fmt(silent_s, '.1f')} s",
                      values=values)
    if estimate is None or not estimate.valid:
        why = estimate.reason if estimate is not None and estimate.reason else "window filling"
        return Health(level=WARN, message=f"heave estimate not valid yet ({why})", values=values)
    return Health(level=OK, message=f"heave a {estimate.amplitude_m:.2f} m, Omega "
                  f"{estimate.frequency_rad_s:.3f} rad/s, quality {estimate.quality:.2f}",
                  values=values)


def maps_health(*, refused: str = "", map_name: str = "", fingerprint: str = "",
                equilibrium: bool = False, note: str = "") -> Health:
    """The stability node's maps: ``refused`` (why the configuration failed) or what it uses."""
    if refused:
        return Health(level=ERROR, message=f"configuration refused: {refused}")
    values = (("floquet_map", map_name), ("fingerprint", fingerprint),
              ("regime_from", "equilibrium map" if equilibrium else "Floquet + static margin"))
    if note and not equilibrium:
        return Health(level=WARN, message=f"Floquet map {map_name}; no equilibrium map ({note})",
                      values=values)
    return Health(level=OK, message=f"Floquet map {map_name}"
                  + (f", equilibrium map {note}" if equilibrium else ""), values=values)


def simulator_health(*, state, advanced_s: float) -> Health:
    """The nonlinear model: the newest RiserStateSummary (None before the first advance)."""
    if state is None:
        return Health(level=STALE, message="not advanced yet (waiting for screened heave)")
    values = (("advanced_s", _fmt(advanced_s, ".1f")),
              ("max_deflection_m", _fmt(state.max_deflection_m, ".3f")),
              ("max_bending_stress_pa", _fmt(state.max_bending_stress_pa, ".4g")))
    if state.validity_exceeded:
        return Health(level=WARN, message="model validity exceeded ((dw/dz)^2 > 0.2, sec. 4.1)",
                      values=values)
    return Health(level=OK, message=f"advanced {advanced_s:.0f} s, max deflection "
                  f"{state.max_deflection_m:.2f} m", values=values)


def alarm_health(a, *, another_suite: bool = False, input_note: bool = False) -> Health:
    """The alarm (AlarmOutput): its level mapped to the diagnostic level, figures as values;
    ERROR whatever the level when another suite publishes in the namespace, at least WARN
    when the graph shows a fault of the input that leaves the verdict standing
    (graph_checks.input_notes)."""
    level = AlarmLevel(a.level)
    values = (
        ("level", level.name), ("regime", a.regime_label),
        ("amplitude_m", f"{a.amplitude_m:.3f}"), ("frequency_rad_s", f"{a.frequency_rad_s:.4f}"),
        ("max_bending_stress_pa", f"{a.max_bending_stress_pa:.4g}"),
        ("stress_utilization", f"{a.stress_utilization:.3f}"),
        ("max_multiplier", f"{a.max_multiplier:.4f}"), ("level_since_s", f"{a.level_since_s:.1f}"))
    diag = ERROR if another_suite else DIAGNOSTIC_LEVEL[level]
    if input_note and diag == OK:
        diag = WARN
    return Health(level=diag,
                  message=f"{level.name}: {a.reason}", values=values)
