"""Integral action for the Tracking LQR: the discrete LQI design (not in the paper).

The paper's TLQR (eq. 34) has no integral term, so a constant disturbance (a wind's drag, a
payload heavier than believed, a CG off-centre) leaves a constant error. The LQI form (Young
and Willems, "An approach to the linear multivariable servomechanism problem", Int. J. Control
15(5), 1972; Franklin, Powell and Workman, "Digital Control of Dynamic Systems", 3rd ed., sec.
8.4: integral control by state augmentation) augments the model with the integral of the
tracking error of the angles / altitude, ``xi = int (C x) dt``, and designs one LQR on the
augmented model.

Discrete, exactly as the controller runs it (errata 17): the ZOH model ``(Ad, Bd)`` of eq. 27 /
33 at the control period ``dt`` is augmented with the forward-Euler integrator the law uses,
``xi_k+1 = xi_k + dt C x_k``::

    [x ]       [Ad    0] [x ]   [Bd]
    [xi]_k+1 = [dt C  I] [xi] + [0 ] u,     u = -K_x x - K_i xi

and ``dlqr`` with cost ``diag(Q, Q_i) dt``, ``R dt``. Stability is the spectral radius of the
augmented closed loop (``sampled_radius``) at the configured rate. Anti-windup and the reset on
the ground are the law's (``laws.py``).
"""

from __future__ import annotations

import numpy as np

from coquad_control.lqr_design import (
    DesignError,
    LqrGain,
    TlqrGains,
    TlqrWeights,
    altitude_model,
    attitude_model,
    dlqr,
    zoh,
)


def augmented(a: np.ndarray, b: np.ndarray, c: np.ndarray, dt_s: float
              ) -> tuple[np.ndarray, np.ndarray]:
    """``(Ad_aug, Bd_aug)`` of the module docstring."""
    ad, bd = zoh(a, b, dt_s)
    n, p = a.shape[0], c.shape[0]
    a_aug = np.zeros((n + p, n + p))
    a_aug[:n, :n], a_aug[n:, :n], a_aug[n:, n:] = ad, dt_s * c, np.eye(p)
    b_aug = np.vstack([bd, np.zeros((p, b.shape[1]))])
    return a_aug, b_aug


def design_lqi(a: np.ndarray, b: np.ndarray, c: np.ndarray, q: np.ndarray, qi: np.ndarray,
               r: np.ndarray, dt_s: float, qi_name: str = "Q_i") -> LqrGain:
    """Discrete LQI gain ``K = (K_x, K_i)`` of shape (m, n + p) (module docstring)."""
    qi = np.atleast_2d(np.asarray(qi, float))
    if not np.all(np.isfinite(qi)) or np.linalg.eigvalsh(qi).min() <= 0.0:
        raise DesignError(f"{qi_name}: integral weights must be finite and > 0")
    a_aug, b_aug = augmented(a, b, c, dt_s)
    q_aug = np.zeros_like(a_aug)
    n = a.shape[0]
    q_aug[:n, :n], q_aug[n:, n:] = np.atleast_2d(q), qi
    return LqrGain(*dlqr(a_aug, b_aug, q_aug * dt_s, np.atleast_2d(r) * dt_s), dt_s)


def sampled_radius(a: np.ndarray, b: np.ndarray, c: np.ndarray, k: np.ndarray, dt_s: float
                   ) -> float:
    """Spectral radius of the augmented sampled closed loop with ``K = (K_x, K_i)``."""
    a_aug, b_aug = augmented(a, b, c, dt_s)
    return float(np.abs(np.linalg.eigvals(a_aug - b_aug @ k)).max())


def angle_selector() -> np.ndarray:
    """(3, 6) ``C`` picking ``(phi, theta, psi)`` out of eq. 25's state."""
    c = np.zeros((3, 6))
    c[0, 0] = c[1, 2] = c[2, 4] = 1.0
    return c


def altitude_selector() -> np.ndarray:
    """(1, 2) ``C`` picking ``z`` out of eq. 33's state."""
    return np.array([[1.0, 0.0]])


def design_tlqr_integral(inertia_kg_m2: np.ndarray, mass_kg: float, dt_s: float,
                         weights: TlqrWeights) -> TlqrGains:
    """Both LQI gains: attitude (3, 9) on eq. 27 + angle integrals, altitude (1, 3) on eq. 33
    + the z integral; the Q and R of eq. 35-38 (``weights``) plus ``Q_i``."""
    a, b = attitude_model(inertia_kg_m2)
    att = design_lqi(a, b, angle_selector(), np.diag(weights.attitude_q_diag),
                     np.diag(weights.attitude_qi_diag), np.diag(weights.attitude_r_diag), dt_s,
                     "tlqr.attitude_qi_diag")
    a, b = altitude_model(mass_kg)
    alt = design_lqi(a, b, altitude_selector(), np.diag(weights.altitude_q_diag),
                     [[weights.altitude_qi]], [[weights.altitude_r]], dt_s, "tlqr.altitude_qi")
    return TlqrGains(att, alt, "discrete-lqi")
