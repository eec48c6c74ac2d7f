"""Simulated sensors of every agent: motion capture, IMU, GNSS, barometer, magnetometer, and
the agent's own autopilot estimate (odometry). Pure.

What hardware measures instead of the plant's true state. Each agent carries its
own sensors at its mounting point on the structure (``VehicleModel.mass.agent_positions_m``,
the lever arm ``r_j`` from the system CG, body FRD, and the relative yaw ``psi_j``): the agent
frame is ``R_wa = R_wb Rz(psi_j)``, its origin at ``p_j = p + R_wb r_j``.

Profiles (``sensing.profile``): ``ideal`` (no sensors: the sim publishes the state as before),
``mocap`` (motion capture + IMU), ``outdoor`` (GNSS + barometer + magnetometer + IMU),
``odometry`` (each agent's autopilot estimate, what a PX4 publishes as ``vehicle_odometry``).

Every sensor samples at its own rate on a fixed grid ``t_i = i / rate`` (integer ns), is
stamped with ``t_i`` and released at the first control step ``t_k >= t_i + latency``. Between
two control steps the truth is interpolated (position: cubic Hermite on position and velocity;
attitude: slerp; velocity: linear), exact to O(dt^4) for the smooth motion of a 4 ms step.

Models (Gaussian noises, white but the odometry's, each sensor and agent its own generator
spawned from ``SeedSequence(sensing.seed)``: the same seed gives the same run):

- motion capture: ``p_m = p_j + n_p``, ``R_m = R_wa Exp(n_theta)`` (attitude noise as a
  rotation vector in the agent frame); Bernoulli dropouts; an outage of one agent or of all
  (``outage_agent`` -1) and a single injected outlier (a fixed offset) for the tests.
- IMU (IEEE Std 952-1997 / Solà 2017, "Quaternion kinematics for the error-state Kalman
  filter", arXiv:1711.02508, §4.4 "The IMU" and §5.3.1 true-state kinematics):
  ``w_m = R_ba^T w + b_g + n_g``, ``a_m = R_ba^T (R_wb^T (a_j - g) ) + b_a + n_a`` with the
  acceleration of the agent's point ``a_j = a + R_wb (alpha x r_j + w x (w x r_j))``; white
  noise of density ``N`` sampled at the control rate: ``sigma_d = N sqrt(rate)``; bias random
  walk ``b_{k+1} = b_k + B sqrt(dt) n_k`` (Solà §5.4.3, random-walk impulses
  ``sigma^2 dt``), initial bias drawn ``N(0, bias_std^2)`` per axis.
  The acceleration at ``t_k`` is the one at the end of the period just integrated (the
  commands of step k are not known yet); on the ground the vehicle is at rest.
- GNSS: antenna at the agent's origin, ``p_m = p_j + n`` (horizontal and vertical std),
  ``v_m = v_j + n``; published as latitude/longitude/altitude about an origin
  (``ned_to_geodetic``: local tangent plane, small-distance spherical approximation).
- barometer: ISA troposphere ``P = P0 (1 - 2.25577e-5 h)^5.25588`` (ICAO Doc 7488), ``h``
  the altitude of the agent above the origin, plus white pressure noise.
- magnetometer: a constant Earth field ``m`` (world NED) seen in the agent frame,
  ``m_a = R_wa^T m + n``.
- odometry (the agent's own estimator, e.g. PX4's EKF2): the agent's pose ``p_j``, ``R_wa``,
  its point velocity ``v_j = v + R_wb (w x r_j)`` (world NED) and body rate ``R_ba^T w``, each
  with an error that is a first-order Gauss-Markov process (a filter's error is correlated
  in time; Gelb, "Applied Optimal Estimation", 1974, Table 3.4-1): sampled every ``dt``,
  ``e_{i+1} = phi e_i + sigma sqrt(1 - phi^2) n_i``, ``phi = exp(-dt / tau)``, started at
  its stationary distribution ``N(0, sigma^2)`` (``tau`` 0: white); the attitude error is a
  rotation vector in the agent frame, ``R_m = R_wa Exp(e_theta)``.
"""

