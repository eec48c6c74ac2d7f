"""The vehicle the plant flies when it is not the one the other nodes believe.

``truth_vehicle(believed, air)`` applies the ``truth.*`` parameters (``air_config.py``) to the
believed ``VehicleDescription``: payload mass scale and CG shift, agent mass and inertia scale,
motor time constant. The controller and allocator keep the believed description (the one
``vehicle.*`` file); only the plant integrates the truth, so the mismatch is a deliberate,
reported model error (robustness tests), never a second source of the vehicle.
"""

from __future__ import annotations

from dataclasses import replace

from coquad_model.validation import ConfigError
from coquad_model.vehicle import VehicleDescription
from coquad_sim.air_config import AirConfig


def truth_vehicle(believed: VehicleDescription, air: AirConfig) -> VehicleDescription:
    """The flown vehicle; ``believed`` itself when there is no mismatch. Raises
    ``ConfigError`` naming the ``truth.*`` parameter when the result is not a valid vehicle
    (e.g. the shifted CG outside the beam)."""
    if not air.mismatch:
        return believed
    q, p = believed.quad, believed.payload
    tau = air.motor_time_constant_s if air.motor_time_constant_s >= 0 else q.motor_time_constant_s
    try:
        quad = replace(q, mass_kg=q.mass_kg * air.quad_mass_scale,
                       inertia_kg_m2=tuple(i * air.inertia_scale for i in q.inertia_kg_m2),
                       motor_time_constant_s=tau)
        payload = replace(p, mass_kg=p.mass_kg * air.payload_mass_scale,
                          cg_offset_m=tuple(c + d for c, d in zip(p.cg_offset_m,
                                                                  air.payload_cg_shift_m)))
        return replace(believed, quad=quad, payload=payload)
    except ConfigError as exc:
        raise ConfigError(f"truth.*: the flown vehicle is invalid ({exc})") from exc


def describe(believed: VehicleDescription, truth: VehicleDescription) -> dict:
    """The differences, for logs and run records: ``{name: (believed, flown)}``."""
    out = {}
    pairs = (("vehicle.quad.mass_kg", believed.quad.mass_kg, truth.quad.mass_kg),
             ("vehicle.quad.inertia_kg_m2", believed.quad.inertia_kg_m2,
              truth.quad.inertia_kg_m2),
             ("vehicle.quad.motor_time_constant_s", believed.quad.motor_time_constant_s,
              truth.quad.motor_time_constant_s),
             ("vehicle.payload.mass_kg", believed.payload.mass_kg, truth.payload.mass_kg),
             ("vehicle.payload.cg_offset_m", believed.payload.cg_offset_m,
              truth.payload.cg_offset_m))
    for name, a, b in pairs:
        if a != b:
            out[name] = (a, b)
    return out
