"""Tracking-LQR design for the rigid system (paper Sec. 4.2.2, eq. 25-38; errata 12, 17).

Two decoupled linear models of the rigid system, built from ``VehicleModel`` mass properties
(the ones the plant integrates):

* attitude, eq. 25-27: ``X = (phi, phi_dot, theta, theta_dot, psi, psi_dot)``,
  ``X_dot = A X + B (U2, U3, U4)`` with ``B`` holding ``1/I_X, 1/I_Y, 1/I_Z``;
* altitude, eq. 32-33: ``X = (z, z_dot)`` in NED (z down), ``z_dd = g - U1/M`` linearised about
  hover, i.e. ``B = (0, -1/M)`` acting on the thrust deviation ``U1 - M g`` (errata 12).

Gains: eq. 28-31 (continuous, ``lqr``) as the paper designs them, and the discrete design the
sampled controller needs (errata 17): ``dlqr`` on the zero-order-hold model at the control
period ``dt`` with cost ``Q dt, R dt`` (the Riemann sum of eq. 29). Weights default to eq.
35-38. The Riccati equations are scipy's solvers (python-control's ``lqr``/``dlqr`` without
slycot call the same; the tests check against them): importing python-control (matplotlib,
scipy.signal) would be paid at every controller start and launcher check
(docs/decisions/0006-scipy-riccati.md).
"""

from __future__ import annotations

from dataclasses import dataclass
import math

import numpy as np

# scipy.linalg is imported where it is used: ~0.3-0.5 s of CPU at every node's start otherwise
# (the allocator and the sim import this module through the laws, a PD controller
# never designs).

#: Eq. 35-36: attitude weights.
ATTITUDE_Q_DIAG = (1.0, 1.0, 1.0, 1.0, 1.0, 1.0)
ATTITUDE_R_DIAG = (1e-3, 1e-4, 1e-3)
#: Eq. 37-38: altitude weights.
ALTITUDE_Q_DIAG = (1.0, 1.0)
ALTITUDE_R = 6e-5

DESIGNS = ("discrete", "continuous")


class DesignError(ValueError):
    """An LQR design request is invalid; the message names the parameter and the reason."""


