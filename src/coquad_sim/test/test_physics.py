"""Physics of the plant: equilibria, the paper's equations and errata, rotors, ground contact.

The kernel itself (conservation laws, the readable oracle) is test_physics_kernel.py; the
vehicle models are fixtures of conftest.py.
"""

import math

import numpy as np
import pytest

from coquad_model import layout as ly
from coquad_model.model import VehicleModel
from coquad_model.params import load_node_parameters, vehicle_from_parameters
from coquad_model.rotations import (
    quat_from_euler,
    rot_z,
    rotation_body_to_world,
    rotation_from_quat,
)
from coquad_model.vehicle import (
    AgentPlacement,
    PayloadSpec,
    QuadrotorSpec,
    VehicleDescription,
    line_layout,
)
from coquad_sim.config import PlantConfig
from coquad_sim.plant import Plant
from coquad_sim.watchdog import hover_commands

G = 9.81
AIR = PlantConfig(initial_position_ned_m=(0.0, 0.0, -50.0))


# ---------------------------------------------------------------- equilibria
def test_hover_equilibrium_at_computed_per_agent_thrust(default_model):
    model = default_model()
    u = hover_commands(model)
    # symmetric beam: each agent carries its own mass and half the payload (lever rule)
    q, p = model.vehicle.quad, model.vehicle.payload
    np.testing.assert_allclose(u[:, 0], (q.mass_kg + 0.5 * p.mass_kg) * G, rtol=1e-12)
    plant = Plant(model, AIR)
    for _ in range(5 * 250):
        plant.advance(u)
    x = plant.true_state()
    np.testing.assert_allclose(x[ly.POSITION], [0.0, 0.0, -50.0], atol=1e-9)
    np.testing.assert_allclose(x[3:], 0.0, atol=1e-9)
    assert plant.time_s == pytest.approx(5.0)


def test_hover_equilibrium_with_asymmetric_cg(irregular_model):
    model = irregular_model()
    u = hover_commands(model)
    np.testing.assert_allclose(model.mixing @ u.ravel(), [model.weight_n, 0, 0, 0], atol=1e-12)
    # the shares differ (the CG is off centre) and all are positive
    assert np.ptp(u[:, 0]) > 0.5 and (u[:, 0] > 0).all()
    plant = Plant(model, AIR)
    for _ in range(2 * 250):
        plant.advance(u)
    np.testing.assert_allclose(plant.true_state()[3:], 0.0, atol=1e-8)


def test_free_fall(default_model):
    plant = Plant(default_model(), PlantConfig(initial_position_ned_m=(1.0, 2.0, -100.0)))
    off = np.zeros((2, 4))
    for _ in range(2 * 250):
        plant.advance(off)
    x = plant.true_state()
    # RK4 is exact for a quadratic trajectory
    np.testing.assert_allclose(x[ly.POSITION], [1.0, 2.0, -100.0 + 0.5 * G * 4.0], atol=1e-9)
    np.testing.assert_allclose(x[ly.VELOCITY], [0.0, 0.0, 2.0 * G], atol=1e-9)
    np.testing.assert_allclose(x[6:], 0.0, atol=1e-12)


# ---------------------------------------------------------------- rotation
def test_rotation_stays_orthonormal_and_matches_eq2(irregular_model):
    plant = Plant(irregular_model(), PlantConfig(initial_position_ned_m=(0.0, 0.0, -500.0)))
    plant.set_state(position_ned_m=(0, 0, -500), body_rate_frd_rad_s=(3.0, 2.0, -4.0))
    off = np.zeros((3, 4))
    for _ in range(500):
        plant.advance(off)
        r = rotation_from_quat(plant.quaternion)
        np.testing.assert_allclose(r @ r.T, np.eye(3), atol=1e-12)
        assert np.linalg.det(r) == pytest.approx(1.0, abs=1e-12)
    # the published Euler angles describe the same rotation (eq. 2)
    np.testing.assert_allclose(rotation_body_to_world(plant.true_state()[ly.EULER]), r,
                               atol=1e-9)


