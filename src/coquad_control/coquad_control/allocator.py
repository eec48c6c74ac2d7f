"""Control allocation: system command ``U`` -> one 4-vector per agent (eq. 17-18; errata 9-11).

``U = A u`` (eq. 14, ``coquad_model`` mixing, NED/FRD) with ``u = (u_1, ..., u_N)``,
``u_j = (T_j, Mx_j, My_j, Mz_j)`` in agent j's frame. Eq. 17-18 is ``u = D U`` with ``D`` the
weighted minimum-norm right-inverse of ``A`` for one special layout (errata 9). Here:

* ``mode: weighted`` (default): ``D = W^-1 A^T (A W^-1 A^T)^-1`` for any N and placement,
  ``W = blockdiag_j(w_F, w_M, w_M, w_M)``; only the ratio ``w_M / w_F`` (the paper's
  ``omega_Mxy / omega_F``) matters. The yaw moment appears only in ``U_Mz = sum Mz_j`` and no
  agent force contributes to it, so the z weight of ``W`` does not change ``D``.
* ``mode: paper``: eq. 17 in closed form with the signs corrected for NED/FRD (errata 7, 9) and
  the thrust split by mass share with the payload share ``m_pj`` from the lever rule about the
  payload CG (errata 10). Valid for exactly two agents on the body x axis, balanced about the
  CG; any other layout is refused with the reason.

Default ratio from equal rotor effort: minimising ``sum Omega_i^2`` squared over the rotors of
all agents is the weighted problem with ``W_j = (G G^T)^-1``; for the cross layout
``G G^T = diag(4 b^2, 2 l^2 b^2, 2 l^2 b^2, 4 d^2)``, so ``w_M / w_F = 2 / l^2``
(37.8 for l = 0.23 m): an agent's own moment is worth a lever arm of ``l / sqrt(2)``.

Saturation (errata 11): every rotor's ``Omega^2 = G^-1 u_j`` must lie in
``[Omega_min^2, Omega_max^2]``. The command is split into its thrust, roll/pitch and yaw parts;
when infeasible, the yaw part is scaled by the largest feasible factor in [0, 1] (exact, from the
linear constraints), then the roll/pitch part, and as a last resort the rotor speeds are
clipped (thrust). Priorities: thrust and roll/pitch before yaw.

Constrained allocation (``allocation_qp.py``): one QP over every rotor's limits, lexicographic
priorities when the command is unattainable (roll/pitch, then thrust, then yaw). It is used
whenever a rotor is below full effectiveness (``set_effectiveness``; the weighted objective of
eq. 17, also in ``mode: paper``), and for a saturated healthy command with
``desaturation: priorities``. A healthy command within the limits is always the right-inverse's
answer above, bit for bit; ``capability()`` says what the working rotors can still do
(``capability.py``).

Yaw reaction (``yaw_reaction_compensation``, on by default; acts only when the vehicle's motors
lag, ``vehicle.quad.motor_time_constant_s > 0``, and its rotors have inertia): the system yaw
moment is replaced by the set-point that makes drag plus the rotors' spin-up reaction deliver
it over the period (``yaw_reaction.py``); the model follows the yaw part really sent.
"""

from __future__ import annotations

from dataclasses import dataclass, field
import math

import numpy as np

from coquad_control.allocation_qp import LEVELS, PrioritizedAllocation, check_effectiveness
from coquad_control.capability import Capability, capability
from coquad_control.yaw_reaction import YawReactionCompensator, reaction_time_constant_s
from coquad_model.agent_health import healthy
from coquad_model.model import VehicleModel
from coquad_model.params import DEFAULT_CONTROL_RATE_HZ

MODES = ("weighted", "paper")
#: what a saturated command of a healthy vehicle gets: the scaling (yaw, then roll/pitch,
#: then clipping) or the constrained allocation with priorities (allocation_qp.py)
DESATURATIONS = ("scaling", "priorities")


class AllocationError(ValueError):
    """An allocator setting is invalid for this vehicle; the message names the parameter."""


def equal_effort_ratio(arm_length_m: float) -> float:
    """``w_M / w_F = 2 / l^2``: the ratio that minimises the sum of squared rotor thrusts."""
    return 2.0 / arm_length_m**2


