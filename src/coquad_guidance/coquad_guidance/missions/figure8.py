"""The figure-eight mission: a lemniscate of Gerono at take-off altitude, flown as a trajectory.

The path (the lemniscate of Gerono, ``x = a sin t, y = a sin t cos t``: E. W. Weisstein,
"Eight Curve", MathWorld; J. D. Lawrence, *A Catalog of Special Plane Curves*, Dover 1972,
p. 124), stretched to ``figure8.length_m`` (40 m, along north) by ``figure8.width_m`` (20 m,
along east) about ``figure8.center_ned_m`` (the origin, its crossing point), at take-off
altitude (3 m):

    f(theta) = c + (L/2 sin theta,  W sin theta cos theta)
    f'       = (L/2 cos theta,  W cos 2 theta)
    f''      = (-L/2 sin theta, -2 W sin 2 theta)

reference ``p = f(theta)``, ``v = f' theta_d``, ``a = f'' theta_d^2 + f' theta_dd`` (position,
velocity and acceleration fed to the reference PD as with the circle). The speed
``|f'| theta_d`` is highest at the crossing (``|f'(0)| = sqrt(L^2/4 + W^2)``, 28.3 m/rad):
``theta_d`` ramps from 0 towards ``figure8.peak_speed_m_s / |f'(0)|`` (4 m/s at the crossing;
2.8 m/s and 0.4 m/s^2 at the lobes' ends, 44 s per eight) as
``theta_dd = clip((w_target - theta_d) / T, +-figure8.accel_m_s2 / |f'(0)|)`` (the circle's
ramp, ``T = GOVERNOR_TIME_CONSTANT_S``), so the crossing speed ramps at ``figure8.accel_m_s2``
and no reference jumps. Centred on the start point (the default) it starts at once;
elsewhere a ``join`` leg first flies to the centre. Phases ``takeoff, join, figure8``.

Analysis: the distance of the CG to the path (the nearest point of the curve, 3-D: horizontal
and altitude), from the time it joined (as the circle: the reference on the path within
``on_circle_tol_m``, the vehicle within ``join_radial_m``); the verdict wants its RMS within
``figure8_path_rms_m`` (0.10 m).
"""

from __future__ import annotations

from dataclasses import dataclass
import math

import numpy as np

from coquad_guidance.checks import finite, positive, require
from coquad_guidance.missions.base import FigureSpec, MissionSpec, Tolerance, fmt, rms
from coquad_guidance.missions.trajectory import (
    TrajectoryLeg,
    governed_rate,
    joined_report,
    judge_joined,
)
from coquad_model.params import ParameterSpec
from coquad_model.validation import floats

NAME = "figure8"


@dataclass(frozen=True)
class Figure8Settings:
    """The figure-eight's own parameters (module docstring; NED, SI)."""

    center_ned_m: tuple[float, float] = (0.0, 0.0)
    length_m: float = 40.0
    width_m: float = 20.0
    peak_speed_m_s: float = 4.0
    accel_m_s2: float = 1.0

    def __post_init__(self) -> None:
        c = self.center_ned_m
        require(len(c) == 2 and all(finite(v) for v in c), "figure8.center_ned_m",
                "must be two finite numbers (x, y)")
        object.__setattr__(self, "center_ned_m", tuple(float(v) for v in c))
        for name in ("length_m", "width_m", "peak_speed_m_s", "accel_m_s2"):
            positive(getattr(self, name), f"figure8.{name}")

    @property
    def max_rate_m_rad(self) -> float:
        """[m/rad] ``|f'(0)|``, the largest ``|f'|`` (at the crossing)."""
        return math.hypot(0.5 * self.length_m, self.width_m)

    def point(self, theta):
        """``f(theta)``, ``f'``, ``f''`` (module docstring), each an (x, y) pair (arrays or
        floats alike)."""
        a, w = 0.5 * self.length_m, self.width_m
        s, c = np.sin(theta), np.cos(theta)
        s2, c2 = np.sin(2.0 * theta), np.cos(2.0 * theta)
        cx, cy = self.center_ned_m
        return (cx + a * s, cy + w * s * c), (a * c, w * c2), (-a * s, -2.0 * w * s2)


_D = Figure8Settings()
PARAMETERS = (
    ParameterSpec("figure8.center_ned_m", list(_D.center_ned_m),
                  "[m] figure-eight mission: crossing point (x, y) NED; (0, 0): the start"),
    ParameterSpec("figure8.length_m", _D.length_m, "[m] figure-eight mission: length (north)"),
    ParameterSpec("figure8.width_m", _D.width_m, "[m] figure-eight mission: width (east)"),
    ParameterSpec("figure8.peak_speed_m_s", _D.peak_speed_m_s,
                  "[m/s] figure-eight mission: speed at the crossing (the highest)"),
    ParameterSpec("figure8.accel_m_s2", _D.accel_m_s2,
                  "[m/s^2] figure-eight mission: ramp of the crossing speed"),
)


