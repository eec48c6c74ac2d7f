"""``px4_bridge`` node: one per agent, in its vehicle's namespace ``px4_n``.

Thin: ``Px4Allocation`` (``normalisation.py``) turns the eq. 21 command of ``agent_j/cmd``
into PX4's normalised thrust and torque setpoints, ``OffboardSequencer`` (``offboard.py``)
decides when the heartbeat flows and which VehicleCommand to send, ``px4_to_rep103``
(``odometry.py``) converts PX4's odometry. This node converts messages, keeps the clocks and
reports counters in ``/diagnostics``. Setpoints carry ``timestamp_sample`` = the command's
``header.stamp`` (the state it answers) in microseconds.
"""

from __future__ import annotations

import math

from diagnostic_msgs.msg import DiagnosticArray
from nav_msgs.msg import Odometry
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from std_srvs.srv import Trigger

from coquad_interfaces.msg import AgentCommand
from coquad_model.model import VehicleModel
from coquad_px4 import px4_qos
from coquad_px4 import topics as px4_topics
from coquad_px4.config import BRIDGE_PARAMETERS, bridge_config
from coquad_px4.normalisation import Px4Allocation
from coquad_px4.odometry import OdometryError, px4_stamp_ns, px4_to_rep103
from coquad_px4.offboard import OffboardSequencer, Phase
from coquad_ros import diagnostics as diag
from coquad_ros import qos, topics
from coquad_ros.node_main import run_node
from coquad_ros.parameters import declare_specs, declare_vehicle
from px4_msgs.msg import (
    OffboardControlMode,
    VehicleCommand,
    VehicleCommandAck,
    VehicleOdometry,
    VehicleStatus,
    VehicleThrustSetpoint,
    VehicleTorqueSetpoint,
)


