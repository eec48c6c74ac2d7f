"""The sim's per-step publishers and their messages: one reused message per topic, filled from
a ``SimStep`` (``coquad_sim.core``) by the ``coquad_ros`` fillers the in-process runner's
record uses too. Node-side.

The agents' reports of a step go out before its state; in lockstep, when one says a change of
health, the sim waits (at most ``STATUS_ACK_TIMEOUT_S``, counted) until every reader has
acknowledged them: the allocator then has the report of step k before it allocates the
commands of step k."""

from __future__ import annotations

from geometry_msgs.msg import Vector3Stamped
from nav_msgs.msg import Odometry
from rclpy.duration import Duration
from rosgraph_msgs.msg import Clock
from visualization_msgs.msg import MarkerArray

from coquad_interfaces.msg import AgentStatus, SensorStep, SystemState
from coquad_ros import qos, telemetry, topics
from coquad_ros.conversions import fill_agent_status, new_agent_status, state_writer
from coquad_ros.marker_wire import MarkerWriter
from coquad_ros.odometry_wire import OdometryWriter
from coquad_ros.sensor_messages import (
    SensorMessageConfig,
    fill_manifest,
    new_manifest,
    sample_messages,
    sensor_topics,
)
from coquad_ros.wire import clock_message
from coquad_sim.core import SimCore, SimStep

#: [s] wall time the sim waits for its readers' acknowledgement of a changed agent report
STATUS_ACK_TIMEOUT_S = 1.0


class SimPublishers:
    """The ``sim`` node ``node``'s step messages: /clock, the sensors and their manifest (with
    sensing), the state (``coquad/ground_truth`` with sensing, else ``coquad/state``), the
    odometry, markers and wind."""

    def __init__(self, node, core: SimCore) -> None:
        self.core = core
        pub = node.create_publisher
        self.clock_pub = pub(Clock, topics.CLOCK, qos.CLOCK)
        sensed = sensor_topics(core.sensing.profile, core.n_agents)
        self.sensor_pubs = {t.name: pub(t.channel.msg_type, t.name, qos.CONTROL) for t in sensed}
        if core.suite is not None:
            self.message_config = SensorMessageConfig.from_sensing(core.sensing)
            self.manifest_pub = pub(SensorStep, topics.SENSOR_STEP, qos.CONTROL)
            self.manifest = new_manifest([t.name for t in sensed])
        #: the state's publisher (the graph checks count its readers)
        self.state_pub = pub(SystemState, topics.GROUND_TRUTH if core.suite is not None
                             else topics.STATE, qos.CONTROL)
        self.odom_pub = pub(Odometry, topics.ODOMETRY, qos.TELEMETRY)
        self.marker_pub = pub(MarkerArray, topics.MARKERS, qos.TELEMETRY)
        self.wind_pub = pub(Vector3Stamped, topics.WIND, qos.TELEMETRY)
        self.state_wire = state_writer()
        self.odom = OdometryWriter()
        self.markers = MarkerWriter(core.model)
        self.wind_msg = telemetry.new_wind()
        n = core.n_agents
        self.status_pubs = [pub(AgentStatus, topics.agent_status(j), qos.AGENT_STATUS)
                            for j in range(1, n + 1)]
        self.status_msgs = [new_agent_status(j) for j in range(1, n + 1)]
        self.lockstep = core.config.mode == "lockstep"
        #: changed reports not acknowledged by every reader within STATUS_ACK_TIMEOUT_S
        self.ack_timeouts = 0
        self._ack_timeout = Duration(seconds=STATUS_ACK_TIMEOUT_S)

    def publish(self, out: SimStep, wait_acks: bool = True) -> None:
        """Publish the messages of step ``out.step`` up to its state (/clock first, the state
        after the sensors: a reader of the state has the step's sensor messages before it).
        ``wait_acks``: in lockstep, wait for the acknowledgement of a changed report (not
        while a node is dead: a dead reader stays matched until its lease ends, and the sim
        then steps on in real time)."""
        k, ns = out.step, out.stamp_ns
        sec, nsec = divmod(ns, 1_000_000_000)
        self.clock_pub.publish(clock_message(sec, nsec))
        if out.agent_reports:
            self._publish_reports(out, sec, nsec, wait_acks)
        if self.core.suite is not None:
            sensed = sample_messages(out.samples, self.message_config)
            for name, msg in sensed:
                self.sensor_pubs[name].publish(msg)
            self.manifest_pub.publish(fill_manifest(self.manifest, k, ns, sensed))
        # its bytes (coquad_ros.wire): the message rclpy would write, without its conversion
        self.state_pub.publish(self.state_wire.pack(sec, nsec, k, *out.state.tolist()))

    def telemetry(self, out: SimStep) -> None:
        """Publish the odometry, markers and wind of step ``out.step`` (those it has)."""
        sec, nsec = divmod(out.stamp_ns, 1_000_000_000)
        if out.odometry_quaternion is not None:
            self.odom_pub.publish(self.odom.pack(out.state, out.odometry_quaternion, sec, nsec))
        if out.markers:
            self.marker_pub.publish(self.markers.pack(out.state, sec, nsec,
                                                      out.rotor_thrusts_n))
        if out.wind_ned_m_s is not None:
            self.wind_pub.publish(telemetry.fill_wind(self.wind_msg, out.wind_ned_m_s,
                                                      sec, nsec))

    def _publish_reports(self, out: SimStep, sec: int, nsec: int, wait_acks: bool) -> None:
        pubs = []
        for r in out.agent_reports:
            msg, pub = self.status_msgs[r.agent - 1], self.status_pubs[r.agent - 1]
            msg.header.stamp.sec, msg.header.stamp.nanosec = sec, nsec
            pub.publish(fill_agent_status(msg, r))
            pubs.append(pub)
        if out.health_changed and self.lockstep and wait_acks:
            for pub in pubs:
                if not pub.wait_for_all_acked(self._ack_timeout):
                    self.ack_timeouts += 1
