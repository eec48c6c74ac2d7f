"""The circle mission (the paper's trajectory-tracking mission).

After the take-off, fly a circle of ``circle_radius_m`` (50 m) about ``circle_center_ned_m`` at
take-off altitude and constant heading. The default centre (0, 50) puts the start point on
the circle; for any other centre a ``join`` leg first flies (through the horizontal reference
generator) to the circle point nearest the vehicle. On the circle the mission generates the
trajectory itself: position, velocity and centripetal (plus tangential) acceleration, fed
to the reference PD as reference and feed-forward. The tangential speed ramps from 0 to
``circle_speed_m_s`` (5 m/s: 63 s per lap, centripetal 0.5 m/s^2 = 2.9 deg of bank) at
``circle_accel_m_s2``, so that no reference jumps. ``circle_clockwise`` (seen from above:
north -> east, positive yaw sense in NED). Phases ``takeoff, join, circle``.

The circle's reference never runs away from the vehicle (a lead governor). The paper tracks
the circle as a trajectory in time; Paparazzi's rotorcraft ``nav_circle`` follows it as a
path, its carrot placed a bounded arc ahead of the vehicle's own angle on the circle
(``firmwares/rotorcraft/navigation.c`` and ``.h``; ``CARROT_DIST`` 2 m, 12 m in older
versions). The mission keeps the time trajectory and bounds its lead like the carrot: with
``lead`` the arc [m] by which the reference's angle is ahead of the vehicle's, the target
speed is ``circle_speed_m_s`` while ``lead <= circle_max_lead_m`` and falls linearly to 0 at
twice it; the tangential speed follows the target as
``v_dot = clip((v_target - v) / T, +-circle_accel_m_s2)`` (``T = GOVERNOR_TIME_CONSTANT_S``,
1 s), and ``v_dot`` is the tangential acceleration fed forward, so the reference stays
consistent. A vehicle that a gust slows (its bank at the limit) is waited for, its lead kept
under twice the bound, instead of being pulled across the chord of a reference metres ahead;
one stopped dead is waited for within ``2 L + v^2 / (2 a) + v T`` (braking at the ramp's
rate). A vehicle that tracks (calm air: millimetres) never meets the bound.
``circle_max_lead_m`` 0 switches it off.

Analysis (see "Circle, joined" in ``definition``): radial and altitude errors from the time
it joined; the verdict wants their RMS within ``circle_radial_rms_m`` (0.20 m) and
``circle_altitude_rms_m`` (0.05 m). summary.csv: ``circle_radial_rms_m``.
"""

from __future__ import annotations

import math

import numpy as np

from coquad_guidance.checks import finite, positive, require
from coquad_guidance.missions.base import MissionSpec, Tolerance, fmt, rms
from coquad_guidance.missions.trajectory import (
    TrajectoryLeg,
    governed_rate,
    joined_report,
    judge_joined,
)
from coquad_model.rotations import wrap_angle


class CircleLeg(TrajectoryLeg):
    """Join the circle, then fly it (module docstring)."""

    flying = "circle"

    def __init__(self, params) -> None:
        super().__init__(params)
        self._theta = 0.0
        self._speed = 0.0

    def join_point(self, x_m, y_m):
        """The circle point nearest the vehicle (from the centre itself: the southern point)."""
        p = self.params
        cx, cy = p.circle_center_ned_m
        d = math.hypot(x_m - cx, y_m - cy)
        ux, uy = ((x_m - cx) / d, (y_m - cy) / d) if d > 1e-9 else (-1.0, 0.0)
        return cx + p.circle_radius_m * ux, cy + p.circle_radius_m * uy

    def enter(self, cmd, x_m, y_m):
        cx, cy = self.params.circle_center_ned_m
        self._theta = math.atan2(y_m - cy, x_m - cx)
        self._speed = 0.0
        self._output(cmd, 0.0)

    def lead_m(self, x_m: float, y_m: float) -> float:
        """[m] Arc by which the circle reference is ahead of the vehicle at ``(x, y)`` NED."""
        p = self.params
        cx, cy = p.circle_center_ned_m
        behind = wrap_angle(self._theta - math.atan2(y_m - cy, x_m - cx))
        return (behind if p.circle_clockwise else -behind) * p.circle_radius_m

    def fly(self, cmd, dt_s, x_m, y_m):
        """Arc angle theta from north towards east (clockwise from above when increasing):
        ``p = c + R (cos, sin)``, ``v = R theta_d (-sin, cos)``,
        ``a = -R theta_d^2 (cos, sin) + R theta_dd (-sin, cos)``; the speed from the lead
        governor (module docstring)."""
        p = self.params
        sign = 1.0 if p.circle_clockwise else -1.0
        self._theta += sign * self._speed / p.circle_radius_m * dt_s
        target = p.circle_speed_m_s
        if p.circle_max_lead_m > 0.0:
            over = self.lead_m(x_m, y_m) / p.circle_max_lead_m - 1.0
            target *= 1.0 - min(max(over, 0.0), 1.0)
        accel = governed_rate(target, self._speed, p.circle_accel_m_s2)
        self._speed += accel * dt_s     # >= 0: accel >= -speed / T and dt <= T
        self._output(cmd, accel)

    def _output(self, c, tangential_accel_m_s2: float) -> None:
        p = self.params
        r = p.circle_radius_m
        sign = 1.0 if p.circle_clockwise else -1.0
        cx, cy = p.circle_center_ned_m
        ct, st = math.cos(self._theta), math.sin(self._theta)
        w = sign * self._speed / r              # [rad/s] theta_dot
        wd = sign * tangential_accel_m_s2 / r   # [rad/s^2] theta_ddot
        c.x_m, c.y_m = cx + r * ct, cy + r * st
        c.vx_m_s, c.vy_m_s = -r * w * st, r * w * ct
        c.ax_m_s2 = -r * w * w * ct - r * wd * st
        c.ay_m_s2 = -r * w * w * st + r * wd * ct
        c.x_sp_m, c.y_sp_m = c.x_m, c.y_m



