"""The CDR bytes of the sim's ``coquad/markers`` (``visualization_msgs/MarkerArray``), written
without rclpy's message objects: converting a MarkerArray of a hundred ``Point`` objects costs
the sim 0.6 ms a publication, on its step (``coquad_ros.wire`` explains the layout and its
sources; ``telemetry.marker_specs`` says what the markers are).

Every marker but the trail has a fixed size, and the trail is the last marker, its points
the only part of variable length (each 24 bytes: what follows them keeps its alignment): the
message is a template, built once, whose stamps, poses and thrust segments are packed in
place, then the trail's points and the template's tail.
src/coquad_ros/test/test_telemetry_markers.py checks it against ``rclpy.serialization``.

No rclpy, and no message objects are built or used: the marker specs (``telemetry``) are plain
tuples. Importing it imports ``geometry_msgs`` though, through ``telemetry`` (its wind message).
"""

from __future__ import annotations

import struct

import numpy as np

from coquad_model import layout as ly
from coquad_model.model import VehicleModel
from coquad_model.rotations import quat_from_euler
from coquad_ros import topics
from coquad_ros.frames import marker_poses, rotor_arrows, rotor_positions_m
from coquad_ros.telemetry import THRUST_ARROW_M_PER_N, TRAIL_POINTS, marker_specs
from coquad_ros.wire import CDR_LE, cdr_pad

#: visualization_msgs/Marker constants (type, action)
MARKER_TYPES = {"cube": 1, "sphere": 2, "cylinder": 3, "line_list": 5, "line_strip": 4}
ADD = 0

_TIME, _U32, _POSE = struct.Struct("<iI"), struct.Struct("<I"), struct.Struct("<7d")


class _Cdr:
    """A little-endian plain-CDR buffer (alignment counted after the encapsulation header)."""

    def __init__(self, data: bytes = CDR_LE, base: int = 0) -> None:
        self.buf, self.base = bytearray(data), base

    def align(self, size: int) -> None:
        self.buf += bytes(cdr_pad(self.base + len(self.buf), size))

    def pack(self, fmt: struct.Struct | str, *values, align: int) -> int:
        """Append ``values``; their offset in the buffer."""
        self.align(align)
        at = len(self.buf)
        self.buf += struct.pack(fmt, *values) if isinstance(fmt, str) else fmt.pack(*values)
        return at

    def string(self, text: str) -> None:
        raw = text.encode() + b"\x00"
        self.pack("<I", len(raw), align=4)
        self.buf += raw

    def empty_sequence(self) -> None:
        self.pack("<I", 0, align=4)


def _tail(b: _Cdr) -> None:
    """What follows a marker's points when it has no colors, texture, uv, text or mesh."""
    b.empty_sequence()                  # colors
    b.string("")                        # texture_resource
    b.pack(_TIME, 0, 0, align=4)        # texture: header stamp, frame id, format, data
    b.string("")
    b.string("")
    b.empty_sequence()
    b.empty_sequence()                  # uv_coordinates
    b.string("")                        # text
    b.string("")                        # mesh_resource
    b.string("")                        # mesh_file: filename, data
    b.empty_sequence()
    b.buf += b"\x00"                    # mesh_use_embedded_materials


class MarkerWriter:
    """The sim's markers of ``model`` as CDR bytes: the content of ``telemetry.marker_specs``
    posed from the state, the thrust segments, and the CG's trail (its newest
    ``TRAIL_POINTS`` positions, one more at each ``pack``)."""

    def __init__(self, model: VehicleModel) -> None:
        self.model = model
        self._rotors_m = rotor_positions_m(model)
        self._trail = _Trail()
        specs = marker_specs(model)
        b = _Cdr()
        b.pack(_U32, len(specs), align=4)
        self._stamps, self._poses = [], []
        self._segments = None
        n_segments = 8 * model.n_agents
        for i, (ns, mid, shape, scale, rgb) in enumerate(specs):
            last = i == len(specs) - 1
            stamp, pose = _marker_head(b, ns, shape, scale, rgb, mid)
            self._stamps.append(stamp)
            self._poses.append(pose)
            if last:
                break                       # the trail: its points and tail at each pack
            if shape == "line_list":
                b.pack(_U32, n_segments, align=4)
                self._segments = b.pack(f"<{3 * n_segments}d", *[0.0] * (3 * n_segments),
                                        align=8)
            else:
                b.empty_sequence()
            _tail(b)
        self._head = bytes(b.buf)
        self._points_at = len(b.buf) + cdr_pad(len(b.buf), 4)   # the trail's point count
        after = _Cdr(b"", base=self._points_at + 4 + cdr_pad(self._points_at + 4, 8))
        _tail(after)
        self._after = bytes(after.buf)
        self._segment_struct = struct.Struct(f"<{3 * n_segments}d")
        self._segment_values = [0.0] * (3 * n_segments)

    def pack(self, x, sec: int, nsec: int, rotor_thrusts_n=None) -> bytes:
        """The markers for the (15,) state ``x`` at stamp ``sec``, ``nsec``: the beam and the
        agents posed, the thrust segments from ``rotor_thrusts_n`` ((N, 4) [N]; as they were
        when None), the CG's position (ENU) added to the trail."""
        q = quat_from_euler(x[ly.EULER])
        buf = bytearray(self._head)
        for at in self._stamps:
            _TIME.pack_into(buf, at, sec, nsec)
        for at, (pos, quat) in zip(self._poses, marker_poses(self.model, x[ly.POSITION], q)):
            w, qx, qy, qz = (float(v) for v in quat)
            _POSE.pack_into(buf, at, *(float(v) for v in pos), qx, qy, qz, w)
        if rotor_thrusts_n is not None:
            self._segment_values = rotor_arrows(self._rotors_m, x[ly.POSITION], q,
                                                rotor_thrusts_n, THRUST_ARROW_M_PER_N
                                                ).ravel().tolist()
        self._segment_struct.pack_into(buf, self._segments, *self._segment_values)
        buf += bytes(self._points_at - len(buf))
        self._trail.append_to(buf, x[ly.POSITION])
        buf += self._after
        return bytes(buf)


