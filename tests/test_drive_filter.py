"""The model's drive band limit (monitor/drive_filter.py): a 4th-order Butterworth low-pass,
advanced exactly between samples for an input linear between them, on any stamps."""
from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.signal import butter, freqs

from riser_monitor.monitor.drive_filter import DriveFilter


def test_the_filter_is_the_butterworth_and_leaves_the_heave_band_alone():
    f = DriveFilter(8.0)
    omegas = [0.1, 1.6, 2.2, 3.0, 8.0, 31.4]
    _, h = freqs(*butter(4, 8.0, analog=True), worN=omegas)
    for om, want in zip(omegas, h):
        assert f.gain(om) == pytest.approx(complex(want), rel=1e-9, abs=1e-12)
    assert abs(f.gain(2.2)) > 0.9997 and abs(f.gain(3.0)) > 0.9996   # the heave band
    assert abs(f.gain(31.4)) < 5e-3                                    # 10 Hz sensor noise


def test_on_uneven_stamps_it_is_the_ode_with_the_input_linear_between_samples():
    """Against solve_ivp (DOP853, rtol 1e-11) of x' = A x + B u(t), u = np.interp of the
    samples: jittered stamps, a gap, a rate change."""
    rng = np.random.default_rng(3)
    t = np.concatenate((np.cumsum(rng.uniform(0.05, 0.15, 150)), 20.0 + np.arange(0.0, 10.0, 0.5)))
    u = np.sin(1.3 * t) + 0.3 * rng.normal(size=t.size)
    f = DriveFilter(8.0)
    y = [f.reset(t[0], u[0])] + [f.push(ti, ui) for ti, ui in zip(t[1:], u[1:])]
    x0 = f._rest * u[0]
    sol = solve_ivp(lambda s, x: f.a @ x + f.b * np.interp(s, t, u), (t[0], t[-1]), x0,
                    t_eval=t, method="DOP853", rtol=1e-11, atol=1e-13,
                    max_step=0.02)
    want = f.c @ sol.y
    assert np.max(np.abs(np.array(y) - want)) < 1e-8


def test_a_restart_is_at_rest_so_a_steady_drive_stays_steady():
    f = DriveFilter(8.0)
    assert f.reset(5.0, 1.25) == pytest.approx(1.25, abs=1e-12)
    for k in range(1, 50):
        assert f.push(5.0 + 0.1 * k, 1.25) == pytest.approx(1.25, abs=1e-12)
    with pytest.raises(ValueError, match="cutoff_rad_s"):
        DriveFilter(0.0)