# ---------------------------------------------------------------- the paper's equations
def test_translation_matches_eq15_at_any_attitude(default_model):
    """Errata 8: eq. 15 holds exactly (eq. 19 is only its small-angle form)."""
    model = default_model()
    plant = Plant(model, AIR)
    rng = np.random.default_rng(3)
    for _ in range(20):
        phi, theta, psi = rng.uniform(-1.0, 1.0, 3)
        plant.set_state(quaternion=quat_from_euler(np.array([phi, theta, psi])))
        plant.set_commands(hover_commands(model) * rng.uniform(0.2, 1.5))
        u1, mass = plant.thrust_n, model.mass.mass_kg
        acc = plant.derivative()[3:6]
        s, c = math.sin, math.cos
        np.testing.assert_allclose(acc, [
            (s(phi) * s(psi) + c(phi) * s(theta) * c(psi)) * -u1 / mass,
            (-s(phi) * c(psi) + c(phi) * s(theta) * s(psi)) * -u1 / mass,
            G + c(phi) * c(theta) * -u1 / mass], atol=1e-12)


def test_small_angle_agreement_with_eq16(default_model):
    """Near hover the full model (errata 5) reduces to eq. 16 with errata 6's gyro sign."""
    model = default_model()
    inertia = model.mass.inertia_kg_m2
    assert np.count_nonzero(np.abs(inertia - np.diag(np.diag(inertia))) > 1e-12) == 0
    ix, iy, iz = np.diag(inertia)
    plant = Plant(model, AIR)
    u = hover_commands(model)
    u[0, 1:] = [0.02, -0.03, 0.004]
    u[1, 1:] = [0.01, 0.015, 0.002]
    eps = 1e-3
    euler = np.array([2.0, -1.0, 0.5]) * eps
    rates = np.array([1.0, 2.0, -1.5]) * eps           # ~ Euler rates at small angles
    plant.set_state(quaternion=quat_from_euler(euler), body_rate_frd_rad_s=rates)
    plant.set_commands(u)
    _, u2, u3, u4 = plant.wrench
    jw = plant.rotor_momentum_z                        # J_r W of eq. 11
    assert abs(jw) > 1e-4
    phid, thetad, psid = rates
    eq16 = np.array([
        (iy - iz) / ix * thetad * psid - jw * thetad / ix + u2 / ix,
        (iz - ix) / iy * phid * psid + jw * phid / iy + u3 / iy,
        (ix - iy) / iz * thetad * phid + u4 / iz])
    full = plant.derivative()[10:13]
    np.testing.assert_allclose(full, eq16, rtol=1e-9, atol=1e-9)
    # the sign of eq. 10 would be measurably different
    eq10 = eq16 + 2.0 * jw * np.array([thetad / ix, -phid / iy, 0.0])
    assert np.abs(full - eq10).max() > 1e3 * np.abs(full - eq16).max()


def test_gyroscopic_torque_sign_is_errata6(default_model):
    """Torque ``J_r W (-q, p, 0)`` with ``W = sum_j (O1 - O2 + O3 - O4)`` (eq. 11, errata 6)."""
    model = default_model()
    plant = Plant(model, AIR)
    rng = np.random.default_rng(5)
    inertia = model.mass.inertia_kg_m2
    for _ in range(10):
        u = hover_commands(model)
        u[:, 3] = rng.uniform(-0.05, 0.05, 2)          # yaw moments: unbalanced spin
        w = rng.normal(size=3)
        plant.set_state(body_rate_frd_rad_s=w)
        plant.set_commands(u)
        omega = plant.rotor_speeds_rad_s
        big_w = float(np.sum(omega[:, 0] - omega[:, 1] + omega[:, 2] - omega[:, 3]))
        jr = model.vehicle.quad.rotor_inertia_kg_m2
        assert plant.rotor_momentum_z == pytest.approx(jr * big_w, rel=1e-12)
        gyro = inertia @ plant.derivative()[10:13] - plant.wrench[1:] + np.cross(w, inertia @ w)
        np.testing.assert_allclose(gyro, jr * big_w * np.array([-w[1], w[0], 0.0]), atol=1e-12)


