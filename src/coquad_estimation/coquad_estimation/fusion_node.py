"""The estimator node's step (mixin of ``EstimatorNode``): one step's sensor messages ->
``Estimator.step`` -> ``coquad/state``, and the status on ``/diagnostics``.

No rclpy here: the in-process campaign runner (``coquad_campaign.runner``) runs this very code
on the messages the sim's own code fills, so that a campaign flight with sensing is the
graph's, float for float. The class that mixes it in provides ``_state_pub`` and
``_diag_pub`` (objects with ``publish(msg)``) and ``get_logger()``.
"""

from __future__ import annotations

import math
import time

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import PoseStamped, TwistStamped
from nav_msgs.msg import Odometry
import numpy as np
from sensor_msgs.msg import FluidPressure, Imu, MagneticField, NavSatFix

from coquad_estimation.estimator import Estimator, Measurement
from coquad_estimation.odometry_fusion import OdometryFusion
from coquad_interfaces.msg import SystemState
from coquad_model.model import VehicleModel
from coquad_model.rotations import quat_enu_flu_to_ned_frd, rotation_from_quat
from coquad_ros import topics
from coquad_ros.conversions import fill_state

ALTITUDE_EXP = 1.0 / 5.25588       # ISA troposphere (ICAO Doc 7488), as coquad_sim.sensors
ALTITUDE_K = 2.25577e-5
EARTH_RADIUS_M = 6_371_000.0


def stamp_ns(stamp) -> int:
    return stamp.sec * 1_000_000_000 + stamp.nanosec


def _frd(v) -> tuple[float, float, float]:
    """FLU vector message -> FRD."""
    return v.x, -v.y, -v.z


def _ned(v) -> tuple[float, float, float]:
    """ENU vector message -> NED."""
    return v.y, v.x, -v.z


def _ned_frd(o) -> np.ndarray:
    """REP-103 orientation message (FLU -> ENU) -> quaternion FRD -> NED."""
    return quat_enu_flu_to_ned_frd(np.array([o.w, o.x, o.y, o.z]))


def sensor_topics(profile: str, n_agents: int) -> dict[str, tuple[str, int, type]]:
    """The sensor topics the estimator reads: name -> (kind, agent index from 0, message type).
    ``profile`` mocap: poses and IMUs; outdoor: GNSS fix and velocity, barometer,
    magnetometer and IMUs; odometry: every agent's odometry."""
    if profile == "odometry":
        return {topics.agent_odometry(j): ("odometry", j - 1, Odometry)
                for j in range(1, n_agents + 1)}
    kinds = ({"mocap": (topics.agent_mocap, PoseStamped)} if profile == "mocap" else
             {"gnss": (topics.agent_gnss_fix, NavSatFix),
              "gnss_velocity": (topics.agent_gnss_velocity, TwistStamped),
              "baro": (topics.agent_baro, FluidPressure),
              "mag": (topics.agent_mag, MagneticField)})
    kinds["imu"] = (topics.agent_imu, Imu)
    return {make(j): (kind, j - 1, mtype) for kind, (make, mtype) in kinds.items()
            for j in range(1, n_agents + 1)}


def _variance(value: float, std: float) -> float:
    """A message's variance, or ``std^2`` where it is unknown (<= 0 or not finite: REP-103
    and nav_msgs say -1 / 0 for unknown); at least 1e-18 (the schema's smallest std
    squared), so that its inverse-variance weight is finite."""
    return max(value, 1e-18) if math.isfinite(value) and value > 0.0 else std * std


def odometry_data(m: Odometry, c) -> dict | None:
    """``agent_j/odometry`` (REP-103: pose in ENU, twist in the child frame, the agent's FLU
    body) -> the odometry profile's measurement data (NED / FRD, variances per axis); None
    for a sample that is not one (a value not finite, an orientation that is no rotation)."""
    p, o = m.pose.pose.position, m.pose.pose.orientation
    t = m.twist.twist
    values = (p.x, p.y, p.z, o.w, o.x, o.y, o.z, t.linear.x, t.linear.y, t.linear.z,
              t.angular.x, t.angular.y, t.angular.z)
    norm = math.sqrt(o.w * o.w + o.x * o.x + o.y * o.y + o.z * o.z)
    if not all(map(math.isfinite, values)) or not 0.5 < norm < 1.5:
        return None
    q = quat_enu_flu_to_ned_frd(np.array([o.w, o.x, o.y, o.z]) / norm)
    v_frd = np.array(_frd(t.linear))
    pc, tc = m.pose.covariance, m.twist.covariance
    return {"position_ned_m": np.array(_ned(p)),
            "quaternion": q,
            "velocity_ned_m_s": rotation_from_quat(q) @ v_frd,
            "rate_frd_rad_s": np.array(_frd(t.angular)),
            # ENU axes -> NED: x and y swap (variances are per axis, signs do not matter)
            "var_position": np.array([_variance(pc[i], c.odometry_position_std_m)
                                      for i in (7, 0, 14)]),
            "var_attitude": max(_variance(pc[i], c.odometry_attitude_std_rad)
                                for i in (21, 28, 35)),
            # body-frame variances, taken as isotropic (the largest) in the world frame
            "var_velocity": np.full(3, max(_variance(tc[i], c.odometry_velocity_std_m_s)
                                           for i in (0, 7, 14))),
            "var_rate": max(_variance(tc[i], c.odometry_rate_std_rad_s) for i in (21, 28, 35))}


