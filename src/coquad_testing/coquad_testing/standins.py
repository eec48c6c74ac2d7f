"""Stand-ins for coquad nodes, written from docs/interfaces.md only (hardware-swap tests).

* ``StandInPlant``: what a hardware driver + state source must do instead of ``sim``:
  subscribe to every ``agent_j/cmd``, publish ``/clock`` and ``coquad/state``, answer in
  lockstep (state k, wait for every agent's command of step k, integrate one control period,
  state k+1). It also serves ``coquad/start`` so that it begins when the launcher says the
  graph is connected. Its physics is its own (a rigid body integrated with semi-implicit
  Euler and a rotation matrix, rotor-speed clipping, a flat ground), deliberately not
  coquad_sim's; only the pure ``coquad_model.VehicleModel`` (mass, inertia, eq. 21 rotor
  matrix, eq. 14 mixing) is shared.
* ``StepPublisher``: a stand-in plant's ``/clock`` and ``coquad/state`` of step k (this one's
  and ``px4_standin``'s).
* ``StartOnce``: a stand-in plant's ``coquad/start`` (state 0, once).
* ``StandInController``: instead of ``controller``: state k + reference of step k-1 ->
  ``coquad/system_command`` (step k, stamp of state k), a plain PD per axis around the
  reference with its feed-forward. Zero command before the first reference.

Both are rclpy nodes taking ``context=``; spin them with ``spin_in_thread``.
"""

from __future__ import annotations

from functools import partial
import math
from pathlib import Path
import threading

import numpy as np
from rclpy.node import Node
from rosgraph_msgs.msg import Clock
from std_srvs.srv import Trigger

from coquad_interfaces.msg import (
    AgentCommand,
    AttitudeReference,
    RecordProgress,
    SystemCommand,
    SystemState,
)
from coquad_model.model import VehicleModel
from coquad_model.params import (
    DEFAULT_CONTROL_RATE_HZ,
    load_node_parameters,
    vehicle_from_parameters,
)
from coquad_ros import qos, topics
from coquad_ros.conversions import fill_state


def default_model(params: Path | None = None) -> VehicleModel:
    """The vehicle of the parameters file (default: the launcher's, what the real nodes read)."""
    if params is None:
        from coquad_bringup.config import default_params_file
        params = default_params_file()
    return VehicleModel.from_description(
        vehicle_from_parameters(load_node_parameters(params, "sim")))


def spin_in_thread(node: Node):
    """Spin ``node`` on its own executor in a daemon thread; returns ``stop()``."""
    from rclpy.executors import SingleThreadedExecutor
    try:
        from rclpy.experimental import EventsExecutor
        executor = EventsExecutor(context=node.context)
    except ImportError:  # pragma: no cover
        executor = SingleThreadedExecutor(context=node.context)
    executor.add_node(node)
    done = threading.Event()

    def run():
        while not done.is_set() and node.context.ok():
            executor.spin_once(timeout_sec=0.05)

    thread = threading.Thread(target=run, name=f"spin-{node.get_name()}", daemon=True)
    thread.start()

    def stop():
        done.set()
        thread.join(timeout=5.0)
        assert not thread.is_alive(), f"spinner of {node.get_name()} did not stop in 5 s"
        executor.shutdown()

    return stop


def _euler_from_r(R: np.ndarray) -> tuple[float, float, float]:
    """ZYX Euler angles of the body FRD -> NED rotation matrix."""
    phi = math.atan2(R[2, 1], R[2, 2])
    theta = -math.asin(max(-1.0, min(1.0, R[2, 0])))
    psi = math.atan2(R[1, 0], R[0, 0])
    return phi, theta, psi


def _yaw_only(psi: float) -> np.ndarray:
    c, s = math.cos(psi), math.sin(psi)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