@pytest.mark.parametrize("agent", [0, 1, 2])
def test_pure_force_and_pure_moment_per_agent_give_r_cross_f(agent, irregular_model):
    model = irregular_model()
    plant = Plant(model, AIR)
    r = model.mass.agent_positions_m[agent]
    psi = model.vehicle.agents[agent].yaw_rad
    inertia_inv = np.linalg.inv(model.mass.inertia_kg_m2)
    # pure force: thrust only on this agent
    u = np.zeros((3, 4))
    u[agent, 0] = 8.0
    plant.set_commands(u)
    f = np.array([0.0, 0.0, -8.0])
    np.testing.assert_allclose(plant.wrench, [8.0, *np.cross(r, f)], atol=1e-12)
    np.testing.assert_allclose(plant.derivative()[10:13], inertia_inv @ np.cross(r, f),
                               atol=1e-12)
    np.testing.assert_allclose(plant.derivative()[3:6], f / model.mass.mass_kg + [0, 0, G],
                               atol=1e-12)
    # moment on top of a thrust (rotor speeds cannot be negative): own moment rotated by psi_j
    m_agent = np.array([0.2, -0.15, 0.01])
    u[agent, 1:] = m_agent
    plant.set_commands(u)
    expected = np.cross(r, f) + rot_z(psi) @ m_agent
    np.testing.assert_allclose(plant.wrench, [8.0, *expected], atol=1e-12)
    np.testing.assert_allclose(plant.derivative()[10:13], inertia_inv @ expected, atol=1e-12)


def test_asymmetric_payload_cg_moves_cg_and_inertia_eq4_eq5():
    quad = QuadrotorSpec()
    payload = PayloadSpec(mass_kg=1.2, cg_offset_m=(0.4, 0.0, 0.02))
    agents = (AgentPlacement((0.5, 0.0, -0.06)), AgentPlacement((-0.5, 0.0, -0.06)))
    model = VehicleModel.from_description(VehicleDescription(quad=quad, payload=payload,
                                                             agents=agents))
    # eq. 4 for 2 agents + payload
    m = np.array([quad.mass_kg, quad.mass_kg, payload.mass_kg])
    pos = np.array([[0.5, 0, -0.06], [-0.5, 0, -0.06], [0.4, 0, 0.02]])
    cg = (m[:, None] * pos).sum(0) / m.sum()
    # eq. 5 corrected (errata 3): each body's own inertia + its own mass times its offset
    box = np.diag([payload.mass_kg * (0.05**2 + 0.05**2), payload.mass_kg * (1.5**2 + 0.05**2),
                   payload.mass_kg * (1.5**2 + 0.05**2)]) / 12
    inertia = box.copy() + sum(np.diag(quad.inertia_kg_m2) for _ in range(2))
    for mi, p in zip(m, pos - cg):
        inertia += mi * (p @ p * np.eye(3) - np.outer(p, p))
    plant = Plant(model, AIR)
    assert plant.body.mass_kg == pytest.approx(m.sum())
    np.testing.assert_allclose(np.reshape(plant.body.inertia_kg_m2, (3, 3)), inertia, atol=1e-12)
    assert cg[0] > 0.05 and abs(inertia[0, 2]) > 1e-4
    # equal thrusts now pitch the vehicle about the shifted CG: M_y = sum (x_j - X) T_j
    u = np.zeros((2, 4))
    u[:, 0] = 10.0
    plant.set_commands(u)
    moment = np.array([0.0, 10.0 * ((0.5 - cg[0]) + (-0.5 - cg[0])), 0.0])
    np.testing.assert_allclose(plant.wrench[1:], moment, atol=1e-12)
    np.testing.assert_allclose(plant.derivative()[10:13], np.linalg.solve(inertia, moment),
                               atol=1e-12)