def _validate(p) -> None:
    v = p.circle_center_ned_m
    require(len(v) == 2 and all(finite(c) for c in v), "circle.center_ned_m",
            "must be two finite numbers (x, y)")
    positive(p.circle_radius_m, "circle.radius_m")
    positive(p.circle_speed_m_s, "circle.speed_m_s")
    positive(p.circle_accel_m_s2, "circle.accel_m_s2")
    require(isinstance(p.circle_clockwise, bool), "circle.clockwise", "must be a bool")
    require(finite(p.circle_max_lead_m) and p.circle_max_lead_m >= 0,
            "circle.max_lead_m", f"must be >= 0 (0: off), got {p.circle_max_lead_m!r}")
    a = p.area
    cx, cy = p.circle_center_ned_m
    r_far = math.hypot(cx - a.center_ned_m[0], cy - a.center_ned_m[1]) + p.circle_radius_m
    require(r_far <= a.max_radius_m, "circle.radius_m", f"circle reaches {r_far:.1f} m from "
            f"the flight area centre (flight_area.max_radius_m = {a.max_radius_m})")


# -- analysis -------------------------------------------------------------------------------

#: [m] the vehicle is on the circle within this (radially and in altitude): joined
JOIN_RADIAL_M = 1.0
#: [m] the reference is on the circle within this
ON_CIRCLE_TOL_M = 0.1


def circle_metrics(t_s, position_ned_m, reference_ned_m, center_ned_m, radius_m: float,
                   altitude_m: float | None = None, join_radial_m: float = JOIN_RADIAL_M,
                   on_circle_tol_m: float = ON_CIRCLE_TOL_M) -> dict:
    """Radial and altitude errors on a horizontal circle (see "Circle, joined" above).

    ``position_ned_m`` and ``reference_ned_m`` are (n, 3) at the same times ``t_s``. The
    altitude error is altitude minus ``altitude_m`` (or minus the reference altitude when
    ``altitude_m`` is None). Returns joined (bool), joined_time_s (from t_s[0]),
    rms_radial_error_m, max_abs_radial_error_m, rms_altitude_error_m, mean_radius_m.
    """
    t_s = np.asarray(t_s, dtype=float)
    p = np.asarray(position_ned_m, dtype=float).reshape(-1, 3)
    r = np.asarray(reference_ned_m, dtype=float).reshape(-1, 3)
    c = np.asarray(center_ned_m, dtype=float)[:2]
    radial = np.hypot(p[:, 0] - c[0], p[:, 1] - c[1]) - radius_m
    ref_radial = np.hypot(r[:, 0] - c[0], r[:, 1] - c[1]) - radius_m
    alt_target = -r[:, 2] if altitude_m is None else np.full(t_s.size, float(altitude_m))
    alt_err = -p[:, 2] - alt_target
    ref_alt_err = -r[:, 2] - alt_target
    ok = ((np.abs(ref_radial) <= on_circle_tol_m) & (np.abs(ref_alt_err) <= on_circle_tol_m)
          & (np.abs(radial) < join_radial_m) & (np.abs(alt_err) < join_radial_m))
    out = {"radius_m": float(radius_m), "center_ned_m": [float(c[0]), float(c[1])],
           "altitude_m": None if altitude_m is None else float(altitude_m),
           "join_radial_m": join_radial_m, "joined": bool(ok.any()), "joined_time_s": None,
           "rms_radial_error_m": None, "max_abs_radial_error_m": None,
           "rms_altitude_error_m": None, "mean_radius_m": None}
    if not ok.any():
        return out
    i = int(np.flatnonzero(ok)[0])
    out.update(joined_time_s=float(t_s[i] - t_s[0]),
               rms_radial_error_m=rms(radial[i:]),
               max_abs_radial_error_m=float(np.max(np.abs(radial[i:]))),
               rms_altitude_error_m=rms(alt_err[i:]),
               mean_radius_m=float(np.mean(radial[i:]) + radius_m))
    return out


