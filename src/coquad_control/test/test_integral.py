"""LQI form of the TLQR and PID integral terms (integral.py, laws.py)."""

import numpy as np
import pytest

from coquad_control.allocator import Allocator
from coquad_control.controller_core import ControllerConfig, ControllerCore
from coquad_control.integral import angle_selector, design_tlqr_integral, sampled_radius
from coquad_control.laws import PdGains
from coquad_control.lqr_design import TlqrWeights, attitude_model
from coquad_model import layout as ly
from coquad_model.model import VehicleModel
from coquad_model.vehicle import VehicleDescription

MODEL = VehicleModel.from_description(VehicleDescription())
plant_mod = pytest.importorskip("coquad_sim.plant")
from coquad_sim.config import PlantConfig  # noqa: E402


@pytest.mark.parametrize("rate_hz", [250.0, 500.0])
def test_lqi_augmented_sampled_loop_is_stable_at_the_rate(rate_hz):
    g = design_tlqr_integral(MODEL.principal_inertia_kg_m2, MODEL.mass.mass_kg, 1 / rate_hz,
                             TlqrWeights(integral=True))
    assert g.attitude.k.shape == (3, 9) and g.altitude.k.shape == (1, 3)
    rho = sampled_radius(*attitude_model(MODEL.principal_inertia_kg_m2), angle_selector(),
                         g.attitude.k, 1 / rate_hz)
    assert rho < 1.0 and np.allclose(rho, np.abs(g.attitude.closed_loop_eigs).max())


@pytest.mark.parametrize("config", [
    ControllerConfig(tlqr=TlqrWeights(integral=True)),
    ControllerConfig(controller="pd", pd=PdGains((6.49, 21.4, 1.35, 11.3),
                                                 (0.673, 6.73, 1.71, 10.2),
                                                 (3.0, 10.0, 0.7, 5.0)))])
def test_integral_removes_the_error_of_a_constant_disturbance(config):
    """A constant pitch moment (CG off by 5 cm) and a 2 N downward force: the integral forms
    end on the reference; the paper's forms keep an offset."""
    def fly(cfg):
        plant = plant_mod.Plant(MODEL, PlantConfig(initial_position_ned_m=(0.0, 0.0, -2.0),
                                                   force_ned_n=(0.0, 0.0, 2.0)))
        core, alloc = ControllerCore(MODEL, cfg), Allocator(MODEL)
        ref = ly.make_reference(z_ned_m=-2.0)
        for k in range(int(20 * 250)):
            core.update(k / 250, plant.true_state(), ref)
            u = alloc.allocate(np.array(core.command)).u.copy()
            u[0, 0] += 0.3          # agent 1 pushes 0.3 N more than asked: a pitch moment
            plant.advance(u)
        x = plant.true_state()
        return abs(x[2] + 2.0), abs(x[7]), core
    z_err, theta_err, core = fly(config)
    assert z_err < 1e-3 and theta_err < 1e-3 and core.law.has_integral
    paper = ControllerConfig(controller=config.controller)
    z0, t0, _ = fly(paper)
    assert z0 > 10 * z_err and t0 > 10 * theta_err


def test_integrators_are_reset_on_the_ground_and_clamped():
    core = ControllerCore(MODEL, ControllerConfig(tlqr=TlqrWeights(integral=True),
                                                  integral_limits=(1.0, 0.1, 0.1, 0.1)))
    x = np.zeros(ly.STATE_SIZE)
    x[2] = -2.0
    ref = ly.make_reference(z_ned_m=-1.0)          # 1 m error, held for 20 s
    for k in range(5000):
        core.update(k / 250, x, ref)
    assert abs(core.law.k_int[3] * core.law.xi[3]) <= 1.0 + 1e-9
    x[2] = 0.0                                     # on the ground
    core.update(20.0, x, ref)
    assert core.law.xi == [0.0, 0.0, 0.0, 0.0]
