"""Horizontal reference generator: Paparazzi's ``guidance_h_ref.c``, floating point, explicit dt.

The paper's guidance (Sec. 5, Fig. 2 and 4) is Paparazzi's rotorcraft reference generator.
It turns a horizontal set-point (or a speed set-point) into a smooth reference position,
speed and acceleration in the world NED frame (x north, y east), which the reference PD
(``reference_pd.py``) tracks with speed and acceleration feed-forward.

Two forms of the set-point update, chosen by ``HRefParams.form``:

``"cascade"`` (Paparazzi's current float form, default), per tick on 2-D vectors::

    pos_ref   += speed_ref * dt
    speed_ref += accel_ref * dt
    e      = pos_sp - pos_ref
    v_cmd  = e * omega / (2 zeta);               |v_cmd| <= MAX_SPEED (scaled, direction kept)
    accel_ref = 2 zeta omega (v_cmd - speed_ref); |accel_ref| <= MAX_ACCEL (scaled)

Unsaturated it is ``accel = omega^2 e - 2 zeta omega speed``; the speed saturation gives the
trapezoidal speed profile of long moves.

``"route"`` (the fixed-point form in use around 2017): the same second-order model,
``accel = -2 zeta omega speed - omega^2 (pos_ref - pos_sp)``, then per-axis saturation with
the limits split along the route (the direction to the set-point): ``|accel_x| <= MAX_ACCEL
|cos(route)|``, ``|speed_x| <= MAX_SPEED |cos(route)|`` (sin for y); where the speed is
clipped, an acceleration pushing further out is zeroed.

Speed set-point mode (both forms): ``accel_ref = -(speed_ref - speed_sp) / tau``, with the
speed set-point and the acceleration saturated as vectors.

Plain floats, not numpy: this runs once per control step on 2-vectors, where numpy's per-call
overhead would dominate.
"""

from __future__ import annotations

from dataclasses import dataclass
import math

from coquad_guidance.checks import positive, require

FORMS = ("cascade", "route")


@dataclass(frozen=True)
class HRefParams:
    """Parameters of the horizontal reference generator (Paparazzi defaults).

    Attributes:
        omega_rad_s: [rad/s] natural frequency, 67 deg/s; Paparazzi bounds it to [0.1, 5].
        zeta: [-] damping ratio, 0.85; Paparazzi bounds it to [0.7, 1.2].
        tau_s: [s] time constant of the speed set-point mode.
        max_speed_m_s: [m/s] maximum reference speed (norm in cascade form).
        max_accel_m_s2: [m/s^2] maximum reference acceleration, g tan(30 deg).
        form: ``"cascade"`` (current float form) or ``"route"`` (older per-axis form).
    """

    omega_rad_s: float = math.radians(67.0)
    zeta: float = 0.85
    tau_s: float = 0.5
    max_speed_m_s: float = 5.0
    max_accel_m_s2: float = 5.66
    form: str = "cascade"

    def __post_init__(self) -> None:
        p = "h_ref"
        require(isinstance(self.omega_rad_s, (int, float)) and 0.1 <= self.omega_rad_s <= 5.0,
                f"{p}.omega_rad_s", f"must be in [0.1, 5] rad/s (Paparazzi's bounds), "
                f"got {self.omega_rad_s!r}")
        require(isinstance(self.zeta, (int, float)) and 0.7 <= self.zeta <= 1.2,
                f"{p}.zeta", f"must be in [0.7, 1.2] (Paparazzi's bounds), got {self.zeta!r}")
        positive(self.tau_s, f"{p}.tau_s")
        positive(self.max_speed_m_s, f"{p}.max_speed_m_s")
        positive(self.max_accel_m_s2, f"{p}.max_accel_m_s2")
        require(self.form in FORMS, f"{p}.form", f"must be one of {FORMS}, got {self.form!r}")

    def check_dt(self, dt_s: float) -> None:
        """Explicit-Euler stability: the speed loop gain ``2 zeta omega dt`` must stay < 1."""
        positive(dt_s, "dt_s")
        require(2.0 * self.zeta * self.omega_rad_s * dt_s < 1.0, "control_rate_hz",
                f"too low for the horizontal reference (2 zeta omega dt = "
                f"{2.0 * self.zeta * self.omega_rad_s * dt_s:.3f} must be < 1)")
        require(dt_s < 2.0 * self.tau_s, "h_ref.tau_s", "must be > dt / 2")


