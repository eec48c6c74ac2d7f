"""A node's gate on its contract subscriptions: a message is taken only from the topic's
planned writer (``coquad_ros.writers``); a foreign writer's are refused, counted, logged
once by name, and reported in the node's status (``values``).

    # in a node's __init__:
    self.writers = gate = WriterGate(self)
    self.create_subscription(SystemState, topics.STATE,
                             gate.wrap(topics.STATE, self.on_state, msg_step), qos)

The wrapped callback asks rclpy for the message info (the publisher's gid). rclpy's
EventsExecutor (Kilted) calls a callback that takes the message info with one argument, the
(message, info) pair, where the other executors pass two; ``Gated`` takes both forms, and
declares a two-argument signature so that rclpy hands it the info at all.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace
import inspect
import time

from coquad_ros.graph import resolve
from coquad_ros.writers import Endpoint, TopicWriters, writer_roles

#: [s] an unidentified writer (the graph does not name its node yet) is looked up again at
#: most this often: a flood from it costs one graph query per period, not one per message
RETRY_UNIDENTIFIED_S = 0.05


def msg_step(msg) -> int:
    """The step of a coquad message with a ``step`` field (``step_of`` for ``wrap``)."""
    return msg.step


_SIGNATURE = inspect.Signature([
    inspect.Parameter("msg", inspect.Parameter.POSITIONAL_ONLY),
    inspect.Parameter("info", inspect.Parameter.POSITIONAL_ONLY)])


class Gated:
    """A subscription callback that admits only the planned writer's messages."""

    __signature__ = _SIGNATURE

    def __init__(self, gate: WriterGate, writers: TopicWriters, callback: Callable,
                 step_of: Callable | None) -> None:
        self.gate, self.writers, self.callback, self.step_of = gate, writers, callback, step_of
        self.admitted = writers.admitted

    def __call__(self, msg, info=None):
        if info is None:
            msg, info = msg             # the EventsExecutor's form: one (message, info) pair
        gid = info["publisher_gid"]["data"]
        ok = self.admitted.get(gid)
        if ok is None:
            ok = self.gate.learn(self.writers, gid)
        if ok and (self.step_of is None or self.writers.check_step(self.step_of(msg), gid)):
            return self.callback(msg)
        self.gate.refusals += 1
        if ok:
            self.gate.second_writer(self.writers)
        else:
            # counted only: a flood is refused at the cost of a dict lookup (its writer was
            # logged once by name, the counts are in the node's status)
            self.writers.refuse(gid)
        return None


class WriterGate:
    """The writer checks of one node's contract subscriptions."""

    def __init__(self, node, namespace: str | None = None) -> None:
        self.node = node
        #: the graph's namespace: the node's own, unless it lives elsewhere (a PX4 bridge in
        #: its vehicle's px4_n reads the graph's agent_j/cmd)
        self.namespace = node.get_namespace() if namespace is None else namespace
        self.topics: dict[str, TopicWriters] = {}
        self._retry: dict[bytes, float] = {}
        #: messages the wrapped callbacks refused, every topic (a reader that drains its
        #: queue counts what it took: refused messages too)
        self.refusals = 0

    def wrap(self, topic: str, callback: Callable, step_of: Callable | None = None):
        """``callback`` (one argument: the message) behind the gate of ``topic``; ``callback``
        itself when anyone may write the topic. ``step_of``: the message's step, for a
        per-step topic (a step is taken from one writer only)."""
        name = resolve(topic, self.namespace)
        roles = writer_roles(name, self.namespace)
        if roles is None:
            return callback
        writers = self.topics.setdefault(name, TopicWriters(name, roles, self.namespace))
        return Gated(self, writers, callback, step_of)

    def learn(self, writers: TopicWriters, gid: bytes) -> bool:
        """A gid not met before on ``writers``' topic: decide it from the graph."""
        now = time.monotonic()
        if self._retry.get(gid, 0.0) > now:
            return False
        node = self.node
        endpoints = [Endpoint(i.node_name, i.node_namespace, bytes(i.endpoint_gid))
                     for i in node.get_publishers_info_by_topic(writers.topic)]
        ok = writers.learn(gid, endpoints, node.get_node_names_and_namespaces())
        if ok is None:
            self._retry[gid] = now + RETRY_UNIDENTIFIED_S
            return False
        self._retry.pop(gid, None)
        if not ok:
            node.get_logger().error(
                f"{writers.topic}: refusing the messages of {writers.names[gid]}, not a "
                f"writer of this topic (the contract's: {', '.join(writers.roles)})")
        return ok

    def second_writer(self, writers: TopicWriters) -> None:
        self.node.get_logger().warning(
            f"{writers.topic}: {writers.second_writer} messages refused: their step came from "
            "another writer already", throttle_duration_sec=2.0)

    def values(self) -> list[tuple[str, int]]:
        """Status values of every gated topic (``TopicWriters.values``)."""
        return [kv for w in self.topics.values() for kv in w.values()]

    def admit(self, topic: str, info) -> bool:
        """For a reader that takes its messages itself (``take_message``): may the message
        with ``info`` be used? (No step check.)"""
        writers = self.topics.get(resolve(topic, self.namespace))
        if writers is None:
            roles = writer_roles(topic, self.namespace)
            if roles is None:
                return True
            name = resolve(topic, self.namespace)
            writers = self.topics[name] = TopicWriters(name, roles, self.namespace)
        gid = info["publisher_gid"]["data"]
        ok = writers.admitted.get(gid)
        if ok is None:
            ok = self.learn(writers, gid)
        if not ok:
            writers.refuse(gid)
        return ok


def with_values(status, gate: WriterGate):
    """A core's ``coquad_model.status.Status`` with ``gate``'s values added."""
    extra = gate.values()
    return replace(status, values=(*status.values, *extra)) if extra else status