def weighted_right_inverse(a: np.ndarray, ratio: float) -> np.ndarray:
    """``D = W^-1 A^T (A W^-1 A^T)^-1`` (errata 9), ``W = blockdiag(1, r, r, r)``; (4N, 4).

    The general form of eq. 17's columns, so that ``u = D U`` is eq. 18 for any layout.
    """
    if not (math.isfinite(ratio) and ratio > 0.0):
        raise AllocationError(f"moment_force_weight_ratio: must be > 0, got {ratio}")
    n = a.shape[1] // 4
    w_inv = np.tile([1.0, 1.0 / ratio, 1.0 / ratio, 1.0 / ratio], n)
    awa = (a * w_inv) @ a.T
    return (w_inv[:, None] * a.T) @ np.linalg.inv(awa)


def paper_thrust_share(model: VehicleModel) -> np.ndarray:
    """Eq. 17's ``u_F`` (errata 10): ``(m_j + m_pj) / M`` per agent, (N,).

    ``m_pj = m_p |x_other - x_p| / |x_1 - x_2|`` is the lever rule about the payload CG ``x_p``
    (eq. 17 prints ``m_p (1 - |x_j / (x_1 - x_2)|)``, the same only for ``x_p = 0``).
    Two agents on the x axis with the payload CG between them.
    """
    v = model.vehicle
    if v.n_agents != 2:
        raise AllocationError(f"mode: 'paper' is eq. 17 for 2 agents, this vehicle has "
                              f"{v.n_agents}; use mode 'weighted'")
    x1, x2 = (float(p[0]) for p in model.mass.agent_positions_m)
    xp = float(model.mass.payload_position_m[0])
    span = abs(x1 - x2)
    if span == 0.0 or not min(x1, x2) <= xp <= max(x1, x2):
        raise AllocationError("mode: 'paper' needs the payload CG between the two agents")
    m, mp, total = v.quad.mass_kg, v.payload.mass_kg, model.mass.mass_kg
    mp1, mp2 = mp * abs(x2 - xp) / span, mp * abs(x1 - xp) / span
    return np.array([(m + mp1) / total, (m + mp2) / total])


def paper_closed_form(model: VehicleModel, ratio: float) -> np.ndarray:
    """Eq. 17-18 with corrected signs (errata 7, 9, 10): ``D_paper`` of shape (8, 4).

    Columns ``u_F, u_Mx, u_My, u_Mz``; agent j's block is ``(T, Mx, My, Mz)``:
    ``u_Mx_j = (-r y_j, c psi_j, -s psi_j, 0) / (r sum y^2 + 2)``,
    ``u_My_j = (+r x_j, s psi_j, c psi_j, 0) / (r sum x^2 + 2)``, ``u_Mz_j = (0, 0, 0, 1/2)``,
    with positions about the system CG. Raises ``AllocationError`` when the layout is not the
    one eq. 17 is exact for (the closed form would not be a right-inverse of the mixing).
    """
    share = paper_thrust_share(model)
    pos = model.mass.agent_positions_m
    if np.any(np.abs(pos[:, 1]) > 1e-9):
        raise AllocationError("mode: 'paper' needs both agents on the body x axis "
                              "(vehicle.agent_y_m = 0); use mode 'weighted'")
    yaws = [a.yaw_rad for a in model.vehicle.agents]
    sx, sy = float(np.sum(pos[:, 0]**2)), float(np.sum(pos[:, 1]**2))
    d = np.zeros((8, 4))
    for j in range(2):
        x, y = pos[j, 0], pos[j, 1]
        c, s = math.cos(yaws[j]), math.sin(yaws[j])
        d[4 * j, 0] = share[j]
        d[4 * j: 4 * j + 4, 1] = np.array([-ratio * y, c, -s, 0.0]) / (ratio * sy + 2.0)
        d[4 * j: 4 * j + 4, 2] = np.array([ratio * x, s, c, 0.0]) / (ratio * sx + 2.0)
        d[4 * j + 3, 3] = 0.5
    residual = np.abs(model.mixing @ d - np.eye(4)).max()
    if residual > 1e-9:
        raise AllocationError(
            f"mode: eq. 17 is not a right-inverse for this layout (|A D - I| = {residual:.3g}: "
            f"agents not balanced about the CG, x_1 + x_2 = {pos[0, 0] + pos[1, 0]:.4g} m); "
            "use mode 'weighted'")
    return d


