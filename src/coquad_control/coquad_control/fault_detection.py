"""Residual detection and isolation of rotor faults nobody reports: commanded vs observed wrench.

Pure (no ROS), plain floats per step. The allocator node calls ``update`` when state k arrives,
with the squared rotor speeds it commanded for the period k-1 -> k and the effectiveness its
allocation assumes. Model-based fault detection and isolation (FDI): a residual from the
model and the measurements (residual generation), evaluated against a threshold (residual
evaluation), then isolated by the direction in which it points (J. Chen and R. J. Patton,
"Robust Model-Based Fault Diagnosis for Dynamic Systems", Kluwer, 1999, ch. 1-2; for a
quadrotor's actuators with the rigid-body model: A. Freddi, S. Longhi and A. Monteriù,
"Actuator fault detection system for a mini-quadrotor", IEEE ISIE 2010).

**Residual** ``r = W_obs - W_pred``, ``W = (U_F, U_Mx, U_My, U_Mz)`` (eq. 14: thrust along -z
body [N], moments about the CG, body FRD [N m]), over the period that just ended:

* predicted: ``W_pred = K (e * Omega^2)``, ``K = A blockdiag(G, ..., G)`` (eq. 14 and 21, the
  plant's ``RotorModel.wrench_matrix``), ``e`` the (4N,) effectiveness, ``Omega^2`` the
  commanded squared speeds clipped to the rotor limits. With motor lag (``tau > 0``) each speed
  follows ``Omega(s) = c + d exp(-s / tau)`` (``coquad_model.rotors.RotorTransient``), and the
  period's mean of ``Omega^2`` is ``c^2 + 2 c d m_1 + d^2 m_2``, ``m_n = tau / (n dt)
  (1 - exp(-n dt / tau))``; the spin-up reaction ``-h_dot`` joins the yaw moment.
* observed, the rigid-body equations of ``coquad_model.dynamics`` solved for the wrench, with
  backward differences of the state over the period: ``M a = M g e_z - U_F b_3 + F_ext``
  projected on the body z axis ``b_3`` (mean of both ends) gives
  ``U_F = M (g b_3z - a . b_3)``, ``a = (v_k - v_k-1) / dt``; and
  ``M_B = I w_dot + w x (I w + h e_z)``, ``w_dot = (w_k - w_k-1) / dt``, ``w`` the mean of
  both ends, ``h`` the rotors' momentum about body z (errata 6).

Unmodelled forces (drag, turbulence) and model errors (a payload heavier than believed) stay
in ``r``. It is low-pass filtered (two first-order stages of ``filter_time_constant_s``, the
predicted wrench too) and a slow baseline is subtracted, linear in the regressors the model
error scales with: ``b_c = a_c x + beta_c``, ``x = U_F,pred / (M g)`` the filtered predicted
thrust in weights (a CG offset ``d`` makes a moment ``d x U_F``, a mass error a thrust residual
``(M / M_true - 1) U_F``: both proportional to the thrust, not constant; drag adds a constant).
``(a_c, beta_c)`` by recursive least squares with exponential forgetting ``lambda = 1 - dt /
baseline_time_constant_s`` on the regressor ``(x, 1)`` shared by the four components (one
2 x 2 covariance; K. J. Astrom and B. Wittenmark, "Adaptive Control", 2nd ed., Addison-Wesley,
1995, sec. 2.2 with forgetting), started at arming from ``a = r / x``, ``beta = 0`` and a large
``P`` for ``a`` (the proportional part learns as a running mean, then with the forgetting);
the constant part is told apart only by thrust changes, so its variance is bounded (no wind-up
in steady flight) by that of a window of ``baseline_time_constant_s`` with a thrust excitation
of ``baseline_thrust_excitation`` weights (``P <- S P S``, which keeps it positive definite;
sec. 11.2, bounded covariance). A model error is then a bias, a stopped rotor a step,
and only the step remains (the "adaptive threshold" idea of Chen and Patton, ch. 7, as a bias
estimate). The motors' lag is known to the model only as believed: a lag error ``dtau`` leaves
``-dtau dW_pred/dt`` in ``r`` (first order in ``dtau``) during manoeuvres, so the threshold
adapts to it (Chen and Patton, ch. 7, a threshold bounding the model uncertainty's effect;
P. M. Frank and X. Ding, "Survey of robust residual generation and evaluation methods in
observer-based fault detection systems", J. Process Control 7(6), 1997): ``threshold +
lag_uncertainty_s |dW_pred,f/dt|`` (normalised; triangle inequality). Normalised
``z_c = (r_c - b_c) / s_c`` with the scales
``s_F = thrust_scale T_h`` and ``s_Mi = moment_scale[i] T_h l``, ``T_h = M g / 4N`` the hover
thrust of one rotor and ``l`` the arm length: a rotor's own signature is of order 1 in these
units on any vehicle, so one set of defaults serves every layout. Roll and pitch share one
scale: isolation reads the bearing of the moment residual, which anisotropic scales distort.

**Detection**: ``|z|`` above the adaptive threshold for ``persistence_s``, once airborne
(``-z_ned > min_altitude_m``) for ``warmup_s``. **Isolation** by fault signature directions
(J. Gertler, "Fault Detection and Diagnosis in Engineering Systems", Marcel Dekker, 1998, ch. 8:
directional residuals): rotor i losing a fraction ``theta`` of its thrust gives
``r = -theta K_i e_i Omega_i^2`` (its column of ``K``); agent j lost, the sum over its four.
(The stopped rotor's momentum, still in the model's ``h``, adds ``w x (J_r s_i Omega_i e_z)``
to the residual; the signatures leave it out: ``J_r w / (l b Omega)`` of the moment signature,
about 3 % per rad/s near hover on the default rotors.) Each hypothesis h has the normalised
direction ``s_h``, its least-squares fraction ``theta_h = -s_h . z / |s_h|^2`` and relative
fit error ``sqrt(1 - cos^2)``, ``cos`` the residual's cosine with ``-s_h``. Among those with
``theta_h`` in ``[min_fraction, max_fraction]`` the best fit is isolated when its fit error
is below ``max_fit_error`` and below ``ambiguity_ratio`` times the second best's, for
``persistence_s`` in a row. (Amplitude matters: on a beam, an agent's rotors 1 and 3 and the
agent itself lie on the beam's axis through the CG, their moment directions coincide and the
thrust, scaled for turbulence, barely separates them; their fractions differ by the lever
arms' ratio.) An isolation is returned once and latched: no new one until the effectiveness
the caller passes changes (the fault is accommodated: filters restart from the baseline) or
``reset()``. How the defaults were set (from the noise of the no-fault flights, with a
margin): ``bench/fault_detection.py``.
"""

