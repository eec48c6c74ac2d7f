"""The recorder reads two fields from serialized bytes: a stamp (a Clock's time, a header's)
and a state's step."""

from nav_msgs.msg import Odometry
import pytest
from rclpy.serialization import serialize_message
from rosgraph_msgs.msg import Clock

from coquad_interfaces.msg import SystemState
from coquad_ros.wire import header_step, stamp_ns


@pytest.mark.parametrize("frame", ["", "n", "ned", "ned_frame", "x" * 13])
@pytest.mark.parametrize("step", [0, 1, 255, 2**40 + 7])
def test_header_step_whatever_the_frame_id_length(frame, step):
    m = SystemState(step=step)
    m.header.frame_id = frame
    m.header.stamp.sec, m.header.stamp.nanosec = 12, 345
    assert header_step(serialize_message(m)) == step


def test_stamp_of_a_clock_and_of_a_header():
    c = Clock()
    c.clock.sec, c.clock.nanosec = 7, 250_000_000
    assert stamp_ns(serialize_message(c)) == 7_250_000_000
    o = Odometry()
    o.header.frame_id, o.child_frame_id = "map", "base_link"
    o.header.stamp.sec, o.header.stamp.nanosec = 3, 4_000_000
    o.pose.pose.position.x = 1.5
    assert stamp_ns(serialize_message(o)) == 3_004_000_000
