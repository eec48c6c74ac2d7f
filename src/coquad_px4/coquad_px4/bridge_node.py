"""``px4_bridge`` node: one per agent, in its vehicle's namespace ``px4_n``.

Thin: ``Px4Allocation`` (``normalisation.py``) turns the eq. 21 command of ``agent_j/cmd``
into PX4's normalised thrust and torque setpoints, ``OffboardSequencer`` (``offboard.py``)
decides when the heartbeat flows and which VehicleCommand to send, ``px4_to_rep103``
(``odometry.py``) converts PX4's odometry, ``messages_ros.py`` builds the messages and the
status, ``ToPx4`` writes to PX4. This node keeps the clocks and the counters. Setpoints carry
``timestamp_sample`` = the command's ``header.stamp`` (the state it answers) in microseconds.
PX4's topic names and message versions are those of ``px4_release`` (``releases.py``).
As its agent's driver it publishes ``agent_j/status`` (``health.py``: from VehicleStatus and
its own command watchdog) on change and every ``status_period_s``.
"""

from __future__ import annotations

import math

from nav_msgs.msg import Odometry
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from std_srvs.srv import Trigger

from coquad_interfaces.msg import AgentCommand, AgentStatus
from coquad_model.model import VehicleModel
from coquad_model.stamps import time_ns
from coquad_px4 import qos_ros, releases
from coquad_px4 import topics as px4_topics
from coquad_px4.config import BRIDGE_PARAMETERS, bridge_config
from coquad_px4.health import ReportClock, px4_report
from coquad_px4.messages_ros import ToPx4, bridge_status, px4_class, px4_odometry
from coquad_px4.normalisation import Px4Allocation
from coquad_px4.odometry import OdometryError
from coquad_px4.offboard import OffboardSequencer, Phase
from coquad_ros import qos, topics
from coquad_ros.conversions import fill_agent_status, new_agent_status
from coquad_ros.diagnostics import DiagnosticsPublisher
from coquad_ros.node_main import node_main
from coquad_ros.parameters import declare_specs, declare_vehicle
from coquad_ros.writer_gate import WriterGate, msg_step, with_values

STATUS_TOPICS = releases.status_topics()      # every line's: the hint's evidence


