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

from ..physics.nonlinear.fdm import ProbeRecorder
from ..settings import setting, validate_fields
from .fatigue_store import FatigueStore, resolve_store_path
from .rainflow_stream import StreamingRainflow, count_signal
from .sn_curves import SNCurve, curve_names, sn_curve

try:  # numba is optional: the plain-Python loop gives the same numbers, slower
    import numba
except ImportError:  # pragma: no cover - numba is in requirements.txt
    numba = None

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
        self.sn_params = self.curve.kernel_params(self.thickness_m,
                                            config.mean_stress == "dnv_base_material")
        self.hotspots = int(hotspots)
        self.store = FatigueStore(store_path, identity, self.hotspots, depths_m)
        self.store_path = self.store.path
        s = self.store.load()
        self.damage = s["damage"]
        self.cycles = s["cycles"]
        nb = HISTOGRAM_EDGES_PA.size
        hist = np.asarray(s["histograms"], dtype=float)
        self.histograms = np.ascontiguousarray(hist) if hist.shape == (self.hotspots, nb) \
            else np.zeros((self.hotspots, nb))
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
        self.cycles_closed = 0            # closed cycles counted by this counter (not stored)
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

    def count(self) -> int:
        """Rainflow-count the samples buffered by ``push`` / ``push_block``; returns the number
        of cycles closed."""
        if not self._buf_t:
            return 0
        y = np.concatenate(self._buf_y, axis=0)
        buf = np.empty((self.hotspots, y.shape[0] + 1))
        buf[:, 1:] = y.T
        stamps = np.asarray(self._buf_t)
        self._buf_t, self._buf_y = [], []
        return self.count_rows(stamps, buf, stamps.size)

    def first_new(self, stamps_s, rows: int) -> int:
        """Index of the first of ``stamps_s[:rows]`` (increasing) after the last counted stamp
        (the ones before are a replay: skipped)."""
        stamps = stamps_s[:rows]
        i0 = int(np.searchsorted(stamps, self.last_stamp_s, side="right"))
        if rows - i0 > 1 and not np.all(np.diff(stamps[i0:]) > 0):
            raise ValueError("stamps must increase")
        return i0

    def count_rows(self, stamps_s, buf, rows: int) -> int:
        """Rainflow-count ``rows`` samples stamped ``stamps_s[:rows]`` (increasing) whose
        stresses are ``buf[:, 1:rows + 1]`` (one row per hot spot; column 0 is scratch); samples
        stamped at or before the last counted stamp are skipped (replay).  Each closed cycle's
        damage, count and range bin are added in one compiled call; returns the cycles closed."""
        i0 = self.first_new(stamps_s, rows)
        if i0 >= rows:
            return 0
        closed = self.rainflow.push_miner(buf[:, i0:], rows - i0, self.sn_params, self.damage,
                                          self.cycles, self.histograms, HISTOGRAM_EDGES_PA)
        self.counted(stamps_s[i0:rows], closed)
        return closed

    def counted(self, stamps_s, closed: int) -> None:
        """Book-keeping after counting the samples stamped ``stamps_s`` (``closed`` cycles)."""
        self.cycles_closed += closed
        self._residue_damage = None
        # data time counted: sample spacings, not the gaps (a stop, a restart) between them
        gaps = np.diff(stamps_s)
        counted = float(np.sum(gaps[gaps <= 10.0 * self.config.sample_period_s]))
        if math.isfinite(self.last_stamp_s) and stamps_s[0] - self.last_stamp_s <= \
                10.0 * self.config.sample_period_s:
            counted += float(stamps_s[0] - self.last_stamp_s)
        self.counted_s += counted
        t_last = float(stamps_s[-1])
        self.last_stamp_s = t_last
        self._history.append((t_last, self.damage.copy()))
        while len(self._history) > 2 and self._history[1][0] <= t_last - self.config.rate_window_s:
            self._history.popleft()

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
            self._residue_damage = self.rainflow.residue_damage(self.sn_params)
        return self.damage + self._residue_damage

    def damage_rate_per_year(self) -> np.ndarray:
        """Closed-cycle damage over the last ``rate_window_s`` per year; NaN too early."""
        if len(self._history) < 2:
            return np.full(self.hotspots, math.nan)
        (t0, d0), (t1, d1) = self._history[0], self._history[-1]
        if t1 - t0 < 0.1 * self.config.rate_window_s:
            return np.full(self.hotspots, math.nan)
        return (d1 - d0) / (t1 - t0) * SECONDS_PER_YEAR


