"""Aerodynamics, wind (steady, Dryden, 1-cosine gust) and the truth vehicle."""

from dataclasses import replace
import math
from pathlib import Path

import numpy as np
import pytest

from coquad_model.model import VehicleModel
from coquad_model.params import load_node_parameters
from coquad_model.vehicle import VehicleDescription
from coquad_sim import dryden
from coquad_sim.aero import AeroModel, rotor_hub_positions
from coquad_sim.air_config import AIR_PARAMETERS, AirConfig, air_config_from_parameters
from coquad_sim.config import PlantConfig, configs_from_parameters
from coquad_sim.gusts import OneCosineGust
from coquad_sim.mismatch import describe, truth_vehicle
from coquad_sim.plant import Plant
from coquad_sim.watchdog import hover_commands
from coquad_sim.wind import Wind

CONFIG = Path(__file__).resolve().parents[3] / "src" / "coquad_bringup" / "config" / "coquad.yaml"
VEHICLE = VehicleDescription()
MODEL = VehicleModel.from_description(VEHICLE)
HOVER = hover_commands(MODEL)


# ---------------------------------------------------------------- Dryden (MIL-HDBK-1797)
def test_low_altitude_scales_follow_the_handbook_formulas():
    # at h = 100 ft: k = 0.177 + 0.0823; L_u = 100 / k^1.2 ft, L_w = h / 2, sigma_w = 0.1 W20
    (l_u, l_v, l_w), (s_u, s_v, s_w) = dryden.low_altitude_scales(100 * dryden.FT_M, "moderate")
    k = 0.177 + 0.000823 * 100
    assert l_u == pytest.approx(100 / k**1.2 * 0.3048)
    assert l_v == pytest.approx(l_u / 2) and l_w == pytest.approx(50 * 0.3048)
    assert s_w == pytest.approx(3.0 * 1852 / 3600)          # 0.1 * 30 kt
    assert s_u == s_v == pytest.approx(s_w / k**0.4)
    light = dryden.low_altitude_scales(30.0, "light")[1][2]
    severe = dryden.low_altitude_scales(30.0, "severe")[1][2]
    assert severe == pytest.approx(3 * light)


@pytest.mark.parametrize("dt_s", [0.004, 0.02])
def test_sampled_covariance_is_the_dryden_autocorrelation(dt_s):
    """Exact sampling: lag-k covariance C Ad^k P C^T equals R_u = s^2 exp(-tau/T) and
    R_v = s^2 exp(-tau/T) (1 - tau/(2T)) (T = L_u/V, 2 L_v/V)."""
    sigma, length, v = 2.0, 30.0, 5.0
    for make, t, shape in (
            (dryden.first_order, length / v, lambda x: math.exp(-x)),
            (dryden.second_order, 2 * length / v, lambda x: math.exp(-x) * (1 - x / 2))):
        a, b, c = make(sigma, length, v)
        p = dryden.stationary_covariance(a, b)
        ad, qd = dryden.discretize(a, b, dt_s)
        np.testing.assert_allclose(ad @ p @ ad.T + qd, p, rtol=1e-9, atol=1e-12)  # stationary
        for k in (0, 1, 10, 500):
            cov = (c @ np.linalg.matrix_power(ad, k) @ p @ c.T).item()
            assert cov == pytest.approx(sigma**2 * shape(k * dt_s / t), rel=1e-7, abs=1e-9)


def test_turbulence_is_seeded_has_its_std_and_rotates_with_the_wind():
    def run(seed, mean=(5.0, 0.0, 0.0), n=20000):
        d = dryden.DrydenTurbulence("moderate", 10.0, 5.0, mean, 0.05, seed)
        return np.array([d.step() for _ in range(n)]), d
    a, d = run(3)
    b, _ = run(3)
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, run(4)[0])
    # 1000 s of a process whose slowest correlation time is ~13 s: std within ~15 %
    np.testing.assert_allclose(a.std(axis=0), d.sigmas_m_s, rtol=0.15)
    east, _ = run(3, mean=(0.0, 5.0, 0.0))
    np.testing.assert_allclose(east[:, 1], a[:, 0], atol=1e-12)     # u along the mean wind
    np.testing.assert_allclose(east[:, 0], -a[:, 1], atol=1e-12)    # v to its right


# ---------------------------------------------------------------- gust (CS-25.341)
def test_one_cosine_gust_shape():
    g = OneCosineGust((0.0, 4.0, 0.0), 10.0, 2.0)
    assert g.velocity_ned_m_s(9.99) == (0.0, 0.0, 0.0) == g.velocity_ned_m_s(12.01)
    assert g.velocity_ned_m_s(11.0) == pytest.approx((0.0, 4.0, 0.0))
    assert g.velocity_ned_m_s(10.5) == pytest.approx((0.0, 2.0, 0.0))   # (1 - cos(pi/2)) / 2


