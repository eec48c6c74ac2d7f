"""coquad_inspect against a small publisher started in the test (own ROS_DOMAIN_ID).

The tool runs as a subprocess with the test's environment; the test spins its own executor
(the publisher's timer) until the subprocess exits, with a timeout, so nothing sleeps.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time

import pytest

from coquad_tools import graph_view
from coquad_tools import inspect as inspect_tool

TOOL = ["-m", "coquad_tools.inspect"]
RATE_HZ = 50.0


@pytest.fixture
def talker(ros_context):
    """A node /inspect_talker publishing SystemState on /coquad/state and on
    /team_a/coquad/state at RATE_HZ (wall clock), spun by the returned executor."""
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node

    from coquad_interfaces.msg import SystemState
    from coquad_ros import qos

    node = Node("inspect_talker", context=ros_context)
    ns_node = Node("ns_talker", namespace="/team_a", context=ros_context)
    pubs = [node.create_publisher(SystemState, "coquad/state", qos.CONTROL),
            ns_node.create_publisher(SystemState, "coquad/state", qos.CONTROL)]
    count = [0]

    def tick():
        m = SystemState(step=count[0])
        m.header.frame_id = "ned"
        m.position_ned_m = [1.5, -2.25, -3.0]
        for p in pubs:
            p.publish(m)
        count[0] += 1

    node.create_timer(1.0 / RATE_HZ, tick)
    ex = SingleThreadedExecutor(context=ros_context)
    ex.add_node(node)
    ex.add_node(ns_node)
    try:
        yield ex, count
    finally:
        ex.shutdown()
        node.destroy_node()
        ns_node.destroy_node()


def run_tools(executor, commands: list[list[str]], timeout_s: float = 60.0):
    """Start every command as a subprocess, spin ``executor`` until all exit; outputs."""
    env = dict(os.environ)
    procs = [subprocess.Popen([sys.executable, *TOOL, *c], env=env, text=True,
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE) for c in commands]
    deadline = time.monotonic() + timeout_s
    try:
        while any(p.poll() is None for p in procs):
            assert time.monotonic() < deadline, \
                f"coquad_inspect did not exit within {timeout_s} s: {commands}"
            executor.spin_once(timeout_sec=0.02)
    finally:
        for p in procs:
            if p.poll() is None:
                p.kill()
    return [(p.returncode, *p.communicate()) for p in procs]


def test_topics_nodes_echo_hz_against_a_publisher(talker, ros_domain):
    ex, count = talker
    assert os.environ["ROS_DOMAIN_ID"] == str(ros_domain)
    # generous discovery timeouts, and the seven tools in two batches: seven Python processes
    # starting at once on 2 busy cores starved the talker and delayed one tool's discovery
    # past its timeout
    batches = (
        (["topics", "-t", "--expect", "/coquad/state"],
         ["topics", "-v", "--expect", "/coquad/state"],
         ["nodes", "--expect", "/inspect_talker"],
         ["services", "-t", "--expect", "/inspect_talker/get_parameters"]),
        (["echo", "/coquad/state", "--once"],
         ["--namespace", "team_a", "echo", "coquad/state", "-n", "2", "--field",
          "position_ned_m"],
         ["hz", "/coquad/state", "--duration", "3", "--json"]),
    )
    results = [r for batch in batches
               for r in run_tools(ex, [["--timeout", "30", *c] for c in batch],
                                  timeout_s=120.0)]
    for (rc, _out, err) in results:
        assert rc == 0, err
    topics, verbose, nodes, services, echo, ns_echo, hz = (r[1] for r in results)
    assert "/coquad/state [coquad_interfaces/msg/SystemState]  1 publisher, 0 subscribers" \
        in topics
    assert "publisher: /inspect_talker  [coquad_interfaces/msg/SystemState]  " \
        "reliability reliable, durability transient_local" in verbose
    assert "/inspect_talker" in nodes.split() and "/team_a/ns_talker" in nodes.split()
    assert not any("coquad_inspect" in n for n in nodes.split())   # its own node is hidden
    assert "frame_id: ned" in echo and "position_ned_m:\n- 1.5\n- -2.25\n- -3.0" in echo
    assert echo.count("---") == 1
    assert ns_echo.count("- -2.25") == 2 and ns_echo.count("---") == 2
    stats = json.loads(hz.strip().splitlines()[-1])
    assert stats["topic"] == "/coquad/state"
    assert stats["rate_hz"] == pytest.approx(RATE_HZ, rel=0.3), stats   # noisy machine
    assert stats["messages"] >= 60 and stats["min_s"] <= stats["mean_s"] <= stats["max_s"]
    assert "/inspect_talker/get_parameters [rcl_interfaces/srv/GetParameters]" in services
    assert count[0] > 0


def test_missing_topic_times_out_with_exit_1(talker):
    ex, _ = talker
    t0 = time.monotonic()
    [(rc, out, err)] = run_tools(ex, [["echo", "/no/such/topic", "--once", "--timeout", "1"]])
    assert rc == 1 and "no publisher of /no/such/topic within 1.0 s" in err
    assert time.monotonic() - t0 < 30


def test_message_printing_and_type_import():
    tool = inspect_tool
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue

    from coquad_interfaces.msg import SystemState
    from coquad_ros.msgdefs import message_class
    assert message_class("coquad_interfaces/msg/SystemState") is SystemState
    assert message_class("coquad_interfaces/SystemState") is SystemState
    with pytest.raises(ValueError, match="no type"):
        message_class("coquad_interfaces/msg/NoSuchType")
    with pytest.raises(ValueError, match="not a message type"):
        message_class("SystemState")
    m = SystemState(step=7)
    m.header.stamp.sec = 3
    lines = tool.to_yaml(m)
    assert lines[:5] == ["header:", "  stamp:", "    sec: 3", "    nanosec: 0",
                         "  frame_id: ''"]
    assert "step: 7" in lines and "position_ned_m:" in lines and "- 0.0" in lines
    d = DiagnosticArray(status=[DiagnosticStatus(name="sim", values=[KeyValue(key="a",
                                                                               value="1")])])
    text = "\n".join(tool.to_yaml(d))
    assert "status:\n- level: 0\n  name: sim\n" in text
    assert "  values:\n  - key: a\n    value: 1" in text
    assert tool.format_value(tool.get_field(m, "header.stamp.sec")) == "3"


def test_subscription_qos_matches_and_hz_takes_no_history():
    """hz subscribes volatile even to a transient-local writer: the history it would get on
    joining (up to the reader's depth of 10) arrives in one burst and is not the topic's rate
    (it opened a CI run's window, which read 75 Hz for 50 on a busy machine)."""
    from rclpy.qos import DurabilityPolicy, ReliabilityPolicy

    from coquad_ros import qos
    tool = graph_view

    class Pub:
        def __init__(self, profile):
            self.qos_profile = profile
    latched, plain = [Pub(qos.CONTROL)], [Pub(qos.CONTROL), Pub(qos.TELEMETRY)]
    q = tool.subscription_qos(latched)
    assert (q.reliability, q.durability) == (ReliabilityPolicy.RELIABLE,
                                             DurabilityPolicy.TRANSIENT_LOCAL)
    assert tool.subscription_qos(latched, history=False).durability == DurabilityPolicy.VOLATILE
    assert tool.subscription_qos(plain).durability == DurabilityPolicy.VOLATILE
    assert tool.subscription_qos([Pub(qos.LATEST)]).reliability == ReliabilityPolicy.BEST_EFFORT


def test_interval_stats():
    tool = inspect_tool
    s = tool.interval_stats([0.0, 0.1, 0.2, 0.4])
    assert s["window"] == 3
    assert s["rate_hz"] == pytest.approx(3 / 0.4)
    assert s["min_s"] == pytest.approx(0.1) and s["max_s"] == pytest.approx(0.2)
    assert tool.interval_stats([1.0]) is None
