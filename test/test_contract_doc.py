"""docs/interfaces.md and coquad_ros (graph, topics, qos) state the same contract."""

from pathlib import Path

import pytest
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from coquad_ros import qos
from coquad_ros.graph import NODES, SERVICES, resolve, topic_specs
from coquad_testing.contract import ContractDoc

DOC = ContractDoc(Path(__file__).resolve().parents[1] / "docs" / "interfaces.md")


@pytest.mark.parametrize("n_agents", [2, 3])
def test_topics_match_code(n_agents):
    doc = DOC.topics(n_agents)
    code = {resolve(t.name): t for t in topic_specs(n_agents)}
    assert set(doc) == set(code)
    for name, t in code.items():
        d = doc[name]
        assert d["type"] == t.type, name
        assert d["qos"] == t.qos, name
        assert d["publishers"] == tuple(sorted(t.publishers)), name
        assert d["subscribers"] == tuple(sorted(t.subscribers)), name
        assert d["optional_subscribers"] == tuple(sorted(t.optional_subscribers)), name


@pytest.mark.parametrize("sensing", ["mocap", "outdoor", "odometry"])
@pytest.mark.parametrize("n_agents", [2, 3])
def test_sensing_topics_match_code(n_agents, sensing):
    doc = DOC.sensing_topics(n_agents, sensing)
    code = {resolve(t.name): t for t in topic_specs(n_agents, sensing)}
    assert set(doc) == set(code)
    for name, t in code.items():
        d = doc[name]
        assert (d["type"], d["qos"]) == (t.type, t.qos), name
        assert d["publishers"] == tuple(sorted(t.publishers)), name
        assert d["subscribers"] == tuple(sorted(t.subscribers)), name
        assert d["optional_subscribers"] == tuple(sorted(t.optional_subscribers)), name


def test_nodes_and_services_match_code():
    assert {n: p for n, (p, _) in DOC.nodes().items()} == \
        {n.name: n.package for n in NODES}
    assert DOC.services() == {resolve(s.name): (s.type, s.server) for s in SERVICES}


def test_qos_profiles_match_code():
    in_code = {n for n, v in vars(qos).items() if isinstance(v, QoSProfile)}
    assert set(DOC.qos()) == in_code, "QoS profiles in docs/interfaces.md vs coquad_ros.qos"
    for name, (reliability, durability, history) in DOC.qos().items():
        profile = getattr(qos, name)
        assert profile.reliability == {"reliable": ReliabilityPolicy.RELIABLE,
                                       "best effort": ReliabilityPolicy.BEST_EFFORT}[reliability]
        assert profile.durability == {"volatile": DurabilityPolicy.VOLATILE,
                                      "transient local": DurabilityPolicy.TRANSIENT_LOCAL
                                      }[durability]
        assert history == ("keep all" if profile.history == HistoryPolicy.KEEP_ALL
                           else f"keep last {profile.depth}"), name


def test_every_sensor_channel_is_in_the_contract_with_its_type():
    """The kinds' registry is the source of the sensor topics: each channel's topic, for the
    profiles that sample its kind, is a row of the contract with the channel's type."""
    from coquad_model.sensing import PROFILE_KINDS
    from coquad_model.sensor_kinds import KINDS
    from coquad_ros.topics import agent_topic
    for profile, kinds in PROFILE_KINDS.items():
        doc = DOC.sensing_topics(2, profile)
        for ch in (ch for k in kinds for ch in KINDS[k].channels):
            for j in (1, 2):
                row = doc[resolve(agent_topic(j, ch.path))]
                assert row["type"] == ch.type_name, (profile, ch.name)
