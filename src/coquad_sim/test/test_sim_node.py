"""The sim node on a real (isolated) ROS graph: lockstep, start service, bad input, timeouts."""

import math
import time

from diagnostic_msgs.msg import DiagnosticArray
from nav_msgs.msg import Odometry
import numpy as np
import pytest
from rclpy.parameter import Parameter
from rclpy.task import Future
from rosgraph_msgs.msg import Clock
from std_srvs.srv import Trigger

from coquad_interfaces.msg import AgentCommand, SystemState
from coquad_model.model import VehicleModel
from coquad_model.vehicle import VehicleConfigError, VehicleDescription
from coquad_ros import qos, topics
from coquad_ros.conversions import state_to_list
from coquad_ros.executors import make_executor
from coquad_sim.sim_node import SimNode
from coquad_sim.watchdog import hover_commands

HOVER = hover_commands(VehicleModel.from_description(VehicleDescription()))
TIMEOUT_S = 20.0


class Agents:
    """Test-side allocator stand-in: answers each state with per-agent commands."""

    def __init__(self, ctx, answer=None):
        import rclpy
        self.node = rclpy.create_node("test_agents", context=ctx)
        self.answer = answer or (lambda j, step: HOVER[j])
        self.states, self.clock_ns, self.odom, self.diag = [], set(), [], []
        self.pubs = [self.node.create_publisher(AgentCommand, topics.agent_command(j + 1),
                                                qos.CONTROL) for j in range(2)]
        self.node.create_subscription(SystemState, topics.STATE, self._on_state, qos.CONTROL)
        self.node.create_subscription(Clock, topics.CLOCK, self._on_clock, qos.CLOCK)
        self.node.create_subscription(Odometry, topics.ODOMETRY, self.odom.append, qos.TELEMETRY)
        self.node.create_subscription(DiagnosticArray, topics.DIAGNOSTICS, self.diag.append,
                                      qos.TELEMETRY)
        self.start_client = self.node.create_client(Trigger, topics.START)
        self.done = Future()
        self.until = None

    def _on_clock(self, msg):
        self.clock_ns.add(msg.clock.sec * 1_000_000_000 + msg.clock.nanosec)

    def _on_state(self, msg):
        self.states.append((msg.step, msg.header.stamp.sec * 1_000_000_000
                            + msg.header.stamp.nanosec, np.array(state_to_list(msg))))
        for j, pub in enumerate(self.pubs):
            u = self.answer(j, msg.step)
            if u is None:
                continue
            cmd = AgentCommand(step=msg.step, thrust_n=float(u[0]), moment_x_nm=float(u[1]),
                               moment_y_nm=float(u[2]), moment_z_nm=float(u[3]))
            cmd.header.stamp = msg.header.stamp
            cmd.header.frame_id = topics.agent_frame(j + 1)
            pub.publish(cmd)
        if self.until is not None and self.until(msg) and not self.done.done():
            self.done.set_result(msg.step)


def spin_until(executor, predicate, what, timeout_s=TIMEOUT_S):
    deadline = time.monotonic() + timeout_s
    while not predicate():
        assert time.monotonic() < deadline, f"timed out waiting for {what}"
        executor.spin_once(timeout_sec=0.05)


def make(ctx, overrides=(), answer=None):
    sim = SimNode(context=ctx, parameter_overrides=list(overrides))
    agents = Agents(ctx, answer)
    ex = make_executor(ctx, kind="single")
    ex.add_node(sim)
    ex.add_node(agents.node)
    spin_until(ex, lambda: sim.checks.connected() and all(
        p.get_subscription_count() > 0 for p in agents.pubs)
        and agents.start_client.service_is_ready(), "discovery of sim and test agents")
    return sim, agents, ex


def call_start(ex, agents):
    fut = agents.start_client.call_async(Trigger.Request())
    spin_until(ex, fut.done, "coquad/start response")
    return fut.result()


def teardown(sim, agents, ex):
    ex.remove_node(sim)
    ex.remove_node(agents.node)
    sim.destroy_node()
    agents.node.destroy_node()
    ex.shutdown()


