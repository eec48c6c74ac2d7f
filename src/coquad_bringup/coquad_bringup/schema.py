"""Which parameters each node declares, and the node's own check of their values.

The schemas and validators belong to the node packages (``coquad_sim.config``,
``coquad_control.params``, ``coquad_guidance.params``, ``coquad_model.params``); this module
only maps node names to them, so that the launcher refuses a bad parameter before it starts
anything, with the message the node would die with.
"""

from __future__ import annotations

import difflib
import importlib
from typing import Any

#: parameters rcl gives every node
ROS_PARAMETERS = {"use_sim_time": False, "start_type_description_service": True}
ROS_PREFIXES = ("qos_overrides.",)


class UsageError(ValueError):
    """A start-up error the user can fix: one line."""


def did_you_mean(word: str, choices) -> str:
    """`` (did you mean 'x'?)`` with the closest of ``choices`` to ``word``, or ``""``: the hint
    of every refusal of a misspelt name."""
    near = difflib.get_close_matches(word, sorted(choices), n=1, cutoff=0.6)
    return f" (did you mean {near[0]!r}?)" if near else ""


def _specs(role) -> tuple:
    """The parameter schema a role names (``NodeSpec.parameters``, ``module:NAME``)."""
    if not role.parameters:
        return ()
    module, _, name = role.parameters.partition(":")
    return tuple(getattr(importlib.import_module(module), name))


def _schemas() -> dict[str, dict[str, Any]]:
    from coquad_ros.graph import NODES
    return {role.name: {s.name: s for s in _specs(role)} for role in NODES}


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
    hint = did_you_mean(name, pool)
    whose = "no node has a" if node == "**" else f"node {node!r} has no"
    raise UsageError(f"{where}: {whose} parameter {name!r}{hint}")


def spec_of(node: str, name: str):
    """The parameter's spec (``coquad_model.schema.ParameterSpec``: the first node's that
    declares it, for '**'); None for rcl's parameters and unknown names."""
    for n, specs in schemas().items():
        if node in ("**", n) and name in specs:
            return specs[name]
    return None


def default_of(node: str, name: str) -> Any:
    """The schema default (its type is the parameter's type); None if unknown."""
    spec = spec_of(node, name)
    return spec.default if spec is not None else ROS_PARAMETERS.get(name)


def check_values(node: str, values: dict[str, Any]) -> None:
    """Each value against its spec (``coquad_model.schema.check_value``: the one check, the
    node's descriptors and configs use the same), then the node's own validation."""
    from coquad_model.schema import check_value
    specs = schemas()[node]
    try:
        for name, value in values.items():
            if name in specs:
                check_value(specs[name], value)
        _validate(node, {name: values.get(name, spec.default) for name, spec in specs.items()})
    except (ValueError, TypeError) as exc:
        raise UsageError(f"{node}: {exc}") from None


def _validate(node: str, values: dict[str, Any]) -> None:
    """What the node does with its parameters at start, without ROS: the same errors."""
    from coquad_model.model import VehicleModel
    from coquad_model.params import vehicle_from_parameters
    from coquad_ros.graph import ROLES
    if ROLES[node].vehicle:
        model = VehicleModel.from_description(vehicle_from_parameters(values))
    if node == "sim":
        from coquad_sim.config import configs_from_parameters
        from coquad_sim.faults import parse_all
        from coquad_sim.sensors import sensor_config
        configs_from_parameters(values)
        sensor_config(values)
        parse_all(values.get("faults") or (), model.n_agents)     # the agents' range too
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
