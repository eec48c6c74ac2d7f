"""The ``sim`` node: the plant of the coquad graph, owner of ``/clock`` (docs/interfaces.md).

Thin: messages in -> ``SimDriver`` (driver.py: the run control and the step protocol around
``SimCore``, core.py) -> messages out (publishers_ros.py), with the graph's checks
(graph_ros.py). Lockstep has no step timer: the callback that completes step k integrates and
publishes k+1. A slow wall timer checks the lockstep timeout, the dead nodes, autostart and
idle diagnostics.
"""

from __future__ import annotations

from functools import partial

from rcl_interfaces.msg import SetParametersResult
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from std_srvs.srv import Trigger

from coquad_interfaces.msg import AgentCommand, RecordProgress
from coquad_interfaces.srv import InjectFault, NodeEvent
from coquad_model.status import Event, Status
from coquad_ros import qos, topics
from coquad_ros.conversions import read_agent_command
from coquad_ros.diagnostics import DiagnosticsPublisher
from coquad_ros.graph import FAILSAFE, on_death
from coquad_ros.node_main import configure_or_destroy, log_events, node_main
from coquad_ros.parameters import declare_specs
from coquad_ros.wire import header_step
from coquad_ros.writer_gate import WriterGate
from coquad_sim.config import SIM_DYNAMIC_PARAMETERS, SIM_NODE_PARAMETERS
from coquad_sim.core import SimCore, SimStep
from coquad_sim.driver import SimDriver
from coquad_sim.graph_ros import GraphChecks
from coquad_sim.host_steal import HostSteal
from coquad_sim.publishers_ros import SimPublishers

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
        self.messages = SimPublishers(self, core)
        self._diagnostics = DiagnosticsPublisher(self)
        self.writers = gate = WriterGate(self)      # only the contract's writers are heard
        # raw: the commands' bytes read by their layout (coquad_ros.wire), no message objects
        cmd_subs = [self.create_subscription(
            AgentCommand, topics.agent_command(j + 1),
            gate.wrap(topics.agent_command(j + 1), partial(self._on_command, j), header_step),
            qos.CONTROL, raw=True) for j in range(n)]
        progress = self.create_subscription(
            RecordProgress, topics.RECORD_PROGRESS,
            gate.wrap(topics.RECORD_PROGRESS, lambda msg: self.driver.progress(msg.step)),
            qos.CONTROL)
        self.checks = GraphChecks(self, self.messages.state_pub, cmd_subs, progress)
        self.driver = SimDriver(core, self.checks, self, topics.START,
                                writer_values=lambda: tuple(gate.values()),
                                ack_timeouts=lambda: self.messages.ack_timeouts,
                                host_steal=HostSteal())
        self._step_timer = None
        self.create_service(NodeEvent, topics.NODE_EVENT, self._on_node_event,
                            qos_profile=qos.SERVICE)
        self.create_service(Trigger, topics.START, self._on_start, qos_profile=qos.SERVICE)
        self.create_service(InjectFault, topics.INJECT_FAULT, self._on_inject_fault,
                            qos_profile=qos.SERVICE)
        self.create_timer(min(0.1, c.lockstep_timeout_s / 4.0), self.driver.check)
        self.add_on_set_parameters_callback(self._on_set_parameters)
        self.get_logger().info(
            f"sim ready: {n} agents, {c.mode}, {core.rate_hz:g} Hz control, "
            f"{core.plant_config.physics_rate_hz:g} Hz RK4, failsafe {c.failsafe}; "
            + ("autostart" if c.autostart else f"waiting for {topics.START}"))

    # ------------------------------------------------------------------ run state
    @property
    def step(self) -> int:
        """Index of the latest published state."""
        return self.core.step

    @property
    def running(self) -> bool:
        return self.driver.running

    @property
    def finished(self) -> bool:
        return self.driver.finished

    @property
    def barrier(self):
        """The lockstep barrier's counters (``coquad_sim.lockstep.StepBarrier``)."""
        return self.driver.barrier

    @property
    def arrivals(self):
        """The real-time arrival counters (``coquad_sim.lockstep.RealtimeArrivals``)."""
        return self.driver.arrivals

    # ------------------------------------------------------------------ messages in
    def _on_command(self, j: int, data: bytes) -> None:
        cmd = read_agent_command(data)
        thrust_n, mx, my, mz, _saturated = cmd.values
        self.driver.command(j, cmd.step, thrust_n, mx, my, mz)

    def _on_start(self, request, response):
        response.success, response.message = self.driver.request_start()
        return response

    def _on_inject_fault(self, request, response):
        response.accepted, response.message = self.driver.inject(request.fault)
        return response

    def _on_node_event(self, request, response):
        """The launcher's word on a node's death or respawn; what a death means is the node's
        ``on_death`` (coquad_ros.graph)."""
        meaning = on_death(request.node)
        response.accepted, response.message = self.driver.node_event(
            request.node, request.event, None if meaning is None else meaning == FAILSAFE)
        return response

    def _on_set_parameters(self, params) -> SetParametersResult:
        changes = {p.name: p.value for p in params if p.name in RUNTIME_PARAMETERS}
        try:
            if changes:
                self.core.reconfigure(**changes)
        except (ValueError, TypeError) as exc:
            return SetParametersResult(successful=False, reason=str(exc))
        return SetParametersResult(successful=True)

    # ------------------------------------------------------------------ SimOutput
    def publish(self, out: SimStep) -> None:
        self.messages.publish(out, wait_acks=not self.driver.dead_nodes)

    def telemetry(self, out: SimStep) -> None:
        self.messages.telemetry(out)

    def diagnostics(self, status: Status, stamp_ns: int) -> None:
        self._diagnostics.publish(status, stamp_ns)

    def log(self, event: Event) -> None:
        # one call site each: rclpy throttles per call site
        if event.key == "rejected":
            self.get_logger().warning(event.text, throttle_duration_sec=1.0)
        elif event.key == "timeout":
            self.get_logger().warning(event.text, throttle_duration_sec=1.0)
        else:
            log_events(self.get_logger(), (event,))

    def ticking(self, on: bool) -> None:
        if on:
            # steady: the driver's monotonic clock, which ``TickTiming`` measures the ticks on
            self._step_timer = self.create_timer(self.core.period_s, self.driver.tick,
                                                 clock=Clock(clock_type=ClockType.STEADY_TIME))
        elif self._step_timer is not None:
            self._step_timer.cancel()


main = node_main(SimNode)

if __name__ == "__main__":
    raise SystemExit(main())
