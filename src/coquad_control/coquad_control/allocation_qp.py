"""Constrained allocation over every rotor's limits, with PX4-like priorities (a QP per period).

Decision variable: the squared speeds ``x`` (4N,) of all rotors, agent-major, rotors in the
``QuadrotorSpec`` order. With the rotor matrix ``G`` (eq. 21), the system mixing ``A`` (eq. 14)
and the effectiveness ``e`` ((N, 4), ``coquad_model.agent_health``) the system wrench is

    U = K x,    K = A blockdiag(G) diag(e)                    (4, 4N)

and every rotor is bounded, ``Omega_min^2 <= x_i <= Omega_max^2``, ``x_i = 0`` where ``e_i = 0``
(a failed rotor is not a variable at all: it gets exactly zero).

Nominal problem, the constrained linear allocation as a QP (Johansen and Fossen, "Control
allocation - A survey", Automatica 49(5), 2013; Haerkegaard, "Efficient active set algorithms for
solving constrained least squares problems in aircraft control allocation", IEEE CDC 2002):

    min x' H x   s.t.   K x = U,  lo <= x <= hi,    H = blockdiag(G' W G),  W = diag(1, r, r, r)

With ``u_j = G x_j`` the cost is ``sum_j u_j' W u_j``, the weighted norm of eq. 17-18, so without
a fault and without an active bound the answer is the weighted right-inverse's ``D U``
(errata 9) exactly.

An unattainable ``U``: lexicographic priorities, the order PX4's sequential desaturation keeps
(``ControlAllocationSequentialDesaturation``, airmode off: roll/pitch kept at the cost of
thrust, yaw given up first). Level by level, the higher levels held at what they achieved:

    v_l = K_l argmin { |S_l (K_l x - U_l)|^2 :  K_h x = v_h (h above l),  lo <= x <= hi }

roll/pitch first with ``S = diag(1/I_x, 1/I_y)`` (the error in angular acceleration), then
thrust, then yaw; last the least-effort ``x`` with ``K x = v`` (Haerkegaard's sequential least
squares with the priorities split over the rows). Each ``v_l`` is unique (the objective is
strictly convex in ``K_l x`` over a convex set), whichever minimiser a solver returns.

Solver: DAQP (Arnstroem, Bemporad, Axehill, "A dual active-set solver for embedded quadratic
programming using recursive LDL' updates", IEEE TAC 67(8), 2022), with its proximal-point
iterations for the levels' semidefinite Hessians (same authors, IEEE Control Systems Letters 6,
2022); one workspace per problem structure, updated each period (warm start: the previous
period's working set). Chosen by measurement: ``bench/allocation.py``,
``docs/decisions/0011-allocation-solver.md``. Scaling: variables in units of ``Omega_max^2``,
each row of ``K`` by its largest entry, so the solver's tolerances are relative.
"""

from __future__ import annotations

from collections.abc import Callable

import daqp
import numpy as np

from coquad_model.agent_health import ROTORS_PER_AGENT
from coquad_model.model import VehicleModel

#: priority levels, highest first: (name, rows of U = (U_F, U_Mx, U_My, U_Mz))
LEVELS: tuple[tuple[str, tuple[int, ...]], ...] = (
    ("roll_pitch", (1, 2)), ("thrust", (0,)), ("yaw", (3,)))
#: a level is cut when its error exceeds this fraction of one rotor's largest contribution
CUT_TOL = 1e-7
#: DAQP settings: constraint violations accepted, relative to Omega_max^2 and a row's scale,
#: and the proximal-point iterations' fixed-point tolerance (the default 1e-6 leaves errors of
#: ~1e-5 in a level's achieved value; 1e-12 costs no measurable time)
DAQP_SETTINGS = {"primal_tol": 1e-9, "eta_prox": 1e-12}
#: a level's Hessian is singular: forced proximal regularisation (DAQP's automatic one,
#: eps_prox < 0, reports some feasible levels infeasible; bench/allocation.py)
DAQP_LEVEL_SETTINGS = {**DAQP_SETTINGS, "eps_prox": 1e-2}
_EQUALITY = 5      # DAQP sense: active + immutable


def check_effectiveness(eff, n_agents: int) -> np.ndarray:
    """``eff`` as a float (N, 4) array in [0, 1]; ``ValueError`` naming what is wrong."""
    a = np.array(eff, dtype=float)
    if a.shape != (n_agents, ROTORS_PER_AGENT):
        raise ValueError(f"effectiveness: shape (agents, rotors) = ({n_agents}, "
                         f"{ROTORS_PER_AGENT}) expected, got {a.shape}")
    if not np.all(np.isfinite(a)) or a.min() < 0.0 or a.max() > 1.0:
        bad = [(j + 1, i + 1, float(a[j, i])) for j, i in zip(*np.nonzero(
            ~(np.isfinite(a) & (a >= 0.0) & (a <= 1.0))))]
        raise ValueError(f"effectiveness: each value in [0, 1] (agent, rotor, value): {bad}")
    return a


