"""The sensor figures the simulated sensors and the estimator's model of them share. Pure.

One definition per figure (default, unit, description): the sim declares them as
``sensing.<kind>.<name>`` (``coquad_sim.sensor_params``; bounds allow 0: the noise off), the
estimator as ``<kind>.<name>`` with a positive lower bound (a filter needs a non-zero
variance). On hardware the estimator's are set from the sensors' data sheets.
"""

from __future__ import annotations

from coquad_model.schema import ParameterSpec

_RAW: dict[str, tuple[tuple, ...]] = {
    "imu": (
        ("gyro_noise_density_rad_s_rthz", 2.0e-4,
         "[rad/s/sqrt(Hz)] gyro white noise density (MEMS: 1e-4 .. 5e-4)"),
        ("gyro_bias_std_rad_s", 0.005, "[rad/s] std of the initial gyro bias per axis"),
        ("gyro_bias_walk_rad_s2_rthz", 2.0e-5,
         "[rad/s^2/sqrt(Hz)] gyro bias random walk density"),
        ("accel_noise_density_m_s2_rthz", 2.0e-3,
         "[m/s^2/sqrt(Hz)] accelerometer white noise density (MEMS: 1e-3 .. 4e-3)"),
        ("accel_bias_std_m_s2", 0.05, "[m/s^2] std of the initial accelerometer bias per axis"),
        ("accel_bias_walk_m_s3_rthz", 2.0e-4,
         "[m/s^3/sqrt(Hz)] accelerometer bias random walk density"),
    ),
    "mocap": (
        ("position_std_m", 0.0005, "[m] motion-capture position noise per axis"),
        ("attitude_std_rad", 0.002,
         "[rad] motion-capture attitude noise per axis (rotation vector, agent frame)"),
    ),
    "gnss": (
        ("horizontal_std_m", 1.0, "[m] GNSS horizontal position noise per axis"),
        ("vertical_std_m", 2.0, "[m] GNSS vertical position noise"),
        ("velocity_std_m_s", 0.1, "[m/s] GNSS velocity noise per axis"),
    ),
    "mag": (
        ("noise_std_t", 3.0e-7, "[T] magnetometer field noise per axis"),
    ),
    "odometry": (
        ("position_std_m", 0.02, "[m] std of an agent odometry's position error per axis"),
        ("attitude_std_rad", 0.005,
         "[rad] std of the attitude error per axis (rotation vector, agent frame)"),
        ("velocity_std_m_s", 0.02, "[m/s] std of the velocity error per axis"),
        ("rate_std_rad_s", 0.002, "[rad/s] std of the body-rate error per axis"),
    ),
}

#: the NED origin and the environment both sides assume (no noise: no lower bound differs)
_PLACE = (
    ParameterSpec("gnss.origin_lat_deg", 52.0, "[deg] latitude of the NED origin",
                  -89.0, 89.0),
    ParameterSpec("gnss.origin_lon_deg", 4.4, "[deg] longitude of the NED origin",
                  -180.0, 180.0),
    ParameterSpec("gnss.origin_alt_m", 0.0, "[m] altitude of the NED origin"),
    ParameterSpec("baro.sea_level_pressure_pa", 101325.0,
                  "[Pa] pressure at the origin's altitude 0 (ISA)", 1e4, 2e5),
    ParameterSpec("mag.field_ned_t", [1.9e-5, 0.0, 4.5e-5],
                  "[T] Earth magnetic field, world NED (here: north, none east, down)",
                  length=3),
)

#: ``"<kind>.<name>"`` -> spec (noise figures bounded below by 0)
FIGURES: dict[str, ParameterSpec] = {
    **{f"{kind}.{name}": ParameterSpec(f"{kind}.{name}", default, text, 0.0, None)
       for kind, rows in _RAW.items() for name, default, text in rows},
    **{s.name: s for s in _PLACE},
}


def figure(name: str) -> ParameterSpec:
    """The shared spec of ``"<kind>.<name>"`` (KeyError if it is not shared)."""
    return FIGURES[name]