class RigidBody:
    """The stand-in's physics: one rigid body on a flat ground (z_ned = 0), NED / FRD."""

    def __init__(self, model: VehicleModel, substeps: int = 4):
        q = model.vehicle.quad
        self.model = model
        self.mass_kg = model.mass.mass_kg
        self.inertia = np.array(model.mass.inertia_kg_m2, dtype=float)
        self.inertia_inv = np.linalg.inv(self.inertia)
        self.g = model.vehicle.gravity_m_s2
        self.w2_min = q.rotor_speed_min_rad_s ** 2
        self.w2_max = q.rotor_speed_max_rad_s ** 2
        self.substeps = substeps
        self.p = np.zeros(3)
        self.v = np.zeros(3)
        self.R = np.eye(3)
        self.w = np.zeros(3)

    def wrench(self, u: np.ndarray) -> np.ndarray:
        """(N, 4) agent commands -> system (U_F, U_M) after rotor-speed clipping (eq. 21, 14)."""
        w2 = np.clip(u @ self.model.rotor_matrix_inv.T, self.w2_min, self.w2_max)
        produced = w2 @ self.model.rotor_matrix.T
        return self.model.mixing @ produced.reshape(-1)

    def advance(self, u: np.ndarray, dt_s: float) -> None:
        U = self.wrench(u)
        h = dt_s / self.substeps
        for _ in range(self.substeps):
            force = np.array([0.0, 0.0, self.mass_kg * self.g]) + self.R @ np.array(
                [0.0, 0.0, -U[0]])
            self.v += force / self.mass_kg * h
            self.p += self.v * h
            wdot = self.inertia_inv @ (U[1:] - np.cross(self.w, self.inertia @ self.w))
            self.w += wdot * h
            wx, wy, wz = self.w * h
            skew = np.array([[0.0, -wz, wy], [wz, 0.0, -wx], [-wy, wx, 0.0]])
            self.R = self.R @ (np.eye(3) + skew + 0.5 * skew @ skew)
            u_, _, vt = np.linalg.svd(self.R)
            self.R = u_ @ vt
            if self.p[2] >= 0.0 and self.v[2] >= 0.0:      # on or into the ground: at rest
                self.p[2] = 0.0
                self.v[:] = 0.0
                self.w[:] = 0.0
                self.R = _yaw_only(_euler_from_r(self.R)[2])

    def state(self) -> np.ndarray:
        """(15,) position, velocity, Euler angles, Euler rates, body rates."""
        phi, theta, psi = _euler_from_r(self.R)
        p, q, r = self.w
        sp, cp, ct = math.sin(phi), math.cos(phi), math.cos(theta)
        rates = (p + (q * sp + r * cp) * math.tan(theta), q * cp - r * sp, (q * sp + r * cp) / ct)
        return np.concatenate([self.p, self.v, (phi, theta, psi), rates, self.w])


class StepPublisher:
    """A plant's side of the step protocol's output: ``/clock`` and ``coquad/state`` of step k
    with stamp t_k = k / rate, from the (15,) state ``x`` (docs/interfaces.md);
    ``state_topic`` ``coquad/ground_truth`` when an estimator publishes the state."""

    def __init__(self, node: Node, rate_hz: float, state_topic: str = topics.STATE) -> None:
        self.rate_hz = rate_hz
        self._clock_pub = node.create_publisher(Clock, topics.CLOCK, qos.CLOCK)
        self._state_pub = node.create_publisher(SystemState, state_topic, qos.CONTROL)

    def publish(self, k: int, x) -> None:
        sec, nsec = divmod(round(k * 1e9 / self.rate_hz), 1_000_000_000)
        clock = Clock()
        clock.clock.sec, clock.clock.nanosec = sec, nsec
        self._clock_pub.publish(clock)
        msg = SystemState()
        msg.header.stamp.sec, msg.header.stamp.nanosec = sec, nsec
        msg.header.frame_id = topics.WORLD_FRAME_NED
        msg.step = k
        self._state_pub.publish(fill_state(msg, x))


class StartOnce:
    """Mixin of a lockstep stand-in plant (a Node): its ``coquad/start`` publishes state 0 and
    sets ``started``, once; a second call is refused (``already running``). The plant has
    ``step`` (-1 before the start), ``started`` (an Event), ``_lock`` and ``_publish(k)``, and
    calls ``_serve_start()`` in its constructor."""

    def _serve_start(self) -> None:
        self.create_service(Trigger, topics.START, self._on_start)

    def _on_start(self, request, response):
        with self._lock:
            if self.step >= 0:
                response.success, response.message = False, f"already running ({self.step})"
                return response
            self.started.set()
            self._publish(0)
        response.success, response.message = True, f"{self.get_name()} started"
        return response


