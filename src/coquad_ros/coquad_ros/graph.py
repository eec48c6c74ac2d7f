"""The graph contract as data: nodes, topics, types, QoS, who publishes and who subscribes.

The same facts as the tables of docs/interfaces.md (test/test_contract_doc.py checks the
document against this module, test/test_contract_live.py the running graph against both).
The launcher uses it to know when the graph is connected.
"""

from __future__ import annotations

from dataclasses import dataclass

from coquad_model.sensing import ESTIMATED_PROFILES, SENSING_PROFILES
from coquad_ros import topics

#: what a node's death means to the flight (``NodeSpec.on_death``), read by the sim (its
#: ``coquad/node_event`` service) and the launcher (bringup README, "When a node dies"):
#: the plant is gone: nothing flies on, the run ends at once (no death grace)
END_RUN = "end_run"
#: the command path is dead (a node between the state and the agents' commands): the sim
#: flies every agent's failsafe, stepping at real time, until the launcher says the node is
#: back (respawned); commands that still arrive meanwhile come from a path without it and are
#: not applied
FAILSAFE = "failsafe"
#: nothing in flight waits for it: the sim flies on (unrecorded, for the recorder)
FLY_ON = "fly_on"
ON_DEATH = (END_RUN, FAILSAFE, FLY_ON)


@dataclass(frozen=True)
class NodeSpec:
    """One node role of the graph and its facts: the one table of them (``NODES``).

    ``on_death``: what its death in flight means (``ON_DEATH``).
    ``command_path``: between the state and the agents' commands (guidance's reference,
    the controller's command, the allocator's agent commands): while one is dead in flight,
    the sim flies its failsafe for every agent instead of waiting for their commands.
    ``step_chain``: on the lockstep step's critical path, state -> (estimate ->) command ->
    agent commands -> next state (guidance has one step of slack: docs/interfaces.md, "The
    step protocol"); the launcher's real-time set-up places these. ``sensing``: the
    ``--sensing`` profiles the node runs in (None: every one). ``vehicle``: it declares the
    vehicle parameters (``vehicle.*``) and builds its model from them at start. ``start_rank``:
    the launcher starts the nodes in increasing rank (the recorder first: the sim refuses to
    start while a recorder it sees lacks a per-step topic, and a recorder started later would
    miss the first steps). ``parameters``: ``module:NAME`` of the node's parameter schema (a
    sequence of ``coquad_model.params.ParameterSpec``), '' for none. ``observer``: it only
    watches the graph (a live view): started only when asked for (``nodes_for``), nothing
    waits for it (not the launcher's readiness, not a step), and it reads best effort
    (``coquad_ros.qos.VIEW``), so no writer waits for it either.
    """

    name: str
    package: str
    executable: str
    on_death: str               # one of ON_DEATH
    command_path: bool = False
    step_chain: bool = False
    sensing: tuple[str, ...] | None = None
    vehicle: bool = False
    start_rank: int = 0
    parameters: str = ""
    observer: bool = False

    def __post_init__(self) -> None:
        if self.on_death not in ON_DEATH:
            raise ValueError(f"{self.name}: on_death must be one of {ON_DEATH}")


@dataclass(frozen=True)
class TopicSpec:
    """One topic of the contract. ``subscribers``: the nodes that always read it (the
    launcher's readiness waits for them); ``optional_subscribers``: nodes that read it only
    when a setting asks (the allocator's state with ``faults.detect``), not waited for (a
    late one still gets the transient-local history of a CONTROL topic)."""

    name: str                   # relative (or absolute for /clock)
    type: str                   # pkg/msg/Type
    qos: str                    # name of the profile in coquad_ros.qos
    publishers: tuple[str, ...]
    subscribers: tuple[str, ...]
    optional_subscribers: tuple[str, ...] = ()


@dataclass(frozen=True)
class ServiceSpec:
    name: str
    type: str
    server: str