def effectiveness_map(model: VehicleModel, eff: np.ndarray) -> np.ndarray:
    """``K = A blockdiag(G) diag(e)`` (4, 4N): squared rotor speeds -> system wrench
    (``A`` the mixing of eq. 14 in NED/FRD, errata 7; ``G`` the rotor matrix of eq. 21)."""
    g = model.rotor_matrix
    blocks = [model.mixing[:, 4 * j: 4 * j + 4] @ g for j in range(model.n_agents)]
    return np.hstack(blocks) * np.asarray(eff, float).ravel()


def effort_matrix(model: VehicleModel, ratio: float) -> np.ndarray:
    """``H = blockdiag(G' W G)``, ``W = diag(1, r, r, r)`` (4N, 4N): eq. 17's weighted norm."""
    g = model.rotor_matrix
    block = g.T @ np.diag([1.0, ratio, ratio, ratio]) @ g
    return np.kron(np.eye(model.n_agents), block)


class DaqpQp:
    """``min 1/2 z'Pz + q'z  s.t.  a z = b,  lb <= z <= ub``: one DAQP workspace, re-solved with
    new ``q`` and ``b`` (DAQP starts from the working set of its previous solve)."""

    def __init__(self, p: np.ndarray, a: np.ndarray, lb: np.ndarray, ub: np.ndarray,
                 singular: bool = False) -> None:
        n, m = p.shape[0], a.shape[0]
        self._n = n
        # DAQP reads these buffers: they live as long as the workspace
        self._p, self._a = np.ascontiguousarray(p), np.ascontiguousarray(a.reshape(m, n))
        self._upper = np.concatenate([ub, np.zeros(m)])
        self._lower = np.concatenate([lb, np.zeros(m)])
        self._sense = np.zeros(n + m, np.intc)
        self._sense[n:] = _EQUALITY
        self._model = daqp.Model()
        self._model.settings = DAQP_LEVEL_SETTINGS if singular else DAQP_SETTINGS
        flag, _ = self._model.setup(self._p, np.zeros(n), self._a, self._upper, self._lower,
                                    self._sense)
        if flag < 0:
            raise ValueError(f"DAQP setup failed (exit flag {flag})")

    def solve(self, q: np.ndarray | None, b: np.ndarray) -> np.ndarray | None:
        """The minimiser (``q`` None: unchanged), or None if infeasible (or the solver failed)."""
        self._upper[self._n:] = b
        self._lower[self._n:] = b
        self._model.update(f=q, bupper=self._upper, blower=self._lower)
        z, _, flag, _ = self._model.solve()
        return z if flag > 0 else None


#: ``make_qp(P, a, lb, ub, singular)`` -> an object with ``solve(q, b) -> z | None``
#: (``DaqpQp``'s shape); ``singular``: ``P`` is only semidefinite (a level)
QpFactory = Callable[[np.ndarray, np.ndarray, np.ndarray, np.ndarray, bool], DaqpQp]


