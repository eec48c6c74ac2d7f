"""Both missions, both controllers, flown in-process (the nodes' cores chained with the step
protocol: coquad_campaign's runner, bit-identical to the lockstep graph, which
test/test_campaign_identity.py proves); the run directory is the launcher's (metrics.json)."""

import math

import pytest

from coquad_testing.in_process import fly


@pytest.mark.parametrize("controller", ["tlqr", "pd"])
def test_setpoint_mission(controller, tmp_path):
    """The IMAV 2017 set-point (50 m in X and Y at 3 m): within 0.3 m / 0.1 m at the end."""
    r = fly(tmp_path / controller, "--scenario", "setpoint", "--controller", controller,
            "--duration", "25", record=False)
    assert r.code == 0, r.output
    m = r.metrics
    sr = m["step_response"]
    assert sr["setpoint_ned_m"] == [50.0, 50.0, -3.0]
    horizontal = math.hypot(sr["x"]["final_error_m"], sr["y"]["final_error_m"])
    assert horizontal < 0.3, f"horizontal error {horizontal:.3f} m at the end"
    assert abs(sr["altitude"]["final_error_m"]) < 0.1
    assert m["recording"]["state_steps_missing"] == 0
    assert m["rejected_commands"] == 0


@pytest.mark.parametrize("controller", ["tlqr", "pd"])
def test_circle_mission(controller, tmp_path):
    """50 m-radius circle at 3 m, its first 25 s (take-off and speed ramp included): RMS radial
    and altitude errors under 2 cm (calm air keeps the circle under 2 cm RMS)."""
    r = fly(tmp_path / controller, "--scenario", "circle", "--controller", controller,
            "--duration", "25", record=False)
    assert r.code == 0, r.output
    c = r.metrics["circle"]
    assert c["joined"], "the vehicle never joined the circle"
    assert c["rms_radial_error_m"] < 0.02
    assert c["rms_altitude_error_m"] < 0.02
    assert c["mean_radius_m"] == pytest.approx(50.0, abs=0.05)
    assert r.metrics["recording"]["state_steps_missing"] == 0
