"""What the launcher's options make of the parameters: checked, then a second parameters file.

``build_overrides`` reads ``--params``, applies ``--vehicle`` (``vehicles``), ``--agents``,
``--scenario``, ``--controller``, ``--mode``, ``--duration``, every ``--profile``
(``profiles``, in order) and every ``--set``, and checks
the result against each node's schema and its own validation (``schema``) before anything
starts: an unknown node or parameter, a value of the wrong type or out of range is one line
(``UsageError``) naming it, with the closest valid name. A ``--set`` may not contradict an
option the launcher has for the same parameter; the run's record (run.json) states what flew.
"""

from __future__ import annotations

from dataclasses import dataclass, field
import math
from pathlib import Path
from typing import TYPE_CHECKING, Any

import yaml

from coquad_bringup import schema
from coquad_bringup.schema import UsageError, did_you_mean
from coquad_model.params import load_yaml
from coquad_ros.graph import NODE_NAMES

if TYPE_CHECKING:
    from coquad_bringup.planning import LaunchRequest

#: --set NODE:NAME that an option of the launcher owns -> that option
OWNED_BY_OPTION = {("sim", "mode"): "--mode", ("sim", "duration_s"): "--duration",
                   ("estimator", "lockstep"): "--mode", ("controller", "lockstep"): "--mode",
                   ("controller", "controller"): "--controller",
                   ("guidance", "mission"): "--scenario"}


@dataclass
class Plan:
    """The effective set-up of one run (``planning.plan`` makes it of a ``LaunchRequest``)."""

    scenario: str
    controller: str
    mode: str
    duration_s: float
    n_agents: int
    sections: dict[str, dict[str, Any]]           # the overrides file: node -> parameters
    node_parameters: dict[str, dict[str, Any]] = field(default_factory=dict)  # effective
    request: Any = None                           # the planning.LaunchRequest
    nodes: tuple[str, ...] = ()                   # the nodes to start, in this order
    placement: dict[str, Any] = field(default_factory=dict)   # node -> scheduling.Placement
    environment: dict[str, str] = field(default_factory=dict)  # the children's
    vehicle: Any = None                           # --vehicle's vehicles.VehicleFile, or None
    profiles: tuple = ()                          # --profile's profiles.Profile, in order
    fastdds_profile_xml: str | None = None        # the run's own Fast DDS profile, or None

    @property
    def overrides_yaml(self) -> str:
        doc = {_section_key(k): {"ros__parameters": v} for k, v in self.sections.items() if v}
        return yaml.safe_dump(doc, sort_keys=False)

    def run_info(self) -> dict:
        """run.json's set-up; the mission's goal only if this graph's guidance flies it."""
        from coquad_guidance.params import mission_goal
        args = self.request
        started = set(args.only or NODE_NAMES) - set(args.without)
        goal = (mission_goal(self.node_parameters.get("guidance", {})) if "guidance" in started
                else {"goal_ned_m": None, "circle": None})
        return {"scenario": self.scenario, "controller": self.controller, "mode": self.mode,
                "agents": self.n_agents, "duration_s": self.duration_s,
                "params_file": str(args.params), "overrides": self.sections,
                "without": list(args.without), "only": list(args.only),
                "namespace": args.namespace, "respawn": list(args.respawn),
                "sensing": getattr(args, "sensing", "ideal"),
                # --vehicle as given and its file; None: the vehicle of --params
                "vehicle": self.vehicle.name if self.vehicle else None,
                "vehicle_file": str(self.vehicle.path) if self.vehicle else None,
                # each --profile as given and as flown (its parameters and options)
                "profiles": [p.record() for p in self.profiles],
                "truth_vehicle": self.truth_vehicle(),
                # the verdict's count of the odometry (a driver's may come at any rate)
                "odometry_decimation": self.node_parameters["sim"].get(
                    "odometry_decimation", schema.default_of("sim", "odometry_decimation"))
                if "sim" in started else None,
                **goal}

    def truth_vehicle(self) -> dict:
        """What the plant flies that the other nodes do not believe:
        ``{name: [believed, flown]}`` from the sim's effective parameters, {} if none."""
        from coquad_model.params import vehicle_from_parameters
        from coquad_sim.config import configs_from_parameters
        from coquad_sim.mismatch import describe, truth_vehicle
        sim = self.node_parameters.get("sim", {})
        believed = vehicle_from_parameters(sim)
        truth = truth_vehicle(believed, configs_from_parameters(sim)[0].air)
        return {k: [list(a) if isinstance(a, tuple) else a, list(b) if isinstance(b, tuple)
                    else b] for k, (a, b) in describe(believed, truth).items()}


