"""The launcher's planning API: a request (what the command line says) -> the plan of one run.

    from coquad_bringup.planning import LaunchRequest, UsageError, plan
    p = plan(LaunchRequest(scenario="circle", controller="pd", sets=("sim:seed=7",)))
    p.nodes, p.placement["sim"]         # the nodes to start, in order; their OS scheduling
    p.node_parameters["sim"]            # each node's effective parameters (file + options)
    p.overrides_yaml, p.environment     # the second parameters file; the children's env
    p.fastdds_profile_xml               # the run's own Fast DDS profile (None: installed's)

The command line (``cli.parse_args``) makes a ``LaunchRequest`` of its options, the campaign
(``coquad_campaign.case``) one of a case's launcher arguments (``cli.request_from_argv``).
A request's ``profiles`` give their parameters here (``build_overrides``, under ``sets``);
their launcher options are merged into the request's fields by the command line
(``profiles.apply_options``: an option given explicitly wins): a request made in code holds
the options it flies (``cli.request_from_argv(["--profile", "realtime"])`` merges them).
Every refusal is a ``UsageError`` with a one-line message: the command line's exit 1.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, replace
import math
from pathlib import Path

from coquad_bringup import config, cpu_latency, placement, profiles, sensing
from coquad_bringup.overrides import Plan, build_overrides
from coquad_bringup.schema import UsageError
from coquad_model.schema import number
from coquad_ros import topics
from coquad_ros.graph import NODE_NAMES, SENSING_PROFILES, START_ORDER, nodes_for, resolve

#: [s] the longest flight (simulated) the launcher accepts: a day
MAX_DURATION_S = 86400.0

__all__ = ["LaunchRequest", "Plan", "UsageError", "check_request", "environment", "plan"]


@dataclass(frozen=True)
class LaunchRequest:
    """One run as the launcher's options describe it (each field is the option of that name;
    None: the parameters file's value, else the launcher's default)."""

    scenario: str | None = None             # --scenario
    controller: str | None = None           # --controller
    mode: str | None = None                 # --mode
    duration_s: float | None = None         # --duration [s simulated]
    agents: int | None = None               # --agents
    vehicle: str | None = None              # --vehicle NAME|PATH (vehicles.py)
    params: Path = field(default_factory=config.default_params_file)   # --params
    sets: tuple[str, ...] = ()              # --set NODE:NAME=VALUE
    profiles: tuple[str, ...] = ()          # --profile NAME|PATH, in order (profiles.py)
    sensing: str = "ideal"                  # --sensing
    out: Path = Path("runs") / "latest"     # --out
    domain_id: int | None = None            # --domain-id
    namespace: str = ""                     # --namespace
    without: tuple[str, ...] = ()           # --without
    only: tuple[str, ...] = ()              # --only
    respawn: tuple[str, ...] = ()           # --respawn
    max_respawns: int = 3                   # --max-respawns
    connect_timeout_s: float = 60.0         # --connect-timeout [s wall]
    settle_s: float = 1.0                   # --settle [s wall]
    death_grace_s: float = 3.0              # --death-grace [s wall]
    stall_timeout_s: float = 30.0           # --stall-timeout [s wall]
    census_wait_s: float = 1.0              # --census-wait [s wall]
    figures: bool = True                    # not --no-report
    compare: bool = False                   # --compare
    quiet: bool = False                     # --quiet
    priority: tuple[str, ...] = ()          # --priority NODE=SPEC
    cpus: tuple[str, ...] = ()              # --cpus NODE=SPEC
    pin_chain: bool = False                 # --pin-chain
    fifo: int | None = None                 # --fifo P
    cpu_latency_us: int | None = None       # --cpu-latency US
    foxglove: int | None = None             # --foxglove [PORT]: the live view (viz node)

    @property
    def ros_namespace(self) -> str:
        """``--namespace`` as the nodes get it (``/team_a``; "" for none)."""
        ns = self.namespace.strip("/")
        return f"/{ns}" if ns else ""

    def started(self) -> frozenset[str]:
        """The nodes this launcher starts."""
        names = set(self.only) if self.only else set(nodes_for(self.sensing))
        if self.foxglove is not None:
            names.add("viz")
        return frozenset(names - set(self.without))

    def elsewhere(self) -> frozenset[str]:
        """The nodes the run expects from another host or a driver."""
        return frozenset(set(nodes_for(self.sensing)) - self.started())

    def node_sets(self) -> tuple[str, ...]:
        """``sets`` and what ``--sensing`` sets (the profile of the sim, the estimator and the
        view), after the view's port of ``--foxglove`` (a ``--set viz:port`` wins)."""
        port = () if self.foxglove is None else (f"viz:port={self.foxglove}",)
        return port + self.sets + sensing.profile_sets(self.sensing)


#: the request's wall-clock durations [s]: field -> what it bounds (the option's help); the
#: option is the field's name without ``_s`` (``connect_timeout_s``: ``--connect-timeout``)
WALL_SECONDS = {
    "connect_timeout_s": "wall seconds to wait for the graph to connect",
    "settle_s": "wall seconds the graph must stay connected before the start: DDS matches "
                "endpoints shortly after discovery, and a message sent before matching is lost",
    "death_grace_s": "wall seconds the other nodes keep running after a node dies in flight, "
                     "so that the sim's watchdog and failsafe act (and are recorded) before the "
                     "graph is stopped",
    "stall_timeout_s": "wall seconds without a state in flight before the launcher gives up "
                       "(exit 2)",
    "census_wait_s": "wall seconds of discovery before anything starts, to find another "
                     "graph's nodes on the same domain and namespace (counted from the "
                     "launcher's start: the input checks run meanwhile)",
}


