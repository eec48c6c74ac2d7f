"""The live view's channel table: one Foxglove channel per topic of the graph's registry
(``coquad_ros.graph.topic_specs``), its type's ``ros2msg`` schema the recorder writes into
``run.mcap`` (``coquad_ros.msgdefs.message_definition``, one source for both), CDR payloads.
"""

from __future__ import annotations

from dataclasses import dataclass

from coquad_ros import topics
from coquad_ros.graph import resolve, topic_specs
from coquad_ros.msgdefs import message_definition

#: not viewed: ``/clock`` has no reader in the graph (every message carries its stamp), and
#: a reader would cost the sim one more delivery per step, as the recorder's would
NOT_VIEWED = (topics.CLOCK,)
#: the ``Schema.encoding`` and ``Channel.message_encoding`` of every channel (the record's)
SCHEMA_ENCODING, MESSAGE_ENCODING = "ros2msg", "cdr"


@dataclass(frozen=True)
class ViewChannel:
    """One channel: the topic's full name, its ``pkg/msg/Type``, the type's full ``ros2msg``
    definition, and its QoS profile's name in the graph (``coquad_ros.qos``)."""

    topic: str
    type: str
    schema: str
    qos: str


def channel_table(n_agents: int, sensing: str = "ideal",
                  namespace: str = "") -> tuple[ViewChannel, ...]:
    """The channels of the graph of ``n_agents`` agents and ``sensing`` profile under
    ``namespace``: every topic of the registry but ``NOT_VIEWED``, in its order."""
    return tuple(ViewChannel(resolve(t.name, namespace), t.type, message_definition(t.type),
                             t.qos)
                 for t in topic_specs(n_agents, sensing) if t.name not in NOT_VIEWED)
