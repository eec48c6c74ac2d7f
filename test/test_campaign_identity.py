"""The in-process runner flies bit-identically to the lockstep graph: every recorded state and
agent command of a short flight, both controllers, the ideal profile and the estimator on every
sensing profile, compared exactly (read from each run.mcap). Two graph cases of a campaign
(TLQR on ideal sensing, PD on mocap) flown side by side on their own domains record what the
same cases flown alone in-process record (the estimate and the sensor topics too), and give
their metrics: the ideal profile's identity and the mocap one's, PD's and TLQR's, each graph's
start-up paid once for two proofs; the other profiles (outdoor, odometry) are flown alone.

Each graph is flown once: a start that broke the step protocol (state 0 answered with a
reference of its own step, or no reference for the first steps) fails the test.
"""

from __future__ import annotations

import numpy as np
import pytest
import yaml

from coquad_campaign import execute, spec
from coquad_campaign.case import fly
from coquad_campaign.profiles import set_args
from coquad_testing.graph_run import launch
from coquad_tools.recording import read_run

pytestmark = pytest.mark.graph
DURATION_S = "3"
# a wind and gusts and state noise: the seeded generators must agree too; motors that lag
# (the plant's rotor states, the allocator's yaw reaction compensation)
EXTRA_SET = {"sim:disturbance.force_ned_n": [0.4, -0.2, 0.0], "sim:disturbance.gust_std_n": 0.3,
             "sim:noise.position_std_m": 0.002, "sim:seed": 11,
             "**:vehicle.quad.motor_time_constant_s": 0.009}
EXTRA = set_args(EXTRA_SET)


def protocol_kept(flight) -> bool:
    """Zero thrust at step 0 (no reference of step -1), a command from reference 0 at step 1."""
    thrust = flight.system_command["thrust_n"]
    return thrust[0] == 0.0 and thrust[1] != 0.0


def same(a, b, what: str) -> None:
    n = min(len(a), len(b))
    assert n > 0.9 * len(b), f"{what}: only {n} of {len(b)} steps recorded"
    assert np.array_equal(a.step[:n], b.step[:n]), f"{what}: steps differ"
    for name, values in b.fields.items():
        x, y = a[name][:n], values[:n]
        differ = (x != y) & ~(np.isnan(x) & np.isnan(y))
        diff = np.nonzero(np.any(differ.reshape(n, -1), axis=1))[0]
        assert diff.size == 0, (f"{what}.{name}: first difference at step {a.step[diff[0]]}: "
                                f"graph {a[name][diff[0]]} runner {values[diff[0]]}")


#: (controller, sensing) flown side by side (one campaign, two graphs at once) below
SIDE_BY_SIDE = (("tlqr", "ideal"), ("pd", "mocap"))


@pytest.mark.parametrize("controller, sensing", [("tlqr", "outdoor"), ("tlqr", "odometry")])
def test_runner_is_bit_identical_to_the_graph(controller, sensing, ros_domain, tmp_path):
    args = ["--controller", controller, "--duration", DURATION_S, "--sensing", sensing, *EXTRA]
    runner = read_run(fly(args, tmp_path / "runner")["directory"])
    r = launch(tmp_path / "graph", ros_domain, *args, "--no-report")
    assert (r.out / "run.mcap").exists(), r.output
    graph = read_run(r.out)
    assert protocol_kept(runner)
    same_flight(graph, runner, sensing, f"{controller}-{sensing}")


def same_flight(graph, runner, sensing: str, what: str) -> None:
    """The graph's record is the runner's: protocol, states, estimate and sensor topics (with
    sensing), both agents' commands."""
    assert protocol_kept(graph), f"{what}: the graph broke the step protocol at its start"
    same(graph.state, runner.state, f"{what}: state")      # with sensing: the ground truth
    if sensing != "ideal":
        assert graph.estimate is not None and runner.estimate is not None
        same(graph.estimate, runner.estimate, f"{what}: estimate (coquad/state)")
        sensed = {t: c for t, c in graph.counts.items()
                  if t.startswith("/agent_") and not t.endswith("/cmd")
                  or t in ("/coquad/ground_truth", "/coquad/sensor_step")}
        assert len(sensed) > 2 and sensed == {t: runner.counts.get(t) for t in sensed}, \
            f"{what}: the records hold different sensor topics or counts"
    assert set(graph.agents) == set(runner.agents) == {1, 2}
    for j in graph.agents:
        same(graph.agents[j], runner.agents[j], f"{what}: agent_{j}/cmd")


def test_two_concurrent_graph_cases_record_and_measure_what_each_flown_alone_does(
        ros_domain_pair, tmp_path):
    path = tmp_path / "c.yaml"
    path.write_text(yaml.safe_dump({
        "name": "side_by_side", "record": True,
        "base": {"scenario": "setpoint", "duration_s": float(DURATION_S),
                 "set": EXTRA_SET},
        "factors": {"controller": ["tlqr", "pd"], "sensing": ["ideal", "mocap"]}}))
    cases = [c for c in spec.load(path).cases
             if (c.factors["controller"], c.factors["sensing"]) in SIDE_BY_SIDE]
    assert len(cases) == len(SIDE_BY_SIDE)
    keys = ("status", "final_horizontal_error_m", "final_altitude_error_m", "position_rms_m",
            "altitude_rms_m", "saturation_pct")
    alone = {r["id"]: r for r in execute.run(cases, tmp_path / "alone", workers=1)}
    side = execute.run_graph(cases, tmp_path / "graph", 2, False,
                             execute.Progress(len(cases), 0), domains=ros_domain_pair)
    assert {r.get("domain_id") for r in side} == set(ros_domain_pair)
    for r in side:
        graph, runner = read_run(r["directory"]), read_run(alone[r["id"]]["directory"])
        case = next(c for c in cases if c.id == r["id"])
        same_flight(graph, runner, case.factors["sensing"], r["id"])
        assert [r[k] for k in keys] == [alone[r["id"]][k] for k in keys], r