def test_lockstep_advances_on_commands_and_finishes(ros_context):
    sim, agents, ex = make(ros_context, [Parameter("initial_position_ned_m",
                                                   value=[0.0, 0.0, -2.0]),
                                         Parameter("duration_s", value=0.4)])
    try:
        assert sim.step == 0 and not sim.running
        res = call_start(ex, agents)
        assert res.success, res.message
        again = call_start(ex, agents)
        assert not again.success and "already running" in again.message
        spin_until(ex, lambda: sim.finished, "the run to reach duration_s = 0.4 s")
        spin_until(ex, lambda: len(agents.states) >= 101 and len(agents.clock_ns) >= 101,
                   "the final state and clock (step 100)")
        steps = [s for s, _, _ in agents.states]
        assert steps == list(range(101)), "one state per step, in order, none skipped"
        for k, stamp_ns, x in agents.states:
            assert stamp_ns == k * 4_000_000                      # t_k = k * control period
            assert stamp_ns in agents.clock_ns                    # /clock carried t_k
            np.testing.assert_allclose(x[:3], [0.0, 0.0, -2.0], atol=1e-9)   # hovering
        assert sim.core.watchdog.rejected == [0, 0] and sim.barrier.timeouts == [0, 0]
        spin_until(ex, lambda: any(s.message.startswith("finished") for a in agents.diag
                                   for s in a.status), "the final 'finished' diagnostic")
        # odometry_decimation 5: steps 0, 5, ..., 100
        spin_until(ex, lambda: len(agents.odom) >= 21, "odometry of every fifth step")
        assert [stamp.sec * 10**9 + stamp.nanosec for stamp in (o.header.stamp
                for o in agents.odom)] == [k * 4_000_000 for k in range(0, 101, 5)]
        o = agents.odom[-1]
        assert o.header.frame_id == "map" and o.child_frame_id == "base_link"
        assert o.pose.pose.position.z == pytest.approx(2.0)      # ENU: altitude up
        # finished: a further command changes nothing
        assert not call_start(ex, agents).success
        assert sim.step == 100
    finally:
        teardown(sim, agents, ex)


def test_lockstep_is_deterministic(ros_context):
    def answer(j, step):
        u = HOVER[j].copy()
        u[0] *= 1.05
        u[1] = 0.02 * math.sin(0.1 * step) * (1 if j == 0 else -1)
        return u

    runs = []
    for _ in range(2):
        sim, agents, ex = make(ros_context, [Parameter("duration_s", value=0.2)], answer)
        try:
            call_start(ex, agents)
            spin_until(ex, lambda: len(agents.states) >= 51, "51 states")   # noqa: B023
            runs.append(np.array([x for _, _, x in agents.states]))
        finally:
            teardown(sim, agents, ex)
    assert runs[0].shape == (51, 15)
    # it lifted off at 5 % over the weight: z = -0.05 g t^2 / 2
    assert runs[0][-1, 2] == pytest.approx(-0.5 * 0.05 * 9.81 * 0.2 ** 2, rel=0.05)
    np.testing.assert_array_equal(runs[0], runs[1])


def test_nan_command_rejected_and_counted(ros_context):
    def answer(j, step):
        return (float("nan"), 0.0, 0.0, 0.0) if (j == 0 and step == 3) else HOVER[j]

    sim, agents, ex = make(ros_context, [Parameter("initial_position_ned_m",
                                                   value=[0.0, 0.0, -2.0])], answer)
    try:
        call_start(ex, agents)
        spin_until(ex, lambda: sim.step >= 10, "10 lockstep steps")
        assert sim.core.watchdog.rejected == [1, 0]
        assert sim.barrier.timeouts == [0, 0]                      # it did not stall
        assert "non-finite" in sim.core.watchdog.last_reason[0]
        for _, _, x in agents.states:
            assert np.isfinite(x).all()
            np.testing.assert_allclose(x[:3], [0.0, 0.0, -2.0], atol=1e-9)  # last valid held
    finally:
        teardown(sim, agents, ex)


