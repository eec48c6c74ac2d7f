"""Estimate vs truth from a run's record: ``coquad/state`` (the estimate when sensing is on)
against ``coquad/ground_truth`` (the sim's true state), matched by step; the statuses a node
reported. On ``recording.read_run`` (the one reader of a record), no ROS. Each function takes
a run directory (its record is read) or a ``recording.Flight`` already read (or made from
memory by the in-process runner)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from coquad_model.params import DEFAULT_CONTROL_RATE_HZ
from coquad_tools.recording import Flight, read_run

#: the state fields compared, in this order: position, velocity, Euler angles, body rates
FIELDS = ("position_ned_m", "velocity_ned_m_s", "euler_rad", "body_rate_frd_rad_s")


def flight_of(run: Path | Flight) -> Flight:
    """``run`` itself if it is a ``Flight``, else its record read (``read_run``)."""
    return run if isinstance(run, Flight) else read_run(run)


def read_states(run: Path | Flight) -> dict[str, dict[int, np.ndarray]]:
    """{'state' | 'ground_truth': {step: (12,) position, velocity, Euler, body rates}};
    'state' is ``coquad/state`` (the estimate), empty without a ground truth."""
    f = flight_of(run)
    truth, estimate = (f.state, f.estimate) if f.estimate is not None else (None, f.state)

    def by_step(s):
        if s is None:
            return {}
        cols = np.hstack([np.asarray(s[n], dtype=float).reshape(len(s), -1) for n in FIELDS])
        return {int(k): row for k, row in zip(s.step, cols)}
    return {"state": by_step(estimate), "ground_truth": by_step(truth)}


def read_statuses(run: Path | Flight, name: str) -> list[tuple[float, int, str, dict]]:
    """Every /diagnostics status named ``name`` in the record, by stamp: (stamp [s], level,
    message, values as ``recording.parse_value`` reads them)."""
    return sorted(flight_of(run).status_history.get(name, []), key=lambda s: s[0])


def estimate_vs_truth(run: Path | Flight, skip_s: float = 0.0,
                      rate_hz: float = DEFAULT_CONTROL_RATE_HZ) -> dict:
    """RMS and max of the estimation error per state (position [m], velocity [m/s], attitude
    [deg], body rates [rad/s]) over the common steps after ``skip_s``; degraded steps (NaN
    position) counted apart."""
    s = read_states(run)
    steps = sorted(set(s["state"]) & set(s["ground_truth"]))
    steps = [k for k in steps if k / rate_hz >= skip_s]
    if not steps:
        return {"steps": 0}
    est = np.array([s["state"][k] for k in steps])
    tru = np.array([s["ground_truth"][k] for k in steps])
    ok = np.isfinite(est[:, 0])
    e = est[ok] - tru[ok]
    e[:, 6:9] = (e[:, 6:9] + math.pi) % (2 * math.pi) - math.pi

    def stats(cols, scale=1.0):
        x = e[:, cols] * scale
        return {"rms": (np.sqrt((x ** 2).mean(axis=0))).tolist(),
                "rms_norm": float(np.sqrt((x ** 2).sum(axis=1).mean())),
                "max_norm": float(np.sqrt((x ** 2).sum(axis=1)).max())}
    return {"steps": len(steps), "degraded_steps": int((~ok).sum()),
            "position_m": stats(slice(0, 3)), "velocity_m_s": stats(slice(3, 6)),
            "attitude_deg": stats(slice(6, 9), 180.0 / math.pi),
            "body_rate_rad_s": stats(slice(9, 12))}


def truth_final_error(run: Path | Flight, goal_ned_m) -> tuple[float, float]:
    """(horizontal, altitude) error of the *true* final position to ``goal_ned_m`` [m]."""
    s = read_states(run)["ground_truth"]
    p = s[max(s)][0:3]
    return (math.hypot(p[0] - goal_ned_m[0], p[1] - goal_ned_m[1]), abs(p[2] - goal_ned_m[2]))
