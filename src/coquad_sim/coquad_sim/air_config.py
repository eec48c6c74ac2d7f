"""Parameters of the plant's air and truth vehicle: aerodynamics, wind, turbulence, gusts,
and the deliberate mismatch between the flown vehicle and the one the other nodes believe.

``AIR_PARAMETERS`` is appended to the sim node's schema (``config.SIM_NODE_PARAMETERS``) and
to the ``sim:`` section of ``config/coquad.yaml``; ``air_config_from_parameters`` builds the
frozen, self-validating ``AirConfig`` (every error message starts with the parameter name).
All off by default: the default plant flies in still air the vehicle everyone believes.

Wind is the velocity of the air mass, world NED, "blowing towards": a 5 m/s wind *from* the
north is ``wind.velocity_ned_m_s: [-5.0, 0.0, 0.0]``. Any wind turns the aerodynamics on
(drag acts on the airspeed ``v - wind``); ``aero.enabled`` turns them on in still air.
"""

from __future__ import annotations

from dataclasses import dataclass
import math
from typing import Any

from coquad_model.schema import ParameterSpec, check_fields, from_parameters, param, specs_of

TURBULENCE_LEVELS = ("off", "light", "moderate", "severe")

@dataclass(frozen=True)
class AirConfig:
    """Validated air and truth-vehicle settings, each field defined with its parameter."""

    aero_enabled: bool = param(
        False, "frame and rotor drag (vehicle.aero.*) in still air; any wind turns them on",
        name="aero.enabled")
    wind_velocity_ned_m_s: tuple[float, float, float] = param(
        (0.0, 0.0, 0.0), "[m/s] steady wind, velocity of the air mass (blowing towards), "
        "world NED", name="wind.velocity_ned_m_s")
    turbulence: str = param(
        "off", "Dryden turbulence (MIL-HDBK-1797 low altitude): off, light, moderate, severe "
        "(W20 = 15, 30, 45 kt); seeded by seed", choices=TURBULENCE_LEVELS,
        name="wind.turbulence")
    turbulence_altitude_m: float = param(
        10.0, "[m] altitude h of the Dryden scale lengths and intensities (the low-altitude "
        "model: below 1000 ft)", 1.0, 304.8, name="wind.turbulence_altitude_m")
    turbulence_airspeed_m_s: float = param(
        0.0, "[m/s] airspeed V of the Dryden filters; 0: the steady wind speed (frozen "
        "turbulence carried by the mean wind), at least 1 m/s", 0.0, None,
        name="wind.turbulence_airspeed_m_s")
    gust_amplitude_ned_m_s: tuple[float, float, float] = param(
        (0.0, 0.0, 0.0), "[m/s] peak of a discrete 1-cosine gust, world NED (0: no gust)",
        name="wind.gust_amplitude_ned_m_s")
    gust_start_s: float = param(10.0, "[s] sim time the gust starts", 0.0, None,
                                name="wind.gust_start_s")
    gust_duration_s: float = param(
        2.0, "[s] gust length 2H/V: it rises for half of it and falls back", 1e-3, None,
        name="wind.gust_duration_s")
    payload_mass_scale: float = param(
        1.0, "[-] the flown payload's mass over the believed vehicle.payload.mass_kg",
        0.0, None, name="truth.payload_mass_scale")
    payload_cg_shift_m: tuple[float, float, float] = param(
        (0.0, 0.0, 0.0), "[m] the flown payload's CG minus the believed "
        "vehicle.payload.cg_offset_m, structure FRD", name="truth.payload_cg_shift_m")
    quad_mass_scale: float = param(
        1.0, "[-] the flown agents' mass over the believed vehicle.quad.mass_kg", 1e-3, None,
        name="truth.quad_mass_scale")
    inertia_scale: float = param(
        1.0, "[-] the flown agents' inertia over the believed vehicle.quad.inertia_kg_m2",
        1e-3, None, name="truth.inertia_scale")
    motor_time_constant_s: float = param(
        -1.0, "[s] the flown motors' lag; negative: the believed "
        "vehicle.quad.motor_time_constant_s", name="truth.motor_time_constant_s")

    def __post_init__(self) -> None:
        check_fields(self)
        for attr in ("wind_velocity_ned_m_s", "gust_amplitude_ned_m_s", "payload_cg_shift_m"):
            object.__setattr__(self, attr, tuple(float(c) for c in getattr(self, attr)))

    @property
    def wind_enabled(self) -> bool:
        return (any(v != 0.0 for v in self.wind_velocity_ned_m_s) or self.turbulence != "off"
                or any(v != 0.0 for v in self.gust_amplitude_ned_m_s))

    @property
    def active(self) -> bool:
        """The plant computes aerodynamics (drag on the airspeed)."""
        return self.aero_enabled or self.wind_enabled

    @property
    def dryden_airspeed_m_s(self) -> float:
        """[m/s] V of the Dryden filters (see ``wind.turbulence_airspeed_m_s``)."""
        if self.turbulence_airspeed_m_s > 0:
            return self.turbulence_airspeed_m_s
        return max(1.0, math.hypot(*self.wind_velocity_ned_m_s[:2]))

    @property
    def mismatch(self) -> bool:
        return (self.payload_mass_scale != 1.0 or any(self.payload_cg_shift_m)
                or self.quad_mass_scale != 1.0 or self.inertia_scale != 1.0
                or self.motor_time_constant_s >= 0)


def air_config_from_parameters(values: dict[str, Any]) -> AirConfig:
    """Validated ``AirConfig`` from dotted parameter values (missing names: defaults)."""
    return from_parameters(AirConfig, values)


AIR_PARAMETERS: tuple[ParameterSpec, ...] = specs_of(AirConfig)
