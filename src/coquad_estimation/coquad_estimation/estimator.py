"""The estimator core: every agent's sensors -> the one rigid-system state. Pure (no ROS).

``Estimator.step(t_ns, imus, measurements)`` is the whole per-step work of the ``estimator``
node: the IMU of every agent at ``t_k`` and the measurements that arrived with step k (any
stamp up to ``t_k``); it returns the (15,) state of ``coquad_model.layout`` at ``t_k``.

- **Virtual CG IMU.** The agents' IMUs are rotated into the body frame (``R_ba`` of the agent's
  relative yaw) and averaged: ``w_m = mean R_ba w_j``; the specific force of a rigid body at a
  point ``r`` is ``f_r = f + alpha x r + w x (w x r)``, so the CG's is
  ``f = mean R_ba f_j - w x (w x r_mean)`` (``alpha x r_mean`` neglected, and ``w`` the raw
  rate: ``r_mean``, the mean lever arm, is a few cm). The averaged biases are one bias of
  the virtual IMU; averaging N independent IMUs divides the noise densities by ``sqrt(N)``.
- **Latency.** Measurements are fused at their stamp, not at their arrival: the filter keeps
  the last ``history_s`` of steps (state, covariance, IMU input, measurements); a measurement
  stamped ``t_m`` in ``(t_i, t_i+1]`` is inserted there and the filter is re-run from ``t_i``
  over the stored inputs and measurements (exact re-filtering, the "recompute" approach of
  e.g. Larsen et al., "Incorporation of time delayed measurements in a discrete-time Kalman
  filter", CDC 1998, §2). The gate decision of a measurement is taken once, at its first
  fusion, and kept on replays (so counts and replays agree). Between two steps the IMU input
  is the mean of the two ends (trapezoid).
- **Outliers** fail the chi-square innovation gate (``eskf.CHI2_999`` times ``gate_scale``)
  and are counted per agent and sensor. The gate is open until every agent gave a first fix,
  and for the next measurement of a sensor rejected ``gate_reset_count`` times in a row (the
  filter, not the sensor, is then wrong: e.g. after a touchdown or a long outage).
- **Availability.** An agent whose position source has given nothing accepted for
  ``agent_timeout_s`` is *lost* (reported, the others carry the estimate); when no position
  fix at all was accepted for ``position_timeout_s`` the estimate is **degraded**: the
  published position and velocity are NaN (the contract's "no usable state": the controller
  holds, then engages its failsafe), until a fix is accepted again.
"""

from __future__ import annotations

from dataclasses import dataclass, field
import math
from typing import Any

import numpy as np

from coquad_estimation.eskf import CHI2_999, Eskf, ProcessNoise, quat_mul, rot
from coquad_estimation.params import EstimatorConfig
from coquad_model import layout as ly
from coquad_model.model import VehicleModel
from coquad_model.rotations import euler_floats_from_quat, euler_rates_floats, quat_from_euler

KIND_ORDER = {"mocap": 0, "gnss": 1, "baro": 2, "mag": 3, "odometry": 4}
POSITION_KINDS = ("mocap", "gnss")


@dataclass
class Measurement:
    """One measurement: ``kind`` (mocap, gnss, baro, mag, odometry), agent (0-based), stamp,
    data.

    mocap: ``position_ned_m``, ``quaternion`` (agent FRD -> NED); gnss: ``position_ned_m``,
    ``velocity_ned_m_s`` (either may be None); baro: ``altitude_m``; mag: ``field_frd_t``;
    odometry: as ``OdometryFusion.to_cg`` takes it (odometry_fusion.py)."""

    kind: str
    agent: int
    stamp_ns: int
    data: dict
    decision: bool | None = None       # gate decision at the first fusion

    def key(self) -> tuple[int, int, int]:
        return self.stamp_ns, KIND_ORDER[self.kind], self.agent


