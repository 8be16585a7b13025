"""Regime criteria of sections 4.2-4.4 (physics.classify) and the equilibrium maps (Figs. 4, 5, 12)."""
from __future__ import annotations

import numpy as np
import pytest

from riser_monitor.physics.nonlinear.classify import RegimeCriteria, classify_regime, silent_fraction
from riser_monitor.maps.store import MapMismatchError
from riser_monitor.physics.model.params import RiserParams
from riser_monitor.physics.model.regime import Regime

P = RiserParams()
BUCKLING = dict(statically_unstable_mean=False, compression_at_sea_bed=True,
                statically_unstable_at_set_down=True)


def test_decaying_response_is_stable_whatever_the_tension():
    assert classify_regime(decayed=True, silent_fraction_09=1.0, compression_zone_work_share=1.0,
                           **BUCKLING) is Regime.STABLE


def test_buckling_needs_compression_static_instability_and_local_energy_input():
    kw = dict(decayed=False, silent_fraction_09=0.0)
    assert classify_regime(compression_zone_work_share=0.9, **kw, **BUCKLING) is Regime.SUPERCRITICAL_LOCAL_BUCKLING
    # a resonance fed along the whole length is parametric even with some compression at the bed
    assert classify_regime(compression_zone_work_share=0.3, **kw, **BUCKLING) is Regime.PARAMETRIC_RESONANCE
    no_buckle = dict(BUCKLING, statically_unstable_at_set_down=False)
    assert classify_regime(compression_zone_work_share=0.9, **kw, **no_buckle) is Regime.PARAMETRIC_RESONANCE


def test_silent_time_separates_sub_from_super_critical():
    kw = dict(decayed=False, compression_zone_work_share=0.9, **BUCKLING)
    assert classify_regime(silent_fraction_09=0.6, **kw) is Regime.SUBCRITICAL_LOCAL_BUCKLING
    assert classify_regime(silent_fraction_09=0.05, **kw) is Regime.SUPERCRITICAL_LOCAL_BUCKLING


def test_riser_unstable_without_heave_is_static_buckling():
    assert classify_regime(decayed=False, statically_unstable_mean=True, compression_at_sea_bed=True,
                           statically_unstable_at_set_down=True, silent_fraction_09=0.0,
                           compression_zone_work_share=1.0) is Regime.STATIC_BUCKLING


def test_silent_fraction_of_a_pulse_train_and_of_a_sine():
    t = np.arange(0, 300, 0.05)
    period = 2 * np.pi / 0.2
    phase = np.mod(t, period)
    pulses = np.exp(-((phase - 5.0) / 1.5) ** 2) * np.sin(3.0 * phase)    # short pulse, then silence
    v = np.gradient(pulses, t)
    assert silent_fraction(pulses, v) > 0.7
    s = np.sin(0.75 * t)
    assert silent_fraction(s, 0.75 * np.cos(0.75 * t)) < 0.01


def test_criteria_are_validated():
    with pytest.raises(ValueError, match="silent_fraction_min"):
        RegimeCriteria(silent_fraction_min=-1)


def test_small_equilibrium_map_matches_single_runs_and_round_trips(tmp_path):
    from riser_monitor.physics.nonlinear.equilibrium import dynamic_equilibrium
    from riser_monitor.maps.equilibrium_maps import equilibrium_map, load_equilibrium_map
    om, am = np.array([0.2, 1.6]), np.array([1.0, 4.5])
    g = equilibrium_map(P, om, am, segments=100, workers=2, progress=False)
    assert g.kind == "equilibrium" and g.metadata["segments"] == 100
    r = dynamic_equilibrium(P, 1.6, 4.5, segments=100)
    assert g.variables["max_deflection_m"][1, 1] == pytest.approx(r.max_deflection_m, rel=1e-12)
    assert g.variables["regime"][1, 1] == int(r.regime)
    assert g.variables["regime"][0, 0] == int(Regime.STABLE)
    path = g.save(tmp_path / "equilibrium_test.nc")
    back = load_equilibrium_map(P, path)
    np.testing.assert_array_equal(back.variables["regime"], g.variables["regime"])
    with pytest.raises(MapMismatchError):
        load_equilibrium_map(P.replace(a1=27.0e3), path)


def test_shipped_map_reproduces_the_papers_three_areas():
    """Fig. 5: sub-critical buckling at high a and low Omega, super-critical at high a and
    high Omega, parametric resonance at moderate a and higher Omega, stable at small a."""
    from riser_monitor.maps.equilibrium_maps import load_equilibrium_map
    try:
        g = load_equilibrium_map(P)
    except FileNotFoundError:
        pytest.skip("no shipped equilibrium map (run `analysis nlmaps`)")
    val = lambda om, a: Regime(g.lookup(om, a, names=["regime"]).values["regime"])  # noqa: E731
    assert val(0.2, 4.5) is Regime.SUBCRITICAL_LOCAL_BUCKLING
    assert val(1.5, 4.5) is Regime.SUPERCRITICAL_LOCAL_BUCKLING
    assert val(1.6, 3.0) is Regime.PARAMETRIC_RESONANCE
    assert np.all(g.variables["regime"][:, g.amplitude_m <= 1.0] == int(Regime.STABLE))
    buck = np.isin(g.variables["regime"], [2, 3])
    assert np.all(g.amplitude_m[np.nonzero(buck)[1]] > 3.214)   # never below the static set-down
    pr = g.variables["regime"] == int(Regime.PARAMETRIC_RESONANCE)
    assert np.all(g.variables["stress_utilization"][pr] < 0.2)  # resonance: insignificant stress
