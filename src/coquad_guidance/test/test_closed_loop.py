"""Pure closed loop (point mass, attitude tracking the attitude reference through a lag):
catches sign and gain mistakes before the full graph exists."""

from dataclasses import replace
import math

import numpy as np
import pytest

from coquad_guidance.closed_loop import circle_metrics, setpoint_metrics, simulate
from coquad_guidance.guidance import GuidanceConfig
from coquad_guidance.missions import MissionParams


@pytest.mark.parametrize("lag_s", [0.0, 0.1])
def test_setpoint_mission_reaches_the_goal_within_0_3_m(lag_s):
    tr = simulate(GuidanceConfig(), 40.0, attitude_lag_s=lag_s)
    m = setpoint_metrics(tr)
    assert m["final_error_m"] < 0.3
    assert m["settling_x_s"] < 25.0 and m["settling_y_s"] < 25.0
    assert m["overshoot_x_m"] < 0.3 and m["overshoot_y_m"] < 0.3
    assert m["max_bank_deg"] < 20.5     # bank limit (plus the reference's 0.15 % overshoot)
    assert tr.phase[-1] == "hold"
    assert abs(tr.pos_ned_m[-1, 2] + 3.0) < 0.05


def test_setpoint_mission_with_heading_90_deg():
    """Nonzero yaw: the rotation by heading in the reference PD must be right or it diverges."""
    cfg = GuidanceConfig(mission=MissionParams(heading_rad=math.pi / 2))
    tr = simulate(cfg, 40.0, attitude_lag_s=0.05)
    assert setpoint_metrics(tr)["final_error_m"] < 0.3
    assert tr.euler_rad[-1, 2] == pytest.approx(math.pi / 2, abs=1e-3)


def test_circle_is_tracked_with_small_radial_error():
    base = GuidanceConfig()
    cfg = replace(base, mission=replace(base.mission, mission="circle"))
    tr = simulate(cfg, 70.0, attitude_lag_s=0.1)
    m = circle_metrics(tr, cfg.mission)
    assert m["rms_radial_m"] < 0.1 and m["max_radial_m"] < 0.3
    assert m["rms_altitude_m"] < 0.05
    speed = np.hypot(tr.vel_ned_m_s[-1, 0], tr.vel_ned_m_s[-1, 1])
    assert speed == pytest.approx(5.0, abs=0.05)


def test_waypoints_and_a_goal_in_flight():
    cfg = GuidanceConfig(mission=MissionParams(mission="waypoints"))
    tr = simulate(cfg, 60.0, attitude_lag_s=0.05, goals={50.0: (5.0, -5.0, -6.0, 0.0)})
    phases = list(dict.fromkeys(tr.phase))
    assert phases == ["takeoff", "waypoint 1/4", "waypoint 2/4", "waypoint 3/4",
                      "waypoint 4/4", "hold", "goal"]
    k = tr.phase.index("goal") - 1      # at the hold: the last waypoint (0, 0, -3)
    assert np.linalg.norm(tr.pos_ned_m[k] - (0.0, 0.0, -3.0)) < 1.0
    assert np.linalg.norm(tr.pos_ned_m[-1] - (5.0, -5.0, -6.0)) < 0.3
