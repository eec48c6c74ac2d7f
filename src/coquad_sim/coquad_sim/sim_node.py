"""The ``sim`` node: the plant of the coquad graph, owner of ``/clock`` (docs/interfaces.md).

Thin: messages in -> ``SimCore`` (core.py) -> messages out, with the step protocol around it
(``StepBarrier``, ``RecordGate``: lockstep.py) and the graph's checks (graph_ros.py).
Lockstep has no step timer: the callback that completes step k integrates and publishes k+1.
A slow wall timer checks the lockstep timeout, the dead nodes, autostart and idle diagnostics.
"""

from __future__ import annotations

from functools import partial
import time

from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import Vector3Stamped
from nav_msgs.msg import Odometry
from rcl_interfaces.msg import SetParametersResult
from rclpy.node import Node
from rosgraph_msgs.msg import Clock
from std_srvs.srv import Trigger
from visualization_msgs.msg import MarkerArray

from coquad_interfaces.msg import AgentCommand, RecordProgress, SensorStep, SystemState
from coquad_interfaces.srv import NodeEvent
from coquad_ros import qos, telemetry, topics
from coquad_ros.conversions import fill_state
from coquad_ros.diagnostics import status_message
from coquad_ros.graph import FAILSAFE, on_death
from coquad_ros.node_main import configure_or_destroy, log_events, run_node
from coquad_ros.parameters import declare_specs
from coquad_ros.sensor_messages import (
    SensorMessageConfig,
    fill_manifest,
    new_manifest,
    sample_messages,
    sensor_topics,
)
from coquad_ros.writer_gate import WriterGate, msg_step
from coquad_sim.config import SIM_DYNAMIC_PARAMETERS, SIM_NODE_PARAMETERS
from coquad_sim.core import SimCore, SimFacts
from coquad_sim.graph_ros import GraphChecks
from coquad_sim.lockstep import Arrival, LostPacer, RealtimeArrivals, RecordGate, StepBarrier

#: parameters that may change at run time (the schema's dynamic ones; validated in the
#: on-set-parameters callback through NodeConfig)
RUNTIME_PARAMETERS = SIM_DYNAMIC_PARAMETERS


