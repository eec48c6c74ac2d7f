"""The CDR bytes of the sim's ``coquad/odom`` (``nav_msgs/Odometry``), written without rclpy's
message object: filling and converting the object cost the sim 0.1 ms a publication (25 to
30 us of it the fill's float conversions), every ``odometry_decimation`` steps, on its step.

With its two frame ids fixed the message has a fixed size: the header's stamp and frame id,
the child frame id, then 85 doubles, each aligned to 8 (``coquad_ros.wire`` explains the
layout and its sources): the pose (position, orientation x y z w), its 36 covariances, the
twist (linear, angular), its 36 covariances. The values are ``fill_motion``'s (REP-103: pose
in the world ENU frame, twist in the body's FLU frame); the covariances are zero, as the
object's defaults. test_odometry_wire.py checks the bytes against ``rclpy.serialization``.

Pure: no rclpy, no message classes.
"""

from __future__ import annotations

import struct

from coquad_model import layout as ly
from coquad_model.rotations import enu_flu_quaternion
from coquad_model.sensor_kinds.odometry import odometry_twist
from coquad_ros import topics
from coquad_ros.wire import CDR_LE, cdr_pad

_COVARIANCE = (0.0,) * 36


class OdometryWriter:
    """``coquad/odom`` framed ``frame_id`` (the pose's) and ``child_frame_id`` (the twist's)."""

    def __init__(self, frame_id: str = topics.WORLD_FRAME_ENU,
                 child_frame_id: str = topics.BODY_FRAME_FLU) -> None:
        for name in (frame_id, child_frame_id):
            if "\x00" in name:
                raise ValueError(f"frame id {name!r}: a CDR string holds no NUL")
        frame, child = frame_id.encode() + b"\x00", child_frame_id.encode() + b"\x00"
        pos = 16 + len(frame)
        pad_child = cdr_pad(pos, 4)
        pos += pad_child + 4 + len(child)
        pad_pose = cdr_pad(pos, 8)
        self._struct = struct.Struct(f"<4siII{len(frame)}s{pad_child}xI{len(child)}s"
                                     f"{pad_pose}x7d36d6d36d")
        self._head = (len(frame), frame, len(child), child)
        at_child, at_pose = 16 + len(frame), pos
        #: byte offsets of the padding bytes (their value is not specified by CDR)
        self.padding = tuple(range(at_child, at_child + pad_child)) + tuple(
            range(at_pose, at_pose + pad_pose))

    def pack(self, x, q, sec: int, nsec: int) -> bytes:
        """The odometry of the (15,) state ``x`` with attitude quaternion ``q`` (FRD -> NED)
        at stamp ``sec``, ``nsec``: ``fill_motion``'s values."""
        n, e, d = (float(v) for v in x[ly.POSITION])
        w, qx, qy, qz = enu_flu_quaternion(q)
        lin, ang = odometry_twist(q, x[ly.VELOCITY].tolist(), x[ly.BODY_RATE].tolist())
        return self._struct.pack(CDR_LE, sec, nsec, *self._head, e, n, -d, qx, qy, qz, w,
                                 *_COVARIANCE, *lin, *ang, *_COVARIANCE)
