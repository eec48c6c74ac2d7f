"""Dryden turbulence, MIL-HDBK-1797 (1997) low-altitude model, sampled exactly and seeded.

Scales (h in ft, 10 ft <= h <= 1000 ft; MIL-HDBK-1797 sec. 4.9.1 / MIL-F-8785C sec. 3.7)::

    L_u = 2 L_v = h / (0.177 + 0.000823 h)^1.2      L_w = h / 2
    sigma_w = 0.1 W20      sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4

with the wind speed at 20 ft ``W20`` = 15 kt (light), 30 kt (moderate), 45 kt (severe).
Spectra (MIL-HDBK-1797 Dryden form, airspeed V, temporal frequency omega)::

    Phi_u = sigma_u^2 (2 L_u / (pi V)) / (1 + (L_u omega / V)^2)
    Phi_v = sigma_v^2 (2 L_v / (pi V)) (1 + 12 (L_v omega / V)^2) / (1 + 4 (L_v omega / V)^2)^2

and ``Phi_w`` as ``Phi_v`` with ``L_w``, ``sigma_w``. Realised as the shaping filters
``H_u = sigma_u sqrt(2 L_u / V) / (1 + T_u s)``, ``T_u = L_u / V``, and
``H_v = sigma_v sqrt(2 L_v / V) (1 + sqrt(3) T_v s) / (1 + T_v s)^2``, ``T_v = 2 L_v / V``,
driven by white noise of unit intensity (``E n(t) n(t') = delta(t - t')``): the spectra above
are one-sided (``sigma^2 = int_0^inf Phi d omega``), so ``|H|^2 = pi Phi``. Their
autocorrelations are the Dryden ones,
``R_u(tau) = sigma_u^2 exp(-tau / T_u)`` and ``R_v(tau) = sigma_v^2 exp(-tau/T_v)
(1 - tau / (2 T_v))`` (the tests check the sampled covariance against them).

Sampling: each filter is a linear SDE ``x_dot = A x + B n``; it is advanced one period ``dt``
exactly (``x_k+1 = Ad x_k + chol(Qd) z_k``, ``Ad = exp(A dt)``, ``Qd`` by Van Loan's method,
Van Loan 1978, IEEE TAC 23(3)), so the samples have the continuous process' statistics at any
rate. It starts from its stationary distribution. Components: ``u`` along the mean wind
(horizontal), ``v`` horizontal to its right, ``w`` down; rotated into NED by the mean wind's
direction (north when there is no mean wind). The generator is numpy's PCG64 from a
``SeedSequence`` of the plant seed with a key of its own, one draw of 5 normals per period.
"""

from __future__ import annotations

import math

import numpy as np

# scipy.linalg is imported where it is used: ~0.3-0.5 s of CPU at every node's start otherwise
# (a flight without turbulence builds no filter).

FT_M = 0.3048
KT_M_S = 1852.0 / 3600.0
#: W20 [kt] of MIL-HDBK-1797 fig. 10 / MIL-F-8785C: light, moderate, severe
W20_KT = {"light": 15.0, "moderate": 30.0, "severe": 45.0}
#: spawn key of the turbulence generator (ASCII "DRYD"): independent of the other streams
SPAWN_KEY = (0x44525944,)


def low_altitude_scales(altitude_m: float, level: str) -> tuple[tuple[float, float, float],
                                                                tuple[float, float, float]]:
    """``((L_u, L_v, L_w) [m], (sigma_u, sigma_v, sigma_w) [m/s])`` of MIL-HDBK-1797."""
    h = max(altitude_m / FT_M, 10.0)
    k = 0.177 + 0.000823 * h
    l_u = h / k ** 1.2 * FT_M
    sigma_w = 0.1 * W20_KT[level] * KT_M_S
    sigma_uv = sigma_w / k ** 0.4
    return (l_u, 0.5 * l_u, 0.5 * h * FT_M), (sigma_uv, sigma_uv, sigma_w)


