"""The odometry profile: every agent's own estimate carried to the CG and fused (offline closed
loop with the sim's plant and its simulated autopilot odometry; the message conversion the
node does, both ways). No ROS graph."""

from __future__ import annotations

from dataclasses import replace
import math

from nav_msgs.msg import Odometry
import numpy as np
import pytest

from coquad_estimation.estimator import Measurement
from coquad_estimation.odometry_fusion import OdometryFusion
from coquad_estimation.params import ESTIMATOR_PARAMETERS, EstimatorConfig, estimator_config
from coquad_model.model import VehicleModel
from coquad_model.rotations import quat_from_euler, rotation_from_quat
from coquad_model.vehicle import VehicleDescription
from coquad_ros.sensor_messages import SensorMessageConfig, fill_agent_odometry, odometry_data
from coquad_sim.config import PlantConfig
from coquad_sim.plant import Plant
from coquad_sim.sensors import SENSOR_PARAMETERS, SensorSuite, Truth, sensor_config
from coquad_sim.watchdog import hover_commands

RATE_HZ = 250.0
CONFIG = EstimatorConfig(profile="odometry", step_source="odometry")


def attitude_angle(r_a: np.ndarray, r_b: np.ndarray) -> float:
    """[rad] the angle of the rotation between two attitudes."""
    return math.acos(max(-1.0, min(1.0, 0.5 * (float(np.trace(r_a.T @ r_b)) - 1.0))))


def measurement(s, config=CONFIG) -> Measurement:
    """A simulated sample as the node hands it over (the filter's model variances)."""
    c = config
    return Measurement("odometry", s.agent, s.stamp_ns, {
        **s.data, "var_position": np.full(3, c.odometry_position_std_m ** 2),
        "var_attitude": c.odometry_attitude_std_rad ** 2,
        "var_velocity": np.full(3, c.odometry_velocity_std_m_s ** 2),
        "var_rate": c.odometry_rate_std_rad_s ** 2})


def truth(t_ns, p, v, euler, w, acc=(0.0, 0.0, 0.0)) -> Truth:
    return Truth(t_ns, np.array(p, float), np.array(v, float),
                 quat_from_euler(np.array(euler, float)), np.array(w, float), np.array(acc),
                 np.zeros(3))


def noiseless_suite(model, **extra) -> SensorSuite:
    zero = {f"sensing.odometry.{k}": 0.0 for k in
            ("position_std_m", "attitude_std_rad", "velocity_std_m_s", "rate_std_rad_s",
             "latency_s")}
    return SensorSuite(model, sensor_config({"sensing.profile": "odometry", **zero, **extra}),
                       RATE_HZ)


def test_each_agent_carried_to_the_cg_is_the_rigid_state():
    """Lever arms and relative yaws undone exactly: ``R_wb = R_wa Rz(psi_j)^T``, ``p = p_j -
    R_wb r_j``, ``v = v_j - R_wb (w x r_j)`` (odometry_fusion), on a vehicle whose agents
    are yawed and not on the CG's plane, at a tilted, turning state."""
    desc = VehicleDescription()
    desc = replace(desc, agents=tuple(replace(a, yaw_rad=y)
                                      for a, y in zip(desc.agents, (0.3, -1.2))))
    model = VehicleModel.from_description(desc)
    suite = noiseless_suite(model)
    x = truth(0, (1.0, -2.0, -3.0), (0.5, 0.2, -0.1), (0.2, -0.1, 0.7), (0.3, -0.4, 0.5))
    fusion = OdometryFusion(model, CONFIG)
    samples = suite.step(x)
    assert len(samples) == 2
    for s in samples:
        cg = fusion.to_cg(measurement(s))
        assert np.allclose(cg.position_ned_m, x.position_ned_m, atol=1e-12)
        assert np.allclose(cg.velocity_ned_m_s, x.velocity_ned_m_s, atol=1e-12)
        assert np.allclose(cg.r_wb, rotation_from_quat(x.quaternion), atol=1e-12)
        assert np.allclose(cg.rate_frd_rad_s, x.body_rate_frd_rad_s, atol=1e-12)
    state = fusion.step(0, [measurement(s) for s in samples])
    assert np.allclose(state[0:3], x.position_ned_m, atol=1e-12)
    assert np.allclose(state[6:9], (0.2, -0.1, 0.7), atol=1e-12)


