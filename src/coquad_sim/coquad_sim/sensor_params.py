"""The ``sensing.*`` parameters of the sim: schema and validated config. Pure.

The models they parametrise are ``coquad_sim.sensors``; the noise figures the estimator's
model shares are defined once in ``coquad_model.sensor_figures``. Every error message starts
with the parameter name.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from coquad_model.schema import ParameterSpec, check_value
from coquad_model.sensing import SENSING_PROFILES
from coquad_model.sensor_figures import figure

P = "sensing."


def _figure(name: str) -> ParameterSpec:
    """A figure the estimator's model of the sensor shares (``coquad_model.sensor_figures``)."""
    return figure(name).prefixed(P)


def _outage(kind: str, what: str) -> tuple[ParameterSpec, ...]:
    """The outage of one agent's (or every agent's) ``kind`` source, for the tests."""
    return (
        ParameterSpec(P + f"{kind}.outage_agent", 0,
                      f"[-] agent whose {what} is lost during the outage (1-based; 0: none; "
                      "-1: every agent)", -1, 1000),
        ParameterSpec(P + f"{kind}.outage_start_s", 0.0, "[s] start of the outage", 0.0, None),
        ParameterSpec(P + f"{kind}.outage_duration_s", 0.0, "[s] duration of the outage",
                      0.0, None))


SENSOR_PARAMETERS: tuple[ParameterSpec, ...] = (
    ParameterSpec(P + "profile", "ideal",
                  "ideal: the sim publishes coquad/state (no sensors); mocap: motion capture + "
                  "IMU per agent; outdoor: GNSS + barometer + magnetometer + IMU per agent; "
                  "odometry: each agent's own autopilot estimate (agent_j/odometry, as the "
                  "PX4 bridge publishes it). "
                  "Not ideal: the sim publishes the true state on coquad/ground_truth and the "
                  "estimator publishes coquad/state", choices=SENSING_PROFILES),
    ParameterSpec(P + "seed", 1, "[-] seed of the sensor noise generators", 0, 2**31 - 1),
    ParameterSpec(P + "mocap.rate_hz", 120.0, "[Hz] motion-capture rate", 1.0, 1000.0),
    ParameterSpec(P + "mocap.latency_s", 0.008, "[s] motion-capture latency", 0.0, 1.0),
    *map(_figure, ("mocap.position_std_m", "mocap.attitude_std_rad")),
    ParameterSpec(P + "mocap.dropout_probability", 0.01,
                  "[-] probability that one sample of one agent is lost", 0.0, 1.0),
    *_outage("mocap", "mocap body"),
    ParameterSpec(P + "mocap.outlier_agent", 0,
                  "[-] agent whose first sample at or after outlier_time_s is offset (0: none)",
                  0, 1000),
    ParameterSpec(P + "mocap.outlier_time_s", 0.0, "[s] time of the injected outlier",
                  0.0, None),
    ParameterSpec(P + "mocap.outlier_offset_ned_m", [1.0, 0.0, 0.0],
                  "[m] position offset of the injected outlier, world NED", length=3),
    *map(_figure, ("imu.gyro_noise_density_rad_s_rthz", "imu.gyro_bias_std_rad_s",
                   "imu.gyro_bias_walk_rad_s2_rthz", "imu.accel_noise_density_m_s2_rthz",
                   "imu.accel_bias_std_m_s2", "imu.accel_bias_walk_m_s3_rthz")),
    ParameterSpec(P + "gnss.rate_hz", 10.0, "[Hz] GNSS rate", 0.1, 100.0),
    ParameterSpec(P + "gnss.latency_s", 0.1, "[s] GNSS latency", 0.0, 1.0),
    *map(_figure, ("gnss.horizontal_std_m", "gnss.vertical_std_m", "gnss.velocity_std_m_s",
                   "gnss.origin_lat_deg", "gnss.origin_lon_deg", "gnss.origin_alt_m")),
    ParameterSpec(P + "baro.rate_hz", 50.0, "[Hz] barometer rate", 0.1, 1000.0),
    ParameterSpec(P + "baro.latency_s", 0.0, "[s] barometer latency", 0.0, 1.0),
    ParameterSpec(P + "baro.noise_std_pa", 1.2, "[Pa] pressure noise (1.2 Pa ~ 0.1 m)",
                  0.0, None),
    _figure("baro.sea_level_pressure_pa"),
    ParameterSpec(P + "mag.rate_hz", 50.0, "[Hz] magnetometer rate", 0.1, 1000.0),
    ParameterSpec(P + "mag.latency_s", 0.0, "[s] magnetometer latency", 0.0, 1.0),
    *map(_figure, ("mag.noise_std_t", "mag.field_ned_t")),
    ParameterSpec(P + "odometry.rate_hz", 100.0,
                  "[Hz] rate of each agent's odometry (PX4's vehicle_odometry: 100 Hz)",
                  1.0, 1000.0),
    ParameterSpec(P + "odometry.latency_s", 0.005,
                  "[s] odometry latency (the autopilot's estimator and the link)", 0.0, 1.0),
    *map(_figure, ("odometry.position_std_m", "odometry.attitude_std_rad",
                   "odometry.velocity_std_m_s", "odometry.rate_std_rad_s")),
    ParameterSpec(P + "odometry.correlation_time_s", 0.5,
                  "[s] correlation time of the errors (first-order Gauss-Markov: a filter's "
                  "error is not white; 0: white)", 0.0, 1000.0),
    *_outage("odometry", "odometry"),
)


@dataclass(frozen=True)
class SensorConfig:
    """The ``sensing.*`` parameters, validated; names without the ``sensing.`` prefix."""

    values: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        v = {s.name[len(P):]: s.default for s in SENSOR_PARAMETERS}
        v.update(self.values)
        object.__setattr__(self, "values", v)
        for s in SENSOR_PARAMETERS:
            check_value(s, v[s.name[len(P):]])

    def __getitem__(self, name: str) -> Any:
        return self.values[name]

    @property
    def profile(self) -> str:
        return self.values["profile"]

    @property
    def enabled(self) -> bool:
        return self.profile != "ideal"


def sensor_config(values: dict[str, Any]) -> SensorConfig:
    """From the sim's parameter values (dotted names, ``sensing.`` prefix)."""
    return SensorConfig({k[len(P):]: (list(v) if isinstance(v, (list, tuple)) else v)
                         for k, v in values.items() if k.startswith(P)})


