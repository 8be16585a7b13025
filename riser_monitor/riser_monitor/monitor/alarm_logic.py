"""Operator alarm: combining estimate, stability and simulated state, with hysteresis and STALE.

Level policy (raw level of one update, highest rule wins; docs/nodes.md repeats it):

* STALE    no heave estimate yet, the newest heave sample older than ``stale_after_s``, or the
           estimate not valid / of quality below ``min_quality``: nothing trustworthy to judge;
           or valid estimates keep coming (two or more, spanning more than ``stale_after_s``)
           without a stability assessment for them: the stability stage is silent, and its last
           verdict is not repeated as if it were current (the simulated stress still raises
           CRITICAL at yield).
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
           point outside the map (answer from its edge) or regime UNKNOWN, or the fatigue
           damage rate at the current sea state above
           ``warn_fatigue_rate_per_year`` (riser/fatigue, monitor/fatigue.py).
* OK       otherwise (Floquet-stable, margins comfortable, low stress).

Random sea (the sea state's basis class is NARROW_BAND or BROAD_BAND, monitor/sea_state.py;
a HARMONIC sea, or no sea-state estimate, is judged by the rules above exactly as before):
the verdict rests on the sea state's basis (the standard record, replaced only when a new one
disagrees beyond its confidence interval) and its short-term extremes of the set-down
(physics/model/extremes.py), ``p = P(deepest trough deeper than a_cr within T)``:

* CRITICAL stress utilization >= ``critical_utilization`` or the simulated riser NOW beyond
           the small-rotation model (as above: the live simulation on the measured heave);
           static buckling (narrow-band, harmonic-equivalent point below the map).
* ALARM    ``p >= alarm_probability`` (0.1): troughs beyond the critical set-down, the
           necessary condition of local dynamic buckling, are to be expected in T (regime
           local dynamic buckling: super-critical for a narrow-band sea whose harmonic
           equivalent (H_s/2, omega_p) is Floquet-unstable above 0.5 rad/s, else
           sub-critical), or utilization > ``alarm_utilization``.
* WARN     ``p >= warn_probability`` (0.01); local-buckling events of the response that have
           no teeth (``minor_events``: the static criterion and P(yield) below
           ``alarm_probability``, the 99 % max stress below ``warn_utilization``: the
           extensible riser's short riding waves); a narrow-band sea whose harmonic-equivalent point
           is Floquet-unstable (regime parametric resonance, "harmonic equivalent");
           utilization > ``warn_utilization``; a narrow-band equivalent point outside the map.
* OK       otherwise.

Where ``p`` comes from (:func:`random_sea_probability`, the ``probability_source`` seam of
issue 10): the static criterion above until the stability stage's random-heave response
(issue 11, monitor/sea_response.py: the riser's random-heave map, or an on-demand ensemble of
the sea state's basis) answers; then ``p = max(P(local-buckling event within T), P(max
sigma_b > sigma_y within T))`` of that response, T its own horizon (600 s in the shipped
maps), and the regime is local dynamic buckling when P(local-buckling event) alone reaches
``alarm_probability``.  While an on-demand ensemble runs the verdict stays on the static
criterion and says "response computing"; the reason always names the source.

The governing stress of a random sea is the simulated one only (the equilibrium map's
prediction at the harmonic equivalent is not a random-sea prediction).  The reason says what
the verdict rests on (e.g. "troughs beyond a_cr 3.21 m expected every 4.2 min; P(3 h) =
1.00"), and "provisional" while the record is shorter than the standard one.

Governing stress: the largest of the look-ahead's predicted equilibrium stress and the
simulated maximum stress over the last ``stress_memory_s`` of data time.

Hysteresis: a HIGHER raw level must persist ``rise_updates`` consecutive updates and
``rise_hold_s`` seconds before the output rises (to the lowest level seen during that run);
a LOWER raw level must persist ``fall_updates`` updates and ``fall_hold_s`` seconds (falling is
slower) before it falls (to the highest level seen during that run).  STALE is entered and left
without hysteresis: its detection already waited ``stale_after_s``, and any judged level is
more informative than STALE.  All times are data (message-stamp) times, so the logic is
deterministic and replays identically offline.

STALE is a state, not a flicker: it is entered at once (``stale_after_s`` after the newest
ACCEPTED sample, on the data clock: the largest data time seen, so a late update carrying an
old stamp cannot make the heave look fresh again), and left only after
``stale_exit_updates`` consecutive judged (non-STALE) updates, all after a heave sample newer
than the one that was last when STALE began (the first judgement after start-up needs one).  Its reason names the cause: no estimate yet, no
heave for how long, rejected stamps, an input fault found on the ROS graph (``input_faults``:
the wrong message type, two heave sources), or a not-yet-valid estimate.  A screening
discontinuity (``HeaveEstimate.epoch``: a level step, a clock jump) re-bases the clock.
"""
from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass

