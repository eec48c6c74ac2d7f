"""The estimator node on a real (isolated) ROS graph, odometry profile stepped by its timer
(real vehicles: the system clock): nothing before a first valid sample, then a state per tick
carried to the tick's time, a lost agent reported, a NaN sample ignored and counted; the
timer refused on sim time. Stepped by the odometry itself, one silent agent does not stall
the state, and its backlog delivered late does not take the state's stamp back. Stepped by
the sim's manifest, a command late in real time acts from the sim's next step. The last two
drive the node's step assembler (``coquad_estimation.assembly``) in-process, in an order of
arrival the test chooses."""

from __future__ import annotations

import threading

from diagnostic_msgs.msg import DiagnosticArray
from nav_msgs.msg import Odometry
import numpy as np
import pytest
from rclpy.parameter import Parameter
from rclpy.serialization import deserialize_message, serialize_message

from coquad_estimation.assembly import StepAssembler
from coquad_estimation.core import EstimatorCore, read
from coquad_estimation.estimator import Measurement
from coquad_estimation.estimator_node import EstimatorNode
from coquad_estimation.odometry_fusion import OdometryFusion
from coquad_estimation.params import ESTIMATOR_NODE_PARAMETERS, estimator_config
from coquad_interfaces.msg import SystemState
from coquad_model.model import VehicleModel
from coquad_model.params import vehicle_from_parameters
from coquad_model.rotations import quat_from_euler, quat_from_matrix
from coquad_model.vehicle import VehicleDescription
from coquad_ros import qos, topics
from coquad_ros.conversions import fill_state, state_to_list
from coquad_ros.sensor_messages import (
    SensorMessageConfig,
    fill_agent_odometry,
    odometry_data,
    sensor_topics,
)
from coquad_sim.sensors import SensorSuite, Truth, sensor_config
from coquad_sim.watchdog import hover_commands
from coquad_testing.standins import spin_in_thread

TIMEOUT_S = 20.0
POSITION_NED_M = (1.0, 2.0, -3.0)
YAW_RAD = 0.3


def _params(step_source: str = "timer", use_sim_time: bool = False,
            lockstep: bool = False) -> list[Parameter]:
    return [Parameter("profile", value="odometry"), Parameter("step_source", value=step_source),
            Parameter("control_rate_hz", value=100.0), Parameter("lockstep", value=lockstep),
            Parameter("use_sim_time", value=use_sim_time)]


def agent_odometry() -> list[Odometry]:
    """Both agents' odometry of the vehicle at rest at ``POSITION_NED_M``, yaw ``YAW_RAD``."""
    model = VehicleModel.from_description(VehicleDescription())
    config = sensor_config({"sensing.profile": "odometry"})
    suite = SensorSuite(model, config, 100.0)
    x = Truth(0, np.array(POSITION_NED_M), np.zeros(3),
              quat_from_euler(np.array([0.0, 0.0, YAW_RAD])), np.zeros(3), np.zeros(3),
              np.zeros(3))
    messages = []
    for j in range(2):
        p, r_wa = suite.agent_pose(x, j)
        msg = Odometry()
        fill_agent_odometry(msg, {"position_ned_m": p, "quaternion": quat_from_matrix(r_wa),
                                  "velocity_ned_m_s": np.zeros(3),
                                  "rate_frd_rad_s": np.zeros(3)},
                            SensorMessageConfig.from_sensing(config))
        msg.header.frame_id = topics.WORLD_FRAME_ENU
        msg.child_frame_id = topics.agent_flu_frame(j + 1)
        messages.append(msg)
    return messages


