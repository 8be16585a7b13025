"""Nonlinear random-heave response for the estimated sea state (issue 11, live use).

Stage object (no I/O, no ROS): ``SeaResponseStage.update(hs_m, tp_s)`` answers at once with a
``SeaResponse``:

* ``status = "map"``: the sea state (H_s, T_p of the heave) lies inside the riser's random-heave
  map (``maps.sea_maps``): probabilities within the map's horizon T and the max-stress
  quantiles, bilinear between the four surrounding cells (their intervals likewise: an
  interpolated interval, not a new one);
* ``status = "computing"``: outside the map, or no map for this riser: an on-demand ensemble of
  the sea state (rounded to ``hs_step_m`` / ``tp_step_s``) runs in the background (a process
  pool by default, or any ``concurrent.futures``-style executor, e.g. a ``distributed.Client``);
  the call never waits for it;
* ``status = "on_demand"``: that ensemble is back: its probabilities with their own intervals;
* ``status = "unavailable"``: no map and on-demand ensembles switched off, or the ensemble failed
  (``detail`` says why).

Probabilities are those of ``physics.nonlinear.ensemble``: P(local-buckling event within T) by
the regime classifier's criterion applied per wave, P(max |sigma_b| > sigma_y within T), with
95 % Clopper-Pearson intervals.
"""
from __future__ import annotations

import math
from concurrent.futures import Executor, ProcessPoolExecutor
from dataclasses import dataclass

import multiprocessing as mp

from ..maps.sea_maps import SeaMap
from ..physics.model.params import RiserParams
from ..physics.nonlinear.ensemble import (DEFAULT_ENSEMBLE_INITIAL_AMPLITUDE, EnsembleSetup,
                                          JonswapHeaveSpectrum, run_ensemble)

STATUSES = ("map", "computing", "on_demand", "unavailable")


