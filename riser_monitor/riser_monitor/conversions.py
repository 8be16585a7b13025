"""Message <-> dataclass/numpy conversions for the riser_msgs types and the standard messages used.

Nothing else lives here: no node logic, no physics.  The dataclasses are those of the pure
core (monitor/heave.py, monitor/assessment.py, monitor/alarm_logic.py), so that the nodes, the
offline pipeline and the bag tools speak the same records.  Times are float seconds
(``stamp_s``) in the core and ``builtin_interfaces/Time`` in messages.
"""
from __future__ import annotations

import math

import numpy as np
from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticStatus, KeyValue
from geometry_msgs.msg import Point
from riser_msgs.msg import AlarmState as AlarmStateMsg
from riser_msgs.msg import Fatigue as FatigueMsg
from riser_msgs.msg import HeaveEstimate as HeaveEstimateMsg
from riser_msgs.msg import HeaveSample as HeaveSampleMsg
from riser_msgs.msg import RegimeAlarm as RegimeAlarmMsg
from riser_msgs.msg import RiserState as RiserStateMsg
from riser_msgs.msg import SeaState as SeaStateMsg
from riser_msgs.msg import StabilityAssessment as StabilityAssessmentMsg
from std_msgs.msg import ColorRGBA
from visualization_msgs.msg import Marker, MarkerArray

from .monitor.alarm_states import AlarmState, AlarmStateRecord
from .monitor.fatigue import FatigueSummary
from .monitor.heave import harmonic_share
from .monitor.records import AlarmOutput, HeaveEstimate, RiserStateSummary, StabilityResult
from .monitor.records import SeaResponse, SeaResponseStatus
from .monitor.sea_state import _MSG_FLOATS as _SEA_FLOATS
from .monitor.sea_state import HeaveClass, SeaState
from .physics.model.extremes import TroughExtremes
from .physics.model.regime import AlarmLevel, Regime

_UINT32_MAX = 2**32 - 1


# ---- time ------------------------------------------------------------------------------
def to_stamp(t_s: float) -> Time:
    """float seconds -> builtin_interfaces/Time (NaN/negative -> zero stamp)."""
    if not math.isfinite(t_s) or t_s < 0:
        return Time()
    sec = int(math.floor(t_s))
    nsec = int(round((t_s - sec) * 1e9))
    if nsec >= 1_000_000_000:
        sec, nsec = sec + 1, nsec - 1_000_000_000
    return Time(sec=sec, nanosec=nsec)


def from_stamp(stamp) -> float:
    """builtin_interfaces/Time -> float seconds."""
    return float(stamp.sec) + 1e-9 * float(stamp.nanosec)


def _u32(n) -> int:
    return int(min(max(int(n), 0), _UINT32_MAX))


# ---- heave input ------------------------------------------------------------------------
def heave_from_point_stamped(msg) -> tuple[float, float]:
    """geometry_msgs/PointStamped -> (t [s], heave z [m], positive up)."""
    return from_stamp(msg.header.stamp), float(msg.point.z)


def heave_sample_to_msg(t_s: float, h_m: float, epoch: int = 0, frame_id: str = ""):
    """An accepted sample -> riser_msgs/HeaveSample (heave/screened)."""
    m = HeaveSampleMsg()
    m.header.stamp = to_stamp(t_s)
    m.header.frame_id = frame_id
    m.heave_m = float(h_m)
    m.epoch = _u32(epoch)
    return m


def msg_to_heave_sample(m) -> tuple[float, float, int]:
    """riser_msgs/HeaveSample -> (t [s], heave [m], screening epoch)."""
    return from_stamp(m.header.stamp), float(m.heave_m), int(m.epoch)


# ---- HeaveEstimate ----------------------------------------------------------------------
def heave_estimate_to_msg(est: HeaveEstimate, frame_id: str = "") -> HeaveEstimateMsg:
    m = HeaveEstimateMsg()
    m.header.stamp = to_stamp(est.stamp_s)
    m.header.frame_id = frame_id
    m.amplitude_m = float(est.amplitude_m)
    m.frequency_rad_s = float(est.frequency_rad_s)
    m.period_s = float(est.period_s)
    m.mean_m = float(est.mean_m)
    m.significant_amplitude_m = float(est.significant_amplitude_m)
    m.peak_frequency_rad_s = float(est.peak_frequency_rad_s)
    m.window_s = float(est.window_s)
    m.sample_count = _u32(est.sample_count)
    m.rejected_count = _u32(est.rejected_count)
    m.rejected_total = _u32(est.rejected_total)
    m.sample_rate_hz = float(est.sample_rate_hz)
    m.gap_s = float(est.gap_s)
    m.quality = float(est.quality)
    m.valid = bool(est.valid)
    m.age_s = float(est.age_s)
    m.epoch = _u32(est.epoch)
    m.reason = str(est.reason)
    m.rejected_reasons = [str(k) for k, _ in est.rejected_by_reason]
    m.rejected_counts = [_u32(v) for _, v in est.rejected_by_reason]
    return m