class SimNode(Node):
    """Plant simulator node ``sim``. ``kwargs`` go to ``rclpy.node.Node`` (context, overrides).

    Raises ValueError (VehicleConfigError) naming the parameter when a parameter is invalid.
    """

    def __init__(self, **kwargs) -> None:
        super().__init__("sim", **kwargs)
        configure_or_destroy(self, self._configure)

    def _configure(self) -> None:
        if self.get_parameter("use_sim_time").value:
            raise ValueError("use_sim_time: the sim owns /clock and must run on the wall clock")
        self.core = core = SimCore(declare_specs(self, SIM_NODE_PARAMETERS))
        if core.mismatch:
            self.get_logger().warning(f"the plant flies another vehicle than the one the other "
                                      f"nodes believe (believed, flown): {core.mismatch}")
        c, n = core.config, core.n_agents
        self.lockstep = c.mode == "lockstep"
        self.barrier, self.arrivals = StepBarrier(n), RealtimeArrivals(n)
        self.gate, self.pacer = RecordGate(c.record_window_steps), LostPacer(core.rate_hz)
        self._diag_steps = max(1, round(c.diagnostics_period_s * core.rate_hz))
        self._running = self._finished = False
        self._published_wall, self._diag_wall = 0.0, time.monotonic()
        self._diag_step = self._ignored_idle = 0
        self._step_timer = None
        self._held: tuple[int, ...] | None = None     # the step waiting for the recorder
        self._dead: set[str] = set()      # dead nodes whose death is the failsafe
        self._ignored_dead = 0             # commands not applied while one is dead
        self._rejoin_until = 0.0           # [s] wall: after a respawn, wait for the answers
        self._conflicts: list[str] = []

        pub = self.create_publisher
        self._clock_pub = pub(Clock, topics.CLOCK, qos.CLOCK)
        sensed = sensor_topics(core.sensing.profile, n)
        self._sensor_pubs = {t.name: pub(t.channel.msg_type, t.name, qos.CONTROL) for t in sensed}
        if core.suite is not None:
            self._message_config = SensorMessageConfig.from_sensing(core.sensing)
            self._manifest_pub = pub(SensorStep, topics.SENSOR_STEP, qos.CONTROL)
            self._manifest = new_manifest([t.name for t in sensed])
        self._state_pub = pub(SystemState, topics.GROUND_TRUTH if core.suite is not None
                              else topics.STATE, qos.CONTROL)
        self._odom_pub = pub(Odometry, topics.ODOMETRY, qos.TELEMETRY)
        self._marker_pub = pub(MarkerArray, topics.MARKERS, qos.TELEMETRY)
        self._diag_pub = pub(DiagnosticArray, topics.DIAGNOSTICS, qos.TELEMETRY)
        self._wind_pub = pub(Vector3Stamped, topics.WIND, qos.TELEMETRY)
        self.writers = gate = WriterGate(self)      # only the contract's writers are heard
        cmd_subs = [self.create_subscription(
            AgentCommand, topics.agent_command(j + 1),
            gate.wrap(topics.agent_command(j + 1), partial(self._on_command, j), msg_step),
            qos.CONTROL) for j in range(n)]
        progress = self.create_subscription(
            RecordProgress, topics.RECORD_PROGRESS,
            gate.wrap(topics.RECORD_PROGRESS, self._on_progress), qos.CONTROL)
        self.checks = GraphChecks(self, self._state_pub, cmd_subs, progress)
        self.create_service(NodeEvent, topics.NODE_EVENT, self._on_node_event,
                            qos_profile=qos.SERVICE)
        self.create_service(Trigger, topics.START, self._on_start, qos_profile=qos.SERVICE)
        self.create_timer(min(0.1, c.lockstep_timeout_s / 4.0), self._on_check)
        self.add_on_set_parameters_callback(self._on_set_parameters)
        self._clock_msg, self._state_msg = Clock(), SystemState()
        self._state_msg.header.frame_id = topics.WORLD_FRAME_NED
        self._odom_msg = Odometry()
        self._odom_msg.header.frame_id = topics.WORLD_FRAME_ENU
        self._odom_msg.child_frame_id = topics.BODY_FRAME_FLU
        self._markers = telemetry.new_markers(core.model)
        self._wind_msg = Vector3Stamped()
        self._wind_msg.header.frame_id = topics.WORLD_FRAME_ENU
        self.get_logger().info(
            f"sim ready: {n} agents, {c.mode}, {core.rate_hz:g} Hz control, "
            f"{core.plant_config.physics_rate_hz:g} Hz RK4, failsafe {c.failsafe}; "
            + ("autostart" if c.autostart else f"waiting for {topics.START}"))

    # ------------------------------------------------------------------ run control
    @property
    def step(self) -> int:
        """Index of the latest published state."""
        return self.core.step

    @property
    def running(self) -> bool:
        return self._running

    @property
    def finished(self) -> bool:
        return self._finished

    def _on_start(self, request, response):
        unmatched = [] if self._running or self._finished else \
            self.checks.unmatched() + self.checks.unrecorded()
        conflicts = self.checks.conflicts()
        response.success = False
        if conflicts:
            response.message = "refused: " + "; ".join(conflicts)
        elif self._finished:
            response.message = "the run has finished"
        elif self._running:
            response.message = f"already running (step {self.core.step})"
        elif unmatched:
            response.message = "not matched yet, call again: " + "; ".join(unmatched)
        else:
            self._start()
            response.success, response.message = True, f"started ({self.core.config.mode})"
        return response

    def _start(self) -> None:
        self._running = True
        self._diag_step, self._diag_wall = 0, time.monotonic()
        self.get_logger().info(f"start: {self.core.config.mode}, t = 0")
        self._publish(self.core.start(0.0 if self.lockstep else time.monotonic()))
        if self._running and not self.lockstep:
            self._step_timer = self.create_timer(self.core.period_s, self._on_tick)

    def _finish(self) -> None:
        self._running, self._finished = False, True
        if self._step_timer is not None:
            self._step_timer.cancel()
        self.get_logger().info(
            f"finished: duration_s = {self.core.config.duration_s:g} s reached at step "
            f"{self.core.step}; the sim stops stepping and keeps spinning")
        self._publish_diagnostics()

    # ------------------------------------------------------------------ hot path
    def _on_command(self, j: int, msg: AgentCommand) -> None:
        if not self._running:
            self._ignored_idle += 1
            return
        if self._dead:
            # a path without the dead node (a controller on its last reference, on the last
            # state): its commands are not the mission's
            self._ignored_dead += 1
            return
        if self.lockstep:
            if self.barrier.offer(j, msg.step) is not Arrival.ACCEPTED:
                return
            now = self.core.sim_time_s
        else:
            self.arrivals.offer(j, msg.step, self.core.step)
            now = time.monotonic()
        if not self.core.offer(j, msg.thrust_n, msg.moment_x_nm, msg.moment_y_nm,
                               msg.moment_z_nm, now):
            reason, count = self.core.rejection(j)
            self.get_logger().warning(f"agent_{j + 1}: command of step {msg.step} rejected "
                                      f"({reason}); {count} so far", throttle_duration_sec=1.0)
        if self.lockstep and self.barrier.complete:
            self._advance(self.barrier.lost_agents())

    def _on_tick(self) -> None:
        if self._running:
            self.arrivals.tick(self.core.step)
            self._advance(())

    def _advance(self, force_failsafe: tuple[int, ...]) -> None:
        core = self.core
        if self.lockstep and not self.gate.allows(core.step + 1, self.checks.recorder_present()):
            self._held = force_failsafe      # released by the recorder's progress
            self.gate.waits += 1
            return
        changed = core.apply(core.sim_time_s if self.lockstep else time.monotonic(),
                             force_failsafe)
        if changed:
            log_events(self.get_logger(), core.failsafe_events(changed))
            self._publish_diagnostics()     # the record then has the exact step of the change
        self._publish(core.advance())

    def _publish(self, out) -> None:
        k, ns = out.step, out.stamp_ns
        sec, nsec = divmod(ns, 1_000_000_000)
        clock = self._clock_msg.clock
        clock.sec, clock.nanosec = sec, nsec
        self._clock_pub.publish(self._clock_msg)
        if self.core.suite is not None:
            sensed = sample_messages(out.samples, self._message_config)
            for name, msg in sensed:
                self._sensor_pubs[name].publish(msg)
            self._manifest_pub.publish(fill_manifest(self._manifest, k, ns, sensed))
        msg = self._state_msg
        msg.header.stamp.sec, msg.header.stamp.nanosec, msg.step = sec, nsec, k
        self._state_pub.publish(fill_state(msg, out.state))
        if out.odometry_quaternion is not None:
            self._odom_pub.publish(telemetry.fill_odometry(
                self._odom_msg, out.state, out.odometry_quaternion, sec, nsec))
        if out.markers:
            self._marker_pub.publish(telemetry.fill_markers(self._markers, self.core.model,
                                                            out.state, sec, nsec))
        if out.wind_ned_m_s is not None:
            self._wind_pub.publish(telemetry.fill_wind(self._wind_msg, out.wind_ned_m_s,
                                                       sec, nsec))
        if k - self._diag_step >= self._diag_steps:
            self._publish_diagnostics()
        if out.final:
            self._finish()
        elif self.lockstep:
            self.barrier.begin(k)
            self._published_wall = time.monotonic()

    # ------------------------------------------------------------------ slow path
    def _on_progress(self, msg: RecordProgress) -> None:
        self.gate.record(msg.step)
        self._release_held()

    def _release_held(self) -> None:
        held = self._held
        if held is not None and self._running and self.gate.allows(
                self.core.step + 1, self.checks.recorder_present()):
            self._held = None
            self._advance(held)

    def _on_node_event(self, request, response):
        """The launcher's word on a node's death or respawn; what a death means is the node's
        ``on_death`` (coquad_ros.graph)."""
        node, event = request.node, request.event
        meaning = on_death(node)
        if meaning is None or event not in ("died", "respawned"):
            response.accepted = False
            response.message = f"unknown node or event: {node!r} {event!r}"
            return response
        response.accepted = True
        if event == "respawned":
            self._dead.discard(node)
            # hold the current step a moment: paced on at real time, a busy host's answers
            # would always come a step late and the agents never rejoin
            self._rejoin_until = time.monotonic() + min(1.0, self.core.config.lockstep_timeout_s)
            response.message = f"{node} back: the agents rejoin when they answer"
        elif meaning == FAILSAFE:
            self._dead.add(node)
            response.message = (f"{node} dead: failsafe '{self.core.config.failsafe}' for "
                                "every agent until it is respawned; stepping on in real time")
            self._on_check()        # at once, not at the next check
        else:
            response.message = f"{node} dead: nothing to wait for"
        self.get_logger().warning(f"launcher: {node} {event}; {response.message}")
        return response

    def _on_check(self) -> None:
        now, c = time.monotonic(), self.core.config
        if self._running and self.lockstep:
            self._release_held()                 # the recorder may have gone away
            conflicts = self.checks.conflicts()
            if conflicts != self._conflicts:
                self._conflicts = conflicts
                if conflicts:
                    self.get_logger().error("commands of another graph: " + "; ".join(
                        conflicts) + f"; failsafe '{c.failsafe}' until it is gone")
            if (self._dead or conflicts) and self._held is None:
                missing = self.barrier.time_out()
                if missing:
                    self._advance(missing)
            if (self.barrier.complete and self.barrier.lost_agents() and self._held is None
                    and now >= self._rejoin_until):
                # every agent lost: nobody answers, so step on here, at real time
                for _ in range(min(self.pacer.steps_due(now, self.core.step),
                                   round(self.core.rate_hz))):
                    if not (self._running and self.barrier.complete) or self._held:
                        break
                    self._advance(self.barrier.lost_agents())
            else:
                self.pacer.reset()
            if now - self._published_wall > c.lockstep_timeout_s and self._held is None:
                missing = self.barrier.time_out()
                names = ", ".join(f"agent_{j + 1}" for j in missing)
                self.get_logger().warning(
                    f"step {self.core.step}: no command from {names} after "
                    f"{c.lockstep_timeout_s:g} s; applying failsafe '{c.failsafe}'",
                    throttle_duration_sec=1.0)
                self._advance(missing)
        elif not self._running:
            if (c.autostart and not self._finished and (not self.lockstep or (
                    self.checks.connected() and not self.checks.unrecorded()))):
                self._start()
            elif now - self._diag_wall >= c.diagnostics_period_s:
                self._publish_diagnostics()

    def _publish_diagnostics(self) -> None:
        now = time.monotonic()
        step = self.core.step
        rate = ((step - self._diag_step) / max(now - self._diag_wall, 1e-9)
                if self._running or self._finished else 0.0)
        self._diag_step, self._diag_wall = step, now
        facts = SimFacts(
            "finished" if self._finished else "running" if self._running else "idle", rate,
            self._ignored_idle, self._ignored_dead, self.gate.waits, self.gate.recorded,
            tuple(self._dead), tuple(self._conflicts), self.barrier, self.arrivals, topics.START,
            tuple(self.writers.values()))
        self._diag_pub.publish(status_message(self.core.status(facts),
                                              self.core.stamp_ns(step)))

    def _on_set_parameters(self, params) -> SetParametersResult:
        changes = {p.name: p.value for p in params if p.name in RUNTIME_PARAMETERS}
        try:
            if changes:
                self.core.reconfigure(**changes)
        except (ValueError, TypeError) as exc:
            return SetParametersResult(successful=False, reason=str(exc))
        return SetParametersResult(successful=True)


def main(args=None) -> int:
    return run_node(SimNode, args)


if __name__ == "__main__":
    raise SystemExit(main())
