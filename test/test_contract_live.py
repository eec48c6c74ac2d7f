"""The running graph and docs/interfaces.md agree, in both directions (rclpy's graph API).

Nodes, topic names, types, publishers and subscribers per topic, QoS reliability and
durability of every endpoint, services and their servers. Observers that are not part of the
contract (the launcher's monitor node, this test's node) are left out of the comparison.
The same flight then refuses a second graph on its domain, undisturbed, and after Ctrl-C
still gives its verdict and report (what a running graph owes its domain and its user).
"""

import json
from pathlib import Path
import signal
import time

import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import DurabilityPolicy, ReliabilityPolicy

from coquad_ros.graph import OBSERVERS as GRAPH_OBSERVERS
from coquad_ros.graph import nodes_for
from coquad_testing.contract import ContractDoc
from coquad_testing.graph_run import launch, start_launcher
from coquad_testing.launch_watch import WatchedLauncher

pytestmark = pytest.mark.graph

OBSERVERS = {"launcher", "contract_probe"}
INFRASTRUCTURE_TOPICS = {"/rosout", "/parameter_events"}
RELIABILITY = {"reliable": ReliabilityPolicy.RELIABLE,
               "best effort": ReliabilityPolicy.BEST_EFFORT}
DURABILITY = {"volatile": DurabilityPolicy.VOLATILE,
              "transient local": DurabilityPolicy.TRANSIENT_LOCAL}
N_AGENTS = 2

DOC = ContractDoc(Path(__file__).resolve().parents[1] / "docs" / "interfaces.md")
# the launcher's default graph (no sensing): the Nodes table without the estimator
IDEAL_NODES = set(DOC.nodes()) & set(nodes_for("ideal"))
GRAPH_NODES = {"/" + n for n in IDEAL_NODES} | {"/launcher"}


def graph_snapshot(node):
    nodes = {n for n, _ in node.get_node_names_and_namespaces()} - OBSERVERS
    topics = {}
    for name, types in node.get_topic_names_and_types():
        if name in INFRASTRUCTURE_TOPICS:
            continue
        pubs = [i for i in node.get_publishers_info_by_topic(name)
                if i.node_name not in OBSERVERS]
        subs = [i for i in node.get_subscriptions_info_by_topic(name)
                if i.node_name not in OBSERVERS]
        topics[name] = {"types": types, "pubs": pubs, "subs": subs}
    return nodes, topics


def wait_for_graph(node, executor, expected_topics, timeout_s=60.0):
    """Spin until every documented endpoint is visible; return the snapshot."""
    deadline = time.monotonic() + timeout_s
    while True:
        nodes, topics = graph_snapshot(node)
        missing = [t for t, d in expected_topics.items()
                   if t not in topics
                   or len(topics[t]["pubs"]) < len(d["publishers"])
                   or len(topics[t]["subs"]) < len(d["subscribers"])]
        missing += sorted(IDEAL_NODES - nodes)
        if not missing:
            return nodes, topics
        if time.monotonic() > deadline:
            raise AssertionError(f"graph incomplete after {timeout_s} s: {missing}")
        executor.spin_once(timeout_sec=0.1)


def test_running_graph_matches_docs_refuses_a_second_and_reports_after_ctrl_c(
        ros_context, ros_domain, tmp_path):
    # --no-report: the verdict and report.md without figures
    launcher = WatchedLauncher(start_launcher(tmp_path / "run", ros_domain, "--duration", "600",
                                              "--no-report"), "graph A")
    node = rclpy.create_node("contract_probe", context=ros_context)
    executor = SingleThreadedExecutor(context=ros_context)
    executor.add_node(node)
    # the graph's own observers (the live view) fly only when asked for: not in this flight
    expected = {t: {**d, **{k: tuple(n for n in d[k] if n not in GRAPH_OBSERVERS)
                            for k in ("publishers", "subscribers")}}
                for t, d in DOC.topics(N_AGENTS).items()}
    try:
        nodes, topics = wait_for_graph(node, executor, expected)

        assert nodes == IDEAL_NODES, "nodes in the graph vs the Nodes table"
        assert set(topics) == set(expected), "topics in the graph vs the Topics table"
        profiles = DOC.qos()
        for name, doc in expected.items():
            live = topics[name]
            assert live["types"] == [doc["type"]], name
            assert tuple(sorted({i.node_name for i in live["pubs"]})) == doc["publishers"], name
            # an optional reader (``name (parameter)``) reads with its parameter on only, and
            # the default parameters turn none on (the allocator's detector is off)
            assert tuple(sorted({i.node_name for i in live["subs"]})) == doc["subscribers"], name
            reliability, durability, _ = profiles[doc["qos"]]
            for info in live["pubs"]:   # offered QoS is the profile; readers may ask less
                assert info.qos_profile.reliability == RELIABILITY[reliability], \
                    f"{name} from {info.node_name}"
                assert info.qos_profile.durability == DURABILITY[durability], \
                    f"{name} from {info.node_name}"

        services = dict(node.get_service_names_and_types())
        for name, (type_, server) in DOC.services().items():
            assert services.get(name) == [type_], name
            served = {n for n, _ in node.get_service_names_and_types_by_node(server, "/")}
            assert name in served, f"{name} not served by {server}"
        # every node's own parameter services live under /<node>/: not part of the contract
        own = {n for n in services if n.split("/")[1] not in nodes | OBSERVERS}
        assert own == set(DOC.services()), "services in the graph vs the table"

        b = launch(tmp_path / "b", ros_domain, "--duration", "5", timeout_s=120.0)
        assert b.code == 1, b.output
        line = b.output.strip().splitlines()[-1]
        assert "already holds coquad nodes" in line and "--domain-id" in line, b.output
        # Discovery is incremental: the refusal names the nodes of A seen when it was made.
        seen = set(line.split("did not start: ")[1].split(" (another graph?)")[0].split(", "))
        assert seen and seen <= GRAPH_NODES, b.output
        assert not (tmp_path / "b" / "logs" / "sim.log").exists()   # nothing was started
        assert launcher.proc.poll() is None, "graph A was disturbed"
    finally:
        node.destroy_node()
        launcher.proc.send_signal(signal.SIGINT)
        code = launcher.wait(120.0, "graph A interrupted")
        launcher.stop()
    assert code == 4, launcher.output   # interrupted, every child stopped
    verdict = json.loads((tmp_path / "run" / "metrics.json").read_text())["verdict"]
    assert verdict["status"] == "interrupted", verdict
    assert (tmp_path / "run" / "report.md").exists()