from ..settings import setting, validate_fields
from .assessment import SUBCRITICAL_MAX_FREQUENCY_RAD_S
from .records import AlarmOutput, HeaveEstimate, RiserStateSummary, StabilityResult
from .records import SeaResponseStatus
from .sea_state import HeaveClass, SeaState
from ..physics.model.regime import AlarmLevel, Regime

_LOCAL_BUCKLING = (Regime.SUBCRITICAL_LOCAL_BUCKLING, Regime.SUPERCRITICAL_LOCAL_BUCKLING)


@dataclass(frozen=True, kw_only=True)
class AlarmPolicy:
    """Thresholds and hysteresis of the alarm (SI units)."""

    warn_utilization: float = setting(0.25, unit="-", tunable=True,
        minimum=0.0, exclusive_minimum=True, description="stress utilization above which WARN")
    alarm_utilization: float = setting(0.5, unit="-", tunable=True,
        minimum=0.0, exclusive_minimum=True, description="stress utilization above which ALARM")
    critical_utilization: float = setting(1.0, unit="-", tunable=True,
        minimum=0.0, exclusive_minimum=True, description="stress utilization at which CRITICAL")
    warn_amplitude_margin_m: float = setting(
        0.25, unit="m", tunable=True, minimum=0.0,
        description="WARN when a stable point is closer than this to a boundary")
    warn_static_margin_m: float = setting(
        0.25, unit="m", tunable=True, minimum=0.0,
        description="WARN when the static buckling margin is below this")
    min_quality: float = setting(0.3, unit="-", tunable=True, minimum=0.0, maximum=1.0,
                                 description="heave quality below which STALE")
    stale_after_s: float = setting(5.0, unit="s", tunable=True, minimum=0.0, exclusive_minimum=True,
                                   description="no heave for this long -> STALE")
    stress_memory_s: float = setting(120.0, unit="s", minimum=0.0, exclusive_minimum=True,
                                     description="window of the simulated max stress")
    rise_updates: int = setting(2, unit="-", tunable=True, integer=True, minimum=1,
                                description="updates a higher level must persist before the "
                                "alarm rises")
    rise_hold_s: float = setting(0.0, unit="s", tunable=True, minimum=0.0,
                                 description="seconds a higher level must persist before the "
                                 "alarm rises")
    fall_updates: int = setting(5, unit="-", tunable=True, integer=True, minimum=1,
                                description="updates a lower level must persist before the "
                                "alarm falls")
    fall_hold_s: float = setting(30.0, unit="s", tunable=True, minimum=0.0,
                                 description="seconds a lower level must persist before the "
                                 "alarm falls")
    warn_probability: float = setting(
        0.01, unit="-", tunable=True, minimum=0.0, exclusive_minimum=True, maximum=1.0,
        description="random sea: P(trough deeper than a_cr within T) for WARN")
    alarm_probability: float = setting(
        0.1, unit="-", tunable=True, minimum=0.0, exclusive_minimum=True, maximum=1.0,
        description="random sea: P(trough deeper than a_cr within T) for ALARM")
    stale_exit_updates: int = setting(3, unit="-", tunable=True, integer=True, minimum=1,
                                      description="judged updates on fresh heave needed to leave "
                                      "STALE")
    warn_fatigue_rate_per_year: float = setting(
        1.0, unit="1/year", tunable=True, minimum=0.0, exclusive_minimum=True,
        description="fatigue damage rate above which WARN (a sea state that spends the whole "
        "Miner capacity, D = 1, within a year)")

    def __post_init__(self):
        validate_fields(self)
        if not self.warn_utilization <= self.alarm_utilization < self.critical_utilization:
            raise ValueError("need warn_utilization <= alarm_utilization < critical_utilization")
        if not self.warn_probability <= self.alarm_probability < 1.0:
            raise ValueError("need 0 < warn_probability <= alarm_probability < 1, got "
                             f"{self.warn_probability!r}, {self.alarm_probability!r}")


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
    probability_source: str = ""      # random sea: "static_criterion", a map name, "on-demand ensemble"


