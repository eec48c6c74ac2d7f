"""Per-agent rotor model: commands -> rotor speeds -> the wrench the rotors really produce.

Eq. 21 inverted gives the squared rotor speeds an agent's 4-vector command asks for; they are
clipped to the rotor limits (a rotor makes no negative thrust and has a maximum speed), so the
produced 4-vector (eq. 9 and 13, ``G @ Omega**2``) can differ from the command. The produced
vectors of all agents are mixed into the system wrench by the one mixing matrix of eq. 14
(NED/FRD, errata 7) of ``VehicleModel``. Spin directions come from ``VehicleModel``'s single
table (errata 6); they give both the drag reaction torque (inside ``rotor_matrix``) and the
rotor angular momentum used for the gyroscopic torque (``dynamics.py``).
"""

from __future__ import annotations

import numpy as np

from coquad_model.model import VehicleModel


class RotorModel:
    """Rotor speeds and produced wrench of N agents (pure, no state but the limits).

    Arrays are agent-major: ``(N, 4)`` with rotor ``i`` of agent ``j`` at ``[j, i]``.
    """

    def __init__(self, model: VehicleModel) -> None:
        quad = model.vehicle.quad
        self.n_agents = model.n_agents
        self.omega_min_rad_s = quad.rotor_speed_min_rad_s
        self.omega_max_rad_s = quad.rotor_speed_max_rad_s
        self.omega2_min = quad.rotor_speed_min_rad_s ** 2
        self.omega2_max = quad.rotor_speed_max_rad_s ** 2
        self.time_constant_s = quad.motor_time_constant_s
        self.rotor_inertia_kg_m2 = quad.rotor_inertia_kg_m2
        self.spin_directions = np.asarray(model.spin_directions, dtype=float)
        self._g = model.rotor_matrix
        self._g_inv_t = model.rotor_matrix_inv.T.copy()
        self._mixing = model.mixing
        #: (4, 4N) stacked squared speeds (agent-major) -> system wrench (U_F, U_Mx, U_My, U_Mz):
        #: eq. 14 applied to eq. 21 of every agent, one matrix product per evaluation.
        self.wrench_matrix = model.mixing @ np.kron(np.eye(self.n_agents), self._g)
        #: (4N,) rotor speed -> angular momentum about body z [kg m^2/s per rad/s].
        #: Every agent frame shares the body z axis (agents differ by a yaw only), so the
        #: momentum of all rotors adds along z: h = J_r sum_j sum_i s_i Omega_ji (eq. 11).
        self.momentum_row = self.rotor_inertia_kg_m2 * np.tile(self.spin_directions,
                                                               self.n_agents)

    def squared_speeds(self, agent_commands: np.ndarray) -> np.ndarray:
        """Eq. 21 inverted and clipped: (N, 4) commands ``(T, Mx, My, Mz)`` -> (N, 4) ``Omega^2``.

        Never negative: each squared speed is clipped to ``[Omega_min^2, Omega_max^2]``.
        """
        omega2 = np.asarray(agent_commands, dtype=float) @ self._g_inv_t
        return np.clip(omega2, self.omega2_min, self.omega2_max, out=omega2)

    def speeds(self, agent_commands: np.ndarray) -> np.ndarray:
        """(N, 4) rotor speed set-points [rad/s] of the commands (clipped)."""
        return np.sqrt(self.squared_speeds(agent_commands))

    def produced_commands(self, omega2: np.ndarray) -> np.ndarray:
        """Eq. 9 and 13 (= eq. 21): (N, 4) ``Omega^2`` -> the (N, 4) agent vectors produced."""
        return np.asarray(omega2, dtype=float) @ self._g.T

    def system_wrench(self, omega2: np.ndarray) -> np.ndarray:
        """Eq. 14: (N, 4) ``Omega^2`` -> (4,) ``(U_F, U_Mx, U_My, U_Mz)`` about the system CG.

        ``U_F`` [N] acts along -z body; moments [N m] in body FRD.
        """
        return self._mixing @ self.produced_commands(omega2).ravel()

    def angular_momentum_z(self, omega: np.ndarray) -> float:
        """[kg m^2/s] total rotor angular momentum about body +z, ``J_r sum s_i Omega_i``.

        With the spin table ``(+1, -1, +1, -1)`` this is ``J_r`` times eq. 11's
        ``Omega_1 - Omega_2 + Omega_3 - Omega_4``, summed over agents (errata 6).
        """
        return float(self.momentum_row @ np.asarray(omega, dtype=float).ravel())
