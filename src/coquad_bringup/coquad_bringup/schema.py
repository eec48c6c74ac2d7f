"""Which parameters each node declares, and the node's own check of their values.

The schemas and validators belong to the node packages (``coquad_sim.config``,
``coquad_control.params``, ``coquad_guidance.params``, ``coquad_model.params``); this module
only maps node names to them, so that the launcher refuses a bad parameter before it starts
anything, with the message the node would die with.
"""

from __future__ import annotations

import difflib
from typing import Any

#: parameters rcl gives every node
ROS_PARAMETERS = {"use_sim_time": False, "start_type_description_service": True}
ROS_PREFIXES = ("qos_overrides.",)


def number(v) -> str:
    """A value for a message: a number with ``%g``'s six digits when it is long (an integer of
    300 digits is ``1e+299``), anything else as ``repr``."""
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        return repr(v)
    if isinstance(v, int) and abs(v) < 10**15:
        return str(v)
    if isinstance(v, int):
        digits = str(abs(v))
        mantissa = f"{digits[0]}.{digits[1:6]}".rstrip("0").rstrip(".")
        return f"{'-' if v < 0 else ''}{mantissa}e+{len(digits) - 1:02d}"
    return f"{v:g}"


class UsageError(Exception):
    """A start-up error the user can fix: one line."""


def _schemas() -> dict[str, dict[str, Any]]:
    from coquad_control.params import ALLOCATOR_NODE_PARAMETERS, CONTROLLER_NODE_PARAMETERS
    from coquad_estimation.params import ESTIMATOR_NODE_PARAMETERS
    from coquad_guidance.params import GUIDANCE_PARAMETERS
    from coquad_sim.config import SIM_NODE_PARAMETERS
    nodes = {"sim": SIM_NODE_PARAMETERS, "controller": CONTROLLER_NODE_PARAMETERS,
             "allocator": ALLOCATOR_NODE_PARAMETERS, "guidance": GUIDANCE_PARAMETERS,
             "recorder": (), "estimator": ESTIMATOR_NODE_PARAMETERS}
    return {node: {s.name: s for s in specs} for node, specs in nodes.items()}


_SCHEMAS: dict[str, dict[str, Any]] | None = None


def schemas() -> dict[str, dict[str, Any]]:
    global _SCHEMAS
    if _SCHEMAS is None:
        _SCHEMAS = _schemas()
    return _SCHEMAS


def _known(name: str, node: str) -> bool:
    if name in ROS_PARAMETERS or name.startswith(ROS_PREFIXES):
        return True
    nodes = schemas() if node == "**" else {node: schemas()[node]}
    return any(name in specs for specs in nodes.values())


def check_name(node: str, name: str, where: str) -> None:
    """Refuse a parameter ``node`` (or any node, '**') does not declare."""
    if _known(name, node):
        return
    pool = set(ROS_PARAMETERS)
    for n, specs in schemas().items():
        if node in ("**", n):
            pool |= set(specs)
    near = difflib.get_close_matches(name, sorted(pool), n=1, cutoff=0.6)
    hint = f" (did you mean {near[0]!r}?)" if near else ""
    whose = "no node has a" if node == "**" else f"node {node!r} has no"
    raise UsageError(f"{where}: {whose} parameter {name!r}{hint}")


def default_of(node: str, name: str) -> Any:
    """The schema default (its type is the parameter's type); None if unknown."""
    for n, specs in schemas().items():
        if node in ("**", n) and name in specs:
            return specs[name].default
    return ROS_PARAMETERS.get(name)


def _check_type(node: str, name: str, value: Any, spec) -> None:
    d = spec.default
    kinds = {bool: "a boolean", int: "an integer", float: "a number", str: "a string",
             list: "a list", tuple: "a list"}
    ok = (isinstance(value, bool) if isinstance(d, bool) else
          isinstance(value, (int, float)) and not isinstance(value, bool)
          if isinstance(d, float) else
          isinstance(value, int) and not isinstance(value, bool) if isinstance(d, int) else
          isinstance(value, str) if isinstance(d, str) else
          isinstance(value, (list, tuple)) if isinstance(d, (list, tuple)) else True)
    if not ok:
        raise UsageError(f"{node}: parameter {name} must be {kinds.get(type(d), type(d))}, "
                         f"got {number(value)}")
    lo, hi = spec.min_value, spec.max_value
    if isinstance(value, (int, float)) and not isinstance(value, bool) and (
            (lo is not None and value < lo) or (hi is not None and value > hi)):
        raise UsageError(f"{node}: parameter {name} = {number(value)} is outside "
                         f"[{number(lo) if lo is not None else '-inf'}, "
                         f"{number(hi) if hi is not None else 'inf'}]")


def check_values(node: str, values: dict[str, Any]) -> None:
    """Types and ranges against the schema, then the node's own validation."""
    specs = schemas()[node]
    for name, value in values.items():
        if name in specs:
            _check_type(node, name, value, specs[name])
    try:
        _validate(node, {name: values.get(name, spec.default) for name, spec in specs.items()})
    except (ValueError, TypeError) as exc:
        raise UsageError(f"{node}: {exc}") from None


def _validate(node: str, values: dict[str, Any]) -> None:
    """What the node does with its parameters at start, without ROS: the same errors."""
    from coquad_model.model import VehicleModel
    from coquad_model.params import vehicle_from_parameters
    if node in ("sim", "controller", "allocator", "estimator"):
        model = VehicleModel.from_description(vehicle_from_parameters(values))
    if node == "sim":
        from coquad_sim.config import configs_from_parameters
        from coquad_sim.sensors import sensor_config
        configs_from_parameters(values)
        sensor_config(values)
    elif node == "estimator":
        from coquad_estimation.params import estimator_config
        estimator_config(values)
    elif node == "controller":
        from coquad_control.controller_core import ControllerCore
        from coquad_control.params import controller_config
        ControllerCore(model, controller_config(values))       # the gains are designed here
    elif node == "allocator":
        from coquad_control.allocator import Allocator
        from coquad_control.params import allocator_config
        Allocator(model, allocator_config(values))
    elif node == "guidance":
        from coquad_guidance.params import config_from_parameters
        config_from_parameters(values)


def n_agents(sim_values: dict[str, Any]) -> int:
    from coquad_model.params import vehicle_from_parameters
    return vehicle_from_parameters(sim_values).n_agents