def test_missing_agent_times_out_to_failsafe(ros_context):
    sim, agents, ex = make(ros_context, [Parameter("lockstep_timeout_s", value=0.2),
                                         Parameter("failsafe", value="motors_off")],
                           answer=lambda j, step: HOVER[j] if j == 0 else None)
    try:
        call_start(ex, agents)
        spin_until(ex, lambda: sim.step >= 2, "two steps despite agent_2's silence", 10.0)
        assert sim.barrier.timeouts[0] == 0 and sim.barrier.timeouts[1] >= 1
        # agent_2 is lost after its first timeout: the run goes on at agent_1's pace, not
        # one step per lockstep_timeout_s (50 steps would take 10 s that way)
        spin_until(ex, lambda: sim.step >= 50, "50 steps with agent_2 lost", 5.0)
        assert sim.barrier.timeouts[1] == 1 and sim.barrier.lost == [False, True]
    finally:
        teardown(sim, agents, ex)


def test_runtime_parameters_validated(ros_context):
    sim = SimNode(context=ros_context)
    try:
        res = sim.set_parameters([Parameter("failsafe", value="land")])[0]
        assert not res.successful and "failsafe" in res.reason
        assert sim.set_parameters([Parameter("failsafe", value="hold")])[0].successful
        assert sim.core.watchdog.failsafe == "hold"
        assert not sim.set_parameters([Parameter("physics_rate_hz", value=500.0)])[0].successful
    finally:
        sim.destroy_node()


@pytest.mark.parametrize("name, value", [
    ("vehicle.quad.mass_kg", -1.0), ("physics_rate_hz", 1100.0), ("mode", "fast"),
    ("vehicle.agent_x_m", [0.5])])
def test_bad_parameter_raises_naming_it(ros_context, name, value):
    with pytest.raises((ValueError, VehicleConfigError), match=name.replace(".", r"\.")):
        SimNode(context=ros_context, parameter_overrides=[Parameter(name, value=value)])


def test_realtime_autostart_holds_latest_and_counts(ros_context):
    sim, agents, ex = make(ros_context, [Parameter("mode", value="realtime"),
                                         Parameter("autostart", value=True),
                                         Parameter("initial_position_ned_m",
                                                   value=[0.0, 0.0, -2.0])],
                           answer=lambda j, step: HOVER[j] if j == 0 else None)
    try:
        spin_until(ex, lambda: sim.running, "realtime autostart")
        t0 = time.monotonic()
        spin_until(ex, lambda: sim.step >= 50, "50 wall-clock steps")
        # paced by the wall clock (250 Hz), not by the commands
        assert time.monotonic() - t0 > 0.1
        assert sim.arrivals.missing[1] >= 49 and sim.arrivals.missing[0] < sim.step
        # agent_2 never commanded: motors off until its watchdog gives the level failsafe
        assert sim.barrier.timeouts == [0, 0]
    finally:
        teardown(sim, agents, ex)


def test_lockstep_autostart_waits_for_the_graph(ros_context):
    sim = SimNode(context=ros_context, parameter_overrides=[Parameter("autostart", value=True)])
    ex = make_executor(ros_context, kind="single")
    ex.add_node(sim)
    try:
        deadline = time.monotonic() + 0.5
        while time.monotonic() < deadline:
            ex.spin_once(timeout_sec=0.05)
        assert not sim.running, "lockstep autostart must wait for agent publishers"
        agents = Agents(ros_context)
        ex.add_node(agents.node)
        spin_until(ex, lambda: sim.step >= 5, "autostart once the agents are connected")
    finally:
        ex.shutdown()
        sim.destroy_node()


