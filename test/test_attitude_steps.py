"""Attitude and altitude steps through the graph: from hover, steps in roll, pitch, yaw and
altitude references are tracked by TLQR and PD without steady-state error.

The launcher runs sim, controller, allocator and recorder (``--without guidance``); the test is
the reference source, written from docs/interfaces.md: it answers every state with an
AttitudeReference of the same step. Run with ``-s`` to print rise time, overshoot and peak
per-agent thrust per step.
"""

import math
import time

import numpy as np
import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor

from coquad_interfaces.msg import AttitudeReference, SystemState
from coquad_ros import qos, topics
from coquad_testing.graph_run import start_launcher
from coquad_tools.recording import read_run

pytestmark = pytest.mark.graph

HOVER_Z_M = -2.0
WINDOW_S = 5.0
# (name, index into (roll, pitch, yaw, z), step size); each held for WINDOW_S then released
STEPS = [("roll", 0, 0.1), ("pitch", 1, 0.1), ("yaw", 2, 0.2), ("altitude", 3, -1.0)]
DURATION_S = WINDOW_S * (2 * len(STEPS) + 1)


def reference_at(t_s: float) -> np.ndarray:
    """(phi, theta, psi, z) references: hover, then each step on for a window, then off."""
    ref = np.array([0.0, 0.0, 0.0, HOVER_Z_M])
    k = int(t_s // WINDOW_S) - 1
    if k >= 0 and k % 2 == 0 and k // 2 < len(STEPS):
        _, i, size = STEPS[k // 2]
        ref[i] += size
    return ref


def step_metrics(t, y, t0, size):
    """Rise time 10-90 %, overshoot % and final error of the response y - y(t0) to a step."""
    sel = (t >= t0) & (t < t0 + WINDOW_S)
    tt, yy = t[sel] - t0, (y[sel] - y[sel][0]) / size
    rise = tt[np.argmax(yy >= 0.9)] - tt[np.argmax(yy >= 0.1)]
    return rise, max(0.0, (yy.max() - 1.0) * 100.0), (1.0 - yy[-1]) * abs(size)


@pytest.mark.parametrize("controller", ["tlqr", "pd"])
def test_steps_from_hover(controller, ros_context, ros_domain, tmp_path):
    node = rclpy.create_node("reference_source", context=ros_context)
    pub = node.create_publisher(AttitudeReference, topics.REFERENCE, qos.CONTROL)
    msg = AttitudeReference()

    def on_state(state: SystemState) -> None:
        t = state.header.stamp.sec + 1e-9 * state.header.stamp.nanosec
        r = reference_at(t)
        msg.header.stamp, msg.step = state.header.stamp, state.step
        msg.euler_rad = r[:3]
        msg.z_ned_m = float(r[3])
        pub.publish(msg)

    node.create_subscription(SystemState, topics.STATE, on_state, qos.CONTROL)
    executor = SingleThreadedExecutor(context=ros_context)
    executor.add_node(node)
    out = tmp_path / controller
    launcher = start_launcher(out, ros_domain, "--without", "guidance", "--controller",
                              controller, "--duration", str(DURATION_S), "--no-report",
                              "--set", f"sim:initial_position_ned_m=[0.0, 0.0, {HOVER_Z_M}]")
    deadline = time.monotonic() + 240.0
    try:
        while launcher.poll() is None:
            assert time.monotonic() < deadline, "the launcher did not finish within 240 s"
            executor.spin_once(timeout_sec=0.05)
    finally:
        if launcher.poll() is None:
            launcher.kill()
        output = launcher.communicate(timeout=30)[0]
        node.destroy_node()
    assert launcher.returncode == 0, output

    flight = read_run(out)
    st = flight.state
    t = st.t_s
    y = np.column_stack([st["euler_rad"], st["position_ned_m"][:, 2]])
    thrust = np.max([a["thrust_n"] for a in flight.agents.values()], axis=0)
    at = flight.agents[1].t_s
    for n, (name, i, size) in enumerate(STEPS):
        t_on = WINDOW_S * (2 * n + 1)
        rise, overshoot, final = step_metrics(t, y[:, i], t_on, size)
        peak = thrust[(at >= t_on) & (at < t_on + WINDOW_S)].max()
        print(f"{controller} {name} step {size:+g}: rise {rise:.3f} s, overshoot "
              f"{overshoot:.1f} %, final error {final:.2e}, peak agent thrust {peak:.2f} N")
        assert abs(final) < 0.02 * abs(size), f"{name}: steady-state error {final:.3g}"
        assert math.isfinite(rise) and rise > 0
    assert np.all(np.isfinite(y))


def test_reference_schedule_is_what_the_test_claims():
    """The schedule itself: hover, then each axis stepped in its own window."""
    assert np.allclose(reference_at(0.5), [0, 0, 0, HOVER_Z_M])
    assert np.allclose(reference_at(WINDOW_S + 0.1), [0.1, 0, 0, HOVER_Z_M])
    assert np.allclose(reference_at(2 * WINDOW_S + 0.1), [0, 0, 0, HOVER_Z_M])
    assert np.allclose(reference_at(7 * WINDOW_S + 0.1), [0, 0, 0, HOVER_Z_M - 1.0])
