"""coquad_ros.conversions: message <-> flat list round trips in the coquad_model.layout order."""

from __future__ import annotations

import numpy as np
import pytest

from coquad_interfaces.msg import AttitudeReference, PositionReference, SystemState
from coquad_model import layout as ly
from coquad_model.agent_health import HEALTH_DEGRADED, AgentReport
from coquad_ros import conversions as cv


def test_state_round_trip_follows_the_layout():
    x = [0.5 + i for i in range(ly.STATE_SIZE)]
    msg = cv.fill_state(SystemState(), np.array(x))
    assert msg.euler_rad.tolist() == x[ly.EULER]
    assert msg.body_rate_frd_rad_s.tolist() == x[ly.BODY_RATE]
    out = cv.state_to_list(msg)
    assert out == x and all(type(v) is float for v in out)
    assert cv.state_to_list(cv.fill_state(SystemState(), x)) == x      # a list works as well


def test_reference_round_trip_follows_the_layout():
    r = [0.25 * (i + 1) for i in range(ly.REF_SIZE)]
    msg = cv.fill_reference(AttitudeReference(), np.array(r))
    assert msg.z_ned_m == r[ly.REF_Z] and msg.z_accel_ned_m_s2 == r[ly.REF_Z_ACCEL]
    assert msg.euler_accel_rad_s2.tolist() == r[ly.REF_EULER_ACCEL]
    out = cv.reference_to_list(msg)
    assert out == r and all(type(v) is float for v in out)


def test_position_reference_follows_the_layout():
    p = [float(i) for i in range(ly.POSREF_SIZE)]
    msg = cv.fill_position_reference(PositionReference(), np.array(p))
    assert msg.setpoint_ned_m.tolist() == p[ly.POSREF_SETPOINT]
    assert msg.accel_ned_m_s2.tolist() == p[ly.POSREF_ACCEL]
    assert msg.yaw_rad == p[ly.POSREF_YAW]


def test_make_helpers_fill_every_slot():
    x = ly.make_state((1, 2, 3), (4, 5, 6), (7, 8, 9), (10, 11, 12), (13, 14, 15))
    assert x.tolist() == [float(i) for i in range(1, 16)]
    r = ly.make_reference((1, 2, 3), (4, 5, 6), (7, 8, 9), 10, 11, 12)
    assert r.tolist() == [float(i) for i in range(1, 13)]


def test_each_per_step_message_has_the_frame_the_contract_gives_it():
    assert cv.new_state().header.frame_id == "ned"
    assert cv.new_reference().header.frame_id == cv.new_position_reference().header.frame_id \
        == "ned"
    assert cv.new_system_command().header.frame_id == "base_frd"
    assert cv.new_agent_command(2).header.frame_id == "agent_2"


def test_commands_and_errors_are_written_field_by_field():
    cmd = cv.fill_system_command(cv.new_system_command(), [6.5, 0.1, -0.2, 0.3])
    assert cmd.thrust_n == 6.5 and cmd.moment_frd_nm.tolist() == [0.1, -0.2, 0.3]
    a = cv.fill_agent_command(cv.new_agent_command(1), [3.2, 0.01, 0.02, -0.03], 1)
    assert (a.thrust_n, a.moment_x_nm, a.moment_y_nm, a.moment_z_nm, a.saturated) == (
        3.2, 0.01, 0.02, -0.03, True)
    e = cv.fill_tracking_error(cv.new_tracking_error(), [float(i) for i in range(8)], 0)
    assert e.euler_error_rad.tolist() == [0.0, 1.0, 2.0]
    assert e.euler_rate_error_rad_s.tolist() == [3.0, 4.0, 5.0]
    assert (e.z_error_m, e.z_rate_error_m_s, e.degraded) == (6.0, 7.0, False)


def test_agent_status_round_trip_names_the_agent_by_its_frame():
    r = AgentReport(3, 7501, HEALTH_DEGRADED, True, True, False, (False, False, True, False),
                    "rotor 3 failed (ESC)")
    msg = cv.fill_agent_status(cv.new_agent_status(3), r)
    assert msg.header.frame_id == "agent_3" and msg.step == 7501
    assert cv.read_agent_status(msg) == r
    msg.header.frame_id = "base_frd"
    with pytest.raises(ValueError, match="'base_frd': not an agent's"):
        cv.read_agent_status(msg)


def _stamped(msg, step=41):
    msg.header.stamp.sec, msg.header.stamp.nanosec, msg.step = 3, 250_000_000, step
    return msg


def test_the_cdr_forms_carry_the_messages_of_the_object_forms():
    """Each writer writes the bytes of the filled message of its topic (frame included), and
    each reader reads a serialized message into the object form's floats, in the layout's
    order."""
    from rclpy.serialization import serialize_message

    from coquad_ros.wire import header_step
    x = [0.5 + i for i in range(ly.STATE_SIZE)]
    r = [0.25 * (i + 1) for i in range(ly.REF_SIZE)]
    u, e = [20.0, 0.1, -0.2, 0.3], [0.01 * i for i in range(8)]
    p = [0.5 - i for i in range(ly.POSREF_SIZE)]
    cases = [
        (cv.fill_state(_stamped(cv.new_state()), x), cv.state_writer(), x, cv.read_state),
        (cv.fill_system_command(_stamped(cv.new_system_command()), u),
         cv.system_command_writer(), u, cv.read_system_command),
        (cv.fill_agent_command(_stamped(cv.new_agent_command(2)), u, True),
         cv.agent_command_writer(2), [*u, True], cv.read_agent_command),
        (cv.fill_tracking_error(_stamped(cv.new_tracking_error()), e, False),
         cv.tracking_error_writer(), [*e, False], None),
        (cv.fill_reference(_stamped(cv.new_reference()), r), cv.reference_writer(), r,
         cv.read_reference),
        (cv.fill_position_reference(_stamped(cv.new_position_reference()), p),
         cv.position_reference_writer(), p, None),
    ]
    for msg, writer, flat, read in cases:
        data = serialize_message(msg)
        if writer is not None:
            assert writer.frame_id == msg.header.frame_id
            mine = writer.pack(3, 250_000_000, 41, *flat)
            assert [b for i, b in enumerate(mine) if i not in writer.padding] == \
                [b for i, b in enumerate(data) if i not in writer.padding]
        if read is not None:
            got = read(data)
            assert (got.sec, got.nanosec, got.step, got.values) == (3, 250_000_000, 41, flat)
            assert got.stamp_ns == 3_250_000_000 and header_step(data) == 41