NODES = (
    NodeSpec("sim", "coquad_sim", "sim", END_RUN, step_chain=True, vehicle=True,
             start_rank=1, parameters="coquad_sim.config:SIM_NODE_PARAMETERS"),
    # guidance: the controller would fly on to its last reference, unseen by anyone
    NodeSpec("guidance", "coquad_guidance", "guidance", FAILSAFE, command_path=True,
             start_rank=5, parameters="coquad_guidance.params:GUIDANCE_PARAMETERS"),
    NodeSpec("controller", "coquad_control", "controller", FAILSAFE, command_path=True,
             step_chain=True, vehicle=True, start_rank=4,
             parameters="coquad_control.params:CONTROLLER_NODE_PARAMETERS"),
    NodeSpec("allocator", "coquad_control", "allocator", FAILSAFE, command_path=True,
             step_chain=True, vehicle=True, start_rank=3,
             parameters="coquad_control.params:ALLOCATOR_NODE_PARAMETERS"),
    NodeSpec("recorder", "coquad_tools", "recorder", FLY_ON, start_rank=0),
    # estimator: the state source (coquad/state) is gone
    NodeSpec("estimator", "coquad_estimation", "estimator", FAILSAFE, step_chain=True,
             sensing=ESTIMATED_PROFILES, vehicle=True, start_rank=2,
             parameters="coquad_estimation.params:ESTIMATOR_NODE_PARAMETERS"),
    # viz: the live view (Foxglove WebSocket); the vehicle parameters say how many agents
    NodeSpec("viz", "coquad_viz", "viz", FLY_ON, vehicle=True, start_rank=6,
             parameters="coquad_viz.params:VIZ_NODE_PARAMETERS", observer=True),
)
NODE_NAMES = tuple(n.name for n in NODES)
ROLES = {n.name: n for n in NODES}
#: the nodes between the state and the agents' commands (``NodeSpec.command_path``)
COMMAND_PATH = tuple(n.name for n in NODES if n.command_path)
#: the lockstep step's critical path (``NodeSpec.step_chain``)
STEP_CHAIN = tuple(n.name for n in NODES if n.step_chain)
#: every node in the order the launcher starts them (``NodeSpec.start_rank``)
START_ORDER = tuple(n.name for n in sorted(NODES, key=lambda n: n.start_rank))
#: the nodes that only watch (``NodeSpec.observer``)
OBSERVERS = tuple(n.name for n in NODES if n.observer)


def on_death(name: str) -> str | None:
    """What the death of node ``name`` means (``ON_DEATH``), None for a node not planned."""
    return n.on_death if (n := ROLES.get(name)) is not None else None


def nodes_for(sensing: str = "ideal", observers: bool = False) -> tuple[str, ...]:
    """Names of the nodes of the graph for a sensing profile; ``observers``: with the
    observers (``OBSERVERS``: only when asked for)."""
    return tuple(n.name for n in NODES if (n.sensing is None or sensing in n.sensing)
                 and (observers or not n.observer))


def _sensing_specs(n_agents: int, sensing: str) -> tuple[TopicSpec, ...]:
    from coquad_ros.sensor_messages import sensor_topics
    fixed = (
        TopicSpec(topics.GROUND_TRUTH, "coquad_interfaces/msg/SystemState", "CONTROL",
                  ("sim",), ("recorder",)),
        TopicSpec(topics.SENSOR_STEP, "coquad_interfaces/msg/SensorStep", "CONTROL",
                  ("sim",), ("estimator", "recorder")),
    )
    return fixed + tuple(
        TopicSpec(t.name, t.channel.type_name, "CONTROL", ("sim",), ("estimator", "recorder"))
        for t in sensor_topics(sensing, n_agents))


