"""TLQR design: eq. 27, 30-31, 33, 35-38 and the sampled-loop stability of errata 17."""

from pathlib import Path

import control
import numpy as np
import pytest
import scipy.linalg

from coquad_control import lqr_design as ld
from coquad_model.model import VehicleModel
from coquad_model.params import load_node_parameters, vehicle_from_parameters
from coquad_model.vehicle import VehicleDescription

CONFIG = Path(__file__).resolve().parents[3] / "src" / "coquad_bringup" / "config" / "coquad.yaml"
MODEL = VehicleModel.from_description(VehicleDescription())


def configured():
    values = load_node_parameters(CONFIG, "controller")
    model = VehicleModel.from_description(vehicle_from_parameters(values))
    return model, float(values["control_rate_hz"])


def test_eq27_eq33_models_use_the_vehicle_mass_properties():
    a, b = ld.attitude_model(MODEL.principal_inertia_kg_m2)
    np.testing.assert_allclose(np.diag(b[[1, 3, 5]]), 1.0 / MODEL.principal_inertia_kg_m2)
    assert a[0, 1] == a[2, 3] == a[4, 5] == 1.0 and np.count_nonzero(a) == 3
    a, b = ld.altitude_model(MODEL.mass.mass_kg)
    np.testing.assert_allclose(b, [[0.0], [-1.0 / 2.3]])        # eq. 33: B = (0, -1/M)


def test_eq30_31_continuous_gain_solves_the_riccati_equation():
    a, b = ld.attitude_model(MODEL.principal_inertia_kg_m2)
    q, r = np.diag(ld.ATTITUDE_Q_DIAG), np.diag(ld.ATTITUDE_R_DIAG)
    g = ld.design(a, b, q, r, discrete=False, dt_s=0.004)
    p = scipy.linalg.solve_continuous_are(a, b, q, r)
    residual = a.T @ g.p + g.p @ a - g.p @ b @ np.linalg.solve(r, b.T) @ g.p + q   # eq. 31
    assert np.abs(residual).max() < 1e-6 * np.abs(g.p).max()
    np.testing.assert_allclose(g.p, p, rtol=1e-8, atol=1e-10)
    np.testing.assert_allclose(g.k, np.linalg.solve(r, b.T @ p), rtol=1e-8, atol=1e-9)  # eq. 30
    assert np.all(np.linalg.eigvals(a - b @ g.k).real < 0)


def test_discrete_gain_solves_the_discrete_riccati_equation_with_q_dt_r_dt():
    dt = 0.004
    a, b = ld.altitude_model(MODEL.mass.mass_kg)
    q, r = np.diag(ld.ALTITUDE_Q_DIAG), np.array([[ld.ALTITUDE_R]])
    g = ld.design(a, b, q, r, discrete=True, dt_s=dt)
    ad, bd = ld.zoh(a, b, dt)
    p = scipy.linalg.solve_discrete_are(ad, bd, q * dt, r * dt)
    np.testing.assert_allclose(g.p, p, rtol=1e-8)
    k = np.linalg.solve(r * dt + bd.T @ p @ bd, bd.T @ p @ ad)
    np.testing.assert_allclose(g.k, k, rtol=1e-8)
    ref = control.c2d(control.ss(a, b, np.eye(2), 0), dt, "zoh")
    np.testing.assert_allclose(ad, ref.A, atol=1e-14)
    np.testing.assert_allclose(bd, ref.B, atol=1e-14)


def test_lqr_and_dlqr_are_python_controls():
    """The designs against an independent implementation: python-control's lqr / dlqr."""
    dt = 0.004
    for a, b, q, r in ((*ld.attitude_model(MODEL.principal_inertia_kg_m2),
                        np.diag(ld.ATTITUDE_Q_DIAG), np.diag(ld.ATTITUDE_R_DIAG)),
                       (*ld.altitude_model(MODEL.mass.mass_kg), np.diag(ld.ALTITUDE_Q_DIAG),
                        np.array([[ld.ALTITUDE_R]]))):
        k, p, e = control.lqr(a, b, q, r)
        g = ld.design(a, b, q, r, discrete=False, dt_s=dt)
        np.testing.assert_allclose(g.k, k, rtol=1e-10, atol=1e-12)
        np.testing.assert_allclose(g.p, p, rtol=1e-10, atol=1e-12)
        np.testing.assert_allclose(np.sort_complex(g.closed_loop_eigs), np.sort_complex(e),
                                   rtol=1e-10)
        ad, bd = ld.zoh(a, b, dt)
        k, p, e = control.dlqr(ad, bd, q * dt, r * dt)
        g = ld.design(a, b, q, r, discrete=True, dt_s=dt)
        np.testing.assert_allclose(g.k, k, rtol=1e-10, atol=1e-12)
        np.testing.assert_allclose(g.p, p, rtol=1e-10, atol=1e-12)
        np.testing.assert_allclose(np.sort_complex(g.closed_loop_eigs), np.sort_complex(e),
                                   rtol=1e-10)


