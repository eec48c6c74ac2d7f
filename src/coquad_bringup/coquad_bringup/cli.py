"""The launcher's command line: options, their checks, per-node OS scheduling."""

from __future__ import annotations

import argparse
import math
import os
from pathlib import Path

from coquad_bringup import cpu_latency, scheduling, sensing
from coquad_bringup.config import default_params_file
from coquad_bringup.exits import EXIT_USAGE
from coquad_bringup.schema import number

# the recorder only listens: it yields to the others and stays on one CPU. Guidance has one
# step of slack only (docs/interfaces.md, "The step protocol"): lowering it too measured no
# faster and made its first reference late (docs/performance.md, fourth pass)
DEFAULT_PRIORITY = {"recorder": "nice:10"}
DEFAULT_CPUS = {"recorder": "last"}
#: the step's chain: state -> (estimate ->) command -> agent commands -> next state
CRITICAL_PATH = ("sim", "estimator", "controller", "allocator")
DESCRIPTION = "Launch the coquad graph: every node its own process, a flight record, a report."
#: the longest flight (simulated seconds) the launcher accepts: a day
MAX_DURATION_S = 86400.0


class _Parser(argparse.ArgumentParser):
    """Usage errors in one line, exit code 1 (the launcher's 2 means 'graph not connected')."""

    def error(self, message: str):
        self.exit(EXIT_USAGE, f"{self.prog}: {message}\n")


