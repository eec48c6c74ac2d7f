"""docs/interfaces.md and coquad_ros (graph, topics, qos) state the same contract."""

import pytest
from rclpy.qos import DurabilityPolicy, ReliabilityPolicy

from contract import documented_nodes, documented_qos, documented_services, documented_topics
from coquad_ros import qos
from coquad_ros.graph import NODES, SERVICES, resolve, topic_specs


@pytest.mark.parametrize("n_agents", [2, 3])
def test_topics_match_code(n_agents):
    doc = documented_topics(n_agents)
    code = {resolve(t.name): t for t in topic_specs(n_agents)}
    assert set(doc) == set(code)
    for name, t in code.items():
        d = doc[name]
        assert d["type"] == t.type, name
        assert d["qos"] == t.qos, name
        assert d["publishers"] == tuple(sorted(t.publishers)), name
        assert d["subscribers"] == tuple(sorted(t.subscribers)), name


def test_nodes_and_services_match_code():
    assert {n: p for n, (p, _) in documented_nodes().items()} == \
        {n.name: n.package or "(scripts)" for n in NODES}
    assert documented_services() == {resolve(s.name): (s.type, s.server) for s in SERVICES}


def test_qos_profiles_match_code():
    for name, (reliability, durability, history) in documented_qos().items():
        profile = getattr(qos, name)
        assert profile.reliability == {"reliable": ReliabilityPolicy.RELIABLE,
                                       "best effort": ReliabilityPolicy.BEST_EFFORT}[reliability]
        assert profile.durability == {"volatile": DurabilityPolicy.VOLATILE,
                                      "transient local": DurabilityPolicy.TRANSIENT_LOCAL
                                      }[durability]
        assert history == f"keep last {profile.depth}", name
