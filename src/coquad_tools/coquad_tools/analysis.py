"""From a Flight (recording.read_run) to the metrics dict written as metrics.json.

No ROS, no matplotlib: numpy on the arrays of the record, using the definitions in
``metrics`` (module docstring). Every key that cannot be computed from the record is None and
a line in ``warnings`` says why, so that a partial record (a node left out, a run cut short)
still gives a report.
"""

from __future__ import annotations

from dataclasses import dataclass
import math

import numpy as np

from coquad_guidance.missions.base import MissionRecord
from coquad_guidance.missions.registry import MISSIONS, infer, spec, specs

from . import metrics as mx
from .fault_metrics import fault_metrics
from .recording import Flight
from .verdict import Tolerances, judge

_DEG = 180.0 / math.pi
#: the registered missions (coquad_guidance.missions.registry)
SCENARIOS = MISSIONS


@dataclass(frozen=True)
class Options:
    """Thresholds of the metric definitions (see coquad_tools.metrics)."""

    band_frac: float = mx.BAND_FRAC
    band_min_m: float = mx.BAND_MIN_M
    join_radial_m: float = mx.JOIN_RADIAL_M
    on_circle_tol_m: float = mx.ON_CIRCLE_TOL_M
    arrival_radius_m: float = mx.ARRIVAL_RADIUS_M
    scenario: str | None = None     # override run.json / inference
    tolerances: Tolerances = Tolerances()

    def __post_init__(self):
        for name in ("band_frac", "band_min_m", "join_radial_m", "on_circle_tol_m",
                     "arrival_radius_m"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v >= 0):
                raise ValueError(f"{name} must be a finite number >= 0, got {v!r}")
        if self.scenario is not None and self.scenario not in SCENARIOS:
            raise ValueError(f"scenario must be one of {SCENARIOS}, got {self.scenario!r}")


def _stats3(x: np.ndarray, names=("x", "y", "z"), scale: float = 1.0) -> dict:
    return {n: mx.rms(x[:, i] * scale) for i, n in enumerate(names)}


def _scenario(f: Flight, segments: list[dict], opts: Options) -> str:
    if opts.scenario:
        return opts.scenario
    s = f.run.get("scenario")
    if s in SCENARIOS:
        return s
    return infer(segments)


def _run_info(f: Flight) -> dict:
    run = f.run or {}
    st = f.state
    sim_s = float(st.t_s[-1] - st.t_s[0]) if st is not None and len(st) > 1 else None
    return {"directory": str(f.directory), "scenario": run.get("scenario"),
            "controller": run.get("controller"), "mode": run.get("mode"),
            "agents": run.get("agents", len(f.agents) or None),
            "vehicle": run.get("vehicle"), "vehicle_file": run.get("vehicle_file"),
            "duration_s": run.get("duration_s"), "recorded_sim_time_s": sim_s,
            "wall_time_s": run.get("wall_time_s"),
            "real_time_factor": run.get("real_time_factor"),
            "exit": run.get("exit"), "params_file": run.get("params_file"),
            "truncated_record": f.truncated, "truth_vehicle": run.get("truth_vehicle") or {},
            "odometry_decimation": run.get("odometry_decimation"),
            "sensing": run.get("sensing"), "profiles": run.get("profiles") or []}


def _step_metrics(f: Flight, segments: list[dict], opts: Options, warnings: list) -> dict | None:
    st = f.state
    if st is None or len(st) == 0:
        warnings.append("no /coquad/state: no step response")
        return None
    if segments:
        final = segments[-1]
        setpoint = np.asarray(final["setpoint_ned_m"])
        t0 = final["t_start_s"]
        source = "position_reference"
    elif f.run.get("goal_ned_m") is not None:
        setpoint = np.asarray(f.run["goal_ned_m"], dtype=float)
        t0 = float(st.t_s[0])
        source = "run.json"
    else:
        warnings.append("no set-point (no /coquad/position_reference, no goal in run.json): "
                        "no step response")
        return None
    sel = st.t_s >= t0
    if not sel.any():
        warnings.append("no state after the final set-point became active")
        return None
    t = st.t_s[sel]
    p = st["position_ned_m"][sel]
    out = {"setpoint_ned_m": [float(v) for v in setpoint], "setpoint_source": source,
           "t0_s": float(t[0])}
    for key, y, r in (("x", p[:, 0], setpoint[0]), ("y", p[:, 1], setpoint[1]),
                      ("altitude", -p[:, 2], -setpoint[2])):
        out[key] = mx.step_response(t, y, r, opts.band_frac, opts.band_min_m)
    return out


