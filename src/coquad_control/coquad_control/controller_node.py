"""``controller`` node: state k + reference k-1 -> system command k (docs/interfaces.md).

Thin: reads the messages' bytes into float lists (``coquad_ros.conversions``'s CDR readers
and writers: rclpy's message objects cost more than the node's own work), pairs states and
references with ``ReferenceMatcher`` (the step protocol: state k + the reference computed
from state k-1), calls ``ControllerCore``, publishes. In lockstep a state whose reference
has not arrived waits for at most ``reference_timeout_s`` of wall time, after which the
newest reference is used and a warning is logged (throttled) and counted; in real time
(``lockstep`` false) it takes the newest at once (counted). With no reference ever
received and no reference publisher in the graph, it commands zero thrust at once.
"""

from __future__ import annotations

from rcl_interfaces.msg import SetParametersResult
from rclpy.clock import Clock, ClockType
from rclpy.node import Node

from coquad_control.controller_core import ControllerCore
from coquad_control.params import CONTROLLER_NODE_PARAMETERS, controller_config
from coquad_control.reference_matcher import ReferenceMatcher
from coquad_interfaces.msg import AttitudeReference, SystemCommand, SystemState, TrackingError
from coquad_model.model import VehicleModel
from coquad_model.params import vehicle_from_parameters
from coquad_ros import qos, topics
from coquad_ros.conversions import (
    Stepped,
    read_reference,
    read_state,
    system_command_writer,
    tracking_error_writer,
)
from coquad_ros.diagnostics import DiagnosticsPublisher
from coquad_ros.node_main import node_main
from coquad_ros.parameters import declare_specs, dynamic_changes
from coquad_ros.step_clock import StepClock
from coquad_ros.wire import header_step
from coquad_ros.writer_gate import WriterGate, with_values

_THROTTLE_S = 2.0


class ControllerNode(Node):
    """The central controller (TLQR or PD) of the rigid system."""

    def __init__(self, **kwargs) -> None:
        super().__init__("controller", **kwargs)
        values = declare_specs(self, CONTROLLER_NODE_PARAMETERS)
        self.model = VehicleModel.from_description(vehicle_from_parameters(values))
        self._values = values
        self._ref_timeout_s = self._check_timeout(values["reference_timeout_s"])
        self.core = ControllerCore(self.model, controller_config(values))
        self.add_on_set_parameters_callback(self._on_set_parameters)

        # the published and the read messages as bytes (coquad_ros.wire): the same messages
        # on the wire, without rclpy's conversion of message objects
        self._cmd, self._err = system_command_writer(), tracking_error_writer()
        self._cmd_pub = self.create_publisher(SystemCommand, topics.SYSTEM_COMMAND, qos.CONTROL)
        self._err_pub = self.create_publisher(TrackingError, topics.TRACKING_ERROR,
                                              qos.TELEMETRY)
        self._diagnostics = DiagnosticsPublisher(self)
        self.writers = gate = WriterGate(self)     # only the contract's writers are heard
        self.create_subscription(SystemState, topics.STATE,
                                 gate.wrap(topics.STATE, self._on_state, header_step),
                                 qos.CONTROL, raw=True)
        self.create_subscription(AttitudeReference, topics.REFERENCE,
                                 gate.wrap(topics.REFERENCE, self._on_reference, header_step),
                                 qos.CONTROL, raw=True)
        self._step_clock = StepClock(self)

        self.matcher = ReferenceMatcher(wait=bool(values["lockstep"]))
        self.steps = 0
        self._reported_mode = None
        steady = Clock(clock_type=ClockType.STEADY_TIME)
        self._timeout_timer = self.create_timer(self._ref_timeout_s, self._on_ref_timeout,
                                                clock=steady, autostart=False)
        self.create_timer(1.0, self._publish_diagnostics, clock=steady)
        self.get_logger().info(self.core.describe())

    # --- parameters -------------------------------------------------------------------
    @staticmethod
    def _check_timeout(v: float) -> float:
        if not v > 0.0:
            raise ValueError(f"reference_timeout_s: must be > 0, got {v}")
        return float(v)

    def _on_set_parameters(self, params) -> SetParametersResult:
        candidate = {**self._values, **dynamic_changes(CONTROLLER_NODE_PARAMETERS, params)}
        try:
            timeout = self._check_timeout(candidate["reference_timeout_s"])
            config = controller_config(candidate)
            if config != self.core.config:
                self.core.reconfigure(config)     # raises, keeping the old law, if refused
        except (ValueError, TypeError) as exc:
            return SetParametersResult(successful=False, reason=str(exc))
        self._values = candidate
        if timeout != self._ref_timeout_s:
            self._ref_timeout_s = timeout
            self._timeout_timer.timer_period_ns = int(timeout * 1e9)
        self.get_logger().info("parameters accepted: " + self.core.describe())
        return SetParametersResult(successful=True)

    # --- step protocol (coquad_control.reference_matcher) ------------------------------
    @property
    def reference_timeouts(self) -> int:
        return self.matcher.timeouts

    def _on_reference(self, data: bytes) -> None:
        ref = read_reference(data)
        ready = self.matcher.add_reference(ref.step, ref.values)
        if ready is not None:
            self._timeout_timer.cancel()
            self._process(*ready)

    def _on_state(self, data: bytes) -> None:
        state = read_state(data)
        self._step_clock.tick_ns(state.stamp_ns)
        if self.matcher.pending is not None:   # a newer state overtook the buffered one
            self._on_ref_timeout()
        ready = self.matcher.add_state(state.step, state)
        if ready is not None:
            self._process(*ready)
        else:
            self._timeout_timer.reset()

    def _on_ref_timeout(self) -> None:
        self._timeout_timer.cancel()
        m = self.matcher
        ready = m.time_out()
        if ready is None:
            return
        self.get_logger().warn(
            f"reference of step {ready[0].step - 1} not received within "
            f"{self._ref_timeout_s:g} s; using step {m.newest_step} "
            f"({m.timeouts} timeouts)", throttle_duration_sec=_THROTTLE_S)
        self._process(*ready)

    def _process(self, state: Stepped, ref: list[float] | None) -> None:
        sec, nsec, k = state.sec, state.nanosec, state.step
        core = self.core
        # plain lists: the core and law work on floats (cheaper than a (15,) array here)
        mode = core.update(sec + 1e-9 * nsec, state.values, ref)
        self._cmd_pub.publish(self._cmd.pack(sec, nsec, k, *core.command))
        degraded = bool(core.degraded)
        self._err_pub.publish(self._err.pack(sec, nsec, k, *core.error, degraded))
        self.steps += 1
        if mode != self._reported_mode:
            self._publish_diagnostics()     # the record has the step of the change, not ~1 s later
        if degraded:
            self.get_logger().warn(
                f"non-finite state or reference at step {k}: {mode} "
                f"({core.bad_input_steps} bad steps, {core.failsafe_steps} in failsafe)",
                throttle_duration_sec=_THROTTLE_S)

    def _publish_diagnostics(self) -> None:
        self._reported_mode = self.core.mode
        self._diagnostics.publish(with_values(self.core.status(self.steps, self.matcher),
                                              self.writers))


main = node_main(ControllerNode)

if __name__ == "__main__":
    raise SystemExit(main())
