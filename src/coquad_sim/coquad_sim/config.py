"""Configuration of the plant and of the sim node: one schema, frozen self-validating values.

``SIM_PARAMETERS`` is the single table of the ``sim:`` section of ``config/coquad.yaml``
(name, default, unit/description, bounds, read-only). The node declares exactly these; the
config file and the README list the same names and defaults (a test checks the file).
Every error message starts with the parameter name.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from coquad_model.params import (
    CONTROL_RATE,
    DEFAULT_CONTROL_RATE_HZ,
    VEHICLE_PARAMETERS,
    ParameterSpec,
)
from coquad_model.validation import finite, require, vec3
from coquad_sim.air_config import AIR_PARAMETERS, AirConfig, air_config_from_parameters

FAILSAFES = ("hold", "level", "motors_off")
MODES = ("lockstep", "realtime")


SIM_PARAMETERS: tuple[ParameterSpec, ...] = (
    ParameterSpec("mode", "lockstep",
                  "lockstep: advance step k only when every agent answered it (deterministic); "
                  "realtime: step on a wall-clock timer, latest command held"),
    ParameterSpec("autostart", False,
                  "start without waiting for the coquad/start service (lockstep: once every "
                  "agent_j/cmd has a publisher and coquad/state a subscriber)"),
    ParameterSpec("duration_s", 0.0, "[s] simulated duration of the run; 0: until shutdown",
                  0.0, None),
    ParameterSpec("physics_rate_hz", 1000.0,
                  "[Hz] fixed RK4 step rate; an integer multiple of control_rate_hz", 1.0, 1e6),
    ParameterSpec("lockstep_timeout_s", 10.0,
                  "[s] wall time a lockstep step waits for a command before it names the agent "
                  "and applies that agent's failsafe: long, since a slow node is not a dead "
                  "one (the launcher reports the deaths it sees at once, coquad/node_event)",
                  1e-3, 3600.0, False),
    ParameterSpec("record_window_steps", 50,
                  "[steps] lockstep: run at most this far ahead of the recorder's "
                  "coquad/record_progress (back-pressure, so the record loses nothing); must "
                  "stay below the writers' history (CONTROL, TELEMETRY: 100); 0: off", 0, 90),
    ParameterSpec("watchdog_timeout_s", 0.5,
                  "[s] time without a fresh valid command before an agent goes to its failsafe "
                  "(sim time in lockstep, wall time in realtime)", 1e-3, 3600.0, False),
    ParameterSpec("failsafe", "level",
                  "what a timed-out agent does: hold (last valid command), level (hover share "
                  "of the weight, zero moments), motors_off (zero thrust)", read_only=False),
    ParameterSpec("command_range_margin", 0.05,
                  "[-] relative margin on the agent's thrust and moment range before a command "
                  "is rejected as out of range", 0.0, 1.0),
    ParameterSpec("odometry_decimation", 5,
                  "[steps] publish coquad/odom every this many control steps (5: 50 Hz at 250 "
                  "Hz; 1: every step)", 1, 100000),
    ParameterSpec("marker_decimation", 25,
                  "[steps] publish coquad/markers every this many control steps", 1, 100000,
                  False),
    ParameterSpec("diagnostics_period_s", 1.0,
                  "[s] diagnostics period (sim time while running, wall time while idle)",
                  0.01, 3600.0),
    ParameterSpec("initial_position_ned_m", [0.0, 0.0, 0.0],
                  "[m] initial CG position, world NED; z = 0 is on the ground, z must be <= 0"),
    ParameterSpec("initial_yaw_rad", 0.0, "[rad] initial yaw psi (level attitude)"),
    ParameterSpec("disturbance.force_ned_n", [0.0, 0.0, 0.0],
                  "[N] constant external force (e.g. steady wind) on the CG, world NED"),
    ParameterSpec("disturbance.gust_std_n", 0.0,
                  "[N] standard deviation of the gust force per NED axis (0: off)", 0.0, None),
    ParameterSpec("disturbance.gust_time_constant_s", 1.0,
                  "[s] correlation time of the first-order Gauss-Markov gust", 1e-3, None),
    ParameterSpec("noise.position_std_m", 0.0,
                  "[m] white noise on the published position (0: off)", 0.0, None),
    ParameterSpec("noise.velocity_std_m_s", 0.0,
                  "[m/s] white noise on the published velocity", 0.0, None),
    ParameterSpec("noise.attitude_std_rad", 0.0,
                  "[rad] white noise on the published Euler angles", 0.0, None),
    ParameterSpec("noise.rate_std_rad_s", 0.0,
                  "[rad/s] white noise on the published body rates", 0.0, None),
    ParameterSpec("seed", 0, "[-] seed of the disturbance and noise generators", 0, 2**31 - 1),
)

#: everything the sim node declares: the control rate, the vehicle, its own
SIM_NODE_PARAMETERS: tuple[ParameterSpec, ...] = (CONTROL_RATE, *VEHICLE_PARAMETERS,
                                                  *SIM_PARAMETERS, *AIR_PARAMETERS)
# the sensors: coquad_sim.sensors.SENSOR_PARAMETERS, ``sensing.*``
from coquad_sim.sensor_params import SENSOR_PARAMETERS  # noqa: E402

SIM_NODE_PARAMETERS = (*SIM_NODE_PARAMETERS, *SENSOR_PARAMETERS)


@dataclass(frozen=True)
class PlantConfig:
    """Integration, initial condition, disturbance and noise settings of the plant core.

    Disturbance and noise are off by default; both draw from generators seeded by ``seed``.
    """

    physics_rate_hz: float = 1000.0
    control_rate_hz: float = DEFAULT_CONTROL_RATE_HZ
    initial_position_ned_m: tuple[float, float, float] = (0.0, 0.0, 0.0)
    initial_yaw_rad: float = 0.0
    force_ned_n: tuple[float, float, float] = (0.0, 0.0, 0.0)
    gust_std_n: float = 0.0
    gust_time_constant_s: float = 1.0
    position_std_m: float = 0.0
    velocity_std_m_s: float = 0.0
    attitude_std_rad: float = 0.0
    rate_std_rad_s: float = 0.0
    seed: int = 0
    #: aerodynamics, wind and the truth vehicle (air_config.py; off by default)
    air: AirConfig = field(default_factory=AirConfig)

    def __post_init__(self) -> None:
        require(finite(self.control_rate_hz) and self.control_rate_hz > 0,
                "control_rate_hz", "must be > 0")
        require(finite(self.physics_rate_hz) and self.physics_rate_hz > 0,
                "physics_rate_hz", "must be > 0")
        ratio = self.physics_rate_hz / self.control_rate_hz
        require(ratio >= 1.0 - 1e-9 and abs(ratio - round(ratio)) < 1e-9, "physics_rate_hz",
                f"must be an integer multiple of control_rate_hz ({self.control_rate_hz} Hz), "
                f"got {self.physics_rate_hz} Hz")
        p = vec3(self.initial_position_ned_m, "initial_position_ned_m")
        require(p[2] <= 0.0, "initial_position_ned_m",
                "z must be <= 0 (NED, the ground is z = 0)")
        require(finite(self.initial_yaw_rad), "initial_yaw_rad", "must be finite")
        vec3(self.force_ned_n, "disturbance.force_ned_n")
        for name, attr in (("disturbance.gust_std_n", "gust_std_n"),
                           ("noise.position_std_m", "position_std_m"),
                           ("noise.velocity_std_m_s", "velocity_std_m_s"),
                           ("noise.attitude_std_rad", "attitude_std_rad"),
                           ("noise.rate_std_rad_s", "rate_std_rad_s")):
            v = getattr(self, attr)
            require(finite(v) and v >= 0, name, "must be finite and >= 0")
        require(finite(self.gust_time_constant_s) and self.gust_time_constant_s > 0,
                "disturbance.gust_time_constant_s", "must be > 0")
        require(isinstance(self.seed, int) and not isinstance(self.seed, bool)
                and self.seed >= 0, "seed", "must be an integer >= 0")

    @property
    def substeps(self) -> int:
        """RK4 substeps per control period."""
        return int(round(self.physics_rate_hz / self.control_rate_hz))

    @property
    def control_period_s(self) -> float:
        return 1.0 / self.control_rate_hz

    @property
    def physics_dt_s(self) -> float:
        return 1.0 / self.physics_rate_hz

    @property
    def disturbance_enabled(self) -> bool:
        return self.gust_std_n > 0 or any(f != 0 for f in self.force_ned_n)

    @property
    def noise_enabled(self) -> bool:
        return any(s > 0 for s in (self.position_std_m, self.velocity_std_m_s,
                                   self.attitude_std_rad, self.rate_std_rad_s))


@dataclass(frozen=True)
class NodeConfig:
    """Settings of the sim node beyond the plant (run control, watchdog, telemetry)."""

    mode: str = "lockstep"
    autostart: bool = False
    duration_s: float = 0.0
    lockstep_timeout_s: float = 10.0
    record_window_steps: int = 50
    watchdog_timeout_s: float = 0.5
    failsafe: str = "level"
    command_range_margin: float = 0.05
    odometry_decimation: int = 5
    marker_decimation: int = 25
    diagnostics_period_s: float = 1.0

    def __post_init__(self) -> None:
        require(self.mode in MODES, "mode", f"must be one of {MODES}, got {self.mode!r}")
        require(isinstance(self.autostart, bool), "autostart", "must be a bool")
        require(finite(self.duration_s) and self.duration_s >= 0, "duration_s",
                "must be >= 0 (0: run until shutdown)")
        require(finite(self.lockstep_timeout_s) and self.lockstep_timeout_s > 0,
                "lockstep_timeout_s", "must be > 0")
        require(finite(self.watchdog_timeout_s) and self.watchdog_timeout_s > 0,
                "watchdog_timeout_s", "must be > 0")
        require(isinstance(self.record_window_steps, int) and 0 <= self.record_window_steps
                <= 90, "record_window_steps", "must be an integer in [0, 90]")
        require(self.failsafe in FAILSAFES, "failsafe",
                f"must be one of {FAILSAFES}, got {self.failsafe!r}")
        require(finite(self.command_range_margin) and 0 <= self.command_range_margin <= 1,
                "command_range_margin", "must be in [0, 1]")
        require(isinstance(self.odometry_decimation, int) and self.odometry_decimation >= 1,
                "odometry_decimation", "must be an integer >= 1")
        require(isinstance(self.marker_decimation, int) and self.marker_decimation >= 1,
                "marker_decimation", "must be an integer >= 1")
        require(finite(self.diagnostics_period_s) and self.diagnostics_period_s > 0,
                "diagnostics_period_s", "must be > 0")


_PLANT_NAMES = {
    "physics_rate_hz": "physics_rate_hz",
    "control_rate_hz": "control_rate_hz",
    "initial_position_ned_m": "initial_position_ned_m",
    "initial_yaw_rad": "initial_yaw_rad",
    "disturbance.force_ned_n": "force_ned_n",
    "disturbance.gust_std_n": "gust_std_n",
    "disturbance.gust_time_constant_s": "gust_time_constant_s",
    "noise.position_std_m": "position_std_m",
    "noise.velocity_std_m_s": "velocity_std_m_s",
    "noise.attitude_std_rad": "attitude_std_rad",
    "noise.rate_std_rad_s": "rate_std_rad_s",
    "seed": "seed",
}


def configs_from_parameters(values: dict[str, Any]) -> tuple[PlantConfig, NodeConfig]:
    """Build (and so validate) both configs from dotted parameter values.

    Missing names take the schema defaults (``control_rate_hz``: ``CONTROL_RATE``). Raises
    ``ConfigError`` (a ValueError) naming the parameter when a value is invalid.
    """
    v: dict[str, Any] = {p.name: p.default for p in (CONTROL_RATE, *SIM_PARAMETERS,
                                                     *AIR_PARAMETERS)}
    v.update(values)
    plant_kwargs = {}
    for name, attr in _PLANT_NAMES.items():
        value = v[name]
        if isinstance(value, list):
            value = tuple(value)
        plant_kwargs[attr] = value
    plant = PlantConfig(**plant_kwargs, air=air_config_from_parameters(v))
    node = NodeConfig(**{f: v[f] for f in NodeConfig.__dataclass_fields__})
    return plant, node
