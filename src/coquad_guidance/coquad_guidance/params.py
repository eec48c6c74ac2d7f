"""The guidance node's ROS parameters as a pure schema, and the config built from them.

``GUIDANCE_PARAMETERS`` lists every parameter (``coquad_model.schema.ParameterSpec``: dotted
name, default, description, descriptor bounds, ``dynamic``: may change in flight;
``control_rate_hz`` is the shared ``CONTROL_RATE``). ``config_from_parameters`` builds (and so
validates) a ``GuidanceConfig``, raising ``GuidanceConfigError`` naming the parameter. The
node declares the schema with descriptors and validates run-time changes through the same
function. The defaults are the dataclasses' defaults, so code, schema and
``config/coquad.yaml`` agree.
"""

from __future__ import annotations

import math
from typing import Any

from coquad_guidance.att_ref import AttRefParams
from coquad_guidance.checks import GuidanceConfigError
from coquad_guidance.guidance import GuidanceConfig
from coquad_guidance.h_ref import HRefParams
from coquad_guidance.missions import MISSIONS, FlightArea, MissionParams, spec, specs
from coquad_guidance.missions.registry import own_parameters
from coquad_guidance.reference_pd import PdGains
from coquad_guidance.v_ref import VRefParams
from coquad_model.params import CONTROL_RATE, ParameterSpec
from coquad_model.validation import floats


def P(name: str, default: Any, description: str, dynamic: bool = False,  # noqa: N802
      min_value: float | None = None, max_value: float | None = None) -> ParameterSpec:
    """A guidance parameter; ``dynamic``: may change in flight (validated; else read-only)."""
    return ParameterSpec(name, default, description, min_value, max_value, dynamic=dynamic)


def _l(v):
    return [float(x) for x in v]


_H, _V, _P, _A, _M, _F = HRefParams(), VRefParams(), PdGains(), AttRefParams(), MissionParams(), \
    FlightArea()

