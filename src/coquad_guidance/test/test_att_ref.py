"""Attitude reference generator: closed form, saturation, yaw wrap, derivative consistency."""

import math

import numpy as np
import pytest

from coquad_guidance.att_ref import AttitudeRef, AttRefParams
from coquad_guidance.checks import GuidanceConfigError


def run(ref, sp, dt, n):
    out = np.empty((n, 3, 3))
    for k in range(n):
        ref.update(*sp, dt)
        out[k] = (ref.angle_rad, ref.rate_rad_s, ref.accel_rad_s2)
    return out


def test_unsaturated_step_is_the_closed_form_second_order(second_order_step):
    p = AttRefParams()
    dt = 1.0 / 250.0
    ref = AttitudeRef(p)
    n = int(2.0 / dt)
    out = run(ref, (0.1, -0.1, 0.2), dt, n)   # small steps: far from the saturations
    t = dt * np.arange(1, n + 1)
    for i, a in enumerate((0.1, -0.1, 0.2)):
        w = p.omega_rad_s[i]
        x, v = second_order_step(t, a, w, p.zeta[i])
        assert np.max(np.abs(out[:, 0, i] - x)) < 2 * w * dt * abs(a)
        assert np.max(np.abs(out[:, 1, i] - v)) < 2 * w * dt * abs(a) * w


def test_rates_are_the_derivative_of_the_angles():
    """The rate output is the angle's derivative (the desired rates of eq. 34), not noise."""
    dt = 1.0 / 250.0
    out = run(AttitudeRef(), (0.3, -0.2, 0.5), dt, 500)
    d_angle = np.diff(out[:, 0, :], axis=0) / dt
    assert np.max(np.abs(d_angle - out[:-1, 1, :])) < 1e-9
    d_rate = np.diff(out[:, 1, :], axis=0) / dt
    assert np.max(np.abs(d_rate - out[:-1, 2, :])) < 1e-9


def test_saturations_never_exceeded():
    p = AttRefParams(max_rate_rad_s=(1.0, 0.5, 0.3), max_accel_rad_s2=(5.0, 4.0, 2.0))
    dt = 1.0 / 250.0
    ref = AttitudeRef(p)
    rng = np.random.default_rng(1)
    for _ in range(10):
        out = run(ref, rng.uniform(-1.5, 1.5, 3), dt, 300)
        for i in range(3):
            assert np.max(np.abs(out[:, 1, i])) <= p.max_rate_rad_s[i] + 1e-12
            assert np.max(np.abs(out[:, 2, i])) <= p.max_accel_rad_s2[i] + 1e-12
    assert np.max(np.abs(out[:, 1, 0])) == pytest.approx(1.0)   # the limit is reached


def test_default_sizing_unsaturated_for_a_full_bank_step():
    """20 deg bank step: peak rate and acceleration well below Paparazzi's saturations."""
    p = AttRefParams()
    out = run(AttitudeRef(p), (math.radians(20), 0.0, 0.0), 1.0 / 250.0, 500)
    assert np.max(np.abs(out[:, 1, 0])) < 0.5 * p.max_rate_rad_s[0]
    assert np.max(np.abs(out[:, 2, 0])) < 0.7 * p.max_accel_rad_s2[0]
    assert np.max(out[:, 0, 0]) < math.radians(20) * 1.005   # zeta 0.9: overshoot 0.15 %


def test_yaw_goes_the_short_way_round_and_stays_wrapped():
    ref = AttitudeRef()
    ref.reset((0.0, 0.0, 3.0))
    out = run(ref, (0.0, 0.0, -3.0), 1.0 / 250.0, 1000)
    yaw = out[:, 0, 2]
    assert np.all(yaw >= -math.pi) and np.all(yaw < math.pi)
    # increasing through pi, not back through 0 (only the 0.15 % overshoot comes back)
    assert np.min(out[:, 1, 2]) > -0.01 and np.max(out[:, 1, 2]) > 0.3
    assert math.cos(yaw[-1] + 3.0) > 0.9999


def test_invalid_parameters_refused():
    with pytest.raises(GuidanceConfigError, match="att_ref.omega_rad_s"):
        AttRefParams(omega_rad_s=(7.0, 7.0))
    with pytest.raises(GuidanceConfigError, match="att_ref.max_rate_rad_s"):
        AttRefParams(max_rate_rad_s=(1.0, -1.0, 1.0))