def judge(policy: AlarmPolicy, yield_stress_pa: float, now_s: float,
          estimate: HeaveEstimate | None, stability: StabilityResult | None,
          state: RiserStateSummary | None, simulated_stress_pa: float = math.nan,
          last_heave_s: float = math.nan, input_faults: tuple = (), fatigue=None,
          sea_state: SeaState | None = None, stability_lag_s: float = 0.0) -> Verdict:
    """The raw level for one update (policy in the module docstring).  ``stability_lag_s``: how
    far valid estimates have run ahead of the newest stability assessment (``AlarmLogic``)."""
    if input_faults:
        return Verdict(AlarmLevel.STALE, Regime.UNKNOWN, "; ".join(input_faults))
    if estimate is None:
        return Verdict(AlarmLevel.STALE, Regime.UNKNOWN, "no heave estimate yet")
    age = now_s - last_heave_s if math.isfinite(last_heave_s) else now_s - estimate.stamp_s
    if age > policy.stale_after_s:
        why = f"no heave for {age:.1f} s"
        marks = [estimate.reason.index(m) for m in ("sensor:", "stamps:")
                 if estimate.reason and m in estimate.reason]
        if marks:
            why += " (" + estimate.reason[min(marks):] + ")"
        return Verdict(AlarmLevel.STALE, Regime.UNKNOWN, why)
    if not estimate.valid:
        why = estimate.reason or (f"{estimate.sample_count} samples in the window, quality "
                                  f"{estimate.quality:.2f}")
        return Verdict(AlarmLevel.STALE, Regime.UNKNOWN, f"heave estimate not valid yet ({why})")
    if estimate.quality < policy.min_quality:
        return Verdict(AlarmLevel.STALE, Regime.UNKNOWN,
                       f"heave quality {estimate.quality:.2f} < {policy.min_quality:.2f}")
    if stability is not None and stability_lag_s > policy.stale_after_s:
        util = simulated_stress_pa / yield_stress_pa if math.isfinite(simulated_stress_pa) else math.nan
        silent = f"no stability assessment for {stability_lag_s:.1f} s of valid estimates"
        if math.isfinite(util) and util >= policy.critical_utilization:
            return Verdict(AlarmLevel.CRITICAL, Regime.UNKNOWN,
                           f"simulated bending stress {simulated_stress_pa / 1e6:.0f} MPa at or "
                           f"beyond yield ({util:.2f} of sigma_y; {silent})",
                           estimate.amplitude_m, estimate.frequency_rad_s, simulated_stress_pa, util)
        return Verdict(AlarmLevel.STALE, Regime.UNKNOWN, f"{silent}: the stability stage is silent",
                       estimate.amplitude_m, estimate.frequency_rad_s)
    if is_random_sea(sea_state):
        return judge_random_sea(policy, yield_stress_pa, sea_state, stability, state,
                                simulated_stress_pa, fatigue)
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
    rate = fatigue.max_damage_rate_per_year if fatigue is not None else math.nan
    if math.isfinite(rate) and rate > policy.warn_fatigue_rate_per_year:
        return v(AlarmLevel.WARN, f"fatigue damage rate {rate:.3g}/year at {fatigue.worst_depth_m:.0f} m"
                 f" (remaining life {fatigue.remaining_life_years:.3g} years with DFF "
                 f"{fatigue.design_fatigue_factor:g})")
    if stability.outside_map or regime == Regime.UNKNOWN:
        return v(AlarmLevel.WARN, "heave point outside the stability map")
    return v(AlarmLevel.OK, f"stable (multiplier {mult:.3f})")


