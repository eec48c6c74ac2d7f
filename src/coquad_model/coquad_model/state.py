"""Flat state vector of the rigid system as published on ``coquad/state``.

One (15,) float array, NED world frame and FRD body frame, with named index slices, so that
nodes convert messages with one copy and cores never depend on message types.
"""

from __future__ import annotations

import numpy as np

POSITION = slice(0, 3)      # [m] CG position, world NED
VELOCITY = slice(3, 6)      # [m/s] CG velocity, world NED
EULER = slice(6, 9)         # [rad] ZYX Euler angles (phi, theta, psi)
EULER_RATE = slice(9, 12)   # [rad/s] Euler angle rates
BODY_RATE = slice(12, 15)   # [rad/s] body rates (p, q, r), FRD
SIZE = 15


def make_state(position_ned_m=(0.0, 0.0, 0.0), velocity_ned_m_s=(0.0, 0.0, 0.0),
               euler_rad=(0.0, 0.0, 0.0), euler_rate_rad_s=(0.0, 0.0, 0.0),
               body_rate_frd_rad_s=(0.0, 0.0, 0.0)) -> np.ndarray:
    """Assemble a (15,) state vector from its parts."""
    x = np.empty(SIZE)
    x[POSITION] = position_ned_m
    x[VELOCITY] = velocity_ned_m_s
    x[EULER] = euler_rad
    x[EULER_RATE] = euler_rate_rad_s
    x[BODY_RATE] = body_rate_frd_rad_s
    return x
