"""Foreign writers on the graph's domain: refused, named, never the flight.

One lockstep flight, three intruders on its domain from the test's own process, each a node
that is not the contract's writer of the topic it writes (docs/interfaces.md, "Writers"):

- ``evil`` floods ``coquad/state`` with fake states (30 m up) at about 1 kHz;
- ``shadow`` copies every real state, same step and stamp, 2 m higher;
- ``probe`` answers every real state with its own ``agent_1/cmd`` of that step (a thrust no
  allocator gives).

Each test below checks one of them in the record, the sim's status and the verdict: the
record holds the sim's states only, one per step, and the allocator's commands only; no fake
command reached the plant; the verdict is ``foreign_writer`` (exit 10) and names each topic
and writer; the console named them.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from coquad_testing.graph_run import start_launcher
from coquad_testing.launch_watch import WatchedLauncher
from coquad_tools.recording import read_run

pytestmark = pytest.mark.graph

EXIT_FOREIGN_WRITER = 10
FAKE_ALTITUDE_M = 30.0
FAKE_THRUST_N = 0.123           # no allocator gives it: the allocator's are near hover
FLOOD_STEP0 = 10**6             # the flood's steps: far from the flight's


class Intruders:
    """The three intruder nodes and the test's view of the real states."""

    def __init__(self, context):
        import rclpy
        from rclpy.executors import SingleThreadedExecutor
        from rclpy.subscription_content_filter_options import ContentFilterOptions

        from coquad_interfaces.msg import AgentCommand, SystemState
        from coquad_ros import qos, topics

        self.SystemState, self.AgentCommand = SystemState, AgentCommand
        self.nodes = {name: rclpy.create_node(name, context=context)
                      for name in ("evil", "shadow", "probe")}
        self.executor = SingleThreadedExecutor(context=context)
        for node in self.nodes.values():
            self.executor.add_node(node)
        self.flood_pub = self.nodes["evil"].create_publisher(SystemState, topics.STATE,
                                                             qos.CONTROL)
        self.copy_pub = self.nodes["shadow"].create_publisher(SystemState, topics.STATE,
                                                              qos.CONTROL)
        self.cmd_pub = self.nodes["probe"].create_publisher(
            AgentCommand, topics.agent_command(1), qos.CONTROL)
        # the flood is dropped by DDS at this reader (a content filter), else it would crowd
        # the real states out of its history
        self.nodes["shadow"].create_subscription(
            SystemState, topics.STATE, self._on_state, qos.CONTROL,
            content_filter_options=ContentFilterOptions("step < %0", [str(FLOOD_STEP0)]))
        self.nodes["evil"].create_timer(0.01, self._flood)
        self.seen: set[int] = set()
        self.flooded = self.copied = self.commanded = 0

    def _on_state(self, msg) -> None:
        k = msg.step
        if k >= FLOOD_STEP0 or k in self.seen:
            return                      # the flood's, or this step's copy (the real came first)
        self.seen.add(k)
        if k < 10:
            return                      # the graph's first steps: let it get going
        msg.position_ned_m[2] -= 2.0
        self.copy_pub.publish(msg)
        self.copied += 1
        cmd = self.AgentCommand(step=k, thrust_n=FAKE_THRUST_N)
        cmd.header.stamp = msg.header.stamp
        cmd.header.frame_id = "agent_1"
        self.cmd_pub.publish(cmd)
        self.commanded += 1

    def _flood(self) -> None:
        if len(self.seen) < 10:
            return
        for _ in range(10):             # 10 per 10 ms: 1 kHz
            s = self.SystemState(step=FLOOD_STEP0 + self.flooded)
            s.header.frame_id = "ned"
            s.position_ned_m = [0.0, 0.0, -FAKE_ALTITUDE_M]
            self.flood_pub.publish(s)
            self.flooded += 1

    def close(self) -> None:
        self.executor.shutdown()
        for node in self.nodes.values():
            node.destroy_node()