def _settings(values) -> Figure8Settings:
    return Figure8Settings(center_ned_m=floats(values["figure8.center_ned_m"]),
                           length_m=values["figure8.length_m"],
                           width_m=values["figure8.width_m"],
                           peak_speed_m_s=values["figure8.peak_speed_m_s"],
                           accel_m_s2=values["figure8.accel_m_s2"])


class Figure8Leg(TrajectoryLeg):
    """Join the crossing point, then fly the eight (module docstring)."""

    flying = NAME

    def __init__(self, params) -> None:
        super().__init__(params)
        self.s: Figure8Settings = params.settings_of(NAME)
        self.theta = 0.0
        self.theta_d = 0.0

    def join_point(self, x_m, y_m):
        return self.s.center_ned_m

    def enter(self, cmd, x_m, y_m):
        self.theta = self.theta_d = 0.0
        self._output(cmd, 0.0)

    def fly(self, cmd, dt_s, x_m, y_m):
        s = self.s
        self.theta += self.theta_d * dt_s
        k = s.max_rate_m_rad
        theta_dd = governed_rate(s.peak_speed_m_s / k, self.theta_d, s.accel_m_s2 / k)
        self.theta_d += theta_dd * dt_s
        self._output(cmd, theta_dd)

    def _output(self, c, theta_dd: float) -> None:
        (x, y), (dx, dy), (ddx, ddy) = self.s.point(self.theta)
        w = self.theta_d
        c.x_m, c.y_m = float(x), float(y)
        c.vx_m_s, c.vy_m_s = float(dx * w), float(dy * w)
        c.ax_m_s2 = float(ddx * w * w + dx * theta_dd)
        c.ay_m_s2 = float(ddy * w * w + dy * theta_dd)
        c.x_sp_m, c.y_sp_m = c.x_m, c.y_m


def _validate(p) -> None:
    s, a = p.settings_of(NAME), p.area
    far = math.hypot(s.center_ned_m[0] - a.center_ned_m[0], s.center_ned_m[1] - a.center_ned_m[1])
    far += 0.5 * math.hypot(s.length_m, s.width_m)
    require(far <= a.max_radius_m, "figure8.length_m", f"the figure-eight reaches up to "
            f"{far:.1f} m from the flight area centre (flight_area.max_radius_m = "
            f"{a.max_radius_m})")


def _run_info(p) -> dict:
    s = p.settings_of(NAME)
    return {NAME: {"center_ned_m": list(s.center_ned_m), "length_m": s.length_m,
                   "width_m": s.width_m, "altitude_m": p.takeoff_altitude_m}}


# -- analysis -------------------------------------------------------------------------------

