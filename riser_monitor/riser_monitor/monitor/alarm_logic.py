"""Operator alarm: combining estimate, stability and simulated state, with hysteresis and STALE.

Level policy (raw level of one update, highest rule wins; docs/nodes.md repeats it):

* STALE    no heave estimate yet, the newest heave sample older than ``stale_after_s``, or the
           estimate not valid / of quality below ``min_quality``: nothing trustworthy to judge.
* CRITICAL stress utilization sigma / sigma_y >= ``critical_utilization`` (1.0: yield, paper
           section 5), or regime STATIC_BUCKLING, or the simulated riser is NOW beyond the
           small-rotation model ((dw/dz)^2 > 0.2, section 4.1: the paper plots such points
           beyond yield, 5e8 Pa).
* ALARM    local dynamic buckling predicted (sub- or super-critical, sections 4.3-4.4: "a real
           threat for the riser"), or utilization > ``alarm_utilization`` (0.5).
* WARN     straight riser unstable (classical parametric resonance: low stress, section 5),
           or a stable point closer than ``warn_amplitude_margin_m`` to an instability boundary
           along a, or a static margin below ``warn_static_margin_m`` (set-down near or past
           the static critical set-down), or utilization > ``warn_utilization``, or the heave
           point outside the map (answer from its edge) or regime UNKNOWN.
* OK       otherwise (Floquet-stable, margins comfortable, low stress).

Governing stress: the largest of the look-ahead's predicted equilibrium stress and the
simulated maximum stress over the last ``stress_memory_s`` of data time.

Hysteresis: a HIGHER raw level must persist ``rise_updates`` consecutive updates and
``rise_hold_s`` seconds before the output rises (to the lowest level seen during that run);
a LOWER raw level must persist ``fall_updates`` updates and ``fall_hold_s`` seconds (falling is
slower) before it falls (to the highest level seen during that run).  STALE is entered and left
without hysteresis: its detection already waited ``stale_after_s``, and any judged level is
more informative than STALE.  All times are data (message-stamp) times, so the logic is
deterministic and replays identically offline.
"""
from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass

from ..settings import setting, validate_fields
from .records import AlarmOutput, HeaveEstimate, RiserStateSummary, StabilityResult
from ..physics.model.regime import AlarmLevel, Regime

_LOCAL_BUCKLING = (Regime.SUBCRITICAL_LOCAL_BUCKLING, Regime.SUPERCRITICAL_LOCAL_BUCKLING)


@dataclass(frozen=True, kw_only=True)
class AlarmPolicy:
    """Thresholds and hysteresis of the alarm (SI units)."""

    warn_utilization: float = setting(0.25, unit="-", minimum=0.0, exclusive_minimum=True,
                                      description="stress utilization above which WARN")
    alarm_utilization: float = setting(0.5, unit="-", minimum=0.0, exclusive_minimum=True,
                                       description="stress utilization above which ALARM")
    critical_utilization: float = setting(1.0, unit="-", minimum=0.0, exclusive_minimum=True,
                                          description="stress utilization at which CRITICAL")
    warn_amplitude_margin_m: float = setting(
        0.25, unit="m", minimum=0.0,
        description="WARN when a stable point is closer than this to a boundary")
    warn_static_margin_m: float = setting(
        0.25, unit="m", minimum=0.0, description="WARN when the static buckling margin is below this")
    min_quality: float = setting(0.3, unit="-", minimum=0.0, maximum=1.0,
                                 description="heave quality below which STALE")
    stale_after_s: float = setting(5.0, unit="s", minimum=0.0, exclusive_minimum=True,
                                   description="no heave for this long -> STALE")
    stress_memory_s: float = setting(120.0, unit="s", minimum=0.0, exclusive_minimum=True,
                                     description="window of the simulated max stress")
    rise_updates: int = setting(2, unit="-", integer=True, minimum=1,
                                description="updates a higher level must persist before the "
                                "alarm rises")
    rise_hold_s: float = setting(0.0, unit="s", minimum=0.0,
                                 description="seconds a higher level must persist before the "
                                 "alarm rises")
    fall_updates: int = setting(5, unit="-", integer=True, minimum=1,
                                description="updates a lower level must persist before the "
                                "alarm falls")
    fall_hold_s: float = setting(30.0, unit="s", minimum=0.0,
                                 description="seconds a lower level must persist before the "
                                 "alarm falls")

    def __post_init__(self):
        validate_fields(self)
        if not self.warn_utilization <= self.alarm_utilization < self.critical_utilization:
            raise ValueError("need warn_utilization <= alarm_utilization < critical_utilization")