def _assembler(step_source: str, lockstep: bool = False) -> StepAssembler:
    """The estimator node's core and step assembler for ``_params(step_source, lockstep)``,
    in-process; its clock is sim time as the node's step clock keeps it (the stamp of the
    last step fused, 0 before)."""
    values = {s.name: s.default for s in ESTIMATOR_NODE_PARAMETERS}
    values.update({p.name: p.value for p in _params(step_source, lockstep=lockstep)
                   if p.name != "use_sim_time"})
    config = estimator_config(values)
    core = EstimatorCore(VehicleModel.from_description(vehicle_from_parameters(values)), config)
    asm = StepAssembler(core, sensor_topics(config.profile, core.n),
                        lambda: asm.last_fused_ns or 0)
    return asm


def _reading(asm: StepAssembler, name: str, msg):
    topic = next(t for t in sensor_topics(asm.config.profile, asm.n) if t.name == name)
    return read(topic, msg, asm.config)


class Vehicles:
    """Both agents' odometry of a vehicle at rest at a known pose, stamped on the system
    clock at 100 Hz, the first ``invalid_ticks`` of them NaN; agent 2 falls silent when told,
    or holds its samples back and sends them all at once when released; the states and
    diagnostics received."""

    def __init__(self, ctx, invalid_ticks: int = 0) -> None:
        import rclpy
        self.node = rclpy.create_node("test_vehicles", context=ctx)
        self.messages = agent_odometry()
        self.pubs = [self.node.create_publisher(Odometry, topics.agent_odometry(j + 1),
                                                qos.CONTROL) for j in range(2)]
        self.invalid_ticks = invalid_ticks
        self.first_sample_ns = None              # of the first valid sample
        self.agent_2_silent = threading.Event()
        self.hold_agent_2 = threading.Event()
        self.held: list[Odometry] = []
        self.send_nan = threading.Event()
        self.invalid_seen = 0                    # the estimator's count, last reported
        self.invalid_over = 0
        self.invalid_counted = threading.Event()  # reported above invalid_over
        self.states: list[tuple[int, np.ndarray]] = []
        self._received = threading.Condition()
        self.lost_2 = threading.Event()
        self.found_2 = threading.Event()        # no agent lost, after agent 2 was
        self.node.create_subscription(SystemState, topics.STATE, self._on_state, qos.CONTROL)
        self.node.create_subscription(DiagnosticArray, topics.DIAGNOSTICS, self._on_diag,
                                      qos.TELEMETRY)
        self.node.create_timer(0.01, self._publish)

    def _publish(self) -> None:
        now = self.node.get_clock().now().to_msg()
        for j, (pub, msg) in enumerate(zip(self.pubs, self.messages)):
            if j == 1 and self.agent_2_silent.is_set():
                continue
            msg.header.stamp = now
            if j == 1 and self.hold_agent_2.is_set():
                self.held.append(deserialize_message(serialize_message(msg), Odometry))
                continue
            if j == 1 and self.held:
                for old in self.held:
                    pub.publish(old)
                self.held.clear()
            if self.invalid_ticks or (j == 0 and self.send_nan.is_set()):
                self.send_nan.clear()            # one bad sample
                bad = Odometry()
                bad.header = msg.header
                bad.pose.pose.orientation.w = 1.0
                bad.pose.pose.position.x = float("nan")
                pub.publish(bad)
                continue
            pub.publish(msg)
        if self.invalid_ticks:
            self.invalid_ticks -= 1
        elif self.first_sample_ns is None:
            self.first_sample_ns = now.sec * 1_000_000_000 + now.nanosec

    def _on_state(self, msg: SystemState) -> None:
        with self._received:
            self.states.append((msg.header.stamp.sec * 1_000_000_000
                                + msg.header.stamp.nanosec, np.array(state_to_list(msg))))
            self._received.notify_all()

    def wait_states(self, n: int) -> bool:
        """At least ``n`` states received, within ``TIMEOUT_S``."""
        with self._received:
            return self._received.wait_for(lambda: len(self.states) >= n, TIMEOUT_S)

    def _on_diag(self, msg: DiagnosticArray) -> None:
        for st in msg.status:
            values = {kv.key: kv.value for kv in st.values}
            if st.name == "estimator" and values.get("lost_agents") == "2":
                self.lost_2.set()
            if st.name == "estimator" and values.get("lost_agents") == "" \
                    and self.lost_2.is_set():
                self.found_2.set()
            if st.name == "estimator":
                self.invalid_seen = int(values.get("invalid", "0"))
                if self.invalid_seen > self.invalid_over:
                    self.invalid_counted.set()


