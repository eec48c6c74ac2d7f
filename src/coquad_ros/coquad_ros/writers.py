"""Who may write each contract topic, and which observed writers are foreign. Pure: no rclpy.

The rule (docs/interfaces.md, "Writers"): a contract topic is written only by the nodes the
contract names as its publishers (``coquad_ros.graph.topic_specs``, the roles table), in the
graph's namespace. Where no node of those roles is in the graph (the role is replaced: a
hardware driver, your own controller, ``--without NODE``), the first writer of any name seen
alone on the topic takes the role. Every other writer is *foreign*: its messages are refused,
counted and named. ``/diagnostics`` (statuses from any node, the PX4 bridges' among them) and
topics with no planned publisher (``coquad/goal``: the operator's) are open to anyone.

A writer is identified by its endpoint gid, as DDS gives it with every message (rclpy's
``MessageInfo['publisher_gid']``) and in the graph (``get_publishers_info_by_topic``): the
per-message check is one dict lookup (``TopicWriters.admitted``), the graph is asked only for
a gid not seen before (``TopicWriters.learn``).
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from functools import cache
import re

from coquad_ros import topics

#: the node name the graph gives an endpoint whose node it does not know yet (rmw)
UNKNOWN_NODE = "_NODE_NAME_UNKNOWN_"
#: open topics: anyone may write them (see the module docstring)
OPEN_TOPICS = (topics.DIAGNOSTICS,)
_AGENT = re.compile(topics.agent_topic_pattern())

OWN, REPLACEMENT, FOREIGN, UNIDENTIFIED = "own", "replacement", "foreign", "unidentified"


@dataclass(frozen=True)
class Endpoint:
    """One writer of a topic as the graph lists it: node name, node namespace, gid bytes."""

    node: str
    namespace: str
    gid: bytes

    @property
    def writer(self) -> str:
        """The writer's fully qualified node name (``/evil``, ``/ns/sim``)."""
        ns = self.namespace.rstrip("/")
        return f"{ns}/{self.node}"


@cache
def _role_table() -> dict[str, tuple[str, ...]]:
    from coquad_model.sensing import SENSING_PROFILES
    from coquad_ros.graph import topic_specs
    table: dict[str, set[str]] = {}
    for profile in SENSING_PROFILES:
        for spec in topic_specs(1, profile):
            if spec.publishers and spec.name not in OPEN_TOPICS:
                table.setdefault(spec.name, set()).update(spec.publishers)
    return {name: tuple(sorted(roles)) for name, roles in table.items()}


def relative(topic: str, namespace: str = "") -> str:
    """``topic`` (fully qualified under ``namespace``, or already relative) as the contract
    names it: ``/ns/coquad/state`` -> ``coquad/state``; ``/clock`` stays absolute."""
    ns = "/" + namespace.strip("/") if namespace.strip("/") else ""
    if topic == topics.CLOCK:
        return topic
    if ns and topic.startswith(ns + "/"):
        topic = topic[len(ns) + 1:]
    return topic.lstrip("/")


def writer_roles(topic: str, namespace: str = "") -> tuple[str, ...] | None:
    """The roles the contract names as writers of ``topic`` in any sensing profile (every
    ``agent_j`` alike), or None when anyone may write it (open, or not a contract topic)."""
    return _role_table().get(_AGENT.sub("agent_1/", relative(topic, namespace), count=1))


