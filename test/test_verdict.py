"""The verdict (coquad_tools.verdict) on small synthetic records: each finding and its code."""

from __future__ import annotations

import json

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
import pytest

from coquad_interfaces.msg import AgentCommand, PositionReference, SystemState, TrackingError
from coquad_testing.synthetic_record import SyntheticRecord, stamp
from coquad_tools.analysis import compute_metrics
from coquad_tools.recording import read_run
from coquad_tools.verdict import SEVERITY, Tolerances

DT_NS = 20_000_000                   # 50 Hz
N = 500                              # 10 s
GOAL = (10.0, 0.0, -3.0)


def _sim_status(t_ns: int, engaged: bool) -> DiagnosticArray:
    d = DiagnosticArray()
    stamp(d, t_ns, "")
    values = [KeyValue(key="failsafe_engaged", value=str(engaged)),
              KeyValue(key="agent_1.watchdog", value="failsafe:hold" if engaged else "ok"),
              KeyValue(key="agent_1.failsafe_engagements", value="1" if engaged or
                       t_ns > 6 * 10**9 else "0")]
    d.status = [DiagnosticStatus(name="sim: plant", values=values)]
    return d


def flight(tmp_path, final_error_m=0.0, drop_cmd=(), failsafe=None, exit_code=0,
           duration_s=N * DT_NS * 1e-9, degraded=None, sensing=None, setpoint=None,
           planned=GOAL, metrics=False, statuses=(), metadata=None):
    """A set-point flight reaching GOAL + final_error_m in x; ``failsafe``: (t0, t1) [s] of
    the sim's; ``degraded``: (t0, t1) [s] the controller answered degraded (tracking error);
    ``statuses``: (name, {key: value}) published once at 5 s; ``metadata``: the record's."""
    rec = SyntheticRecord()
    for k in range(N):
        t = k * DT_NS
        frac = min(1.0, k / (N / 2))
        s = SystemState(step=k)
        stamp(s, t)
        s.position_ned_m = [GOAL[0] * frac + final_error_m * (k == N - 1), 0.0, GOAL[2] * frac]
        rec.add("/coquad/state", t, s)
        p = PositionReference(step=k)
        stamp(p, t)
        p.position_ned_m = list(s.position_ned_m)
        p.setpoint_ned_m = list(setpoint(k) if setpoint else GOAL)
        rec.add("/coquad/position_reference", t, p)
        for j in (1, 2):
            if (j, k) not in drop_cmd:
                c = AgentCommand(step=k, thrust_n=11.0)
                stamp(c, t, f"agent_{j}")
                rec.add(f"/agent_{j}/cmd", t, c)
        if degraded:
            e = TrackingError(step=k, degraded=degraded[0] <= t * 1e-9 < degraded[1])
            stamp(e, t)
            rec.add("/coquad/tracking_error", t, e)
        for name, values in statuses if k == N // 2 else ():
            d = DiagnosticArray()
            stamp(d, t, "")
            d.status = [DiagnosticStatus(name=name, values=[
                KeyValue(key=key, value=str(v)) for key, v in values.items()])]
            rec.add("/diagnostics", t, d)
        if failsafe and k % 50 == 0:
            rec.add("/diagnostics", t, _sim_status(t, failsafe[0] <= t * 1e-9 < failsafe[1]))
    run = {"scenario": "setpoint", "duration_s": duration_s, "goal_ned_m": list(planned),
           "exit": {"code": exit_code, "reason": "test"}}
    if sensing:
        run["sensing"] = sensing
    d = rec.write(tmp_path / "run", run, metadata=metadata)
    m = compute_metrics(read_run(d))
    return m if metrics else m["verdict"]


def test_flown_within_tolerance(tmp_path):
    v = flight(tmp_path)
    assert (v["status"], v["exit_code"], v["findings"]) == ("flown", 0, [])


