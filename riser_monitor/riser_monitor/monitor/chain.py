"""The monitoring chain as plain Python (no rclpy): heave -> estimate -> stability -> state -> alarm.

Each stage is one object with a typed input and output record (monitor/records.py), and each
decision is made in exactly one stage.  The ROS nodes (``riser_monitor.nodes``) wrap exactly
these stages, one stage per node (the node converts messages, calls the stage, publishes), and
the offline bag analysis runs :class:`MonitorPipeline` on a recorded heave topic, so a replayed
event gets the same verdicts live and offline.  Everything runs on DATA time (the heave
stamps): deterministic, and as fast as the CPU allows.  docs/architecture.md draws it.

Stages (input -> output)
------------------------
:class:`EstimatorStage`  raw (t, h) -> screened samples, and every ``estimate_period_s`` one
                         fit of the sliding window: HeaveEstimate (monitor/heave.py).
:class:`StabilityStage`  HeaveEstimate (+ SeaState) -> StabilityResult: THE heave point
                         (a, Omega), the Floquet map, the critical set-down, and the one
                         equilibrium-map lookup (regime, static override, map look-ahead)
                         (monitor/assessment.py); for a random sea the nonlinear random-heave
                         response at the sea state's basis (H_s, T_p): random-heave map or
                         on-demand ensemble (monitor/sea_response.py).
:class:`SimulatorStage`  screened samples + HeaveEstimate (mean, harmonic fit) +
                         StabilityResult (map look-ahead) -> RiserStateSummary: the nonlinear
                         finite-difference riser (physics/nonlinear/fdm.py) driven by the
                         MEASURED heave, plus the forward-run look-ahead.
:class:`SeaStateStage`   screened samples + HeaveEstimate -> SeaState: standard-record sea
                         state, heave class, verdict basis and set-down extremes
                         (monitor/sea_state.py); its class picks the heave point.
:class:`AlarmLogic`      HeaveEstimate + StabilityResult + RiserStateSummary -> AlarmOutput:
                         policy and hysteresis (monitor/alarm_logic.py).
:class:`DataClock`       the one "data clock" (newest stamp + time since it arrived) of the
                         live nodes.

Usage::

    pipe = MonitorPipeline(RiserParams(), MonitorConfig())
    for t, h in samples:
        for out in pipe.push_heave(t, h):
            ...   # HeaveEstimate | SeaState | StabilityResult | RiserStateSummary | AlarmOutput
    pipe.tick(now_s)   # data time passes without samples (sensor stopped): STALE
"""
from __future__ import annotations

import copy
import dataclasses
import math
import sys
from pathlib import Path

import numpy as np

from ..maps.store import GridMap, MapMismatchError
from .screening import Decimator
from .sea_state import HeaveClass, SeaState, SeaStateStage
from ..physics.model.params import RiserParams
from ..physics.model.regime import Regime
from .alarm_logic import AlarmLogic, is_random_sea
from .assessment import assess_stability
from .drive_filter import DriveFilter
from .config import HEAVE_POINTS, LOOKAHEADS, MonitorConfig  # noqa: F401  (re-exported)
from .fatigue import FatigueStage, FatigueSummary
from .heave import HeaveEstimatorConfig, HeaveWindow, harmonic_share
from .records import AlarmOutput, HeaveEstimate, LookAhead, RiserStateSummary, StabilityResult
from .sea_response import SeaResponseStage


# ---------------------------------------------------------------------------------------
# maps
# ---------------------------------------------------------------------------------------
def load_floquet(params: RiserParams, path: str = "") -> tuple[GridMap, str]:
    """The Floquet map for ``params`` (MapMismatchError for another riser) and its name."""
    from ..maps import stability_maps as sm
    grid = sm.load_floquet_map(params, path or None)
    check_kind(grid, "floquet", f"floquet_map_path {path}" if path else "the shipped Floquet map")
    if path:
        return grid, Path(path).name
    found = sm.find_floquet_map_path(params)  # the shipped file that answered (same search)
    return grid, (found.name if found is not None else f"{sm.DEFAULT_MAP}.nc")


