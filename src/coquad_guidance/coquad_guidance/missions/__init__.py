"""Missions: what the guidance flies, as set-points for the reference generators.

Every mission starts with a take-off from where the vehicle stands (the ground, z = 0 in NED)
to ``takeoff_altitude_m`` (3 m: z = -3) above the start point, holding x, y; the next phase
begins once the measured altitude is within ``takeoff_tolerance_m`` of it. Then the mission's
``Leg`` flies it. Each mission is one module, registered in ``registry`` (its spec:
``base.MissionSpec``):

- ``setpoint``: go to a set-point and hold (the paper's step);
- ``circle``: a circle flown as a trajectory with a speed ramp and a lead governor (the
  paper's trajectory);
- ``waypoints``: NED waypoints in order, hold at the last;
- ``figure8``: a lemniscate of Gerono through the start point, flown as a trajectory.

A goal (``set_goal``) validated against the ``FlightArea`` replaces the mission at any time
(phase ``goal``); given during take-off it waits for the take-off to finish, so the vehicle
never moves sideways near the ground.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from coquad_guidance.checks import finite, positive, require
from coquad_guidance.missions.base import (
    POSITION,
    TRAJECTORY,
    FlightArea,
    Leg,
    MissionCommand,
    inside,
)
from coquad_guidance.missions.registry import (
    DEFAULT_DURATION_S,
    DEFAULT_MISSION,
    MISSIONS,
    REGISTRY,
    spec,
    specs,
)
from coquad_guidance.missions.trajectory import GOVERNOR_TIME_CONSTANT_S
from coquad_model.params import ParameterSpec
from coquad_model.rotations import wrap_angle

__all__ = ["DEFAULT_DURATION_S", "DEFAULT_MISSION", "GOVERNOR_TIME_CONSTANT_S", "MISSIONS",
           "POSITION", "REGISTRY", "TRAJECTORY", "FlightArea", "Mission", "MissionCommand",
           "MissionParams", "default_settings", "spec", "specs"]


def default_settings() -> tuple[tuple[str, Any], ...]:
    """``(mission, settings)`` of the missions that declare their own parameters, at their
    defaults (``MissionParams.settings``)."""
    out = []
    for s in specs():
        if s.settings is not None:
            own = {p.name: p.default for p in s.parameters if isinstance(p, ParameterSpec)}
            out.append((s.name, s.settings(own)))
    return tuple(out)


@dataclass(frozen=True)
class MissionParams:
    """The mission definition: the take-off, the flight area, and each mission's parameters
    (the set-point, circle and waypoint ones here; a mission that declares its own keeps its
    validated settings in ``settings``, see ``settings_of``). NED, SI units."""

    mission: str = DEFAULT_MISSION
    takeoff_altitude_m: float = 3.0
    takeoff_tolerance_m: float = 0.3
    heading_rad: float = 0.0
    arrival_radius_m: float = 0.5
    setpoint_xy_ned_m: tuple[float, float] = (50.0, 50.0)
    circle_radius_m: float = 50.0
    circle_center_ned_m: tuple[float, float] = (0.0, 50.0)
    circle_speed_m_s: float = 5.0
    circle_accel_m_s2: float = 1.0
    circle_clockwise: bool = True
    circle_max_lead_m: float = 2.0
    waypoints_ned_m: tuple[float, ...] = (10.0, 0.0, -3.0, 10.0, 10.0, -4.0,
                                          0.0, 10.0, -4.0, 0.0, 0.0, -3.0)
    waypoint_switch_radius_m: float = 1.0
    area: FlightArea = field(default_factory=FlightArea)
    settings: tuple[tuple[str, Any], ...] = field(default_factory=default_settings)

    def __post_init__(self) -> None:
        require(self.mission in MISSIONS, "mission", f"must be one of {MISSIONS}, "
                f"got {self.mission!r}")
        positive(self.takeoff_altitude_m, "takeoff_altitude_m")
        positive(self.takeoff_tolerance_m, "takeoff_tolerance_m")
        require(finite(self.heading_rad), "heading_rad", "must be finite")
        positive(self.arrival_radius_m, "arrival_radius_m")
        inside(self.area, "takeoff_altitude_m", 0.0, 0.0, -self.takeoff_altitude_m)
        # Every mission's parameters must be valid and its points valid goals, flown or not.
        for s in specs():
            if s.validate is not None:
                s.validate(self)
        for name in ("setpoint_xy_ned_m", "circle_center_ned_m", "waypoints_ned_m"):
            object.__setattr__(self, name, tuple(float(c) for c in getattr(self, name)))

    def settings_of(self, mission: str) -> Any:
        """The validated settings of a mission that declares its own parameters."""
        return dict(self.settings)[mission]

    @property
    def waypoints(self) -> list[tuple[float, float, float]]:
        w = self.waypoints_ned_m
        return [tuple(w[i:i + 3]) for i in range(0, len(w), 3)]


class Mission:
    """The mission state machine: take-off, then the mission's ``Leg``; goals replace it.
    ``start`` once with the first measured position, then ``step`` every control period;
    ``phase`` names where it is."""

    def __init__(self, params: MissionParams | None = None) -> None:
        self.params = params if params is not None else MissionParams()
        self.cmd = MissionCommand()
        self.phase = "idle"
        self.airborne = False
        self.leg: Leg | None = None
        self._pending_goal: tuple[float, float, float, float] | None = None

    # -- goals ------------------------------------------------------------------------------
    def set_goal(self, x_m: float, y_m: float, z_m: float, yaw_rad: float = 0.0
                 ) -> tuple[bool, str]:
        """Replace the mission by a hold at this NED goal. Returns ``(accepted, reason)``."""
        reason = self.params.area.refuse_reason(x_m, y_m, z_m, yaw_rad)
        if reason:
            return False, reason
        goal = (float(x_m), float(y_m), float(z_m), wrap_angle(float(yaw_rad)))
        if self.phase in ("idle", "takeoff"):
            self._pending_goal = goal
            return True, ""
        self._enter_goal(goal)
        return True, ""

    def _enter_goal(self, goal: tuple[float, float, float, float]) -> None:
        c = self.cmd
        c.mode = POSITION
        c.x_sp_m, c.y_sp_m, c.z_sp_m, c.psi_sp_rad = goal
        self._pending_goal = None
        self.phase = "goal"

    # -- the state machine ------------------------------------------------------------------
    def start(self, x_m: float, y_m: float, z_m: float) -> None:
        """Begin the take-off from the measured position."""
        p, c = self.params, self.cmd
        c.mode = POSITION
        c.x_sp_m, c.y_sp_m = float(x_m), float(y_m)
        c.z_sp_m = -p.takeoff_altitude_m
        c.psi_sp_rad = p.heading_rad
        self.phase = "takeoff"
        self.airborne = False

    def step(self, dt_s: float, x_m: float, y_m: float, z_m: float) -> MissionCommand:
        """Advance one control period from the measured position; return the command."""
        p, c = self.params, self.cmd
        ph = self.phase
        if ph == "takeoff":
            if abs(z_m - c.z_sp_m) < p.takeoff_tolerance_m:
                self.airborne = True
                if self._pending_goal is not None:
                    self._enter_goal(self._pending_goal)
                else:
                    self.leg = spec(p.mission).leg(p)
                    self.phase = self.leg.begin(c, x_m, y_m)
        elif ph not in ("idle", "goal"):
            self.phase = self.leg.step(c, dt_s, x_m, y_m, z_m)
        return c

    def lead_m(self, x_m: float, y_m: float) -> float:
        """[m] How far the trajectory's reference is ahead of the vehicle at ``(x, y)`` NED,
        for a mission whose leg bounds it (the circle); 0 otherwise."""
        lead = getattr(self.leg, "lead_m", None)
        return lead(x_m, y_m) if lead is not None else 0.0