def _stress_count_py(w, x, aux, i0, rows, inner, coef, gd, g, cols, t0, axial, bend, dz2, first,
                     trends, stack, stack_len, last, sn, damage, cycles, hist, edges, buf):
    """Form the hot-spot stresses of record rows i0..rows-1 and rainflow-count them, in one
    compiled call: station s's sigma_hs on the +x side (hot spot s) and the -x side (hot spot
    n + s) are (module docstring) SCF (T_0 + T_d) / A +- SCF E w'' D_o / 2 with
    T_d = gd h + g x[cols] (``cols``: the axial states that enter T_d) and w'' = sum_b coef[b, q]
    w[b k + q] / dz^2 from the recorded stencil nodes, the simulator scheme's curvature stencil
    (block b = offset b of ``disc.curvature_stencil()``, summed from the last block to the first:
    (w_{j+1} - 2 w_j) + w_{j-1} for the second-order scheme; ``inner[q]``: the station of
    stencil q; w'' = 0 at the hinges).  They are formed
    record by record (w[r] is read in order) into ``buf[:, 1:]`` (one row per hot spot), then
    each hot spot is counted by :func:`~.rainflow_stream.count_signal` (its damage, cycles,
    histogram and state updated in place).  Returns the cycles closed, or -1 (nothing
    changed) if a stress is not finite."""
    n = t0.shape[0]
    m = cols.shape[0]
    k = inner.shape[0]
    nb = coef.shape[0]
    cnt = rows - i0
    for r in range(i0, rows):
        o = r - i0 + 1
        h = aux[r, 1]
        for s in range(n):
            td = gd[s] * h
            for a in range(m):
                td += g[s, a] * x[r, cols[a]]
            ax = axial * (t0[s] + td)
            buf[s, o] = ax
            buf[n + s, o] = ax
        for q in range(k):
            s = inner[q]
            cu = coef[nb - 1, q] * w[r, (nb - 1) * k + q]
            for b in range(nb - 2, -1, -1):
                cu += coef[b, q] * w[r, b * k + q]
            bd = bend * (cu / dz2)
            buf[s, o] += bd
            buf[n + s, o] -= bd
    for j in range(2 * n):                    # finite first: all or nothing is counted
        for o in range(1, cnt + 1):
            if not np.isfinite(buf[j, o]):
                return -1
    c = 0
    start = 1 if first else 0
    none = buf[0, :0]                          # no cycle list: only the damage is kept
    for j in range(2 * n):
        buf[j, 0] = last[j]
        c = count_signal(buf[j, :cnt + 1], start, first, j, trends, stack, stack_len, none, none,
                         c, sn, damage, cycles, hist, edges)
        last[j] = buf[j, cnt]
    return c


_stress_count = numba.njit(cache=True)(_stress_count_py) if numba is not None else _stress_count_py


