"""The bridge as its agent's driver: ``agent_j/status`` from PX4's own topics and the bridge's
offboard watchdog. Pure (the node feeds it; ``coquad_model.agent_health.AgentReport`` out).

What the bridge sees (``px4_report``), in every PX4 release line (``releases.FIELDS_USED``:
``nav_state``, ``arming_state`` and ``failsafe`` have the same name and type in v1.15's
``VehicleStatus`` version 0 and in v1.16's and v1.17's version 1):

* ``armed``: ``VehicleStatus.arming_state == ARMING_STATE_ARMED``;
* ``failsafe``: ``VehicleStatus.failsafe`` (PX4's commander flies a failsafe action: RTL,
  hold, land, terminate, ...);
* ``link_ok``: ``agent_j/cmd`` is fresh by the bridge's own offboard timeout
  (``cmd_timeout_s``, ``OffboardSequencer.commands_fresh``): the heartbeat flows only then, and
  after ``COM_OF_LOSS_T`` without it PX4 takes its offboard-loss action;
* health: ok while the bridge is still engaging PX4 for the first time (idle, setting
  offboard, arming: the agent is starting, its reason says so); after that lost when the
  vehicle makes no thrust we command: disarmed, PX4 not in offboard
  (``nav_state``), its failsafe engaged, our command link stale, or the bridge's sequence
  failed or landing; else ok. ``rotor_failed``: none (the ESC and failure-detector reports,
  ``EscStatus`` and ``FailureDetectorStatus``, are not read: their definitions are not in
  ``src/px4_msgs``).

When (``ReportClock.due``): on change (the health, not the step) and every ``period_s``.
"""

from __future__ import annotations

from coquad_model.agent_health import HEALTH_LOST, HEALTH_OK, AgentReport
from coquad_px4.offboard import ARMING_STATE_ARMED, NAV_STATE_OFFBOARD, OffboardSequencer, Phase


def px4_report(agent: int, step: int, seq: OffboardSequencer, px4_failsafe: bool
               ) -> AgentReport:
    """Agent ``agent``'s (1-based) report at ``step`` (the newest command's) from the
    sequencer ``seq`` (PX4's nav and arming states, the command watchdog, the phase) and
    ``VehicleStatus.failsafe``."""
    armed = seq.arming_state == ARMING_STATE_ARMED
    link = seq.commands_fresh
    reasons = []
    if seq.arming_state is None:
        reasons.append("no VehicleStatus from PX4 yet")
    elif not armed:
        reasons.append("disarmed")
    elif seq.nav_state != NAV_STATE_OFFBOARD:
        reasons.append(f"PX4 not in offboard (nav_state {seq.nav_state})")
    if px4_failsafe:
        reasons.append("PX4 failsafe engaged")
    if not link:
        reasons.append("agent_j/cmd stale (the bridge's offboard timeout)")
    if seq.phase in (Phase.FAILED, Phase.LANDING, Phase.DISARMING, Phase.DONE):
        reasons.append(f"bridge {seq.phase.value}" + (f": {seq.error}" if seq.error else ""))
    # before its first engagement the agent is starting, not lost: a lost agent is one that
    # flew our commands and no longer does (PX4 failsafe and a failed sequence excepted)
    starting = not seq.engaged_once and not px4_failsafe and seq.phase in (
        Phase.IDLE, Phase.SETTING_OFFBOARD, Phase.ARMING)
    lost = bool(reasons) and not starting
    return AgentReport(agent, step, HEALTH_LOST if lost else HEALTH_OK, armed=armed,
                       link_ok=link, failsafe=bool(px4_failsafe),
                       reason="; ".join(reasons + (["starting"] if starting and reasons else [])))


class ReportClock:
    """When a driver publishes its report: on a change of health, and every ``period_s``."""

    def __init__(self, period_s: float) -> None:
        if not period_s > 0:
            raise ValueError(f"status_period_s: must be > 0, got {period_s}")
        self.period_s = period_s
        self.last: AgentReport | None = None
        self._sent_s = float("-inf")

    def due(self, report: AgentReport, now_s: float) -> bool:
        """True (and counted as sent) if ``report`` is to be published at ``now_s``."""
        if report.same_health(self.last) and now_s - self._sent_s < self.period_s:
            return False
        self.last, self._sent_s = report, now_s
        return True