@dataclass(frozen=True, kw_only=True)
class OnDemandConfig:
    """The ensemble run for a sea state the map does not cover."""

    realizations: int = 8                 # [-] R
    horizon_s: float = 600.0              # [s] T
    segments: int = 400                   # [-] S
    gamma: float = 3.3                    # [-] JONSWAP peak enhancement
    seed: int = 0                         # [-]
    initial_amplitude: float = DEFAULT_ENSEMBLE_INITIAL_AMPLITUDE   # [-] eta of eq. (20)
    hs_step_m: float = 0.25               # [m] sea states this close share one ensemble
    tp_step_s: float = 0.5                # [s]

    def __post_init__(self):
        for name in ("horizon_s", "gamma", "hs_step_m", "tp_step_s"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise ValueError(f"{name} must be a finite number > 0, got {v!r}")
        for name in ("realizations", "segments"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int) or v < (4 if name == "segments" else 1):
                raise ValueError(f"{name} must be an integer >= {4 if name == 'segments' else 1}, got {v!r}")


@dataclass(frozen=True, kw_only=True)
class SeaResponse:
    """Answer of the stage for one sea state (NaN where not known: status computing / unavailable)."""

    status: str                   # one of STATUSES
    hs_m: float                   # [m] the sea state asked about
    tp_s: float                   # [s]
    horizon_s: float              # [s] T the probabilities refer to
    realizations: int             # [-] R behind them (0 if none)
    p_buckling: float             # [-] P(local-buckling event within T)
    p_buckling_low: float         # [-] 95 % interval (Clopper-Pearson)
    p_buckling_high: float        # [-]
    p_yield: float                # [-] P(max |sigma_b| > sigma_y within T)
    p_yield_low: float            # [-]
    p_yield_high: float           # [-]
    stress_q50_pa: float          # [Pa] median of the max |sigma_b| within T
    stress_q99_pa: float          # [Pa] 99 % quantile
    outside_map: bool             # the sea state is outside the map (or there is none)
    source: str                   # map file / "on-demand ensemble" / ""
    detail: str = ""

    def __post_init__(self):
        if self.status not in STATUSES:
            raise ValueError(f"status must be one of {STATUSES}, got {self.status!r}")


_NAN = float("nan")


def _blank(status, hs, tp, detail, outside=True, horizon=_NAN):
    return SeaResponse(status=status, hs_m=hs, tp_s=tp, horizon_s=horizon, realizations=0, p_buckling=_NAN,
                       p_buckling_low=_NAN, p_buckling_high=_NAN, p_yield=_NAN, p_yield_low=_NAN,
                       p_yield_high=_NAN, stress_q50_pa=_NAN, stress_q99_pa=_NAN, outside_map=outside,
                       source="", detail=detail)


def _ensemble_job(setup: EnsembleSetup):
    summary, _ = run_ensemble(setup)
    return summary


def default_executor() -> Executor:
    """One background process (spawned: safe beside ROS threads)."""
    return ProcessPoolExecutor(max_workers=1, mp_context=mp.get_context("spawn"))


class SeaResponseStage:
    """Map look-up with an on-demand background ensemble for sea states the map does not cover."""

    def __init__(self, params: RiserParams, sea_map: SeaMap | None = None, *,
                 on_demand: OnDemandConfig | None = OnDemandConfig(), executor: Executor | None = None):
        if sea_map is not None and sea_map.params.fingerprint() != params.fingerprint():
            raise ValueError("sea_map was computed for another riser")
        self.params = params
        self.sea_map = sea_map
        self.on_demand = on_demand
        self._executor = executor
        self._own_executor = executor is None
        self._jobs: dict = {}

    def _key(self, hs, tp):
        c = self.on_demand
        return (round(hs / c.hs_step_m) * c.hs_step_m, round(tp / c.tp_step_s) * c.tp_step_s)

    def update(self, hs_m: float, tp_s: float) -> SeaResponse:
        """The response for this sea state now (never blocks on a computation)."""
        hs, tp = float(hs_m), float(tp_s)
        if not (math.isfinite(hs) and math.isfinite(tp) and hs > 0 and tp > 0):
            return _blank("unavailable", hs, tp, "no sea state (H_s and T_p must be finite and > 0)")
        if self.sea_map is not None:
            lk = self.sea_map.lookup(hs, tp)
            if not lk.outside_map and lk.values["done"] == 1:
                v = lk.values
                md = self.sea_map.metadata
                return SeaResponse(status="map", hs_m=hs, tp_s=tp, horizon_s=float(md["horizon_s"]),
                                   realizations=int(md["realizations"]), p_buckling=v["p_buckling"],
                                   p_buckling_low=v["p_buckling_exact_low"],
                                   p_buckling_high=v["p_buckling_exact_high"], p_yield=v["p_yield"],
                                   p_yield_low=v["p_yield_exact_low"], p_yield_high=v["p_yield_exact_high"],
                                   stress_q50_pa=v["stress_q50_pa"], stress_q99_pa=v["stress_q99_pa"],
                                   outside_map=False, source=str(md.get("config_key", "map")))
        if self.on_demand is None:
            return _blank("unavailable", hs, tp, "outside the random-heave map and on-demand ensembles are off")
        key = self._key(hs, tp)
        job = self._jobs.get(key)
        if job is None:
            c = self.on_demand
            setup = EnsembleSetup(params=self.params, spectrum=JonswapHeaveSpectrum(
                hs_m=max(key[0], c.hs_step_m), tp_s=max(key[1], c.tp_step_s), gamma=c.gamma),
                horizon_s=c.horizon_s, realizations=c.realizations, segments=c.segments, seed=c.seed,
                initial_amplitude=c.initial_amplitude)
            if self._executor is None:
                self._executor = default_executor()
            job = self._jobs[key] = self._executor.submit(_ensemble_job, setup)
        if not job.done():
            return _blank("computing", hs, tp, f"on-demand ensemble for Hs {key[0]:g} m, Tp {key[1]:g} s running",
                          horizon=self.on_demand.horizon_s)
        try:
            s = job.result()
        except Exception as exc:  # the ensemble failed: say so, do not retry forever
            return _blank("unavailable", hs, tp, f"on-demand ensemble failed: {exc}")
        return SeaResponse(status="on_demand", hs_m=hs, tp_s=tp, horizon_s=s.horizon_s, realizations=s.realizations,
                           p_buckling=s.p_buckling.probability, p_buckling_low=s.p_buckling.exact_low,
                           p_buckling_high=s.p_buckling.exact_high, p_yield=s.p_yield.probability,
                           p_yield_low=s.p_yield.exact_low, p_yield_high=s.p_yield.exact_high,
                           stress_q50_pa=s.stress_quantiles_pa[0.5][0], stress_q99_pa=s.stress_quantiles_pa[0.99][0],
                           outside_map=True, source="on-demand ensemble",
                           detail=f"Hs {key[0]:g} m, Tp {key[1]:g} s, R = {s.realizations}")

    def close(self) -> None:
        """Stop the background executor this stage created (running jobs are cancelled)."""
        if self._own_executor and self._executor is not None:
            self._executor.shutdown(wait=False, cancel_futures=True)
            self._executor = None
