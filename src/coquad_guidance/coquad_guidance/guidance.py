"""The guidance core: mission -> reference generators -> reference PD -> attitude reference.

Paper Sec. 5, Fig. 2, 4, 5: per control step, from the measured state,

    mission            horizontal set-point (or trajectory), altitude set-point, heading
    HorizontalRef      pos, speed, accel reference (NED x, y)           h_ref.py
    VerticalRef        z, z rate, z accel reference (NED)               v_ref.py
    ReferencePD        desired roll and pitch (eq. 39-40, errata 13)    reference_pd.py
    AttitudeRef        angle, rate, accel reference (X_d of eq. 34)     att_ref.py

The altitude reference goes straight to the controller; the desired heading is the mission's.
All integration uses the explicit ``dt_s = 1 / control_rate_hz``.

Outputs are two flat arrays owned by ``Guidance`` and overwritten by every ``update``, in the
layouts of ``coquad_model.layout``: ``attitude`` (12,), the attitude reference (``REF_*``),
and ``position`` (13,), the position reference (``POSREF_*``).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from coquad_guidance.att_ref import AttitudeRef, AttRefParams
from coquad_guidance.checks import positive, require
from coquad_guidance.h_ref import HorizontalRef, HRefParams
from coquad_guidance.missions import POSITION, Mission, MissionParams, specs
from coquad_guidance.reference_pd import PdGains, ReferencePD
from coquad_guidance.v_ref import VerticalRef, VRefParams
from coquad_model import layout as ly
from coquad_model.params import DEFAULT_CONTROL_RATE_HZ


@dataclass(frozen=True)
class GuidanceConfig:
    """Everything the guidance needs; each part validates itself."""

    control_rate_hz: float = DEFAULT_CONTROL_RATE_HZ
    h_ref: HRefParams = field(default_factory=HRefParams)
    v_ref: VRefParams = field(default_factory=VRefParams)
    pd: PdGains = field(default_factory=PdGains)
    att_ref: AttRefParams = field(default_factory=AttRefParams)
    mission: MissionParams = field(default_factory=MissionParams)

    def __post_init__(self) -> None:
        positive(self.control_rate_hz, "control_rate_hz")
        dt = self.dt_s
        self.h_ref.check_dt(dt)
        self.v_ref.check_dt(dt)
        self.att_ref.check_dt(dt)
        for s in specs():       # every mission's, flown or not (the mission is fixed)
            if s.peak_speed is not None:
                name, speed = s.peak_speed(self.mission)
                require(speed <= self.h_ref.max_speed_m_s, name,
                        f"must not exceed h_ref.max_speed_m_s = {self.h_ref.max_speed_m_s}")

    @property
    def dt_s(self) -> float:
        return 1.0 / self.control_rate_hz


class Guidance:
    """Ties the mission, the reference generators, the reference PD and the attitude reference
    together. ``update(state, t_s)`` once per control step."""

    def __init__(self, config: GuidanceConfig | None = None) -> None:
        self.config = config if config is not None else GuidanceConfig()
        c = self.config
        self.dt_s = c.dt_s
        self.h_ref = HorizontalRef(c.h_ref)
        self.v_ref = VerticalRef(c.v_ref)
        self.pd = ReferencePD(c.pd)
        self.att_ref = AttitudeRef(c.att_ref)
        self.mission = Mission(c.mission)
        self.attitude = np.zeros(ly.REF_SIZE)
        self.position = np.zeros(ly.POSREF_SIZE)
        self.started = False
        self.t_s = 0.0

    def reconfigure(self, config: GuidanceConfig) -> None:
        """Swap gains and limits in flight, keeping every state (mission and rate unchanged)."""
        require(config.control_rate_hz == self.config.control_rate_hz, "control_rate_hz",
                "cannot change in flight")
        require(config.mission == self.config.mission, "mission",
                "the mission definition cannot change in flight (give a goal instead)")
        self.config = config
        self.h_ref.params = config.h_ref
        self.v_ref.params = config.v_ref
        self.pd.gains = config.pd
        self.att_ref.params = config.att_ref
        self.mission.params = config.mission

    def set_goal(self, x_m: float, y_m: float, z_m: float, yaw_rad: float = 0.0
                 ) -> tuple[bool, str]:
        """New NED set-point while flying; ``(accepted, reason)`` (see ``Mission.set_goal``)."""
        return self.mission.set_goal(x_m, y_m, z_m, yaw_rad)

    @property
    def phase(self) -> str:
        return self.mission.phase

    def update(self, state: np.ndarray, t_s: float) -> tuple[np.ndarray, np.ndarray]:
        """One control step from the measured (15,) state (``coquad_model.layout`` layout; an
        array, or a list of at least its first 9 floats).

        Returns ``(attitude (12,), position (13,))``: this object's arrays, overwritten on the
        next call (copy them to keep them). ``t_s`` [s] is the state's time (kept for logs).
        """
        x, y, z, vx, vy, vz, phi, theta, psi = (state[:9].tolist()
                                                if isinstance(state, np.ndarray) else state[:9])
        dt = self.dt_s
        h, v, pd, att, m = self.h_ref, self.v_ref, self.pd, self.att_ref, self.mission
        if not self.started:
            h.reset(x, y, vx, vy)
            v.reset(z, vz)
            att.reset((phi, theta, psi))
            pd.reset()
            m.start(x, y, z)
            self.started = True
        self.t_s = t_s
        cmd = m.step(dt, x, y, z)
        if cmd.mode == POSITION:
            h.update_from_pos_sp(cmd.x_sp_m, cmd.y_sp_m, dt)
        else:
            # The mission's trajectory is the reference; the generator follows it so that a
            # later set-point starts from where the trajectory was.
            h.x_m, h.y_m, h.vx_m_s, h.vy_m_s = cmd.x_m, cmd.y_m, cmd.vx_m_s, cmd.vy_m_s
            h.ax_m_s2, h.ay_m_s2 = cmd.ax_m_s2, cmd.ay_m_s2
        v.update_from_z_sp(cmd.z_sp_m, dt)
        pd.update(h.x_m, h.y_m, h.vx_m_s, h.vy_m_s, h.ax_m_s2, h.ay_m_s2,
                  x, y, vx, vy, psi, dt, m.airborne)
        att.update(pd.phi_rad, pd.theta_rad, cmd.psi_sp_rad, dt)

        a = self.attitude
        a[ly.REF_EULER] = att.angle_rad
        a[ly.REF_EULER_RATE] = att.rate_rad_s
        a[ly.REF_EULER_ACCEL] = att.accel_rad_s2
        a[ly.REF_Z] = v.z_m
        a[ly.REF_Z_RATE] = v.zd_m_s
        a[ly.REF_Z_ACCEL] = v.zdd_m_s2
        # POSREF_POSITION, _VELOCITY, _ACCEL, _SETPOINT (x, y, z), _YAW
        self.position[:] = (h.x_m, h.y_m, v.z_m, h.vx_m_s, h.vy_m_s, v.zd_m_s, h.ax_m_s2,
                            h.ay_m_s2, v.zdd_m_s2, cmd.x_sp_m, cmd.y_sp_m, cmd.z_sp_m,
                            cmd.psi_sp_rad)
        return a, self.position
