"""One flight: check, start the children, wait for the graph, start, fly, stop, judge.

Nothing in ``--out`` is deleted before the sim has started: a previous run's results are set
aside when the nodes start and put back if the run never starts (``rundir``). After the
flight, whatever ended it (the duration, Ctrl-C, SIGTERM, a node's death), the record is made
readable, run.json written and the report judged (metrics.json and report.md before the
figures): the verdict is the exit code.
"""

from __future__ import annotations

from dataclasses import replace
import os
from pathlib import Path
import signal
import sys
import time
import weakref

from coquad_bringup import census, config, planning, rundir
from coquad_bringup.cpu_latency import CpuLatency
from coquad_bringup.exits import (
    EXIT_CONNECT,
    EXIT_INTERRUPTED,
    EXIT_NODE_DIED,
    EXIT_OK,
    EXIT_REPORT,
    EXIT_USAGE,
)
from coquad_bringup.monitor import Monitor, progress_line
from coquad_bringup.planning import LaunchRequest, UsageError
from coquad_bringup.supervisor import Child, node_command, stop_children, wait_for_exit
from coquad_ros.graph import END_RUN, OBSERVERS, on_death

PROGRESS_PERIOD_S = 2.0
POLL_S = 0.1                        # flight loop: children and the newest state
WAIT_REPORT_PERIOD_S = 5.0
CENSUS_PERIOD_S = 1.0               # in flight: look for a second graph this often
RECORD_WAIT_S = 30.0                # at the end: for the recorder to write the last state


#: [s wall] after the death grace, how long the launcher waits at most for the plant to have
#: flown it: a node killed while its Fast DDS shared-memory listener held its port's
#: interprocess mutex leaves it locked, and each send to that port then blocks the sender 1 s
#: (Fast DDS's boost lock timeout) until the port is given up, 1-3 s: the sim's executor
#: is held in its publish, then its real-time pace (LostPacer, anchored at the loss) catches
#: the steps up
GRACE_CATCH_UP_MAX_S = 10.0


class Grace:
    """The death grace: ``grace_s`` of wall from ``wall0``, and as much sim time flown after
    the plant's ``sim0`` (the sim flies the failsafe at real time; a sim held in a send to the
    dead node's transport catches up), at most ``GRACE_CATCH_UP_MAX_S`` longer."""

    def __init__(self, wall0: float, sim0: float, grace_s: float) -> None:
        self.wall_end = wall0 + grace_s
        self.sim_end = sim0 + grace_s
        self.cap = self.wall_end + GRACE_CATCH_UP_MAX_S

    def over(self, now: float, sim_t: float, finished: bool = False) -> bool:
        if now < self.wall_end:
            return False
        return finished or sim_t >= self.sim_end - 1e-9 or now >= self.cap


class LaunchAbortedError(Exception):
    def __init__(self, code: int, reason: str):
        super().__init__(reason)
        self.code, self.reason = code, reason


class NodeDiedError(Exception):
    def __init__(self, child: Child, in_flight: bool = False):
        super().__init__(child.name)
        self.child, self.in_flight = child, in_flight


def say(text: str) -> None:
    print(f"[coquad_launch] {text}", flush=True)


