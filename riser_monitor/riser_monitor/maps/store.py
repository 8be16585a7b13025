"""Self-describing (Omega, a) grid maps in netCDF-3 files (scipy.io.netcdf_file).

One file holds one map: the frequency and amplitude axes, any number of 2-D
variables over them (shape ``(n_omega, n_amplitude)``), every riser parameter as a
global attribute ``param_<name>``, the riser fingerprint, the map kind and free
metadata (N modes, segments, ...).  Any netCDF reader (xarray, ncdump, netCDF4)
opens it.  A map made for one riser is never silently used for another:
``GridMap.load(path, expected=params)`` raises ``MapMismatchError``.
"""
from __future__ import annotations

import datetime as _dt
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy.io import netcdf_file

from ..physics.model.params import RiserParams

FORMAT_VERSION = 1


class MapMismatchError(ValueError):
    """The map was computed for a different riser (fingerprints differ)."""


def _attr(value):
    """netCDF-3 attribute value: floats as float64 (scipy would store float32), ints as int32."""
    if isinstance(value, (bool, np.bool_)):
        return np.int32(value)
    if isinstance(value, (int, np.integer)):
        return np.int32(value)
    if isinstance(value, (float, np.floating)):
        return np.float64(value)
    return str(value)


@dataclass(frozen=True)
class MapLookup:
    """Answer of ``GridMap.lookup``: interpolated values, and whether the point was outside."""

    values: dict
    outside_map: bool
    omega_rad_s: float
    amplitude_m: float


