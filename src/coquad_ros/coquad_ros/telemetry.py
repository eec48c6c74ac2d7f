"""The sim's telemetry messages: wind and markers (REP-103 ENU/FLU, for standard tools), filled
in place so that a node reuses one message per topic (the markers and the odometry: their CDR
bytes, ``marker_wire.py``, ``odometry_wire.py``); the frame conversions are ``frames.py``.
The sim node and the in-process runner's record both use them."""

from __future__ import annotations

from geometry_msgs.msg import Vector3Stamped

from coquad_model.model import VehicleModel
from coquad_ros import topics

#: [m/N] length of a rotor's thrust arrow per newton of its thrust
THRUST_ARROW_M_PER_N = 0.1
#: the trail's points: the CG's positions at the newest markers (10 s at the default 10 Hz)
TRAIL_POINTS = 100
_SHAPES = ("cube", "cylinder", "line_list", "line_strip")
#: guidance publishes ``coquad/reference_markers`` at the states of the steps that are a
#: multiple of this (10 Hz at the default 250 Hz, as the sim's markers by default)
REFERENCE_MARKER_EVERY_STEPS = 25


def new_wind() -> Vector3Stamped:
    """``coquad/wind``: world ENU."""
    w = Vector3Stamped()
    w.header.frame_id = topics.WORLD_FRAME_ENU
    return w


def fill_wind(w, wind_ned_m_s, sec: int, nsec: int):
    """Write the wind (velocity of the air mass, world NED [m/s]) into the
    ``geometry_msgs/Vector3Stamped`` ``w`` (``new_wind``) in ENU."""
    w.header.stamp.sec, w.header.stamp.nanosec = sec, nsec
    n, e, d = wind_ned_m_s
    w.vector.x, w.vector.y, w.vector.z = float(e), float(n), float(-d)
    return w


def marker_specs(model: VehicleModel) -> list[tuple[str, int, str, tuple, tuple]]:
    """``(namespace, id, shape, scale_m (x, y, z), rgb)`` of every marker: the payload beam
    (``"cube"``), one rotor disc per agent (``"cylinder"``), the rotors' thrust arrows (one
    ``"line_list"``: a segment per rotor, from the rotor along its thrust; one marker, not an
    arrow marker per rotor, as each marker costs the sim's publication a message to convert)
    and the CG's trail (``"line_strip"``); scale x of a line: its width."""
    payload = model.vehicle.payload
    d = 2.0 * model.vehicle.quad.arm_length_m
    specs = [("payload", 0, "cube", (payload.length_m, payload.width_m, payload.height_m),
              (0.8, 0.6, 0.2))]
    specs += [("agents", j + 1, "cylinder", (d, d, 0.04), (0.2, 0.4, 0.9))
              for j in range(model.n_agents)]
    specs += [("thrust", 0, "line_list", (0.03, 0.0, 0.0), (0.9, 0.2, 0.1)),
              ("trail", 0, "line_strip", (0.02, 0.0, 0.0), (0.1, 0.8, 0.3))]
    return specs
