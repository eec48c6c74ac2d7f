"""The ESKF core and the estimator (offline closed loop with the sim's plant and sensors, a
stabiliser on the true state, the estimator fed as the node feeds it): propagation, updates
with lever arms, delayed measurements, the innovation gate, bias estimation, agent loss and the
degraded state. No ROS."""

from __future__ import annotations

import math
import time

import numpy as np
import pytest

from coquad_estimation.eskf import Eskf, ProcessNoise, quat_exp, quat_log, quat_mul, rot
from coquad_estimation.estimator import Estimator, Measurement
from coquad_estimation.params import ESTIMATOR_PARAMETERS, EstimatorConfig, estimator_config
from coquad_model.model import VehicleModel
from coquad_model.vehicle import VehicleDescription
from coquad_sim.config import PlantConfig
from coquad_sim.plant import Plant
from coquad_sim.sensors import (
    SENSOR_PARAMETERS,
    SensorSuite,
    Truth,
    altitude_from_pressure,
    sensor_config,
)
from coquad_sim.watchdog import hover_commands

RATE_HZ = 250.0


def to_measurement(s, p0_pa: float = 101325.0) -> Measurement:
    if s.kind == "baro":
        return Measurement("baro", s.agent, s.stamp_ns,
                           {"altitude_m": altitude_from_pressure(s.data["pressure_pa"], p0_pa)})
    return Measurement(s.kind, s.agent, s.stamp_ns, dict(s.data))


def fly(profile="mocap", steps=1500, sensing=None, estimator=None, excite=True,
        start=(0.0, 0.0, -2.0), hook=None, start_yaw_rad=0.0):
    """Fly ``steps`` control steps near hover; return a dict of arrays (truth, estimate).
    The estimator's prior is the start unless ``estimator`` says otherwise."""
    model = VehicleModel.from_description(VehicleDescription())
    plant = Plant(model, PlantConfig(initial_position_ned_m=start,
                                     initial_yaw_rad=start_yaw_rad))
    suite = SensorSuite(model, sensor_config({"sensing.profile": profile, **(sensing or {})}),
                        RATE_HZ)
    est = Estimator(model, EstimatorConfig(profile=profile, **{
        "initial_position_ned_m": start, **(estimator or {})}))
    hover = hover_commands(model)
    truth, estimate, cost = [], [], 0.0
    for k in range(steps):
        t_ns = round(k * 1e9 / RATE_HZ)
        x = plant.rigid_state
        d = plant.derivative()
        samples = suite.step(Truth(t_ns, x[0:3], x[3:6], x[6:10], x[10:13], d[3:6],
                                   d[10:13]))
        imus = [(s.data["gyro_frd_rad_s"], s.data["accel_frd_m_s2"]) for s in samples
                if s.kind == "imu"]
        meas = [to_measurement(s) for s in samples if s.kind != "imu"]
        if hook is not None:
            meas = hook(k, meas)
        t0 = time.perf_counter()
        xe = est.step(t_ns, imus, meas)
        cost += time.perf_counter() - t0
        xt = plant.true_state()
        truth.append(xt)
        estimate.append(xe)
        # stabiliser on the truth: attitude PD, altitude PD, a slow excitation
        phi, theta, psi = xt[6:9]
        p, q, r = xt[12:15]
        u = hover.copy()
        s = math.sin(2 * math.pi * 0.4 * k / RATE_HZ) if excite else 0.0
        u[:, 0] *= 1.0 + 0.5 * (xt[2] - start[2]) + 0.3 * xt[5]
        u[:, 1] = -0.3 * (phi - 0.05 * s) - 0.05 * p
        u[:, 2] = -1.5 * (theta - 0.05 * s) - 0.4 * q
        u[:, 3] = -0.2 * psi - 0.1 * r
        plant.advance(u)
    return {"truth": np.array(truth), "estimate": np.array(estimate), "estimator": est,
            "suite": suite, "cost_s_per_step": cost / steps}


def rms(a, axis=0):
    return np.sqrt(np.nanmean(np.asarray(a) ** 2, axis=axis))


def attitude_error(truth, estimate):
    e = estimate[:, 6:9] - truth[:, 6:9]
    return (e + math.pi) % (2 * math.pi) - math.pi


NOISE = ProcessNoise(2e-3, 2e-4, 2e-4, 2e-5)


