"""``analysis simulate``: nonlinear finite-difference run of one heave case (paper section 4).

Harmonic heave (``--omega``, ``--amplitude``): dynamic-equilibrium analysis with settling
detection (``physics.equilibrium``); ``--duration`` caps the simulated time.

Measured heave (``--heave-file`` CSV with columns time_s, heave_m, heave positive up): the
record is played through the simulator from the initial condition of eq. (20); maxima are
taken after ``--spin-up`` seconds (default: 300 s, or the first half of a shorter record) so
that the 20 m initial deflection does not count; where that deflection is still decaying
steadily at the end (each quarter of the window lower than the one before, the last below half
the first) the regime is ``unknown`` with a warning (``transient_decaying``).  The regime uses
the same criteria; the
frozen-tension buckling check takes the record's largest excursion from its mean as the
amplitude (the most unfavourable instant) and its spectral-peak frequency.
"""
from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

from riser_monitor.cli import common
from riser_monitor.cli._stability_common import checked_tension_model
from riser_monitor.physics.nonlinear.scheme_names import DEFAULT_SCHEME, PUBLIC_SCHEMES


def add_parser(subparsers):
    p = subparsers.add_parser("simulate", help="nonlinear time-domain simulation of one heave case")
    common.add_common_arguments(p)
    p.add_argument("--omega", type=float, default=None, help="heave frequency Omega [rad/s], (0, 50]")
    p.add_argument("--amplitude", type=float, default=None, help="heave amplitude a [m]")
    p.add_argument("--a1", type=float, default=None, help="linear drag constant A1 (default 13.5e3)")
    p.add_argument("--segments", type=int, default=400, help="finite-difference segments S (default 400)")
    p.add_argument("--scheme", default=DEFAULT_SCHEME, choices=PUBLIC_SCHEMES,
                   help="finite-difference scheme and grid (docs/physics-nonlinear.md sections 3a, 3b; "
                        f"default {DEFAULT_SCHEME}: fourth-order differences; verlet: the paper's second order)")
    p.add_argument("--duration", type=float, default=None,
                   help="harmonic: max simulated time [s] (settling stops earlier); "
                        "heave file: simulate only the first DURATION s of the record")
    p.add_argument("--heave-file", default=None, help="CSV of time_s, heave_m (header optional)")
    p.add_argument("--spin-up", type=float, default=None,
                   help="heave file: seconds ignored for the maxima [s] (default 300, or half a shorter record)")
    p.add_argument("--tension-model", choices=("inextensible", "extensible"), default=None,
                   help="dynamic tension model (default inextensible, the paper's)")
    p.set_defaults(func=run, _parser=p)
    return p


def _read_heave(parser, path: str):
    f = Path(path)
    if not f.is_file():
        parser.error(f"--heave-file: no such file {path}")
    try:
        raw = np.genfromtxt(f, delimiter=",", comments="#", dtype=float, invalid_raise=True, ndmin=2)
    except Exception as exc:  # malformed numbers
        parser.error(f"--heave-file {path}: cannot read CSV ({exc})")
    raw = np.atleast_2d(raw)
    if raw.shape[1] < 2:
        parser.error(f"--heave-file {path}: need comma-separated 'time_s, heave_m' columns "
                     f"(found {raw.shape[1]} column per row)")
    text_rows = np.nonzero(np.all(np.isnan(raw), axis=1))[0]
    if text_rows.size and (text_rows[0] != 0 or text_rows.size > 1):    # only a header line
        bad = [int(r) + 1 for r in text_rows if r != 0][:5]
        parser.error(f"--heave-file {path}: row(s) {bad} hold no number (only the first row may be a "
                     "header); nothing is dropped silently")
    raw = raw[text_rows.size:]
    if raw.shape[0] < 3:
        parser.error(f"--heave-file {path}: need at least 3 rows of 'time_s, heave_m'")
    t, h = raw[:, 0], raw[:, 1]
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(h))):
        parser.error(f"--heave-file {path}: non-numeric or missing values")
    if np.any(np.diff(t) <= 0):
        parser.error(f"--heave-file {path}: time_s must be strictly increasing")
    return t - t[0], h


def run(parser, args) -> int:
    if args.segments < 4:
        parser.error(f"--segments must be >= 4, got {args.segments}")
    if args.duration is not None and not (math.isfinite(args.duration) and args.duration > 0):
        parser.error(f"--duration must be > 0, got {args.duration}")
    params = common.params_from_args(parser, args, a1=args.a1, tension_model=args.tension_model)
    checked_tension_model(parser, params)
    try:
        return _run(parser, args, params)
    except FloatingPointError as exc:
        parser.error(f"the simulation diverged ({exc}); the heave is far outside the model's range")
    return 2


