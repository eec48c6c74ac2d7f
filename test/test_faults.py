"""Faults: a node killed in flight, the launcher killed, bad commands, bad parameters.

What a user relies on when something goes wrong: the plant's failsafe takes over, the
launcher says which node died and leaves no process behind, garbage on a command topic from a
node that is not the allocator is refused and named without corrupting the state (the sim
core's own refusal of malformed commands: src/coquad_sim/test/test_safety.py), and a bad
parameter is refused (at start or at run time) with a message that names it.
"""

from __future__ import annotations

import math
import os
import signal
import subprocess
import sys
import time

import pytest

from coquad_testing.graph_run import launch, start_launcher
from coquad_testing.launch_watch import WatchedLauncher, alive, wait_all_gone

pytestmark = pytest.mark.graph

SHORT_MISSION = ("--set", "guidance:setpoint_xy_ned_m=[2.0,1.0]")
EXIT_NODE_DIED = 3


class GraphProbe:
    """The test's own node on the graph's domain: state, sim diagnostics, bounded spinning."""

    def __init__(self, context):
        from diagnostic_msgs.msg import DiagnosticArray
        import rclpy
        from rclpy.executors import SingleThreadedExecutor

        from coquad_interfaces.msg import SystemState
        from coquad_ros import qos, topics

        self.node = rclpy.create_node("fault_probe", context=context)
        self.executor = SingleThreadedExecutor(context=context)
        self.executor.add_node(self.node)
        self.states = 0
        self.nonfinite_states = 0
        self.altitude_m = 0.0
        self.sim_diag: dict[str, str] = {}
        self.node.create_subscription(SystemState, topics.STATE, self._on_state, qos.CONTROL)
        self.node.create_subscription(DiagnosticArray, topics.DIAGNOSTICS, self._on_diag,
                                      qos.TELEMETRY)

    def _on_state(self, msg) -> None:
        self.states += 1
        values = [*msg.position_ned_m, *msg.velocity_ned_m_s, *msg.euler_rad,
                  *msg.euler_rate_rad_s, *msg.body_rate_frd_rad_s]
        if not all(math.isfinite(v) for v in values):
            self.nonfinite_states += 1
        self.altitude_m = -msg.position_ned_m[2]

    def _on_diag(self, msg) -> None:
        for status in msg.status:
            if status.name == "sim: plant":
                self.sim_diag = {kv.key: kv.value for kv in status.values}

    def spin_until(self, condition, timeout_s: float, what: str, launcher=None) -> None:
        deadline = time.monotonic() + timeout_s
        while not condition():
            if launcher is not None and launcher.proc.poll() is not None:
                raise AssertionError(f"launcher exited ({launcher.proc.returncode}) while "
                                     f"waiting for {what}:\n{launcher.output}")
            if time.monotonic() > deadline:
                raise AssertionError(f"no {what} after {timeout_s:.0f} s" + (
                    f"; launcher said:\n{launcher.output}" if launcher else ""))
            self.executor.spin_once(timeout_sec=0.1)

    def close(self) -> None:
        self.executor.shutdown()
        self.node.destroy_node()


@pytest.fixture
def probe(ros_context):
    p = GraphProbe(ros_context)
    yield p
    p.close()


# --------------------------------------------------------------------------- node death
def test_launcher_killed_takes_its_children(probe, ros_domain, tmp_path):
    """kill -9 the launcher in flight: every node it started dies too (PR_SET_PDEATHSIG).
    On the way, every node runs with the scheduling the launcher gave it (--priority, --cpus
    and their defaults), DDS threads included."""
    launcher = WatchedLauncher(start_launcher(tmp_path / "run", ros_domain, "--duration", "60",
                                              "--no-report", "--priority", "controller=nice:5",
                                              *SHORT_MISSION))
    try:
        pids = launcher.child_pids()
        probe.spin_until(lambda: probe.states > 50, 90.0, "the graph flying (50 states)",
                         launcher)
        assert len(alive(pids.values())) == 5, f"not every node is running: {pids}"
        mine, cpus = os.getpriority(os.PRIO_PROCESS, 0), set(os.sched_getaffinity(0))
        expected = {"sim": (mine, cpus), "allocator": (mine, cpus), "controller": (5, cpus),
                    "guidance": (mine, cpus), "recorder": (10, {max(cpus)})}
        for name, pid in pids.items():
            threads = [int(t) for t in os.listdir(f"/proc/{pid}/task")]
            assert len(threads) > 5, f"{name}: DDS threads not started yet"
            got = {(os.getpriority(os.PRIO_PROCESS, t), frozenset(os.sched_getaffinity(t)))
                   for t in threads}
            nice, want_cpus = expected[name]
            assert got == {(nice, frozenset(want_cpus))}, f"{name}: {got}"
        launcher.proc.kill()
        launcher.wait(20.0, "the killed launcher to be reaped")
        wait_all_gone(pids.values(), 20.0, "nodes of a SIGKILLed launcher")
    finally:
        launcher.stop()


