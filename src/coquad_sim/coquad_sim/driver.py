"""The sim's run control around ``SimCore``: start, the lockstep barrier, the record gate, dead
nodes, timeouts and pacing, and when the status is due. Pure (no ROS): the ``sim`` node feeds
it the messages' numbers and the launcher's events, and it answers through ``SimOutput``.

    driver = SimDriver(core, graph, output)   # graph: coquad_sim.graph_ros.GraphChecks
    driver.request_start()                    # the start service: (started, message)
    driver.command(j, step, thrust_n, mx, my, mz)   # agent j's (0-based) command
    driver.progress(step)                     # the recorder's coquad/record_progress
    driver.node_event(name, event)            # the launcher's word: (accepted, message)
    driver.inject(text)                       # the inject_fault service: (accepted, message)
    driver.check()                            # the slow timer: timeouts, pacing, autostart
    driver.tick()                             # real time: the step timer

Lockstep has no step timer: the command that completes step k's barrier integrates and
publishes k+1 (docs/interfaces.md, "The step protocol"). In real time a step's telemetry and
its periodic status go out once every agent has answered the step, when the chain is idle
until the next tick (at the next tick, before its state, if an agent has not): published
with the state, they ran before the controller on its CPU (the real-time set-up puts the
chain on one CPU at one priority) and made the chain late. A real-time run's first
``realtime_warmup_steps`` are paced by the answers, as in lockstep, and the step timer starts
at the last of them: the chain's first steps run its first-time paths, two to seven times a
steady step. ``wall`` is the wall clock [s]
(monotonic) of the timeouts, the pacing, the step rate and, in real time, the watchdog and
the step timer's schedule (``TickTiming``: the timer runs on the same monotonic clock).
"""

from __future__ import annotations

from collections.abc import Callable
import time
from typing import Protocol

from coquad_model.status import Event, Status
from coquad_sim.core import SimCore, SimFacts, SimStep
from coquad_sim.host_steal import HostSteal
from coquad_sim.lockstep import (
    AnswerLatency,
    Arrival,
    LostPacer,
    RealtimeArrivals,
    RecordGate,
    StepBarrier,
    TickTiming,
)


class SimOutput(Protocol):
    """What the driver asks of the node."""

    def publish(self, out: SimStep) -> None: ...    # one step's messages, up to its state
    def telemetry(self, out: SimStep) -> None: ...  # its odometry, markers and wind
    def diagnostics(self, status: Status, stamp_ns: int) -> None: ...
    def log(self, event: Event) -> None: ...   # keys "rejected", "timeout": throttled
    def ticking(self, on: bool) -> None: ...   # real time: the step timer runs or stops


class GraphView(Protocol):
    """The graph as the sim sees it (``coquad_sim.graph_ros.GraphChecks``)."""

    def recorder_present(self) -> bool: ...
    def connected(self) -> bool: ...
    def unmatched(self) -> list[str]: ...
    def unrecorded(self) -> list[str]: ...
    def conflicts(self) -> list[str]: ...