def load_equilibrium(params: RiserParams, path: str = "") -> tuple[GridMap | None, str]:
    """The equilibrium map for ``params`` and its name, or ``(None, why)`` when there is none.

    An explicitly configured ``path`` made for another riser is refused (MapMismatchError);
    when searching the shipped maps, maps of other risers are not used and the look-ahead
    falls back (the answer says why).
    """
    if path:
        grid = GridMap.load(path, expected=params)
        check_kind(grid, "equilibrium", f"equilibrium_map_path {path}")
        return grid, Path(path).name
    try:
        from ..maps.equilibrium_maps import load_equilibrium_map
    except ImportError as exc:
        return None, f"no equilibrium maps available ({exc})"
    try:
        grid = load_equilibrium_map(params)
    except (FileNotFoundError, MapMismatchError) as exc:
        return None, str(exc)
    files = sorted(Path(getattr(sys.modules.get(load_equilibrium_map.__module__), "MAP_DIR", "."))
                   .glob("equilibrium_*.nc"))
    name = next((f.name for f in files if grid.fingerprint in f.name), _map_name(grid, ""))
    return grid, name


def _map_name(grid: GridMap, path: str) -> str:
    if path:
        return Path(path).name
    for key in ("file_name", "name", "path", "source"):
        if key in grid.metadata:
            return Path(str(grid.metadata[key])).name
    return f"{grid.kind} map {grid.fingerprint}"


class MapKindError(ValueError):
    """A map file of another kind than the one configured (Floquet vs equilibrium)."""


def check_kind(grid: GridMap, kind: str, what: str) -> None:
    """Refuse a map of another kind, in one line (never a KeyError at the first estimate)."""
    if grid.kind != kind:
        def name(k):
            return _KIND_NAMES.get(k, f"a {k} map")
        raise MapKindError(f"{what} holds {name(grid.kind)}, not {name(kind)} "
                           f"(variables: {', '.join(sorted(grid.variables))})")


_KIND_NAMES = {"floquet": "a Floquet map", "equilibrium": "an equilibrium map"}


def check_map(grid: GridMap, params: RiserParams, what: str) -> None:
    """Refuse a map computed for another riser (fingerprints differ)."""
    if grid.fingerprint != params.fingerprint():
        raise MapMismatchError(
            f"{what} map was computed for another riser (fingerprint {grid.fingerprint}, "
            f"configured riser {params.fingerprint()}, tension model {params.tension_model})")


# ---------------------------------------------------------------------------------------
# the data clock
# ---------------------------------------------------------------------------------------
class DataClock:
    """Data time of a live node: the newest heave stamp plus the time since it arrived.

    Sensor and monitor clocks need not agree: only the node clock's *elapsed* time is added.
    Offline there is no arrival time; :meth:`MonitorPipeline.tick` is given data time directly.
    """

    def __init__(self):
        self.stamp_s = math.nan          # newest data stamp seen [s]
        self.arrived_s = math.nan        # node-clock time it arrived [s]
        self.epoch: int | None = None    # the heave window's epoch of that stamp

    def saw(self, stamp_s: float, clock_s: float, epoch: int | None = None) -> None:
        """A stamp arrived at node-clock ``clock_s``: the newest one moves the clock.  A stamp
        of another window ``epoch`` (a restart after a clock jump, a bias step, an outage)
        re-bases it, also backwards: after a sensor clock set back, the newest stamp of the old
        clock is no longer data time (the monitor stayed blind for as long as the jump)."""
        if not math.isfinite(stamp_s):
            return
        if (epoch is not None and epoch != self.epoch) or not (stamp_s <= self.stamp_s):
            self.stamp_s = stamp_s
            self.arrived_s = clock_s
            if epoch is not None:
                self.epoch = epoch

    @property
    def seen(self) -> bool:
        """A stamp has been seen."""
        return math.isfinite(self.stamp_s)

    def silent_s(self, clock_s: float) -> float:
        """Node-clock seconds since the newest stamp arrived (inf before any)."""
        return clock_s - self.arrived_s if math.isfinite(self.arrived_s) else math.inf

    def now_s(self, clock_s: float) -> float:
        """Extrapolated data time (NaN before any stamp)."""
        if not math.isfinite(self.stamp_s):
            return math.nan
        return self.stamp_s + max(0.0, clock_s - self.arrived_s)


