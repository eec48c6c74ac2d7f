"""coquad_ros.odometry_wire writes the odometry rclpy writes from the odometry sensor kind's
``fill_motion``."""

import numpy as np
from rclpy.serialization import deserialize_message, serialize_message

from coquad_model import layout as ly
from coquad_model.rotations import quat_from_euler
from coquad_model.sensor_kinds.odometry import fill_motion
from coquad_ros import topics
from coquad_ros.odometry_wire import OdometryWriter


def _object(x, q, sec: int, nsec: int, frame=topics.WORLD_FRAME_ENU,
            child=topics.BODY_FRAME_FLU):
    """The odometry as an rclpy message: ``fill_motion``, the odometry sensor kind's."""
    from nav_msgs.msg import Odometry
    o = Odometry()
    o.header.frame_id, o.child_frame_id = frame, child
    o.header.stamp.sec, o.header.stamp.nanosec = sec, nsec
    return fill_motion(o, x[ly.POSITION], q, x[ly.VELOCITY].tolist(), x[ly.BODY_RATE].tolist())


def _without(data: bytes, offsets) -> bytes:
    return bytes(b for i, b in enumerate(data) if i not in set(offsets))


def test_writes_rclpys_bytes_for_random_states():
    from nav_msgs.msg import Odometry
    writer = OdometryWriter()
    rng = np.random.default_rng(7)
    assert writer.padding                 # the frame ids leave the pose unaligned
    for _ in range(300):
        x = rng.normal(size=ly.STATE_SIZE) * rng.choice([1e-3, 1.0, 1e3])
        q = quat_from_euler(x[ly.EULER])
        sec, nsec = int(rng.integers(-2**31, 2**31)), int(rng.integers(0, 2**32))
        mine = writer.pack(x, q, sec, nsec)
        o = _object(x, q, sec, nsec)
        theirs = serialize_message(o)
        assert len(mine) == len(theirs)
        assert _without(mine, writer.padding) == _without(theirs, writer.padding)
        back = deserialize_message(mine, Odometry)
        assert (back.header.frame_id, back.child_frame_id) == (o.header.frame_id,
                                                               o.child_frame_id)
        assert back.pose == o.pose and back.twist == o.twist and back.header == o.header


def test_other_frame_ids_move_the_padding():
    from nav_msgs.msg import Odometry
    x, q = np.arange(float(ly.STATE_SIZE)), quat_from_euler([0.1, -0.2, 0.3])
    for frame, child in (("", ""), ("odom", "base_link"), ("world_enu_frame", "b")):
        w = OdometryWriter(frame, child)
        back = deserialize_message(w.pack(x, q, 1, 2), Odometry)
        assert (back.header.frame_id, back.child_frame_id) == (frame, child)
        assert back.pose == _object(x, q, 1, 2).pose and back.twist == _object(x, q, 1, 2).twist


def test_refuses_a_frame_id_cdr_cannot_hold():
    import pytest
    for frame, child in (("ma\x00p", "base_link"), ("map", "\x00")):
        with pytest.raises(ValueError, match="NUL"):
            OdometryWriter(frame, child)