def topic_specs(n_agents: int, sensing: str = "ideal") -> tuple[TopicSpec, ...]:
    """Every topic of the graph for ``n_agents`` agents (agent topics expanded) and the
    sensing profile (``SENSING_PROFILES``; ideal: the graph without estimator)."""
    if sensing not in SENSING_PROFILES:
        raise ValueError(f"sensing: must be one of {SENSING_PROFILES}, got {sensing!r}")
    ideal = sensing == "ideal"
    fixed = (
        # no reader in the graph: the nodes' clocks follow their inputs' stamps
        # (coquad_ros.step_clock), the recorder's the states'; published for ROS tools
        TopicSpec(topics.CLOCK, "rosgraph_msgs/msg/Clock", "CLOCK", ("sim",), ()),
        # the allocator reads the state only for its residual detector (faults.detect)
        TopicSpec(topics.STATE, "coquad_interfaces/msg/SystemState", "CONTROL",
                  ("sim",) if ideal else ("estimator",),
                  ("guidance", "controller", "recorder"), ("allocator",)),
        TopicSpec(topics.ODOMETRY, "nav_msgs/msg/Odometry", "TELEMETRY", ("sim",),
                  ("recorder",)),
        TopicSpec(topics.MARKERS, "visualization_msgs/msg/MarkerArray", "TELEMETRY", ("sim",),
                  ("recorder",)),
        TopicSpec(topics.REFERENCE, "coquad_interfaces/msg/AttitudeReference", "CONTROL",
                  ("guidance",), ("controller", "recorder")),
        TopicSpec(topics.POSITION_REFERENCE, "coquad_interfaces/msg/PositionReference",
                  "TELEMETRY", ("guidance",), ("recorder",)),
        TopicSpec(topics.REFERENCE_MARKERS, "visualization_msgs/msg/MarkerArray", "TELEMETRY",
                  ("guidance",), ("recorder",)),
        TopicSpec(topics.GOAL, "geometry_msgs/msg/PointStamped", "GOAL", (), ("guidance",)),
        TopicSpec(topics.SYSTEM_COMMAND, "coquad_interfaces/msg/SystemCommand", "CONTROL",
                  ("controller",), ("allocator", "recorder")),
        TopicSpec(topics.TRACKING_ERROR, "coquad_interfaces/msg/TrackingError", "TELEMETRY",
                  ("controller",), ("recorder",)),
        TopicSpec(topics.DIAGNOSTICS, "diagnostic_msgs/msg/DiagnosticArray", "TELEMETRY",
                  ("sim", "guidance", "controller", "allocator")
                  + (() if ideal else ("estimator",)) + OBSERVERS, ("recorder",)),
        TopicSpec(topics.RECORD_PROGRESS, "coquad_interfaces/msg/RecordProgress", "CONTROL",
                  ("recorder",), ("sim", "recorder")),
        TopicSpec(topics.WIND, "geometry_msgs/msg/Vector3Stamped", "TELEMETRY", ("sim",),
                  ("recorder",)),
    )
    # the odometry profile's estimator carries each sample to the step through the commands
    command_readers = ("sim", "recorder") + (("estimator",) if sensing == "odometry" else ())
    agents = tuple(
        TopicSpec(topics.agent_command(j), topics.AGENT_COMMAND_TYPE, "CONTROL",
                  ("allocator",), command_readers)
        for j in range(1, n_agents + 1))
    # the sim reports each agent as its driver would; a PX4 bridge replacing the sim (its
    # agent's driver) takes the role as agent_j/odometry's (coquad_ros.writers)
    agents += tuple(
        TopicSpec(topics.agent_status(j), topics.AGENT_STATUS_TYPE, "AGENT_STATUS", ("sim",),
                  ("allocator", "recorder"))
        for j in range(1, n_agents + 1))
    return fixed + agents + (() if ideal else _sensing_specs(n_agents, sensing))


#: topics with one message per step, each message carrying its ``step`` after the header
STEP_TOPICS = (topics.STATE, topics.REFERENCE, topics.POSITION_REFERENCE,
               topics.SYSTEM_COMMAND, topics.TRACKING_ERROR)
#: topics with one message per step and no step field: their stamp (t_k) says how far they are
STAMPED_STEP_TOPICS = (topics.ODOMETRY,)
#: agent command topics (``agent_j/cmd``): per step, with its step
AGENT_COMMAND_PATTERN = topics.agent_topic_pattern("cmd")
#: agent status topics (``agent_j/status``): on change and at the driver's heartbeat
AGENT_STATUS_PATTERN = topics.agent_topic_pattern("status")


SERVICES = (
    ServiceSpec(topics.START, "std_srvs/srv/Trigger", "sim"),
    ServiceSpec(topics.SET_GOAL, "coquad_interfaces/srv/SetGoal", "guidance"),
    ServiceSpec(topics.NODE_EVENT, "coquad_interfaces/srv/NodeEvent", "sim"),
)


def resolve(name: str, namespace: str = "") -> str:
    """Fully qualified name of a relative topic under ``namespace`` ('' or '/ns')."""
    if name.startswith("/"):
        return name
    ns = namespace.rstrip("/")
    if ns and not ns.startswith("/"):
        ns = "/" + ns
    return f"{ns}/{name}"