class Px4BridgeNode(Node):
    """agent_j/cmd -> fmu/in/* of one PX4; fmu/out/* -> agent_j/odometry and diagnostics."""

    def __init__(self, **kwargs) -> None:
        super().__init__("px4_bridge", **kwargs)
        self.model = VehicleModel.from_description(declare_vehicle(self))
        values = declare_specs(self, BRIDGE_PARAMETERS)
        self.config = cfg = bridge_config(values, self.model.vehicle.quad)
        if cfg.agent_index > self.model.n_agents:
            raise ValueError(f"agent_index: {cfg.agent_index} > {self.model.n_agents} agents")
        self.alloc = Px4Allocation(cfg.geometry)
        self.seq = OffboardSequencer(cfg.sequencer)
        self._steady = Clock(clock_type=ClockType.STEADY_TIME)
        j = cfg.agent_index
        self._thrust = VehicleThrustSetpoint()
        self._torque = VehicleTorqueSetpoint()
        self._have_setpoint = False
        self.counters = dict(commands=0, clamped=0, invalid=0, heartbeats=0,
                             odometry_in=0, odometry_invalid=0, vehicle_commands=0)
        self._pub_mode = self.create_publisher(OffboardControlMode,
                                               px4_topics.OFFBOARD_CONTROL_MODE, px4_qos.TO_PX4)
        self._pub_thrust = self.create_publisher(VehicleThrustSetpoint,
                                                 px4_topics.THRUST_SETPOINT, px4_qos.TO_PX4)
        self._pub_torque = self.create_publisher(VehicleTorqueSetpoint,
                                                 px4_topics.TORQUE_SETPOINT, px4_qos.TO_PX4)
        self._pub_cmd = self.create_publisher(VehicleCommand, px4_topics.VEHICLE_COMMAND,
                                              px4_qos.TO_PX4)
        self._pub_odom = self.create_publisher(
            Odometry, cfg.graph_topic(topics.agent_odometry(j)), qos.CONTROL)
        self._pub_diag = self.create_publisher(
            DiagnosticArray, cfg.graph_topic(topics.DIAGNOSTICS), qos.TELEMETRY)
        self.create_subscription(AgentCommand, cfg.graph_topic(topics.agent_command(j)),
                                 self._on_command, qos.CONTROL)
        self.create_subscription(VehicleStatus, cfg.status_topic, self._on_status,
                                 px4_qos.FROM_PX4)
        self.create_subscription(VehicleCommandAck, px4_topics.VEHICLE_COMMAND_ACK,
                                 self._on_ack, px4_qos.FROM_PX4)
        self.create_subscription(VehicleOdometry, px4_topics.VEHICLE_ODOMETRY, self._on_odom,
                                 px4_qos.FROM_PX4)
        for name, handler in (("~/engage", self.seq.request_engage),
                              ("~/land", self.seq.request_land),
                              ("~/disarm", self.seq.request_disarm)):
            self.create_service(Trigger, name, self._trigger(handler))
        self.create_timer(1.0 / cfg.heartbeat_rate_hz, self._tick, clock=self._steady)
        self.create_timer(cfg.diagnostics_period_s, self._publish_diagnostics,
                          clock=self._steady)
        if cfg.arm:
            self.seq.request_engage()
        s = self.alloc.scale
        self.get_logger().info(
            f"agent_{j} -> PX4 system {cfg.sequencer.target_system} in "
            f"{self.get_namespace()}; CA_ROTORn_* "
            f"{'from vehicle.quad' if cfg.geometry_from_vehicle else 'configured, checked'}; "
            f"scale roll/pitch {s[0]:.5g} 1/(N m), yaw {s[2]:.5g} 1/(N m), thrust {s[5]:.5g} 1/N;"
            f" {'arming once the heartbeat flows' if cfg.arm else 'not arming (~/engage)'}")
        if self.get_parameter("use_sim_time").value:
            self.get_logger().warning("use_sim_time is true: the command watchdog runs on /clock "
                                   "(right for the lockstep graph; on a real vehicle set "
                                   "use_sim_time false)")

    def _trigger(self, handler):
        def serve(request, response):
            response.message = handler()
            response.success = not response.message.startswith("not ")
            self.get_logger().info(f"service: {response.message}")
            return response
        return serve

    def _now_node_s(self) -> float:
        return self.get_clock().now().nanoseconds * 1e-9

    def _now_wall_s(self) -> float:
        return self._steady.now().nanoseconds * 1e-9

    def _on_command(self, msg: AgentCommand) -> None:
        values = (msg.thrust_n, msg.moment_x_nm, msg.moment_y_nm, msg.moment_z_nm)
        if not all(map(math.isfinite, values)):
            self.counters["invalid"] += 1
            self.get_logger().error(f"non-finite agent command at step {msg.step}: ignored",
                                    throttle_duration_sec=2.0)
            return
        out = self.alloc.normalise(msg.thrust_n, values[1:])
        self.counters["commands"] += 1
        self.counters["clamped"] += out.clamped
        stamp_us = (msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec) // 1000
        self._thrust.timestamp_sample = self._torque.timestamp_sample = stamp_us
        self._thrust.xyz = out.thrust_frd.tolist()
        self._torque.xyz = out.torque_frd.tolist()
        self._have_setpoint = True
        self.seq.on_command(self._now_node_s(), self._now_wall_s())
        if self.seq.phase in (Phase.IDLE, Phase.SETTING_OFFBOARD, Phase.ARMING, Phase.ACTIVE):
            self._publish_setpoints()

    def _publish_setpoints(self) -> None:
        now_us = self.get_clock().now().nanoseconds // 1000
        self._thrust.timestamp = self._torque.timestamp = now_us
        self._pub_thrust.publish(self._thrust)
        self._pub_torque.publish(self._torque)

    def _tick(self) -> None:
        actions = self.seq.tick(self._now_wall_s(), self._now_node_s())
        if actions.heartbeat:
            mode = OffboardControlMode()
            mode.timestamp = self.get_clock().now().nanoseconds // 1000
            mode.thrust_and_torque = True
            self._pub_mode.publish(mode)
            self.counters["heartbeats"] += 1
            if self._have_setpoint:
                self._publish_setpoints()
        for c in actions.commands:
            self._send(c)
        if self.seq.phase is Phase.FAILED and self.seq.error != getattr(self, "_logged", ""):
            self._logged = self.seq.error
            self.get_logger().error(self.seq.error)

    def _send(self, c) -> None:
        cmd = VehicleCommand()
        cmd.timestamp = self.get_clock().now().nanoseconds // 1000
        cmd.command, cmd.param1, cmd.param2 = c.command, float(c.param1), float(c.param2)
        cmd.target_system = self.config.sequencer.target_system
        cmd.target_component = 1
        cmd.source_system = self.config.source_system
        cmd.source_component = self.config.source_component
        cmd.from_external = True
        self._pub_cmd.publish(cmd)
        self.counters["vehicle_commands"] += 1
        self.get_logger().info(f"VehicleCommand {c.command} ({c.param1}, {c.param2}) -> "
                               f"system {cmd.target_system} ({self.seq.phase.value})")

    def _on_status(self, msg: VehicleStatus) -> None:
        before = self.seq.phase
        self.seq.on_status(msg.nav_state, msg.arming_state)
        if self.seq.phase is not before:
            self.get_logger().info(f"phase {before.value} -> {self.seq.phase.value}")

    def _on_ack(self, msg: VehicleCommandAck) -> None:
        self.seq.on_ack(self._now_wall_s(), msg.command, msg.result)

    def _on_odom(self, msg: VehicleOdometry) -> None:
        self.counters["odometry_in"] += 1
        try:
            o = px4_to_rep103(msg.pose_frame, msg.position, msg.q, msg.velocity_frame,
                              msg.velocity, msg.angular_velocity, msg.position_variance,
                              msg.orientation_variance, msg.velocity_variance)
        except OdometryError as exc:
            self.counters["odometry_invalid"] += 1
            self.get_logger().warn(f"vehicle_odometry not converted: {exc}",
                                   throttle_duration_sec=2.0)
            return
        if not o.heading_referenced:
            self.get_logger().warn(
                "vehicle_odometry in PX4's FRD world frame (no heading reference): its axes "
                "are not the other vehicles', and the estimator fuses every agent in one "
                "world frame", throttle_duration_sec=10.0)
        out = Odometry()
        if self.config.odometry_stamp == "px4":
            sec, nsec = divmod(px4_stamp_ns(msg.timestamp_sample, msg.timestamp), 10**9)
            out.header.stamp.sec, out.header.stamp.nanosec = sec, nsec
        else:
            out.header.stamp = self.get_clock().now().to_msg()
        out.header.frame_id = topics.WORLD_FRAME_ENU
        out.child_frame_id = topics.agent_flu_frame(self.config.agent_index)
        p, q = out.pose.pose.position, out.pose.pose.orientation
        p.x, p.y, p.z = o.position_enu_m.tolist()
        q.w, q.x, q.y, q.z = o.q_enu_flu.tolist()
        t = out.twist.twist
        t.linear.x, t.linear.y, t.linear.z = o.velocity_flu_m_s.tolist()
        t.angular.x, t.angular.y, t.angular.z = o.angular_velocity_flu_rad_s.tolist()
        out.pose.covariance = o.pose_covariance.ravel().tolist()
        out.twist.covariance = o.twist_covariance.ravel().tolist()
        self._pub_odom.publish(out)

    def _publish_diagnostics(self) -> None:
        s = self.seq
        if s.phase is Phase.FAILED:
            level, message = diag.ERROR, s.error
        elif s.watchdog_trips or self.counters["clamped"] or self.counters["invalid"]:
            level, message = diag.WARN, f"{s.phase.value} (see counters)"
        else:
            level, message = diag.OK, s.phase.value
        kv = {"phase": s.phase.value, "target_system": self.config.sequencer.target_system,
              "nav_state": s.nav_state, "arming_state": s.arming_state,
              "watchdog_trips": s.watchdog_trips, "failsafe_actions": s.failsafe_actions,
              "ack_timeouts": s.ack_timeouts, "rejections": s.rejections, **self.counters}
        arr = diag.status_array(f"px4_bridge: agent_{self.config.agent_index}", level,
                                message, kv.items())
        arr.header.stamp = self.get_clock().now().to_msg()
        self._pub_diag.publish(arr)


def main(args: list[str] | None = None) -> int:
    return run_node(Px4BridgeNode, args)


if __name__ == "__main__":
    raise SystemExit(main())