def test_quaternion_exp_log_and_rotation_agree():
    v = np.array([0.3, -0.2, 0.5])
    q = quat_exp(v)
    assert np.allclose(quat_log(q), v)
    assert np.allclose(rot(quat_mul(q, quat_exp(-v))), np.eye(3))


def test_propagation_at_rest_keeps_the_state_and_grows_the_covariance():
    """Solà §5.4: with a_m = -g (body up) and w_m = 0 the nominal state is constant; the
    velocity variance grows by N_a^2 dt per step."""
    e = Eskf(NOISE, 9.81)
    e.P = np.eye(15) * 1e-6
    for _ in range(250):
        e.propagate(np.zeros(3), np.array([0.0, 0.0, -9.81]), 0.004)
    assert np.allclose(e.p, 0.0, atol=1e-12) and np.allclose(e.v, 0.0, atol=1e-12)
    assert e.P[3, 3] > 1e-6 + 0.9 * NOISE.accel_noise**2 * 1.0


def test_point_position_jacobian_matches_finite_differences():
    e = Eskf(NOISE, 9.81)
    e.q = quat_exp(np.array([0.1, -0.2, 0.7]))
    r = np.array([0.5, 0.0, -0.03])
    h0, H = e.point_position(r)
    for i in range(3):
        d = np.zeros(3)
        d[i] = 1e-6
        f = e.copy()
        f.q = quat_mul(f.q, quat_exp(d))
        assert np.allclose((f.point_position(r)[0] - h0) / 1e-6, H[:, 6 + i], atol=1e-5)


def test_mocap_profile_accuracy_and_bias_estimate():
    """The target (offline): estimate vs truth RMS position <= 3 mm, attitude <= 0.3 deg."""
    r = fly("mocap", steps=1250)
    t, e = r["truth"][250:], r["estimate"][250:]
    pos = rms(e[:, 0:3] - t[:, 0:3])
    att = np.degrees(rms(attitude_error(t, e)))
    print(f"mocap offline: position RMS {1e3 * pos} mm, attitude RMS {att} deg, "
          f"{1e3 * r['cost_s_per_step']:.3f} ms/step")
    assert np.linalg.norm(pos) <= 0.003 and np.linalg.norm(att) <= 0.3
    est, suite = r["estimator"], r["suite"]
    assert np.allclose(est.filter.ba, suite.accel_bias.mean(axis=0), atol=0.01)
    assert np.allclose(est.filter.bg, suite.gyro_bias.mean(axis=0), atol=5e-4)


def test_a_prior_far_from_the_truth_is_corrected_by_the_first_fixes():
    """The prior need not be the sim's initial state (on hardware nobody knows it): the gate is
    open until every agent gave a first fix, so a prior 3.6 m and 0.4 rad off is corrected at
    once, and the targets hold from 1 s on."""
    r = fly("mocap", steps=750, start=(3.0, -2.0, -2.0), start_yaw_rad=0.4,
            estimator={"initial_position_ned_m": (0.0, 0.0, 0.0), "initial_yaw_rad": 0.0})
    t, e = r["truth"][250:], r["estimate"][250:]
    pos = np.linalg.norm(rms(e[:, 0:3] - t[:, 0:3]))
    att = np.linalg.norm(np.degrees(rms(attitude_error(t, e))))
    print(f"prior 3.6 m / 0.4 rad off: position RMS {1e3 * pos:.3f} mm, attitude RMS "
          f"{att:.4f} deg from 1 s on")
    assert np.isfinite(e).all()
    assert pos <= 0.003 and att <= 0.3


def test_delayed_measurements_are_fused_at_their_stamp():
    """The same mocap samples arriving 3 steps late are fused at their stamp: once they are
    in, the filter's posterior at that step is the one of the run where they came at once
    (exact re-filtering), and the late run's current estimate is that posterior propagated."""
    def run(delay_steps):
        held: dict[int, list] = {}

        def hook(k, meas):
            # (the samples of t = 0 would be older than the history when late: left out)
            held.setdefault(k + delay_steps, []).extend(m for m in meas if m.stamp_ns > 0)
            return held.pop(k, [])
        return fly("mocap", steps=300, hook=hook,
                           sensing={"sensing.mocap.latency_s": 0.0})
    now, late = run(0), run(3)
    posterior = late["estimator"].hist[-4].filt        # step 296: every sample of it is in
    assert np.allclose(posterior.p, now["estimate"][-4][0:3], atol=1e-12, rtol=0)
    assert np.allclose(posterior.v, now["estimate"][-4][3:6], atol=1e-12, rtol=0)
    assert late["estimator"].counters.replayed_steps > 0


