"""Odometry: each agent's own autopilot estimate (what a PX4 publishes as
``vehicle_odometry``; the PX4 bridge republishes it as this message). Pure.

Sample data: ``position_ned_m``, ``quaternion`` (agent FRD -> NED), ``velocity_ned_m_s``
(the agent's point, world), ``rate_frd_rad_s`` (agent frame). Message: nav_msgs/Odometry on
``agent_j/odometry`` as REP-103 has it: pose in ``map`` (ENU), twist in the child frame, the
agent's FLU body (``agent_j/base_link``); covariances the configured variances. The pose and
twist are written by ``fill_motion``, which the sim's telemetry (``coquad/odom``) uses too.
"""

from __future__ import annotations

import math

import numpy as np

from coquad_model.rotations import enu_flu_quaternion, quat_enu_flu_to_ned_frd, rotation_from_quat
from coquad_model.schema import ParameterSpec
from coquad_model.sensor_kinds.kind import Channel, SensorKind, frd, ned, noise, outage, variance


def odometry_twist(q, velocity_ned_m_s, body_rate_frd_rad_s
              ) -> tuple[tuple[float, float, float], tuple[float, float, float]]:
    """Linear velocity and body rates in the child frame ``base_link`` (FLU), REP-103.

    ``v_FRD = R^T v_NED``; FRD -> FLU negates y and z.
    """
    w, x, y, z = q
    vn, ve, vd = velocity_ned_m_s
    # rows of R^T = columns of R(q)
    bx = (1 - 2 * (y * y + z * z)) * vn + 2 * (x * y + w * z) * ve + 2 * (x * z - w * y) * vd
    by = 2 * (x * y - w * z) * vn + (1 - 2 * (x * x + z * z)) * ve + 2 * (y * z + w * x) * vd
    bz = 2 * (x * z + w * y) * vn + 2 * (y * z - w * x) * ve + (1 - 2 * (x * x + y * y)) * vd
    p, qq, r = body_rate_frd_rad_s
    return (bx, -by, -bz), (p, -qq, -r)


def fill_motion(o, position_ned_m, q, velocity_ned_m_s, body_rate_frd_rad_s):
    """Write a body's motion (NED position and velocity, attitude ``q`` FRD -> NED, FRD body
    rates) into the ``nav_msgs/Odometry`` ``o`` as REP-103 has it: pose in the world ENU
    frame, twist in the child frame (the body's FLU). Header and covariances are the
    caller's."""
    pose = o.pose.pose
    n, e, d = position_ned_m
    pose.position.x, pose.position.y, pose.position.z = float(e), float(n), float(-d)
    qo = pose.orientation
    qo.w, qo.x, qo.y, qo.z = enu_flu_quaternion(q)
    lin, ang = odometry_twist(q, velocity_ned_m_s, body_rate_frd_rad_s)
    tw = o.twist.twist
    tw.linear.x, tw.linear.y, tw.linear.z = lin
    tw.angular.x, tw.angular.y, tw.angular.z = ang
    return o


def fill(msg, d: dict, c) -> None:
    """An agent's odometry sample ``d``, covariances the configured variances."""
    fill_motion(msg, [float(v) for v in d["position_ned_m"]],
                [float(v) for v in d["quaternion"]],
                [float(v) for v in d["velocity_ned_m_s"]],
                [float(v) for v in d["rate_frd_rad_s"]])
    pose_var = [c.odometry_position_std_m ** 2] * 3 + [c.odometry_attitude_std_rad ** 2] * 3
    twist_var = [c.odometry_velocity_std_m_s ** 2] * 3 + [c.odometry_rate_std_rad_s ** 2] * 3
    msg.pose.covariance = np.diag(pose_var).ravel().tolist()
    msg.twist.covariance = np.diag(twist_var).ravel().tolist()


def parse(m, c) -> dict | None:
    """The odometry reading (NED / FRD, variances per axis, the configured ones where the
    message says "unknown"); None for a sample that is not one (a value not finite, an
    orientation that is no rotation)."""
    p, o = m.pose.pose.position, m.pose.pose.orientation
    t = m.twist.twist
    values = (p.x, p.y, p.z, o.w, o.x, o.y, o.z, t.linear.x, t.linear.y, t.linear.z,
              t.angular.x, t.angular.y, t.angular.z)
    norm = math.sqrt(o.w * o.w + o.x * o.x + o.y * o.y + o.z * o.z)
    if not all(map(math.isfinite, values)) or not 0.5 < norm < 1.5:
        return None
    q = quat_enu_flu_to_ned_frd(np.array([o.w, o.x, o.y, o.z]) / norm)
    v_frd = np.array(frd(t.linear))
    pc, tc = m.pose.covariance, m.twist.covariance
    return {"position_ned_m": np.array(ned(p)),
            "quaternion": q,
            "velocity_ned_m_s": rotation_from_quat(q) @ v_frd,
            "rate_frd_rad_s": np.array(frd(t.angular)),
            # ENU axes -> NED: x and y swap (variances are per axis, signs do not matter)
            "var_position": np.array([variance(pc[i], c.odometry_position_std_m)
                                      for i in (7, 0, 14)]),
            "var_attitude": max(variance(pc[i], c.odometry_attitude_std_rad)
                                for i in (21, 28, 35)),
            # body-frame variances, taken as isotropic (the largest) in the world frame
            "var_velocity": np.full(3, max(variance(tc[i], c.odometry_velocity_std_m_s)
                                           for i in (0, 7, 14))),
            "var_rate": max(variance(tc[i], c.odometry_rate_std_rad_s) for i in (21, 28, 35))}


FIGURES = (
    noise("odometry.position_std_m", 0.02,
          "[m] std of an agent odometry's position error per axis"),
    noise("odometry.attitude_std_rad", 0.005,
          "[rad] std of the attitude error per axis (rotation vector, agent frame)"),
    noise("odometry.velocity_std_m_s", 0.02, "[m/s] std of the velocity error per axis"),
    noise("odometry.rate_std_rad_s", 0.002, "[rad/s] std of the body-rate error per axis"),
)

KIND = SensorKind(
    "odometry",
    (Channel("odometry", "odometry", "nav_msgs/msg/Odometry", True, fill, parse,
             body_child=True),),
    FIGURES,
    (
        ParameterSpec("odometry.rate_hz", 100.0,
                      "[Hz] rate of each agent's odometry (PX4's vehicle_odometry: 100 Hz)",
                      1.0, 1000.0),
        ParameterSpec("odometry.latency_s", 0.005,
                      "[s] odometry latency (the autopilot's estimator and the link)",
                      0.0, 1.0),
        *FIGURES,
        ParameterSpec("odometry.correlation_time_s", 0.5,
                      "[s] correlation time of the errors (first-order Gauss-Markov: a "
                      "filter's error is not white; 0: white)", 0.0, 1000.0),
        *outage("odometry", "odometry"),
    ),
    message_fields=("odometry.position_std_m", "odometry.attitude_std_rad",
                    "odometry.velocity_std_m_s", "odometry.rate_std_rad_s"),
)
