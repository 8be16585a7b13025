"""Settling detection against long direct runs (issue 12), S = 200 by default.

For lightly damped and near-boundary points (A1 = 0 in the first three tongues; |mu| ~ 1.02
in tongues of the three Fig. 2 dampings; the paper's Fig. 6 point) compare
``dynamic_equilibrium`` with a direct ``RiserSimulator`` run of max(6000 s, 10 T_slow + 2000 s)
(>= 5 growth times), max |w| over its last 3 windows.  One JSON line per point.

    PYTHONPATH=riser_monitor .venv/bin/python bench/verify_settling.py [S]
"""
import sys
import time
import json
import numpy as np
sys.path.insert(0, str(__import__("pathlib").Path(__file__).resolve().parent.parent / "riser_monitor"))
from riser_monitor.physics.nonlinear.equilibrium import dynamic_equilibrium, window_length_s
from riser_monitor.physics.nonlinear import fdm
from riser_monitor.physics.model.params import RiserParams
from riser_monitor.physics.linear import floquet
S = int(sys.argv[1]) if len(sys.argv) > 1 else 200
hs0 = floquet.HillSystem(RiserParams(a1=0.0), 16)
pts = [(0.0, 2*hs0.omega_n[0], 1.0), (0.0, 2*hs0.omega_n[1], 1.0), (0.0, 2*hs0.omega_n[2], 0.5),
       (6750.0, 0.8225, 1.63), (6750.0, 1.3722, 1.04), (13500.0, 1.6473, 1.57), (13500.0, 1.6, 3.0),
       (27000.0, 1.6473, 2.68), (27000.0, 1.9227, 2.33)]
out = []
for a1, om, a in pts:
    om = round(float(om), 4)
    p = RiserParams(a1=a1)
    t = time.time()
    r = dynamic_equilibrium(p, om, a, segments=S)
    t_eq = time.time() - t
    tau = r.slow_time_s
    T = max(6000.0, 10 * tau + 2000.0)
    win, _ = window_length_s(om)
    sim = fdm.RiserSimulator(p, S)
    pk = []
    while sim.time_s < T:
        sim.reset_peaks()
        sim.advance(win, lambda tt: a*np.sin(om*tt))
        pk.append(sim.peak_deflection_m)
    ref = max(pk[-3:])
    drift = (max(pk[-6:]) - min(pk[-6:])) / ref
    rel = r.max_deflection_m / ref - 1
    row = dict(a1=a1, omega=om, a=a, eq=r.max_deflection_m, ref=ref, rel=rel, settled=r.settled,
               t_eq=r.simulated_s, T_ref=sim.time_s, slow_time_s=tau, mu=r.floquet_multiplier,
               ref_tail_drift=drift, regime=r.regime.label, wall_eq=t_eq)
    out.append(row)
    print(json.dumps(row), flush=True)
