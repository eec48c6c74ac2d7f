"""The plant simulator's core: parameters in, one ``SimStep`` per control step out. Pure.

The ``sim`` node (``sim_node.py``) and the in-process runner (``coquad_campaign.runner``) both
drive this object, the node from messages and timers, the runner from a plain loop:

    core = SimCore(values)
    out = core.start(now_s)                      # state 0
    while not out.final:
        for j: core.offer(j, thrust_n, mx, my, mz, now_s)    # the agents' commands
        changed = core.apply(now_s, lost)        # the watchdog's choice (failsafe changes)
        out = core.advance()                     # the plant -> state k + 1

``now_s`` is the watchdog's clock: sim time in lockstep, the wall clock in real time.
``SimStep`` holds what the node publishes at a step (the agents' reports, state, odometry
attitude, markers, wind, sensor samples); ``status`` makes the sim's diagnostics from the core
and the facts only the node knows (``SimFacts``). Plant faults (``faults.py``): the ``faults``
parameter and ``inject``; the faults due at step k act when step k is observed (the plant,
the watchdog's links and the agents' reports of step k), so the period k -> k + 1 flies them.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from coquad_model import layout as ly
from coquad_model.agent_health import AgentReport
from coquad_model.model import VehicleModel
from coquad_model.params import vehicle_from_parameters
from coquad_model.rotations import quat_from_euler
from coquad_model.status import OK, WARN, Event, Status
from coquad_sim.agent_reports import AgentReporter
from coquad_sim.config import configs_from_parameters
from coquad_sim.faults import Fault, FaultEffect, FaultSchedule, parse, parse_all
from coquad_sim.mismatch import describe, truth_vehicle
from coquad_sim.plant import Plant
from coquad_sim.sensors import Sample, SensorSuite, sensor_config, truth_of
from coquad_sim.watchdog import CommandLimits, CommandWatchdog, hover_commands


@dataclass(frozen=True)
class SimStep:
    """What the sim publishes at step ``step`` (stamp ``stamp_ns``).

    ``state``: the (15,) state on ``coquad/state`` (the measured state without sensing, the
    true one, on ``coquad/ground_truth``, with it); ``odometry_quaternion``: the attitude of
    ``coquad/odom`` (FRD -> NED) on the steps that publish it, else None; ``markers``: the
    markers are published; ``wind_ned_m_s``: the wind published, or None; ``samples``: the
    sensor samples released at this step, in publication order; ``final``: the last step of
    ``duration_s``; ``agent_reports``: the agents' reports released at this step (published
    before the state: ``agent_reports.py``), ``health_changed``: one of them says a change;
    ``faults_started``: the plant faults that act from this step on; ``rotor_thrusts_n``:
    (N, 4) [N] each rotor's thrust, on the steps that publish the markers (their arrows)."""

    step: int
    stamp_ns: int
    state: np.ndarray
    odometry_quaternion: np.ndarray | None
    markers: bool
    wind_ned_m_s: tuple[float, float, float] | None
    samples: tuple[Sample, ...]
    final: bool
    agent_reports: tuple[AgentReport, ...] = ()
    health_changed: bool = False
    faults_started: tuple[Fault, ...] = ()
    rotor_thrusts_n: np.ndarray | None = None


@dataclass(frozen=True)
class SimFacts:
    """What the sim's status says that only its driver knows: the run state (``idle``,
    ``running``, ``finished``), the step rate it measured [Hz], commands received before the
    start and while a node whose death is the failsafe was dead (not applied), the
    recorder's back-pressure (waits, newest recorded step), the nodes it was told are dead,
    the allocators of another graph it found (``conflicts``), the per-agent lockstep and
    real-time arrival counters (``StepBarrier``, ``RealtimeArrivals``), what an idle sim waits
    for (its start service), and the writers its subscriptions refused (``writers``: status
    values, ``coquad_ros.writers.TopicWriters.values``: ``foreign_writer TOPIC WRITER`` ->
    messages refused), and the changed agent reports whose readers did not acknowledge them
    in time (``status_ack_timeouts``); in real time the step timer (``ticks``), the steps'
    latency (``answers``) and what the host took from the sim's CPUs (``host_steal_ms``).
    """

    run_state: str
    step_rate_hz: float
    commands_before_start: int
    commands_while_dead: int
    record_waits: int
    recorded_step: int
    dead_nodes: tuple[str, ...]
    conflicts: tuple[str, ...]
    barrier: object
    arrivals: object
    waiting_for: str = "the start"
    writers: tuple[tuple[str, int], ...] = ()
    status_ack_timeouts: int = 0
    ticks: object = None             # real time: the step timer's ``TickTiming``
    answers: object = None           # real time: the steps' ``AnswerLatency``
    host_steal_ms: float | None = None   # real time: the host's steal of the sim's CPUs [ms]


