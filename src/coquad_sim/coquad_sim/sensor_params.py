"""The ``sensing.*`` parameters of the sim: schema and validated config. Pure.

The models they parametrise are ``coquad_sim.sensors``; each kind's parameters (the figures
the estimator's model shares among them) are defined in its module of
``coquad_model.sensor_kinds``, the profile and the seed here. Every error message starts with
the parameter name.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from coquad_model.schema import ParameterSpec, check_value
from coquad_model.sensing import SENSING_PROFILES
from coquad_model.sensor_kinds import KINDS

P = "sensing."

SENSOR_PARAMETERS: tuple[ParameterSpec, ...] = (
    ParameterSpec(P + "profile", "ideal",
                  "ideal: the sim publishes coquad/state (no sensors); mocap: motion capture + "
                  "IMU per agent; outdoor: GNSS + barometer + magnetometer + IMU per agent; "
                  "odometry: each agent's own autopilot estimate (agent_j/odometry, as the "
                  "PX4 bridge publishes it). "
                  "Not ideal: the sim publishes the true state on coquad/ground_truth and the "
                  "estimator publishes coquad/state", choices=SENSING_PROFILES),
    ParameterSpec(P + "seed", 1, "[-] seed of the sensor noise generators", 0, 2**31 - 1),
    *(s.prefixed(P) for k in KINDS.values() for s in k.parameters),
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


