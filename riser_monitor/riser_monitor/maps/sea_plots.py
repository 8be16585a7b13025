"""Plots of a random-heave map (issue 11): P(buckling within T), P(stress > yield within T), median
and 99 % max stress over (H_s, T_p), with the harmonic-equivalent Floquet verdict on top.

Harmonic equivalent of a cell: h = (H_s / 2) sin(2 pi t / T_p) (significant amplitude at the peak
frequency), looked up in the riser's Floquet map (``unstable``); cells whose equivalent is
Floquet-unstable are marked with a cross, those outside the Floquet map's range with a dot.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from .plotting import _pyplot
from .sea_maps import SeaMap, harmonic_equivalent


def floquet_verdict(sea_map: SeaMap):
    """(unstable, outside) arrays over the map's cells, or None if the riser has no Floquet map."""
    try:
        from .stability_maps import load_floquet_map
        fl = load_floquet_map(sea_map.params)
    except (FileNotFoundError, ValueError):
        return None
    shape = (sea_map.hs_m.size, sea_map.tp_s.size)
    unstable = np.zeros(shape, dtype=bool)
    outside = np.zeros(shape, dtype=bool)
    for i, hs in enumerate(sea_map.hs_m):
        for j, tp in enumerate(sea_map.tp_s):
            om, a = harmonic_equivalent(hs, tp)
            lk = fl.lookup(om, a, ["unstable"])
            unstable[i, j] = bool(lk.values["unstable"])
            outside[i, j] = lk.outside_map
    return unstable, outside


def plot_sea_map(sea_map: SeaMap, img_dir, name: str | None = None) -> list[str]:
    """Four panels in one PNG; returns [path]."""
    plt = _pyplot()
    img_dir = Path(img_dir)
    img_dir.mkdir(parents=True, exist_ok=True)
    p = sea_map.params
    md = sea_map.metadata
    v = sea_map.variables
    hs, tp = sea_map.hs_m, sea_map.tp_s
    verdict = floquet_verdict(sea_map)
    panels = [
        ("p_buckling", "P(local-buckling event within T)", "viridis", (0, 1), 1.0),
        ("p_yield", "P(max stress > yield within T)", "viridis", (0, 1), 1.0),
        ("stress_q50_pa", "median max |sigma_b| [MPa]", "magma_r", None, 1e-6),
        ("stress_q99_pa", "99 % max |sigma_b| [MPa]", "magma_r", None, 1e-6),
    ]
    fig, axes = plt.subplots(1, 4, figsize=(20, 4.4), squeeze=False)
    tt, hh = np.meshgrid(tp, hs)
    for ax, (var, title, cmap, lim, scale) in zip(axes[0], panels):
        data = v[var] * scale
        kw = {"vmin": lim[0], "vmax": lim[1]} if lim else {"vmin": 0.0}
        pcm = ax.pcolormesh(tp, hs, data, shading="nearest", cmap=cmap, **kw)
        fig.colorbar(pcm, ax=ax)
        if var.startswith("p_"):
            lo, hi = v[f"{var}_exact_low"], v[f"{var}_exact_high"]
            for i in range(hs.size):
                for j in range(tp.size):
                    if v["done"][i, j]:
                        ax.text(tp[j], hs[i], f"{data[i, j]:.2f}\n[{lo[i, j]:.2f},{hi[i, j]:.2f}]",
                                ha="center", va="center", fontsize=6,
                                color="w" if data[i, j] < 0.5 else "k")
        elif var == "stress_q50_pa" or var == "stress_q99_pa":
            ax.contour(tp, hs, v[var], levels=[p.yield_stress_pa], colors="c", linewidths=1.2)
        if verdict is not None:
            un, out = verdict
            ax.plot(tt[un & ~out], hh[un & ~out], "wx", ms=7, mew=1.5, label="harmonic equivalent Floquet-unstable")
            ax.plot(tt[out], hh[out], "w.", ms=4, label="harmonic equivalent outside the Floquet map")
        ax.plot(tt[v["done"] == 0], hh[v["done"] == 0], "rs", mfc="none", ms=8, label="not computed")
        ax.set_xlabel("Tp [s]")
        ax.set_ylabel("Hs of the heave [m]")
        ax.set_title(title, fontsize=9)
    axes[0][0].legend(loc="upper right", fontsize=6)
    fig.suptitle(f"random heave, JONSWAP gamma = {md.get('gamma')}, R = {md.get('realizations')}, "
                 f"T = {float(md.get('horizon_s', 0)):.0f} s, S = {md.get('segments')}, A1 = {p.a1:g}, "
                 f"{p.tension_model}; cyan: yield 380 MPa; probabilities with 95 % exact intervals", fontsize=9)
    fig.tight_layout()
    out = img_dir / (name or f"seamap_A1_{p.a1:.0f}_{p.tension_model}_S{md.get('segments')}.png")
    fig.savefig(out, dpi=100)
    plt.close(fig)
    return [str(out)]