GUIDANCE_PARAMETERS: tuple[ParameterSpec, ...] = (
    CONTROL_RATE,
    P("diagnostics_period_s", 1.0,
      "[s] period of the guidance status on /diagnostics (in state time)"),
    # mission
    P("mission", _M.mission, "mission: " + " | ".join(MISSIONS)),
    P("takeoff_altitude_m", _M.takeoff_altitude_m, "[m] take-off altitude above z = 0"),
    P("takeoff_tolerance_m", _M.takeoff_tolerance_m,
      "[m] take-off done when the measured altitude is this close"),
    P("heading_rad", _M.heading_rad, "[rad] mission heading (yaw, NED), held constant"),
    P("arrival_radius_m", _M.arrival_radius_m,
      "[m] horizontal distance for 'arrived' (goto -> hold, join -> circle)"),
    P("setpoint_xy_ned_m", _l(_M.setpoint_xy_ned_m),
      "[m] setpoint mission: goal (x, y) NED at take-off altitude"),
    P("circle.radius_m", _M.circle_radius_m, "[m] circle mission: radius"),
    P("circle.center_ned_m", _l(_M.circle_center_ned_m),
      "[m] circle mission: centre (x, y) NED; (0, 50) puts the start on the circle"),
    P("circle.speed_m_s", _M.circle_speed_m_s, "[m/s] circle mission: tangential speed"),
    P("circle.accel_m_s2", _M.circle_accel_m_s2,
      "[m/s^2] circle mission: tangential acceleration of the speed ramp"),
    P("circle.clockwise", _M.circle_clockwise,
      "circle mission: clockwise seen from above (north -> east)"),
    P("circle.max_lead_m", _M.circle_max_lead_m,
      "[m] circle mission: the reference slows when it leads the vehicle by more than this "
      "arc, stops at twice it (Paparazzi's carrot bound; 0: off)"),
    P("waypoints.ned_m", _l(_M.waypoints_ned_m),
      "[m] waypoints mission: flat list of x, y, z NED triplets, flown in order"),
    P("waypoints.switch_radius_m", _M.waypoint_switch_radius_m,
      "[m] waypoints mission: distance at which the next waypoint becomes active"),
    *own_parameters(),      # the parameters a mission module declares itself
    P("flight_area.center_ned_m", _l(_F.center_ned_m), "[m] flight area centre (x, y) NED"),
    P("flight_area.max_radius_m", _F.max_radius_m,
      "[m] goals farther than this from the centre are refused"),
    P("flight_area.min_altitude_m", _F.min_altitude_m, "[m] lowest goal altitude"),
    P("flight_area.max_altitude_m", _F.max_altitude_m, "[m] highest goal altitude"),
    # horizontal reference generator
    P("h_ref.form", _H.form, "horizontal reference form: cascade (current) | route (2017)"),
    P("h_ref.omega_rad_s", _H.omega_rad_s, "[rad/s] horizontal reference omega, in [0.1, 5]",
      True, 0.1, 5.0),
    P("h_ref.zeta", _H.zeta, "[-] horizontal reference damping, in [0.7, 1.2]", True, 0.7, 1.2),
    P("h_ref.tau_s", _H.tau_s, "[s] speed set-point mode time constant", True),
    P("h_ref.max_speed_m_s", _H.max_speed_m_s, "[m/s] horizontal reference speed limit", True),
    P("h_ref.max_accel_m_s2", _H.max_accel_m_s2,
      "[m/s^2] horizontal reference acceleration limit (g tan 30 deg)", True),
    # vertical reference generator
    P("v_ref.omega_rad_s", _V.omega_rad_s, "[rad/s] vertical reference omega", True),
    P("v_ref.zeta", _V.zeta, "[-] vertical reference damping", True),
    P("v_ref.min_accel_m_s2", _V.min_accel_m_s2, "[m/s^2] most upward z accel (-2 g, NED)", True),
    P("v_ref.max_accel_m_s2", _V.max_accel_m_s2,
      "[m/s^2] most downward z accel (+0.8 g, NED)", True),
    P("v_ref.min_speed_m_s", _V.min_speed_m_s, "[m/s] fastest climb (NED, < 0)", True),
    P("v_ref.max_speed_m_s", _V.max_speed_m_s, "[m/s] fastest descent (NED, > 0)", True),
    P("v_ref.max_z_diff_m", _V.max_z_diff_m, "[m] climb-rate mode: max |z_ref - z|", True),
    # reference PD
    P("pd.kp_rad_m", _P.kp_rad_m, "[rad/m] position gain", True),
    P("pd.kd_rad_s_m", _P.kd_rad_s_m, "[rad s/m] speed error gain", True),
    P("pd.kv_rad_s_m", _P.kv_rad_s_m, "[rad s/m] reference speed feed-forward", True),
    P("pd.ka_rad_s2_m", _P.ka_rad_s2_m, "[rad s^2/m] reference accel feed-forward (1/g)", True),
    P("pd.ki_1_s", _P.ki_1_s, "[1/s] Paparazzi integral gain on the PD output, "
      "GUIDANCE_H_IGAIN * f / 2^16 (0: off)", True),
    P("pd.max_integral_rad", _P.max_integral_rad,
      "[rad] bound of the integral term (Paparazzi: the bank limit, 20 deg)", True),
    P("pd.max_pos_err_m", _P.max_pos_err_m, "[m] position error clamp", True),
    P("pd.max_speed_err_m_s", _P.max_speed_err_m_s, "[m/s] speed error clamp", True),
    P("pd.max_bank_rad", _P.max_bank_rad, "[rad] per-axis bank limit (20 deg; <= 40 deg)", True,
      0.0, math.radians(40.0)),
    # attitude reference generator
    P("att_ref.omega_rad_s", _l(_A.omega_rad_s), "[rad/s] attitude reference omega_n "
      "(roll, pitch, yaw)", True),
    P("att_ref.zeta", _l(_A.zeta), "[-] attitude reference damping (roll, pitch, yaw)", True),
    P("att_ref.max_rate_rad_s", _l(_A.max_rate_rad_s),
      "[rad/s] attitude reference rate limits (roll, pitch, yaw)", True),
    P("att_ref.max_accel_rad_s2", _l(_A.max_accel_rad_s2),
      "[rad/s^2] attitude reference accel limits (roll, pitch, yaw)", True),
)

