"""An independent, slow computation of ``allocation_qp``'s answers, and the cases it is checked
on: for the tests and ``bench/allocation.py``, never used in flight.

Independent of DAQP and of ``allocation_qp``'s formulation (only ``effectiveness_map`` and
``effort_matrix``, the problem data, are shared):

* roll/pitch, the top level, is the weighted Euclidean projection of ``(U_Mx, U_My)`` on the
  attainable set ``{K_rp x : lo <= x <= hi}``, a zonotope: its vertices are the support points
  between consecutive generator normals (Ziegler, "Lectures on Polytopes", ch. 7), the
  projection the nearest point of its edges when outside;
* thrust, then yaw: the achieved value is the command clipped to ``[min, max]`` of the row over
  the rotors that keep the higher levels' values, two LPs each (scipy's HiGHS);
* the rotor speeds: the least effort with ``K x = v`` within the bounds (scipy's SLSQP, from
  the last LP's feasible point).
"""

from __future__ import annotations

from dataclasses import dataclass
import math

import numpy as np
from scipy.optimize import linprog, minimize

from coquad_control.allocation_qp import effectiveness_map, effort_matrix
from coquad_control.allocator import equal_effort_ratio
from coquad_model.model import VehicleModel
from coquad_model.params import DEFAULT_CONTROL_RATE_HZ
from coquad_model.vehicle import AgentPlacement, PayloadSpec, VehicleDescription

#: [s] period of the bench's command sequences (the default control rate, 250 Hz)
DT_S = 1.0 / DEFAULT_CONTROL_RATE_HZ


def square4() -> VehicleDescription:
    """Four agents at the corners (+-0.6, +-0.6, -0.06) m of a 1.2 m x 1.2 m x 0.02 m, 1.5 kg
    plate (src/coquad_bringup/config/vehicles/square4.yaml); agent 1 at (+0.6, +0.6), then
    counter-clockwise seen from above (front-left, back-left, back-right)."""
    corners = ((0.6, 0.6), (0.6, -0.6), (-0.6, -0.6), (-0.6, 0.6))
    return VehicleDescription(
        payload=PayloadSpec(mass_kg=1.5, width_m=1.2, height_m=0.02, length_m=1.2),
        agents=tuple(AgentPlacement((x, y, -0.06)) for x, y in corners))


def hexagon6() -> VehicleDescription:
    """Six agents on a 1.0 m circumradius hexagon (agent j at angle (j - 1) 60 deg from +x),
    6 cm above a 2.0 m x 2.0 m x 0.02 m, 1.5 kg plate: M = 5.4 kg."""
    angles = np.arange(6) * math.pi / 3.0
    return VehicleDescription(
        payload=PayloadSpec(mass_kg=1.5, width_m=2.0, height_m=0.02, length_m=2.0),
        agents=tuple(AgentPlacement((float(math.cos(a)), float(math.sin(a)), -0.06))
                     for a in angles))


@dataclass(frozen=True)
class Case:
    """A vehicle, its effectiveness and a command sequence that leaves the attainable set."""

    name: str
    model: VehicleModel
    eff: np.ndarray
    commands: np.ndarray        # (steps, 4) U = (U_F, U_Mx, U_My, U_Mz)


def command_sequence(model: VehicleModel, amplitudes: tuple[float, float, float, float],
                     steps: int) -> np.ndarray:
    """(steps, 4): thrust about ``M g`` and three moments, sinusoids of distinct frequencies
    (0.7, 1.1, 0.9, 0.5 Hz) at period ``DT_S``: smooth, as a controller's commands are."""
    t = np.arange(steps) * DT_S
    a = amplitudes
    return np.column_stack([
        model.weight_n * (1.0 + a[0] * np.sin(2 * math.pi * 0.7 * t)),
        a[1] * np.sin(2 * math.pi * 1.1 * t),
        a[2] * np.sin(2 * math.pi * 0.9 * t + 1.0),
        a[3] * np.sin(2 * math.pi * 0.5 * t + 2.0)])


def cases(steps: int = 2000) -> tuple[Case, ...]:
    """The bench's cases: beam2 (the default vehicle) saturated; square4 saturated and with one
    agent lost; hexagon6 with two (opposite) agents lost. Amplitudes leave the attainable set
    part of the time in every level."""
    def lost(model, agents):
        e = np.ones((model.n_agents, 4))
        e[[j - 1 for j in agents]] = 0.0
        return e
    beam = VehicleModel.from_description(VehicleDescription())
    sq = VehicleModel.from_description(square4())
    hx = VehicleModel.from_description(hexagon6())
    return (
        Case("beam2 saturated", beam, lost(beam, ()),
             command_sequence(beam, (0.5, 2.5, 9.0, 0.5), steps)),
        Case("square4 saturated", sq, lost(sq, ()),
             command_sequence(sq, (0.5, 20.0, 20.0, 0.8), steps)),
        Case("square4 agent 1 lost", sq, lost(sq, (1,)),
             command_sequence(sq, (0.3, 6.0, 6.0, 0.5), steps)),
        Case("hexagon6 agents 1, 4 lost", hx, lost(hx, (1, 4)),
             command_sequence(hx, (0.6, 28.0, 20.0, 1.0), steps)),
    )


