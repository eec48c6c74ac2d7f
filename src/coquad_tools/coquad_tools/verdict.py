"""The verdict of a run: flown within tolerance, or what went wrong, with its exit code.

Findings, each from the record or from how the launcher ended the run (run.json ``exit``):

- ``node_died``, ``interrupted``, ``not_connected``: the launcher's reason;
- ``foreign_writer``: a node that is not a contract topic's planned writer wrote it
  (docs/interfaces.md, "Writers"): the readers refused its messages (the nodes' statuses,
  ``foreign_writer TOPIC WRITER``, and the recorder's ``refused_writers``), so the flight and
  its record are the graph's own, but the graph was not alone: never "within tolerances";
  one finding per topic and writer;
- ``uncontrollable``: a fault (an agent or rotors lost) left rotors that cannot hold the
  payload: the allocator said so at the step it acted on the fault (its status's
  ``worst_outcome``), and flew the least harmful allocation from then on (docs/faults.md);
- ``faults`` (a note): the faults the allocator acted on (reported by a driver or isolated by
  the residual detector) while the rest could still fly the mission: the mission is judged
  as any other;
- ``data_lost``: per-step messages missing from the record (a state step without its
  reference, command or agent commands; odometry or /clock short of the states), or a
  record that ends before the flight's duration. A step inside one of the sim's failsafe
  intervals that lacks a message of the command path is the failsafe (nobody produced the
  command the sim replaced), not lost data: it is counted in the failsafe finding;
- ``failsafe``: the sim's watchdog engaged an agent's failsafe (intervals from the sim's
  diagnostics, ``failsafe_engaged`` and ``agent_j.watchdog``), or the controller left its
  law for its hold or failsafe command on a non-finite state or reference (the estimator's
  degraded state: intervals from ``coquad/tracking_error`` ``degraded``);
- ``out_of_tolerance``: a mission metric outside its tolerance (``Tolerances``, at least the
  sensing profile's position accuracy: ``for_sensing``);
- ``realtime`` (a note, no status of its own): the late and missing commands of a real-time
  run, which the sim replaced by the previous command, and the periods its step timer
  skipped;
- ``writers`` (a note): messages refused from a writer the graph did not name yet, or of a
  step another writer had already given;
- ``goals`` (a note): the set-point the mission was judged against is not the goal of
  run.json (goals set in flight: ``coquad/set_goal``, ``coquad/goal``); the metrics'
  ``setpoints`` list every one the guidance flew.

The status is the most severe finding (the order of ``SEVERITY``); its exit code is the
launcher's.
"""

from __future__ import annotations

from dataclasses import asdict, field, make_dataclass, replace
import math

import numpy as np

from coquad_guidance.missions.registry import REGISTRY, tolerance_defaults
from coquad_model.sensing import POSITION_ACCURACY_M
from coquad_ros import topics
from coquad_ros.writers import foreign_findings

from .recording import Flight

#: most severe first -> exit code of the launcher
SEVERITY = {"node_died": 3, "interrupted": 4, "not_connected": 2, "foreign_writer": 10,
            "uncontrollable": 11, "data_lost": 8, "failsafe": 7, "out_of_tolerance": 6}
FLOWN_CODE = 0
_LAUNCHER_REASONS = {2: "not_connected", 3: "node_died", 4: "interrupted"}
# per-step topics that carry the step of the state they answer (recording.Flight fields)
_STEP_SERIES = ("reference", "position_reference", "system_command", "tracking_error")


def _check_tolerances(self) -> None:
    for name, v in asdict(self).items():
        if not (isinstance(v, (int, float)) and math.isfinite(v) and v >= 0):
            raise ValueError(f"tolerance {name} must be a finite number >= 0, got {v!r}")


#: What "within tolerance" means for each mission (SI units): one field per tolerance the
#: registered missions declare (``MissionSpec.tolerances``), with its default.
Tolerances = make_dataclass(
    "Tolerances", [(name, float, field(default=v)) for name, v in tolerance_defaults().items()],
    frozen=True, namespace={"__post_init__": _check_tolerances,
                            "__doc__": "What \"within tolerance\" means for each mission (SI)."})
Tolerances.__module__ = __name__     # pickled with the analysis options (process pools)


def for_sensing(tol, sensing: str | None):
    """The tolerances a flight under sensing profile ``sensing`` is judged by: each position
    tolerance [m] at least the profile's accuracy (``POSITION_ACCURACY_M``: altitude for the
    altitude tolerances, horizontal for the others); ``tol`` itself for the other profiles."""
    accuracy = POSITION_ACCURACY_M.get(sensing or "ideal")
    if accuracy is None:
        return tol
    horizontal, altitude = accuracy
    return replace(tol, **{name: max(v, altitude if "altitude" in name else horizontal)
                           for name, v in asdict(tol).items() if name.endswith("_m")})


