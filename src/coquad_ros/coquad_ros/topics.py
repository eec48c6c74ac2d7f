"""Topic and service names of the coquad graph (the contract is docs/interfaces.md).

Names are relative so that the whole graph can run under a namespace; with no namespace they
resolve to ``/coquad/state``, ``/agent_1/cmd`` and so on. ``/clock`` is absolute because
rclpy's time source always listens there.
"""

from coquad_model.sensor_kinds import CHANNELS

STATE = "coquad/state"                      # coquad_interfaces/SystemState, NED
ODOMETRY = "coquad/odom"                    # nav_msgs/Odometry, REP-103 ENU/FLU
MARKERS = "coquad/markers"                  # visualization_msgs/MarkerArray, ENU
REFERENCE = "coquad/reference"              # coquad_interfaces/AttitudeReference
POSITION_REFERENCE = "coquad/position_reference"   # coquad_interfaces/PositionReference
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


def agent_command(j: int) -> str:
    """Command topic of agent ``j`` (1-based): ``agent_j/cmd``, coquad_interfaces/AgentCommand."""
    if j < 1:
        raise ValueError(f"agent index is 1-based, got {j}")
    return f"agent_{j}/cmd"


def agent_frame(j: int) -> str:
    """Frame id of agent ``j`` (its own FRD frame)."""
    return f"agent_{j}"


# -- sensing (a sensing profile: mocap, outdoor or odometry) ------------------------------------
GROUND_TRUTH = "coquad/ground_truth"        # coquad_interfaces/SystemState, NED (the sim's truth)
SENSOR_STEP = "coquad/sensor_step"          # coquad_interfaces/SensorStep (lockstep manifest)

#: the message type of each topic of this module that carries messages (docs/interfaces.md)
MESSAGE_TYPES = {
    STATE: "coquad_interfaces/msg/SystemState", ODOMETRY: "nav_msgs/msg/Odometry",
    MARKERS: "visualization_msgs/msg/MarkerArray",
    REFERENCE: "coquad_interfaces/msg/AttitudeReference",
    POSITION_REFERENCE: "coquad_interfaces/msg/PositionReference",
    SYSTEM_COMMAND: "coquad_interfaces/msg/SystemCommand",
    TRACKING_ERROR: "coquad_interfaces/msg/TrackingError", GOAL: "geometry_msgs/msg/PointStamped",
    RECORD_PROGRESS: "coquad_interfaces/msg/RecordProgress",
    DIAGNOSTICS: "diagnostic_msgs/msg/DiagnosticArray", CLOCK: "rosgraph_msgs/msg/Clock",
    WIND: "geometry_msgs/msg/Vector3Stamped", GROUND_TRUTH: "coquad_interfaces/msg/SystemState",
    SENSOR_STEP: "coquad_interfaces/msg/SensorStep",
}
#: the message type of ``agent_command(j)``
AGENT_COMMAND_TYPE = "coquad_interfaces/msg/AgentCommand"


#: the topic of agent j of each sensor channel, ``agent_j/...``: the kinds own the names,
#: message types and frames (``coquad_model.sensor_kinds``); ``agent_odometry`` is also what
#: the PX4 bridge publishes
agent_mocap = CHANNELS["mocap"].topic
agent_imu = CHANNELS["imu"].topic
agent_gnss_fix = CHANNELS["gnss"].topic
agent_gnss_velocity = CHANNELS["gnss_velocity"].topic
agent_baro = CHANNELS["baro"].topic
agent_mag = CHANNELS["mag"].topic
agent_odometry = CHANNELS["odometry"].topic


def agent_flu_frame(j: int) -> str:
    """REP-103 body frame (FLU) of agent ``j``, the child frame of ``agent_j/odometry`` (a
    channel's ``body_child``)."""
    return f"agent_{j}/base_link"
