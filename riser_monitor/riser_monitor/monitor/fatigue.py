"""Fatigue of the simulated riser: hot-spot stress, streaming rainflow, Miner damage, durable.

Hot-spot stress at each output station z_i, on both sides of the section (outer fibre,
x = +-D_o/2)::

    sigma_hs(z_i, t) = SCF ( T_e(z_i, t) / A  +-  E w''(z_i, t) D_o / 2 )          (eq. 21)

with T_e = T_0 + T_d the effective tension (the static part T_0 / A only shifts the mean:
ranges come from T_d and the bending) and A = pi (D_o^2 - D_i^2) / 4 the steel area.  The
ranges are rainflow-counted in a stream (monitor/rainflow_stream.py, fatpack's four-point
method), each closed cycle adds 1 / N(Delta sigma) of the chosen DNV-RP-C203 curve
(monitor/sn_curves.py, thickness effect with the wall thickness), and the residue counts as
half cycles in the reported damage.  Optional mean-stress reduction for NON-welded base
material (DNV-RP-C203 section 2.5): Delta sigma_red = f_m Delta sigma,
f_m = (sigma_t + 0.6 sigma_c) / (sigma_t + sigma_c) for a cycle with tensile part sigma_t and
compressive part sigma_c; welded joints (the default) take no mean-stress effect.

Damage rate at the current sea state: closed-cycle damage accumulated over the last
``rate_window_s`` of data time per year (NaN until ``rate_window_s / 10`` counted); remaining
life with the design fatigue factor: min over hot spots (1 / DFF - D) / rate (years).

Durability: :class:`FatigueCounter` keeps its whole state in a
:class:`~.fatigue_store.FatigueStore` and commits every ``commit_interval_s`` of data time.
"""
from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass

import numpy as np

from ..settings import setting, validate_fields
from .fatigue_store import FatigueStore, resolve_store_path
from .rainflow_stream import StreamingRainflow
from .sn_curves import SNCurve, curve_names, sn_curve

SECONDS_PER_YEAR = 365.25 * 86400.0
#: Range histogram bin edges [Pa]: [0, 1e4), then 50 log-spaced bins to 1e9, then >= 1e9
HISTOGRAM_EDGES_PA = np.concatenate(([0.0], np.geomspace(1.0e4, 1.0e9, 51)))
MEAN_STRESS = ("none", "dnv_base_material")


@dataclass(frozen=True, kw_only=True)
class FatigueConfig:
    """Fatigue counting of the simulated riser (SI units)."""

    enabled: bool = setting(True, unit="", description="count fatigue damage of the simulated riser")
    sn_curve: str = setting("D-cp", unit="", choices=tuple(curve_names()),
                            description="DNV-RP-C203 S-N curve <class>[-cp|-fc], e.g. D-cp")
    scf: float = setting(1.0, unit="-", minimum=0.0, exclusive_minimum=True,
                         description="stress concentration factor on the hot-spot stress")
    thickness_m: float = setting(0.0, unit="m", minimum=0.0,
                                 description="wall thickness of the thickness effect; 0 = the riser's")
    mean_stress: str = setting("none", unit="", choices=MEAN_STRESS,
                               description="none (welded) or dnv_base_material (DNV-RP-C203 2.5)")
    design_fatigue_factor: float = setting(
        10.0, unit="-", minimum=1.0,
        description="DFF: allowed damage 1/DFF over the life (DNV-ST-F201 Table 5-9: high class)")
    sample_period_s: float = setting(0.1, unit="s", minimum=0.0, exclusive_minimum=True,
                                     description="hot-spot stress sampled this often (whole steps)")
    count_period_s: float = setting(60.0, unit="s", minimum=0.0, exclusive_minimum=True,
                                    description="data time between rainflow counts and riser/fatigue "
                                    "(the count is the stage's main cost: bench/bench_fatigue.py)")
    commit_interval_s: float = setting(60.0, unit="s", minimum=0.0, exclusive_minimum=True,
                                       description="data time between durable commits (lost at "
                                       "most on SIGKILL)")
    rate_window_s: float = setting(600.0, unit="s", minimum=0.0, exclusive_minimum=True,
                                   description="window of the damage rate")
    store_path: str = setting(":memory:", unit="",
                              description="SQLite store (file or directory); '' = "
                              "$XDG_STATE_HOME/riser_monitor (the shipped monitor.yaml); "
                              ":memory: = not kept")

    def __post_init__(self):
        validate_fields(self)


