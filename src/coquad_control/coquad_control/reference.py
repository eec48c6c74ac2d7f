"""Flat reference vector ``X_d`` of eq. 34 (attitude eq. 25, altitude eq. 32) + feed-forward.

One (12,) float array with named slices, mirroring ``AttitudeReference``, so that the control
core never depends on message types. Frames: ZYX Euler angles body FRD -> NED; z in NED (down).
"""

from __future__ import annotations

import numpy as np

EULER = slice(0, 3)         # [rad] phi_d, theta_d, psi_d
EULER_RATE = slice(3, 6)    # [rad/s] Euler angle rates of the reference
EULER_ACCEL = slice(6, 9)   # [rad/s^2] Euler angle accelerations (feed-forward)
Z = 9                       # [m] z_d, NED (down)
Z_RATE = 10                 # [m/s] z_dot_d, NED
Z_ACCEL = 11                # [m/s^2] z_dd_d, NED (feed-forward of U_F, errata 12)
SIZE = 12


def make_reference(euler_rad=(0.0, 0.0, 0.0), euler_rate_rad_s=(0.0, 0.0, 0.0),
                   euler_accel_rad_s2=(0.0, 0.0, 0.0), z_ned_m=0.0, z_rate_ned_m_s=0.0,
                   z_accel_ned_m_s2=0.0) -> np.ndarray:
    """Assemble a (12,) reference vector from its parts."""
    r = np.empty(SIZE)
    r[EULER] = euler_rad
    r[EULER_RATE] = euler_rate_rad_s
    r[EULER_ACCEL] = euler_accel_rad_s2
    r[Z], r[Z_RATE], r[Z_ACCEL] = z_ned_m, z_rate_ned_m_s, z_accel_ned_m_s2
    return r
