"""The record's progress, the step protocol's back-pressure (docs/interfaces.md): the newest
step that every per-step topic has reached in the record, reported on
``coquad/record_progress``. Pure: the recorder says which topic's message of which step it
wrote at which wall time, and asks once per batch of messages, and on its timer, what to
report.

    p = ProgressTracker()
    p.reached("/coquad/state", 12, now_s); p.reached("/coquad/reference", 11, now_s)
    p.update(now_s)      # True: step 11 entered a new block of PROGRESS_EVERY_STEPS
    p.recorded_step      # 11, what the recorder publishes; then p.reported()
"""

from __future__ import annotations

#: a report on entering each block of this many steps (and on the recorder's timer if moved)
PROGRESS_EVERY_STEPS = 10
#: [s] a per-step topic silent this long (its writer died) stops holding the progress back; a
#: sample the transport dropped is resent well within it (DDS heartbeats)
SILENT_TOPIC_S = 5.0
#: a per-step topic more than BEHIND_STEPS behind the newest and silent for BEHIND_SILENT_S
#: [s] stops holding it back at once: in lockstep every per-step topic is within a step of the
#: others unless its writer stopped (a dead command-path node, the sim flying the failsafe
#: without it), and a live topic of a busy recorder still delivers. The sim can then run at
#: most its record window plus BEHIND_STEPS past that topic, within the writers' history.
BEHIND_STEPS, BEHIND_SILENT_S = 10, 0.2


class ProgressTracker:
    """The newest step every live per-step topic has reached (``recorded_step``; -1: none)."""

    def __init__(self) -> None:
        self.recorded_step = -1
        self.reported_step = -1
        self._reached: dict[str, int] = {}    # per-step topic -> newest step recorded
        self._heard: dict[str, float] = {}    # per-step topic -> [s] wall time of that message
        self._moved = False                   # a topic moved since the last ``update``

    def reached(self, topic: str, step: int, wall_s: float) -> None:
        """A message of per-step ``topic`` at ``step`` was written at ``wall_s``."""
        self._reached[topic] = step
        self._heard[topic] = wall_s
        self._moved = True

    def update(self, now_s: float) -> bool:
        """Once per batch of messages: the progress from what they moved; True when it
        entered another block of ``PROGRESS_EVERY_STEPS`` (a batch may move it several steps
        at once), a report due now."""
        if not self._moved:
            return False
        self._moved = False
        return self._recompute(now_s)

    def due(self, now_s: float) -> bool:
        """On the recorder's timer: is there news to report? (A writer gone silent no longer
        holds the progress back.)"""
        if self._reached:
            self._recompute(now_s)
        return self.recorded_step != self.reported_step

    def reported(self) -> int:
        """Mark ``recorded_step`` as reported; returns it."""
        self.reported_step = self.recorded_step
        return self.reported_step

    def _recompute(self, now_s: float) -> bool:
        newest = max(self._reached.values())
        live = [k for t, k in self._reached.items() if now_s - self._heard[t] < (
            SILENT_TOPIC_S if newest - k <= BEHIND_STEPS else BEHIND_SILENT_S)]
        # all silent: the sim is held by a topic that will not come; what is here is written
        k = min(live) if live else newest
        if k == self.recorded_step:
            return False
        self.recorded_step = k
        return k // PROGRESS_EVERY_STEPS != self.reported_step // PROGRESS_EVERY_STEPS