class _Trail:
    """The newest ``TRAIL_POINTS`` positions, ENU, in a window of a buffer twice as long (slid
    back to its start once it reaches the end)."""

    def __init__(self) -> None:
        self._points = np.zeros((2 * TRAIL_POINTS, 3), dtype="<f8")
        self._start = self._len = 0

    def append_to(self, buf: bytearray, position_ned_m) -> None:
        """Add a position (NED) to the trail, then write the trail's points to ``buf`` as a
        CDR sequence of ``geometry_msgs/Point``: its count, the padding to 8, the points."""
        s, n = self._start, self._len
        if s + n == len(self._points):
            self._points[:n] = self._points[s:]
            s = 0
        north, east, down = position_ned_m
        self._points[s + n] = (east, north, -down)
        if n == TRAIL_POINTS:
            s += 1
        else:
            n += 1
        self._start, self._len = s, n
        buf += _U32.pack(n)
        buf += bytes(cdr_pad(len(buf), 8))
        buf += self._points[s:s + n].tobytes()


def _marker_head(b: _Cdr, ns: str, shape: str, scale, rgb, mid: int = 0) -> tuple[int, int]:
    """A marker up to its points (added, in the world ENU frame): the offsets of its stamp
    and its pose."""
    stamp = b.pack(_TIME, 0, 0, align=4)
    b.string(topics.WORLD_FRAME_ENU)
    b.string(ns)
    b.pack("<3i", mid, MARKER_TYPES[shape], ADD, align=4)
    pose = b.pack(_POSE, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, align=8)
    b.pack("<3d", *scale, align=8)
    b.pack("<4f", *rgb, 1.0, align=4)
    b.pack(_TIME, 0, 0, align=4)        # lifetime
    b.buf += b"\x00"                    # frame_locked
    return stamp, pose


class ReferenceMarkerWriter:
    """Guidance's ``coquad/reference_markers`` as CDR bytes: the reference path (a line strip
    of the position reference at the newest ``TRAIL_POINTS`` publications) and the mission's
    set-point (a sphere), in the world ENU frame. The path's points are the only part of
    variable length, each 24 bytes: what follows them (the path's tail, the set-point's
    marker) is a template with its stamp and position packed in place."""

    def __init__(self) -> None:
        self._trail = _Trail()
        b = _Cdr()
        b.pack(_U32, 2, align=4)
        self._stamp, _pose = _marker_head(b, "reference", "line_strip", (0.02, 0.0, 0.0),
                                          (1.0, 1.0, 1.0))
        self._head = bytes(b.buf)
        self._points_at = len(b.buf) + cdr_pad(len(b.buf), 4)
        after = _Cdr(b"", base=self._points_at + 4 + cdr_pad(self._points_at + 4, 8))
        _tail(after)
        self._sp_stamp, self._sp_pose = _marker_head(after, "setpoint", "sphere",
                                                     (0.15, 0.15, 0.15), (1.0, 0.9, 0.0))
        after.empty_sequence()
        _tail(after)
        self._after = bytes(after.buf)

    def pack(self, position_ned_m, setpoint_ned_m, sec: int, nsec: int) -> bytes:
        """The markers at stamp ``sec``, ``nsec``: the position reference (NED [m]) added to
        the path, the set-point (NED [m]) placed."""
        buf = bytearray(self._head)
        _TIME.pack_into(buf, self._stamp, sec, nsec)
        buf += bytes(self._points_at - len(buf))
        self._trail.append_to(buf, [float(v) for v in position_ned_m])
        at = len(buf)
        buf += self._after
        north, east, down = (float(v) for v in setpoint_ned_m)
        _TIME.pack_into(buf, at + self._sp_stamp, sec, nsec)
        _POSE.pack_into(buf, at + self._sp_pose, east, north, -down, 0.0, 0.0, 0.0, 1.0)
        return bytes(buf)
