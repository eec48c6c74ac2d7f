"""Rotor faults in the plant against closed forms: a rotor at fraction f takes exactly
(1 - f) of its column's wrench away, a stopped rotor has speed, wrench and momentum zero (with
and without motor lag), an agent off keeps its mass, and a healthy fault set is the healthy
plant bit for bit."""

from __future__ import annotations

import numpy as np
import pytest

from coquad_sim.config import PlantConfig
from coquad_sim.plant import Plant
from coquad_sim.watchdog import hover_commands

AIR = PlantConfig(initial_position_ned_m=(0.0, 0.0, -50.0))


def _command(model) -> np.ndarray:
    """Hover with some moment on every agent: every rotor at its own speed, none clipped."""
    u = hover_commands(model)
    u[:, 1:] = [[0.02, -0.015, 0.003]] * model.n_agents
    return u


def _wrench(plant, u) -> np.ndarray:
    plant.set_commands(u)
    return plant.wrench


@pytest.mark.parametrize("f", [0.0, 0.37, 0.5, 1.0])
def test_a_rotor_at_fraction_f_loses_exactly_1_minus_f_of_its_column(irregular_model, f):
    model = irregular_model()
    plant, u = Plant(model, AIR), _command(model)
    healthy = _wrench(plant, u)
    omega = plant.rotor_speeds_rad_s.ravel()
    j, i = 2, 1
    factor = np.ones((3, 4))
    factor[j, i] = f
    plant.set_rotor_faults(factor)
    faulted = _wrench(plant, u)
    column = plant.rotors.wrench_matrix[:, 4 * j + i]
    np.testing.assert_allclose(healthy - faulted, (1.0 - f) * column * omega[4 * j + i] ** 2,
                               rtol=1e-12, atol=1e-12)
    # speeds and momentum are the healthy ones: a rotor that lost thrust still spins
    np.testing.assert_allclose(plant.rotor_speeds_rad_s.ravel(), omega, rtol=1e-15)


def test_a_stopped_rotor_makes_nothing_and_has_no_momentum(irregular_model):
    model = irregular_model()
    plant, u = Plant(model, AIR), _command(model)
    healthy = _wrench(plant, u)
    omega = plant.rotor_speeds_rad_s.ravel()
    stopped = np.zeros((3, 4), dtype=bool)
    stopped[0, 3] = True
    plant.set_rotor_faults(None, stopped)
    faulted = _wrench(plant, u)
    r = 3
    assert plant.rotor_speeds_rad_s[0, 3] == 0.0
    np.testing.assert_allclose(healthy - faulted,
                               plant.rotors.wrench_matrix[:, r] * omega[r] ** 2, rtol=1e-12,
                               atol=1e-12)
    others = np.delete(np.arange(12), r)
    row = plant.rotors.momentum_row
    assert plant.rotor_momentum_z == pytest.approx(float(row[others] @ omega[others]),
                                                   rel=1e-14, abs=1e-15)
    assert plant.rotor_factors[0, 3] == 0.0


@pytest.mark.parametrize("lag_s", [0.01, 0.05])
def test_with_motor_lag_a_stopped_rotor_is_at_zero_at_every_instant(default_model, lag_s):
    model = default_model(lag_s)
    plant, u = Plant(model, AIR), _command(model)
    for _ in range(200):                        # spun up to the hover speeds
        plant.advance(u)
    stopped = np.zeros((2, 4), dtype=bool)
    stopped[1, 2] = True
    factor = np.ones((2, 4))
    factor[0, 0] = 0.6
    plant.set_rotor_faults(factor, stopped)
    plant.set_commands(u * 1.1)
    k, row = plant.rotors.wrench_matrix, plant.rotors.momentum_row
    for _ in range(4):                          # the RK4 stages of one period, and after
        w = plant.rotor_speeds_rad_s.ravel()
        assert w[6] == 0.0
        np.testing.assert_allclose(plant.wrench, k @ (plant.rotor_factors.ravel() * w * w),
                                   rtol=1e-12, atol=1e-12)
        assert plant.rotor_momentum_z == pytest.approx(float(row @ w), rel=1e-13, abs=1e-15)
        plant.advance(u * 1.1, 1)


def test_an_agent_off_keeps_its_mass_attached(default_model):
    model = default_model()
    plant, u = Plant(model, AIR), hover_commands(default_model())
    stopped = np.zeros((2, 4), dtype=bool)
    stopped[1] = True
    plant.set_rotor_faults(None, stopped)
    plant.set_commands(u)
    d = plant.derivative()
    # level: the vertical acceleration is g less what agent 1 alone lifts, over the full mass
    g = model.vehicle.gravity_m_s2
    assert d[5] == pytest.approx(g - u[0, 0] / model.mass.mass_kg, rel=1e-12)
    assert (plant.rotor_speeds_rad_s[1] == 0.0).all() and plant.wrench[0] == pytest.approx(
        u[0, 0], rel=1e-12)


@pytest.mark.parametrize("lag_s", [0.0, 0.02])
def test_no_fault_is_the_healthy_plant_bit_for_bit(default_model, lag_s):
    model = default_model(lag_s)
    a, b = Plant(model, AIR), Plant(model, AIR)
    b.set_rotor_faults(np.ones((2, 4)), np.zeros((2, 4), dtype=bool))
    u = _command(model)
    for k in range(300):
        a.advance(u * (1.0 + 0.1 * np.sin(0.05 * k)))
        b.advance(u * (1.0 + 0.1 * np.sin(0.05 * k)))
    assert np.array_equal(a.true_state(), b.true_state())
    assert np.array_equal(a.rotor_speeds_rad_s, b.rotor_speeds_rad_s)


def test_bad_rotor_faults_are_refused(default_model):
    plant = Plant(default_model(), AIR)
    with pytest.raises(ValueError, match=r"in \[0, 1\]"):
        plant.set_rotor_faults(np.full((2, 4), 1.5))
    with pytest.raises(ValueError, match="shape"):
        plant.set_rotor_faults(np.ones((3, 4)))


@pytest.mark.parametrize("f", [0.37, 1.0])
def test_the_rotor_thrusts_sum_to_the_plants_thrust_faults_included(irregular_model, f):
    """The markers' thrust arrows (``Plant.rotor_thrusts_n``, b W^2 times the fault factor,
    eq. 9) add up to the U_F the plant integrates."""
    model = irregular_model()
    plant, u = Plant(model, AIR), _command(model)
    factor = np.ones((3, 4))
    factor[1, 2] = f
    plant.set_rotor_faults(factor)
    plant.set_commands(u)
    thrusts = plant.rotor_thrusts_n
    assert thrusts.shape == (3, 4) and (thrusts > 0).all()
    np.testing.assert_allclose(thrusts.sum(), plant.thrust_n, rtol=1e-12)
    b = model.vehicle.quad.thrust_coeff_n_s2
    np.testing.assert_allclose(thrusts[1, 2], f * b * plant.rotor_speeds_rad_s[1, 2] ** 2,
                               rtol=1e-15)
