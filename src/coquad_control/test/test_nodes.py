"""controller and allocator nodes over rclpy (own domain per test, no sleeps)."""

import time

import numpy as np
import pytest

rclpy = pytest.importorskip("rclpy")
from rclpy.parameter import Parameter  # noqa: E402

from coquad_control.allocator_node import AllocatorNode  # noqa: E402
from coquad_control.controller_node import ControllerNode  # noqa: E402
from coquad_interfaces.msg import (  # noqa: E402
    AgentCommand,
    AttitudeReference,
    SystemCommand,
    SystemState,
)
from coquad_model.model import VehicleModel  # noqa: E402
from coquad_model.vehicle import VehicleDescription  # noqa: E402
from coquad_ros import qos, topics  # noqa: E402

MODEL = VehicleModel.from_description(VehicleDescription())


def spin_until(executor, cond, what, timeout_s=10.0):
    end = time.monotonic() + timeout_s
    while not cond():
        if time.monotonic() > end:
            raise AssertionError(f"timed out waiting for {what}")
        executor.spin_once(timeout_sec=0.05)


def state_msg(step, z=-2.0):
    m = SystemState()
    m.step = step
    m.header.stamp.sec, m.header.stamp.nanosec = 0, 4_000_000 * step
    m.position_ned_m = [0.0, 0.0, z]
    return m


def ref_msg(step, z=-2.0):
    m = AttitudeReference()
    m.step = step
    m.z_ned_m = z
    return m


def test_controller_lockstep_waits_for_reference_of_previous_step(ros_context, spin_nodes):
    ctrl = ControllerNode(context=ros_context)
    io = rclpy.create_node("io", context=ros_context)
    ex = spin_nodes(ctrl, io)
    got = []
    io.create_subscription(SystemCommand, topics.SYSTEM_COMMAND, got.append, qos.CONTROL)
    sp = io.create_publisher(SystemState, topics.STATE, qos.CONTROL)
    rp = io.create_publisher(AttitudeReference, topics.REFERENCE, qos.CONTROL)
    spin_until(ex, lambda: sp.get_subscription_count() and rp.get_subscription_count()
               and ctrl.count_publishers(topics.SYSTEM_COMMAND) and
               io.count_publishers(topics.SYSTEM_COMMAND), "discovery")
    spin_until(ex, lambda: ctrl.count_publishers(topics.REFERENCE) > 0, "reference pub")
    sp.publish(state_msg(0))
    spin_until(ex, lambda: len(got) == 1, "command of step 0")
    assert got[0].step == 0 and got[0].thrust_n == 0.0          # no reference yet
    assert got[0].header.stamp.nanosec == 0
    rp.publish(ref_msg(0, z=-2.5))
    spin_until(ex, lambda: ctrl.matcher.newest_step == 0, "reference 0 received")
    sp.publish(state_msg(1))
    spin_until(ex, lambda: len(got) == 2, "command of step 1")
    assert got[1].step == 1 and got[1].header.stamp.nanosec == 4_000_000
    assert got[1].thrust_n > MODEL.weight_n                      # climbs to z = -2.5
    sp.publish(state_msg(2))                                     # before reference 1
    spin_until(ex, lambda: ctrl.matcher.pending is not None, "state 2 buffered")
    assert len(got) == 2
    rp.publish(ref_msg(1, z=-2.0))
    spin_until(ex, lambda: len(got) == 3, "command of step 2")
    assert got[2].step == 2 and got[2].thrust_n == pytest.approx(MODEL.weight_n)
    assert ctrl.reference_timeouts == 0
    # run-time parameters: refused with a reason, accepted ones recompute the gains
    r = ctrl.set_parameters([Parameter("tlqr.attitude_r_diag", value=[1e-3, -1.0, 1e-3])])
    assert not r[0].successful and "positive definite" in r[0].reason
    r = ctrl.set_parameters([Parameter("tlqr.design", value="continuous")])
    assert not r[0].successful and "unstable" in r[0].reason
    k = ctrl.core.law.k_att.copy()
    r = ctrl.set_parameters([Parameter("tlqr.attitude_q_diag", value=[10.0] * 6)])
    assert r[0].successful and not np.allclose(ctrl.core.law.k_att, k)
    r = ctrl.set_parameters([Parameter("controller", value="pd")])
    assert r[0].successful and ctrl.core.config.controller == "pd"


@pytest.mark.parametrize("detect", [False, True])
def test_allocator_publishes_one_command_per_agent(ros_context, spin_nodes, detect):
    alloc = AllocatorNode(context=ros_context, parameter_overrides=[
        Parameter("faults.detect", value=detect)])
    # the state is read for the residual detector only
    assert any(s.topic_name == "/" + topics.STATE for s in alloc.subscriptions) == detect
    io = rclpy.create_node("io", context=ros_context)
    ex = spin_nodes(alloc, io)
    got = {}
    for j in (1, 2):
        io.create_subscription(AgentCommand, topics.agent_command(j),
                               lambda m, j=j: got.__setitem__(j, m), qos.CONTROL)
    pub = io.create_publisher(SystemCommand, topics.SYSTEM_COMMAND, qos.CONTROL)
    state_pub = io.create_publisher(SystemState, topics.STATE, qos.CONTROL)
    spin_until(ex, lambda: pub.get_subscription_count()
               and state_pub.get_subscription_count() == detect
               and io.count_publishers(topics.agent_command(2)), "discovery")
    cmd = SystemCommand()
    cmd.step, cmd.header.stamp.sec = 7, 3
    cmd.thrust_n, cmd.moment_frd_nm = MODEL.weight_n, [0.1, -0.2, 0.05]
    pub.publish(cmd)
    if detect:
        # the command is answered with the state of its own step (the residual detector's
        # pair: coquad_control.step_pairing, tested there)
        state = SystemState()
        state.step = 7
        state_pub.publish(state)
    spin_until(ex, lambda: len(got) == 2, "both agent commands")
    u = np.array([[got[j].thrust_n, got[j].moment_x_nm, got[j].moment_y_nm,
                   got[j].moment_z_nm] for j in (1, 2)])
    np.testing.assert_allclose(MODEL.mixing @ u.ravel(),
                               [MODEL.weight_n, 0.1, -0.2, 0.05], atol=1e-10)
    for j in (1, 2):
        assert got[j].step == 7 and got[j].header.stamp.sec == 3
        assert got[j].header.frame_id == f"agent_{j}" and not got[j].saturated
    r = alloc.set_parameters([Parameter("moment_force_weight_ratio", value=-1.0)])
    assert r[0].successful                       # <= 0: derived 2 / l^2
    r = alloc.set_parameters([Parameter("mode", value="fancy")])
    assert not r[0].successful and "mode" in r[0].reason
