"""Yaw reaction compensation: the yaw moment set-point that makes the rotors' yaw torque, drag
plus the reaction of spinning them up, the one the controller commands. Pure.

An agent's yaw moment is its rotors' drag torque ``m = d sum_i c_i Omega_i^2`` (eq. 9, 21),
which follows its set-point ``m_c`` through the motors' first-order lag
``m_dot = (m_c - m) / tau`` (``vehicle.quad.motor_time_constant_s``), plus the reaction of
accelerating the rotors, ``-J_r sum_i s_i Omega_dot_i`` (the rotor momentum of eq. 10-11; the
plant integrates it, ``coquad_model.dynamics``). A yaw set-point changes the squared speeds by
``c_i dm / (4 d)``, the speeds by ``c_i dm / (8 d Omega_0)`` about hover (``c_i = -s_i``: the
drag opposes the spin; both from the one spin table, errata 6), so the reaction is
``T_r m_dot``, ``T_r = J_r / (2 d Omega_0)``, with the same sign as the drag (the plant test
checks the sign). The yaw torque is ``m + T_r m_dot``, i.e. ``(1 + T_r s) / (1 + tau s)``
times the set-point. For the default vehicle ``T_r`` = 0.133 s (``J_r`` 6e-5 kg m^2, ``d``
7.5e-7 N m s^2, ``Omega_0`` 300 rad/s), against ``tau`` of a few tens of milliseconds: the fast
part of a yaw command acts ``T_r / tau`` times (15 at 9 ms) harder than the drag the
controller's model (eq. 27) knows, and the Tracking LQR's yaw loop (paper's Q and R) meets a
limit cycle at half the control rate for lags under about 13 ms. (The rotor-inertia
counter-torque in the yaw dynamics: P. Pounds, R. Mahony, P. Corke, "Modelling and control
of a large quadrotor robot", Control Engineering Practice 18(7), 2010.)

Exact per control period (the set-point is held over ``dt``): with ``a = exp(-dt / tau)`` the
yaw impulse of period k is ``int (m + T_r m_dot) dt = m_c dt + beta (m_k - m_c)``,
``beta = (1 - a)(tau - T_r)``. The set-point that delivers the commanded impulse ``U dt`` is

    m_c = (U dt - beta m_k) / (dt - beta),        m_k+1 = a m_k + (1 - a) m_c

(``m_k``: the drag moment of the model, advanced with the set-point sent). For ``T_r > tau``
(``beta < 0``) ``m_c`` is a positive blend of ``U`` and ``m_k``, the internal pole
``(a dt - beta) / (dt - beta)`` lies in [0, 1), and a constant ``U`` gives ``m_c = m = U``.
The linearisation is about hover; a plant with no motor lag (``tau = 0``: the paper's model,
the rotor speeds jump and no reaction is simulated) needs none, and the compensator is off.
"""

from __future__ import annotations

import math


def reaction_time_constant_s(rotor_inertia_kg_m2: float, drag_coeff_nm_s2: float,
                             hover_speed_rad_s: float) -> float:
    """``T_r = J_r / (2 d Omega_0)`` [s] (module docstring)."""
    return rotor_inertia_kg_m2 / (2.0 * drag_coeff_nm_s2 * hover_speed_rad_s)


class YawReactionCompensator:
    """The system's yaw moment set-point from the commanded yaw moment (the law of the module
    docstring; one internal drag-moment state: every agent has the same rotors, the allocation
    is linear in the yaw moment, and ``Omega_0`` is the hover speed of the mean agent thrust;
    agents carrying unequal shares, a payload CG off-centre, differ from it by the square root
    of their share)."""

    def __init__(self, reaction_time_constant_s: float, motor_time_constant_s: float,
                 dt_s: float) -> None:
        if not (math.isfinite(reaction_time_constant_s) and reaction_time_constant_s >= 0
                and math.isfinite(motor_time_constant_s) and motor_time_constant_s > 0
                and math.isfinite(dt_s) and dt_s > 0):
            raise ValueError("yaw reaction compensation: needs T_r >= 0, tau > 0 and dt > 0, "
                             f"got {reaction_time_constant_s}, {motor_time_constant_s}, {dt_s}")
        self.t_r, self.tau, self.dt = (float(reaction_time_constant_s),
                                       float(motor_time_constant_s), float(dt_s))
        self.a = math.exp(-self.dt / self.tau)
        # 1 - a < dt / tau, so beta < dt for any T_r >= 0: the inverse is always bounded
        self.beta = (1.0 - self.a) * (self.tau - self.t_r)
        self.m = 0.0

    @property
    def pole(self) -> float:
        """The internal model's pole ``(a dt - beta) / (dt - beta)``."""
        return (self.a * self.dt - self.beta) / (self.dt - self.beta)

    def set_point(self, commanded_nm: float) -> float:
        """The yaw moment set-point [N m] that delivers ``commanded_nm`` over this period."""
        return (commanded_nm * self.dt - self.beta * self.m) / (self.dt - self.beta)

    def sent(self, set_point_nm: float) -> None:
        """Advance the model with the set-point really sent (after any saturation)."""
        self.m = self.a * self.m + (1.0 - self.a) * set_point_nm
