"""Missions flown on the estimate (--sensing), in-process as the launcher plans them
(coquad_campaign's runner: the sim's sensors and the estimator node's own code, bit-identical
to the lockstep graph on every sensing profile, test/test_campaign_identity.py).

Short missions (a 2 m set-point, 20 to 32 s of the circle); the numbers are printed. The
report computes the mission metrics on the ground truth (coquad/ground_truth), the estimation
metrics on the estimate (coquad/state) against it. The estimate degraded to the controller's
failsafe (the controller node's diagnostics) is flown in the graph: test_estimation_graph.py.
Each flight is read from memory, without its run.mcap (what ``read_run`` would read of it,
src/coquad_campaign/test/test_record_rows.py).
"""

import json

import numpy as np

from coquad_testing.graph_run import assert_flown
from coquad_testing.in_process import fly
from coquad_tools.evaluation import (
    estimate_vs_truth,
    read_statuses,
    truth_final_error,
)

GOAL = [2.0, 1.0, -3.0]
SHORT = ("--scenario", "setpoint", "--set", f"guidance:setpoint_xy_ned_m={json.dumps(GOAL[:2])}",
         "--duration", "14", "--no-report")


def on_the_estimate(r) -> tuple[dict, float, float, str]:
    """A set-point flown on the estimate: estimate vs truth, the true final error (horizontal,
    altitude) and a line that says both."""
    assert r.code in (0, 6), r.output
    ev = estimate_vs_truth(r.flight, skip_s=0.5)
    h, a = truth_final_error(r.flight, GOAL)
    pos = ev["position_m"]
    return ev, h, a, (f"estimate vs truth position RMS {1e3 * pos['rms_norm']:.3f} mm (max "
                      f"{1e3 * pos['max_norm']:.3f}), attitude RMS "
                      f"{ev['attitude_deg']['rms_norm']:.4f} deg, velocity RMS "
                      f"{ev['velocity_m_s']['rms_norm']:.4f} m/s; true final error {h:.4f} m "
                      f"horizontal, {a:.4f} m altitude")


def test_setpoint_on_mocap(tmp_path):
    """Targets: estimate vs truth RMS position <= 3 mm, attitude <= 0.3 deg; true final error
    <= 0.02 m horizontal and altitude."""
    r = fly(tmp_path / "mocap", *SHORT, "--sensing", "mocap", record=False)
    ev, h, a, said = on_the_estimate(r)
    print(f"mocap set-point: {said}")
    assert ev["degraded_steps"] == 0
    assert ev["position_m"]["rms_norm"] <= 0.003
    assert ev["attitude_deg"]["rms_norm"] <= 0.3
    assert h <= 0.02 and a <= 0.02
    assert r.run_info["overrides"]["sim"]["sensing.profile"] == "mocap"


def test_setpoint_outdoor(tmp_path):
    """Targets: true final error <= 0.5 m horizontal, 0.2 m altitude (GNSS, baro, mag, IMU)."""
    r = fly(tmp_path / "outdoor", *SHORT, "--sensing", "outdoor", record=False)
    assert r.code in (0, 6), r.output
    ev = estimate_vs_truth(r.flight, skip_s=0.5)
    h, a = truth_final_error(r.flight, GOAL)
    print(f"outdoor set-point: estimate vs truth position RMS {ev['position_m']['rms_norm']:.3f}"
          f" m, attitude RMS {ev['attitude_deg']['rms_norm']:.3f} deg; true final error "
          f"{h:.3f} m horizontal, {a:.3f} m altitude")
    assert ev["degraded_steps"] == 0
    assert h <= 0.5 and a <= 0.2


def test_circle_outdoor(tmp_path):
    """Target: circle RMS radial <= 1 m on the truth (GNSS, baro, mag, IMU); 20 s of it."""
    r = fly(tmp_path / "outdoor_circle", "--scenario", "circle", "--duration", "20",
            "--no-report", "--sensing", "outdoor", record=False)
    assert_flown(r.code, r.out, r.output)
    c, e = r.metrics["circle"], r.metrics["estimation"]
    print(f"outdoor circle: RMS radial {c['rms_radial_error_m']:.3f} m, altitude "
          f"{c['rms_altitude_error_m']:.3f} m; estimate vs truth position RMS "
          f"{e['position_rms_m']:.3f} m")
    assert e["degraded_steps"] == 0
    assert c["joined"] and c["rms_radial_error_m"] <= 1.0


OUTAGE_S = (20.0, 2.0)          # agent 1's mocap body lost from 20 s for 2 s (on the circle)
OUTLIER_S = 30.0                # agent 2's first pose at or after 30 s is 1 m off


