"""The physics kernel (coquad_model.dynamics) against its readable oracle, and conservation laws.

``derivative`` below is the term-by-term form of the equations of dynamics.py (errata 5-6):
the plant integrates only the kernel's fused form, and these tests prove the two equal.
"""

from __future__ import annotations

import numpy as np
import pytest

from coquad_model import dynamics
from coquad_model.rotations import quat_from_euler, rotation_from_quat
from coquad_sim.config import PlantConfig
from coquad_sim.plant import Plant


# ---------------------------------------------------------------- the oracle
def derivative(x, thrust_n, moment_nm, h_z, h_z_dot, force_ext_ned_n, body):
    """Time derivative of the (13,) rigid-body state, written out term by term.

    ``M a = M g e_z + R (0, 0, -U_F) + F_ext`` (eq. 12-13, 15);
    ``I w_dot = M - h_dot e_z - w x (I w + h e_z)`` (errata 5-6); ``q_dot = 0.5 q (x) (0, w)``.
    """
    qw, qx, qy, qz = x[6:10]
    w = np.asarray(x[10:13], dtype=float)
    r = rotation_from_quat(np.array([qw, qx, qy, qz]))
    accel = (r @ [0.0, 0.0, -thrust_n] + np.asarray(force_ext_ned_n)) / body.mass_kg
    accel[2] += body.gravity_m_s2
    p, q, rr = w
    q_dot = 0.5 * np.array([-qx * p - qy * q - qz * rr, qw * p + qy * rr - qz * q,
                            qw * q + qz * p - qx * rr, qw * rr + qx * q - qy * p])
    inertia = np.asarray(body.inertia_kg_m2).reshape(3, 3)
    h = np.array([0.0, 0.0, h_z])
    gyroscopic = -np.cross(w, h)                         # h_z (-q, p, 0), errata 6
    w_dot = np.linalg.solve(inertia, np.asarray(moment_nm) - [0.0, 0.0, h_z_dot]
                            - np.cross(w, inertia @ w) + gyroscopic)
    return [*x[3:6], *accel, *q_dot, *w_dot]


def angular_momentum_world(x, body, h_z=0.0):
    """(3,) [kg m^2/s] total angular momentum about the CG in the world frame: ``R (I w + h)``."""
    inertia = np.asarray(body.inertia_kg_m2).reshape(3, 3)
    w = np.asarray(x[10:13], dtype=float)
    return rotation_from_quat(np.asarray(x[6:10])) @ (inertia @ w + np.array([0.0, 0.0, h_z]))


def rotational_energy(x, body):
    """[J] ``0.5 w^T I w`` of the rigid body (rotor spin energy excluded)."""
    inertia = np.asarray(body.inertia_kg_m2).reshape(3, 3)
    w = np.asarray(x[10:13], dtype=float)
    return 0.5 * float(w @ inertia @ w)


def random_case(rng):
    x = rng.normal(size=13)
    x[6:10] /= np.linalg.norm(x[6:10])
    wrench = (rng.uniform(0.0, 50.0), tuple(rng.normal(size=3)), rng.normal() * 0.05,
              rng.normal() * 0.5)
    return x.tolist(), wrench, tuple(rng.normal(size=3))


