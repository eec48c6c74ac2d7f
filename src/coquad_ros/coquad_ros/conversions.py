"""The graph's per-step messages, written once for the nodes and the in-process runner alike:
each one's header frame (``new_*``: one reused message per topic) and its layout (message <->
flat float list, in the layouts of ``coquad_model.layout``; the agent report's fields are
``agent_status.py``'s, re-exported here). Hot path: plain lists out
(``tolist`` on the message arrays), any sequence of floats in; header stamp and step are the
caller's.

The per-step messages (state, references, system command, tracking error, agent commands)
also have their CDR
form (``coquad_ros.wire``, compiled from the message types): ``*_writer`` gives one topic's
writer of published bytes, ``read_*`` reads the bytes of a raw subscription. Both forms
carry the same message on the wire."""

from __future__ import annotations

from typing import NamedTuple

from coquad_interfaces.msg import (
    AgentCommand,
    AgentStatus,
    AttitudeReference,
    PositionReference,
    SystemCommand,
    SystemState,
    TrackingError,
)
from coquad_model import layout as ly
from coquad_ros import topics
from coquad_ros.agent_status import fill_agent_status as fill_agent_status
from coquad_ros.agent_status import read_agent_status as read_agent_status
from coquad_ros.wire import HeaderedLayout, HeaderedWriter

STATE_WIRE = HeaderedLayout(SystemState.get_fields_and_field_types())
SYSTEM_COMMAND_WIRE = HeaderedLayout(SystemCommand.get_fields_and_field_types())
AGENT_COMMAND_WIRE = HeaderedLayout(AgentCommand.get_fields_and_field_types())
REFERENCE_WIRE = HeaderedLayout(AttitudeReference.get_fields_and_field_types())
TRACKING_ERROR_WIRE = HeaderedLayout(TrackingError.get_fields_and_field_types())
POSITION_REFERENCE_WIRE = HeaderedLayout(PositionReference.get_fields_and_field_types())


class Stepped(NamedTuple):
    """A per-step message read from its bytes: header stamp, step, the fields after it
    (flat floats, ``read_*``'s layout)."""

    sec: int
    nanosec: int
    step: int
    values: list

    @property
    def stamp_ns(self) -> int:
        return self.sec * 1_000_000_000 + self.nanosec


def _framed(msg, frame_id: str):
    msg.header.frame_id = frame_id
    return msg


def new_state() -> SystemState:
    """``coquad/state`` (and ``coquad/ground_truth``): world NED."""
    return _framed(SystemState(), topics.WORLD_FRAME_NED)


def new_reference() -> AttitudeReference:
    """``coquad/reference``: world NED (the attitude reference's altitude)."""
    return _framed(AttitudeReference(), topics.WORLD_FRAME_NED)


def new_position_reference() -> PositionReference:
    """``coquad/position_reference``: world NED."""
    return _framed(PositionReference(), topics.WORLD_FRAME_NED)


def new_system_command() -> SystemCommand:
    """``coquad/system_command``: the payload's FRD body frame."""
    return _framed(SystemCommand(), topics.BODY_FRAME_FRD)


def new_tracking_error() -> TrackingError:
    """``coquad/tracking_error`` (errors of Euler angles and altitude: no spatial frame)."""
    return TrackingError()


def new_agent_command(j: int) -> AgentCommand:
    """``agent_j/cmd`` (``j`` 1-based): agent j's FRD body frame."""
    return _framed(AgentCommand(), topics.agent_frame(j))


def new_agent_status(j: int) -> AgentStatus:
    """``agent_j/status`` (``j`` 1-based): framed ``agent_j``, the frame that names the agent."""
    return _framed(AgentStatus(), topics.agent_frame(j))


def fill_system_command(msg: SystemCommand, u) -> SystemCommand:
    """Write the (4,) system command U [U_F N, U_Mx U_My U_Mz N m] (eq. 18) into ``msg``."""
    msg.thrust_n = u[0]
    msg.moment_frd_nm = u[1:4]
    return msg


def fill_tracking_error(msg: TrackingError, e, degraded: bool) -> TrackingError:
    """Write the (8,) tracking error (Euler, Euler rate, z, z rate) into ``msg``."""
    msg.euler_error_rad, msg.euler_rate_error_rad_s = e[0:3], e[3:6]
    msg.z_error_m, msg.z_rate_error_m_s = e[6], e[7]
    msg.degraded = bool(degraded)
    return msg


def fill_agent_command(msg: AgentCommand, u, saturated: bool) -> AgentCommand:
    """Write one agent's (4,) command [T N, Mx My Mz N m] (eq. 21) into ``msg``."""
    msg.thrust_n, msg.moment_x_nm, msg.moment_y_nm, msg.moment_z_nm = u
    msg.saturated = bool(saturated)
    return msg


def state_to_list(msg: SystemState) -> list[float]:
    """SystemState -> the (15,) state as 15 floats."""
    return (msg.position_ned_m.tolist() + msg.velocity_ned_m_s.tolist() + msg.euler_rad.tolist()
            + msg.euler_rate_rad_s.tolist() + msg.body_rate_frd_rad_s.tolist())