def feasible_scale(base: np.ndarray, direction: np.ndarray, lo: float, hi: float) -> float:
    """Largest ``s`` in [0, 1] with ``lo <= base + s direction <= hi`` elementwise.

    Returns ``-1.0`` if ``base`` itself is infeasible (no ``s`` works). Exact: each constraint
    bounds ``s`` by ``(hi - base) / direction`` or ``(lo - base) / direction``.
    """
    # plain floats: for 4N <= a few dozen rotors this is several times faster than numpy
    # (no temporaries, no errstate context) and it runs twice per control step
    b = base.tolist() if isinstance(base, np.ndarray) else [float(v) for v in base]
    d = direction.tolist() if isinstance(direction, np.ndarray) else [float(v) for v in direction]
    if min(b) < lo - 1e-9 * hi or max(b) > hi * (1.0 + 1e-12):
        return -1.0
    s = 1.0
    for bi, di in zip(b, d):
        if di > 0.0:
            v = (hi - bi) / di
        elif di < 0.0:
            v = (lo - bi) / di
        else:
            continue
        if v < s:
            s = v
    return max(s, 0.0)


@dataclass(frozen=True)
class AllocatorConfig:
    """Allocator settings. ``moment_force_weight_ratio <= 0`` means ``2 / l^2`` (equal effort);
    ``dt_s`` is the control period (the yaw reaction compensation's)."""

    mode: str = "weighted"
    moment_force_weight_ratio: float = 0.0
    yaw_reaction_compensation: bool = True
    dt_s: float = 1.0 / DEFAULT_CONTROL_RATE_HZ
    desaturation: str = "scaling"

    def __post_init__(self) -> None:
        if self.mode not in MODES:
            raise AllocationError(f"mode: must be one of {MODES}, got {self.mode!r}")
        if self.desaturation not in DESATURATIONS:
            raise AllocationError(f"desaturation: must be one of {DESATURATIONS}, got "
                                  f"{self.desaturation!r}")
        if not math.isfinite(self.moment_force_weight_ratio):
            raise AllocationError("moment_force_weight_ratio: must be finite")
        if not isinstance(self.yaw_reaction_compensation, bool):
            raise AllocationError("yaw_reaction_compensation: must be a bool")
        if not (math.isfinite(self.dt_s) and self.dt_s > 0):
            raise AllocationError(f"control period: must be > 0, got {self.dt_s}")


@dataclass
class AllocationResult:
    """Output of one allocation (arrays reused between calls by ``Allocator``).

    Attributes:
        u: (N, 4) agent commands ``(T, Mx, My, Mz)``, agent frames.
        saturated: (N,) bool, True where agent j's command differs from the unconstrained one.
        yaw_scale, roll_pitch_scale: factors applied to those parts (1.0 = not reduced; for
            the constrained allocation, the achieved part projected on the commanded one).
        thrust_clipped: True if the thrust was not delivered (clipped, or cut by priority).
        wrench: (4,) the system wrench ``(U_F, U_Mx, U_My, U_Mz)`` the rotor speeds make with
            the current effectiveness (eq. 14, 21; the command itself when nothing saturates).
        cut: the priority levels not delivered, highest first (``allocation_qp.LEVELS``).
    """

    u: np.ndarray
    saturated: np.ndarray
    yaw_scale: float = 1.0
    roll_pitch_scale: float = 1.0
    thrust_clipped: bool = False
    wrench: np.ndarray = field(default_factory=lambda: np.zeros(4))
    cut: tuple[str, ...] = ()

    @property
    def any_saturated(self) -> bool:
        return bool(self.saturated.any())