def is_random_sea(sea_state: SeaState | None) -> bool:
    """True when the sea state's verdict basis is a random (narrow- or broad-band) sea."""
    return (sea_state is not None and sea_state.valid and sea_state.extremes is not None
            and sea_state.basis_class in (HeaveClass.NARROW_BAND, HeaveClass.BROAD_BAND))


def random_sea_probability(sea_state: SeaState, stability: StabilityResult | None
                           ) -> tuple[float, float, str, str]:
    """(p for the thresholds, P(local-buckling event), source, words) of a random sea.

    The static criterion (P(deepest trough beyond a_cr within T) of the set-down extremes,
    monitor/sea_state.py) until the stability result's random-heave response has answered
    (map or on-demand ensemble); then ``max(P(event), P(yield))`` within that response's T.
    """
    ext = sea_state.extremes
    p = ext.probability_in_horizon
    every = ext.minutes_between_exceedances
    hours = ext.horizon_s / 3600.0
    troughs = (f"troughs beyond a_cr {ext.critical_set_down_m:.2f} m expected every "
               f"{every:.1f} min; P({hours:g} h) = {p:.2f}" if math.isfinite(every) and every < 1e5
               else f"P(trough beyond a_cr {ext.critical_set_down_m:.2f} m in {hours:g} h) = "
               f"{p:.2g}")
    r = stability.sea_response if stability is not None else None
    if r is None or r.status == SeaResponseStatus.NONE:
        return p, p, sea_state.probability_source or "static_criterion", troughs
    if not r.answered:
        why = ("response computing" if r.status == SeaResponseStatus.COMPUTING else
               f"no random-heave response ({r.status.label})")
        return p, p, "static_criterion", f"{troughs}; {why}: {r.detail}; static criterion meanwhile"
    t = r.horizon_s
    within = f"{t / 60.0:g} min" if t < 3600.0 else f"{t / 3600.0:g} h"
    pb = r.p_buckling
    words = (f"P(local buckling within {within}) = {pb:.2f} [{r.p_buckling_lower:.2f}, "
             f"{r.p_buckling_upper:.2f}], P(stress > yield) = {r.p_yield:.2f} "
             f"[{r.p_yield_lower:.2f}, {r.p_yield_upper:.2f}], max stress median "
             f"{r.stress_q50_pa / 1e6:.3g} MPa, 99 % {r.stress_q99_pa / 1e6:.3g} MPa "
             f"({r.source}, R = {r.realizations}); static criterion: {troughs}")
    return max(pb, r.p_yield), pb, r.source, words


def minor_events(policy: AlarmPolicy, yield_stress_pa: float, sea_state: SeaState,
                 stability: StabilityResult | None, p_event: float) -> bool:
    """Local-buckling events of the random-heave response that are an early warning only.

    The event criterion (physics/nonlinear/ensemble.py) is the harmonic classifier's applied
    to each zero-crossing wave at the wave's own frequency.  For the extensible riser the
    tension fluctuation of a short riding wave is amplified toward the bed near the first
    axial resonance (g(L, omega) = 4-5 at 3-4 rad/s), so troughs of 0.6-0.7 m meet criteria
    (a) and (b) there: the shipped map gives P(event) 0.9 at H_s 2.5 m, T_p 5 s with a median
    max stress of 44 MPa, and a 1.5 m sea at T_p 6.3 s read ALARM "local dynamic buckling
    possible" with a 99 % max stress of 21 MPa (2026-12-24).  Such events are not ALARM when
    all of these hold: P(event) reaches ``alarm_probability``; the static criterion (troughs
    deeper than the static a_cr within its horizon) stays below ``alarm_probability``; the
    response's 99 % max stress stays below ``warn_utilization`` of yield; P(yield) stays
    below ``alarm_probability``.  The verdict is then WARN, saying so."""
    r = stability.sea_response if stability is not None else None
    if r is None or not r.answered or not p_event >= policy.alarm_probability:
        return False
    p_static = sea_state.extremes.probability_in_horizon
    return (math.isfinite(r.stress_q99_pa)
            and r.stress_q99_pa < policy.warn_utilization * yield_stress_pa
            and math.isfinite(p_static) and p_static < policy.alarm_probability
            and not r.p_yield >= policy.alarm_probability)