# ---------------------------------------------------------------------------------------
# stages
# ---------------------------------------------------------------------------------------
class EstimatorStage:
    """raw (t, h) -> screened samples; one fit of the window every ``period_s`` of data time."""

    def __init__(self, config: HeaveEstimatorConfig, period_s: float):
        self.window = HeaveWindow(config)
        self.decimator = Decimator(config.max_input_rate_hz)
        self.period_s = float(period_s)
        self._next_s = -math.inf
        self.latest: HeaveEstimate | None = None
        self.fits = 0                     # estimates computed (a test counts one per period)

    def push(self, t_s: float, h_m: float) -> list:
        """Thin (above max_input_rate_hz) and screen a raw sample; returns the samples it made
        accepted."""
        if not self.decimator.push(t_s, h_m):
            return []
        accepted = self.window.push(t_s, h_m)
        if accepted and self.window.newest_stamp_s < self._next_s - self.period_s:
            # the window restarted on a clock set back: the schedule of the old clock would
            # hold every estimate until the new clock caught up with it (an hour for an hour)
            self._next_s = -math.inf
        return accepted

    def due(self) -> bool:
        return self.window.newest_stamp_s >= self._next_s and math.isfinite(self.window.newest_stamp_s)

    def estimate(self, now_s: float | None = None) -> HeaveEstimate:
        est = self.window.estimate(now_s)
        extra = self.decimator.counts()
        if extra:
            est = dataclasses.replace(est, rejected_by_reason=est.rejected_by_reason + extra)
        self.fits += 1
        if now_s is None:
            # the data-time schedule: the next estimate one period after this sample.  An
            # estimate at an extrapolated clock (``now_s``: the sensor is silent) leaves it
            # alone, so the samples that follow are judged at the same instants as a replay
            # of the same samples, whatever the wall clock did meanwhile.
            self._next_s = self.window.newest_stamp_s + self.period_s
        if not math.isfinite(est.stamp_s) and math.isfinite(self.window.newest_stamp_s):
            # an empty window: stamp with the newest sample ever seen (never with "now", so a
            # drained estimate does not look like fresh heave downstream)
            est = _restamp(est, self.window.newest_stamp_s)
        self.latest = est
        return est


def _restamp(est: HeaveEstimate, now_s: float) -> HeaveEstimate:
    d = dict(est.__dict__)
    d["stamp_s"] = now_s
    return HeaveEstimate(**d)


def heave_point(est: HeaveEstimate, mode: str, min_harmonic_fraction: float,
                sea_state: SeaState | None = None) -> tuple[float, float]:
    """(a [m], Omega [rad/s]) looked up in the maps for this estimate.

    ``harmonic``: the sine fit; ``spectral``: (significant amplitude 2 std = H_s/2, peak
    frequency), the equivalent harmonic of an irregular sea; ``auto``: by the sea state's
    classification (monitor/sea_state.py): the sine fit of a HARMONIC sea (the local fit's
    amplitude and frequency at the newest sample when it is ``non_stationary``), the harmonic
    equivalent (H_s/2, omega_p) of the verdict basis of a random one.  Without a valid sea
    state (the first minute, or a stage fed no sea state) ``auto`` keeps the former rule: the
    sine fit when it explains at least ``min_harmonic_fraction`` of the variance
    (``harmonic_share``), else spectral.
    """
    if mode == "auto" and sea_state is not None and sea_state.valid \
            and sea_state.basis_class != HeaveClass.UNKNOWN:
        if sea_state.basis_class == HeaveClass.HARMONIC:
            if sea_state.non_stationary and math.isfinite(sea_state.local_amplitude_m) \
                    and math.isfinite(sea_state.local_frequency_rad_s):
                # a sine whose amplitude / frequency changes: the local fit, now
                return sea_state.local_amplitude_m, sea_state.local_frequency_rad_s
            return est.amplitude_m, est.frequency_rad_s
        return sea_state.significant_amplitude_m, sea_state.basis_peak_frequency_rad_s
    share = harmonic_share(est.amplitude_m, est.significant_amplitude_m)
    if mode == "harmonic" or (mode == "auto" and share >= min_harmonic_fraction):
        return est.amplitude_m, est.frequency_rad_s
    return est.significant_amplitude_m, est.peak_frequency_rad_s


