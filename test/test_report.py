"""coquad_report on synthetic flight records with closed-form metrics (no running graph).

Each test writes a ``run.mcap`` as the recorder does (coquad_testing.synthetic_record) from a
known trajectory, runs the report and checks the metrics against their closed forms.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pytest
from scipy.optimize import brentq

from coquad_testing.synthetic_run import (
    ALT_GOAL,
    DT,
    EULER_ERR,
    N_STEPS,
    REF_START,
    RUN_JSON,
    TAU_X,
    WN,
    X_GOAL,
    ZETA,
    alt_response,
    make_run,
    setpoint_traj,
)
from coquad_tools import figures
from coquad_tools.analysis import Options, compute_metrics
from coquad_tools.record_repair import is_complete
from coquad_tools.recording import RecordError, read_run
from coquad_tools.report import main as report_main
from coquad_tools.reporting import compare_runs, report_run


@pytest.fixture(scope="module")
def setpoint_run(tmp_path_factory):
    d = make_run(tmp_path_factory.mktemp("setpoint"), run=RUN_JSON)
    m, figs = report_run(d)
    return d, m, figs


def _alt_settling_closed_form(band):
    """Exact settling time of the second-order response for an absolute band [m]: the last
    extremum of |e| above the band is at k pi / wd; the root after it is the settling time."""
    wd = WN * math.sqrt(1 - ZETA**2)
    s = ZETA * WN
    # |e| at the k-th extremum t_k = k pi / wd is ALT_GOAL * exp(-s t_k)
    k = math.floor(math.log(ALT_GOAL / band) / (s * math.pi / wd))
    err = lambda tau: abs(ALT_GOAL * (alt_response(tau) - 1)) - band  # noqa: E731
    lo, hi = k * math.pi / wd, (k + 1) * math.pi / wd
    return brentq(err, lo + 1e-12, hi - 1e-9 if k == 0 else hi)


def test_setpoint_settling_overshoot_final_error(setpoint_run):
    _, m, _ = setpoint_run
    sr = m["step_response"]
    assert sr["setpoint_source"] == "position_reference"
    assert sr["t0_s"] == pytest.approx(REF_START * DT)
    x, y, alt = sr["x"], sr["y"], sr["altitude"]
    # X: first order, band = 2 % of 10 m = 0.2 m  ->  t_s = tau ln(10 / 0.2)
    assert x["band_m"] == pytest.approx(0.2)
    assert x["settling_time_s"] == pytest.approx(TAU_X * math.log(X_GOAL / 0.2), abs=2e-3)
    assert x["overshoot_m"] == 0.0 and x["overshoot_pct"] == 0.0
    t_end = (N_STEPS - 1 - REF_START) * DT
    assert x["final_error_m"] == pytest.approx(-X_GOAL * math.exp(-t_end / TAU_X), rel=1e-6)
    # rise time 10-90 % of a first-order response: tau ln 9
    assert x["rise_time_s"] == pytest.approx(TAU_X * math.log(9), abs=2e-3)
    # altitude: second order, overshoot exp(-pi zeta / sqrt(1 - zeta^2)), band 0.1 m
    ov = math.exp(-math.pi * ZETA / math.sqrt(1 - ZETA**2))
    assert alt["overshoot_pct"] == pytest.approx(100 * ov, abs=0.05)
    assert alt["overshoot_m"] == pytest.approx(ALT_GOAL * ov, abs=0.003)
    assert alt["band_m"] == pytest.approx(0.1)
    assert alt["settling_time_s"] == pytest.approx(_alt_settling_closed_form(0.1), abs=5e-3)
    # Y: no step -> settled from the start, no overshoot, the peak deviation is reported
    assert y["settling_time_s"] == 0.0
    assert y["overshoot_pct"] is None and y["overshoot_m"] is None
    assert y["max_abs_error_m"] == pytest.approx(0.05, abs=1e-4)


def test_setpoint_rms_thrust_saturation_diagnostics(setpoint_run):
    d, m, _ = setpoint_run
    tr = m["tracking"]
    # reference = state - 0.3 sin(pi t) on x over exactly 7 periods: RMS 0.3 / sqrt(2)
    assert tr["position_rms_m"]["x"] == pytest.approx(0.3 / math.sqrt(2), rel=1e-9)
    assert tr["position_rms_m"]["y"] == pytest.approx(0.0, abs=1e-12)
    assert tr["position_error_norm_rms_m"] == pytest.approx(0.3 / math.sqrt(2), rel=1e-9)
    for axis, e in zip(("roll", "pitch", "yaw"), EULER_ERR):
        assert tr["attitude_rms_deg"][axis] == pytest.approx(abs(math.degrees(e)), rel=1e-9)
    assert tr["z_error_rms_m"] == pytest.approx(0.1 / math.sqrt(2), rel=1e-9)
    a1, a2 = m["agents"]["1"], m["agents"]["2"]
    assert a1["thrust_peak_n"] == pytest.approx(12.0, abs=1e-9)
    assert a1["thrust_mean_n"] == pytest.approx(10.0, abs=1e-9)     # 8 whole periods
    assert a2["thrust_peak_n"] == a2["thrust_mean_n"] == 8.0
    assert a1["commands"] == N_STEPS and a1["missing_steps"] == 0
    assert a1["saturated_s"] == pytest.approx(10 * DT)
    sat = m["saturation"]
    assert sat["steps"] == 15
    assert sat["any_s"] == pytest.approx(15 * DT)
    assert sat["any_pct"] == pytest.approx(100 * 15 / N_STEPS)
    assert m["run"]["control_period_s"] == pytest.approx(DT)
    # the last status of the sim: agent 1 rejected (N_STEPS - 1) // 50 = 15, agent 2 one;
    # the controller's "rejected_references" is not the sim's
    assert m["sim_diagnostics"]["values"]["rejected_commands_agent_1"] == 15
    assert m["rejected_commands"] == 16
    assert m["sim_diagnostics"]["values"]["mode"] == "lockstep"
    assert m["run"]["real_time_factor"] == 12.5
    counts = m["recording"]["message_counts"]
    assert counts["/coquad/state"] == N_STEPS and counts["/clock"] == N_STEPS
    assert counts["/coquad/position_reference"] == N_STEPS - REF_START
    assert m["recording"]["state_steps_missing"] == 0
    saved = json.loads((d / "metrics.json").read_text())
    assert saved["step_response"]["x"]["settling_time_s"] == m["step_response"]["x"][
        "settling_time_s"]
    report = (d / "report.md").read_text()
    assert "state steps missing: 0" in report
    assert "Settling time" in report and "| X settling time |" in report


def test_figures_exist_and_are_images(setpoint_run):
    d, m, figs = setpoint_run
    names = {p.name for p in figs}
    assert {"euler_angles.png", "euler_rates.png", "control_inputs.png", "trajectory_3d.png",
            "agent_commands.png", "position.png", "trajectory_top.png"} <= names
    for p in figs:
        assert p.parent == d
        data = p.read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 10_000
    assert m["figures"] == [str(p) for p in figs]


def test_gap_in_state_steps_is_detected(tmp_path):
    d = make_run(tmp_path / "gap", drop_steps={300, 301, 500}, run=None)
    m, _ = report_run(d, make_figures=False)
    g = m["recording"]["state_steps"]
    assert m["recording"]["state_steps_missing"] == 3
    assert g["gaps"] == [[299, 302], [499, 501]]
    assert "state steps missing: 3" in (d / "report.md").read_text()
    # no run.json: tolerated, scenario inferred from the single set-point
    assert m["run"]["scenario"] == "setpoint" and m["run"]["real_time_factor"] is None
    # the states around the hole still have their commands: 3 steps without a state
    assert m["agents"]["1"]["missing_steps"] == 0


def test_namespaced_record_reads_the_same(tmp_path):
    d = make_run(tmp_path / "ns", prefix="/team_a", run=RUN_JSON)
    f = read_run(d)
    assert "/team_a/coquad/state" in f.counts and len(f.state) == N_STEPS
    assert set(f.agents) == {1, 2}
    m = compute_metrics(f)
    assert m["step_response"]["x"]["settling_time_s"] == pytest.approx(
        TAU_X * math.log(X_GOAL / 0.2), abs=2e-3)


def test_compare_overlays_runs(tmp_path, setpoint_run):
    slow = make_run(tmp_path / "pd", traj=_slow_traj, run={**RUN_JSON, "controller": "pd"})
    out = tmp_path / "cmp"
    result = compare_runs([setpoint_run[0], slow], out, make_figures=True)
    assert result["labels"] == ["tlqr", "pd"]
    t_tlqr = result["runs"]["tlqr"]["metrics"]["step_response"]["x"]["settling_time_s"]
    t_pd = result["runs"]["pd"]["metrics"]["step_response"]["x"]["settling_time_s"]
    assert t_pd == pytest.approx(2 * TAU_X * math.log(X_GOAL / 0.2), abs=4e-3)
    assert t_tlqr < t_pd
    md = (out / "compare.md").read_text()
    assert "| metric | tlqr | pd |" in md and "X settling time" in md
    assert json.loads((out / "compare.json").read_text())["labels"] == ["tlqr", "pd"]
    for name in ("compare_position.png", "compare_euler_angles.png",
                 "compare_control_inputs.png", "compare_trajectory_3d.png",
                 "compare_euler_rates.png", "compare_agent_thrust.png"):
        assert (out / name).stat().st_size > 10_000
    assert (slow / "metrics.json").is_file()
    with pytest.raises(ValueError, match="labels"):
        compare_runs([setpoint_run[0], slow], out, labels=["a"])


def _slow_traj(t):
    """As the set-point trajectory, with X twice as slow."""
    p = setpoint_traj(t)
    tau = np.clip(t - REF_START * DT, 0.0, None)
    p[:, 0] = X_GOAL * (1 - np.exp(-tau / (2 * TAU_X)))
    return p


R_CIRCLE, ALT_CIRCLE, T_JOIN = 20.0, 3.0, 8.0
CENTER = np.array([5.0, -2.0])


def _circle_traj(t):
    """Vehicle on a circle: 10 m inside it until T_JOIN, then radial error 0.3 sin, altitude
    ALT_CIRCLE + 0.2 sin, both with a 2 s period (4 whole periods from 8 s to 16 s)."""
    ang = 0.3 * t
    joined = t >= T_JOIN
    radial = np.where(joined, 0.3 * np.sin(np.pi * (t - T_JOIN)), -10.0)
    alt = ALT_CIRCLE + np.where(joined, 0.2 * np.sin(np.pi * (t - T_JOIN)), -1.0)
    r = R_CIRCLE + radial
    return np.column_stack([CENTER[0] + r * np.cos(ang), CENTER[1] + r * np.sin(ang), -alt])


def _circle_offset(t):
    """state - reference: the reference is exactly on the circle from t = 4 s."""
    p = _circle_traj(t)
    ang = 0.3 * t
    rr = np.where(t >= 4.0, R_CIRCLE, R_CIRCLE * t / 4.0)
    ref = np.column_stack([CENTER[0] + rr * np.cos(ang), CENTER[1] + rr * np.sin(ang),
                           np.full_like(t, -ALT_CIRCLE)])
    return p - ref


def test_circle_rms_after_joined(tmp_path):
    run = {**RUN_JSON, "scenario": "circle", "goal_ned_m": None,
           "circle": {"center_ned_m": CENTER.tolist(), "radius_m": R_CIRCLE,
                      "altitude_m": ALT_CIRCLE}}
    d = make_run(tmp_path / "circle", traj=_circle_traj, ref_offset=_circle_offset, run=run)
    m, _ = report_run(d, make_figures=False)
    c = m["circle"]
    assert m["step_response"] is None
    assert c["joined"] and c["circle_source"] == "run.json"
    # joined at 8 s; the report counts from the first common state/reference sample (2 s)
    assert c["joined_time_s"] == pytest.approx(T_JOIN - REF_START * DT, abs=1e-9)
    # from 8 s to the end (15.98 s): 400 samples = 4 whole periods of the 0.3 sin
    assert c["rms_radial_error_m"] == pytest.approx(0.3 / math.sqrt(2), rel=1e-6)
    assert c["rms_altitude_error_m"] == pytest.approx(0.2 / math.sqrt(2), rel=1e-6)
    assert c["max_abs_radial_error_m"] == pytest.approx(0.3, abs=1e-4)
    assert "## Circle" in (d / "report.md").read_text()
    # without run.json's circle the circle is fitted to the reference path
    (d / "run.json").unlink()
    m2 = compute_metrics(read_run(d), Options(scenario="circle"))
    assert m2["circle"]["radius_m"] == pytest.approx(R_CIRCLE, rel=1e-6)
    assert m2["circle"]["center_ned_m"] == pytest.approx(CENTER.tolist(), abs=1e-6)


WAYPOINTS = np.array([[0.0, 0.0, -2.0], [10.0, 0.0, -2.0], [10.0, 5.0, -2.0]])
WP_SWITCH = (REF_START * DT, 6.0, 11.0)    # [s] each waypoint becomes active
SPEED = 4.0                                # [m/s] straight legs


def _wp_traj(t):
    """Straight legs at SPEED from the previous waypoint, starting when each is active."""
    p = np.tile(WAYPOINTS[0], (t.size, 1))
    for i in (1, 2):
        leg = WAYPOINTS[i] - WAYPOINTS[i - 1]
        length = np.linalg.norm(leg)
        s = np.clip((t - WP_SWITCH[i]) * SPEED, 0.0, length)
        p = np.where((t >= WP_SWITCH[i])[:, None], WAYPOINTS[i - 1] + np.outer(s / length, leg),
                     p)
    return p


def _wp_setpoint(t):
    idx = np.searchsorted(WP_SWITCH, t, side="right") - 1
    return WAYPOINTS[np.clip(idx, 0, 2)]


def test_waypoint_arrivals(tmp_path):
    run = {**RUN_JSON, "scenario": "waypoints", "goal_ned_m": None}
    d = make_run(tmp_path / "wp", traj=_wp_traj, setpoint_fn=_wp_setpoint, run=run)
    m, _ = report_run(d, make_figures=False)
    wps = m["waypoints"]
    assert [w["index"] for w in wps] == [1, 2, 3]
    assert all(w["reached"] for w in wps)
    assert wps[0]["time_to_arrive_s"] == pytest.approx(0.0)
    # leg of 10 m at 4 m/s, arrival radius 0.5 m: (10 - 0.5) / 4 s after activation
    assert wps[1]["time_to_arrive_s"] == pytest.approx((10 - 0.5) / SPEED, abs=DT)
    assert wps[2]["time_to_arrive_s"] == pytest.approx((5 - 0.5) / SPEED, abs=DT)
    assert wps[1]["active_at_s"] == pytest.approx(6.0)
    # the step response refers to the last waypoint, active from 11 s
    assert m["step_response"]["t0_s"] == pytest.approx(11.0)
    assert m["step_response"]["y"]["step_m"] == pytest.approx(5.0, abs=1e-9)


def test_truncated_record_is_read_up_to_the_cut(tmp_path):
    d = make_run(tmp_path / "cut", run=None, n_steps=400, chunk_size=16 * 1024)
    data = (d / "run.mcap").read_bytes()
    (d / "run.mcap").write_bytes(data[: len(data) // 2])
    f = read_run(d)
    assert f.truncated and any("ends early" in w for w in f.warnings)
    assert 0 < len(f.state) < 400
    m = compute_metrics(f)
    assert m["recording"]["truncated"]


def test_missing_record_and_cli(tmp_path, setpoint_run):
    with pytest.raises(RecordError, match="does not exist"):
        read_run(tmp_path)
    script = ["-m", "coquad_tools.report"]
    r = subprocess.run([sys.executable, *script, str(tmp_path / "nothing")],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 2 and "does not exist" in r.stderr
    r = subprocess.run([sys.executable, *script, str(setpoint_run[0]), "--no-figures"],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert "| metric | value |" in r.stdout
    assert "| state steps missing | 0 |" in r.stdout
    assert "| X settling time | 3.91 s |" in r.stdout
    assert "report: " in r.stdout


def test_metrics_and_report_are_written_before_the_figures(tmp_path, monkeypatch):
    d = make_run(tmp_path / "run", run=RUN_JSON, n_steps=200)
    seen = {}

    def figures_after_the_verdict(directory, flight, bands):
        seen["metrics"] = json.loads((directory / "metrics.json").read_text())["verdict"]
        seen["report"] = (directory / "report.md").read_text()
        return []
    monkeypatch.setattr(figures, "single_run_figures", figures_after_the_verdict)
    m, _ = report_run(d)
    assert seen["metrics"]["status"] == m["verdict"]["status"]
    assert "## Verdict" in seen["report"]


def test_coquad_report_repairs_a_record_that_lost_its_end(tmp_path, capsys):
    d = make_run(tmp_path / "cut", run=None, n_steps=400, chunk_size=16 * 1024)
    data = (d / "run.mcap").read_bytes()
    (d / "run.mcap").write_bytes(data[: len(data) // 2])      # the launcher killed in flight
    assert not is_complete(d / "run.mcap")
    assert report_main([str(d), "--no-figures", "-q"]) == 0
    assert is_complete(d / "run.mcap")
    assert "repaired" in capsys.readouterr().err
    assert (d / "metrics.json").is_file()
