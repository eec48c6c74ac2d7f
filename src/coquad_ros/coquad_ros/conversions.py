"""Message <-> array conversion. Kept minimal: this runs in the lockstep hot path."""

from __future__ import annotations

import numpy as np

from coquad_interfaces.msg import SystemState
from coquad_model import state as st


def state_to_array(msg: SystemState) -> np.ndarray:
    """SystemState -> (15,) state vector (see coquad_model.state)."""
    x = np.empty(st.SIZE)
    x[st.POSITION] = msg.position_ned_m
    x[st.VELOCITY] = msg.velocity_ned_m_s
    x[st.EULER] = msg.euler_rad
    x[st.EULER_RATE] = msg.euler_rate_rad_s
    x[st.BODY_RATE] = msg.body_rate_frd_rad_s
    return x


def fill_state(msg: SystemState, x: np.ndarray) -> SystemState:
    """Write a (15,) state vector into ``msg`` (header and step are the caller's)."""
    msg.position_ned_m = x[st.POSITION]
    msg.velocity_ned_m_s = x[st.VELOCITY]
    msg.euler_rad = x[st.EULER]
    msg.euler_rate_rad_s = x[st.EULER_RATE]
    msg.body_rate_frd_rad_s = x[st.BODY_RATE]
    return msg