@dataclass
class _Entry:
    t_ns: int
    gyro: np.ndarray            # virtual CG IMU at t
    accel: np.ndarray
    filt: Eskf | None = None    # posterior at t (every measurement stamped <= t fused)
    meas: list[Measurement] = field(default_factory=list)    # stamped in (t, t_next]


@dataclass
class Counters:
    accepted: dict = field(default_factory=dict)     # (kind, agent) -> n
    rejected: dict = field(default_factory=dict)
    too_old: int = 0
    #: a message that cannot be a measurement (NaN, no rotation); odometry: also a sample
    #: stamped out of the step's window (a vehicle clock not on ours), a non-finite command
    invalid: int = 0
    gate_resets: int = 0
    replayed_steps: int = 0

    def add(self, table: dict, kind: str, agent: int) -> None:
        table[kind, agent] = table.get((kind, agent), 0) + 1


class Estimator:
    """Args: the vehicle model (lever arms, agent yaws, gravity) and the estimator config."""

    def __init__(self, model: VehicleModel, config: EstimatorConfig) -> None:
        self.model, self.config = model, config
        self.n = n = model.n_agents
        self.lever_m = np.array(model.mass.agent_positions_m, dtype=float)
        self.lever_mean = self.lever_m.mean(axis=0)
        yaws = [a.yaw_rad for a in model.vehicle.agents]
        self.r_ba = [np.array([[math.cos(y), -math.sin(y), 0.0],
                               [math.sin(y), math.cos(y), 0.0], [0.0, 0.0, 1.0]]) for y in yaws]
        self.q_ab = [np.array([math.cos(0.5 * y), 0.0, 0.0, -math.sin(0.5 * y)]) for y in yaws]
        c = config
        root_n = math.sqrt(n)
        # the virtual IMU's model error is common to every agent: not divided by sqrt(N)
        self.noise = ProcessNoise(math.hypot(c.accel_noise_density / root_n,
                                             c.accel_model_noise),
                                  c.gyro_noise_density / root_n,
                                  c.accel_bias_walk / root_n, c.gyro_bias_walk / root_n)
        self.gravity = model.vehicle.gravity_m_s2
        self.hist: list[_Entry] = []
        self.counters = Counters()
        self.last_fix_ns: list[int | None] = [None] * n
        self.any_fix_ns: int | None = None
        self.first_fix = [False] * n
        self.t_ns: int | None = None
        self.gyro_now = np.zeros(3)
        self._history_ns = round(c.history_s * 1e9)
        self._streak: dict[tuple[str, int], int] = {}

    # ------------------------------------------------------------------ inputs
    def virtual_imu(self, imus) -> tuple[np.ndarray, np.ndarray]:
        """``imus``: per agent ``(gyro (3,), accel (3,))`` in its own frame -> CG IMU."""
        w = sum(self.r_ba[j] @ np.asarray(g, dtype=float) for j, (g, _) in enumerate(imus))
        f = sum(self.r_ba[j] @ np.asarray(a, dtype=float) for j, (_, a) in enumerate(imus))
        w = w / len(imus)
        f = f / len(imus)
        # raw rates (no bias correction): the input must not depend on what was fused yet,
        # so that a replay with a delayed measurement sees the same inputs
        f = f - np.cross(w, np.cross(w, self.lever_mean))
        return w, f

    def _initial_filter(self) -> Eskf:
        c = self.config
        e = Eskf(self.noise, self.gravity)
        e.p = np.array(c.initial_position_ned_m, dtype=float)
        e.q = quat_from_euler(np.array([0.0, 0.0, c.initial_yaw_rad]))
        e.P = np.diag([c.initial_position_std_m**2] * 3 + [c.initial_velocity_std_m_s**2] * 3
                      + [c.initial_attitude_std_rad**2] * 2 + [c.initial_yaw_std_rad**2]
                      + [c.accel_bias_std**2] * 3 + [c.gyro_bias_std**2] * 3)
        return e

    # ------------------------------------------------------------------ step
    def step(self, t_ns: int, imus, measurements: list[Measurement]) -> np.ndarray:
        """Fuse step k (``t_ns``); return the (15,) state at ``t_ns`` (see ``state``)."""
        gyro, accel = self.virtual_imu(imus)
        entry = _Entry(t_ns, gyro, accel)
        self.gyro_now = gyro
        start = len(self.hist)          # first entry whose posterior must be (re)computed
        if not self.hist:
            entry.filt = self._initial_filter()
            self.hist.append(entry)
            start = 1
        else:
            self.hist.append(entry)
            start = len(self.hist) - 1
        for m in sorted(measurements, key=Measurement.key):
            i = self._interval(m.stamp_ns)
            if i is None:
                self.counters.too_old += 1
                continue
            self.hist[i].meas.append(m)
            start = min(start, i + 1)
        if len(self.hist) == 1:         # the first step: its measurements at t_0
            first = self.hist[0]
            for m in first.meas:
                self._fuse(first.filt, m)
            first.meas.clear()
        for i in range(max(start, 1), len(self.hist)):
            self._run_interval(i - 1)
            if i < len(self.hist) - 1:
                self.counters.replayed_steps += 1
        self.t_ns = t_ns
        self._trim()
        return self.state()

    def _interval(self, stamp_ns: int) -> int | None:
        """Index i of the entry with ``t_i < stamp <= t_i+1`` (the last one for a stamp at
        or after ``t_k``); None when older than the history."""
        h = self.hist
        if len(h) == 1:
            return 0                      # the first step: fused into the initial posterior
        if stamp_ns >= h[-1].t_ns:
            return len(h) - 2
        if stamp_ns <= h[0].t_ns:
            return None
        lo, hi = 0, len(h) - 1            # t_lo < stamp <= t_hi
        while hi - lo > 1:
            mid = (lo + hi) // 2
            if h[mid].t_ns < stamp_ns:
                lo = mid
            else:
                hi = mid
        return lo

    def _run_interval(self, i: int) -> None:
        a, b = self.hist[i], self.hist[i + 1]
        f = a.filt.copy()
        gyro = 0.5 * (a.gyro + b.gyro)
        accel = 0.5 * (a.accel + b.accel)
        t = a.t_ns
        for m in sorted(a.meas, key=Measurement.key):
            f.propagate(gyro, accel, (m.stamp_ns - t) * 1e-9)
            t = m.stamp_ns
            self._fuse(f, m, gyro)
        f.propagate(gyro, accel, (b.t_ns - t) * 1e-9)
        b.filt = f

    def _trim(self) -> None:
        while len(self.hist) > 2 and self.hist[-1].t_ns - self.hist[1].t_ns > self._history_ns:
            self.hist.pop(0)

    # ------------------------------------------------------------------ fusion
    def _gate(self, dof: int) -> float | None:
        if self.config.gate_scale <= 0 or not all(self.first_fix):
            return None
        return CHI2_999[dof] * self.config.gate_scale

    def _fuse(self, f: Eskf, m: Measurement, gyro=None) -> None:
        c, j = self.config, m.agent
        first = m.decision is None
        if not first and not m.decision:
            return
        gate = None if not first else self._gate(6 if m.kind == "mocap" else 3)
        streak = self._streak.get((m.kind, j), 0)
        if gate is not None and streak >= c.gate_reset_count > 0:
            gate = None                   # rejected too often in a row: the filter is off
        if m.kind == "mocap":
            q_body = quat_mul(m.data["quaternion"], self.q_ab[j])
            ok, _ = f.pose_update(m.data["position_ned_m"], q_body, self.lever_m[j],
                                  c.mocap_position_std_m, c.mocap_attitude_std_rad, gate)
        elif m.kind == "gnss":
            ok = True
            if m.data.get("position_ned_m") is not None:
                sd = (c.gnss_horizontal_std_m, c.gnss_horizontal_std_m, c.gnss_vertical_std_m)
                ok, _ = f.position_update(m.data["position_ned_m"], self.lever_m[j], sd, gate)
            if ok and m.data.get("velocity_ned_m_s") is not None:
                f.velocity_update(m.data["velocity_ned_m_s"],
                                  gyro if gyro is not None else self.gyro_now,
                                  self.lever_m[j], c.gnss_velocity_std_m_s, gate)
        elif m.kind == "baro":
            ok, _ = f.altitude_update(m.data["altitude_m"], self.lever_m[j], c.baro_std_m,
                                      None if gate is None else CHI2_999[1] * c.gate_scale)
        elif m.kind == "mag":
            field_b = self.r_ba[j] @ np.asarray(m.data["field_frd_t"], dtype=float)
            ok, _ = f.field_update(field_b, c.mag_field_ned_t, c.mag_std_t, gate)
        else:
            raise ValueError(f"unknown measurement kind {m.kind!r}")
        if first:
            m.decision = ok
            self._streak[m.kind, j] = 0 if ok else streak + 1
            if ok and gate is None and streak:
                self.counters.gate_resets += 1
            self.counters.add(self.counters.accepted if ok else self.counters.rejected,
                              m.kind, j)
            if ok and m.kind in POSITION_KINDS:
                self.first_fix[j] = True
                if self.last_fix_ns[j] is None or m.stamp_ns > self.last_fix_ns[j]:
                    self.last_fix_ns[j] = m.stamp_ns
                if self.any_fix_ns is None or m.stamp_ns > self.any_fix_ns:
                    self.any_fix_ns = m.stamp_ns

    # ------------------------------------------------------------------ outputs
    @property
    def filter(self) -> Eskf:
        return self.hist[-1].filt

    def lost_agents(self) -> list[int]:
        """Agents (0-based) without an accepted position fix for ``agent_timeout_s``."""
        if self.t_ns is None:
            return []
        lim = round(self.config.agent_timeout_s * 1e9)
        return [j for j in range(self.n)
                if self.last_fix_ns[j] is None or self.t_ns - self.last_fix_ns[j] > lim]

    @property
    def degraded(self) -> bool:
        """No position fix accepted for ``position_timeout_s`` (or never)."""
        if self.t_ns is None:
            return True
        if self.any_fix_ns is None:
            return self.t_ns > round(self.config.position_timeout_s * 1e9)
        return self.t_ns - self.any_fix_ns > round(self.config.position_timeout_s * 1e9)

    def state(self) -> np.ndarray:
        """(15,) state at the latest step: NaN position and velocity when degraded."""
        f = self.filter
        euler = euler_floats_from_quat(f.q.tolist())
        w = (self.gyro_now - f.bg).tolist()
        x = np.array([*f.p, *f.v, *euler, *euler_rates_floats(euler, w), *w])
        if self.degraded:
            x[ly.POSITION] = math.nan
            x[ly.VELOCITY] = math.nan
        return x

    def std(self) -> np.ndarray:
        """(15,) standard deviations of the error state."""
        return np.sqrt(np.diag(self.filter.P))

    def status(self) -> dict[str, Any]:
        """Counters and availability, for the diagnostics."""
        c = self.counters
        return {"degraded": self.degraded, "lost_agents": [j + 1 for j in self.lost_agents()],
                "accepted": dict(c.accepted), "rejected": dict(c.rejected),
                "too_old": c.too_old, "invalid": c.invalid, "gate_resets": c.gate_resets,
                "replayed_steps": c.replayed_steps,
                "position_std_m": float(np.sqrt(np.trace(self.filter.P[0:3, 0:3]))),
                "attitude_std_rad": float(np.sqrt(np.trace(self.filter.P[6:9, 6:9]))),
                "accel_bias_m_s2": self.filter.ba.tolist(),
                "gyro_bias_rad_s": self.filter.bg.tolist(),
                "body_rotation": rot(self.filter.q).tolist()}