class StabilityStage:
    """HeaveEstimate -> StabilityResult: map lookups at THE heave point (chosen here only).

    ``sea_response`` (optional): for a random sea (``alarm_logic.is_random_sea``) the result
    carries the random-heave response at the sea state's basis (H_s, T_p); an on-demand
    ensemble is asked for only on a full standard record (a provisional basis moves with every
    estimate).
    """

    def __init__(self, params: RiserParams, floquet_map: GridMap,
                 critical_set_down_m: float | None = None, *,
                 equilibrium_map: GridMap | None = None, map_name: str = "",
                 heave_point_mode: str = "auto", min_harmonic_fraction: float = 0.5,
                 equilibrium_note: str = "", sea_response: SeaResponseStage | None = None):
        check_kind(floquet_map, "floquet", "the Floquet map")
        check_map(floquet_map, params, "Floquet")
        if equilibrium_map is not None:
            check_kind(equilibrium_map, "equilibrium", "the equilibrium map")
            check_map(equilibrium_map, params, "equilibrium")
        if critical_set_down_m is None:
            from ..physics.linear.buckling import critical_set_down_m as _critical
            critical_set_down_m = _critical(params)
        self.params = params
        self.floquet_map = floquet_map
        self.equilibrium_map = equilibrium_map
        self.equilibrium_note = equilibrium_note
        self.critical_set_down_m = float(critical_set_down_m)
        self.map_name = map_name or _map_name(floquet_map, "")
        self.mode = heave_point_mode
        self.min_harmonic_fraction = float(min_harmonic_fraction)
        self.sea_response = sea_response

    @classmethod
    def from_config(cls, params: RiserParams, config: MonitorConfig, *,
                    floquet_map: GridMap | None = None, equilibrium_map: GridMap | None = None,
                    critical_set_down_m: float | None = None,
                    background: bool = True) -> "StabilityStage":
        """Load the maps ``config`` names (or the shipped ones for ``params``), once.
        ``background``: on-demand ensembles run in the background (live nodes) or, False, in
        this process when first asked for (the offline chain: deterministic on data time)."""
        name, note = "", ""
        if floquet_map is None:
            floquet_map, name = load_floquet(params, config.floquet_map_path)
        if equilibrium_map is None:
            if config.use_equilibrium_map:
                equilibrium_map, note = load_equilibrium(params, config.equilibrium_map_path)
            else:
                note = "disabled (use_equilibrium_map false)"
        sea = SeaResponseStage.from_config(params, config.sea_response, background=background)
        return cls(params, floquet_map, critical_set_down_m, equilibrium_map=equilibrium_map,
                   map_name=name, heave_point_mode=config.heave_point,
                   min_harmonic_fraction=config.min_harmonic_fraction, equilibrium_note=note,
                   sea_response=sea)

    def maps_used(self) -> dict:
        """Names and fingerprints of the maps this stage answers from (for the bag record)."""
        out = {"floquet": {"name": self.map_name, "fingerprint": self.floquet_map.fingerprint}}
        if self.equilibrium_map is not None:
            out["equilibrium"] = {"name": self.equilibrium_note or _map_name(self.equilibrium_map, ""),
                                  "fingerprint": self.equilibrium_map.fingerprint}
        if self.sea_response is not None:
            out.update(self.sea_response.maps_used())
        return out

    def assess(self, est: HeaveEstimate, sea_state: SeaState | None = None
               ) -> StabilityResult | None:
        """None for an invalid estimate (nothing trustworthy to look up)."""
        if not est.valid:
            return None
        a, om = heave_point(est, self.mode, self.min_harmonic_fraction, sea_state)
        st = assess_stability(self.floquet_map, self.critical_set_down_m, est.stamp_s, om, a,
                              equilibrium_map=self.equilibrium_map, map_name=self.map_name)
        if self.sea_response is not None and is_random_sea(sea_state):
            resp = self.sea_response.update(sea_state.basis_hs_m, sea_state.basis_tp_s,
                                            allow_ensemble=not sea_state.basis_provisional)
            st = dataclasses.replace(st, sea_response=resp)
        return st

    def close(self) -> None:
        """Stop the background ensembles this stage started."""
        if self.sea_response is not None:
            self.sea_response.close()


#: dropouts of the drive longer than this (and than BRIDGE_SPACINGS sample spacings) are
#: bridged by the harmonic fit in a harmonic sea (``SimulatorStage._bridge``)
BRIDGE_MIN_GAP_S = 0.5
BRIDGE_SPACINGS = 3.0
#: spacing of the bridged drive samples [s]
BRIDGE_SPACING_S = 0.1
#: the fit bridges only where it meets the samples at both ends within this share of its
#: amplitude (and the gap is shorter than its period)
BRIDGE_MATCH = 0.15


