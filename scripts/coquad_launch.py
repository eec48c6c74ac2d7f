#!/usr/bin/env python3
"""Launch the coquad graph: every node its own process, a flight record, a mission report.

    coquad_launch.py --scenario setpoint --controller tlqr --mode lockstep --out runs/demo

The launcher starts the nodes (sim, guidance, controller, allocator, recorder) with one
parameters file, waits until every expected publisher and subscriber of the contract
(docs/interfaces.md) is discovered, starts the mission (``coquad/start``), shows progress,
and stops everything at the end or on Ctrl-C: SIGINT, then SIGTERM, then SIGKILL. Children
die with the launcher even when it is killed (PR_SET_PDEATHSIG). If a node dies, the
launcher names it, keeps its log, lets the others run ``--death-grace`` s more if in flight
(the sim's failsafe acts) and exits non-zero. Then it writes the report.

Exit codes: 0 mission flown; 1 bad usage or setup; 2 graph never connected (or lost);
3 a node died; 4 interrupted; 5 the report failed.
"""

from __future__ import annotations

import argparse
import ctypes
import json
import math
import os
from pathlib import Path
import signal
import subprocess
import sys
import threading
import time

import yaml

from coquad_tools import scheduling

ROOT = Path(__file__).resolve().parents[1]
DEFAULT_PARAMS = ROOT / "config" / "coquad.yaml"
SCRIPTS = Path(__file__).resolve().parent
STOP_TIMEOUTS_S = (8.0, 3.0)        # SIGINT -> SIGTERM, SIGTERM -> SIGKILL
PROGRESS_PERIOD_S = 2.0
POLL_S = 0.1                        # flight loop: children and the newest state
WAIT_REPORT_PERIOD_S = 5.0

# the recorder only listens: it yields to the others and stays on one CPU. Guidance has one
# step of slack only (docs/interfaces.md, "The step protocol"): lowering it too measured no
# faster and made its first reference late (docs/performance.md, fourth pass)
DEFAULT_PRIORITY = {"recorder": "nice:10"}
DEFAULT_CPUS = {"recorder": "last"}
CRITICAL_PATH = ("sim", "controller", "allocator")

EXIT_OK, EXIT_USAGE, EXIT_CONNECT, EXIT_NODE_DIED, EXIT_INTERRUPTED, EXIT_REPORT = range(6)


