"""Shipped Floquet / buckling maps: present, self-describing, current, and riser-specific."""
import numpy as np
import pytest

from riser_monitor.physics.linear import floquet
from riser_monitor.physics.linear.buckling import critical_set_down_m
from riser_monitor.maps.store import GridMap, MapMismatchError
from riser_monitor.physics.model.params import RiserParams
from riser_monitor.maps.stability_maps import (MAPS_DIR, count_changed_cells,
                                                  floquet_map_specs, load_buckling_map,
                                                  load_floquet_map, shipped_map_path)

SPECS = floquet_map_specs()


@pytest.mark.parametrize("spec", SPECS, ids=[s.name for s in SPECS])
def test_each_shipped_map_loads_for_its_riser_and_is_small(spec):
    path = shipped_map_path(spec.name)
    assert path.parent == MAPS_DIR
    assert path.stat().st_size < 1_000_000
    grid = load_floquet_map(spec.params)
    assert grid.kind == "floquet"
    assert grid.fingerprint == spec.params.fingerprint()
    assert grid.omega_rad_s.size >= 211 and grid.amplitude_m.size >= 101
    assert grid.omega_rad_s[0] == pytest.approx(0.1) and grid.omega_rad_s[-1] == pytest.approx(2.2)
    assert grid.amplitude_m[0] == 0.0 and grid.amplitude_m[-1] == pytest.approx(5.0)
    assert grid.metadata["n_modes"] == floquet.DEFAULT_N_MODES
    assert grid.metadata["tension_model"] == "inextensible"
    if grid.metadata.get("map_method") == "converged":      # issue 12: FD cells above a_cr
        assert set(grid.variables) == {"max_multiplier", "unstable", "fd_cell",
                                       "max_multiplier_modal", "fd_converged"}
        assert grid.metadata["fd_segments"] == 400
    else:
        assert set(grid.variables) == {"max_multiplier", "unstable"}
    assert np.array_equal(grid.variables["unstable"],
                          (grid.variables["max_multiplier"] > 1 + floquet.STABILITY_TOLERANCE))


def test_default_map_is_table_1_and_lookup_answers_the_paper_point():
    grid = load_floquet_map(RiserParams())
    assert grid.params.a1 == 13.5e3 and grid.params.k_n_m == pytest.approx(147060.0)
    look = grid.lookup(1.6, 3.0)
    assert look.values["unstable"] == 1 and not look.outside_map
    direct = floquet.max_multiplier(RiserParams(), 1.6, 3.0).max_multiplier
    assert look.values["max_multiplier"] == pytest.approx(direct, rel=1e-9)   # a grid node
    out = grid.lookup(3.0, 2.0)
    assert out.outside_map


def test_shipped_map_matches_a_fresh_computation_at_sample_points():
    grid = load_floquet_map(RiserParams())
    rng = np.random.default_rng(3)
    idx = [(rng.integers(0, grid.omega_rad_s.size), rng.integers(0, grid.amplitude_m.size))
           for _ in range(3)]
    system = floquet.HillSystem(grid.params, grid.metadata["n_modes"])
    modal = grid.variables.get("max_multiplier_modal", grid.variables["max_multiplier"])
    for i, j in idx:
        fresh = floquet.max_multiplier(grid.params, grid.omega_rad_s[i], grid.amplitude_m[j],
                                       system=system).max_multiplier
        assert modal[i, j] == pytest.approx(fresh, rel=1e-9)


def test_a_mismatched_riser_is_refused_naming_the_parameter():
    with pytest.raises(MapMismatchError, match="a1"):
        load_floquet_map(RiserParams(a1=20.0e3))
    with pytest.raises(MapMismatchError, match="compensator_stiffness_n_m"):
        GridMap.load(shipped_map_path("floquet_a1_13500"),
                     expected=RiserParams(compensator_stiffness_n_m=1.0e5))


def test_paper_trends_hold_on_the_shipped_maps():
    g = {s.name: load_floquet_map(s.params).variables["unstable"].sum() for s in SPECS}
    assert g["floquet_a1_6750"] > g["floquet_a1_13500"] > g["floquet_a1_27000"]    # Fig. 2
    assert g["floquet_k_half"] < g["floquet_a1_13500"] < g["floquet_k_double"]     # Fig. 3