def fly(request: LaunchRequest) -> int:
    out = request.out.resolve()
    # the launcher's own node as its children (its participant is made below): coquad's
    # middleware profile, and localhost-only discovery unless the user set a range (a
    # network run: SUBNET)
    config.middleware_environment(os.environ)
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    domain = planning.domain_of(planning.environment(request, os.environ))
    # the launcher's node first: the census's discovery runs while the inputs are checked
    monitor = Monitor(request, domain)
    try:
        plan = planning.plan(request, os.environ)
        rundir.prepare(out)
    except UsageError as exc:
        monitor.close()
        print(f"[coquad_launch] {exc}", file=sys.stderr, flush=True)
        return EXIT_USAGE
    except rundir.RunDirError as exc:
        monitor.close()
        return rundir.fail(exc)
    monitor.expect(plan.n_agents)
    started, names = request.started(), plan.nodes
    say(f"{plan.scenario} / {plan.controller} / {plan.mode}, {plan.n_agents} agents, "
        f"{plan.duration_s:g} s simulated -> {out}")
    interrupted = {"flag": False}

    def on_signal(signum, _frame):
        interrupted["flag"] = True

    old = {s: signal.signal(s, on_signal) for s in (signal.SIGINT, signal.SIGTERM)}
    children: list[Child] = []
    latency = CpuLatency(request.cpu_latency_us)
    code, reason = EXIT_OK, "mission flown"
    wall0, sim_t0 = time.monotonic(), 0.0
    flew = began = False
    try:
        nodes = monitor.discover(request.census_wait_s - monitor.age_s())
        found = census.before_start(nodes, request.namespace, request.elsewhere(),
                                    bool(request.only))
        if found:
            print(f"[coquad_launch] {census.refusal(found, domain)}", file=sys.stderr,
                  flush=True)
            return EXIT_USAGE
        try:
            rundir.set_aside(out, say)
            rundir.write_text(out / "launch_params.yaml", plan.overrides_yaml)
            if plan.fastdds_profile_xml is not None:
                rundir.write_text(out / config.RUN_FASTDDS_PROFILE, plan.fastdds_profile_xml)
                say(f"Fast DDS profile: {out / config.RUN_FASTDDS_PROFILE} (the installed one "
                    "with this run's report topics)")
        except rundir.RunDirError as exc:
            return rundir.fail(exc)
        try:
            latency.hold()
        except OSError as exc:
            print(f"[coquad_launch] --cpu-latency: {latency.device}: {exc.strerror or exc}",
                  file=sys.stderr, flush=True)
            return EXIT_USAGE
        if latency.us is not None:
            say(f"CPU latency request: {latency.us} us ({latency.device}) while the graph runs")
        flew = True
        for name in names:
            children.append(Child(name, node_command(name, request, out / "launch_params.yaml",
                                                     out), plan.environment,
                                  out / "logs" / f"{name}.log", plan.placement[name]))
        say("started " + ", ".join(f"{c.name} (pid {c.proc.pid})" for c in children))
        say("scheduling: " + "; ".join(f"{n} {plan.placement[n]}" for n in names))
        if "viz" in names:
            v = plan.node_parameters["viz"]
            say(f"live view: ws://{v['host']}:{v['port']} (Foxglove or Lichtblick: open "
                "connection; layout: share/coquad_viz/layouts/coquad.json)")
        _connect(request, monitor, children, interrupted, wall0)
        for c in children:
            c.connected()
        _start(request, monitor, started)
        began = True
        rundir.drop_aside(out)
        wall0 = time.monotonic()
        sim_t0 = monitor.sim_time_s()
        _fly(request, plan, monitor, children, interrupted, wall0, sim_t0)
    except LaunchAbortedError as f:
        code, reason = f.code, f.reason
    except NodeDiedError as died:
        c = died.child
        code, reason = EXIT_NODE_DIED, f"node {c.name} died (exit code {c.poll()})"
        say(f"{reason}; its log: {c.log_path}\n{c.tail()}")
        if died.in_flight and request.death_grace_s > 0 and on_death(c.name) != END_RUN:
            # stopping everything at once would hide what the failsafes do
            keep_for_grace(request, plan, monitor, children, interrupted)
    except KeyboardInterrupt:
        code, reason = EXIT_INTERRUPTED, "interrupted"
        say("interrupted: stopping the graph")
    finally:
        wall = time.monotonic() - wall0
        sim_elapsed = monitor.sim_time_s() - sim_t0
        monitor.close()
        stop_children(children, say)
        latency.release()
        for s, h in old.items():
            signal.signal(s, h)
    if not flew:
        return code
    if not began:
        try:
            if rundir.restore_aside(out):
                say(f"{reason} before the start: the previous run's results in {out} are back "
                    "(this attempt's logs are in logs/)")
                return code
        except rundir.RunDirError as exc:
            rundir.fail(exc)
            return code
    rtf = sim_elapsed / wall if wall > 0 else float("nan")
    say(f"{reason}: {sim_elapsed:.1f} s simulated in {wall:.1f} s wall (RTF {rtf:.2f})")
    if "recorder" in started:
        rundir.check_record(out, say)
    try:
        rundir.write_run_json(out, plan.run_info(), wall, rtf, code, reason)
    except rundir.RunDirError as exc:
        return rundir.fail(exc)
    if "recorder" not in started or not (out / "run.mcap").exists():
        return code
    verdict_code = rundir.report(out, figures=request.figures, say=say)
    return code if code != EXIT_OK else verdict_code


