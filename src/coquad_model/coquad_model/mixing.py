"""Rotor and system mixing matrices (eq. 9, 13, 14, 21; errata 6-7).

Two linear maps, built once and shared by plant, controller and allocator:

* ``rotor_matrix``: squared rotor speeds of one agent -> that agent's 4-vector
  ``u_j = (T_j, Mx_j, My_j, Mz_j)`` in its own FRD frame (eq. 21 = eq. 9 and 13).
* ``system_mixing_matrix``: the stacked agent vectors ``u = (u_1, ..., u_N)`` -> the system
  command ``U = (U_F, U_Mx, U_My, U_Mz)`` about the system CG (eq. 14, NED/FRD signs).
"""

from __future__ import annotations

import numpy as np

from coquad_model.rotations import rot_z
from coquad_model.vehicle import SPIN_DIRECTIONS, QuadrotorSpec

#: Rotor positions in the agent FRD frame, in units of the arm length (see QuadrotorSpec).
ROTOR_POSITIONS = np.array([[-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])


def rotor_matrix(quad: QuadrotorSpec) -> np.ndarray:
    """Eq. 21: ``u_j = G @ Omega_j**2`` with ``G`` (4, 4).

    Derived, not copied: rotor i at ``l * ROTOR_POSITIONS[i]`` with thrust ``b W_i^2`` along
    ``-z`` gives ``r x f = (-y T, x T, 0)``, and its drag reaction torque is
    ``-s_i d W_i^2`` about z for spin direction ``s_i``. The result equals eq. 9/13/21:
    ``Mx = l b (W4^2 - W2^2)``, ``My = l b (W3^2 - W1^2)``,
    ``Mz = d (-W1^2 + W2^2 - W3^2 + W4^2)``.
    """
    b, d, arm = quad.thrust_coeff_n_s2, quad.drag_coeff_nm_s2, quad.arm_length_m
    g = np.zeros((4, 4))
    for i, (x, y, _) in enumerate(ROTOR_POSITIONS * arm):
        g[:, i] = [b, -y * b, x * b, -SPIN_DIRECTIONS[i] * d]
    return g


def system_mixing_matrix(agent_positions_m: np.ndarray, agent_yaws_rad: np.ndarray
                         ) -> np.ndarray:
    """Eq. 14 in the NED/FRD frame (errata 7): ``U = A @ u``, ``A`` of shape (4, 4N).

    Agent j's thrust ``T_j`` acts along ``-z`` at ``r_j`` from the system CG:
    ``r_j x (0, 0, -T_j) = (-y_j T_j, +x_j T_j, 0)``; its own moments are rotated into the
    body frame by ``Rz(psi_j)``. ``U_F`` counts thrust positive upwards (along ``-z``).
    """
    positions = np.asarray(agent_positions_m, dtype=float)
    yaws = np.asarray(agent_yaws_rad, dtype=float)
    a = np.zeros((4, 4 * len(positions)))
    for j, ((x, y, _), psi) in enumerate(zip(positions, yaws)):
        a[:, 4 * j] = [1.0, -y, x, 0.0]
        a[1:, 4 * j + 1: 4 * j + 4] = rot_z(psi)
    return a
