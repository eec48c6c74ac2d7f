"""The guidance node on a real (isolated) ROS graph: contract, goals, parameter validation."""

import math

from geometry_msgs.msg import PointStamped
import pytest
from rclpy.node import Node
from rclpy.parameter import Parameter

from coquad_guidance.guidance_node import GuidanceNode
from coquad_interfaces.msg import AttitudeReference, PositionReference, SystemState
from coquad_interfaces.srv import SetGoal
from coquad_ros import qos, topics

TIMEOUT_S = 10.0


def spin_until(executor, predicate, what):
    for _ in range(int(TIMEOUT_S / 0.05)):
        executor.spin_once(timeout_sec=0.05)
        if predicate():
            return
    raise AssertionError(f"timed out ({TIMEOUT_S} s) waiting for {what}")


@pytest.fixture
def graph(ros_context, spin_nodes):
    node = GuidanceNode(context=ros_context, parameter_overrides=[
        Parameter("mission", value="setpoint")])
    peer = Node("peer", context=ros_context)
    return node, peer, spin_nodes(node, peer)


def test_reference_answers_the_state_and_goals_are_validated(graph):
    node, peer, ex = graph
    refs, prefs = [], []
    peer.create_subscription(AttitudeReference, topics.REFERENCE, refs.append, qos.CONTROL)
    peer.create_subscription(PositionReference, topics.POSITION_REFERENCE, prefs.append,
                             qos.TELEMETRY)
    state_pub = peer.create_publisher(SystemState, topics.STATE, qos.CONTROL)
    goal_pub = peer.create_publisher(PointStamped, topics.GOAL, qos.GOAL)
    client = peer.create_client(SetGoal, topics.SET_GOAL)
    spin_until(ex, lambda: state_pub.get_subscription_count() > 0
               and node.count_subscribers(topics.REFERENCE) > 0
               and node.count_subscribers(topics.POSITION_REFERENCE) > 0
               and client.service_is_ready(), "discovery of guidance <-> peer")

    msg = SystemState()
    msg.step = 41
    msg.header.stamp.sec, msg.header.stamp.nanosec = 12, 345
    msg.position_ned_m = [0.0, 0.0, -2.9]      # airborne near take-off altitude
    state_pub.publish(msg)
    spin_until(ex, lambda: refs and prefs, "the reference of step 41")
    r, p = refs[-1], prefs[-1]
    assert r.step == 41 and (r.header.stamp.sec, r.header.stamp.nanosec) == (12, 345)
    assert p.step == 41 and p.header.stamp.nanosec == 345
    assert r.z_ned_m == pytest.approx(-2.9, abs=0.01)     # vertical reference from the state
    msg.step = 42
    state_pub.publish(msg)
    spin_until(ex, lambda: prefs[-1].step == 42, "the reference of step 42")
    assert node.guidance.phase == "goto"
    assert list(prefs[-1].setpoint_ned_m) == [50.0, 50.0, -3.0]

    def call(x, y, z, yaw=0.0):
        req = SetGoal.Request(position_ned_m=[x, y, z], yaw_rad=yaw)
        fut = client.call_async(req)
        spin_until(ex, fut.done, "the set_goal response")
        return fut.result()

    res = call(math.nan, 0.0, -3.0)
    assert not res.accepted and "not finite" in res.reason
    res = call(500.0, 0.0, -3.0)
    assert not res.accepted and "max_radius_m" in res.reason
    res = call(10.0, -5.0, -4.0, 0.5)
    assert res.accepted and res.reason == ""
    assert (node.guidance.phase, node.guidance.mission.cmd.x_sp_m) == ("goal", 10.0)
    # a flood: the next goal within GOAL_MIN_INTERVAL_S of state time is refused, not flown
    res = call(30.0, 0.0, -3.0)
    assert not res.accepted and res.reason.startswith("rate limited")
    assert node.guidance.mission.cmd.x_sp_m == 10.0
    msg.step, msg.header.stamp.sec = 43, 13           # 1 s later: goals welcome again
    state_pub.publish(msg)
    spin_until(ex, lambda: prefs[-1].step == 43, "the reference of step 43")

    # topic: ENU map (x east, y north, z up) -> NED
    g = PointStamped()
    g.header.frame_id = "map"
    g.point.x, g.point.y, g.point.z = 7.0, 20.0, 6.0
    goal_pub.publish(g)
    spin_until(ex, lambda: node.guidance.mission.cmd.x_sp_m == 20.0, "the goal topic")
    c = node.guidance.mission.cmd
    assert (c.x_sp_m, c.y_sp_m, c.z_sp_m, c.psi_sp_rad) == (20.0, 7.0, -6.0, 0.5)
    g.header.frame_id = "base_link"
    g.point.x = 1.0
    goal_pub.publish(g)
    spin_until(ex, lambda: node.desk.goals_refused == 3, "the refusal of a goal not in map")
    assert "frame_id" in node.desk.last_refusal and c.y_sp_m == 7.0


def test_parameters_validated_at_runtime(graph):
    node, _, _ = graph
    res = node.set_parameters([Parameter("pd.kp_rad_m", value=-0.2)])[0]
    assert not res.successful and "pd.kp_rad_m" in res.reason
    res = node.set_parameters([Parameter("h_ref.max_speed_m_s", value=6.0)])[0]
    assert res.successful and node.guidance.h_ref.params.max_speed_m_s == 6.0
    # the circle speed may not exceed the reference speed limit: a cross-check
    res = node.set_parameters([Parameter("h_ref.max_speed_m_s", value=4.0)])[0]
    assert not res.successful and "circle.speed_m_s" in res.reason
    assert node.guidance.h_ref.params.max_speed_m_s == 6.0    # refused: unchanged
    res = node.set_parameters([Parameter("mission", value="circle")])[0]
    assert not res.successful      # read-only: the mission cannot change in flight


def test_invalid_startup_parameter_names_it(ros_context):
    from coquad_guidance.checks import GuidanceConfigError
    with pytest.raises(GuidanceConfigError, match="setpoint_xy_ned_m"):
        GuidanceNode(context=ros_context, parameter_overrides=[
            Parameter("setpoint_xy_ned_m", value=[400.0, 0.0])])
