"""Write a run's metrics.json, report.md and figures; compare several runs side by side.

The verdict comes first: metrics.json and report.md are written before matplotlib is even
imported, then the figures, then report.md again with their links. A launcher stopped by a
signal thus has its verdict within its stop grace, whatever the figures cost.
"""

from __future__ import annotations

from collections.abc import Sequence
import json
import math
from pathlib import Path

from coquad_guidance.missions.base import fmt, md_table
from coquad_guidance.missions.registry import REGISTRY, specs

from .analysis import Options, compute_metrics, headline, record_of, settling_bands
from .recording import Flight, read_run

DEFINITIONS = """\
- **Settling time** (per axis X, Y north/east NED, altitude = -z): time, counted from the moment
  the final set-point became active (its first PositionReference, else the first state), after
  which the error to the final set-point stays within the band
  `max(band_frac x |step|, band_min)` (here {band_frac_pct:g} % and {band_min_m:g} m) until the
  end of the record; the last crossing is interpolated linearly. 0 if it never leaves the band,
  n/a if the last sample is outside.
- **Overshoot**: largest excursion past the set-point in the direction of the step, in metres
  and in % of the step; n/a on an axis whose step is smaller than the band.
- **Final error**: position minus set-point at the last state (signed, m).
- **Position RMS error**: state position minus PositionReference of the same `step`.
  **Attitude / altitude RMS**: from `/coquad/tracking_error` (controller's `X - X_d`).
- **Saturation time**: steps in which any agent's command has `saturated` set, times the
  control period (median state stamp interval); % of the steps with commands.
"""
#: the last definition, after the missions' own (``MissionSpec.definition``)
_STEPS_MISSING = """\
- **State steps missing**: integers missing between the first and the last recorded state
  `step` (a lockstep record has none).
"""
# (the definitions live in coquad_tools.metrics and in each mission's module; this text is
# their summary for the reader)


def _md_table(header: Sequence[str], rows: Sequence[Sequence[str]]) -> str:
    return "\n".join(md_table(header, rows))


def metrics_table(m: dict) -> str:
    """The compact markdown table printed to stdout."""
    return _md_table(["metric", "value"], headline(m))


_f = fmt


def verdict_markdown(v: dict) -> list[str]:
    out = ["## Verdict", "", f"**{v['status'].replace('_', ' ')}** (exit code {v['exit_code']}):"
           f" {v['summary']}", ""]
    if v["findings"]:
        out += [f"- {x['kind'].replace('_', ' ')}: {x['text']}" for x in v["findings"]] + [""]
    units = {"_m": " m"}

    def tol(name: str, value: float) -> str:
        unit = next((u for s, u in units.items() if name.endswith(s)), "")
        label = name[: -len(next(s for s in units if name.endswith(s)))] if unit else name
        return f"{label.replace('_', ' ')} {value:g}{unit}"
    out += ["Tolerances: " + ", ".join(tol(k, x) for k, x in v["tolerances"].items()) + ".", ""]
    return out


#: set-point rows listed in report.md (the first ones and the last one; all in metrics.json)
SETPOINT_ROWS = 20


def setpoints_markdown(setpoints: list[dict]) -> list[str]:
    """The set-points the guidance flew (take-off, the mission's, goals set in flight)."""
    if not setpoints:
        return []
    shown = setpoints if len(setpoints) <= SETPOINT_ROWS else \
        setpoints[:SETPOINT_ROWS - 1] + setpoints[-1:]
    rows = [(f"{x['t_start_s']:.3f}", ", ".join(f"{v:.3f}" for v in x["setpoint_ned_m"]))
            for x in shown]
    out = ["## Set-points flown", "", f"{len(setpoints)} set-point(s), "
           f"{len(setpoints) - 1} change(s)"
           + (f"; the first {SETPOINT_ROWS - 1} and the last shown (all in metrics.json "
              "`setpoints`)" if len(setpoints) > SETPOINT_ROWS else "") + ".", ""]
    return out + [_md_table(["from t [s]", "set-point NED [m]"], rows), ""]


def profiles_markdown(profiles: list[dict]) -> list[str]:
    """The launcher profiles flown (run.json's ``profiles``), in order: what each set."""
    if not profiles:
        return []
    rows = [(p["name"], p["description"], "; ".join(
        [f"{k}: {json.dumps(v)}" for k, v in p.get("options", {}).items()]
        + [f"{k} = {json.dumps(v)}" for k, v in p.get("set", {}).items()]))
        for p in profiles]
    return ["## Profiles", "", "Composed in order (a later one wins; `--set` and the options "
            "given on the command line win over them); files and values in run.json.", "",
            _md_table(["profile", "what it is", "options; parameters"], rows), ""]


