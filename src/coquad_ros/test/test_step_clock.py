"""coquad_ros.step_clock: the node's clock follows its input's stamps, with no /clock reader."""

from __future__ import annotations

import time

from builtin_interfaces.msg import Time as TimeMsg
from rclpy.node import Node
from rclpy.parameter import Parameter

from coquad_ros.step_clock import StepClock


def clock_readers(node: Node) -> int:
    return sum(1 for s in node.subscriptions if s.topic_name == "/clock")


def make_node(ctx, use_sim_time: bool) -> Node:
    return Node("step_clock_test", context=ctx, parameter_overrides=[
        Parameter("use_sim_time", Parameter.Type.BOOL, use_sim_time)])


def test_sim_time_follows_the_stamps_without_a_clock_reader(ros_context):
    node = make_node(ros_context, True)
    try:
        assert clock_readers(node) == 1          # rclpy's time source, before
        clock = StepClock(node)
        assert clock_readers(node) == 0
        for sec, nsec in ((0, 0), (3, 4_000_000), (3, 8_000_000)):
            clock.tick(TimeMsg(sec=sec, nanosec=nsec))
            assert node.get_clock().now().nanoseconds == sec * 1_000_000_000 + nsec
        # back on sim time at run time: still the stamps, still no reader
        node.set_parameters([Parameter("use_sim_time", Parameter.Type.BOOL, False)])
        node.set_parameters([Parameter("use_sim_time", Parameter.Type.BOOL, True)])
        clock.tick(TimeMsg(sec=7, nanosec=0))
        assert node.get_clock().now().nanoseconds == 7_000_000_000
        assert clock_readers(node) == 0
    finally:
        node.destroy_node()


def test_wall_clock_stays_the_wall_clock(ros_context):
    node = make_node(ros_context, False)
    try:
        clock = StepClock(node)
        clock.tick(TimeMsg(sec=3, nanosec=0))
        assert abs(node.get_clock().now().nanoseconds * 1e-9 - time.time()) < 5.0
        assert clock_readers(node) == 0
    finally:
        node.destroy_node()