def test_out_of_tolerance_names_the_metric(tmp_path):
    v = flight(tmp_path, final_error_m=0.5)
    assert v["status"] == "out_of_tolerance" and v["exit_code"] == 6
    (f,) = v["findings"]
    assert f["metric"] == "final horizontal error" and f["value"] == pytest.approx(0.5)
    assert "0.5 m > 0.1 m" in v["summary"]


def test_lost_agent_commands_are_data_lost(tmp_path):
    v = flight(tmp_path, drop_cmd={(2, 100), (2, 101), (1, 300)})
    assert v["status"] == "data_lost" and v["exit_code"] == 8
    missing = {f["topic"]: f["missing"] for f in v["findings"]}
    assert missing == {"agent_1/cmd": 1, "agent_2/cmd": 2}


def test_a_record_ending_early_is_data_lost(tmp_path):
    v = flight(tmp_path, duration_s=12.0)
    assert v["status"] == "data_lost" and "ends at 9.980 s of 12 s" in v["summary"]


def test_failsafe_interval_from_the_sims_statuses(tmp_path):
    v = flight(tmp_path, failsafe=(3.0, 6.0))
    assert v["status"] == "failsafe" and v["exit_code"] == 7
    (f,) = [f for f in v["findings"] if f["kind"] == "failsafe"]
    assert f["intervals_s"] == [[pytest.approx(3.0), pytest.approx(6.0)]]
    assert f["engagements"] == {"agent_1": 1} and "agent_1" in f["text"]


def test_commands_missing_inside_the_failsafe_are_the_failsafe_not_lost_data(tmp_path):
    """A stalled allocator: no agent command for 3-6 s, the sim's failsafe over exactly that
    span. The headline is the failsafe (exit 7), the unanswered steps counted in it; a step
    missing outside the interval is still lost data."""
    stalled = {(j, k) for j in (1, 2) for k in range(150, 300)}
    v = flight(tmp_path / "stall", drop_cmd=stalled, failsafe=(3.0, 6.0))
    assert v["status"] == "failsafe" and v["exit_code"] == 7
    assert not [f for f in v["findings"] if f["kind"] == "data_lost"]
    (f,) = [f for f in v["findings"] if f["kind"] == "failsafe"]
    assert f["unanswered_steps"] == {"agent_1/cmd": 150, "agent_2/cmd": 150}
    v = flight(tmp_path / "lost", drop_cmd=stalled | {(1, 400)}, failsafe=(3.0, 6.0))
    assert v["status"] == "data_lost" and v["exit_code"] == 8
    assert {f["topic"]: f["missing"] for f in v["findings"] if f["kind"] == "data_lost"} \
        == {"agent_1/cmd": 1}


def test_the_controllers_failsafe_on_a_degraded_state(tmp_path):
    v = flight(tmp_path, degraded=(6.0, 20.0))
    assert v["status"] == "failsafe" and v["exit_code"] == 7
    (f,) = [f for f in v["findings"] if f["kind"] == "failsafe"]
    assert f["source"] == "controller"
    assert f["intervals_s"] == [[pytest.approx(6.0), pytest.approx(9.98)]]
    assert "non-finite state" in f["text"]
    assert flight(tmp_path / "ok", degraded=(20.0, 30.0))["status"] == "flown"


def test_the_launchers_reason_comes_first(tmp_path):
    v = flight(tmp_path, final_error_m=0.5, exit_code=3)
    assert v["status"] == "node_died" and v["exit_code"] == 3
    assert {f["kind"] for f in v["findings"]} == {"node_died", "out_of_tolerance"}