from __future__ import annotations

import math
from operator import mul, sub

import numpy as np

from coquad_control.detector_config import DetectorConfig, Isolation, ResidualSample
from coquad_model.agent_health import ROTORS_PER_AGENT
from coquad_model.model import VehicleModel
from coquad_model.params import DEFAULT_CONTROL_RATE_HZ
from coquad_model.rotors import RotorModel


class ResidualDetector:
    """The law of the module docstring for one vehicle ``model`` at ``rate_hz``."""

    def __init__(self, model: VehicleModel, config: DetectorConfig | None = None,
                 rate_hz: float = DEFAULT_CONTROL_RATE_HZ) -> None:
        if not (math.isfinite(rate_hz) and rate_hz > 0):
            raise ValueError(f"rate_hz: must be > 0, got {rate_hz}")
        config = config or DetectorConfig()
        self.model, self.config = model, config
        self.n_agents = n = model.n_agents
        self.n_rotors = ROTORS_PER_AGENT * n
        self.dt_s = dt = 1.0 / rate_hz
        rotors = RotorModel(model)
        self.wrench_matrix = rotors.wrench_matrix.copy()
        #: rows of K (one tuple of 4N floats per wrench component) for ``map``-speed sums
        self._rows = tuple(tuple(float(v) for v in row) for row in rotors.wrench_matrix)
        self._spin = tuple(float(s) for s in rotors.momentum_row)      # J_r s_i
        self._gyro = any(self._spin)
        self._w2_lo, self._w2_hi = rotors.omega2_min, rotors.omega2_max
        tau = rotors.time_constant_s
        self._lag = tau > 0.0
        if self._lag:
            self._e = math.exp(-dt / tau)
            self._m1 = tau / dt * (1.0 - self._e)
            # mean Omega^2 = c^2 + 2 c d m1 + d^2 m2 = (c + d m1)^2 + d^2 (m2 - m1^2)
            self._m21 = tau / (2.0 * dt) * (1.0 - self._e * self._e) - self._m1 ** 2
        self._mass = float(model.mass.mass_kg)
        self._g = float(model.vehicle.gravity_m_s2)
        self._inertia = tuple(float(v) for v in np.asarray(model.mass.inertia_kg_m2).ravel())
        #: [N, N m] the units of the normalised residual: one rotor's hover thrust, times l
        self.rotor_thrust_n = model.weight_n / self.n_rotors
        self.rotor_moment_nm = self.rotor_thrust_n * model.vehicle.quad.arm_length_m
        scales = (self.rotor_thrust_n * config.thrust_scale,
                  *(self.rotor_moment_nm * s for s in config.moment_scale))
        self.scales = scales
        self._inv_scale = tuple(1.0 / s for s in scales)
        # normalised columns and their norms: the rotor hypotheses' directions
        ncols = rotors.wrench_matrix * np.array(self._inv_scale)[:, None]
        self._ncols = [tuple(float(v) for v in ncols[:, i]) for i in range(self.n_rotors)]
        self._ncol_norm = [float(v) for v in np.linalg.norm(ncols, axis=0)]
        self._alpha = 1.0 - math.exp(-dt / config.filter_time_constant_s)   # per stage
        self._lam = 1.0 - dt / config.baseline_time_constant_s
        n_t = config.baseline_time_constant_s * rate_hz
        self._p_slope_max = 1.0 / (n_t * config.baseline_thrust_excitation ** 2)
        self._inv_weight = 1.0 / model.weight_n
        self._lag_s = config.lag_uncertainty_s * rate_hz     # per step difference
        self._persist = max(1, round(config.persistence_s * rate_hz))
        self._warmup = round(config.warmup_s * rate_hz)
        self._eff = [1.0] * self.n_rotors
        self._healthy = True
        self.reset()

    # ------------------------------------------------------------------ state
    def reset(self) -> None:
        """Forget everything: previous state, filters, baseline, latch (e.g. after a landing)."""
        nr = self.n_rotors
        self._prev = None              # (step, v, w, b3) of the previous state
        self._omega = [0.0] * nr       # rotor speeds at the period start (motor lag)
        self._f1 = [0.0] * 4           # residual, first and second low-pass stage
        self._f2 = [0.0] * 4
        self._pw = [0.0] * nr          # e Omega^2 per rotor of the latest period
        self._base = [0.0] * 4
        self._slope = [0.0] * 4        # baseline: a_c (_base at x = 0) and beta_c
        self._cov = (1e6, 0.0, 0.0)    # P: (aa, ax, xx)
        self._p1 = [0.0] * 4           # predicted wrench, first and second low-pass stage
        self._p2 = [0.0] * 4
        self._rate = 0.0               # |normalised filtered predicted wrench rate| [1/step]
        self._x = 0.0                  # thrust regressor
        self._n_air = 0                # airborne steps since the last arming
        self._z = (0.0, 0.0, 0.0, 0.0)
        self._norm = 0.0
        self._step = -1
        self._quiet()
        self.latched: Isolation | None = None
        self.isolations: list[Isolation] = []

    @property
    def armed(self) -> bool:
        return self._n_air > self._warmup

    @property
    def residual(self) -> ResidualSample:
        """The detector after the latest step (see ``ResidualSample``)."""
        wrench = tuple(z * s for z, s in zip(self._z, self.scales))
        return ResidualSample(self._step, self.armed, tuple(self._f2), self._baseline(),
                              wrench, self._z, self._norm, self.threshold, self._since)

    @property
    def threshold(self) -> float:
        """The adaptive threshold of the latest step (module docstring)."""
        return self.config.threshold + self._lag_s * self._rate

    def _baseline(self) -> tuple[float, float, float, float]:
        x = self._x
        return tuple(a * x + beta for a, beta in zip(self._base, self._slope))

    def _set_effectiveness(self, eff: list) -> None:
        """A new effectiveness: the allocation accounts for a fault, so the filters restart
        from the baseline (the old residual is explained now) and the latch opens."""
        if len(eff) != self.n_rotors or not all(0.0 <= e <= 1.0 for e in eff):
            raise ValueError(f"effectiveness: {self.n_rotors} values in [0, 1], got {eff}")
        self._eff = eff
        self._healthy = all(e == 1.0 for e in eff)
        self._f1 = list(self._baseline())
        self._f2 = list(self._baseline())
        self.latched = None
        self._quiet()

    def _quiet(self) -> None:
        """No exceedance: its first step, its length, the best hypothesis and its run."""
        self._since, self._run, self._cand, self._cand_n = None, 0, None, 0

    # ------------------------------------------------------------------ the law
    def update(self, step: int, state, rotor_omega2_cmd, effectiveness) -> Isolation | None:
        """One control period (module docstring): ``state`` (15,) at step ``step``
        (``coquad_model.layout``), ``rotor_omega2_cmd`` (4N,) [rad^2/s^2] commanded for the
        period that ended at it, ``effectiveness`` (N, 4) the allocation's. Returns a new
        ``Isolation`` (once), else None."""
        eff = np.asarray(effectiveness, dtype=float).ravel().tolist()
        if eff != self._eff:
            self._set_effectiveness(eff)
        x = state.tolist() if isinstance(state, np.ndarray) else state
        cmd = (rotor_omega2_cmd.tolist() if isinstance(rotor_omega2_cmd, np.ndarray)
               else rotor_omega2_cmd)
        self._step = step
        pred = self._predict(cmd)
        if not all(map(math.isfinite, x)):
            self._prev = None          # no usable state: the next difference restarts
            return None
        v, w = (x[3], x[4], x[5]), (x[12], x[13], x[14])
        b3 = _body_z(x[6], x[7], x[8])
        prev, self._prev = self._prev, (step, v, w, b3)
        if prev is None or prev[0] != step - 1:
            return None
        raw = self._observed(prev, v, w, b3, pred)
        a, f1, f2, p1, p2 = self._alpha, self._f1, self._f2, self._p1, self._p2
        rate2 = 0.0
        for c in (0, 1, 2, 3):
            f1[c] += a * (raw[c] - f1[c])
            f2[c] += a * (f1[c] - f2[c])
            p1[c] += a * (pred[c] - p1[c])
            d = a * (p1[c] - p2[c])
            p2[c] += d
            d *= self._inv_scale[c]
            rate2 += d * d
        self._rate = math.sqrt(rate2)
        self._x = max(p2[0] * self._inv_weight, 0.1)
        if -x[2] < self.config.min_altitude_m:
            self._n_air = 0
            self._quiet()
            return None
        return self._evaluate(step)

    def _predict(self, cmd) -> tuple:
        """Mean predicted wrench over the period and the rotor momentum (mean, rate); keeps
        the per-rotor ``e Omega^2`` for the hypotheses. ``map`` over plain floats: several
        times faster than numpy's per-call overhead for 4N = 8..24 rotors."""
        lo, hi = self._w2_lo, self._w2_hi
        w2 = [hi if v > hi else lo if v < lo else v for v in cmd]
        h = hd = 0.0
        if self._lag:
            c = list(map(math.sqrt, w2))
            d = list(map(sub, self._omega, c))
            m1, m21, e = self._m1, self._m21, self._e
            mean_speed = [ci + di * m1 for ci, di in zip(c, d)]
            w2 = [ms * ms + di * di * m21 for ms, di in zip(mean_speed, d)]
            end = [ci + di * e for ci, di in zip(c, d)]
            if self._gyro:
                spin = self._spin
                h = sum(map(mul, spin, mean_speed))
                hd = sum(map(mul, spin, end)) - sum(map(mul, spin, self._omega))
            self._omega = end
        elif self._gyro:
            h = sum(map(mul, self._spin, map(math.sqrt, w2)))
        pw = w2 if self._healthy else list(map(mul, self._eff, w2))
        self._pw = pw
        k0, k1, k2, k3 = self._rows
        return (sum(map(mul, k0, pw)), sum(map(mul, k1, pw)), sum(map(mul, k2, pw)),
                sum(map(mul, k3, pw)) - hd / self.dt_s, h)

    def _observed(self, prev, v, w, b3, pred) -> list:
        """The raw residual: the rigid-body wrench from the state difference minus ``pred``."""
        inv_dt = 1.0 / self.dt_s
        _, v0, w0, b30 = prev
        bx, by, bz = 0.5 * (b3[0] + b30[0]), 0.5 * (b3[1] + b30[1]), 0.5 * (b3[2] + b30[2])
        ax, ay, az = ((v[0] - v0[0]) * inv_dt, (v[1] - v0[1]) * inv_dt,
                      (v[2] - v0[2]) * inv_dt)
        thrust = self._mass * (self._g * bz - (ax * bx + ay * by + az * bz))
        i0, i1, i2, i3, i4, i5, i6, i7, i8 = self._inertia
        dp, dq, dr = (w[0] - w0[0]) * inv_dt, (w[1] - w0[1]) * inv_dt, (w[2] - w0[2]) * inv_dt
        p, q, r = 0.5 * (w[0] + w0[0]), 0.5 * (w[1] + w0[1]), 0.5 * (w[2] + w0[2])
        lx = i0 * p + i1 * q + i2 * r
        ly = i3 * p + i4 * q + i5 * r
        lz = i6 * p + i7 * q + i8 * r + pred[4]
        mx = i0 * dp + i1 * dq + i2 * dr + q * lz - r * ly
        my = i3 * dp + i4 * dq + i5 * dr + r * lx - p * lz
        mz = i6 * dp + i7 * dq + i8 * dr + p * ly - q * lx
        return [thrust - pred[0], mx - pred[1], my - pred[2], mz - pred[3]]

    def _evaluate(self, step: int) -> Isolation | None:
        """Remove the baseline from the filtered residual, normalise, test; isolate when
        due."""
        f2, a, beta, x = self._f2, self._base, self._slope, self._x
        self._n_air += 1
        if self._n_air == 1:           # (re)armed: the baseline starts from here
            a[:] = [f / x for f in f2]
            beta[:] = [0.0] * 4
            self._cov = (1e6, 0.0, self._p_slope_max)
        # RLS with forgetting on phi = (x, 1) (module docstring)
        paa, pax, pxx = self._cov
        ga, gx = paa * x + pax, pax * x + pxx                        # P phi
        lam = self._lam
        den = lam + ga * x + gx
        ka, kx = ga / den, gx / den
        inv_lam = 1.0 / lam
        paa, pax, pxx = (paa - ka * ga) * inv_lam, (pax - ka * gx) * inv_lam, \
            (pxx - kx * gx) * inv_lam
        if pxx > self._p_slope_max:    # bounded covariance: no wind-up without excitation
            s = math.sqrt(self._p_slope_max / pxx)               # P <- S P S, S = diag(1, s)
            pax, pxx = pax * s, self._p_slope_max
        self._cov = (paa, pax, pxx)
        z = [0.0] * 4
        n2 = 0.0
        for c in (0, 1, 2, 3):
            e = f2[c] - a[c] * x - beta[c]
            a[c] += ka * e
            beta[c] += kx * e
            zc = (f2[c] - a[c] * x - beta[c]) * self._inv_scale[c]
            z[c] = zc
            n2 += zc * zc
        self._z, self._norm = tuple(z), math.sqrt(n2)
        thr = self.threshold
        if self._n_air <= self._warmup or n2 <= thr * thr:
            self._quiet()
            return None
        if self._since is None:
            self._since = step
        self._run += 1
        if self.latched is not None:
            return None
        best = self.hypothesis(z)
        if best is None:
            self._cand, self._cand_n = None, 0
            return None
        if best[:2] == self._cand:
            self._cand_n += 1
        else:
            self._cand, self._cand_n = best[:2], 1
        if self._run < self._persist or self._cand_n < self._persist:
            return None
        iso = Isolation(best[0], best[1], best[2], best[3], self._since, step)
        self.latched = iso
        self.isolations.append(iso)
        return iso

    def hypothesis(self, z) -> tuple | None:
        """The isolable best fit of the normalised residual ``z`` (4,): ``(agent, rotor or
        None, fraction, fit error)`` (1-based), None when no hypothesis passes the tests of
        the module docstring; fractions are of the latest period's ``e Omega^2``."""
        z0, z1, z2, z3 = z
        zn = math.sqrt(z0 * z0 + z1 * z1 + z2 * z2 + z3 * z3)
        if zn == 0.0:
            return None
        fits = []                        # (-s_h . z / |s_h|, |s_h|, key) per hypothesis
        for j in range(self.n_agents):
            sx = sy = sw = su = 0.0
            for i in range(4 * j, 4 * j + 4):
                c0, c1, c2, c3 = self._ncols[i]
                pw = self._pw[i]
                if pw > 0.0:
                    sx, sy, sw, su = sx + c0 * pw, sy + c1 * pw, sw + c2 * pw, su + c3 * pw
                    norm = self._ncol_norm[i] * pw
                    fits.append((-(c0 * z0 + c1 * z1 + c2 * z2 + c3 * z3) * pw / norm, norm,
                                 (j + 1, i - 4 * j + 1)))
            norm = math.sqrt(sx * sx + sy * sy + sw * sw + su * su)
            if norm > 0.0:
                fits.append((-(sx * z0 + sy * z1 + sw * z2 + su * z3) / norm, norm, (j + 1, None)))
        cfg = self.config
        # candidates: a fraction in range (module docstring: directions may coincide)
        cands = sorted(((proj / zn, key, proj / norm) for proj, norm, key in fits
                        if cfg.min_fraction <= proj / norm <= cfg.max_fraction),
                       key=lambda c: c[0], reverse=True)
        if not cands:
            return None
        cos, key, fraction = cands[0]
        err = math.sqrt(max(0.0, 1.0 - cos * cos))
        c2 = max(cands[1][0], 0.0) if len(cands) > 1 else 0.0
        if err > cfg.max_fit_error or err > cfg.ambiguity_ratio * math.sqrt(1.0 - c2 * c2):
            return None
        return key[0], key[1], fraction, err


def _body_z(phi: float, theta: float, psi: float) -> tuple[float, float, float]:
    """Third column of the ZYX rotation body FRD -> NED: the body z axis in the world."""
    cf, sf = math.cos(phi), math.sin(phi)
    ct, st = math.cos(theta), math.sin(theta)
    cp, sp = math.cos(psi), math.sin(psi)
    return (cp * st * cf + sp * sf, sp * st * cf - cp * sf, ct * cf)


__all__ = ["DetectorConfig", "Isolation", "ResidualDetector", "ResidualSample"]
