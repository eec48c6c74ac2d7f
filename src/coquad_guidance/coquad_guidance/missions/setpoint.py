"""The set-point mission (the IMAV 2017 outdoor cooperative mission, the paper's step).

After the take-off, go to ``setpoint_xy_ned_m`` (50, 50) at take-off altitude through the
horizontal reference generator, and hold once within ``arrival_radius_m``. Phases
``takeoff, goto, hold``. The analysis computes the final set-point's step response
(``coquad_tools.metrics.step_response``); the verdict wants the final horizontal and altitude
errors within ``final_horizontal_error_m`` (0.10 m) and ``final_altitude_error_m`` (0.05 m).
"""

from __future__ import annotations

import math

from coquad_guidance.checks import finite, require
from coquad_guidance.missions.base import (
    FINAL_TOLERANCES,
    POSITION,
    Leg,
    MissionSpec,
    inside,
    judge_final_setpoint,
)


class SetpointLeg(Leg):
    """Go to the set-point, then hold."""

    def __init__(self, params) -> None:
        self.params = params
        self.phase = "goto"

    def begin(self, cmd, x_m, y_m):
        cmd.mode = POSITION
        cmd.x_sp_m, cmd.y_sp_m = self.params.setpoint_xy_ned_m
        self.phase = "goto"
        return self.phase

    def step(self, cmd, dt_s, x_m, y_m, z_m):
        if self.phase == "goto" and \
                math.hypot(x_m - cmd.x_sp_m, y_m - cmd.y_sp_m) < self.params.arrival_radius_m:
            self.phase = "hold"
        return self.phase


def _validate(p) -> None:
    v = p.setpoint_xy_ned_m
    require(len(v) == 2 and all(finite(c) for c in v), "setpoint_xy_ned_m",
            "must be two finite numbers (x, y)")
    inside(p.area, "setpoint_xy_ned_m", *p.setpoint_xy_ned_m, -p.takeoff_altitude_m)


SPEC = MissionSpec(
    name="setpoint", description="go to a set-point at take-off altitude and hold",
    default_duration_s=40.0, leg=SetpointLeg, parameters=("setpoint_xy_ned_m",),
    validate=_validate,
    run_info=lambda p: {"goal_ned_m": [*p.setpoint_xy_ned_m, -p.takeoff_altitude_m]},
    step_response=True, tolerances=FINAL_TOLERANCES, judge=judge_final_setpoint)
