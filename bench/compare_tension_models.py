"""Inextensible (paper eq. 2) versus extensible riser (issue 7): figures and numbers for docs/extensible.md.

    PYTHONPATH=riser_monitor .venv/bin/python bench/compare_tension_models.py axial
    PYTHONPATH=riser_monitor .venv/bin/python bench/compare_tension_models.py floquet --a1 6750 13500 27000 [--modes 16]
    PYTHONPATH=riser_monitor .venv/bin/python bench/compare_tension_models.py equilibrium [--n-omega 22 --n-amp 21 --segments 400]

floquet: Fig. 2 style charts (physics/linear/floquet.py stability_map, 211 x 101) -> extensible_floquet.png,
extensible_onset.png; equilibrium: Figs. 4, 5, 12 style (maps/equilibrium_maps.py) -> extensible_equilibrium.png.

Writes docs/img/extensible_*.png and prints a JSON summary on stdout (progress on stderr).
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from riser_monitor.physics.model.extensible import ExtensibleTension  # noqa: E402
from riser_monitor.physics.model.params import RiserParams  # noqa: E402
from riser_monitor.physics.model.tension import tension_model_for  # noqa: E402

IMG = Path(__file__).resolve().parents[1] / "docs" / "img"
MODELS = ("inextensible", "extensible")


def progress(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)


# ---- axial solution ------------------------------------------------------------------------
def axial(args) -> dict:
    p = RiserParams(tension_model="extensible")
    model = tension_model_for(p)
    L = p.length_m
    z = np.linspace(0.0, L, 401)
    fig, ax = plt.subplots(1, 3, figsize=(15, 4.6))
    for om in (0.1, 0.5, 1.0, 1.65, 2.2):
        ax[0].plot(model.harmonic_shape(z, om), z, label=f"$\\Omega$ = {om} rad/s")
    ax[0].axvline(1.0, color="k", ls="--", lw=1, label="inextensible (paper eq. 2)")
    ax[0].invert_yaxis()
    ax[0].set_xlabel("g(z, $\\Omega$) = T_d amplitude / (k a)")
    ax[0].set_ylabel("z [m] (down from the compensator)")
    ax[0].set_title("Dynamic tension amplitude along the riser")
    ax[0].legend(fontsize=8)

    om = np.linspace(0.0, 4.5, 2000)
    w1 = model.first_resonance_rad_s
    near = np.abs(om - w1) < 0.01          # break the curves at the resonance
    top = np.array([np.nan if n else model.harmonic_shape(np.array([0.0]), o)[0] for o, n in zip(om, near)])
    bot = np.array([np.nan if n else model.harmonic_shape(np.array([L]), o)[0] for o, n in zip(om, near)])
    ax[1].plot(om, top, label="top z = 0")
    ax[1].plot(om, bot, label="sea bed z = L")
    ax[1].axhline(1.0, color="k", ls="--", lw=1, label="inextensible")
    ax[1].axvspan(0.1, 2.2, color="0.9", label="paper's range 0.1-2.2 rad/s")
    ax[1].axvline(w1, color="r", lw=1, label=f"1st axial resonance {w1:.2f} rad/s")
    ax[1].set_ylim(-4, 4)
    ax[1].set_xlabel("$\\Omega$ [rad/s]")
    ax[1].set_ylabel("g")
    ax[1].set_title("Closed form vs frequency")
    ax[1].legend(fontsize=8)

    ns = np.array([1, 2, 3, 4, 6, 8, 12, 16, 32])
    conv = {}
    for o in (1.0, 1.65, 2.2):
        g = model.harmonic_shape(z, o)
        err = [np.max(np.abs(ExtensibleTension(p, n_modes=int(n)).steady_state_shape(z, o) - g))
               / np.max(np.abs(g)) for n in ns]
        conv[o] = err
        ax[2].loglog(ns, err, "o-", label=f"$\\Omega$ = {o} rad/s")
    ax[2].loglog(ns, 1e-2 * ns.astype(float) ** -2, "k:", label="$N^{-2}$")
    ax[2].set_xlabel("axial modes N (plus exact quasi-static part)")
    ax[2].set_ylabel("max |T_d modal - T_d exact| / max |T_d exact|")
    ax[2].set_title("Time-domain modal model: truncation")
    ax[2].legend(fontsize=8)
    ax[2].grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    IMG.mkdir(parents=True, exist_ok=True)
    out = IMG / "extensible_axial.png"
    fig.savefig(out, dpi=110)
    plt.close(fig)
    zz = np.array([0.0, 0.5 * L, 0.9 * L, L])
    return {
        "figure": str(out),
        "wave_speed_m_s": model.wave_speed_m_s,
        "axial_stiffness_n": model.axial_stiffness_n,
        "axial_mass_kg_m": p.axial_mass_kg_m,
        "k_n_m": p.k_n_m,
        "kL_over_EA": model.epsilon,
        "compensator_spring_n_m": model.compensator_spring_n_m,
        "static_shape_value": model.static_shape_value,
        "first_resonance_rad_s": w1,
        "axial_mode_frequencies_rad_s": ExtensibleTension(p, n_modes=6).mode_frequencies_rad_s.tolist(),
        "g_at_z_0_L/2_0.9L_L": {str(o): model.harmonic_shape(zz, o).tolist() for o in (0.1, 0.5, 1.0, 1.5, 1.6, 1.65, 2.2)},
        "beta_L_at_1.65": 1.65 * L / model.wave_speed_m_s,
        "truncation_error_vs_N": {"N": ns.tolist(), **{str(o): e for o, e in conv.items()}},
    }


# ---- Floquet: Fig. 2 style ---------------------------------------------------------------------
def floquet_maps(args) -> dict:
    from riser_monitor.physics.linear import floquet
    from riser_monitor.physics.linear.buckling import critical_set_down_m
    om = np.linspace(0.1, 2.2, args.n_omega)
    am = np.linspace(0.0, 5.0, args.n_amp)
    a1s = [float(v) for v in args.a1]
    fig, ax = plt.subplots(len(a1s), 3, figsize=(16, 4.6 * len(a1s)), squeeze=False, sharex=True)
    ext = [om[0], om[-1], am[0], am[-1]]
    summary = {"grid": [om.size, am.size], "n_modes": args.modes, "panels": []}
    for r, a1 in enumerate(a1s):
        maps, times = {}, {}
        for model in MODELS:
            p = RiserParams(tension_model=model, a1=a1)
            t = time.perf_counter()
            maps[model] = floquet.stability_map(p, om, am, n_modes=args.modes,
                                                label=f"floquet {model} A1={a1:g}")
            times[model] = time.perf_counter() - t
        u_i = maps["inextensible"].variables["unstable"].astype(bool)
        u_e = maps["extensible"].variables["unstable"].astype(bool)
        m_i = maps["inextensible"].variables["max_multiplier"]
        m_e = maps["extensible"].variables["max_multiplier"]
        # growth exponent per period ln|mu|: compare where either is unstable
        gi, ge = np.log(m_i), np.log(m_e)
        either = u_i | u_e
        rel_growth = np.abs(ge - gi) / np.maximum(np.maximum(np.abs(gi), np.abs(ge)), 1e-12)
        for k, (name, u) in enumerate((("inextensible (paper eq. 2)", u_i), ("extensible", u_e))):
            ax[r, k].imshow(u.T, origin="lower", aspect="auto", extent=ext, cmap="Greys", vmin=0, vmax=1.6,
                            interpolation="nearest")
            ax[r, k].set_title(f"A1 = {a1:g}: unstable (dark), {name}", fontsize=10)
            ax[r, k].set_ylabel("heave amplitude a [m]")
        for model, k in (("inextensible", 0), ("extensible", 1)):
            try:
                acrit = critical_set_down_m(RiserParams(tension_model=model, a1=a1), method="eigen")
                ax[r, k].axhline(acrit, color="r", ls="--", lw=1, label=f"static buckling {acrit:.2f} m")
                ax[r, k].legend(fontsize=8, loc="upper right")
            except Exception as exc:  # the buckling module is another helper's; never hide why
                progress(f"static buckling not drawn: {exc}")
        code = np.zeros(u_i.shape)
        code[u_i & u_e] = 1
        code[u_e & ~u_i] = 2
        code[u_i & ~u_e] = 3
        from matplotlib.colors import ListedColormap
        cmap = ListedColormap(["white", "0.75", "tab:red", "tab:blue"])
        ax[r, 2].imshow(code.T, origin="lower", aspect="auto", extent=ext, cmap=cmap, vmin=-0.5, vmax=3.5,
                        interpolation="nearest")
        ax[r, 2].set_title("grey both unstable, red only extensible, blue only inextensible", fontsize=10)
        for k in range(3):
            ax[r, k].set_xlabel("$\\Omega$ [rad/s]")
        area = lambda u: float(u.mean())  # noqa: E731
        panel = {"a1": a1, "wall_s": times,
                 "unstable_fraction": {"inextensible": area(u_i), "extensible": area(u_e)},
                 "verdict_differs_fraction": float((u_i != u_e).mean()),
                 "only_extensible_unstable": int((u_e & ~u_i).sum()),
                 "only_inextensible_unstable": int((u_i & ~u_e).sum()),
                 "growth_differs_10pct_fraction_of_unstable": float((rel_growth[either] > 0.1).mean()) if either.any() else 0.0}
        # per-band view: fraction of differing verdicts in Omega bands
        bands = [(0.1, 0.8), (0.8, 1.4), (1.4, 1.8), (1.8, 2.2)]
        band_sel = {f"{lo}-{hi}": (om >= lo) & ((om < hi) if hi < 2.2 else (om <= hi)) for lo, hi in bands}
        panel["verdict_differs_by_band"] = {
            key: float((u_i != u_e)[sel].mean()) for key, sel in band_sel.items()}
        panel["unstable_fraction_by_band"] = {
            key: {m: float(u[sel].mean()) for m, u in (("inextensible", u_i), ("extensible", u_e))}
            for key, sel in band_sel.items()}
        # lowest unstable amplitude per frequency band (onset)
        def onset(u):
            out = {}
            for key, sel in band_sel.items():
                rows = [am[np.argmax(row)] for row in u[sel] if row.any()]
                out[key] = float(min(rows)) if rows else None
            return out
        panel["lowest_unstable_amplitude_by_band_m"] = {"inextensible": onset(u_i), "extensible": onset(u_e)}
        def onset_curve(u):
            return np.array([am[np.argmax(row)] if row.any() else np.nan for row in u])
        panel["onset_m"] = {"omega": om.tolist(), "inextensible": onset_curve(u_i).tolist(),
                            "extensible": onset_curve(u_e).tolist()}
        summary["panels"].append(panel)
        Path(args.out_dir).mkdir(parents=True, exist_ok=True)
        np.savez(Path(args.out_dir) / f"floquet_A1_{int(a1)}_N{args.modes}.npz", omega=om, amplitude=am,
                 mult_inext=m_i, mult_ext=m_e)
    fig.suptitle(f"Fig. 2 style Floquet charts, N = {args.modes} modes, grid {om.size} x {am.size}")
    fig.tight_layout()
    out = IMG / "extensible_floquet.png"
    fig.savefig(out, dpi=100)
    plt.close(fig)
    summary["figure"] = str(out)
    # onset amplitude (lowest unstable a per Omega) and its ratio, every panel
    fig, ax = plt.subplots(1, 2, figsize=(13, 4.4))
    ext_model = tension_model_for(RiserParams(tension_model="extensible"))
    for panel in summary["panels"]:
        o = np.array(panel["onset_m"]["omega"])
        oi = np.array(panel["onset_m"]["inextensible"], dtype=float)
        oe = np.array(panel["onset_m"]["extensible"], dtype=float)
        line, = ax[0].plot(o, oi, "-", label=f"A1 = {panel['a1']:g} inextensible")
        ax[0].plot(o, oe, "--", color=line.get_color(), label=f"A1 = {panel['a1']:g} extensible")
        ax[1].plot(o, oe / oi, ".", color=line.get_color(), ms=3, label=f"A1 = {panel['a1']:g}")
    g_bot = [ext_model.harmonic_shape(np.array([0.9 * 2000.0]), x)[0] for x in om]
    ax[1].plot(om, 1.0 / np.array(g_bot), "k-", lw=1, label="1 / g(0.9 L, $\\Omega$)")
    ax[1].axhline(1.0 / ext_model.static_shape_value, color="k", ls=":", lw=1,
                  label="1 (quasi-static: both models carry k h)")
    ax[0].set_xlabel("$\\Omega$ [rad/s]")
    ax[0].set_ylabel("lowest unstable heave amplitude [m]")
    ax[0].set_title("Floquet instability onset")
    ax[0].legend(fontsize=7)
    ax[1].set_xlabel("$\\Omega$ [rad/s]")
    ax[1].set_ylabel("onset extensible / onset inextensible")
    ax[1].set_title(f"Onset ratio (grid step {am[1] - am[0]:.2f} m)")
    ax[1].legend(fontsize=7)
    fig.tight_layout()
    out2 = IMG / "extensible_onset.png"
    fig.savefig(out2, dpi=100)
    plt.close(fig)
    summary["onset_figure"] = str(out2)
    return summary


# ---- dynamic-equilibrium maps (maps/equilibrium_maps.py): Figs. 4, 5, 12 style ---------------
def equilibrium(args) -> dict:
    from riser_monitor.maps.equilibrium_maps import equilibrium_map
    from riser_monitor.maps.store import GridMap
    from riser_monitor.physics.model.regime import Regime
    om = np.round(np.linspace(0.1, 2.2, args.n_omega), 10)
    am = np.round(np.linspace(0.0, 5.0, args.n_amp), 10)
    out_dir = Path(args.out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    maps, walls = {}, {}
    for model in MODELS:
        p = RiserParams(tension_model=model, a1=args.a1)
        path = out_dir / f"equilibrium_{model}_A1_{int(args.a1)}_S{args.segments}_{om.size}x{am.size}.nc"
        if path.exists() and not args.recompute:
            maps[model] = GridMap.load(path, expected=p)
            progress(f"equilibrium {model}: loaded {path}")
        else:
            t = time.perf_counter()
            maps[model] = equilibrium_map(p, om, am, segments=args.segments, workers=args.workers)
            maps[model].save(path)
            progress(f"equilibrium {model}: {time.perf_counter() - t:.0f} s -> {path}")
        walls[model] = maps[model].metadata.get("wall_s")
    vi, ve = maps["inextensible"].variables, maps["extensible"].variables
    d_i, d_e = vi["max_deflection_m"], ve["max_deflection_m"]
    s_i, s_e = vi["max_bending_stress_pa"], ve["max_bending_stress_pa"]
    r_i, r_e = vi["regime"], ve["regime"]
    f_i = vi["validity_exceeded_in_equilibrium"].astype(bool)
    f_e = ve["validity_exceeded_in_equilibrium"].astype(bool)
    floor = args.floor_m
    rel_d = np.abs(d_e - d_i) / np.maximum(np.maximum(d_e, d_i), floor)
    rel_s = np.abs(s_e - s_i) / np.maximum(np.maximum(s_e, s_i), 1e6)
    differ_d = rel_d > 0.10
    differ_r = r_i != r_e
    ext = [om[0] - 0.5 * (om[1] - om[0]), om[-1] + 0.5 * (om[1] - om[0]),
           am[0] - 0.5 * (am[1] - am[0]), am[-1] + 0.5 * (am[1] - am[0])]
    oo, aa = np.meshgrid(om, am, indexing="ij")
    fig, ax = plt.subplots(2, 3, figsize=(17, 9.5))
    vmax = max(float(np.nanmax(np.minimum(d_i, 10.0))), float(np.nanmax(np.minimum(d_e, 10.0))))
    for k, (name, d, f) in enumerate((("inextensible (paper eq. 2)", d_i, f_i), ("extensible", d_e, f_e))):
        im = ax[0, k].imshow(np.minimum(d, vmax).T, origin="lower", aspect="auto", extent=ext, vmin=0,
                             vmax=vmax, cmap="viridis", interpolation="nearest")
        ax[0, k].plot(oo[f], aa[f], "rx", ms=4, label="(dw/dz)^2 > 0.2 in equilibrium")
        ax[0, k].set_title(f"Fig. 4: max deflection [m], {name}", fontsize=10)
        ax[0, k].legend(fontsize=7, loc="lower left")
    fig.colorbar(im, ax=ax[0, 1])
    # differences of display values (paper: 7.5 m / 5e8 Pa beyond the validity limit), NaN where
    # either model is outside the small-rotation model in equilibrium
    valid = ~f_i & ~f_e
    dd = np.where(valid, np.minimum(d_e, 7.5) - np.minimum(d_i, 7.5), np.nan)
    lim = float(np.nanmax(np.abs(dd))) if np.any(np.isfinite(dd)) else 1.0
    im2 = ax[0, 2].imshow(dd.T, origin="lower", aspect="auto", extent=ext, cmap="RdBu_r",
                          vmin=-lim, vmax=lim, interpolation="nearest")
    ax[0, 2].plot(oo[differ_d & valid], aa[differ_d & valid], "ko", mfc="none", ms=5, label="differ > 10 %")
    ax[0, 2].plot(oo[f_i != f_e], aa[f_i != f_e], "mx", ms=6, label="validity flag differs")
    ax[0, 2].set_title("max deflection: extensible - inextensible [m] (grey: outside model)", fontsize=10)
    ax[0, 2].set_facecolor("0.8")
    ax[0, 2].legend(fontsize=7, loc="lower left")
    fig.colorbar(im2, ax=ax[0, 2])
    from matplotlib.colors import ListedColormap
    colors = ["white", "tab:green", "tab:orange", "tab:red", "black", "0.6"]
    cmap = ListedColormap(colors)
    for k, (name, r) in enumerate((("inextensible", r_i), ("extensible", r_e))):
        ax[1, k].imshow(r.T, origin="lower", aspect="auto", extent=ext, cmap=cmap, vmin=-0.5, vmax=5.5,
                        interpolation="nearest")
        ax[1, k].set_title(f"Fig. 5: regime, {name}", fontsize=10)
    from matplotlib.patches import Patch
    ax[1, 0].legend(handles=[Patch(color=c, label=Regime(i).name.lower()) for i, c in enumerate(colors)],
                    fontsize=7, loc="lower left")
    ds = np.where(valid, np.minimum(s_e, 5e8) - np.minimum(s_i, 5e8), np.nan) / 1e6
    lim_s = float(np.nanmax(np.abs(ds))) if np.any(np.isfinite(ds)) else 1.0
    im3 = ax[1, 2].imshow(ds.T, origin="lower", aspect="auto", extent=ext, cmap="RdBu_r",
                          vmin=-lim_s, vmax=lim_s, interpolation="nearest")
    ax[1, 2].set_facecolor("0.8")
    ax[1, 2].plot(oo[differ_r], aa[differ_r], "ks", mfc="none", ms=7, label="regime differs")
    ax[1, 2].set_title("Fig. 12: max bending stress, extensible - inextensible [MPa]", fontsize=10)
    ax[1, 2].legend(fontsize=7, loc="lower left")
    fig.colorbar(im3, ax=ax[1, 2])
    for a_ in ax.ravel():
        a_.set_xlabel("$\\Omega$ [rad/s]")
        a_.set_ylabel("a [m]")
    fig.suptitle(f"Dynamic equilibrium (maps/equilibrium_maps.py), A1 = {args.a1:g}, S = {args.segments}, "
                 f"grid {om.size} x {am.size}")
    fig.tight_layout()
    out = IMG / "extensible_equilibrium.png"
    fig.savefig(out, dpi=100)
    plt.close(fig)
    yi = s_i > RiserParams().yield_stress_pa
    ye = s_e > RiserParams().yield_stress_pa
    regimes = {m: {Regime(i).name: int((r == i).sum()) for i in range(6)} for m, r in (("inextensible", r_i), ("extensible", r_e))}
    transitions = {}
    for i, j in zip(*np.nonzero(differ_r)):
        key = f"{Regime(int(r_i[i, j])).name}->{Regime(int(r_e[i, j])).name}"
        transitions[key] = transitions.get(key, 0) + 1
    bands = [(0.1, 0.8), (0.8, 1.4), (1.4, 1.8), (1.8, 2.2)]
    by_band = {}
    for lo, hi in bands:
        sel = (om >= lo - 1e-9) & ((om < hi - 1e-9) if hi < 2.2 else (om <= hi + 1e-9))  # [lo, hi)
        both = (d_i[sel] > floor) | (d_e[sel] > floor)
        ratio = d_e[sel][both] / np.maximum(d_i[sel][both], floor)
        by_band[f"{lo}-{hi}"] = {"points": int(sel.sum() * am.size), "differ_10pct": int(differ_d[sel].sum()),
                                 "regime_differs": int(differ_r[sel].sum()),
                                 "median_defl_ratio_ext_over_inext": float(np.median(ratio)) if ratio.size else None}
    return {"figure": str(out), "wall_s": walls, "grid": [om.size, am.size], "segments": args.segments,
            "points": int(om.size * am.size), "deflection_differs_10pct": int(differ_d.sum()),
            "stress_differs_10pct": int((rel_s > 0.10).sum()), "regime_differs": int(differ_r.sum()),
            "regime_counts": regimes, "regime_transitions": transitions,
            "validity_in_equilibrium": {"inextensible": int(f_i.sum()), "extensible": int(f_e.sum())},
            "beyond_yield": {"inextensible": int(yi.sum()), "extensible": int(ye.sum())},
            "settled": {"inextensible": int(vi["settled"].sum()), "extensible": int(ve["settled"].sum())},
            "by_band": by_band}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="what", required=True)
    sub.add_parser("axial", help="closed-form shape, resonance, modal truncation")
    fq = sub.add_parser("floquet", help="Fig. 2 style stability charts, both models")
    fq.add_argument("--n-omega", type=int, default=211)
    fq.add_argument("--n-amp", type=int, default=101)
    fq.add_argument("--a1", type=float, nargs="+", default=[13.5e3])
    fq.add_argument("--modes", type=int, default=16, help="Galerkin modes (paper: 10; floquet.py default: 16)")
    fq.add_argument("--out-dir", default="/tmp/riser_extensible_maps", help="where the multiplier arrays go")
    e = sub.add_parser("equilibrium", help="Figs. 4/5/12 style from maps/equilibrium_maps.py, both models")
    e.add_argument("--n-omega", type=int, default=22)
    e.add_argument("--n-amp", type=int, default=21)
    e.add_argument("--a1", type=float, default=13.5e3)
    e.add_argument("--segments", type=int, default=400)
    e.add_argument("--workers", type=int, default=2)
    e.add_argument("--floor-m", type=float, default=0.05, help="deflections below this count as zero [m]")
    e.add_argument("--out-dir", default="/tmp/riser_extensible_maps", help="where the two maps are stored")
    e.add_argument("--recompute", action="store_true", help="ignore maps already in --out-dir")
    args = ap.parse_args(argv)
    result = {"axial": axial, "floquet": floquet_maps, "equilibrium": equilibrium}[args.what](args)
    print(json.dumps(result, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