class Px4BridgeNode(Node):
    """agent_j/cmd -> fmu/in/* of one PX4; fmu/out/* -> agent_j/odometry, agent_j/status and
    diagnostics."""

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
        j, px4 = cfg.agent_index, cfg.release
        self.counters = dict(commands=0, clamped=0, invalid=0, heartbeats=0, status_in=0,
                             odometry_in=0, odometry_invalid=0, vehicle_commands=0)
        self._to_px4 = ToPx4(self, px4)
        self._pub_odom = self.create_publisher(
            Odometry, cfg.graph_topic(topics.agent_odometry(j)), qos.CONTROL)
        self._diagnostics = DiagnosticsPublisher(self, cfg.graph_topic(topics.DIAGNOSTICS))
        self._pub_status = self.create_publisher(
            AgentStatus, cfg.graph_topic(topics.agent_status(j)), qos.AGENT_STATUS)
        self._status_msg, self._report_clock = new_agent_status(j), ReportClock(
            cfg.status_period_s)
        self._px4_failsafe, self._step = False, 0     # VehicleStatus.failsafe, newest command
        # the vehicle flies the allocator's commands only (or those of the one node replacing it)
        self.writers = WriterGate(self, cfg.graph_namespace)
        cmd_topic = cfg.graph_topic(topics.agent_command(j))
        self.create_subscription(AgentCommand, cmd_topic,
                                 self.writers.wrap(cmd_topic, self._on_command, msg_step),
                                 qos.CONTROL)
        for base, handler in ((px4_topics.VEHICLE_STATUS, self._on_status),
                              (px4_topics.VEHICLE_COMMAND_ACK, self._on_ack),
                              (px4_topics.VEHICLE_ODOMETRY, self._on_odom)):
            t = px4.topic(base)
            self.create_subscription(px4_class(t), t.name, handler, qos_ros.FROM_PX4)
        for name, handler in (("~/engage", self.seq.request_engage),
                              ("~/land", self.seq.request_land),
                              ("~/disarm", self.seq.request_disarm)):
            self.create_service(Trigger, name, self._trigger(handler))
        self.create_timer(1.0 / cfg.heartbeat_rate_hz, self._tick, clock=self._steady)
        self.create_timer(cfg.diagnostics_period_s, self._publish_diagnostics,
                          clock=self._steady)
        if cfg.arm:
            self.seq.request_engage()
        self.get_logger().info(cfg.describe(self.alloc.scale, self.get_namespace()))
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
        self._step = msg.step
        self.counters["commands"] += 1
        self.counters["clamped"] += out.clamped
        self._to_px4.set(time_ns(msg.header.stamp) // 1000, out)
        self.seq.on_command(self._now_node_s(), self._now_wall_s())
        if self.seq.phase in (Phase.IDLE, Phase.SETTING_OFFBOARD, Phase.ARMING, Phase.ACTIVE):
            self._to_px4.publish(self.get_clock().now().nanoseconds // 1000)

    def _tick(self) -> None:
        actions = self.seq.tick(self._now_wall_s(), self._now_node_s())
        if actions.heartbeat:
            self._to_px4.heartbeat(self.get_clock().now().nanoseconds // 1000)
            self.counters["heartbeats"] += 1
        for c in actions.commands:
            self._send(c)
        if self.seq.phase is Phase.FAILED and self.seq.error != getattr(self, "_logged", ""):
            self._logged = self.seq.error
            self.get_logger().error(self.seq.error)
        self._report()

    def _report(self) -> None:
        r = px4_report(self.config.agent_index, self._step, self.seq, self._px4_failsafe)
        if self._report_clock.due(r, self._now_wall_s()):
            m = self._status_msg
            m.header.stamp = self.get_clock().now().to_msg()
            self._pub_status.publish(fill_agent_status(m, r))

    def _send(self, c) -> None:
        cmd = self._to_px4.command(c, self.get_clock().now().nanoseconds // 1000, self.config)
        self.counters["vehicle_commands"] += 1
        self.get_logger().info(f"VehicleCommand {c.command} ({c.param1}, {c.param2}) -> "
                               f"system {cmd.target_system} ({self.seq.phase.value})")

    def _on_status(self, msg) -> None:
        self.counters["status_in"] += 1
        before = self.seq.phase
        self._px4_failsafe = msg.failsafe
        self.seq.on_status(msg.nav_state, msg.arming_state)
        if self.seq.phase is not before:
            self.get_logger().info(f"phase {before.value} -> {self.seq.phase.value}")

    def _on_ack(self, msg) -> None:
        self.seq.on_ack(self._now_wall_s(), msg.command, msg.result)

    def _on_odom(self, msg) -> None:
        self.counters["odometry_in"] += 1
        try:
            out, referenced = px4_odometry(msg, self.config, self.get_clock().now().nanoseconds)
        except OdometryError as exc:
            self.counters["odometry_invalid"] += 1
            self.get_logger().warn(f"vehicle_odometry not converted: {exc}",
                                   throttle_duration_sec=2.0)
            return
        if not referenced:
            self.get_logger().warn(
                "vehicle_odometry in PX4's FRD world frame (no heading reference): its axes "
                "are not the other vehicles', and the estimator fuses every agent in one "
                "world frame", throttle_duration_sec=10.0)
        self._pub_odom.publish(out)

    def _publish_diagnostics(self) -> None:
        hint = "" if self.counters["status_in"] else releases.line_hint(
            self.config.px4_release, {t: self.count_publishers(t) for t in STATUS_TOPICS})
        if hint:
            self.get_logger().error(hint, throttle_duration_sec=10.0)
        self._diagnostics.publish(with_values(
            bridge_status(self.seq, self.config, self.counters, hint), self.writers))


main = node_main(Px4BridgeNode)

if __name__ == "__main__":
    raise SystemExit(main())
