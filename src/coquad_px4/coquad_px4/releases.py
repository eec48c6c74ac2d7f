"""The PX4 release lines the bridge speaks, in one table (pure, no rclpy): per line and per PX4
topic the bridge uses, the topic's name, the message (its DDS type) and the definition of the
line's fields. The node (``bridge_node``), the stand-in (``coquad_testing.px4_standin``), the
tests and the README's checklist follow from it; ``px4_release`` (``config.py``) picks the line.

Sources: the message definitions of github.com/PX4/px4_msgs at tags v1.15.0 .. v1.15.4,
v1.16.0 .. v1.16.2 and v1.17.0 (each tag is the ``msg/`` of PX4-Autopilot's release of the same
name), compared field by field (``git diff v1.15.4 v1.16.0 -- msg/VehicleStatus.msg``):

* v1.15 (v1.15.0 .. v1.15.4): no message versioning; the seven definitions have the same fields
  in every v1.15.x (v1.15.1 added one VehicleCommand constant).
* v1.16 (v1.16.0 = v1.16.1 = v1.16.2 for these files): message versioning. A definition carries
  ``uint32 MESSAGE_VERSION = N`` and PX4's uXRCE-DDS client publishes and subscribes it on
  ``<topic>_v<N>``, no suffix for N = 0 (PX4 user guide v1.16, "PX4 ROS 2 Message Translation
  Node", "In ROS Applications"). ``VehicleStatus`` is version 1: fields
  ``avoidance_system_required`` and ``avoidance_system_valid`` removed (PX4-Autopilot's own
  v0 <-> v1 mapping, ``msg/translation_node/translations/translation_vehicle_status_v1.h``,
  copies every other field one to one); ``VehicleCommand``, ``VehicleCommandAck`` and
  ``VehicleOdometry`` are version 0 and ``OffboardControlMode`` and the two setpoints not
  versioned (no ``MESSAGE_VERSION``): no suffix, fields unchanged.
* v1.17 (v1.17.0): the seven definitions reworded (unit tags in the comments; constants
  ``NAVIGATION_STATE_FREE4`` -> ``NAVIGATION_STATE_ALTITUDE_CRUISE``,
  ``VEHICLE_TYPE_UNSPECIFIED``, ``VEHICLE_CMD_EXTERNAL_ATTITUDE_ESTIMATE`` added); no field and
  no version changed: on the wire it is v1.16.

The DDS type of a topic is ``px4_msgs::msg::dds_::<Message>_`` in every release
(PX4-Autopilot ``src/modules/uxrce_dds_client/generate_dds_topics.py``, ``dds_type``), whatever
its version. coquad keeps an older definition under PX4's archived name (``VehicleStatusV0``:
v1.15.4's ``VehicleStatus``, byte for byte) and ``src/px4_msgs`` builds it with the DDS type
name of ``VehicleStatus`` (as PX4 builds its own archive for its translation node,
``msg/px4_msgs_old/CMakeLists.txt``): a ``VehicleStatusV0`` endpoint matches a PX4 v1.15's and
carries its fields.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from coquad_px4.topics import (
    OFFBOARD_CONTROL_MODE,
    THRUST_SETPOINT,
    TORQUE_SETPOINT,
    VEHICLE_COMMAND,
    VEHICLE_COMMAND_ACK,
    VEHICLE_ODOMETRY,
    VEHICLE_STATUS,
)

#: the lines, oldest first, named like PX4's tags (a quoted "1.15" would be a float unquoted in
#: YAML); the default is the newest (see ``config.py``)
LINES = ("v1.15", "v1.16", "v1.17")
DEFAULT_LINE = LINES[-1]

#: the message of each topic (the same in every line)
MESSAGES = {OFFBOARD_CONTROL_MODE: "OffboardControlMode",
            THRUST_SETPOINT: "VehicleThrustSetpoint", TORQUE_SETPOINT: "VehicleTorqueSetpoint",
            VEHICLE_COMMAND: "VehicleCommand", VEHICLE_COMMAND_ACK: "VehicleCommandAck",
            VEHICLE_STATUS: "VehicleStatus", VEHICLE_ODOMETRY: "VehicleOdometry"}

#: the fields the bridge writes (fmu/in) or reads (fmu/out), per message: the same name and type
#: in every line's definition (test_px4_releases checks each against px4_msgs), so the mapping
#: between lines is the identity on them (``messages_ros.py``, ``health.py``, the stand-in)
FIELDS_USED = {
    "OffboardControlMode": ("timestamp", "thrust_and_torque"),
    "VehicleThrustSetpoint": ("timestamp", "timestamp_sample", "xyz"),
    "VehicleTorqueSetpoint": ("timestamp", "timestamp_sample", "xyz"),
    "VehicleCommand": ("timestamp", "command", "param1", "param2", "target_system",
                       "target_component", "source_system", "source_component",
                       "from_external"),
    "VehicleCommandAck": ("command", "result"),
    "VehicleStatus": ("nav_state", "arming_state", "failsafe"),
    "VehicleOdometry": ("timestamp", "timestamp_sample", "pose_frame", "position", "q",
                        "velocity_frame", "velocity", "angular_velocity", "position_variance",
                        "orientation_variance", "velocity_variance"),
}


@dataclass(frozen=True)
class Px4Topic:
    """One PX4 topic as a line speaks it."""

    base: str                # name without version suffix (dds_topics.yaml)
    version: int = 0         # MESSAGE_VERSION of the line's definition (0: none)
    definition: str = ""     # px4_msgs message with the line's fields ('' = the message)

    @property
    def message(self) -> str:
        """The px4_msgs message whose DDS type name PX4 uses for this topic."""
        return MESSAGES[self.base]

    @property
    def name(self) -> str:
        """The topic as PX4's uXRCE-DDS client names it: ``<base>_v<N>`` for N > 0."""
        return f"{self.base}_v{self.version}" if self.version else self.base

    @property
    def layout(self) -> str:
        """The px4_msgs message of this line's fields: the endpoints' type."""
        return self.definition or self.message


