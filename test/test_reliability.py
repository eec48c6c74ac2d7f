"""Nothing lost, nothing silent: a killed recorder's record repaired, a full disk one line, a
respawned controller. A second graph refused and the verdict after Ctrl-C are flown with the
contract's graph (test_contract_live.py)."""

from __future__ import annotations

import json
import os
from pathlib import Path
import shutil
import signal
import subprocess

from mcap.reader import make_reader
import pytest

from coquad_testing.graph_run import launch, start_launcher
from coquad_testing.launch_watch import WatchedLauncher

pytestmark = pytest.mark.graph

SHORT = ("--set", "guidance:setpoint_xy_ned_m=[2.0,1.0]")


def test_a_killed_recorders_record_is_repaired(ros_domain, tmp_path):
    out = tmp_path / "run"
    w = WatchedLauncher(start_launcher(out, ros_domain, "--duration", "600", *SHORT,
                                       "--no-report", "--death-grace", "0", quiet=False))
    try:
        pids = w.child_pids()
        # the recorder flushes every second of wall time: killed at t >= 5 s of sim time, its
        # last flush holds more than 1 s of states at any real-time factor below 4
        w.wait_for_line(r"t = +([5-9]|[1-9]\d+)\.\d s", 240.0, "a progress line after 5 s")
        os.kill(pids["recorder"], signal.SIGKILL)
        assert w.wait(120.0, "exit after the recorder was killed") == 3, w.output
    finally:
        w.stop()
    assert "run.mcap had no summary" in w.output and "repaired" in w.output, w.output
    with open(out / "run.mcap", "rb") as f:            # a standard, seeking reader
        reader = make_reader(f)
        assert reader.get_summary() is not None
        states = sum(1 for _ in reader.iter_messages(topics=["/coquad/state"]))
    assert states > 250                                # at least the first flushed second
    assert json.loads((out / "metrics.json").read_text())["verdict"]["status"] == "node_died"


@pytest.fixture
def small_disk(tmp_path):
    mnt = tmp_path / "disk"
    mnt.mkdir()
    if shutil.which("mount") is None or os.geteuid() != 0:
        pytest.skip("needs root and mount for a small tmpfs")
    r = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=600k", "tmpfs", str(mnt)],
                       capture_output=True, text=True)
    if r.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here: {r.stderr.strip()}")
    try:
        yield mnt
    finally:
        subprocess.run(["umount", "-l", str(mnt)], check=False)


def test_a_full_disk_is_a_clear_message_and_a_clean_exit(ros_domain, small_disk: Path):
    r = launch(small_disk / "run", ros_domain, "--duration", "120", *SHORT, timeout_s=240.0)
    assert r.code in (3, 9), r.output
    assert "Traceback" not in r.output, r.output
    assert "No space left on device" in r.output, r.output


def test_a_respawned_controller_resumes_the_mission(ros_domain, tmp_path):
    out = tmp_path / "run"
    # killed from 6 s, hovering near the goal: the sim's "level" failsafe holds zero torque,
    # so a kill while the system tilts on its way (3 s) flew off with the tilt it had when
    # the respawn was slow (5.7 s of failsafe on a loaded host: 88 m off at 20 s); level and
    # nearly still at the kill, a slow respawn leaves it near the goal, and the respawned
    # controller still has to bring it back within tolerance (failsafe 6.7-8.1 s here)
    w = WatchedLauncher(start_launcher(out, ros_domain, "--duration", "20", *SHORT,
                                       "--respawn", "controller", "--no-report", quiet=False))
    try:
        pids = w.child_pids()
        w.wait_for_line(r"t = +([6-9]|\d\d+)\.\d s", 120.0, "a progress line after 6 s")
        os.kill(pids["controller"], signal.SIGKILL)
        w.wait_for_line(r"controller died .*respawning it", 60.0, "the respawn")
        code = w.wait(180.0, "the end of the mission")
    finally:
        w.stop()
    verdict = json.loads((out / "metrics.json").read_text())["verdict"]
    print(f"\nverdict: {verdict['summary']}")
    # the failsafe interval is named; what the killed controller had published but not yet
    # delivered died with it (its own topics only: an honest "data lost", exit 8)
    assert (code, verdict["status"]) in ((7, "failsafe"), (8, "data_lost")), w.output
    (f,) = [f for f in verdict["findings"] if f["kind"] == "failsafe"]
    assert f["intervals_s"] and f["duration_s"] > 0
    lost = {x["topic"] for x in verdict["findings"] if x["kind"] == "data_lost"}
    assert lost <= {"system_command", "tracking_error", "agent_1/cmd", "agent_2/cmd"}, verdict
    assert not [x for x in verdict["findings"] if x["kind"] == "out_of_tolerance"], verdict
    assert "failsafe" in w.output and "engaged" in w.output   # named on the console