# --------------------------------------------------------------------------- bad commands
def test_bad_commands_of_a_foreign_writer_refused_named_state_finite(probe, ros_domain,
                                                                     tmp_path):
    """NaN and out-of-range commands on /agent_1/cmd from the test's node while flying: it is
    not the allocator, so the sim refuses them before its core sees them, counts them under
    the writer's name, and the state stays finite and flying.

    Real time: every command the sim receives would be applied (in lockstep the barrier would
    count an injected command as a duplicate of the allocator's for the step). The same graph
    also proves a run-time parameter change refused by the controller with a reason naming
    the parameter.
    """
    from rclpy.parameter import Parameter
    from rclpy.parameter_client import AsyncParameterClient

    from coquad_interfaces.msg import AgentCommand
    from coquad_ros import qos, topics

    launcher = WatchedLauncher(start_launcher(
        tmp_path / "run", ros_domain, "--mode", "realtime", "--duration", "300",
        "--no-report", *SHORT_MISSION))
    try:
        launcher.child_pids()
        pub = probe.node.create_publisher(AgentCommand, topics.agent_command(1), qos.CONTROL)
        probe.spin_until(lambda: probe.altitude_m > 1.5, 90.0, "take-off above 1.5 m", launcher)
        probe.spin_until(lambda: pub.get_subscription_count() >= 2, 30.0,
                         "/agent_1/cmd matched by sim and recorder", launcher)
        assert int(probe.sim_diag.get("agent_1.rejected", "0")) == 0, probe.sim_diag
        foreign = "foreign_writer /agent_1/cmd /fault_probe"
        bad = [(math.nan, 0.0, 0.0, 0.0), (11.0, math.inf, 0.0, 0.0), (11.0, 0.0, -math.nan, 0.0),
               (1.0e6, 0.0, 0.0, 0.0), (-50.0, 0.0, 0.0, 0.0), (11.0, 0.0, 50.0, 0.0),
               (11.0, 0.0, 0.0, -20.0)]
        for thrust, mx, my, mz in bad:
            msg = AgentCommand(thrust_n=thrust, moment_x_nm=mx, moment_y_nm=my, moment_z_nm=mz)
            msg.header.frame_id = topics.agent_frame(1)
            pub.publish(msg)
        probe.spin_until(lambda: int(probe.sim_diag.get(foreign, "0")) >= len(bad), 30.0,
                         f"sim diagnostics naming {len(bad)} refused commands of /fault_probe",
                         launcher)
        assert int(probe.sim_diag[foreign]) == len(bad), probe.sim_diag
        # none reached the core: its validation counted nothing
        assert probe.sim_diag["agent_1.rejected"] == "0", probe.sim_diag
        assert probe.sim_diag["agent_2.rejected"] == "0", probe.sim_diag
        states_then = probe.states
        probe.spin_until(lambda: probe.states > states_then + 250, 60.0,
                         "250 more states after the injection", launcher)
        assert probe.nonfinite_states == 0, f"{probe.nonfinite_states} non-finite states"
        assert probe.altitude_m > 1.5, f"vehicle dropped to {probe.altitude_m:.2f} m"

        # run-time parameter changes the controller must refuse, each naming the parameter
        client = AsyncParameterClient(probe.node, "controller")
        assert client.wait_for_services(timeout_sec=30.0), "controller parameter services"
        refusals = {
            "tlqr.attitude_r_diag": Parameter("tlqr.attitude_r_diag",
                                              value=[1.0e-3, 0.0, 1.0e-3]),
            "vehicle.quad.mass_kg": Parameter("vehicle.quad.mass_kg", value=-0.65),
        }
        for name, param in refusals.items():
            fut = client.set_parameters([param])
            probe.spin_until(fut.done, 30.0, f"controller's answer to setting {name}", launcher)
            result = fut.result().results[0]
            assert not result.successful, f"controller accepted {name} = {param.value}"
            assert name in result.reason, f"refusal of {name} does not name it: {result.reason!r}"
        fut = client.get_parameters(["tlqr.attitude_r_diag"])
        probe.spin_until(fut.done, 30.0, "controller's tlqr.attitude_r_diag", launcher)
        kept = list(fut.result().values[0].double_array_value)
        assert kept == pytest.approx([1.0e-3, 1.0e-4, 1.0e-3]), f"R changed to {kept}"
        assert launcher.proc.poll() is None, f"the graph stopped:\n{launcher.output}"
    finally:
        launcher.stop()


