"""The ``sim`` node: the plant of the coquad graph, owner of ``/clock`` (docs/interfaces.md).

Thin: messages in -> arrays -> ``Plant`` / ``CommandWatchdog`` / ``StepBarrier`` -> messages
out. Lockstep has no step timer: the callback that completes step k integrates and publishes
k+1. A slow wall timer only checks the lockstep timeout, autostart and idle diagnostics.
"""

from __future__ import annotations

from dataclasses import replace
from functools import partial
import time

from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import Vector3Stamped
from nav_msgs.msg import Odometry
from rcl_interfaces.msg import SetParametersResult
from rclpy.node import Node
from rosgraph_msgs.msg import Clock
from std_srvs.srv import Trigger
from visualization_msgs.msg import Marker, MarkerArray

from coquad_interfaces.msg import AgentCommand, RecordProgress, SystemState
from coquad_interfaces.srv import NodeEvent
from coquad_model import layout as ly
from coquad_model.model import VehicleModel
from coquad_model.params import vehicle_from_parameters
from coquad_model.rotations import quat_from_euler
from coquad_ros import qos, topics
from coquad_ros.conversions import fill_state
from coquad_ros.node_main import run_node
from coquad_ros.parameters import declare_specs
from coquad_sim import telemetry
from coquad_sim.config import (
    SIM_DYNAMIC_PARAMETERS,
    SIM_NODE_PARAMETERS,
    configs_from_parameters,
)
from coquad_sim.lockstep import Arrival, LostPacer, RealtimeArrivals, RecordGate, StepBarrier
from coquad_sim.mismatch import describe, truth_vehicle
from coquad_sim.plant import Plant
from coquad_sim.sensors_node import SimSensors
from coquad_sim.supervision_node import SimSupervision
from coquad_sim.watchdog import CommandLimits, CommandWatchdog, hover_commands

#: parameters that may change at run time (the schema's dynamic ones; validated in the
#: on-set-parameters callback through NodeConfig)
RUNTIME_PARAMETERS = SIM_DYNAMIC_PARAMETERS


