"""Rotations and Euler-angle kinematics (paper Sec. 3.2 and 3.4.1, with errata 1-2).

Frames: world NED (x north, y east, z down), body FRD (x forward along the beam, y right,
z down). Euler angles are ZYX: ``euler = (phi, theta, psi)`` = (roll, pitch, yaw).
Quaternions are scalar-first ``(w, x, y, z)`` and rotate body vectors into the world frame.
"""

from __future__ import annotations

import math

import numpy as np


def rotation_body_to_world(euler_rad: np.ndarray) -> np.ndarray:
    """Body FRD -> world NED rotation ``R_IB`` of eq. 2 (errata 1-2: ``Rz Ry Rx``).

    Element (2,2) is ``s(psi) s(theta) s(phi) + c(psi) c(phi)`` (printed with ``psi`` instead
    of ``s(psi)``). Returns a 3x3 array; ``v_world = R @ v_body``.
    """
    phi, theta, psi = euler_rad
    cf, sf = math.cos(phi), math.sin(phi)
    ct, st = math.cos(theta), math.sin(theta)
    cp, sp = math.cos(psi), math.sin(psi)
    return np.array(
        [
            [cp * ct, cp * st * sf - sp * cf, cp * st * cf + sp * sf],
            [sp * ct, sp * st * sf + cp * cf, sp * st * cf - cp * sf],
            [-st, ct * sf, ct * cf],
        ]
    )


def euler_rate_matrix(euler_rad: np.ndarray) -> np.ndarray:
    """``R_r`` of eq. 7: body rates ``(p, q, r) = R_r @ (phi_dot, theta_dot, psi_dot)`` (eq. 6)."""
    phi, theta, _ = euler_rad
    cf, sf = math.cos(phi), math.sin(phi)
    ct, st = math.cos(theta), math.sin(theta)
    return np.array([[1.0, 0.0, -st], [0.0, cf, sf * ct], [0.0, -sf, cf * ct]])


def body_rates_to_euler_rates(euler_rad: np.ndarray, body_rate_rad_s: np.ndarray) -> np.ndarray:
    """Inverse of eq. 6: Euler-angle rates from body rates (singular at ``theta = +-pi/2``)."""
    return np.array(euler_rates_floats(euler_rad, body_rate_rad_s))


def euler_rates_floats(euler_rad, body_rate_rad_s) -> tuple[float, float, float]:
    """``body_rates_to_euler_rates`` on any sequences, as a float tuple (the hot path)."""
    phi, theta, _ = euler_rad
    p, q, r = body_rate_rad_s
    cf, sf = math.cos(phi), math.sin(phi)
    ct, tt = math.cos(theta), math.tan(theta)
    return (p + (q * sf + r * cf) * tt, q * cf - r * sf, (q * sf + r * cf) / ct)


def rot_z(angle_rad: float) -> np.ndarray:
    """Rotation about z by ``angle_rad`` (agent frame -> body frame for relative yaw psi_j)."""
    c, s = math.cos(angle_rad), math.sin(angle_rad)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def quat_from_euler(euler_rad: np.ndarray) -> np.ndarray:
    """Unit quaternion (w, x, y, z) of the ZYX Euler angles (same rotation as eq. 2)."""
    phi, theta, psi = 0.5 * np.asarray(euler_rad, dtype=float)
    cf, sf = math.cos(phi), math.sin(phi)
    ct, st = math.cos(theta), math.sin(theta)
    cp, sp = math.cos(psi), math.sin(psi)
    return np.array(
        [
            cf * ct * cp + sf * st * sp,
            sf * ct * cp - cf * st * sp,
            cf * st * cp + sf * ct * sp,
            cf * ct * sp - sf * st * cp,
        ]
    )


def euler_from_quat(q: np.ndarray) -> np.ndarray:
    """ZYX Euler angles (phi, theta, psi) of a unit quaternion (w, x, y, z)."""
    return np.array(euler_floats_from_quat(q))


def euler_floats_from_quat(q) -> tuple[float, float, float]:
    """``euler_from_quat`` on any sequence, as a float tuple (the hot path)."""
    w, x, y, z = q
    phi = math.atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y))
    theta = math.asin(max(-1.0, min(1.0, 2.0 * (w * y - z * x))))
    psi = math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
    return (phi, theta, psi)