@dataclass(frozen=True)
class Verdict:
    """Raw (pre-hysteresis) judgement of one update."""

    level: AlarmLevel
    regime: Regime
    reason: str
    amplitude_m: float = math.nan
    frequency_rad_s: float = math.nan
    max_bending_stress_pa: float = math.nan
    stress_utilization: float = math.nan
    max_multiplier: float = math.nan


def judge(policy: AlarmPolicy, yield_stress_pa: float, now_s: float,
          estimate: HeaveEstimate | None, stability: StabilityResult | None,
          state: RiserStateSummary | None, simulated_stress_pa: float = math.nan,
          last_heave_s: float = math.nan) -> Verdict:
    """The raw level for one update (policy in the module docstring)."""
    if estimate is None:
        return Verdict(AlarmLevel.STALE, Regime.UNKNOWN, "no heave estimate yet")
    age = now_s - last_heave_s if math.isfinite(last_heave_s) else now_s - estimate.stamp_s
    if age > policy.stale_after_s:
        return Verdict(AlarmLevel.STALE, Regime.UNKNOWN, f"no heave for {age:.1f} s")
    if not estimate.valid:
        why = estimate.reason or (f"{estimate.sample_count} samples in the window, quality "
                                  f"{estimate.quality:.2f}")
        return Verdict(AlarmLevel.STALE, Regime.UNKNOWN, f"heave estimate not valid yet ({why})")
    if estimate.quality < policy.min_quality:
        return Verdict(AlarmLevel.STALE, Regime.UNKNOWN,
                       f"heave quality {estimate.quality:.2f} < {policy.min_quality:.2f}")
    if stability is None:
        return Verdict(AlarmLevel.STALE, Regime.UNKNOWN, "no stability assessment yet",
                       estimate.amplitude_m, estimate.frequency_rad_s)

    # the regime is decided once, by the stability stage (equilibrium map or Floquet + static
    # margin, static override included); the look-ahead stress comes from the same lookup, or
    # from the simulator's forward run
    regime = stability.regime
    predicted = stability.predicted_max_bending_stress_pa
    validity = False
    if state is not None:
        predicted = max((p for p in (predicted, state.predicted_max_bending_stress_pa)
                         if math.isfinite(p)), default=math.nan)
        # NOW beyond the small-rotation limit (the message's validity_exceeded is sticky since
        # start and would latch the alarm forever after one excursion)
        validity = bool(state.max_slope_squared > state.validity_limit)
    stresses = [s for s in (predicted, simulated_stress_pa) if math.isfinite(s)]
    stress = max(stresses) if stresses else math.nan
    util = stress / yield_stress_pa if math.isfinite(stress) else math.nan
    a, om, mult = stability.amplitude_m, stability.frequency_rad_s, stability.max_multiplier

    def v(level, reason):
        return Verdict(level, regime, reason, a, om, stress, util, mult)

    if math.isfinite(util) and util >= policy.critical_utilization:
        return v(AlarmLevel.CRITICAL, f"bending stress {stress / 1e6:.0f} MPa at or beyond "
                 f"yield ({util:.2f} of sigma_y)")
    if regime == Regime.STATIC_BUCKLING:
        return v(AlarmLevel.CRITICAL, f"static buckling: set-down {a:.2f} m beyond critical "
                 f"{stability.critical_set_down_m:.2f} m at quasi-static heave")
    if validity:
        return v(AlarmLevel.CRITICAL, "simulated rotation (dw/dz)^2 beyond the model's "
                 "small-rotation limit")
    if regime in _LOCAL_BUCKLING:
        return v(AlarmLevel.ALARM, f"{regime.label.replace('_', ' ')} predicted "
                 f"(a {a:.2f} m, Omega {om:.2f} rad/s)")
    if math.isfinite(util) and util > policy.alarm_utilization:
        return v(AlarmLevel.ALARM, f"bending stress {util:.2f} of yield")
    if not stability.stable:
        return v(AlarmLevel.WARN, f"straight riser unstable (multiplier {mult:.3f}): "
                 f"{regime.label.replace('_', ' ')}")
    if stability.static_margin_m < policy.warn_static_margin_m:
        return v(AlarmLevel.WARN, f"static buckling margin {stability.static_margin_m:.2f} m")
    if (math.isfinite(stability.amplitude_margin_m)
            and stability.amplitude_margin_m < policy.warn_amplitude_margin_m):
        return v(AlarmLevel.WARN, f"{stability.amplitude_margin_m:.2f} m from an instability "
                 "boundary")
    if math.isfinite(util) and util > policy.warn_utilization:
        return v(AlarmLevel.WARN, f"bending stress {util:.2f} of yield")
    if stability.outside_map or regime == Regime.UNKNOWN:
        return v(AlarmLevel.WARN, "heave point outside the stability map")
    return v(AlarmLevel.OK, f"stable (multiplier {mult:.3f})")