def _tracking(f: Flight, warnings: list) -> dict:
    out = {"position_rms_m": None, "position_error_norm_rms_m": None,
           "altitude_vs_reference_rms_m": None, "attitude_rms_deg": None,
           "euler_rate_rms_deg_s": None, "z_error_rms_m": None, "z_error_max_abs_m": None,
           "z_rate_error_rms_m_s": None, "degraded_steps": None}
    st, pr, te = f.state, f.position_reference, f.tracking_error
    if st is not None and pr is not None:
        ia, ib = mx.common_steps(st.step, pr.step)
        if ia.size:
            e = st["position_ned_m"][ia] - pr["position_ned_m"][ib]
            out["position_rms_m"] = _stats3(e)
            out["position_error_norm_rms_m"] = mx.rms(np.linalg.norm(e, axis=1))
            out["altitude_vs_reference_rms_m"] = mx.rms(e[:, 2])
    else:
        warnings.append("no state or position reference: no position tracking error")
    if te is not None and len(te):
        out["attitude_rms_deg"] = _stats3(te["euler_error_rad"], ("roll", "pitch", "yaw"), _DEG)
        out["euler_rate_rms_deg_s"] = _stats3(te["euler_rate_error_rad_s"],
                                              ("roll", "pitch", "yaw"), _DEG)
        out["z_error_rms_m"] = mx.rms(te["z_error_m"])
        out["z_error_max_abs_m"] = float(np.max(np.abs(te["z_error_m"])))
        out["z_rate_error_rms_m_s"] = mx.rms(te["z_rate_error_m_s"])
        out["degraded_steps"] = int(np.count_nonzero(te["degraded"]))
    else:
        warnings.append("no /coquad/tracking_error: no attitude/altitude RMS")
    return out


def _agents(f: Flight, dt: float | None) -> tuple[dict, dict]:
    agents = {}
    state_steps = f.state.step if f.state is not None else None
    for j, a in f.agents.items():
        th = mx.summary_stats(a["thrust_n"])
        row = {"commands": len(a), "thrust_peak_n": th["peak"], "thrust_mean_n": th["mean"],
               "thrust_min_n": th["min"],
               "moment_peak_abs_nm": [mx.summary_stats(a[k])["peak_abs"]
                                      for k in ("moment_x_nm", "moment_y_nm", "moment_z_nm")],
               "saturated_steps": int(np.count_nonzero(a["saturated"])),
               "missing_steps": None}
        if state_steps is not None and len(a):
            # states in the agent's command span that got no command from it
            span = state_steps[(state_steps >= a.step[0]) & (state_steps <= a.step[-1])]
            row["missing_steps"] = int(np.setdiff1d(span, a.step, assume_unique=True).size)
        agents[str(j)] = row
    sat = mx.saturation({j: a.step for j, a in f.agents.items()},
                        {j: a["saturated"] for j, a in f.agents.items()}, dt)
    for j, s in sat.pop("per_agent_s").items():
        agents[str(j)]["saturated_s"] = s
    return agents, sat


def _sim_diagnostics(f: Flight) -> dict:
    sims = {name: s for name, s in f.diagnostics.items() if "sim" in name.lower()}
    values: dict = {}
    for s in sorted(sims.values(), key=lambda s: s["t_s"]):
        values.update(s["values"])
    rejected = {k: v for k, v in values.items() if "reject" in k.lower()}
    numeric = [v for v in rejected.values() if isinstance(v, (int, float))]
    return {"statuses": {n: {"level": s["level"], "message": s["message"], "t_s": s["t_s"]}
                         for n, s in sims.items()},
            "values": values, "rejected": rejected,
            "rejected_total": int(sum(numeric)) if numeric else None}


