"""Hardware swap: the graph flies with a node replaced by one written from the contract only.

The replacements (src/coquad_testing/coquad_testing/standins.py) know nothing of coquad_sim
or coquad_control: a plant with its own rigid-body physics instead of ``sim`` (what a
hardware driver and a state source do), and a plain PD instead of ``controller``. The
launcher runs the rest with ``--without NODE``; the vehicle must take off and reach a close
set-point goal.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from coquad_testing.graph_run import assert_flown, start_launcher
from coquad_testing.launch_watch import WatchedLauncher
from coquad_testing.standins import StandInController, StandInPlant, default_model, spin_in_thread

pytestmark = pytest.mark.graph

GOAL_XY_NED_M = (2.0, 1.0)
ALTITUDE_M = 3.0                 # guidance.takeoff_altitude_m (config/coquad.yaml)
SHORT_MISSION = ("--set", f"guidance:setpoint_xy_ned_m=[{GOAL_XY_NED_M[0]},{GOAL_XY_NED_M[1]}]")
LAUNCH_TIMEOUT_S = 150.0         # generous: a busy 2-core machine
#: the set-point mission is within 2 cm of its goal from 6 s (the in-process runner, TLQR:
#: 0.10 m at 5 s, 0.017 m at 6 s, 0.002 m at 7 s): 7 s reach it, the tolerances below are 0.3 m
#: and 0.1 m
DURATION_S = 7.0


def _assert_at_goal(position_ned_m, label: str) -> None:
    horizontal = math.dist(position_ned_m[:2], GOAL_XY_NED_M)
    altitude_err = abs(-position_ned_m[2] - ALTITUDE_M)
    print(f"{label}: {horizontal:.4f} m from the goal, altitude error {altitude_err:.4f} m")
    assert horizontal < 0.3 and altitude_err < 0.1, (
        f"{label}: final position {np.round(position_ned_m, 3)} is {horizontal:.3f} m from the "
        f"goal {GOAL_XY_NED_M} horizontally and {altitude_err:.3f} m off {ALTITUDE_M} m altitude")


def test_standin_plant_replaces_the_sim(ros_context, ros_domain, tmp_path):
    """``--without sim`` + a test-side plant: guidance, controller, allocator close the loop."""
    duration_s = DURATION_S
    plant = StandInPlant(default_model(), duration_s, context=ros_context)
    stop_spin = spin_in_thread(plant)
    launcher = WatchedLauncher(start_launcher(
        tmp_path / "run", ros_domain, "--without", "sim", "--duration", str(duration_s),
        "--no-report", *SHORT_MISSION), "launcher --without sim")
    try:
        code = launcher.wait(LAUNCH_TIMEOUT_S, "end of the mission flown on the stand-in plant")
        assert_flown(code, tmp_path / "run", launcher.output)
        assert plant.started.is_set(), "the launcher never called coquad/start on the stand-in"
        assert plant.finished.is_set(), (
            f"stand-in plant stopped at step {plant.step} of {plant.final_step}")
        assert np.all(np.isfinite(plant.last_state))
        _assert_at_goal(plant.last_state[0:3], "stand-in plant")
        # every step was answered by both agents through the real allocator
        assert plant.commands_received == 2 * plant.final_step
        # the recorder saw the stand-in's states: the run is inspectable like a sim run (the
        # launcher's report of it)
        m = json.loads((tmp_path / "run" / "metrics.json").read_text())
        assert m["run"]["recorded_sim_time_s"] == pytest.approx(duration_s, abs=0.01)
    finally:
        launcher.stop()
        stop_spin()
        plant.destroy_node()


def test_standin_controller_replaces_the_controller(ros_context, ros_domain, tmp_path):
    """``--without controller`` + a test-side PD: sim, guidance, allocator still fly."""
    duration_s = DURATION_S
    ctrl = StandInController(default_model(), context=ros_context)
    stop_spin = spin_in_thread(ctrl)
    out = tmp_path / "run"
    launcher = WatchedLauncher(start_launcher(
        out, ros_domain, "--without", "controller", "--duration", str(duration_s),
        "--no-report", *SHORT_MISSION), "launcher --without controller")
    try:
        code = launcher.wait(LAUNCH_TIMEOUT_S, "end of the mission flown by the stand-in PD")
        assert_flown(code, out, launcher.output)
        steps = round(duration_s * 250.0)
        assert ctrl.answered >= steps, f"stand-in answered {ctrl.answered} of {steps} states"
        assert ctrl.with_reference >= steps - 1
        m = json.loads((out / "metrics.json").read_text())     # the launcher's report
        sr = m["step_response"]
        final = [sr["x"]["setpoint_m"] + sr["x"]["final_error_m"],
                 sr["y"]["setpoint_m"] + sr["y"]["final_error_m"],
                 -(sr["altitude"]["setpoint_m"] + sr["altitude"]["final_error_m"])]
        assert sr["setpoint_ned_m"] == pytest.approx([*GOAL_XY_NED_M, -ALTITUDE_M])
        _assert_at_goal(final, "sim flown by the stand-in controller")
        assert m["rejected_commands"] == 0
        assert m["sim_diagnostics"]["values"]["failsafe_engaged"] in (False, "False")
    finally:
        launcher.stop()
        stop_spin()
        ctrl.destroy_node()