def wall_option(name: str) -> str:
    """The command-line option of the ``WALL_SECONDS`` field ``name``."""
    return "--" + name.removesuffix("_s").replace("_", "-")


def _field_default(name: str):
    f = LaunchRequest.__dataclass_fields__[name]
    return f.default_factory() if callable(f.default_factory) else f.default


#: what ``LaunchRequest()`` says when nothing is given (the command line's defaults)
DEFAULTS = {name: _field_default(name) for name in LaunchRequest.__dataclass_fields__}


def check_request(r: LaunchRequest) -> None:
    """What the command line refuses before anything else; raises ``UsageError``. ``plan``
    checks the parameters on top (the file, ``--set``, each node's schema)."""
    if r.sensing not in SENSING_PROFILES:
        raise UsageError(f"--sensing {r.sensing!r}: must be one of {', '.join(SENSING_PROFILES)}")
    why = sensing.owned_set(r.sets)
    if why:
        raise UsageError(why)
    profiles.load_all(r.profiles)
    for name in (*r.without, *r.only, *r.respawn):
        if name not in NODE_NAMES:
            raise UsageError(f"unknown node {name!r}; nodes are {', '.join(NODE_NAMES)}")
    both = sorted(set(r.without) & set(r.only))
    if both:
        raise UsageError(f"--without {both[0]} --only {both[0]}: a node cannot be both started "
                         "and not started")
    if r.namespace:
        from rclpy.validate_namespace import validate_namespace
        try:
            validate_namespace(r.ros_namespace)
        except Exception as exc:  # noqa: BLE001 - rclpy's InvalidNamespaceException
            raise UsageError(f"--namespace {r.namespace!r}: {str(exc).splitlines()[0]}") \
                from None
    try:
        placement.placements(r, r.mode)     # again once the mode is known
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    if r.cpu_latency_us is not None:
        why = "must be >= 0" if r.cpu_latency_us < 0 else cpu_latency.check_allowed()
        if why:
            raise UsageError(f"--cpu-latency {number(r.cpu_latency_us)}: {why}")
    if r.foxglove is not None and not 0 <= r.foxglove <= 65535:
        raise UsageError(f"--foxglove {number(r.foxglove)}: a TCP port, 0..65535")
    if r.agents is not None and r.agents < 2:
        raise UsageError("--agents must be >= 2")
    if r.vehicle is not None:
        if r.agents is not None:
            raise UsageError(f"--agents {r.agents} --vehicle {r.vehicle}: the vehicle file "
                             "places the agents, --agents lays them along the beam; choose one")
        from coquad_bringup import vehicles
        vehicles.resolve(r.vehicle)
    if r.duration_s is not None and not (math.isfinite(r.duration_s)
                                         and 0 < r.duration_s <= MAX_DURATION_S):
        raise UsageError(f"--duration {r.duration_s:g}: must be a finite number of seconds in "
                         f"(0, {MAX_DURATION_S:g}]")
    if r.domain_id is not None and not 0 <= r.domain_id <= 232:
        raise UsageError(f"--domain-id {number(r.domain_id)}: must be in 0..232")
    for name in WALL_SECONDS:
        v = getattr(r, name)
        if not (math.isfinite(v) and v >= 0):
            raise UsageError(f"{wall_option(name)} {v:g}: must be a finite number >= 0")
    if Path(r.params).is_dir():
        raise UsageError(f"--params {r.params}: is a directory, not a parameters file")
    if not Path(r.params).is_file():
        raise UsageError(f"--params: no such file {r.params}")


def environment(r: LaunchRequest, base: Mapping[str, str]) -> dict[str, str]:
    """The children's environment: ``base`` with coquad's Fast DDS profile (unless ``base``
    names one), the domain, localhost discovery (unless set), unbuffered output and Python's
    fault handler (a node killed by a fault in native code leaves its stacks in its log)."""
    env = dict(base)
    config.middleware_environment(env)
    if r.domain_id is not None:
        env["ROS_DOMAIN_ID"] = str(r.domain_id)
    env.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    env["PYTHONUNBUFFERED"] = "1"
    env.setdefault("PYTHONFAULTHANDLER", "1")
    return env


def domain_of(env: Mapping[str, str]) -> int | None:
    """The ROS domain an environment puts the graph on (None: rmw's default)."""
    return int(env["ROS_DOMAIN_ID"]) if env.get("ROS_DOMAIN_ID") else None


def plan(r: LaunchRequest, base_environment: Mapping[str, str] | None = None) -> Plan:
    """Check every input of ``r`` and make its plan; raises ``UsageError``.
    ``base_environment``: what the children inherit (default: this process's)."""
    import os
    check_request(r)
    p = build_overrides(r)
    try:
        where = placement.placements(r, p.mode)
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    started = r.started()
    env = environment(r, os.environ if base_environment is None else base_environment)
    in_effect = config.middleware_environment(env)
    own = config.run_fastdds_profile(
        in_effect, [resolve(topics.agent_status(j), r.ros_namespace)
                    for j in range(1, p.n_agents + 1)])
    if own is not None:
        # every variable that names the installed file: Fast DDS reads the first one set
        for name in config.FASTDDS_PROFILE_VARIABLES:
            if env.get(name) == in_effect:
                env[name] = str(r.out.resolve() / config.RUN_FASTDDS_PROFILE)
    return replace(p, request=r, nodes=tuple(n for n in START_ORDER if n in started),
                   placement=where, environment=env, fastdds_profile_xml=own)