def test_shipped_buckling_map_agrees_with_the_direct_computation():
    bmap = load_buckling_map()
    assert bmap.critical_set_down_m.shape == (bmap.pretension_factor.size,
                                              bmap.compensator_stiffness_n_m.size)
    i = int(np.argmin(np.abs(bmap.pretension_factor - 1.3)))
    j = int(np.argmin(np.abs(bmap.compensator_stiffness_n_m - RiserParams().k_n_m)))
    assert bmap.pretension_factor[i] == pytest.approx(1.3)
    assert bmap.critical_set_down_m[i, j] == pytest.approx(critical_set_down_m(RiserParams()),
                                                           rel=1e-6)


def test_unknown_map_name_is_refused():
    with pytest.raises(ValueError, match="known"):
        shipped_map_path("floquet_nosuch")


def test_changed_cells_counts_verdict_differences():
    a = load_floquet_map(RiserParams())
    assert count_changed_cells(a, a) == 0


def test_default_map_is_converged_in_the_local_buckling_region():
    """Issue 12: the default chart takes the linearized FD multiplier where a > a_cr and
    Omega <= 1 rad/s; at (0.2 rad/s, 4.5 m) it is unstable (N = 16 alone said 0.987, stable).
    No FD cell is left unconverged (power iteration, or the eigen-solve of the one-period map
    where that did not settle or |ln mu| < 0.05), and a power-iteration cell and an eigen-solved
    cell equal fresh computations with the map's settings."""
    from riser_monitor.maps import stability_maps as sm
    from riser_monitor.physics.linear.fd_floquet import fd_leading_multipliers, fd_max_multipliers
    grid = load_floquet_map(RiserParams())
    md, v = grid.metadata, grid.variables
    assert md["map_method"] == "converged" and md["fd_omega_max_rad_s"] == sm.FD_OMEGA_MAX_RAD_S
    assert md["fd_unconverged_cells"] == 0 and md["fd_eigen_cells"] > 0
    assert md["fd_eigen_band"] == sm.FD_EIGEN_BAND
    fd = v["fd_cell"] == 1
    assert set(np.unique(v["fd_converged"][fd])) <= {1, 2, sm.FD_STATUS_EIGEN}
    near = fd & (np.abs(np.log(v["max_multiplier"])) < sm.FD_EIGEN_BAND)
    assert np.all(v["fd_converged"][near] == sm.FD_STATUS_EIGEN)
    look = grid.lookup(0.2, 4.5)
    assert look.values["unstable"] == 1 and look.values["fd_cell"] == 1
    assert look.values["max_multiplier_modal"] < 1.0
    assert grid.lookup(1.6, 3.0).values["fd_cell"] == 0
    i, j = int(np.argmin(abs(grid.omega_rad_s - 1.0))), int(np.argmin(abs(grid.amplitude_m - 4.0)))
    assert v["fd_converged"][i, j] in (1, 2)
    row = fd_max_multipliers(grid.params, float(grid.omega_rad_s[i]), [grid.amplitude_m[j]],
                             int(md["fd_segments"]), block=int(md["fd_block_periods"]),
                             rtol=float(md["fd_rtol"]), max_periods=int(md["fd_max_periods"]),
                             verdict_factor=float(md["fd_verdict_factor"]), cfl=float(md["fd_cfl"]),
                             design_heave_m=float(grid.amplitude_m.max()), scheme=md["fd_scheme"])
    assert v["max_multiplier"][i, j] == pytest.approx(row.max_multiplier[0], rel=1e-9)
    solved = np.argwhere(v["fd_converged"] == sm.FD_STATUS_EIGEN)
    i, j = solved[np.argmax(solved[:, 0])]          # the highest Omega: fewest steps per period
    spec = fd_leading_multipliers(grid.params, float(grid.omega_rad_s[i]), float(grid.amplitude_m[j]),
                                  int(md["fd_segments"]), n_multipliers=int(md["fd_eigen_multipliers"]),
                                  tol=float(md["fd_eigen_tol"]), krylov_size=int(md["fd_eigen_krylov"]),
                                  cfl=float(md["fd_cfl"]), design_heave_m=float(grid.amplitude_m.max()),
                                  scheme=md["fd_scheme"])
    assert v["max_multiplier"][i, j] == pytest.approx(spec.max_multiplier, rel=1e-7)


