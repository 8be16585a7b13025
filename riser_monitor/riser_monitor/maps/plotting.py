"""PNG stability charts to set beside the paper's Figs. 2 and 3 (matplotlib, Agg backend).

Unstable cells are drawn dark (the paper dots them), tongues of first-order parametric
resonance are labelled with the mode number n at Omega = 2 omega_n, and the static
critical set-down (eq. 18) is drawn as a dashed horizontal line.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..physics.linear.buckling import BucklingMap
from .stability_maps import map_fd_scheme
from .store import GridMap


def _pyplot():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def plot_floquet_panels(maps: list[GridMap], titles: list[str], out_png, suptitle: str = "",
                        omega_n_rad_s=None, critical_set_down_m=None) -> Path:
    """One row of stability charts (Omega horizontal, a vertical), saved as PNG."""
    plt = _pyplot()
    fig, axes = plt.subplots(1, len(maps), figsize=(5.2 * len(maps), 4.4), sharey=True,
                             squeeze=False)
    for ax, grid, title in zip(axes[0], maps, titles):
        om, am = grid.omega_rad_s, grid.amplitude_m
        unstable = grid.variables["unstable"].T
        ax.pcolormesh(om, am, unstable, cmap="Greys", vmin=0, vmax=1.6, shading="nearest",
                      rasterized=True)
        wn = omega_n_rad_s
        if wn is not None:
            for n, w in enumerate(np.asarray(wn), start=1):
                if om[0] <= 2 * w <= om[-1]:
                    ax.axvline(2 * w, color="tab:blue", lw=0.5, ls=":", alpha=0.7)
                    ax.text(2 * w, am[-1] * 1.01, str(n), ha="center", va="bottom",
                            fontsize=8, color="tab:blue")
        acrit = critical_set_down_m
        if acrit is None:
            acrit = grid.metadata.get("static_critical_set_down_m")
        if acrit is not None and am[0] <= float(acrit) <= am[-1]:
            ax.axhline(float(acrit), color="tab:red", lw=1.0, ls="--")
            ax.text(om[-1], float(acrit), f"static buckling {float(acrit):.2f} m ",
                    color="tab:red", ha="right", va="bottom", fontsize=8)
        ax.set_title(title, fontsize=10, pad=14)
        ax.set_xlabel("heave frequency $\\Omega$ [rad/s]")
        ax.set_xlim(om[0], om[-1])
        ax.set_ylim(am[0], am[-1])
        md = grid.metadata
        method = f"modal N = {md.get('n_modes', '?')}"
        if md.get("map_method") == "converged":        # issue 12: FD cells above a_cr, low Omega
            method += (f"; linearized FD {map_fd_scheme(md)} S = {md['fd_segments']} at a > {float(md['fd_critical_set_down_m']):.2f} m, "
                       f"$\\Omega$ <= {float(md['fd_omega_max_rad_s']):g}")
            fd_om = om[om <= float(md["fd_omega_max_rad_s"]) + 1e-9]
            if fd_om.size:
                ax.plot([om[0], fd_om[-1], fd_om[-1]],
                        [float(md["fd_critical_set_down_m"])] * 2 + [am[-1]],
                        color="tab:green", lw=0.8, ls="-.")
        ax.text(0.01, 0.01, f"{method}, {grid.omega_rad_s.size} x {grid.amplitude_m.size}",
                transform=ax.transAxes, fontsize=7, color="0.3")
    axes[0][0].set_ylabel("heave amplitude a [m]")
    if suptitle:
        fig.suptitle(suptitle + "   (dark: unstable, |mu| > 1; blue: Omega = 2 omega_n, mode n; "
                     "green: FD region of a converged chart)", fontsize=10)
    return save_figure(plt, fig, out_png)


def plot_buckling_map(bmap: BucklingMap, out_png, k_reference_n_m: float | None = None) -> Path:
    """Contours of the static critical set-down over (f, k)."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(6.0, 4.6))
    kx = bmap.compensator_stiffness_n_m
    xlabel = "compensator stiffness k [N/m]"
    if k_reference_n_m:
        kx = kx / k_reference_n_m
        xlabel = "k / (L W_a / a_c)"
    levels = [0.5, 1, 1.5, 2, 3, 4, 5, 7.5, 10, 15, 20, 30, 40]
    cs = ax.contour(kx, bmap.pretension_factor, bmap.critical_set_down_m, levels=levels,
                    colors="k", linewidths=0.8)
    ax.clabel(cs, fmt="%g m", fontsize=8)
    ax.contourf(kx, bmap.pretension_factor, np.log10(bmap.critical_set_down_m), levels=30,
                cmap="viridis", alpha=0.35)
    if k_reference_n_m:
        ax.plot([1.0], [1.3], "r*", ms=10)
        ax.annotate("Table 1", (1.0, 1.3), textcoords="offset points", xytext=(6, 6),
                    color="r", fontsize=8)
    ax.set_xlabel(xlabel)
    ax.set_ylabel("pretension factor f")
    ax.set_title("static critical set-down a_crit (eq. 18), contours in m", fontsize=10)
    return save_figure(plt, fig, out_png)


def save_figure(plt, fig, out_png) -> Path:
    """Lay out, write ``out_png`` (its folder made), close; the path written."""
    fig.tight_layout()
    out_png = Path(out_png)
    out_png.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out_png, dpi=110)
    plt.close(fig)
    return out_png
