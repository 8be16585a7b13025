"""The page's model (dashboard/model.py, no ROS): bounded memory and JSON the browser can parse."""
from __future__ import annotations

import json
import math

from riser_monitor.dashboard.chart import ChartAxes
from riser_monitor.dashboard.config import DashboardConfig
from riser_monitor.dashboard.model import RiserView
from riser_monitor.monitor.records import AlarmOutput
from riser_monitor.physics.model.regime import AlarmLevel, Regime


def alarm(t, level=AlarmLevel.OK, a=1.0, om=1.0):
    nan = math.nan
    return AlarmOutput(stamp_s=t, level=level, regime=Regime.STABLE, regime_label="stable",
                       amplitude_m=a, frequency_rad_s=om, max_bending_stress_pa=nan,
                       yield_stress_pa=3.8e8, stress_utilization=nan, max_multiplier=nan,
                       level_since_s=0.0, reason="r", raw_level=level)


def test_the_trail_keeps_the_last_hour_one_point_per_spacing_and_the_history_level_changes():
    view = RiserView("", DashboardConfig(trail_s=3600.0, trail_spacing_s=5.0))
    for k in range(3 * 3600):                            # three hours, one alarm a second
        view.on_alarm(alarm(float(k), AlarmLevel.WARN if (k // 600) % 2 else AlarmLevel.OK))
        view.on_heave(float(k), 0.1)
    assert 3600 / 5 <= len(view.trail) <= 3600 / 5 + 1
    assert view.trail[-1][0] - view.trail[0][0] <= 3600.0
    assert len(view.history) == 18                        # one per 600 s change, all kept
    snap = view.snapshot()
    assert snap["history"][-1]["to"] in ("OK", "WARN")
    json.loads(json.dumps(snap, allow_nan=False))          # NaN became null: JSON.parse takes it
    assert snap["alarm"]["max_multiplier"] is None


def test_the_axis_mapping_puts_the_range_corners_on_the_plot_corners():
    ax = ChartAxes(width=640, height=400, left=56, right=16, top=14, bottom=44, x_min=0.1,
                   x_max=2.2, y_min=0.0, y_max=5.0, x_label="", y_label="")
    assert ax.to_pixel(0.1, 5.0) == (56, 14)
    assert ax.to_pixel(2.2, 0.0) == (640 - 16, 400 - 44)


def test_an_unbounded_remaining_life_is_not_shown_as_unknown():
    """+inf years (no damage rate) cannot travel in JSON; the snapshot says it is unbounded."""
    import numpy as np

    from riser_monitor.monitor.fatigue import FatigueSummary
    view = RiserView("", DashboardConfig())
    summary = dict(stamp_s=1.0, sn_curve="D-cp", stress_concentration_factor=1.0,
                   design_fatigue_factor=10.0, depth_m=np.array([0.0, 10.0]), damage=np.zeros(2),
                   damage_rate_per_year=np.zeros(2), worst_station=0, worst_depth_m=0.0,
                   max_damage=0.0, max_damage_rate_per_year=0.0, remaining_life_years=math.inf,
                   counted_time_s=600.0, store_path=":memory:")
    view.on_fatigue(FatigueSummary(**summary))
    f = view.snapshot()["fatigue"]
    assert f["remaining_life_unbounded"] is True
    view.on_fatigue(FatigueSummary(**{**summary, "remaining_life_years": math.nan}))
    assert view.snapshot()["fatigue"]["remaining_life_unbounded"] is False   # unknown stays unknown


def _server(host):
    from riser_monitor.dashboard.model import Dashboard
    from riser_monitor.dashboard.server import DashboardServer
    return DashboardServer(Dashboard([""], DashboardConfig()), host, 0, token="",
                           act=lambda *a: {"accepted": True, "message": ""},
                           chart=lambda name: {}).start()


def test_the_page_binds_to_the_ipv6_loopback_and_refuses_a_negative_content_length():
    import http.client
    import time
    server = _server("::1")
    try:
        assert not server.token_required
        conn = http.client.HTTPConnection("::1", server.port, timeout=5)
        conn.request("GET", "/api/risers")
        assert json.loads(conn.getresponse().read()) == {"risers": [""], "token_required": False}
        conn.close()
        conn = http.client.HTTPConnection("::1", server.port, timeout=5)
        conn.putrequest("POST", "/api/acknowledge")
        conn.putheader("Content-Type", "application/json")
        conn.putheader("Content-Length", "-1")
        conn.endheaders()
        t0 = time.monotonic()
        answer = conn.getresponse()          # before the fix: no answer until the client closed
        assert answer.status == 400 and time.monotonic() - t0 < 4.0
        conn.close()
    finally:
        server.stop()
