"""The ``odometry`` profile's core: every agent's own estimate -> the one rigid-system state.
Pure (no ROS).

With PX4 (or any autopilot) on each agent, every vehicle already runs a full estimator (EKF2)
and publishes its odometry (``agent_j/odometry``, the PX4 bridge's). Re-filtering those
outputs in a second Kalman filter would treat a filter's correlated output as white
measurements; instead each sample is carried to the system's CG geometrically and the
agents' CG estimates are fused as independent estimates of one quantity.

- **To the CG** (the rigid attachment, ``coquad_model.mass``: lever arm ``r_j`` body FRD,
  relative yaw ``psi_j``, agent frame ``R_wa = R_wb Rz(psi_j)``): ``R_wb = R_wa Rz(psi_j)^T``,
  ``w_b = Rz(psi_j) w_a``, ``p = p_j - R_wb r_j``, ``v = v_j - R_wb (w_b x r_j)``. The
  lever arm turns attitude error into position error: ``var_p += var_theta |r_j|^2`` and
  ``var_v += var_w |r_j|^2`` (first order, isotropic).
- **To the step time** ``t`` from the sample's stamp ``s`` (its latency plus the time to the
  next step: 8 ms for PX4's 100 Hz odometry 5 ms late at 250 Hz): the attitude and body rate
  through the rigid body's dynamics (``coquad_model.dynamics``, the plant's own kernel: eq.
  12-16 with errata 5 and 6, body rates and the rotors' gyroscopic torque; the wrench clipped
  to the rotors' limits, errata 11) under the wrench of the agent commands applied in between
  (``add_commands``; with ``vehicle.quad.motor_time_constant_s`` the rotors' lag too:
  ``RotorTransient`` of ``coquad_model.rotors`` from the speeds the previous command left them
  at, settled at the first), a Smith predictor (O. J. M. Smith, "Closer control of loops with
  dead time", Chem. Eng. Prog. 53(5), 1957). At constant rate instead, the central TLQR's roll
  loop limit-cycles on that delay (src/coquad_estimation/README.md). Without commands (none
  known yet): constant body rate, ``R(t) = R_wb Exp(w_b (t - s))``. The translation with
  them: ``p(t) = p + v (t - s) + dp``, ``v(t) = v + dv``, ``dp`` and ``dv`` the same
  integration's, of the thrust along the carried attitude and gravity (the external forces,
  drag and wind, are not known: zero); without commands at constant velocity. ``var_p +=
  var_v (t - s)^2``.
- **Fusion** of the agents in use: position, velocity and rate by inverse-variance weighting
  per axis (the minimum-variance combination of independent unbiased estimates; Bar-Shalom,
  Li, Kirubarajan, "Estimation with Applications to Tracking and Navigation", 2001, §1.4);
  attitude by the weighted sum of sign-aligned quaternions, normalised (Markley, Cheng,
  Crassidis, Oshman, "Averaging Quaternions", J. Guid. Control Dyn. 30(4), 2007: the
  maximum-likelihood average to second order in the spread). Agents whose errors are
  correlated (a common GNSS error) do not average out: the variance is then optimistic.
- **Gate.** A sample's CG pose against the prediction (the last fused estimate carried at
  constant velocity to the sample's time): the squared Mahalanobis distance of the position
  and attitude (rotation vector) differences, each over the sum of the sample's and the
  prediction's variances, above ``eskf.CHI2_999[6]`` times ``gate_scale`` (the ESKF's gate:
  the 0.999 quantile of chi-square with 6 degrees of freedom) is rejected and counted. A
  metric threshold would not do: two GNSS-grade autopilots disagree by metres, two vision-
  or mocap-grade ones by centimetres.
  The gate holds only while the prediction is fresh: some agent's sample within
  ``agent_timeout_s`` of this one was accepted. When every agent has been rejected that long
  the prediction, not the agents, is wrong (e.g. every autopilot reset its origin): that
  step's samples are accepted without the gate (re-acquisition, counted in ``gate_resets``),
  before the state would degrade at ``position_timeout_s``.
- **Clocks**: a sample stamped more than ``agent_timeout_s`` after the step, or more than
  ``position_timeout_s`` before it (it could not be fused), is counted invalid and left out:
  a vehicle clock not on the estimator's (PX4: ``UXRCE_DDS_SYNCT``; without it PX4 stamps
  time since boot), or a delivery that late.
- **Availability**: as the IMU estimator (``estimator.py``): an agent whose last accepted
  sample is older than ``agent_timeout_s`` is *lost* and left out (the others carry the
  estimate); none within it: the newest samples up to ``position_timeout_s`` old are used;
  older: **degraded** (position and velocity NaN).
"""

