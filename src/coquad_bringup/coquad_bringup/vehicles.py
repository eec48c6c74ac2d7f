"""The vehicle files: ``--vehicle NAME|PATH`` -> the ``vehicle.*`` parameters it sets.

A vehicle file is a ROS 2 parameters file with one section, ``/**``, of ``vehicle.*``
parameters only (``coquad_model.params.VEHICLE_PARAMETERS``: the names of
config/coquad.yaml's ``/**`` section), and a header saying what the vehicle is. The shipped
ones are this package's ``config/vehicles/NAME.yaml``: ``beam2`` (the paper's beam: what
config/coquad.yaml flies), ``square4``, ``triangle3``, ``hexagon6``. ``--vehicle NAME`` takes
a shipped file; anything else is a path to one.

The launcher puts the file's parameters in the overrides' ``/**`` section, which every node
that takes the vehicle reads (``coquad_ros.graph.NodeSpec.vehicle``: sim, controller,
allocator, estimator): over ``--params``, under ``--set``. What a file leaves out comes from
``--params`` (the shipped files leave the agent type, ``vehicle.quad.*``, gravity, rotor drag
and air density to it). Being a parameters file, one also works without the launcher:
``ros2 run coquad_sim sim --ros-args --params-file coquad.yaml --params-file square4.yaml``.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from coquad_bringup import config
from coquad_bringup.overrides import read_named_yaml, typed_like
from coquad_bringup.schema import UsageError, did_you_mean

#: the parameters that place the agents: a file that sets one sets them all (one per agent)
AGENT_COLUMNS = tuple(f"vehicle.agent_{c}" for c in ("x_m", "y_m", "z_m", "yaw_rad"))


@dataclass(frozen=True)
class VehicleFile:
    """One vehicle file, read and checked: ``name`` as given (a shipped name or a path)."""

    name: str
    path: Path
    parameters: dict[str, Any]


def names() -> tuple[str, ...]:
    """The shipped vehicles, sorted."""
    return config.shipped(config.vehicles_dir())


def resolve(spec: str) -> Path:
    """The file ``--vehicle spec`` names: a shipped vehicle's, else the path ``spec``;
    raises ``UsageError`` listing the shipped ones."""
    return config.shipped_or_path("--vehicle", spec, config.vehicles_dir())


def load(spec: str) -> VehicleFile:
    """Read and check the vehicle file ``spec`` names; raises ``UsageError`` naming what is
    wrong: not a parameters file with one ``/**`` section, a name that is not a vehicle
    parameter (the known ones listed), a value its schema refuses, agent columns that are
    not all given. Whether the vehicle as a whole is valid (lengths agree, it can hover)
    depends on what ``--params`` adds: the launcher checks that with every node's values."""
    from coquad_model.params import VEHICLE_PARAMETERS, flatten
    from coquad_model.schema import check_value
    path = resolve(spec)
    where, doc = read_named_yaml("--vehicle", spec, path)
    if not (isinstance(doc, dict) and set(doc) == {"/**"} and isinstance(doc["/**"], dict)
            and isinstance(doc["/**"].get("ros__parameters"), dict)):
        raise UsageError(f"{where}: a vehicle file is a ROS 2 parameters file with one "
                         "section, '/**: ros__parameters:', of vehicle.* parameters")
    specs = {s.name: s for s in VEHICLE_PARAMETERS}
    values = {}
    for name, value in flatten(doc["/**"]["ros__parameters"]).items():
        if name not in specs:
            hint = did_you_mean(name, specs)
            raise UsageError(f"{where}: {name!r} is not a vehicle parameter{hint}; they are "
                             f"{', '.join(specs)}")
        values[name] = typed_like(value, specs[name].default)
        try:
            check_value(specs[name], values[name])
        except ValueError as exc:
            raise UsageError(f"{where}: {exc}") from None
    given = [c for c in AGENT_COLUMNS if c in values]
    if given and len(given) < len(AGENT_COLUMNS):
        missing = [c for c in AGENT_COLUMNS if c not in values]
        raise UsageError(f"{where}: sets {', '.join(given)} but not {', '.join(missing)}: "
                         "the agents' columns go together")
    return VehicleFile(spec, path, values)
