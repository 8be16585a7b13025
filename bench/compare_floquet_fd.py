"""Check the shipped converged Floquet maps (issue 12) cell by cell with a second method.

The default (``method = converged``) Fig. 2 maps use the modal Galerkin multiplier (N = 16) where
a <= a_cr or Omega > 1 rad/s, and the linearized finite-difference multiplier (compiled kernel
``fd_max_multipliers``, S = 400, verdict stop; eigen-solve where that does not settle or |mu| is
within 5 % of 1) where a > a_cr and Omega <= 1 rad/s.  The reference (``--reference``): ``eigen``
(default), the largest multiplier of the one-period map by ARPACK (``fd_leading_multipliers``,
equal to the dense monodromy's to ~1e-13, bench/check_fd_eigen_solve.py), or ``power``,
``fd_max_multiplier`` (the power iteration through the simulator itself, |mu| to rtol 1e-3, up
to 400 periods, no verdict stop).  Checks, on the 0.1 rad/s x 0.25 m sub-grid of each panel
(A1 = 6.75e3, 13.5e3, 27e3):

* ``fd``:   FD cells against the reference;
* ``high``: modal cells above a_cr at Omega > 1 rad/s against the reference (is the
            modal basis enough there?);
* ``low``:  ``--sample`` random modal cells below a_cr against the reference;
* ``s800``: ``--s800`` random FD cells against the reference at S = 800.

``--reference power --scheme verlet``: the reference is the paper's second-order operator (the
maps' FD cells use the simulator's fourth-order one since issue 12's last pass; ``--reference
eigen`` solves with the map's own scheme).

Prints every disagreement with both multipliers and a summary per panel and check.

    PYTHONPATH=riser_monitor .venv/bin/python bench/compare_floquet_fd.py [--checks fd high low s800]
        [--sample 20] [--s800 8] [--map-dir DIR] [--reference eigen|power] [--a1 13500 ...]
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "riser_monitor"))

from riser_monitor.maps import stability_maps as sm  # noqa: E402
from riser_monitor.physics.linear.fd_floquet import (  # noqa: E402
    FD_FLOQUET_SCHEME, fd_leading_multipliers, fd_max_multiplier)
from riser_monitor.physics.model.params import RiserParams  # noqa: E402


def _on_subgrid(x, step):
    return abs(x / step - round(x / step)) < 1e-6


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--checks", nargs="+", default=["fd", "high", "low", "s800"],
                    choices=["fd", "high", "low", "s800"])
    ap.add_argument("--sample", type=int, default=20, help="random modal cells below a_cr")
    ap.add_argument("--s800", type=int, default=8, help="random FD cells rerun at S = 800")
    ap.add_argument("--map-dir", type=Path, default=None)
    ap.add_argument("--a1", type=float, nargs="+", default=[6.75e3, 13.5e3, 27.0e3])
    ap.add_argument("--reference", choices=["eigen", "power"], default="eigen")
    ap.add_argument("--scheme", default=FD_FLOQUET_SCHEME,
                    help="with --reference power: the simulator scheme of the reference (e.g. verlet4, the "
                         f"fourth-order operator of the nonlinear simulator; default {FD_FLOQUET_SCHEME}, the charts')")
    args = ap.parse_args(argv)
    rng = np.random.default_rng(0)
    for a1 in args.a1:
        p = RiserParams(a1=a1)
        g = sm.load_floquet_map(p, maps_dir=args.map_dir)
        v = g.variables
        if g.metadata.get("map_method") != "converged":
            print(f"A1={a1:.0f}: map is not a converged map ({g.metadata.get('map_method')})")
            continue
        a_cr = float(g.metadata["fd_critical_set_down_m"])
        cfl = float(g.metadata["fd_cfl"])
        heave = float(g.amplitude_m.max())
        om_g, am_g = g.omega_rad_s, g.amplitude_m
        sub = [(i, j) for i in range(om_g.size) for j in range(am_g.size)
               if _on_subgrid(om_g[i], 0.1) and _on_subgrid(am_g[j], 0.25)]
        groups = {
            "fd": [c for c in sub if v["fd_cell"][c] == 1],
            "high": [c for c in sub if v["fd_cell"][c] == 0 and am_g[c[1]] > a_cr],
        }
        low = [(i, j) for i in range(om_g.size) for j in range(am_g.size) if am_g[j] <= a_cr]
        groups["low"] = [low[k] for k in rng.choice(len(low), size=args.sample, replace=False)]
        fd_all = np.argwhere(v["fd_cell"] == 1)
        groups["s800"] = ([tuple(fd_all[k]) for k in rng.choice(len(fd_all), size=args.s800, replace=False)]
                          if len(fd_all) else [])
        for check in args.checks:
            cells = groups[check]
            segments = 800 if check == "s800" else 400
            t0 = time.process_time()
            differ = 0
            worst = 0.0
            worst_cell = ""
            for i, j in cells:
                om, a = float(om_g[i]), float(am_g[j])
                if args.reference == "eigen":
                    r = fd_leading_multipliers(p, om, a, segments, cfl=cfl, design_heave_m=heave,
                                               scheme=sm.map_fd_scheme(g.metadata))
                else:
                    r = fd_max_multiplier(p, om, a, segments, cfl=cfl, design_heave_m=heave, scheme=args.scheme)
                ref_converged = getattr(r, "converged", True)
                mine = float(v["max_multiplier"][i, j])
                if check == "fd" and abs(r.max_multiplier / mine - 1.0) > worst:
                    worst = abs(r.max_multiplier / mine - 1.0)
                    worst_cell = (f" at ({om:.2f}, {a:.2f}): map {mine:.4f} status "
                                  f"{int(v['fd_converged'][i, j])}, reference {r.max_multiplier:.4f}")
                if bool(v["unstable"][i, j]) != (r.max_multiplier > 1.0 + 1e-6):
                    differ += 1
                    print(f"  A1={a1:.0f} [{check}] Omega={om:.2f} a={a:.2f}: map |mu|={mine:.4f} "
                          f"({'FD' if v['fd_cell'][i, j] else 'modal N=' + str(g.metadata.get('n_modes'))}"
                          f"{', status ' + str(int(v['fd_converged'][i, j])) if v['fd_cell'][i, j] else ''}), "
                          f"FD S={segments} |mu|={r.max_multiplier:.4f}"
                          f"{'' if ref_converged else ' (not converged in 400 periods)'}", flush=True)
            extra = f"; max rel. |mu| difference {worst:.2e}{worst_cell}" if check == "fd" else ""
            print(f"A1={a1:.0f} [{check}]: {differ} of {len(cells)} cells differ in verdict{extra}; "
                  f"{time.process_time() - t0:.0f} CPU s", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