@dataclass(frozen=True, kw_only=True)
class FatigueSummary:
    """Mirror of riser_msgs/Fatigue (one value per station: the worse side)."""

    stamp_s: float                        # [s] data stamp of the newest sample counted
    sn_curve: str
    stress_concentration_factor: float    # SCF [-]
    design_fatigue_factor: float          # [-]
    depth_m: np.ndarray                   # [m]
    damage: np.ndarray                    # [-] closed cycles + residue as half cycles
    damage_rate_per_year: np.ndarray      # [1/year]; NaN before enough data
    worst_station: int
    worst_depth_m: float                  # [m]
    max_damage: float                     # [-]
    max_damage_rate_per_year: float       # [1/year]
    remaining_life_years: float           # [year]; inf at zero rate, NaN unknown
    counted_time_s: float                 # [s]
    store_path: str


def mean_stress_factor(smax_pa, smin_pa):
    """f_m of DNV-RP-C203 eq. (2.5.1) for cycles between smin and smax [-]."""
    st = np.maximum(smax_pa, 0.0)
    sc = np.maximum(-np.asarray(smin_pa), 0.0)
    tot = st + sc
    with np.errstate(invalid="ignore", divide="ignore"):
        f = np.where(tot > 0, (st + 0.6 * sc) / np.where(tot > 0, tot, 1.0), 1.0)
    return f


