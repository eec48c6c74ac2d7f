"""Lockstep loses nothing and is deterministic however busy the machine: two runs of the same
mission, each beside three CPU burners on this 2-core machine, record every step of every
per-step topic, and the same bytes (back-pressure; a slow node is not a dead one)."""

import subprocess
import sys

from mcap.reader import make_reader
import pytest

from coquad_bringup.schema import default_of
from coquad_testing.graph_run import assert_flown, launch

pytestmark = pytest.mark.graph

DURATION_S = 8
MISSION = ("--set", "guidance:setpoint_xy_ned_m=[2.0,1.0]", "--duration", str(DURATION_S))
STEPS = DURATION_S * 250 + 1
PER_STEP = ["/coquad/state", "/coquad/reference", "/coquad/position_reference",
            "/coquad/system_command", "/coquad/tracking_error", "/agent_1/cmd", "/agent_2/cmd"]
ODOMETRY_EVERY = default_of("sim", "odometry_decimation")
BURNER = "import itertools\nfor _ in itertools.count(): pass\n"


def recorded(path, topic):
    with open(path, "rb") as f:
        return [m.data for _, c, m in make_reader(f).iter_messages(topics=[topic])]


def fly_loaded(out, domain):
    burners = [subprocess.Popen([sys.executable, "-c", BURNER]) for _ in range(3)]
    try:
        return launch(out, domain, *MISSION, "--no-report")
    finally:
        for b in burners:
            b.kill()
            b.wait(10)


def test_two_loaded_lockstep_runs_record_everything_identically(ros_domain, tmp_path):
    runs = [fly_loaded(tmp_path / f"run{i}", ros_domain) for i in (1, 2)]
    for r in runs:
        # nothing lost, no failsafe (8 s may end short of the 0.1 m tolerance: not the point)
        assert_flown(r.code, r.out, r.output)
    for topic in PER_STEP:
        a, b = (recorded(r.out / "run.mcap", topic) for r in runs)
        # answers to the last state may be in flight when the graph stops
        assert len(a) >= STEPS - 1 and len(b) >= STEPS - 1, (topic, len(a), len(b))
        n = min(len(a), len(b))
        assert a[:n] == b[:n], f"{topic}: the two runs' serialized messages differ"
    a, b = (recorded(r.out / "run.mcap", "/coquad/odom") for r in runs)
    assert len(a) == len(b) == (STEPS - 1) // ODOMETRY_EVERY + 1 and a == b
    waits = [r.metrics["sim_diagnostics"]["values"].get("record_waits") for r in runs]
    print(f"\nsteps the sim held for the recorder: {waits}")
