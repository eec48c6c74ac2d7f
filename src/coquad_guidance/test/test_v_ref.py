"""Vertical reference generator (guidance_v_ref.c): closed form, clamps, climb-rate mode."""

import math

import numpy as np
import pytest

from coquad_guidance.checks import GRAVITY_M_S2, GuidanceConfigError
from coquad_guidance.v_ref import VerticalRef, VRefParams


def run(ref, z_sp, dt, n):
    out = np.empty((n, 3))
    for k in range(n):
        ref.update_from_z_sp(z_sp, dt)
        out[k] = (ref.z_m, ref.zd_m_s, ref.zdd_m_s2)
    return out


def test_unsaturated_step_is_the_closed_form_second_order(second_order_step):
    p = VRefParams()
    errors = []
    for dt in (1.0 / 250.0, 1.0 / 500.0):
        ref = VerticalRef(p)
        n = int(6.0 / dt)
        out = run(ref, -0.5, dt, n)   # 0.5 m climb: accel 1.5 m/s^2, speed < 0.5 m/s
        t = dt * np.arange(1, n + 1)
        z, zd = second_order_step(t, -0.5, p.omega_rad_s, p.zeta)
        # errors relative to the step and to its speed scale A omega
        errors.append(max(np.max(np.abs(out[:, 0] - z)) / 0.5,
                          np.max(np.abs(out[:, 1] - zd)) / (0.5 * p.omega_rad_s)))
    assert errors[0] < 2.0 * p.omega_rad_s / 250.0, errors   # O(omega dt): Euler discretisation
    assert errors[1] < 0.6 * errors[0], errors


@pytest.mark.parametrize("z_sp", [-45.0, 0.0])
def test_clamps_never_exceeded(z_sp):
    p = VRefParams()
    ref = VerticalRef(p)
    ref.reset(-22.0)
    out = run(ref, z_sp, 1.0 / 250.0, 5000)
    assert np.min(out[:, 1]) >= p.min_speed_m_s and np.max(out[:, 1]) <= p.max_speed_m_s
    assert np.min(out[:, 2]) >= p.min_accel_m_s2 and np.max(out[:, 2]) <= p.max_accel_m_s2
    # a long move saturates the speed: climb at -3 m/s, descend at +3 m/s
    assert np.max(np.abs(out[:, 1])) == pytest.approx(3.0)
    assert out[-1, 0] == pytest.approx(z_sp, abs=0.01)


def test_descent_acceleration_clamp_keeps_thrust_positive():
    p = VRefParams()
    ref = VerticalRef(p)
    out = run(ref, 10.0, 1.0 / 250.0, 50)   # a 10 m drop wants 30 m/s^2 down
    assert np.max(out[:, 2]) == pytest.approx(0.8 * GRAVITY_M_S2)


def test_climb_rate_mode_tracks_rate_and_stays_near_the_measurement():
    p = VRefParams()
    ref = VerticalRef(p)
    dt = 1.0 / 250.0
    for _ in range(int(0.25 / dt)):
        ref.update_from_zd_sp(-1.0, 0.0, dt)
    assert ref.zd_m_s == pytest.approx(-(1 - math.exp(-1.0)), abs=0.02)
    for _ in range(2000):   # vehicle stuck at z = 0: reference held within 2 m of it
        ref.update_from_zd_sp(-1.0, 0.0, dt)
        assert abs(ref.z_m) <= p.max_z_diff_m + 1e-12


def test_defaults_and_validation():
    p = VRefParams()
    assert p.omega_rad_s == pytest.approx(1.745, abs=1e-3) and p.zeta == 0.85
    assert p.min_accel_m_s2 == pytest.approx(-2 * 9.81)
    assert (p.min_speed_m_s, p.max_speed_m_s) == (-3.0, 3.0)
    with pytest.raises(GuidanceConfigError, match="v_ref.max_accel_m_s2"):
        VRefParams(max_accel_m_s2=12.0)
    with pytest.raises(GuidanceConfigError, match="v_ref.min_speed_m_s"):
        VRefParams(min_speed_m_s=1.0)
