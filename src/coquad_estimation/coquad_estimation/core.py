"""The estimator's core: one step's sensor readings -> the rigid system's state, and its status.
Pure (no ROS): the ``estimator`` node and the in-process runner both call it, on the readings
``coquad_ros.sensor_messages`` parses from the very messages the sim publishes.

    core = EstimatorCore(model, config)
    out = core.step(k, t_ns, readings)      # EstimatorStep: state (or None), status, events
    events = core.add_commands(t_ns, rows)  # odometry profile: the agents' commands

``readings`` are ``Reading`` values in the order received (per topic, in the manifest's topic
order in lockstep); the measurements are fused in a fixed order (the filters sort them), so
the state does not depend on arrival order across topics. The mocap and outdoor profiles fuse
with the error-state Kalman filter (``Estimator``), the odometry profile with
``OdometryFusion``.
"""

from __future__ import annotations

from dataclasses import dataclass
import time

import numpy as np

from coquad_estimation.estimator import Estimator, Measurement
from coquad_estimation.odometry_fusion import OdometryFusion
from coquad_model.model import VehicleModel
from coquad_model.stamps import time_ns
from coquad_model.status import ERROR, OK, WARN, Event, Status

#: the data keys a filter takes as arrays
_ARRAY_KEYS = ("position_ned_m", "velocity_ned_m_s", "quaternion", "field_frd_t")


@dataclass(frozen=True)
class Reading:
    """One sensor message, parsed: ``channel`` (``coquad_ros.sensor_messages.Channel.name``),
    ``agent`` (0-based), ``stamp_ns`` (when it was measured), ``data`` (the parser's; None:
    the message was not a valid sample)."""

    channel: str
    agent: int
    stamp_ns: int
    data: dict | None


@dataclass(frozen=True)
class EstimatorStep:
    """A step's result: ``state`` (15,) to publish on ``coquad/state`` (None: nothing to
    publish), ``status`` (publish it, stamped with the step's time; None: not due) and
    ``events`` to log."""

    state: np.ndarray | None
    status: Status | None
    events: tuple[Event, ...]