def read_named_yaml(option: str, spec: str, path) -> tuple[str, Any]:
    """A file an option names (``--vehicle``, ``--profile``) read as YAML: ``(where, doc)``,
    ``where`` the option, the name and the file for messages; raises ``UsageError``."""
    where = f"{option} {spec}" + ("" if str(path) == spec else f" ({path})")
    try:
        return where, load_yaml(Path(path).read_text(encoding="utf-8"))
    except (OSError, yaml.YAMLError) as exc:
        first = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise UsageError(f"{where}: {first}") from None


def parse_value(text: str):
    """A --set value as YAML (numbers, lists, booleans, strings)."""
    return load_yaml(text)


def _parse_set(item: str) -> tuple[str, str, Any]:
    node, sep, rest = item.partition(":")
    name, sep2, value = rest.partition("=")
    if not (sep and sep2 and node and name):
        raise UsageError(f"--set {item!r}: expected NODE:NAME=VALUE")
    check_node(node, f"--set {item!r}")
    try:
        return node, name, parse_value(value)
    except yaml.YAMLError:
        raise UsageError(f"--set {item!r}: the value is not valid YAML") from None


def check_node(node: str, where: str) -> None:
    if node != "**" and node not in NODE_NAMES:
        raise UsageError(f"{where}: unknown node {node!r}{did_you_mean(node, NODE_NAMES)}; "
                         f"nodes are {', '.join(NODE_NAMES)} or '**'")


def check_item(node: str, name: str, where: str) -> None:
    """A parameter given by name (``--set``, a profile): of a known node (or '**'), not one a
    launcher option owns, declared by the node; raises ``UsageError`` starting with ``where``."""
    from coquad_bringup.sensing import OWNED
    check_node(node, where)
    if (node, name) in OWNED_BY_OPTION:
        raise UsageError(f"{where}: {node}:{name}: use {OWNED_BY_OPTION[node, name]} "
                         "(the launcher sets this parameter from it)")
    if (node, name) in OWNED or (node == "**" and name in {n for _, n in OWNED}):
        raise UsageError(f"{where}: {node}:{name}: use --sensing (the launcher sets it)")
    schema.check_name(node, name, where)


def _load_file(path) -> dict[str, dict[str, Any]]:
    """Each node's parameters from ``--params``; unknown sections or names refused."""
    from coquad_model.params import flatten, node_parameters
    try:
        with open(path, encoding="utf-8") as f:
            doc = load_yaml(f) or {}
    except (OSError, yaml.YAMLError) as exc:
        first = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise UsageError(f"--params {path}: {first}") from None
    if not isinstance(doc, dict):
        raise UsageError(f"--params {path}: not a ROS 2 parameters file (a mapping of nodes)")
    for key, section in doc.items():
        node = str(key).split("/")[-1]
        if key != "/**" and node not in NODE_NAMES:
            raise UsageError(f"--params {path}: section {key!r} names no coquad node"
                             f"{did_you_mean(node, NODE_NAMES)}")
        if not isinstance(section, dict) or "ros__parameters" not in section:
            raise UsageError(f"--params {path}: section {key!r} has no ros__parameters")
        for name in flatten(section["ros__parameters"] or {}):
            schema.check_name("**" if key == "/**" else node, name, f"--params {path}")
    values = {n: node_parameters(doc, n) for n in NODE_NAMES}
    # an option's own parameter is replaced by the option, not merged: check it here, so a
    # wrong one is named rather than silently overridden
    from coquad_model.schema import check_value
    specs = schema.schemas()
    for node, name in OWNED_BY_OPTION:
        if name in values[node]:
            try:
                check_value(specs[node][name], values[node][name])
            except (ValueError, TypeError) as exc:
                raise UsageError(f"--params {path}: {node}: {exc}") from None
    return values


def typed_like(value, template):
    """``--set ...=500`` for a parameter the schema holds as 250.0: 500.0 (ROS 2 refuses an
    integer for a double parameter). Lists element-wise; anything else as given."""
    def like(v, t):
        is_int = isinstance(v, int) and not isinstance(v, bool)
        return float(v) if is_int and isinstance(t, float) else v
    if isinstance(value, list) and isinstance(template, list) and template:
        return [like(v, template[0]) for v in value]
    return like(value, template)


def _section_key(node: str) -> str:
    # '/**/name' matches the node in any namespace
    return node if node.startswith("/") else f"/**/{node}"