from __future__ import annotations

from dataclasses import dataclass
import math

import numpy as np

from coquad_model.geodesy import (
    altitude_from_pressure,
    geodetic_to_ned,
    ned_to_geodetic,
    pressure_from_altitude,
)
from coquad_model.model import VehicleModel
from coquad_model.rotations import quat_from_matrix, rot_z, rotation_from_quat
from coquad_model.sensing import PROFILE_KINDS
from coquad_model.sensor_kinds import KINDS as SENSOR_KINDS
from coquad_sim.sensor_params import (
    SENSING_PROFILES,
    SENSOR_PARAMETERS,
    SensorConfig,
    sensor_config,
)

__all__ = ["SENSING_PROFILES", "SENSOR_PARAMETERS", "SensorConfig", "sensor_config", "Sample",
           "SensorSuite", "Truth", "interpolate", "ned_to_geodetic", "geodetic_to_ned",
           "pressure_from_altitude", "altitude_from_pressure"]

@dataclass
class Truth:
    """The true rigid state at one instant: what the sensors sample."""

    t_ns: int
    position_ned_m: np.ndarray
    velocity_ned_m_s: np.ndarray
    quaternion: np.ndarray          # (w, x, y, z), body FRD -> world NED
    body_rate_frd_rad_s: np.ndarray
    accel_ned_m_s2: np.ndarray      # CG acceleration, world NED
    angular_accel_frd_rad_s2: np.ndarray


@dataclass(frozen=True)
class Sample:
    """One measurement of one agent's sensor: ``kind`` one of ``KINDS``, ``data`` the keys
    its module of ``coquad_model.sensor_kinds`` names (what its channels' ``fill`` reads)."""

    kind: str
    agent: int              # 0-based
    stamp_ns: int           # when the measurement was taken
    data: dict


#: the registry's order (a new kind goes at its end and here among the late kinds)
KINDS = tuple(SENSOR_KINDS)
#: the generators of these kinds come after the IMU biases' (so that adding a kind changed
#: no other kind's noise)
_LATE_KINDS = ("odometry",)


def _slerp(q0: np.ndarray, q1: np.ndarray, s: float) -> np.ndarray:
    d = float(q0 @ q1)
    if d < 0.0:
        q1, d = -q1, -d
    if d > 0.9995:
        q = q0 + s * (q1 - q0)
        return q / np.linalg.norm(q)
    th = math.acos(d)
    return (math.sin((1 - s) * th) * q0 + math.sin(s * th) * q1) / math.sin(th)


def truth_of(plant, t_ns: int) -> Truth:
    """The plant's (``coquad_sim.plant.Plant``) true state at ``t_ns``; on the ground the
    accelerations are zero (the contact holds it), as arrays like in flight: the sensors
    interpolate between a landed step and an airborne one."""
    x = plant.rigid_state
    if plant.landed:
        acc, ang = np.zeros(3), np.zeros(3)
    else:
        d = plant.derivative()
        acc, ang = np.asarray(d[3:6], dtype=float), np.asarray(d[10:13], dtype=float)
    return Truth(t_ns, x[0:3], x[3:6], x[6:10], x[10:13], acc, ang)


def interpolate(a: Truth, b: Truth, t_ns: int) -> Truth:
    """The truth at ``a.t_ns <= t_ns <= b.t_ns``: cubic Hermite position, slerp attitude,
    linear velocity, rates and accelerations."""
    h = (b.t_ns - a.t_ns) * 1e-9
    if h <= 0.0 or t_ns >= b.t_ns:
        return b
    s = (t_ns - a.t_ns) * 1e-9 / h
    h00, h10 = 2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s
    h01, h11 = -2 * s**3 + 3 * s**2, s**3 - s**2
    p = (h00 * a.position_ned_m + h10 * h * a.velocity_ned_m_s + h01 * b.position_ned_m
         + h11 * h * b.velocity_ned_m_s)

    def lin(x, y):
        return (1 - s) * x + s * y
    return Truth(t_ns, p, lin(a.velocity_ned_m_s, b.velocity_ned_m_s),
                 _slerp(a.quaternion, b.quaternion, s),
                 lin(a.body_rate_frd_rad_s, b.body_rate_frd_rad_s),
                 lin(a.accel_ned_m_s2, b.accel_ned_m_s2),
                 lin(a.angular_accel_frd_rad_s2, b.angular_accel_frd_rad_s2))


