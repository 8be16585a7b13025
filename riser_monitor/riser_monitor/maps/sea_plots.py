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
        ("p_buckling", "P(local-buckling event within T)"),
        ("p_yield", "P(max stress > yield within T)"),
        ("stress_q50_pa", "median of max |sigma_b| within T [MPa]"),
        ("stress_q99_pa", "99 % quantile of max |sigma_b| within T [MPa]"),
    ]
    stress_cap_mpa = 1000.0
    fig, axes = plt.subplots(1, 4, figsize=(21, 4.8), squeeze=False)
    tt, hh = np.meshgrid(tp, hs)
    # markers sit in the cells' upper corners, clear of the numbers
    dtp = 0.33 * float(np.min(np.diff(tp)))
    dhs = 0.33 * float(np.min(np.diff(hs)))
    invalid = (v["p_validity"] >= 0.5) & (v["done"] == 1)
    for ax, (var, title) in zip(axes[0], panels):
        prob = var.startswith("p_")
        data = v[var] if prob else v[var] * 1e-6
        if prob:
            pcm = ax.pcolormesh(tp, hs, data, shading="nearest", cmap="viridis", vmin=0.0, vmax=1.0)
        else:
            pcm = ax.pcolormesh(tp, hs, np.minimum(data, stress_cap_mpa), shading="nearest", cmap="magma_r",
                                vmin=0.0, vmax=stress_cap_mpa)
        fig.colorbar(pcm, ax=ax, label="" if prob else f"MPa (clipped at {stress_cap_mpa:.0f}; yield 380)")
        for i in range(hs.size):
            for j in range(tp.size):
                if not v["done"][i, j]:
                    continue
                if prob:
                    txt = f"{data[i, j]:.2f}\n[{v[var + '_exact_low'][i, j]:.2f},{v[var + '_exact_high'][i, j]:.2f}]"
                    dark = data[i, j] < 0.5
                else:
                    txt = f"{data[i, j]:.3g}" if data[i, j] < stress_cap_mpa else f">{stress_cap_mpa:.0f}"
                    dark = data[i, j] > 0.5 * stress_cap_mpa
                ax.text(tp[j], hs[i], txt, ha="center", va="center", fontsize=6, color="w" if dark else "k")
        if verdict is not None:
            un, out = verdict
            ax.plot(tt[un & ~out] + dtp, hh[un & ~out] + dhs, "x", color="tab:cyan", ms=6, mew=1.5,
                    label="harmonic equivalent (a = Hs/2, Omega = 2 pi/Tp) Floquet-unstable")
            ax.plot(tt[out] + dtp, hh[out] + dhs, ".", color="tab:cyan", ms=5, label="harmonic equivalent outside the Floquet map")
        ax.plot(tt[invalid] - dtp, hh[invalid] + dhs, "o", mfc="tab:red", mec="tab:red", ms=4,
                label="(dw/dz)^2 > 0.2 in >= half the realizations: outside the model")
        ax.plot(tt[v["done"] == 0], hh[v["done"] == 0], "rs", mfc="none", ms=8, label="not computed")
        ax.set_xlabel("Tp [s]")
        ax.set_ylabel("Hs of the heave [m]")
        ax.set_title(title, fontsize=9)
    handles, labels = axes[0][0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=4, fontsize=7)
    fig.suptitle(f"random heave, JONSWAP gamma = {md.get('gamma')}, R = {md.get('realizations')}, "
                 f"T = {float(md.get('horizon_s', 0)):.0f} s, S = {md.get('segments')}, A1 = {p.a1:g}, "
                 f"{p.tension_model}; probabilities with 95 % Clopper-Pearson intervals", fontsize=9)
    fig.tight_layout(rect=(0, 0.08, 1, 1))
    out = img_dir / (name or f"seamap_A1_{p.a1:.0f}_{p.tension_model}_S{md.get('segments')}.png")
    fig.savefig(out, dpi=100)
    plt.close(fig)
    return [str(out)]
