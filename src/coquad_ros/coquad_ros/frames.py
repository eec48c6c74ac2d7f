"""NED/FRD -> REP-103 ENU/FLU for the markers (the odometry's pose and twist are the
odometry sensor kind's: ``coquad_model.sensor_kinds.odometry.fill_motion``). Pure.
"""

from __future__ import annotations

import numpy as np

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