class SimulatorStage:
    """Screened samples (+ estimate, stability) -> RiserStateSummary: the nonlinear riser driven
    by the measured heave, with the look-ahead (map from the StabilityResult, or a forward run)."""

    def __init__(self, params: RiserParams, config: MonitorConfig, *,
                 fatigue_store_name: str = "riser"):
        from ..physics.nonlinear.fdm import VALIDITY_SLOPE_SQUARED, RiserSimulator

        self.params = params
        self.config = config
        self.sim = RiserSimulator(params, segments=config.segments, scheme=config.scheme,
                                  initial_amplitude=config.initial_amplitude,
                                  initial_shape=config.initial_shape)
        S = self.sim.segments
        self.station_index = np.unique(np.round(np.linspace(0, S, min(config.stations, S + 1)))
                                       .astype(int))
        self.depth_m = self.sim.z_m[self.station_index]
        self.validity_limit = VALIDITY_SLOPE_SQUARED
        self.lookahead_mode = config.lookahead   # "auto" resolves on the first stability result
        self._t0 = math.nan                # data time of simulated time 0
        self._tb: list = []                # buffered sample times (data time)
        self._hb: list = []                # buffered drive heave (mean removed, ramped) [m]
        self._mean_m = 0.0
        self._mean_known = not config.subtract_mean
        self._epoch = 0                    # screening discontinuities seen
        self._held = False                 # the model is held; the next sample resumes it
        self._ramp = (math.nan, 0.0)       # (data time the drive resumed, drive heave then)
        self._band = DriveFilter(config.drive_cutoff_rad_s)   # noise is not heave
        self._fit: HeaveEstimate | None = None   # harmonic fit that bridges dropouts
        self.bridged = 0                   # dropouts bridged by the harmonic fit
        self.waited_samples = 0            # samples not driven: no mean known yet
        self.holds = 0                     # holds (gaps > max_bridge_s, discontinuities)
        self._next_state_s = -math.inf
        self._next_forward_s = -math.inf
        self.look = LookAhead()
        self._forward = None
        # fatigue (issue 15): hot-spot stress from samples recorded inside the simulator's kernel
        self.fatigue = (FatigueStage(params, config.fatigue, self.sim.disc, self.station_index,
                                     store_name=fatigue_store_name)
                        if config.fatigue.enabled else None)
        self._fatigue_out: FatigueSummary | None = None

    @property
    def sim_data_time_s(self) -> float:
        return self._t0 + self.sim.time_s if math.isfinite(self._t0) else -math.inf

    @property
    def epoch(self) -> int:
        return self._epoch

    @property
    def waiting_for_mean(self) -> bool:
        """The model is not driven until a valid estimate gave the heave's mean."""
        return not self._mean_known

    def _drive(self, t: float, h: float) -> float:
        """Drive heave of a sample: mean removed; within ``resume_ramp_s`` after a resumption
        blended from the held drive d0 by w = (1 - cos(pi (t - t_r) / T_ramp)) / 2."""
        d = h - self._mean_m
        t_r, d0 = self._ramp
        ramp = self.config.resume_ramp_s
        if math.isfinite(t_r) and t - t_r < ramp:
            w = 0.5 * (1.0 - math.cos(math.pi * max(0.0, t - t_r) / ramp))
            d = d0 + w * (d - d0)
        return d

    def hold(self) -> None:
        """Simulate up to the last buffered sample, then hold the model still until the next
        sample (its clock skips the hold; the drive then ramps from where it stopped)."""
        if math.isfinite(self._t0):
            self._advance_buffer()
            self._held = True
            self.holds += 1

    def add_samples(self, samples, epoch: int = 0) -> None:
        """Buffer accepted samples. ``epoch``: the screen's discontinuity count; a new one (a
        level step, a clock jump) holds the model and forgets the mean (it waits for a new one)."""
        if epoch != self._epoch:
            self._epoch = epoch
            self.hold()
            if self.config.subtract_mean:
                self._mean_known = False
        for t, h in samples:
            if not self._mean_known:
                self.waited_samples += 1
                continue
            if not math.isfinite(self._t0):
                self._t0 = t
                self._tb, self._hb = [t], [self._band.reset(t, h - self._mean_m)]
                continue
            if self._held or t - self._tb[-1] > self.config.max_bridge_s:
                # a dropout (or a hold): do not invent heave for it.  Simulate up to the last
                # sample before it, hold the model still across it (its clock skips it), then
                # ramp the drive from where it stopped to the measured heave (no step load)
                self._advance_buffer()
                d0 = self._hb[-1] if self._hb else 0.0
                self._t0 += t - self.sim_data_time_s
                self._held = False
                self._ramp = (t, d0)
                self._tb, self._hb = [t], [self._band.reset(t, d0)]
                continue
            d = self._drive(t, h)
            # the filter's input so far is the unfiltered drive of the newest buffered sample
            for tf, df in self._bridge(self._tb[-1], self._band.u, t, d):
                self._tb.append(tf)
                self._hb.append(self._band.push(tf, df))
            self._tb.append(t)
            self._hb.append(self._band.push(t, d))

    def _bridge(self, t_a: float, d_a: float, t_b: float, d_b: float) -> list:
        """Drive samples inside a dropout (t_a, t_b) of a harmonic sea: the estimator's sine fit,
        corrected linearly to meet the measured drive at both ends; [] for a normal spacing,
        or when the sea is not harmonic (then the model's straight line bridges it).

        A straight line over 1-2 s of a 4 s heave period puts corners into the drive, whose
        harmonics (2 Omega, 3 Omega) excite what the sea does not: 1 s dropouts every 10 s on
        3 m at 1.6 rad/s drove the shipped riser to 421 MPa (CRITICAL), 2 s to 1050 MPa
        (2026-12-24).  Bridged points every ``BRIDGE_SPACING_S``."""
        fit = self._fit
        gap = t_b - t_a
        if fit is None or not (math.isfinite(fit.sample_rate_hz) and fit.sample_rate_hz > 0):
            return []
        if gap <= max(BRIDGE_MIN_GAP_S, BRIDGE_SPACINGS / fit.sample_rate_hz):
            return []
        if gap > 2.0 * math.pi / fit.frequency_rad_s:
            return []                      # longer than a period: the fit's phase is a guess
        sine = fit.heave_at(np.array([t_a, t_b])) - self._mean_m
        tol = BRIDGE_MATCH * fit.amplitude_m
        if not (abs(d_a - sine[0]) <= tol and abs(d_b - sine[1]) <= tol):
            # the fit does not meet the samples (the sea changed since it was made, noise):
            # it is not this heave; a straight line is the lesser invention (review 2026-12-24:
            # a frequency change under 2 s dropouts made CRITICAL at 1080 MPa through the fit)
            return []
        n = int(math.ceil(gap / BRIDGE_SPACING_S)) - 1
        tf = t_a + gap * np.arange(1, n + 1) / (n + 1)
        x = (tf - t_a) / gap
        df = (fit.heave_at(tf) - self._mean_m) + (d_a - sine[0]) * (1.0 - x) + (d_b - sine[1]) * x
        self.bridged += 1
        return list(zip(tf.tolist(), df.tolist()))

    def observe(self, est: HeaveEstimate, stability: StabilityResult | None) -> None:
        """A new estimate (its mean is subtracted from later samples) and the stability result
        answering it (None for an invalid estimate): update the look-ahead."""
        if est.valid and self.config.subtract_mean and math.isfinite(est.mean_m) \
                and est.epoch == self._epoch:
            self._mean_m = est.mean_m
            self._mean_known = True
        if est.epoch != self._epoch:
            self._fit = None
        elif est.valid:
            # the sine bridges dropouts only where it is the sea (min_harmonic_fraction)
            self._fit = est if est.harmonic_fraction >= self.config.min_harmonic_fraction else None
        if stability is None:
            return
        if self.lookahead_mode == "auto":
            self.lookahead_mode = ("map" if math.isfinite(stability.predicted_max_bending_stress_pa)
                                   else "forward")
        if self.lookahead_mode == "map":
            self.look = LookAhead(max_deflection_m=stability.predicted_max_deflection_m,
                                  max_bending_stress_pa=stability.predicted_max_bending_stress_pa,
                                  regime=stability.regime,
                                  validity_exceeded=stability.predicted_validity_exceeded,
                                  source="equilibrium_map")
        elif self.lookahead_mode == "forward" and est.valid and math.isfinite(self._t0) \
                and est.stamp_s >= self._next_forward_s:
            self._next_forward_s = est.stamp_s + self.config.lookahead_period_s
            self.look = self._forward_run(est)

    def due(self) -> bool:
        return bool(self._tb) and self._tb[-1] >= self._next_state_s and \
            self._tb[-1] > self.sim_data_time_s + 1e-9

    def advance(self) -> RiserStateSummary | None:
        """Advance the model to the newest buffered sample; returns the new state."""
        if not self._tb:
            return None
        t_new = self._tb[-1]
        self._next_state_s = t_new + self.config.state_period_s
        if not self._advance_buffer():
            return None
        if self.fatigue is not None:
            self._fatigue_out = self.fatigue.after_advance(t_new) or self._fatigue_out
        return self.summary(t_new)

    def pop_fatigue(self) -> FatigueSummary | None:
        """The fatigue summary of the newest count since the last call (None if none)."""
        out, self._fatigue_out = self._fatigue_out, None
        return out

    def finish(self) -> FatigueSummary | None:
        """The fatigue summary of everything simulated, at the end of the data (None if the
        last one already says it, or without fatigue)."""
        self._fatigue_out = None
        return None if self.fatigue is None else self.fatigue.finish()

    def close(self) -> None:
        """Count and commit the fatigue of what was simulated; close the store."""
        if self.fatigue is not None:
            self.fatigue.close()

    def _advance_buffer(self) -> bool:
        """Run the model through the buffered samples; False when there was nothing to run."""
        if not self._tb:
            return False
        duration = self._tb[-1] - self.sim_data_time_s
        if duration <= 1e-9:
            return False
        tb = np.asarray(self._tb)
        hb = np.asarray(self._hb)
        t0 = self._t0

        def heave(t_rel):
            return np.interp(np.asarray(t_rel) + t0, tb, hb)

        # fatigue: the kernel appends its samples to the stage's buffers (nothing made per chunk)
        self.sim.advance(duration, heave, recorder=None if self.fatigue is None
                         else self.fatigue.recorder_at(t0))
        # keep the newest sample: it starts the next interpolation interval
        self._tb, self._hb = [self._tb[-1]], [self._hb[-1]]
        return True

    def summary(self, stamp_s: float) -> RiserStateSummary:
        sim = self.sim
        w = sim.deflection_m
        s = sim.bending_stress_pa
        z = sim.z_m
        iw = int(np.argmax(np.abs(w)))
        js = int(np.argmax(np.abs(s)))
        idx = self.station_index
        look = self.look
        return RiserStateSummary(
            stamp_s=stamp_s, simulated_time_s=sim.time_s, heave_m=sim.heave_m,
            depth_m=self.depth_m, deflection_m=w[idx], bending_stress_pa=s[idx],
            max_deflection_m=float(abs(w[iw])), max_deflection_depth_m=float(z[iw]),
            max_bending_stress_pa=float(abs(s[js])), max_bending_stress_depth_m=float(z[js]),
            peak_deflection_m=sim.peak_deflection_m, peak_bending_stress_pa=sim.peak_bending_stress_pa,
            max_slope_squared=sim.max_slope_squared,
            validity_exceeded=bool(sim.validity_exceeded),
            validity_limit=self.validity_limit,
            predicted_max_deflection_m=look.max_deflection_m,
            predicted_max_bending_stress_pa=look.max_bending_stress_pa,
            predicted_regime=look.regime)

    def _forward_run(self, est: HeaveEstimate) -> LookAhead:
        """Faster-than-real-time run from the current state under the harmonic fit."""
        fwd = copy.copy(self.sim)
        for name, value in vars(self.sim).items():
            if isinstance(value, np.ndarray):
                setattr(fwd, name, value.copy())
            elif isinstance(value, dict):
                setattr(fwd, name, dict(value))
        horizon = self.config.lookahead_horizon_s
        t_abs0 = self.sim_data_time_s
        t0 = fwd.time_s
        a, om, ph, st = est.amplitude_m, est.frequency_rad_s, est.phase_rad, est.stamp_s

        def heave(t_rel):
            t_abs = t_abs0 + (np.asarray(t_rel) - t0)
            return a * np.sin(om * (t_abs - st) + ph)

        fwd.advance(0.5 * horizon, heave)
        fwd.reset_peaks()
        fwd.advance(0.5 * horizon, heave)
        return LookAhead(max_deflection_m=fwd.peak_deflection_m,
                         max_bending_stress_pa=fwd.peak_bending_stress_pa,
                         regime=Regime.UNKNOWN, validity_exceeded=fwd.validity_exceeded,
                         source="forward_run")


