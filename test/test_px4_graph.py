"""Fly the set-point mission through real px4_bridge nodes and a PX4 stand-in, two agents.

The launcher runs guidance, estimator, controller, allocator and recorder (``--without sim
--sensing odometry``: the state is the estimator's fusion of the vehicles' odometry, as with
real PX4s, stepped by the odometry's stamps in lockstep); two
``px4_bridge`` processes (namespaces px4_1, px4_2, MAV_SYS_ID 2, 3, the package's
config/px4_bridge.yaml, ``arm:=true``) turn ``agent_j/cmd`` into PX4 setpoints; the test's
``Px4StandInPlant`` plays both PX4s (heartbeat-gated offboard, arming on command, acks,
status, odometry) and the rigid system, de-normalising the setpoints through PX4's
allocation, and publishes its truth on ``coquad/ground_truth``. Then one bridge's command
stream is cut: its watchdog must stop the heartbeat and command a landing.

Once per PX4 wire format (``px4_release``; the stand-in speaks that line's topics and
definitions, ``coquad_px4.releases``): the whole mission and the cut on the default (newest)
line, v1.17, a short flight (armed in offboard, every step answered, the estimate equal to the
truth, the agents reported ok; too short for the mission's tolerances, so the launcher's
verdict may be only "out of tolerance") on v1.15. v1.16 is not flown: its table (every topic's
name, version and layout) is v1.17's and its layouts serialize alike
(test_px4_releases::test_v1_16_is_v1_17_on_the_wire), and the bridge and the stand-in take
nothing else from the line, so the v1.17 flight is v1.16's. What differs between lines is the
topics' names and layouts, which this flight exercises end to end; the mapping itself is
tested in-process (test_px4_releases). A line with an archived definition (v1.15's
``VehicleStatusV0``, built with the DDS type name of ``VehicleStatus``) flies in a pytest
process of its own: a process keeps the first type it registers under a DDS type name, and
the suite's process registers ``VehicleStatus`` (src/px4_msgs/README.md).
"""

from __future__ import annotations

from functools import partial
import json
import math
import os
from pathlib import Path
import subprocess
import sys
import threading

from nav_msgs.msg import Odometry
import numpy as np
import pytest

from coquad_bringup.exits import EXIT_OUT_OF_TOLERANCE
from coquad_interfaces.msg import SystemState
from coquad_model.agent_health import HEALTH_OK
from coquad_px4.releases import DEFAULT_LINE, MESSAGES, RELEASES
from coquad_ros import qos, topics
from coquad_ros.conversions import state_to_list
from coquad_testing.graph_run import start_launcher
from coquad_testing.launch_watch import WatchedLauncher
from coquad_testing.px4_standin import Px4StandInPlant
from coquad_testing.standins import default_model, spin_in_thread
from coquad_tools.recording import read_run

pytestmark = pytest.mark.graph

GOAL_XY_NED_M = (2.0, 1.0)
ALTITUDE_M = 3.0
#: the wire formats flown: v1.16's is v1.17's (test_px4_releases), the v1.17 flight covers it
FLOWN_LINES = ("v1.15", DEFAULT_LINE)
#: the set-point mission is within 2 cm of its goal from 6 s (the in-process runner: 0.017 m at
#: 6 s, 0.002 m at 7 s), the tolerances below are 0.3 m and 0.1 m
DURATION_S = 7.0
SHORT_S = 2.0               # the other lines' flight: engaged, stepping, estimating
OWN_PROCESS = "COQUAD_TEST_PX4_LINE"    # set in the child process that flies one line
TIMEOUT_S = 150.0


def _share(pkg: str) -> Path:
    from ament_index_python.packages import get_package_share_directory
    return Path(get_package_share_directory(pkg))