def classify(endpoints: Iterable[Endpoint], roles: tuple[str, ...], namespace: str,
             nodes: Iterable[tuple[str, str]], replacement: bytes | None = None
             ) -> dict[bytes, str]:
    """Each writer's standing on a topic written by ``roles`` in the graph's ``namespace``:
    ``OWN`` (a node of those roles there), ``REPLACEMENT`` (no node of those roles is in the
    graph, ``nodes`` being its (name, namespace) pairs, and this is the replacement already
    taken, ``replacement``, or else the only other writer), ``FOREIGN`` (any other) or
    ``UNIDENTIFIED`` (the graph does not name its node yet: ask again later)."""
    ns = "/" + namespace.strip("/") if namespace.strip("/") else "/"
    endpoints = list(endpoints)
    present = any(name in roles and (node_ns or "/") == ns for name, node_ns in nodes)
    out: dict[bytes, str] = {}
    others = []
    for e in endpoints:
        if e.node in ("", UNKNOWN_NODE):
            out[e.gid] = UNIDENTIFIED
        elif e.node in roles and (e.namespace or "/") == ns:
            out[e.gid] = OWN
        else:
            others.append(e)
    for e in others:
        if present:
            out[e.gid] = FOREIGN
        elif replacement is not None:
            out[e.gid] = REPLACEMENT if e.gid == replacement else FOREIGN
        else:
            out[e.gid] = REPLACEMENT if len(others) == 1 else FOREIGN
    return out


class TopicWriters:
    """The writers of one topic as its reader has met them.

    ``admitted``: gid -> True (the plan's writer) or False (foreign): what the per-message
    check looks up; a gid not in it is ``learn``-ed from the graph. ``refused``: foreign
    writer's name -> messages refused; ``unidentified``: messages refused from a writer the
    graph did not name yet; ``second_writer``: messages refused because another writer had
    already given that step (``check_step``)."""

    def __init__(self, topic: str, roles: tuple[str, ...], namespace: str) -> None:
        self.topic, self.roles, self.namespace = topic, roles, namespace
        self.admitted: dict[bytes, bool] = {}
        self.names: dict[bytes, str] = {}
        self.refused: dict[str, int] = {}
        self.unidentified = 0
        self.second_writer = 0
        self._replacement: bytes | None = None
        self._step: int | None = None
        self._step_gid: bytes | None = None

    def learn(self, gid: bytes, endpoints: Iterable[Endpoint],
              nodes: Iterable[tuple[str, str]]) -> bool | None:
        """Decide ``gid`` from the topic's writers in the graph now (``endpoints``) and the
        graph's nodes; cache it. None: the graph does not know that writer yet (not cached:
        the next message asks again)."""
        endpoints = list(endpoints)
        standing = classify(endpoints, self.roles, self.namespace, nodes, self._replacement)
        verdict = standing.get(gid, UNIDENTIFIED)
        if verdict == UNIDENTIFIED:
            return None
        if verdict == REPLACEMENT:
            self._replacement = gid
        self.admitted[gid] = verdict in (OWN, REPLACEMENT)
        self.names[gid] = next(e.writer for e in endpoints if e.gid == gid)
        return self.admitted[gid]

    def refuse(self, gid: bytes) -> int:
        """Count a refused message of ``gid``; the number refused from that writer so far."""
        name = self.names.get(gid)
        if name is None:
            self.unidentified += 1
            return self.unidentified
        n = self.refused[name] = self.refused.get(name, 0) + 1
        return n

    def check_step(self, step: int, gid: bytes) -> bool:
        """A step is taken from one writer only: False (and counted) for a message of the
        step the previous message had, from another writer."""
        if step == self._step and gid != self._step_gid:
            self.second_writer += 1
            return False
        self._step, self._step_gid = step, gid
        return True

    def values(self) -> list[tuple[str, int]]:
        """Status values: ``foreign_writer TOPIC WRITER`` -> messages refused, and the counts
        of the unidentified and second-writer refusals when there were any."""
        out = [(f"foreign_writer {self.topic} {name}", n) for name, n in sorted(
            self.refused.items())]
        if self.unidentified:
            out.append((f"unidentified_writer {self.topic}", self.unidentified))
        if self.second_writer:
            out.append((f"second_writer {self.topic}", self.second_writer))
        return out


def foreign_findings(values: dict) -> list[tuple[str, str, int]]:
    """(topic, writer, refused) from status values (``TopicWriters.values``'s keys)."""
    out = []
    for key, n in values.items():
        parts = key.split(" ")
        if len(parts) == 3 and parts[0] == "foreign_writer":
            out.append((parts[1], parts[2], int(n) if str(n).isdigit() else 0))
    return out
