"""A PX4 bridge flies the allocator's agent_j/cmd only: a foreign writer's commands never reach
its vehicle, and its status names the writer (docs/interfaces.md, "Writers").

In-process: the bridge in its vehicle's namespace px4_1, an ``allocator`` and an ``evil`` node
publishing ``/agent_1/cmd`` on the test's own domain.
"""

from __future__ import annotations

import time

from rclpy.node import Node

from coquad_interfaces.msg import AgentCommand
from coquad_px4.bridge_node import Px4BridgeNode
from coquad_ros import qos, topics

TIMEOUT_S = 30.0


def _spin_until(executor, predicate, what: str) -> None:
    deadline = time.monotonic() + TIMEOUT_S
    while not predicate():
        assert time.monotonic() < deadline, f"timed out waiting for {what}"
        executor.spin_once(timeout_sec=0.05)


def _command(step: int, thrust_n: float) -> AgentCommand:
    m = AgentCommand()
    m.step, m.thrust_n = step, thrust_n
    return m


def test_the_bridge_refuses_a_foreign_writers_commands(ros_context, spin_nodes):
    bridge = Px4BridgeNode(context=ros_context, namespace="px4_1")
    allocator = Node("allocator", context=ros_context)
    evil = Node("evil", context=ros_context)
    topic = "/" + topics.agent_command(1)
    own = allocator.create_publisher(AgentCommand, topic, qos.CONTROL)
    fake = evil.create_publisher(AgentCommand, topic, qos.CONTROL)
    ex = spin_nodes(bridge, allocator, evil)
    _spin_until(ex, lambda: own.get_subscription_count() and fake.get_subscription_count(),
                "the bridge's command subscription to match both writers")
    _spin_until(ex, lambda: "allocator" in bridge.get_node_names(),
                "the bridge to see the allocator in the graph")
    refused = f"foreign_writer {topic} /evil"
    sent = {"fake": 0, "own": 0}

    def published(pub, key: str, thrust_n: float, done) -> bool:
        sent[key] += 1
        pub.publish(_command(sent[key], thrust_n))
        return done()

    # the foreign writer alone: refused, counted by name, nothing reaches the vehicle
    _spin_until(ex, lambda: published(fake, "fake", 60.0, lambda: dict(
        bridge.writers.values()).get(refused, 0) >= 5), "the foreign commands refused")
    assert bridge.counters["commands"] == 0, bridge.counters
    # the allocator's are flown
    _spin_until(ex, lambda: published(own, "own", 6.0,
                                      lambda: bridge.counters["commands"] >= 5),
                "the allocator's commands taken")
    assert bridge.counters["commands"] <= sent["own"] and bridge.counters["invalid"] == 0
    assert set(dict(bridge.writers.values())) == {refused}, bridge.writers.values()