@pytest.fixture(scope="module")
def flight(ros_domain_module, tmp_path_factory):
    """The flight with the three intruders: (exit code, launcher output, run directory,
    what the intruders sent)."""
    import time

    import rclpy
    from rclpy.context import Context

    out = tmp_path_factory.mktemp("foreign") / "run"
    ctx = Context()
    rclpy.init(context=ctx, domain_id=ros_domain_module)
    intruders = Intruders(ctx)
    w = WatchedLauncher(start_launcher(out, ros_domain_module, "--duration", "8",
                                       "--no-report",
                                       "--set", "guidance:setpoint_xy_ned_m=[2.0,1.0]"))
    try:
        deadline = time.monotonic() + 240.0
        while w.proc.poll() is None:
            assert time.monotonic() < deadline, f"the flight did not end:\n{w.output}"
            intruders.executor.spin_once(timeout_sec=0.005)
        code = w.wait(10.0, "the launcher's exit")
        sent = {"flooded": intruders.flooded, "copied": intruders.copied,
                "commanded": intruders.commanded}
    finally:
        w.stop()
        intruders.close()
        ctx.try_shutdown()
    assert sent["copied"] > 100 and sent["flooded"] > 1000, sent
    return code, w.output, out, sent


def _verdict(out):
    return json.loads((out / "metrics.json").read_text())["verdict"]


def _named(verdict, topic: str, writer: str) -> dict:
    found = [f for f in verdict["findings"] if f["kind"] == "foreign_writer"
             and f["topic"] == topic and f["writer"] == writer]
    assert len(found) == 1, verdict["findings"]
    return found[0]


def _record_holds_one_state_per_step(out) -> None:
    f = read_run(out)
    steps = f.state_steps_raw
    assert np.array_equal(steps, np.arange(steps.size)), (
        f"{steps.size} states recorded for steps 0..{steps.max()}")
    assert f.counts["/coquad/state"] == steps.size


def test_a_flood_of_fake_states_is_refused_and_named(flight):
    code, output, out, sent = flight
    assert code == EXIT_FOREIGN_WRITER, output
    _record_holds_one_state_per_step(out)
    f = read_run(out)
    assert np.all(-f.state["position_ned_m"][:, 2] < 5.0), "a fake state is in the record"
    found = _named(_verdict(out), "/coquad/state", "/evil")
    assert {"recorder", "guidance: mission", "controller"} <= set(found["readers"]), found
    assert "foreign writer /evil on /coquad/state" in output, output
    # nobody took it for the flight's progress: the metrics have every step, none missing
    assert json.loads((out / "metrics.json").read_text())["recording"]["state_steps"][
        "missing"] == 0


def test_a_same_step_copy_of_the_state_is_refused_and_named(flight):
    code, output, out, sent = flight
    assert code == EXIT_FOREIGN_WRITER, output
    _record_holds_one_state_per_step(out)
    f = read_run(out)
    z = f.state["position_ned_m"][:, 2]
    # the copies were 2 m higher: the record's altitude moves less than 2 cm a step
    assert np.max(np.abs(np.diff(z))) < 0.02, "a copy is in the record"
    found = _named(_verdict(out), "/coquad/state", "/shadow")
    assert found["refused"] >= sent["copied"] * 0.9, (found, sent)
    assert "within its tolerances" not in _verdict(out)["summary"]


def test_a_fake_agent_command_never_reaches_the_plant(flight):
    code, output, out, sent = flight
    assert code == EXIT_FOREIGN_WRITER, output
    f = read_run(out)
    cmd = f.agents[1]
    assert f.counts["/agent_1/cmd"] == len(cmd), "two commands of one step in the record"
    assert not np.any(cmd["thrust_n"] == FAKE_THRUST_N), "a fake command is in the record"
    sim = f.diagnostics["sim: plant"]["values"]
    # the fake came first often enough: no duplicate means none reached the sim's barrier
    assert sim["agent_1.duplicate"] == 0 and sim["agent_1.rejected"] == 0, sim
    assert sim["foreign_writer /agent_1/cmd /probe"] > 0, sim
    found = _named(_verdict(out), "/agent_1/cmd", "/probe")
    assert {"sim: plant", "recorder"} <= set(found["readers"]), found
    assert "foreign writer /probe on /agent_1/cmd" in output, output
