"""Configuration of the plant and of the sim node: frozen self-validating values, each field
defined with its parameter (``coquad_model.schema.param``: default, unit, description,
bounds, whether it may change in flight).

``SIM_PARAMETERS`` (from the fields) is the ``sim:`` section of ``config/coquad.yaml``; the
node declares ``SIM_NODE_PARAMETERS``; the file and the README table are generated from them
(``python -m coquad_bringup.schema_docs``). Every error message starts with the parameter name.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from coquad_model.params import CONTROL_RATE, VEHICLE_PARAMETERS
from coquad_model.schema import (
    ParameterSpec,
    check_fields,
    defaults,
    dynamic_names,
    from_parameters,
    param,
    shared,
    specs_of,
)
from coquad_model.validation import require
from coquad_sim.air_config import AIR_PARAMETERS, AirConfig, air_config_from_parameters
from coquad_sim.faults import parse_all
from coquad_sim.sensor_params import SENSOR_PARAMETERS

FAILSAFES = ("hold", "level", "motors_off")
MODES = ("lockstep", "realtime")


@dataclass(frozen=True)
class NodeConfig:
    """Settings of the sim node beyond the plant (run control, watchdog, telemetry)."""

    mode: str = param(
        "lockstep", "lockstep: advance step k only when every agent answered it "
        "(deterministic); realtime: step on a wall-clock timer, latest command held",
        choices=MODES)
    autostart: bool = param(
        False, "start without waiting for the coquad/start service (lockstep: once every "
        "agent_j/cmd has a publisher and coquad/state a subscriber)")
    duration_s: float = param(
        0.0, "[s] simulated duration of the run; 0: until shutdown (the sim then stops "
        "stepping, reports finished on /diagnostics and keeps spinning)", 0.0, None)
    lockstep_timeout_s: float = param(
        10.0, "[s] wall time a lockstep step waits for a command before it names the agent "
        "and applies that agent's failsafe: long, since a slow node is not a dead one (the "
        "launcher reports the deaths it sees at once, coquad/node_event)", 1e-3, 3600.0,
        dynamic=True)
    realtime_warmup_steps: int = param(
        10, "[steps] realtime: the first steps are paced by the agents' answers, as in "
        "lockstep, before the step timer starts (the chain's first steps cost two to seven "
        "times a steady one, more than a 500 Hz period); the timer also starts when an answer "
        "takes lockstep_timeout_s; 0: the timer from step 0", 0, 100000)
    record_window_steps: int = param(
        50, "[steps] lockstep: run at most this far ahead of the recorder's "
        "coquad/record_progress (back-pressure, so the record loses nothing); must stay "
        "below the writers' history (CONTROL, TELEMETRY: 100); 0: off", 0, 90)
    watchdog_timeout_s: float = param(
        0.5, "[s] time without a fresh valid command before an agent goes to its failsafe "
        "(sim time in lockstep, wall time in realtime)", 1e-3, 3600.0, dynamic=True)
    failsafe: str = param(
        "level", "what a timed-out agent does: hold (last valid command), level (hover "
        "share of the weight, zero moments), motors_off (zero thrust)", choices=FAILSAFES,
        dynamic=True)
    command_range_margin: float = param(
        0.05, "[-] relative margin on the agent's thrust and moment range before a command "
        "is rejected as out of range", 0.0, 1.0)
    odometry_decimation: int = param(
        5, "[steps] publish coquad/odom every this many control steps (5: 50 Hz at 250 Hz; "
        "1: every step)", 1, 100000)
    marker_decimation: int = param(
        25, "[steps] publish coquad/markers every this many control steps", 1, 100000,
        dynamic=True)
    diagnostics_period_s: float = param(
        1.0, "[s] diagnostics period (sim time while running, wall time while idle)",
        0.01, 3600.0)
    faults: tuple[str, ...] = param(
        (), "plant faults, timed: 'at T s: agent J off' (its rotors stop, its mass stays), "
        "'... agent J link lost' (it holds its last command, then flies the failsafe), "
        "'... agent J rotor I stops', '... agent J rotor I thrust F' (keeps the fraction F of "
        "its thrust and drag torque); a rotor fault with ', reported' is reported by its ESC, "
        "else unannounced; without 'at T s:' from the start (coquad_sim.faults)", items=str)
    status_period_s: float = param(
        0.5, "[s] heartbeat of agent_j/status (sim time): every agent's report this often, "
        "and a changed one at its step", 1e-3, 3600.0)

    def __post_init__(self) -> None:
        check_fields(self)
        parse_all(self.faults, None)


def _noise(name: str, unit: str, quantity: str) -> Any:
    """A ``noise.`` field: the std of the white noise on one published quantity, 0 (off) by
    default, >= 0."""
    return param(0.0, f"{unit} white noise on the published {quantity}", 0.0, None,
                 name="noise." + name)


@dataclass(frozen=True)
class PlantConfig:
    """Integration, initial condition, disturbance and noise settings of the plant core.

    Disturbance and noise are off by default; both draw from generators seeded by ``seed``.
    """

    physics_rate_hz: float = param(
        1000.0, "[Hz] fixed RK4 step rate; an integer multiple of control_rate_hz", 1.0, 1e6)
    control_rate_hz: float = shared(CONTROL_RATE)
    initial_position_ned_m: tuple[float, float, float] = param(
        (0.0, 0.0, 0.0), "[m] initial CG position, world NED; z = 0 is on the ground, z must "
        "be <= 0")
    initial_yaw_rad: float = param(0.0, "[rad] initial yaw psi (level attitude, at rest)")
    force_ned_n: tuple[float, float, float] = param(
        (0.0, 0.0, 0.0), "[N] constant external force (e.g. steady wind) on the CG, world NED",
        name="disturbance.force_ned_n")
    gust_std_n: float = param(
        0.0, "[N] standard deviation of the gust force per NED axis (0: off)", 0.0, None,
        name="disturbance.gust_std_n")
    gust_time_constant_s: float = param(
        1.0, "[s] correlation time of the first-order Gauss-Markov gust", 1e-3, None,
        name="disturbance.gust_time_constant_s")
    position_std_m: float = _noise("position_std_m", "[m]", "position (0: off)")
    velocity_std_m_s: float = _noise("velocity_std_m_s", "[m/s]", "velocity")
    attitude_std_rad: float = _noise("attitude_std_rad", "[rad]", "Euler angles")
    rate_std_rad_s: float = _noise("rate_std_rad_s", "[rad/s]", "body rates")
    seed: int = param(0, "[-] seed of the disturbance and noise generators", 0, 2**31 - 1)
    #: aerodynamics, wind and the truth vehicle (air_config.py; off by default)
    air: AirConfig = field(default_factory=AirConfig)

    def __post_init__(self) -> None:
        check_fields(self)
        ratio = self.physics_rate_hz / self.control_rate_hz
        require(ratio >= 1.0 - 1e-9 and abs(ratio - round(ratio)) < 1e-9, "physics_rate_hz",
                f"must be an integer multiple of control_rate_hz ({self.control_rate_hz} Hz), "
                f"got {self.physics_rate_hz} Hz")
        require(self.initial_position_ned_m[2] <= 0.0, "initial_position_ned_m",
                "z must be <= 0 (NED, the ground is z = 0)")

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


#: the ``sim:`` section's own parameters (the node's beyond the shared '/**' ones)
SIM_PARAMETERS: tuple[ParameterSpec, ...] = (
    *specs_of(NodeConfig), *(s for s in specs_of(PlantConfig) if s.name != CONTROL_RATE.name))

#: everything the sim node declares: the control rate, the vehicle, its own, air, sensors
SIM_NODE_PARAMETERS: tuple[ParameterSpec, ...] = (
    CONTROL_RATE, *VEHICLE_PARAMETERS, *SIM_PARAMETERS, *AIR_PARAMETERS, *SENSOR_PARAMETERS)

#: what may change in flight (the node's on-set-parameters callback applies these)
SIM_DYNAMIC_PARAMETERS = dynamic_names(SIM_NODE_PARAMETERS)


def configs_from_parameters(values: dict[str, Any]) -> tuple[PlantConfig, NodeConfig]:
    """Build (and so validate) both configs from dotted parameter values.

    Missing names take the schema defaults (``control_rate_hz``: ``CONTROL_RATE``). Raises
    ``ConfigError`` (a ValueError) naming the parameter when a value is invalid.
    """
    plant = from_parameters(PlantConfig, values, air=air_config_from_parameters(
        {**defaults(AIR_PARAMETERS), **values}))
    return plant, from_parameters(NodeConfig, values)