def test_timer_steps_on_the_system_clock_from_the_first_sample(ros_context):
    estimator = EstimatorNode(context=ros_context, parameter_overrides=_params())
    vehicles = Vehicles(ros_context, invalid_ticks=5)
    stops = [spin_in_thread(estimator), spin_in_thread(vehicles.node)]
    try:
        assert vehicles.wait_states(30), f"{len(vehicles.states)} states"
        stamps = np.array([s for s, _ in vehicles.states])
        assert stamps[0] >= vehicles.first_sample_ns, "a state before any valid odometry"
        assert np.all(np.diff(stamps) > 0)
        x = np.array([v for _, v in vehicles.states])
        assert np.allclose(x[:, 0:3], POSITION_NED_M, atol=1e-9)
        assert np.allclose(x[:, 8], YAW_RAD, atol=1e-9)
        assert np.allclose(x[:, 3:6], 0.0, atol=1e-12)
        vehicles.agent_2_silent.set()
        assert vehicles.lost_2.wait(TIMEOUT_S), "agent 2's silence never reported"
        assert np.isfinite(vehicles.states[-1][1]).all()
        vehicles.invalid_over = vehicles.invalid_seen      # the first ticks' NaN
        vehicles.invalid_counted.clear()
        vehicles.send_nan.set()                  # agent 1 sends NaN: ignored and counted
        assert vehicles.invalid_counted.wait(TIMEOUT_S), "the NaN sample was not counted"
        assert all(np.isfinite(x).all() for _, x in vehicles.states)
    finally:
        for stop in stops:
            stop()
        vehicles.node.destroy_node()
        estimator.destroy_node()


def test_the_timer_refuses_sim_time(ros_context):
    with pytest.raises(ValueError, match="^step_source: timer"):
        EstimatorNode(context=ros_context, parameter_overrides=_params(use_sim_time=True))


def test_a_silent_agent_does_not_stall_the_odometry_steps(ros_context):
    estimator = EstimatorNode(context=ros_context, parameter_overrides=_params("odometry"))
    vehicles = Vehicles(ros_context)
    stops = [spin_in_thread(estimator), spin_in_thread(vehicles.node)]
    try:
        assert vehicles.wait_states(20), f"{len(vehicles.states)} states"
        vehicles.hold_agent_2.set()
        assert vehicles.lost_2.wait(TIMEOUT_S), "agent 2's silence never reported"
        n = len(vehicles.states)
        assert vehicles.wait_states(n + 30), "the states stopped with agent 2"
        x = np.array([v for _, v in vehicles.states[n:]])
        assert np.allclose(x[:, 0:3], POSITION_NED_M, atol=1e-9), "agent 1 alone moved it"
        backlog = len(vehicles.held)
        vehicles.hold_agent_2.clear()            # its held samples arrive at once, late
        assert vehicles.found_2.wait(TIMEOUT_S), "agent 2 never found again"
        assert vehicles.wait_states(len(vehicles.states) + 10)
        stamps = np.array([s for s, _ in vehicles.states])
        assert np.all(np.diff(stamps) > 0), "a state stamped before the one it followed"
        assert backlog > 0 and estimator.core.fusion.counters.too_old > 0
    finally:
        for stop in stops:
            stop()
        vehicles.node.destroy_node()
        estimator.destroy_node()


