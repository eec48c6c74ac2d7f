"""Aerodynamic forces and moments of the rigid system from its airspeed (plant only).

Airspeed: ``v_a = R^T (v - wind)`` in body FRD, ``R`` body -> NED, ``wind`` the air mass'
velocity (``wind.py``). Laws and constants: ``coquad_model.aero`` (``VehicleDescription.aero``).

* Frame drag per body axis, quadratic (Hoerner 1965): ``F_i = -1/2 rho CdA_i |v_a,i| v_a,i``,
  applied at the system CG (no moment: the centre of pressure is taken at the CG).
* Rotor drag (H-force; Martin and Salaun, ICRA 2010; Mahony, Kumar, Corke, IEEE RAM 2012):
  rotor k at hub ``r_k`` (from the system CG, body FRD) sees the local airspeed
  ``v_k = v_a + w x r_k`` and makes ``F_k = -k_h Omega_k (v_k,x, v_k,y, 0)`` (every rotor disc
  lies in the body x-y plane: agents differ by a yaw only), with moment ``r_k x F_k``.

``AeroModel.wrench`` returns ``(F_ned, M_body)``; the plant evaluates it once per control
period from the state and rotor speeds at the period's start and holds it (zero-order hold:
the drag time constants, ``M / (dF/dv)`` ~ 8 s, dwarf the 4 ms period).
"""

from __future__ import annotations

import numpy as np

from coquad_model.mixing import ROTOR_POSITIONS
from coquad_model.model import VehicleModel
from coquad_model.rotations import rot_z


def rotor_hub_positions(model: VehicleModel) -> np.ndarray:
    """(4N, 3) rotor hubs relative to the system CG, body FRD, agent-major (as the plant's
    rotor arrays): agent CG + ``Rz(psi_j) l ROTOR_POSITIONS[i]``."""
    arm = model.vehicle.quad.arm_length_m
    rows = []
    for r_j, agent in zip(model.mass.agent_positions_m, model.vehicle.agents):
        rows.extend(np.asarray(r_j, float) + rot_z(agent.yaw_rad) @ (arm * p)
                    for p in ROTOR_POSITIONS)
    return np.array(rows)


def quat_to_matrix(q) -> np.ndarray:
    """Body FRD -> world NED rotation of the unit quaternion ``(w, x, y, z)``."""
    w, x, y, z = (float(v) for v in q)
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


class AeroModel:
    """Drag of the vehicle ``model`` (its ``vehicle.aero`` constants)."""

    def __init__(self, model: VehicleModel) -> None:
        aero = model.vehicle.aero
        self.half_rho_cda = 0.5 * aero.air_density_kg_m3 * np.asarray(aero.frame_drag_area_m2)
        self.k_h = aero.rotor_drag_coeff_n_s_m_rad
        self.hubs_m = rotor_hub_positions(model)
        self._hub_columns = tuple(np.ascontiguousarray(c) for c in self.hubs_m.T)

    def wrench(self, x13, rotor_speeds_rad_s, wind_ned_m_s) -> tuple[np.ndarray, np.ndarray]:
        """``(F_ned [N], M_body [N m])`` for state ``x13`` (plant layout: p, v, q, w),
        rotor speeds (4N,) [rad/s] and the wind (3,) [m/s] at the vehicle."""
        x = np.asarray(x13, float)
        r = quat_to_matrix(x[6:10])
        v_a = r.T @ (x[3:6] - np.asarray(wind_ned_m_s, float))
        f_body = -self.half_rho_cda * np.abs(v_a) * v_a
        m_body = np.zeros(3)
        if self.k_h > 0.0:
            hx, hy, hz = self._hub_columns
            n = len(hx)
            wx, wy, wz = (float(v) for v in x[10:13])
            kw = -self.k_h * np.asarray(rotor_speeds_rad_s, float).ravel()
            # w x r_k and r_k x F_k written out: np.cross costs 50 us a call on (8, 3)
            # arrays; the same products and differences in the same order (bit for bit)
            f_k = np.empty((n, 3))
            fx = f_k[:, 0] = kw * (v_a[0] + (wy * hz - wz * hy))
            fy = f_k[:, 1] = kw * (v_a[1] + (wz * hx - wx * hz))
            f_k[:, 2] = 0.0
            f_body = f_body + f_k.sum(axis=0)
            m_k = np.empty((n, 3))
            m_k[:, 0] = hy * 0.0 - hz * fy
            m_k[:, 1] = hz * fx - hx * 0.0
            m_k[:, 2] = hx * fy - hy * fx
            m_body = m_k.sum(axis=0)
        return r @ f_body, m_body
