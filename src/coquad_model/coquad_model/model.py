"""The derived rigid-system model: everything plant, controller and allocator share.

Built once from a ``VehicleDescription``; holds the mass properties (eq. 3-5), the rotor
matrix (eq. 21) and its inverse, and the system mixing matrix (eq. 14). No node computes any
of these on its own.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from coquad_model.mass_properties import MassProperties, compute_mass_properties
from coquad_model.mixing import rotor_matrix, system_mixing_matrix
from coquad_model.vehicle import SPIN_DIRECTIONS, VehicleDescription


@dataclass(frozen=True)
class VehicleModel:
    """Immutable bundle of the vehicle description and the matrices derived from it.

    Attributes:
        vehicle: the description it was built from.
        mass: mass properties about the system CG.
        rotor_matrix: (4, 4) ``u_j = G @ Omega_j**2`` (eq. 21), same for every agent.
        rotor_matrix_inv: (4, 4) ``G^-1``: agent command -> squared rotor speeds.
        mixing: (4, 4N) ``U = A @ u`` (eq. 14, NED/FRD).
        spin_directions: (4,) spin of rotors 1-4 about +z of the agent frame.
    """

    vehicle: VehicleDescription
    mass: MassProperties
    rotor_matrix: np.ndarray
    rotor_matrix_inv: np.ndarray
    mixing: np.ndarray
    spin_directions: np.ndarray

    @classmethod
    def from_description(cls, vehicle: VehicleDescription) -> VehicleModel:
        mass = compute_mass_properties(vehicle)
        g = rotor_matrix(vehicle.quad)
        yaws = np.array([a.yaw_rad for a in vehicle.agents])
        return cls(
            vehicle=vehicle,
            mass=mass,
            rotor_matrix=g,
            rotor_matrix_inv=np.linalg.inv(g),
            mixing=system_mixing_matrix(mass.agent_positions_m, yaws),
            spin_directions=SPIN_DIRECTIONS.copy(),
        )

    @property
    def n_agents(self) -> int:
        return self.vehicle.n_agents

    @property
    def weight_n(self) -> float:
        """[N] ``M g``: the hover thrust of the whole system."""
        return self.mass.mass_kg * self.vehicle.gravity_m_s2

    @property
    def principal_inertia_kg_m2(self) -> np.ndarray:
        """(3,) diagonal of the inertia tensor: ``I_X, I_Y, I_Z`` of eq. 5/27."""
        return np.diag(self.mass.inertia_kg_m2).copy()
