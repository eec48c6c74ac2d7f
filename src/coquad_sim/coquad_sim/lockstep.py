"""Bookkeeping of command arrivals and ticks: the lockstep barrier, real-time lateness counters
and the real-time answers' latency.

Pure and clock-free (docs/interfaces.md, "The step protocol"). Agent indices are 0-based here;
the node names agents 1-based (``agent_j``).
"""

from __future__ import annotations

from bisect import bisect_left
from collections import deque
from enum import Enum
from itertools import accumulate


class Arrival(Enum):
    ACCEPTED = "accepted"    # first command of agent j for the awaited step
    DUPLICATE = "duplicate"  # a second command for the awaited step (the first one counts)
    STALE = "stale"          # answers an older step: ignored
    FUTURE = "future"        # answers a step not published yet: ignored (protocol error)


class StepBarrier:
    """Which agents' commands for step ``k`` have arrived (lockstep).

    An agent that timed out is *lost*: the barrier stops waiting for it (its failsafe applies
    at every step) until it answers the current step again, so a dead driver or controller
    costs one ``lockstep_timeout_s``, not one per step.
    """

    def __init__(self, n_agents: int) -> None:
        self.n_agents = n_agents
        self.step = 0
        self._arrived = [False] * n_agents
        self._count = 0
        self.stale = [0] * n_agents
        self.duplicate = [0] * n_agents
        self.future = [0] * n_agents
        self.timeouts = [0] * n_agents
        self.lost = [False] * n_agents

    def begin(self, step: int) -> None:
        """Start waiting for the commands that answer ``step`` (lost agents are not awaited)."""
        self.step = step
        self._arrived = list(self.lost)
        self._count = sum(self.lost)

    def offer(self, j: int, step: int) -> Arrival:
        """Register agent ``j``'s command answering ``step``."""
        if self.lost[j] and step >= self.step - 1:
            # back (it answers the current or the previous state)
            self.lost[j] = False
            if step == self.step:
                return Arrival.ACCEPTED         # counted already (at begin)
            # the previous state: its answer to the current one is awaited now, and accepted
            # (counted as arrived at begin, it would be a duplicate that completes nothing)
            self._arrived[j] = False
            self._count -= 1
            self.stale[j] += 1
            return Arrival.STALE
        if step == self.step:
            if self._arrived[j]:
                self.duplicate[j] += 1
                return Arrival.DUPLICATE
            self._arrived[j] = True
            self._count += 1
            return Arrival.ACCEPTED
        if step < self.step:
            self.stale[j] += 1
            return Arrival.STALE
        self.future[j] += 1
        return Arrival.FUTURE

    @property
    def complete(self) -> bool:
        return self._count == self.n_agents

    def missing(self) -> tuple[int, ...]:
        """0-based agents still awaited for the current step."""
        return tuple(j for j in range(self.n_agents) if not self._arrived[j])

    def time_out(self) -> tuple[int, ...]:
        """Give up waiting: count a timeout for each missing agent, mark it lost, return them."""
        missing = self.missing()
        for j in missing:
            self.timeouts[j] += 1
            self.lost[j] = True
        return missing

    def lost_agents(self) -> tuple[int, ...]:
        """0-based agents given up on (their failsafe applies)."""
        return tuple(j for j in range(self.n_agents) if self.lost[j])


class RealtimeArrivals:
    """Late and missing commands when the sim steps on the wall clock.

    A command is *late* when it answers a step older than the latest published one (the next
    state was out before it arrived). At each tick an agent is *missing* when no command for
    the state just integrated from (or newer) has arrived.
    """

    def __init__(self, n_agents: int) -> None:
        self.n_agents = n_agents
        self.last_step = [-1] * n_agents
        self.late = [0] * n_agents
        self.missing = [0] * n_agents

    def offer(self, j: int, step: int, published_step: int) -> bool:
        """Register a command; return False (and count it) when it is late."""
        if step > self.last_step[j]:
            self.last_step[j] = step
        if step < published_step:
            self.late[j] += 1
            return False
        return True

    @property
    def answered_step(self) -> int:
        """The newest step every agent has answered (or a newer one); -1 before."""
        return min(self.last_step)

    def answered(self, published_step: int) -> bool:
        """Has every agent answered ``published_step`` (or a newer step)?"""
        return self.answered_step >= published_step

    def tick(self, published_step: int) -> None:
        """Called before integrating from ``published_step``: count agents that did not answer."""
        for j in range(self.n_agents):
            if self.last_step[j] < published_step:
                self.missing[j] += 1


