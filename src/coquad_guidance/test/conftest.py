"""Closed forms the reference-generator tests share (fixtures returning functions)."""

from __future__ import annotations

import math

import numpy as np
import pytest


def _second_order_step(t, amplitude, omega, zeta):
    """Closed-form step response (position, speed) of x_dd = w^2 (A - x) - 2 z w x_d, from
    rest at 0, underdamped (zeta < 1)."""
    wd = omega * math.sqrt(1.0 - zeta ** 2)
    e = np.exp(-zeta * omega * t)
    x = amplitude * (1.0 - e * (np.cos(wd * t) + zeta * omega / wd * np.sin(wd * t)))
    v = amplitude * e * omega ** 2 / wd * np.sin(wd * t)
    return x, v


@pytest.fixture
def second_order_step():
    """``second_order_step(t, amplitude, omega, zeta) -> (x, v)``: the reference generators'
    model (PPRZ guidance_h_ref.c, guidance_v_ref.c, the attitude reference) in closed form."""
    return _second_order_step