def test_a_late_sample_is_carried_to_the_step_time():
    """A sample stamped 20 ms before the step is carried at constant velocity and body
    rate: exact for that motion."""
    model = VehicleModel.from_description(VehicleDescription())
    fusion = OdometryFusion(model, CONFIG)
    w = np.array([0.0, 0.0, 0.5])
    x0 = truth(0, (0.0, 0.0, -3.0), (1.0, 0.5, 0.0), (0.0, 0.0, 0.1), w)
    state = fusion.step(20_000_000, [measurement(s) for s in noiseless_suite(model).step(x0)])
    assert np.allclose(state[0:3], (0.02, 0.01, -3.0), atol=1e-12)
    assert state[8] == pytest.approx(0.1 + 0.5 * 0.02, abs=1e-12)


def test_the_message_round_trip_is_the_sample():
    """The sim's nav_msgs/Odometry (REP-103: ENU pose, FLU twist in the child frame) read
    back by the node's conversion gives the sample, and the message's variances."""
    model = VehicleModel.from_description(VehicleDescription())
    c = sensor_config({"sensing.profile": "odometry"})
    x = truth(0, (1.0, -2.0, -3.0), (0.5, 0.2, -0.1), (0.2, -0.1, 0.7), (0.3, -0.4, 0.5))
    for s in SensorSuite(model, c, RATE_HZ).step(x):
        msg = Odometry()
        fill_agent_odometry(msg, s.data, SensorMessageConfig.from_sensing(c))
        d = odometry_data(msg, CONFIG)
        for key in ("position_ned_m", "velocity_ned_m_s", "rate_frd_rad_s"):
            assert np.allclose(d[key], s.data[key], atol=1e-12), key
        assert attitude_angle(rotation_from_quat(d["quaternion"]),
                              rotation_from_quat(s.data["quaternion"])) < 1e-7
        assert np.allclose(d["var_position"], c["odometry.position_std_m"] ** 2)
        assert d["var_rate"] == pytest.approx(c["odometry.rate_std_rad_s"] ** 2)
    msg = Odometry()
    msg.pose.pose.orientation.w = 1.0
    pc, tc = msg.pose.covariance, msg.twist.covariance
    pc[0], pc[7], pc[14] = 0.01, 0.04, 0.09        # x east, y north, z up
    pc[21], pc[28], pc[35] = 1e-4, 4e-4, 9e-4
    tc[0], tc[7], tc[14] = 0.25, 0.36, 0.49
    tc[21], tc[28], tc[35] = 1e-6, 4e-6, 9e-6
    d = odometry_data(msg, CONFIG)
    assert np.allclose(d["var_position"], (0.04, 0.01, 0.09))          # north, east, down
    assert d["var_attitude"] == 9e-4 and d["var_rate"] == 9e-6         # the largest axis
    assert np.allclose(d["var_velocity"], 0.49)
    pc[7] = -1.0                                    # unknown: the filter's model instead
    assert np.allclose(odometry_data(msg, CONFIG)["var_position"],
                       (CONFIG.odometry_position_std_m ** 2, 0.01, 0.09))
    # ENU/FLU identity = NED/FRD yawed +90 deg (x east); a scaled quaternion is normalised
    level_east = (math.cos(math.pi / 4), 0.0, 0.0, math.sin(math.pi / 4))
    assert np.allclose(odometry_data(msg, CONFIG)["quaternion"], level_east, atol=1e-12)
    msg.pose.pose.orientation.w = 1.3
    assert np.allclose(odometry_data(msg, CONFIG)["quaternion"], level_east, atol=1e-12)
    msg.pose.pose.orientation.w = 0.0              # no rotation, then a NaN: not samples
    assert odometry_data(msg, CONFIG) is None
    msg.pose.pose.orientation.w = 1.0
    msg.twist.twist.linear.x = float("nan")
    assert odometry_data(msg, CONFIG) is None