from __future__ import annotations

import bisect
from dataclasses import dataclass
import math
from typing import Any

import numpy as np

from coquad_estimation.eskf import CHI2_999, quat_log, rot_exp
from coquad_estimation.estimator import Counters, Measurement
from coquad_estimation.params import EstimatorConfig
from coquad_model import dynamics
from coquad_model import layout as ly
from coquad_model.model import VehicleModel
from coquad_model.rotations import (
    euler_floats_from_quat,
    euler_rates_floats,
    quat_from_euler,
    quat_from_matrix,
    rot_z,
    rotation_from_quat,
)
from coquad_model.rotors import RotorModel, RotorTransient

KIND = "odometry"


@dataclass(frozen=True)
class CgEstimate:
    """One agent's sample carried to the CG: at ``stamp_ns``, variances per axis."""

    stamp_ns: int
    position_ned_m: np.ndarray
    velocity_ned_m_s: np.ndarray
    r_wb: np.ndarray                 # body FRD -> world NED
    rate_frd_rad_s: np.ndarray       # body
    var_position: np.ndarray         # (3,) [m^2]
    var_velocity: np.ndarray         # (3,) [m^2/s^2]
    var_attitude: float              # [rad^2], per axis
    var_rate: float                  # [rad^2/s^2], per axis

    def at(self, t_ns: int) -> CgEstimate:
        """Carried to ``t_ns`` at constant velocity and body rate."""
        if t_ns == self.stamp_ns:
            return self
        dt = (t_ns - self.stamp_ns) * 1e-9
        return self.moved(t_ns, self.r_wb @ rot_exp(self.rate_frd_rad_s * dt),
                          self.rate_frd_rad_s)

    def moved(self, t_ns: int, r_wb: np.ndarray, rate_frd_rad_s: np.ndarray,
              dp_ned_m=0.0, dv_ned_m_s=0.0) -> CgEstimate:
        """At ``t_ns`` with the attitude and rate given, the position at constant velocity
        plus ``dp_ned_m`` and the velocity plus ``dv_ned_m_s``, the variances grown with the
        time."""
        dt = (t_ns - self.stamp_ns) * 1e-9
        return CgEstimate(t_ns, self.position_ned_m + self.velocity_ned_m_s * dt + dp_ned_m,
                          self.velocity_ned_m_s + dv_ned_m_s, r_wb, rate_frd_rad_s,
                          self.var_position + self.var_velocity * dt * dt, self.var_velocity,
                          self.var_attitude + self.var_rate * dt * dt, self.var_rate)


def mahalanobis2(e: CgEstimate, pred: CgEstimate) -> float:
    """Squared Mahalanobis distance of ``e``'s pose from ``pred``'s (6 degrees of freedom:
    position per axis, attitude as the rotation vector of ``R_pred^T R_e``), the two
    estimates independent."""
    dp = e.position_ned_m - pred.position_ned_m
    dth = quat_log(quat_from_matrix(pred.r_wb.T @ e.r_wb))
    return (float(np.sum(dp * dp / (e.var_position + pred.var_position)))
            + float(dth @ dth) / (e.var_attitude + pred.var_attitude))


