"""The vehicle description: N identical quadrotors rigidly fastened to one payload.

One frozen, self-validating description used by the plant, the controller and the allocator
(principle 2: one model, one source of truth). Geometry is given in the *structure frame*:
origin at the payload's geometric centre, axes body FRD (x along the beam, y right, z down).
Mass properties (``mass_properties.py``) move everything to the system CG.

Default parameters (errata 14): the OS4 quadrotor of Bouabdallah and Siegwart, "Full control
of a quadrotor", IROS 2007 (m = 0.65 kg, l = 0.23 m, I = diag(7.5e-3, 7.5e-3, 1.3e-2) kg m^2,
J_r = 6e-5 kg m^2, b = 3.13e-5 N s^2, d = 7.5e-7 N m s^2), two of them on a 1.5 m, 1 kg beam,
mounted 6 cm above its axis at x = +-0.5 m. Rotor speed limited to 450 rad/s: 25.4 N per agent,
so the 2.3 kg system hovers at 44 % of its maximum thrust.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import partial

import numpy as np

from coquad_model.aero import AeroSpec
from coquad_model.schema import param
from coquad_model.validation import ConfigError, require
from coquad_model.validation import finite as _finite


class VehicleConfigError(ConfigError):
    """A vehicle parameter is invalid; the message names the parameter."""


_require = partial(require, error=VehicleConfigError)


@dataclass(frozen=True)
class QuadrotorSpec:
    """One agent (a quadrotor), identical for all agents.

    Rotor layout in the agent's FRD frame (the layout that makes eq. 9/21 exactly ``r x f``):
    rotor 1 at (-l, 0), rotor 2 at (0, +l), rotor 3 at (+l, 0), rotor 4 at (0, -l).
    Spin directions follow eq. 9's yaw row and eq. 11: rotors 1 and 3 spin about +z_body,
    2 and 4 about -z_body (``SPIN_DIRECTIONS``).
    """

    mass_kg: float = param(0.65, "[kg] mass of one agent (quadrotor)")
    inertia_kg_m2: tuple[float, float, float] = param(
        (7.5e-3, 7.5e-3, 1.3e-2),
        "[kg m^2] principal inertia (Ixx, Iyy, Izz) of one agent, agent FRD frame")
    arm_length_m: float = param(0.23, "[m] rotor arm length l (eq. 9, 21)")
    thrust_coeff_n_s2: float = param(
        3.13e-5, "[N s^2] rotor thrust coefficient b: T = b Omega^2 (eq. 13)")
    drag_coeff_nm_s2: float = param(
        7.5e-7, "[N m s^2] rotor drag coefficient d: Q = d Omega^2 (eq. 9)")
    rotor_inertia_kg_m2: float = param(6.0e-5, "[kg m^2] rotor inertia J_r (eq. 10, 16)")
    rotor_speed_min_rad_s: float = param(0.0, "[rad/s] minimum rotor speed")
    rotor_speed_max_rad_s: float = param(450.0, "[rad/s] maximum rotor speed")
    motor_time_constant_s: float = param(
        0.0, "[s] first-order motor lag on rotor speed; 0 disables it")

    def __post_init__(self) -> None:
        p = "vehicle.quad"
        _require(_finite(self.mass_kg) and self.mass_kg > 0, f"{p}.mass_kg", "must be > 0")
        _require(len(self.inertia_kg_m2) == 3
                 and all(_finite(i) and i > 0 for i in self.inertia_kg_m2),
                 f"{p}.inertia_kg_m2", "must be three values > 0")
        _require(_finite(self.arm_length_m) and self.arm_length_m > 0,
                 f"{p}.arm_length_m", "must be > 0")
        _require(_finite(self.thrust_coeff_n_s2) and self.thrust_coeff_n_s2 > 0,
                 f"{p}.thrust_coeff_n_s2", "must be > 0")
        _require(_finite(self.drag_coeff_nm_s2) and self.drag_coeff_nm_s2 > 0,
                 f"{p}.drag_coeff_nm_s2", "must be > 0")
        _require(_finite(self.rotor_inertia_kg_m2) and self.rotor_inertia_kg_m2 >= 0,
                 f"{p}.rotor_inertia_kg_m2", "must be >= 0")
        _require(_finite(self.rotor_speed_min_rad_s) and self.rotor_speed_min_rad_s >= 0,
                 f"{p}.rotor_speed_min_rad_s", "must be >= 0")
        _require(_finite(self.rotor_speed_max_rad_s)
                 and self.rotor_speed_max_rad_s > self.rotor_speed_min_rad_s,
                 f"{p}.rotor_speed_max_rad_s", "must be > rotor_speed_min_rad_s")
        _require(_finite(self.motor_time_constant_s) and self.motor_time_constant_s >= 0,
                 f"{p}.motor_time_constant_s", "must be >= 0 (0: no motor lag)")

    @property
    def thrust_max_n(self) -> float:
        """[N] collective thrust with all four rotors at maximum speed."""
        return 4.0 * self.thrust_coeff_n_s2 * self.rotor_speed_max_rad_s**2

    @property
    def thrust_min_n(self) -> float:
        """[N] collective thrust with all four rotors at minimum speed."""
        return 4.0 * self.thrust_coeff_n_s2 * self.rotor_speed_min_rad_s**2


#: Spin direction of rotors 1-4 about +z of the agent frame (eq. 9 yaw row, eq. 11).
SPIN_DIRECTIONS = np.array([1.0, -1.0, 1.0, -1.0])


@dataclass(frozen=True)
class PayloadSpec:
    """Rectangular beam payload of eq. 3: mass, width (y), height (z), length (x)."""

    mass_kg: float = param(1.0, "[kg] payload (beam) mass m_p")
    width_m: float = param(0.05, "[m] beam width w (along y, eq. 3)")
    height_m: float = param(0.05, "[m] beam height h (along z, eq. 3)")
    length_m: float = param(1.5, "[m] beam length L (along x, eq. 3)")
    cg_offset_m: tuple[float, float, float] = param(
        (0.0, 0.0, 0.0), "[m] payload CG from the beam's geometric centre, structure FRD frame")

    def __post_init__(self) -> None:
        p = "vehicle.payload"
        _require(_finite(self.mass_kg) and self.mass_kg >= 0, f"{p}.mass_kg", "must be >= 0")
        for name in ("width_m", "height_m", "length_m"):
            v = getattr(self, name)
            _require(_finite(v) and v > 0, f"{p}.{name}", "must be > 0")
        _require(len(self.cg_offset_m) == 3 and all(_finite(c) for c in self.cg_offset_m),
                 f"{p}.cg_offset_m", "must be three finite values")
        half = (0.5 * self.length_m, 0.5 * self.width_m, 0.5 * self.height_m)
        _require(all(abs(c) <= h for c, h in zip(self.cg_offset_m, half)),
                 f"{p}.cg_offset_m", "the payload CG must lie inside the beam")

    @property
    def inertia_about_cg_kg_m2(self) -> np.ndarray:
        """Eq. 3: principal inertia of a homogeneous box about its own CG, as a 3x3 tensor."""
        m, w, h, length = self.mass_kg, self.width_m, self.height_m, self.length_m
        return np.diag([m * (h**2 + w**2), m * (length**2 + h**2), m * (length**2 + w**2)]) / 12.0


@dataclass(frozen=True)
class AgentPlacement:
    """Where agent j sits in the structure frame, and its relative yaw ``psi_j``."""

    position_m: tuple[float, float, float]
    yaw_rad: float = 0.0


#: [m/s^2] gravitational acceleration: the vehicle description's default, and the guidance's
#: g (it states Paparazzi's vertical limits in g and needs no vehicle description)
GRAVITY_M_S2 = 9.81


@dataclass(frozen=True)
class VehicleDescription:
    """The whole rigid system: agents, their placement, the payload, gravity."""

    quad: QuadrotorSpec = field(default_factory=QuadrotorSpec)
    payload: PayloadSpec = field(default_factory=PayloadSpec)
    agents: tuple[AgentPlacement, ...] = (
        AgentPlacement((0.5, 0.0, -0.06)),
        AgentPlacement((-0.5, 0.0, -0.06)),
    )
    gravity_m_s2: float = param(GRAVITY_M_S2, "[m/s^2] gravitational acceleration")
    aero: AeroSpec = field(default_factory=AeroSpec)

    def __post_init__(self) -> None:
        _require(len(self.agents) >= 2, "vehicle.agent_x_m", "at least two agents are needed")
        for j, a in enumerate(self.agents, start=1):
            _require(len(a.position_m) == 3 and all(_finite(c) for c in a.position_m),
                     "vehicle.agent_x_m", f"agent {j} position must be finite")
            _require(_finite(a.yaw_rad), "vehicle.agent_yaw_rad", f"agent {j} yaw must be finite")
        _require(_finite(self.gravity_m_s2) and self.gravity_m_s2 > 0,
                 "vehicle.gravity_m_s2", "must be > 0")
        weight = self.total_mass_kg * self.gravity_m_s2
        lift = self.n_agents * self.quad.thrust_max_n
        _require(lift > weight, "vehicle.quad.rotor_speed_max_rad_s",
                 f"maximum lift {lift:.2f} N of all agents does not exceed the weight "
                 f"{weight:.2f} N: the vehicle cannot hover")

    @property
    def n_agents(self) -> int:
        return len(self.agents)

    @property
    def total_mass_kg(self) -> float:
        """Eq. 5 (first line) for N agents: ``M = sum m_j + m_p``."""
        return self.n_agents * self.quad.mass_kg + self.payload.mass_kg


#: [m] default spacing of the agents along the beam in ``line_layout``
LINE_SPACING_M = 1.0


def line_layout(n_agents: int, spacing_m: float = LINE_SPACING_M, z_m: float = -0.06
                ) -> tuple[AgentPlacement, ...]:
    """N agents evenly spaced along the beam axis, centred on the payload, zero relative yaw."""
    if n_agents < 2:
        raise VehicleConfigError("vehicle.agent_x_m: at least two agents are needed")
    xs = (np.arange(n_agents) - 0.5 * (n_agents - 1)) * spacing_m
    return tuple(AgentPlacement((float(x), 0.0, z_m)) for x in xs[::-1])
