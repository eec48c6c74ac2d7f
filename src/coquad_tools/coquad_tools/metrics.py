"""Flight metrics, pure numpy (no ROS, no matplotlib): the definitions every mission shares.

Definitions (also written into every report.md):

* **Step response** of one axis (X, Y north/east in NED; altitude = -z), measured against the
  *final* set-point ``r`` from the time ``t0`` it became active. ``y0`` is the value at ``t0``,
  the step is ``S = r - y0``, the error ``e(t) = y(t) - r``.
  - *band* ``= max(band_frac * |S|, band_min_m)`` (defaults 2 % and 0.1 m).
  - *settling time* ``t_s``: the time after ``t0`` from which ``|e|`` stays within the band
    until the end of the record; the crossing between the last sample outside the band and
    the next one is interpolated linearly. 0 if ``|e|`` never leaves the band; ``None`` if the
    last sample is outside (not settled).
  - *overshoot*: ``max(0, max_t sign(S) (y - r))`` in metres and as % of ``|S|``; ``None`` when
    ``|S|`` is below the band (no step on that axis: see ``max_abs_error_m`` instead).
  - *final error*: ``e`` at the last sample (signed, metres).
  - *rise time*: from 10 % to 90 % of the step (first crossings), ``None`` if not reached.
* **RMS** of a signal over its samples: ``sqrt(mean(x^2))``.
* **Position tracking error**: state position minus PositionReference position of the same
  ``step``.
* **Saturation time**: the number of steps in which at least one agent's command has
  ``saturated`` set, times the control period (median state stamp interval); its percentage is
  of the steps that have commands.
* **Step gaps**: sorted distinct state steps; every missing integer between the first and the
  last is a missing step (a lockstep record has none); repeated steps are counted apart.
* The missions' own metrics (circle joined and radial error, waypoint arrival, distance to the
  figure-eight's path) are defined in their modules (``coquad_guidance.missions``: each
  ``MissionSpec``'s ``analyse`` and ``definition``).
"""

from __future__ import annotations

import math

import numpy as np

# the missions' own metric functions and thresholds (and rms), kept importable from here
from coquad_guidance.missions.base import rms  # noqa: F401
from coquad_guidance.missions.circle import (  # noqa: F401
    JOIN_RADIAL_M,
    ON_CIRCLE_TOL_M,
    circle_metrics,
    fit_circle,
)
from coquad_guidance.missions.waypoints import ARRIVAL_RADIUS_M, waypoint_arrivals  # noqa: F401

BAND_FRAC = 0.02
BAND_MIN_M = 0.1


def settling_time(t_s: np.ndarray, error: np.ndarray, band: float) -> float | None:
    """Time (s, from ``t_s[0]``) after which ``|error|`` stays ``<= band`` to the end.

    The crossing between the last sample outside the band and the following sample is
    interpolated linearly in ``|error|``. Returns 0.0 if no sample is outside, None if the
    last sample is outside or there is no sample.
    """
    t_s = np.asarray(t_s, dtype=float)
    a = np.abs(np.asarray(error, dtype=float))
    if a.size == 0:
        return None
    outside = np.flatnonzero(a > band)
    if outside.size == 0:
        return 0.0
    i = int(outside[-1])
    if i == a.size - 1:
        return None
    frac = (a[i] - band) / (a[i] - a[i + 1]) if a[i] != a[i + 1] else 1.0
    return float(t_s[i] + frac * (t_s[i + 1] - t_s[i]) - t_s[0])


def _first_crossing(t_s: np.ndarray, progress: np.ndarray, level: float) -> float | None:
    idx = np.flatnonzero(progress >= level)
    if idx.size == 0:
        return None
    i = int(idx[0])
    if i == 0:
        return float(t_s[0])
    p0, p1 = progress[i - 1], progress[i]
    frac = (level - p0) / (p1 - p0) if p1 != p0 else 1.0
    return float(t_s[i - 1] + frac * (t_s[i] - t_s[i - 1]))


def step_response(t_s, y, setpoint: float, band_frac: float = BAND_FRAC,
                  band_min_m: float = BAND_MIN_M) -> dict:
    """Step-response metrics of samples ``y(t_s)`` against ``setpoint``; ``t_s[0]`` is the time
    the set-point became active and ``y[0]`` the initial value. See the module docstring.

    Returns a dict: initial_m, setpoint_m, step_m, band_m, settling_time_s, overshoot_m,
    overshoot_pct, final_error_m, max_abs_error_m, rise_time_s.
    """
    t_s = np.asarray(t_s, dtype=float)
    y = np.asarray(y, dtype=float)
    if y.size == 0:
        raise ValueError("step_response: no sample")
    y0 = float(y[0])
    step = float(setpoint) - y0
    band = max(band_frac * abs(step), band_min_m)
    e = y - setpoint
    out = {"initial_m": y0, "setpoint_m": float(setpoint), "step_m": step, "band_m": band,
           "settling_time_s": settling_time(t_s, e, band),
           "final_error_m": float(e[-1]), "max_abs_error_m": float(np.max(np.abs(e))),
           "overshoot_m": None, "overshoot_pct": None, "rise_time_s": None}
    if abs(step) >= band:
        sign = math.copysign(1.0, step)
        over = max(0.0, float(np.max(sign * e)))
        out["overshoot_m"] = over
        out["overshoot_pct"] = 100.0 * over / abs(step)
        progress = (y - y0) / step
        t10 = _first_crossing(t_s, progress, 0.1)
        t90 = _first_crossing(t_s, progress, 0.9)
        if t10 is not None and t90 is not None:
            out["rise_time_s"] = t90 - t10
    return out


