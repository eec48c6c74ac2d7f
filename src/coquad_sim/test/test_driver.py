"""The sim's run control (coquad_sim.driver.SimDriver), pure: the lockstep barrier steps the
core when every agent has answered, the record gate holds a step until the recorder's
progress, a dead command-path node's commands are not applied, and the run ends at
``duration_s`` with a final status."""

from __future__ import annotations

from coquad_sim.config import SIM_NODE_PARAMETERS
from coquad_sim.core import SimCore
from coquad_sim.driver import SimDriver
from coquad_sim.lockstep import AnswerLatency


class Graph:
    recorder = False

    def recorder_present(self) -> bool:
        return self.recorder

    def connected(self) -> bool:
        return True

    def unmatched(self) -> list[str]:
        return []

    def unrecorded(self) -> list[str]:
        return []

    def conflicts(self) -> list[str]:
        return []


class Output:
    def __init__(self) -> None:
        self.steps, self.statuses, self.events, self.ticking_calls = [], [], [], []
        self.order: list[tuple[str, int]] = []

    def publish(self, out) -> None:
        self.steps.append(out.step)
        self.order.append(("state", out.step))

    def telemetry(self, out) -> None:
        self.order.append(("telemetry", out.step))

    def diagnostics(self, status, stamp_ns: int) -> None:
        self.statuses.append(dict(status.values)["state"])
        self.values = dict(status.values)
        self.order.append(("status", dict(status.values)["step"]))

    def log(self, event) -> None:
        self.events.append(event.key)

    def ticking(self, on: bool) -> None:
        self.ticking_calls.append(on)


def _driver(wall=lambda: 0.0, **values) -> tuple[SimDriver, Graph, Output]:
    v = {s.name: s.default for s in SIM_NODE_PARAMETERS}
    v.update(values)
    core = SimCore(v)
    graph, out = Graph(), Output()
    return SimDriver(core, graph, out, wall=wall), graph, out


def _answer(d: SimDriver, step: int) -> None:
    hover = d.core.model.weight_n / d.core.n_agents
    for j in range(d.core.n_agents):
        d.command(j, step, hover, 0.0, 0.0, 0.0)


def test_lockstep_steps_when_every_agent_answered():
    d, _, out = _driver(duration_s=0.02)           # 5 steps at 250 Hz
    d.command(0, 0, 1.0, 0.0, 0.0, 0.0)            # before the start: not applied
    assert d.request_start() == (True, "started (lockstep)") and out.steps == [0]
    d.command(0, 0, 1.0, 0.0, 0.0, 0.0)
    d.command(0, 0, 1.0, 0.0, 0.0, 0.0)            # a duplicate completes nothing
    d.command(1, 1, 1.0, 0.0, 0.0, 0.0)            # a future step: ignored
    assert out.steps == [0] and d.barrier.duplicate == [1, 0] and d.barrier.future == [0, 1]
    d.command(1, 0, 1.0, 0.0, 0.0, 0.0)
    assert out.steps == [0, 1]
    for k in range(1, 5):
        _answer(d, k)
    assert out.steps == [0, 1, 2, 3, 4, 5] and d.finished and not d.running
    assert out.statuses[-1] == "finished" and out.ticking_calls == [False]
    assert d.request_start() == (False, "the run has finished")


def test_the_record_gate_holds_a_step_until_the_recorders_progress():
    d, graph, out = _driver(record_window_steps=2)
    graph.recorder = True
    d.start()
    _answer(d, 0)
    assert out.steps == [0, 1]                     # 0..1 within the window of nothing recorded
    _answer(d, 1)
    assert out.steps == [0, 1] and d.gate.waits == 1
    d.progress(0)
    assert out.steps == [0, 1, 2]


def test_a_dead_command_path_node_stops_the_commands_and_engages_the_failsafe():
    d, _, out = _driver()
    d.start()
    assert d.node_event("allocator", "bogus", True)[0] is False
    accepted, message = d.node_event("controller", "died", True)
    assert accepted and "failsafe" in message and d.dead_nodes == ("controller",)
    assert out.steps == [0, 1]                     # the check stepped on at once, agents lost
    _answer(d, 1)
    assert out.steps == [0, 1] and "failsafe 0" in out.events
    assert d.node_event("controller", "respawned", True)[0] and d.dead_nodes == ()