def keep_for_grace(request, plan, monitor: Monitor, children: list[Child],
                   interrupted: dict) -> None:
    """After a node's death in flight: keep the others for the death grace (``Grace``), so
    that the record has what their failsafes do."""
    say(f"keeping the other nodes {request.death_grace_s:g} s for their failsafes")
    grace = Grace(time.monotonic(), monitor.sim_time_s(), request.death_grace_s)
    while not interrupted["flag"] and any(x.poll() is None for x in children) \
            and not grace.over(time.monotonic(), monitor.sim_time_s(),
                               monitor.finished(plan.duration_s)):
        _say_failsafes(monitor)
        for answer in monitor.event_answers():
            say(f"sim: {answer}")
        monitor.spin_once(0.1)
    now = time.monotonic()
    if (left := grace.wall_end - now) > 0.0:
        why = "interrupted" if interrupted["flag"] else "every other node is gone"
        say(f"the grace ended {left:.1f} s early: {why}")
    elif (late := now - grace.wall_end) > 0.5:
        behind = grace.sim_end - monitor.sim_time_s()
        say(f"the grace waited {late:.1f} s more for the plant to fly it"
            + (f"; it stopped {behind:.1f} s of sim time short" if behind > 0.0 else ""))


def _connect(request, monitor: Monitor, children: list[Child], interrupted: dict,
             wall0: float) -> None:
    """Wait until the graph is connected, stays so for ``--settle`` s, and is ours alone."""
    deadline = time.monotonic() + request.connect_timeout_s
    next_report = time.monotonic() + WAIT_REPORT_PERIOD_S
    settled_at = None
    while True:
        missing = monitor.missing()
        if missing:
            settled_at = None
        elif settled_at is None:
            settled_at = time.monotonic() + request.settle_s
        elif time.monotonic() >= settled_at:
            break
        if interrupted["flag"]:
            raise KeyboardInterrupt
        _check_alone(request, monitor, children)
        if (c := _dead(children)) is not None:
            raise NodeDiedError(c)
        if time.monotonic() > deadline:
            lines = "".join(f"\n    {m}" for m in missing)
            say(f"graph not connected after {request.connect_timeout_s:.0f} s; missing:{lines}")
            raise LaunchAbortedError(EXIT_CONNECT, "graph never connected")
        if missing and time.monotonic() > next_report:
            say("waiting for: " + "; ".join(missing[:6])
                + (f" (+{len(missing) - 6} more)" if len(missing) > 6 else ""))
            next_report = time.monotonic() + WAIT_REPORT_PERIOD_S
        monitor.spin_once(0.05)
    _check_alone(request, monitor, children)
    say(f"graph connected in {time.monotonic() - wall0:.1f} s")


def _check_alone(request, monitor: Monitor, children: list[Child]) -> None:
    twice = census.duplicates(monitor.nodes(), request.namespace, bool(request.only),
                              {c.name: c.respawns for c in children if c.respawns},
                              request.started() | request.elsewhere())
    if twice:
        say(f"another graph shares this domain and namespace: {', '.join(twice)}; pick "
            "another --domain-id or --namespace")
        raise LaunchAbortedError(EXIT_USAGE, "another graph on the domain")


def _start(request, monitor: Monitor, started: set[str]) -> None:
    # a sim elsewhere (another host) is started too; a stand-in plant may have no service
    ok, message = monitor.call_start(request.connect_timeout_s if "sim" in started else 2.0)
    if not ok and "sim" in started and message.startswith("already running"):
        say("the sim was already started (by the launcher of another host)")
    elif not ok and "sim" in started:
        say(f"could not start the sim: {message}")
        raise LaunchAbortedError(EXIT_CONNECT, f"start refused: {message}")


