"""Lockstep loses nothing and is deterministic however busy the machine: a run of a mission
beside three CPU burners on this 2-core machine records every step of every per-step topic,
and the very bytes the in-process runner records for the same arguments (back-pressure; a
slow node is not a dead one). The runner is one process, no DDS, no scheduling: what it
records is what every run of these arguments must record, so a loaded run equal to it is
equal to any other loaded run (the two loaded runs this test once compared with each other).
Messages are compared field by field, exactly: the CDR alignment padding between fields is
not part of a message (rclpy's serializer leaves it as it finds it in memory).
"""

import subprocess
import sys

from mcap.reader import make_reader
import pytest
from rclpy.serialization import deserialize_message

from coquad_bringup.schema import default_of
from coquad_ros.msgdefs import message_class
from coquad_testing import in_process
from coquad_testing.graph_run import assert_flown, launch

pytestmark = pytest.mark.graph

DURATION_S = 8
MISSION = ("--set", "guidance:setpoint_xy_ned_m=[2.0,1.0]", "--duration", str(DURATION_S),
           "--no-report")
STEPS = DURATION_S * 250 + 1
PER_STEP = ["/coquad/state", "/coquad/reference", "/coquad/position_reference",
            "/coquad/system_command", "/coquad/tracking_error", "/agent_1/cmd", "/agent_2/cmd"]
ODOMETRY_EVERY = default_of("sim", "odometry_decimation")
BURNER = "import itertools\nfor _ in itertools.count(): pass\n"


def recorded(path, topic):
    """The messages of ``topic`` in the record, in their order."""
    with open(path, "rb") as f:
        return [deserialize_message(m.data, message_class(s.name))
                for s, _, m in make_reader(f).iter_messages(topics=[topic])]


def fly_loaded(out, domain):
    burners = [subprocess.Popen([sys.executable, "-c", BURNER]) for _ in range(3)]
    try:
        return launch(out, domain, *MISSION)
    finally:
        for b in burners:
            b.kill()
            b.wait(10)


def test_a_loaded_lockstep_run_records_everything_as_the_runner_does(ros_domain, tmp_path):
    graph = fly_loaded(tmp_path / "graph", ros_domain)
    # nothing lost, no failsafe (8 s may end short of the 0.1 m tolerance: not the point)
    assert_flown(graph.code, graph.out, graph.output)
    runner = in_process.fly(tmp_path / "runner", *MISSION)
    assert_flown(runner.code, runner.out, runner.output)
    for topic in PER_STEP:
        g, r = (recorded(x.out / "run.mcap", topic) for x in (graph, runner))
        # answers to the last state may be in flight when the graph stops
        assert len(g) >= STEPS - 1 and len(r) >= STEPS - 1, (topic, len(g), len(r))
        n = min(len(g), len(r))
        assert g[:n] == r[:n], f"{topic}: the loaded run's messages differ"
    g, r = (recorded(x.out / "run.mcap", "/coquad/odom") for x in (graph, runner))
    assert len(g) == len(r) == (STEPS - 1) // ODOMETRY_EVERY + 1 and g == r
    waits = graph.metrics["sim_diagnostics"]["values"].get("record_waits")
    print(f"\nsteps the sim held for the recorder: {waits}")
