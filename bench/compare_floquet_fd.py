"""Floquet verdicts of the shipped (modal, N = 16) Fig. 2 maps against the linearized
finite-difference system (``fd_floquet``, S = 400, no modal truncation), issue 12.

Cells: the 0.1 rad/s x 0.25 m sub-grid of each Fig. 2 panel (A1 = 6.75e3, 13.5e3, 27e3) in the
region where the modal basis is known to be short (a >= 3.25 m > a_cr = 3.214 m, Omega <= 1.0
rad/s), plus ``--sample`` random cells of the rest of the panel.  Prints every disagreement with
both multipliers and a summary line per panel.

    PYTHONPATH=riser_monitor .venv/bin/python bench/compare_floquet_fd.py [--sample 20] [--segments 400]
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "riser_monitor"))

from riser_monitor.maps.stability_maps import load_floquet_map  # noqa: E402
from riser_monitor.physics.linear.fd_floquet import fd_max_multiplier  # noqa: E402
from riser_monitor.physics.model.params import RiserParams  # noqa: E402


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sample", type=int, default=20, help="random cells outside the buckling region")
    ap.add_argument("--segments", type=int, default=400)
    args = ap.parse_args(argv)
    rng = np.random.default_rng(0)
    for a1 in (6.75e3, 13.5e3, 27.0e3):
        p = RiserParams(a1=a1)
        g = load_floquet_map(p)
        om_g, am_g = g.omega_rad_s, g.amplitude_m
        cells = [(i, j) for i in range(om_g.size) for j in range(am_g.size)
                 if om_g[i] <= 1.0 + 1e-9 and am_g[j] >= 3.25 - 1e-9
                 and abs(om_g[i] * 10 - round(om_g[i] * 10)) < 1e-6
                 and abs(am_g[j] * 4 - round(am_g[j] * 4)) < 1e-6]
        rest = [(i, j) for i in range(om_g.size) for j in range(am_g.size)
                if not (om_g[i] <= 1.0 + 1e-9 and am_g[j] >= 3.25 - 1e-9)]
        cells += [rest[k] for k in rng.choice(len(rest), size=args.sample, replace=False)]
        t0 = time.process_time()
        differ = []
        for i, j in cells:
            om, a = float(om_g[i]), float(am_g[j])
            r = fd_max_multiplier(p, om, a, args.segments)
            modal = float(g.variables["max_multiplier"][i, j])
            if bool(g.variables["unstable"][i, j]) != (not r.stable):
                differ.append((om, a, modal, r.max_multiplier, r.converged))
                print(f"A1={a1:.0f} Omega={om:.2f} a={a:.2f}: modal N={g.metadata.get('n_modes')} "
                      f"|mu|={modal:.4f}, FD S={args.segments} |mu|={r.max_multiplier:.4f}"
                      f"{'' if r.converged else ' (not converged)'}", flush=True)
        n_buck = len(cells) - args.sample
        nd_buck = sum(1 for d in differ if d[0] <= 1.0 + 1e-9 and d[1] >= 3.25 - 1e-9)
        print(f"A1={a1:.0f}: {len(differ)} of {len(cells)} cells differ ({nd_buck} of {n_buck} in the "
              f"buckling region, {len(differ) - nd_buck} of {args.sample} elsewhere); "
              f"{time.process_time() - t0:.0f} CPU s", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
