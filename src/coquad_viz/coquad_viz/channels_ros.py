"""The live view's channel table: one Foxglove channel per topic of the graph's registry
(``coquad_ros.graph.topic_specs``), its type's ``ros2msg`` schema the recorder writes into
``run.mcap`` (``coquad_ros.msgdefs.message_definition``, one source for both), CDR payloads.
"""

from __future__ import annotations

from dataclasses import dataclass
import re

from coquad_ros import topics
from coquad_ros.graph import AGENT_COMMAND_PATTERN, STEP_TOPICS, resolve, topic_specs
from coquad_ros.msgdefs import message_definition

#: not viewed: ``/clock`` has no reader in the graph (every message carries its stamp), and
#: a reader would cost the sim one more delivery per step, as the recorder's would
NOT_VIEWED = (topics.CLOCK,)
#: the ``Schema.encoding`` and ``Channel.message_encoding`` of every channel (the record's)
SCHEMA_ENCODING, MESSAGE_ENCODING = "ros2msg", "cdr"


@dataclass(frozen=True)
class ViewChannel:
    """One channel: the topic's full name, its ``pkg/msg/Type``, the type's full ``ros2msg``
    definition, its QoS profile's name in the graph (``coquad_ros.qos``), where in its
    CDR bytes the message's time is (``stamp_offset``), and whether it carries one message
    per step (``coquad_ros.graph.STEP_TOPICS``, the agents' commands: a gap in its stamps is
    a message lost)."""

    topic: str
    type: str
    schema: str
    qos: str
    stamp_offset: int | None
    per_step: bool


def _first_field(text: str) -> tuple[str, str]:
    """(type, name) of the first field of a ``.msg`` text."""
    for line in text.splitlines():
        tokens = line.split("#", 1)[0].split()
        if len(tokens) >= 2 and "=" not in line.split("#", 1)[0]:
            return tokens[0], tokens[1]
    return "", ""


def stamp_offset(definition: str) -> int | None:
    """The offset in a message's CDR bytes of the header stamp (int32 sec, uint32 nanosec)
    it starts with: 4 (after the encapsulation header) for a message whose first field is a
    ``std_msgs/Header``, 8 (after the sequence length) for an array of such messages (a
    ``MarkerArray``: the first marker's), None otherwise."""
    parts = definition.split("=" * 80)
    kind, _ = _first_field(parts[0])
    if kind in ("Header", "std_msgs/Header"):
        return 4
    if kind.endswith("[]"):
        base = kind[:-2].rsplit("/", 1)[-1]
        for part in parts[1:]:
            head, _, body = part.strip("\n").partition("\n")
            if head.rsplit("/", 1)[-1] == base:
                return 8 if _first_field(body)[0] in ("Header", "std_msgs/Header") else None
    return None


def channel_table(n_agents: int, sensing: str = "ideal",
                  namespace: str = "") -> tuple[ViewChannel, ...]:
    """The channels of the graph of ``n_agents`` agents and ``sensing`` profile under
    ``namespace``: every topic of the registry but ``NOT_VIEWED``, in its order."""
    return tuple(ViewChannel(resolve(t.name, namespace), t.type, message_definition(t.type),
                             t.qos, stamp_offset(message_definition(t.type)),
                             t.name in STEP_TOPICS
                             or re.fullmatch(AGENT_COMMAND_PATTERN, t.name) is not None)
                 for t in topic_specs(n_agents, sensing) if t.name not in NOT_VIEWED)
