"""What the operator's page shows, per riser, as plain data (no ROS, no HTTP).

:class:`RiserView` is fed the monitor's records (``monitor/records.py`` and friends, converted
from the messages by the node) one at a time and answers :meth:`RiserView.snapshot`: a JSON-able
dict the page renders.  Memory is bounded by construction: the operating-point trail keeps one
point per ``trail_spacing_s`` of data time over ``trail_s``, the heave trace at most
``MAX_TRACE_POINTS`` points over ``heave_trace_s``, the level history ``HISTORY_LENGTH`` changes.

:class:`Dashboard` holds the views and a version counter with a condition variable, so the
server's event streams wait for a change instead of polling.
"""
from __future__ import annotations

import math
import threading
import time
from collections import deque

import numpy as np

from ..physics.model.regime import AlarmLevel
from .config import DashboardConfig

#: heave samples kept for the trace (10 Hz over 120 s is 1200; more are thinned)
MAX_TRACE_POINTS = 1500
#: level changes kept
HISTORY_LENGTH = 50


def clean(value):
    """``value`` with every non-finite float as None and numpy scalars/arrays as Python (JSON)."""
    if isinstance(value, dict):
        return {k: clean(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [clean(v) for v in value]
    if isinstance(value, np.ndarray):
        return [clean(v) for v in value.tolist()]
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        return float(value) if math.isfinite(value) else None
    return value


def _round(a, digits: int) -> list:
    return [round(float(v), digits) if math.isfinite(v) else None for v in np.asarray(a).ravel()]


class RiserView:
    """The page's state of one riser (namespace ``name``)."""

    def __init__(self, name: str, config: DashboardConfig):
        self.name = name
        self.config = config
        self.alarm = None              # AlarmOutput
        self.alarm_state = None        # AlarmStateRecord
        self.stability = None          # StabilityResult
        self.state = None              # RiserStateSummary
        self.sea_state = None          # SeaState
        self.fatigue = None            # FatigueSummary
        self.estimate = None           # HeaveEstimate
        self.trail: deque = deque()    # (data time, a, Omega, level)
        self.heave: deque = deque(maxlen=MAX_TRACE_POINTS)   # (data time, heave)
        self.history: deque = deque(maxlen=HISTORY_LENGTH)   # level changes
        self.received_wall_s = math.nan   # wall time of the newest input (latency figures)
        self.chart: dict | None = None      # floquet_chart(...) of this riser's map
        self.sea_chart: dict | None = None  # sea_chart(...), None when no map is shipped
        self.chart_note = ""                # why there is no chart, or where it is from

    # ---- inputs ----------------------------------------------------------------------
    def _arrived(self) -> None:
        self.received_wall_s = time.time()

    def on_alarm(self, alarm) -> None:
        before = self.alarm
        self.alarm = alarm
        self._arrived()
        if before is None or before.level != alarm.level:
            self.history.append({
                "stamp_s": alarm.stamp_s, "wall_s": self.received_wall_s,
                "from": AlarmLevel(before.level).name if before is not None else "",
                "to": AlarmLevel(alarm.level).name, "regime": alarm.regime_label,
                "reason": alarm.reason})
        a, om = alarm.amplitude_m, alarm.frequency_rad_s
        if math.isfinite(a) and math.isfinite(om) and math.isfinite(alarm.stamp_s):
            t = alarm.stamp_s
            if self.trail and t < self.trail[-1][0]:
                self.trail.clear()                       # the data clock restarted
            if not self.trail or t - self.trail[-1][0] >= self.config.trail_spacing_s:
                self.trail.append((t, a, om, int(alarm.level)))
            else:
                self.trail[-1] = (self.trail[-1][0], a, om, int(alarm.level))
            while self.trail and self.trail[0][0] < t - self.config.trail_s:
                self.trail.popleft()

    def on_alarm_state(self, record) -> None:
        self.alarm_state = record
        self._arrived()

    def on_stability(self, result) -> None:
        self.stability = result

    def on_estimate(self, estimate) -> None:
        self.estimate = estimate

    def on_state(self, state) -> None:
        self.state = state
        self._arrived()

    def on_sea_state(self, sea_state) -> None:
        self.sea_state = sea_state

    def on_fatigue(self, fatigue) -> None:
        self.fatigue = fatigue

    def on_heave(self, stamp_s: float, heave_m: float) -> None:
        if self.heave and stamp_s < self.heave[-1][0]:
            self.heave.clear()
        self.heave.append((stamp_s, heave_m))
        while self.heave and self.heave[0][0] < stamp_s - self.config.heave_trace_s:
            self.heave.popleft()

    # ---- output ----------------------------------------------------------------------
    def snapshot(self) -> dict:
        """Everything the page shows of this riser (JSON-able, non-finite as None)."""
        out = {"riser": self.name, "received_wall_s": self.received_wall_s,
               "chart_note": self.chart_note}
        a = self.alarm
        if a is not None:
            out["alarm"] = {
                "stamp_s": a.stamp_s, "level": AlarmLevel(a.level).name, "regime": a.regime_label,
                "reason": a.reason, "amplitude_m": a.amplitude_m,
                "frequency_rad_s": a.frequency_rad_s, "max_bending_stress_pa": a.max_bending_stress_pa,
                "yield_stress_pa": a.yield_stress_pa, "stress_utilization": a.stress_utilization,
                "max_multiplier": a.max_multiplier, "level_since_s": a.level_since_s}
        s = self.alarm_state
        if s is not None:
            out["alarm_state"] = {
                "state": s.state_label, "level": AlarmLevel(s.level).name, "active": s.active,
                "acknowledged_by": s.acknowledged_by, "acknowledged_at_s": s.acknowledged_at_s,
                "state_since_s": s.state_since_s, "shelved_until_s": s.shelved_until_s,
                "last_action": s.last_action, "stamp_s": s.stamp_s}
        st = self.stability
        if st is not None:
            out["stability"] = {
                "amplitude_m": st.amplitude_m, "frequency_rad_s": st.frequency_rad_s,
                "max_multiplier": st.max_multiplier, "stable": st.stable,
                "static_margin_m": st.static_margin_m,
                "amplitude_margin_m": st.amplitude_margin_m,
                "critical_set_down_m": st.critical_set_down_m, "outside_map": st.outside_map,
                "regime": st.regime.label, "map_name": st.map_name}
        rs = self.state
        if rs is not None:
            ys = a.yield_stress_pa if a is not None and math.isfinite(a.yield_stress_pa) else math.nan
            out["riser_state"] = {
                "stamp_s": rs.stamp_s, "heave_m": rs.heave_m,
                "depth_m": _round(rs.depth_m, 2), "deflection_m": _round(rs.deflection_m, 5),
                "bending_stress_pa": _round(rs.bending_stress_pa, 0),
                "yield_stress_pa": ys, "max_deflection_m": rs.max_deflection_m,
                "max_bending_stress_pa": rs.max_bending_stress_pa,
                "max_bending_stress_depth_m": rs.max_bending_stress_depth_m,
                "peak_bending_stress_pa": rs.peak_bending_stress_pa,
                "predicted_max_bending_stress_pa": rs.predicted_max_bending_stress_pa,
                "validity_exceeded": rs.validity_exceeded}
        ss = self.sea_state
        if ss is not None:
            ext = ss.extremes
            out["sea_state"] = {
                "valid": ss.valid, "hs_m": ss.hs_m, "hs_lower_m": ss.hs_lower_m,
                "hs_upper_m": ss.hs_upper_m, "tp_s": ss.tp_s, "tz_s": ss.tz_s,
                "heave_class": ss.heave_class.label, "basis_class": ss.basis_class.label,
                "basis_hs_m": ss.basis_hs_m, "basis_tp_s": ss.basis_tp_s,
                "provisional": ss.provisional, "record_s": ss.record_s, "reason": ss.reason,
                "probability": ext.probability_in_horizon if ext is not None else math.nan,
                "horizon_s": ext.horizon_s if ext is not None else math.nan}
        est = self.estimate
        if est is not None:
            out["estimate"] = {"valid": est.valid, "amplitude_m": est.amplitude_m,
                               "frequency_rad_s": est.frequency_rad_s, "quality": est.quality,
                               "reason": est.reason}
        f = self.fatigue
        if f is not None:
            out["fatigue"] = {
                "depth_m": _round(f.depth_m, 2), "damage": [float(f"{v:.4g}") if math.isfinite(v)
                                                             else None for v in f.damage],
                "max_damage": f.max_damage, "worst_depth_m": f.worst_depth_m,
                "max_damage_rate_per_year": f.max_damage_rate_per_year,
                "remaining_life_years": f.remaining_life_years,
                # +inf (no damage rate yet) would reach the page as null, its "unknown"
                "remaining_life_unbounded": f.remaining_life_years == math.inf,
                "design_fatigue_factor": f.design_fatigue_factor, "sn_curve": f.sn_curve,
                "counted_time_s": f.counted_time_s}
        out["trail"] = [[round(t, 2), round(ai, 4), round(oi, 5), lv] for t, ai, oi, lv in self.trail]
        heave = list(self.heave)
        step = max(1, len(heave) // 600)
        out["heave"] = [[round(t, 2), round(h, 4)] for t, h in heave[::step]]
        out["history"] = list(self.history)
        return clean(out)


class Dashboard:
    """The risers shown, and a change counter the event streams wait on."""

    def __init__(self, names, config: DashboardConfig):
        self.config = config
        self.views = {n: RiserView(n, config) for n in names}
        self.version = 0
        self.changed = threading.Condition()
        self.lock = threading.RLock()      # inputs (executor thread) vs snapshots (HTTP threads)

    @property
    def names(self) -> list[str]:
        return list(self.views)

    def feed(self, name: str, method: str, *args) -> None:
        """Hand one input to riser ``name``'s view (``method`` = 'on_alarm', ...) and signal."""
        with self.lock:
            getattr(self.views[name], method)(*args)
        with self.changed:
            self.version += 1
            self.changed.notify_all()

    def snapshot(self, name: str) -> dict:
        with self.lock:
            snap = self.views[name].snapshot()
        snap["version"] = self.version
        snap["sent_wall_s"] = time.time()
        return snap

    def wait_change(self, version: int, timeout_s: float, stop=None) -> int:
        """Block until the version differs from ``version``, ``stop`` (an Event) is set, or the
        timeout; the version then."""
        with self.changed:
            self.changed.wait_for(lambda: self.version != version or (
                stop is not None and stop.is_set()), timeout=timeout_s)
            return self.version
