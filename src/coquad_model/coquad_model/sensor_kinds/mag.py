"""Magnetometer: the Earth's field seen in each agent's frame. Pure.

Sample data: ``field_frd_t`` (agent frame). Message: sensor_msgs/MagneticField [T] on
``agent_j/mag``, FLU in ``agent_j``.
"""

from __future__ import annotations

from coquad_model.schema import ParameterSpec
from coquad_model.sensor_kinds.kind import Channel, SensorKind, flu, frd, noise, timing


def fill(msg, d: dict, _c) -> None:
    f = msg.magnetic_field
    f.x, f.y, f.z = flu(d["field_frd_t"])


def parse(m, _c) -> dict:
    return {"field_frd_t": frd(m.magnetic_field)}


FIGURES = (
    noise("mag.noise_std_t", 3.0e-7, "[T] magnetometer field noise per axis"),
    ParameterSpec("mag.field_ned_t", [1.9e-5, 0.0, 4.5e-5],
                  "[T] Earth magnetic field, world NED (here: north, none east, down)",
                  length=3),
)

KIND = SensorKind(
    "mag",
    (Channel("mag", "mag", "sensor_msgs/msg/MagneticField", False, fill, parse),),
    FIGURES,
    (
        *timing("mag", "magnetometer", 50.0, (0.1, 1000.0), 0.0),
        *FIGURES,
    ),
)
