"""The bridge's messages: PX4's offboard heartbeat and VehicleCommand (of the release line's
definitions, ``px4_class``), and the REP-103 odometry the estimator reads (from PX4's), filled
from the pure conversions (``odometry.py``, ``offboard.py``); and the bridge's status.
Node-side."""

from __future__ import annotations

from nav_msgs.msg import Odometry

from coquad_model.status import ERROR, OK, WARN, Status
from coquad_px4 import qos_ros
from coquad_px4 import topics as px4_topics
from coquad_px4.odometry import px4_stamp_ns, px4_to_rep103
from coquad_px4.offboard import Phase
from coquad_ros import topics
from px4_msgs import msg as px4_msg


def px4_class(topic):
    """The px4_msgs class of ``topic`` (``releases.Px4Topic``) on its release line: v1.15's
    ``VehicleStatus`` is ``VehicleStatusV0``, built with PX4's DDS type name of
    ``VehicleStatus`` (``src/px4_msgs/README.md``)."""
    return getattr(px4_msg, topic.layout)


class ToPx4:
    """The bridge's writers to PX4 (``fmu/in``) on ``node`` for PX4 ``release``
    (``releases.Release``): the offboard heartbeat, the newest thrust and torque setpoints
    (``normalisation.Px4Allocation``'s; ``timestamp_sample`` the command's stamp,
    ``timestamp`` when sent) and VehicleCommand, each of the line's definition."""

    def __init__(self, node, release) -> None:
        self.mode_pub, self.thrust_pub, self.torque_pub, self.command_pub = (
            node.create_publisher(px4_class(t), t.name, qos_ros.TO_PX4) for t in map(
                release.topic, (px4_topics.OFFBOARD_CONTROL_MODE, px4_topics.THRUST_SETPOINT,
                                px4_topics.TORQUE_SETPOINT, px4_topics.VEHICLE_COMMAND)))
        self.thrust, self.torque = self.thrust_pub.msg_type(), self.torque_pub.msg_type()
        self.have = False        # a setpoint was set: the heartbeat repeats it

    def set(self, sample_us: int, out) -> None:
        """The setpoints of the command stamped ``sample_us`` [us], normalised: ``out``."""
        self.thrust.timestamp_sample = self.torque.timestamp_sample = sample_us
        self.thrust.xyz = out.thrust_frd.tolist()
        self.torque.xyz = out.torque_frd.tolist()
        self.have = True

    def publish(self, now_us: int) -> None:
        """The newest setpoints, sent at ``now_us``."""
        self.thrust.timestamp = self.torque.timestamp = now_us
        self.thrust_pub.publish(self.thrust)
        self.torque_pub.publish(self.torque)

    def heartbeat(self, now_us: int) -> None:
        """The offboard heartbeat (thrust and torque setpoints follow), then the newest
        setpoints if there are any."""
        mode = self.mode_pub.msg_type()
        mode.timestamp = now_us
        mode.thrust_and_torque = True
        self.mode_pub.publish(mode)
        if self.have:
            self.publish(now_us)

    def command(self, c, now_us: int, config):
        """Send the ``offboard.Command`` ``c`` to the bridge's PX4 (``config``:
        ``BridgeConfig``); the VehicleCommand sent."""
        cmd = self.command_pub.msg_type()
        cmd.timestamp = now_us
        cmd.command, cmd.param1, cmd.param2 = c.command, float(c.param1), float(c.param2)
        cmd.target_system = config.sequencer.target_system
        cmd.target_component = 1
        cmd.source_system = config.source_system
        cmd.source_component = config.source_component
        cmd.from_external = True
        self.command_pub.publish(cmd)
        return cmd


def px4_odometry(msg, config, now_ns: int) -> tuple[Odometry, bool]:
    """PX4's ``VehicleOdometry`` ``msg`` as ``agent_j/odometry``, stamped by PX4 or with
    ``now_ns`` (``config.odometry_stamp``), and whether its heading is referenced (north).
    Raises ``OdometryError`` when it cannot be converted."""
    o = px4_to_rep103(msg.pose_frame, msg.position, msg.q, msg.velocity_frame, msg.velocity,
                      msg.angular_velocity, msg.position_variance, msg.orientation_variance,
                      msg.velocity_variance)
    stamp_ns = (px4_stamp_ns(msg.timestamp_sample, msg.timestamp)
                if config.odometry_stamp == "px4" else now_ns)
    return odometry_message(o, config.agent_index, stamp_ns), o.heading_referenced


def odometry_message(o, agent_index: int, stamp_ns: int) -> Odometry:
    """PX4's odometry converted (``odometry.px4_to_rep103``) as ``agent_j/odometry``: pose in
    ``map`` (ENU), twist in ``agent_j/base_link`` (FLU), stamped ``stamp_ns``."""
    out = Odometry()
    out.header.stamp.sec, out.header.stamp.nanosec = divmod(stamp_ns, 10**9)
    out.header.frame_id = topics.WORLD_FRAME_ENU
    out.child_frame_id = topics.agent_flu_frame(agent_index)
    p, q = out.pose.pose.position, out.pose.pose.orientation
    p.x, p.y, p.z = o.position_enu_m.tolist()
    q.w, q.x, q.y, q.z = o.q_enu_flu.tolist()
    t = out.twist.twist
    t.linear.x, t.linear.y, t.linear.z = o.velocity_flu_m_s.tolist()
    t.angular.x, t.angular.y, t.angular.z = o.angular_velocity_flu_rad_s.tolist()
    out.pose.covariance = o.pose_covariance.ravel().tolist()
    out.twist.covariance = o.twist_covariance.ravel().tolist()
    return out


def bridge_status(seq, config, counters: dict, release_hint: str = "") -> Status:
    """The bridge's status (``px4_bridge: agent_j``): the sequencer ``seq``'s phase and
    counters, the node's ``counters``; ``release_hint`` (``releases.line_hint``) when PX4
    speaks another release line than ``px4_release``."""
    if release_hint:
        level, message = ERROR, release_hint
    elif seq.phase is Phase.FAILED:
        level, message = ERROR, seq.error
    elif seq.watchdog_trips or counters["clamped"] or counters["invalid"]:
        level, message = WARN, f"{seq.phase.value} (see counters)"
    else:
        level, message = OK, seq.phase.value
    kv = {"phase": seq.phase.value, "px4_release": config.px4_release,
          "target_system": config.sequencer.target_system,
          "nav_state": seq.nav_state, "arming_state": seq.arming_state,
          "watchdog_trips": seq.watchdog_trips, "failsafe_actions": seq.failsafe_actions,
          "ack_timeouts": seq.ack_timeouts, "rejections": seq.rejections, **counters}
    return Status(f"px4_bridge: agent_{config.agent_index}", level, message, tuple(kv.items()))