def render_markdown(m: dict, figure_paths: Sequence[Path]) -> str:
    run = m["run"]
    out = [f"# coquad flight report: {run['directory']}", ""]
    info = [("scenario", run.get("scenario")), ("controller", run.get("controller")),
            ("mode", run.get("mode")), ("agents", run.get("agents")),
            # --vehicle as given (its file in run.json); none: the parameters file's vehicle
            ("vehicle", run.get("vehicle") or "the parameters file's"),
            ("duration (sim, requested) [s]", run.get("duration_s")),
            ("recorded sim time [s]", run.get("recorded_sim_time_s")),
            ("wall time [s]", run.get("wall_time_s")),
            ("real-time factor", run.get("real_time_factor")),
            ("control period [s]", run.get("control_period_s")),
            ("exit", json.dumps(run.get("exit")) if run.get("exit") is not None else None),
            ("record truncated", run.get("truncated_record"))]
    out += ["## Run", "", _md_table(["", ""], [(k, _f(v)) for k, v in info]), ""]
    out += profiles_markdown(run.get("profiles") or [])
    if run.get("truth_vehicle"):           # the plant flies another vehicle
        out += ["## Model mismatch (the plant's vehicle vs the one the nodes believe)", "",
                _md_table(["parameter", "believed", "flown"],
                          [(k, json.dumps(a), json.dumps(b))
                           for k, (a, b) in run["truth_vehicle"].items()]), ""]
    out += verdict_markdown(m["verdict"])
    out += setpoints_markdown(m.get("setpoints") or [])
    out += ["## Summary", "", metrics_table(m), ""]
    sr = m.get("step_response")
    if sr:
        out += ["## Step response", "",
                f"Final set-point (NED) {[round(v, 3) for v in sr['setpoint_ned_m']]} m "
                f"from {sr['setpoint_source']}, active from t = {sr['t0_s']:.3f} s.", ""]
        rows = []
        for axis in ("x", "y", "altitude"):
            a = sr[axis]
            rows.append([axis, _f(a["initial_m"]), _f(a["setpoint_m"]), _f(a["step_m"]),
                         _f(a["band_m"]), _f(a["settling_time_s"]), _f(a["overshoot_pct"]),
                         _f(a["overshoot_m"]), _f(a["final_error_m"]), _f(a["max_abs_error_m"]),
                         _f(a["rise_time_s"])])
        out += [_md_table(["axis", "initial [m]", "set-point [m]", "step [m]", "band [m]",
                           "settling [s]", "overshoot [%]", "overshoot [m]", "final error [m]",
                           "max abs error [m]", "rise 10-90 % [s]"], rows), ""]
    tr = m["tracking"]
    rows = []
    if tr.get("position_rms_m"):
        p = tr["position_rms_m"]
        rows += [("position x / y / z RMS [m]", f"{_f(p['x'])} / {_f(p['y'])} / {_f(p['z'])}"),
                 ("position error norm RMS [m]", _f(tr["position_error_norm_rms_m"]))]
    for key, name, unit in (("attitude_rms_deg", "Euler angle", "deg"),
                            ("euler_rate_rms_deg_s", "Euler rate", "deg/s")):
        if tr.get(key):
            a = tr[key]
            rows.append((f"{name} roll / pitch / yaw RMS [{unit}]",
                         f"{_f(a['roll'])} / {_f(a['pitch'])} / {_f(a['yaw'])}"))
    rows += [("altitude z - z_d RMS [m]", _f(tr.get("z_error_rms_m"))),
             ("altitude z - z_d max abs [m]", _f(tr.get("z_error_max_abs_m"))),
             ("altitude vs position reference RMS [m]",
              _f(tr.get("altitude_vs_reference_rms_m"))),
             ("z rate error RMS [m/s]", _f(tr.get("z_rate_error_rms_m_s"))),
             ("degraded steps", _f(tr.get("degraded_steps")))]
    out += ["## Tracking errors", "", _md_table(["", ""], rows), ""]
    if m.get("estimation"):
        e = m["estimation"]
        att = e["attitude_rms_deg"]
        out += ["## Estimation (coquad/state against the sim's ground truth)", "",
                "The mission metrics above are computed on the ground truth.", "",
                _md_table(["", ""], [
                    ("position error RMS / max [m]",
                     f"{_f(e['position_rms_m'])} / {_f(e['position_max_m'])}"),
                    ("velocity error RMS [m/s]", _f(e["velocity_rms_m_s"])),
                    ("attitude error RMS roll/pitch/yaw [deg]",
                     " / ".join(_f(att[k]) for k in ("roll", "pitch", "yaw"))),
                    ("steps compared / degraded (no position)",
                     f"{e['steps']} / {e['degraded_steps']}")]), ""]
    for mission in specs():
        if mission.report is not None:
            out += mission.report(m)
    if m["agents"]:
        rows = [[f"agent_{j}", a["commands"], _f(a["thrust_peak_n"]), _f(a["thrust_mean_n"]),
                 _f(a["thrust_min_n"]), " / ".join(_f(v) for v in a["moment_peak_abs_nm"]),
                 _f(a.get("saturated_s")), _f(a["missing_steps"])]
                for j, a in m["agents"].items()]
        out += ["## Agents", "", _md_table(
            ["agent", "commands", "thrust peak [N]", "thrust mean [N]", "thrust min [N]",
             "moment x/y/z peak abs [N m]", "saturated [s]", "steps without command"], rows),
            ""]
        sat = m["saturation"]
        out += [f"Saturation (any agent): {_f(sat['any_s'])} s, {_f(sat['any_pct'])} % of the "
                f"steps with commands ({sat['steps']} steps).", ""]
    if m.get("system_command"):
        c = m["system_command"]
        out += [f"System command: U_F peak {_f(c['thrust_peak_n'])} N, mean "
                f"{_f(c['thrust_mean_n'])} N; |U_Mx|, |U_My|, |U_Mz| peak "
                f"{' / '.join(_f(v) for v in c['moment_peak_abs_nm'])} N m.", ""]
    fm = m.get("faults")
    if fm:
        rows = [(f"plant fault at {x['t_s']:.3f} s", x["fault"]) for x in fm["plant"]]
        rows += [(k, _f(fm[k])) for k in (
            "acted_s", "latency_s", "outcome", "lost_agents", "altitude_drop_m", "touched_down",
            "error_10s_m", "max_error_after_10s_m", "circle_radial_rms_after_m")]
        rows += [(f"isolated {k}", v) for k, v in fm["isolated"].items()]
        out += ["## Faults", "", _md_table(["", ""], rows), "",
                "Definitions: `coquad_tools.fault_metrics` (docs/faults.md).", ""]
    d = m["sim_diagnostics"]
    out += ["## Sim diagnostics (last status)", "",
            f"Rejected commands: {_f(m['rejected_commands'])}.", ""]
    if d["values"]:
        out += [_md_table(["key", "value"], sorted((k, _f(v)) for k, v in d["values"].items())),
                ""]
    else:
        out += ["No diagnostics status of the sim in the record.", ""]
    rec = m["recording"]
    g = rec["state_steps"]
    out += ["## Recording", "", f"state steps missing: {rec['state_steps_missing']}", "",
            f"State steps {g['first']} .. {g['last']}: {g['received']} received, "
            f"{g['distinct']} distinct, {g['duplicates']} repeated"
            + (f"; gaps (after, next): {g['gaps']}" if g["gaps"] else "") + ".", ""]
    out += [_md_table(["topic", "type", "messages"],
                      [(t, rec["types"].get(t, ""), n)
                       for t, n in rec["message_counts"].items()]), ""]
    if figure_paths:
        out += ["## Figures", ""] + [f"![{p.stem}]({p.name})" for p in figure_paths] + [""]
    if m["warnings"]:
        out += ["## Warnings", ""] + [f"- {w}" for w in m["warnings"]] + [""]
    o = m["options"]
    text = DEFINITIONS + "".join(s.definition for s in specs()) + _STEPS_MISSING
    out += ["## Definitions", "", text.format(
        band_frac_pct=100 * o["band_frac"], band_min_m=o["band_min_m"],
        on_circle_tol_m=o["on_circle_tol_m"], join_radial_m=o["join_radial_m"],
        arrival_radius_m=o["arrival_radius_m"])]
    return "\n".join(out)


