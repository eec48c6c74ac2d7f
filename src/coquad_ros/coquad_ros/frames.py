"""NED/FRD -> REP-103 ENU/FLU for the standard-tool outputs (odometry, markers). Pure.

``enu_flu_quaternion`` is the closed form of ``coquad_model.rotations.quat_ned_frd_to_enu_flu``
(``q_T (x) q (x) q_F`` with ``q_T`` the 180 deg turn about (1, 1, 0)/sqrt 2 that swaps NED
and ENU, ``q_F`` the 180 deg turn about x that flips FLU and FRD): the same result, about
ten times cheaper, because odometry is published every step. A test checks the two agree.
"""

from __future__ import annotations

import math

import numpy as np

from coquad_model.model import VehicleModel
from coquad_model.rotations import ned_to_enu, quat_from_matrix, rot_z, rotation_from_quat

_S = math.sqrt(0.5)
_T = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])   # NED <-> ENU
_F = np.diag([1.0, -1.0, -1.0])                                        # FRD <-> FLU


def enu_flu_quaternion(q) -> tuple[float, float, float, float]:
    """Attitude (w, x, y, z) body FRD -> NED as body FLU -> world ENU, with ``w >= 0``."""
    w, x, y, z = q
    out = (-_S * (w + z), -_S * (x + y), _S * (y - x), _S * (z - w))
    return out if out[0] >= 0.0 else (-out[0], -out[1], -out[2], -out[3])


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


def marker_poses(model: VehicleModel, position_ned_m: np.ndarray, q: np.ndarray
                 ) -> list[tuple[np.ndarray, np.ndarray]]:
    """ENU poses ``(position, quaternion w,x,y,z)`` of the payload beam and of each agent.

    The beam marker sits at the beam's geometric centre (``-cg_structure_m`` from the CG),
    each agent at its CG, rotated by its relative yaw ``psi_j``.
    """
    r = rotation_from_quat(q)
    p = np.asarray(position_ned_m, dtype=float)
    r_enu = _T @ r
    poses = [(ned_to_enu(p + r @ (-model.mass.cg_structure_m)),
              quat_from_matrix(r_enu @ _F))]
    for a, pos in zip(model.vehicle.agents, model.mass.agent_positions_m):
        poses.append((ned_to_enu(p + r @ pos), quat_from_matrix(r_enu @ rot_z(a.yaw_rad) @ _F)))
    return poses
