"""The vehicle parameters as ROS 2 parameters, and the one parameters file.

``ParameterSpec`` is the one parameter-schema type of every coquad node. The parameters
several nodes share are declared once here: ``CONTROL_RATE`` (sim, guidance, controller) and
``VEHICLE_PARAMETERS`` (sim, controller, allocator: the same description from the same YAML
file, ``config/coquad.yaml``). Pure python: nodes turn schemas into ``declare_parameter``
calls (``coquad_ros.parameters``); tests and benchmarks use ``load_node_parameters``.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from coquad_model.aero import AeroSpec
from coquad_model.validation import ConfigError, finite, require
from coquad_model.vehicle import (
    LINE_SPACING_M,
    AgentPlacement,
    PayloadSpec,
    QuadrotorSpec,
    VehicleConfigError,
    VehicleDescription,
    line_layout,
)


@dataclass(frozen=True)
class ParameterSpec:
    """One declared parameter: dotted name, default value (fixes its type), description;
    optional descriptor bounds (numbers only) and whether it is read-only (fixed at start)."""

    name: str
    default: Any
    description: str
    min_value: float | None = None
    max_value: float | None = None
    read_only: bool = True


def check_value(spec: ParameterSpec, value: Any) -> None:
    """What a node's descriptor enforces, for a config built outside ROS: a number (float
    default) finite and within the spec's bounds, a 3-vector (list default) of finite values.
    Raises ``ConfigError`` naming the parameter."""
    if isinstance(spec.default, float):
        require(finite(value), spec.name, "must be finite")
        if spec.min_value is not None:
            require(value >= spec.min_value, spec.name, f"must be >= {spec.min_value}")
        if spec.max_value is not None:
            require(value <= spec.max_value, spec.name, f"must be <= {spec.max_value}")
    elif isinstance(spec.default, list):
        require(len(value) == 3 and all(finite(c) for c in value), spec.name,
                "must be three finite values")


#: [Hz] the default control rate (config/coquad.yaml sets it for every node)
DEFAULT_CONTROL_RATE_HZ = 250.0

CONTROL_RATE = ParameterSpec(
    "control_rate_hz", DEFAULT_CONTROL_RATE_HZ,
    "[Hz] control rate: the sim's step and /clock rate, the controller's discrete design rate, "
    "the guidance's dt = 1 / control_rate_hz", 1.0, 10000.0)


_Q = QuadrotorSpec()
_P = PayloadSpec()
_V = VehicleDescription()
_A = AeroSpec()

VEHICLE_PARAMETERS: tuple[ParameterSpec, ...] = (
    ParameterSpec("vehicle.quad.mass_kg", _Q.mass_kg, "[kg] mass of one agent (quadrotor)"),
    ParameterSpec("vehicle.quad.inertia_kg_m2", list(_Q.inertia_kg_m2),
                  "[kg m^2] principal inertia (Ixx, Iyy, Izz) of one agent, agent FRD frame"),
    ParameterSpec("vehicle.quad.arm_length_m", _Q.arm_length_m,
                  "[m] rotor arm length l (eq. 9, 21)"),
    ParameterSpec("vehicle.quad.thrust_coeff_n_s2", _Q.thrust_coeff_n_s2,
                  "[N s^2] rotor thrust coefficient b: T = b Omega^2 (eq. 13)"),
    ParameterSpec("vehicle.quad.drag_coeff_nm_s2", _Q.drag_coeff_nm_s2,
                  "[N m s^2] rotor drag coefficient d: Q = d Omega^2 (eq. 9)"),
    ParameterSpec("vehicle.quad.rotor_inertia_kg_m2", _Q.rotor_inertia_kg_m2,
                  "[kg m^2] rotor inertia J_r (eq. 10, 16)"),
    ParameterSpec("vehicle.quad.rotor_speed_min_rad_s", _Q.rotor_speed_min_rad_s,
                  "[rad/s] minimum rotor speed"),
    ParameterSpec("vehicle.quad.rotor_speed_max_rad_s", _Q.rotor_speed_max_rad_s,
                  "[rad/s] maximum rotor speed"),
    ParameterSpec("vehicle.quad.motor_time_constant_s", _Q.motor_time_constant_s,
                  "[s] first-order motor lag on rotor speed; 0 disables it"),
    ParameterSpec("vehicle.payload.mass_kg", _P.mass_kg, "[kg] payload (beam) mass m_p"),
    ParameterSpec("vehicle.payload.width_m", _P.width_m, "[m] beam width w (along y, eq. 3)"),
    ParameterSpec("vehicle.payload.height_m", _P.height_m, "[m] beam height h (along z, eq. 3)"),
    ParameterSpec("vehicle.payload.length_m", _P.length_m, "[m] beam length L (along x, eq. 3)"),
    ParameterSpec("vehicle.payload.cg_offset_m", list(_P.cg_offset_m),
                  "[m] payload CG from the beam's geometric centre, structure FRD frame"),
    ParameterSpec("vehicle.agent_x_m", [a.position_m[0] for a in _V.agents],
                  "[m] agent CG x in the structure frame (beam centre, FRD), one per agent"),
    ParameterSpec("vehicle.agent_y_m", [a.position_m[1] for a in _V.agents],
                  "[m] agent CG y in the structure frame, one per agent"),
    ParameterSpec("vehicle.agent_z_m", [a.position_m[2] for a in _V.agents],
                  "[m] agent CG z in the structure frame (down), one per agent"),
    ParameterSpec("vehicle.agent_yaw_rad", [a.yaw_rad for a in _V.agents],
                  "[rad] relative yaw psi_j of each agent frame in the body frame (eq. 14)"),
    ParameterSpec("vehicle.gravity_m_s2", _V.gravity_m_s2, "[m/s^2] gravitational acceleration"),
    # aerodynamics (coquad_model.aero): used by the plant only, with the sim's aero.enabled
    ParameterSpec("vehicle.aero.frame_drag_area_m2", list(_A.frame_drag_area_m2),
                  "[m^2] frame drag area Cd*A per body FRD axis: F_i = -rho/2 CdA_i |v_i| v_i"),
    ParameterSpec("vehicle.aero.rotor_drag_coeff_n_s_m_rad", _A.rotor_drag_coeff_n_s_m_rad,
                  "[N s/(m rad)] rotor drag (H-force) k_h: F = -k_h Omega v_inplane per rotor"),
    ParameterSpec("vehicle.aero.air_density_kg_m3", _A.air_density_kg_m3,
                  "[kg/m^3] air density rho (ISA sea level)"),
)


def vehicle_from_parameters(values: dict[str, Any]) -> VehicleDescription:
    """Build (and so validate) a ``VehicleDescription`` from dotted parameter values.

    Missing names take the schema defaults. Raises ``VehicleConfigError`` naming the
    parameter when a value is invalid.
    """
    v = {p.name: p.default for p in VEHICLE_PARAMETERS}
    unknown = [k for k in values if k.startswith("vehicle.") and k not in v]
    if unknown:
        raise VehicleConfigError(f"{unknown[0]}: unknown vehicle parameter")
    v.update({k: values[k] for k in values if k in v})
    columns = [list(v[f"vehicle.agent_{c}"]) for c in ("x_m", "y_m", "z_m", "yaw_rad")]
    for c, name in zip(columns[1:], ("y_m", "z_m", "yaw_rad")):
        if len(c) != len(columns[0]):
            raise VehicleConfigError(f"vehicle.agent_{name}: needs one entry per agent "
                                     f"({len(columns[0])}, as vehicle.agent_x_m), got {len(c)}")
    try:
        quad = QuadrotorSpec(**{k.split(".")[-1]: _tuple(v[k]) for k in v
                                if k.startswith("vehicle.quad.")})
        payload = PayloadSpec(**{k.split(".")[-1]: _tuple(v[k]) for k in v
                                 if k.startswith("vehicle.payload.")})
        aero = AeroSpec(**{k.split(".")[-1]: _tuple(v[k]) for k in v
                           if k.startswith("vehicle.aero.")})
    except ConfigError as exc:
        raise VehicleConfigError(str(exc)) from exc
    except TypeError as exc:   # wrong type in YAML, e.g. a string
        raise VehicleConfigError(f"vehicle: {exc}") from exc
    agents = tuple(AgentPlacement((float(x), float(y), float(z)), float(psi))
                   for x, y, z, psi in zip(*columns))
    return VehicleDescription(quad=quad, payload=payload, agents=agents,
                              gravity_m_s2=float(v["vehicle.gravity_m_s2"]), aero=aero)


def line_layout_parameters(n_agents: int, base: dict[str, Any] | None = None,
                           spacing_m: float = LINE_SPACING_M) -> dict[str, Any]:
    """``vehicle.*`` parameter values for ``n_agents`` agents in a line along the beam
    (``line_layout``: centred, ``spacing_m`` apart, zero relative yaw), the beam made at least
    ``spacing_m * n_agents`` long. ``base``: the parameters the vehicle has otherwise (its
    payload length is kept if long enough; missing: the schema default)."""
    layout = line_layout(n_agents, spacing_m=spacing_m)
    base = base or {}
    length = float(base.get("vehicle.payload.length_m", _P.length_m))
    return {
        "vehicle.agent_x_m": [a.position_m[0] for a in layout],
        "vehicle.agent_y_m": [a.position_m[1] for a in layout],
        "vehicle.agent_z_m": [a.position_m[2] for a in layout],
        "vehicle.agent_yaw_rad": [a.yaw_rad for a in layout],
        "vehicle.payload.length_m": max(length, spacing_m * n_agents),
    }


def _tuple(value: Any) -> Any:
    return tuple(float(x) for x in value) if isinstance(value, (list, tuple)) else value


def flatten(tree: dict[str, Any], prefix: str = "") -> dict[str, Any]:
    """Nested YAML mapping -> dotted names, as ROS 2 reads a parameters file."""
    out: dict[str, Any] = {}
    for key, value in tree.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict):
            out.update(flatten(value, name + "."))
        else:
            out[name] = value
    return out


def load_node_parameters(path: str | Path, node_name: str) -> dict[str, Any]:
    """Parameters a node named ``node_name`` gets from a ROS 2 parameters YAML file.

    Applies the ``/**`` wildcard section first, then the node's own section (``/**/name``,
    ``name`` or ``/name``), as rcl does for a node without namespace.
    """
    with open(path, encoding="utf-8") as f:
        doc = yaml.safe_load(f) or {}
    out: dict[str, Any] = {}
    for key in ("/**", f"/**/{node_name}", node_name, f"/{node_name}"):
        section = doc.get(key, {})
        out.update(flatten(section.get("ros__parameters", {})))
    return out
