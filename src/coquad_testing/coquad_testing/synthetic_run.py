"""A synthetic set-point run: a record (run.mcap) whose metrics have closed forms, for the
report's tests. Position: first-order approach in x, second-order in altitude; constant
attitude errors; two agents with overlapping saturated steps; sparse diagnostics."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from coquad_ros import topics
from coquad_testing.synthetic_record import SyntheticRecord, stamp

DT = 0.02            # [s] control period of the synthetic runs
N_STEPS = 800        # 16 s
REF_START = 100      # first PositionReference step (t = 2 s): 700 samples = 7 periods of 2 s
TAU_X = 1.0          # [s] first-order X approach
X_GOAL = 10.0
ALT_GOAL = 5.0
ZETA, WN = 0.5, 2.0  # second-order altitude response
EULER_ERR = (0.01, -0.02, 0.03)   # [rad] constant tracking errors
SAT1 = range(200, 210)            # agent 1 saturated steps
SAT2 = range(205, 215)            # agent 2 saturated steps (5 overlap): union 15 steps


def alt_response(tau):
    """Unit-step response of the underdamped second-order system, tau >= 0."""
    wd = WN * math.sqrt(1 - ZETA**2)
    s = ZETA * WN
    return 1 - np.exp(-s * tau) * (np.cos(wd * tau) + s / wd * np.sin(wd * tau))


def setpoint_traj(t):
    """Position NED (n, 3) of the set-point test: ground until t0, then the responses."""
    t0 = REF_START * DT
    tau = np.clip(t - t0, 0.0, None)
    x = X_GOAL * (1 - np.exp(-tau / TAU_X))
    y = 0.05 * np.sin(t)
    alt = ALT_GOAL * alt_response(tau)
    return np.column_stack([x, y, -alt])


def make_run(directory: Path, traj=setpoint_traj, ref_offset=None, setpoint_fn=None,
             drop_steps=(), prefix="", run: dict | None = None, n_steps=N_STEPS,
             chunk_size: int = 1024 * 1024) -> Path:
    """A full synthetic run: state from ``traj(t)``, reference = state - ``ref_offset(t)``,
    set-point ``setpoint_fn(t)`` (default the constant goal), commands, errors, diagnostics."""
    from builtin_interfaces.msg import Time
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
    from rosgraph_msgs.msg import Clock

    s = SyntheticRecord(prefix)
    # the record's own message classes (coquad_ros.topics.MESSAGE_TYPES)
    state_cls, posref_cls, attref_cls, error_cls, command_cls, agent_cls = (
        s.types["/" + t] for t in (topics.STATE, topics.POSITION_REFERENCE, topics.REFERENCE,
                                   topics.TRACKING_ERROR, topics.SYSTEM_COMMAND,
                                   topics.agent_command(1)))
    t = np.arange(n_steps) * DT
    pos = traj(t)
    vel = np.gradient(pos, DT, axis=0)
    if ref_offset is None:
        def ref_offset(tt):
            return np.column_stack([0.3 * np.sin(2 * np.pi * tt / 2.0), 0 * tt, 0 * tt])
    off = ref_offset(t)
    sp = (setpoint_fn(t) if setpoint_fn is not None
          else np.tile([X_GOAL, 0.0, -ALT_GOAL], (n_steps, 1)))
    euler = np.column_stack([0.1 * np.sin(t), 0.05 * np.cos(t), 0 * t])
    for k in range(n_steps):
        t_ns = round(k * DT * 1e9)
        s.add(topics.CLOCK, t_ns, Clock(clock=Time(sec=t_ns // 10**9, nanosec=t_ns % 10**9)))
        if k not in drop_steps:
            m = state_cls(step=k)
            stamp(m, t_ns)
            m.position_ned_m = pos[k].tolist()
            m.velocity_ned_m_s = vel[k].tolist()
            m.euler_rad = euler[k].tolist()
            m.euler_rate_rad_s = [0.1 * math.cos(t[k]), -0.05 * math.sin(t[k]), 0.0]
            s.add("/" + topics.STATE, t_ns, m)
        if k >= REF_START:
            r = posref_cls(step=k)
            stamp(r, t_ns)
            r.position_ned_m = (pos[k] - off[k]).tolist()
            r.setpoint_ned_m = sp[k].tolist()
            s.add("/" + topics.POSITION_REFERENCE, t_ns, r)
            a = attref_cls(step=k)
            stamp(a, t_ns)
            a.euler_rad = (euler[k] - EULER_ERR).tolist()
            a.z_ned_m = float(pos[k, 2])
            s.add("/" + topics.REFERENCE, t_ns, a)
            e = error_cls(step=k)
            stamp(e, t_ns)
            e.euler_error_rad = list(EULER_ERR)
            e.z_error_m = 0.1 * math.cos(2 * math.pi * t[k] / 2.0)
            s.add("/" + topics.TRACKING_ERROR, t_ns, e)
        c = command_cls(step=k)
        stamp(c, t_ns, topics.BODY_FRAME_FRD)
        thrust1 = 10.0 + 2.0 * math.sin(2 * math.pi * t[k] / 2.0)
        c.thrust_n = thrust1 + 8.0
        c.moment_frd_nm = [0.01 * math.sin(t[k]), 0.0, 0.0]
        s.add("/" + topics.SYSTEM_COMMAND, t_ns, c)
        for j, thrust, sat in ((1, thrust1, SAT1), (2, 8.0, SAT2)):
            ac = agent_cls(step=k, thrust_n=thrust, moment_x_nm=0.001 * j,
                              saturated=k in sat)
            stamp(ac, t_ns, topics.agent_frame(j))
            s.add("/" + topics.agent_command(j), t_ns, ac)
        if k % 50 == 0:
            d = DiagnosticArray()
            stamp(d, t_ns, "")
            n = k // 50
            d.status = [
                DiagnosticStatus(name="sim: commands", values=[
                    KeyValue(key="rejected_commands_agent_1", value=str(n)),
                    KeyValue(key="rejected_commands_agent_2", value="1"),
                    KeyValue(key="mode", value="lockstep")]),
                DiagnosticStatus(name="controller", values=[
                    KeyValue(key="rejected_references", value="99")])]
            s.add("/" + topics.DIAGNOSTICS, t_ns, d)
    return s.write(directory, run, chunk_size)


RUN_JSON = {"scenario": "setpoint", "controller": "tlqr", "mode": "lockstep", "agents": 2,
            "duration_s": N_STEPS * DT, "wall_time_s": 1.28, "real_time_factor": 12.5,
            "goal_ned_m": [X_GOAL, 0.0, -ALT_GOAL], "circle": None,
            "exit": {"code": 0, "reason": "duration reached"}, "params_file": "config/x.yaml"}
