"""A plant that speaks PX4 on the vehicle side: N stand-in PX4s on one rigid system.

For tests without PX4 (there is none here). It replaces the ``sim`` (``--without sim``):

* per vehicle n (namespace ``px4_n``, MAV_SYS_ID n + 1): a ``StandInCommander`` (written from
  PX4's documentation) behind PX4's topics and QoS as the release line ``px4_release`` names
  and defines them (``coquad_px4.releases``): reads ``fmu/in/offboard_control_mode``,
  ``vehicle_thrust_setpoint``, ``vehicle_torque_setpoint``, ``vehicle_command``; writes
  ``fmu/out/vehicle_command_ack``, ``vehicle_status`` (v1.16 and later:
  ``vehicle_status_v1``), ``vehicle_odometry`` (NED / FRD);
* the vehicle side of the coquad contract: ``/clock``, ``coquad/state`` (or, with
  ``estimator`` true, ``coquad/ground_truth``: the estimator then flies on the bridges'
  odometry), ``coquad/start``;
* physics: each vehicle's setpoints through PX4's allocation (``Px4Allocation``: ``u = M_n c``
  clipped to [0, 1], rotor thrust ``CT u``) to squared rotor speeds, then the same rigid
  body as ``standins.StandInPlant`` (``RigidBody``: eq. 21, eq. 14, ground).

Stepping: lockstep like the sim, the setpoints of state k being recognised by their
``timestamp_sample`` (= t_k in us, set by the bridge). The plant holds state 0 until every
vehicle is armed in offboard (``hold_until_armed``; the real procedure: arm, then fly the
mission), so the arming sequence, which runs on the wall clock, costs no simulated time;
meanwhile a vehicle whose bridge has not been heard from gets state 0's odometry again every
``ODOMETRY_RESEND_S`` (PX4 streams it; one best-effort sample can miss a late reader). A
vehicle that is not flying offboard (disarmed, landing) is not waited for.
"""

from __future__ import annotations

from functools import partial
import threading

import numpy as np
from rclpy.clock import Clock as RosClock
from rclpy.clock import ClockType
from rclpy.node import Node

from coquad_model.model import VehicleModel
from coquad_model.params import DEFAULT_CONTROL_RATE_HZ
from coquad_model.rotations import quat_from_matrix, rot_z
from coquad_px4 import qos_ros
from coquad_px4 import topics as px4_topics
from coquad_px4.messages_ros import px4_class
from coquad_px4.normalisation import Px4Allocation, geometry_from_quadrotor
from coquad_px4.releases import DEFAULT_LINE, release
from coquad_ros import topics
from coquad_testing.px4_commander import StandInCommander
from coquad_testing.standins import RigidBody, StartOnce, StepPublisher

#: [s] held at state 0, a vehicle whose bridge has not answered gets state 0's odometry again
ODOMETRY_RESEND_S = 0.5


class _Vehicle:
    def __init__(self, n: int, node: Node, px4):
        self.n = n
        self.cmdr = StandInCommander(system_id=n + 1)
        self.ns = ns = px4_topics.vehicle_namespace(n)
        self.ack_pub, self.status_pub, self.odom_pub = (
            node.create_publisher(px4_class(t), f"{ns}/{t.name}", qos_ros.PX4_WRITER)
            for t in map(px4.topic, (px4_topics.VEHICLE_COMMAND_ACK, px4_topics.VEHICLE_STATUS,
                                     px4_topics.VEHICLE_ODOMETRY)))
        self.thrust_us: int | None = None
        self.torque_us: int | None = None
        self.last_status: tuple | None = None
        self.land_commanded = threading.Event()      # a NAV_LAND was accepted
        self.odometry_sent_s = 0.0                   # [s] steady clock, the last odometry


