"""Distributed: the graph split across two hosts (network namespaces + veth) flies the mission.

Host A runs the plant side (``--only sim --only recorder``), host B the ground station
(``--only guidance --only controller --only allocator``), each with its own launcher, on the
same domain, UDP only and discovery over the link only (``netns.host_env``). The mission must
complete, host A's record must meet the set-point tolerances, and the veth's byte counters
must show the traffic really crossed the link (docs/distributed.md).
"""

from __future__ import annotations

import json
import math
import os
import subprocess

import pytest

from coquad_testing import netns
from coquad_testing.graph_run import assert_flown, launcher_cmd
from coquad_testing.launch_watch import WatchedLauncher

WHY_NOT = netns.available()
pytestmark = [pytest.mark.graph, pytest.mark.netns,
              pytest.mark.skipif(WHY_NOT is not None, reason=f"no network namespaces: {WHY_NOT}")]

GOAL_XY_NED_M = (2.0, 1.0)
ALTITUDE_M = 3.0
DURATION_S = 10.0
RATE_HZ = 250.0


def veth_bytes(host: netns.Host) -> tuple[str, int, int]:
    """(device, rx bytes, tx bytes) of the host's end of the veth pair."""
    r = subprocess.run(["ip", "-n", host.netns, "-j", "-s", "link", "show"],
                       capture_output=True, text=True, timeout=30, check=True)
    links = [x for x in json.loads(r.stdout) if x["ifname"] != "lo"]
    assert len(links) == 1, f"{host.netns}: expected lo + one veth, got {links}"
    stats = links[0]["stats64"]
    return links[0]["ifname"], int(stats["rx"]["bytes"]), int(stats["tx"]["bytes"])


def test_graph_split_across_two_hosts(ros_domain, tmp_path):
    mission = ("--duration", str(DURATION_S), "--no-report", "--connect-timeout", "90",
               "--set", f"guidance:setpoint_xy_ned_m=[{GOAL_XY_NED_M[0]},{GOAL_XY_NED_M[1]}]")
    out_a, out_b = tmp_path / "host_a", tmp_path / "host_b"
    with netns.two_hosts("t") as (host_a, host_b):
        before = {h.netns: veth_bytes(h) for h in (host_a, host_b)}
        env = netns.host_env(dict(os.environ), ros_domain)
        launchers = [
            WatchedLauncher(subprocess.Popen(
                host.command(launcher_cmd(out, ros_domain, *only, *mission)), env=env,
                stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True), label)
            for host, out, only, label in (
                (host_a, out_a, ("--only", "sim", "--only", "recorder"), "host A (sim, recorder)"),
                (host_b, out_b, ("--only", "guidance", "--only", "controller", "--only",
                                 "allocator"), "host B (guidance, controller, allocator)"))]
        codes = []
        try:
            for w in launchers:
                try:
                    codes.append(w.wait(180.0, "end of the distributed mission"))
                except AssertionError as exc:
                    codes.append(str(exc))
        finally:
            for w in launchers:
                w.stop()
        after = {h.netns: veth_bytes(h) for h in (host_a, host_b)}
    for w in launchers:
        print(f"--- {w.label}\n{w.output}")
    # host B has no recorder, so no verdict: 0; host A judges the record (a 10 s flight may be
    # short of the 0.1 m tolerance: checked below at 0.3 m)
    assert codes[1] == 0, f"--- {launchers[1].label}: {codes[1]}\n{launchers[1].output}"
    assert_flown(codes[0], out_a, launchers[0].output)

    m = json.loads((out_a / "metrics.json").read_text())     # host A's launcher's report
    assert m["run"]["recorded_sim_time_s"] == pytest.approx(DURATION_S, abs=0.01)
    sr = m["step_response"]
    assert sr["setpoint_ned_m"] == pytest.approx([*GOAL_XY_NED_M, -ALTITUDE_M])
    horizontal = math.hypot(sr["x"]["final_error_m"], sr["y"]["final_error_m"])
    assert horizontal < 0.3, f"final horizontal error {horizontal:.3f} m"
    assert abs(sr["altitude"]["final_error_m"]) < 0.1, sr["altitude"]
    assert m["agents"]["1"]["missing_steps"] == 0 and m["agents"]["2"]["missing_steps"] == 0
    assert m["rejected_commands"] == 0

    # every step's state (every fifth's odometry) went A -> B, the system command and both
    # agents' commands B -> A (and back to the recorder), kilobytes per step each way;
    # 500 B/step is far above what discovery alone sends over a run
    steps = DURATION_S * RATE_HZ
    for ns, (dev, rx0, tx0) in before.items():
        _, rx1, tx1 = after[ns]
        print(f"{ns}/{dev}: rx {rx1 - rx0} B, tx {tx1 - tx0} B over {steps:.0f} steps")
        assert rx1 - rx0 > 500 * steps and tx1 - tx0 > 500 * steps, (
            f"{ns}/{dev}: rx {rx1 - rx0} B, tx {tx1 - tx0} B for {steps:.0f} steps: the "
            f"graph did not talk over the link")