def _json_default(o):
    try:
        import numpy as np
        if isinstance(o, np.generic):
            return o.item()
        if isinstance(o, np.ndarray):
            return o.tolist()
    except ImportError:  # pragma: no cover
        pass
    raise TypeError(f"not JSON serialisable: {type(o).__name__}")


def _clean(o):
    """NaN/inf -> None so that metrics.json is strict JSON."""
    if isinstance(o, float) and not math.isfinite(o):
        return None
    if isinstance(o, dict):
        return {k: _clean(v) for k, v in o.items()}
    if isinstance(o, (list, tuple)):
        return [_clean(v) for v in o]
    return o


def write_json(path: Path, data) -> None:
    path.write_text(json.dumps(_clean(data), indent=1, default=_json_default) + "\n",
                    encoding="utf-8")


def report_run(directory: str | Path, opts: Options | None = None, make_figures: bool = True,
               flight: Flight | None = None) -> tuple[dict, list[Path]]:
    """Read DIR/run.mcap, write DIR/metrics.json, DIR/report.md and the figures.

    Returns (metrics, figure paths). Raises recording.RecordError if there is no usable record.
    """
    directory = Path(directory)
    f = flight or read_run(directory)
    m = compute_metrics(f, opts)
    m["figures"] = []
    write_json(f.directory / "metrics.json", m)
    (f.directory / "report.md").write_text(render_markdown(m, []), encoding="utf-8")
    if not make_figures:
        return m, []
    # matplotlib only once the verdict is on disk
    from . import figures
    figs = figures.single_run_figures(f.directory, f, settling_bands(m))
    mission = REGISTRY.get(m["run"]["scenario"])
    if mission is not None and mission.figures:
        figs += figures.mission_figures(f.directory, mission.figures, record_of(f, opts), m)
    m["figures"] = [str(p) for p in figs]
    write_json(f.directory / "metrics.json", m)
    (f.directory / "report.md").write_text(render_markdown(m, figs), encoding="utf-8")
    return m, figs