def _bridge(n: int, arm_file: Path, log: Path) -> subprocess.Popen:
    """One bridge as a user starts it; ``arm_file`` last (a node's own section of a params
    file has precedence over a bare ``-p``, so ``arm: true`` comes in a file). Its output
    goes to the file ``log``: a pipe no one reads would block the bridge once full."""
    params = [str(_share("coquad_bringup") / "config" / "coquad.yaml"),
              str(_share("coquad_px4") / "config" / "px4_bridge.yaml"), str(arm_file)]
    cmd = [sys.executable, "-m", "coquad_px4.bridge_node", "--ros-args", "-r",
           f"__ns:=/px4_{n}", *[a for p in params for a in ("--params-file", p)]]
    with log.open("w") as out:
        return subprocess.Popen(cmd, stdout=out, stderr=subprocess.STDOUT, env=dict(os.environ))


def _archived(line: str) -> bool:
    """``line`` uses a definition other than px4_msgs' own (``releases.Px4Topic.layout``)."""
    return any(t.layout != MESSAGES[t.base] for t in RELEASES[line].topics.values())


def _in_own_process(line: str, test_id: str) -> None:
    """Fly this test's ``line`` case in a pytest process of its own, and fail with its
    output if it fails."""
    r = subprocess.run([sys.executable, "-m", "pytest", "-q", "-s", "-p", "no:randomly",
                        f"{__file__}::{test_id}"],
                       env=dict(os.environ, **{OWN_PROCESS: line}), capture_output=True,
                       text=True, timeout=TIMEOUT_S + 120.0)
    print(r.stdout[-1500:])
    assert r.returncode == 0, f"PX4 {line} flight (own process):\n{r.stdout[-6000:]}"


def _vehicles_side(plant: Px4StandInPlant, logs: list[Path]) -> str:
    """What the stand-in PX4s and the bridges saw, for a failure's message."""
    lines = [f"stand-in at step {plant.step}, {plant.lockstep_timeouts} lockstep time-outs"]
    for v in plant.vehicles:
        c = v.cmdr
        lines.append(f"px4_{v.n}: heartbeat heard {c.heard}, nav_state {c.nav_state}, "
                     f"arming {c.arming_state}, "
                     f"offboard losses {c.offboard_losses}, land commands {c.land_commands}, "
                     f"late ticks {c.late_ticks}")
    for log in logs:
        lines += [f"--- {log.name}:", *log.read_text(errors="replace").splitlines()[-15:]]
    return "\n".join(lines)