def test_tolerances_are_checked_and_codes_are_the_launchers():
    from coquad_bringup import exits
    with pytest.raises(ValueError, match="final_altitude_error_m"):
        Tolerances(final_altitude_error_m=-1.0)
    assert SEVERITY == {"node_died": exits.EXIT_NODE_DIED, "interrupted": exits.EXIT_INTERRUPTED,
                        "not_connected": exits.EXIT_CONNECT,
                        "foreign_writer": exits.EXIT_FOREIGN_WRITER,
                        "uncontrollable": exits.EXIT_UNCONTROLLABLE,
                        "data_lost": exits.EXIT_DATA_LOST,
                        "failsafe": exits.EXIT_FAILSAFE,
                        "out_of_tolerance": exits.EXIT_OUT_OF_TOLERANCE}
    json.dumps(SEVERITY)


def test_with_a_ground_truth_the_mission_is_judged_on_it_and_the_estimate_measured(tmp_path):
    """Sensing on: coquad/state is the estimate; metrics on the truth, the estimate's error
    against it in the 'estimation' section (1 mm north, 0.1 deg of roll here)."""
    rec = SyntheticRecord()
    for k in range(N):
        t = k * DT_NS
        frac = min(1.0, k / (N / 2))
        for topic, dx, droll in (("/coquad/ground_truth", 0.0, 0.0),
                                 ("/coquad/state", 0.001, 0.1 * 3.141592653589793 / 180)):
            s = SystemState(step=k)
            stamp(s, t)
            s.position_ned_m = [GOAL[0] * frac + dx, 0.0, GOAL[2] * frac]
            s.euler_rad = [droll, 0.0, 0.0]
            rec.add(topic, t, s)
    d = rec.write(tmp_path / "run", {"scenario": "setpoint", "goal_ned_m": list(GOAL),
                                     "exit": {"code": 0, "reason": "test"}})
    m = compute_metrics(read_run(d))
    e = m["estimation"]
    assert e["steps"] == N and e["degraded_steps"] == 0
    assert e["position_rms_m"] == pytest.approx(0.001, rel=1e-6)
    assert e["attitude_rms_deg"]["roll"] == pytest.approx(0.1, rel=1e-6)
    assert m["step_response"]["x"]["final_error_m"] == pytest.approx(0.0, abs=1e-12)
    assert m["verdict"]["status"] == "flown"


def test_real_time_drops_are_counted_in_the_verdict(tmp_path):
    rec = SyntheticRecord()
    for k in range(N):
        s = SystemState(step=k)
        stamp(s, k * DT_NS)
        s.position_ned_m = list(GOAL)
        rec.add("/coquad/state", k * DT_NS, s)
    d = DiagnosticArray()
    stamp(d, (N - 1) * DT_NS, "")
    d.status = [DiagnosticStatus(name="sim: plant", values=[
        KeyValue(key="failsafe_engaged", value="False"),
        KeyValue(key="agent_1.late", value="3"), KeyValue(key="agent_2.late", value="1"),
        KeyValue(key="agent_1.missing", value="2"), KeyValue(key="agent_2.missing", value="0"),
        KeyValue(key="ticks_skipped", value="5"), KeyValue(key="answer_p99_ms", value="1.25"),
        KeyValue(key="answer_max_ms", value="7.5"), KeyValue(key="host_steal_ms", value="20")])]
    rec.add("/diagnostics", (N - 1) * DT_NS, d)
    path = rec.write(tmp_path / "run", {"scenario": "setpoint", "mode": "realtime",
                                        "goal_ned_m": list(GOAL),
                                        "exit": {"code": 0, "reason": "test"}})
    v = compute_metrics(read_run(path))["verdict"]
    assert v["status"] == "flown" and v["exit_code"] == 0
    assert "4 late and 2 missing agent commands" in v["summary"]
    assert "the step timer skipped 5 periods" in v["summary"]
    assert "the host took 20 ms of the sim's CPUs (steal)" in v["summary"]
    assert "state to last command: p99 1.25 ms, max 7.5 ms" in v["summary"]


@pytest.mark.parametrize("sensing, error_m, code", [
    ("outdoor", 0.2, 0), ("outdoor", 0.6, 6), ("mocap", 0.2, 6), (None, 0.2, 6)])
