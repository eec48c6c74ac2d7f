"""A node's gate on its contract subscriptions: a message is taken only from the topic's
planned writer (``coquad_ros.writers``); a foreign writer's are refused, counted, logged
once by name, and reported in the node's status (``values``).

    # in a node's __init__:
    self.writers = gate = WriterGate(self)
    self.create_subscription(SystemState, topics.STATE,
                             gate.wrap(topics.STATE, self.on_state, msg_step), qos)

A writer the graph does not name yet (its endpoint is discovered before its node's name: a
race of every start and respawn) is neither admitted nor refused: its messages are held, in
order, and looked up again every ``RETRY_UNIDENTIFIED_S`` on a steady-clock timer; once named,
they are delivered (or refused) as if they had just arrived. A writer still nameless after
``HOLD_UNIDENTIFIED_S``, or past ``HOLD_MAX`` held messages, is refused and counted as
unidentified: a start-up race loses nothing, an anonymous writer is never taken.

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
#: [s] the messages of a writer the graph has not named after this long are refused
HOLD_UNIDENTIFIED_S = 5.0
#: messages held per unnamed writer and topic; older ones are refused beyond this
HOLD_MAX = 1000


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
        self.gate.seen += 1
        ok = self.admitted.get(gid)
        if ok is None or self.gate.holding:
            ok = self.gate.decide(self, gid, msg)
            if ok is None:
                return None
        return self.take(msg, gid, ok)

    def take(self, msg, gid: bytes, ok: bool):
        """Deliver or refuse ``msg`` of a writer already decided (``ok``)."""
        if ok and (self.step_of is None or self.writers.check_step(self.step_of(msg), gid)):
            return self.callback(msg)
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
        #: messages the wrapped callbacks were called with: delivered, refused or held (a
        #: reader that drains its queue counts what it took)
        self.seen = 0
        #: (callback, gid) -> (monotonic time first held, the held messages in order)
        self._held: dict[tuple[int, bytes], tuple[Gated, float, list]] = {}
        self._timer = None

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

    def learn(self, writers: TopicWriters, gid: bytes) -> bool | None:
        """A gid not met before on ``writers``' topic: decide it from the graph. None: the
        graph does not name its node yet (asked at most every ``RETRY_UNIDENTIFIED_S``)."""
        now = time.monotonic()
        if self._retry.get(gid, 0.0) > now:
            return None
        node = self.node
        endpoints = [Endpoint(i.node_name, i.node_namespace, bytes(i.endpoint_gid))
                     for i in node.get_publishers_info_by_topic(writers.topic)]
        ok = writers.learn(gid, endpoints, node.get_node_names_and_namespaces())
        if ok is None:
            self._retry[gid] = now + RETRY_UNIDENTIFIED_S
            return None
        self._retry.pop(gid, None)
        if not ok:
            node.get_logger().error(
                f"{writers.topic}: refusing the messages of {writers.names[gid]}, not a "
                f"writer of this topic (the contract's: {', '.join(writers.roles)})")
        return ok

    @property
    def holding(self) -> bool:
        """Are messages of a writer not named yet held?"""
        return bool(self._held)

    def decide(self, gated: Gated, gid: bytes, msg) -> bool | None:
        """``gid``'s standing on ``gated``'s topic, its held messages delivered first; None
        (and ``msg`` held) while the graph does not name it."""
        ok = gated.admitted.get(gid)
        if ok is None:
            ok = self.learn(gated.writers, gid)
        if ok is None:
            self.hold(gated, gid, msg)
        else:
            self.release(gated, gid, ok)
        return ok

    def hold(self, gated: Gated, gid: bytes, msg) -> None:
        """Keep ``msg`` of a writer not named yet, until ``settle`` decides it."""
        key = (id(gated), gid)
        entry = self._held.get(key)
        if entry is None:
            entry = self._held[key] = (gated, time.monotonic(), [])
        held = entry[2]
        held.append(msg)
        if len(held) > HOLD_MAX:
            del held[0]
            gated.writers.refuse(gid)
        if self._timer is None:
            from rclpy.clock import Clock, ClockType
            self._timer = self.node.create_timer(
                RETRY_UNIDENTIFIED_S, self.settle, clock=Clock(clock_type=ClockType.STEADY_TIME))
        elif self._timer.is_canceled():
            self._timer.reset()

    def release(self, gated: Gated, gid: bytes, ok: bool) -> None:
        """Deliver (or refuse) in order what was held of ``gid``, now decided ``ok``."""
        entry = self._held.pop((id(gated), gid), None)
        for msg in entry[2] if entry else ():
            gated.take(msg, gid, ok)

    def settle(self) -> None:
        """Look up every held writer again: deliver or refuse the messages of those now named;
        refuse those held longer than ``HOLD_UNIDENTIFIED_S`` (counted unidentified)."""
        now = time.monotonic()
        for key, (gated, since, held) in list(self._held.items()):
            gid = key[1]
            ok = gated.admitted.get(gid)
            if ok is None:
                ok = self.learn(gated.writers, gid)
            if ok is not None:
                self.release(gated, gid, ok)
            elif now - since > HOLD_UNIDENTIFIED_S:
                del self._held[key]
                for _ in held:
                    gated.writers.refuse(gid)
        if not self._held and self._timer is not None:
            self._timer.cancel()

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