@pytest.mark.parametrize("n", [2, 3, 4])
def test_layouts_from_configuration(tmp_path, n):
    layout = line_layout(n, spacing_m=0.8)
    yaml_text = "/**:\n  ros__parameters:\n"
    yaml_text += f"    vehicle.agent_x_m: {[a.position_m[0] for a in layout]}\n"
    yaml_text += f"    vehicle.agent_y_m: {[0.0] * n}\n"
    yaml_text += f"    vehicle.agent_z_m: {[-0.06] * n}\n"
    yaml_text += f"    vehicle.agent_yaw_rad: {[0.1 * j for j in range(n)]}\n"
    yaml_text += "    vehicle.payload.mass_kg: 0.8\n"
    yaml_text += "sim:\n  ros__parameters:\n    initial_position_ned_m: [0.0, 0.0, -10.0]\n"
    path = tmp_path / "coquad.yaml"
    path.write_text(yaml_text)
    values = load_node_parameters(path, "sim")
    model = VehicleModel.from_description(vehicle_from_parameters(values))
    plant = Plant(model, PlantConfig(initial_position_ned_m=tuple(
        values["initial_position_ned_m"])))
    assert plant.n_agents == n and plant.rotor_speeds_rad_s.shape == (n, 4)
    assert plant.body.mass_kg == pytest.approx(n * 0.65 + 0.8)
    u = hover_commands(model)
    for _ in range(250):
        plant.advance(u)
    np.testing.assert_allclose(plant.true_state()[ly.POSITION], [0, 0, -10.0], atol=1e-9)
    # one agent more thrust: climbs and rolls/pitches only as r x f says
    u[0, 0] += 1.0
    plant.set_commands(u)
    r0 = model.mass.agent_positions_m[0]
    np.testing.assert_allclose(plant.wrench[1:], np.cross(r0, [0, 0, -1.0]), atol=1e-12)


# ---------------------------------------------------------------- rotors
def test_rotor_clipping_never_gives_negative_squared_speeds():
    for quad in (QuadrotorSpec(), QuadrotorSpec(rotor_speed_min_rad_s=50.0)):
        model = VehicleModel.from_description(VehicleDescription(quad=quad))
        plant = Plant(model, AIR)
        rng = np.random.default_rng(11)
        cmds = rng.normal(size=(500, 2, 4)) * [20.0, 2.0, 2.0, 0.5]
        for u in cmds:
            omega2 = plant.rotors.squared_speeds(u)
            assert (omega2 >= quad.rotor_speed_min_rad_s ** 2).all()
            assert (omega2 <= quad.rotor_speed_max_rad_s ** 2 * (1 + 1e-12)).all()
            plant.set_commands(u)
            assert np.isfinite(plant.rotor_speeds_rad_s).all()
            assert plant.wrench[0] >= 0.0
        # a feasible command is reproduced exactly (eq. 21 inverted, then eq. 9/13)
        u = hover_commands(model)
        u[:, 1:] = [0.05, -0.05, 0.01]
        np.testing.assert_allclose(
            plant.rotors.produced_commands(plant.rotors.squared_speeds(u)), u, atol=1e-12)


def test_motor_lag_is_first_order(default_model):
    tau = 0.02
    model = default_model(lag_s=tau)
    plant = Plant(model, AIR)
    u = hover_commands(model)
    target = plant.rotors.speeds(u)
    plant.advance(u, n_substeps=20)                   # 20 ms = tau
    np.testing.assert_allclose(plant.rotor_speeds_rad_s, target * (1 - math.exp(-1)),
                               rtol=1e-6)
    for _ in range(250):
        plant.advance(u)
    np.testing.assert_allclose(plant.rotor_speeds_rad_s, target, rtol=1e-9)
    assert plant.thrust_n == pytest.approx(model.weight_n, rel=1e-9)