def test_the_tolerances_are_the_sensing_profiles(tmp_path, sensing, error_m, code):
    """GNSS flights are judged to what GNSS allows (coquad_model.sensing POSITION_ACCURACY_M),
    mocap and ideal ones to the missions' own tolerances."""
    v = flight(tmp_path, final_error_m=error_m, sensing=sensing)
    assert v["exit_code"] == code, v["summary"]
    assert v["sensing"] == (sensing or "ideal")
    horizontal = 0.5 if sensing == "outdoor" else 0.10
    assert v["tolerances"]["final_horizontal_error_m"] == pytest.approx(horizontal)


def test_goals_set_in_flight_are_judged_named_and_listed(tmp_path):
    """A flood of goals set in flight (0.1 m apart, every other step from 2 s), ending at the
    goal the vehicle reaches: judged against that last set-point, the verdict says it is not
    run.json's goal, and the report lists the set-points."""
    from coquad_tools.reporting import render_markdown

    def setpoint(k):
        return (GOAL[0] - 0.1 * max(0, (300 - k) // 2), 0.0, GOAL[2]) if k >= 100 else \
            (50.0, 50.0, -3.0)
    m = flight(tmp_path, setpoint=setpoint, planned=(50.0, 50.0, -3.0), metrics=True)
    v = m["verdict"]
    assert (v["status"], v["exit_code"]) == ("flown", 0)
    (g,) = [f for f in v["findings"] if f["kind"] == "goals"]
    assert g["final_ned_m"] == list(GOAL) and g["planned_ned_m"] == [50.0, 50.0, -3.0]
    assert g["setpoint_changes"] == 101 == len(m["setpoints"]) - 1
    assert "not run.json's goal" in v["summary"]
    md = render_markdown(m, [])
    assert "## Set-points flown" in md and "102 set-point(s), 101 change(s)" in md
    assert "10.000, 0.000, -3.000" in md          # the last one is shown
    assert flight(tmp_path / "same")["findings"] == []


def test_a_foreign_writer_is_never_within_tolerances(tmp_path):
    """A flight flown within its tolerances, but a reader refused a foreign writer's messages:
    exit 10, one finding per topic and writer, naming both and every reader that refused."""
    sim = ("sim: plant", {"foreign_writer /agent_1/cmd /probe": 1146, "conflicts": ""})
    guidance = ("guidance: mission", {"foreign_writer /coquad/state /evil": 6000})
    refused = {"coquad.refused_writers": {"foreign_writer /coquad/state /evil": "6117",
                                          "second_writer /agent_2/cmd": "3"}}
    v = flight(tmp_path, statuses=(sim, guidance), metadata=refused)
    assert (v["status"], v["exit_code"]) == ("foreign_writer", 10), v
    found = {(f["topic"], f["writer"]): f for f in v["findings"] if f["kind"] == "foreign_writer"}
    assert set(found) == {("/agent_1/cmd", "/probe"), ("/coquad/state", "/evil")}
    assert found["/coquad/state", "/evil"]["refused"] == 6117
    assert found["/coquad/state", "/evil"]["readers"] == ["guidance: mission", "recorder"]
    assert found["/agent_1/cmd", "/probe"]["readers"] == ["sim: plant"]
    assert "/coquad/state written by /evil" in v["summary"] and "/probe" in v["summary"]
    (note,) = [f for f in v["findings"] if f["kind"] == "writers"]
    assert note["refused"] == {"second_writer /agent_2/cmd (recorder)": 3}


def test_refusals_of_no_foreign_writer_are_a_note(tmp_path):
    """A step refused from a second writer (a respawned node's answer), or from a writer the
    graph did not name yet, is said, not judged: the flight stays within its tolerances."""
    v = flight(tmp_path, statuses=(("sim: plant", {"second_writer /agent_1/cmd": 1}),))
    assert (v["status"], v["exit_code"]) == ("flown", 0), v
    assert "second_writer /agent_1/cmd (sim: plant) 1" in v["summary"]