def mission_record(f: Flight, segments: list[dict], opts: Options) -> MissionRecord:
    """The flight as the missions' analysis sees it (``coquad_guidance.missions.base``)."""
    st, pr = f.state, f.position_reference
    t = p = ref = None
    if st is not None and pr is not None:
        ia, ib = mx.common_steps(st.step, pr.step)
        t, p, ref = st.t_s[ia], st["position_ned_m"][ia], pr["position_ned_m"][ib]
    return MissionRecord(t_s=t, position_ned_m=p, reference_ned_m=ref,
                         state_t_s=st.t_s if st is not None else None,
                         state_position_ned_m=st["position_ned_m"] if st is not None else None,
                         segments=segments, run=f.run or {}, options=opts)


def _estimation(f: Flight) -> dict | None:
    """The estimate (coquad/state) against the sim's ground truth, at the common steps: RMS
    and max of the position and velocity error norms, RMS attitude error per axis, and the
    steps the estimator published no position for (degraded: NaN)."""
    est, truth = f.estimate, f.state
    if est is None or truth is None:
        return None
    ia, ib = mx.common_steps(est.step, truth.step)
    if ia.size == 0:
        return None
    p = est["position_ned_m"][ia] - truth["position_ned_m"][ib]
    v = est["velocity_ned_m_s"][ia] - truth["velocity_ned_m_s"][ib]
    e = est["euler_rad"][ia] - truth["euler_rad"][ib]
    e = (e + math.pi) % (2 * math.pi) - math.pi
    ok = np.isfinite(p).all(axis=1)
    pn, vn = np.linalg.norm(p[ok], axis=1), np.linalg.norm(v[ok], axis=1)
    return {"steps": int(ia.size), "degraded_steps": int(np.count_nonzero(~ok)),
            "position_rms_m": mx.rms(pn), "position_max_m": float(pn.max()) if pn.size else None,
            "velocity_rms_m_s": mx.rms(vn),
            "attitude_rms_deg": _stats3(e[ok], ("roll", "pitch", "yaw"), _DEG)}


def _segments(f: Flight) -> list[dict]:
    pr = f.position_reference
    return mx.setpoint_segments(pr.t_s, pr["setpoint_ned_m"]) if pr is not None else []


def record_of(f: Flight, opts: Options | None = None) -> MissionRecord:
    """``mission_record`` with the flight's own set-point segments (for the figures)."""
    return mission_record(f, _segments(f), opts or Options())


def compute_metrics(f: Flight, opts: Options | None = None) -> dict:
    """The metrics dict of one run (JSON-serialisable)."""
    opts = opts or Options()
    warnings = list(f.warnings)
    segments = _segments(f)
    scenario = _scenario(f, segments, opts)
    dt = mx.control_period_s(f.state.t_s) if f.state is not None else None
    run = _run_info(f)
    run["scenario"] = scenario
    run["control_period_s"] = dt
    out: dict = {"run": run}
    mission = spec(scenario)
    out["step_response"] = (_step_metrics(f, segments, opts, warnings) if mission.step_response
                            else None)
    # the set-points the guidance actually flew (its accepted goals among them), in order
    out["setpoints"] = [{"t_start_s": x["t_start_s"], "setpoint_ned_m": x["setpoint_ned_m"]}
                        for x in segments]
    out["tracking"] = _tracking(f, warnings)
    out["estimation"] = _estimation(f)
    agents, sat = _agents(f, dt)
    out["agents"] = agents
    out["saturation"] = sat
    c = f.system_command
    if c is not None and len(c):
        th = mx.summary_stats(c["thrust_n"])
        out["system_command"] = {
            "thrust_peak_n": th["peak"], "thrust_mean_n": th["mean"],
            "moment_peak_abs_nm": [mx.summary_stats(c["moment_frd_nm"][:, i])["peak_abs"]
                                   for i in range(3)]}
    else:
        out["system_command"] = None
    diag = _sim_diagnostics(f)
    out["rejected_commands"] = diag["rejected_total"]
    out["sim_diagnostics"] = diag
    if f.state_steps_raw is not None:
        gaps = mx.step_gaps(f.state_steps_raw)
    else:
        gaps = mx.step_gaps([])
        warnings.append("no /coquad/state in the record")
    out["recording"] = {"message_counts": dict(sorted(f.counts.items())),
                        "types": dict(sorted(f.types.items())),
                        "state_steps": gaps, "state_steps_missing": gaps["missing"],
                        "truncated": f.truncated}
    rec = mission_record(f, segments, opts)
    for s in specs():               # each mission's metrics under its name (None if not flown)
        if s.analyse is not None:
            out[s.name] = s.analyse(rec, warnings) if s is mission else None
    out["faults"] = fault_metrics(f, dt)
    out["options"] = {k: getattr(opts, k) for k in ("band_frac", "band_min_m", "join_radial_m",
                                                    "on_circle_tol_m", "arrival_radius_m")}
    out["warnings"] = warnings
    out["verdict"] = judge(f, out, opts.tolerances)
    return out