def first_order(sigma: float, length_m: float, airspeed_m_s: float
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(A, B, C)`` of ``H_u``: unit white noise in, stationary variance ``sigma^2``."""
    t = length_m / airspeed_m_s
    k = sigma * math.sqrt(2.0 * length_m / airspeed_m_s)
    return np.array([[-1.0 / t]]), np.array([[k / t]]), np.array([[1.0]])


def second_order(sigma: float, length_m: float, airspeed_m_s: float
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(A, B, C)`` of ``H_v`` / ``H_w`` (controllable canonical form), ``T = 2 L / V``."""
    t = 2.0 * length_m / airspeed_m_s
    k = sigma * math.sqrt(2.0 * length_m / airspeed_m_s)
    # k (1 + sqrt3 t s) / (t^2 s^2 + 2 t s + 1)
    a = np.array([[0.0, 1.0], [-1.0 / t**2, -2.0 / t]])
    b = np.array([[0.0], [1.0]])
    c = np.array([[k / t**2, k * math.sqrt(3.0) / t]])
    return a, b, c


def discretize(a: np.ndarray, b: np.ndarray, dt_s: float) -> tuple[np.ndarray, np.ndarray]:
    """Van Loan: ``(Ad, Qd)`` with ``Qd = int_0^dt exp(A s) B B^T exp(A^T s) ds``."""
    import scipy.linalg
    n = a.shape[0]
    m = np.zeros((2 * n, 2 * n))
    m[:n, :n], m[:n, n:], m[n:, n:] = -a, b @ b.T, a.T
    e = scipy.linalg.expm(m * dt_s)
    ad = e[n:, n:].T
    return ad, ad @ e[:n, n:]


def stationary_covariance(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``P`` with ``A P + P A^T + B B^T = 0``."""
    import scipy.linalg
    return scipy.linalg.solve_continuous_lyapunov(a, -b @ b.T)


class DrydenTurbulence:
    """Seeded Dryden gust velocity, one sample per period ``dt_s`` (held over it)."""

    def __init__(self, level: str, altitude_m: float, airspeed_m_s: float,
                 mean_wind_ned_m_s, dt_s: float, seed: int) -> None:
        import scipy.linalg
        self.scales_m, self.sigmas_m_s = low_altitude_scales(altitude_m, level)
        self.airspeed_m_s = float(airspeed_m_s)
        self._seed = seed
        filters = [first_order(self.sigmas_m_s[0], self.scales_m[0], airspeed_m_s),
                   second_order(self.sigmas_m_s[1], self.scales_m[1], airspeed_m_s),
                   second_order(self.sigmas_m_s[2], self.scales_m[2], airspeed_m_s)]
        self.filters = filters
        a = scipy.linalg.block_diag(*(f[0] for f in filters))
        b = scipy.linalg.block_diag(*(f[1] for f in filters))
        self._c = scipy.linalg.block_diag(*(f[2] for f in filters))     # (3, 5)
        self._ad, qd = discretize(a, b, dt_s)
        self._lq = np.linalg.cholesky(qd + 1e-300 * np.eye(5))
        self._lp = np.linalg.cholesky(stationary_covariance(a, b))
        wx, wy = float(mean_wind_ned_m_s[0]), float(mean_wind_ned_m_s[1])
        chi = math.atan2(wy, wx) if (wx or wy) else 0.0
        c, s = math.cos(chi), math.sin(chi)
        #: wind axes (u along the mean wind, v to its right, w down) -> NED
        self._rot = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
        self.reset()

    def reset(self) -> None:
        self._rng = np.random.default_rng(np.random.SeedSequence(self._seed,
                                                                 spawn_key=SPAWN_KEY))
        self._x = self._lp @ self._rng.standard_normal(5)
        self.velocity_ned_m_s = self._output()

    def step(self) -> np.ndarray:
        """Advance one period; return the (3,) turbulence velocity, world NED [m/s]."""
        self._x = self._ad @ self._x + self._lq @ self._rng.standard_normal(5)
        self.velocity_ned_m_s = self._output()
        return self.velocity_ned_m_s

    def _output(self) -> np.ndarray:
        return self._rot @ (self._c @ self._x)