def _unique_labels(labels: Sequence[str]) -> list[str]:
    seen: dict[str, int] = {}
    out = []
    for lab in labels:
        n = seen.get(lab, 0)
        seen[lab] = n + 1
        out.append(lab if n == 0 else f"{lab}-{n + 1}")
    return out


def compare_runs(directories: Sequence[str | Path], out: str | Path,
                 labels: Sequence[str] | None = None, opts: Options | None = None,
                 make_figures: bool = True, per_run_reports: bool = True) -> dict:
    """Overlay figures and a side-by-side table of several runs, written into ``out``.

    Labels default to each run's controller (run.json), else its directory name. Writes
    OUT/compare.md and OUT/compare.json; also each run's own report unless
    ``per_run_reports`` is False. Returns the compare.json content.
    """
    if len(directories) < 2:
        raise ValueError("compare needs at least two run directories")
    if labels is not None and len(labels) != len(directories):
        raise ValueError(f"--labels: {len(labels)} labels for {len(directories)} runs")
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    flights = [read_run(d) for d in directories]
    if labels is None:
        labels = [f.run.get("controller") or f.directory.name for f in flights]
    labels = _unique_labels(list(labels))
    runs = {}
    for label, f in zip(labels, flights):
        if per_run_reports:
            m, _ = report_run(f.directory, opts, make_figures, flight=f)
        else:
            m = compute_metrics(f, opts)
        runs[label] = {"directory": str(f.directory), "metrics": m}
    figs = []
    if make_figures:
        from . import figures
        figs = figures.compare_figures(out, list(zip(labels, flights)))
    table_rows = [h[0] for h in headline(runs[labels[0]]["metrics"])]
    values = {lab: dict(headline(runs[lab]["metrics"])) for lab in labels}
    rows = [[name] + [values[lab].get(name, "n/a") for lab in labels] for name in table_rows]
    md = ["# coquad comparison: " + " vs ".join(labels), "",
          _md_table(["run"] + labels, [["directory"] + [runs[lab]["directory"] for lab in labels]]
                    + [["scenario"] + [str(runs[lab]["metrics"]["run"]["scenario"])
                                       for lab in labels]]), "",
          _md_table(["metric"] + labels, rows), ""]
    if figs:
        md += ["## Figures", ""] + [f"![{p.stem}]({p.name})" for p in figs] + [""]
    (out / "compare.md").write_text("\n".join(md), encoding="utf-8")
    result = {"labels": labels, "runs": runs, "table": {lab: values[lab] for lab in labels},
              "figures": [str(p) for p in figs]}
    write_json(out / "compare.json", result)
    return result


def compare_table(result: dict) -> str:
    labels = result["labels"]
    names = list(result["table"][labels[0]].keys())
    return _md_table(["metric"] + labels,
                     [[n] + [result["table"][lab].get(n, "n/a") for lab in labels] for n in names])