# ---------------------------------------------------------------------------------------
# the chain
# ---------------------------------------------------------------------------------------
class MonitorPipeline:
    """heave -> estimate -> stability -> state -> alarm on data time; see the module docstring.

    ``background``: on-demand random-heave ensembles (monitor/sea_response.py) run in a
    background pool and the chain says "computing" meanwhile (live); False (default: offline,
    tests) computes them in this process when first asked: deterministic on data time.
    """

    def __init__(self, params: RiserParams, config: MonitorConfig | None = None, *,
                 floquet_map: GridMap | None = None, equilibrium_map: GridMap | None = None,
                 critical_set_down_m: float | None = None, background: bool = False):
        self.params = params
        self.config = config = config or MonitorConfig()
        self.estimator = EstimatorStage(config.estimator, config.estimate_period_s)
        self.stability = StabilityStage.from_config(
            params, config, floquet_map=floquet_map, equilibrium_map=equilibrium_map,
            critical_set_down_m=critical_set_down_m, background=background)
        self.equilibrium_note = self.stability.equilibrium_note
        self.sea_state = SeaStateStage(config.sea_state, self.stability.critical_set_down_m,
                                       config.estimate_period_s)
        self.simulator = SimulatorStage(params, config) if config.simulate else None
        self.alarm = AlarmLogic(config.alarm, params.yield_stress_pa)
        self.latest_alarm: AlarmOutput | None = None

    def push_heave(self, t_s: float, h_m: float) -> list:
        """Feed one raw heave sample; returns the outputs it produced, in causal order."""
        out: list = []
        accepted = self.estimator.push(t_s, h_m)
        if accepted:
            self.sea_state.add_samples(accepted)
            self.alarm.on_heave(accepted[-1][0])
        if self.simulator is not None and (accepted or
                                           self.estimator.window.epoch != self.simulator.epoch):
            self.simulator.add_samples(accepted, self.estimator.window.epoch)
        if self.simulator is not None and self.simulator.due():
            state = self.simulator.advance()
            if state is not None:
                self.alarm.on_state(state)
                out.append(state)
            fat = self.simulator.pop_fatigue()
            if fat is not None:
                self.alarm.on_fatigue(fat)
                out.append(fat)
        if self.estimator.due():
            out.extend(self._estimate_and_judge(None))
        return out

    def tick(self, now_s: float) -> list:
        """Data time ``now_s`` passed with no new sample (sensor stopped?): re-estimate and judge."""
        return self._estimate_and_judge(now_s)

    def _estimate_and_judge(self, now_s: float | None) -> list:
        out: list = []
        est = self.estimator.estimate(now_s)
        out.append(est)
        self.alarm.on_estimate(est)
        ss = self.sea_state.update(est)
        out.append(ss)
        self.alarm.on_sea_state(ss)
        st = self.stability.assess(est, ss)
        if self.simulator is not None:
            self.simulator.observe(est, st)
        if st is not None:
            self.alarm.on_stability(st)
            out.append(st)
        alarm = self.alarm.update(est.stamp_s if now_s is None else now_s)
        self.latest_alarm = alarm
        out.append(alarm)
        return out

    def finish(self) -> list:
        """The end of the data: the outputs still owed (the fatigue summary of the last
        stretch, which would otherwise wait for the next count period), in causal order."""
        out: list = []
        fat = self.simulator.finish() if self.simulator is not None else None
        if fat is not None:
            self.alarm.on_fatigue(fat)
            out.append(fat)
        return out

    def close(self) -> None:
        """Commit and close what holds files (the fatigue store); stop background ensembles."""
        if self.simulator is not None:
            self.simulator.close()
        self.stability.close()

    def run(self, t_s, h_m) -> list:
        """Push whole arrays; returns every output (convenience for offline analysis)."""
        out: list = []
        for t, h in zip(np.asarray(t_s, dtype=float), np.asarray(h_m, dtype=float)):
            out.extend(self.push_heave(t, h))
        return out
