"""The waypoint mission.

After the take-off, fly the NED points of ``waypoints_ned_m`` (flat x, y, z triplets) in
order through the reference generators, switching when the measured position is within
``waypoint_switch_radius_m``; hold at the last. Phases ``takeoff, waypoint i/n, hold``.

Analysis: the final set-point's step response (as the set-point mission) and each waypoint's
arrival (see "Waypoint arrival" in ``definition``); the verdict wants the final errors within
the set-point mission's tolerances and every waypoint reached.
"""

from __future__ import annotations

import math

import numpy as np

from coquad_guidance.checks import finite, positive, require
from coquad_guidance.missions.base import (
    FINAL_TOLERANCES,
    Leg,
    MissionSpec,
    fmt,
    inside,
    judge_final_setpoint,
    md_table,
)

#: [m] a waypoint is reached when the CG comes this close (3-D)
ARRIVAL_RADIUS_M = 0.5


class WaypointsLeg(Leg):
    """Fly the waypoints in order, then hold."""

    def __init__(self, params) -> None:
        self.params = params
        self.points = params.waypoints
        self.index = 0
        self.phase = ""

    def _goto(self, cmd, i: int) -> str:
        self.index = i
        cmd.x_sp_m, cmd.y_sp_m, cmd.z_sp_m = self.points[i]
        self.phase = f"waypoint {i + 1}/{len(self.points)}"
        return self.phase

    def begin(self, cmd, x_m, y_m):
        return self._goto(cmd, 0)

    def step(self, cmd, dt_s, x_m, y_m, z_m):
        if self.phase != "hold" and math.dist((x_m, y_m, z_m), self.points[self.index]) \
                < self.params.waypoint_switch_radius_m:
            if self.index + 1 < len(self.points):
                self._goto(cmd, self.index + 1)
            else:
                self.phase = "hold"
        return self.phase


def _validate(p) -> None:
    w = p.waypoints_ned_m
    require(len(w) >= 3 and len(w) % 3 == 0 and all(finite(c) for c in w),
            "waypoints.ned_m", f"must be a non-empty flat list of finite x, y, z triplets, "
            f"got {len(w)} values")
    positive(p.waypoint_switch_radius_m, "waypoints.switch_radius_m")
    for i in range(0, len(w), 3):
        inside(p.area, f"waypoints.ned_m[{i // 3}]", *w[i:i + 3])


def waypoint_arrivals(t_s, position_ned_m, segments: list[dict],
                      arrival_radius_m: float = ARRIVAL_RADIUS_M) -> list[dict]:
    """Arrival at each waypoint (see "Waypoint arrival" in ``DEFINITION``).

    ``t_s`` and ``position_ned_m`` (n, 3) are the CG samples; each segment (from
    setpoint_segments on the same time base) gives a waypoint and its activation time. The
    search runs from the activation to the end of the record (a vehicle may reach a waypoint
    only after the guidance moved on). Returns per waypoint: index, setpoint_ned_m,
    active_at_s, reached, arrival_s (sim time), time_to_arrive_s, min_distance_m.
    """
    t_s = np.asarray(t_s, dtype=float)
    p = np.asarray(position_ned_m, dtype=float).reshape(-1, 3)
    out = []
    for i, seg in enumerate(segments):
        wp = np.asarray(seg["setpoint_ned_m"], dtype=float)
        after = t_s >= seg["t_start_s"]
        dist = np.linalg.norm(p[after] - wp, axis=1)
        ts = t_s[after]
        hit = np.flatnonzero(dist < arrival_radius_m)
        row = {"index": i + 1, "setpoint_ned_m": seg["setpoint_ned_m"],
               "active_at_s": seg["t_start_s"], "reached": bool(hit.size),
               "arrival_s": None, "time_to_arrive_s": None,
               "min_distance_m": float(dist.min()) if dist.size else None}
        if hit.size:
            row["arrival_s"] = float(ts[hit[0]])
            row["time_to_arrive_s"] = float(ts[hit[0]] - seg["t_start_s"])
        out.append(row)
    return out


def _analyse(rec, warnings: list) -> list | None:
    if rec.state_t_s is None or not rec.segments:
        return None
    return waypoint_arrivals(rec.state_t_s, rec.state_position_ned_m, rec.segments,
                             rec.options.arrival_radius_m)


def _judge(m: dict, tol) -> tuple[list, bool]:
    out, judged = judge_final_setpoint(m, tol)
    if judged:
        missed = [w["index"] for w in (m.get("waypoints") or []) if not w["reached"]]
        if missed:
            out.append({"kind": "out_of_tolerance", "metric": "waypoints reached",
                        "value": missed, "limit": None, "unit": "",
                        "text": f"waypoints not reached: {missed}"})
    return out, judged


def _headline(m: dict) -> list:
    wps = m.get("waypoints")
    if not wps:
        return []
    reached = sum(1 for w in wps if w["reached"])
    return [("waypoints reached", f"{reached}/{len(wps)}", "")]


def _report(m: dict) -> list[str]:
    wps = m.get("waypoints")
    if not wps:
        return []
    return ["## Waypoints", "", *md_table(
        ["#", "set-point NED [m]", "active at [s]", "reached", "arrival [s]",
         "time to arrive [s]", "min distance [m]"],
        [[w["index"], [round(v, 3) for v in w["setpoint_ned_m"]], fmt(w["active_at_s"]),
          fmt(w["reached"]), fmt(w["arrival_s"]), fmt(w["time_to_arrive_s"]),
          fmt(w["min_distance_m"])] for w in wps]), ""]


DEFINITION = """\
- **Waypoint arrival**: first time after a set-point becomes active at which the CG is within
  {arrival_radius_m:g} m (3-D) of it.
"""

SPEC = MissionSpec(
    name="waypoints", description="fly NED waypoints in order and hold at the last",
    default_duration_s=60.0, leg=WaypointsLeg,
    parameters=("waypoints.ned_m", "waypoints.switch_radius_m"), validate=_validate,
    step_response=True, analyse=_analyse, tolerances=FINAL_TOLERANCES, judge=_judge,
    headline=_headline, report=_report, definition=DEFINITION,
    recognises=lambda segments: len(segments) > 1)