def fly(steps=1500, sensing=None, config=None, hook=None, commands=True, excite=0.05,
        vehicle=None, believed=None):
    """Near hover with a slow excitation, on the truth; the fusion fed each step's samples
    and (``commands``) the commands applied from each step on, as the node feeds them.
    ``vehicle``: the plant's (default vehicle); ``believed``: the fusion's (the plant's)."""
    model = VehicleModel.from_description(vehicle or VehicleDescription())
    plant = Plant(model, PlantConfig(initial_position_ned_m=(0.0, 0.0, -2.0)))
    suite = SensorSuite(model, sensor_config({"sensing.profile": "odometry",
                                              **(sensing or {})}), RATE_HZ)
    cfg = config or EstimatorConfig(profile="odometry", initial_position_ned_m=(0, 0, -2))
    fusion = OdometryFusion(VehicleModel.from_description(believed) if believed else model, cfg)
    hover = hover_commands(model)
    out_t, out_e = [], []
    for k in range(steps):
        t_ns = round(k * 1e9 / RATE_HZ)
        x, d = plant.rigid_state, plant.derivative()
        samples = suite.step(Truth(t_ns, x[0:3], x[3:6], x[6:10], x[10:13], d[3:6], d[10:13]))
        meas = [measurement(s, cfg) for s in samples]
        if hook is not None:
            meas = hook(k, meas)
        out_e.append(fusion.step(t_ns, meas))
        xt = plant.true_state()
        out_t.append(xt)
        s = math.sin(2 * math.pi * 0.4 * k / RATE_HZ)
        u = hover.copy()
        u[:, 0] *= 1.0 + 0.5 * (xt[2] + 2.0) + 0.3 * xt[5]
        u[:, 1] = -0.3 * (xt[6] - excite * s) - 0.05 * xt[12]
        u[:, 2] = -1.5 * (xt[7] - excite * s) - 0.4 * xt[13]
        u[:, 3] = -0.2 * xt[8] - 0.1 * xt[14]
        if commands:
            fusion.add_commands(t_ns, u)
        plant.advance(u)
    return np.array(out_t), np.array(out_e), fusion


def test_late_samples_are_carried_through_the_dynamics_under_the_commands():
    """Exact odometry 8 ms late (100 Hz): carried under the commands applied since (the
    plant's own kernel, coquad_model.dynamics: a Smith predictor, O. J. M. Smith, "Closer
    control of loops with dead time", Chem. Eng. Prog. 53(5), 1957) the attitude, rates,
    position and velocity are the truth's; at constant rate and velocity (no commands) they
    lag the fast roll motion."""
    exact = {f"sensing.odometry.{k}": 0.0 for k in
             ("position_std_m", "attitude_std_rad", "velocity_std_m_s", "rate_std_rad_s")}
    exact["sensing.odometry.latency_s"] = 0.008
    errors = {}
    for commands in (True, False):
        t, e, _ = fly(steps=500, sensing=exact, commands=commands, excite=0.3)
        errors[commands] = [np.abs(e[250:, i] - t[250:, i]).max()
                            for i in (slice(6, 9), slice(12, 15), slice(0, 3), slice(3, 6))]
    print("8 ms late, max attitude / rate / position / velocity error: with the commands "
          f"{errors[True]}, at constant rate and velocity {errors[False]}")
    # what remains is the sim's interpolation of the truth between two steps (slerp)
    assert errors[True][0] < 2e-5 and errors[True][1] < 1e-4
    assert errors[False][0] > 20 * errors[True][0] and errors[False][1] > 100 * errors[True][1]
    # the translation through the same integration: thrust along the attitude, gravity
    assert errors[True][2] < 1e-5 and errors[True][3] < 1e-4
    assert errors[False][2] > 100 * errors[True][2] and errors[False][3] > 100 * errors[True][3]


