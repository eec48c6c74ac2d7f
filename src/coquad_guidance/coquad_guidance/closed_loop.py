"""Pure closed-loop check: the guidance flying a translational point-mass model.

Not the plant (that is coquad_sim): a fast check, without ROS, that the reference generators,
the reference PD and the missions have the right signs and sensible gains before the full
graph exists. Model: the attitude tracks the attitude reference exactly, optionally through a
first-order lag ``attitude_lag_s`` standing in for the attitude controller; the thrust
``U1 = M (g - a_z,cmd) / (cos phi cos theta)`` gives the vertical channel a PD on the vertical
reference plus its acceleration feed-forward; the translation is the full nonlinear
``p_dd = g e_z - R(phi, theta, psi) e_z U1 / M`` (eq. 15; eq. 19 is its small-angle form).

Run ``python -m coquad_guidance.closed_loop`` to print the metrics.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
import math

import numpy as np

from coquad_guidance.checks import GRAVITY_M_S2
from coquad_guidance.guidance import Guidance, GuidanceConfig
from coquad_guidance.missions import MissionParams

# vertical PD of the stand-in altitude controller: omega 4 rad/s, zeta 1
_KZ_P, _KZ_D = 16.0, 8.0


@dataclass
class Trace:
    """Logged run: ``t_s`` (n,), ``pos_ned_m`` (n, 3), ``vel_ned_m_s`` (n, 3),
    ``euler_rad`` (n, 3), ``phase`` (n,) list, ``ref_pos_ned_m`` (n, 3)."""

    t_s: np.ndarray
    pos_ned_m: np.ndarray
    vel_ned_m_s: np.ndarray
    euler_rad: np.ndarray
    ref_pos_ned_m: np.ndarray
    phase: list


def simulate(config: GuidanceConfig, duration_s: float, attitude_lag_s: float = 0.05,
             start_ned_m=(0.0, 0.0, 0.0), goals: dict | None = None) -> Trace:
    """Fly ``config`` for ``duration_s`` from rest at ``start_ned_m``.

    ``goals``: ``{t_s: (x, y, z, yaw)}`` goals given at those times.
    """
    g = GRAVITY_M_S2
    guid = Guidance(config)
    dt = config.dt_s
    n = int(round(duration_s / dt))
    pos = np.array(start_ned_m, dtype=float)
    vel = np.zeros(3)
    eul = np.zeros(3)
    state = np.zeros(15)
    out = Trace(np.empty(n), np.empty((n, 3)), np.empty((n, 3)), np.empty((n, 3)),
                np.empty((n, 3)), [])
    pending = sorted((goals or {}).items())
    alpha = dt / (attitude_lag_s + dt) if attitude_lag_s > 0 else 1.0
    for k in range(n):
        t = k * dt
        while pending and pending[0][0] <= t:
            guid.set_goal(*pending.pop(0)[1])
        state[0:3], state[3:6], state[6:9] = pos, vel, eul
        att, pref = guid.update(state, t)
        out.t_s[k] = t
        out.pos_ned_m[k] = pos
        out.vel_ned_m_s[k] = vel
        out.euler_rad[k] = eul
        out.ref_pos_ned_m[k] = pref[0:3]
        out.phase.append(guid.phase)
        eul = eul + alpha * (att[0:3] - eul)
        az_cmd = att[11] + _KZ_P * (att[9] - pos[2]) + _KZ_D * (att[10] - vel[2])
        phi, theta, psi = eul
        thrust_per_mass = max(0.0, (g - az_cmd) / (math.cos(phi) * math.cos(theta)))
        cf, sf, ct, st = math.cos(phi), math.sin(phi), math.cos(theta), math.sin(theta)
        cp, sp = math.cos(psi), math.sin(psi)
        body_z_world = np.array([cp * st * cf + sp * sf, sp * st * cf - cp * sf, ct * cf])
        acc = np.array([0.0, 0.0, g]) - body_z_world * thrust_per_mass
        vel = vel + acc * dt
        pos = pos + vel * dt
        if pos[2] > 0.0:            # ground
            pos[2] = 0.0
            vel[2] = min(vel[2], 0.0)
    return out


def step_metrics(t_s: np.ndarray, x: np.ndarray, target: float, start_index: int,
                 band_m: float = 0.3) -> tuple[float, float]:
    """``(settling_time_s, overshoot_m)`` of ``x`` towards ``target`` from ``start_index``:
    time after ``t_s[start_index]`` from which ``|x - target| <= band_m`` for good, and the
    largest excursion beyond the target in the direction of the move."""
    err = x[start_index:] - target
    outside = np.nonzero(np.abs(err) > band_m)[0]
    if len(outside) and outside[-1] == len(err) - 1:
        settle = math.inf
    else:
        last = outside[-1] + 1 if len(outside) else 0
        settle = t_s[start_index + last] - t_s[start_index]
    direction = math.copysign(1.0, target - x[start_index])
    overshoot = max(0.0, float(np.max(direction * err)))
    return float(settle), overshoot


def setpoint_metrics(trace: Trace, goal_xy=(50.0, 50.0)) -> dict:
    """Settling time (0.3 m band) and overshoot for X and Y, from the end of the take-off."""
    k0 = trace.phase.index("goto")
    sx, ox = step_metrics(trace.t_s, trace.pos_ned_m[:, 0], goal_xy[0], k0)
    sy, oy = step_metrics(trace.t_s, trace.pos_ned_m[:, 1], goal_xy[1], k0)
    final = float(np.hypot(*(trace.pos_ned_m[-1, :2] - goal_xy)))
    return {"settling_x_s": sx, "overshoot_x_m": ox, "settling_y_s": sy, "overshoot_y_m": oy,
            "final_error_m": final, "max_bank_deg": math.degrees(float(np.max(np.abs(
                trace.euler_rad[:, :2]))))}


def circle_metrics(trace: Trace, params: MissionParams, skip_s: float = 10.0) -> dict:
    """RMS and max radial error and RMS altitude error on the circle, after ``skip_s`` of it."""
    k0 = trace.phase.index("circle")
    k1 = k0 + int(round(skip_s / (trace.t_s[1] - trace.t_s[0])))
    p = trace.pos_ned_m[k1:]
    c = np.array(params.circle_center_ned_m)
    radial = np.hypot(p[:, 0] - c[0], p[:, 1] - c[1]) - params.circle_radius_m
    alt = p[:, 2] + params.takeoff_altitude_m
    return {"rms_radial_m": float(np.sqrt(np.mean(radial ** 2))),
            "max_radial_m": float(np.max(np.abs(radial))),
            "rms_altitude_m": float(np.sqrt(np.mean(alt ** 2))),
            "circle_time_s": float(trace.t_s[-1] - trace.t_s[k1])}


def main() -> None:
    base = GuidanceConfig()
    for lag in (0.0, 0.05, 0.1):
        tr = simulate(base, 60.0, attitude_lag_s=lag)
        m = setpoint_metrics(tr)
        print(f"setpoint, attitude lag {lag:.2f} s: " +
              ", ".join(f"{k} {v:.3f}" for k, v in m.items()))
    cfg = replace(base, mission=replace(base.mission, mission="circle"))
    for lag in (0.0, 0.05, 0.1):
        tr = simulate(cfg, 100.0, attitude_lag_s=lag)
        m = circle_metrics(tr, cfg.mission)
        print(f"circle,   attitude lag {lag:.2f} s: " +
              ", ".join(f"{k} {v:.3f}" for k, v in m.items()))


if __name__ == "__main__":
    main()