# ---------------------------------------------------------------- drag laws
def test_frame_drag_is_quadratic_per_body_axis_and_rotor_drag_linear_in_omega():
    aero = AeroModel(MODEL)
    a = VEHICLE.aero
    x = np.zeros(13)
    x[6] = 1.0
    for axis in range(3):
        wind = np.zeros(3)
        wind[axis] = -4.0                          # airspeed +4 m/s along the axis
        f, m = AeroModel(VehicleModel.from_description(
            replace(VEHICLE, aero=replace(a, rotor_drag_coeff_n_s_m_rad=0.0)))).wrench(
                x, np.zeros(8), wind)
        expected = np.zeros(3)
        expected[axis] = -0.5 * a.air_density_kg_m3 * a.frame_drag_area_m2[axis] * 16.0
        np.testing.assert_allclose(f, expected)
        np.testing.assert_array_equal(m, 0.0)
    omega = np.full(8, 300.0)
    f0, _ = aero.wrench(x, np.zeros(8), (0.0, -2.0, 0.0))
    f1, m1 = aero.wrench(x, omega, (0.0, -2.0, 0.0))
    assert f1[1] - f0[1] == pytest.approx(-a.rotor_drag_coeff_n_s_m_rad * 8 * 300.0 * 2.0)
    hubs = rotor_hub_positions(MODEL)
    fk = np.array([0.0, -a.rotor_drag_coeff_n_s_m_rad * 300.0 * 2.0, 0.0])
    np.testing.assert_allclose(m1, np.cross(hubs, fk).sum(axis=0))
    assert m1[0] < 0.0        # hubs above the CG: a force to the left on them rolls left


def test_the_default_side_drag_at_5_m_s_is_2_n_frame_plus_1_5_n_rotors():
    x = np.zeros(13)
    x[6] = 1.0
    f, _ = AeroModel(MODEL).wrench(x, np.full(8, 300.0), (0.0, 5.0, 0.0))
    assert f[1] == pytest.approx(0.5 * 1.225 * 0.13 * 25 + 8 * 1.25e-4 * 300 * 5)


# ---------------------------------------------------------------- plant
def hovering_plant(**air):
    plant = Plant(MODEL, PlantConfig(initial_position_ned_m=(0.0, 0.0, -5.0),
                                     air=AirConfig(**air)))
    plant.set_state(position_ned_m=(0.0, 0.0, -5.0))
    return plant


def test_aero_in_still_air_at_rest_changes_nothing():
    a, b = hovering_plant(), hovering_plant(aero_enabled=True)
    for _ in range(50):
        a.advance(HOVER)
        b.advance(HOVER)
    np.testing.assert_allclose(a.rigid_state, b.rigid_state, rtol=0, atol=1e-15)


def test_wind_pushes_the_vehicle_downwind_with_the_drag_force():
    plant = hovering_plant(wind_velocity_ned_m_s=(0.0, 5.0, 0.0))
    plant.advance(HOVER)
    f = plant.external_force_ned_n
    assert f[1] > 1.8 and abs(f[0]) < 1e-9
    assert plant.rigid_state[4] == pytest.approx(f[1] / MODEL.mass.mass_kg * 0.004, rel=0.02)


def test_the_plant_draws_the_same_wind_run_to_run():
    def run():
        plant = hovering_plant(wind_velocity_ned_m_s=(3.0, 0.0, 0.0), turbulence="severe")
        for _ in range(100):
            plant.advance(HOVER)
        return plant.rigid_state, plant.wind.velocity_ned_m_s
    (x1, w1), (x2, w2) = run(), run()
    np.testing.assert_array_equal(x1, x2)
    assert w1 == w2


def test_wind_sums_steady_turbulence_and_gust():
    cfg = AirConfig(wind_velocity_ned_m_s=(1.0, 0.0, 0.0), gust_amplitude_ned_m_s=(0, 0, -2.0),
                    gust_start_s=0.0, gust_duration_s=1.0)
    assert Wind(cfg, 0.004, 0).step(0.5) == pytest.approx((1.0, 0.0, -2.0))


# ---------------------------------------------------------------- truth vehicle, config
def test_truth_vehicle_applies_the_mismatch_and_nothing_else():
    air = AirConfig(payload_mass_scale=1.2, payload_cg_shift_m=(0.2, 0.0, 0.0),
                    motor_time_constant_s=0.02)
    t = truth_vehicle(VEHICLE, air)
    assert t.payload.mass_kg == pytest.approx(1.2) and t.payload.cg_offset_m == (0.2, 0.0, 0.0)
    assert t.quad.motor_time_constant_s == 0.02 and t.quad.mass_kg == VEHICLE.quad.mass_kg
    assert set(describe(VEHICLE, t)) == {"vehicle.payload.mass_kg",
                                         "vehicle.payload.cg_offset_m",
                                         "vehicle.quad.motor_time_constant_s"}
    assert truth_vehicle(VEHICLE, AirConfig()) is VEHICLE
    with pytest.raises(ValueError, match="^truth"):
        truth_vehicle(VEHICLE, AirConfig(payload_cg_shift_m=(1.0, 0.0, 0.0)))


@pytest.mark.parametrize("name, value", [
    ("wind.velocity_ned_m_s", [1.0, float("nan"), 0.0]), ("wind.turbulence", "strong"),
    ("wind.turbulence_altitude_m", 0.5), ("wind.gust_duration_s", 0.0),
    ("truth.quad_mass_scale", 0.0), ("aero.enabled", 1)])
def test_bad_air_parameters_are_refused_by_name(name, value):
    with pytest.raises(ValueError, match=f"^{name}"):
        configs_from_parameters({name: value})


def test_config_file_has_the_air_parameters_with_their_defaults():
    values = load_node_parameters(CONFIG, "sim")
    for p in AIR_PARAMETERS:
        assert values[p.name] == p.default, p.name
    assert air_config_from_parameters(values) == AirConfig()
    assert not AirConfig().active and not AirConfig().mismatch
