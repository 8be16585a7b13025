"""Shipped stability maps (paper Figs. 2-3 and the static-buckling limit) and their loaders.

Files live in ``riser_monitor/data/maps/`` (package data), one netCDF-3 file per map
(``physics.gridstore`` format): the Omega and a axes, ``max_multiplier`` and
``unstable`` over them, every riser parameter, N and the parameter fingerprint.

* Fig. 2: k = L W_a / a_c, A1 in {6.75e3, 13.5e3, 27.0e3}
* Fig. 3: A1 = 13.5e3, k in {L W_a/(2 a_c), L W_a/a_c, 2 L W_a/a_c}
  (the middle panel of Fig. 3 is the middle panel of Fig. 2: one file)
* ``buckling_f_k.nc``: critical static set-down over pretension factor f and stiffness k.

``load_floquet_map(params)`` returns the shipped map computed for exactly this riser:
the file in ``data/maps/`` whose stored fingerprint equals ``params.fingerprint()``
(``map_index``; e.g. ``floquet_a1_13500_extensible.nc`` for the extensible riser), and
otherwise refuses with ``MapMismatchError`` listing what is shipped and naming the
parameters that differ from the default map.  ``generate_maps`` (``analysis maps``)
recomputes the paper's five; ``bench/generate_extensible_maps.py`` the extensible one.
"""
from __future__ import annotations

import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..physics.linear.buckling import BucklingMap, critical_set_down_m, static_buckling_map
from .store import GridMap, MapMismatchError, load_for_riser
from .catalogue import find_maps, shipped_listing
from ..physics.model.params import RiserParams

MAPS_DIR = Path(__file__).resolve().parents[1] / "data" / "maps"
OMEGA_RANGE_RAD_S = (0.1, 2.2)        # paper section 3.3
AMPLITUDE_RANGE_M = (0.0, 5.0)
N_OMEGA = 211                         # 0.01 rad/s spacing
N_AMPLITUDE = 101                     # 0.05 m spacing
DEFAULT_MAP = "floquet_a1_13500"
BUCKLING_MAP = "buckling_f_k"
BUCKLING_F_GRID = np.round(np.linspace(1.1, 2.0, 19), 6)
BUCKLING_K_FACTORS = np.round(np.linspace(0.25, 3.0, 23), 6)   # k / (L W_a / a_c)

__all__ = ["MapSpec", "floquet_map_specs", "shipped_map_path", "load_floquet_map", "find_floquet_map_path",
           "load_buckling_map", "generate_maps", "MapMismatchError", "MAPS_DIR"]


@dataclass(frozen=True)
class MapSpec:
    name: str                 # file stem in data/maps
    params: RiserParams
    figure: str               # which paper panel(s) it stands beside
    label: str                # short legend text


def floquet_map_specs(base: RiserParams | None = None) -> list[MapSpec]:
    """The five distinct Floquet maps of Figs. 2 and 3."""
    base = base or RiserParams()
    k0 = base.length_m * base.submerged_weight_n_m / base.critical_amplitude_m
    return [
        MapSpec("floquet_a1_6750", base.replace(a1=6.75e3, compensator_stiffness_n_m=None),
                "Fig. 2(1)", "A1 = 6.75e3, k = L W_a/a_c"),
        MapSpec("floquet_a1_13500", base.replace(a1=13.5e3, compensator_stiffness_n_m=None),
                "Fig. 2(2), Fig. 3(2)", "A1 = 13.5e3, k = L W_a/a_c"),
        MapSpec("floquet_a1_27000", base.replace(a1=27.0e3, compensator_stiffness_n_m=None),
                "Fig. 2(3)", "A1 = 27.0e3, k = L W_a/a_c"),
        MapSpec("floquet_k_half", base.replace(a1=13.5e3, compensator_stiffness_n_m=0.5 * k0),
                "Fig. 3(1)", "A1 = 13.5e3, k = L W_a/(2 a_c)"),
        MapSpec("floquet_k_double", base.replace(a1=13.5e3, compensator_stiffness_n_m=2.0 * k0),
                "Fig. 3(3)", "A1 = 13.5e3, k = 2 L W_a/a_c"),
    ]


def shipped_map_path(name: str = DEFAULT_MAP, maps_dir: Path | None = None) -> Path:
    """Path of a shipped map file by name (``floquet_a1_13500``, ``buckling_f_k``, ...)."""
    maps_dir = Path(maps_dir) if maps_dir is not None else MAPS_DIR
    known = [s.name for s in floquet_map_specs()] + [BUCKLING_MAP]
    stem = name[:-3] if name.endswith(".nc") else name
    if stem not in known:
        raise ValueError(f"unknown shipped map {name!r}; known: {known}")
    path = maps_dir / f"{stem}.nc"
    if not path.is_file():
        raise FileNotFoundError(f"shipped map {path} is missing; regenerate with `analysis maps`")
    return path


