"""Parameter schema: config file and code agree, README documents every parameter."""

from pathlib import Path

import pytest

from coquad_guidance.checks import GuidanceConfigError
from coquad_guidance.guidance import GuidanceConfig
from coquad_guidance.params import GUIDANCE_PARAMETERS, NAMES, config_from_parameters
from coquad_model.params import load_node_parameters

ROOT = Path(__file__).resolve().parents[3]
PKG = Path(__file__).resolve().parents[1]


def test_config_file_section_has_the_code_defaults():
    config = ROOT / "src" / "coquad_bringup" / "config" / "coquad.yaml"
    values = load_node_parameters(config, "guidance")
    ours = {k: v for k, v in values.items() if k in NAMES}
    assert set(ours) == NAMES
    assert config_from_parameters(ours) == GuidanceConfig()


def test_readme_lists_every_parameter():
    text = (PKG / "README.md").read_text()
    missing = [p.name for p in GUIDANCE_PARAMETERS if f"`{p.name}`" not in text]
    assert not missing


def test_unknown_and_mistyped_parameters_are_named():
    with pytest.raises(GuidanceConfigError, match="h_ref.omega"):
        config_from_parameters({"h_ref.omega": 1.0})
    with pytest.raises(GuidanceConfigError):
        config_from_parameters({"h_ref.zeta": "high"})
    with pytest.raises(GuidanceConfigError, match="control_rate_hz"):
        config_from_parameters({"control_rate_hz": 2.0})   # too slow for the references


def test_mission_goal_uses_the_schema_defaults():
    from coquad_guidance.missions import DEFAULT_DURATION_S, MISSIONS, MissionParams
    from coquad_guidance.params import mission_goal
    assert set(DEFAULT_DURATION_S) == set(MISSIONS)
    d = MissionParams()
    info = mission_goal({})
    assert info == {"goal_ned_m": [*d.setpoint_xy_ned_m, -d.takeoff_altitude_m]}
    info = mission_goal({"mission": "circle", "takeoff_altitude_m": 5.0, "use_sim_time": True,
                         "vehicle.gravity_m_s2": 9.81})
    assert info["goal_ned_m"] is None
    assert info["circle"] == {"center_ned_m": list(d.circle_center_ned_m),
                              "radius_m": d.circle_radius_m, "altitude_m": 5.0}
    assert mission_goal({"mission": "waypoints"}) == {"goal_ned_m": None}