class TickTiming:
    """Real time: the step timer's ticks against their schedule ``t0 + n period_s`` (the timer
    and the times given here on one monotonic clock).

    rcl calls a timer once however late it is and skips the periods already past
    (``rcl_timer_call``): ``skipped`` counts those (the sim fell behind the wall clock by as
    many steps); ``late`` the ticks that came more than half a period after their time (the
    state went out with less than half a period left for its commands); ``late_max_s`` the
    latest.
    """

    def __init__(self, period_s: float) -> None:
        self.period_s = period_s
        self.late = 0
        self.skipped = 0
        self.late_max_s = 0.0
        self._t0_s: float | None = None
        self._n = 0

    def begin(self, t0_s: float) -> None:
        """The timer was created at ``t0_s``: its first tick is due a period later."""
        self._t0_s, self._n = t0_s, 0

    def tick(self, now_s: float) -> float:
        """A tick at ``now_s``; returns how late it came [s] against the newest period due."""
        if self._t0_s is None:
            return 0.0
        self._n += 1
        behind = now_s - (self._t0_s + self._n * self.period_s)
        if behind >= self.period_s:
            missed = int(behind // self.period_s)
            self.skipped += missed
            self._n += missed
            behind -= missed * self.period_s
        self.late_max_s = max(self.late_max_s, behind)
        self.late += behind > 0.5 * self.period_s
        return behind


class AnswerLatency:
    """Real time: how long each step took to be answered, from its state's publish to the
    moment every agent had a command for that step or a newer one (one monotonic clock), the
    state-to-command latency of the control loop measured at its two ends.

    Kept as a histogram of ``BIN_S`` bins up to ``MAX_S`` (slower ones in the last bin, their
    maximum exact): a constant cost per step, however long the run. A percentile is the upper
    edge of its bin. Only the newest ``PENDING`` steps wait for their answers: a step still
    unanswered after them (an agent lost) has no latency, its agent counts as missing
    (``RealtimeArrivals``).
    """

    BIN_S = 25e-6
    MAX_S = 0.1
    PENDING = 64

    def __init__(self) -> None:
        self.count = 0
        self.max_s = 0.0
        self._bins = [0] * (round(self.MAX_S / self.BIN_S) + 1)
        self._pending: deque[tuple[int, float]] = deque(maxlen=self.PENDING)

    def sent(self, step: int, now_s: float) -> None:
        """State ``step`` went out at ``now_s``."""
        self._pending.append((step, now_s))

    def answered(self, step: int, now_s: float) -> None:
        """Every agent has answered ``step`` or a newer one, at ``now_s``."""
        pending = self._pending
        while pending and pending[0][0] <= step:
            latency = now_s - pending.popleft()[1]
            self.count += 1
            self.max_s = max(self.max_s, latency)
            self._bins[min(int(latency / self.BIN_S), len(self._bins) - 1)] += 1

    def percentile_s(self, p: float) -> float:
        """The ``p``-th percentile (0 < p <= 100) [s]: its bin's upper edge (the maximum if
        it is in the last bin); 0 before the first answer."""
        if not self.count:
            return 0.0
        i = bisect_left(list(accumulate(self._bins)), p / 100.0 * self.count)
        return self.max_s if i == len(self._bins) - 1 else min(self.max_s, (i + 1) * self.BIN_S)


class RecordGate:
    """Lockstep back-pressure: the sim may not run more than ``window_steps`` ahead of the
    recorder (its ``coquad/record_progress``), so no writer's history is overwritten before the
    recorder has it. ``window_steps`` 0, or no recorder in the graph: no gate."""

    def __init__(self, window_steps: int) -> None:
        self.window_steps = window_steps
        self.recorded = -1          # newest state step the recorder has written
        self.waits = 0              # steps the sim had to hold for the recorder

    def record(self, step: int) -> None:
        if step > self.recorded:
            self.recorded = step

    def allows(self, step: int, recorder_present: bool) -> bool:
        """May state ``step`` be published now?"""
        return (not recorder_present or self.window_steps <= 0
                or step - self.recorded <= self.window_steps)


class LostPacer:
    """While every agent is lost (dead or timed out), the sim steps on at real time from the
    moment of the loss, so that a failsafe interval lasts in sim time what it lasted on the
    wall (a respawned node finds the vehicle where the wall clock says it should be)."""

    def __init__(self, rate_hz: float) -> None:
        self.rate_hz = rate_hz
        self._since: tuple[float, int] | None = None   # (wall time, step) at the loss

    def reset(self) -> None:
        self._since = None

    def steps_due(self, now_s: float, step: int) -> int:
        """Steps to take now (the first call after a loss starts the count)."""
        if self._since is None:
            self._since = (now_s, step)
            return 0
        t0, k0 = self._since
        return max(0, k0 + int((now_s - t0) * self.rate_hz + 1e-6) - step)