class FatigueCounter:
    """Damage of ``hotspots`` stress signals fed as sample blocks; durable in a store.

    ``push(stamps_s, stress_pa (n, hotspots))`` buffers; ``count()`` rainflow-counts the
    buffer; ``commit()`` writes the store.  Samples stamped at or before the store's last
    counted stamp are skipped (replay).
    """

    def __init__(self, config: FatigueConfig, *, identity: dict, depths_m, hotspots: int,
                 thickness_m: float, store_path: str):
        self.config = config
        self.curve: SNCurve = sn_curve(config.sn_curve)
        self.thickness_m = float(thickness_m)
        self.hotspots = int(hotspots)
        self.store = FatigueStore(store_path, identity, self.hotspots, depths_m)
        self.store_path = self.store.path
        s = self.store.load()
        self.damage = s["damage"]
        self.cycles = s["cycles"]
        nb = HISTOGRAM_EDGES_PA.size
        self.histograms = np.array([h if h.size == nb else np.zeros(nb) for h in s["histograms"]])
        self.rainflow = StreamingRainflow(self.hotspots, s["residues"], s["last_values"],
                                          s["trends"])
        self.last_stamp_s = s["last_stamp_s"]
        self.counted_s = s["counted_s"]
        self.resumed = math.isfinite(self.last_stamp_s)
        self._buf_t: list = []
        self._buf_y: list = []
        self._last_commit_s = self.last_stamp_s
        self._history = deque()           # (stamp, damage copy) for the rate
        self._residue_damage = None       # cache of the residue's half-cycle damage
        self.closed = False

    # ---- feeding ------------------------------------------------------------------------
    def push(self, stamp_s: float, stress_pa) -> bool:
        """One sample of every hot spot; False (skipped) when already counted before."""
        if not stamp_s > self.last_stamp_s or (self._buf_t and not stamp_s > self._buf_t[-1]):
            return False
        self._buf_t.append(float(stamp_s))
        self._buf_y.append(np.asarray(stress_pa, dtype=float).reshape(1, self.hotspots))
        return True

    def push_block(self, stamps_s, stress_pa) -> int:
        """Samples (n,) stamps x (n, hotspots) stresses; returns how many were taken (those
        after the last counted stamp)."""
        stamps = np.asarray(stamps_s, dtype=float).reshape(-1)
        y = np.asarray(stress_pa, dtype=float).reshape(stamps.size, self.hotspots)
        newest = self._buf_t[-1] if self._buf_t else self.last_stamp_s
        keep = stamps > newest
        if keep.any() and not np.all(np.diff(stamps[keep]) > 0):
            raise ValueError("stamps must increase")
        self._buf_t.extend(stamps[keep].tolist())
        self._buf_y.append(y[keep])
        return int(keep.sum())

    def effective_ranges_pa(self, start_pa, end_pa) -> np.ndarray:
        """|end - start| [Pa], reduced by f_m for ``mean_stress = dnv_base_material``."""
        rng = np.abs(np.asarray(end_pa) - np.asarray(start_pa))
        if self.config.mean_stress == "dnv_base_material":
            rng = rng * mean_stress_factor(np.maximum(start_pa, end_pa), np.minimum(start_pa, end_pa))
        return rng

    def _per_hotspot_damage(self, which: np.ndarray, ranges_pa: np.ndarray, count: float):
        """Miner damage of cycles of ``ranges_pa`` summed per hot spot ``which`` (one call)."""
        if ranges_pa.size == 0:
            return np.zeros(self.hotspots)
        n = self.curve.cycles_to_failure(ranges_pa, self.thickness_m)
        return np.bincount(which, weights=count / np.atleast_1d(n), minlength=self.hotspots)

    def count(self) -> int:
        """Rainflow-count the buffered samples; returns the number of cycles closed."""
        if not self._buf_t:
            return 0
        y = np.concatenate(self._buf_y, axis=0)
        t_last = self._buf_t[-1]
        self._counted_stamps = self._buf_t
        self._buf_t, self._buf_y = [], []
        start, end, sizes = self.rainflow.push_flat(y)
        closed = int(sizes.sum())
        if closed:
            which = np.repeat(np.arange(self.hotspots), sizes)
            rng = self.effective_ranges_pa(start, end)
            self.damage += self._per_hotspot_damage(which, rng, 1.0)
            self.cycles += sizes
            nb = HISTOGRAM_EDGES_PA.size
            b = np.searchsorted(HISTOGRAM_EDGES_PA, rng, side="right") - 1
            self.histograms += np.bincount(which * nb + b, minlength=self.hotspots * nb) \
                .reshape(self.hotspots, nb)
        self._residue_damage = None
        # data time counted: sample spacings, not the gaps (a stop, a restart) between them
        stamps = np.asarray(([self.last_stamp_s] if math.isfinite(self.last_stamp_s) else [])
                            + self._counted_stamps)
        gaps = np.diff(stamps)
        self.counted_s += float(np.sum(gaps[gaps <= 10.0 * self.config.sample_period_s]))
        self.last_stamp_s = t_last
        self._history.append((t_last, self.damage.copy()))
        while len(self._history) > 2 and self._history[1][0] <= t_last - self.config.rate_window_s:
            self._history.popleft()
        return closed

    def commit_due(self) -> bool:
        return math.isfinite(self.last_stamp_s) and (
            not math.isfinite(self._last_commit_s)
            or self.last_stamp_s - self._last_commit_s >= self.config.commit_interval_s)

    def commit(self) -> None:
        self.store.commit(self.damage, self.cycles, self.histograms, self.rainflow,
                          self.last_stamp_s, self.counted_s)
        self._last_commit_s = self.last_stamp_s

    def close(self) -> None:
        """Count what is buffered, commit, close the store (once; later calls do nothing)."""
        if self.closed:
            return
        self.closed = True
        self.count()
        if math.isfinite(self.last_stamp_s):
            self.commit()
        self.store.close()

    # ---- answers ------------------------------------------------------------------------
    def total_damage(self) -> np.ndarray:
        """Closed cycles plus the residue as half cycles, per hot spot [-]."""
        if self._residue_damage is None:
            a, b, sizes = self.rainflow.closed_residue_pairs()
            which = np.repeat(np.arange(self.hotspots), sizes)
            self._residue_damage = self._per_hotspot_damage(
                which, self.effective_ranges_pa(a, b), 0.5)
        return self.damage + self._residue_damage

    def damage_rate_per_year(self) -> np.ndarray:
        """Closed-cycle damage over the last ``rate_window_s`` per year; NaN too early."""
        if len(self._history) < 2:
            return np.full(self.hotspots, math.nan)
        (t0, d0), (t1, d1) = self._history[0], self._history[-1]
        if t1 - t0 < 0.1 * self.config.rate_window_s:
            return np.full(self.hotspots, math.nan)
        return (d1 - d0) / (t1 - t0) * SECONDS_PER_YEAR