@dataclass
class GridMap:
    kind: str                        # e.g. "floquet", "equilibrium"
    omega_rad_s: np.ndarray          # (n_omega,) ascending [rad/s]
    amplitude_m: np.ndarray          # (n_amplitude,) ascending [m]
    variables: dict                  # name -> (n_omega, n_amplitude) float array
    params: RiserParams
    metadata: dict = field(default_factory=dict)   # str -> str | int | float
    units: dict = field(default_factory=dict)      # variable name -> unit string
    #: netCDF names, units and long names of the two axes.  The fields ``omega_rad_s`` and
    #: ``amplitude_m`` hold the first and second axis whatever they are: a random-sea map
    #: (``sea_maps``) stores significant heave height and peak period under ("hs", "tp").
    axes: tuple = ("omega", "amplitude")
    axis_units: tuple = ("rad/s", "m")
    axis_long_names: tuple = ("platform heave frequency Omega", "platform heave amplitude a")

    def __post_init__(self):
        self.omega_rad_s = np.asarray(self.omega_rad_s, dtype=float)
        self.amplitude_m = np.asarray(self.amplitude_m, dtype=float)
        shape = (self.omega_rad_s.size, self.amplitude_m.size)
        for name, arr in self.variables.items():
            arr = np.asarray(arr)
            if arr.shape != shape:
                raise ValueError(f"map variable {name!r} has shape {arr.shape}, expected {shape}")
            self.variables[name] = arr
        if np.any(np.diff(self.omega_rad_s) <= 0) or np.any(np.diff(self.amplitude_m) <= 0):
            raise ValueError("map axes must be strictly ascending")

    @property
    def fingerprint(self) -> str:
        return self.params.fingerprint()

    # ---- storage -------------------------------------------------------------
    def save(self, path: str | os.PathLike) -> Path:
        """Write atomically (temp file + rename), so a crash never leaves half a map."""
        path = Path(path)
        if path.is_dir():
            raise IsADirectoryError(f"{str(path)!r} is a directory; a map is saved to a file")
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(path.suffix + ".tmp")
        with netcdf_file(tmp, "w", version=2) as nc:
            nc.title = f"riser_monitor {self.kind} map"
            nc.kind = self.kind
            nc.format_version = FORMAT_VERSION
            nc.fingerprint = self.fingerprint
            nc.created_utc = _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")
            nc.conventions = ("heave h positive up; T_e = W_a (f L - z) + k h(t) g(z); "
                              f"variables indexed [{self.axes[0]}, {self.axes[1]}]")
            nc.axes = " ".join(self.axes)
            for key, value in self.params.as_dict().items():
                setattr(nc, f"param_{key}", _attr(value))
            for key, value in self.metadata.items():
                setattr(nc, f"meta_{key}", _attr(value))
            for axis, values, unit, long_name in zip(self.axes, (self.omega_rad_s, self.amplitude_m),
                                                     self.axis_units, self.axis_long_names):
                nc.createDimension(axis, values.size)
                v = nc.createVariable(axis, "d", (axis,))
                v[:] = values
                v.units = unit
                v.long_name = long_name
            for name, arr in self.variables.items():
                dtype = "i" if arr.dtype.kind in "bi" else "d"
                var = nc.createVariable(name, dtype, tuple(self.axes))
                var[:, :] = arr.astype(np.int32 if dtype == "i" else float)
                var.units = self.units.get(name, "1")
        os.replace(tmp, path)
        return path

    @classmethod
    def load(cls, path: str | os.PathLike, expected: RiserParams | None = None) -> "GridMap":
        """Read a map; with ``expected``, refuse one made for another riser."""
        path = Path(path)
        if not path.is_file():
            raise FileNotFoundError(f"map file not found: {path}")
        try:
            nc = netcdf_file(path, "r", mmap=False)
        except Exception as exc:  # scipy raises TypeError/ValueError on non-netCDF input
            raise ValueError(f"{path} is not a riser_monitor netCDF map: {exc}") from None
        with nc:
            attrs = {k: (v.decode() if isinstance(v, bytes) else v) for k, v in nc._attributes.items()}
            if "kind" not in attrs or "fingerprint" not in attrs:
                raise ValueError(f"{path} is a netCDF file but not a riser_monitor map")
            params = RiserParams.from_attributes(attrs)
            metadata = {}
            for key, value in attrs.items():
                if key.startswith("meta_"):
                    if isinstance(value, (np.ndarray, np.generic)):
                        value = np.asarray(value).ravel()[0].item()
                    metadata[key[5:]] = value
            axes = tuple(str(attrs.get("axes", "omega amplitude")).split())
            if len(axes) != 2 or any(a not in nc.variables for a in axes):
                raise ValueError(f"{path}: axes {axes!r} are not two coordinate variables of the file")

            def _text_attr(var, key, default):
                u = var._attributes.get(key, default)
                return u.decode() if isinstance(u, bytes) else str(u)

            variables, units = {}, {}
            for name, var in nc.variables.items():
                if name in axes:
                    continue
                variables[name] = np.array(var[:])
                u = var._attributes.get("units", b"1")
                units[name] = u.decode() if isinstance(u, bytes) else str(u)
            grid = cls(kind=attrs["kind"], omega_rad_s=np.array(nc.variables[axes[0]][:]),
                       amplitude_m=np.array(nc.variables[axes[1]][:]), variables=variables,
                       params=params, metadata=metadata, units=units, axes=axes,
                       axis_units=tuple(_text_attr(nc.variables[a], "units", "1") for a in axes),
                       axis_long_names=tuple(_text_attr(nc.variables[a], "long_name", a) for a in axes))
        if grid.fingerprint != attrs["fingerprint"]:
            raise ValueError(f"{path}: stored fingerprint does not match its stored parameters "
                             "(file edited or corrupted)")
        if expected is not None and expected.fingerprint() != grid.fingerprint:
            diffs = [f"{k}: map {grid.params.as_dict()[k]!r} vs configured {v!r}"
                     for k, v in expected.as_dict().items() if grid.params.as_dict()[k] != v]
            raise MapMismatchError(
                f"map {path} was computed for another riser (fingerprint {grid.fingerprint}, "
                f"configured {expected.fingerprint()}): " + "; ".join(diffs))
        return grid

    # ---- lookup --------------------------------------------------------------
    def lookup(self, omega_rad_s: float, amplitude_m: float, names=None) -> MapLookup:
        """Bilinear interpolation of float variables, nearest grid point for integer ones.

        A point outside the grid is clamped to the nearest edge and flagged
        ``outside_map=True``.
        """
        if not (np.isfinite(omega_rad_s) and np.isfinite(amplitude_m)):
            raise ValueError(f"map lookup needs finite Omega and a, got ({omega_rad_s}, {amplitude_m})")
        om, am = self.omega_rad_s, self.amplitude_m
        outside = not (om[0] <= omega_rad_s <= om[-1] and am[0] <= amplitude_m <= am[-1])
        x = float(np.clip(omega_rad_s, om[0], om[-1]))
        y = float(np.clip(amplitude_m, am[0], am[-1]))
        i = int(np.clip(np.searchsorted(om, x) - 1, 0, om.size - 2))
        j = int(np.clip(np.searchsorted(am, y) - 1, 0, am.size - 2))
        tx = (x - om[i]) / (om[i + 1] - om[i])
        ty = (y - am[j]) / (am[j + 1] - am[j])
        values = {}
        for name in (names or self.variables):
            arr = self.variables[name]
            if arr.dtype.kind in "bi":
                values[name] = arr[i + int(round(tx)), j + int(round(ty))].item()
            else:
                c = arr[i:i + 2, j:j + 2]
                values[name] = float((1 - tx) * (1 - ty) * c[0, 0] + tx * (1 - ty) * c[1, 0]
                                     + (1 - tx) * ty * c[0, 1] + tx * ty * c[1, 1])
        return MapLookup(values=values, outside_map=outside, omega_rad_s=float(omega_rad_s),
                         amplitude_m=float(amplitude_m))


def load_for_riser(params: RiserParams, path, maps_dir, find) -> "GridMap | None":
    """The map at ``path`` (refusing one made for another riser), else the shipped map in
    ``maps_dir`` that ``find(params, maps_dir)`` answers; None when none is for this riser."""
    if path is not None:
        return GridMap.load(path, expected=params)
    found = find(params, maps_dir)
    return GridMap.load(found, expected=params) if found is not None else None