def msg_to_heave_estimate(m: HeaveEstimateMsg) -> HeaveEstimate:
    """The message has no phase / coverage / R^2 fields: phase NaN, coverage 1 when valid, and
    the harmonic fraction recomputed as 2 a^2 / H^2 (H the significant amplitude), which is the
    variance share of the fitted sine (a^2 / 2 of std^2 = H^2 / 4)."""
    return HeaveEstimate(
        stamp_s=from_stamp(m.header.stamp), amplitude_m=m.amplitude_m,
        frequency_rad_s=m.frequency_rad_s, period_s=m.period_s, mean_m=m.mean_m,
        phase_rad=math.nan, significant_amplitude_m=m.significant_amplitude_m,
        peak_frequency_rad_s=m.peak_frequency_rad_s, window_s=m.window_s,
        sample_count=int(m.sample_count), rejected_count=int(m.rejected_count),
        rejected_total=int(m.rejected_total), sample_rate_hz=m.sample_rate_hz, gap_s=m.gap_s,
        coverage=1.0 if m.valid else 0.0,
        harmonic_fraction=harmonic_share(m.amplitude_m, m.significant_amplitude_m),
        quality=m.quality, valid=bool(m.valid), reason=m.reason, age_s=m.age_s,
        rejected_by_reason=tuple(zip(m.rejected_reasons, (int(v) for v in m.rejected_counts))),
        epoch=int(m.epoch))


# ---- SeaState ---------------------------------------------------------------------------
def sea_state_to_msg(ss: SeaState, frame_id: str = "") -> SeaStateMsg:
    m = SeaStateMsg()
    m.header.stamp = to_stamp(ss.stamp_s)
    m.header.frame_id = frame_id
    for name, value in ss.message_fields().items():
        if name in ("sample_count", "rejected_count", "segments", "segments_skipped",
                    "realizations"):
            value = _u32(value)
        setattr(m, name, value)
    return m


def msg_to_sea_state(m: SeaStateMsg) -> SeaState:
    """The record the alarm and stability stages need (spectral moments and spectrum omitted:
    m0 from H_s, the extremes' sigma from the basis H_s)."""
    kw = {name: float(getattr(m, name)) for name in _SEA_FLOATS}
    nan = math.nan
    ext = None
    if m.extremes_method:
        ext = TroughExtremes(horizon_s=m.horizon_s, critical_set_down_m=m.critical_set_down_m,
                             sigma_m=m.basis_hs_m / 4.0, zero_crossing_period_s=m.tz_s,
                             bandwidth_q=m.bandwidth_q, exceedances_per_hour=m.exceedances_per_hour,
                             probability_in_horizon=m.exceedance_probability,
                             most_probable_max_trough_m=m.most_probable_max_trough_m,
                             method=m.extremes_method,
                             probability_lower=m.exceedance_probability_lower,
                             probability_upper=m.exceedance_probability_upper,
                             realizations=int(m.realizations))
    return SeaState(stamp_s=from_stamp(m.header.stamp), provisional=bool(m.provisional),
                    sample_count=int(m.sample_count), rejected_count=int(m.rejected_count),
                    segments=int(m.segments), segments_skipped=int(m.segments_skipped),
                    m0_m2=(m.hs_m / 4.0) ** 2, m1_m2_rad_s=nan, m2_m2_rad2_s2=nan,
                    heave_class=HeaveClass(int(m.heave_class)), changing=bool(m.changing),
                    non_stationary=bool(m.non_stationary),
                    valid=bool(m.valid), reason=m.reason,
                    basis_provisional=bool(m.basis_provisional),
                    basis_class=HeaveClass(int(m.basis_class)), extremes=ext,
                    probability_source=m.probability_source, **kw)