class PrioritizedAllocation:
    """The problem of the module docstring for one effectiveness, solved each period.

    Built once per effectiveness change (the QP workspaces, the scaling); ``solve(U)`` is the
    per-period work: one QP when ``U`` is attainable, two in a run of yaw saturation, at most
    seven (``solve``). Without any working rotor every rotor gets zero.
    """

    def __init__(self, model: VehicleModel, ratio: float, eff: np.ndarray,
                 make_qp: QpFactory = DaqpQp) -> None:
        q = model.vehicle.quad
        eff = check_effectiveness(eff, model.n_agents)
        self.n_rotors = 4 * model.n_agents
        self.k = effectiveness_map(model, eff)
        self.active = np.flatnonzero(eff.ravel() > 0.0)
        self.x_scale = q.rotor_speed_max_rad_s**2
        n = len(self.active)
        self.lb = np.full(n, q.rotor_speed_min_rad_s**2 / self.x_scale)
        self.ub = np.ones(n)
        k = self.k[:, self.active] * self.x_scale
        scale = np.abs(k).max(axis=1) if n else np.ones(4)
        self.row_scale = np.where(scale > 0.0, scale, 1.0)
        self.k_hat = k / self.row_scale[:, None]
        h = effort_matrix(model, ratio)[np.ix_(self.active, self.active)] * self.x_scale**2
        self.h_hat = h / h.diagonal().max() if n else h
        inertia = model.principal_inertia_kg_m2
        s = (self.row_scale[1:3] / inertia[:2])**2
        self._s_rp = s / s.max()
        # the right-inverse of this effectiveness without bounds: x = D_hat U_hat
        h_inv = np.linalg.inv(self.h_hat) if n else self.h_hat
        self.d_hat = h_inv @ self.k_hat.T @ np.linalg.pinv(self.k_hat @ h_inv @ self.k_hat.T)
        self._start = len(LEVELS)     # the first level solved next period (solve)
        if not n:
            return
        self._nominal = make_qp(self.h_hat, self.k_hat, self.lb, self.ub, False)
        # per level: its rows, the higher levels' rows, q = q_map @ U_hat (the gradient of
        # 1/2 |S (K_l z - U_l)|^2 at z = 0), its QP
        self._levels = []
        fixed = np.zeros(0, int)
        for _, rows in LEVELS:
            rows = np.array(rows)
            kr = self.k_hat[rows]
            weight = self._s_rp if len(rows) == 2 else np.ones(1)
            q_map = np.zeros((n, 4))
            q_map[:, rows] = -(kr.T * weight)
            self._levels.append((rows, fixed, kr, q_map, make_qp(
                (kr.T * weight) @ kr, self.k_hat[fixed], self.lb, self.ub, True)))
            fixed = np.r_[fixed, rows]

    def solve(self, command: np.ndarray) -> tuple[np.ndarray, np.ndarray, tuple[str, ...]]:
        """``(x, K x, cut)``: squared rotor speeds (4N,), the wrench they make, the levels cut.

        Saturation comes in runs: a period starts at the highest level the previous one cut,
        the levels above held at their commanded values (the lexicographic answer whenever
        those are attainable together, as its first QP says); if not, from roll/pitch.
        """
        u_hat = np.asarray(command, float) / self.row_scale
        if not len(self.active):
            return np.zeros(self.n_rotors), np.zeros(4), tuple(
                name for name, rows in LEVELS if np.any(u_hat[list(rows)] != 0.0))
        z, cut = self._from_level(self._start, u_hat)
        if z is None:
            z, cut = self._from_level(0, u_hat)
        self._start = min((i for i, (name, _) in enumerate(LEVELS) if name in cut),
                          default=len(LEVELS))
        x = np.zeros(self.n_rotors)
        x[self.active] = self._clip(z) * self.x_scale
        return x, self.k @ x, cut

    @property
    def unconstrained_map(self) -> np.ndarray:
        """(4N, 4): ``x = M U``, the least-effort ``x`` with ``K x = U`` (least squares if no
        ``x`` does), without bounds: this effectiveness's right-inverse."""
        m = np.zeros((self.n_rotors, 4))
        m[self.active] = self.d_hat / self.row_scale * self.x_scale
        return m

    def _clip(self, z: np.ndarray) -> np.ndarray:
        """``z`` within the bounds, in place (the solver's tolerance may overshoot them)."""
        np.maximum(z, self.lb, out=z)
        return np.minimum(z, self.ub, out=z)

    def _from_level(self, start: int, u_hat: np.ndarray
                    ) -> tuple[np.ndarray | None, tuple[str, ...]]:
        """Levels ``start``.. (the higher ones at their commanded values), then the least
        effort with every level's achieved value; ``(None, ())`` if the higher levels are not
        attainable together (``start`` > 0; ``start = len(LEVELS)``: the nominal problem)."""
        v = u_hat.copy()          # what each level achieved, in its rows
        z_ok = None
        for rows, fixed, kr, q_map, qp in self._levels[start:]:
            z = qp.solve(q_map @ u_hat, v[fixed])
            # a failed level (DAQP cycles when the higher levels leave a single point) keeps
            # the previous level's rotors: they hold every higher level's value
            if z is not None:
                z_ok = self._clip(z)
            elif z_ok is None:
                if start > 0:
                    return None, ()
                z_ok = self._clip(self.d_hat @ u_hat)    # not even roll/pitch: clipped
            v[rows] = kr @ z_ok   # exactly attainable for the next level
        z = self._nominal.solve(None, v)
        if z_ok is None:          # the nominal problem
            return z, ()
        err = np.abs(v - u_hat)
        cut = tuple(name for name, rows in LEVELS if err[list(rows)].max() > CUT_TOL)
        return (z_ok if z is None else z), cut
