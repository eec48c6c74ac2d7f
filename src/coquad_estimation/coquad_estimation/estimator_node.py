"""The ``estimator`` node: every agent's sensor topics -> ``coquad/state`` (docs/interfaces.md).

Thin: messages -> readings (``coquad_ros.sensor_messages``) -> ``StepAssembler``
(assembly.py: which readings make a step, and when it is complete) -> ``EstimatorCore``
(core.py, which the in-process campaign runner calls too) -> ``SystemState``. The steps, by
``step_source``:

- ``manifest`` (lockstep, the sim): step k is fused once the sim's ``coquad/sensor_step`` of
  step k is in *and* every message it announces (per topic, in the order received: one writer
  per topic, reliable, so the order is the sim's); measurements are processed in a fixed
  order (stamp, kind, agent), so the state does not depend on arrival order across topics;
- ``imu`` (hardware): step on each set of IMU messages of one stamp (one per agent), with
  whatever other measurements have arrived; the step counts from 0;
- ``odometry`` (odometry profile, a lockstep plant that stamps every vehicle alike, such as
  the PX4 stand-in): step on each set of odometry messages of one stamp, one per agent (an
  agent silent for ``agent_timeout_s`` of the others' stamps is left out: reported lost);
- ``timer`` (odometry profile, real vehicles, ``use_sim_time`` false): step at
  ``control_rate_hz`` on the system clock with the odometry that has arrived, each agent's
  newest carried to the tick's time; nothing is published before a first valid sample.

The odometry profile also reads every ``agent_j/cmd`` (the commands the plant applies) to
carry each agent's sample to the step's time through the rigid body's dynamics
(``OdometryFusion.carry``). In lockstep (``lockstep`` true, stepped by ``manifest`` or
``odometry``) a step waits for the commands that answered the previous state, from every
agent, so that the same commands are used in every run; a newer step's sensor messages end
the wait (the plant went on without them: its own failsafe). In real time (``lockstep``
false, or ``timer``) the commands are used as they arrive: waiting would make a late
command delay the next state too.

Publishes ``coquad/state`` (stamp and step of the step fused) and the estimator's status on
``/diagnostics`` (level WARN with the lost agents named, ERROR when degraded).
"""

from __future__ import annotations

from functools import partial

from rclpy.node import Node

from coquad_estimation.assembly import StepAssembler
from coquad_estimation.core import EstimatorCore, read
from coquad_estimation.params import ESTIMATOR_NODE_PARAMETERS, estimator_config
from coquad_interfaces.msg import AgentCommand, SensorStep, SystemState
from coquad_model.model import VehicleModel
from coquad_model.params import vehicle_from_parameters
from coquad_model.stamps import time_ns
from coquad_ros import qos, topics
from coquad_ros.conversions import fill_state, new_state
from coquad_ros.diagnostics import DiagnosticsPublisher
from coquad_ros.node_main import configure_or_destroy, log_events, node_main
from coquad_ros.parameters import declare_specs
from coquad_ros.sensor_messages import sensor_topics
from coquad_ros.step_clock import StepClock
from coquad_ros.writer_gate import WriterGate, msg_step, with_values


class EstimatorNode(Node):
    """State estimator node ``estimator``. ``kwargs`` go to ``rclpy.node.Node``."""

    def __init__(self, **kwargs) -> None:
        super().__init__("estimator", **kwargs)
        configure_or_destroy(self, self._configure)

    def _configure(self) -> None:
        values = declare_specs(self, ESTIMATOR_NODE_PARAMETERS)
        self.config = c = estimator_config(values)
        self.core = EstimatorCore(VehicleModel.from_description(vehicle_from_parameters(values)),
                                  c)
        n = self.n = self.core.n
        self._state = new_state()
        self._state_pub = self.create_publisher(SystemState, topics.STATE, qos.CONTROL)
        self._diagnostics = DiagnosticsPublisher(self)
        #: the sensor topics read, by name
        self.sensor_topics = {t.name: t for t in sensor_topics(c.profile, n)}
        #: which readings make a step (coquad_estimation.assembly)
        self.assembler = StepAssembler(self.core, self.sensor_topics.values(),
                                       lambda: self.get_clock().now().nanoseconds)
        self.writers = gate = WriterGate(self)     # only the contract's writers are heard
        for name, t in self.sensor_topics.items():
            self.create_subscription(t.channel.msg_type, name,
                                     gate.wrap(name, partial(self._on_sensor, name)),
                                     qos.CONTROL)
        if c.step_source == "manifest":
            self.create_subscription(SensorStep, topics.SENSOR_STEP,
                                     gate.wrap(topics.SENSOR_STEP, self._on_manifest, msg_step),
                                     qos.CONTROL)
        if c.step_source == "timer":
            if self.get_parameter("use_sim_time").value:
                raise ValueError("step_source: timer steps on the system clock: set "
                                 "use_sim_time false (and put the vehicles' stamps on it: "
                                 "PX4's UXRCE_DDS_SYNCT 1)")
            self.create_timer(1.0 / values["control_rate_hz"], self._on_timer)
        if c.profile == "odometry":
            for j in range(n):
                self.create_subscription(AgentCommand, topics.agent_command(j + 1), gate.wrap(
                    topics.agent_command(j + 1), partial(self._on_command, j), msg_step),
                    qos.CONTROL)
        self._step_clock = StepClock(self)
        self.get_logger().info(
            f"estimator ready: {n} agents, profile {c.profile}, step source {c.step_source}, "
            f"history {c.history_s:g} s; waiting for the sensors")

    def _publish(self, fused) -> None:
        for f in fused:
            if f.step is not None and f.on_stamp:
                self._step_clock.tick_ns(f.stamp_ns)
            log_events(self.get_logger(), f.out.events, throttle_s=1.0)
            if f.out.state is not None:
                msg = self._state
                msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(f.stamp_ns,
                                                                        1_000_000_000)
                msg.step = f.step
                self._state_pub.publish(fill_state(msg, f.out.state))
            if f.out.status is not None:
                self._diagnostics.publish(with_values(f.out.status, self.writers),
                                         f.stamp_ns)

    def _on_command(self, j: int, msg: AgentCommand) -> None:
        self._publish(self.assembler.command(j, time_ns(msg.header.stamp), [
            msg.thrust_n, msg.moment_x_nm, msg.moment_y_nm, msg.moment_z_nm]))

    def _on_sensor(self, name: str, msg) -> None:
        self._publish(self.assembler.sensor(name, read(self.sensor_topics[name], msg,
                                                       self.config)))

    def _on_manifest(self, msg: SensorStep) -> None:
        self._publish(self.assembler.manifest(msg.step, time_ns(msg.header.stamp),
                                              dict(zip(msg.topics, msg.counts))))

    def _on_timer(self) -> None:
        self._publish(self.assembler.timer(self.get_clock().now().nanoseconds))


main = node_main(EstimatorNode)

if __name__ == "__main__":
    raise SystemExit(main())