def fill_state(msg: SystemState, x) -> SystemState:
    """Write a (15,) state into ``msg`` (header and step are the caller's)."""
    msg.position_ned_m = x[ly.POSITION]
    msg.velocity_ned_m_s = x[ly.VELOCITY]
    msg.euler_rad = x[ly.EULER]
    msg.euler_rate_rad_s = x[ly.EULER_RATE]
    msg.body_rate_frd_rad_s = x[ly.BODY_RATE]
    return msg


def reference_to_list(msg: AttitudeReference) -> list[float]:
    """AttitudeReference -> the (12,) attitude reference as 12 floats."""
    return (msg.euler_rad.tolist() + msg.euler_rate_rad_s.tolist()
            + msg.euler_accel_rad_s2.tolist()
            + [msg.z_ned_m, msg.z_rate_ned_m_s, msg.z_accel_ned_m_s2])


def fill_reference(msg: AttitudeReference, r) -> AttitudeReference:
    """Write a (12,) attitude reference into ``msg`` (header and step are the caller's)."""
    msg.euler_rad = r[ly.REF_EULER]
    msg.euler_rate_rad_s = r[ly.REF_EULER_RATE]
    msg.euler_accel_rad_s2 = r[ly.REF_EULER_ACCEL]
    msg.z_ned_m = float(r[ly.REF_Z])
    msg.z_rate_ned_m_s = float(r[ly.REF_Z_RATE])
    msg.z_accel_ned_m_s2 = float(r[ly.REF_Z_ACCEL])
    return msg


def fill_position_reference(msg: PositionReference, p) -> PositionReference:
    """Write a (13,) position reference into ``msg`` (header and step are the caller's)."""
    msg.position_ned_m = p[ly.POSREF_POSITION]
    msg.velocity_ned_m_s = p[ly.POSREF_VELOCITY]
    msg.accel_ned_m_s2 = p[ly.POSREF_ACCEL]
    msg.setpoint_ned_m = p[ly.POSREF_SETPOINT]
    msg.yaw_rad = float(p[ly.POSREF_YAW])
    return msg


# -- the CDR form (coquad_ros.wire) of the chain's messages ------------------------------------

def state_writer() -> HeaderedWriter:
    """``coquad/state``'s bytes (``new_state``'s frame): ``writer.pack(sec, nanosec, step,
    *x)`` with the (15,) state ``x`` as floats."""
    return STATE_WIRE.writer(topics.WORLD_FRAME_NED)


def system_command_writer() -> HeaderedWriter:
    """``coquad/system_command``'s bytes (``new_system_command``'s frame):
    ``writer.pack(sec, nanosec, step, *u)`` with the (4,) system command ``u``."""
    return SYSTEM_COMMAND_WIRE.writer(topics.BODY_FRAME_FRD)


def agent_command_writer(j: int) -> HeaderedWriter:
    """``agent_j/cmd``'s bytes (``new_agent_command``'s frame): ``writer.pack(sec, nanosec,
    step, *u, saturated)`` with agent ``j``'s (4,) command ``u``."""
    return AGENT_COMMAND_WIRE.writer(topics.agent_frame(j))


def read_state(data: bytes) -> Stepped:
    """SystemState bytes -> stamp, step and the (15,) state as 15 floats."""
    sec, nsec, step, *x = STATE_WIRE.read(data)
    return Stepped(sec, nsec, step, x)


def read_system_command(data: bytes) -> Stepped:
    """SystemCommand bytes -> stamp, step and the (4,) command [U_F, U_Mx, U_My, U_Mz]."""
    sec, nsec, step, *u = SYSTEM_COMMAND_WIRE.read(data)
    return Stepped(sec, nsec, step, u)


def read_agent_command(data: bytes) -> Stepped:
    """AgentCommand bytes -> stamp, step and [T, Mx, My, Mz, saturated]."""
    sec, nsec, step, *u = AGENT_COMMAND_WIRE.read(data)
    return Stepped(sec, nsec, step, u)


def tracking_error_writer() -> HeaderedWriter:
    """``coquad/tracking_error``'s bytes (no frame, as ``new_tracking_error``):
    ``writer.pack(sec, nanosec, step, *e, degraded)`` with the (8,) error ``e``."""
    return TRACKING_ERROR_WIRE.writer("")


def read_reference(data: bytes) -> Stepped:
    """AttitudeReference bytes -> stamp, step and the (12,) attitude reference as 12 floats
    (``reference_to_list``'s order)."""
    sec, nsec, step, *r = REFERENCE_WIRE.read(data)
    return Stepped(sec, nsec, step, r)


def reference_writer() -> HeaderedWriter:
    """``coquad/reference``'s bytes (``new_reference``'s frame): ``writer.pack(sec, nanosec,
    step, *r)`` with the (12,) attitude reference ``r``."""
    return REFERENCE_WIRE.writer(topics.WORLD_FRAME_NED)


def position_reference_writer() -> HeaderedWriter:
    """``coquad/position_reference``'s bytes (``new_position_reference``'s frame):
    ``writer.pack(sec, nanosec, step, *p)`` with the (13,) position reference ``p``."""
    return POSITION_REFERENCE_WIRE.writer(topics.WORLD_FRAME_NED)
