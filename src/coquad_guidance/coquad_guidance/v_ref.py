"""Vertical reference generator: Paparazzi's ``guidance_v_ref.c``, floating point, explicit dt.

State ``z_ref, zd_ref, zdd_ref`` in the world NED frame (z down: altitude 3 m is z = -3).
Altitude set-point mode, per tick::

    z_ref  += zd_ref  * dt
    zd_ref += zdd_ref * dt
    zdd_ref = -2 zeta omega zd_ref + omega^2 (z_sp - z_ref)
    zdd_ref = clamp(zdd_ref, MIN_ZDD, MAX_ZDD)
    if zd_ref <= MIN_ZD: zd_ref = MIN_ZD; if zdd_ref < 0: zdd_ref = 0
    if zd_ref >= MAX_ZD: zd_ref = MAX_ZD; if zdd_ref > 0: zdd_ref = 0

Climb-rate mode: ``zdd_ref = -(zd_ref - zd_sp) / 0.25 s``, the same clamps, and ``z_ref`` kept
within ``MAX_Z_DIFF`` of the measured z. The output goes straight to the controller's altitude
channel (``AttitudeReference.z_ned_m``, ``z_rate_ned_m_s``, ``z_accel_ned_m_s2``).
"""

from __future__ import annotations

from dataclasses import dataclass
import math

from coquad_guidance.checks import GRAVITY_M_S2, finite, positive, require

#: [s] time constant of the climb-rate mode (Paparazzi's ``REF_INV_THAU`` = 1 / 0.25 s).
CLIMB_RATE_TAU_S = 0.25


@dataclass(frozen=True)
class VRefParams:
    """Parameters of the vertical reference generator (Paparazzi defaults, NED signs).

    Attributes:
        omega_rad_s: [rad/s] natural frequency, 100 deg/s.
        zeta: [-] damping ratio.
        min_accel_m_s2: [m/s^2] most negative (upward) zdd, -2 g.
        max_accel_m_s2: [m/s^2] most positive (downward) zdd, +0.8 g: keeps thrust >= 0.2 g.
        min_speed_m_s: [m/s] most negative (climb) zd.
        max_speed_m_s: [m/s] most positive (descent) zd.
        max_z_diff_m: [m] climb-rate mode: |z_ref - z| bound (Paparazzi: 2 m).
    """

    omega_rad_s: float = math.radians(100.0)
    zeta: float = 0.85
    min_accel_m_s2: float = -2.0 * GRAVITY_M_S2
    max_accel_m_s2: float = 0.8 * GRAVITY_M_S2
    min_speed_m_s: float = -3.0
    max_speed_m_s: float = 3.0
    max_z_diff_m: float = 2.0

    def __post_init__(self) -> None:
        p = "v_ref"
        positive(self.omega_rad_s, f"{p}.omega_rad_s")
        positive(self.zeta, f"{p}.zeta")
        require(finite(self.min_accel_m_s2) and self.min_accel_m_s2 < 0.0,
                f"{p}.min_accel_m_s2", "must be < 0 (upward, NED)")
        require(finite(self.max_accel_m_s2) and 0.0 < self.max_accel_m_s2 < GRAVITY_M_S2,
                f"{p}.max_accel_m_s2", "must be in (0, g): a downward reference beyond g "
                "would need negative thrust")
        require(finite(self.min_speed_m_s) and self.min_speed_m_s < 0.0,
                f"{p}.min_speed_m_s", "must be < 0 (climb, NED)")
        require(finite(self.max_speed_m_s) and self.max_speed_m_s > 0.0,
                f"{p}.max_speed_m_s", "must be > 0 (descent, NED)")
        positive(self.max_z_diff_m, f"{p}.max_z_diff_m")

    def check_dt(self, dt_s: float) -> None:
        positive(dt_s, "dt_s")
        require(2.0 * self.zeta * self.omega_rad_s * dt_s < 1.0, "control_rate_hz",
                "too low for the vertical reference (2 zeta omega dt must be < 1)")
        require(dt_s < CLIMB_RATE_TAU_S, "control_rate_hz", "too low for the climb-rate mode")


class VerticalRef:
    """Attributes (read after an update): ``z_m`` [m], ``zd_m_s`` [m/s], ``zdd_m_s2`` [m/s^2],
    all NED (down positive)."""

    def __init__(self, params: VRefParams | None = None) -> None:
        self.params = params if params is not None else VRefParams()
        self.reset(0.0)

    def reset(self, z_m: float, zd_m_s: float = 0.0) -> None:
        """Start from the measured z and z rate (Paparazzi does so on mode entry)."""
        self.z_m = float(z_m)
        self.zd_m_s = float(zd_m_s)
        self.zdd_m_s2 = 0.0

    def update_from_z_sp(self, z_sp_m: float, dt_s: float) -> None:
        """One tick towards the altitude set-point ``z_sp_m`` [m, NED]."""
        self.z_m += self.zd_m_s * dt_s
        self.zd_m_s += self.zdd_m_s2 * dt_s
        p = self.params
        w = p.omega_rad_s
        self._saturate(-2.0 * p.zeta * w * self.zd_m_s + w * w * (z_sp_m - self.z_m))

    def update_from_zd_sp(self, zd_sp_m_s: float, z_meas_m: float, dt_s: float) -> None:
        """One tick of the climb-rate mode towards ``zd_sp_m_s`` [m/s, NED]."""
        self.z_m += self.zd_m_s * dt_s
        self.zd_m_s += self.zdd_m_s2 * dt_s
        self._saturate(-(self.zd_m_s - zd_sp_m_s) / CLIMB_RATE_TAU_S)
        d = self.params.max_z_diff_m
        if self.z_m > z_meas_m + d:
            self.z_m = z_meas_m + d
        elif self.z_m < z_meas_m - d:
            self.z_m = z_meas_m - d

    def _saturate(self, zdd: float) -> None:
        p = self.params
        if zdd < p.min_accel_m_s2:
            zdd = p.min_accel_m_s2
        elif zdd > p.max_accel_m_s2:
            zdd = p.max_accel_m_s2
        if self.zd_m_s <= p.min_speed_m_s:
            self.zd_m_s = p.min_speed_m_s
            if zdd < 0.0:
                zdd = 0.0
        elif self.zd_m_s >= p.max_speed_m_s:
            self.zd_m_s = p.max_speed_m_s
            if zdd > 0.0:
                zdd = 0.0
        self.zdd_m_s2 = zdd