class StandInPlant(StartOnce, Node):
    """Lockstep plant: ``/clock`` + ``coquad/state`` out, ``agent_j/cmd`` in; it honours the
    recorder's back-pressure (``coquad/record_progress``, ``RECORD_WINDOW_STEPS``) as the sim
    does, so that the record of a lockstep run on it is complete too."""

    RECORD_WINDOW_STEPS = 50

    def __init__(self, model: VehicleModel, duration_s: float,
                 control_rate_hz: float = DEFAULT_CONTROL_RATE_HZ, **kwargs):
        super().__init__("hardware_plant", **kwargs)
        self.body = RigidBody(model)
        self.n = model.n_agents
        self.rate_hz = control_rate_hz
        self.final_step = round(duration_s * control_rate_hz)
        self.step = -1                      # no state published yet
        self.commands = np.zeros((self.n, 4))
        self._have = [False] * self.n
        self.commands_received = 0
        self.finished = threading.Event()
        self.started = threading.Event()
        self.max_abs_state = 0.0
        self.last_state = np.zeros(15)
        self._lock = threading.Lock()
        self._out = StepPublisher(self, control_rate_hz)
        for j in range(self.n):
            self.create_subscription(AgentCommand, topics.agent_command(j + 1),
                                     partial(self._on_command, j), qos.CONTROL)
        self._serve_start()
        self._recorded = -1
        self._held = False
        self._progress = self.create_subscription(RecordProgress, topics.RECORD_PROGRESS,
                                                  self._on_progress, qos.CONTROL)

    def _may_publish(self, k: int) -> bool:
        return (self._progress.get_publisher_count() == 0
                or k - self._recorded <= self.RECORD_WINDOW_STEPS)

    def _on_progress(self, msg: RecordProgress) -> None:
        with self._lock:
            self._recorded = max(self._recorded, int(msg.step))
            if self._held and self._may_publish(self.step + 1):
                self._held = False
                self._publish(self.step + 1)


    def _on_command(self, j: int, msg: AgentCommand) -> None:
        with self._lock:
            if msg.step != self.step or self._have[j] or self.finished.is_set():
                return
            self.commands_received += 1
            self.commands[j] = (msg.thrust_n, msg.moment_x_nm, msg.moment_y_nm,
                                msg.moment_z_nm)
            self._have[j] = True
            if all(self._have):
                self.body.advance(self.commands, 1.0 / self.rate_hz)
                if self._may_publish(self.step + 1):
                    self._publish(self.step + 1)
                else:
                    self._held = True

    def _publish(self, k: int) -> None:
        self.step = k
        self._have = [False] * self.n
        x = self.body.state()
        self.last_state = x
        self.max_abs_state = max(self.max_abs_state, float(np.max(np.abs(x))))
        self._out.publish(k, x)
        if k >= self.final_step:
            self.finished.set()


class StandInController(Node):
    """PD around the reference (with feed-forward), from the contract's step protocol."""

    def __init__(self, model: VehicleModel, **kwargs):
        super().__init__("my_controller", **kwargs)
        self.mass_kg = model.mass.mass_kg
        self.g = model.vehicle.gravity_m_s2
        self.inertia = model.principal_inertia_kg_m2
        omega = np.array([12.0, 12.0, 4.0])          # attitude bandwidth [rad/s]
        self.kp_att, self.kd_att = omega ** 2, 2.0 * 0.9 * omega
        self.kp_z, self.kd_z = 9.0, 6.0              # altitude: omega 3 rad/s, zeta 1
        self.refs: dict[int, AttitudeReference] = {}
        self.pending: SystemState | None = None
        self.answered = 0
        self.with_reference = 0
        self._pub = self.create_publisher(SystemCommand, topics.SYSTEM_COMMAND, qos.CONTROL)
        self.create_subscription(SystemState, topics.STATE, self._on_state, qos.CONTROL)
        self.create_subscription(AttitudeReference, topics.REFERENCE, self._on_ref, qos.CONTROL)

    def _on_ref(self, msg: AttitudeReference) -> None:
        self.refs[msg.step] = msg
        for old in [k for k in self.refs if k < msg.step - 20]:
            del self.refs[old]
        if self.pending is not None and msg.step >= self.pending.step - 1:
            state, self.pending = self.pending, None
            self._answer(state, self.refs.get(state.step - 1, msg))

    def _on_state(self, msg: SystemState) -> None:
        if msg.step == 0:
            self._answer(msg, None)        # no state before it, no reference: zero thrust
        elif self.refs and max(self.refs) >= msg.step - 1:
            self._answer(msg, self.refs.get(msg.step - 1, self.refs[max(self.refs)]))
        else:
            # reference k-1 still on its way (the first ones too: guidance's writer may match
            # this reader after the sim started), as the contract's controller waits
            self.pending = msg

    def _answer(self, s: SystemState, ref: AttitudeReference | None) -> None:
        cmd = SystemCommand()
        cmd.header.stamp = s.header.stamp
        cmd.header.frame_id = topics.BODY_FRAME_FRD
        cmd.step = s.step
        if ref is not None:
            self.with_reference += 1
            e = np.asarray(s.euler_rad) - np.asarray(ref.euler_rad)
            e[2] = math.remainder(e[2], 2.0 * math.pi)
            ed = np.asarray(s.euler_rate_rad_s) - np.asarray(ref.euler_rate_rad_s)
            acc = np.asarray(ref.euler_accel_rad_s2) - self.kp_att * e - self.kd_att * ed
            ez = s.position_ned_m[2] - ref.z_ned_m
            ezd = s.velocity_ned_m_s[2] - ref.z_rate_ned_m_s
            tilt = max(math.cos(s.euler_rad[0]) * math.cos(s.euler_rad[1]), 0.5)
            thrust = self.mass_kg * (self.g - ref.z_accel_ned_m_s2 + self.kp_z * ez
                                     + self.kd_z * ezd) / tilt
            cmd.thrust_n = max(0.0, float(thrust))
            cmd.moment_frd_nm = (self.inertia * acc).tolist()
        self._pub.publish(cmd)
        self.answered += 1