def test_real_time_telemetry_and_status_wait_for_the_next_tick():
    """With the state they would run before the controller on its CPU: in real time a step's
    telemetry and periodic status go out at the next tick, before its state, when an agent
    has not answered the step; in lockstep, and at the last step, with the state."""
    d, _, out = _driver(mode="realtime", duration_s=0.02, diagnostics_period_s=0.01,
                        realtime_warmup_steps=0)
    assert d.request_start()[0]
    assert out.order == [("state", 0)]
    d.tick()
    assert out.order == [("state", 0), ("telemetry", 0), ("state", 1)]
    while d.running:
        d.tick()
    steps = [k for kind, k in out.order if kind == "state"]
    assert steps == list(range(6))
    statuses = [i for i, (kind, _) in enumerate(out.order) if kind == "status"]
    assert statuses and all(out.order[i - 1][0] == "telemetry" for i in statuses[:-1])
    assert out.order[-3:-1] == [("state", 5), ("telemetry", 5)]   # the last: at once
    d, _, out = _driver(duration_s=0.02)
    d.request_start()
    assert out.order == [("state", 0), ("telemetry", 0)]


def test_real_time_telemetry_goes_out_when_every_agent_has_answered():
    """The chain is idle from the last agent's answer to the next tick: the step's telemetry
    and status go out then, not in front of the next state."""
    d, _, out = _driver(mode="realtime", duration_s=0.04, diagnostics_period_s=0.01,
                        realtime_warmup_steps=0)
    assert d.request_start()[0]
    for k in range(3):
        d.command(0, k, 6.0, 0.0, 0.0, 0.0)
        assert out.order[-1] == ("state", k)          # agent_2 has not answered yet
        d.command(1, k, 6.0, 0.0, 0.0, 0.0)
        assert out.order[-1][0] in ("telemetry", "status") and ("telemetry", k) in out.order
        n = len(out.order)
        d.command(1, k, 6.0, 0.0, 0.0, 0.0)           # a duplicate: nothing more
        assert len(out.order) == n
        d.tick()
        assert out.order[-1] == ("state", k + 1)       # the tick: the state alone
    assert any(kind == "status" for kind, _ in out.order[1:])


def test_real_time_status_counts_the_late_and_skipped_ticks():
    """The step timer's ticks against t0 + n period: one 0.6-period late (late), one 2.3
    periods late (rcl skipped two periods: skipped, and late by 0.3 of the newest), on time
    again after it; lockstep has no such values."""
    clock = [10.0]
    d, _, out = _driver(wall=lambda: clock[0], mode="realtime", duration_s=1.0,
                        diagnostics_period_s=10.0, realtime_warmup_steps=0)
    period = d.core.period_s
    d.request_start()
    for n, behind in ((1, 0.0), (2, 0.6), (3, 0.1), (6, 0.3), (7, 0.0)):
        clock[0] = 10.0 + (n + behind) * period
        d.tick()
    d.publish_diagnostics()
    v = out.values
    assert (v["ticks_late"], v["ticks_skipped"]) == (1, 2)
    assert v["tick_late_max_ms"] == round(0.6 * period * 1e3, 3)
    d, _, out = _driver(duration_s=1.0)
    d.request_start()
    d.publish_diagnostics()
    assert "ticks_late" not in out.values


def test_real_time_status_says_what_the_host_took_from_the_step_timers_start():
    """The host's steal of the sim's CPUs, counted from the step timer's start (a pause of the
    VM before it is not the flight's); lockstep has no such value."""
    from coquad_sim.host_steal import HostSteal

    steal = {0: 40.0}
    v = {s.name: s.default for s in SIM_NODE_PARAMETERS}
    v.update(mode="realtime", duration_s=1.0, realtime_warmup_steps=0)
    out = Output()
    d = SimDriver(SimCore(v), Graph(), out, wall=lambda: 0.0,
                  host_steal=HostSteal({0}, read=lambda: dict(steal)))
    d.publish_diagnostics()
    assert "host_steal_ms" not in out.values          # the timer has not started
    d.request_start()
    steal[0] = 140.0
    d.publish_diagnostics()
    assert out.values["host_steal_ms"] == 100
    v.update(mode="lockstep")
    d = SimDriver(SimCore(v), Graph(), out := Output(), wall=lambda: 0.0,
                  host_steal=HostSteal({0}, read=lambda: dict(steal)))
    d.request_start()
    d.publish_diagnostics()
    assert "host_steal_ms" not in out.values