def _tolerance_findings(m: dict, tol) -> tuple[list[dict], bool]:
    """The flown mission's findings, and whether it had what its tolerances judge."""
    mission = REGISTRY.get(m["run"].get("scenario"))
    if mission is None or mission.judge is None:
        return [], False
    return mission.judge(m, tol)


def _missing_steps(expected: np.ndarray, got: np.ndarray) -> int:
    return int(np.setdiff1d(expected, got, assume_unique=False).size)


def _in_intervals(t_s: np.ndarray, intervals: list[list[float]], slack_s: float) -> np.ndarray:
    """Which times lie in one of ``intervals`` (each widened by ``slack_s``)."""
    inside = np.zeros(t_s.shape, dtype=bool)
    for a, b in intervals:
        inside |= (t_s >= a - slack_s) & (t_s <= b + slack_s)
    return inside


def _data_findings(f: Flight, m: dict, failsafe_s: list[list[float]],
                   excused: dict[str, int]) -> list[dict]:
    """Lost data; the command-path steps missing inside ``failsafe_s`` (the sim's failsafe
    intervals) go to ``excused`` (topic -> steps) instead."""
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
    dt = m["run"].get("control_period_s") or 0.0
    for name, s in series.items():
        if s is None or len(s) == 0:
            continue
        # answers to the final state may still be in flight when the graph stops
        expected = st.step[(st.step >= s.step[0]) & (st.step < last)]
        if failsafe_s:
            missing = ~np.isin(expected, s.step)
            times = st.t_s[np.searchsorted(st.step, expected[missing])]
            covered = int(np.count_nonzero(_in_intervals(times, failsafe_s, 0.5 * dt)))
            if covered:
                excused[name] = covered
            n = int(np.count_nonzero(missing)) - covered
        else:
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


def _failsafe_findings(f: Flight, intervals, counts, excused: dict[str, int]) -> list[dict]:
    out = []
    if intervals or counts:
        unsent = ("; steps the command path did not answer, replaced by the failsafe: "
                  + ", ".join(f"{t} {n}" for t, n in sorted(excused.items()))) if excused else ""
        out.append({"kind": "failsafe", "source": "sim", "intervals_s": intervals,
                    "duration_s": sum(b - a for a, b in intervals), "engagements": counts,
                    "unanswered_steps": dict(sorted(excused.items())),
                    "text": f"failsafe engaged {sum(counts.values()) or len(intervals)} "
                            f"time(s): {_spans(intervals) or 'between two statuses'} "
                            f"({', '.join(sorted(counts)) or 'agents unknown'}){unsent}"})
    ctrl = controller_failsafe_intervals(f)
    if ctrl:
        out.append({"kind": "failsafe", "source": "controller", "intervals_s": ctrl,
                    "duration_s": sum(b - a for a, b in ctrl),
                    "text": f"controller on its hold/failsafe command (non-finite state or "
                            f"reference) {len(ctrl)} time(s): {_spans(ctrl)}"})
    return out


def _realtime_notes(f: Flight, m: dict) -> list[dict]:
    """Real time drops what comes late: the sim's late and missing commands, and the periods
    its step timer skipped (the plant fell behind the wall clock), counted, with what the host
    took from the sim's CPUs (a virtual machine's steal) and the loop's latency from each
    state to its last command (p99, maximum) beside them."""
    if m["run"].get("mode") != "realtime" or not f.sim_status_history:
        return []
    last = f.sim_status_history[-1][1]
    late = sum(v for k, v in last.items() if k.endswith(".late") and isinstance(v, int))
    missing = sum(v for k, v in last.items() if k.endswith(".missing") and isinstance(v, int))
    skipped = last.get("ticks_skipped")
    skipped = skipped if isinstance(skipped, int) else 0
    if not late and not missing and not skipped:
        return []
    text = (f"real time: {late} late and {missing} missing agent commands (the sim held the "
            "previous command)")
    steal = last.get("host_steal_ms")
    steal = steal if isinstance(steal, int) else None
    if skipped:
        text += (f"; the step timer skipped {skipped} periods (the plant fell that many steps "
                 "behind the wall clock)")
        if steal:
            text += f", the host took {steal} ms of the sim's CPUs (steal)"
    latency = {k: last[f"answer_{k}_ms"] for k in ("p99", "max")
               if isinstance(last.get(f"answer_{k}_ms"), (int, float))}
    if len(latency) == 2:
        text += (f"; state to last command: p99 {latency['p99']:g} ms, max "
                 f"{latency['max']:g} ms")
    return [{"kind": "realtime", "late": late, "missing": missing, "ticks_skipped": skipped,
             "host_steal_ms": steal, **{f"answer_{k}_ms": v for k, v in latency.items()},
             "text": text}]


