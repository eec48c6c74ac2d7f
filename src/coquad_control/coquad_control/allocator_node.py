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
    fill_agent_command,
    new_agent_command,
    read_agent_status,
    state_to_list,
)
from coquad_ros.diagnostics import DiagnosticsPublisher
from coquad_ros.node_main import log_events, node_main
from coquad_ros.parameters import declare_specs, dynamic_changes
from coquad_ros.step_clock import StepClock
from coquad_ros.writer_gate import WriterGate, msg_step


class AllocatorNode(Node):
    """Splits the system wrench into one command per agent, within every rotor's limits."""

    def __init__(self, **kwargs) -> None:
        super().__init__("allocator", **kwargs)
        self._values = declare_specs(self, ALLOCATOR_NODE_PARAMETERS)
        self.model = VehicleModel.from_description(vehicle_from_parameters(self._values))
        self.core = allocation_core(self.model, self._values)
        self.add_on_set_parameters_callback(self._on_set_parameters)
        n = self.model.n_agents
        self._msgs = [new_agent_command(j) for j in range(1, n + 1)]
        self._pubs = [self.create_publisher(AgentCommand, topics.agent_command(j), qos.CONTROL)
                      for j in range(1, n + 1)]
        self._diagnostics = DiagnosticsPublisher(self)
        self.writers = gate = WriterGate(self)     # only the contract's writers are heard
        self._pairing = StepPairing()
        self._detecting = self.core.detector is not None
        self.create_subscription(
            SystemCommand, topics.SYSTEM_COMMAND,
            gate.wrap(topics.SYSTEM_COMMAND, self._on_command, msg_step), qos.CONTROL)
        if self._detecting:
            # the state of each step, for the residual detector only: without it a reader
            # would cost the state's writer a delivery and this node a deserialisation a step
            self.create_subscription(SystemState, topics.STATE,
                                     gate.wrap(topics.STATE, self._on_state, msg_step),
                                     qos.CONTROL)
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

    def _on_state(self, msg: SystemState) -> None:
        for k, x, cmd in self._pairing.state(msg.step, state_to_list(msg)):
            self._allocate(k, x, cmd)

    def _on_command(self, msg: SystemCommand) -> None:
        self._step_clock.tick(msg.header.stamp)
        if self._detecting:
            for k, x, cmd in self._pairing.command(msg.step, msg):
                self._allocate(k, x, cmd)
        else:
            self._allocate(msg.step, None, msg)

    def _allocate(self, k: int, x, msg: SystemCommand) -> None:
        out = self.core.step(k, x, (msg.thrust_n, *msg.moment_frd_nm))
        log_events(self.get_logger(), out.events)
        if out.rows is None:
            self.get_logger().error(f"non-finite system command at step {k}: not allocated "
                                    f"({self.core.invalid_commands} so far)",
                                    throttle_duration_sec=2.0)
        else:
            for m, pub, row, s in zip(self._msgs, self._pubs, out.rows, out.saturated):
                m.header.stamp, m.step = msg.header.stamp, k
                pub.publish(fill_agent_command(m, row, s))
        if out.changed:
            self._publish_diagnostics()

    def _publish_diagnostics(self) -> None:
        self._diagnostics.publish(self.core.status(
            (("commands_without_state", self._pairing.without_state),
             *self.writers.values())))


main = node_main(AllocatorNode)

if __name__ == "__main__":
    raise SystemExit(main())