def test_the_carry_follows_the_rotors_lag():
    """Motors with a 30 ms lag (``vehicle.quad.motor_time_constant_s``): the carry follows the
    rotors' transient (``coquad_model.rotors.RotorTransient``, the plant's own) and stays at
    the truth's; a fusion that believes the rotors follow at once is far off in rate."""
    exact = {f"sensing.odometry.{k}": 0.0 for k in
             ("position_std_m", "attitude_std_rad", "velocity_std_m_s", "rate_std_rad_s")}
    exact["sensing.odometry.latency_s"] = 0.008
    plain = VehicleDescription()
    lagging = replace(plain, quad=replace(plain.quad, motor_time_constant_s=0.03))
    errors = {}
    for name, believed in (("lag", lagging), ("no lag", plain)):
        t, e, _ = fly(steps=500, sensing=exact, excite=0.3, vehicle=lagging, believed=believed)
        errors[name] = np.abs(e[250:, 12:15] - t[250:, 12:15]).max()
    print(f"30 ms motor lag, max rate error: modelled {errors['lag']:.2e} rad/s, ignored "
          f"{errors['no lag']:.2e} rad/s")
    assert errors["lag"] < 1e-4 and errors["no lag"] > 20 * errors["lag"]


def test_two_agents_fused_beat_one_and_track_the_truth():
    """Default autopilot errors (2 cm, 0.29 deg, Gauss-Markov 0.5 s): the fused CG position
    error is the agents' averaged (about 2 cm / sqrt 2), attitude well under a degree."""
    t, e, fusion = fly()
    pos = np.sqrt(np.mean((e[250:, 0:3] - t[250:, 0:3]) ** 2, axis=0))
    att = np.degrees(np.sqrt(np.mean((e[250:, 6:9] - t[250:, 6:9]) ** 2, axis=0)))
    print(f"odometry offline: position RMS {1e3 * pos} mm, attitude RMS {att} deg, "
          f"accepted {fusion.counters.accepted}, rejected {fusion.counters.rejected}")
    assert np.linalg.norm(pos) < 0.035 and np.linalg.norm(att) < 0.5
    assert not fusion.counters.rejected and fusion.counters.too_old == 0


def test_one_agent_lost_is_reported_and_the_other_carries_the_estimate():
    sensing = {"sensing.odometry.outage_agent": 2, "sensing.odometry.outage_start_s": 2.0,
               "sensing.odometry.outage_duration_s": 1.0}
    t, e, fusion = fly(steps=1000, sensing=sensing)
    err = np.abs(e[250:, 0:3] - t[250:, 0:3]).max()
    assert err < 0.1 and np.isfinite(e).all() and not fusion.degraded
    # the same flight stopped inside the outage: agent 2 is reported lost
    _, e2, during = fly(steps=650, sensing=sensing)
    assert during.lost_agents() == [1] and not during.degraded
    assert np.isfinite(e2[-1]).all()


def test_every_agent_lost_degrades_within_the_position_timeout():
    t, e, fusion = fly(steps=600, sensing={
        "sensing.odometry.outage_agent": -1, "sensing.odometry.outage_start_s": 1.0,
        "sensing.odometry.outage_duration_s": 10.0})
    nan_from = next(k for k in range(len(e)) if math.isnan(e[k, 0]))
    delay = nan_from / RATE_HZ - 1.0
    print(f"every agent's odometry lost at 1.0 s: degraded after {delay:.3f} s")
    assert 0.0 < delay <= CONFIG.position_timeout_s + 0.02
    assert fusion.degraded and np.isfinite(e[-1, 6:15]).all()


