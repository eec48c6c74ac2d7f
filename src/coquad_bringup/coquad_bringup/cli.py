"""The launcher's command line: its options -> a ``planning.LaunchRequest``, checked.

``parse_args`` is the command line's (a usage error: one line, exit 1); ``request_from_argv``
the same for code that holds launcher arguments (a campaign's case): it raises ``UsageError``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from coquad_bringup import profiles, sensing
from coquad_bringup.exits import EXIT_USAGE
from coquad_bringup.placement import DEFAULT_CPUS, DEFAULT_PRIORITY, defaults_text
from coquad_bringup.planning import (
    DEFAULTS,
    WALL_SECONDS,
    LaunchRequest,
    UsageError,
    check_request,
    wall_option,
)

DESCRIPTION = "Launch the coquad graph: every node its own process, a flight record, a report."


class _Parser(argparse.ArgumentParser):
    """Usage errors in one line, exit code 1 (the launcher's 2 means 'graph not connected');
    ``raising``: a ``UsageError`` instead."""

    def __init__(self, *args, raising: bool = False, **kwargs):
        super().__init__(*args, **kwargs)
        self.raising = raising

    def error(self, message: str):
        if self.raising:
            raise UsageError(message)
        self.exit(EXIT_USAGE, f"{self.prog}: {message}\n")


def parse_args(argv: list[str]) -> LaunchRequest:
    """The request of the command line's arguments; a usage error exits (code 1)."""
    p = _parser()
    a = p.parse_args(argv)
    try:
        request = _request(a)
        check_request(request)
    except UsageError as exc:
        p.error(str(exc))
    return request


def request_from_argv(argv: list[str]) -> LaunchRequest:
    """The request of launcher arguments, checked as ``parse_args`` checks them; raises
    ``UsageError`` with the command line's message (``--help`` still prints and exits)."""
    request = _request(_parser(raising=True).parse_args(list(argv)))
    check_request(request)
    return request


def _request(a: argparse.Namespace) -> LaunchRequest:
    """The request of the parsed options; the profiles' options where none was given."""
    # None or empty: not on the command line (a profile's option may take its place)
    given = profiles.apply_options(
        {"mode": a.mode, "sensing": a.sensing, "fifo": a.fifo, "cpu_latency_us": a.cpu_latency,
         "pin_chain": a.pin_chain, "without": tuple(a.without)}, a.profile)
    return LaunchRequest(
        scenario=a.scenario, controller=a.controller, duration_s=a.duration,
        agents=a.agents, vehicle=a.vehicle, params=a.params, sets=tuple(a.set),
        profiles=tuple(a.profile), out=a.out,
        domain_id=a.domain_id, namespace=a.namespace,
        only=tuple(a.only), respawn=tuple(a.respawn), max_respawns=a.max_respawns,
        **{name: getattr(a, name) for name in WALL_SECONDS}, figures=not a.no_report,
        compare=a.compare, quiet=a.quiet, priority=tuple(getattr(a, "priority", ())),
        cpus=tuple(getattr(a, "cpus", ())), foxglove=a.foxglove,
        **{**given, "sensing": given["sensing"] or DEFAULTS["sensing"],
           "pin_chain": bool(given["pin_chain"])})


def _vehicle_names() -> tuple[str, ...]:
    from coquad_bringup import vehicles
    return vehicles.names()


def _parser(raising: bool = False) -> _Parser:
    from coquad_control import CONTROLLERS
    from coquad_guidance.missions import DEFAULT_DURATION_S, MISSIONS
    from coquad_sim.config import MODES
    from coquad_viz.params import DEFAULT_PORT

    d = DEFAULTS
    p = _Parser(prog="coquad_launch", description=DESCRIPTION, raising=raising,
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
    p.add_argument("--out", type=Path, default=d["out"], help="run directory")
    p.add_argument("--params", type=Path, default=d["params"],
                   help="ROS 2 parameters YAML for all nodes")
    p.add_argument("--agents", type=int, default=None,
                   help="number of agents, evenly spaced along the beam (default: from --params)")
    p.add_argument("--vehicle", default=None, metavar="NAME|PATH",
                   help="the vehicle: a shipped vehicle file (" + ", ".join(_vehicle_names())
                        + "; beam2 is the paper's, what --params says by default) or the "
                        "path of one (vehicle.* parameters, over --params, under --set)")
    p.add_argument("--domain-id", type=int, default=None, help="ROS_DOMAIN_ID for the graph")
    p.add_argument("--namespace", default="", help="run the whole graph under this namespace")
    p.add_argument("--without", action="append", default=[], metavar="NODE",
                   help="do not start NODE (a driver or another host provides it); repeatable")
    p.add_argument("--only", action="append", default=[], metavar="NODE",
                   help="start only these nodes (distributed runs); repeatable")
    p.add_argument("--set", action="append", default=[], metavar="NODE:NAME=VALUE",
                   help="override one parameter of one node (or '**'), e.g. sim:failsafe=hold")
    p.add_argument("--profile", action="append", default=[], metavar="NAME|PATH",
                   help="fly a documented form: a shipped profile (" + ", ".join(
                       profiles.names()) + ") or the path of one (parameters and launcher "
                       "options); repeatable, a later one wins; over --params and --vehicle, "
                       "under --set and the options given here")
    for name, text in WALL_SECONDS.items():
        option = wall_option(name)
        p.add_argument(option, type=float, default=d[name], help=text, dest=name,
                       metavar=option[2:].upper().replace("-", "_"))
    p.add_argument("--no-report", action="store_true",
                   help="no figures: metrics.json, report.md and the verdict only")
    p.add_argument("--respawn", action="append", default=[], metavar="NODE",
                   help="start NODE again if it dies in flight (the lockstep loop resumes, "
                        "the failsafe interval is in the verdict); repeatable")
    p.add_argument("--max-respawns", type=int, default=d["max_respawns"],
                   help="respawns of one node before its death ends the run")
    p.add_argument("--compare", action="store_true",
                   help="fly the mission with TLQR and PD and overlay the results")
    p.add_argument("--quiet", action="store_true", help="no progress lines")
    p.add_argument("--priority", action="append", default=argparse.SUPPRESS,
                   metavar="NODE=nice:N|fifo:P|default",
                   help="OS priority of one node's process: absolute niceness N (-20..19) or "
                        "SCHED_FIFO priority P (1..99, needs CAP_SYS_NICE); repeatable. "
                        "Default: " + defaults_text(DEFAULT_PRIORITY)
                        + ", the others the launcher's")
    p.add_argument("--cpus", action="append", default=argparse.SUPPRESS,
                   metavar="NODE=LIST|first|last|all",
                   help="CPUs one node's process may run on (a taskset -c list, 'first', "
                        "'last' or 'all'); repeatable. Default: " + defaults_text(DEFAULT_CPUS)
                        + ", the others all the launcher's: the recorder yields to and stays "
                        "out of the way of the graph on a machine with few cores")
    p.add_argument("--pin-chain", action="store_true", default=None,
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
    p.add_argument("--foxglove", type=int, nargs="?", const=DEFAULT_PORT, default=None,
                   metavar="PORT",
                   help="the live view: a Foxglove WebSocket server on 127.0.0.1:PORT "
                        f"(default {DEFAULT_PORT}; open ws://localhost:PORT in Foxglove or "
                        "Lichtblick, layout share/coquad_viz/layouts/coquad.json; another "
                        "address: --set viz:host=ADDRESS)")
    sensing.add_option(p)
    return p
