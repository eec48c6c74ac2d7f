"""The guidance node's bookkeeping around ``Guidance``: goals (rate limited, counted, the last
refusal), the states seen (step gaps, callback cost) and the status on ``/diagnostics``.
Pure (no ROS): the node hands it numbers and publishes what it returns.

    desk = GuidanceDesk(guidance, mission, diag_every)
    due = desk.state(step, t_s, callback_ns)    # after each state: the status is due
    ok, reason = desk.goal(x, y, z, yaw)        # a goal (NED [m], yaw [rad])
    desk.refuse(reason)                          # a goal refused before the guidance saw it
    status = desk.status()
"""

from __future__ import annotations

from coquad_guidance.guidance import Guidance
from coquad_model.status import OK, WARN, Status

#: [s] of state time: a goal sooner than this after the last accepted one is refused (rate
#: limited; the caller may send it again): a flood of goals would otherwise re-plan the
#: mission at every call, and each call costs the state callback's executor
GOAL_MIN_INTERVAL_S = 0.1


class GuidanceDesk:
    """Goals and states of ``guidance`` flying ``mission``; the status every ``diag_every``
    states (see the module)."""

    def __init__(self, guidance: Guidance, mission: str, diag_every: int) -> None:
        self.guidance, self.mission, self.diag_every = guidance, mission, diag_every
        self.states = 0
        self.last_step = -1
        self.step_gaps = 0
        self.goals_accepted = 0
        self.goals_refused = 0
        self.goals_rate_limited = 0
        self.state_time_s = 0.0
        self.last_goal_s: float | None = None
        self.last_refusal = ""
        self._cb_ns_total = 0
        self._cb_ns_max = 0

    def state(self, step: int, t_s: float, callback_ns: int) -> bool:
        """State ``step`` at ``t_s`` handled in ``callback_ns``; True: the status is due."""
        self.state_time_s = t_s
        if self.last_step >= 0 and step != self.last_step + 1:
            self.step_gaps += 1
        self.last_step = step
        self.states += 1
        self._cb_ns_total += callback_ns
        if callback_ns > self._cb_ns_max:
            self._cb_ns_max = callback_ns
        return self.states % self.diag_every == 0

    def goal(self, x: float, y: float, z: float, yaw: float) -> tuple[bool, str]:
        """A new goal: rate limited, else the guidance's ``set_goal``; (accepted, reason)."""
        last = self.last_goal_s
        if last is not None and self.state_time_s - last < GOAL_MIN_INTERVAL_S:
            self.goals_rate_limited += 1
            return False, (f"rate limited: one goal per {GOAL_MIN_INTERVAL_S:g} s of flight "
                           f"time (the last at t = {last:.3f} s); send it again later")
        ok, reason = self.guidance.set_goal(x, y, z, yaw)
        if ok:
            self.last_goal_s = self.state_time_s
            self.goals_accepted += 1
        else:
            self.refuse(reason)
        return ok, reason

    def refuse(self, reason: str) -> None:
        self.goals_refused += 1
        self.last_refusal = reason

    def status(self) -> Status:
        """The guidance's status (``guidance: mission``)."""
        g = self.guidance
        c = g.mission.cmd
        if not g.started:
            level, message = OK, "waiting for the first state"
        else:
            level = OK if self.step_gaps == 0 else WARN
            message = f"{self.mission}: {g.phase}"
        n = max(1, self.states)
        values = (
            ("mission", self.mission),
            ("phase", g.phase),
            ("goal_ned_m", f"{c.x_sp_m:.2f} {c.y_sp_m:.2f} {c.z_sp_m:.2f}"),
            ("goal_yaw_rad", f"{c.psi_sp_rad:.4f}"),
            ("states", str(self.states)),
            ("last_step", str(self.last_step)),
            ("step_gaps", str(self.step_gaps)),
            ("goals_accepted", str(self.goals_accepted)),
            ("goals_refused", str(self.goals_refused)),
            ("goals_rate_limited", str(self.goals_rate_limited)),
            ("last_refusal", self.last_refusal),
            ("callback_mean_us", f"{self._cb_ns_total / n / 1e3:.1f}"),
            ("callback_max_us", f"{self._cb_ns_max / 1e3:.1f}"),
        )
        return Status("guidance: mission", level, message, values)
