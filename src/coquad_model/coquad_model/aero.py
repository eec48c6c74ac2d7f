"""Aerodynamic constants of the vehicle description: frame drag and rotor drag (H-force).

The paper flies in still air and has no aerodynamics. These constants belong to the vehicle
(one description, ``VehicleDescription.aero``); the plant's ``coquad_sim.aero`` turns them and
the airspeed into forces and moments. Both laws act on the *airspeed* (velocity relative to
the air mass), never on a force parameter.

* Frame drag, quadratic per body axis: ``F_i = -1/2 rho CdA_i |v_i| v_i`` (v: airspeed in the
  body FRD frame; Hoerner, "Fluid-Dynamic Drag", 1965, ch. 3: bluff bodies, Cd ~ 1-1.2). The
  defaults are an estimate for this vehicle (two OS4-class frames on a 1.5 m x 5 cm x 5 cm
  beam), not an identification: along x (beam end-on) the two frames' arms and bodies,
  0.04 m^2; along y the beam's side (1.5 x 0.05 m, Cd 1.2) plus the frames, 0.13 m^2; along z
  the beam's top plus the frames' planform, 0.17 m^2. At 5 m/s side wind: 2.0 N (plus 1.5 N
  of rotor drag near hover: 3.5 N, a 9 deg bank to hold station).
* Rotor drag (H-force / induced drag), linear in rotor speed and in the rotor's in-plane
  airspeed: ``F = -k_h Omega (v_x, v_y)`` per rotor at its hub (Martin and Salaun, "The true
  role of accelerometer feedback in quadrotor control", ICRA 2010; Mahony, Kumar and Corke,
  "Multirotor aerial vehicles", IEEE RAM 2012, eq. 9, ``lambda_1 Omega v``). Default
  ``k_h = 1.25e-4 N s/(m rad)``: with the 8 rotors near hover (~300 rad/s) the vehicle's linear
  drag is 0.3 N/(m/s), 0.15 per agent, the order reported for 0.5-1 kg quadrotors (Martin and
  Salaun: 0.1-0.3 N s/m per vehicle).
* Air density ``rho``: ISA sea level, 1.225 kg/m^3.

Translational lift (the thrust gain of a rotor in edgewise flow) is not modelled.
"""

from __future__ import annotations

from dataclasses import dataclass

from coquad_model.schema import param
from coquad_model.validation import ConfigError, finite, require

#: [kg/m^3] ISA sea-level air density
ISA_AIR_DENSITY_KG_M3 = 1.225


@dataclass(frozen=True)
class AeroSpec:
    """Frame drag areas (Cd * A per body FRD axis), rotor drag coefficient, air density."""

    frame_drag_area_m2: tuple[float, float, float] = param(
        (0.04, 0.13, 0.17),
        "[m^2] frame drag area Cd*A per body FRD axis: F_i = -rho/2 CdA_i |v_i| v_i")
    rotor_drag_coeff_n_s_m_rad: float = param(
        1.25e-4, "[N s/(m rad)] rotor drag (H-force) k_h: F = -k_h Omega v_inplane per rotor")
    air_density_kg_m3: float = param(ISA_AIR_DENSITY_KG_M3,
                                     "[kg/m^3] air density rho (ISA sea level)")

    def __post_init__(self) -> None:
        p = "vehicle.aero"
        require(len(self.frame_drag_area_m2) == 3
                and all(finite(a) and a >= 0 for a in self.frame_drag_area_m2),
                f"{p}.frame_drag_area_m2", "must be three finite values >= 0", ConfigError)
        require(finite(self.rotor_drag_coeff_n_s_m_rad) and self.rotor_drag_coeff_n_s_m_rad >= 0,
                f"{p}.rotor_drag_coeff_n_s_m_rad", "must be finite and >= 0", ConfigError)
        require(finite(self.air_density_kg_m3) and self.air_density_kg_m3 > 0,
                f"{p}.air_density_kg_m3", "must be > 0", ConfigError)