# ---------------------------------------------------------------- kernel == oracle
def test_kernel_derivative_equals_the_oracle(irregular_model):
    body = dynamics.RigidBody.from_model(irregular_model())
    kernel = dynamics.make_derivative(body)
    rng = np.random.default_rng(11)
    for _ in range(200):
        x, w, fe = random_case(rng)
        np.testing.assert_allclose(kernel(x, w, fe), derivative(x, *w, fe, body),
                                   rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("compiled", [False, True])
def test_fused_rk4_equals_rk4_of_the_oracle(irregular_model, compiled):
    """The plant's fused RK4 (dynamics.make_rk4, in Python and compiled) is the classical
    RK4 of the equations."""
    body = dynamics.RigidBody.from_model(irregular_model())
    rk4 = dynamics.make_rk4(body, compiled=compiled)
    rng = np.random.default_rng(12)
    h = 1e-3
    for _ in range(50):
        x, w0, fe = random_case(rng)
        wm = (w0[0] + 1.0, w0[1], w0[2] * 1.1, w0[3] * 0.9)
        w1 = (w0[0] + 2.0, w0[1], w0[2] * 1.2, w0[3] * 0.8)
        k1 = derivative(x, *w0, fe, body)
        k2 = derivative([a + 0.5 * h * b for a, b in zip(x, k1)], *wm, fe, body)
        k3 = derivative([a + 0.5 * h * b for a, b in zip(x, k2)], *wm, fe, body)
        k4 = derivative([a + h * b for a, b in zip(x, k3)], *w1, fe, body)
        expected = [a + h / 6.0 * (b + 2.0 * (c + d) + e)
                    for a, b, c, d, e in zip(x, k1, k2, k3, k4)]
        np.testing.assert_allclose(rk4(x, h, w0, wm, w1, fe), expected, rtol=1e-12, atol=1e-12)


def test_the_compiled_rk4_step_is_the_python_one_bit_for_bit(irregular_model, monkeypatch):
    """Same double operations in the same order: equal, not close, on 2000 random states and
    wrenches (numpy scalars and ints as Python passes them too), and over a 5 s flight of
    the plant; the default is the compiled step."""
    body = dynamics.RigidBody.from_model(irregular_model())
    python, compiled = (dynamics.make_rk4(body, compiled=c) for c in (False, True))
    assert type(dynamics.make_rk4(body)) is type(compiled)
    rng = np.random.default_rng(3)
    for n in range(2000):
        x, w0, fe = random_case(rng)
        wm = (w0[0] * 1.01, tuple(v * 0.9 for v in w0[1]), w0[2] * 1.1, w0[3] * 0.9)
        w1 = (np.float64(w0[0] * 1.02), w0[1], w0[2] * 1.2, 0)
        h = float(rng.choice([1e-3, 2e-3, 1.0 / 1200.0]))
        args = (list(x), h, w0, wm, w1, tuple(fe) if n % 2 else np.asarray(fe))
        assert compiled(*args) == python(*args)
    flights = []
    for python_kernel in ("1", ""):
        monkeypatch.setenv("COQUAD_PYTHON_KERNEL", python_kernel)
        plant = Plant(irregular_model(), PlantConfig(initial_position_ned_m=(0.0, 0.0, -5.0)))
        u = np.zeros((3, 4))
        u[:, 0] = plant.body.mass_kg * plant.body.gravity_m_s2 / 3 * 1.01
        for k in range(5 * 250):
            u[:, 1] = 0.02 * np.sin(0.01 * k)
            plant.advance(u)
        flights.append(plant.rigid_state.tolist())
    assert flights[0] == flights[1]


def test_the_compiled_rk4_step_refuses_malformed_arguments_by_name(irregular_model):
    rk4 = dynamics.make_rk4(dynamics.RigidBody.from_model(irregular_model()), compiled=True)
    x, w, fe = [0.0] * 6 + [1.0] + [0.0] * 6, (10.0, (0.0, 0.0, 0.0), 0.0, 0.0), (0.0,) * 3
    for bad, match in ((([0.0] * 12, 1e-3, w, w, w, fe), "the state x"),
                       ((x, 1e-3, (10.0, (0.0, 0.0), 0.0, 0.0), w, w, fe), "moment"),
                       ((x, 1e-3, w, (10.0, 0.0), w, fe), "a wrench"),
                       ((x, 1e-3, w, w, w, (0.0, "1", 0.0)), "value 1 is not a number"),
                       ((x, 1e-3, w, w, ("10", (0.0,) * 3, 0.0, 0.0), fe), "are numbers"),
                       ((x, 1e-3, w, w, w, None), "external force")):
        with pytest.raises((ValueError, TypeError), match=match):
            rk4(*bad)


# ---------------------------------------------------------------- conservation
def test_torque_free_rotation_conserves_momentum_and_energy(irregular_model):
    """10 s at 1 kHz RK4, motors off, tumbling with the full (non-diagonal) inertia tensor."""
    model = irregular_model()
    inertia = model.mass.inertia_kg_m2
    assert abs(inertia[0, 1]) > 1e-4 and abs(inertia[0, 2]) > 1e-5   # products of inertia
    plant = Plant(model, PlantConfig(initial_position_ned_m=(0.0, 0.0, -1000.0)))
    plant.set_state(position_ned_m=(0.0, 0.0, -1000.0),
                    quaternion=quat_from_euler(np.array([0.3, -0.2, 1.0])),
                    body_rate_frd_rad_s=(1.5, -0.8, 2.5))
    l0 = angular_momentum_world(plant.rigid_state, plant.body)
    e0 = rotational_energy(plant.rigid_state, plant.body)
    off = np.zeros((3, 4))
    for _ in range(10 * 250):
        plant.advance(off)
    assert plant.time_s == pytest.approx(10.0)
    x = plant.rigid_state
    np.testing.assert_allclose(angular_momentum_world(x, plant.body), l0,
                               rtol=0, atol=1e-9 * np.linalg.norm(l0))
    assert rotational_energy(x, plant.body) == pytest.approx(e0, rel=1e-9)
    # it really tumbled
    assert np.linalg.norm(x[10:13] - [1.5, -0.8, 2.5]) > 0.1


def test_torque_free_with_rotor_momentum_conserves_total_momentum(irregular_model):
    """``I w_dot = -w x (I w + h)``: total momentum ``R (I w + h)`` and ``w.I.w/2`` conserved."""
    body = dynamics.RigidBody.from_model(irregular_model())
    rk4 = dynamics.make_rk4(body)
    h_z = 0.08
    w = (0.0, (0.0, 0.0, 0.0), h_z, 0.0)
    x = [0.0] * 13
    x[6:10] = quat_from_euler(np.array([0.1, 0.4, -0.5])).tolist()
    x[10:13] = [0.7, -1.1, 0.4]
    l0 = angular_momentum_world(x, body, h_z)
    e0 = rotational_energy(x, body)
    for _ in range(5000):
        x = rk4(x, 1e-3, w, w, w, (0.0, 0.0, 0.0))
        n = np.linalg.norm(x[6:10])
        x[6:10] = [v / n for v in x[6:10]]
    np.testing.assert_allclose(angular_momentum_world(x, body, h_z), l0, atol=1e-9)
    assert rotational_energy(x, body) == pytest.approx(e0, rel=1e-9)
    # and the rotor momentum matters: without it the motion differs
    assert not np.allclose(angular_momentum_world(x, body, 0.0), l0, atol=1e-3)
