"""Per-node OS scheduling of the children: ``--priority``, ``--cpus``, ``--fifo``,
``--pin-chain`` over the launcher's defaults -> ``{node: scheduling.Placement}``."""

from __future__ import annotations

import os

from coquad_bringup import scheduling
from coquad_ros.graph import NODE_NAMES, STEP_CHAIN

# the recorder and the live view only listen: they yield to the others and stay on one CPU
# (docs/decisions/0013-live-view.md). Guidance has one step of slack only (docs/interfaces.md,
# "The step protocol"): lowered, its first reference can come late
# (docs/decisions/0007-cpu-placement.md)
DEFAULT_PRIORITY = {"recorder": "nice:10", "viz": "nice:10"}
DEFAULT_CPUS = {"recorder": "last", "viz": "last"}


def defaults_text(defaults: dict) -> str:
    return ", ".join(f"{k}={v}" for k, v in defaults.items())


def _node_items(option: str, items: list[str], nodes) -> dict:
    specs = {}
    for item in items:
        node, sep, spec = item.partition("=")
        if not sep or node not in nodes:
            raise ValueError(f"{option} {item!r}: expected NODE=VALUE, NODE one of "
                             f"{', '.join(nodes)}")
        specs[node] = spec
    return specs


def placements(request, mode: str | None) -> dict:
    """The children's scheduling of a ``LaunchRequest`` for a run in ``mode`` (None: not known
    yet, as if real time); ``--pin-chain`` counts in lockstep only."""
    return parse_placements(list(request.priority), list(request.cpus), NODE_NAMES,
                            request.fifo, pin_chain=mode == "lockstep" and request.pin_chain,
                            estimator="estimator" in request.started())


def parse_placements(priority: list[str], cpus: list[str], nodes,
                     fifo: int | None = None, pin_chain: bool = False,
                     estimator: bool = False) -> dict:
    """--priority, --cpus and --fifo over their defaults -> {node: scheduling.Placement},
    every field set (a child inherits nothing, whatever the launcher's own scheduling).
    ``pin_chain`` (--pin-chain, lockstep): the chain on the first CPU unless --fifo places
    it. ``estimator``: the estimator is on the chain (--fifo then leaves it every CPU)."""
    mine = scheduling.Placement(nice=os.getpriority(os.PRIO_PROCESS, 0),
                                cpus=frozenset(os.sched_getaffinity(0)))
    prio, cpu = dict(DEFAULT_PRIORITY), dict(DEFAULT_CPUS)
    if fifo is not None:
        # one CPU for the whole chain: spread over all of them its wake-ups cross CPUs and
        # meet the off-path nodes; not with the estimator: four chain processes need more
        # than one CPU per period (docs/decisions/0007-cpu-placement.md)
        for node in STEP_CHAIN:
            prio[node], cpu[node] = f"fifo:{fifo}", "all" if estimator else "first"
    elif pin_chain:
        # a lockstep step runs one chain node at a time: on one CPU its wake-ups need no
        # cross-CPU IPI; not the default, since several graphs on one host would share that
        # CPU, and not in real time (docs/decisions/0007-cpu-placement.md)
        for node in STEP_CHAIN:
            cpu[node] = "first"
    prio.update(_node_items("--priority", priority, nodes))
    cpu.update(_node_items("--cpus", cpus, nodes))
    result = {}
    for node in nodes:
        p = mine
        try:
            if prio.get(node, "default") != "default":
                p = scheduling.parse_priority(prio[node], p)
            if cpu.get(node, "all") != "all":
                p = scheduling.parse_cpus(cpu[node], p)
        except ValueError as exc:
            raise ValueError(f"{node}: {exc}") from None
        refused = scheduling.check_allowed(p)
        if refused:
            raise ValueError(f"{node}: {refused}")
        result[node] = p
    return result
