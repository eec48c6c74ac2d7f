"""The sensors' view of the plant (coquad_sim.sensors): the truth on the ground and in flight,
the interpolation between two steps that a sample falls between, the autopilot odometry's
error. Pure."""

import math

import numpy as np
import pytest

from coquad_model.model import VehicleModel
from coquad_model.rotations import quat_from_euler
from coquad_model.vehicle import VehicleDescription
from coquad_sim.config import PlantConfig
from coquad_sim.plant import Plant
from coquad_sim.sensors import SensorSuite, Truth, interpolate, sensor_config, truth_of
from coquad_sim.watchdog import hover_commands

MODEL = VehicleModel.from_description(VehicleDescription())
RATE_HZ = 250.0


def test_a_sample_between_a_landed_and_an_airborne_step():
    """On the ground the accelerations are zero arrays, as in flight: a mocap sample between a
    landed step and the next (take-off, or a touchdown after a failsafe) interpolates."""
    plant = Plant(MODEL, PlantConfig())
    assert plant.landed
    a = truth_of(plant, 0)
    assert isinstance(a.accel_ned_m_s2, np.ndarray) and not a.accel_ned_m_s2.any()
    plant.advance(hover_commands(MODEL) * np.array([1.5, 1.0, 1.0, 1.0]))
    assert not plant.landed
    b = truth_of(plant, 4_000_000)
    mid = interpolate(a, b, 2_000_000)
    np.testing.assert_allclose(mid.accel_ned_m_s2, 0.5 * b.accel_ned_m_s2)
    assert np.isfinite(mid.position_ned_m).all()


def test_mocap_on_the_ground_for_many_steps():
    """A vehicle sitting on the ground (before take-off, after a landing) is measured at the
    mocap's rate like one in flight."""
    plant = Plant(MODEL, PlantConfig())
    suite = SensorSuite(MODEL, sensor_config({"sensing.profile": "mocap",
                                              "sensing.mocap.dropout_probability": 0.0}),
                        RATE_HZ)
    samples = []
    for k in range(250):
        samples += suite.step(truth_of(plant, round(k * 1e9 / RATE_HZ)))
    mocap = [s for s in samples if s.kind == "mocap"]
    assert plant.landed and len(mocap) >= 2 * 118       # 120 Hz, 2 agents, minus the latency


def test_the_simulated_autopilot_error_is_gauss_markov():
    """Gelb 1974, Table 3.4-1: stationary std sigma, autocorrelation exp(-lag / tau)."""
    suite = SensorSuite(MODEL, sensor_config({"sensing.profile": "odometry",
                                              "sensing.odometry.latency_s": 0.0}), 100.0)
    errs = []
    for k in range(20000):
        x = Truth(k * 10_000_000, np.array([0.0, 0.0, -3.0]), np.zeros(3),
                  quat_from_euler(np.zeros(3)), np.zeros(3), np.zeros(3), np.zeros(3))
        s = [s for s in suite.step(x) if s.agent == 0][0]
        errs.append(s.data["position_ned_m"][0] - suite.agent_pose(x, 0)[0][0])
    e = np.array(errs)
    lag = 50                                          # 0.5 s = tau
    rho = float(np.corrcoef(e[:-lag], e[lag:])[0, 1])
    print(f"odometry error: std {e.std():.4f} m, autocorrelation at tau {rho:.3f}")
    assert e.std() == pytest.approx(0.02, rel=0.15)
    assert rho == pytest.approx(math.exp(-1.0), abs=0.08)
