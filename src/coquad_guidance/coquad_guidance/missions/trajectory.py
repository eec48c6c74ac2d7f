"""What the missions flown as a trajectory share (circle, figure-eight).

- ``TrajectoryLeg``: join the path through the horizontal reference generator (phase
  ``join``), then fly it as a trajectory (``TRAJECTORY`` commands);
- ``governed_rate``: the speed governor, a rate-limited first-order lag (``circle`` module
  docstring);
- ``judge_joined``, ``joined_report``: the verdict and report.md's section on a path joined.
"""

from __future__ import annotations

import math

from coquad_guidance.missions.base import (
    TRAJECTORY,
    Finding,
    Leg,
    MissionCommand,
    fmt,
    limit,
    md_table,
)

#: [s] time constant of a trajectory's speed towards its target (circle, figure-eight)
GOVERNOR_TIME_CONSTANT_S = 1.0


class TrajectoryLeg(Leg):
    """A leg that joins its path, then flies it as a trajectory.

    ``begin`` asks ``join_point`` where the path is joined; within ``arrival_radius_m`` of it
    the trajectory starts at once, otherwise phase ``join`` flies there through the horizontal
    reference generator and starts it on arrival. Starting it puts the command in
    ``TRAJECTORY`` mode, the phase to ``flying`` and calls ``enter(cmd, x_m, y_m)`` (the
    trajectory's start at the join point); then ``fly`` advances it every step."""

    #: the phase name while the trajectory is flown
    flying = "trajectory"

    def __init__(self, params) -> None:
        self.params = params
        self.phase = "join"

    def join_point(self, x_m: float, y_m: float) -> tuple[float, float]:
        raise NotImplementedError

    def enter(self, cmd: MissionCommand, x_m: float, y_m: float) -> None:
        raise NotImplementedError

    def fly(self, cmd: MissionCommand, dt_s: float, x_m: float, y_m: float) -> None:
        raise NotImplementedError

    def begin(self, cmd, x_m, y_m):
        jx, jy = self.join_point(x_m, y_m)
        if math.hypot(x_m - jx, y_m - jy) < self.params.arrival_radius_m:
            self._start(cmd, jx, jy)
        else:
            cmd.x_sp_m, cmd.y_sp_m = jx, jy
            self.phase = "join"
        return self.phase

    def step(self, cmd, dt_s, x_m, y_m, z_m):
        if self.phase == "join":
            if math.hypot(x_m - cmd.x_sp_m, y_m - cmd.y_sp_m) < self.params.arrival_radius_m:
                self._start(cmd, cmd.x_sp_m, cmd.y_sp_m)
        else:
            self.fly(cmd, dt_s, x_m, y_m)
        return self.phase

    def _start(self, cmd: MissionCommand, x_m: float, y_m: float) -> None:
        cmd.mode = TRAJECTORY
        self.phase = self.flying
        self.enter(cmd, x_m, y_m)


def governed_rate(target: float, value: float, rate_limit: float) -> float:
    """The speed governor of a trajectory: ``value`` follows ``target`` as a first-order lag
    of time constant ``GOVERNOR_TIME_CONSTANT_S``, its rate clipped to ``+-rate_limit``:
    ``clip((target - value) / T, -rate_limit, rate_limit)`` (the law and why: the ``circle``
    module docstring). The rate is what the trajectory feeds forward."""
    return min(max((target - value) / GOVERNOR_TIME_CONSTANT_S, -rate_limit), rate_limit)


def judge_joined(m: dict, key: str, path: str, limits) -> tuple[list[Finding], bool]:
    """Findings on a mission that joins a path, its metrics ``m[key]``: ``never joined the
    <path>`` if it did not, else each ``(metric, metrics key, limit, unit)`` of ``limits``
    (``limit``); judged only when the record gave the metrics."""
    j = m.get(key) or {}
    out: list[Finding] = []
    if not j.get("joined"):
        out.append({"kind": "out_of_tolerance", "metric": f"{path} joined", "value": None,
                    "limit": None, "unit": "", "text": f"never joined the {path}"})
    else:
        for metric, name, lim, unit in limits:
            limit(out, metric, j.get(name), lim, unit)
    return out, bool(m.get(key))


def joined_report(title: str, j: dict, geometry, metrics) -> list[str]:
    """report.md's section on a mission that joins a path, its metrics ``j``: the
    ``geometry`` rows ``(label, text)``, whether and when it joined, then each
    ``(label, metrics key)`` of ``metrics``, formatted (``fmt``)."""
    rows = [*geometry, ("joined", fmt(j["joined"])),
            ("joined at [s after start]", fmt(j["joined_time_s"])),
            *((label, fmt(j[key])) for label, key in metrics)]
    return [f"## {title}", "", *md_table(["", ""], rows), ""]