# --------------------------------------------------------------------------- bad parameters
@pytest.mark.parametrize(("node", "name", "value"), [
    ("sim", "vehicle.quad.mass_kg", "-0.65"),                    # negative mass
    ("controller", "tlqr.attitude_r_diag", "[1.0e-3,0.0,1.0e-3]"),   # singular R
    ("allocator", "vehicle.quad.rotor_speed_max_rad_s", "200.0"),  # max lift below the weight
])
def test_bad_parameter_refused_at_start(ros_domain, tmp_path, node, name, value):
    """Refused before anything starts, in one line naming the node and the parameter (exit 1),
    with the node's own message; and the node itself refuses it too (its [FATAL] line)."""
    out = tmp_path / "run"
    r = launch(out, ros_domain, "--only", node, "--no-report", "--connect-timeout", "60",
               "--set", f"{node}:{name}={value}", timeout_s=120.0)
    assert r.code == 1, f"exit {r.code}:\n{r.output}"
    (line,) = r.output.strip().splitlines()
    assert line.startswith(f"[coquad_launch] {node}: ") and name.split(".")[-1] in line, line
    assert not (out / "logs" / f"{node}.log").exists()
    cmd = [sys.executable, "-m", f"coquad_{'sim' if node == 'sim' else 'control'}.{node}_node",
           "--ros-args", "-p", f"{name}:={value}"]
    if node != "sim":
        cmd += ["-p", "use_sim_time:=false"]
    n = subprocess.run(cmd, capture_output=True, text=True, timeout=60)
    assert n.returncode == 2 and "[FATAL]" in n.stderr and name.split(".")[-1] in n.stderr, \
        n.stderr


@pytest.mark.parametrize("node, sensing", [("guidance", "ideal"), ("controller", "ideal"),
                                           ("allocator", "ideal"), ("estimator", "mocap")])
def test_a_dead_command_path_node_is_flown_in_failsafe_for_the_death_grace(
        ros_domain, tmp_path, node, sensing):
    """kill -9 of a node whose death is the failsafe (coquad_ros.graph NODES on_death): the
    launcher names it, the sim flies every agent's failsafe at real time for the launcher's
    whole death grace (3 s of the plant's time, even when a send to the dead node held the
    sim: coquad_bringup.flight.Grace), no commands of the broken path applied; exit 3 with the
    failsafe in the verdict, and no node left behind."""
    from coquad_ros.graph import FAILSAFE, on_death
    assert on_death(node) == FAILSAFE
    out = tmp_path / "run"
    w = WatchedLauncher(start_launcher(out, ros_domain, "--duration", "30", *SHORT_MISSION,
                                       "--sensing", sensing, "--death-grace", "3",
                                       "--no-report", quiet=False))
    try:
        pids = w.child_pids()
        w.wait_for_line(r"t = +([2-9]|\d\d+)\.\d s", 150.0, "a progress line after 2 s")
        os.kill(pids[node], signal.SIGKILL)
        code = w.wait(120.0, f"exit after the {node} was killed")
    finally:
        w.stop()
    assert code == EXIT_NODE_DIED, w.output
    assert f"node {node} died" in w.output and f"{node} dead: failsafe" in w.output, w.output
    wait_all_gone(pids.values(), 20.0, "launched nodes after the launcher exited")
    import json
    verdict = json.loads((out / "metrics.json").read_text())["verdict"]
    assert verdict["status"] == "node_died", verdict
    (f,) = [f for f in verdict["findings"] if f["kind"] == "failsafe" and f["source"] == "sim"]
    print(f"\n{node}: {f['text']}")
    # the grace's 3 s flown by the plant (the record's failsafe starts at the step it acted)
    if f["duration_s"] <= 2.5:
        print(w.output[-6000:], "\n--- sim.log\n", (out / "logs" / "sim.log").read_text()[-6000:],
              "\n--- recorder.log\n", (out / "logs" / "recorder.log").read_text()[-3000:])
    assert f["duration_s"] > 2.5, f