class Px4StandInPlant(StartOnce, Node):
    """Lockstep plant behind N stand-in PX4s (see the module docstring)."""

    def __init__(self, model: VehicleModel, duration_s: float,
                 control_rate_hz: float = DEFAULT_CONTROL_RATE_HZ,
                 lockstep_timeout_s: float = 2.0, hold_until_armed: bool = True,
                 estimator: bool = False, px4_release: str = DEFAULT_LINE, **kwargs):
        super().__init__("px4_standin_plant", **kwargs)
        self.release = px4 = release(px4_release)
        self.model = model
        self.body = RigidBody(model)
        self.alloc = Px4Allocation(geometry_from_quadrotor(model.vehicle.quad))
        self.b = model.vehicle.quad.thrust_coeff_n_s2
        self.rate_hz = control_rate_hz
        self.final_step = round(duration_s * control_rate_hz)
        self.lockstep_timeout_s = lockstep_timeout_s
        self.hold_until_armed = hold_until_armed
        self.land_thrust_n = 0.95 * model.weight_n / model.n_agents
        self.step = -1
        self.started = threading.Event()
        self.finished = threading.Event()
        self.offboard_at_finish: list[bool] = []
        self.all_armed = threading.Event()
        self.last_state = np.zeros(15)
        self.lockstep_timeouts = 0
        self.steps_with_setpoints = 0
        self._wait_since = 0.0
        self._lock = threading.RLock()
        self._steady = RosClock(clock_type=ClockType.STEADY_TIME)
        self.vehicles = [_Vehicle(n, self, px4) for n in range(1, model.n_agents + 1)]
        for v in self.vehicles:
            for base, handler in ((px4_topics.OFFBOARD_CONTROL_MODE, self._on_mode),
                                  (px4_topics.THRUST_SETPOINT, self._on_thrust),
                                  (px4_topics.TORQUE_SETPOINT, self._on_torque),
                                  (px4_topics.VEHICLE_COMMAND, self._on_command)):
                t = px4.topic(base)
                self.create_subscription(px4_class(t), f"{v.ns}/{t.name}",
                                         partial(handler, v), qos_ros.PX4_READER)
        self._out = StepPublisher(self, control_rate_hz,
                                  topics.GROUND_TRUTH if estimator else topics.STATE)
        self._serve_start()
        self.create_timer(0.05, self._tick, clock=self._steady)

    def _wall(self) -> float:
        return self._steady.now().nanoseconds * 1e-9

    def _t_us(self, k: int) -> int:
        return round(k * 1e6 / self.rate_hz)

    # ---- PX4 side -------------------------------------------------------------------------
    def _on_mode(self, v: _Vehicle, msg) -> None:
        with self._lock:
            v.cmdr.on_heartbeat(self._wall(), msg.thrust_and_torque)

    def _on_thrust(self, v: _Vehicle, msg) -> None:
        with self._lock:
            v.cmdr.on_setpoint(thrust=msg.xyz)
            v.thrust_us = msg.timestamp_sample
            self._maybe_advance()

    def _on_torque(self, v: _Vehicle, msg) -> None:
        with self._lock:
            v.cmdr.on_setpoint(torque=msg.xyz)
            v.torque_us = msg.timestamp_sample
            self._maybe_advance()

    def _on_command(self, v: _Vehicle, msg) -> None:
        with self._lock:
            result = v.cmdr.on_command(self._wall(), msg.command, msg.param1, msg.param2,
                                       msg.target_system)
            if result is not None:
                ack = v.ack_pub.msg_type(command=msg.command, result=result,
                                        target_system=msg.source_system,
                                        target_component=msg.source_component,
                                        from_external=False)
                ack.timestamp = self._t_us(max(self.step, 0))
                v.ack_pub.publish(ack)
                if msg.command == msg.VEHICLE_CMD_NAV_LAND and result == 0:
                    v.land_commanded.set()
            self._publish_status(v, force=True)

    def _publish_status(self, v: _Vehicle, force: bool = False) -> None:
        key = (v.cmdr.nav_state, v.cmdr.arming_state)
        if not force and key == v.last_status:
            return
        v.last_status = key
        status = v.status_pub.msg_type     # the line's VehicleStatus (v1.15: VehicleStatusV0)
        s = status(nav_state=v.cmdr.nav_state, nav_state_user_intention=v.cmdr.nav_state,
                   arming_state=v.cmdr.arming_state, system_id=v.cmdr.system_id,
                   component_id=1, vehicle_type=status.VEHICLE_TYPE_ROTARY_WING,
                   pre_flight_checks_pass=True)
        s.timestamp = self._t_us(max(self.step, 0))
        v.status_pub.publish(s)

    def _tick(self) -> None:
        with self._lock:
            now = self._wall()
            for i, v in enumerate(self.vehicles):
                v.cmdr.tick(now)
                self._publish_status(v, force=(i == 0 and self.step % 50 == 0))
                if (self.step == 0 and not v.cmdr.heard
                        and now - v.odometry_sent_s > ODOMETRY_RESEND_S):
                    # held at state 0 and not heard from: its bridge may have matched the
                    # odometry writer after state 0's one best-effort sample (a real PX4
                    # streams it), and would never answer
                    self._publish_odometry(v, self._t_us(0))
            if all(v.cmdr.flying_offboard for v in self.vehicles):
                self.all_armed.set()
            self._maybe_advance()

    # ---- coquad side ------------------------------------------------------------------------
    def _maybe_advance(self) -> None:
        if self.step < 0 or self.finished.is_set():
            return
        if self.hold_until_armed and self.step == 0 and not self.all_armed.is_set():
            self._wait_since = self._wall()
            return
        t_us = self._t_us(self.step)
        waiting = [v for v in self.vehicles if v.cmdr.flying_offboard
                   and (v.thrust_us != t_us or v.torque_us != t_us)]
        if waiting:
            if self._wall() - self._wait_since < self.lockstep_timeout_s:
                return
            self.lockstep_timeouts += 1
            self.get_logger().warn(f"step {self.step}: no setpoints from "
                                   f"{[f'px4_{v.n}' for v in waiting]} in "
                                   f"{self.lockstep_timeout_s} s; holding their last ones")
        else:
            self.steps_with_setpoints += 1
        u = np.array([self._agent_command(v) for v in self.vehicles])
        self.body.advance(u, 1.0 / self.rate_hz)
        landed = self.body.p[2] >= 0.0
        for v in self.vehicles:
            v.cmdr.on_ground(landed)
        self._publish(self.step + 1)

    def _agent_command(self, v: _Vehicle) -> np.ndarray:
        """The agent 4-vector the rotors produce for what this PX4 applies."""
        mode = v.cmdr.applied()
        if mode == "off":
            return np.zeros(4)
        if mode == "land":
            return np.array([self.land_thrust_n, 0.0, 0.0, 0.0])
        rotor_thrust_n = self.alloc.rotor_thrusts_n(v.cmdr.thrust_frd, v.cmdr.torque_frd)
        return self.model.rotor_matrix @ (rotor_thrust_n / self.b)

    def _publish(self, k: int) -> None:
        self.step = k
        self._wait_since = self._wall()
        x = self.body.state()
        self.last_state = x
        self._out.publish(k, x)
        for v in self.vehicles:
            self._publish_odometry(v, self._t_us(k))
        if k >= self.final_step:
            #: each vehicle in offboard when the mission's last state went out
            self.offboard_at_finish = [v.cmdr.flying_offboard for v in self.vehicles]
            self.finished.set()

    def _publish_odometry(self, v: _Vehicle, t_us: int) -> None:
        """Vehicle n's own pose: agent frame FRD at its place on the rigid system, NED."""
        j = v.n - 1
        r = np.asarray(self.model.mass.agent_positions_m[j], float)   # from the system CG
        psi = self.model.vehicle.agents[j].yaw_rad
        R = self.body.R
        r_agent = R @ rot_z(psi)
        odometry = v.odom_pub.msg_type
        o = odometry(pose_frame=odometry.POSE_FRAME_NED,
                     velocity_frame=odometry.VELOCITY_FRAME_NED)
        o.timestamp = o.timestamp_sample = t_us
        o.position = (self.body.p + R @ r).tolist()
        o.q = quat_from_matrix(r_agent).tolist()
        o.velocity = (self.body.v + R @ np.cross(self.body.w, r)).tolist()
        o.angular_velocity = (rot_z(psi).T @ self.body.w).tolist()
        o.position_variance = o.orientation_variance = o.velocity_variance = [1e-4] * 3
        v.odom_pub.publish(o)
        v.odometry_sent_s = self._wall()