def test_start_waits_until_the_recorder_has_every_per_step_topic(ros_context):
    """A recorder that has not yet subscribed to a per-step topic would miss its first
    messages (the record would start late): the sim refuses to start until it has them."""
    import rclpy

    from coquad_interfaces.msg import RecordProgress
    sim, agents, ex = make(ros_context)
    recorder = rclpy.create_node("recorder", context=ros_context)
    ex.add_node(recorder)
    try:
        recorder.create_publisher(RecordProgress, topics.RECORD_PROGRESS, qos.CONTROL)
        for name, mtype in ((topics.STATE, SystemState), (topics.CLOCK, Clock),
                            *((topics.agent_command(j), AgentCommand) for j in (1, 2))):
            recorder.create_subscription(mtype, name, lambda _m: None, qos.RECORDER)
        spin_until(ex, lambda: sim.checks.recorder_present() and not any(
            t in u for u in sim.checks.unrecorded() for t in ("state", "clock", "agent_")),
            "the sim to see the recorder and its subscriptions")
        refused = call_start(ex, agents)
        assert not refused.success and refused.message.startswith("not matched yet")
        assert f"/{topics.ODOMETRY}: not recorded yet" in refused.message, refused.message
        assert not sim.running
        recorder.create_subscription(Odometry, topics.ODOMETRY, lambda _m: None, qos.RECORDER)
        spin_until(ex, lambda: not sim.checks.unrecorded(), "the recorder's odometry subscription")
        res = call_start(ex, agents)
        assert res.success, res.message
    finally:
        ex.remove_node(recorder)
        recorder.destroy_node()
        teardown(sim, agents, ex)


def _node_event(ex, agents, node, event):
    from coquad_interfaces.srv import NodeEvent
    client = agents.node.create_client(NodeEvent, topics.NODE_EVENT)
    spin_until(ex, client.service_is_ready, "coquad/node_event")
    fut = client.call_async(NodeEvent.Request(node=node, event=event))
    spin_until(ex, fut.done, "coquad/node_event response")
    agents.node.destroy_client(client)
    return fut.result()


@pytest.mark.parametrize("node", [n.name for n in __import__("coquad_ros.graph").graph.NODES
                                  if n.on_death == "failsafe"])
def test_a_dead_command_path_node_is_the_failsafe_until_it_is_back(ros_context, node):
    """Each node whose death is the failsafe (coquad_ros.graph.NODES on_death): told it died,
    the sim flies every agent's failsafe at real time, and the commands that still come (a
    controller on its last reference or state) are not applied, until it is respawned."""
    sim, agents, ex = make(ros_context)
    try:
        call_start(ex, agents)
        spin_until(ex, lambda: sim.step >= 10, "ten steps")
        r = _node_event(ex, agents, node, "died")
        assert r.accepted, r.message
        k0, t0 = sim.step, time.monotonic()
        spin_until(ex, lambda: time.monotonic() - t0 > 1.0, "1 s of wall time")
        steps, wall = sim.step - k0, time.monotonic() - t0
        assert all(sim.core.watchdog.engaged), "the failsafe for every agent"
        # real time (250 Hz): the failsafe lasts in sim time what the death lasts on the wall
        assert 0.5 * 250 * wall < steps < 1.5 * 250 * wall, (steps, wall)
        assert sim.core.watchdog.engagements == [1, 1]
        r = _node_event(ex, agents, node, "respawned")
        assert r.accepted, r.message
        spin_until(ex, lambda: not any(sim.core.watchdog.engaged), "the failsafe released")
    finally:
        teardown(sim, agents, ex)


def test_other_deaths_fly_on_and_unknown_nodes_are_refused(ros_context):
    sim, agents, ex = make(ros_context)
    try:
        call_start(ex, agents)
        spin_until(ex, lambda: sim.step >= 10, "ten steps")
        r = _node_event(ex, agents, "recorder", "died")
        assert r.accepted and "nothing to wait for" in r.message
        spin_until(ex, lambda: sim.step >= 60, "lockstep on after the recorder's death")
        assert not any(sim.core.watchdog.engaged)
        r = _node_event(ex, agents, "evil", "died")
        assert not r.accepted and "unknown node" in r.message
    finally:
        teardown(sim, agents, ex)