def _choice(option: str, given, file_value, default, choices) -> str:
    value = given if given is not None else (file_value if file_value is not None else default)
    if value not in choices:
        raise UsageError(f"{option} {value!r}: must be one of {', '.join(choices)}")
    return value


def build_overrides(args: LaunchRequest) -> Plan:
    """Check the parameters of a ``LaunchRequest`` (the file, the options, ``--set``, each
    node's schema) and make the plan's parameters; raises ``UsageError``."""
    from coquad_bringup import profiles
    from coquad_control import CONTROLLERS
    from coquad_guidance.missions import DEFAULT_DURATION_S, DEFAULT_MISSION, MISSIONS
    from coquad_model.params import line_layout_parameters
    from coquad_sim.config import MODES
    values = _load_file(args.params)
    flown = profiles.load_all(args.profiles)
    sets = [_parse_set(item) for item in args.node_sets()]
    for (node, name, _), item in zip(sets, args.sets):      # --sensing's own are not checked
        check_item(node, name, f"--set {item!r}")
    # the profiles in order, then --set: a later layer wins
    layers = [p.items() for p in flown] + [sets]
    scenario = _choice("--scenario", args.scenario, values["guidance"].get("mission"),
                       DEFAULT_MISSION, MISSIONS)
    controller = _choice("--controller", args.controller,
                         values["controller"].get("controller"), CONTROLLERS[0], CONTROLLERS)
    mode = _choice("--mode", args.mode, values["sim"].get("mode"), MODES[0], MODES)
    duration = args.duration_s if args.duration_s is not None else DEFAULT_DURATION_S[scenario]
    if not (math.isfinite(duration) and duration > 0):
        raise UsageError(f"--duration {duration:g}: must be a finite number of seconds > 0")
    shared: dict[str, Any] = {}
    vehicle = None
    if args.vehicle is not None:       # over --params, under --set (below)
        from coquad_bringup.vehicles import load
        vehicle = load(args.vehicle)
        shared.update(vehicle.parameters)
    if args.agents is not None:
        shared.update(line_layout_parameters(args.agents, values["sim"]))
    sections: dict[str, dict[str, Any]] = {
        "/**": shared,
        "sim": {"mode": mode, "duration_s": float(duration)},
        "controller": {"controller": controller, "lockstep": mode == "lockstep"},
        "guidance": {"mission": scenario},
        "estimator": {"lockstep": mode == "lockstep"},
    }
    _apply_layers(sections, layers)
    effective = {}
    for node in NODE_NAMES:
        merged = {**values[node], **sections["/**"], **sections.get(node, {})}
        schema.check_values(node, merged)
        effective[node] = merged
    _check_estimator_steps(args, effective["estimator"])
    n_agents = schema.n_agents(effective["sim"])
    return Plan(scenario, controller, mode, float(duration), n_agents, sections, effective,
                request=args, vehicle=vehicle, profiles=flown)


def _apply_layers(sections: dict[str, dict[str, Any]], layers) -> None:
    """Each layer's ``(node, name, value)`` into the overrides' sections, in order. Within a
    layer a node's own value wins over '**' (as in a parameters file); a later layer's '**'
    value also replaces what an earlier layer set for one node, so that it wins."""
    earlier: set[tuple[str, str]] = set()
    for layer in layers:
        for node, name, value in layer:
            if node == "**":
                for n, section in sections.items():
                    if (n, name) in earlier:
                        section.pop(name, None)
            sections.setdefault("/**" if node == "**" else node, {})[name] = \
                typed_like(value, schema.default_of(node, name))
        earlier |= {(node, name) for node, name, _ in layer if node != "**"}


def _check_estimator_steps(args: LaunchRequest, estimator: dict[str, Any]) -> None:
    """What the estimator would refuse at start, or wait for ever on: its timer on sim time;
    the sim's ``coquad/sensor_step`` from a plant that replaces the sim (it publishes none)."""
    sensing = args.sensing
    if sensing == "ideal" or "estimator" in args.without \
            or (args.only and "estimator" not in args.only):
        return
    if estimator.get("step_source") == "timer" and estimator.get("use_sim_time", True):
        raise UsageError("estimator: step_source timer steps on the system clock: set "
                         "--set '**:use_sim_time=false' (or estimator:use_sim_time=false)")
    if "sim" in args.without and estimator.get("step_source", "manifest") == "manifest":
        sources = "odometry (lockstep, every vehicle stamped alike) or timer (real time)" \
            if sensing == "odometry" else "imu"
        raise UsageError(f"--without sim --sensing {sensing}: the estimator would step on the "
                         "sim's coquad/sensor_step, which a replacing plant does not publish; "
                         f"set estimator:step_source to {sources}")

