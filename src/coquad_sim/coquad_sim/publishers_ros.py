"""The sim's per-step publishers and their messages: one reused message per topic, filled from
a ``SimStep`` (``coquad_sim.core``) by the ``coquad_ros`` fillers the in-process runner's
record uses too. Node-side."""

from __future__ import annotations

from geometry_msgs.msg import Vector3Stamped
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from visualization_msgs.msg import MarkerArray

from coquad_interfaces.msg import SensorStep, SystemState
from coquad_ros import qos, telemetry, topics
from coquad_ros.conversions import fill_state, new_state
from coquad_ros.sensor_messages import (
    SensorMessageConfig,
    fill_manifest,
    new_manifest,
    sample_messages,
    sensor_topics,
)
from coquad_sim.core import SimCore, SimStep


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
        self.clock_msg, self.state_msg = Clock(), new_state()
        self.odom_msg = telemetry.new_odometry()
        self.markers = telemetry.new_markers(core.model)
        self.wind_msg = telemetry.new_wind()

    def publish(self, out: SimStep) -> None:
        """Publish the messages of step ``out.step`` (/clock first, the state after the
        sensors: a reader of the state has the step's sensor messages before it)."""
        k, ns = out.step, out.stamp_ns
        sec, nsec = divmod(ns, 1_000_000_000)
        clock = self.clock_msg.clock
        clock.sec, clock.nanosec = sec, nsec
        self.clock_pub.publish(self.clock_msg)
        if self.core.suite is not None:
            sensed = sample_messages(out.samples, self.message_config)
            for name, msg in sensed:
                self.sensor_pubs[name].publish(msg)
            self.manifest_pub.publish(fill_manifest(self.manifest, k, ns, sensed))
        msg = self.state_msg
        msg.header.stamp.sec, msg.header.stamp.nanosec, msg.step = sec, nsec, k
        self.state_pub.publish(fill_state(msg, out.state))
        if out.odometry_quaternion is not None:
            self.odom_pub.publish(telemetry.fill_odometry(
                self.odom_msg, out.state, out.odometry_quaternion, sec, nsec))
        if out.markers:
            self.marker_pub.publish(telemetry.fill_markers(self.markers, self.core.model,
                                                           out.state, sec, nsec))
        if out.wind_ned_m_s is not None:
            self.wind_pub.publish(telemetry.fill_wind(self.wind_msg, out.wind_ned_m_s,
                                                      sec, nsec))