def path_distance_m(xy, s: Figure8Settings, grid: int = 2048, newton_steps: int = 4
                    ) -> np.ndarray:
    """[m] Horizontal distance of each (x, y) NED row of ``xy`` to the path: the nearest of
    ``grid`` samples of the curve, refined by Newton steps on ``d/dtheta |p - f(theta)|^2 = 0``
    (``g = -(p - f).f'``, ``g' = |f'|^2 - (p - f).f''``). Near the crossing the nearest sample
    may lie on the other branch than the nearest point: the nearest sample at least an eighth
    of the curve away is refined too, and the nearer of the two results kept."""
    xy = np.asarray(xy, dtype=float).reshape(-1, 2)
    th_grid = np.linspace(0.0, 2.0 * math.pi, grid, endpoint=False)
    (gx, gy), _, _ = s.point(th_grid)
    starts = np.empty((2, len(xy)))
    for i in range(0, len(xy), 4096):       # chunks: memory grid x 4096
        p = xy[i:i + 4096]
        d2 = (p[:, :1] - gx) ** 2 + (p[:, 1:] - gy) ** 2
        first = np.argmin(d2, axis=1)
        apart = np.abs((np.arange(grid)[None, :] - first[:, None] + grid // 2) % grid
                       - grid // 2) < grid // 8
        d2[apart] = np.inf
        starts[0, i:i + 4096] = th_grid[first]
        starts[1, i:i + 4096] = th_grid[np.argmin(d2, axis=1)]
    best = np.full(len(xy), np.inf)
    for theta in starts:
        for _ in range(newton_steps):
            (fx, fy), (dx, dy), (ddx, ddy) = s.point(theta)
            ex, ey = xy[:, 0] - fx, xy[:, 1] - fy
            g = -(ex * dx + ey * dy)
            gp = dx * dx + dy * dy - (ex * ddx + ey * ddy)
            theta = theta - np.where(gp > 1e-9, g / np.where(gp > 1e-9, gp, 1.0), 0.0)
        (fx, fy), _, _ = s.point(theta)
        best = np.minimum(best, np.hypot(xy[:, 0] - fx, xy[:, 1] - fy))
    return best


def _path(run: dict) -> tuple[Figure8Settings, float] | None:
    info = run.get(NAME) or {}
    if info.get("center_ned_m") is None:
        return None
    return (Figure8Settings(center_ned_m=tuple(info["center_ned_m"]),
                            length_m=info["length_m"], width_m=info["width_m"]),
            float(info["altitude_m"]))


def _distances(rec):
    """(joined index or None, horizontal distance, altitude error) at ``rec.t_s``."""
    s, alt = _path(rec.run)
    horizontal = path_distance_m(rec.position_ned_m[:, :2], s)
    alt_err = -rec.position_ned_m[:, 2] - alt
    ref_h = path_distance_m(rec.reference_ned_m[:, :2], s)
    o = rec.options
    ok = ((ref_h <= o.on_circle_tol_m) & (np.abs(-rec.reference_ned_m[:, 2] - alt)
                                          <= o.on_circle_tol_m)
          & (horizontal < o.join_radial_m) & (np.abs(alt_err) < o.join_radial_m))
    return (int(np.flatnonzero(ok)[0]) if ok.any() else None), horizontal, alt_err


def _analyse(rec, warnings: list) -> dict | None:
    if rec.t_s is None or rec.t_s.size < 3:
        warnings.append("figure-eight metrics need /coquad/state and /coquad/position_reference")
        return None
    if _path(rec.run) is None:
        warnings.append("figure-eight metrics need the path in run.json ('figure8')")
        return None
    i, horizontal, alt_err = _distances(rec)
    out = {**rec.run[NAME], "joined": i is not None, "joined_time_s": None,
           "rms_path_distance_m": None, "max_path_distance_m": None,
           "rms_horizontal_distance_m": None, "rms_altitude_error_m": None}
    if i is None:
        return out
    d = np.hypot(horizontal[i:], alt_err[i:])
    out.update(joined_time_s=float(rec.t_s[i] - rec.t_s[0]), rms_path_distance_m=rms(d),
               max_path_distance_m=float(d.max()), rms_horizontal_distance_m=rms(horizontal[i:]),
               rms_altitude_error_m=rms(alt_err[i:]))
    return out


def _judge(m: dict, tol) -> tuple[list, bool]:
    return judge_joined(m, NAME, "figure-eight", (
        ("figure-eight RMS distance to the path", "rms_path_distance_m",
         tol.figure8_path_rms_m, "m"),))


def _headline(m: dict) -> list:
    f8 = m.get(NAME)
    if not f8:
        return []
    return [("figure-eight joined at", f8.get("joined_time_s"), " s"),
            ("figure-eight RMS distance to the path", f8.get("rms_path_distance_m"), " m")]


def _report(m: dict) -> list[str]:
    f8 = m.get(NAME)
    if not f8:
        return []
    return joined_report("Figure-eight", f8, [
        ("centre NED [m] / length [m] / width [m] / altitude [m]",
         f"{f8['center_ned_m']} / {fmt(f8['length_m'])} / {fmt(f8['width_m'])} / "
         f"{fmt(f8['altitude_m'])}")], (
        ("RMS distance to the path [m]", "rms_path_distance_m"),
        ("max distance to the path [m]", "max_path_distance_m"),
        ("RMS horizontal distance [m]", "rms_horizontal_distance_m"),
        ("RMS altitude error [m]", "rms_altitude_error_m")))


def _draw_top(ax, rec, m) -> bool:
    if _path(rec.run) is None or rec.state_position_ned_m is None:
        return False
    s, _ = _path(rec.run)
    (x, y), _, _ = s.point(np.linspace(0.0, 2.0 * math.pi, 721))
    ax.plot(y, x, "k--", lw=1.0, label="path")
    p = rec.state_position_ned_m
    ax.plot(p[:, 1], p[:, 0], lw=1.2, label="CG")
    ax.set_xlabel("Y east [m]")
    ax.set_ylabel("X north [m]")
    return True


def _draw_distance(ax, rec, m) -> bool:
    if rec.t_s is None or rec.t_s.size < 3 or _path(rec.run) is None:
        return False
    i, horizontal, alt_err = _distances(rec)
    if i is None:
        return False
    t = rec.t_s[i:]
    ax.plot(t, 100.0 * np.hypot(horizontal[i:], alt_err[i:]), lw=1.0, label="distance")
    ax.plot(t, 100.0 * alt_err[i:], lw=0.8, label="altitude error")
    ax.set_xlabel("t [s] (sim time)")
    ax.set_ylabel("[cm]")
    return True


DEFINITION = """\
- **Figure-eight distance to the path**: the CG's distance to the nearest point of the
  lemniscate (horizontal and altitude); from the first time at which the reference is within
  {on_circle_tol_m:g} m of the path and the vehicle within {join_radial_m:g} m of it.
"""

SPEC = MissionSpec(
    name=NAME, description="fly a 40 m x 20 m lemniscate of Gerono through the start point",
    default_duration_s=100.0, leg=Figure8Leg, parameters=PARAMETERS, settings=_settings,
    validate=_validate, peak_speed=lambda p: ("figure8.peak_speed_m_s",
                                              p.settings_of(NAME).peak_speed_m_s),
    run_info=_run_info, analyse=_analyse,
    tolerances=(Tolerance("figure8_path_rms_m", 0.10),), judge=_judge, headline=_headline,
    report=_report, definition=DEFINITION,
    figures=(FigureSpec("figure8_top.png", "Figure-eight, top view", _draw_top, True),
             FigureSpec("figure8_distance.png", "Figure-eight: distance to the path",
                        _draw_distance)))
