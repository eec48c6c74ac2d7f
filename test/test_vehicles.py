"""Other vehicles from configuration alone: an off-centre payload CG, three agents; flown
in-process (coquad_campaign's runner, bit-identical to the lockstep graph)."""

import math

from coquad_testing.in_process import fly


def assert_reached(r):
    assert r.code == 0, r.output
    sr = r.metrics["step_response"]
    horizontal = math.hypot(sr["x"]["final_error_m"], sr["y"]["final_error_m"])
    assert horizontal < 0.3, f"horizontal error {horizontal:.3f} m at the end"
    assert abs(sr["altitude"]["final_error_m"]) < 0.1


def test_setpoint_with_payload_cg_offset_along_the_beam(tmp_path):
    """The paper's asymmetric case: payload CG 0.4 m from the beam centre (eq. 4-5, 17)."""
    assert_reached(fly(tmp_path / "asym", "--duration", "25",
                       "--set", "**:vehicle.payload.cg_offset_m=[0.4, 0.0, 0.0]",
                       record=False))


def test_setpoint_with_three_agents(tmp_path):
    r = fly(tmp_path / "three", "--duration", "25", "--agents", "3", record=False)
    assert_reached(r)
    assert r.run_info["agents"] == 3
    assert set(r.metrics["agents"]) == {"1", "2", "3"}