def judge_random_sea(policy: AlarmPolicy, yield_stress_pa: float, sea_state: SeaState,
                     stability: StabilityResult | None, state: RiserStateSummary | None,
                     simulated_stress_pa: float = math.nan, fatigue=None) -> Verdict:
    """The raw level of a random sea (policy in the module docstring)."""
    p, p_event, source, troughs = random_sea_probability(sea_state, stability)
    minor = minor_events(policy, yield_stress_pa, sea_state, stability, p_event)
    if minor:
        # events without teeth: not the ALARM of local buckling (the early warning below)
        r = stability.sea_response
        p, p_event = (r.p_yield if math.isfinite(r.p_yield) else 0.0), 0.0
    narrow = sea_state.basis_class == HeaveClass.NARROW_BAND
    # the harmonic-equivalent Floquet point counts for a narrow-band sea only
    eq = stability if (narrow and stability is not None) else None
    a = sea_state.significant_amplitude_m
    om = sea_state.basis_peak_frequency_rad_s
    mult = eq.max_multiplier if eq is not None else math.nan
    stress = simulated_stress_pa
    util = stress / yield_stress_pa if math.isfinite(stress) else math.nan
    validity = bool(state is not None and state.max_slope_squared > state.validity_limit)
    kind = f"{sea_state.basis_class.label.replace('_', '-')} sea, H_s {sea_state.basis_hs_m:.2f} m, " \
        f"T_p {sea_state.basis_tp_s:.1f} s"
    tag = f"{kind}{', provisional' if sea_state.basis_provisional else ''}"
    if p_event >= policy.alarm_probability:
        supercritical = (eq is not None and not eq.stable and math.isfinite(om)
                         and om > SUBCRITICAL_MAX_FREQUENCY_RAD_S)
        regime = (Regime.SUPERCRITICAL_LOCAL_BUCKLING if supercritical
                  else Regime.SUBCRITICAL_LOCAL_BUCKLING)
    elif eq is not None and not eq.stable:
        regime = Regime.PARAMETRIC_RESONANCE
    else:
        regime = Regime.STABLE
    if eq is not None and eq.regime == Regime.STATIC_BUCKLING and p_event >= policy.alarm_probability:
        regime = Regime.STATIC_BUCKLING

    def v(level, reason):
        return Verdict(level, regime, f"{reason} ({tag})", a, om, stress, util, mult, source)

    if math.isfinite(util) and util >= policy.critical_utilization:
        return v(AlarmLevel.CRITICAL, f"simulated bending stress {stress / 1e6:.0f} MPa at or "
                 f"beyond yield ({util:.2f} of sigma_y)")
    if regime == Regime.STATIC_BUCKLING:
        return v(AlarmLevel.CRITICAL, f"static buckling at quasi-static heave: {troughs}")
    if validity:
        return v(AlarmLevel.CRITICAL, "simulated rotation (dw/dz)^2 beyond the model's "
                 "small-rotation limit")
    if p >= policy.alarm_probability:
        what = ("local dynamic buckling possible" if p_event >= policy.alarm_probability
                else "bending stress beyond yield possible")
        return v(AlarmLevel.ALARM, f"{what}: {troughs}")
    if math.isfinite(util) and util > policy.alarm_utilization:
        return v(AlarmLevel.ALARM, f"simulated bending stress {util:.2f} of yield")
    if minor:
        return v(AlarmLevel.WARN, f"local-buckling criterion met in {r.p_buckling:.2f} of the "
                 f"realizations, with troughs above a_cr and a small response (99 % max stress "
                 f"{r.stress_q99_pa / 1e6:.3g} MPa < {policy.warn_utilization:g} of sigma_y): an "
                 f"early warning, not local buckling: {troughs}")
    if p >= policy.warn_probability:
        return v(AlarmLevel.WARN, troughs)
    if regime == Regime.PARAMETRIC_RESONANCE:
        return v(AlarmLevel.WARN, f"harmonic equivalent (H_s/2 {a:.2f} m, omega_p {om:.3f} "
                 f"rad/s) Floquet-unstable (multiplier {mult:.3f})")
    if math.isfinite(util) and util > policy.warn_utilization:
        return v(AlarmLevel.WARN, f"simulated bending stress {util:.2f} of yield")
    rate = fatigue.max_damage_rate_per_year if fatigue is not None else math.nan
    if math.isfinite(rate) and rate > policy.warn_fatigue_rate_per_year:
        return v(AlarmLevel.WARN, f"fatigue damage rate {rate:.3g}/year at "
                 f"{fatigue.worst_depth_m:.0f} m")
    if eq is not None and eq.outside_map:
        return v(AlarmLevel.WARN, "harmonic-equivalent point outside the stability map")
    return v(AlarmLevel.OK, f"stable: {troughs}")