class SimCore:
    """The plant, the agents' command watchdog and the sensors, stepped at the control rate.

    ``values``: the sim's parameter values (``coquad_sim.config.SIM_NODE_PARAMETERS``).
    Raises ValueError naming the parameter when one is invalid."""

    def __init__(self, values: dict) -> None:
        self.plant_config, self.config = configs_from_parameters(values)
        self.model = VehicleModel.from_description(vehicle_from_parameters(values))
        truth = truth_vehicle(self.model.vehicle, self.plant_config.air)
        self.plant = Plant(VehicleModel.from_description(truth) if truth is not self.model.vehicle
                           else self.model, self.plant_config)
        #: how the flown vehicle differs from the one the other nodes believe ("" if not)
        self.mismatch = describe(self.model.vehicle, truth)
        n = self.n_agents = self.model.n_agents
        self.watchdog = CommandWatchdog(
            n, CommandLimits.from_model(self.model, self.config.command_range_margin),
            self.config.watchdog_timeout_s, self.config.failsafe, hover_commands(self.model))
        self.sensing = sensor_config(values)
        self.suite = (SensorSuite(self.model, self.sensing, self.plant_config.control_rate_hz)
                      if self.sensing.enabled else None)
        self.rate_hz = self.plant_config.control_rate_hz
        self.period_s = self.plant_config.control_period_s
        self.final_step = (round(self.config.duration_s * self.rate_hz)
                           if self.config.duration_s > 0 else None)
        self.wind_every_step = self.plant_config.air.wind_enabled
        self.step = 0
        self._commands = hover_commands(self.model)
        self.fault_schedule = FaultSchedule(n, self.rate_hz, parse_all(self.config.faults, n))
        self._acting: list[Fault] = []
        self.fault_effect = FaultEffect.healthy(n)
        self.reporter = AgentReporter(n, max(1, round(self.config.status_period_s
                                                      * self.rate_hz)))

    # ------------------------------------------------------------------ time
    def stamp_ns(self, k: int) -> int:
        """[ns] the stamp of step ``k`` (exact: integer nanoseconds of ``k / rate``)."""
        return round(k * 1e9 / self.rate_hz)

    @property
    def sim_time_s(self) -> float:
        return self.step * self.period_s

    # ------------------------------------------------------------------ stepping
    def start(self, now_s: float) -> SimStep:
        """Step 0: the watchdog's clock starts at ``now_s``."""
        self.step = 0
        self.watchdog.reset(now_s)
        return self._observe()

    def offer(self, j: int, thrust_n: float, mx: float, my: float, mz: float,
              now_s: float) -> bool:
        """Agent ``j``'s (0-based) command for the next advance; False if the watchdog
        rejects it (``rejection(j)`` says why)."""
        return self.watchdog.offer(j, thrust_n, mx, my, mz, now_s)

    def rejection(self, j: int) -> tuple[str, int]:
        """Why agent ``j``'s last command was rejected, and how many were."""
        return self.watchdog.last_reason[j], self.watchdog.rejected[j]

    def apply(self, now_s: float, force_failsafe: tuple[int, ...] = ()) -> tuple[int, ...]:
        """Choose the commands of the next period: each agent's newest valid one, or its
        failsafe when stale or in ``force_failsafe``. Returns the agents (0-based) whose
        failsafe engaged or released (still at this step: ``failsafe_events``, ``status``)."""
        self._commands = self.watchdog.commands(now_s, force_failsafe)
        return tuple(self.watchdog.changed)

    def advance(self) -> SimStep:
        """Integrate one control period under the applied commands; observe the next step."""
        self.plant.advance(self._commands)
        self.step += 1
        return self._observe()

    def inject(self, text: str) -> tuple[int, Fault]:
        """Schedule the fault of ``text`` (now: at the next step observed); the step it acts
        from. Raises ``FaultError`` (a ValueError) with the reason it is refused."""
        fault = parse(text, self.n_agents)
        return self.fault_schedule.add(fault), fault

    def _act(self, k: int) -> tuple[Fault, ...]:
        """The faults due at step ``k`` start acting: the plant's rotors, the links."""
        due = self.fault_schedule.due(k)
        if not due:
            return due
        self._acting += due
        e = self.fault_effect = FaultEffect.of(self.n_agents, self._acting)
        self.plant.set_rotor_faults(e.factor, e.stopped)
        for j, lost in enumerate(e.link_lost):
            if lost:
                self.watchdog.lose_link(j)
        return due

    def _observe(self) -> SimStep:
        k, c, plant = self.step, self.config, self.plant
        started = self._act(k)
        reports, changed = self.reporter.release(k, self.fault_effect, self.watchdog.engaged)
        ns = self.stamp_ns(k)
        samples = tuple(self.suite.step(truth_of(plant, ns))) if self.suite is not None else ()
        x = plant.observed_state() if self.suite is None else plant.true_state()
        q = None
        if k % c.odometry_decimation == 0:
            # the integrated attitude, or with noise the noisy Euler angles' (odometry and
            # state then agree)
            q = plant.quaternion if not plant.noise.enabled else quat_from_euler(x[ly.EULER])
        markers = k % c.marker_decimation == 0
        wind = (tuple(float(v) for v in plant.wind.velocity_ned_m_s)
                if self.wind_every_step or markers else None)
        final = self.final_step is not None and k >= self.final_step
        return SimStep(k, ns, x, q, markers, wind, samples, final, reports, changed, started,
                       plant.rotor_thrusts_n if markers else None)

    # ------------------------------------------------------------------ settings
    def reconfigure(self, **changes) -> None:
        """Change in-flight settings of the sim's config (validated; raises ValueError)."""
        config = replace(self.config, **changes)
        self.watchdog.configure(config.watchdog_timeout_s, config.failsafe)
        self.config = config

    # ------------------------------------------------------------------ reporting
    def failsafe_events(self, changed: tuple[int, ...]) -> list[Event]:
        """The log lines of failsafe changes (``apply``'s)."""
        wd, out = self.watchdog, []
        for j in changed:
            if wd.engaged[j]:
                out.append(Event(f"failsafe {j}", "warning",
                                 f"agent_{j + 1}: no valid command for more than "
                                 f"{wd.timeout_s:g} s: failsafe '{wd.failsafe}' engaged at "
                                 f"step {self.step}"))
            else:
                out.append(Event(f"failsafe {j}", "info", f"agent_{j + 1}: commands back, "
                                 f"failsafe released at step {self.step}"))
        return out

    def status(self, facts: SimFacts) -> Status:
        """The sim's status (``sim: plant`` on /diagnostics), stamped by the caller with
        ``stamp_ns(step)``."""
        wd, n = self.watchdog, self.n_agents
        engaged = [f"agent_{j + 1}" for j in range(n) if wd.engaged[j]]
        if facts.run_state == "finished":
            level, message = OK, f"finished at t = {self.sim_time_s:g} s (step {self.step})"
        elif facts.run_state == "idle":
            level, message = OK, (f"idle: waiting for {facts.waiting_for}"
                                  + (" (autostart: waiting for the graph)"
                                     if self.config.autostart else ""))
        elif engaged:
            level, message = WARN, f"failsafe '{wd.failsafe}' engaged: {', '.join(engaged)}"
        elif foreign := [k.split(" ", 1)[1] for k, _n in facts.writers
                         if k.startswith("foreign_writer ")]:
            level, message = WARN, f"running, refusing foreign writers: {', '.join(foreign)}"
        elif self.fault_schedule.acted:
            level, message = WARN, (f"running ({self.config.mode}), plant faults: "
                                    + self.fault_schedule.describe_acted())
        else:
            level, message = OK, f"running ({self.config.mode})"
        values = [
            ("mode", self.config.mode),
            ("state", facts.run_state),
            ("step", self.step),
            ("sim_time_s", f"{self.sim_time_s:.6f}"),
            ("step_rate_hz", f"{facts.step_rate_hz:.1f}"),
            ("real_time_factor", f"{facts.step_rate_hz / self.rate_hz:.3f}"),
            ("landed", self.plant.landed),
            ("touchdowns", self.plant.touchdowns),
            ("failsafe", wd.failsafe),
            ("failsafe_engaged", bool(engaged)),
            ("commands_before_start", facts.commands_before_start),
            ("commands_while_dead", facts.commands_while_dead),
            ("record_waits", facts.record_waits),
            ("recorded_step", facts.recorded_step),
            ("dead_nodes", ",".join(sorted(facts.dead_nodes))),
            ("conflicts", "; ".join(facts.conflicts)),
            ("plant_faults", self.fault_schedule.describe_acted()),
            ("pending_faults", len(self.fault_schedule.pending)),
            ("status_ack_timeouts", facts.status_ack_timeouts),
            *facts.writers,
        ]
        if facts.ticks is not None:
            values += [("ticks_late", facts.ticks.late), ("ticks_skipped", facts.ticks.skipped),
                       ("tick_late_max_ms", round(facts.ticks.late_max_s * 1e3, 3))]
        if facts.host_steal_ms is not None:
            values.append(("host_steal_ms", round(facts.host_steal_ms)))
        if facts.answers is not None:
            a = facts.answers
            values += [("answered_steps", a.count),
                       *((f"answer_p{p}_ms", round(a.percentile_s(p) * 1e3, 3)) for p in (50, 99)),
                       ("answer_max_ms", round(a.max_s * 1e3, 3))]
        br, ar = facts.barrier, facts.arrivals
        for j in range(n):
            a = f"agent_{j + 1}."
            values += [
                (a + "watchdog", f"failsafe:{wd.failsafe}" if wd.engaged[j] else "ok"),
                (a + "accepted", wd.accepted[j]),
                (a + "rejected", wd.rejected[j]),
                (a + "last_reject_reason", wd.last_reason[j] or ""),
                (a + "stale", br.stale[j]),
                (a + "duplicate", br.duplicate[j]),
                (a + "future", br.future[j]),
                (a + "lockstep_timeouts", br.timeouts[j]),
                (a + "late", ar.late[j]),
                (a + "missing", ar.missing[j]),
                (a + "failsafe_engagements", wd.engagements[j]),
                (a + "unheard", wd.unheard[j]),
            ]
        return Status("sim: plant", level, message, tuple(values))