class HorizontalRef:
    """State ``pos_ref, speed_ref, accel_ref`` (NED x, y) and its per-tick updates.

    Attributes (read them after an update): ``x_m, y_m`` [m], ``vx_m_s, vy_m_s`` [m/s],
    ``ax_m_s2, ay_m_s2`` [m/s^2].
    """

    def __init__(self, params: HRefParams | None = None) -> None:
        self.params = params if params is not None else HRefParams()
        self.reset(0.0, 0.0)

    def reset(self, x_m: float, y_m: float, vx_m_s: float = 0.0, vy_m_s: float = 0.0) -> None:
        """Start from a measured position and speed (Paparazzi does so on mode entry)."""
        self.x_m, self.y_m = float(x_m), float(y_m)
        self.vx_m_s, self.vy_m_s = float(vx_m_s), float(vy_m_s)
        self.ax_m_s2 = self.ay_m_s2 = 0.0

    def _integrate(self, dt_s: float) -> None:
        self.x_m += self.vx_m_s * dt_s
        self.y_m += self.vy_m_s * dt_s
        self.vx_m_s += self.ax_m_s2 * dt_s
        self.vy_m_s += self.ay_m_s2 * dt_s

    def update_from_pos_sp(self, x_sp_m: float, y_sp_m: float, dt_s: float) -> None:
        """One tick towards the position set-point ``(x_sp_m, y_sp_m)`` [m, NED]."""
        self._integrate(dt_s)
        p = self.params
        if p.form == "cascade":
            self._cascade(x_sp_m, y_sp_m)
        else:
            self._route(x_sp_m, y_sp_m)

    def _cascade(self, x_sp: float, y_sp: float) -> None:
        p = self.params
        k = p.omega_rad_s / (2.0 * p.zeta)
        vcx = (x_sp - self.x_m) * k
        vcy = (y_sp - self.y_m) * k
        n = math.hypot(vcx, vcy)
        if n > p.max_speed_m_s:
            s = p.max_speed_m_s / n
            vcx *= s
            vcy *= s
        kv = 2.0 * p.zeta * p.omega_rad_s
        ax = kv * (vcx - self.vx_m_s)
        ay = kv * (vcy - self.vy_m_s)
        self.ax_m_s2, self.ay_m_s2 = _scale_to(ax, ay, p.max_accel_m_s2)

    def _route(self, x_sp: float, y_sp: float) -> None:
        p = self.params
        ex = self.x_m - x_sp
        ey = self.y_m - y_sp
        w2 = p.omega_rad_s * p.omega_rad_s
        kv = 2.0 * p.zeta * p.omega_rad_s
        ax = -kv * self.vx_m_s - w2 * ex
        ay = -kv * self.vy_m_s - w2 * ey
        route = math.atan2(-ey, -ex)   # direction from the reference to the set-point
        c, s = abs(math.cos(route)), abs(math.sin(route))
        ax = _clip(ax, p.max_accel_m_s2 * c)
        ay = _clip(ay, p.max_accel_m_s2 * s)
        self.vx_m_s, ax = _clip_speed_trim_accel(self.vx_m_s, ax, p.max_speed_m_s * c)
        self.vy_m_s, ay = _clip_speed_trim_accel(self.vy_m_s, ay, p.max_speed_m_s * s)
        self.ax_m_s2, self.ay_m_s2 = ax, ay

    def update_from_speed_sp(self, vx_sp_m_s: float, vy_sp_m_s: float, dt_s: float) -> None:
        """One tick towards the speed set-point [m/s, NED]: ``accel = -(v - v_sp) / tau``."""
        self._integrate(dt_s)
        p = self.params
        vx_sp, vy_sp = _scale_to(vx_sp_m_s, vy_sp_m_s, p.max_speed_m_s)
        ax = -(self.vx_m_s - vx_sp) / p.tau_s
        ay = -(self.vy_m_s - vy_sp) / p.tau_s
        self.ax_m_s2, self.ay_m_s2 = _scale_to(ax, ay, p.max_accel_m_s2)


def _scale_to(x: float, y: float, limit: float) -> tuple[float, float]:
    """Scale the vector (x, y) down to norm ``limit`` if longer (direction kept)."""
    n = math.hypot(x, y)
    if n > limit:
        s = limit / n
        return x * s, y * s
    return x, y


def _clip(v: float, limit: float) -> float:
    return -limit if v < -limit else limit if v > limit else v


def _clip_speed_trim_accel(v: float, a: float, limit: float) -> tuple[float, float]:
    """Paparazzi's ``gh_saturate_ref_speed``: clip the speed, zero an outward acceleration."""
    if v <= -limit:
        return -limit, (0.0 if a < 0.0 else a)
    if v >= limit:
        return limit, (0.0 if a > 0.0 else a)
    return v, a