def attitude_model(inertia_kg_m2: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Eq. 26-27: ``(A, B)`` of shapes (6, 6), (6, 3) for principal inertia ``(I_X, I_Y, I_Z)``.

    The decoupled small-angle attitude dynamics of eq. 20 (``phi_dd = U2 / I_X`` ...) in the
    state of eq. 25.
    """
    ix, iy, iz = (float(v) for v in inertia_kg_m2)
    a = np.zeros((6, 6))
    a[0, 1] = a[2, 3] = a[4, 5] = 1.0
    b = np.zeros((6, 3))
    b[1, 0], b[3, 1], b[5, 2] = 1.0 / ix, 1.0 / iy, 1.0 / iz
    return a, b


def altitude_model(mass_kg: float) -> tuple[np.ndarray, np.ndarray]:
    """Eq. 33: ``(A, B)`` of shapes (2, 2), (2, 1); state ``(z, z_dot)`` NED, ``B = (0, -1/M)``."""
    return np.array([[0.0, 1.0], [0.0, 0.0]]), np.array([[0.0], [-1.0 / float(mass_kg)]])


def zoh(a: np.ndarray, b: np.ndarray, dt_s: float) -> tuple[np.ndarray, np.ndarray]:
    """Zero-order-hold discretisation ``(Ad, Bd)`` via the block matrix exponential."""
    import scipy.linalg
    n, m = b.shape
    blk = np.zeros((n + m, n + m))
    blk[:n, :n], blk[:n, n:] = a, b
    e = scipy.linalg.expm(blk * dt_s)
    return e[:n, :n], e[:n, n:]


def _check_weights(q: np.ndarray, r: np.ndarray, q_name: str, r_name: str) -> None:
    if not (np.all(np.isfinite(q)) and np.all(np.isfinite(r))):
        raise DesignError(f"{q_name}/{r_name}: weights must be finite")
    if np.linalg.eigvalsh(0.5 * (q + q.T)).min() < 0.0:
        raise DesignError(f"{q_name}: Q must be positive semi-definite (all entries >= 0)")
    if np.linalg.eigvalsh(0.5 * (r + r.T)).min() <= 0.0:
        raise DesignError(f"{r_name}: R must be positive definite (all entries > 0)")


def is_stabilizable(a: np.ndarray, b: np.ndarray, discrete: bool, tol: float = 1e-9) -> bool:
    """PBH test: ``[A - lambda I, B]`` has full rank for every unstable eigenvalue of ``A``."""
    n = a.shape[0]
    for lam in np.linalg.eigvals(a):
        unstable = abs(lam) >= 1.0 - tol if discrete else lam.real >= -tol
        if unstable and np.linalg.matrix_rank(np.hstack([a - lam * np.eye(n), b]), tol) < n:
            return False
    return True


def is_detectable(a: np.ndarray, q: np.ndarray, discrete: bool) -> bool:
    """Detectability of ``(A, Q^(1/2))`` (dual PBH test): needed for a stabilising LQR."""
    w, v = np.linalg.eigh(0.5 * (q + q.T))
    c = (v * np.sqrt(np.clip(w, 0.0, None))) @ v.T
    return is_stabilizable(a.T, c.T, discrete)


def lqr(a: np.ndarray, b: np.ndarray, q: np.ndarray, r: np.ndarray
        ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Eq. 30-31: ``P`` the stabilising solution of ``A^T P + P A - P B R^-1 B^T P + Q = 0``,
    ``K = R^-1 B^T P``; returns ``(K, P, eig(A - B K))``."""
    import scipy.linalg
    p = scipy.linalg.solve_continuous_are(a, b, q, r)
    k = np.linalg.solve(r, b.T @ p)
    return k, p, np.linalg.eigvals(a - b @ k)


def dlqr(ad: np.ndarray, bd: np.ndarray, q: np.ndarray, r: np.ndarray
         ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The discrete counterpart (errata 17; Franklin, Powell and Workman, "Digital Control of
    Dynamic Systems", 3rd ed., sec. 9.2): ``P`` the stabilising solution of the discrete
    Riccati equation, ``K = (R + Bd^T P Bd)^-1 Bd^T P Ad``; returns ``(K, P, eig(Ad - Bd K))``."""
    import scipy.linalg
    p = scipy.linalg.solve_discrete_are(ad, bd, q, r)
    k = np.linalg.solve(r + bd.T @ p @ bd, bd.T @ p @ ad)
    return k, p, np.linalg.eigvals(ad - bd @ k)


@dataclass(frozen=True)
class LqrGain:
    """One LQR design: ``u = -K x``.

    Attributes:
        k: (m, n) gain.
        p: (n, n) Riccati solution (eq. 31, or its discrete counterpart).
        closed_loop_eigs: eigenvalues of ``A - B K`` (continuous) or ``Ad - Bd K`` (discrete).
        dt_s: control period the design is for (``0.0`` for a continuous design).
    """

    k: np.ndarray
    p: np.ndarray
    closed_loop_eigs: np.ndarray
    dt_s: float


def design(a: np.ndarray, b: np.ndarray, q: np.ndarray, r: np.ndarray, *, discrete: bool,
           dt_s: float, q_name: str = "Q", r_name: str = "R") -> LqrGain:
    """LQR gain for ``x_dot = A x + B u``; eq. 28-31 (continuous) or ZOH ``dlqr`` (errata 17).

    ``discrete=True``: ``dlqr(Ad, Bd, Q dt, R dt)`` on the ZOH model at ``dt_s``.
    Raises ``DesignError`` naming ``q_name``/``r_name`` when the weights are invalid or the
    pair is not stabilisable/detectable.
    """
    q, r = np.atleast_2d(np.asarray(q, float)), np.atleast_2d(np.asarray(r, float))
    _check_weights(q, r, q_name, r_name)
    if not (math.isfinite(dt_s) and dt_s > 0.0):
        raise DesignError(f"control_rate_hz: control period must be > 0, got {dt_s}")
    if discrete:
        ad, bd = zoh(a, b, dt_s)
        if not is_stabilizable(ad, bd, True):
            raise DesignError(f"{r_name}: (A, B) is not stabilisable")
        if not is_detectable(ad, q, True):
            raise DesignError(f"{q_name}: (A, Q) is not detectable: weight every angle/position")
        return LqrGain(*dlqr(ad, bd, q * dt_s, r * dt_s), dt_s)
    if not is_stabilizable(a, b, False):
        raise DesignError(f"{r_name}: (A, B) is not stabilisable")
    if not is_detectable(a, q, False):
        raise DesignError(f"{q_name}: (A, Q) is not detectable: weight every angle/position")
    return LqrGain(*lqr(a, b, q, r), 0.0)


@dataclass(frozen=True)
class TlqrWeights:
    """Diagonal weights of the two Tracking-LQR designs (defaults: eq. 35-38)."""

    attitude_q_diag: tuple[float, ...] = ATTITUDE_Q_DIAG
    attitude_r_diag: tuple[float, ...] = ATTITUDE_R_DIAG
    altitude_q_diag: tuple[float, ...] = ALTITUDE_Q_DIAG
    altitude_r: float = ALTITUDE_R
    design: str = "discrete"
    #: LQI form (integral.py; not in the paper): integral of the angle and altitude errors
    integral: bool = False
    attitude_qi_diag: tuple[float, ...] = (1.0, 1.0, 1.0)
    altitude_qi: float = 1.0

    def __post_init__(self) -> None:
        if self.integral and self.design != "discrete":
            raise DesignError("tlqr.integral: the LQI form is designed discrete only "
                              "(tlqr.design: discrete)")
        for name, n in (("attitude_q_diag", 6), ("attitude_r_diag", 3), ("altitude_q_diag", 2),
                        ("attitude_qi_diag", 3)):
            v = getattr(self, name)
            if len(v) != n:
                raise DesignError(f"tlqr.{name}: needs {n} values, got {len(v)}")
        if self.design not in DESIGNS:
            raise DesignError(f"tlqr.design: must be one of {DESIGNS}, got {self.design!r}")


@dataclass(frozen=True)
class TlqrGains:
    """Attitude (3, 6) and altitude (1, 2) gains of eq. 34, and the designs they came from."""

    attitude: LqrGain
    altitude: LqrGain
    design: str


def design_tlqr(inertia_kg_m2: np.ndarray, mass_kg: float, dt_s: float,
                weights: TlqrWeights = TlqrWeights()) -> TlqrGains:
    """Design both Tracking-LQR gains (eq. 27 + 33 with eq. 35-38 weights by default)."""
    discrete = weights.design == "discrete"
    a, b = attitude_model(inertia_kg_m2)
    att = design(a, b, np.diag(weights.attitude_q_diag), np.diag(weights.attitude_r_diag),
                 discrete=discrete, dt_s=dt_s, q_name="tlqr.attitude_q_diag",
                 r_name="tlqr.attitude_r_diag")
    a, b = altitude_model(mass_kg)
    alt = design(a, b, np.diag(weights.altitude_q_diag), np.array([[weights.altitude_r]]),
                 discrete=discrete, dt_s=dt_s, q_name="tlqr.altitude_q_diag",
                 r_name="tlqr.altitude_r")
    return TlqrGains(att, alt, weights.design)


def sampled_closed_loop_radius(a: np.ndarray, b: np.ndarray, k: np.ndarray, dt_s: float
                               ) -> float:
    """Spectral radius of ``Ad - Bd K``: the gain ``K`` applied through a ZOH at ``dt_s``.

    Below 1 means the sampled loop is stable (errata 17's test).
    """
    ad, bd = zoh(a, b, dt_s)
    return float(np.abs(np.linalg.eigvals(ad - bd @ k)).max())