def _run(parser, args, params) -> int:
    if args.heave_file is None:
        if args.omega is None or args.amplitude is None:
            parser.error("give --omega and --amplitude, or --heave-file")
        if not (math.isfinite(args.omega) and 0 < args.omega <= 50.0):
            # above ~50 rad/s the fixed step no longer resolves the heave period
            parser.error(f"--omega must lie in (0, 50] rad/s, got {args.omega}")
        if not (math.isfinite(args.amplitude) and args.amplitude >= 0):
            parser.error(f"--amplitude must be >= 0, got {args.amplitude}")
        from riser_monitor.physics.nonlinear.equilibrium import DEFAULT_MAX_DURATION_S, dynamic_equilibrium, window_length_s
        max_d = args.duration if args.duration is not None else DEFAULT_MAX_DURATION_S
        if max_d < window_length_s(args.omega)[0]:
            parser.error(f"--duration must be at least one analysis window "
                         f"({window_length_s(args.omega)[0]:.1f} s for this Omega)")
        r = dynamic_equilibrium(params, args.omega, args.amplitude, segments=args.segments, scheme=args.scheme,
                                max_duration_s=max_d, min_duration_s=min(300.0, max_d),
                                progress=not args.json)
        out = r.summary()
        out["tension_model"] = params.tension_model
        out["scheme"] = args.scheme
        out["heave"] = "harmonic"
        common.emit(out, args.json)
        return 0

    if args.omega is not None or args.amplitude is not None:
        parser.error("--heave-file replaces --omega/--amplitude; give one or the other")
    t, h = _read_heave(parser, args.heave_file)
    if args.duration is not None:
        keep = t <= args.duration + 1e-9
        t, h = t[keep], h[keep]
        if t.size < 3:
            parser.error("--duration leaves fewer than 3 heave samples")
    from riser_monitor.physics.nonlinear.classify import buckling_check, classify_regime, silent_fraction
    from riser_monitor.physics.nonlinear.equilibrium import dominant_frequency
    from riser_monitor.physics.model.regime import Regime
    from riser_monitor.physics.nonlinear.fdm import RiserSimulator

    sim = RiserSimulator(params, args.segments, scheme=args.scheme)
    total = float(t[-1])
    spin = args.spin_up if args.spin_up is not None else min(300.0, 0.5 * total)
    if not (0 <= spin < total):
        parser.error(f"--spin-up must be in [0, {total:g}) s")

    def heave(tt):
        return np.interp(tt, t, h)

    L = params.length_m
    rec_every = max(1, int(round(0.05 / sim.dt_s)))
    if spin > 0:
        sim.advance(spin, heave)
    sim.reset_peaks()
    rec = sim.advance_recorded(total - spin, heave, (0.5 * L, 0.9 * L), rec_every, 0)
    # equivalent harmonic for the buckling check: spectral-peak frequency, amplitude = the
    # largest set-down of the record as it drives the simulator (raw h, mean included: a record
    # sitting 2 m low sets the riser down by 2 m more)
    hs = h[t >= spin]
    ts = t[t >= spin]
    tu = np.linspace(ts[0], ts[-1], max(16, ts.size))
    om_h = dominant_frequency(tu, np.interp(tu, t, h))
    a_eq = float(max(0.0, -np.min(hs)))
    bc = buckling_check(params, om_h if math.isfinite(om_h) else 1.0, a_eq, args.segments, args.scheme)
    peak = sim.peak_deflection_m
    wz = sim.tension_work_profile_j_m * sim.disc.segment_lengths_m          # J per segment
    zone = bc.compression_zone_mask(sim.disc.z_half_m)
    wt = float(np.sum(wz))
    share = float(np.sum(wz[zone]) / wt) if wt > 0 and np.any(zone) else 0.0
    decayed = peak < 1e-4
    sf = silent_fraction(rec["deflection_m"][:, 1], rec["velocity_m_s"][:, 1])
    regime = classify_regime(decayed=decayed, statically_unstable_mean=bc.statically_unstable_mean,
                             compression_at_sea_bed=bc.compression_at_sea_bed,
                             statically_unstable_at_set_down=bc.statically_unstable_at_set_down,
                             silent_fraction_09=sf, compression_zone_work_share=share)
    # a record too short for the start-up deflection to die away: its maxima are the transient's,
    # and the criteria above would call the decaying seed a resonance (200 s of zero heave did)
    quarters = np.array_split(np.abs(rec["deflection_m"]).max(axis=1), 4)
    q = np.array([float(c.max()) if c.size else 0.0 for c in quarters])
    decaying = bool(not decayed and np.all(np.diff(q) < 0) and q[-1] < 0.5 * q[0])
    if decaying:
        regime = Regime.UNKNOWN
        print(f"analysis simulate: warning: the start-up deflection is still decaying at the end of "
              f"the record ({q[0]:.3g} m in the first quarter after the spin-up, {q[-1]:.3g} m in "
              "the last): the regime is not determined; give a longer record or --spin-up",
              file=sys.stderr)
    i_w = int(np.argmax(sim.peak_deflection_profile_m))
    out = {
        "heave": "file", "heave_file": str(args.heave_file), "record_s": total, "spin_up_s": spin,
        "segments": args.segments, "scheme": args.scheme, "tension_model": params.tension_model,
        "max_deflection_m": peak, "max_deflection_depth_m": float(sim.z_m[i_w]),
        "max_bending_stress_pa": sim.peak_bending_stress_pa,
        "stress_utilization": sim.peak_bending_stress_pa / params.yield_stress_pa,
        "dominant_frequency_rad_s": (float("nan") if decayed else
                                     dominant_frequency(rec["time_s"], rec["deflection_m"][:, 0])),
        "heave_peak_frequency_rad_s": om_h, "heave_max_excursion_m": a_eq,
        "regime": regime.label, "regime_code": int(regime),
        "validity_exceeded": sim.validity_exceeded, "silent_fraction_09": sf,
        "compression_zone_work_share": share, "transient_decaying": decaying,
    }
    common.emit(out, args.json)
    return 0
