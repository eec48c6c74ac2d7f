"""Missions: set-points of each phase, circle trajectory, waypoints, goal validation."""

import math

import pytest

from coquad_guidance.checks import GuidanceConfigError
from coquad_guidance.missions import POSITION, TRAJECTORY, FlightArea, Mission, MissionParams

DT = 0.004


def test_setpoint_mission_takeoff_then_goto_then_hold():
    m = Mission(MissionParams())
    m.start(0.0, 0.0, 0.0)
    c = m.step(DT, 0.0, 0.0, 0.0)
    assert m.phase == "takeoff" and (c.x_sp_m, c.y_sp_m, c.z_sp_m) == (0.0, 0.0, -3.0)
    assert not m.airborne and c.mode == POSITION and c.psi_sp_rad == 0.0
    c = m.step(DT, 0.1, 0.0, -2.8)
    assert m.phase == "goto" and (c.x_sp_m, c.y_sp_m, c.z_sp_m) == (50.0, 50.0, -3.0)
    assert m.airborne
    m.step(DT, 30.0, 30.0, -3.0)
    assert m.phase == "goto"
    m.step(DT, 49.8, 49.9, -3.0)
    assert m.phase == "hold" and (c.x_sp_m, c.y_sp_m) == (50.0, 50.0)


def circle_after_takeoff(params):
    m = Mission(params)
    m.start(0.0, 0.0, 0.0)
    m.step(DT, 0.0, 0.0, -3.0)
    return m


def test_circle_starts_on_the_circle_and_ramps_to_the_tangential_speed():
    p = MissionParams(mission="circle")
    m = circle_after_takeoff(p)
    c = m.cmd
    assert m.phase == "circle" and c.mode == TRAJECTORY
    assert (c.x_m, c.y_m) == pytest.approx((0.0, 0.0), abs=1e-9)
    assert (c.vx_m_s, c.vy_m_s) == (pytest.approx(0.0), pytest.approx(0.0))
    cx, cy = p.circle_center_ned_m
    for k in range(int(20.0 / DT)):
        m.step(DT, c.x_m, c.y_m, -3)          # a vehicle on its reference
        r = math.hypot(c.x_m - cx, c.y_m - cy)
        assert r == pytest.approx(p.circle_radius_m, abs=1e-9)
        if k == 10:   # clockwise seen from above: from the west point, heading north
            assert c.vx_m_s > 0 and abs(c.vy_m_s) < 1e-3 * c.vx_m_s
    speed = math.hypot(c.vx_m_s, c.vy_m_s)
    assert speed == pytest.approx(p.circle_speed_m_s)
    # centripetal acceleration v^2 / R towards the centre, velocity tangential
    acc = math.hypot(c.ax_m_s2, c.ay_m_s2)
    assert acc == pytest.approx(speed ** 2 / p.circle_radius_m, rel=1e-9)
    rx, ry = cx - c.x_m, cy - c.y_m
    assert (c.ax_m_s2 * rx + c.ay_m_s2 * ry) / (acc * p.circle_radius_m) == pytest.approx(1.0)
    assert c.vx_m_s * rx + c.vy_m_s * ry == pytest.approx(0.0, abs=1e-9)
    assert c.z_sp_m == -3.0 and c.psi_sp_rad == 0.0


def test_circle_trajectory_is_self_consistent():
    """Velocity is the derivative of position and acceleration that of velocity."""
    m = circle_after_takeoff(MissionParams(mission="circle", circle_clockwise=False))
    c = m.cmd
    prev = None
    for _ in range(2000):
        m.step(DT, c.x_m, c.y_m, -3)
        now = (c.x_m, c.y_m, c.vx_m_s, c.vy_m_s, c.ax_m_s2, c.ay_m_s2)
        if prev is not None:
            assert (now[0] - prev[0]) / DT == pytest.approx(now[2], abs=0.01)
            assert (now[2] - prev[2]) / DT == pytest.approx(now[4], abs=0.01)
        prev = now
    assert c.vx_m_s < 0 and c.x_m < 0   # counter-clockwise from the west point: south first


