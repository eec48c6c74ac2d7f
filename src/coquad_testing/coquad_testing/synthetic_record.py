"""Flight records written the way the recorder writes them, from messages a test makes.

One channel per topic with the full ros2msg schema, CDR bytes from rclpy's serializer,
``log_time`` = the message's sim time: a report or an analysis tool can be tested against
trajectories whose metrics are known in closed form.
"""

from __future__ import annotations

import json
from pathlib import Path

from coquad_ros import topics


class SyntheticRecord:
    """Builds one synthetic record: call the add_* methods per step, then write()."""

    def __init__(self, prefix: str = ""):
        from diagnostic_msgs.msg import DiagnosticArray
        from rosgraph_msgs.msg import Clock

        from coquad_interfaces.msg import (
            AgentCommand,
            AttitudeReference,
            PositionReference,
            SystemCommand,
            SystemState,
            TrackingError,
        )
        self.prefix = prefix
        self.types = {topics.CLOCK: Clock, **{"/" + name: cls for name, cls in (
            (topics.STATE, SystemState), (topics.GROUND_TRUTH, SystemState),
            (topics.REFERENCE, AttitudeReference), (topics.POSITION_REFERENCE, PositionReference),
            (topics.SYSTEM_COMMAND, SystemCommand), (topics.TRACKING_ERROR, TrackingError),
            (topics.agent_command(1), AgentCommand), (topics.agent_command(2), AgentCommand),
            (topics.DIAGNOSTICS, DiagnosticArray))}}
        self.messages: list[tuple[str, int, object]] = []

    def add(self, topic, t_ns, msg):
        self.messages.append((topic, t_ns, msg))

    def write(self, directory: Path, run: dict | None = None,
              chunk_size: int = 1024 * 1024) -> Path:
        from mcap.writer import CompressionType, Writer
        from rclpy.serialization import serialize_message

        from coquad_ros.msgdefs import message_definition
        directory.mkdir(parents=True, exist_ok=True)
        path = directory / "run.mcap"
        with open(path, "wb") as f:
            w = Writer(f, compression=CompressionType.ZSTD, chunk_size=chunk_size)
            w.start(profile="ros2", library="coquad_testing.synthetic_record")
            schemas, channels = {}, {}
            for topic, cls in self.types.items():
                mod = cls.__module__.split(".")[0]
                type_name = f"{mod}/msg/{cls.__name__}"
                if type_name not in schemas:
                    schemas[type_name] = w.register_schema(
                        name=type_name, encoding="ros2msg",
                        data=message_definition(type_name).encode())
                name = topic if topic == topics.CLOCK else self.prefix + topic
                channels[topic] = w.register_channel(topic=name, message_encoding="cdr",
                                                     schema_id=schemas[type_name])
            for seq, (topic, t_ns, msg) in enumerate(self.messages):
                w.add_message(channel_id=channels[topic], log_time=t_ns, publish_time=t_ns,
                              data=serialize_message(msg), sequence=seq)
            w.finish()
        if run is not None:
            (directory / "run.json").write_text(json.dumps(run))
        return directory


def stamp(msg, t_ns, frame="ned"):
    msg.header.stamp.sec = t_ns // 1_000_000_000
    msg.header.stamp.nanosec = t_ns % 1_000_000_000
    msg.header.frame_id = frame
