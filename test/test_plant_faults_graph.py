"""Plant faults in the lockstep graph: a flight with timed faults (a reported rotor stop, a lost
link that ends in the failsafe, with motor lag) records the states, agent commands and agents'
reports the in-process runner records, bit for bit; a fault injected through
``/sim/inject_fault`` in flight acts at the step its answer names and is in the record, and a
bad or past one is refused with the reason."""

from __future__ import annotations

import json

import numpy as np
import pytest

from coquad_campaign.case import fly
from coquad_campaign.profiles import set_args
from coquad_testing.graph_run import launch, start_launcher
from coquad_testing.launch_watch import WatchedLauncher
from coquad_tools.recording import read_run

pytestmark = pytest.mark.graph

FAULTS = ["at 1 s: agent 2 rotor 1 stops, reported", "at 1.2 s: agent 1 link lost"]


def _equal(a, b, what: str) -> None:
    assert np.array_equal(a.step, b.step), f"{what}: steps differ"
    for name in b.fields:
        assert np.array_equal(a[name], b[name], equal_nan=True), f"{what}.{name} differs"


@pytest.mark.parametrize("namespace", ["", "team_a"])
def test_a_faulty_flight_in_the_graph_is_the_runners_bit_for_bit(ros_domain, tmp_path,
                                                                  namespace):
    args = ["--duration", "2", *set_args({"sim:faults": FAULTS, "sim:watchdog_timeout_s": 0.2,
                                          "**:vehicle.quad.motor_time_constant_s": 0.009})]
    runner = read_run(fly(args, tmp_path / "runner")["directory"])
    where = ["--namespace", namespace] if namespace else []
    r = launch(tmp_path / "graph", ros_domain, *args, *where, "--no-report")
    assert (r.out / "run.mcap").exists(), r.output
    # under a namespace the run's report writers get their profile from the run's own file
    assert (r.out / "fastdds.xml").exists() == bool(namespace)
    assert (f"Fast DDS profile: {r.out / 'fastdds.xml'}" in r.output) == bool(namespace)
    graph = read_run(r.out)
    _equal(graph.state, runner.state, "state")
    for j in (1, 2):
        _equal(graph.agents[j], runner.agents[j], f"agent_{j}/cmd")
    assert graph.agent_status == runner.agent_status
    said = {j: [(x.step, x.health, x.link_ok, x.failsafe, x.rotor_failed[0]) for x in rs
                if x.health] for j, rs in graph.agent_status.items()}
    # agent 1: lost at step 300; its failsafe engages in the first period whose start (the
    # watchdog's clock: step * period) is more than 0.2 s after its last command heard (step
    # 299's), said by the report of the next step; agent 2: degraded from step 250
    period = 1.0 / 250.0
    engaged = next(k for k in range(300, 500) if k * period - 299 * period > 0.2)
    assert said[1][:2] == [(300, 2, False, False, False), (engaged + 1, 2, False, True, False)]
    assert said[2][0] == (250, 1, True, False, True)
    sim = graph.diagnostics["sim: plant"]["values"]
    assert sim["plant_faults"] == ("agent 2 rotor 1 stops, reported @ step 250; "
                                   "agent 1 link lost @ step 300")
    # the commands of steps 300..499 went unheard (the final state's answer flies no more);
    # every changed report was acknowledged in time (docs/decisions/0011)
    assert sim["agent_1.unheard"] == 200 == runner.diagnostics["sim: plant"]["values"][
        "agent_1.unheard"]
    assert sim["status_ack_timeouts"] == 0


def test_a_fault_injected_in_flight_acts_at_the_step_it_was_given(ros_context, ros_domain,
                                                                   tmp_path):
    import rclpy
    from rclpy.executors import SingleThreadedExecutor

    from coquad_interfaces.msg import SystemState
    from coquad_interfaces.srv import InjectFault
    from coquad_ros import qos, topics

    node = rclpy.create_node("fault_probe", context=ros_context)
    executor = SingleThreadedExecutor(context=ros_context)
    executor.add_node(node)
    seen = []
    node.create_subscription(SystemState, topics.STATE, lambda m: seen.append(m.step),
                             qos.CONTROL)
    client = node.create_client(InjectFault, "/sim/inject_fault")
    launcher = WatchedLauncher(start_launcher(tmp_path / "run", ros_domain, "--duration", "8",
                                              "--no-report"))

    def call(text: str):
        future = client.call_async(InjectFault.Request(fault=text))
        executor.spin_until_future_complete(future, timeout_sec=30.0)
        assert future.done(), f"no answer to {text!r}"
        return future.result()

    try:
        while len(seen) < 100:
            assert launcher.proc.poll() is None, launcher.output
            executor.spin_once(timeout_sec=0.1)
        assert client.wait_for_service(timeout_sec=10.0)
        ok = call("agent 2 rotor 1 thrust 0.9, reported")
        assert ok.accepted, ok.message
        step = int(ok.message.split("acts from step ")[1].split(" ")[0])
        bad = call("agent 7 off")
        assert not bad.accepted and "agent 7: outside 1..2" in bad.message
        past = call("at 0.01 s: agent 1 off")
        assert not past.accepted and "is past" in past.message
        code = launcher.wait(240.0, "the end of the flight")
    finally:
        node.destroy_node()
        launcher.stop()
    assert code in (0, 6), launcher.output
    flight = read_run(tmp_path / "run")
    sim = flight.diagnostics["sim: plant"]["values"]
    assert sim["plant_faults"] == f"agent 2 rotor 1 thrust 0.9, reported @ step {step}"
    first = next(r for r in flight.agent_status[2] if r.health)
    assert (first.step, first.rotor_failed) == (step, (True, False, False, False))
    assert json.loads((tmp_path / "run" / "metrics.json").read_text())["verdict"]