class FatigueStage:
    """Hot-spot stresses of a RiserSimulator recorded inside its kernel, counted.

    The chain advances the simulator with ``advance_recorded(duration, heave,
    probe_depths_m, record_every_s=sample_period_s)`` and hands the record to
    ``take_record(t0_data_s, rec)``; ``after_advance()`` counts / commits when due and returns a :class:`FatigueSummary` when
    a count happened.
    """

    def __init__(self, params, config: FatigueConfig, disc, station_index, *,
                 store_name: str = "riser"):
        self.params = params
        self.config = config
        self.station_index = np.asarray(station_index, dtype=int)
        self.depth_m = np.asarray(disc.z_m, dtype=float)[self.station_index]
        self.n_stations = self.station_index.size
        wall = 0.5 * (params.outer_diameter_m - params.inner_diameter_m)
        thickness = config.thickness_m or wall
        identity = {"riser_fingerprint": params.fingerprint(), "tension_model": params.tension_model,
                    "sn_curve": config.sn_curve, "scf": float(config.scf),
                    "thickness_m": float(thickness), "mean_stress": config.mean_stress,
                    "depth_m": [round(float(d), 6) for d in self.depth_m]}
        path = resolve_store_path(config.store_path, params.fingerprint(), store_name)
        self.counter = FatigueCounter(config, identity=identity, depths_m=self.depth_m,
                                      hotspots=2 * self.n_stations, thickness_m=thickness,
                                      store_path=path)
        p = params
        self._axial = config.scf / p.steel_area_m2                              # [1/m^2]
        self._bend = config.scf * p.youngs_modulus_pa * p.outer_diameter_m / 2.0  # [Pa m]
        self._t0_n = p.static_tension_n(self.depth_m)
        # T_d at the stations = gd h + G x: the simulator's node averaging of the half-node
        # tension (RiserSimulator.dynamic_tension_n) folded into the seam's C and D once, so a
        # sample costs elementwise products of (stations x axial states) only
        S = disc.segments
        avg = np.zeros((self.n_stations, S))
        for r, j in enumerate(self.station_index):
            if j == 0:
                avg[r, 0] = 1.0
            elif j == S:
                avg[r, S - 1] = 1.0
            else:
                avg[r, j - 1] = avg[r, j] = 0.5
        self._gd = avg @ np.asarray(disc.ss_d, dtype=float)
        self._g = np.ascontiguousarray(avg @ np.asarray(disc.ss_c, dtype=float)) \
            if disc.n_axial_states else None
        self._dz = disc.dz_m
        self._dz2 = disc.dz_m**2
        inner = (self.station_index > 0) & (self.station_index < S)
        self._inner = inner
        ii = self.station_index[inner]
        # nodes recorded: each inner station and its two neighbours (w'' stencil)
        self._nodes = np.concatenate((ii - 1, ii, ii + 1))
        # raw samples (stamp, w at _nodes, h, x) in preallocated rows, turned into stresses once
        # per count (numpy on whole blocks); grown by doubling when a count period is longer
        self._n_raw = 0
        self._alloc_raw(int(config.count_period_s / config.sample_period_s) + 64,
                        disc.n_axial_states)
        self._next_count_s = -math.inf
        self.latest: FatigueSummary | None = None

    @property
    def store_path(self) -> str:
        return self.counter.store_path

    def stress_from_raw(self, w_nodes, heave_m, axial_state) -> np.ndarray:
        """(n, 2 n_stations) sigma_hs, +x side then -x side (module docstring) [Pa], from n
        samples of w at ``_nodes`` (n, 3 k), heave (n,) and the axial state (n, m)."""
        w = np.asarray(w_nodes, dtype=float)
        n = w.shape[0]
        k = self._nodes.size // 3
        curv = np.zeros((n, self.n_stations))
        curv[:, self._inner] = (w[:, 2 * k:] - 2.0 * w[:, k:2 * k] + w[:, :k]) / self._dz2
        td = np.asarray(heave_m, dtype=float)[:, None] * self._gd[None, :]
        if self._g is not None:
            td = td + np.asarray(axial_state, dtype=float) @ self._g.T
        ax = self._axial * (self._t0_n[None, :] + td)
        bd = self._bend * curv
        return np.concatenate((ax + bd, ax - bd), axis=1)

    def hot_spot_stress_pa(self, sim) -> np.ndarray:
        """(2 n_stations,) sigma_hs of the simulator's current state [Pa]."""
        return self.stress_from_raw(sim.deflection_m[self._nodes][None, :], [sim.heave_m],
                                    sim.axial_state[None, :])[0]

    def _alloc_raw(self, rows: int, n_axial: int) -> None:
        old = (self._raw_t, self._raw_w, self._raw_h, self._raw_x) if self._n_raw else None
        self._raw_t = np.empty(rows)
        self._raw_w = np.empty((rows, self._nodes.size))
        self._raw_h = np.empty(rows)
        self._raw_x = np.empty((rows, n_axial))
        if old is not None:
            k = self._n_raw
            for new, prev in zip((self._raw_t, self._raw_w, self._raw_h, self._raw_x), old):
                new[:k] = prev[:k]

    @property
    def probe_depths_m(self) -> np.ndarray:
        """Depths of the stencil nodes to record (``RiserSimulator.advance_recorded``) [m]."""
        return self._nodes * self._dz

    def take_record(self, t0_data_s: float, rec: dict) -> None:
        """Keep the samples of one ``advance_recorded(probe_depths_m, record_every_s=
        sample_period_s)`` call (w at the stencil nodes, heave, axial state, recorded inside
        the compiled kernel: no Python per sample); stresses are formed per count."""
        k = rec["time_s"].size
        if not k:
            return
        if not np.array_equal(rec["probe_nodes"], self._nodes):
            raise ValueError("record's probe nodes are not the fatigue stencil nodes")
        i = self._n_raw
        if i + k > self._raw_t.size:
            self._alloc_raw(2 * (i + k), self._raw_x.shape[1])
        self._raw_t[i:i + k] = t0_data_s + rec["time_s"]
        self._raw_w[i:i + k] = rec["deflection_m"]
        self._raw_h[i:i + k] = rec["heave_m"]
        self._raw_x[i:i + k] = rec["axial_state"]
        self._n_raw = i + k

    def flush_raw(self) -> None:
        """Turn the raw samples into hot-spot stresses and hand them to the counter."""
        k = self._n_raw
        if not k:
            return
        stress = self.stress_from_raw(self._raw_w[:k], self._raw_h[:k], self._raw_x[:k])
        self.counter.push_block(self._raw_t[:k], stress)
        self._n_raw = 0

    def after_advance(self, now_s: float) -> FatigueSummary | None:
        if not now_s >= self._next_count_s:
            return None
        self._next_count_s = now_s + self.config.count_period_s
        self.flush_raw()
        self.counter.count()
        if self.counter.commit_due():
            self.counter.commit()
        if not math.isfinite(self.counter.last_stamp_s):
            return None
        self.latest = self.summary()
        return self.latest

    def summary(self) -> FatigueSummary:
        c = self.counter
        n = self.n_stations
        tot = c.total_damage()
        dmg = np.maximum(tot[:n], tot[n:])
        rate2 = c.damage_rate_per_year()
        rate = np.fmax(rate2[:n], rate2[n:])
        worst = int(np.argmax(dmg))
        allow = 1.0 / self.config.design_fatigue_factor
        with np.errstate(divide="ignore", invalid="ignore"):
            life = np.where(tot >= allow, 0.0,
                            np.where(rate2 > 0, (allow - tot) / rate2, math.inf))
        life = np.where(np.isnan(rate2), math.nan, life)
        remaining = float(np.nanmin(life)) if np.any(np.isfinite(life) | np.isinf(life)) and \
            not np.all(np.isnan(life)) else math.nan
        return FatigueSummary(
            stamp_s=c.last_stamp_s, sn_curve=self.config.sn_curve,
            stress_concentration_factor=float(self.config.scf),
            design_fatigue_factor=float(self.config.design_fatigue_factor),
            depth_m=self.depth_m, damage=dmg, damage_rate_per_year=rate, worst_station=worst,
            worst_depth_m=float(self.depth_m[worst]), max_damage=float(dmg[worst]),
            max_damage_rate_per_year=float(np.nanmax(rate)) if np.any(np.isfinite(rate)) else math.nan,
            remaining_life_years=remaining, counted_time_s=c.counted_s,
            store_path=self.store_path)

    def close(self) -> None:
        self.flush_raw()
        self.counter.close()