def test_circle_on_mocap_through_a_lost_body_and_an_outlier(tmp_path):
    """Targets: circle RMS radial <= 0.05 m on the truth, through agent 1's mocap body lost
    for 2 s mid-circle (reported on /diagnostics, the mission in tolerance) and a 1 m outlier
    in agent 2's pose (rejected and counted, the estimate moves by < 1 cm)."""
    sim = "sim:sensing.mocap."
    r = fly(tmp_path / "circle", "--scenario", "circle", "--duration", "32",
            "--no-report", "--sensing", "mocap",
            "--set", f"{sim}outage_agent=1", "--set", f"{sim}outage_start_s={OUTAGE_S[0]}",
            "--set", f"{sim}outage_duration_s={OUTAGE_S[1]}",
            "--set", f"{sim}outlier_agent=2", "--set", f"{sim}outlier_time_s={OUTLIER_S}",
            "--set", f"{sim}outlier_offset_ned_m=[1.0,0.0,0.0]", record=False)
    verdict = assert_flown(r.code, r.out, r.output)
    m = r.metrics
    c, e = m["circle"], m["estimation"]
    f = r.flight
    est, tru = f.estimate, f.state
    ia = np.searchsorted(tru.step, est.step)
    err = np.linalg.norm(est["position_ned_m"] - tru["position_ned_m"][ia], axis=1)
    t = est.t_s

    def worst(t0, t1):
        return float(err[(t >= t0) & (t < t1)].max())
    before, around = worst(OUTLIER_S - 1.0, OUTLIER_S), worst(OUTLIER_S, OUTLIER_S + 1.0)
    during_outage = worst(OUTAGE_S[0], sum(OUTAGE_S))
    statuses = read_statuses(f, "estimator")
    lost = [s for s in statuses if s[3].get("lost_agents") == 1]
    rejected = [int(dict(kv.split("=") for kv in s[3]["rejected_by_sensor"].split(";")
                         if kv).get("mocap/agent_2", 0)) for s in statuses]
    stamps = np.array([s[0] for s in statuses])
    k0 = int(np.searchsorted(stamps, OUTLIER_S)) - 1         # the last status before it
    k1 = int(np.searchsorted(stamps, OUTLIER_S + 0.05))      # the first status after it
    print(f"mocap circle: RMS radial {c['rms_radial_error_m']:.4f} m, RMS altitude "
          f"{c['rms_altitude_error_m']:.4f} m; estimate vs truth position RMS "
          f"{1e3 * e['position_rms_m']:.2f} mm; agent 1 lost {OUTAGE_S[1]:g} s: worst "
          f"position error {1e3 * during_outage:.2f} mm, reported lost from "
          f"{lost[0][0] if lost else float('nan'):.2f} s to "
          f"{lost[-1][0] if lost else float('nan'):.2f} s; outlier: worst error "
          f"{1e3 * before:.2f} mm before, {1e3 * around:.2f} mm after, agent 2 mocap "
          f"rejections {rejected[k0]} -> {rejected[k1]}; verdict {verdict['findings']}")
    assert c["joined"] and c["rms_radial_error_m"] <= 0.05, c
    assert e["degraded_steps"] == 0
    assert lost and OUTAGE_S[0] <= lost[0][0] <= OUTAGE_S[0] + 0.3, "the lost body unreported"
    assert lost[-1][0] <= sum(OUTAGE_S) + 0.3, "agent 1 still reported lost after the outage"
    assert during_outage < 0.01, "the other agent and the IMUs did not carry the estimate"
    assert around - before < 0.01 and around < 0.01, "the outlier moved the estimate"
    assert rejected[k1] > rejected[k0], "the outlier was not counted as rejected"


ODOMETRY_LOST_S = (6.0, 2.0)    # agent 2's odometry lost from 6 s for 2 s


def test_setpoint_on_the_agents_odometry_through_a_lost_agent(tmp_path):
    """--sensing odometry (each agent's autopilot estimate, 100 Hz, 5 ms late, 2 cm
    correlated error): the set-point flown on their fusion, agent 2's odometry lost for 2 s
    (reported lost, agent 1 carries the estimate). Targets: estimate vs truth position RMS
    <= 0.04 m (one agent's error is 0.035 m RMS over three axes, two fused 0.025 m; 14 s of
    an error correlated over 0.5 s leave the RMS within about 15 %), true final error <= 0.1
    m, rotors saturated < 2 % of the time (the delay is carried through the dynamics; at
    constant rate the roll loop limit-cycles, saturated 65 %)."""
    sim = "sim:sensing.odometry."
    r = fly(tmp_path / "odometry", *SHORT, "--sensing", "odometry",
            "--set", f"{sim}outage_agent=2",
            "--set", f"{sim}outage_start_s={ODOMETRY_LOST_S[0]}",
            "--set", f"{sim}outage_duration_s={ODOMETRY_LOST_S[1]}", record=False)
    ev, h, a, said = on_the_estimate(r)
    saturated = r.metrics["saturation"]["any_pct"]
    statuses = read_statuses(r.flight, "estimator")
    lost = [s[0] for s in statuses if s[3].get("lost_agents") == 2]
    print(f"odometry set-point: {said}; saturated {saturated:.2f} % of the time; agent 2 "
          f"reported lost {lost[0] if lost else float('nan'):.2f} to "
          f"{lost[-1] if lost else float('nan'):.2f} s")
    assert ev["degraded_steps"] == 0
    assert ev["position_m"]["rms_norm"] <= 0.04
    assert h <= 0.1 and a <= 0.1
    assert saturated < 2.0
    assert lost and ODOMETRY_LOST_S[0] <= lost[0] <= ODOMETRY_LOST_S[0] + 0.3
    assert lost[-1] <= sum(ODOMETRY_LOST_S) + 0.3