class SimNode(SimSensors, SimSupervision, Node):
    """Plant simulator node ``sim``. ``kwargs`` go to ``rclpy.node.Node`` (context, overrides).

    Raises ValueError (VehicleConfigError) naming the parameter when a parameter is invalid.
    """

    def __init__(self, **kwargs) -> None:
        super().__init__("sim", **kwargs)
        try:
            self._configure()
        except Exception:
            self.destroy_node()
            raise

    # ------------------------------------------------------------------ set-up
    def _configure(self) -> None:
        if self.get_parameter("use_sim_time").value:
            raise ValueError("use_sim_time: the sim owns /clock and must run on the wall clock")
        values = declare_specs(self, SIM_NODE_PARAMETERS)
        self.plant_config, self.config = configs_from_parameters(values)
        self.model = VehicleModel.from_description(vehicle_from_parameters(values))
        truth = truth_vehicle(self.model.vehicle, self.plant_config.air)   # issue 14
        self.plant = Plant(VehicleModel.from_description(truth) if truth is not self.model.vehicle
                           else self.model, self.plant_config)
        self.mismatch = describe(self.model.vehicle, truth)
        if self.mismatch:
            self.get_logger().warning(f"the plant flies another vehicle than the one the other "
                                      f"nodes believe (believed, flown): {self.mismatch}")
        n = self.n_agents = self.model.n_agents
        self.watchdog = CommandWatchdog(
            n, CommandLimits.from_model(self.model, self.config.command_range_margin),
            self.config.watchdog_timeout_s, self.config.failsafe, hover_commands(self.model))
        self.barrier = StepBarrier(n)
        self.arrivals = RealtimeArrivals(n)
        self.lockstep = self.config.mode == "lockstep"
        self._rate_hz = self.plant_config.control_rate_hz
        self._period_s = self.plant_config.control_period_s
        self._final_step = (round(self.config.duration_s * self._rate_hz)
                            if self.config.duration_s > 0 else None)
        self._diag_steps = max(1, round(self.config.diagnostics_period_s * self._rate_hz))

        self._step = 0
        self._running = False
        self._finished = False
        self._published_wall = 0.0
        self._diag_wall = time.monotonic()
        self._diag_step = 0
        self._ignored_idle = 0
        self._step_timer = None

        self._clock_pub = self.create_publisher(Clock, topics.CLOCK, qos.CLOCK)
        self._setup_sensors(values)     # sensing on: the truth on ground_truth, sensors
        self._state_pub = self.create_publisher(
            SystemState, topics.GROUND_TRUTH if self.sensing.enabled else topics.STATE,
            qos.CONTROL)
        self._odom_pub = self.create_publisher(Odometry, topics.ODOMETRY, qos.TELEMETRY)
        self._marker_pub = self.create_publisher(MarkerArray, topics.MARKERS, qos.TELEMETRY)
        self._diag_pub = self.create_publisher(DiagnosticArray, topics.DIAGNOSTICS,
                                               qos.TELEMETRY)
        self._wind_pub = self.create_publisher(Vector3Stamped, topics.WIND, qos.TELEMETRY)
        self._wind_every = telemetry.wind_every_step(self.plant)       # issue 14
        self._cmd_subs = [
            self.create_subscription(AgentCommand, topics.agent_command(j + 1),
                                     partial(self._on_command, j), qos.CONTROL)
            for j in range(n)]
        self.gate = RecordGate(self.config.record_window_steps)
        self.pacer = LostPacer(self._rate_hz)
        self._held: tuple[int, ...] | None = None     # the step waiting for the recorder
        self._dead: set[str] = set()
        self._conflicts: list[str] = []
        self._per_step = None        # (names, agent command pattern): SimSupervision._is_per_step
        self._progress_sub = self.create_subscription(
            RecordProgress, topics.RECORD_PROGRESS, self._on_progress, qos.CONTROL)
        self.create_service(NodeEvent, topics.NODE_EVENT, self._on_node_event,
                            qos_profile=qos.SERVICE)
        self.create_service(Trigger, topics.START, self._on_start, qos_profile=qos.SERVICE)
        self._check_period_s = min(0.1, self.config.lockstep_timeout_s / 4.0)
        self.create_timer(self._check_period_s, self._on_check)
        self.add_on_set_parameters_callback(self._on_set_parameters)
        self._make_messages()
        self.get_logger().info(
            f"sim ready: {n} agents, {self.config.mode}, {self._rate_hz:g} Hz control, "
            f"{self.plant_config.physics_rate_hz:g} Hz RK4, failsafe {self.config.failsafe}; "
            + ("autostart" if self.config.autostart else f"waiting for {topics.START}"))

    def _make_messages(self) -> None:
        self._clock_msg = Clock()
        self._state_msg = SystemState()
        self._state_msg.header.frame_id = topics.WORLD_FRAME_NED
        self._odom_msg = Odometry()
        self._odom_msg.header.frame_id = topics.WORLD_FRAME_ENU
        self._odom_msg.child_frame_id = topics.BODY_FRAME_FLU
        self._markers = MarkerArray()
        self._wind_msg = Vector3Stamped()
        self._wind_msg.header.frame_id = topics.WORLD_FRAME_ENU
        shapes = {"cube": Marker.CUBE, "cylinder": Marker.CYLINDER}
        for ns, mid, shape, scale, rgb in telemetry.marker_specs(self.model):
            m = Marker()
            m.header.frame_id = topics.WORLD_FRAME_ENU
            m.ns, m.id, m.type, m.action = ns, mid, shapes[shape], Marker.ADD
            m.scale.x, m.scale.y, m.scale.z = scale
            m.color.r, m.color.g, m.color.b, m.color.a = (*rgb, 1.0)
            self._markers.markers.append(m)

    # ------------------------------------------------------------------ run control
    @property
    def step(self) -> int:
        """Index of the latest published state."""
        return self._step

    @property
    def running(self) -> bool:
        return self._running

    @property
    def finished(self) -> bool:
        return self._finished

    def _stamp_ns(self, k: int) -> int:
        return round(k * 1e9 / self._rate_hz)

    def _sim_time_s(self) -> float:
        return self._step * self._period_s

    def _connected(self) -> bool:
        return (self._state_pub.get_subscription_count() > 0
                and all(s.get_publisher_count() > 0 for s in self._cmd_subs))

    def _unmatched(self) -> list[str]:
        """Endpoints DDS has discovered but not matched yet: a message sent now would be lost
        there (the graph's counts come from discovery, the matched counts from the writers
        and readers themselves). Every per-step publisher of the sim: the odometry is volatile,
        a reader matched late misses its first messages. (Not the others: a reader with an
        incompatible QoS, a tool's, is discovered and never matched.)"""
        out = [f"{p.topic_name}: {p.get_subscription_count()}/"
               f"{self.count_subscribers(p.topic_name)} subscribers matched"
               for p in self.publishers if self._is_per_step(p.topic_name)
               and p.get_subscription_count() < self.count_subscribers(p.topic_name)]
        out += [f"{s.topic_name}: {s.get_publisher_count()}/"
                f"{self.count_publishers(s.topic_name)} publishers matched"
                for s in (*self._cmd_subs, self._progress_sub)
                if s.get_publisher_count() < self.count_publishers(s.topic_name)]
        return out

    def _on_start(self, request, response):
        unmatched = [] if self._running or self._finished else \
            self._unmatched() + self._unrecorded()
        conflicts = self._find_conflicts()
        if conflicts:
            response.success = False
            response.message = "refused: " + "; ".join(conflicts)
        elif self._finished:
            response.success, response.message = False, "the run has finished"
        elif self._running:
            response.success, response.message = False, f"already running (step {self._step})"
        elif unmatched:
            response.success = False
            response.message = "not matched yet, call again: " + "; ".join(unmatched)
        else:
            self._start()
            response.success, response.message = True, f"started ({self.config.mode})"
        return response

    def _start(self) -> None:
        self._running = True
        self._step = 0
        self._diag_step = 0
        self._diag_wall = time.monotonic()
        self.watchdog.reset(0.0 if self.lockstep else time.monotonic())
        self.get_logger().info(f"start: {self.config.mode}, t = 0")
        self._publish_step()
        if self._running and not self.lockstep:
            self._step_timer = self.create_timer(self._period_s, self._on_tick)

    def _finish(self) -> None:
        self._running = False
        self._finished = True
        if self._step_timer is not None:
            self._step_timer.cancel()
        self.get_logger().info(
            f"finished: duration_s = {self.config.duration_s:g} s reached at step "
            f"{self._step}; the sim stops stepping and keeps spinning")
        self._publish_diagnostics()

    # ------------------------------------------------------------------ hot path
    def _on_command(self, j: int, msg: AgentCommand) -> None:
        if not self._running:
            self._ignored_idle += 1
            return
        if self.lockstep:
            if self._dead:      # commands flow again: the command path is back
                self.get_logger().info(f"commands back from {', '.join(sorted(self._dead))}")
                self._dead.clear()
            if self.barrier.offer(j, msg.step) is not Arrival.ACCEPTED:
                return
            now = self._sim_time_s()
        else:
            self.arrivals.offer(j, msg.step, self._step)
            now = time.monotonic()
        if not self.watchdog.offer(j, msg.thrust_n, msg.moment_x_nm, msg.moment_y_nm,
                                   msg.moment_z_nm, now):
            self.get_logger().warning(
                f"agent_{j + 1}: command of step {msg.step} rejected "
                f"({self.watchdog.last_reason[j]}); {self.watchdog.rejected[j]} so far",
                throttle_duration_sec=1.0)
        if self.lockstep and self.barrier.complete:
            self._advance(self.barrier.lost_agents())

    def _on_tick(self) -> None:
        if self._running:
            self.arrivals.tick(self._step)
            self._advance(())

    def _advance(self, force_failsafe: tuple[int, ...]) -> None:
        if self.lockstep and not self.gate.allows(
                self._step + 1, self._progress_sub.get_publisher_count() > 0):
            self._held = force_failsafe      # released by the recorder's progress
            self.gate.waits += 1
            return
        now = self._sim_time_s() if self.lockstep else time.monotonic()
        commands = self.watchdog.commands(now, force_failsafe)
        if self.watchdog.changed:
            self._log_watchdog()
        self.plant.advance(commands)
        self._step += 1
        self._publish_step()

    def _publish_step(self) -> None:
        k = self._step
        ns = self._stamp_ns(k)
        sec, nsec = divmod(ns, 1_000_000_000)
        clock = self._clock_msg.clock
        clock.sec, clock.nanosec = sec, nsec
        self._clock_pub.publish(self._clock_msg)

        if self.suite is not None:
            self._publish_sensors(k, ns, sec, nsec)
        x = self.plant.observed_state() if self.suite is None else self.plant.true_state()
        msg = self._state_msg
        msg.header.stamp.sec, msg.header.stamp.nanosec = sec, nsec
        msg.step = k
        fill_state(msg, x)
        self._state_pub.publish(msg)
        if k % self.config.odometry_decimation == 0:
            self._publish_odometry(x, sec, nsec)
        if k % self.config.marker_decimation == 0:
            self._publish_markers(x, sec, nsec)
        if self._wind_every or k % self.config.marker_decimation == 0:
            self._wind_pub.publish(telemetry.fill_wind(
                self._wind_msg, self.plant.wind.velocity_ned_m_s, sec, nsec))
        if k - self._diag_step >= self._diag_steps:
            self._publish_diagnostics()

        if self._final_step is not None and k >= self._final_step:
            self._finish()
        elif self.lockstep:
            self.barrier.begin(k)
            self._published_wall = time.monotonic()

    def _publish_odometry(self, x, sec: int, nsec: int) -> None:
        # orientation from the integrated quaternion (noise-free attitude when noise is off;
        # with noise, from the noisy Euler angles so odometry and state agree)
        q = self.plant.quaternion if not self.plant.noise.enabled else quat_from_euler(x[ly.EULER])
        self._odom_pub.publish(telemetry.fill_odometry(self._odom_msg, x, q, sec, nsec))

    def _publish_markers(self, x, sec: int, nsec: int) -> None:
        self._marker_pub.publish(
            telemetry.fill_markers(self._markers, self.model, x, sec, nsec))

    def _on_set_parameters(self, params) -> SetParametersResult:
        changes = {p.name: p.value for p in params if p.name in RUNTIME_PARAMETERS}
        if not changes:
            return SetParametersResult(successful=True)
        try:
            config = replace(self.config, **changes)
        except (ValueError, TypeError) as exc:
            return SetParametersResult(successful=False, reason=str(exc))
        self.watchdog.configure(config.watchdog_timeout_s, config.failsafe)
        self.config = config
        return SetParametersResult(successful=True)


def main(args=None) -> int:
    return run_node(SimNode, args)


if __name__ == "__main__":
    raise SystemExit(main())