def test_real_time_status_gives_the_latency_from_each_state_to_its_last_command():
    """States out at each tick, answered 0.3 ms (agent 1) and 0.4 ms (agent 2) later, one
    step answered only after the next tick (at 1.05 periods): the latency is the last
    agent's, the late one in the maximum; lockstep has no such values."""
    clock = [0.0]
    d, _, out = _driver(wall=lambda: clock[0], mode="realtime", duration_s=1.0,
                        diagnostics_period_s=10.0, realtime_warmup_steps=0)
    period, hover = d.core.period_s, d.core.model.weight_n / 2
    d.request_start()
    for k in range(10):
        t0 = k * period
        clock[0] = t0 + 0.3e-3
        d.command(0, k, hover, 0.0, 0.0, 0.0)
        if k != 5:
            clock[0] = t0 + 0.4e-3
            d.command(1, k, hover, 0.0, 0.0, 0.0)
        clock[0] = t0 + period
        if k == 5:
            d.tick()
            clock[0] = t0 + 1.05 * period
            d.command(1, k, hover, 0.0, 0.0, 0.0)       # late: state 6 is out
        else:
            d.tick()
    d.publish_diagnostics()
    v = out.values
    assert v["answered_steps"] == 10 and v["agent_2.late"] == 1
    assert 0.4 <= v["answer_p50_ms"] <= 0.4 + 1e3 * AnswerLatency.BIN_S
    assert v["answer_max_ms"] == round(1.05 * period * 1e3, 3) == v["answer_p99_ms"]
    d, _, out = _driver(duration_s=1.0)
    d.request_start()
    d.publish_diagnostics()
    assert "answer_p99_ms" not in out.values


def test_real_time_steps_on_the_answers_through_the_warm_up_then_on_the_timer():
    """The first realtime_warmup_steps are paced by the answers (no tick yet, a duplicate or
    a future step does not advance); the timer starts with the last of them, and from then a
    step waits for its tick whatever the answers."""
    clock = [0.0]
    d, _, out = _driver(wall=lambda: clock[0], mode="realtime", duration_s=1.0,
                        realtime_warmup_steps=3)
    d.request_start()
    assert out.steps == [0] and out.ticking_calls == []
    d.command(0, 0, 6.0, 0.0, 0.0, 0.0)
    d.command(0, 0, 6.0, 0.0, 0.0, 0.0)           # a duplicate
    d.command(1, 1, 6.0, 0.0, 0.0, 0.0)           # a future step
    assert out.steps == [0]
    for k in range(3):
        _answer(d, k)
    assert out.steps == [0, 1, 2, 3] and out.ticking_calls == [True]
    _answer(d, 3)
    assert out.steps == [0, 1, 2, 3]              # on the timer now
    clock[0] += d.core.period_s
    d.tick()
    assert out.steps == [0, 1, 2, 3, 4]
    d.publish_diagnostics()
    assert out.values["agent_1.missing"] == 0 and out.values["ticks_late"] == 0


def test_the_warm_up_ends_when_an_answer_takes_the_lockstep_timeout_or_a_node_dies():
    clock = [0.0]
    d, _, out = _driver(wall=lambda: clock[0], mode="realtime", duration_s=1.0,
                        realtime_warmup_steps=10, lockstep_timeout_s=2.0)
    d.request_start()
    _answer(d, 0)
    clock[0] = 1.9
    d.check()
    assert out.ticking_calls == []
    clock[0] = 2.1
    d.check()
    assert out.ticking_calls == [True] and "warmup" in out.events and out.steps == [0, 1]
    d, _, out = _driver(mode="realtime", duration_s=1.0, realtime_warmup_steps=10)
    d.request_start()
    d.node_event("controller", "died", True)
    assert out.ticking_calls == [True]