class FatigueStage:
    """Hot-spot stresses of a RiserSimulator, recorded inside its kernel, counted.

    The chain advances the simulator with ``advance(duration, heave,
    recorder=stage.recorder_at(t0_data_s))``: the compiled kernel appends w at the w'' stencil
    nodes, the axial state and the heave every ``sample_period_s`` to the stage's
    preallocated :class:`~..physics.nonlinear.fdm.ProbeRecorder` (nothing is made per chunk);
    ``after_advance(now)`` forms the stresses and rainflow-counts them when a count is due (two
    compiled calls per ``count_period_s``), commits when due and returns a
    :class:`FatigueSummary` when a count happened.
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
        self._t0_n = np.asarray(p.static_tension_n(self.depth_m), dtype=float)
        # T_d at the stations = gd h + G x: the simulator's node averaging of the half-node
        # tension (RiserSimulator.dynamic_tension_n) folded into the seam's C and D once, so a
        # sample costs a small product per station
        S = disc.segments
        avg = np.zeros((self.n_stations, S))
        for r, j in enumerate(self.station_index):
            if j == 0:
                avg[r, 0] = 1.0
            elif j == S:
                avg[r, S - 1] = 1.0
            else:
                avg[r, j - 1] = avg[r, j] = 0.5
        self._gd = np.ascontiguousarray(avg @ np.asarray(disc.ss_d, dtype=float))
        m = disc.n_axial_states
        self._g = np.ascontiguousarray(avg @ np.asarray(disc.ss_c, dtype=float)) if m \
            else np.zeros((self.n_stations, 0))
        # only the states that enter T_d (the axial velocities do not): half the products
        self._g_cols = np.flatnonzero(np.any(self._g != 0.0, axis=0)).astype(np.int64)
        self._g_sel = np.ascontiguousarray(self._g[:, self._g_cols])
        self._dz2 = disc.dz_m**2
        inner = (self.station_index > 0) & (self.station_index < S)
        self._inner = np.flatnonzero(inner).astype(np.int64)
        ii = self.station_index[inner]
        # nodes recorded: each inner station's w'' stencil of the simulator's scheme (3 nodes for
        # the second-order one, 5 for the fourth-order default), block by offset; a node beyond a
        # hinge is its mirror image with the coefficient negated (w_{-k} = -w_k)
        offsets, weights = disc.curvature_stencil()
        blocks, coef = [], []
        for off, c in zip(offsets, weights):
            j = ii + off
            mirror = (j < 0) | (j > S)
            blocks.append(np.where(j < 0, -j, np.where(j > S, 2 * S - j, j)))
            coef.append(np.where(mirror, -c, c))
        self._nodes = np.concatenate(blocks).astype(np.int64)
        self._coef = np.ascontiguousarray(np.array(coef, dtype=float).reshape(len(offsets), ii.size))
        rows = min(int(config.count_period_s / config.sample_period_s), 100_000) + 64
        self.recorder = ProbeRecorder(self._nodes, config.sample_period_s, m, capacity=rows)
        self._stress = np.empty((2 * self.n_stations, rows + 1))  # the count's scratch
        self._next_count_s = -math.inf
        self.latest: FatigueSummary | None = None
        self._warm_up()

    def _warm_up(self) -> None:
        """Compile (or load from numba's cache) the count, residue and store kernels now, at
        start-up, not in the first data callback (loading takes ~0.1-1 s on a busy machine)."""
        c = self.counter
        trends, stack, stack_len, last = c.rainflow.state_arrays()
        _stress_count(self.recorder.w, self.recorder.x, self.recorder.aux, 0, 0, self._inner, self._coef,
                      self._gd, self._g_sel, self._g_cols, self._t0_n, self._axial, self._bend,
                      self._dz2, False, trends, stack, stack_len, last, c.sn_params, c.damage,
                      c.cycles, c.histograms, HISTOGRAM_EDGES_PA, self._stress)
        c.rainflow.residue_damage(c.sn_params)
        c.rainflow.residue_flat()

    @property
    def store_path(self) -> str:
        return self.counter.store_path

    def recorder_at(self, t0_data_s: float) -> ProbeRecorder:
        """The recorder for a chunk whose simulated time 0 is data time ``t0_data_s`` [s]."""
        self.recorder.time_offset_s = t0_data_s
        return self.recorder

    def stress_from_record(self, w_nodes, axial_state, heave_m) -> np.ndarray:
        """(n, 2 n_stations) sigma_hs, +x side then -x side [Pa], of n samples of w at the
        stencil nodes (n, 3 k), the axial state (n, m) and the heave (n,): the readable numpy
        form of what the compiled count forms (tests check they agree)."""
        w = np.asarray(w_nodes, dtype=float)
        nb, k = self._coef.shape
        cu = self._coef[nb - 1] * w[:, (nb - 1) * k:nb * k]
        for b in range(nb - 2, -1, -1):
            cu = cu + self._coef[b] * w[:, b * k:(b + 1) * k]
        curv = np.zeros((w.shape[0], self.n_stations))
        curv[:, self._inner] = cu / self._dz2
        td = np.asarray(heave_m, dtype=float)[:, None] * self._gd[None, :] + \
            np.asarray(axial_state, dtype=float) @ self._g.T
        ax = self._axial * (self._t0_n[None, :] + td)
        bd = self._bend * curv
        return np.concatenate((ax + bd, ax - bd), axis=1)

    def hot_spot_stress_pa(self, sim) -> np.ndarray:
        """(2 n_stations,) sigma_hs of the simulator's current state, +x side then -x side [Pa]."""
        return self.stress_from_record(sim.deflection_m[self._nodes][None, :],
                                       sim.axial_state[None, :], [sim.heave_m])[0]

    def flush_record(self) -> None:
        """Form the recorded samples' stresses and count them (one compiled pass); samples
        stamped at or before the last counted stamp are skipped (replay)."""
        rec = self.recorder
        k = rec.rows
        if not k:
            return
        c = self.counter
        i0 = c.first_new(rec.t, k)
        if i0 < k:
            if k + 1 > self._stress.shape[1]:
                self._stress = np.empty((2 * self.n_stations, 2 * k + 1))
            rf = c.rainflow
            first = rf.prepare(k - i0)
            trends, stack, stack_len, last = rf.state_arrays()
            closed = _stress_count(rec.w, rec.x, rec.aux, i0, k, self._inner, self._coef, self._gd,
                                   self._g_sel, self._g_cols, self._t0_n, self._axial, self._bend, self._dz2, first, trends,
                                   stack, stack_len, last, c.sn_params, c.damage, c.cycles,
                                   c.histograms, HISTOGRAM_EDGES_PA, self._stress)
            if closed < 0:
                raise FloatingPointError("fatigue: a recorded sample is not finite")
            c.counted(rec.t[i0:k], closed)
        rec.clear()

    def after_advance(self, now_s: float) -> FatigueSummary | None:
        if not now_s >= self._next_count_s:
            return None
        self._next_count_s = now_s + self.config.count_period_s
        self.flush_record()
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

    def finish(self) -> FatigueSummary | None:
        """At the end of the data: count what is recorded and return the summary of everything
        counted, or None when nothing was counted since the last summary.  Without it the last
        summary would lag the store by up to ``count_period_s`` of data."""
        self.flush_record()
        if not math.isfinite(self.counter.last_stamp_s):
            return None
        last = self.latest
        if last is not None and last.stamp_s == self.counter.last_stamp_s \
                and last.counted_time_s == self.counter.counted_s:
            return None
        self.latest = self.summary()
        return self.latest

    def close(self) -> None:
        self.flush_record()
        self.counter.close()