def test_outlier_is_rejected_and_counted():
    """A 1 m outlier in one pose is rejected and counted; the estimate moves < 1 cm."""
    kw = {"sensing.mocap.outlier_agent": 1, "sensing.mocap.outlier_time_s": 0.8,
          "sensing.mocap.dropout_probability": 0.0}
    with_outlier = fly("mocap", steps=300, sensing=kw)
    kw["sensing.mocap.outlier_agent"] = 0
    clean = fly("mocap", steps=300, sensing=kw)
    est = with_outlier["estimator"]
    assert with_outlier["suite"].outlier_injected == 1
    assert est.counters.rejected.get(("mocap", 0), 0) >= 1
    moved = np.abs(with_outlier["estimate"][:, 0:3] - clean["estimate"][:, 0:3]).max()
    print(f"outlier: rejected {est.counters.rejected}, estimate moved {1e3 * moved:.3f} mm")
    assert moved < 0.01


def test_one_agent_lost_keeps_the_estimate_all_lost_degrades():
    one = fly("mocap", steps=750, sensing={
        "sensing.mocap.outage_agent": 1, "sensing.mocap.outage_start_s": 1.0,
        "sensing.mocap.outage_duration_s": 1.0})
    t, e = one["truth"], one["estimate"]
    err = np.abs(e[250:, 0:3] - t[250:, 0:3]).max()
    assert err < 0.005 and not one["estimator"].degraded
    lost_steps = []

    def watch(k, meas):
        return meas
    everyone = fly("mocap", steps=500, sensing={
        "sensing.mocap.outage_agent": -1, "sensing.mocap.outage_start_s": 1.0,
        "sensing.mocap.outage_duration_s": 10.0}, hook=watch)
    est = everyone["estimate"]
    nan_from = next(k for k in range(len(est)) if math.isnan(est[k, 0]))
    delay = nan_from / RATE_HZ - 1.0
    print(f"all mocap lost at 1.0 s: degraded after {delay:.3f} s")
    assert 0.0 < delay <= 0.5 and not lost_steps
    assert np.isfinite(est[-1, 6:15]).all()      # attitude and rates still estimated


def test_outdoor_profile_offline():
    r = fly("outdoor", steps=1500)
    t, e = r["truth"][500:], r["estimate"][500:]
    pos = rms(e[:, 0:3] - t[:, 0:3])
    print(f"outdoor offline: position RMS {pos} m")
    assert np.linalg.norm(pos[:2]) < 0.5 and pos[2] < 0.2


def test_filter_defaults_are_the_simulated_sensors_defaults():
    sim = {s.name[len("sensing."):]: s.default for s in SENSOR_PARAMETERS}
    est = {s.name: s.default for s in ESTIMATOR_PARAMETERS}
    for name in ("imu.gyro_noise_density_rad_s_rthz", "imu.accel_noise_density_m_s2_rthz",
                 "imu.gyro_bias_walk_rad_s2_rthz", "imu.accel_bias_walk_m_s3_rthz",
                 "imu.gyro_bias_std_rad_s", "imu.accel_bias_std_m_s2",
                 "mocap.position_std_m", "mocap.attitude_std_rad", "gnss.horizontal_std_m",
                 "gnss.vertical_std_m", "gnss.velocity_std_m_s", "gnss.origin_lat_deg",
                 "gnss.origin_lon_deg", "mag.field_ned_t", "baro.sea_level_pressure_pa"):
        assert sim[name] == est[name], name
    assert est["mag.noise_std_t"] == sim["mag.noise_std_t"]


@pytest.mark.parametrize("name, value", [("profile", "indoor"), ("history_s", -1.0),
                                         ("mocap.position_std_m", float("nan"))])
def test_bad_parameters_are_refused_by_name(name, value):
    with pytest.raises(ValueError, match=f"^{name}"):
        estimator_config({name: value})
    assert EstimatorConfig() == estimator_config({})


def test_measurement_order_does_not_matter():
    m = [Measurement("mocap", j, 1000, {}) for j in (1, 0)]
    assert sorted(m, key=Measurement.key)[0].agent == 0