def test_an_outlier_is_rejected_a_persistent_jump_is_reacquired():
    """One sample of agent 1 1 m off: rejected, counted, the estimate unmoved. Every agent
    1 m off from 2 s on (a re-origin of both autopilots): rejected for ``agent_timeout_s``,
    then both accepted at the same step (counted) and followed, the state never degraded."""
    done = []

    def outlier(k, meas):
        for m in meas:
            if k >= 500 and m.agent == 0 and not done:
                m.data["position_ned_m"] = m.data["position_ned_m"] + [1.0, 0.0, 0.0]
                done.append(k)
        return meas
    t, e, fusion = fly(steps=600, hook=outlier)
    _, clean, _ = fly(steps=600)
    assert fusion.counters.rejected == {("odometry", 0): 1}
    assert np.abs(e[:, 0:3] - clean[:, 0:3]).max() < 0.01

    def jump(k, meas):
        for m in meas:
            if k >= 500:
                m.data["position_ned_m"] = m.data["position_ned_m"] + [1.0, 0.0, 0.0]
        return meas
    t, e, fusion = fly(steps=900, hook=jump)
    assert fusion.counters.gate_resets == 1
    # both re-acquired at the same step: neither rejected once more than the other
    assert fusion.counters.rejected[("odometry", 0)] == fusion.counters.rejected[("odometry", 1)]
    assert abs(e[-1, 0] - t[-1, 0] - 1.0) < 0.1           # follows the agents' new origin
    assert np.isfinite(e).all()


def test_the_step_source_must_step_the_profile():
    for profile, source in (("odometry", "imu"), ("mocap", "timer"), ("outdoor", "odometry")):
        with pytest.raises(ValueError, match="^step_source"):
            estimator_config({"profile": profile, "step_source": source})
    estimator_config({"profile": "odometry", "step_source": "timer"})


def test_the_filter_model_defaults_are_the_simulated_odometry():
    sim = {s.name[len("sensing."):]: s.default for s in SENSOR_PARAMETERS}
    est = {s.name: s.default for s in ESTIMATOR_PARAMETERS}
    for name in ("position_std_m", "attitude_std_rad", "velocity_std_m_s", "rate_std_rad_s"):
        assert sim[f"odometry.{name}"] == est[f"odometry.{name}"], name


def test_continuing_each_carry_is_carrying_from_the_stamp(monkeypatch):
    """The carry continued from the last step is the same RK4 steps as from the sample's
    stamp: the same estimates, bit for bit."""
    _, continued, _ = fly(steps=400, excite=0.3)
    carry = OdometryFusion.carry
    monkeypatch.setattr(OdometryFusion, "carry", lambda self, e, t, j=None: carry(self, e, t))
    _, afresh, _ = fly(steps=400, excite=0.3)
    assert np.array_equal(continued, afresh)


def test_the_gate_weighs_the_disagreement_by_the_covariances():
    """GNSS-grade autopilots (1 m, Gauss-Markov): they disagree by metres and are fused, not
    rejected (a metric gate of decimetres would keep only one of them); mocap-grade ones
    reject a 1 m outlier (test above)."""
    sensing = {"sensing.odometry.position_std_m": 1.0}
    config = EstimatorConfig(profile="odometry", initial_position_ned_m=(0, 0, -2),
                             odometry_position_std_m=1.0)
    spread = []

    def watch(k, meas):
        if len(meas) == 2:
            spread.append(float(np.linalg.norm(meas[0].data["position_ned_m"]
                                               - meas[1].data["position_ned_m"])))
        return meas
    t, e, fusion = fly(steps=1500, sensing=sensing, config=config, hook=watch)
    accepted = sum(fusion.counters.accepted.values())
    rejected = sum(fusion.counters.rejected.values())
    print(f"GNSS-grade odometry: the agents' positions up to {max(spread):.2f} m apart (1.0 m "
          f"on the beam), {rejected} of {accepted + rejected} samples rejected")
    assert max(spread) > 2.0                       # 1 m apart on the beam, errors of ~1 m
    assert rejected <= 0.01 * (accepted + rejected)
    assert np.isfinite(e).all()


