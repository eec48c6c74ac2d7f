"""The sensor-message registry: every channel's message carries its sample back (sample ->
message -> reading, REP-103 outside, NED/FRD inside), in the frame and order the contract
says."""

from types import SimpleNamespace

import numpy as np
import pytest

from coquad_model.rotations import quat_from_euler
from coquad_model.sensing import PROFILE_KINDS
from coquad_ros import topics
from coquad_ros.sensor_messages import (
    KIND_CHANNELS,
    SensorMessageConfig,
    fill_manifest,
    new_manifest,
    sample_messages,
    sensor_topics,
)

CONFIG = SensorMessageConfig(
    gnss_origin_lat_deg=52.0, gnss_origin_lon_deg=4.4, gnss_origin_alt_m=10.0,
    gnss_horizontal_std_m=1.0, gnss_vertical_std_m=2.0, baro_sea_level_pressure_pa=101325.0,
    baro_noise_std_pa=0.5, odometry_position_std_m=0.02, odometry_attitude_std_rad=0.005,
    odometry_velocity_std_m_s=0.02, odometry_rate_std_rad_s=0.002)
Q = quat_from_euler(np.array([0.1, -0.2, 0.7]))
P = np.array([12.0, -3.0, -4.5])
V = np.array([1.0, 2.0, -0.5])
DATA = {
    "mocap": {"position_ned_m": P, "quaternion": Q},
    "imu": {"gyro_frd_rad_s": np.array([0.1, -0.2, 0.3]),
            "accel_frd_m_s2": np.array([0.5, 0.2, -9.8])},
    "gnss": {"position_ned_m": P, "velocity_ned_m_s": V},
    "baro": {"pressure_pa": 101000.0},
    "mag": {"field_frd_t": np.array([2e-5, -1e-6, 4e-5])},
    "odometry": {"position_ned_m": P, "quaternion": Q, "velocity_ned_m_s": V,
                 "rate_frd_rad_s": np.array([0.01, 0.02, -0.03])},
}


def sample(kind: str, agent: int = 1, stamp_ns: int = 1_234_000_000):
    return SimpleNamespace(kind=kind, agent=agent, stamp_ns=stamp_ns, data=DATA[kind])


@pytest.mark.parametrize("kind", sorted(KIND_CHANNELS))
def test_a_sample_comes_back_through_its_messages(kind):
    out = sample_messages([sample(kind)], CONFIG)
    assert [name for name, _ in out] == [ch.topic(2) for ch in KIND_CHANNELS[kind]]
    back = {}
    for (_name, msg), ch in zip(out, KIND_CHANNELS[kind]):
        assert msg.header.stamp.sec == 1 and msg.header.stamp.nanosec == 234_000_000
        assert msg.header.frame_id == (topics.WORLD_FRAME_ENU if ch.world
                                       else topics.agent_frame(2))
        back.update(ch.parse(msg, CONFIG))
    d = DATA[kind]
    for key in ("position_ned_m", "velocity_ned_m_s", "gyro_frd_rad_s", "accel_frd_m_s2",
                "field_frd_t", "rate_frd_rad_s"):
        if key in d:
            assert np.allclose(back[key], d[key], atol=1e-6), key
    if "quaternion" in d:      # the same rotation (q and -q alike)
        assert abs(abs(float(np.dot(back["quaternion"], d["quaternion"]))) - 1.0) < 1e-12
    if kind == "baro":
        # ISA troposphere: 101000 Pa is about 27 m above 101325 Pa
        assert back["altitude_m"] == pytest.approx(27.1, abs=0.1)
    if kind == "odometry":
        assert np.allclose(back["var_position"], 0.02 ** 2)


def test_the_topics_follow_the_profiles_and_the_manifest_counts_them():
    names = [t.name for t in sensor_topics("outdoor", 2)]
    assert names == [ch.topic(j) for kind in PROFILE_KINDS["outdoor"]
                     for ch in KIND_CHANNELS[kind] for j in (1, 2)]
    assert sensor_topics("ideal", 2) == []
    m = new_manifest(names)
    sent = sample_messages([sample("gnss", 0), sample("imu", 0), sample("imu", 1)], CONFIG)
    fill_manifest(m, 7, 28_000_000, sent)
    counts = dict(zip(m.topics, m.counts))
    assert m.step == 7 and m.header.stamp.nanosec == 28_000_000
    assert counts[topics.agent_gnss_fix(1)] == counts[topics.agent_gnss_velocity(1)] == 1
    assert counts[topics.agent_imu(1)] == counts[topics.agent_imu(2)] == 1
    assert sum(m.counts) == 4
