"""The sim's telemetry messages: odometry, wind and markers (REP-103 ENU/FLU, for standard
tools), filled in place so that a node reuses one message per topic; the frame conversions are
``frames.py``. The sim node and the in-process runner's record both use them."""

from __future__ import annotations

from geometry_msgs.msg import Vector3Stamped
from nav_msgs.msg import Odometry

from coquad_model import layout as ly
from coquad_model.model import VehicleModel
from coquad_model.rotations import quat_from_euler
from coquad_model.sensor_kinds.odometry import fill_motion
from coquad_ros import topics
from coquad_ros.frames import marker_poses


def new_odometry() -> Odometry:
    """``coquad/odom``: pose in the world ENU frame, twist in the payload's FLU body frame."""
    o = Odometry()
    o.header.frame_id, o.child_frame_id = topics.WORLD_FRAME_ENU, topics.BODY_FRAME_FLU
    return o


def new_wind() -> Vector3Stamped:
    """``coquad/wind``: world ENU."""
    w = Vector3Stamped()
    w.header.frame_id = topics.WORLD_FRAME_ENU
    return w


def fill_odometry(o, x, q, sec: int, nsec: int):
    """Write the (15,) state ``x`` with attitude quaternion ``q`` (FRD -> NED) into the
    ``nav_msgs/Odometry`` ``o`` as the odometry sensor kind writes an agent's
    (``coquad_model.sensor_kinds.odometry.fill_motion``: ENU position, FLU twist)."""
    o.header.stamp.sec, o.header.stamp.nanosec = sec, nsec
    return fill_motion(o, x[ly.POSITION], q, x[ly.VELOCITY].tolist(), x[ly.BODY_RATE].tolist())


def fill_wind(w, wind_ned_m_s, sec: int, nsec: int):
    """Write the wind (velocity of the air mass, world NED [m/s]) into the
    ``geometry_msgs/Vector3Stamped`` ``w`` (``new_wind``) in ENU."""
    w.header.stamp.sec, w.header.stamp.nanosec = sec, nsec
    n, e, d = wind_ned_m_s
    w.vector.x, w.vector.y, w.vector.z = float(e), float(n), float(-d)
    return w


def marker_specs(model: VehicleModel) -> list[tuple[str, int, str, tuple, tuple]]:
    """``(namespace, id, shape, scale_m (x, y, z), rgb)`` of every marker: the payload beam
    (``"cube"``) and one rotor disc per agent (``"cylinder"``)."""
    payload = model.vehicle.payload
    d = 2.0 * model.vehicle.quad.arm_length_m
    specs = [("payload", 0, "cube", (payload.length_m, payload.width_m, payload.height_m),
              (0.8, 0.6, 0.2))]
    specs += [("agents", j + 1, "cylinder", (d, d, 0.04), (0.2, 0.4, 0.9))
              for j in range(model.n_agents)]
    return specs


def new_markers(model: VehicleModel):
    """The ``MarkerArray`` of ``marker_specs``, in the world ENU frame, ready for
    ``fill_markers``."""
    from visualization_msgs.msg import Marker, MarkerArray
    shapes = {"cube": Marker.CUBE, "cylinder": Marker.CYLINDER}
    markers = MarkerArray()
    for ns, mid, shape, scale, rgb in marker_specs(model):
        m = Marker()
        m.header.frame_id = topics.WORLD_FRAME_ENU
        m.ns, m.id, m.type, m.action = ns, mid, shapes[shape], Marker.ADD
        m.scale.x, m.scale.y, m.scale.z = scale
        m.color.r, m.color.g, m.color.b, m.color.a = (*rgb, 1.0)
        markers.markers.append(m)
    return markers


def fill_markers(markers, model: VehicleModel, x, sec: int, nsec: int):
    """Pose every marker of the ``MarkerArray`` (made from ``marker_specs``) from the (15,)
    state ``x``."""
    q = quat_from_euler(x[ly.EULER])
    for m, (pos, quat) in zip(markers.markers, marker_poses(model, x[ly.POSITION], q)):
        m.header.stamp.sec, m.header.stamp.nanosec = sec, nsec
        m.pose.position.x, m.pose.position.y, m.pose.position.z = map(float, pos)
        o = m.pose.orientation
        o.w, o.x, o.y, o.z = map(float, quat)
    return markers
