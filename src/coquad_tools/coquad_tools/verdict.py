"""The verdict of a run: flown within tolerance, or what went wrong, with its exit code.

Findings, each from the record or from how the launcher ended the run (run.json ``exit``):

- ``node_died``, ``interrupted``, ``not_connected``: the launcher's reason;
- ``data_lost``: per-step messages missing from the record (a state step without its
  reference, command or agent commands; odometry or /clock short of the states), or a
  record that ends before the flight's duration;
- ``failsafe``: the sim's watchdog engaged an agent's failsafe (intervals from the sim's
  diagnostics, ``failsafe_engaged`` and ``agent_j.watchdog``), or the controller left its
  law for its hold or failsafe command on a non-finite state or reference (the estimator's
  degraded state: intervals from ``coquad/tracking_error`` ``degraded``);
- ``out_of_tolerance``: a mission metric outside its tolerance (``Tolerances``);
- ``realtime`` (a note, no status of its own): the late and missing commands of a real-time
  run, which the sim replaced by the previous command.

The status is the most severe finding (the order of ``SEVERITY``); its exit code is the
launcher's.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
import math

import numpy as np

from coquad_ros import topics

from .recording import Flight

#: most severe first -> exit code of the launcher
SEVERITY = {"node_died": 3, "interrupted": 4, "not_connected": 2, "data_lost": 8,
            "failsafe": 7, "out_of_tolerance": 6}
FLOWN_CODE = 0
_LAUNCHER_REASONS = {2: "not_connected", 3: "node_died", 4: "interrupted"}
# per-step topics that carry the step of the state they answer (recording.Flight fields)
_STEP_SERIES = ("reference", "position_reference", "system_command", "tracking_error")


@dataclass(frozen=True)
class Tolerances:
    """What "within tolerance" means for each mission (SI units)."""

    final_horizontal_error_m: float = 0.10   # set-point, waypoints: at the last state
    final_altitude_error_m: float = 0.05
    circle_radial_rms_m: float = 0.20        # circle, after it joined
    circle_altitude_rms_m: float = 0.05

    def __post_init__(self):
        for name, v in asdict(self).items():
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v >= 0):
                raise ValueError(f"tolerance {name} must be a finite number >= 0, got {v!r}")


def _limit(findings: list, metric: str, value, limit: float, unit: str) -> None:
    if value is None:
        findings.append({"kind": "out_of_tolerance", "metric": metric, "value": None,
                         "limit": limit, "unit": unit, "text": f"{metric}: not measured"})
    elif value > limit:
        findings.append({"kind": "out_of_tolerance", "metric": metric, "value": value,
                         "limit": limit, "unit": unit,
                         "text": f"{metric} {value:.3g} {unit} > {limit:g} {unit}"})


def _tolerance_findings(m: dict, tol: Tolerances) -> list[dict]:
    out: list[dict] = []
    scenario = m["run"].get("scenario")
    if scenario == "circle":
        c = m.get("circle") or {}
        if not c.get("joined"):
            out.append({"kind": "out_of_tolerance", "metric": "circle joined", "value": None,
                        "limit": None, "unit": "", "text": "never joined the circle"})
        else:
            _limit(out, "circle RMS radial error", c.get("rms_radial_error_m"),
                   tol.circle_radial_rms_m, "m")
            _limit(out, "circle RMS altitude error", c.get("rms_altitude_error_m"),
                   tol.circle_altitude_rms_m, "m")
    elif m.get("step_response") is not None:
        sr = m["step_response"]
        ex, ey = ((sr.get(k) or {}).get("final_error_m") for k in ("x", "y"))
        horizontal = math.hypot(ex, ey) if ex is not None and ey is not None else None
        alt = (sr.get("altitude") or {}).get("final_error_m")
        _limit(out, "final horizontal error", horizontal, tol.final_horizontal_error_m, "m")
        _limit(out, "final altitude error", None if alt is None else abs(alt),
               tol.final_altitude_error_m, "m")
        missed = [w["index"] for w in (m.get("waypoints") or []) if not w["reached"]]
        if missed:
            out.append({"kind": "out_of_tolerance", "metric": "waypoints reached",
                        "value": missed, "limit": None, "unit": "",
                        "text": f"waypoints not reached: {missed}"})
    return out


def _missing_steps(expected: np.ndarray, got: np.ndarray) -> int:
    return int(np.setdiff1d(expected, got, assume_unique=False).size)


def _data_findings(f: Flight, m: dict) -> list[dict]:
    out: list[dict] = []
    st = f.state
    if st is None or len(st) == 0:
        return [{"kind": "data_lost", "topic": topics.STATE, "missing": None,
                 "text": "no state in the record"}]
    gaps = m["recording"]["state_steps"]
    if gaps["missing"]:
        out.append({"kind": "data_lost", "topic": topics.STATE, "missing": gaps["missing"],
                    "text": f"{gaps['missing']} state steps missing"})
    last = int(st.step[-1])
    series = {name: getattr(f, name) for name in _STEP_SERIES}
    series.update({topics.agent_command(j): a for j, a in f.agents.items()})
    for name, s in series.items():
        if s is None or len(s) == 0:
            continue
        # answers to the final state may still be in flight when the graph stops
        expected = st.step[(st.step >= s.step[0]) & (st.step < last)]
        n = _missing_steps(expected, s.step)
        if n:
            out.append({"kind": "data_lost", "topic": name, "missing": n,
                        "text": f"{name}: {n} steps missing"})
    run = m["run"]
    every = run.get("odometry_decimation")        # None: not the sim's odometry
    count = sum(c for t, c in f.counts.items() if t.endswith("/" + topics.ODOMETRY))
    expected = int(np.count_nonzero(st.step % every == 0)) if every else 0
    if count and count < expected:
        out.append({"kind": "data_lost", "topic": topics.ODOMETRY, "missing": expected - count,
                    "text": f"{topics.ODOMETRY}: {expected - count} fewer than the states' steps "
                            f"divisible by {every}"})
    duration, recorded, dt = (run.get("duration_s"), run.get("recorded_sim_time_s"),
                              run.get("control_period_s"))
    if duration and recorded is not None and dt and recorded < duration - 1.5 * dt \
            and (run.get("exit") or {}).get("code", 0) == 0:
        out.append({"kind": "data_lost", "topic": topics.STATE, "missing": None,
                    "text": f"the record ends at {recorded:.3f} s of {duration:g} s"})
    if f.truncated:
        out.append({"kind": "data_lost", "topic": "run.mcap", "missing": None,
                    "text": "the record file was cut short (recorder killed or disk full)"})
    return out


def failsafe_intervals(f: Flight) -> tuple[list[list[float]], dict[str, int]]:
    """[[t_engaged, t_released], ...] from the sim's statuses (released: the last state's time
    if still engaged), and the engagements per agent of the last status."""
    intervals: list[list[float]] = []
    start = None
    for t, values in f.sim_status_history:
        engaged = values.get("failsafe_engaged")
        if engaged is True and start is None:
            start = t
        elif engaged is False and start is not None:
            intervals.append([start, t])
            start = None
    if start is not None:
        end = float(f.state.t_s[-1]) if f.state is not None and len(f.state) else start
        intervals.append([start, end])
    last = f.sim_status_history[-1][1] if f.sim_status_history else {}
    counts = {k.split(".")[0]: int(v) for k, v in last.items()
              if k.endswith(".failsafe_engagements") and isinstance(v, (int, float)) and v}
    return intervals, counts


def controller_failsafe_intervals(f: Flight) -> list[list[float]]:
    """[[t_first, t_last], ...] of the runs of steps the controller answered degraded."""
    te = f.tracking_error
    if te is None or not len(te):
        return []
    on = np.asarray(te["degraded"]) > 0
    edges = np.flatnonzero(np.diff(np.concatenate(([0], on.astype(np.int8), [0]))))
    return [[float(te.t_s[a]), float(te.t_s[b - 1])] for a, b in zip(edges[::2], edges[1::2])]


def _spans(intervals: list[list[float]]) -> str:
    return ", ".join(f"{a:.2f}-{b:.2f} s" for a, b in intervals)


def _failsafe_findings(f: Flight) -> list[dict]:
    out = []
    intervals, counts = failsafe_intervals(f)
    if intervals or counts:
        out.append({"kind": "failsafe", "source": "sim", "intervals_s": intervals,
                    "duration_s": sum(b - a for a, b in intervals), "engagements": counts,
                    "text": f"failsafe engaged {sum(counts.values()) or len(intervals)} "
                            f"time(s): {_spans(intervals) or 'between two statuses'} "
                            f"({', '.join(sorted(counts)) or 'agents unknown'})"})
    ctrl = controller_failsafe_intervals(f)
    if ctrl:
        out.append({"kind": "failsafe", "source": "controller", "intervals_s": ctrl,
                    "duration_s": sum(b - a for a, b in ctrl),
                    "text": f"controller on its hold/failsafe command (non-finite state or "
                            f"reference) {len(ctrl)} time(s): {_spans(ctrl)}"})
    return out


def _realtime_notes(f: Flight, m: dict) -> list[dict]:
    """Real time drops what comes late: the sim's late and missing commands, counted."""
    if m["run"].get("mode") != "realtime" or not f.sim_status_history:
        return []
    last = f.sim_status_history[-1][1]
    late = sum(v for k, v in last.items() if k.endswith(".late") and isinstance(v, int))
    missing = sum(v for k, v in last.items() if k.endswith(".missing") and isinstance(v, int))
    if not late and not missing:
        return []
    return [{"kind": "realtime", "late": late, "missing": missing,
             "text": f"real time: {late} late and {missing} missing agent commands (the sim "
                     "held the previous command)"}]