def test_fd_cells_take_the_verdict_of_the_refined_grid_where_the_second_order_operator_missed_it():
    """Issue 12: the FD cells run the live simulator's fourth-order operator at S = 400.  At two
    tongue-edge cells of the default chart the paper's second-order operator at S = 400 (the
    charts' FD operator before; here at the chart's step) has the verdict wrong against the
    fourth-order S = 800 system, in both directions (at the old step 0.9: (0.21 rad/s, 4.15 m) 0.71
    against 1.33, (0.35, 4.40) 1.10 against 0.90; docs/physics-stability.md section 5: all 33
    cells the last pass changed take the S = 800 verdict).  The shipped chart has the S = 800
    verdict in both, within 5 % of its |mu|."""
    from riser_monitor.physics.linear.fd_floquet import fd_leading_multipliers
    grid = load_floquet_map(RiserParams())
    kw = dict(cfl=float(grid.metadata["fd_cfl"]), design_heave_m=float(grid.amplitude_m.max()))
    for om, a in ((0.21, 4.15), (0.35, 4.40)):
        i, j = int(np.argmin(abs(grid.omega_rad_s - om))), int(np.argmin(abs(grid.amplitude_m - a)))
        fine = fd_leading_multipliers(grid.params, om, a, 800, scheme="verlet4", **kw)
        second = fd_leading_multipliers(grid.params, om, a, 400, scheme="verlet", **kw)
        assert abs(np.log(fine.max_multiplier)) > 0.09 and fine.method == "arnoldi"
        assert second.stable != fine.stable                      # the old operator's verdict is wrong
        assert bool(grid.variables["unstable"][i, j]) == (not fine.stable), (om, a)
        assert grid.variables["max_multiplier"][i, j] == pytest.approx(fine.max_multiplier, rel=0.05)


@pytest.mark.parametrize("spec", SPECS, ids=[s.name for s in SPECS])
def test_every_shipped_chart_of_figs_2_and_3_is_the_converged_chart(spec):
    """Issue 12: every shipped Fig. 2 / Fig. 3 panel is a converged chart (modal N = 16 below a_cr
    or above 1 rad/s, the linearized FD system above a_cr): no FD cell unconverged, every FD cell
    whose |mu| is within 5 % of 1 eigen-solved, and its verdicts those of its multipliers."""
    from riser_monitor.maps import stability_maps as sm
    grid = load_floquet_map(spec.params)
    md, v = grid.metadata, grid.variables
    assert md["map_method"] == "converged", spec.name
    assert md["fd_unconverged_cells"] == 0 and md["fd_segments"] == 400
    assert md["fd_scheme"] == sm.FD_FLOQUET_SCHEME and md["fd_cfl"] == sm.FD_CFL
    assert md["fd_rtol_estimates"] == sm.FD_RTOL_ESTIMATES == 3
    fd = v["fd_cell"] == 1
    assert int(fd.sum()) == md["fd_cells"]
    assert np.all(grid.amplitude_m[np.nonzero(fd)[1]] > md["fd_critical_set_down_m"])
    near = fd & (np.abs(np.log(v["max_multiplier"])) < sm.FD_EIGEN_BAND)
    assert np.all(v["fd_converged"][near] == sm.FD_STATUS_EIGEN)
    assert np.array_equal(v["max_multiplier"][~fd], v["max_multiplier_modal"][~fd])


def test_a_maps_fd_scheme_is_read_from_its_metadata():
    """``map_fd_scheme``: the scheme name a converged map records; maps made before the
    fourth-order FD cells described the second-order scheme in words, or not at all."""
    from riser_monitor.maps.stability_maps import map_fd_scheme
    assert map_fd_scheme({"fd_scheme": "verlet4"}) == "verlet4"
    assert map_fd_scheme({"fd_scheme": "verlet (fdm), A2 = 0, step of RiserSimulator.plan_steps"}) == "verlet"
    assert map_fd_scheme({}) == "verlet"