class OdometryFusion:
    """Args: the vehicle model (lever arms, agent yaws) and the estimator config. The same
    outputs as ``Estimator`` (``state``, ``lost_agents``, ``degraded``, ``status``)."""

    def __init__(self, model: VehicleModel, config: EstimatorConfig) -> None:
        self.model, self.config = model, config
        self.n = model.n_agents
        self.lever_m = np.array(model.mass.agent_positions_m, dtype=float)
        self.r_ba = [rot_z(a.yaw_rad) for a in model.vehicle.agents]
        self.counters = Counters()
        self.rotors = RotorModel(model)
        self._rk4 = dynamics.make_rk4(dynamics.RigidBody.from_model(model))
        self._wrench_t: list[int] = []          # from when each command applies [ns]
        #: what each command makes the rotors produce: the kernel's wrench (dynamics.py),
        #: constant, or with motor lag the rotors' transient from their speeds then
        self._wrenches: list[tuple | RotorTransient] = []
        self.lag = self.rotors.time_constant_s > 0.0
        self.latest: list[CgEstimate | None] = [None] * self.n   # accepted, per agent
        #: per agent, ``latest`` carried to the last step through the commands (continued
        #: from there at the next step: the same RK4 steps as from the stamp, once each)
        self._carried: list[tuple[int, list[float], int] | None] = [None] * self.n
        self.t_ns: int | None = None
        self.fused: CgEstimate | None = None       # the newest fused estimate
        self.current = False                       # fused at the latest step (not degraded)
        self._reacquiring = False                  # this step's samples bypass the gate
        #: [s] the last sample left out for its stamp: how far after (> 0) or before the step
        self.clock_offset_s = 0.0
        c = config
        self._prior = CgEstimate(0, np.array(c.initial_position_ned_m, dtype=float),
                                 np.zeros(3), rotation_from_quat(quat_from_euler(
                                     np.array([0.0, 0.0, c.initial_yaw_rad]))), np.zeros(3),
                                 np.full(3, c.initial_position_std_m ** 2),
                                 np.full(3, c.initial_velocity_std_m_s ** 2),
                                 c.initial_yaw_std_rad ** 2, 0.0)

    # ------------------------------------------------------------------ inputs
    def to_cg(self, m: Measurement) -> CgEstimate:
        """Agent ``m.agent``'s odometry (``position_ned_m``, ``quaternion`` agent FRD -> NED,
        ``velocity_ned_m_s`` of its point, ``rate_frd_rad_s`` agent frame, and variances
        ``var_position`` (3,), ``var_attitude``, ``var_velocity`` (3,), ``var_rate``) -> the
        CG's (module docstring)."""
        j, d = m.agent, m.data
        r_wb = rotation_from_quat(np.asarray(d["quaternion"], dtype=float)) @ self.r_ba[j].T
        w_b = self.r_ba[j] @ np.asarray(d["rate_frd_rad_s"], dtype=float)
        r = self.lever_m[j]
        arm2 = float(r @ r)
        p = np.asarray(d["position_ned_m"], dtype=float) - r_wb @ r
        v = np.asarray(d["velocity_ned_m_s"], dtype=float) - r_wb @ np.cross(w_b, r)
        return CgEstimate(m.stamp_ns, p, v, r_wb, w_b,
                          np.asarray(d["var_position"], dtype=float) + d["var_attitude"] * arm2,
                          np.asarray(d["var_velocity"], dtype=float) + d["var_rate"] * arm2,
                          float(d["var_attitude"]), float(d["var_rate"]))

    def add_commands(self, t_ns: int, agent_commands) -> None:
        """The (N, 4) agent commands the plant applies from ``t_ns`` on (to the next). A set
        with a non-finite value is counted ``invalid`` and left out (the carry goes on under
        the previous set): one NaN would otherwise poison every carry after it."""
        u = np.asarray(agent_commands, dtype=float)
        if not np.isfinite(u).all():
            self.counters.invalid += 1
            return
        if self.lag:
            if self._wrenches:                 # the speeds the last command left them at
                omega0 = self._wrenches[-1].speeds((t_ns - self._wrench_t[-1]) * 1e-9)
            else:                              # none known: settled at this one's
                omega0 = np.sqrt(self.rotors.squared_speeds(u)).ravel()
            w = self.rotors.transient(omega0, u)
        else:
            omega2 = self.rotors.squared_speeds(u)
            f = self.rotors.system_wrench(omega2)
            w = (float(f[0]), (float(f[1]), float(f[2]), float(f[3])),
                 self.rotors.angular_momentum_z(np.sqrt(omega2)), 0.0)
        self._wrench_t.append(t_ns)
        self._wrenches.append(w)
        for j, done in enumerate(self._carried):
            if done is not None and done[2] > t_ns:
                self._carried[j] = None        # carried past it without it (real time): redo
        keep = t_ns - round(self.config.history_s * 1e9)
        old = bisect.bisect_right(self._wrench_t, keep) - 1
        if old > 0:
            del self._wrench_t[:old], self._wrenches[:old]

    def carry(self, e: CgEstimate, t_ns: int, j: int | None = None) -> CgEstimate:
        """``e`` carried to ``t_ns`` through the rigid body's dynamics under the commands
        applied in between (when known; else at constant velocity and rate). ``j``: the
        agent whose ``latest`` ``e`` is (continues its last carry)."""
        ts, ws = self._wrench_t, self._wrenches
        if t_ns <= e.stamp_ns or not ts or ts[0] > e.stamp_ns:
            return e.at(t_ns)
        done = self._carried[j] if j is not None else None
        if done is not None and done[0] == e.stamp_ns and done[2] <= t_ns:
            s, x = done[2], done[1]
        else:
            s, x = e.stamp_ns, [0.0] * 6 + [*quat_from_matrix(e.r_wb), *e.rate_frd_rad_s]
        i = bisect.bisect_right(ts, s) - 1
        while s < t_ns:
            end = min(t_ns, ts[i + 1]) if i + 1 < len(ts) else t_ns
            if end > s:
                w = ws[i]
                if self.lag:
                    a, b = (s - ts[i]) * 1e-9, (end - ts[i]) * 1e-9
                    x = self._rk4(x, b - a, w.wrench(a), w.wrench(0.5 * (a + b)), w.wrench(b),
                                  (0.0, 0.0, 0.0))
                else:
                    x = self._rk4(x, (end - s) * 1e-9, w, w, w, (0.0, 0.0, 0.0))
                s = end
            i += 1
        if j is not None:
            self._carried[j] = (e.stamp_ns, x, t_ns)
        # x[0:6]: the displacement and velocity beyond constant velocity (started at zero)
        qn = np.array(x[6:10])
        return e.moved(t_ns, rotation_from_quat(qn / np.linalg.norm(qn)), np.array(x[10:13]),
                       np.array(x[0:3]), np.array(x[3:6]))

    # ------------------------------------------------------------------ step
    def step(self, t_ns: int, measurements: list[Measurement]) -> np.ndarray:
        """Fuse the odometry that arrived with step ``t_ns``; return the (15,) state at it."""
        ahead = round(self.config.agent_timeout_s * 1e9)
        behind = round(self.config.position_timeout_s * 1e9)
        for m in measurements:
            if m.kind != KIND:
                raise ValueError(f"the odometry profile fuses odometry, not {m.kind!r}")
        self._reacquiring = False
        for m in sorted(measurements, key=Measurement.key):
            if not t_ns - behind <= m.stamp_ns <= t_ns + ahead:
                self.counters.invalid += 1     # a clock not on the estimator's (module)
                self.clock_offset_s = (m.stamp_ns - t_ns) * 1e-9
                continue
            self._offer(m)
        self.t_ns = t_ns
        fused = self._fuse(t_ns)
        self.current = fused is not None
        if fused is not None:
            self.fused = fused
        return self.state()

    def _offer(self, m: Measurement) -> None:
        j, c = m.agent, self.config
        last = self.latest[j]
        if last is not None and m.stamp_ns <= last.stamp_ns:
            self.counters.too_old += 1
            return
        cg = self.to_cg(m)
        ok = True
        gated = self.current and c.gate_scale > 0 and not self._reacquiring
        if gated and not self._fresh(m.stamp_ns):
            # every agent rejected too long: re-acquire on the whole step's samples (the
            # others gated against the stale prediction would be rejected once more)
            gated, self._reacquiring = False, True
            self.counters.gate_resets += 1
        if gated:
            ok = mahalanobis2(cg, self.fused.at(m.stamp_ns)) <= CHI2_999[6] * c.gate_scale
        self.counters.add(self.counters.accepted if ok else self.counters.rejected, KIND, j)
        if ok:
            self.latest[j] = cg

    def _fresh(self, stamp_ns: int) -> bool:
        """Some agent's sample accepted within ``agent_timeout_s`` before ``stamp_ns``."""
        lim = round(self.config.agent_timeout_s * 1e9)
        return any(e is not None and stamp_ns - e.stamp_ns <= lim for e in self.latest)

    def _fuse(self, t_ns: int) -> CgEstimate | None:
        c = self.config
        fresh = round(c.agent_timeout_s * 1e9)
        stale = round(c.position_timeout_s * 1e9)
        have = [(j, e) for j, e in enumerate(self.latest) if e is not None]
        use = [(j, e) for j, e in have if t_ns - e.stamp_ns <= fresh]
        if not use:
            use = [(j, e) for j, e in have if t_ns - e.stamp_ns <= stale]
        if not use:
            return None
        est = [self.carry(e, t_ns, j) for j, e in use]
        w_p = np.array([1.0 / e.var_position for e in est])        # (k, 3)
        w_v = np.array([1.0 / e.var_velocity for e in est])
        w_a = np.array([1.0 / e.var_attitude for e in est])
        w_w = np.array([1.0 / e.var_rate for e in est])
        p = (w_p * [e.position_ned_m for e in est]).sum(axis=0) / w_p.sum(axis=0)
        v = (w_v * [e.velocity_ned_m_s for e in est]).sum(axis=0) / w_v.sum(axis=0)
        w = (w_w[:, None] * [e.rate_frd_rad_s for e in est]).sum(axis=0) / w_w.sum()
        q0 = quat_from_matrix(est[0].r_wb)
        q = np.zeros(4)
        for wa, e in zip(w_a, est):
            qe = quat_from_matrix(e.r_wb)
            q += wa * (qe if qe @ q0 >= 0.0 else -qe)
        q /= np.linalg.norm(q)
        return CgEstimate(t_ns, p, v, rotation_from_quat(q), w, 1.0 / w_p.sum(axis=0),
                          1.0 / w_v.sum(axis=0), 1.0 / w_a.sum(), 1.0 / w_w.sum())

    # ------------------------------------------------------------------ outputs
    def lost_agents(self) -> list[int]:
        """Agents (0-based) without an accepted sample for ``agent_timeout_s``."""
        if self.t_ns is None:
            return []
        lim = round(self.config.agent_timeout_s * 1e9)
        return [j for j, e in enumerate(self.latest)
                if e is None or self.t_ns - e.stamp_ns > lim]

    @property
    def degraded(self) -> bool:
        """No agent's sample accepted within ``position_timeout_s`` (before the first one:
        from ``position_timeout_s`` on, as the IMU estimator)."""
        if self.t_ns is None:
            return True
        if all(e is None for e in self.latest):
            return self.t_ns > round(self.config.position_timeout_s * 1e9)
        return not self.current

    def state(self) -> np.ndarray:
        """(15,) state at the latest step (the prior before any sample, the last fused
        attitude when degraded); NaN position and velocity when degraded."""
        e = self.fused if self.fused is not None else self._prior
        q = quat_from_matrix(e.r_wb)
        euler = euler_floats_from_quat(q.tolist())
        w = e.rate_frd_rad_s.tolist()
        x = np.array([*e.position_ned_m, *e.velocity_ned_m_s, *euler,
                      *euler_rates_floats(euler, w), *w])
        if self.degraded:
            x[ly.POSITION] = math.nan
            x[ly.VELOCITY] = math.nan
        return x

    def status(self) -> dict[str, Any]:
        """Counters and availability, for the diagnostics (the keys of ``Estimator``'s)."""
        c = self.counters
        e = self.fused if self.fused is not None else self._prior
        return {"degraded": self.degraded, "lost_agents": [j + 1 for j in self.lost_agents()],
                "accepted": dict(c.accepted), "rejected": dict(c.rejected),
                "too_old": c.too_old, "invalid": c.invalid, "gate_resets": c.gate_resets,
                "replayed_steps": 0,
                "position_std_m": float(math.sqrt(e.var_position.sum())),
                "attitude_std_rad": float(math.sqrt(3.0 * e.var_attitude))}
