"""Horizontal reference generator (guidance_h_ref.c): closed form, saturation, trapezoid."""

import math

import numpy as np
import pytest

from coquad_guidance.checks import GuidanceConfigError
from coquad_guidance.h_ref import HorizontalRef, HRefParams


def run_pos(ref, sp, dt, n):
    out = np.empty((n, 6))
    for k in range(n):
        ref.update_from_pos_sp(sp[0], sp[1], dt)
        out[k] = (ref.x_m, ref.y_m, ref.vx_m_s, ref.vy_m_s, ref.ax_m_s2, ref.ay_m_s2)
    return out


@pytest.mark.parametrize("form", ["cascade", "route"])
def test_unsaturated_step_is_the_closed_form_second_order(form, second_order_step):
    p = HRefParams(form=form)
    errors = []
    for dt in (1.0 / 250.0, 1.0 / 500.0):
        ref = HorizontalRef(p)
        n = int(8.0 / dt)
        # 2 m along x: |v_cmd| = 1.38 m/s < 5, initial accel 2.7 m/s^2 < 5.66: unsaturated
        out = run_pos(ref, (2.0, 0.0), dt, n)
        t = dt * np.arange(1, n + 1)
        x, v = second_order_step(t, 2.0, p.omega_rad_s, p.zeta)
        errors.append(max(np.max(np.abs(out[:, 0] - x)) / 2.0,
                          np.max(np.abs(out[:, 2] - v)) / (2.0 * p.omega_rad_s)))
        assert np.max(np.abs(out[:, 2])) < p.max_speed_m_s
    assert errors[0] < 2.0 * p.omega_rad_s / 250.0, errors   # O(omega dt): Euler discretisation
    assert errors[1] < 0.6 * errors[0], errors   # first-order convergence to the closed form


def test_fifty_metre_step_speed_profile_is_trapezoidal_at_the_speed_limit():
    p = HRefParams()
    dt = 1.0 / 250.0
    ref = HorizontalRef(p)
    out = run_pos(ref, (50.0, 0.0), dt, int(25.0 / dt))
    speed = out[:, 2]
    assert np.max(speed) <= p.max_speed_m_s + 1e-12
    # one contiguous plateau within 2 % of 5 m/s lasting several seconds (v_cmd saturated
    # while |e| > 7.3 m; the speed closes on the limit with rate 2 zeta omega)
    cruise = speed > 0.98 * p.max_speed_m_s
    idx = np.nonzero(cruise)[0]
    assert len(idx) * dt > 6.0
    assert np.all(np.diff(idx) == 1)
    # ramp up is monotone, ramp down is monotone, no reversal, ends at the set-point
    up, down = speed[:idx[0]], speed[idx[-1]:]
    assert np.all(np.diff(up) >= -1e-12)
    assert np.all(np.diff(down[: np.argmin(down) + 1]) <= 1e-12)
    assert abs(out[-1, 0] - 50.0) < 0.01 and np.min(speed) > -0.05
    # the ramp up starts at the acceleration limit
    assert math.isclose(np.max(np.abs(out[:, 4])), p.max_accel_m_s2, rel_tol=1e-12)


@pytest.mark.parametrize("form", ["cascade", "route"])
def test_saturations_never_exceeded(form):
    p = HRefParams(form=form, max_speed_m_s=3.0, max_accel_m_s2=2.0)
    dt = 1.0 / 250.0
    rng = np.random.default_rng(3)
    ref = HorizontalRef(p)
    for _ in range(20):
        sp = rng.uniform(-80, 80, 2)
        out = run_pos(ref, sp, dt, 500)
        speed = np.hypot(out[:, 2], out[:, 3])
        accel = np.hypot(out[:, 4], out[:, 5])
        assert np.max(speed) <= p.max_speed_m_s * (1 + 1e-12)
        if form == "cascade":
            assert np.max(accel) <= p.max_accel_m_s2 * (1 + 1e-12)
        else:   # per axis, limits split along the route
            assert np.max(np.abs(out[:, 4:6])) <= p.max_accel_m_s2 * (1 + 1e-12)
            assert np.max(np.abs(out[:, 2:4])) <= p.max_speed_m_s * (1 + 1e-12)


def test_route_form_splits_the_limits_along_the_route():
    p = HRefParams(form="route")
    ref = HorizontalRef(p)
    out = run_pos(ref, (40.0, 30.0), 1.0 / 250.0, 1500)
    c, s = 40.0 / 50.0, 30.0 / 50.0
    assert np.max(np.abs(out[:, 2])) <= p.max_speed_m_s * c + 1e-9
    assert np.max(np.abs(out[:, 3])) <= p.max_speed_m_s * s + 1e-9
    assert math.isclose(np.max(out[:, 2]), p.max_speed_m_s * c, rel_tol=1e-3)   # cruises


def test_speed_setpoint_mode_is_first_order_with_tau():
    p = HRefParams()
    dt = 1.0 / 1000.0
    ref = HorizontalRef(p)
    n = int(p.tau_s / dt)
    for _ in range(n):
        ref.update_from_speed_sp(2.0, 0.0, dt)   # initial accel 4 m/s^2 < 5.66: unsaturated
    assert ref.vx_m_s == pytest.approx(2.0 * (1 - math.exp(-1.0)), abs=0.01)
    for _ in range(8000):
        ref.update_from_speed_sp(20.0, 20.0, dt)
    assert math.hypot(ref.vx_m_s, ref.vy_m_s) == pytest.approx(p.max_speed_m_s, rel=1e-5)


@pytest.mark.parametrize("kw, name", [({"omega_rad_s": 6.0}, "h_ref.omega_rad_s"),
                                      ({"zeta": 0.5}, "h_ref.zeta"),
                                      ({"max_speed_m_s": -1.0}, "h_ref.max_speed_m_s"),
                                      ({"max_accel_m_s2": math.nan}, "h_ref.max_accel_m_s2"),
                                      ({"form": "spline"}, "h_ref.form")])
def test_invalid_parameters_are_refused_naming_them(kw, name):
    with pytest.raises(GuidanceConfigError, match=name):
        HRefParams(**kw)


def test_defaults_are_paparazzis():
    p = HRefParams()
    assert p.omega_rad_s == pytest.approx(1.169, abs=1e-3)
    assert (p.zeta, p.tau_s, p.max_speed_m_s) == (0.85, 0.5, 5.0)
    assert p.max_accel_m_s2 == pytest.approx(9.81 * math.tan(math.radians(30)), abs=0.01)