def fit_circle(xy) -> tuple[np.ndarray, float]:
    """Least-squares (Kasa) circle through (n, 2) points: (center, radius)."""
    xy = np.asarray(xy, dtype=float)
    A = np.column_stack([2 * xy[:, 0], 2 * xy[:, 1], np.ones(len(xy))])  # noqa: N806
    b = np.sum(xy**2, axis=1)
    (cx, cy, k), *_ = np.linalg.lstsq(A, b, rcond=None)
    return np.array([cx, cy]), float(np.sqrt(max(k + cx**2 + cy**2, 0.0)))


def _analyse(rec, warnings: list) -> dict | None:
    if rec.t_s is None:
        warnings.append("circle metrics need /coquad/state and /coquad/position_reference")
        return None
    if rec.t_s.size < 3:
        warnings.append("circle: too few samples with both state and reference")
        return None
    ref = rec.reference_ned_m
    circle = rec.run.get("circle") or {}
    if circle.get("center_ned_m") is not None and circle.get("radius_m") is not None:
        center = np.asarray(circle["center_ned_m"], dtype=float)[:2]
        radius = float(circle["radius_m"])
        altitude = circle.get("altitude_m")
        source = "run.json"
    else:
        half = ref[ref.shape[0] // 2:, :2]
        center, radius = fit_circle(half)
        altitude = None
        source = "fit of the reference path (second half)"
    o = rec.options
    out = circle_metrics(rec.t_s, rec.position_ned_m, ref, center, radius, altitude,
                         o.join_radial_m, o.on_circle_tol_m)
    out["circle_source"] = source
    return out


def _judge(m: dict, tol) -> tuple[list, bool]:
    return judge_joined(m, "circle", "circle", (
        ("circle RMS radial error", "rms_radial_error_m", tol.circle_radial_rms_m, "m"),
        ("circle RMS altitude error", "rms_altitude_error_m", tol.circle_altitude_rms_m, "m")))


def _headline(m: dict) -> list:
    c = m.get("circle")
    if not c:
        return []
    return [("circle joined at", c.get("joined_time_s"), " s"),
            ("circle RMS radial error", c.get("rms_radial_error_m"), " m"),
            ("circle RMS altitude error", c.get("rms_altitude_error_m"), " m")]


def _report(m: dict) -> list[str]:
    c = m.get("circle")
    if not c:
        return []
    return joined_report("Circle", c, [
        ("circle (from)", c["circle_source"]),
        ("centre NED [m] / radius [m] / altitude [m]",
         f"{[round(v, 3) for v in c['center_ned_m']]} / {fmt(c['radius_m'])} / "
         f"{fmt(c['altitude_m'])}")], (
        ("RMS radial error [m]", "rms_radial_error_m"),
        ("max abs radial error [m]", "max_abs_radial_error_m"),
        ("RMS altitude error [m]", "rms_altitude_error_m"), ("mean radius [m]", "mean_radius_m")))


DEFINITION = """\
- **Circle joined**: first time at which the reference is within {on_circle_tol_m:g} m of the
  circle (radially and in altitude) and the vehicle within {join_radial_m:g} m of it (radial
  error `|p_xy - c| - R` and altitude error); RMS radial and altitude errors from then on.
"""

SPEC = MissionSpec(
    name="circle", description="fly a circle at take-off altitude (trajectory, speed ramp)",
    default_duration_s=110.0, leg=CircleLeg,
    parameters=("circle.radius_m", "circle.center_ned_m", "circle.speed_m_s",
                "circle.accel_m_s2", "circle.clockwise", "circle.max_lead_m"),
    validate=_validate, peak_speed=lambda p: ("circle.speed_m_s", p.circle_speed_m_s),
    run_info=lambda p: {"circle": {"center_ned_m": list(p.circle_center_ned_m),
                                   "radius_m": p.circle_radius_m,
                                   "altitude_m": p.takeoff_altitude_m}},
    analyse=_analyse,
    tolerances=(Tolerance("circle_radial_rms_m", 0.20), Tolerance("circle_altitude_rms_m", 0.05)),
    judge=_judge, headline=_headline, report=_report, definition=DEFINITION,
    summary={"circle_radial_rms_m": lambda m: (m.get("circle") or {}).get("rms_radial_error_m")})
