"""Barometer: the static pressure at each agent, and the sea-level pressure it is read
against. Pure.

Sample data: ``pressure_pa``. Message: sensor_msgs/FluidPressure [Pa] on ``agent_j/baro``
(its variance the configured noise); the reading is the ISA altitude
(``altitude_from_pressure``).
"""

from __future__ import annotations

from coquad_model.geodesy import altitude_from_pressure
from coquad_model.schema import ParameterSpec
from coquad_model.sensor_kinds.kind import Channel, SensorKind, timing


def fill(msg, d: dict, c) -> None:
    msg.fluid_pressure = float(d["pressure_pa"])
    msg.variance = c.baro_noise_std_pa ** 2


def parse(m, c) -> dict:
    return {"altitude_m": altitude_from_pressure(m.fluid_pressure, c.baro_sea_level_pressure_pa)}


#: the environment both sides assume (no noise: the estimator's bounds are the same)
FIGURES = (
    ParameterSpec("baro.sea_level_pressure_pa", 101325.0,
                  "[Pa] pressure at the origin's altitude 0 (ISA)", 1e4, 2e5),
)

KIND = SensorKind(
    "baro",
    (Channel("baro", "baro", "sensor_msgs/msg/FluidPressure", False, fill, parse),),
    FIGURES,
    (
        *timing("baro", "barometer", 50.0, (0.1, 1000.0), 0.0),
        ParameterSpec("baro.noise_std_pa", 1.2, "[Pa] pressure noise (1.2 Pa ~ 0.1 m)",
                      0.0, None),
        *FIGURES,
    ),
    message_fields=("baro.sea_level_pressure_pa", "baro.noise_std_pa"),
)