def _writer_findings(f: Flight) -> list[dict]:
    """One ``foreign_writer`` finding per topic and writer that a reader refused (the last
    status of each node, the recorder's metadata); the other refusals as a note."""
    sources = {name: d["values"] for name, d in f.diagnostics.items()}
    sources["recorder"] = f.refused_writers
    found: dict[tuple[str, str], dict[str, int]] = {}
    others: dict[str, int] = {}
    for reader, values in sources.items():
        for topic, writer, n in foreign_findings(values):
            found.setdefault((topic, writer), {})[reader] = n
        for key, n in values.items():
            if key.startswith(("unidentified_writer ", "second_writer ")) and \
                    isinstance(n, int):
                others[f"{key} ({reader})"] = n
    out = [{"kind": "foreign_writer", "topic": topic, "writer": writer,
            "refused": max(readers.values()), "readers": sorted(readers),
            "text": f"{topic} written by {writer}, not its planned writer: "
                    f"{max(readers.values())} messages refused ({', '.join(sorted(readers))})"}
           for (topic, writer), readers in sorted(found.items())]
    if others:
        out.append({"kind": "writers", "refused": others,
                    "text": "messages refused: " + ", ".join(
                        f"{k} {n}" for k, n in sorted(others.items()))})
    return out


def _fault_findings(f: Flight, m: dict) -> list[dict]:
    """``uncontrollable`` or the ``faults`` note, from the allocator's last status."""
    values = (f.diagnostics.get("allocator") or {}).get("values") or {}
    worst = values.get("worst_outcome", "nominal")
    if worst == "nominal":
        return []
    dt = m["run"].get("control_period_s") or 0.0
    step = values.get("worst_outcome_step")
    when = f" at t = {step * dt:.3f} s (step {step})" if isinstance(step, int) and dt else ""
    lost = values.get("lost_agents") or "none"
    isolated = sorted(k.removeprefix("isolated.") for k in values if k.startswith("isolated."))
    what = f"agents lost: {lost}" + (f"; isolated: {', '.join(isolated)}" if isolated else "")
    reason = values.get("worst_outcome_reason", "")
    if worst == "uncontrollable":
        return [{"kind": "uncontrollable", "step": step, "lost_agents": lost,
                 "isolated": isolated, "reason": reason,
                 "text": f"the remaining rotors cannot hold the payload{when}: {reason} "
                         f"({what})"}]
    return [{"kind": "faults", "step": step, "lost_agents": lost, "isolated": isolated,
             "text": f"faults acted on{when}, flown on with the rest ({what})"}]


def _goal_notes(f: Flight, m: dict) -> list[dict]:
    """The mission is judged against the set-points of the record (the guidance's
    ``setpoint_ned_m``), which goals set in flight change: say so when run.json's differs."""
    planned, sr = (f.run or {}).get("goal_ned_m"), m.get("step_response")
    if planned is None or not sr or sr.get("setpoint_source") != "position_reference":
        return []
    final = sr["setpoint_ned_m"]
    if math.dist(final, planned) < 1e-6:
        return []
    changes = max(0, len(m.get("setpoints") or ()) - 1)
    return [{"kind": "goals", "planned_ned_m": list(planned), "final_ned_m": final,
             "setpoint_changes": changes,
             "text": f"judged against the last set-point flown, NED "
                     f"({', '.join(f'{v:.2f}' for v in final)}) m from t = {sr['t0_s']:.2f} s, "
                     f"not run.json's goal ({', '.join(f'{v:.2f}' for v in planned)}); "
                     f"{changes} set-point changes"}]


def judge(f: Flight, m: dict, tol: Tolerances | None = None) -> dict:
    """The verdict dict of one run (metrics.json ``verdict``)."""
    sensing = m["run"].get("sensing") or "ideal"
    tol = for_sensing(tol or Tolerances(), sensing)
    findings: list[dict] = []
    exit_info = m["run"].get("exit") or {}
    reason = _LAUNCHER_REASONS.get(exit_info.get("code"))
    if reason:
        findings.append({"kind": reason, "text": exit_info.get("reason", reason)})
    findings += _writer_findings(f)
    findings += _fault_findings(f, m)
    intervals, counts = failsafe_intervals(f)
    excused: dict[str, int] = {}
    findings += _data_findings(f, m, intervals, excused)
    findings += _failsafe_findings(f, intervals, counts, excused)
    mission_findings, judged = _tolerance_findings(m, tol)
    findings += mission_findings
    findings += _realtime_notes(f, m)
    findings += _goal_notes(f, m)
    kinds = {x["kind"] for x in findings}
    status = next((k for k in SEVERITY if k in kinds), "flown")
    code = SEVERITY.get(status, FLOWN_CODE)
    if status == "flown":
        summary = ("mission flown within its tolerances" if judged else
                   "flown; no set-point or circle in the record, so no mission tolerance")
        summary += "".join(f"; {x['text']}" for x in findings
                           if x["kind"] in ("realtime", "goals", "writers", "faults"))
    else:
        summary = f"{status.replace('_', ' ')}: " + "; ".join(
            x["text"] for x in findings if x["kind"] == status)
    return {"status": status, "exit_code": code, "summary": summary, "findings": findings,
            "tolerances": asdict(tol), "sensing": sensing}
