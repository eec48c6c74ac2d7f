"""What a mission is: the ``MissionSpec`` a mission module registers, and what it works on.

A mission module (``setpoint``, ``circle``, ``waypoints``, ``figure8``) defines one
``MissionSpec`` and nothing outside it branches on the mission's name:

- the guidance: ``leg(params)`` makes the ``Leg`` that flies it after the take-off (the
  ``Mission`` state machine of ``coquad_guidance.missions`` runs the take-off and goals);
- the launcher: ``name`` (``--scenario``), ``default_duration_s`` (``--duration``),
  ``run_info`` (what run.json says of its geometry, for the analysis);
- the analysis (``coquad_tools``): ``step_response`` (whether the final set-point's step
  response is computed), ``analyse`` (its metrics: metrics.json under its ``name``),
  ``tolerances`` and ``judge`` (the verdict), ``headline`` and ``report`` (report.md),
  ``definition`` (report.md's definitions), ``figures`` (its own PNGs), ``summary`` (columns of
  a campaign's summary.csv; every campaign's table has them, so few missions add one).

No ROS, no matplotlib: figures are ``FigureSpec`` whose ``draw`` gets a matplotlib axes.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
import math
from typing import TYPE_CHECKING, Any

import numpy as np

from coquad_guidance.checks import finite, positive, require

if TYPE_CHECKING:  # annotations only: the state machine imports the registry
    from coquad_guidance.missions import MissionParams
    from coquad_model.params import ParameterSpec

#: horizontal modes of a ``MissionCommand``
POSITION = 0     # a set-point for the horizontal reference generator
TRAJECTORY = 1   # the mission gives the reference (position, speed, acceleration) itself


@dataclass(frozen=True)
class FlightArea:
    """Where goals and mission points may lie (NED; altitude = -z).

    Attributes:
        center_ned_m: [m] (x, y) centre of the allowed disc.
        max_radius_m: [m] maximum horizontal distance from the centre.
        min_altitude_m, max_altitude_m: [m] allowed altitude band (above z = 0).
    """

    center_ned_m: tuple[float, float] = (0.0, 0.0)
    max_radius_m: float = 200.0
    min_altitude_m: float = 0.5
    max_altitude_m: float = 50.0

    def __post_init__(self) -> None:
        p = "flight_area"
        require(len(self.center_ned_m) == 2 and all(finite(v) for v in self.center_ned_m),
                f"{p}.center_ned_m", "must be two finite numbers (x, y)")
        object.__setattr__(self, "center_ned_m", tuple(float(v) for v in self.center_ned_m))
        positive(self.max_radius_m, f"{p}.max_radius_m")
        require(finite(self.min_altitude_m) and self.min_altitude_m >= 0.0,
                f"{p}.min_altitude_m", "must be finite and >= 0")
        require(finite(self.max_altitude_m) and self.max_altitude_m > self.min_altitude_m,
                f"{p}.max_altitude_m", "must be > flight_area.min_altitude_m")

    def refuse_reason(self, x_m: float, y_m: float, z_m: float, yaw_rad: float = 0.0) -> str:
        """Why the NED point (and heading) is not an acceptable goal; "" if it is."""
        if not all(math.isfinite(v) for v in (x_m, y_m, z_m)):
            return f"goal position is not finite: ({x_m}, {y_m}, {z_m})"
        if not math.isfinite(yaw_rad):
            return f"goal yaw is not finite: {yaw_rad}"
        if abs(yaw_rad) > 2.0 * math.pi:
            return f"goal yaw {yaw_rad:g} rad is outside [-2 pi, 2 pi]"
        r = math.hypot(x_m - self.center_ned_m[0], y_m - self.center_ned_m[1])
        if r > self.max_radius_m:
            return (f"goal is {r:.1f} m from the flight area centre, more than "
                    f"flight_area.max_radius_m = {self.max_radius_m} m")
        alt = -z_m
        if not self.min_altitude_m <= alt <= self.max_altitude_m:
            return (f"goal altitude {alt:.2f} m (z = {z_m} NED) is outside [{self.min_altitude_m},"
                    f" {self.max_altitude_m}] m")
        return ""


def inside(area: FlightArea, name: str, x: float, y: float, z: float) -> None:
    """Raise ``GuidanceConfigError`` naming ``name`` if the point is not a valid goal."""
    reason = area.refuse_reason(x, y, z)
    require(not reason, name, f"outside the flight area: {reason}")


class MissionCommand:
    """What the mission asks for this step (one reused instance; NED, SI).

    ``mode`` POSITION: ``x_sp_m, y_sp_m`` go to the horizontal reference generator.
    ``mode`` TRAJECTORY: ``x_m, y_m, vx_m_s, vy_m_s, ax_m_s2, ay_m_s2`` are the reference.
    Always: ``z_sp_m`` (vertical generator), ``psi_sp_rad`` (heading), ``x_sp_m, y_sp_m``
    (the current goal, reported in ``PositionReference.setpoint_ned_m``).
    """

    __slots__ = ("mode", "x_sp_m", "y_sp_m", "z_sp_m", "psi_sp_rad",
                 "x_m", "y_m", "vx_m_s", "vy_m_s", "ax_m_s2", "ay_m_s2")

    def __init__(self) -> None:
        self.mode = POSITION
        self.x_sp_m = self.y_sp_m = self.z_sp_m = self.psi_sp_rad = 0.0
        self.x_m = self.y_m = self.vx_m_s = self.vy_m_s = self.ax_m_s2 = self.ay_m_s2 = 0.0


class Leg:
    """What a mission flies after the take-off. ``begin`` once with the measured position
    (the command holds the take-off's set-points), then ``step`` every control period; both
    set the command and return the phase name (``Mission.phase``)."""

    def begin(self, cmd: MissionCommand, x_m: float, y_m: float) -> str:
        raise NotImplementedError

    def step(self, cmd: MissionCommand, dt_s: float, x_m: float, y_m: float,
             z_m: float) -> str:
        raise NotImplementedError


@dataclass(frozen=True)
class MissionRecord:
    """A flight as a mission's analysis sees it (NED, SI; ``coquad_tools.analysis`` fills it).

    ``t_s``, ``position_ned_m``, ``reference_ned_m``: state times, CG positions (n, 3) and the
    position reference (n, 3) at the steps that have both (None: no state or no reference).
    ``state_t_s``, ``state_position_ned_m``: every state (None: no state). ``segments``: the
    constant set-point segments of the reference (``coquad_tools.metrics.setpoint_segments``).
    ``run``: run.json. ``options``: the analysis thresholds (``coquad_tools.analysis.Options``).
    """

    t_s: np.ndarray | None
    position_ned_m: np.ndarray | None
    reference_ned_m: np.ndarray | None
    state_t_s: np.ndarray | None
    state_position_ned_m: np.ndarray | None
    segments: list
    run: dict
    options: Any


@dataclass(frozen=True)
class FigureSpec:
    """A mission's own figure: ``draw(ax, record, metrics)`` on one matplotlib axes; it
    returns False when the record lacks what it shows (no file is written then)."""

    file_name: str
    title: str
    draw: Callable[[Any, MissionRecord, dict], bool]
    equal_axes: bool = False


@dataclass(frozen=True)
class Tolerance:
    """A verdict limit: ``name`` (``coquad_tools.verdict.Tolerances`` field), SI default."""

    name: str
    default: float


Finding = dict


@dataclass(frozen=True)
class MissionSpec:
    """One mission, as registered in ``coquad_guidance.missions.registry`` (module docstring).

    ``parameters``: the ROS parameters it reads: names in the guidance schema, or
    ``ParameterSpec`` it declares itself (then ``settings`` builds its validated settings from
    the dotted values, kept in ``MissionParams.settings[name]``). ``validate(params)`` checks
    the mission's points against the flight area (every mission is checked, flown or not).
    ``peak_speed(params)``: ``(parameter, m/s)`` the guidance checks against the horizontal
    reference's speed limit, or None. ``recognises(segments)``: a record without a scenario is
    this mission (the set-point mission is the fallback).
    """

    name: str
    description: str
    default_duration_s: float
    leg: Callable[[MissionParams], Leg]
    parameters: tuple[str | ParameterSpec, ...] = ()
    settings: Callable[[Mapping[str, Any]], Any] | None = None
    validate: Callable[[MissionParams], None] | None = None
    peak_speed: Callable[[MissionParams], tuple[str, float]] | None = None
    run_info: Callable[[MissionParams], dict] | None = None
    step_response: bool = False
    analyse: Callable[[MissionRecord, list], dict | None] | None = None
    tolerances: tuple[Tolerance, ...] = ()
    judge: Callable[[dict, Any], tuple[list[Finding], bool]] | None = None
    headline: Callable[[dict], list[tuple[str, Any, str]]] | None = None
    report: Callable[[dict], list[str]] | None = None
    definition: str = ""
    figures: tuple[FigureSpec, ...] = ()
    summary: Mapping[str, Callable[[dict], Any]] = field(default_factory=dict)
    recognises: Callable[[list], bool] | None = None


# -- what several missions share ------------------------------------------------------------

def rms(x) -> float | None:
    """Root mean square over every element; None for an empty input."""
    x = np.asarray(x, dtype=float)
    if x.size == 0:
        return None
    return float(np.sqrt(np.mean(np.square(x))))


def fmt(v, digits: int = 4) -> str:
    """A metric value for report.md: n/a, ``digits`` significant digits, or ``str``."""
    if v is None:
        return "n/a"
    if isinstance(v, float):
        return f"{v:.{digits}g}"
    return str(v)


def md_table(header, rows) -> list[str]:
    """A markdown table as lines."""
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    return lines + ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]


def limit(findings: list, metric: str, value, lim: float, unit: str) -> None:
    """Append an ``out_of_tolerance`` finding if ``value`` is missing or above ``lim``."""
    if value is None:
        findings.append({"kind": "out_of_tolerance", "metric": metric, "value": None,
                         "limit": lim, "unit": unit, "text": f"{metric}: not measured"})
    elif value > lim:
        findings.append({"kind": "out_of_tolerance", "metric": metric, "value": value,
                         "limit": lim, "unit": unit,
                         "text": f"{metric} {value:.3g} {unit} > {lim:g} {unit}"})


#: the final set-point's tolerances (set-point and waypoint missions)
FINAL_TOLERANCES = (Tolerance("final_horizontal_error_m", 0.10),
                    Tolerance("final_altitude_error_m", 0.05))


def judge_final_setpoint(m: dict, tol) -> tuple[list[Finding], bool]:
    """Findings on the final set-point's step response (``FINAL_TOLERANCES``); judged only
    when the record gave one."""
    out: list[Finding] = []
    sr = m.get("step_response")
    if sr is None:
        return out, False
    ex, ey = ((sr.get(k) or {}).get("final_error_m") for k in ("x", "y"))
    horizontal = math.hypot(ex, ey) if ex is not None and ey is not None else None
    alt = (sr.get("altitude") or {}).get("final_error_m")
    limit(out, "final horizontal error", horizontal, tol.final_horizontal_error_m, "m")
    limit(out, "final altitude error", None if alt is None else abs(alt),
          tol.final_altitude_error_m, "m")
    return out, True