@pytest.mark.parametrize("stamp_ns, offset_s", [(2_000_000_000, 1.0), (500_000_000, -0.5)])
def test_a_sample_from_a_clock_ahead_or_behind_is_left_out_and_counted(stamp_ns, offset_s):
    """1 s ahead (over agent_timeout_s) or 0.5 s behind (over position_timeout_s, e.g. PX4's
    time since boot): left out, counted; 1 ms behind: fused."""
    model = VehicleModel.from_description(VehicleDescription())
    x = truth(0, (0.0, 0.0, -3.0), (0, 0, 0), (0, 0, 0), (0, 0, 0))
    samples = noiseless_suite(model).step(x)
    fusion = OdometryFusion(model, CONFIG)
    off_clock = [replace(measurement(s), stamp_ns=stamp_ns) for s in samples]
    state = fusion.step(1_000_000_000, off_clock)
    assert fusion.counters.invalid == 2 and fusion.clock_offset_s == pytest.approx(offset_s)
    assert all(e is None for e in fusion.latest) and np.isnan(state[0])
    fusion.step(1_000_000_000, [replace(measurement(s), stamp_ns=999_000_000) for s in samples])
    assert fusion.counters.invalid == 2 and all(e is not None for e in fusion.latest)


def test_a_non_finite_command_is_counted_and_does_not_poison_the_carry():
    """A NaN in one agent's command: the set is left out (counted ``invalid``); the carry goes
    on under the previous set, the state stays finite (with the rotors' lag too)."""
    plain = VehicleDescription()
    for desc in (plain, replace(plain, quad=replace(plain.quad, motor_time_constant_s=0.03))):
        model = VehicleModel.from_description(desc)
        fusion = OdometryFusion(model, CONFIG)
        hover = hover_commands(model)
        x = truth(0, (0.0, 0.0, -3.0), (0, 0, 0), (0, 0, 0), (0, 0, 0))
        fusion.add_commands(0, hover)
        bad = hover.copy()
        bad[1, 2] = float("nan")
        fusion.add_commands(4_000_000, bad)
        assert fusion.counters.invalid == 1
        samples = [replace(measurement(s), stamp_ns=0) for s in noiseless_suite(model).step(x)]
        state = fusion.step(8_000_000, samples)
        assert np.isfinite(state).all()
        assert np.allclose(state[0:3], (0.0, 0.0, -3.0), atol=1e-9)


def test_a_command_that_arrives_after_its_interval_was_carried_is_used():
    """Real time: the command of 4 ms arrives after a carry to 8 ms went past it. The next
    carry starts again from the sample, under it: the same state as in time (to the RK4's
    step split), not the cached carry's."""
    model = VehicleModel.from_description(VehicleDescription())
    hover = hover_commands(model)
    roll = hover.copy()
    roll[:, 1] = 0.5                                 # [N m] a roll moment from 4 ms on
    x = truth(0, (0.0, 0.0, -3.0), (0, 0, 0), (0, 0, 0), (0, 0, 0))
    samples = [replace(measurement(s), stamp_ns=0)
               for s in noiseless_suite(model).step(x)]
    in_time, late = OdometryFusion(model, CONFIG), OdometryFusion(model, CONFIG)
    in_time.add_commands(0, hover)
    in_time.add_commands(4_000_000, roll)
    in_time.step(8_000_000, samples)
    late.add_commands(0, hover)
    late.step(8_000_000, samples)                     # carried under hover alone
    late.add_commands(4_000_000, roll)
    a, b = in_time.step(12_000_000, []), late.step(12_000_000, [])
    assert np.allclose(a, b, rtol=0, atol=1e-7)       # without it: half the roll rate
    assert abs(a[12]) > 1e-3                          # the roll rate the late command made