def _fly(request, plan, monitor: Monitor, children: list[Child], interrupted: dict,
         wall0: float, sim_t0: float) -> None:
    next_progress = time.monotonic() + PROGRESS_PERIOD_S
    next_census = time.monotonic() + CENSUS_PERIOD_S
    while not monitor.finished(plan.duration_s):
        if interrupted["flag"]:
            raise KeyboardInterrupt
        if (c := _dead(children)) is not None:
            monitor.tell_sim(c.name, "died")
            if c.name not in request.respawn or c.respawns >= request.max_respawns:
                raise NodeDiedError(c, in_flight=True)
            say(f"{c.name} died (exit code {c.poll()}) at t = {monitor.sim_time_s():.2f} s: "
                f"respawning it ({c.respawns + 1}/{request.max_respawns})")
            c.respawn()
            # the sim flies the failsafe until told: the respawned node's answers rejoin then
            monitor.tell_sim(c.name, "respawned")
        if time.monotonic() - max(monitor.last_state_wall, wall0) > request.stall_timeout_s:
            # e.g. the sim of another host has stopped or is gone
            say(f"no state for {request.stall_timeout_s:g} s at t = {monitor.sim_time_s():.2f} s")
            raise LaunchAbortedError(EXIT_CONNECT, "the graph stopped (no state)")
        if time.monotonic() > next_census:
            _check_alone(request, monitor, children)
            next_census = time.monotonic() + CENSUS_PERIOD_S
        wait_for_exit(children, POLL_S)
        monitor.poll()
        _say_failsafes(monitor)
        for answer in monitor.event_answers():
            say(f"sim: {answer}")
        if not request.quiet and time.monotonic() > next_progress:
            say(progress_line(monitor, wall0, sim_t0))
            next_progress = time.monotonic() + PROGRESS_PERIOD_S
    if not request.quiet:
        say(progress_line(monitor, wall0, sim_t0))
    # the recorder may run on another host (--only): its nodes' last messages are still on
    # their way to it, so this launcher too waits before it stops them
    records = "recorder" in request.started() or (
        request.only and "recorder" not in request.without)
    if records and not monitor.wait_recorded(monitor.state_step(), RECORD_WAIT_S):
        say(f"the recorder has not reported the last state (step {monitor.state_step()}) "
            f"within {RECORD_WAIT_S:g} s; stopping anyway")


def _say_failsafes(monitor: Monitor) -> None:
    for line in monitor.failsafe_changes():
        say(line)


def _dead(children: list[Child]) -> Child | None:
    """The first child that died, but an observer (``coquad_ros.graph.OBSERVERS``, the live
    view): the flight flies on without it, said once."""
    for c in children:
        if c.poll() is None:
            continue
        if c.name not in OBSERVERS:
            return c
        if c not in _SAID_DEAD:
            _SAID_DEAD.add(c)
            say(f"{c.name} died (exit code {c.poll()}): the flight flies on without it "
                f"(its log: {c.log_path})")
    return None


#: the observers' children whose death was said
_SAID_DEAD: weakref.WeakSet = weakref.WeakSet()


def compare(request: LaunchRequest) -> int:
    """Fly the mission with TLQR and PD into ``--out``/tlqr and /pd, then overlay them."""
    import subprocess
    base: Path = request.out
    dirs, codes = [], []
    for ctrl in ("tlqr", "pd"):
        sub = replace(request, controller=ctrl, out=base / ctrl, compare=False)
        codes.append(fly(sub))
        if not (sub.out / "metrics.json").exists():
            return codes[-1]
        dirs.append(sub.out)
    r = subprocess.run([sys.executable, "-m", "coquad_tools.report", "--compare",
                        *map(str, dirs), "--labels", "TLQR", "PD", "--out", str(base)])
    if r.returncode != 0:
        return EXIT_REPORT
    return next((c for c in codes if c != EXIT_OK), EXIT_OK)   # the first run's verdict first