class EstimatorCore:
    """Fuses every agent's readings into the system state (see the module)."""

    def __init__(self, model: VehicleModel, config) -> None:
        self.config = c = config
        self.model = model
        self.n = model.n_agents
        #: the filter: ``Estimator`` (mocap, outdoor) or ``OdometryFusion`` (odometry)
        self.fusion = (OdometryFusion(model, c) if c.profile == "odometry"
                       else Estimator(model, c))
        self._diag_every_ns = round(c.diagnostics_period_s * 1e9)
        self._last_diag_ns: int | None = None
        self._last_flags = None
        self._cost_ns_total = self._cost_ns_max = self.steps = 0

    @property
    def heard_from_any(self) -> bool:
        """The odometry profile has accepted a sample of some agent (always true otherwise)."""
        return self.config.profile != "odometry" or any(
            e is not None for e in self.fusion.latest)

    def step(self, k: int, t_ns: int, readings: list[Reading]) -> EstimatorStep:
        """Fuse the readings of step ``k`` (stamp ``t_ns``)."""
        t0 = time.perf_counter_ns()
        c, events = self.config, []
        imus = [None] * self.n
        meas: list[Measurement] = []
        velocities = {(r.agent, r.stamp_ns): r.data["velocity_ned_m_s"] for r in readings
                      if r.channel == "gnss_velocity"}
        for r in readings:
            ch, j, s, d = r.channel, r.agent, r.stamp_ns, r.data
            if ch == "imu":
                imus[j] = (d["gyro_frd_rad_s"], d["accel_frd_m_s2"])
            elif ch == "gnss":
                meas.append(Measurement("gnss", j, s, {
                    "position_ned_m": d["position_ned_m"],
                    "velocity_ned_m_s": velocities.pop((j, s), None)}))
            elif ch == "odometry" and d is None:
                self.fusion.counters.invalid += 1
                events.append(Event("invalid odometry", "warning",
                                    f"agent_{j + 1}/odometry: a sample with a non-finite value "
                                    "or no rotation; ignored"))
            elif ch != "gnss_velocity":
                meas.append(Measurement(ch, j, s, d))
        for (j, s), v in sorted(velocities.items()):      # a velocity without its fix
            meas.append(Measurement("gnss", j, s, {"position_ned_m": None,
                                                   "velocity_ned_m_s": v}))
        if c.profile == "odometry":
            invalid = self.fusion.counters.invalid
            x = self.fusion.step(t_ns, meas)
            if self.fusion.counters.invalid > invalid:
                off = self.fusion.clock_offset_s
                events.append(Event(
                    "odometry clock", "warning",
                    f"odometry stamped {abs(off):.3f} s {'after' if off > 0 else 'before'} "
                    "the step's time: left out (is the vehicle's clock on this host's? PX4: "
                    "UXRCE_DDS_SYNCT 1)"))
            if c.step_source == "timer" and not self.heard_from_any:
                return EstimatorStep(None, None, tuple(events))   # nothing before a sample
        elif any(i is None for i in imus):
            events.append(Event("imu missing", "warning",
                                f"step {k}: an agent's IMU is missing; step skipped"))
            return EstimatorStep(None, None, tuple(events))
        else:
            for mm in meas:
                for key in _ARRAY_KEYS:
                    if mm.data.get(key) is not None:
                        mm.data[key] = np.array(mm.data[key], dtype=float)
            x = self.fusion.step(t_ns, imus, meas)
        dt = time.perf_counter_ns() - t0
        self._cost_ns_total += dt
        self._cost_ns_max = max(self._cost_ns_max, dt)
        self.steps += 1
        status = self._status_due(t_ns, events)
        return EstimatorStep(x, status, tuple(events))

    def add_commands(self, t_ns: int, rows) -> tuple[Event, ...]:
        """Every agent's command ``(T, Mx, My, Mz)`` applied from ``t_ns`` on: the odometry
        profile's predictor carries late samples through them (other profiles ignore them)."""
        if self.config.profile != "odometry":
            return ()
        invalid = self.fusion.counters.invalid
        self.fusion.add_commands(t_ns, rows)
        if self.fusion.counters.invalid > invalid:
            return (Event("invalid commands", "warning", "agent commands with a non-finite "
                          "value: left out of the predictor"),)
        return ()

    # ------------------------------------------------------------------ status
    def _status_due(self, t_ns: int, events: list[Event]) -> Status | None:
        """The status when the lost agents or the degraded flag changed (with an event), or
        every ``diagnostics_period_s`` of step time."""
        f = self.fusion
        flags = (f.degraded, tuple(f.lost_agents()))
        changed = flags != self._last_flags
        if changed and self._last_flags is not None:
            if flags[0]:
                events.append(Event("flags", "error", "degraded: no position source; position "
                                    "and velocity published as NaN (failsafe)"))
            elif flags[1]:
                events.append(Event("flags", "warning", "position source lost for agent(s) "
                                    + ", ".join(f"agent_{j + 1}" for j in flags[1])))
            else:
                events.append(Event("flags", "info", "every agent's position source is back"))
        if changed or self._last_diag_ns is None or \
                t_ns - self._last_diag_ns >= self._diag_every_ns:
            self._last_flags, self._last_diag_ns = flags, t_ns
            return self.status()
        return None

    def status(self) -> Status:
        """The estimator's status (``estimator`` on /diagnostics)."""
        s = self.fusion.status()
        if s["degraded"]:
            level, message = ERROR, "degraded: no position source"
        elif s["lost_agents"]:
            level, message = WARN, "position source lost: " + ", ".join(
                f"agent_{j}" for j in s["lost_agents"])
        else:
            level, message = OK, "ok"
        values = {"degraded": str(s["degraded"]).lower(),
                  "lost_agents": ",".join(str(j) for j in s["lost_agents"]),
                  "accepted": str(sum(s["accepted"].values())),
                  "rejected": str(sum(s["rejected"].values())),
                  "rejected_by_sensor": ";".join(f"{k}/agent_{j + 1}={v}" for (k, j), v in
                                                 sorted(s["rejected"].items())),
                  "too_old": str(s["too_old"]), "invalid": str(s["invalid"]),
                  "gate_resets": str(s["gate_resets"]),
                  "position_std_m": f"{s['position_std_m']:.6f}",
                  "attitude_std_rad": f"{s['attitude_std_rad']:.6f}",
                  "steps": str(self.steps),
                  "step_cost_mean_ms": f"{self._cost_ns_total / max(1, self.steps) / 1e6:.4f}",
                  "step_cost_max_ms": f"{self._cost_ns_max / 1e6:.4f}"}
        return Status("estimator", level, message, tuple(values.items()))


def read(topic, msg, config) -> Reading:
    """The reading of ``msg`` received on ``topic`` (a ``coquad_ros.sensor_messages
    .SensorTopic``), parsed with the estimator's ``config``."""
    st = msg.header.stamp
    return Reading(topic.channel.name, topic.agent, time_ns(st),
                   topic.channel.parse(msg, config))
