"""Topic and service names of the coquad graph (the contract is docs/interfaces.md).

Names are relative so that the whole graph can run under a namespace; with no namespace they
resolve to ``/coquad/state``, ``/agent_1/cmd`` and so on. ``/clock`` is absolute because
rclpy's time source always listens there.
"""

from collections.abc import Callable
import re

from coquad_model.sensor_kinds import CHANNELS

STATE = "coquad/state"                      # coquad_interfaces/SystemState, NED
ODOMETRY = "coquad/odom"                    # nav_msgs/Odometry, REP-103 ENU/FLU
MARKERS = "coquad/markers"                  # visualization_msgs/MarkerArray, ENU
REFERENCE = "coquad/reference"              # coquad_interfaces/AttitudeReference
POSITION_REFERENCE = "coquad/position_reference"   # coquad_interfaces/PositionReference
REFERENCE_MARKERS = "coquad/reference_markers"     # visualization_msgs/MarkerArray, ENU
SYSTEM_COMMAND = "coquad/system_command"    # coquad_interfaces/SystemCommand
TRACKING_ERROR = "coquad/tracking_error"    # coquad_interfaces/TrackingError
GOAL = "coquad/goal"                        # geometry_msgs/PointStamped, ENU
SET_GOAL = "coquad/set_goal"                # coquad_interfaces/srv/SetGoal (service), NED
START = "coquad/start"                      # std_srvs/srv/Trigger (service): sim starts flying
NODE_EVENT = "coquad/node_event"            # coquad_interfaces/srv/NodeEvent (service), sim
RECORD_PROGRESS = "coquad/record_progress"  # coquad_interfaces/RecordProgress
DIAGNOSTICS = "diagnostics"                 # diagnostic_msgs/DiagnosticArray
CLOCK = "/clock"                            # rosgraph_msgs/Clock
WIND = "coquad/wind"                        # geometry_msgs/Vector3Stamped, ENU (sim)

WORLD_FRAME_NED = "ned"
WORLD_FRAME_ENU = "map"
BODY_FRAME_FLU = "base_link"
BODY_FRAME_FRD = "base_frd"


def _agent(j: int, rest: str = "") -> str:
    """Agent ``j``'s name, ``agent_j``, and ``rest`` after it: the one form of every topic in
    its namespace and of its frames."""
    return f"agent_{j}{rest}"


def agent_topic_pattern(path: str = "") -> str:
    """A regular expression of agent ``j``'s topic ``agent_j/path`` for every j (group 1: j;
    ``path`` empty: the ``agent_j/`` of every agent topic), ``_agent``'s form matched."""
    return r"agent_(\d+)/" + re.escape(path)


def agent_command(j: int) -> str:
    """Command topic of agent ``j`` (1-based): ``agent_j/cmd``, coquad_interfaces/AgentCommand."""
    if j < 1:
        raise ValueError(f"agent index is 1-based, got {j}")
    return _agent(j, "/cmd")


def agent_frame(j: int) -> str:
    """Frame id of agent ``j`` (its own FRD frame)."""
    return _agent(j)


def agent_of_frame(frame_id: str) -> int:
    """``j`` of the frame id ``agent_j`` (``agent_frame`` inverted); ValueError otherwise."""
    head, _, j = frame_id.rpartition("_")
    if head != "agent" or not j.isdigit() or int(j) < 1:
        raise ValueError(f"frame id {frame_id!r}: not an agent's (agent_1, agent_2, ...)")
    return int(j)


def agent_status(j: int) -> str:
    """Status topic of agent ``j`` (1-based): ``agent_j/status``, coquad_interfaces/AgentStatus
    (its driver's report: the sim's, or the PX4 bridge's)."""
    if j < 1:
        raise ValueError(f"agent index is 1-based, got {j}")
    return _agent(j, "/status")


#: the sim's own service (under its node name: ``/sim/inject_fault``), InjectFault.srv
INJECT_FAULT = "~/inject_fault"


# -- sensing (a sensing profile: mocap, outdoor or odometry) ------------------------------------
GROUND_TRUTH = "coquad/ground_truth"        # coquad_interfaces/SystemState, NED (the sim's truth)
SENSOR_STEP = "coquad/sensor_step"          # coquad_interfaces/SensorStep (lockstep manifest)

#: the message type of each topic of this module that carries messages (docs/interfaces.md)
MESSAGE_TYPES = {
    STATE: "coquad_interfaces/msg/SystemState", ODOMETRY: "nav_msgs/msg/Odometry",
    MARKERS: "visualization_msgs/msg/MarkerArray",
    REFERENCE: "coquad_interfaces/msg/AttitudeReference",
    POSITION_REFERENCE: "coquad_interfaces/msg/PositionReference",
    REFERENCE_MARKERS: "visualization_msgs/msg/MarkerArray",
    SYSTEM_COMMAND: "coquad_interfaces/msg/SystemCommand",
    TRACKING_ERROR: "coquad_interfaces/msg/TrackingError", GOAL: "geometry_msgs/msg/PointStamped",
    RECORD_PROGRESS: "coquad_interfaces/msg/RecordProgress",
    DIAGNOSTICS: "diagnostic_msgs/msg/DiagnosticArray", CLOCK: "rosgraph_msgs/msg/Clock",
    WIND: "geometry_msgs/msg/Vector3Stamped", GROUND_TRUTH: "coquad_interfaces/msg/SystemState",
    SENSOR_STEP: "coquad_interfaces/msg/SensorStep",
}
#: the message type of ``agent_command(j)``
AGENT_COMMAND_TYPE = "coquad_interfaces/msg/AgentCommand"
#: the message type of ``agent_status(j)``
AGENT_STATUS_TYPE = "coquad_interfaces/msg/AgentStatus"


def _per_agent(rest: str, carries: str) -> Callable[[int], str]:
    """The name of agent ``j``'s topic or frame ``agent_j<rest>`` as a function of ``j``;
    ``carries``: what it is (its docstring, after the name)."""
    def name(j: int) -> str:
        return _agent(j, rest)

    name.__doc__ = f"``agent_j{rest}``: {carries}."
    return name


def agent_topic(j: int, path: str) -> str:
    """Agent ``j``'s topic ``path`` in its namespace, ``agent_j/<path>`` (a sensor channel's
    path: ``coquad_model.sensor_kinds``)."""
    return _agent(j, "/" + path)


def _sensor(channel: str) -> Callable[[int], str]:
    """The topic of agent j of a sensor channel: its kind's module owns its path, message
    type and frame."""
    ch = CHANNELS[channel]
    frame = "``map``" if ch.world else "``agent_j``"
    return _per_agent("/" + ch.path, f"{ch.type_name}, header frame {frame}")


agent_mocap = _sensor("mocap")
agent_imu = _sensor("imu")
agent_gnss_fix = _sensor("gnss")
agent_gnss_velocity = _sensor("gnss_velocity")
agent_baro = _sensor("baro")
agent_mag = _sensor("mag")
#: agent j's own autopilot estimate (the PX4 bridge publishes it)
agent_odometry = _sensor("odometry")
agent_flu_frame = _per_agent(
    "/base_link", "REP-103 body frame (FLU) of agent j, the child frame of ``agent_j/odometry``")