@dataclass(frozen=True)
class Release:
    """One PX4 release line: its px4_msgs tags and the topics the bridge uses."""

    line: str
    tags: tuple[str, ...]            # px4_msgs tags whose definitions were compared
    topics: dict[str, Px4Topic] = field(default_factory=dict)   # by base name

    def topic(self, base: str) -> Px4Topic:
        return self.topics[base]

    def name(self, base: str) -> str:
        return self.topics[base].name


def _line(line: str, tags: tuple[str, ...], **special: Px4Topic) -> Release:
    topics = {b: Px4Topic(b) for b in MESSAGES}
    topics.update({t.base: t for t in special.values()})
    return Release(line, tags, topics)


RELEASES = {
    "v1.15": _line("v1.15", ("v1.15.0", "v1.15.1", "v1.15.2", "v1.15.3", "v1.15.4"),
                  status=Px4Topic(VEHICLE_STATUS, 0, "VehicleStatusV0")),
    "v1.16": _line("v1.16", ("v1.16.0", "v1.16.1", "v1.16.2"),
                  status=Px4Topic(VEHICLE_STATUS, 1)),
    "v1.17": _line("v1.17", ("v1.17.0",), status=Px4Topic(VEHICLE_STATUS, 1)),
}


def release(line: str) -> Release:
    """The table's entry for ``line``; ``ValueError`` naming the supported lines otherwise."""
    if line not in RELEASES:
        raise ValueError(f"px4_release: {line!r} is not a supported PX4 release line "
                         f"{LINES} (PX4 newer than {LINES[-1]}: see the README's checklist, "
                         "the translation node)")
    return RELEASES[line]


def line_hint(line: str, publishers: dict[str, int]) -> str:
    """What to tell the user while no VehicleStatus has arrived on ``line``'s topic, from
    ``publishers`` (topic name -> number of writers, for every line's status topic): the lines
    whose status topic PX4 does publish, or '' if none (PX4 not seen at all)."""
    ours = RELEASES[line].name(VEHICLE_STATUS)
    if publishers.get(ours, 0):
        return ""
    others = [r.line for r in RELEASES.values()
              if r.name(VEHICLE_STATUS) != ours and publishers.get(r.name(VEHICLE_STATUS), 0)]
    if not others:
        return ""
    theirs = RELEASES[others[0]].name(VEHICLE_STATUS)
    return (f"no VehicleStatus on {ours} (px4_release {line}) but PX4 publishes {theirs}: "
            f"set px4_release to one of {others}")


def status_topics() -> tuple[str, ...]:
    """Every line's VehicleStatus topic name (for ``line_hint``), each once."""
    return tuple(dict.fromkeys(r.name(VEHICLE_STATUS) for r in RELEASES.values()))