NAMES = {p.name for p in GUIDANCE_PARAMETERS}
DEFAULTS = {p.name: p.default for p in GUIDANCE_PARAMETERS}


def config_from_parameters(values: dict[str, Any]) -> GuidanceConfig:
    """Build and validate a ``GuidanceConfig`` from dotted parameter values (missing names take
    the defaults). Raises ``GuidanceConfigError`` naming the parameter."""
    unknown = sorted(k for k in values if k not in NAMES)
    if unknown:
        raise GuidanceConfigError(f"{unknown[0]}: unknown guidance parameter")
    v = dict(DEFAULTS)
    v.update(values)
    try:
        area = FlightArea(center_ned_m=floats(v["flight_area.center_ned_m"]),
                          max_radius_m=v["flight_area.max_radius_m"],
                          min_altitude_m=v["flight_area.min_altitude_m"],
                          max_altitude_m=v["flight_area.max_altitude_m"])
        mission = MissionParams(
            mission=v["mission"], takeoff_altitude_m=v["takeoff_altitude_m"],
            takeoff_tolerance_m=v["takeoff_tolerance_m"], heading_rad=v["heading_rad"],
            arrival_radius_m=v["arrival_radius_m"],
            setpoint_xy_ned_m=floats(v["setpoint_xy_ned_m"]),
            circle_radius_m=v["circle.radius_m"],
            circle_center_ned_m=floats(v["circle.center_ned_m"]),
            circle_speed_m_s=v["circle.speed_m_s"], circle_accel_m_s2=v["circle.accel_m_s2"],
            circle_clockwise=v["circle.clockwise"], circle_max_lead_m=v["circle.max_lead_m"],
            waypoints_ned_m=floats(v["waypoints.ned_m"]),
            waypoint_switch_radius_m=v["waypoints.switch_radius_m"], area=area,
            settings=tuple((s.name, s.settings(v)) for s in specs() if s.settings))
        return GuidanceConfig(
            control_rate_hz=v["control_rate_hz"],
            h_ref=HRefParams(**{k: v[f"h_ref.{k}"] for k in
                                ("omega_rad_s", "zeta", "tau_s", "max_speed_m_s",
                                 "max_accel_m_s2", "form")}),
            v_ref=VRefParams(**{k: v[f"v_ref.{k}"] for k in
                                ("omega_rad_s", "zeta", "min_accel_m_s2", "max_accel_m_s2",
                                 "min_speed_m_s", "max_speed_m_s", "max_z_diff_m")}),
            pd=PdGains(**{k: v[f"pd.{k}"] for k in
                          ("kp_rad_m", "kd_rad_s_m", "kv_rad_s_m", "ka_rad_s2_m", "ki_1_s",
                           "max_integral_rad", "max_pos_err_m", "max_speed_err_m_s",
                           "max_bank_rad")}),
            att_ref=AttRefParams(**{k: floats(v[f"att_ref.{k}"]) for k in
                                    ("omega_rad_s", "zeta", "max_rate_rad_s",
                                     "max_accel_rad_s2")}),
            mission=mission)
    except TypeError as exc:     # wrong type in YAML (a string for a number, ...)
        raise GuidanceConfigError(f"guidance parameter of the wrong type: {exc}") from exc


def mission_goal(values: dict[str, Any]) -> dict[str, Any]:
    """What run.json says of the mission these guidance parameter values define, for the
    analysis: ``{"goal_ned_m": [x, y, z] or None}`` plus what the mission's ``run_info`` adds
    (the circle: ``"circle": {"center_ned_m", "radius_m", "altitude_m"}``; NED, m). Missing
    names take the schema defaults; names that are not the guidance's (``use_sim_time``,
    ``vehicle.*``) are ignored. Raises ``GuidanceConfigError`` for invalid values, as the
    guidance node would."""
    m = config_from_parameters({k: v for k, v in values.items() if k in NAMES}).mission
    info: dict[str, Any] = {"goal_ned_m": None}
    run_info = spec(m.mission).run_info
    if run_info is not None:
        info.update(run_info(m))
    return info
