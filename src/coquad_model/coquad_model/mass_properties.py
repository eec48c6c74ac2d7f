"""Mass properties of the rigid system (eq. 3-5, generalised to N agents; errata 3-4).

Every body (each agent and the payload) contributes its own inertia tensor, rotated into the
body frame by its relative yaw and shifted to the system CG with the parallel-axis theorem
using *its own* mass (eq. 5 prints ``m``; errata 3). Products of inertia are kept.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from coquad_model.rotations import rot_z
from coquad_model.vehicle import VehicleDescription


@dataclass(frozen=True)
class MassProperties:
    """Mass, CG and inertia of the rigid system.

    Attributes:
        mass_kg: total mass ``M`` (eq. 5).
        cg_structure_m: (3,) system CG in the structure frame (eq. 4).
        inertia_kg_m2: (3, 3) inertia tensor about the CG, body FRD axes (eq. 5, full tensor).
        agent_positions_m: (N, 3) agent CGs relative to the system CG, body FRD.
        payload_position_m: (3,) payload CG relative to the system CG, body FRD.
    """

    mass_kg: float
    cg_structure_m: np.ndarray
    inertia_kg_m2: np.ndarray
    agent_positions_m: np.ndarray
    payload_position_m: np.ndarray


def shifted_inertia(inertia_cg_kg_m2: np.ndarray, mass_kg: float, offset_m: np.ndarray
                    ) -> np.ndarray:
    """Parallel-axis theorem: inertia about a point at ``-offset_m`` from the body's CG.

    ``I + m (|d|^2 E - d d^T)`` with ``d = offset_m`` the body CG relative to the new point.
    """
    d = np.asarray(offset_m, dtype=float)
    return inertia_cg_kg_m2 + mass_kg * (float(d @ d) * np.eye(3) - np.outer(d, d))


def compute_mass_properties(vehicle: VehicleDescription) -> MassProperties:
    """Eq. 3-5 for N agents and one beam payload, with the full inertia tensor."""
    quad, payload = vehicle.quad, vehicle.payload
    agent_pos = np.array([a.position_m for a in vehicle.agents], dtype=float)
    payload_pos = np.asarray(payload.cg_offset_m, dtype=float)
    masses = np.append(np.full(vehicle.n_agents, quad.mass_kg), payload.mass_kg)
    positions = np.vstack([agent_pos, payload_pos])

    total = float(masses.sum())                                           # eq. 5, M
    cg = (masses[:, None] * positions).sum(axis=0) / total                # eq. 4

    inertia = shifted_inertia(payload.inertia_about_cg_kg_m2, payload.mass_kg,
                              payload_pos - cg)                            # eq. 3 + eq. 5
    quad_inertia = np.diag(quad.inertia_kg_m2)
    for a, pos in zip(vehicle.agents, agent_pos):
        r = rot_z(a.yaw_rad)
        inertia = inertia + shifted_inertia(r @ quad_inertia @ r.T, quad.mass_kg, pos - cg)
    return MassProperties(
        mass_kg=total,
        cg_structure_m=cg,
        inertia_kg_m2=0.5 * (inertia + inertia.T),
        agent_positions_m=agent_pos - cg,
        payload_position_m=payload_pos - cg,
    )
