"""The vehicle parameters as ROS 2 parameters, and the one parameters file.

``ParameterSpec`` (``coquad_model.schema``) is the one parameter-schema type of every coquad
node; the vehicle's are defined with the fields of its specs. The parameters
several nodes share are declared once here: ``CONTROL_RATE`` (sim, guidance, controller) and
``VEHICLE_PARAMETERS`` (sim, controller, allocator: the same description from the same YAML
file, ``config/coquad.yaml``). Pure python: nodes turn schemas into ``declare_parameter``
calls (``coquad_ros.parameters``); tests and benchmarks use ``load_node_parameters``.
"""

from __future__ import annotations

from pathlib import Path
import re
from typing import Any

import yaml

from coquad_model import vehicle as vh
from coquad_model.aero import AeroSpec
from coquad_model.schema import ParameterSpec, check_value, specs_of
from coquad_model.validation import ConfigError

__all__ = ["ParameterSpec", "check_value", "CONTROL_RATE", "DEFAULT_CONTROL_RATE_HZ",
           "VEHICLE_PARAMETERS", "vehicle_from_parameters", "line_layout_parameters",
           "flatten", "load_yaml", "node_parameters", "load_node_parameters"]


class RosYamlLoader(getattr(yaml, "CSafeLoader", yaml.SafeLoader)):
    """YAML as ROS 2 reads it (yaml-cpp, YAML 1.2): ``6e-5`` is a float, where PyYAML's YAML
    1.1 resolver wants a dot (``6.0e-5``) and makes it a string. On libyaml's parser where
    PyYAML has it (config/coquad.yaml in 2.8 ms, 39 ms with the pure-Python one)."""


RosYamlLoader.add_implicit_resolver(
    "tag:yaml.org,2002:float", re.compile(r"^[-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)[eE][-+]?[0-9]+$"),
    list("-+.0123456789"))


def load_yaml(text):
    """YAML text (or an open file) as ROS 2 reads it (``RosYamlLoader``); raises
    ``yaml.YAMLError``."""
    return yaml.load(text, Loader=RosYamlLoader)  # noqa: S506 - a SafeLoader


#: [Hz] the default control rate (config/coquad.yaml sets it for every node)
DEFAULT_CONTROL_RATE_HZ = 250.0

CONTROL_RATE = ParameterSpec(
    "control_rate_hz", DEFAULT_CONTROL_RATE_HZ,
    "[Hz] control rate: the sim's step and /clock rate, the controller's discrete design rate, "
    "the guidance's dt = 1 / control_rate_hz", 1.0, 10000.0)


_V = vh.VehicleDescription()

#: the vehicle description, from the fields of its specs (``coquad_model.schema.param``)
VEHICLE_PARAMETERS: tuple[ParameterSpec, ...] = (
    *specs_of(vh.QuadrotorSpec, "vehicle.quad."),
    *specs_of(vh.PayloadSpec, "vehicle.payload."),
    *(ParameterSpec(f"vehicle.agent_{key}", [get(a) for a in _V.agents], text)
      for key, get, text in (
          ("x_m", lambda a: a.position_m[0],
           "[m] agent CG x in the structure frame (beam centre, FRD), one per agent"),
          ("y_m", lambda a: a.position_m[1],
           "[m] agent CG y in the structure frame, one per agent"),
          ("z_m", lambda a: a.position_m[2],
           "[m] agent CG z in the structure frame (down), one per agent"),
          ("yaw_rad", lambda a: a.yaw_rad,
           "[rad] relative yaw psi_j of each agent frame in the body frame (eq. 14)"))),
    *specs_of(vh.VehicleDescription, "vehicle."),
    # aerodynamics (coquad_model.aero): used by the plant only, with the sim's aero.enabled
    *specs_of(AeroSpec, "vehicle.aero."),
)


def vehicle_from_parameters(values: dict[str, Any]) -> vh.VehicleDescription:
    """Build (and so validate) a ``VehicleDescription`` from dotted parameter values.

    Missing names take the schema defaults. Raises ``VehicleConfigError`` naming the
    parameter when a value is invalid.
    """
    v = {p.name: p.default for p in VEHICLE_PARAMETERS}
    unknown = [k for k in values if k.startswith("vehicle.") and k not in v]
    if unknown:
        raise vh.VehicleConfigError(f"{unknown[0]}: unknown vehicle parameter")
    v.update({k: values[k] for k in values if k in v})
    columns = [list(v[f"vehicle.agent_{c}"]) for c in ("x_m", "y_m", "z_m", "yaw_rad")]
    for c, name in zip(columns[1:], ("y_m", "z_m", "yaw_rad")):
        if len(c) != len(columns[0]):
            raise vh.VehicleConfigError(f"vehicle.agent_{name}: needs one entry per agent "
                                     f"({len(columns[0])}, as vehicle.agent_x_m), got {len(c)}")
    try:
        quad = vh.QuadrotorSpec(**{k.split(".")[-1]: _tuple(v[k]) for k in v
                                if k.startswith("vehicle.quad.")})
        payload = vh.PayloadSpec(**{k.split(".")[-1]: _tuple(v[k]) for k in v
                                 if k.startswith("vehicle.payload.")})
        aero = AeroSpec(**{k.split(".")[-1]: _tuple(v[k]) for k in v
                           if k.startswith("vehicle.aero.")})
    except ConfigError as exc:
        raise vh.VehicleConfigError(str(exc)) from exc
    except TypeError as exc:   # wrong type in YAML, e.g. a string
        raise vh.VehicleConfigError(f"vehicle: {exc}") from exc
    agents = tuple(vh.AgentPlacement((float(x), float(y), float(z)), float(psi))
                   for x, y, z, psi in zip(*columns))
    return vh.VehicleDescription(quad=quad, payload=payload, agents=agents,
                              gravity_m_s2=float(v["vehicle.gravity_m_s2"]), aero=aero)


def line_layout_parameters(n_agents: int, base: dict[str, Any] | None = None,
                           spacing_m: float = vh.LINE_SPACING_M) -> dict[str, Any]:
    """``vehicle.*`` parameter values for ``n_agents`` agents in a line along the beam
    (``line_layout``: centred, ``spacing_m`` apart, zero relative yaw), the beam made at least
    ``spacing_m * n_agents`` long. ``base``: the parameters the vehicle has otherwise (its
    payload length is kept if long enough; missing: the schema default)."""
    layout = vh.line_layout(n_agents, spacing_m=spacing_m)
    base = base or {}
    length = float(base.get("vehicle.payload.length_m", vh.PayloadSpec().length_m))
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


def node_parameters(doc: dict, node_name: str) -> dict[str, Any]:
    """Parameters a node named ``node_name`` gets from a parsed ROS 2 parameters file.

    Applies the ``/**`` wildcard section first, then the node's own section (``/**/name``,
    ``name`` or ``/name``), as rcl does for a node without namespace.
    """
    out: dict[str, Any] = {}
    for key in ("/**", f"/**/{node_name}", node_name, f"/{node_name}"):
        section = doc.get(key, {})
        out.update(flatten(section.get("ros__parameters", {})))
    return out


def load_node_parameters(path: str | Path, node_name: str) -> dict[str, Any]:
    """Parameters a node named ``node_name`` gets from the ROS 2 parameters YAML file
    ``path`` (``node_parameters``)."""
    with open(path, encoding="utf-8") as f:
        return node_parameters(load_yaml(f) or {}, node_name)
