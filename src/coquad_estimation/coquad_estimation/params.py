"""Parameters of the ``estimator`` node: one schema, a frozen self-validating config. Pure.

The sensor figures here are the *filter's model* of the sensors (its tuning); their defaults
are the simulated sensors' defaults (``coquad_sim.sensors``; a test checks they agree). On
hardware, set them from the sensors' data sheets. Every error message starts with the name.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Any

from coquad_model.params import CONTROL_RATE, VEHICLE_PARAMETERS, ParameterSpec, check_value
from coquad_model.validation import require

PROFILES = ("mocap", "outdoor", "odometry")
STEP_SOURCES = ("manifest", "imu", "odometry", "timer")

ESTIMATOR_PARAMETERS: tuple[ParameterSpec, ...] = (
    ParameterSpec("profile", "mocap",
                  "mocap: motion capture + IMU; outdoor: GNSS + barometer + magnetometer + "
                  "IMU; odometry: every agent's own estimate (agent_j/odometry, e.g. the PX4 "
                  "bridge's)"),
    ParameterSpec("step_source", "manifest",
                  "manifest: fuse step k once every message of the sim's coquad/sensor_step "
                  "is in (lockstep, deterministic); imu: once every agent's IMU of one stamp "
                  "is in (hardware); odometry: once every agent's odometry of one stamp is in "
                  "(a lockstep plant that stamps every vehicle alike: the PX4 stand-in), "
                  "without an agent silent for agent_timeout_s of the others' stamps; "
                  "timer: at control_rate_hz on the node's clock, the newest odometry carried "
                  "to now (odometry profile, real vehicles)"),
    ParameterSpec("lockstep", True,
                  "the plant waits for every agent's command before its next step (the sim in "
                  "lockstep, the PX4 stand-in): the odometry profile then fuses step k once "
                  "the commands that answered state k - 1 are in, the same in every run; "
                  "false (real time): with the commands that have arrived, each from when it "
                  "arrived if after its stamp. The launcher sets "
                  "it from --mode"),
    ParameterSpec("history_s", 0.3,
                  "[s] how far back a delayed measurement is fused where it belongs (>= the "
                  "largest latency); odometry: how far back the predictor keeps the agent "
                  "commands (>= latency plus one period, else it carries at constant rate)",
                  0.0, 5.0),
    ParameterSpec("gate_scale", 1.0,
                  "[-] innovation gate: chi-square 0.999 quantile times this (0: no gate); "
                  "odometry: an agent's CG pose against the prediction, 6 degrees of freedom",
                  0.0, 100.0),
    ParameterSpec("gate_reset_count", 30,
                  "[-] a sensor rejected this many times in a row is accepted once without "
                  "the gate (re-acquisition; 0: never; the odometry profile re-acquires "
                  "after agent_timeout_s instead)", 0, 100000),
    ParameterSpec("agent_timeout_s", 0.1,
                  "[s] an agent without an accepted position fix this long is reported lost; "
                  "odometry: also how long a step waits for a silent agent (step_source "
                  "odometry), how far ahead of the step a sample may be stamped, and how "
                  "fresh the gate's prediction must be", 1e-3, 100.0),
    ParameterSpec("position_timeout_s", 0.25,
                  "[s] no accepted position fix from any agent this long: the state is "
                  "degraded (position and velocity published as NaN: the controller's "
                  "failsafe engages); odometry: a sample stamped longer before the step is "
                  "left out", 1e-3, 100.0),
    ParameterSpec("diagnostics_period_s", 0.1,
                  "[s] period of the estimator status on /diagnostics (state time)", 0.01,
                  3600.0),
    ParameterSpec("initial_position_ned_m", [0.0, 0.0, 0.0],
                  "[m] prior CG position, world NED (any: the first fixes correct it)"),
    ParameterSpec("initial_yaw_rad", 0.0, "[rad] prior yaw"),
    ParameterSpec("initial_position_std_m", 0.05, "[m] prior position std", 1e-6, None),
    ParameterSpec("initial_velocity_std_m_s", 0.05, "[m/s] prior velocity std", 1e-6, None),
    ParameterSpec("initial_attitude_std_rad", 0.02, "[rad] prior roll and pitch std", 1e-6,
                  None),
    ParameterSpec("initial_yaw_std_rad", 0.1, "[rad] prior yaw std", 1e-6, None),
    ParameterSpec("imu.gyro_noise_density_rad_s_rthz", 2.0e-4,
                  "[rad/s/sqrt(Hz)] gyro white noise density", 1e-9, None),
    ParameterSpec("imu.gyro_bias_std_rad_s", 0.005, "[rad/s] prior gyro bias std", 1e-9, None),
    ParameterSpec("imu.gyro_bias_walk_rad_s2_rthz", 2.0e-5,
                  "[rad/s^2/sqrt(Hz)] gyro bias random walk density", 1e-12, None),
    ParameterSpec("imu.accel_noise_density_m_s2_rthz", 2.0e-3,
                  "[m/s^2/sqrt(Hz)] accelerometer white noise density", 1e-9, None),
    ParameterSpec("imu.accel_model_noise_m_s2_rthz", 0.02,
                  "[m/s^2/sqrt(Hz)] process noise of the virtual CG accelerometer's model "
                  "error (its neglected alpha x r: fast rotations of the beam), added to the "
                  "IMUs' own density (0: none; at 0 the gate rejects the mocap on the 70 m "
                  "set-point's transit)", 0.0, None),
    ParameterSpec("imu.accel_bias_std_m_s2", 0.05, "[m/s^2] prior accelerometer bias std",
                  1e-9, None),
    ParameterSpec("imu.accel_bias_walk_m_s3_rthz", 2.0e-4,
                  "[m/s^3/sqrt(Hz)] accelerometer bias random walk density", 1e-12, None),
    ParameterSpec("mocap.position_std_m", 0.0005, "[m] mocap position noise", 1e-9, None),
    ParameterSpec("mocap.attitude_std_rad", 0.002, "[rad] mocap attitude noise", 1e-9, None),
    ParameterSpec("gnss.horizontal_std_m", 1.0, "[m] GNSS horizontal noise", 1e-6, None),
    ParameterSpec("gnss.vertical_std_m", 2.0, "[m] GNSS vertical noise", 1e-6, None),
    ParameterSpec("gnss.velocity_std_m_s", 0.1, "[m/s] GNSS velocity noise", 1e-6, None),
    ParameterSpec("gnss.origin_lat_deg", 52.0, "[deg] latitude of the NED origin", -89.0, 89.0),
    ParameterSpec("gnss.origin_lon_deg", 4.4, "[deg] longitude of the NED origin",
                  -180.0, 180.0),
    ParameterSpec("gnss.origin_alt_m", 0.0, "[m] altitude of the NED origin"),
    ParameterSpec("baro.std_m", 0.1, "[m] barometric altitude noise", 1e-6, None),
    ParameterSpec("baro.sea_level_pressure_pa", 101325.0,
                  "[Pa] pressure at the origin's altitude 0 (ISA)", 1e4, 2e5),
    ParameterSpec("mag.noise_std_t", 3.0e-7, "[T] magnetometer noise per axis", 1e-12, None),
    ParameterSpec("mag.field_ned_t", [1.9e-5, 0.0, 4.5e-5], "[T] Earth field, world NED"),
    ParameterSpec("odometry.position_std_m", 0.02,
                  "[m] position std of an agent's odometry whose covariance is unknown "
                  "(<= 0 in the message)", 1e-9, None),
    ParameterSpec("odometry.attitude_std_rad", 0.005,
                  "[rad] attitude std per axis, when the message's is unknown", 1e-9, None),
    ParameterSpec("odometry.velocity_std_m_s", 0.02,
                  "[m/s] velocity std per axis, when the message's is unknown", 1e-9, None),
    ParameterSpec("odometry.rate_std_rad_s", 0.002,
                  "[rad/s] body-rate std per axis, when the message's is unknown", 1e-9, None),
)

#: everything the estimator node declares: the control rate, the vehicle, its own
ESTIMATOR_NODE_PARAMETERS: tuple[ParameterSpec, ...] = (CONTROL_RATE, *VEHICLE_PARAMETERS,
                                                        *ESTIMATOR_PARAMETERS)

_NAMES = {
    "imu.gyro_noise_density_rad_s_rthz": "gyro_noise_density",
    "imu.gyro_bias_std_rad_s": "gyro_bias_std",
    "imu.gyro_bias_walk_rad_s2_rthz": "gyro_bias_walk",
    "imu.accel_noise_density_m_s2_rthz": "accel_noise_density",
    "imu.accel_model_noise_m_s2_rthz": "accel_model_noise",
    "imu.accel_bias_std_m_s2": "accel_bias_std",
    "imu.accel_bias_walk_m_s3_rthz": "accel_bias_walk",
    "mocap.position_std_m": "mocap_position_std_m",
    "mocap.attitude_std_rad": "mocap_attitude_std_rad",
    "gnss.horizontal_std_m": "gnss_horizontal_std_m",
    "gnss.vertical_std_m": "gnss_vertical_std_m",
    "gnss.velocity_std_m_s": "gnss_velocity_std_m_s",
    "gnss.origin_lat_deg": "gnss_origin_lat_deg",
    "gnss.origin_lon_deg": "gnss_origin_lon_deg",
    "gnss.origin_alt_m": "gnss_origin_alt_m",
    "baro.std_m": "baro_std_m",
    "baro.sea_level_pressure_pa": "baro_sea_level_pressure_pa",
    "mag.noise_std_t": "mag_std_t",
    "mag.field_ned_t": "mag_field_ned_t",
    "odometry.position_std_m": "odometry_position_std_m",
    "odometry.attitude_std_rad": "odometry_attitude_std_rad",
    "odometry.velocity_std_m_s": "odometry_velocity_std_m_s",
    "odometry.rate_std_rad_s": "odometry_rate_std_rad_s",
}


@dataclass(frozen=True)
class EstimatorConfig:
    """The estimator's settings (defaults = the schema's). Attribute names: the parameter
    names with dots and sensor prefixes folded (``_NAMES``)."""

    profile: str = "mocap"
    step_source: str = "manifest"
    lockstep: bool = True
    history_s: float = 0.3
    gate_scale: float = 1.0
    gate_reset_count: int = 30
    agent_timeout_s: float = 0.1
    position_timeout_s: float = 0.25
    diagnostics_period_s: float = 0.1
    initial_position_ned_m: tuple = (0.0, 0.0, 0.0)
    initial_yaw_rad: float = 0.0
    initial_position_std_m: float = 0.05
    initial_velocity_std_m_s: float = 0.05
    initial_attitude_std_rad: float = 0.02
    initial_yaw_std_rad: float = 0.1
    gyro_noise_density: float = 2.0e-4
    gyro_bias_std: float = 0.005
    gyro_bias_walk: float = 2.0e-5
    accel_noise_density: float = 2.0e-3
    accel_model_noise: float = 0.02
    accel_bias_std: float = 0.05
    accel_bias_walk: float = 2.0e-4
    mocap_position_std_m: float = 0.0005
    mocap_attitude_std_rad: float = 0.002
    gnss_horizontal_std_m: float = 1.0
    gnss_vertical_std_m: float = 2.0
    gnss_velocity_std_m_s: float = 0.1
    gnss_origin_lat_deg: float = 52.0
    gnss_origin_lon_deg: float = 4.4
    gnss_origin_alt_m: float = 0.0
    baro_std_m: float = 0.1
    baro_sea_level_pressure_pa: float = 101325.0
    mag_std_t: float = 3.0e-7
    mag_field_ned_t: tuple = (1.9e-5, 0.0, 4.5e-5)
    odometry_position_std_m: float = 0.02
    odometry_attitude_std_rad: float = 0.005
    odometry_velocity_std_m_s: float = 0.02
    odometry_rate_std_rad_s: float = 0.002

    def __post_init__(self) -> None:
        require(self.profile in PROFILES, "profile",
                f"must be one of {PROFILES}, got {self.profile!r}")
        require(self.step_source in STEP_SOURCES, "step_source",
                f"must be one of {STEP_SOURCES}, got {self.step_source!r}")
        odometry = self.profile == "odometry"
        require(self.step_source not in (("imu",) if odometry else ("odometry", "timer")),
                "step_source", f"{self.step_source!r} does not step the {self.profile} "
                "profile (" + ("manifest, odometry or timer" if odometry else
                               "manifest or imu") + ")")
        inverse = {v: k for k, v in _NAMES.items()}
        specs = {s.name: s for s in ESTIMATOR_PARAMETERS}
        for f in fields(self):
            check_value(specs[inverse.get(f.name, f.name)], getattr(self, f.name))


def estimator_config(values: dict[str, Any]) -> EstimatorConfig:
    """Build (and so validate) the config from the node's parameter values (dotted names);
    names it does not know (the vehicle, the control rate) are ignored."""
    own = {s.name for s in ESTIMATOR_PARAMETERS}
    kwargs = {}
    for name, value in values.items():
        if name in own:
            kwargs[_NAMES.get(name, name)] = (tuple(value) if isinstance(value, (list, tuple))
                                              else value)
    return EstimatorConfig(**kwargs)