def step_gaps(steps) -> dict:
    """Missing and repeated steps of a step sequence (any order).

    Returns {"first", "last", "received", "distinct", "missing", "duplicates", "gaps"} where
    gaps lists up to 20 ``[after_step, next_step]`` pairs around each hole.
    """
    steps = np.asarray(steps, dtype=np.int64)
    if steps.size == 0:
        return {"first": None, "last": None, "received": 0, "distinct": 0, "missing": 0,
                "duplicates": 0, "gaps": []}
    u = np.unique(steps)
    d = np.diff(u)
    holes = np.flatnonzero(d > 1)
    return {"first": int(u[0]), "last": int(u[-1]), "received": int(steps.size),
            "distinct": int(u.size), "missing": int(np.sum(d[holes] - 1)),
            "duplicates": int(steps.size - u.size),
            "gaps": [[int(u[i]), int(u[i + 1])] for i in holes[:20]]}


def common_steps(step_a, step_b) -> tuple[np.ndarray, np.ndarray]:
    """Indices (ia, ib) with step_a[ia] == step_b[ib]; both inputs sorted, distinct."""
    _, ia, ib = np.intersect1d(step_a, step_b, assume_unique=True, return_indices=True)
    return ia, ib


def control_period_s(t_s) -> float | None:
    """Median interval of a sorted stamp sequence (the control period); None if < 2 samples."""
    t_s = np.asarray(t_s, dtype=float)
    if t_s.size < 2:
        return None
    d = np.diff(t_s)
    d = d[d > 0]
    return float(np.median(d)) if d.size else None


def saturation(agent_steps: dict[int, np.ndarray], agent_saturated: dict[int, np.ndarray],
               dt_s: float) -> dict:
    """Saturation time: steps where any agent is saturated, times ``dt_s``.

    ``agent_steps[j]`` and ``agent_saturated[j]`` are per-agent arrays of equal length.
    Returns {"any_s", "any_pct", "steps", "per_agent_s": {j: s}}.
    """
    all_steps = [np.asarray(s, dtype=np.int64) for s in agent_steps.values()]
    if not all_steps or dt_s is None:
        return {"any_s": None, "any_pct": None, "steps": 0, "per_agent_s": {}}
    union = np.unique(np.concatenate(all_steps))
    sat = [np.asarray(agent_steps[j])[np.asarray(agent_saturated[j], dtype=bool)]
           for j in agent_steps]
    sat_union = np.unique(np.concatenate(sat)) if sat else np.array([], dtype=np.int64)
    n = int(sat_union.size)
    return {"any_s": n * dt_s, "any_pct": 100.0 * n / union.size if union.size else None,
            "steps": n,
            "per_agent_s": {int(j): float(np.count_nonzero(agent_saturated[j]) * dt_s)
                            for j in agent_steps}}


def setpoint_segments(t_s, setpoints_ned_m, tol_m: float = 1e-6) -> list[dict]:
    """Split a set-point sequence into segments of constant set-point.

    Returns [{"setpoint_ned_m", "start_index", "end_index" (exclusive), "t_start_s"}].
    """
    sp = np.asarray(setpoints_ned_m, dtype=float).reshape(-1, 3)
    t_s = np.asarray(t_s, dtype=float)
    if sp.shape[0] == 0:
        return []
    change = np.flatnonzero(np.any(np.abs(np.diff(sp, axis=0)) > tol_m, axis=1)) + 1
    starts = np.concatenate([[0], change])
    ends = np.concatenate([change, [sp.shape[0]]])
    return [{"setpoint_ned_m": [float(v) for v in sp[s]], "start_index": int(s),
             "end_index": int(e), "t_start_s": float(t_s[s])} for s, e in zip(starts, ends)]


def summary_stats(x) -> dict:
    """Peak (max), min, mean, peak absolute of a 1-D signal; Nones when empty."""
    x = np.asarray(x, dtype=float)
    if x.size == 0:
        return {"peak": None, "min": None, "mean": None, "peak_abs": None}
    return {"peak": float(np.max(x)), "min": float(np.min(x)), "mean": float(np.mean(x)),
            "peak_abs": float(np.max(np.abs(x)))}