# ---- StabilityAssessment ----------------------------------------------------------------
def stability_to_msg(st: StabilityResult, frame_id: str = "") -> StabilityAssessmentMsg:
    m = StabilityAssessmentMsg()
    m.header.stamp = to_stamp(st.stamp_s)
    m.header.frame_id = frame_id
    m.amplitude_m = float(st.amplitude_m)
    m.frequency_rad_s = float(st.frequency_rad_s)
    m.max_multiplier = float(st.max_multiplier)
    m.growth_rate_per_s = float(st.growth_rate_per_s)
    m.stable = bool(st.stable)
    m.amplitude_margin_m = float(st.amplitude_margin_m)
    m.critical_set_down_m = float(st.critical_set_down_m)
    m.static_margin_m = float(st.static_margin_m)
    m.regime = int(st.regime)
    m.map_name = st.map_name
    m.map_fingerprint = st.map_fingerprint
    m.tension_model = st.tension_model
    m.outside_map = bool(st.outside_map)
    m.predicted_max_deflection_m = float(st.predicted_max_deflection_m)
    m.predicted_max_bending_stress_pa = float(st.predicted_max_bending_stress_pa)
    m.predicted_validity_exceeded = bool(st.predicted_validity_exceeded)
    sea_response_into_msg(st.sea_response, m.sea_response)
    return m


_RESPONSE_FLOATS = ("hs_m", "tp_s", "horizon_s", "p_buckling", "p_buckling_lower",
                    "p_buckling_upper", "p_yield", "p_yield_lower", "p_yield_upper",
                    "stress_q50_pa", "stress_q90_pa", "stress_q99_pa")


def sea_response_into_msg(r: SeaResponse | None, m) -> None:
    """Fill riser_msgs/SeaResponse ``m`` (None: STATUS_NONE, every number NaN)."""
    if r is None:
        r = SeaResponse(status=SeaResponseStatus.NONE, hs_m=math.nan, tp_s=math.nan)
    m.status = int(r.status)
    m.status_label = r.status.label
    for name in _RESPONSE_FLOATS:
        setattr(m, name, float(getattr(r, name)))
    m.realizations = _u32(r.realizations)
    m.source = r.source
    m.detail = r.detail


def msg_to_sea_response(m) -> SeaResponse | None:
    """riser_msgs/SeaResponse -> SeaResponse (None for STATUS_NONE without a sea state)."""
    try:
        status = SeaResponseStatus(int(m.status))
    except ValueError:
        status = SeaResponseStatus.FAILED
    if status == SeaResponseStatus.NONE and not m.detail:
        return None
    return SeaResponse(status=status, realizations=int(m.realizations), source=m.source,
                       detail=m.detail, **{n: float(getattr(m, n)) for n in _RESPONSE_FLOATS})


def msg_to_stability(m: StabilityAssessmentMsg) -> StabilityResult:
    return StabilityResult(
        stamp_s=from_stamp(m.header.stamp), amplitude_m=m.amplitude_m,
        frequency_rad_s=m.frequency_rad_s, max_multiplier=m.max_multiplier,
        growth_rate_per_s=m.growth_rate_per_s, stable=bool(m.stable),
        amplitude_margin_m=m.amplitude_margin_m, critical_set_down_m=m.critical_set_down_m,
        static_margin_m=m.static_margin_m, regime=_regime(m.regime), map_name=m.map_name,
        map_fingerprint=m.map_fingerprint, tension_model=m.tension_model,
        outside_map=bool(m.outside_map), predicted_max_deflection_m=m.predicted_max_deflection_m,
        predicted_max_bending_stress_pa=m.predicted_max_bending_stress_pa,
        predicted_validity_exceeded=bool(m.predicted_validity_exceeded),
        sea_response=msg_to_sea_response(m.sea_response))


def _regime(value: int) -> Regime:
    try:
        return Regime(int(value))
    except ValueError:
        return Regime.UNKNOWN


# ---- RiserState -------------------------------------------------------------------------
def state_to_msg(s: RiserStateSummary, frame_id: str = "") -> RiserStateMsg:
    m = RiserStateMsg()
    m.header.stamp = to_stamp(s.stamp_s)
    m.header.frame_id = frame_id
    m.simulated_time_s = float(s.simulated_time_s)
    m.heave_m = float(s.heave_m)
    m.depth_m = np.asarray(s.depth_m, dtype=float)
    m.deflection_m = np.asarray(s.deflection_m, dtype=float)
    m.bending_stress_pa = np.asarray(s.bending_stress_pa, dtype=float)
    m.max_deflection_m = float(s.max_deflection_m)
    m.max_deflection_depth_m = float(s.max_deflection_depth_m)
    m.max_bending_stress_pa = float(s.max_bending_stress_pa)
    m.max_bending_stress_depth_m = float(s.max_bending_stress_depth_m)
    m.peak_deflection_m = float(s.peak_deflection_m)
    m.peak_bending_stress_pa = float(s.peak_bending_stress_pa)
    m.max_slope_squared = float(s.max_slope_squared)
    m.validity_exceeded = bool(s.validity_exceeded)
    m.validity_limit = float(s.validity_limit)
    m.predicted_max_deflection_m = float(s.predicted_max_deflection_m)
    m.predicted_max_bending_stress_pa = float(s.predicted_max_bending_stress_pa)
    m.predicted_regime = int(s.predicted_regime)
    return m