def test_the_circle_reference_waits_for_a_vehicle_held_back():
    """Lead governor: the reference waits for a vehicle a gust slows from 5 to 3 m/s (its lead
    stays under twice ``circle_max_lead_m`` plus the braking margin), stops for a vehicle
    stopped dead (within ``2 L + v^2 / (2 a) + v T``), never with |a| > ``circle_accel_m_s2``,
    and resumes the full speed once the vehicle is back on it; with the bound 0 it runs away."""
    p = MissionParams(mission="circle")
    m = circle_after_takeoff(p)
    c = m.cmd
    for _ in range(int(10.0 / DT)):
        m.step(DT, c.x_m, c.y_m, -3)
    r, v = p.circle_radius_m, p.circle_speed_m_s
    arc = math.atan2(c.y_m - p.circle_center_ned_m[1], c.x_m - p.circle_center_ned_m[0]) * r
    worst, prev = 0.0, v
    for k in range(int(20.0 / DT)):       # the vehicle on the circle at 5 -> 3 m/s (0.5 m/s^2)
        arc += max(3.0, v - 0.5 * k * DT) * DT
        held = (p.circle_center_ned_m[0] + r * math.cos(arc / r),
                p.circle_center_ned_m[1] + r * math.sin(arc / r))
        m.step(DT, *held, -3)
        worst = max(worst, m.lead_m(*held))
        speed = math.hypot(c.vx_m_s, c.vy_m_s)
        assert abs(speed - prev) / DT <= p.circle_accel_m_s2 + 1e-9
        prev = speed
    assert p.circle_max_lead_m < worst < 2.0 * p.circle_max_lead_m
    assert speed == pytest.approx(3.0, rel=1e-3)
    for _ in range(int(30.0 / DT)):       # stopped dead
        m.step(DT, *held, -3)
    assert m.lead_m(*held) < 2.0 * p.circle_max_lead_m + 3.0 ** 2 / 2.0 + 3.0 * 1.0
    assert math.hypot(c.vx_m_s, c.vy_m_s) < 1e-3
    for _ in range(int(15.0 / DT)):
        m.step(DT, c.x_m, c.y_m, -3)
    assert math.hypot(c.vx_m_s, c.vy_m_s) == pytest.approx(p.circle_speed_m_s, rel=1e-3)
    free = circle_after_takeoff(MissionParams(mission="circle", circle_max_lead_m=0.0))
    for _ in range(int(10.0 / DT)):
        free.step(DT, 0, 0, -3)
    assert free.lead_m(0.0, 0.0) > 30.0


def test_circle_about_the_origin_joins_first():
    p = MissionParams(mission="circle", circle_center_ned_m=(0.0, 0.0))
    m = circle_after_takeoff(p)
    c = m.cmd
    assert m.phase == "join" and c.mode == POSITION
    assert (c.x_sp_m, c.y_sp_m) == (-50.0, 0.0)     # from the centre: the southern point
    m.step(DT, -49.8, 0.1, -3.0)
    assert m.phase == "circle" and (c.x_m, c.y_m) == pytest.approx((-50.0, 0.0))


def test_waypoints_in_order_with_switching_radius():
    p = MissionParams(mission="waypoints", waypoints_ned_m=(10, 0, -3, 10, 10, -5, 0, 10, -5))
    m = Mission(p)
    m.start(0, 0, 0)
    c = m.step(DT, 0, 0, -3)
    assert m.phase == "waypoint 1/3" and (c.x_sp_m, c.y_sp_m, c.z_sp_m) == (10, 0, -3)
    m.step(DT, 8.5, 0, -3)
    assert m.phase == "waypoint 1/3"          # 1.5 m away: not yet
    m.step(DT, 9.5, 0.2, -3.1)
    assert m.phase == "waypoint 2/3" and (c.x_sp_m, c.y_sp_m, c.z_sp_m) == (10, 10, -5)
    m.step(DT, 10, 10, -5)
    m.step(DT, 0, 10, -5)
    assert m.phase == "hold" and (c.x_sp_m, c.y_sp_m, c.z_sp_m) == (0, 10, -5)


