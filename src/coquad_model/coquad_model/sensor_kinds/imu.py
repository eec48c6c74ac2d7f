"""Inertial measurement unit: each agent's body rates and specific force. Pure.

Sample data: ``gyro_frd_rad_s``, ``accel_frd_m_s2`` (agent frame). Message: sensor_msgs/Imu
on ``agent_j/imu``, FLU in ``agent_j``, no orientation (REP-145). The IMU samples every
control step: it has no rate or latency of its own.
"""

from __future__ import annotations

from coquad_model.sensor_kinds.kind import Channel, SensorKind, flu, frd, noise


def fill(msg, d: dict, _c) -> None:
    msg.orientation_covariance[0] = -1.0          # no orientation (REP-145)
    w = msg.angular_velocity
    w.x, w.y, w.z = flu(d["gyro_frd_rad_s"])
    a = msg.linear_acceleration
    a.x, a.y, a.z = flu(d["accel_frd_m_s2"])


def parse(m, _c) -> dict:
    return {"gyro_frd_rad_s": frd(m.angular_velocity),
            "accel_frd_m_s2": frd(m.linear_acceleration)}


FIGURES = (
    noise("imu.gyro_noise_density_rad_s_rthz", 2.0e-4,
          "[rad/s/sqrt(Hz)] gyro white noise density (MEMS: 1e-4 .. 5e-4)"),
    noise("imu.gyro_bias_std_rad_s", 0.005, "[rad/s] std of the initial gyro bias per axis"),
    noise("imu.gyro_bias_walk_rad_s2_rthz", 2.0e-5,
          "[rad/s^2/sqrt(Hz)] gyro bias random walk density"),
    noise("imu.accel_noise_density_m_s2_rthz", 2.0e-3,
          "[m/s^2/sqrt(Hz)] accelerometer white noise density (MEMS: 1e-3 .. 4e-3)"),
    noise("imu.accel_bias_std_m_s2", 0.05,
          "[m/s^2] std of the initial accelerometer bias per axis"),
    noise("imu.accel_bias_walk_m_s3_rthz", 2.0e-4,
          "[m/s^3/sqrt(Hz)] accelerometer bias random walk density"),
)

KIND = SensorKind(
    "imu",
    (Channel("imu", "imu", "sensor_msgs/msg/Imu", False, fill, parse),),
    FIGURES,
    FIGURES,
)