class Allocator:
    """``u = D U`` (eq. 18) with per-agent rotor limits (errata 11; see module docstring).

    Precomputes ``D`` and, per column, the squared rotor speeds it produces, so one allocation
    is three (4N,)-vector combinations and a few bounds; the constrained allocation is built
    once per effectiveness change (``set_effectiveness``) and only then.
    """

    def __init__(self, model: VehicleModel, config: AllocatorConfig = AllocatorConfig()) -> None:
        self.model, self.config = model, config
        self.n_agents = model.n_agents
        q = model.vehicle.quad
        self.ratio = (config.moment_force_weight_ratio if config.moment_force_weight_ratio > 0
                      else equal_effort_ratio(q.arm_length_m))
        if config.mode == "paper":
            self.d = paper_closed_form(model, self.ratio)
        else:
            self.d = weighted_right_inverse(model.mixing, self.ratio)
        n = self.n_agents
        g_inv = model.rotor_matrix_inv
        # rotor-speed-squared response of every rotor to each column of D: (4N, 4)
        self._w2 = np.vstack([g_inv @ self.d[4 * j: 4 * j + 4] for j in range(n)])
        self._lo = q.rotor_speed_min_rad_s**2
        self._hi = q.rotor_speed_max_rad_s**2
        self._g = model.rotor_matrix
        self._u = np.zeros((n, 4))
        self._u_free = np.zeros((n, 4))
        self._sat = np.zeros(n, bool)
        self._wrench = np.zeros(4)
        self.result = AllocationResult(self._u, self._sat, wrench=self._wrench)
        self.yaw_compensator = None
        if (config.yaw_reaction_compensation and q.motor_time_constant_s > 0
                and q.rotor_inertia_kg_m2 > 0):
            hover_rad_s = math.sqrt(model.weight_n / (4 * n * q.thrust_coeff_n_s2))
            self.yaw_compensator = YawReactionCompensator(
                reaction_time_constant_s(q.rotor_inertia_kg_m2, q.drag_coeff_nm_s2, hover_rad_s),
                q.motor_time_constant_s, config.dt_s)
        self._c = np.zeros(4)
        self._eff = healthy(n)
        self._healthy = True
        self._capability: Capability | None = None
        self._constrained = (PrioritizedAllocation(model, self.ratio, self._eff)
                             if config.desaturation == "priorities" else None)
        self._set_free_map()

    @property
    def squared_speed_response(self) -> np.ndarray:
        """(4N, 4) squared rotor speeds [rad^2/s^2] per unit of each system command component
        ``(U_F, U_Mx, U_My, U_Mz)``: ``G^-1`` applied to each agent's block of ``D`` (a copy)."""
        return self._w2.copy()

    @property
    def thrust_max_n(self) -> float:
        """[N] largest system thrust (all rotors at maximum speed)."""
        return self.n_agents * self.model.vehicle.quad.thrust_max_n

    def describe(self) -> str:
        """One line for the node's log: mode, agents, weight ratio, ``D``."""
        return (f"allocator {self.config.mode} ({self.config.desaturation} when saturated), "
                f"{self.n_agents} agents, w_M/w_F = {self.ratio:.4g}, "
                f"D = {np.round(self.d, 4).tolist()}")

    @property
    def effectiveness(self) -> np.ndarray:
        """(N, 4) rotor effectiveness in use (a copy; ``coquad_model.agent_health``)."""
        return self._eff.copy()

    def set_effectiveness(self, eff: np.ndarray) -> None:
        """Use rotor effectiveness ``eff`` (N, 4) in [0, 1] from the next allocation on.

        Rebuilds the constrained allocation only when ``eff`` changed; all ones is the healthy
        vehicle again. Raises ``ValueError`` (shape, range) and keeps the old one.
        """
        eff = check_effectiveness(eff, self.n_agents)
        if np.array_equal(eff, self._eff):
            return
        is_healthy = bool(eff.min() == 1.0)
        constrained = (PrioritizedAllocation(self.model, self.ratio, eff)
                       if not is_healthy or self.config.desaturation == "priorities" else None)
        self._eff, self._healthy, self._constrained = eff, is_healthy, constrained
        self._capability = None
        self._set_free_map()

    def _set_free_map(self) -> None:
        """``u_free = F U`` (4N, 4): the constrained allocation's right-inverse in agent
        commands (what ``saturated`` compares with)."""
        self._free_u = None if self._constrained is None else np.kron(
            np.eye(self.n_agents), self._g) @ self._constrained.unconstrained_map

    def capability(self) -> Capability:
        """What the working rotors can do (``capability.py``), once per effectiveness."""
        if self._capability is None:
            self._capability = capability(self.model, self._eff)
        return self._capability

    def unconstrained(self, command: np.ndarray) -> np.ndarray:
        """``D @ U`` reshaped to (N, 4): eq. 18 without limits."""
        return (self.d @ np.asarray(command, float)).reshape(self.n_agents, 4)

    def allocate(self, command: np.ndarray) -> AllocationResult:
        """Allocate ``U = (U_F, U_Mx, U_My, U_Mz)`` by eq. 18 within the rotor limits (the
        saturation of errata 11: scaling or the constrained allocation, see module).

        Returns the reused ``AllocationResult`` (copy it to keep it). Non-finite input raises
        ``ValueError``: the caller decides what to do (never mix NaN into rotor commands).
        """
        c = np.asarray(command, float)
        if not all(map(math.isfinite, c.tolist())):
            raise ValueError(f"system command is not finite: {c.tolist()}")
        comp = self.yaw_compensator
        if comp is not None:
            c = self._c
            c[:] = command
            c[3] = comp.set_point(float(c[3]))
        res = self.result
        res.yaw_scale = res.roll_pitch_scale = 1.0
        res.thrust_clipped = False
        res.cut = ()
        if not self._healthy:
            return self._allocate_constrained(c, comp)
        w2 = self._w2
        base = w2[:, 0] * c[0]
        rp = w2[:, 1] * c[1] + w2[:, 2] * c[2]
        yaw = w2[:, 3] * c[3]
        lo, hi = self._lo, self._hi
        s_yaw = feasible_scale(base + rp, yaw, lo, hi)
        if s_yaw < 1.0 and self._constrained is not None:
            return self._allocate_constrained(c, comp)
        if s_yaw >= 0.0:
            omega2 = base + rp + s_yaw * yaw
            res.yaw_scale = s_yaw
        else:
            res.yaw_scale = 0.0
            s_rp = feasible_scale(base, rp, lo, hi)
            if s_rp >= 0.0:
                omega2 = base + s_rp * rp
                res.roll_pitch_scale = s_rp
            else:
                res.roll_pitch_scale = 0.0
                omega2 = np.clip(base, lo, hi)
                res.thrust_clipped = True
        if comp is not None:
            comp.sent(res.yaw_scale * float(c[3]))
        u = self._u
        u[:] = (omega2.reshape(self.n_agents, 4) @ self._g.T)
        if res.yaw_scale == 1.0 and res.roll_pitch_scale == 1.0 and not res.thrust_clipped:
            self._sat[:] = False
            self._wrench[:] = c          # A D = I: the command itself
        else:
            self._u_free[:] = self.unconstrained(c)
            np.greater(np.abs(u - self._u_free).max(axis=1),
                       1e-9 * max(1.0, float(np.abs(self._u_free).max())), out=self._sat)
            self._wrench[:] = self.model.mixing @ u.ravel()
            res.cut = tuple(name for (name, _), reduced in zip(LEVELS, (
                res.roll_pitch_scale < 1.0 and (c[1] != 0.0 or c[2] != 0.0),
                res.thrust_clipped, res.yaw_scale < 1.0 and c[3] != 0.0)) if reduced)
        return res

    def _allocate_constrained(self, c: np.ndarray, comp) -> AllocationResult:
        """The constrained allocation of ``c`` (allocation_qp.py) into ``self.result``."""
        res = self.result
        x, wrench, cut = self._constrained.solve(c)
        u = self._u
        np.matmul(x.reshape(self.n_agents, 4), self._g.T, out=u)
        self._wrench[:] = wrench
        if cut:
            res.cut = cut
            res.thrust_clipped = "thrust" in cut
            if "roll_pitch" in cut:
                norm2 = float(c[1]**2 + c[2]**2)
                res.roll_pitch_scale = (min(1.0, max(0.0, float(wrench[1:3] @ c[1:3]) / norm2))
                                        if norm2 > 0.0 else 1.0)
            if "yaw" in cut:
                res.yaw_scale = (min(1.0, max(0.0, float(wrench[3]) / float(c[3])))
                                 if c[3] != 0.0 else 1.0)
        if comp is not None:
            comp.sent(float(wrench[3]))
        free = self._u_free
        np.matmul(self._free_u, c, out=free.reshape(-1))
        np.greater(np.abs(u - free).max(axis=1), 1e-9 * max(1.0, float(np.abs(free).max())),
                   out=self._sat)
        return res
