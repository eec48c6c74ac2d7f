"""``allocator`` node: system command k -> ``agent_j/cmd`` (step k) for j = 1..N.

Thin: ``AllocationCore`` (``allocation_core.py``) merges the agents' drivers' reports
(``agent_j/status``) and the residual detector's verdict (from ``coquad/state``, read only
with ``faults.detect``) into the rotor effectiveness, and allocates over every rotor's
limits; this node converts, pairs each
system command with the state of its step (``StepPairing``), stamps each agent command with
the system command's stamp and step, logs the fault events, and publishes its status on
``/diagnostics`` every second and at once when the fault picture changes. A non-finite
system command is never allocated (counted and logged; the sim's watchdog then applies the
agent failsafe).
"""

from __future__ import annotations

from rcl_interfaces.msg import SetParametersResult
from rclpy.clock import Clock, ClockType
from rclpy.node import Node

from coquad_control.params import ALLOCATOR_NODE_PARAMETERS, allocation_core, allocator_config
from coquad_control.step_pairing import StepPairing
from coquad_interfaces.msg import AgentCommand, AgentStatus, SystemCommand, SystemState
from coquad_model.model import VehicleModel
from coquad_model.params import vehicle_from_parameters
from coquad_ros import qos, topics
from coquad_ros.conversions import (
    Stepped,
    agent_command_writer,
    read_agent_status,
    read_state,
    read_system_command,
)
from coquad_ros.diagnostics import DiagnosticsPublisher
from coquad_ros.node_main import log_events, node_main
from coquad_ros.parameters import declare_specs, dynamic_changes
from coquad_ros.step_clock import StepClock
from coquad_ros.wire import header_step
from coquad_ros.writer_gate import WriterGate


class AllocatorNode(Node):
    """Splits the system wrench into one command per agent, within every rotor's limits."""

    def __init__(self, **kwargs) -> None:
        super().__init__("allocator", **kwargs)
        self._values = declare_specs(self, ALLOCATOR_NODE_PARAMETERS)
        self.model = VehicleModel.from_description(vehicle_from_parameters(self._values))
        self.core = allocation_core(self.model, self._values)
        self.add_on_set_parameters_callback(self._on_set_parameters)
        n = self.model.n_agents
        # the agent commands' bytes (coquad_ros.wire): rclpy's message objects cost more here
        # than the allocation
        self._writers = [agent_command_writer(j) for j in range(1, n + 1)]
        self._pubs = [self.create_publisher(AgentCommand, topics.agent_command(j), qos.CONTROL)
                      for j in range(1, n + 1)]
        self._diagnostics = DiagnosticsPublisher(self)
        self.writers = gate = WriterGate(self)     # only the contract's writers are heard
        self._pairing = StepPairing()
        self._detecting = self.core.detector is not None
        self.create_subscription(
            SystemCommand, topics.SYSTEM_COMMAND,
            gate.wrap(topics.SYSTEM_COMMAND, self._on_command, header_step), qos.CONTROL,
            raw=True)
        if self._detecting:
            # the state of each step, for the residual detector only: without it a reader
            # would cost the state's writer a delivery and this node a deserialisation a step
            self.create_subscription(SystemState, topics.STATE,
                                     gate.wrap(topics.STATE, self._on_state, header_step),
                                     qos.CONTROL, raw=True)
        for j in range(1, n + 1):
            self.create_subscription(AgentStatus, topics.agent_status(j),
                                     gate.wrap(topics.agent_status(j), self._on_status),
                                     qos.AGENT_STATUS)
        self._step_clock = StepClock(self)
        self.create_timer(1.0, self._publish_diagnostics,
                          clock=Clock(clock_type=ClockType.STEADY_TIME))
        self.get_logger().info(self.core.allocator.describe())

    def _on_set_parameters(self, params) -> SetParametersResult:
        candidate = {**self._values, **dynamic_changes(ALLOCATOR_NODE_PARAMETERS, params)}
        try:
            self.core.reconfigure(allocator_config(candidate))
        except (ValueError, TypeError) as exc:
            return SetParametersResult(successful=False, reason=str(exc))
        self._values = candidate
        self.get_logger().info("parameters accepted: " + self.core.allocator.describe())
        return SetParametersResult(successful=True)

    def _on_status(self, msg: AgentStatus) -> None:
        self.core.report(read_agent_status(msg))

    def _on_state(self, data: bytes) -> None:
        state = read_state(data)
        for k, x, cmd in self._pairing.state(state.step, state.values):
            self._allocate(k, x, cmd)

    def _on_command(self, data: bytes) -> None:
        cmd = read_system_command(data)
        self._step_clock.tick_ns(cmd.stamp_ns)
        if self._detecting:
            for k, x, paired in self._pairing.command(cmd.step, cmd):
                self._allocate(k, x, paired)
        else:
            self._allocate(cmd.step, None, cmd)

    def _allocate(self, k: int, x, cmd: Stepped) -> None:
        out = self.core.step(k, x, cmd.values)
        log_events(self.get_logger(), out.events)
        if out.rows is None:
            self.get_logger().error(f"non-finite system command at step {k}: not allocated "
                                    f"({self.core.invalid_commands} so far)",
                                    throttle_duration_sec=2.0)
        else:
            sec, nsec = cmd.sec, cmd.nanosec
            for w, pub, row, s in zip(self._writers, self._pubs, out.rows, out.saturated):
                pub.publish(w.pack(sec, nsec, k, *row, bool(s)))
        if out.changed:
            self._publish_diagnostics()

    def _publish_diagnostics(self) -> None:
        self._diagnostics.publish(self.core.status(
            (("commands_without_state", self._pairing.without_state),
             *self.writers.values())))


main = node_main(AllocatorNode)

if __name__ == "__main__":
    raise SystemExit(main())