def find_floquet_map_path(params: RiserParams, maps_dir: Path | None = None) -> Path | None:
    """The shipped Floquet map file made for exactly this riser (fingerprint), or None.

    Several matches (same riser, other N): the one with the most Galerkin modes.
    """
    found = find_maps(Path(maps_dir) if maps_dir is not None else MAPS_DIR, "floquet",
                      params.fingerprint())
    return max(found, key=lambda e: e.n_modes).path if found else None


def load_floquet_map(params: RiserParams, path=None, maps_dir: Path | None = None) -> GridMap:
    """The Floquet map for exactly this riser.

    With ``path``: load it, refusing another riser (``MapMismatchError`` names the
    differing parameters).  Without: the shipped map whose stored fingerprint equals
    ``params.fingerprint()`` (riser and tension model); if none does, ``MapMismatchError``
    listing the shipped Floquet maps and the differences from the default map (Table 1,
    A1 = 13.5e3, k = L W_a / a_c, inextensible).
    """
    maps_dir = Path(maps_dir) if maps_dir is not None else MAPS_DIR
    grid = load_for_riser(params, path, maps_dir, find_floquet_map_path)
    if grid is not None:
        return grid
    detail = ""
    try:
        GridMap.load(maps_dir / f"{DEFAULT_MAP}.nc", expected=params)
    except MapMismatchError as exc:
        detail = f"; against the default map: {exc}"
    except (FileNotFoundError, ValueError):
        pass
    raise MapMismatchError(
        f"no shipped Floquet map was computed for this riser (fingerprint {params.fingerprint()}, "
        f"tension model {params.tension_model}); shipped: {shipped_listing(maps_dir, 'floquet')}"
        f"{detail}. Compute one with `analysis maps` (or give its path)")


def load_buckling_map(path=None) -> BucklingMap:
    """The shipped static-buckling map (critical set-down over f and k)."""
    return BucklingMap.load(path if path is not None else shipped_map_path(BUCKLING_MAP))


def _stderr(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)


def generate_maps(out_dir: Path | None = None, n_modes: int | None = None,
                  n_omega: int = N_OMEGA, n_amplitude: int = N_AMPLITUDE,
                  names: list[str] | None = None, base: RiserParams | None = None,
                  progress: bool = True, buckling: bool = True) -> dict:
    """(Re)compute the shipped maps; returns {name: path}.  Progress lines on stderr."""
    from ..physics.linear import floquet

    out_dir = Path(out_dir) if out_dir is not None else MAPS_DIR
    n_modes = floquet.DEFAULT_N_MODES if n_modes is None else int(n_modes)
    om = np.linspace(*OMEGA_RANGE_RAD_S, n_omega)
    am = np.linspace(*AMPLITUDE_RANGE_M, n_amplitude)
    specs = [s for s in floquet_map_specs(base) if names is None or s.name in names]
    written = {}
    if progress:
        _stderr(f"analysis maps: numba kernel ready in {floquet.warm_up():.1f} s")
    for spec in specs:
        t0 = time.perf_counter()
        grid = floquet.stability_map(spec.params, om, am, n_modes, progress=progress,
                                     label=spec.name)
        grid.metadata["figure"] = spec.figure
        grid.metadata["label"] = spec.label
        grid.metadata["static_critical_set_down_m"] = critical_set_down_m(spec.params, "eigen")
        written[spec.name] = grid.save(out_dir / f"{spec.name}.nc")
        if progress:
            _stderr(f"{spec.name}: {grid.variables['unstable'].mean() * 100:.1f}% unstable, "
                    f"{time.perf_counter() - t0:.1f} s -> {written[spec.name]}")
    if buckling and (names is None or BUCKLING_MAP in names):
        base_p = base or RiserParams()
        k0 = base_p.length_m * base_p.submerged_weight_n_m / base_p.critical_amplitude_m

        def report(i, n):
            if progress:
                print(f"\r{BUCKLING_MAP}: {i}/{n} pretension factors", end="" if i < n else "\n",
                      file=sys.stderr, flush=True)

        bmap = static_buckling_map(BUCKLING_F_GRID, BUCKLING_K_FACTORS * k0, base_p,
                                   method="eigen", progress=report)
        written[BUCKLING_MAP] = bmap.save(out_dir / f"{BUCKLING_MAP}.nc")
    return written


def count_changed_cells(a: GridMap, b: GridMap) -> int:
    """Number of cells whose stability verdict differs between two maps on one grid."""
    if a.omega_rad_s.shape != b.omega_rad_s.shape or a.amplitude_m.shape != b.amplitude_m.shape:
        raise ValueError("maps are on different grids")
    return int(np.sum(a.variables["unstable"] != b.variables["unstable"]))
