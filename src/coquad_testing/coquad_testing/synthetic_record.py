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
        from coquad_ros.msgdefs import message_class
        self.prefix = prefix
        names = (topics.STATE, topics.GROUND_TRUTH, topics.REFERENCE, topics.POSITION_REFERENCE,
                 topics.SYSTEM_COMMAND, topics.TRACKING_ERROR)
        command = message_class(topics.AGENT_COMMAND_TYPE)
        self.types = {topics.CLOCK: message_class(topics.MESSAGE_TYPES[topics.CLOCK]),
                      **{"/" + t: message_class(topics.MESSAGE_TYPES[t]) for t in names},
                      "/" + topics.agent_command(1): command,
                      "/" + topics.agent_command(2): command,
                      "/" + topics.DIAGNOSTICS:
                          message_class(topics.MESSAGE_TYPES[topics.DIAGNOSTICS])}
        self.messages: list[tuple[str, int, object]] = []

    def add(self, topic, t_ns, msg):
        self.messages.append((topic, t_ns, msg))

    def write(self, directory: Path, run: dict | None = None,
              chunk_size: int = 1024 * 1024, metadata: dict | None = None) -> Path:
        from rclpy.serialization import serialize_message

        from coquad_tools.record_writer import write_mcap
        directory.mkdir(parents=True, exist_ok=True)
        write_mcap(directory / "run.mcap", "coquad_testing.synthetic_record", self.types,
                   ((topic, t_ns, serialize_message(msg)) for topic, t_ns, msg in self.messages),
                   channel_name=lambda t: t if t == topics.CLOCK else self.prefix + t,
                   chunk_size=chunk_size, metadata=metadata)
        if run is not None:
            (directory / "run.json").write_text(json.dumps(run))
        return directory


def stamp(msg, t_ns, frame="ned"):
    msg.header.stamp.sec = t_ns // 1_000_000_000
    msg.header.stamp.nanosec = t_ns % 1_000_000_000
    msg.header.frame_id = frame