def settling_bands(m: dict) -> dict:
    """{axis: (setpoint, band, t0, settling_time)} for the position figure."""
    sr = m.get("step_response")
    if not sr:
        return {}
    return {k: (sr[k]["setpoint_m"], sr[k]["band_m"], sr["t0_s"], sr[k]["settling_time_s"])
            for k in ("x", "y", "altitude")}


def metric_text(v, unit: str = "", digits: int = 3, missing: str = "n/a") -> str:
    """A metric for a table: ``missing`` for None, yes/no, ints as they are, floats to
    ``digits`` significant digits (whole numbers from 1e4 on), with ``unit`` appended."""
    if v is None:
        return missing
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, int):
        return f"{v}{unit}"
    if isinstance(v, float):
        return f"{v:.{digits}g}{unit}" if abs(v) < 1e4 else f"{v:.0f}{unit}"
    return f"{v}{unit}"


def headline(m: dict) -> list[tuple[str, str]]:
    """The compact metric table: (name, formatted value) rows, same rows for every run."""
    rows: list[tuple[str, str]] = []
    sr = m.get("step_response") or {}
    for axis, name in (("x", "X"), ("y", "Y"), ("altitude", "altitude")):
        a = sr.get(axis) or {}
        rows.append((f"{name} settling time", metric_text(a.get("settling_time_s"), " s")))
        ov, ovp = a.get("overshoot_m"), a.get("overshoot_pct")
        rows.append((f"{name} overshoot", "n/a" if ov is None
                     else f"{metric_text(ovp, ' %')} ({metric_text(ov, ' m')})"))
        rows.append((f"{name} final error", metric_text(a.get("final_error_m"), " m")))
    tr = m.get("tracking") or {}
    rows.append(("position RMS error (norm)",
                 metric_text(tr.get("position_error_norm_rms_m"), " m")))
    att = tr.get("attitude_rms_deg") or {}
    rows.append(("attitude RMS error roll/pitch/yaw",
                 "n/a" if not att
                 else " / ".join(metric_text(att[k]) for k in ("roll", "pitch", "yaw"))
                 + " deg"))
    rows.append(("altitude RMS error (z - z_d)", metric_text(tr.get("z_error_rms_m"), " m")))
    for s in specs():
        if s.headline is not None:
            rows += [(name, metric_text(v, unit)) for name, v, unit in s.headline(m)]
    for j, a in (m.get("agents") or {}).items():
        rows.append((f"agent_{j} thrust peak / mean",
                     f"{metric_text(a['thrust_peak_n'])} / {metric_text(a['thrust_mean_n'])} N"))
    sat = m.get("saturation") or {}
    rows.append(("saturation time (any agent)",
                 "n/a" if sat.get("any_s") is None
                 else f"{metric_text(sat['any_s'], ' s')} ({metric_text(sat['any_pct'], ' %')})"))
    rows.append(("real-time factor", metric_text((m.get("run") or {}).get("real_time_factor"))))
    rows.append(("rejected commands", metric_text(m.get("rejected_commands"))))
    rows.append(("state steps missing",
                 metric_text((m.get("recording") or {}).get("state_steps_missing"))))
    return rows
