"""NED/FRD -> REP-103 ENU/FLU for the markers (the odometry's pose and twist are the
odometry sensor kind's: ``coquad_model.sensor_kinds.odometry.fill_motion``). Pure.
"""

from __future__ import annotations

import numpy as np

from coquad_model.mixing import ROTOR_POSITIONS
from coquad_model.model import VehicleModel
from coquad_model.rotations import ned_to_enu, quat_from_matrix, rot_z, rotation_from_quat

_T = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])   # NED <-> ENU
_F = np.diag([1.0, -1.0, -1.0])                                        # FRD <-> FLU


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


def rotor_positions_m(model: VehicleModel) -> np.ndarray:
    """(4N, 3) [m] every rotor's position from the CG in the body frame (FRD), agent by agent
    in rotor order: ``ROTOR_POSITIONS`` times the arm length in the agent's FRD frame
    (eq. 21), yawed by its ``psi_j``, at the agent's CG."""
    rotors = ROTOR_POSITIONS * model.vehicle.quad.arm_length_m
    return np.vstack([pos + rotors @ rot_z(a.yaw_rad).T for a, pos in
                      zip(model.vehicle.agents, model.mass.agent_positions_m)])


def rotor_arrows(rotors_m: np.ndarray, position_ned_m: np.ndarray, q: np.ndarray,
                 rotor_thrusts_n: np.ndarray, m_per_n: float) -> np.ndarray:
    """(4N, 2, 3) ENU start and end of one arrow per rotor: from the rotor
    (``rotor_positions_m``) along the thrust axis (body -z), ``m_per_n`` [m/N] long per
    newton of its thrust (``rotor_thrusts_n`` (N, 4) [N])."""
    r = rotation_from_quat(q)
    start = np.asarray(position_ned_m, dtype=float) + rotors_m @ r.T
    end = start - np.outer(np.ravel(rotor_thrusts_n) * m_per_n, r[:, 2])
    return (np.stack([start, end], axis=1) @ _T.T)