def _zonotope_vertices(c: np.ndarray, gens: np.ndarray) -> np.ndarray:
    """Vertices (counter-clockwise) of ``{c + sum t_i g_i : t_i in [0, 1]}`` in 2D."""
    gens = gens[np.hypot(gens[:, 0], gens[:, 1]) > 0.0]
    normals = np.arctan2(gens[:, 1], gens[:, 0]) + math.pi / 2.0
    angles = np.unique(np.round(np.mod(np.concatenate([normals, normals + math.pi]),
                                       2 * math.pi), 12))
    mids = (angles + np.roll(angles, -1) + np.r_[np.zeros(len(angles) - 1), 2 * math.pi]) / 2
    verts = []
    for theta in mids:
        d = np.array([math.cos(theta), math.sin(theta)])
        verts.append(c + gens[gens @ d > 0.0].sum(axis=0))
    return np.array(verts)


def project_on_polygon(p: np.ndarray, verts: np.ndarray) -> np.ndarray:
    """Nearest point to ``p`` of the convex polygon ``verts`` (counter-clockwise)."""
    nxt = np.roll(verts, -1, axis=0)
    edges = nxt - verts
    cross = edges[:, 0] * (p[1] - verts[:, 1]) - edges[:, 1] * (p[0] - verts[:, 0])
    if np.all(cross >= 0.0):
        return p.copy()
    best, best_d = p, math.inf
    for a, e in zip(verts, edges):
        t = 0.0 if not e.any() else min(1.0, max(0.0, float((p - a) @ e / (e @ e))))
        q = a + t * e
        d = float(np.hypot(*(p - q)))
        if d < best_d:
            best, best_d = q, d
    return best


def _lp_range(row, a_eq, b_eq, bounds) -> tuple[float, float, np.ndarray]:
    """``(min, max)`` of ``row @ z`` over ``a_eq z = b_eq`` and the bounds, and a point."""
    out = []
    for sign in (1.0, -1.0):
        r = linprog(sign * row, A_eq=a_eq, b_eq=b_eq, bounds=bounds, method="highs",
                    options={"primal_feasibility_tolerance": 1e-10,
                             "dual_feasibility_tolerance": 1e-10})
        if r.status != 0:
            raise RuntimeError(f"reference LP failed: {r.message}")
        out.append(r.x)
    return float(row @ out[0]), float(row @ out[1]), out[0]


def reference_allocation(model: VehicleModel, eff: np.ndarray, command: np.ndarray,
                         ratio: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """``(x, v)``: squared rotor speeds (4N,) and the achieved wrench, computed as the module
    docstring says (``ratio`` default: equal effort, the allocator's)."""
    q = model.vehicle.quad
    ratio = equal_effort_ratio(q.arm_length_m) if ratio is None else ratio
    scale = q.rotor_speed_max_rad_s**2
    on = np.asarray(eff, float).ravel() > 0.0
    k = effectiveness_map(model, eff) * scale                    # per z = x / scale
    lo = np.where(on, q.rotor_speed_min_rad_s**2 / scale, 0.0)
    hi = np.where(on, 1.0, 0.0)
    bounds = list(zip(lo, hi))
    u = np.asarray(command, float)
    inertia = model.principal_inertia_kg_m2
    w = 1.0 / inertia[:2]                                         # sqrt of the level's weight
    krp = k[1:3] * w[:, None]
    verts = _zonotope_vertices(krp @ lo, (krp * (hi - lo)).T)
    v = u.copy()
    v[1:3] = project_on_polygon(u[1:3] * w, verts) / w
    for row, fixed in ((0, [1, 2]), (3, [1, 2, 0])):
        low, high, _ = _lp_range(k[row], k[fixed], v[fixed], bounds)
        v[row] = min(high, max(low, u[row]))
    _, _, z0 = _lp_range(k[3], k, v, bounds)
    h = effort_matrix(model, ratio) * scale**2
    h = h[np.ix_(on, on)] / h.diagonal().max()
    ka = k[:, on]                 # a failed rotor is no variable (SLSQP stalls on lo = hi)
    r = minimize(lambda z: z @ h @ z, z0[on], jac=lambda z: 2.0 * h @ z, method="SLSQP",
                 bounds=[b for b, o in zip(bounds, on) if o],
                 constraints=[{"type": "eq", "fun": lambda z: ka @ z - v, "jac": lambda z: ka}],
                 options={"ftol": 1e-15, "maxiter": 500})
    x = np.zeros(len(on))
    x[on] = np.clip(r.x, lo[on], hi[on]) * scale
    return x, v