def parse_args(argv: list[str]) -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    p.add_argument("--scenario", choices=("setpoint", "circle", "waypoints"), default="setpoint")
    p.add_argument("--controller", choices=("tlqr", "pd"), default="tlqr")
    p.add_argument("--mode", choices=("lockstep", "realtime"), default="lockstep")
    p.add_argument("--duration", type=float, default=None,
                   help="simulated seconds to fly (default: per scenario, 40 s set-point, "
                        "110 s circle, 60 s waypoints)")
    p.add_argument("--out", type=Path, default=ROOT / "runs" / "latest", help="run directory")
    p.add_argument("--params", type=Path, default=DEFAULT_PARAMS,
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
    p.add_argument("--no-report", action="store_true", help="do not write the report")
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
    p.add_argument("--fifo", type=int, metavar="P", default=None,
                   help="real-time set-up: sim, controller and allocator on SCHED_FIFO "
                        "priority P, all three on the first CPU (needs CAP_SYS_NICE); "
                        "--priority and --cpus still override it per node")
    args = p.parse_args(argv)
    from coquad_ros.graph import NODE_NAMES
    for name in args.without + args.only:
        if name not in NODE_NAMES:
            p.error(f"unknown node {name!r}; nodes are {', '.join(NODE_NAMES)}")
    try:
        args.placement = parse_placements(getattr(args, "priority", []),
                                          getattr(args, "cpus", []), NODE_NAMES, args.fifo)
    except ValueError as exc:
        p.error(str(exc))
    if args.agents is not None and args.agents < 2:
        p.error("--agents must be >= 2")
    if args.duration is None:
        args.duration = {"setpoint": 40.0, "circle": 110.0, "waypoints": 60.0}[args.scenario]
    if not args.duration > 0:
        p.error("--duration must be > 0")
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


def parse_placements(priority: list[str], cpus: list[str], nodes,
                     fifo: int | None = None) -> dict:
    """--priority, --cpus and --fifo over their defaults -> {node: scheduling.Placement},
    every field set (a child inherits nothing, whatever the launcher's own scheduling)."""
    mine = scheduling.Placement(nice=os.getpriority(os.PRIO_PROCESS, 0),
                                cpus=frozenset(os.sched_getaffinity(0)))
    prio, cpu = dict(DEFAULT_PRIORITY), dict(DEFAULT_CPUS)
    if fifo is not None:
        # measured (docs/performance.md): one CPU for the whole chain beats FIFO spread over
        # all of them, where the chain's wake-ups cross CPUs and meet the off-path nodes
        for node in CRITICAL_PATH:
            prio[node], cpu[node] = f"fifo:{fifo}", "first"
    prio.update(_node_items("--priority", priority, nodes))
    cpu.update(_node_items("--cpus", cpus, nodes))
    placements = {}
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
        placements[node] = p
    return placements


# --------------------------------------------------------------------------- parameters
def parse_value(text: str):
    """A --set value as YAML (numbers, lists, booleans, strings)."""
    return yaml.safe_load(text)


def write_overrides(args: argparse.Namespace, path: Path) -> dict:
    """Parameters the launcher's options fix, as a second parameters file (it wins)."""
    from coquad_model.params import load_node_parameters
    from coquad_model.vehicle import line_layout

    shared: dict = {}
    if args.agents is not None:
        spacing = 1.0
        layout = line_layout(args.agents, spacing_m=spacing)
        shared["vehicle.agent_x_m"] = [a.position_m[0] for a in layout]
        shared["vehicle.agent_y_m"] = [a.position_m[1] for a in layout]
        shared["vehicle.agent_z_m"] = [a.position_m[2] for a in layout]
        shared["vehicle.agent_yaw_rad"] = [0.0] * args.agents
        length = load_node_parameters(args.params, "sim").get("vehicle.payload.length_m", 1.5)
        shared["vehicle.payload.length_m"] = max(float(length), spacing * args.agents)
    sections = {
        "/**": shared,
        "sim": {"mode": args.mode, "duration_s": float(args.duration)},
        "controller": {"controller": args.controller},
        "guidance": {"mission": args.scenario},
    }
    for item in args.set:
        try:
            node, rest = item.split(":", 1)
            name, value = rest.split("=", 1)
        except ValueError:
            raise SystemExit(f"--set {item!r}: expected NODE:NAME=VALUE") from None
        value = _typed_like(parse_value(value), _file_value(args.params, node, name))
        sections.setdefault(node if node != "**" else "/**", {})[name] = value
    doc = {_section_key(k): {"ros__parameters": v} for k, v in sections.items() if v}
    path.write_text(yaml.safe_dump(doc, sort_keys=False))
    return sections


def _file_value(params: Path, node: str, name: str):
    """The value ``--params`` gives parameter ``name`` of ``node`` (any node for '**')."""
    from coquad_model.params import load_node_parameters
    from coquad_ros.graph import NODE_NAMES
    for n in (NODE_NAMES if node == "**" else (node,)):
        value = load_node_parameters(params, n).get(name)
        if value is not None:
            return value
    return None


def _typed_like(value, template):
    """``--set ...=500`` for a parameter the parameters file holds as 250.0: 500.0 (ROS 2
    refuses an integer for a double parameter). Lists element-wise; anything else as given."""
    def like(v, t):
        is_int = isinstance(v, int) and not isinstance(v, bool)
        return float(v) if is_int and isinstance(t, float) else v
    if isinstance(value, list) and isinstance(template, list) and template:
        return [like(v, template[0]) for v in value]
    return like(value, template)


def _section_key(node: str) -> str:
    # '/**/name' matches the node in any namespace
    return node if node.startswith("/") else f"/**/{node}"


def n_agents_of(args: argparse.Namespace) -> int:
    if args.agents is not None:
        return args.agents
    from coquad_model.params import load_node_parameters, vehicle_from_parameters
    return vehicle_from_parameters(load_node_parameters(args.params, "sim")).n_agents


# --------------------------------------------------------------------------- processes
def _pre_exec(placement: scheduling.Placement | None):
    def run() -> None:
        """Child pre-exec: get SIGKILL when the launcher dies, whatever killed it."""
        libc = ctypes.CDLL("libc.so.6", use_errno=True)
        libc.prctl(1, signal.SIGKILL)   # PR_SET_PDEATHSIG
        if os.getppid() == 1:           # the launcher died before prctl took effect
            os._exit(1)
        if placement is not None:
            placement.apply()
    return run


class Child:
    def __init__(self, name: str, cmd: list[str], env: dict, log_path: Path,
                 placement: scheduling.Placement | None = None):
        self.name, self.cmd, self.log_path = name, cmd, log_path
        self._log = open(log_path, "wb")
        self.proc = subprocess.Popen(cmd, env=env, stdout=self._log, stderr=subprocess.STDOUT,
                                     stdin=subprocess.DEVNULL, preexec_fn=_pre_exec(placement))

    def poll(self):
        return self.proc.poll()

    def close_log(self) -> None:
        self._log.close()

    def tail(self, n: int = 15) -> str:
        try:
            lines = self.log_path.read_text(errors="replace").splitlines()
        except OSError:
            return ""
        return "\n".join("    " + line for line in lines[-n:])


def node_command(name: str, args: argparse.Namespace, overrides: Path, out: Path) -> list[str]:
    from coquad_ros.graph import NODES
    spec = next(n for n in NODES if n.name == name)
    if name == "recorder":
        exe = [sys.executable, str(SCRIPTS / spec.executable), "--out", str(out / "run.mcap"),
               "--summary", str(out / "record_counts.json")]
    else:
        from ament_index_python.packages import get_package_prefix
        exe = [str(Path(get_package_prefix(spec.package)) / "lib" / spec.package /
                   spec.executable)]
    ros = ["--ros-args", "-r", f"__node:={name}", "--params-file", str(args.params),
           "--params-file", str(overrides)]
    if args.namespace:
        ros += ["-r", f"__ns:=/{args.namespace.strip('/')}"]
    return exe + ros


def stop_children(children: list[Child], say) -> None:
    """SIGINT everyone (recorder last, so it keeps what the others sent), then escalate."""
    order = [c for c in children if c.name != "recorder"] + \
            [c for c in children if c.name == "recorder"]
    for group in (order[:-1], order[-1:]) if order and order[-1].name == "recorder" \
            else (order,):
        live = [c for c in group if c.poll() is None]
        for c in live:
            c.proc.send_signal(signal.SIGINT)
        for sig, timeout in ((signal.SIGTERM, STOP_TIMEOUTS_S[0]),
                             (signal.SIGKILL, STOP_TIMEOUTS_S[1])):
            deadline = time.monotonic() + timeout
            for c in live:
                try:
                    c.proc.wait(timeout=max(0.0, deadline - time.monotonic()))
                except subprocess.TimeoutExpired:
                    pass
            live = [c for c in live if c.poll() is None]
            for c in live:
                say(f"{c.name} did not stop, sending {sig.name}")
                c.proc.send_signal(sig)
        for c in live:
            c.proc.wait()
    for c in children:
        c.close_log()


# --------------------------------------------------------------------------- monitor
def wall_clock_nodes(params: Path, overrides: Path) -> set[str]:
    """Nodes set to ``use_sim_time: false``: they keep the wall clock and do not subscribe
    to /clock (a real-time set-up: docs/performance.md)."""
    from coquad_model.params import load_node_parameters
    from coquad_ros.graph import CLOCK_USERS
    return {name for name in CLOCK_USERS
            if not {**load_node_parameters(params, name),
                    **load_node_parameters(overrides, name)}.get("use_sim_time", False)}


def expected_endpoints(spec, started: set[str], other_hosts: bool) -> tuple[int, int]:
    """(publishers, subscribers) of one topic the launcher waits for before the start.

    ``--only`` (``other_hosts``): the rest of the contract runs elsewhere, wait for all of it
    (a missing recorder excepted). ``--without``: a replacement (a driver, your controller)
    need only do what the started nodes need (docs/interfaces.md, "Replacing a node"): one
    publisher of a topic a started node (not the recorder) subscribes to, one subscriber of a
    topic a started node publishes; the telemetry only the recorder listens to is optional.
    """
    if other_hosts:
        skip = set() if "recorder" in started else {"recorder"}
        return (len([p for p in spec.publishers if p not in skip]),
                len([s for s in spec.subscribers if s not in skip]))
    users = [s for s in spec.subscribers if s != "recorder"]
    pubs = len([p for p in spec.publishers if p in started])
    if any(p not in started for p in spec.publishers) and any(s in started for s in users):
        pubs += 1
    subs = len([s for s in users if s in started])
    # a replacement must listen to what it needs, but may keep its own clock
    if pubs and any(s not in started for s in users) and spec.name != "/clock":
        subs += 1
    if pubs and "recorder" in spec.subscribers and "recorder" in started:
        subs += 1
    return pubs, subs


class Monitor:
    """The launcher's own rclpy node: graph checks, start, progress, end of mission."""

    def __init__(self, args: argparse.Namespace, n_agents: int, domain_id: int | None,
                 wall_clock: frozenset[str] | set[str] = frozenset()):
        import dataclasses

        import rclpy
        from rclpy.context import Context
        from rclpy.executors import SingleThreadedExecutor

        from coquad_interfaces.msg import PositionReference, SystemState
        from coquad_ros import qos, topics
        from coquad_ros.graph import SERVICES, resolve, topic_specs

        self.rclpy = rclpy
        self.ctx = Context()
        rclpy.init(context=self.ctx, domain_id=domain_id, args=[])
        self.node = rclpy.create_node("launcher", context=self.ctx,
                                      namespace="/" + args.namespace.strip("/")
                                      if args.namespace else None)
        self.executor = SingleThreadedExecutor(context=self.ctx)
        self.executor.add_node(self.node)
        self.ns = args.namespace
        started = self._started(args)
        specs = [dataclasses.replace(s, subscribers=tuple(
                     n for n in s.subscribers if n not in wall_clock))
                 if s.name == topics.CLOCK else s for s in topic_specs(n_agents)]
        self.expected = [(resolve(spec.name, self.ns), *expected_endpoints(spec, started,
                                                                          bool(args.only)))
                         for spec in specs]
        # services only of the nodes this launcher starts: a stand-in node need not offer them
        self.services = [resolve(s.name, self.ns) for s in SERVICES if s.server in started]
        self.last_state = None
        self.first_state_wall = None
        self.last_state_wall = 0.0
        self.setpoint = None
        # The monitor only needs the newest state: keep-last-1 readers it takes from when it
        # polls (poll()), so it does not wake at every step of the graph (it used to cost
        # more CPU per step than any node).
        self._state_sub = self.node.create_subscription(SystemState, topics.STATE,
                                                        self._on_state, qos.LATEST)
        self._posref_sub = self.node.create_subscription(
            PositionReference, topics.POSITION_REFERENCE, self._on_posref, qos.LATEST)

    @staticmethod
    def _started(args) -> set[str]:
        from coquad_ros.graph import NODE_NAMES
        names = set(args.only) if args.only else set(NODE_NAMES)
        return names - set(args.without)

    def _on_state(self, msg) -> None:
        self.last_state_wall = time.monotonic()
        if self.first_state_wall is None:
            self.first_state_wall = self.last_state_wall
        self.last_state = msg

    def _on_posref(self, msg) -> None:
        self.setpoint = msg.setpoint_ned_m

    def spin_once(self, timeout_s: float) -> None:
        self.executor.spin_once(timeout_sec=timeout_s)

    def poll(self) -> None:
        """Take the newest state and position reference without spinning the executor."""
        for sub, on_msg in ((self._state_sub, self._on_state),
                            (self._posref_sub, self._on_posref)):
            taken = sub.handle.take_message(sub.msg_type, sub.raw)
            if taken is not None:
                on_msg(taken[0])

    def missing(self) -> list[str]:
        """What the graph still lacks: '<topic>: n/m publishers' and services."""
        out = []
        for name, pubs, subs in self.expected:
            have_p = self.node.count_publishers(name)
            have_s = self.node.count_subscribers(name)
            if name.endswith("/coquad/state") or name.endswith("/coquad/position_reference"):
                have_s -= 1   # the launcher's own subscription
            if have_p < pubs:
                out.append(f"{name}: {have_p}/{pubs} publishers")
            if have_s < subs:
                out.append(f"{name}: {have_s}/{subs} subscribers")
        names = {n for n, _ in self.node.get_service_names_and_types()}
        out += [f"service {s}" for s in self.services if s not in names]
        return out

    def call_start(self, timeout_s: float) -> tuple[bool, str]:
        """Call coquad/start until it succeeds; the sim refuses while its endpoints are
        discovered but not yet matched ("not matched yet")."""
        from std_srvs.srv import Trigger

        from coquad_ros import topics
        client = self.node.create_client(Trigger, topics.START)
        deadline = time.monotonic() + timeout_s
        try:
            if not client.wait_for_service(timeout_sec=timeout_s):
                return False, "coquad/start not available"
            while True:
                fut = client.call_async(Trigger.Request())
                self.executor.spin_until_future_complete(
                    fut, timeout_sec=max(0.1, deadline - time.monotonic()))
                if not fut.done():
                    return False, "coquad/start did not answer"
                ok, message = fut.result().success, fut.result().message
                if ok or not message.startswith("not matched yet") \
                        or time.monotonic() > deadline:
                    return ok, message
                self.executor.spin_once(timeout_sec=0.1)
        finally:
            self.node.destroy_client(client)

    def sim_time_s(self) -> float:
        if self.last_state is None:
            return 0.0
        st = self.last_state.header.stamp
        return st.sec + 1e-9 * st.nanosec

    def close(self) -> None:
        self.node.destroy_node()
        self.ctx.try_shutdown()


# --------------------------------------------------------------------------- main
def fly(args: argparse.Namespace) -> int:
    out = args.out.resolve()
    (out / "logs").mkdir(parents=True, exist_ok=True)
    for stale in ("run.mcap", "metrics.json", "report.md"):
        (out / stale).unlink(missing_ok=True)
    overrides = out / "launch_params.yaml"
    write_overrides(args, overrides)
    try:
        n_agents = n_agents_of(args)
    except ValueError as exc:
        print(f"coquad_launch: {exc}", file=sys.stderr)
        return EXIT_USAGE

    env = dict(os.environ)
    if args.domain_id is not None:
        env["ROS_DOMAIN_ID"] = str(args.domain_id)
    env.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    env["PYTHONUNBUFFERED"] = "1"
    domain = int(env["ROS_DOMAIN_ID"]) if env.get("ROS_DOMAIN_ID") else None

    def say(text: str) -> None:
        print(f"[coquad_launch] {text}", flush=True)

    started = Monitor._started(args)
    names = [n for n in ("sim", "allocator", "controller", "guidance", "recorder")
             if n in started]
    say(f"{args.scenario} / {args.controller} / {args.mode}, {n_agents} agents, "
        f"{args.duration:g} s simulated -> {out}")
    children: list[Child] = []
    interrupted = {"flag": False}

    def on_signal(signum, _frame):
        interrupted["flag"] = True

    old = {s: signal.signal(s, on_signal) for s in (signal.SIGINT, signal.SIGTERM)}
    monitor = None
    code, reason = EXIT_OK, "mission flown"
    wall0 = time.monotonic()
    sim_t0 = 0.0
    try:
        for name in names:
            children.append(Child(name, node_command(name, args, overrides, out), env,
                                  out / "logs" / f"{name}.log", args.placement[name]))
        say("started " + ", ".join(f"{c.name} (pid {c.proc.pid})" for c in children))
        say("scheduling: " + "; ".join(f"{n} {args.placement[n]}" for n in names))
        monitor = Monitor(args, n_agents, domain, wall_clock_nodes(args.params, overrides))

        def dead_child():
            return next((c for c in children if c.poll() is not None), None)

        # 1. wait for the graph
        deadline = time.monotonic() + args.connect_timeout
        next_report = time.monotonic() + WAIT_REPORT_PERIOD_S
        settled_at = None
        while True:
            missing = monitor.missing()
            if missing:
                settled_at = None
            elif settled_at is None:
                settled_at = time.monotonic() + args.settle
            elif time.monotonic() >= settled_at:
                break
            if interrupted["flag"]:
                raise KeyboardInterrupt
            if (c := dead_child()) is not None:
                raise NodeDiedError(c)
            if time.monotonic() > deadline:
                lines = "".join(f"\n    {m}" for m in missing)
                say(f"graph not connected after {args.connect_timeout:.0f} s; missing:{lines}")
                raise LaunchAbortedError(EXIT_CONNECT, "graph never connected")
            if missing and time.monotonic() > next_report:
                say("waiting for: " + "; ".join(missing[:6])
                    + (f" (+{len(missing) - 6} more)" if len(missing) > 6 else ""))
                next_report = time.monotonic() + WAIT_REPORT_PERIOD_S
            monitor.spin_once(0.05)
        say(f"graph connected in {time.monotonic() - wall0:.1f} s")

        # 2. start
        # a sim elsewhere (another host) is started too; a stand-in plant may have no service
        ok, message = monitor.call_start(args.connect_timeout if "sim" in started else 2.0)
        if not ok and "sim" in started and message.startswith("already running"):
            say("the sim was already started (by the launcher of another host)")
        elif not ok and "sim" in started:
            say(f"could not start the sim: {message}")
            raise LaunchAbortedError(EXIT_CONNECT, f"start refused: {message}")
        wall0 = time.monotonic()
        sim_t0 = monitor.sim_time_s()

        # 3. fly
        next_progress = time.monotonic() + PROGRESS_PERIOD_S
        while monitor.sim_time_s() < args.duration - 1e-9:
            if interrupted["flag"]:
                raise KeyboardInterrupt
            if (c := dead_child()) is not None:
                raise NodeDiedError(c, in_flight=True)
            if time.monotonic() - max(monitor.last_state_wall, wall0) > args.stall_timeout:
                # e.g. the sim of another host has stopped or is gone
                say(f"no state for {args.stall_timeout:g} s at t = {monitor.sim_time_s():.2f} s")
                raise LaunchAbortedError(EXIT_CONNECT, "the graph stopped (no state)")
            wait_for_exit(children, POLL_S)
            monitor.poll()
            if not args.quiet and time.monotonic() > next_progress:
                say(progress_line(monitor, wall0, sim_t0))
                next_progress = time.monotonic() + PROGRESS_PERIOD_S
        if not args.quiet:
            say(progress_line(monitor, wall0, sim_t0))
    except LaunchAbortedError as f:
        code, reason = f.code, f.reason
    except NodeDiedError as died:
        c = died.child
        code, reason = EXIT_NODE_DIED, f"node {c.name} died (exit code {c.poll()})"
        say(f"{reason}; its log: {c.log_path}\n{c.tail()}")
        if died.in_flight and args.death_grace > 0:
            # stopping everything at once would hide what the failsafes do
            say(f"keeping the other nodes {args.death_grace:g} s for their failsafes")
            grace_end = time.monotonic() + args.death_grace
            while time.monotonic() < grace_end and not interrupted["flag"] and any(
                    x.poll() is None for x in children):
                monitor.spin_once(0.1)
    except KeyboardInterrupt:
        code, reason = EXIT_INTERRUPTED, "interrupted"
        say("interrupted: stopping the graph")
    finally:
        wall = time.monotonic() - wall0
        sim_elapsed = (monitor.sim_time_s() if monitor else 0.0) - sim_t0
        if monitor is not None:
            monitor.close()
        stop_children(children, say)
        for s, h in old.items():
            signal.signal(s, h)
        rtf = sim_elapsed / wall if wall > 0 else float("nan")
        write_run_json(out, args, n_agents, wall, rtf, code, reason)
    say(f"{reason}: {sim_elapsed:.1f} s simulated in {wall:.1f} s wall (RTF {rtf:.2f})")
    if code == EXIT_OK and not args.no_report and "recorder" in started:
        return report(out, say)
    return code


class LaunchAbortedError(Exception):
    def __init__(self, code: int, reason: str):
        super().__init__(reason)
        self.code, self.reason = code, reason


class NodeDiedError(Exception):
    def __init__(self, child: Child, in_flight: bool = False):
        super().__init__(child.name)
        self.child, self.in_flight = child, in_flight


def wait_for_exit(children: list[Child], timeout_s: float) -> None:
    """Wait up to ``timeout_s`` for a child to exit (the flight loop's poll interval)."""
    live = [c for c in children if c.poll() is None]
    if not live:
        threading.Event().wait(timeout_s)
        return
    try:
        live[0].proc.wait(timeout=timeout_s)
    except subprocess.TimeoutExpired:
        pass


def progress_line(monitor: Monitor, wall0: float, sim_t0: float) -> str:
    t = monitor.sim_time_s()
    wall = time.monotonic() - wall0
    rtf = (t - sim_t0) / wall if wall > 0 else float("nan")
    s = monitor.last_state
    if s is None:
        return f"t = {t:6.1f} s  (no state yet)"
    pos = s.position_ned_m
    line = f"t = {t:6.1f} s  RTF {rtf:5.2f}  pos N {pos[0]:7.2f} E {pos[1]:7.2f} alt " \
           f"{-pos[2]:5.2f} m"
    if monitor.setpoint is not None:
        sp = monitor.setpoint
        line += f"  |error| {math.dist(pos, sp):6.2f} m"
    return line


def mission_info(args, overrides: Path) -> dict:
    """Goal and circle of the mission, from the guidance's effective parameters."""
    from coquad_model.params import load_node_parameters
    g = load_node_parameters(args.params, "guidance")
    g.update(load_node_parameters(overrides, "guidance"))
    alt = float(g.get("takeoff_altitude_m", 3.0))
    info: dict = {"goal_ned_m": None, "circle": None}
    if args.scenario == "setpoint" and "setpoint_xy_ned_m" in g:
        x, y = g["setpoint_xy_ned_m"]
        info["goal_ned_m"] = [float(x), float(y), -alt]
    if args.scenario == "circle" and "circle.radius_m" in g:
        info["circle"] = {"center_ned_m": [float(c) for c in g["circle.center_ned_m"]],
                          "radius_m": float(g["circle.radius_m"]), "altitude_m": alt}
    return info


def write_run_json(out: Path, args, n_agents: int, wall: float, rtf: float, code: int,
                   reason: str) -> None:
    info = {
        "scenario": args.scenario, "controller": args.controller, "mode": args.mode,
        "agents": n_agents, "duration_s": args.duration, "wall_time_s": round(wall, 3),
        "real_time_factor": round(rtf, 3) if math.isfinite(rtf) else None,
        "exit": {"code": code, "reason": reason}, "params_file": str(args.params),
        "without": args.without, "only": args.only, "namespace": args.namespace,
        **mission_info(args, out / "launch_params.yaml"),
    }
    (out / "run.json").write_text(json.dumps(info, indent=1))


def report(out: Path, say) -> int:
    tool = SCRIPTS / "coquad_report.py"
    if not tool.exists():
        say("report tool missing; run.mcap written")
        return EXIT_OK
    r = subprocess.run([sys.executable, str(tool), str(out)])
    if r.returncode != 0:
        say(f"report failed (exit {r.returncode})")
        return EXIT_REPORT
    return EXIT_OK


def compare(args: argparse.Namespace) -> int:
    base = args.out
    dirs = []
    for ctrl in ("tlqr", "pd"):
        sub = argparse.Namespace(**vars(args))
        sub.controller, sub.out, sub.compare = ctrl, base / ctrl, False
        code = fly(sub)
        if code != EXIT_OK:
            return code
        dirs.append(sub.out)
    r = subprocess.run([sys.executable, str(SCRIPTS / "coquad_report.py"), "--compare",
                        *map(str, dirs), "--labels", "TLQR", "PD", "--out", str(base)])
    return EXIT_OK if r.returncode == 0 else EXIT_REPORT


def main(argv: list[str] | None = None) -> int:
    args = parse_args(sys.argv[1:] if argv is None else argv)
    return compare(args) if args.compare else fly(args)


if __name__ == "__main__":
    sys.exit(main())