@pytest.mark.parametrize("px4_release", FLOWN_LINES)
def test_two_agents_fly_the_setpoint_mission_through_px4_bridges(px4_release, request,
                                                                 tmp_path):
    if _archived(px4_release) and os.environ.get(OWN_PROCESS) != px4_release:
        _in_own_process(px4_release, request.node.name)
        return
    ros_context, ros_domain = (request.getfixturevalue(f) for f in ("ros_context",
                                                                       "ros_domain"))
    full = px4_release == DEFAULT_LINE
    duration_s = DURATION_S if full else SHORT_S
    model = default_model()
    plant = Px4StandInPlant(model, duration_s, estimator=True, px4_release=px4_release,
                            context=ros_context)
    odom_seen = threading.Event()
    odoms: list[Odometry] = []
    states: dict[str, dict[int, np.ndarray]] = {topics.STATE: {}, topics.GROUND_TRUTH: {}}

    def on_odom(msg: Odometry) -> None:
        odoms.append(msg)
        odom_seen.set()

    def on_state(topic: str, msg: SystemState) -> None:
        states[topic][msg.step] = np.array(state_to_list(msg))

    plant.create_subscription(Odometry, "/" + topics.agent_odometry(1), on_odom,
                              qos.TELEMETRY)
    for topic in states:
        plant.create_subscription(SystemState, "/" + topic, partial(on_state, topic),
                                  qos.CONTROL)
    stop_spin = spin_in_thread(plant)
    arm_file = tmp_path / "arm.yaml"
    arm_file.write_text("/**/px4_bridge:\n  ros__parameters:\n    arm: true\n"
                        f"    use_sim_time: true\n    px4_release: \"{px4_release}\"\n")
    logs = [tmp_path / f"px4_bridge_{n}.log" for n in (1, 2)]
    bridges = [_bridge(n, arm_file, log) for n, log in zip((1, 2), logs)]
    launcher = WatchedLauncher(start_launcher(
        tmp_path / "run", ros_domain, "--without", "sim", "--duration", str(duration_s),
        "--no-report", "--sensing", "odometry", "--set", "estimator:step_source=odometry",
        "--set", f"guidance:setpoint_xy_ned_m=[{GOAL_XY_NED_M[0]},{GOAL_XY_NED_M[1]}]"),
        f"launcher --without sim (PX4 {px4_release} bridges)")
    try:
        assert plant.all_armed.wait(60.0), (
            f"the bridges never got both stand-in PX4s armed in offboard\n{launcher.output}"
            f"\n{_vehicles_side(plant, logs)}")
        code = launcher.wait(TIMEOUT_S, "end of the mission flown through the PX4 bridges")
        assert code in ((0,) if full else (0, EXIT_OUT_OF_TOLERANCE)), (
            f"launcher exit {code}:\n{launcher.output}\n{_vehicles_side(plant, logs)}")
        assert plant.finished.is_set(), f"plant at step {plant.step} of {plant.final_step}"
        x = plant.last_state
        horizontal = math.dist(x[0:2], GOAL_XY_NED_M)
        altitude_err = abs(-x[2] - ALTITUDE_M)
        print(f"PX4 {px4_release}: final NED {np.round(x[0:3], 4).tolist()}: {horizontal:.4f} m "
              f"from the goal, altitude error {altitude_err:.4f} m; steps {plant.final_step}")
        if full:
            assert horizontal < 0.3 and altitude_err < 0.1, np.round(x[0:3], 3)
        # every step answered by both vehicles' setpoints, no lockstep timeout
        assert plant.lockstep_timeouts == 0
        assert plant.steps_with_setpoints == plant.final_step
        # in offboard to the end of the mission (after it, the bridges' watchdog lands them)
        assert plant.offboard_at_finish == [True, True]
        assert all(v.cmdr.offboard_refusals == 0 for v in plant.vehicles)
        # the odometry of vehicle 1 reached agent_1/odometry in ENU, at the agent's place
        assert odom_seen.wait(10.0), "no agent_1/odometry"
        last = odoms[-1]
        assert last.header.frame_id == "map" and last.child_frame_id == "agent_1/base_link"
        if full:
            assert last.pose.pose.position.z == pytest.approx(ALTITUDE_M + 0.06, abs=0.15)
        # the estimate is the stand-in's truth carried from both vehicles' odometry (exact
        # odometry: only PX4's float32 fields and the arithmetic of lever arms, yaws, frames
        # and the average stand between them)
        est, true = states[topics.STATE], states[topics.GROUND_TRUTH]
        assert sorted(est) == list(range(plant.final_step + 1)), "a state step missing"
        worst = max(float(np.abs(est[k] - true[k]).max()) for k in est)
        print(f"estimate vs the stand-in's truth: worst {worst:.2e} over {len(est)} steps")
        assert worst < 1e-5
        m = json.loads((tmp_path / "run" / "metrics.json").read_text())   # the launcher's
        assert m["run"]["recorded_sim_time_s"] == pytest.approx(duration_s, abs=0.01)
        # each bridge, its agent's driver in place of the sim, reported it: lost while
        # disarmed, ok once armed in offboard on fresh commands; recorded, none refused
        flight = read_run(tmp_path / "run")
        assert set(flight.agent_status) == {1, 2} and not flight.refused_writers
        for j, reports in flight.agent_status.items():
            assert any(r.health == HEALTH_OK and r.armed and r.link_ok for r in reports), (
                j, reports)

        if not full:
            return
        # cut the commands: the launcher (its allocator) stops; the plant stands still, so
        # /clock is frozen and only the bridges' wall-clock backstop (cmd_timeout_wall_s,
        # 3 s) can see it. Each bridge must stop its heartbeat and command a landing.
        launcher.stop()
        for v in plant.vehicles:
            assert v.land_commanded.wait(15.0), f"px4_{v.n}: no NAV_LAND after the cut"
            assert v.cmdr.land_commands == 1
    finally:
        launcher.stop()
        for b in bridges:
            b.terminate()
        for b in bridges:
            try:
                b.wait(10.0)
            except subprocess.TimeoutExpired:
                b.kill()
        stop_spin()
        plant.destroy_node()
