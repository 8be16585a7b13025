"""S-N curves of DNV-RP-C203 (Fatigue design of offshore steel structures, edition 2016 /
amended 2019, section 2.4) and the Palmgren-Miner sum.

A curve gives the number of cycles to failure N of a constant stress range Delta sigma (eq.
2.4.1, with the thickness effect of eq. 2.4.3)::

    log10 N = log10 a_bar - m log10( Delta sigma [MPa] (t / t_ref)^k ),   t = max(t, t_ref)

two-slope (m1, log a1 for N <= N_knee; m2 = 5, log a2 beyond) in air (knee at 1e7 cycles,
Table 2-1) and in seawater with cathodic protection (knee at 1e6, Table 2-2); one slope in
free corrosion (Table 2-4).  t_ref = 25 mm for welded joints other than tubular joints (and
for the riser girth welds classed D, E, F...); thickness exponent k per class (Table 2-1).
The two segments of a curve meet at the knee to within the table's rounding of log a
(< 0.2 % in stress; tests/test_fatigue_sn.py checks every class).

Palmgren-Miner (eq. 2.2.1): D = sum_i n_i / N(Delta sigma_i); failure at D = 1; the design
fatigue factor DFF (DNV-ST-F201 Table 5-9: 3, 6, 10 for safety class low, normal, high)
allows D <= 1 / DFF over the service life.

Curves are chosen by name: ``"D"`` (environment ``air``), ``"D-cp"`` (seawater with cathodic
protection), ``"D-fc"`` (free corrosion); classes B1, B2, C, C1, C2, D, E, F, F1, F3, G, W1,
W2, W3.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

#: environment -> (table, cycles at the knee)
ENVIRONMENTS = {"air": ("Table 2-1", 1.0e7), "cp": ("Table 2-2", 1.0e6),
                "fc": ("Table 2-4", math.inf)}

# class: (m1, log a1 air, log a1 cp, log a free corrosion, log a2 (air and cp, m2 = 5), k)
# DNV-RP-C203 (2016) Tables 2-1, 2-2, 2-4.
_TABLE = {
    "B1": (4.0, 15.117, 14.917, 12.436, 17.146, 0.00),
    "B2": (4.0, 14.885, 14.685, 12.262, 16.856, 0.00),
    "C":  (3.0, 12.592, 12.192, 12.115, 16.320, 0.05),
    "C1": (3.0, 12.449, 12.049, 11.972, 16.081, 0.10),
    "C2": (3.0, 12.301, 11.901, 11.824, 15.835, 0.15),
    "D":  (3.0, 12.164, 11.764, 11.687, 15.606, 0.20),
    "E":  (3.0, 12.010, 11.610, 11.533, 15.350, 0.20),
    "F":  (3.0, 11.855, 11.455, 11.378, 15.091, 0.25),
    "F1": (3.0, 11.699, 11.299, 11.222, 14.832, 0.25),
    "F3": (3.0, 11.546, 11.146, 11.068, 14.576, 0.25),
    "G":  (3.0, 11.398, 10.998, 10.921, 14.330, 0.25),
    "W1": (3.0, 11.261, 10.861, 10.784, 14.101, 0.25),
    "W2": (3.0, 11.107, 10.707, 10.630, 13.845, 0.25),
    "W3": (3.0, 10.970, 10.570, 10.493, 13.617, 0.25),
}
CLASSES = tuple(_TABLE)
_MPA = 1.0e6


@dataclass(frozen=True, kw_only=True)
class SNCurve:
    """One DNV-RP-C203 curve (stress ranges in Pa at the interface, MPa inside the formula)."""

    name: str                      # e.g. "D-cp"
    table: str                     # the DNV-RP-C203 table it comes from
    m1: float                      # [-] slope for N <= knee_cycles
    log_a1: float                  # [-] log10 a_bar of the first segment (MPa units)
    m2: float                      # [-] slope beyond the knee (= m1 for one-slope curves)
    log_a2: float                  # [-] log10 a_bar of the second segment (MPa units)
    knee_cycles: float             # [-] N at the slope change (inf: one slope)
    thickness_exponent: float      # k [-] of eq. (2.4.3)
    reference_thickness_m: float = 0.025  # t_ref [m]

    def __post_init__(self):
        for name in ("m1", "m2", "log_a1", "log_a2", "knee_cycles", "reference_thickness_m"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and v > 0 and not math.isnan(v)):
                raise ValueError(f"{name} must be a number > 0, got {v!r}")
        if not (isinstance(self.thickness_exponent, (int, float)) and self.thickness_exponent >= 0):
            raise ValueError(f"thickness_exponent must be >= 0, got {self.thickness_exponent!r}")

    @property
    def knee_range_pa(self) -> float:
        """Stress range at the knee [Pa] (from the first segment; 0 for one slope)."""
        if not math.isfinite(self.knee_cycles):
            return 0.0
        return 10.0 ** ((self.log_a1 - math.log10(self.knee_cycles)) / self.m1) * _MPA

    def thickness_factor(self, thickness_m: float) -> float:
        """(t / t_ref)^k with t = max(t, t_ref) (eq. 2.4.3) [-]."""
        if not (thickness_m > 0):
            raise ValueError(f"thickness_m must be > 0, got {thickness_m!r}")
        return max(thickness_m / self.reference_thickness_m, 1.0) ** self.thickness_exponent

    def cycles_to_failure(self, stress_range_pa, thickness_m: float = 0.025):
        """N(Delta sigma) [-] (eq. 2.4.1/2.4.3); inf for a zero range.  Array in, array out."""
        s = np.asarray(stress_range_pa, dtype=float) * (self.thickness_factor(thickness_m) / _MPA)
        with np.errstate(divide="ignore"):
            logs = np.log10(np.abs(s))
        n1 = self.log_a1 - self.m1 * logs
        n2 = self.log_a2 - self.m2 * logs
        logn = np.where(n1 <= math.log10(self.knee_cycles), n1, n2)
        out = 10.0 ** logn
        return float(out) if out.ndim == 0 else out

    def damage(self, stress_range_pa, counts=1.0, thickness_m: float = 0.025) -> float:
        """Palmgren-Miner sum D = sum n_i / N(Delta sigma_i) [-] (eq. 2.2.1)."""
        s = np.atleast_1d(np.asarray(stress_range_pa, dtype=float))
        n = np.broadcast_to(np.asarray(counts, dtype=float), s.shape)
        if s.size == 0:
            return 0.0
        return float(np.sum(n / np.atleast_1d(self.cycles_to_failure(s, thickness_m))))


def sn_curve(name: str) -> SNCurve:
    """The curve called ``name``: ``<class>`` (air), ``<class>-cp`` (seawater with cathodic
    protection) or ``<class>-fc`` (free corrosion), e.g. ``"F1-cp"``."""
    cls, _, env = str(name).partition("-")
    env = env or "air"
    if cls not in _TABLE or env not in ENVIRONMENTS:
        raise ValueError(f"unknown S-N curve {name!r}: use <class>[-cp|-fc] with class one of "
                         f"{', '.join(CLASSES)}")
    m1, la_air, la_cp, la_fc, la2, k = _TABLE[cls]
    table, knee = ENVIRONMENTS[env]
    if env == "fc":
        return SNCurve(name=f"{cls}-fc", table=table, m1=m1, log_a1=la_fc, m2=m1, log_a2=la_fc,
                       knee_cycles=math.inf, thickness_exponent=k)
    return SNCurve(name=cls if env == "air" else f"{cls}-cp", table=table, m1=m1,
                   log_a1=la_air if env == "air" else la_cp, m2=5.0, log_a2=la2,
                   knee_cycles=knee, thickness_exponent=k)


def curve_names() -> list:
    """Every selectable name."""
    return [c + s for c in CLASSES for s in ("", "-cp", "-fc")]