# ---------------------------------------------------------------- ground contact
def test_ground_contact_rest_liftoff_touchdown(default_model):
    model = default_model()
    plant = Plant(model, PlantConfig(force_ned_n=(3.0, -2.0, 0.0)))   # pushes sideways
    assert plant.landed
    u = hover_commands(model)
    for scale in (0.0, 0.5, 1.0):                    # up to exactly the weight: stays down
        for _ in range(100):
            plant.advance(u * scale)
        assert plant.landed
        np.testing.assert_array_equal(plant.true_state(), np.zeros(15))   # no sink, no slide
    u_tilt = u * 0.9
    u_tilt[0, 1:] = [0.2, 0.2, 0.02]                 # moments on the ground: no tipping
    for _ in range(100):
        plant.advance(u_tilt)
    np.testing.assert_array_equal(plant.true_state(), np.zeros(15))
    for _ in range(250):                              # 10 % more than the weight: lifts off
        plant.advance(u * 1.1)
    assert not plant.landed and plant.true_state()[2] < -0.01
    for _ in range(1000):                             # motors off: falls back, rests
        plant.advance(u * 0.0)
    assert plant.landed and plant.touchdowns == 1 and plant.touchdown_speed_m_s > 0.1
    x = plant.true_state()
    assert x[2] == 0.0 and (x[3:6] == 0).all() and (x[9:] == 0).all()
    np.testing.assert_allclose(x[6:8], 0.0, atol=1e-15)


def test_initial_yaw_and_position(default_model):
    plant = Plant(default_model(), PlantConfig(initial_position_ned_m=(3.0, -1.0, 0.0),
                                               initial_yaw_rad=0.7))
    x = plant.observed_state()
    np.testing.assert_allclose(x[ly.POSITION], [3.0, -1.0, 0.0])
    np.testing.assert_allclose(x[ly.EULER], [0.0, 0.0, 0.7], atol=1e-12)
    assert plant.landed


def test_motor_lag_spin_up_reaction_torque(default_model):
    """With lag, ``I w_dot = M - h_dot e_z - w x (I w + h)``: rotors spun up react on the body."""
    model = default_model(lag_s=0.05)
    plant = Plant(model, AIR)
    u = hover_commands(model)
    for _ in range(250):
        plant.advance(u)
    u[:, 3] = 0.02                                    # yaw step: rotors 2, 4 speed up
    plant.set_commands(u)
    h0 = plant.rotor_momentum_z
    plant.advance(u, n_substeps=1)
    h_dot = (plant.rotor_momentum_z - h0) / 1e-3
    assert abs(h_dot) > 1e-3
    inertia = model.mass.inertia_kg_m2
    moment = plant.wrench[1:] - [0.0, 0.0, h_dot]
    np.testing.assert_allclose(inertia @ plant.derivative()[10:13], moment, rtol=0.05,
                               atol=1e-6)


def test_float_set_commands_equals_numpy_rotor_model(default_model):
    """Without motor lag the plant's plain-float command path gives RotorModel's wrench."""
    model = default_model()
    plant = Plant(model)
    u = hover_commands(model) * 1.2
    u[:, 1:] = [[0.3, -0.2, 0.05], [-0.1, 0.4, -0.02]][: model.n_agents]
    u[0, 0] = 1e3                                        # beyond the rotor limits: clipped
    plant.set_commands(u)
    omega2 = plant.rotors.squared_speeds(u)
    np.testing.assert_allclose(plant.wrench, plant.rotors.system_wrench(omega2), rtol=1e-12)
    np.testing.assert_allclose(plant.rotor_speeds_rad_s, np.sqrt(omega2), rtol=1e-12)
    np.testing.assert_allclose(plant.rotor_momentum_z,
                               plant.rotors.angular_momentum_z(np.sqrt(omega2)), rtol=1e-12)


def test_true_state_matches_rotations(default_model):
    """The plain-float true_state is coquad_model.rotations' Euler angles and rates (eq. 6)."""
    from coquad_model.rotations import body_rates_to_euler_rates, euler_from_quat
    plant = Plant(default_model())
    q = quat_from_euler(np.array([0.3, -0.4, 2.5]))
    plant.set_state((1.0, -2.0, -3.0), (0.1, 0.2, -0.3), q, (0.4, -0.5, 0.6))
    x = plant.true_state()
    euler = euler_from_quat(q)
    np.testing.assert_allclose(x[ly.EULER], euler, atol=1e-15)
    np.testing.assert_allclose(x[ly.EULER_RATE],
                               body_rates_to_euler_rates(euler, [0.4, -0.5, 0.6]), atol=1e-15)
    np.testing.assert_allclose(x[ly.POSITION], [1.0, -2.0, -3.0])
    np.testing.assert_allclose(x[ly.BODY_RATE], [0.4, -0.5, 0.6])