class AlarmLogic:
    """Stateful alarm: remembers the inputs, applies the policy and the hysteresis."""

    def __init__(self, policy: AlarmPolicy, yield_stress_pa: float):
        self.policy = policy
        self.yield_stress_pa = float(yield_stress_pa)
        self.estimate: HeaveEstimate | None = None
        self.stability: StabilityResult | None = None
        self.state: RiserStateSummary | None = None
        self.last_heave_s = math.nan
        self._stress = deque()                      # (stamp, max stress) of simulated states
        self.level = AlarmLevel.STALE
        self.level_since_s = math.nan
        self._pending: list = []                    # [(stamp, raw level)] run of a different level
        self.last_verdict: Verdict | None = None

    # ---- inputs ----------------------------------------------------------------
    def on_heave(self, stamp_s: float) -> None:
        if math.isfinite(stamp_s):
            self.last_heave_s = stamp_s if not math.isfinite(self.last_heave_s) else max(
                self.last_heave_s, stamp_s)

    def on_estimate(self, est: HeaveEstimate) -> None:
        self.estimate = est
        if est.sample_count > 0:
            self.on_heave(est.stamp_s)

    def on_stability(self, st: StabilityResult) -> None:
        self.stability = st

    def on_state(self, state: RiserStateSummary) -> None:
        self.state = state
        self._stress.append((state.stamp_s, state.max_bending_stress_pa))
        while self._stress and self._stress[0][0] < state.stamp_s - self.policy.stress_memory_s:
            self._stress.popleft()

    def simulated_stress_pa(self) -> float:
        vals = [s for _, s in self._stress if math.isfinite(s)]
        return max(vals) if vals else math.nan

    # ---- evaluation ------------------------------------------------------------
    def update(self, now_s: float) -> AlarmOutput:
        """Judge the current inputs at data time ``now_s`` and apply the hysteresis."""
        p = self.policy
        verdict = judge(p, self.yield_stress_pa, now_s, self.estimate, self.stability, self.state,
                        self.simulated_stress_pa(), self.last_heave_s)
        self.last_verdict = verdict
        raw = verdict.level
        if not math.isfinite(self.level_since_s):
            self.level_since_s = now_s
        if raw == self.level:
            self._pending = []
        elif raw == AlarmLevel.STALE or self.level == AlarmLevel.STALE:
            self._set(raw, now_s)
        else:
            rising = raw > self.level
            if self._pending and (self._pending[-1][1] > self.level) != rising:
                self._pending = []
            self._pending.append((now_s, raw))
            need_n, need_s = (p.rise_updates, p.rise_hold_s) if rising else (
                p.fall_updates, p.fall_hold_s)
            held = now_s - self._pending[0][0]
            if len(self._pending) >= need_n and held >= need_s:
                levels = [lv for _, lv in self._pending]
                self._set(min(levels) if rising else max(levels), now_s)
        return AlarmOutput(
            stamp_s=now_s, level=self.level, regime=verdict.regime,
            regime_label=verdict.regime.label, amplitude_m=verdict.amplitude_m,
            frequency_rad_s=verdict.frequency_rad_s,
            max_bending_stress_pa=verdict.max_bending_stress_pa,
            yield_stress_pa=self.yield_stress_pa, stress_utilization=verdict.stress_utilization,
            max_multiplier=verdict.max_multiplier, level_since_s=now_s - self.level_since_s,
            reason=verdict.reason if raw == self.level else
            f"{verdict.reason} (raw {raw.name}, held at {self.level.name} by hysteresis)",
            raw_level=raw)

    def _set(self, level: AlarmLevel, now_s: float) -> None:
        if level != self.level:
            self.level = level
            self.level_since_s = now_s
        self._pending = []


#: diagnostic_msgs/DiagnosticStatus levels (OK=0, WARN=1, ERROR=2, STALE=3) for each alarm level
DIAGNOSTIC_LEVEL = {AlarmLevel.OK: 0, AlarmLevel.WARN: 1, AlarmLevel.ALARM: 2,
                    AlarmLevel.CRITICAL: 2, AlarmLevel.STALE: 3}
