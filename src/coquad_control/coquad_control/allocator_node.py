"""``allocator`` node: system command k -> ``agent_j/cmd`` (step k) for j = 1..N.

Thin: ``Allocator`` (``allocator.py``) does the weighted right-inverse and the rotor limits;
this node converts, stamps each agent command with the system command's stamp and step, and
reports saturation in ``/diagnostics``. A non-finite system command is never allocated (it
is counted and logged; the sim's own watchdog then applies the agent failsafe).
"""

from __future__ import annotations

import math

import numpy as np
from rcl_interfaces.msg import SetParametersResult
from rclpy.clock import Clock, ClockType
from rclpy.node import Node

from coquad_control.allocator import Allocator
from coquad_control.params import ALLOCATOR_NODE_PARAMETERS, allocator_config
from coquad_interfaces.msg import AgentCommand, SystemCommand
from coquad_model.model import VehicleModel
from coquad_model.params import vehicle_from_parameters
from coquad_model.status import ERROR, OK, WARN, Status
from coquad_ros import qos, topics
from coquad_ros.conversions import fill_agent_command, new_agent_command
from coquad_ros.diagnostics import DiagnosticsPublisher
from coquad_ros.node_main import node_main
from coquad_ros.parameters import declare_specs, dynamic_changes
from coquad_ros.step_clock import StepClock
from coquad_ros.writer_gate import WriterGate, msg_step


class AllocatorNode(Node):
    """Splits the system wrench into one command per agent, within the rotor limits."""

    def __init__(self, **kwargs) -> None:
        super().__init__("allocator", **kwargs)
        self._values = declare_specs(self, ALLOCATOR_NODE_PARAMETERS)
        self.model = VehicleModel.from_description(vehicle_from_parameters(self._values))
        self.allocator = Allocator(self.model, allocator_config(self._values))
        self.add_on_set_parameters_callback(self._on_set_parameters)
        n = self.model.n_agents
        self._msgs = []
        self._pubs = []
        for j in range(1, n + 1):
            self._msgs.append(new_agent_command(j))
            self._pubs.append(self.create_publisher(AgentCommand, topics.agent_command(j),
                                                    qos.CONTROL))
        self._u = np.zeros(4)
        self._diagnostics = DiagnosticsPublisher(self)
        self.writers = WriterGate(self)     # only the contract's writers are heard
        self.create_subscription(
            SystemCommand, topics.SYSTEM_COMMAND,
            self.writers.wrap(topics.SYSTEM_COMMAND, self._on_command, msg_step), qos.CONTROL)
        self._step_clock = StepClock(self)
        self.commands = 0
        self.invalid_commands = 0
        self.saturated_commands = 0
        self.yaw_reduced = 0
        self.roll_pitch_reduced = 0
        self.thrust_clipped = 0
        self.create_timer(1.0, self._publish_diagnostics,
                          clock=Clock(clock_type=ClockType.STEADY_TIME))
        self.get_logger().info(self._describe())

    def _describe(self) -> str:
        a = self.allocator
        return (f"allocator {a.config.mode}, {a.n_agents} agents, w_M/w_F = {a.ratio:.4g}, "
                f"D = {np.round(a.d, 4).tolist()}")

    def _on_set_parameters(self, params) -> SetParametersResult:
        candidate = {**self._values, **dynamic_changes(ALLOCATOR_NODE_PARAMETERS, params)}
        try:
            alloc = Allocator(self.model, allocator_config(candidate))
        except (ValueError, TypeError) as exc:
            return SetParametersResult(successful=False, reason=str(exc))
        old = self.allocator.yaw_compensator
        if old is not None and alloc.yaw_compensator is not None:
            alloc.yaw_compensator.m = old.m     # the rotors do not restart with the settings
        self._values, self.allocator = candidate, alloc
        self.get_logger().info("parameters accepted: " + self._describe())
        return SetParametersResult(successful=True)

    def _on_command(self, msg: SystemCommand) -> None:
        self._step_clock.tick(msg.header.stamp)
        u = self._u
        u[0] = msg.thrust_n
        u[1:] = msg.moment_frd_nm
        if not all(map(math.isfinite, u.tolist())):
            self.invalid_commands += 1
            self.get_logger().error(f"non-finite system command at step {msg.step}: not "
                                    f"allocated ({self.invalid_commands} so far)",
                                    throttle_duration_sec=2.0)
            return
        res = self.allocator.allocate(u)
        self.commands += 1
        if res.any_saturated:
            self.saturated_commands += 1
            self.yaw_reduced += res.yaw_scale < 1.0
            self.roll_pitch_reduced += res.roll_pitch_scale < 1.0
            self.thrust_clipped += res.thrust_clipped
        rows = res.u.tolist()
        sat = res.saturated.tolist()
        for m, pub, row, s in zip(self._msgs, self._pubs, rows, sat):
            m.header.stamp, m.step = msg.header.stamp, msg.step
            pub.publish(fill_agent_command(m, row, s))

    def _publish_diagnostics(self) -> None:
        if self.invalid_commands:
            level, message = ERROR, "non-finite system commands"
        elif self.saturated_commands:
            level, message = WARN, "saturation"
        else:
            level, message = OK, "ok"
        kv = {"mode": self.allocator.config.mode, "moment_force_weight_ratio":
              f"{self.allocator.ratio:.6g}", "commands": self.commands,
              "saturated_commands": self.saturated_commands, "yaw_reduced": self.yaw_reduced,
              "roll_pitch_reduced": self.roll_pitch_reduced,
              "thrust_clipped": self.thrust_clipped, "invalid_commands": self.invalid_commands,
              **dict(self.writers.values())}
        self._diagnostics.publish(Status("allocator", level, message, tuple(kv.items())))


main = node_main(AllocatorNode)

if __name__ == "__main__":
    raise SystemExit(main())