class SimDriver:
    """Runs ``core`` from commands, progress, events and timers (see the module)."""

    def __init__(self, core: SimCore, graph: GraphView, output: SimOutput,
                 waiting_for: str = "the start",
                 wall: Callable[[], float] = time.monotonic,
                 writer_values: Callable[[], tuple] = tuple,
                 ack_timeouts: Callable[[], int] = int,
                 host_steal: HostSteal | None = None) -> None:
        c, n = core.config, core.n_agents
        self.core, self.graph, self.output, self.wall = core, graph, output, wall
        self.waiting_for = waiting_for
        self.writer_values = writer_values   # the refused writers' counters (status values)
        self.ack_timeouts = ack_timeouts     # changed reports not acknowledged in time
        self.host_steal = host_steal         # real time: a ``host_steal.HostSteal``, or None
        self.lockstep = c.mode == "lockstep"
        self.barrier, self.arrivals = StepBarrier(n), RealtimeArrivals(n)
        self.ticks, self.answers = TickTiming(core.period_s), AnswerLatency()
        self.gate, self.pacer = RecordGate(c.record_window_steps), LostPacer(core.rate_hz)
        self._diag_steps = max(1, round(c.diagnostics_period_s * core.rate_hz))
        self._running = self._finished = False
        self._published_wall, self._diag_wall = 0.0, wall()
        self._diag_step = self._ignored_idle = 0
        self._held: tuple[int, ...] | None = None     # the step waiting for the recorder
        self._dead: set[str] = set()      # dead nodes whose death is the failsafe
        self._ignored_dead = 0             # commands not applied while one is dead
        self._rejoin_until = 0.0           # [s] wall: after a respawn, wait for the answers
        self._conflicts: list[str] = []
        self._deferred: SimStep | None = None    # real time: telemetry due at the next tick
        self._warming = False      # real time: the first steps, paced by the answers
        self._status_due = False                 # real time: the periodic status, likewise

    @property
    def running(self) -> bool:
        return self._running

    @property
    def finished(self) -> bool:
        return self._finished

    @property
    def dead_nodes(self) -> tuple[str, ...]:
        return tuple(sorted(self._dead))

    # ------------------------------------------------------------------ run control
    def request_start(self) -> tuple[bool, str]:
        """The start service: start now if the graph is ready; (started, why not)."""
        g = self.graph
        unmatched = [] if self._running or self._finished else g.unmatched() + g.unrecorded()
        conflicts = g.conflicts()
        if conflicts:
            return False, "refused: " + "; ".join(conflicts)
        if self._finished:
            return False, "the run has finished"
        if self._running:
            return False, f"already running (step {self.core.step})"
        if unmatched:
            return False, "not matched yet, call again: " + "; ".join(unmatched)
        self.start()
        return True, f"started ({self.core.config.mode})"

    def start(self) -> None:
        self._running = True
        self._diag_step, self._diag_wall = 0, self.wall()
        self._warming = not self.lockstep and self.core.config.realtime_warmup_steps > 0
        self.output.log(Event("start", "info", f"start: {self.core.config.mode}, t = 0"))
        self._emit(self.core.start(0.0 if self.lockstep else self.wall()))
        if self._running and not self.lockstep and not self._warming:
            self._start_ticking()

    def _start_ticking(self) -> None:
        self._warming = False
        self.output.ticking(True)
        self.ticks.begin(self.wall())
        if self.host_steal is not None:
            self.host_steal.begin()

    def _finish(self) -> None:
        self._publish_deferred()
        self._running, self._finished = False, True
        self.output.ticking(False)
        if self.host_steal is not None:
            self.host_steal.end()
        self.output.log(Event("finished", "info",
                              f"finished: duration_s = {self.core.config.duration_s:g} s reached "
                              f"at step {self.core.step}; the sim stops stepping and keeps "
                              "spinning"))
        self.publish_diagnostics()

    # ------------------------------------------------------------------ hot path
    def command(self, j: int, step: int, thrust_n: float, mx: float, my: float,
                mz: float) -> None:
        """Agent ``j``'s (0-based) command answering ``step``."""
        if not self._running:
            self._ignored_idle += 1
            return
        if self._dead:
            # a path without the dead node (a controller on its last reference, on the last
            # state): its commands are not the mission's
            self._ignored_dead += 1
            return
        if self.lockstep:
            if self.barrier.offer(j, step) is not Arrival.ACCEPTED:
                return
            now = self.core.sim_time_s
        else:
            if self._warming and self.barrier.offer(j, step) is not Arrival.ACCEPTED:
                return
            self.arrivals.offer(j, step, self.core.step)
            now = self.wall()
            self.answers.answered(self.arrivals.answered_step, now)
        if not self.core.offer(j, thrust_n, mx, my, mz, now):
            reason, count = self.core.rejection(j)
            self.output.log(Event("rejected", "warning", f"agent_{j + 1}: command of step "
                                  f"{step} rejected ({reason}); {count} so far"))
        if self.lockstep:
            if self.barrier.complete:
                self._advance(self.barrier.lost_agents())
        elif self.arrivals.answered(self.core.step):
            self._publish_deferred()       # the chain is idle until the next tick
            if self._warming:
                self._advance(())
                if self._running and self.core.step >= self.core.config.realtime_warmup_steps:
                    self._start_ticking()

    def tick(self) -> None:
        """Real time: the step timer."""
        if self._running:
            self.ticks.tick(self.wall())
            self.arrivals.tick(self.core.step)
            self._publish_deferred()
            self._advance(())

    def _publish_deferred(self) -> None:
        out, self._deferred = self._deferred, None
        if out is not None:
            self.output.telemetry(out)
        if self._status_due:
            self._status_due = False
            self.publish_diagnostics()

    def _advance(self, force_failsafe: tuple[int, ...]) -> None:
        core = self.core
        if self.lockstep and not self.gate.allows(core.step + 1, self.graph.recorder_present()):
            self._held = force_failsafe      # released by the recorder's progress
            self.gate.waits += 1
            return
        changed = core.apply(core.sim_time_s if self.lockstep else self.wall(), force_failsafe)
        if changed:
            for e in core.failsafe_events(changed):
                self.output.log(e)
            self.publish_diagnostics()     # the record then has the exact step of the change
        self._emit(core.advance())

    def _emit(self, out: SimStep) -> None:
        self.output.publish(out)
        if not self.lockstep:
            self.answers.sent(out.step, self.wall())
        defer = not self.lockstep and not out.final
        if defer:
            self._deferred = out
        else:
            self.output.telemetry(out)
        for f in out.faults_started:
            self.output.log(Event("fault", "warning", f"plant fault at step {out.step} "
                                  f"(t = {out.step * self.core.period_s:g} s): {f.what}"))
        if out.faults_started or out.step - self._diag_step >= self._diag_steps:
            # the status of the step (a fault's: the record has the exact step it acted at)
            if defer:
                self._status_due = True
            else:
                self.publish_diagnostics()
        if out.final:
            self._finish()
        elif self.lockstep or self._warming:
            self.barrier.begin(out.step)
            self._published_wall = self.wall()

    def inject(self, text: str) -> tuple[bool, str]:
        """The inject_fault service: schedule the fault of ``text`` (now: the next step);
        (accepted, when it acts or why it is refused)."""
        if self._finished:
            return False, "refused: the run has finished"
        try:
            k, fault = self.core.inject(text)
        except ValueError as exc:
            return False, f"refused: {exc}"
        message = f"{fault.what}: acts from step {k} (t = {k * self.core.period_s:g} s)"
        self.output.log(Event("inject", "warning", "inject_fault: " + message))
        return True, message

    # ------------------------------------------------------------------ slow path
    def progress(self, step: int) -> None:
        """The recorder has written the states up to ``step``."""
        self.gate.record(step)
        self._release_held()

    def _release_held(self) -> None:
        held = self._held
        if held is not None and self._running and self.gate.allows(
                self.core.step + 1, self.graph.recorder_present()):
            self._held = None
            self._advance(held)

    def node_event(self, node: str, event: str, fails_safe: bool | None) -> tuple[bool, str]:
        """The launcher's word on ``node``'s death or respawn (``event``); ``fails_safe``:
        its death is the failsafe (``coquad_ros.graph.on_death``; None: not a graph node)."""
        if fails_safe is None or event not in ("died", "respawned"):
            return False, f"unknown node or event: {node!r} {event!r}"
        if event == "respawned":
            self._dead.discard(node)
            # hold the current step a moment: paced on at real time, a busy host's answers
            # would always come a step late and the agents never rejoin
            self._rejoin_until = self.wall() + min(1.0, self.core.config.lockstep_timeout_s)
            message = f"{node} back: the agents rejoin when they answer"
        elif fails_safe:
            self._dead.add(node)
            message = (f"{node} dead: failsafe '{self.core.config.failsafe}' for every agent "
                       "until it is respawned; stepping on in real time")
            self.check()        # at once, not at the next check
        else:
            message = f"{node} dead: nothing to wait for"
        self.output.log(Event("launcher", "warning", f"launcher: {node} {event}; {message}"))
        return True, message

    def check(self) -> None:
        """The slow timer: the recorder gone, foreign writers, dead or lost agents (paced at
        real time), the lockstep timeout; idle: autostart and the idle status."""
        now, c = self.wall(), self.core.config
        if self._warming and (self._dead or now - self._published_wall > c.lockstep_timeout_s):
            why = (f"{', '.join(sorted(self._dead))} dead" if self._dead else
                   f"no answer in lockstep_timeout_s = {c.lockstep_timeout_s:g} s")
            self.output.log(Event("warmup", "warning", f"step {self.core.step}: the warm-up "
                                  f"ends early ({why}); the step timer starts"))
            self._start_ticking()
        if self._running and self.lockstep:
            self._release_held()                 # the recorder may have gone away
            conflicts = self.graph.conflicts()
            if conflicts != self._conflicts:
                self._conflicts = conflicts
                if conflicts:
                    self.output.log(Event("conflicts", "error", "commands of another graph: "
                                          + "; ".join(conflicts)
                                          + f"; failsafe '{c.failsafe}' until it is gone"))
            if (self._dead or conflicts) and self._held is None:
                missing = self.barrier.time_out()
                if missing:
                    self._advance(missing)
            every_agent_lost = self.barrier.complete and self.barrier.lost_agents()
            if every_agent_lost and self._held is None and now >= self._rejoin_until:
                # every agent lost: nobody answers, so step on here, at real time
                for _ in range(min(self.pacer.steps_due(now, self.core.step),
                                   round(self.core.rate_hz))):
                    if not (self._running and self.barrier.complete) or self._held:
                        break
                    self._advance(self.barrier.lost_agents())
            elif not every_agent_lost or now < self._rejoin_until:
                # not while a step is held for the recorder: the pace stays anchored at the
                # loss, the held steps are owed (re-anchored at each hold, a busy recorder
                # made a death grace of 3 s fly 0.8 s)
                self.pacer.reset()
            if now - self._published_wall > c.lockstep_timeout_s and self._held is None:
                missing = self.barrier.time_out()
                names = ", ".join(f"agent_{j + 1}" for j in missing)
                self.output.log(Event("timeout", "warning",
                                      f"step {self.core.step}: no command from {names} after "
                                      f"{c.lockstep_timeout_s:g} s; applying failsafe "
                                      f"'{c.failsafe}'"))
                self._advance(missing)
        elif not self._running:
            g = self.graph
            if (c.autostart and not self._finished and (not self.lockstep or (
                    g.connected() and not g.unrecorded()))):
                self.start()
            elif now - self._diag_wall >= c.diagnostics_period_s:
                self.publish_diagnostics()

    def publish_diagnostics(self) -> None:
        now = self.wall()
        step = self.core.step
        rate = ((step - self._diag_step) / max(now - self._diag_wall, 1e-9)
                if self._running or self._finished else 0.0)
        self._diag_step, self._diag_wall = step, now
        facts = SimFacts(
            "finished" if self._finished else "running" if self._running else "idle", rate,
            self._ignored_idle, self._ignored_dead, self.gate.waits, self.gate.recorded,
            tuple(self._dead), tuple(self._conflicts), self.barrier, self.arrivals,
            self.waiting_for, self.writer_values(), self.ack_timeouts(),
            None if self.lockstep else self.ticks, None if self.lockstep else self.answers,
            None if self.lockstep or self.host_steal is None else self.host_steal.taken_ms())
        self.output.diagnostics(self.core.status(facts), self.core.stamp_ns(step))
