"""Which readings make an estimator step, and when it is complete. Pure (no ROS): the
``estimator`` node parses each message into a ``Reading`` (``core.read``) and hands it here
with the manifests and commands; each call returns the steps it completed, fused by the
``EstimatorCore``, for the node to publish. By ``step_source`` (``EstimatorConfig``):

- ``manifest`` (lockstep, the sim): step k is fused once the sim's ``coquad/sensor_step`` of
  step k is in *and* every reading it announces (per topic, in the order received: one writer
  per topic, reliable, so the order is the sim's);
- ``imu``, ``odometry``: step on each set of the stepping kind's readings of one stamp, one
  per agent (an agent silent for ``agent_timeout_s`` of the others' stamps is left out); the
  step counts from 0;
- ``timer``: step at each ``timer`` call with what has arrived.

The odometry profile also takes every agent's commands (``command``): a complete set of one
stamp goes to ``EstimatorCore.add_commands``. In lockstep (``lockstep`` true) a step waits for
the commands that answered the previous state, from every agent, unless a newer step's
readings show the plant went on without them; in real time they are used as they arrive.

    asm = StepAssembler(core, sensor_topics, now_ns)   # now_ns: the node's clock [ns]
    for f in asm.sensor(name, reading): publish(f)     # Fused: step, stamp_ns, out
    asm.manifest(step, stamp_ns, {topic: count}); asm.command(j, stamp_ns, row); asm.timer(t)
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable, Iterable
from dataclasses import dataclass

from coquad_estimation.core import EstimatorCore, EstimatorStep, Reading


@dataclass(frozen=True)
class Fused:
    """What one call produced, in order: a fused step ``step`` stamped ``stamp_ns`` (``out``:
    its state, status and events), or (``step`` None) the events of a set of commands.
    ``on_stamp``: the step is stamped by its messages (the node's clock follows it), not by a
    timer."""

    step: int | None
    stamp_ns: int
    out: EstimatorStep
    on_stamp: bool = True


class StepAssembler:
    """Collects the readings, manifests and commands of ``core``'s steps (see the module).

    ``sensor_topics``: the topics read (``coquad_ros.sensor_messages.SensorTopic``: ``name``,
    ``channel.name``, ``agent``); ``now_ns``: the node's clock [ns] (real time: when a late
    command acts)."""

    def __init__(self, core: EstimatorCore, sensor_topics: Iterable,
                 now_ns: Callable[[], int]) -> None:
        self.core, self.config, self.n, self.now_ns = core, core.config, core.n, now_ns
        topics = list(sensor_topics)
        self._kind = {t.name: t.channel.name for t in topics}
        self._queues: dict[str, deque[Reading]] = {t.name: deque() for t in topics}
        by_agent = {t.agent: t.name for t in topics if t.channel.name == self.config.step_source}
        #: the stepping kind's topic of each agent, in agent order (imu, odometry)
        self._heads = [self._queues[by_agent[j]] for j in sorted(by_agent)]
        self._head_names = [by_agent[j] for j in sorted(by_agent)]
        self._manifests: dict[int, tuple[int, dict[str, int]]] = {}   # step -> stamp, counts
        self._next_step: int | None = None
        self._command_sets: dict[int, dict[int, list[float]]] = {}  # stamp -> agent -> row
        self._commanded_ns: int | None = None       # stamp of the newest complete set
        self._last_fused_ns: int | None = None
        self._plant_ns = -1                           # stamp of the newest manifest
        self._hw_step = 0

    @property
    def last_fused_ns(self) -> int | None:
        """[ns] the stamp of the last step fused (None: none yet)."""
        return self._last_fused_ns

    def _step(self, k: int, t_ns: int, taken: dict[str, list[Reading]],
              on_stamp: bool = True) -> Fused:
        out = self.core.step(k, t_ns, [r for rs in taken.values() for r in rs])
        self._last_fused_ns = t_ns
        return Fused(k, t_ns, out, on_stamp)

    # ------------------------------------------------------------------ commands
    def command(self, j: int, t_ns: int, row: list[float]) -> list[Fused]:
        """Agent ``j``'s (0-based) command ``(T, Mx, My, Mz)`` answering the state stamped
        ``t_ns``."""
        if self._commanded_ns is not None and t_ns <= self._commanded_ns:
            return []                             # a replay (transient local) or late
        got = self._command_sets.setdefault(t_ns, {})
        got[j] = row
        if len(got) < self.n:
            # a set an agent never completes (its commands stopped) goes after history_s
            keep = t_ns - round(self.config.history_s * 1e9)
            for old in [s for s in self._command_sets if s < keep]:
                del self._command_sets[old]
            return []
        fused = []
        for old in [s for s in self._command_sets if s <= t_ns]:
            done = self._command_sets.pop(old)
            if old == t_ns:
                events = self.core.add_commands(self._applied_ns(t_ns),
                                                [r for _, r in sorted(done.items())])
                fused.append(Fused(None, t_ns, EstimatorStep(None, None, events)))
        self._commanded_ns = t_ns
        if self.config.step_source == "manifest":
            fused += self._try_steps()
        elif self.config.step_source == "odometry":
            fused += self._try_stamp_step()
        return fused

    def _applied_ns(self, stamp: int) -> int:
        """When the plant applies the commands of the state stamped ``stamp``. Lockstep: from
        that state on. Real time: a command acts from when it reaches the vehicle, and the
        estimator hears it about then, so from the newest time it knows the plant at, if
        later: the sim's newest manifest (the sim holds a late command until its next step),
        the node's clock (the system clock with real vehicles; on sim time the last step
        fused)."""
        if self.config.lockstep:
            return stamp
        return max(stamp, self._plant_ns, self.now_ns())

    def _commands_due(self, newer: bool) -> bool:
        """Lockstep, odometry profile: the commands that answered the last fused state are
        in (or ``newer``: a later step's messages show the plant went on without them)."""
        if self.config.profile != "odometry" or not self.config.lockstep \
                or self._last_fused_ns is None or newer:
            return True
        return self._commanded_ns is not None and self._commanded_ns >= self._last_fused_ns

    # ------------------------------------------------------------------ inputs
    def sensor(self, name: str, reading: Reading) -> list[Fused]:
        """A reading received on topic ``name``."""
        self._queues[name].append(reading)
        if self.config.step_source == "manifest":
            return self._try_steps()
        if self._kind[name] == self.config.step_source:
            return self._try_stamp_step()
        return []

    def manifest(self, step: int, t_ns: int, counts: dict[str, int]) -> list[Fused]:
        """The sim's manifest of ``step`` (stamp ``t_ns``): the readings per topic it sent."""
        self._manifests[step] = (t_ns, counts)
        self._plant_ns = max(self._plant_ns, t_ns)
        if self._next_step is None or step < self._next_step:
            self._next_step = step
        return self._try_steps()

    def _try_steps(self) -> list[Fused]:
        fused = []
        while self._next_step in self._manifests:
            k = self._next_step
            t_ns, counts = self._manifests[k]
            if any(len(self._queues.get(t, ())) < c for t, c in counts.items() if c):
                break
            if not self._commands_due(k + 1 in self._manifests):
                break
            del self._manifests[k]
            taken = {t: [self._queues[t].popleft() for _ in range(c)]
                     for t, c in counts.items() if c and t in self._queues}
            fused.append(self._step(k, t_ns, taken))
            self._next_step += 1
        return fused

    def _try_stamp_step(self) -> list[Fused]:
        """Step on each set of the stepping kind's readings (IMU or odometry) of one stamp,
        one per agent, with every other reading that has arrived.

        An agent that falls silent while another's samples run more than ``agent_timeout_s``
        past the oldest one waiting is left out of that step (the odometry fusion reports it
        lost, the IMU estimator skips the step with a warning): one vehicle that stops must
        not stall the state, nor let the others' samples pile up. A sample stamped at or
        before the last step fused (a backlog delivered late) is dropped and counted
        ``too_old``: the state's stamp never goes back."""
        heads, kind, fused = self._heads, self.config.step_source, []
        wait_ns = round(self.config.agent_timeout_s * 1e9)
        while any(heads):
            last = self._last_fused_ns
            if last is not None:
                for q in heads:
                    while q and q[0].stamp_ns <= last:
                        q.popleft()
                        self.core.fusion.counters.too_old += 1
                if not any(heads):
                    break
            stamps = [q[0].stamp_ns for q in heads if q]
            if all(heads):
                t = max(stamps)
                for q in heads:                  # drop samples no other agent has
                    if q[0].stamp_ns < t:
                        q.popleft()
                if not all(heads) or any(q[0].stamp_ns != t for q in heads):
                    continue
                newer = any(len(q) > 1 for q in heads)
            else:
                t = min(stamps)
                if max(q[-1].stamp_ns for q in heads if q) - t <= wait_ns:
                    break                        # the silent agents may yet answer
                newer = True
            if not self._commands_due(newer):
                break
            taken = {name: list(q) for name, q in self._queues.items()
                     if self._kind[name] != kind}
            for name in taken:
                self._queues[name].clear()
            for name, q in zip(self._head_names, heads):
                if q and q[0].stamp_ns == t:
                    taken[name] = [q.popleft()]
            fused.append(self._step(self._hw_step, t, taken))
            self._hw_step += 1
        return fused

    def timer(self, now_ns: int) -> list[Fused]:
        """The ``timer`` step source's tick at ``now_ns``: a step with what has arrived (none
        before any vehicle is heard from)."""
        taken = {name: list(q) for name, q in self._queues.items() if q}
        if not taken and not self.core.heard_from_any:
            return []                             # no vehicle heard from yet
        for q in self._queues.values():
            q.clear()
        fused = self._step(self._hw_step, now_ns, taken, on_stamp=False)
        self._hw_step += 1
        return [fused]
