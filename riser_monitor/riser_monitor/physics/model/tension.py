"""Dynamic effective tension along the riser: the tension-model seam of the physics core.

The effective tension is split into the static part and the heave-induced part,

    T_e(z, t) = T_0(z) + T_d(z, t),      T_0(z) = W_a (f L - z),

with heave h(t) positive UP (a rising platform stretches the compensator).

Two descriptions of T_d are offered by every tension model, so that Floquet maps,
the nonlinear simulator and the look-ahead all take a depth-varying fluctuation:

* frequency domain, for harmonic heave h(t) = a sin(Omega t):
  ``T_d(z, t) = k a g(z, Omega) sin(Omega t)`` with the real shape
  ``g = harmonic_shape(z, Omega)`` (a standing wave: no axial damping);
* time domain, for any heave history: a linear state-space system
  ``x' = A x + b h(t)``, ``T_d(z, t) = C(z) x + D(z) h(t)`` evaluated at given depths
  (``axial_state_space(z)``); the simulator integrates ``x`` beside the transverse state.

The paper's model (section 2, eq. 2) is ``inextensible``: g == 1, no axial state,
``D == k``.  The ``extensible`` model (issue 7) adds the axial dynamics of the pipe.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from .params import RiserParams
from .registry import registrar


@dataclass(frozen=True)
class AxialStateSpace:
    """x' = A x + b h(t);  T_d(z_j, t) = C[j] @ x + D[j] h(t)   (SI: x model-defined, T_d in N)."""

    a: np.ndarray   # (n, n) [1/s]
    b: np.ndarray   # (n,)
    c: np.ndarray   # (nz, n)
    d: np.ndarray   # (nz,) [N/m]

    @property
    def n_states(self) -> int:
        return int(self.a.shape[0])

    def tension_n(self, x: np.ndarray, heave_m: float) -> np.ndarray:
        """T_d at the depths this system was built for [N]."""
        if self.n_states == 0:
            return self.d * heave_m
        return self.c @ x + self.d * heave_m


class TensionModel:
    """Base class: subclasses provide the two descriptions of T_d."""

    name: str = "abstract"

    def __init__(self, params: RiserParams):
        self.params = params

    def static_tension_n(self, z_m: np.ndarray) -> np.ndarray:
        """T_0(z) = W_a (f L - z) [N]."""
        return self.params.static_tension_n(np.asarray(z_m, dtype=float))

    def harmonic_shape(self, z_m: np.ndarray, omega_rad_s: float) -> np.ndarray:
        """g(z, Omega) [-]: T_d = k a g sin(Omega t) for h = a sin(Omega t)."""
        raise NotImplementedError

    def axial_state_space(self, z_m: np.ndarray) -> AxialStateSpace:
        """Time-domain description of T_d at depths ``z_m``."""
        raise NotImplementedError


class InextensibleTension(TensionModel):
    """Paper eq. (2), heave positive up: T_d(z, t) = k h(t), the same at every depth."""

    name = "inextensible"

    def harmonic_shape(self, z_m: np.ndarray, omega_rad_s: float) -> np.ndarray:
        return np.ones_like(np.asarray(z_m, dtype=float))

    def axial_state_space(self, z_m: np.ndarray) -> AxialStateSpace:
        nz = np.asarray(z_m).size
        return AxialStateSpace(a=np.zeros((0, 0)), b=np.zeros(0), c=np.zeros((nz, 0)),
                               d=np.full(nz, self.params.k_n_m))


_REGISTRY: dict[str, Callable[[RiserParams], TensionModel]] = {
    InextensibleTension.name: InextensibleTension,
}


#: ``@register_tension_model("name")``: class decorator adding a tension model to the registry
register_tension_model = registrar(_REGISTRY)


def tension_model_for(params: RiserParams) -> TensionModel:
    """The tension model named by ``params.tension_model``."""
    if params.tension_model not in _REGISTRY:
        # the extensible model lives in its own module; importing it registers it
        try:
            from . import extensible  # noqa: F401
        except ImportError:
            pass
    try:
        return _REGISTRY[params.tension_model](params)
    except KeyError:
        raise ValueError(
            f"tension model {params.tension_model!r} is not available; known: {sorted(_REGISTRY)}"
        ) from None