def test_a_replayed_backlog_does_not_take_the_state_back():
    """Agent 2's samples of steps already fused, delivered again (a reconnected writer's
    transient-local history) while agent 1's queue is empty: dropped and counted, no step
    (the estimator's step assembler in-process: the order of arrival is the test's)."""
    asm = _assembler("odometry")
    names = [topics.agent_odometry(j) for j in (1, 2)]
    template = agent_odometry()

    def sample(j: int, k: int):
        m = deserialize_message(serialize_message(template[j]), Odometry)
        m.header.stamp.sec, m.header.stamp.nanosec = 1, k * 10_000_000
        return _reading(asm, names[j], m)

    fused = []
    for k in range(1, 21):
        steps = [f for j in (0, 1) for f in asm.sensor(names[j], sample(j, k))]
        assert [f.step for f in steps] == [k - 1] and steps[0].out.state is not None
        fused.append(asm.last_fused_ns)
    assert fused == [1_000_000_000 + k * 10_000_000 for k in range(1, 21)]
    for k in range(1, 21):
        assert asm.sensor(names[1], sample(1, k)) == [], "a step back in time"
    assert asm.last_fused_ns == fused[-1]
    assert asm.core.fusion.counters.too_old == 20


def _late_command(lockstep: bool) -> tuple[np.ndarray, np.ndarray]:
    """The estimator's state at t_3 when the commands of state 1 (a roll moment) arrive after
    the manifest of step 2, and the odometry fusion's with them applied from t_2 (real time)
    or t_1 (lockstep); the estimator's step assembler in-process, stepped by manifests."""
    asm = _assembler("manifest", lockstep=lockstep)
    model = VehicleModel.from_description(VehicleDescription())
    core = OdometryFusion(model, asm.config)
    published = []
    names = [topics.agent_odometry(j) for j in (1, 2)]
    t = [1_000_000_000 + k * 4_000_000 for k in range(4)]
    hover = hover_commands(model)
    roll = hover.copy()
    roll[:, 1] = 0.5                                 # [N m]

    def fused(out) -> None:
        published.extend(f.out.state for f in out if f.step is not None)

    def manifest(k: int) -> None:
        fused(asm.manifest(k, t[k], dict(zip(names, [1 if k == 0 else 0] * 2))))

    def commands(k: int, u) -> None:
        for j in (0, 1):
            fused(asm.command(j, t[k], u[j].tolist()))

    samples = []
    for j, m in enumerate(agent_odometry()):
        m.header.stamp.sec, m.header.stamp.nanosec = divmod(t[0], 1_000_000_000)
        fused(asm.sensor(names[j], _reading(asm, names[j], m)))
        samples.append(Measurement("odometry", j, t[0], odometry_data(m, asm.config)))
    manifest(0)
    commands(0, hover)
    manifest(1)
    manifest(2)                           # real time: fused at once, under hover
    commands(1, roll)                     # lockstep: step 2 fused now, under the roll
    commands(2, roll)
    manifest(3)
    assert len(published) == 4
    core.step(t[0], samples)
    core.add_commands(t[0], hover)
    core.step(t[1], [])
    core.add_commands(t[1] if lockstep else t[2], roll)
    core.step(t[2], [])
    core.add_commands(t[2], roll)
    expected = SystemState()
    fill_state(expected, core.step(t[3], []))
    state = SystemState()
    fill_state(state, published[-1])          # as the node publishes it
    return np.array(state_to_list(state)), np.array(state_to_list(expected))


def test_a_late_command_acts_from_the_sims_next_step_in_real_time():
    """In real time the sim holds a command that arrives after its next step until then
    (coquad_sim.lockstep.RealtimeArrivals): the predictor carries the odometry under it from
    the newest manifest's time; in lockstep the plant waits for it: from its state's. Either
    way the state is the odometry fusion's under the commands at those times, bit for bit
    (the step assembler in-process: the order of arrival is the test's)."""
    realtime, expected = _late_command(lockstep=False)
    assert np.array_equal(realtime, expected)
    lockstep, expected = _late_command(lockstep=True)
    assert np.array_equal(lockstep, expected)
    # rolled for 4 ms against 8 ms from rest: half the roll rate
    assert lockstep[12] > 1e-3 and realtime[12] == pytest.approx(0.5 * lockstep[12], rel=0.02)