class EstimatorFusion:
    """The step and the diagnostics of the ``estimator`` node (see the module)."""

    def _setup_steps(self, model: VehicleModel, config) -> None:
        self.config = c = config
        self.model = model
        self.core = (OdometryFusion(model, c) if c.profile == "odometry"
                     else Estimator(model, c))
        self.n = model.n_agents
        self.sensor_topics = sensor_topics(c.profile, self.n)
        self._topic_kind = {name: (kind, j) for name, (kind, j, _t) in
                            self.sensor_topics.items()}
        self._state = SystemState()
        self._state.header.frame_id = topics.WORLD_FRAME_NED
        self._diag_every_ns = round(c.diagnostics_period_s * 1e9)
        self._last_diag_ns = None
        self._last_flags = None
        self._cost_ns_total = 0
        self._cost_ns_max = 0
        self._steps = 0

    def _step(self, k: int, t_ns: int, stamp, taken: dict[str, list]) -> None:
        t0 = time.perf_counter_ns()
        c = self.config
        imus = [None] * self.n
        meas: list[Measurement] = []
        velocities: dict[tuple[int, int], tuple] = {}
        for name, msgs in taken.items():
            kind, j = self._topic_kind[name]
            if kind == "gnss_velocity":
                for m in msgs:
                    velocities[j, stamp_ns(m.header.stamp)] = _ned(m.twist.linear)
        for name, msgs in taken.items():
            kind, j = self._topic_kind[name]
            for m in msgs:
                s = stamp_ns(m.header.stamp)
                if kind == "imu":
                    imus[j] = (_frd(m.angular_velocity), _frd(m.linear_acceleration))
                elif kind == "mocap":
                    meas.append(Measurement("mocap", j, s, {
                        "position_ned_m": _ned(m.pose.position),
                        "quaternion": _ned_frd(m.pose.orientation)}))
                elif kind == "gnss":
                    meas.append(Measurement("gnss", j, s, {
                        "position_ned_m": self._geodetic_to_ned(m),
                        "velocity_ned_m_s": velocities.pop((j, s), None)}))
                elif kind == "baro":
                    h = (1.0 - (m.fluid_pressure / c.baro_sea_level_pressure_pa)
                         ** ALTITUDE_EXP) / ALTITUDE_K
                    meas.append(Measurement("baro", j, s, {"altitude_m": h}))
                elif kind == "mag":
                    meas.append(Measurement("mag", j, s, {"field_frd_t": _frd(m.magnetic_field)}))
                elif kind == "odometry":
                    d = odometry_data(m, c)
                    if d is None:
                        self.core.counters.invalid += 1
                        self.get_logger().warning(
                            f"{name}: a sample with a non-finite value or no rotation; "
                            "ignored", throttle_duration_sec=1.0)
                    else:
                        meas.append(Measurement("odometry", j, s, d))
        for (j, s), v in sorted(velocities.items()):      # a velocity without its fix
            meas.append(Measurement("gnss", j, s, {"position_ned_m": None,
                                                   "velocity_ned_m_s": v}))
        if c.profile == "odometry":
            invalid = self.core.counters.invalid
            x = self.core.step(t_ns, meas)
            if self.core.counters.invalid > invalid:
                off = self.core.clock_offset_s
                self.get_logger().warning(
                    f"odometry stamped {abs(off):.3f} s {'after' if off > 0 else 'before'} "
                    "the step's time: left out (is the vehicle's clock on this host's? PX4: "
                    "UXRCE_DDS_SYNCT 1)", throttle_duration_sec=1.0)
            if c.step_source == "timer" and all(e is None for e in self.core.latest):
                return                    # real vehicles: nothing before a first valid sample
        elif any(i is None for i in imus):
            self.get_logger().warning(f"step {k}: an agent's IMU is missing; step skipped",
                                      throttle_duration_sec=1.0)
            return
        else:
            for mm in meas:
                for key in ("position_ned_m", "velocity_ned_m_s", "quaternion", "field_frd_t"):
                    if mm.data.get(key) is not None:
                        mm.data[key] = np.array(mm.data[key], dtype=float)
            x = self.core.step(t_ns, imus, meas)
        msg = self._state
        sec, nsec = divmod(t_ns, 1_000_000_000)
        msg.header.stamp.sec, msg.header.stamp.nanosec = sec, nsec
        msg.step = k
        fill_state(msg, x)
        self._state_pub.publish(msg)
        dt = time.perf_counter_ns() - t0
        self._cost_ns_total += dt
        self._cost_ns_max = max(self._cost_ns_max, dt)
        self._steps += 1
        self._maybe_diagnostics(t_ns)

    def _commands(self, t_ns: int, rows) -> None:
        """Every agent's command ``(T, Mx, My, Mz)`` of the state stamped ``t_ns`` (what the
        plant applies from then on): the odometry profile's predictor uses them."""
        if self.config.profile == "odometry":
            invalid = self.core.counters.invalid
            self.core.add_commands(t_ns, rows)
            if self.core.counters.invalid > invalid:
                self.get_logger().warning("agent commands with a non-finite value: left out "
                                          "of the predictor", throttle_duration_sec=1.0)

    def _geodetic_to_ned(self, m: NavSatFix) -> tuple[float, float, float]:
        c = self.config
        n = math.radians(m.latitude - c.gnss_origin_lat_deg) * EARTH_RADIUS_M
        e = (math.radians(m.longitude - c.gnss_origin_lon_deg) * EARTH_RADIUS_M
             * math.cos(math.radians(c.gnss_origin_lat_deg)))
        return n, e, c.gnss_origin_alt_m - m.altitude

    # ------------------------------------------------------------------ diagnostics
    def _maybe_diagnostics(self, t_ns: int) -> None:
        flags = (self.core.degraded, tuple(self.core.lost_agents()))
        changed = flags != self._last_flags
        if changed and self._last_flags is not None:
            if flags[0]:
                self.get_logger().error("degraded: no position source; position and velocity "
                                        "published as NaN (failsafe)")
            elif flags[1]:
                self.get_logger().warning(
                    "position source lost for agent(s) "
                    + ", ".join(f"agent_{j + 1}" for j in flags[1]))
            else:
                self.get_logger().info("every agent's position source is back")
        if changed or self._last_diag_ns is None or \
                t_ns - self._last_diag_ns >= self._diag_every_ns:
            self._last_flags = flags
            self._last_diag_ns = t_ns
            self._publish_diagnostics(t_ns)

    def _publish_diagnostics(self, t_ns: int) -> None:
        s = self.core.status()
        st = DiagnosticStatus()
        st.name = "estimator"
        st.hardware_id = "coquad"
        if s["degraded"]:
            st.level, st.message = DiagnosticStatus.ERROR, "degraded: no position source"
        elif s["lost_agents"]:
            st.level = DiagnosticStatus.WARN
            st.message = "position source lost: " + ", ".join(
                f"agent_{j}" for j in s["lost_agents"])
        else:
            st.level, st.message = DiagnosticStatus.OK, "ok"
        rejected = sum(s["rejected"].values())
        accepted = sum(s["accepted"].values())
        values = {"degraded": str(s["degraded"]).lower(),
                  "lost_agents": ",".join(str(j) for j in s["lost_agents"]),
                  "accepted": str(accepted), "rejected": str(rejected),
                  "rejected_by_sensor": ";".join(f"{k}/agent_{j + 1}={v}" for (k, j), v in
                                                 sorted(s["rejected"].items())),
                  "too_old": str(s["too_old"]), "invalid": str(s["invalid"]),
                  "gate_resets": str(s["gate_resets"]),
                  "position_std_m": f"{s['position_std_m']:.6f}",
                  "attitude_std_rad": f"{s['attitude_std_rad']:.6f}",
                  "steps": str(self._steps),
                  "step_cost_mean_ms": f"{self._cost_ns_total / max(1, self._steps) / 1e6:.4f}",
                  "step_cost_max_ms": f"{self._cost_ns_max / 1e6:.4f}"}
        st.values = [KeyValue(key=k, value=v) for k, v in values.items()]
        arr = DiagnosticArray()
        arr.header.stamp.sec, arr.header.stamp.nanosec = divmod(t_ns, 1_000_000_000)
        arr.status = [st]
        self._diag_pub.publish(arr)