def msg_to_state(m: RiserStateMsg) -> RiserStateSummary:
    return RiserStateSummary(
        stamp_s=from_stamp(m.header.stamp), simulated_time_s=m.simulated_time_s,
        heave_m=m.heave_m, depth_m=np.asarray(m.depth_m, dtype=float),
        deflection_m=np.asarray(m.deflection_m, dtype=float),
        bending_stress_pa=np.asarray(m.bending_stress_pa, dtype=float),
        max_deflection_m=m.max_deflection_m, max_deflection_depth_m=m.max_deflection_depth_m,
        max_bending_stress_pa=m.max_bending_stress_pa,
        max_bending_stress_depth_m=m.max_bending_stress_depth_m,
        peak_deflection_m=m.peak_deflection_m, peak_bending_stress_pa=m.peak_bending_stress_pa,
        max_slope_squared=m.max_slope_squared, validity_exceeded=bool(m.validity_exceeded),
        validity_limit=m.validity_limit,
        predicted_max_deflection_m=m.predicted_max_deflection_m,
        predicted_max_bending_stress_pa=m.predicted_max_bending_stress_pa,
        predicted_regime=_regime(m.predicted_regime))


# ---- Fatigue ----------------------------------------------------------------------------
def fatigue_to_msg(f: FatigueSummary, frame_id: str = "") -> FatigueMsg:
    m = FatigueMsg()
    m.header.stamp = to_stamp(f.stamp_s)
    m.header.frame_id = frame_id
    m.sn_curve = f.sn_curve
    m.stress_concentration_factor = float(f.stress_concentration_factor)
    m.design_fatigue_factor = float(f.design_fatigue_factor)
    m.depth_m = np.asarray(f.depth_m, dtype=float)
    m.damage = np.asarray(f.damage, dtype=float)
    m.damage_rate_per_year = np.asarray(f.damage_rate_per_year, dtype=float)
    m.worst_station = _u32(f.worst_station)
    m.worst_depth_m = float(f.worst_depth_m)
    m.max_damage = float(f.max_damage)
    m.max_damage_rate_per_year = float(f.max_damage_rate_per_year)
    m.remaining_life_years = float(f.remaining_life_years)
    m.counted_time_s = float(f.counted_time_s)
    m.store_path = f.store_path
    return m


def msg_to_fatigue(m: FatigueMsg) -> FatigueSummary:
    return FatigueSummary(
        stamp_s=from_stamp(m.header.stamp), sn_curve=m.sn_curve,
        stress_concentration_factor=m.stress_concentration_factor,
        design_fatigue_factor=m.design_fatigue_factor,
        depth_m=np.asarray(m.depth_m, dtype=float), damage=np.asarray(m.damage, dtype=float),
        damage_rate_per_year=np.asarray(m.damage_rate_per_year, dtype=float),
        worst_station=int(m.worst_station), worst_depth_m=m.worst_depth_m,
        max_damage=m.max_damage, max_damage_rate_per_year=m.max_damage_rate_per_year,
        remaining_life_years=m.remaining_life_years, counted_time_s=m.counted_time_s,
        store_path=m.store_path)


# ---- RegimeAlarm and /diagnostics --------------------------------------------------------
def alarm_to_msg(a: AlarmOutput, frame_id: str = "") -> RegimeAlarmMsg:
    m = RegimeAlarmMsg()
    m.header.stamp = to_stamp(a.stamp_s)
    m.header.frame_id = frame_id
    m.level = int(a.level)
    m.regime = int(a.regime)
    m.regime_label = a.regime_label
    m.amplitude_m = float(a.amplitude_m)
    m.frequency_rad_s = float(a.frequency_rad_s)
    m.max_bending_stress_pa = float(a.max_bending_stress_pa)
    m.yield_stress_pa = float(a.yield_stress_pa)
    m.stress_utilization = float(a.stress_utilization)
    m.max_multiplier = float(a.max_multiplier)
    m.level_since_s = float(a.level_since_s)
    m.reason = a.reason
    return m


def health_to_status(h, name: str, hardware_id: str) -> DiagnosticStatus:
    """monitor.health.Health -> diagnostic_msgs/DiagnosticStatus (level, name, hardware id,
    message, key-values)."""
    return DiagnosticStatus(level=bytes([int(h.level)]), name=name, hardware_id=hardware_id,
                            message=h.message,
                            values=[KeyValue(key=k, value=v) for k, v in h.values])


