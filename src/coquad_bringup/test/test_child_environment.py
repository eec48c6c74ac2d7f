"""The environment the launcher gives the nodes it starts (planning.environment)."""

import os
import signal
import subprocess
import sys

from coquad_bringup import config, planning


def test_the_nodes_run_on_the_domain_unbuffered_and_leave_their_stacks_on_a_fault(monkeypatch):
    for name in ("PYTHONFAULTHANDLER", "ROS_AUTOMATIC_DISCOVERY_RANGE", "ROS_DOMAIN_ID"):
        monkeypatch.delenv(name, raising=False)
    monkeypatch.setenv(config.FASTDDS_PROFILE_VARIABLES[0], str(config.fastdds_profile_file()))
    request = planning.LaunchRequest(domain_id=77)
    env = planning.environment(request, os.environ)
    domain = planning.domain_of(env)
    assert domain == 77 and env["ROS_DOMAIN_ID"] == "77"
    assert env["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "LOCALHOST"
    assert env["PYTHONUNBUFFERED"] == "1"
    # a fault before the node's executor exists (rclpy's EventsExecutor enables the fault
    # handler only when it is made): the stacks still reach the node's log
    crash = subprocess.run(
        [sys.executable, "-c", "import os, signal; os.kill(os.getpid(), signal.SIGSEGV)"],
        env=env, capture_output=True, text=True, timeout=60)
    assert crash.returncode == -signal.SIGSEGV
    assert "Fatal Python error: Segmentation fault" in crash.stderr, crash.stderr