def test_errata17_continuous_gain_sampled_at_500hz_is_unstable():
    """The paper's gains through a ZOH: |eig| ~2.6 (default inertia), ~3.1 at I_X = 0.015."""
    inertia = MODEL.principal_inertia_kg_m2
    a, b = ld.attitude_model(inertia)
    k = ld.design_tlqr(inertia, MODEL.mass.mass_kg, 0.002,
                       ld.TlqrWeights(design="continuous")).attitude.k
    rho = ld.sampled_closed_loop_radius(a, b, k, 1.0 / 500.0)
    assert 2.4 < rho < 2.9
    i015 = np.array([0.015, inertia[1], inertia[2]])
    a, b = ld.attitude_model(i015)
    k = ld.design_tlqr(i015, 2.3, 0.002, ld.TlqrWeights(design="continuous")).attitude.k
    assert ld.sampled_closed_loop_radius(a, b, k, 1 / 500) == pytest.approx(3.1, abs=0.2)
    assert ld.sampled_closed_loop_radius(a, b, k, 1 / 1000) == pytest.approx(1.06, abs=0.05)
    assert ld.sampled_closed_loop_radius(a, b, k, 1 / 2500) < 1.0


@pytest.mark.parametrize("rate_hz", [250.0, 500.0])
def test_discrete_design_is_stable_when_sampled(rate_hz):
    inertia, mass = MODEL.principal_inertia_kg_m2, MODEL.mass.mass_kg
    g = ld.design_tlqr(inertia, mass, 1.0 / rate_hz)
    assert ld.sampled_closed_loop_radius(*ld.attitude_model(inertia), g.attitude.k,
                                         1 / rate_hz) < 1.0
    assert ld.sampled_closed_loop_radius(*ld.altitude_model(mass), g.altitude.k,
                                         1 / rate_hz) < 1.0


def test_gain_actually_used_is_stable_at_the_configured_rate_and_inertia():
    from coquad_control.controller_core import ControllerConfig, ControllerCore
    model, rate = configured()
    core = ControllerCore(model, ControllerConfig(rate_hz=rate))
    for cfg in (ControllerConfig(rate_hz=rate), ControllerConfig(rate_hz=rate, controller="pd")):
        core.reconfigure(cfg)
        law = core.law
        att = ld.sampled_closed_loop_radius(*ld.attitude_model(model.principal_inertia_kg_m2),
                                            law.k_att, 1 / rate)
        alt = ld.sampled_closed_loop_radius(*ld.altitude_model(model.mass.mass_kg),
                                            law.k_alt, 1 / rate)
        assert att < 1.0 and alt < 1.0


@pytest.mark.parametrize("weights, needle", [
    (dict(attitude_r_diag=(1e-3, 0.0, 1e-3)), "positive definite"),
    (dict(attitude_q_diag=(1, 1, -1, 1, 1, 1)), "semi-definite"),
    (dict(altitude_r=float("nan")), "finite"),
    (dict(attitude_q_diag=(0, 1, 1, 1, 1, 1)), "detectable"),
])
def test_invalid_weights_are_refused_with_a_reason(weights, needle):
    with pytest.raises(ld.DesignError, match=needle):
        ld.design_tlqr(MODEL.principal_inertia_kg_m2, 2.3, 0.004, ld.TlqrWeights(**weights))


def test_unstabilisable_pair_is_detected():
    a = np.array([[1.0, 0.0], [0.0, 0.0]])
    assert not ld.is_stabilizable(a, np.array([[0.0], [1.0]]), discrete=False)
    assert ld.is_stabilizable(*ld.altitude_model(2.3), discrete=False)
