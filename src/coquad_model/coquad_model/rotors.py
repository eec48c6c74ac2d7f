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

from dataclasses import dataclass
import math

import numpy as np

from coquad_model.model import VehicleModel


@dataclass(frozen=True)
class RotorTransient:
    """The rotors ``s`` seconds after a command under a first-order motor lag ``tau``: each
    speed ``Omega(s) = c + d exp(-s / tau)`` from its speed at the command (``c`` the clipped
    set-point, ``d`` the initial offset). The wrench is linear in ``Omega^2 = c^2 + 2 c d e +
    d^2 e^2`` (``e = exp(-s / tau)``), so three 4-vectors give it exactly at any ``s``; the
    rotor momentum ``h = h_c + h_d e`` and its rate (the torque of spinning rotors up)."""

    c: np.ndarray               # (4N,) [rad/s]
    d: np.ndarray               # (4N,) [rad/s]
    time_constant_s: float
    w_c: tuple                  # (4,) (U_F, U_Mx, U_My, U_Mz) terms of 1, e, e^2
    w_cd: tuple
    w_dd: tuple
    h_c: float                  # [kg m^2/s]
    h_d: float

    def wrench(self, s: float) -> tuple:
        """``(U_F, (U_Mx, U_My, U_Mz), h_z, h_z_dot)`` at ``s`` [s] (``dynamics.py``'s form):
        eq. 9 and 13 (= eq. 21) mixed by eq. 14; ``h_z`` is ``J_r`` times eq. 11 summed over
        the agents (errata 6)."""
        e = math.exp(-s / self.time_constant_s)
        a, b, c = self.w_c, self.w_cd, self.w_dd
        e2 = e * e
        return (a[0] + e * b[0] + e2 * c[0],
                (a[1] + e * b[1] + e2 * c[1], a[2] + e * b[2] + e2 * c[2],
                 a[3] + e * b[3] + e2 * c[3]),
                self.h_c + self.h_d * e, -self.h_d * e / self.time_constant_s)

    def speeds(self, s: float) -> np.ndarray:
        """(4N,) rotor speeds [rad/s] at ``s``."""
        return self.c + self.d * math.exp(-s / self.time_constant_s)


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

    def squared_speeds(self, agent_commands: np.ndarray,
                       stopped: np.ndarray | None = None) -> np.ndarray:
        """Eq. 21 inverted and clipped: (N, 4) commands ``(T, Mx, My, Mz)`` -> (N, 4) ``Omega^2``.

        Never negative: each squared speed is clipped to ``[Omega_min^2, Omega_max^2]``;
        ``stopped`` (N, 4) bools: those rotors are at 0 whatever the command (a fault).
        """
        omega2 = np.asarray(agent_commands, dtype=float) @ self._g_inv_t
        omega2 = np.clip(omega2, self.omega2_min, self.omega2_max, out=omega2)
        if stopped is not None:
            omega2[stopped] = 0.0
        return omega2

    def speeds(self, agent_commands: np.ndarray) -> np.ndarray:
        """(N, 4) rotor speed set-points [rad/s] of the commands: eq. 21 inverted, clipped."""
        return np.sqrt(self.squared_speeds(agent_commands))

    def produced_commands(self, omega2: np.ndarray) -> np.ndarray:
        """Eq. 9 and 13 (= eq. 21): (N, 4) ``Omega^2`` -> the (N, 4) agent vectors produced."""
        return np.asarray(omega2, dtype=float) @ self._g.T

    def system_wrench(self, omega2: np.ndarray, factor: np.ndarray | None = None) -> np.ndarray:
        """Eq. 14: (N, 4) ``Omega^2`` -> (4,) ``(U_F, U_Mx, U_My, U_Mz)`` about the system CG.

        ``U_F`` [N] acts along -z body; moments [N m] in body FRD. ``factor`` (N, 4): the
        fraction of its nominal thrust and drag torque each rotor makes (a fault; eq. 9 and 13
        with ``b`` and ``d`` of that rotor scaled alike), None for all ones.
        """
        omega2 = np.asarray(omega2, dtype=float)
        if factor is not None:
            omega2 = omega2 * factor
        return self._mixing @ self.produced_commands(omega2).ravel()

    def transient(self, omega0: np.ndarray, agent_commands: np.ndarray,
                  factor: np.ndarray | None = None,
                  stopped: np.ndarray | None = None) -> RotorTransient:
        """The rotors from speeds ``omega0`` (4N,) after the (N, 4) ``agent_commands``, under
        the motor lag ``vehicle.quad.motor_time_constant_s`` (> 0). Faults: ``factor`` (N, 4)
        scales each rotor's column of the wrench (``system_wrench``); a ``stopped`` rotor is
        at speed 0 from the command on (set-point and offset 0: no thrust, drag or
        momentum)."""
        c = np.sqrt(self.squared_speeds(agent_commands, stopped)).ravel()
        d = np.asarray(omega0, dtype=float).ravel() - c
        if stopped is not None:
            d[np.asarray(stopped).ravel()] = 0.0
        k = self.wrench_matrix
        if factor is not None:
            k = k * np.asarray(factor, dtype=float).ravel()
        return RotorTransient(c, d, self.time_constant_s, tuple((k @ (c * c)).tolist()),
                              tuple((2.0 * k @ (c * d)).tolist()), tuple((k @ (d * d)).tolist()),
                              float(self.momentum_row @ c), float(self.momentum_row @ d))

    def angular_momentum_z(self, omega: np.ndarray) -> float:
        """[kg m^2/s] total rotor angular momentum about body +z, ``J_r sum s_i Omega_i``.

        With the spin table ``(+1, -1, +1, -1)`` this is ``J_r`` times eq. 11's
        ``Omega_1 - Omega_2 + Omega_3 - Omega_4``, summed over agents (errata 6).
        """
        return float(self.momentum_row @ np.asarray(omega, dtype=float).ravel())