def _so3_exp(v: np.ndarray) -> np.ndarray:
    th = float(np.linalg.norm(v))
    k = np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])
    if th < 1e-12:
        return np.eye(3) + k
    return np.eye(3) + math.sin(th) / th * k + (1 - math.cos(th)) / th**2 * (k @ k)


class _Schedule:
    """Sample instants ``i / rate`` (integer ns) of one sensor, and its latency."""

    def __init__(self, rate_hz: float, latency_s: float) -> None:
        self.rate_hz = rate_hz
        self.latency_ns = round(latency_s * 1e9)
        self.next_i = 0

    def due(self, t_prev_ns: int, t_ns: int) -> list[int]:
        """Sample instants in ``(t_prev_ns, t_ns]`` (``[0, t_ns]`` the first time)."""
        out = []
        while True:
            t = round(self.next_i * 1e9 / self.rate_hz)
            if t > t_ns:
                return out
            if t > t_prev_ns or t_prev_ns < 0:
                out.append(t)
            self.next_i += 1


class SensorSuite:
    """Every agent's sensors of one profile. Call ``step(truth)`` once per control step with
    the true state at ``t_k`` (increasing); it returns the samples released at ``t_k`` in a
    fixed order (kind, stamp, agent)."""

    def __init__(self, model: VehicleModel, config: SensorConfig, control_rate_hz: float
                 ) -> None:
        self.model, self.config = model, config
        self.n = model.n_agents
        self.kinds = PROFILE_KINDS[config.profile]
        self.control_rate_hz = control_rate_hz
        self.g_ned = np.array([0.0, 0.0, model.vehicle.gravity_m_s2])
        self.lever_m = np.array(model.mass.agent_positions_m, dtype=float)
        self.r_ba = [rot_z(a.yaw_rad) for a in model.vehicle.agents]
        c = config
        self.schedules = {k: _Schedule(c[f"{k}.rate_hz"], c[f"{k}.latency_s"])
                          for k in self.kinds if k != "imu"}
        early = [k for k in KINDS if k not in _LATE_KINDS]
        order = [*early, None, *_LATE_KINDS]          # None: the biases' generator
        seeds = np.random.SeedSequence(c["seed"]).spawn(len(order) * self.n)
        self.rng = {(kind, j): np.random.default_rng(seeds[i * self.n + j])
                    for i, kind in enumerate(order) if kind for j in range(self.n)}
        bias_seed = seeds[len(early) * self.n]
        dt = 1.0 / control_rate_hz
        self.dt_s = dt
        self._imu_sigma = (c["imu.gyro_noise_density_rad_s_rthz"] * math.sqrt(control_rate_hz),
                           c["imu.accel_noise_density_m_s2_rthz"] * math.sqrt(control_rate_hz))
        self._walk_sigma = (c["imu.gyro_bias_walk_rad_s2_rthz"] * math.sqrt(dt),
                            c["imu.accel_bias_walk_m_s3_rthz"] * math.sqrt(dt))
        bias_rng = np.random.default_rng(bias_seed)
        self.gyro_bias = bias_rng.normal(size=(self.n, 3)) * c["imu.gyro_bias_std_rad_s"]
        self.accel_bias = bias_rng.normal(size=(self.n, 3)) * c["imu.accel_bias_std_m_s2"]
        self._prev: Truth | None = None
        self._pending: list[tuple[int, int, int, Sample]] = []
        self._outlier_done = False
        #: odometry errors (n, 12): position, attitude, velocity, rate; drawn at a first sample
        self._odometry_error = np.zeros((self.n, 12))
        self._odometry_error_started = [False] * self.n
        self.dropped = [0] * self.n
        self.outlier_injected = 0

    # ------------------------------------------------------------------ geometry
    def agent_pose(self, x: Truth, j: int) -> tuple[np.ndarray, np.ndarray]:
        """(position NED, R_wa) of agent j's frame."""
        r_wb = rotation_from_quat(x.quaternion)
        return x.position_ned_m + r_wb @ self.lever_m[j], r_wb @ self.r_ba[j]

    def agent_velocity(self, x: Truth, j: int) -> np.ndarray:
        r_wb = rotation_from_quat(x.quaternion)
        return x.velocity_ned_m_s + r_wb @ np.cross(x.body_rate_frd_rad_s, self.lever_m[j])

    # ------------------------------------------------------------------ models
    def ideal_imu(self, x: Truth, j: int) -> tuple[np.ndarray, np.ndarray]:
        """Noise- and bias-free (gyro, specific force) of agent j, agent frame FRD."""
        r_wb = rotation_from_quat(x.quaternion)
        w, al, r = x.body_rate_frd_rad_s, x.angular_accel_frd_rad_s2, self.lever_m[j]
        a_j = x.accel_ned_m_s2 + r_wb @ (np.cross(al, r) + np.cross(w, np.cross(w, r)))
        f_b = r_wb.T @ (a_j - self.g_ned)
        r_ba = self.r_ba[j]
        return r_ba.T @ w, r_ba.T @ f_b

    def _imu(self, x: Truth, j: int) -> Sample:
        gyro, acc = self.ideal_imu(x, j)
        rng = self.rng["imu", j]
        sg, sa = self._imu_sigma
        n = rng.normal(size=12)
        gyro = gyro + self.gyro_bias[j] + sg * n[0:3]
        acc = acc + self.accel_bias[j] + sa * n[3:6]
        wg, wa = self._walk_sigma
        self.gyro_bias[j] += wg * n[6:9]
        self.accel_bias[j] += wa * n[9:12]
        return Sample("imu", j, x.t_ns, {"gyro_frd_rad_s": gyro, "accel_frd_m_s2": acc})

    def _lost(self, j: int, t_ns: int, kind: str = "mocap") -> bool:
        c = self.config
        who = c[f"{kind}.outage_agent"]
        t0 = c[f"{kind}.outage_start_s"] * 1e9
        return (who == -1 or who == j + 1) and c[f"{kind}.outage_duration_s"] > 0 and \
            t0 <= t_ns < t0 + c[f"{kind}.outage_duration_s"] * 1e9

    def _mocap(self, x: Truth, j: int) -> Sample | None:
        c = self.config
        rng = self.rng["mocap", j]
        n = rng.normal(size=6)
        drop = rng.random() < c["mocap.dropout_probability"]
        if drop or self._lost(j, x.t_ns):
            self.dropped[j] += 1
            return None
        p, r = self.agent_pose(x, j)
        p = p + c["mocap.position_std_m"] * n[0:3]
        r = r @ _so3_exp(c["mocap.attitude_std_rad"] * n[3:6])
        if (not self._outlier_done and c["mocap.outlier_agent"] == j + 1
                and x.t_ns >= c["mocap.outlier_time_s"] * 1e9):
            p = p + np.asarray(c["mocap.outlier_offset_ned_m"], dtype=float)
            self._outlier_done = True
            self.outlier_injected += 1
        return Sample("mocap", j, x.t_ns, {"position_ned_m": p, "quaternion": quat_from_matrix(r)})

    def _gnss(self, x: Truth, j: int) -> Sample:
        c = self.config
        n = self.rng["gnss", j].normal(size=6)
        p, _ = self.agent_pose(x, j)
        sd = np.array([c["gnss.horizontal_std_m"], c["gnss.horizontal_std_m"],
                       c["gnss.vertical_std_m"]])
        return Sample("gnss", j, x.t_ns, {
            "position_ned_m": p + sd * n[0:3],
            "velocity_ned_m_s": self.agent_velocity(x, j) + c["gnss.velocity_std_m_s"] * n[3:6]})

    def _baro(self, x: Truth, j: int) -> Sample:
        c = self.config
        p, _ = self.agent_pose(x, j)
        pa = pressure_from_altitude(-float(p[2]), c["baro.sea_level_pressure_pa"])
        pa += c["baro.noise_std_pa"] * float(self.rng["baro", j].normal())
        return Sample("baro", j, x.t_ns, {"pressure_pa": pa})

    def _mag(self, x: Truth, j: int) -> Sample:
        c = self.config
        _, r = self.agent_pose(x, j)
        m = r.T @ np.asarray(c["mag.field_ned_t"], dtype=float)
        m = m + c["mag.noise_std_t"] * self.rng["mag", j].normal(size=3)
        return Sample("mag", j, x.t_ns, {"field_frd_t": m})

    def _odometry_sigma(self) -> np.ndarray:
        c = self.config
        return np.repeat([c["odometry.position_std_m"], c["odometry.attitude_std_rad"],
                          c["odometry.velocity_std_m_s"], c["odometry.rate_std_rad_s"]], 3)

    def _odometry(self, x: Truth, j: int) -> Sample | None:
        """Agent j's own estimate: the truth plus its Gauss-Markov error (module docstring);
        the error evolves at every sample instant, also during an outage."""
        c = self.config
        sigma = self._odometry_sigma()
        n = self.rng["odometry", j].normal(size=12)
        if self._odometry_error_started[j]:
            tau = c["odometry.correlation_time_s"]
            phi = math.exp(-1.0 / (c["odometry.rate_hz"] * tau)) if tau > 0 else 0.0
            self._odometry_error[j] = (phi * self._odometry_error[j]
                                       + sigma * math.sqrt(1.0 - phi * phi) * n)
        else:
            self._odometry_error[j] = sigma * n           # the stationary distribution
            self._odometry_error_started[j] = True
        if self._lost(j, x.t_ns, "odometry"):
            self.dropped[j] += 1
            return None
        e = self._odometry_error[j]
        p, r = self.agent_pose(x, j)
        return Sample("odometry", j, x.t_ns, {
            "position_ned_m": p + e[0:3],
            "quaternion": quat_from_matrix(r @ _so3_exp(e[3:6])),
            "velocity_ned_m_s": self.agent_velocity(x, j) + e[6:9],
            "rate_frd_rad_s": self.r_ba[j].T @ x.body_rate_frd_rad_s + e[9:12]})

    # ------------------------------------------------------------------ stepping
    def step(self, x: Truth) -> list[Sample]:
        """Sample every sensor due in ``(t_{k-1}, t_k]``; return those released at ``t_k``
        (their stamp + latency <= t_k), ordered by kind, stamp, agent. The IMU of step k
        is always last, one per agent."""
        prev = self._prev
        t_prev = prev.t_ns if prev is not None else -1
        makers = {"mocap": self._mocap, "gnss": self._gnss, "baro": self._baro,
                  "mag": self._mag, "odometry": self._odometry}
        for kind, sched in self.schedules.items():
            for t in sched.due(t_prev, x.t_ns):
                xt = interpolate(prev, x, t) if prev is not None else x
                for j in range(self.n):
                    s = makers[kind](xt, j)
                    if s is not None:
                        self._pending.append((t + sched.latency_ns, KINDS.index(kind), j, s))
        self._prev = x
        ready = sorted((p for p in self._pending if p[0] <= x.t_ns),
                       key=lambda p: (p[1], p[3].stamp_ns, p[2]))
        self._pending = [p for p in self._pending if p[0] > x.t_ns]
        out = [p[3] for p in ready]
        if "imu" in self.kinds:
            out += [self._imu(x, j) for j in range(self.n)]
        return out
