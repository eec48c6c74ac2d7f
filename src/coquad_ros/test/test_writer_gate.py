"""The writer gate on a node's subscriptions (coquad_ros.writer_gate), on a stand-in node: the
graph's answers are set by the test, the settle timer is fired by hand."""

from __future__ import annotations

import logging
from types import SimpleNamespace

import pytest

from coquad_ros import topics, writer_gate
from coquad_ros.writer_gate import WriterGate
from coquad_ros.writers import UNKNOWN_NODE

GID = bytes(range(16))


class Timer:
    def __init__(self, callback):
        self.callback, self.canceled = callback, False

    def fire(self):
        if not self.canceled:
            self.callback()

    def cancel(self):
        self.canceled = True

    def is_canceled(self):
        return self.canceled

    def reset(self):
        self.canceled = False


class Node:
    """What the gate asks of a node: its namespace, the graph, a logger and a timer."""

    def __init__(self):
        self.writers: list = []
        self.nodes: list[tuple[str, str]] = []
        self.timers: list[Timer] = []

    def name_writer(self, name: str) -> None:
        self.writers = [SimpleNamespace(node_name=name, node_namespace="/", endpoint_gid=GID)]
        if name != UNKNOWN_NODE:
            self.nodes = [(name, "/")]

    def get_namespace(self):
        return "/"

    def get_publishers_info_by_topic(self, topic):
        return self.writers

    def get_node_names_and_namespaces(self):
        return self.nodes

    def get_logger(self):
        return logging.getLogger("gate")

    def create_timer(self, period, callback, clock=None):
        self.timers.append(Timer(callback))
        return self.timers[-1]


def info():
    return {"publisher_gid": {"data": GID}}


@pytest.fixture
def gated(monkeypatch):
    """A node, its gate, a gated ``coquad/state`` callback and what it was given."""
    monkeypatch.setattr(writer_gate, "RETRY_UNIDENTIFIED_S", 0.0)
    node, got = Node(), []
    gate = WriterGate(node)
    node.name_writer(UNKNOWN_NODE)
    return node, gate, gate.wrap(topics.STATE, got.append), got


def test_a_writer_named_late_loses_nothing_and_keeps_its_order(gated):
    node, gate, callback, got = gated
    for k in range(3):
        callback(k, info())
    assert got == [] and gate.holding and gate.seen == 3
    node.timers[0].fire()                 # still nameless: kept
    assert got == [] and gate.holding
    node.name_writer("sim")
    node.timers[0].fire()
    assert got == [0, 1, 2] and not gate.holding and node.timers[0].is_canceled()
    callback(3, info())
    assert got == [0, 1, 2, 3] and gate.values() == []


def test_a_message_after_the_naming_comes_after_the_held_ones(gated):
    node, gate, callback, got = gated
    callback(0, info())
    node.name_writer("sim")
    callback(1, info())
    assert got == [0, 1]


def test_a_writer_that_stays_nameless_is_refused_and_counted(gated, monkeypatch):
    node, gate, callback, got = gated
    for k in range(3):
        callback(k, info())
    monkeypatch.setattr(writer_gate, "HOLD_UNIDENTIFIED_S", 0.0)
    node.timers[0].fire()
    assert got == [] and not gate.holding
    assert gate.values() == [("unidentified_writer /coquad/state", 3)]


def test_a_flood_from_a_nameless_writer_is_held_only_up_to_the_bound(gated, monkeypatch):
    node, gate, callback, got = gated
    monkeypatch.setattr(writer_gate, "HOLD_MAX", 2)
    for k in range(5):
        callback(k, info())
    node.name_writer("sim")
    node.timers[0].fire()
    assert got == [3, 4]
    assert gate.values() == [("unidentified_writer /coquad/state", 3)]


def test_a_foreign_writer_named_late_is_refused_with_its_held_messages(gated):
    node, gate, callback, got = gated
    callback(0, info())
    node.nodes = [("sim", "/")]
    node.writers = [SimpleNamespace(node_name="evil", node_namespace="/", endpoint_gid=GID)]
    node.timers[0].fire()
    callback(1, info())
    assert got == []
    assert gate.values() == [("foreign_writer /coquad/state /evil", 2)]