def judge(f: Flight, m: dict, tol: Tolerances | None = None) -> dict:
    """The verdict dict of one run (metrics.json ``verdict``)."""
    tol = tol or Tolerances()
    findings: list[dict] = []
    exit_info = m["run"].get("exit") or {}
    reason = _LAUNCHER_REASONS.get(exit_info.get("code"))
    if reason:
        findings.append({"kind": reason, "text": exit_info.get("reason", reason)})
    findings += _data_findings(f, m)
    findings += _failsafe_findings(f)
    findings += _tolerance_findings(m, tol)
    findings += _realtime_notes(f, m)
    kinds = {x["kind"] for x in findings}
    status = next((k for k in SEVERITY if k in kinds), "flown")
    code = SEVERITY.get(status, FLOWN_CODE)
    if status == "flown":
        judged = m["run"].get("scenario") == "circle" and m.get("circle") or \
            m.get("step_response") is not None
        summary = ("mission flown within its tolerances" if judged else
                   "flown; no set-point or circle in the record, so no mission tolerance")
        summary += "".join(f"; {x['text']}" for x in findings if x["kind"] == "realtime")
    else:
        summary = f"{status.replace('_', ' ')}: " + "; ".join(
            x["text"] for x in findings if x["kind"] == status)
    return {"status": status, "exit_code": code, "summary": summary, "findings": findings,
            "tolerances": asdict(tol)}