def parse_args(argv: list[str]) -> argparse.Namespace:
    from coquad_control import CONTROLLERS
    from coquad_guidance.missions import DEFAULT_DURATION_S, MISSIONS
    from coquad_sim.config import MODES

    p = _Parser(prog="coquad_launch", description=DESCRIPTION,
                formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    p.add_argument("--scenario", choices=MISSIONS, default=None,
                   help="mission (default: the guidance's 'mission' in --params, else "
                        f"{MISSIONS[0]})")
    p.add_argument("--controller", choices=CONTROLLERS, default=None,
                   help="controller (default: the controller's in --params, else "
                        f"{CONTROLLERS[0]})")
    p.add_argument("--mode", choices=MODES, default=None,
                   help=f"sim mode (default: the sim's in --params, else {MODES[0]})")
    p.add_argument("--duration", type=float, default=None,
                   help="simulated seconds to fly (default per mission: " + ", ".join(
                       f"{m} {s:g} s" for m, s in DEFAULT_DURATION_S.items()) + ")")
    p.add_argument("--out", type=Path, default=Path("runs") / "latest", help="run directory")
    p.add_argument("--params", type=Path, default=default_params_file(),
                   help="ROS 2 parameters YAML for all nodes")
    p.add_argument("--agents", type=int, default=None,
                   help="number of agents, evenly spaced along the beam (default: from --params)")
    p.add_argument("--domain-id", type=int, default=None, help="ROS_DOMAIN_ID for the graph")
    p.add_argument("--namespace", default="", help="run the whole graph under this namespace")
    p.add_argument("--without", action="append", default=[], metavar="NODE",
                   help="do not start NODE (a driver or another host provides it); repeatable")
    p.add_argument("--only", action="append", default=[], metavar="NODE",
                   help="start only these nodes (distributed runs); repeatable")
    p.add_argument("--set", action="append", default=[], metavar="NODE:NAME=VALUE",
                   help="override one parameter of one node (or '**'), e.g. sim:failsafe=hold")
    p.add_argument("--connect-timeout", type=float, default=60.0,
                   help="wall seconds to wait for the graph to connect")
    p.add_argument("--settle", type=float, default=1.0,
                   help="wall seconds the graph must stay connected before the start: DDS "
                        "matches endpoints shortly after discovery, and a message sent "
                        "before matching is lost")
    p.add_argument("--death-grace", type=float, default=3.0,
                   help="wall seconds the other nodes keep running after a node dies in "
                        "flight, so that the sim's watchdog and failsafe act (and are "
                        "recorded) before the graph is stopped")
    p.add_argument("--stall-timeout", type=float, default=30.0,
                   help="wall seconds without a state in flight before the launcher gives up "
                        "(exit 2)")
    p.add_argument("--no-report", action="store_true",
                   help="no figures: metrics.json, report.md and the verdict only")
    p.add_argument("--respawn", action="append", default=[], metavar="NODE",
                   help="start NODE again if it dies in flight (the lockstep loop resumes, "
                        "the failsafe interval is in the verdict); repeatable")
    p.add_argument("--max-respawns", type=int, default=3,
                   help="respawns of one node before its death ends the run")
    p.add_argument("--census-wait", type=float, default=1.0,
                   help="wall seconds of discovery before anything starts, to find another "
                        "graph's nodes on the same domain and namespace (counted from the "
                        "launcher's start: the input checks run meanwhile)")
    p.add_argument("--compare", action="store_true",
                   help="fly the mission with TLQR and PD and overlay the results")
    p.add_argument("--quiet", action="store_true", help="no progress lines")
    p.add_argument("--priority", action="append", default=argparse.SUPPRESS,
                   metavar="NODE=nice:N|fifo:P|default",
                   help="OS priority of one node's process: absolute niceness N (-20..19) or "
                        "SCHED_FIFO priority P (1..99, needs CAP_SYS_NICE); repeatable. "
                        "Default: " + _defaults_text(DEFAULT_PRIORITY)
                        + ", the others the launcher's")
    p.add_argument("--cpus", action="append", default=argparse.SUPPRESS,
                   metavar="NODE=LIST|first|last|all",
                   help="CPUs one node's process may run on (a taskset -c list, 'first', "
                        "'last' or 'all'); repeatable. Default: " + _defaults_text(DEFAULT_CPUS)
                        + ", the others all the launcher's: the recorder yields to and stays "
                        "out of the way of the graph on a machine with few cores")
    p.add_argument("--pin-chain", action="store_true",
                   help="lockstep: sim, estimator, controller and allocator on the first CPU "
                        "(a step's wake-ups stay on one CPU: faster for one graph on a few "
                        "cores, slower when several graphs share the host); --cpus still "
                        "overrides it per node")
    p.add_argument("--fifo", type=int, metavar="P", default=None,
                   help="real-time set-up: sim, estimator, controller and allocator on "
                        "SCHED_FIFO priority P, all on the first CPU (with the estimator: on "
                        "every CPU, one is too few for four) (needs CAP_SYS_NICE); "
                        "--priority and --cpus still override it per node")
    p.add_argument("--cpu-latency", type=int, metavar="US", default=None,
                   help="hold a CPU latency request of US microseconds (/dev/cpu_dma_latency, "
                        "Linux PM QoS) while the graph runs: 0 keeps idle CPUs polling, so "
                        "waking a node costs no exit to the hypervisor; part of the real-time "
                        "set-up (needs root)")
    sensing.add_option(p)
    args = p.parse_args(argv)
    sensing.apply(args, p.error)
    from coquad_ros.graph import NODE_NAMES
    for name in args.without + args.only + args.respawn:
        if name not in NODE_NAMES:
            p.error(f"unknown node {name!r}; nodes are {', '.join(NODE_NAMES)}")
    both = sorted(set(args.without) & set(args.only))
    if both:
        p.error(f"--without {both[0]} --only {both[0]}: a node cannot be both started and "
                "not started")
    if args.namespace:
        from rclpy.validate_namespace import validate_namespace
        try:
            validate_namespace("/" + args.namespace.strip("/"))
        except Exception as exc:  # noqa: BLE001 - rclpy's InvalidNamespaceException
            p.error(f"--namespace {args.namespace!r}: {str(exc).splitlines()[0]}")
    try:
        args.placement = placements(args, args.mode)   # again once the mode is known
    except ValueError as exc:
        p.error(str(exc))
    if args.cpu_latency is not None:
        why = "must be >= 0" if args.cpu_latency < 0 else cpu_latency.check_allowed()
        if why:
            p.error(f"--cpu-latency {number(args.cpu_latency)}: {why}")
    if args.agents is not None and args.agents < 2:
        p.error("--agents must be >= 2")
    if args.duration is not None and not (math.isfinite(args.duration)
                                          and 0 < args.duration <= MAX_DURATION_S):
        p.error(f"--duration {args.duration:g}: must be a finite number of seconds in "
                f"(0, {MAX_DURATION_S:g}]")
    if args.domain_id is not None and not 0 <= args.domain_id <= 232:
        p.error(f"--domain-id {number(args.domain_id)}: must be in 0..232")
    for name in ("connect_timeout", "settle", "death_grace", "stall_timeout", "census_wait"):
        v = getattr(args, name)
        if not (math.isfinite(v) and v >= 0):
            p.error(f"--{name.replace('_', '-')} {v:g}: must be a finite number >= 0")
    if args.params.is_dir():
        p.error(f"--params {args.params}: is a directory, not a parameters file")
    if not args.params.is_file():
        p.error(f"--params: no such file {args.params}")
    return args


def _defaults_text(defaults: dict) -> str:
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


def placements(args: argparse.Namespace, mode: str | None) -> dict:
    """The children's scheduling for a run in ``mode`` (None: not known yet, as if real time);
    ``--pin-chain`` counts in lockstep only."""
    from coquad_bringup.monitor import Monitor
    from coquad_ros.graph import NODE_NAMES
    return parse_placements(getattr(args, "priority", []), getattr(args, "cpus", []),
                            NODE_NAMES, args.fifo,
                            pin_chain=mode == "lockstep" and getattr(args, "pin_chain", False),
                            estimator="estimator" in Monitor.started(args))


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
        # measured (docs/performance.md): one CPU for the whole chain beats FIFO spread over
        # all of them, where the chain's wake-ups cross CPUs and meet the off-path nodes; not
        # with the estimator: four chain processes take about 3.5 ms of CPU per 4 ms period at
        # 250 Hz (one CPU: 59 and 75 % of the commands late; spread: 6 and 14 %,
        # src/coquad_estimation/README.md)
        for node in CRITICAL_PATH:
            prio[node], cpu[node] = f"fifo:{fifo}", "all" if estimator else "first"
    elif pin_chain:
        # a lockstep step runs one chain node at a time: on one CPU its wake-ups need no
        # cross-CPU IPI (one graph: RTF better in 11 of 11 alternating pairs, median +27 %;
        # three graphs at once: 0.50 against 0.68, every chain on the same CPU; so not the
        # default: docs/performance-sixth-pass.md). Not in real time: measured no better
        for node in CRITICAL_PATH:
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