# ---- MarkerArray ------------------------------------------------------------------------
def _stress_colour(util: float) -> ColorRGBA:
    """Green (0) -> yellow (0.5) -> red (>= 1 of yield)."""
    u = float(np.clip(util, 0.0, 1.0)) if math.isfinite(util) else 0.0
    return ColorRGBA(r=min(1.0, 2.0 * u), g=min(1.0, 2.0 * (1.0 - u)), b=0.0, a=1.0)


def state_to_markers(s: RiserStateSummary, yield_stress_pa: float, frame_id: str,
                     stamp=None, deflection_scale: float = 1.0) -> MarkerArray:
    """The riser as a LINE_STRIP in the x-z plane (x = deflection x scale, z = -depth, m),
    each vertex coloured by |sigma_b| / sigma_y, plus a text marker with the maxima."""
    line = Marker()
    line.header.frame_id = frame_id
    line.header.stamp = stamp if stamp is not None else to_stamp(s.stamp_s)
    line.ns = "riser"
    line.id = 0
    line.type = Marker.LINE_STRIP
    line.action = Marker.ADD
    line.pose.orientation.w = 1.0
    line.scale.x = 2.0
    depth = np.asarray(s.depth_m, dtype=float)
    w = np.asarray(s.deflection_m, dtype=float) * deflection_scale
    util = np.abs(np.asarray(s.bending_stress_pa, dtype=float)) / yield_stress_pa
    line.points = [Point(x=float(x), y=0.0, z=float(-d)) for x, d in zip(w, depth)]
    line.colors = [_stress_colour(u) for u in util]
    line.color = _stress_colour(float(util.max()) if util.size else 0.0)
    text = Marker()
    text.header = line.header
    text.ns = "riser"
    text.id = 1
    text.type = Marker.TEXT_VIEW_FACING
    text.action = Marker.ADD
    text.pose.orientation.w = 1.0
    text.pose.position.x = 50.0
    text.scale.z = 40.0
    text.color = ColorRGBA(r=1.0, g=1.0, b=1.0, a=1.0)
    text.text = (f"max |w| {s.max_deflection_m:.2f} m at {s.max_deflection_depth_m:.0f} m, "
                 f"max sigma_b {s.max_bending_stress_pa / 1e6:.0f} MPa")
    return MarkerArray(markers=[line, text])


# ---- AlarmState (ISA-18.2 alarm handling, issue 16) ------------------------------------------
def alarm_state_to_msg(r: AlarmStateRecord, frame_id: str = "") -> AlarmStateMsg:
    m = AlarmStateMsg()
    m.header.stamp = to_stamp(r.stamp_s)
    m.header.frame_id = frame_id
    m.state = int(r.state)
    m.state_label = r.state_label
    m.level = int(r.level)
    m.active = bool(r.active)
    m.acknowledged_level = int(r.acknowledged_level)
    m.acknowledged_by = r.acknowledged_by
    m.acknowledged_at_s = float(r.acknowledged_at_s)
    m.state_since_s = float(r.state_since_s)
    m.shelved_until_s = float(r.shelved_until_s)
    m.reason = r.reason
    m.last_action = r.last_action
    return m


def msg_to_alarm_state(m: AlarmStateMsg) -> AlarmStateRecord:
    return AlarmStateRecord(
        stamp_s=from_stamp(m.header.stamp), state=AlarmState(m.state), level=AlarmLevel(m.level),
        active=bool(m.active), acknowledged_level=AlarmLevel(m.acknowledged_level),
        acknowledged_by=m.acknowledged_by, acknowledged_at_s=m.acknowledged_at_s,
        state_since_s=m.state_since_s, shelved_until_s=m.shelved_until_s, reason=m.reason,
        last_action=m.last_action)


def msg_to_alarm(m: RegimeAlarmMsg) -> AlarmOutput:
    """riser_msgs/RegimeAlarm -> AlarmOutput (raw_level: the published level, the raw one is
    not in the message)."""
    return AlarmOutput(
        stamp_s=from_stamp(m.header.stamp), level=AlarmLevel(m.level), regime=_regime(m.regime),
        regime_label=m.regime_label, amplitude_m=m.amplitude_m, frequency_rad_s=m.frequency_rad_s,
        max_bending_stress_pa=m.max_bending_stress_pa, yield_stress_pa=m.yield_stress_pa,
        stress_utilization=m.stress_utilization, max_multiplier=m.max_multiplier,
        level_since_s=m.level_since_s, reason=m.reason, raw_level=AlarmLevel(m.level))
