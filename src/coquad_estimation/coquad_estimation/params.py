"""Parameters of the ``estimator`` node: one schema, a frozen self-validating config. Pure.

Each field is defined with its parameter (``coquad_model.schema.param``). The sensor figures
are the *filter's model* of the sensors (its tuning): defined once with the simulated
sensors' (``coquad_model.sensor_figures``), with positive lower bounds here. On hardware, set
them from the sensors' data sheets. Every error message starts with the name.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from coquad_model.params import CONTROL_RATE, VEHICLE_PARAMETERS
from coquad_model.schema import (
    ParameterSpec,
    check_fields,
    from_parameters,
    param,
    shared,
    specs_of,
)
from coquad_model.sensing import ESTIMATED_PROFILES
from coquad_model.sensor_figures import figure
from coquad_model.validation import require

PROFILES = ESTIMATED_PROFILES
STEP_SOURCES = ("manifest", "imu", "odometry", "timer")

def _sensor(name: str, min_value: float, **changes: Any) -> Any:
    """A field filled by a sensor figure the sim's sensors share (``coquad_model.
    sensor_figures``), bounded below by ``min_value``: a filter needs a non-zero variance."""
    return shared(figure(name), min_value=min_value, **changes)


_UNKNOWN = ", where an agent's message gives none (covariance <= 0)"


@dataclass(frozen=True)
class EstimatorConfig:
    """The estimator's settings, each field defined with its parameter (attribute names: the
    parameter names with dots and sensor prefixes folded)."""

    profile: str = param(
        "mocap", "mocap: motion capture + IMU; outdoor: GNSS + barometer + magnetometer + "
        "IMU; odometry: every agent's own estimate (agent_j/odometry, e.g. the PX4 bridge's)",
        choices=PROFILES)
    step_source: str = param(
        "manifest", "manifest: fuse step k once every message of the sim's coquad/sensor_step "
        "is in (lockstep, deterministic); imu: once every agent's IMU of one stamp is in "
        "(hardware); odometry: once every agent's odometry of one stamp is in (a lockstep "
        "plant that stamps every vehicle alike: the PX4 stand-in), without an agent silent "
        "for agent_timeout_s of the others' stamps; timer: at control_rate_hz on the node's "
        "clock, the newest odometry carried to now (odometry profile, real vehicles)",
        choices=STEP_SOURCES)
    lockstep: bool = param(
        True, "the plant waits for every agent's command before its next step (the sim in "
        "lockstep, the PX4 stand-in): the odometry profile then fuses step k once the "
        "commands that answered state k - 1 are in, the same in every run; false (real "
        "time): with the commands that have arrived, each from when it arrived if after its "
        "stamp. The launcher sets it from --mode")
    history_s: float = param(
        0.3, "[s] how far back a delayed measurement is fused where it belongs (>= the "
        "largest latency); odometry: how far back the predictor keeps the agent commands "
        "(>= latency plus one period, else it carries at constant rate)", 0.0, 5.0)
    gate_scale: float = param(
        1.0, "[-] innovation gate: chi-square 0.999 quantile times this (0: no gate); "
        "odometry: an agent's CG pose against the prediction, 6 degrees of freedom",
        0.0, 100.0)
    gate_reset_count: int = param(
        30, "[-] a sensor rejected this many times in a row is accepted once without the gate "
        "(re-acquisition; 0: never; the odometry profile re-acquires after agent_timeout_s "
        "instead)", 0, 100000)
    agent_timeout_s: float = param(
        0.1, "[s] an agent without an accepted position fix this long is reported lost; "
        "odometry: also how long a step waits for a silent agent (step_source odometry), how "
        "far ahead of the step a sample may be stamped, and how fresh the gate's prediction "
        "must be", 1e-3, 100.0)
    position_timeout_s: float = param(
        0.25, "[s] no accepted position fix from any agent this long: the state is degraded "
        "(position and velocity published as NaN: the controller's failsafe engages); "
        "odometry: a sample stamped longer before the step is left out", 1e-3, 100.0)
    diagnostics_period_s: float = param(
        0.1, "[s] period of the estimator status on /diagnostics (state time)", 0.01, 3600.0)
    initial_position_ned_m: tuple = param(
        (0.0, 0.0, 0.0), "[m] prior CG position, world NED (any: the first fixes correct it)")
    initial_yaw_rad: float = param(0.0, "[rad] prior yaw")
    initial_position_std_m: float = param(0.05, "[m] prior position std", 1e-6, None)
    initial_velocity_std_m_s: float = param(0.05, "[m/s] prior velocity std", 1e-6, None)
    initial_attitude_std_rad: float = param(0.02, "[rad] prior roll and pitch std", 1e-6,
                                            None)
    initial_yaw_std_rad: float = param(0.1, "[rad] prior yaw std", 1e-6, None)
    gyro_noise_density: float = _sensor("imu.gyro_noise_density_rad_s_rthz", 1e-9)
    gyro_bias_std: float = _sensor("imu.gyro_bias_std_rad_s", 1e-9)
    gyro_bias_walk: float = _sensor("imu.gyro_bias_walk_rad_s2_rthz", 1e-12)
    accel_noise_density: float = _sensor("imu.accel_noise_density_m_s2_rthz", 1e-9)
    accel_model_noise: float = param(
        0.02, "[m/s^2/sqrt(Hz)] process noise of the virtual CG accelerometer's model error "
        "(its neglected alpha x r: fast rotations of the beam), added to the IMUs' own "
        "density (0: none; at 0 the gate rejects the mocap on the 70 m set-point's transit)",
        0.0, None, name="imu.accel_model_noise_m_s2_rthz")
    accel_bias_std: float = _sensor("imu.accel_bias_std_m_s2", 1e-9)
    accel_bias_walk: float = _sensor("imu.accel_bias_walk_m_s3_rthz", 1e-12)
    mocap_position_std_m: float = _sensor("mocap.position_std_m", 1e-9)
    mocap_attitude_std_rad: float = _sensor("mocap.attitude_std_rad", 1e-9)
    gnss_horizontal_std_m: float = _sensor("gnss.horizontal_std_m", 1e-6)
    gnss_vertical_std_m: float = _sensor("gnss.vertical_std_m", 1e-6)
    gnss_velocity_std_m_s: float = _sensor("gnss.velocity_std_m_s", 1e-6)
    gnss_origin_lat_deg: float = shared(figure("gnss.origin_lat_deg"))
    gnss_origin_lon_deg: float = shared(figure("gnss.origin_lon_deg"))
    gnss_origin_alt_m: float = shared(figure("gnss.origin_alt_m"))
    baro_std_m: float = param(0.1, "[m] barometric altitude noise", 1e-6, None,
                              name="baro.std_m")
    baro_sea_level_pressure_pa: float = shared(figure("baro.sea_level_pressure_pa"))
    mag_std_t: float = _sensor("mag.noise_std_t", 1e-12)
    mag_field_ned_t: tuple = shared(figure("mag.field_ned_t"))
    odometry_position_std_m: float = _sensor(
        "odometry.position_std_m", 1e-9,
        description=figure("odometry.position_std_m").description + _UNKNOWN)
    odometry_attitude_std_rad: float = _sensor(
        "odometry.attitude_std_rad", 1e-9,
        description=figure("odometry.attitude_std_rad").description + _UNKNOWN)
    odometry_velocity_std_m_s: float = _sensor(
        "odometry.velocity_std_m_s", 1e-9,
        description=figure("odometry.velocity_std_m_s").description + _UNKNOWN)
    odometry_rate_std_rad_s: float = _sensor(
        "odometry.rate_std_rad_s", 1e-9,
        description=figure("odometry.rate_std_rad_s").description + _UNKNOWN)

    def __post_init__(self) -> None:
        check_fields(self)
        odometry = self.profile == "odometry"
        require(self.step_source not in (("imu",) if odometry else ("odometry", "timer")),
                "step_source", f"{self.step_source!r} does not step the {self.profile} "
                "profile (" + ("manifest, odometry or timer" if odometry else
                               "manifest or imu") + ")")


#: the estimator's own parameters (the ``estimator:`` section)
ESTIMATOR_PARAMETERS: tuple[ParameterSpec, ...] = specs_of(EstimatorConfig)

#: everything the estimator node declares: the control rate, the vehicle, its own
ESTIMATOR_NODE_PARAMETERS: tuple[ParameterSpec, ...] = (CONTROL_RATE, *VEHICLE_PARAMETERS,
                                                        *ESTIMATOR_PARAMETERS)


def estimator_config(values: dict[str, Any]) -> EstimatorConfig:
    """Build (and so validate) the config from the node's parameter values (dotted names);
    names it does not know (the vehicle, the control rate) are ignored."""
    return from_parameters(EstimatorConfig, values)