class AlarmLogic:
    """Stateful alarm: remembers the inputs, applies the policy and the hysteresis."""

    def __init__(self, policy: AlarmPolicy, yield_stress_pa: float):
        self.policy = policy
        self.yield_stress_pa = float(yield_stress_pa)
        self.estimate: HeaveEstimate | None = None
        self.stability: StabilityResult | None = None
        self.state: RiserStateSummary | None = None
        self.sea_state: SeaState | None = None
        self.fatigue = None                         # latest FatigueSummary (monitor/fatigue.py)
        self.last_heave_s = math.nan
        self.clock_s = -math.inf                    # data clock: largest data time seen
        self.epoch = 0                              # screening discontinuities seen
        self.input_faults: tuple = ()               # faults of the input found on the graph
        self.notes: tuple = ()                      # appended to every reason (another suite...)
        self.input_notes: tuple = ()                # appended too (a publisher of another type)
        self._stale_heave_s = math.nan              # newest heave when STALE began
        self._fresh_updates = 0                     # judged updates on fresh heave since STALE
        self._judged = False                        # a level other than STALE was ever output
        self._stress = deque()                      # (stamp, max stress) of simulated states
        self.level = AlarmLevel.STALE
        self.level_since_s = math.nan
        self._pending: list = []                    # [(stamp, raw level)] run of a different level
        self.last_verdict: Verdict | None = None
        self._unanswered = 0                        # valid estimates since the last assessment

    # ---- inputs ----------------------------------------------------------------
    def on_heave(self, stamp_s: float) -> None:
        if math.isfinite(stamp_s):
            self.last_heave_s = stamp_s if not math.isfinite(self.last_heave_s) else max(
                self.last_heave_s, stamp_s)

    def on_estimate(self, est: HeaveEstimate) -> None:
        if (self.notes and not est.valid and self.estimate is not None and self.estimate.valid
                and est.stamp_s - self.estimate.stamp_s <= self.policy.stale_after_s):
            # another monitor in this namespace (``notes``) that is still filling its window: its
            # not-yet-valid estimates do not displace this one's valid one (they blinded it for
            # a window fill, ~60 s); the heave they report is still heave
            if est.sample_count > 0:
                self.on_heave(est.stamp_s)
            return
        self.estimate = est
        if est.valid:
            self._unanswered += 1
        if est.epoch != self.epoch and est.sample_count > 0 and math.isfinite(est.stamp_s):
            # a screening discontinuity (clock jump): the data clock restarts at the new stamps
            self.epoch = est.epoch
            self.last_heave_s = est.stamp_s
            self.clock_s = est.stamp_s
        if est.sample_count > 0:
            self.on_heave(est.stamp_s)
        if math.isfinite(est.stamp_s) and math.isfinite(est.age_s):
            self.clock_s = max(self.clock_s, est.stamp_s + est.age_s)

    def on_sea_state(self, ss: SeaState) -> None:
        self.sea_state = ss

    def on_stability(self, st: StabilityResult) -> None:
        self.stability = st
        self._unanswered = 0

    def stability_lag_s(self) -> float:
        """How far valid estimates have run ahead of the newest stability assessment [s]: 0
        until two have gone unanswered (one is normally on its way)."""
        if self._unanswered < 2 or self.stability is None or self.estimate is None:
            return 0.0
        lag = self.estimate.stamp_s - self.stability.stamp_s
        return lag if math.isfinite(lag) else 0.0

    def on_state(self, state: RiserStateSummary) -> None:
        self.state = state
        self._stress.append((state.stamp_s, state.max_bending_stress_pa))
        while self._stress and self._stress[0][0] < state.stamp_s - self.policy.stress_memory_s:
            self._stress.popleft()

    def on_fatigue(self, summary) -> None:
        self.fatigue = summary

    def simulated_stress_pa(self) -> float:
        vals = [s for _, s in self._stress if math.isfinite(s)]
        return max(vals) if vals else math.nan

    # ---- evaluation ------------------------------------------------------------
    def update(self, now_s: float) -> AlarmOutput:
        """Judge the current inputs at data time ``now_s`` and apply the hysteresis."""
        p = self.policy
        if math.isfinite(now_s):
            self.clock_s = max(self.clock_s, now_s)
        if math.isfinite(self.last_heave_s):
            self.clock_s = max(self.clock_s, self.last_heave_s)
        now_s = self.clock_s if math.isfinite(self.clock_s) else now_s
        verdict = judge(p, self.yield_stress_pa, now_s, self.estimate, self.stability, self.state,
                        self.simulated_stress_pa(), self.last_heave_s, self.input_faults,
                        fatigue=self.fatigue, sea_state=self.sea_state,
                        stability_lag_s=self.stability_lag_s())
        self.last_verdict = verdict
        raw = verdict.level
        stale_hold = ""
        if not math.isfinite(self.level_since_s):
            self.level_since_s = now_s
        if raw != AlarmLevel.STALE and self.level != AlarmLevel.STALE:
            self._judged = True
        if raw == self.level:
            self._pending = []
            if raw == AlarmLevel.STALE:
                self._fresh_updates = 0
        elif raw == AlarmLevel.STALE:
            self._set(raw, now_s)
            self._stale_heave_s = self.last_heave_s
            self._fresh_updates = 0
        elif self.level == AlarmLevel.STALE and not self._judged:
            self._set(raw, now_s)          # the first judgement: nothing to be stale against
        elif self.level == AlarmLevel.STALE:
            # leave STALE only on heave newer than when it began, several updates in a row
            fresh = not (self.last_heave_s <= self._stale_heave_s)
            self._fresh_updates = self._fresh_updates + 1 if fresh else 0
            if self._fresh_updates >= p.stale_exit_updates:
                self._set(raw, now_s)
            else:
                stale_hold = (f"{verdict.reason} (raw {raw.name}, held at STALE until "
                        f"{p.stale_exit_updates} updates on fresh heave: "
                        f"{self._fresh_updates} so far)")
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
            reason=self._with_notes(stale_hold or (verdict.reason if raw == self.level else
                                    f"{verdict.reason} (raw {raw.name}, held at "
                                    f"{self.level.name} by hysteresis)")),
            raw_level=raw)

    def waiting(self, stamp_s: float) -> AlarmOutput:
        """STALE before any heave estimate (the data clock is not started by this)."""
        verdict = judge(self.policy, self.yield_stress_pa, stamp_s, None, None, None,
                        input_faults=self.input_faults)
        nan = math.nan
        return AlarmOutput(stamp_s=stamp_s, level=AlarmLevel.STALE, regime=Regime.UNKNOWN,
                           regime_label=Regime.UNKNOWN.label, amplitude_m=nan,
                           frequency_rad_s=nan, max_bending_stress_pa=nan,
                           yield_stress_pa=self.yield_stress_pa, stress_utilization=nan,
                           max_multiplier=nan, level_since_s=0.0,
                           reason=self._with_notes(verdict.reason), raw_level=AlarmLevel.STALE)

    def _with_notes(self, reason: str) -> str:
        notes = tuple(self.input_notes) + tuple(self.notes)
        return "; ".join((reason,) + notes) if notes else reason

    def _set(self, level: AlarmLevel, now_s: float) -> None:
        if level != self.level:
            self.level = level
            self.level_since_s = now_s
        self._pending = []


#: diagnostic_msgs/DiagnosticStatus levels (OK=0, WARN=1, ERROR=2, STALE=3) for each alarm level
DIAGNOSTIC_LEVEL = {AlarmLevel.OK: 0, AlarmLevel.WARN: 1, AlarmLevel.ALARM: 2,
                    AlarmLevel.CRITICAL: 2, AlarmLevel.STALE: 3}