@pytest.mark.parametrize("goal, words", [
    ((math.nan, 0.0, -3.0), "not finite"),
    ((0.0, math.inf, -3.0), "not finite"),
    ((250.0, 0.0, -3.0), "max_radius_m"),
    ((0.0, 0.0, -60.0), "altitude"),
    ((0.0, 0.0, -0.2), "altitude"),
    ((0.0, 0.0, 1.0), "altitude"),       # below the ground (NED z > 0)
])
def test_goals_outside_the_area_or_nan_are_refused_with_a_reason(goal, words):
    m = circle_after_takeoff(MissionParams(mission="circle"))
    ok, reason = m.set_goal(*goal)
    assert not ok and words in reason
    assert m.phase == "circle"
    ok, reason = m.set_goal(0.0, 0.0, -3.0, math.nan)
    assert not ok and "yaw" in reason


def test_goal_in_flight_replaces_the_mission():
    m = circle_after_takeoff(MissionParams(mission="circle"))
    for _ in range(100):
        m.step(DT, 0, 0, -3)
    ok, reason = m.set_goal(20.0, -10.0, -8.0, 1.0)
    assert ok and reason == ""
    c = m.step(DT, 0, 0, -3)
    assert m.phase == "goal" and c.mode == POSITION
    assert (c.x_sp_m, c.y_sp_m, c.z_sp_m, c.psi_sp_rad) == (20.0, -10.0, -8.0, 1.0)


def test_goal_during_takeoff_waits_for_the_takeoff():
    m = Mission(MissionParams())
    m.start(0, 0, 0)
    assert m.set_goal(20.0, 0.0, -5.0) == (True, "")
    c = m.step(DT, 0, 0, -1.0)
    assert m.phase == "takeoff" and (c.x_sp_m, c.z_sp_m) == (0.0, -3.0)
    c = m.step(DT, 0, 0, -3.0)
    assert m.phase == "goal" and (c.x_sp_m, c.z_sp_m) == (20.0, -5.0)


def test_mission_parameters_validated_against_the_area():
    with pytest.raises(GuidanceConfigError, match="setpoint_xy_ned_m"):
        MissionParams(setpoint_xy_ned_m=(300.0, 0.0))
    with pytest.raises(GuidanceConfigError, match="circle.radius_m"):
        MissionParams(circle_radius_m=180.0)
    with pytest.raises(GuidanceConfigError, match=r"waypoints.ned_m\[1\]"):
        MissionParams(waypoints_ned_m=(1, 1, -3, 1, 1, -80))
    with pytest.raises(GuidanceConfigError, match="waypoints.ned_m"):
        MissionParams(waypoints_ned_m=(1, 1))
    with pytest.raises(GuidanceConfigError, match="mission"):
        MissionParams(mission="loop")
    with pytest.raises(GuidanceConfigError, match="flight_area.max_altitude_m"):
        FlightArea(min_altitude_m=10.0, max_altitude_m=5.0)


def test_the_trajectory_governor_is_a_rate_limited_first_order_lag():
    """``governed_rate``: ``(target - value) / T`` (T = 1 s) inside the limit, clipped to it."""
    from coquad_guidance.missions.trajectory import GOVERNOR_TIME_CONSTANT_S, governed_rate
    assert governed_rate(5.0, 4.5, 1.0) == pytest.approx(0.5 / GOVERNOR_TIME_CONSTANT_S)
    assert governed_rate(5.0, 0.0, 1.0) == 1.0
    assert governed_rate(0.0, 5.0, 1.0) == -1.0
    assert governed_rate(2.0, 2.0, 1.0) == 0.0


def test_a_path_never_joined_is_one_finding_and_a_joined_one_is_judged_on_its_limits():
    from coquad_guidance.missions.trajectory import judge_joined
    limits = (("RMS error", "rms_m", 0.2, "m"),)
    findings, judged = judge_joined({"circle": {"joined": False}}, "circle", "circle", limits)
    assert judged and [f["text"] for f in findings] == ["never joined the circle"]
    findings, judged = judge_joined({"circle": {"joined": True, "rms_m": 0.3}}, "circle",
                                    "circle", limits)
    assert judged and [f["metric"] for f in findings] == ["RMS error"]
    assert judge_joined({"circle": {"joined": True, "rms_m": 0.1}}, "circle", "circle",
                        limits) == ([], True)
    assert judge_joined({}, "circle", "circle", limits)[1] is False