def rotation_from_quat(q: np.ndarray) -> np.ndarray:
    """Body -> world rotation matrix of a unit quaternion (w, x, y, z)."""
    w, x, y, z = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def wrap_angle(angle_rad: float) -> float:
    """Wrap an angle to [-pi, pi) (plain float in, plain float out: used in the hot path)."""
    return (angle_rad + math.pi) % (2.0 * math.pi) - math.pi


def ned_to_enu(v_ned: np.ndarray) -> np.ndarray:
    """World NED vector -> REP-103 ENU vector (x east, y north, z up)."""
    return np.array([v_ned[1], v_ned[0], -v_ned[2]])


def enu_to_ned(v_enu: np.ndarray) -> np.ndarray:
    """REP-103 ENU vector -> world NED vector (its own inverse)."""
    return np.array([v_enu[1], v_enu[0], -v_enu[2]])


def quat_ned_frd_to_enu_flu(q_ned_frd: np.ndarray) -> np.ndarray:
    """Attitude quaternion body FRD -> NED, re-expressed as body FLU -> world ENU (REP-103).

    ``R_enu_flu = T @ R_ned_frd @ F`` with ``T`` the NED->ENU axis swap and
    ``F = diag(1, -1, -1)`` the FLU->FRD flip; computed through the matrix for clarity.
    """
    t = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])
    f = np.diag([1.0, -1.0, -1.0])
    return quat_from_matrix(t @ rotation_from_quat(q_ned_frd) @ f)


def quat_enu_flu_to_ned_frd(q_enu_flu: np.ndarray) -> np.ndarray:
    """The inverse of ``quat_ned_frd_to_enu_flu``: ``R_ned_frd = T @ R_enu_flu @ F``, the same
    map (both swaps are their own inverses)."""
    return quat_ned_frd_to_enu_flu(q_enu_flu)


_S = math.sqrt(0.5)


def enu_flu_quaternion(q) -> tuple[float, float, float, float]:
    """Attitude (w, x, y, z) body FRD -> NED as body FLU -> world ENU, with ``w >= 0``: the
    closed form of ``quat_ned_frd_to_enu_flu`` (``q_T (x) q (x) q_F`` with ``q_T`` the 180 deg
    turn about (1, 1, 0)/sqrt 2 that swaps NED and ENU, ``q_F`` the 180 deg turn about x that
    flips FLU and FRD): the same result, about ten times cheaper, because odometry is
    published every step. A test checks the two agree."""
    w, x, y, z = q
    out = (-_S * (w + z), -_S * (x + y), _S * (y - x), _S * (z - w))
    return out if out[0] >= 0.0 else (-out[0], -out[1], -out[2], -out[3])


def quat_from_matrix(r: np.ndarray) -> np.ndarray:
    """Unit quaternion (w, x, y, z), w >= 0, of a rotation matrix (Shepperd's method)."""
    tr = r[0, 0] + r[1, 1] + r[2, 2]
    if tr > 0.0:
        s = 2.0 * math.sqrt(tr + 1.0)
        q = np.array([0.25 * s, (r[2, 1] - r[1, 2]) / s, (r[0, 2] - r[2, 0]) / s,
                      (r[1, 0] - r[0, 1]) / s])
    elif r[0, 0] > r[1, 1] and r[0, 0] > r[2, 2]:
        s = 2.0 * math.sqrt(1.0 + r[0, 0] - r[1, 1] - r[2, 2])
        q = np.array([(r[2, 1] - r[1, 2]) / s, 0.25 * s, (r[0, 1] + r[1, 0]) / s,
                      (r[0, 2] + r[2, 0]) / s])
    elif r[1, 1] > r[2, 2]:
        s = 2.0 * math.sqrt(1.0 + r[1, 1] - r[0, 0] - r[2, 2])
        q = np.array([(r[0, 2] - r[2, 0]) / s, (r[0, 1] + r[1, 0]) / s, 0.25 * s,
                      (r[1, 2] + r[2, 1]) / s])
    else:
        s = 2.0 * math.sqrt(1.0 + r[2, 2] - r[0, 0] - r[1, 1])
        q = np.array([(r[1, 0] - r[0, 1]) / s, (r[0, 2] + r[2, 0]) / s,
                      (r[1, 2] + r[2, 1]) / s, 0.25 * s])
    q /= np.linalg.norm(q)
    return q if q[0] >= 0.0 else -q
