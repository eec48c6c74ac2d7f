"""The ``estimator`` node: every agent's sensor topics -> ``coquad/state`` (docs/interfaces.md).

Thin: messages -> readings (``coquad_ros.sensor_messages``) -> ``EstimatorCore`` (core.py,
which the in-process campaign runner calls too) -> ``SystemState``. This node decides which
messages make a step, by ``step_source``:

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

from collections import deque
from functools import partial

from diagnostic_msgs.msg import DiagnosticArray
from rclpy.node import Node

from coquad_estimation.core import EstimatorCore, read
from coquad_estimation.params import ESTIMATOR_NODE_PARAMETERS, estimator_config
from coquad_interfaces.msg import AgentCommand, SensorStep, SystemState
from coquad_model.model import VehicleModel
from coquad_model.params import vehicle_from_parameters
from coquad_ros import qos, topics
from coquad_ros.conversions import fill_state
from coquad_ros.diagnostics import status_message
from coquad_ros.node_main import configure_or_destroy, log_events, run_node
from coquad_ros.parameters import declare_specs
from coquad_ros.sensor_messages import sensor_topics, stamp_ns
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
        self._state = SystemState()
        self._state.header.frame_id = topics.WORLD_FRAME_NED
        self._state_pub = self.create_publisher(SystemState, topics.STATE, qos.CONTROL)
        self._diag_pub = self.create_publisher(DiagnosticArray, topics.DIAGNOSTICS,
                                               qos.TELEMETRY)
        #: the sensor topics read, by name
        self.sensor_topics = {t.name: t for t in sensor_topics(c.profile, n)}
        self._queues: dict[str, deque] = {}
        self.writers = gate = WriterGate(self)     # only the contract's writers are heard
        for name, t in self.sensor_topics.items():
            self._queues[name] = deque()
            self.create_subscription(t.channel.msg_type, name,
                                     gate.wrap(name, partial(self._on_sensor, name)),
                                     qos.CONTROL)
        self._manifests: dict[int, SensorStep] = {}
        if c.step_source == "manifest":
            self.create_subscription(SensorStep, topics.SENSOR_STEP,
                                     gate.wrap(topics.SENSOR_STEP, self._on_manifest, msg_step),
                                     qos.CONTROL)
        self._stepping = {"imu": topics.agent_imu,
                          "odometry": topics.agent_odometry}.get(c.step_source)
        if c.step_source == "timer":
            if self.get_parameter("use_sim_time").value:
                raise ValueError("step_source: timer steps on the system clock: set "
                                 "use_sim_time false (and put the vehicles' stamps on it: "
                                 "PX4's UXRCE_DDS_SYNCT 1)")
            self.create_timer(1.0 / values["control_rate_hz"], self._on_timer)
        self._command_sets: dict[int, dict[int, AgentCommand]] = {}  # stamp -> agent -> msg
        self._commanded_ns: int | None = None       # stamp of the newest complete set
        self._last_fused_ns: int | None = None
        self._plant_ns = -1                           # stamp of the newest manifest
        if c.profile == "odometry":
            for j in range(n):
                self.create_subscription(AgentCommand, topics.agent_command(j + 1), gate.wrap(
                    topics.agent_command(j + 1), partial(self._on_command, j), msg_step),
                    qos.CONTROL)
        self._step_clock = StepClock(self)
        self._next_step = None
        self._hw_step = 0
        self.get_logger().info(
            f"estimator ready: {n} agents, profile {c.profile}, step source {c.step_source}, "
            f"history {c.history_s:g} s; waiting for the sensors")

    def _step(self, k: int, t_ns: int, stamp, taken: dict[str, list]) -> None:
        if stamp is not None:
            self._step_clock.tick(stamp)
        topics_, c = self.sensor_topics, self.config
        out = self.core.step(k, t_ns, [read(topics_[name], m, c)
                                       for name, msgs in taken.items() for m in msgs])
        log_events(self.get_logger(), out.events, throttle_s=1.0)
        if out.state is not None:
            msg = self._state
            msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(t_ns, 1_000_000_000)
            msg.step = k
            self._state_pub.publish(fill_state(msg, out.state))
        if out.status is not None:
            self._diag_pub.publish(status_message(with_values(out.status, self.writers),
                                                  t_ns))
        self._last_fused_ns = t_ns

    # ------------------------------------------------------------------ commands
    def _on_command(self, j: int, msg: AgentCommand) -> None:
        t = stamp_ns(msg.header.stamp)
        if self._commanded_ns is not None and t <= self._commanded_ns:
            return                                # a replay (transient local) or late
        got = self._command_sets.setdefault(t, {})
        got[j] = msg
        if len(got) < self.n:
            # a set an agent never completes (its commands stopped) goes after history_s
            keep = t - round(self.config.history_s * 1e9)
            for old in [s for s in self._command_sets if s < keep]:
                del self._command_sets[old]
            return
        for old in [s for s in self._command_sets if s <= t]:
            done = self._command_sets.pop(old)
            if old == t:
                log_events(self.get_logger(), self.core.add_commands(
                    self._applied_ns(t), [[m.thrust_n, m.moment_x_nm, m.moment_y_nm,
                                           m.moment_z_nm] for _, m in sorted(done.items())]),
                    throttle_s=1.0)
        self._commanded_ns = t
        if self.config.step_source == "manifest":
            self._try_steps()
        elif self.config.step_source == "odometry":
            self._try_stamp_step()

    def _applied_ns(self, stamp: int) -> int:
        """When the plant applies the commands of the state stamped ``stamp``. Lockstep: from
        that state on. Real time: a command acts from when it reaches the vehicle, and the
        estimator hears it about then, so from the newest time it knows the plant at, if
        later: the sim's newest manifest (the sim holds a late command until its next step),
        the node's clock (the system clock with real vehicles; on sim time the last step
        fused)."""
        if self.config.lockstep:
            return stamp
        return max(stamp, self._plant_ns, self.get_clock().now().nanoseconds)

    def _commands_due(self, newer: bool) -> bool:
        """Lockstep, odometry profile: the commands that answered the last fused state are
        in (or ``newer``: a later step's messages show the plant went on without them)."""
        if self.config.profile != "odometry" or not self.config.lockstep \
                or self._last_fused_ns is None or newer:
            return True
        return self._commanded_ns is not None and self._commanded_ns >= self._last_fused_ns

    # ------------------------------------------------------------------ inputs
    def _on_sensor(self, name: str, msg) -> None:
        self._queues[name].append(msg)
        if self.config.step_source == "manifest":
            self._try_steps()
        elif self.sensor_topics[name].channel.name == self.config.step_source:
            self._try_stamp_step()

    def _on_manifest(self, msg: SensorStep) -> None:
        self._manifests[msg.step] = msg
        self._plant_ns = max(self._plant_ns, stamp_ns(msg.header.stamp))
        if self._next_step is None or msg.step < self._next_step:
            self._next_step = msg.step
        self._try_steps()

    def _try_steps(self) -> None:
        while self._next_step in self._manifests:
            m = self._manifests[self._next_step]
            counts = dict(zip(m.topics, m.counts))
            if any(len(self._queues.get(t, ())) < c for t, c in counts.items() if c):
                return
            if not self._commands_due(self._next_step + 1 in self._manifests):
                return
            del self._manifests[self._next_step]
            taken = {t: [self._queues[t].popleft() for _ in range(c)]
                     for t, c in counts.items() if c and t in self._queues}
            self._step(m.step, stamp_ns(m.header.stamp), m.header.stamp, taken)
            self._next_step += 1

    def _try_stamp_step(self) -> None:
        """Step on each set of the stepping kind's messages (IMU or odometry) of one stamp,
        one per agent, with every other measurement that has arrived.

        An agent that falls silent while another's samples run more than ``agent_timeout_s``
        past the oldest one waiting is left out of that step (the odometry fusion reports it
        lost, the IMU estimator skips the step with a warning): one vehicle that stops must
        not stall the state, nor let the others' samples pile up. A sample stamped at or
        before the last step fused (a backlog delivered late) is dropped and counted
        ``too_old``: the state's stamp never goes back."""
        kind, make = self.config.step_source, self._stepping
        heads = [self._queues[make(j)] for j in range(1, self.n + 1)]
        wait_ns = round(self.config.agent_timeout_s * 1e9)
        while any(heads):
            last = self._last_fused_ns
            if last is not None:
                for q in heads:
                    while q and stamp_ns(q[0].header.stamp) <= last:
                        q.popleft()
                        self.core.fusion.counters.too_old += 1
                if not any(heads):
                    return
            stamps = [stamp_ns(q[0].header.stamp) for q in heads if q]
            if all(heads):
                t = max(stamps)
                for q in heads:                  # drop samples no other agent has
                    if stamp_ns(q[0].header.stamp) < t:
                        q.popleft()
                if not all(heads) or any(stamp_ns(q[0].header.stamp) != t for q in heads):
                    continue
                newer = any(len(q) > 1 for q in heads)
            else:
                t = min(stamps)
                if max(stamp_ns(q[-1].header.stamp) for q in heads if q) - t <= wait_ns:
                    return                       # the silent agents may yet answer
                newer = True
            if not self._commands_due(newer):
                return
            taken = {name: list(q) for name, q in self._queues.items()
                     if self.sensor_topics[name].channel.name != kind}
            for name in taken:
                self._queues[name].clear()
            stamp = None
            for j, q in enumerate(heads, 1):
                if q and stamp_ns(q[0].header.stamp) == t:
                    taken[make(j)] = [q.popleft()]
                    stamp = taken[make(j)][0].header.stamp
            self._step(self._hw_step, t, stamp, taken)
            self._hw_step += 1

    def _on_timer(self) -> None:
        taken = {name: list(q) for name, q in self._queues.items() if q}
        if not taken and not self.core.heard_from_any:
            return                                # no vehicle heard from yet
        for q in self._queues.values():
            q.clear()
        self._step(self._hw_step, self.get_clock().now().nanoseconds, None, taken)
        self._hw_step += 1


def main(args=None) -> int:
    return run_node(EstimatorNode, args)


if __name__ == "__main__":
    raise SystemExit(main())
