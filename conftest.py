"""Shared pytest fixtures: ROS 2 isolation for every test that touches the graph.

Every ROS test gets its own ROS_DOMAIN_ID (claimed with a lock file, so parallel and repeated
runs never share one) and localhost-only discovery; ``ros_context`` gives it a fresh rclpy
Context on that domain.

The suite runs on two pytest-xdist workers (scripts/run_tests.sh): the graph tests are one
group, flown one after another on one worker (two graphs at once on two cores would time each
other's real-time steps); the in-process tests, a group per module (a module fixture is set up
once), fill the other core. They run at SCHED_IDLE while a graph test runs at the normal
policy: they take only the CPU time the graph leaves, so a graph runs as it would alone (its
recorder at nice 10 is not starved by a test beside it).
"""

from __future__ import annotations

import contextlib
import fcntl
import os
from pathlib import Path
import shutil
import subprocess

import pytest

_LOCK_DIR = Path(os.environ.get("COQUAD_DOMAIN_LOCK_DIR", "/tmp/coquad-domains"))
# Fast DDS derives ports from the domain id; 1..100 keeps clear of 0 (the default) and of
# the ephemeral port range.
_DOMAIN_RANGE = range(1, 101)


def _least_recently_claimed() -> list[int]:
    """The domains, the one claimed longest ago first (a lock file's mtime: its last claim)."""
    def last_claim(domain: int) -> float:
        try:
            return (_LOCK_DIR / f"{domain}.lock").stat().st_mtime
        except FileNotFoundError:
            return 0.0
    return sorted(_DOMAIN_RANGE, key=last_claim)


@contextlib.contextmanager
def _claimed_domain():
    """A ROS_DOMAIN_ID no other holder of a lock in ``_LOCK_DIR`` has, held until the exit:
    the one claimed longest ago. Fast DDS names its shared-memory ports after the domain's
    port numbers, and a process killed by a test (kill -9) leaves its ports behind: a graph
    of the next test on the same domain reused them, and one of its writers' messages never
    reached the recorder."""
    _LOCK_DIR.mkdir(parents=True, exist_ok=True)
    for domain in _least_recently_claimed():
        path = _LOCK_DIR / f"{domain}.lock"
        fd = os.open(path, os.O_CREAT | os.O_RDWR, 0o666)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            os.close(fd)
            continue
        os.utime(path)
        try:
            yield domain
        finally:
            fcntl.flock(fd, fcntl.LOCK_UN)
            os.close(fd)
        return
    raise RuntimeError(f"no free ROS_DOMAIN_ID in {_DOMAIN_RANGE} (locks in {_LOCK_DIR})")


@pytest.fixture
def ros_domain(monkeypatch) -> int:
    """A ROS_DOMAIN_ID of this test's own, localhost-only discovery, set in os.environ."""
    with _claimed_domain() as domain:
        monkeypatch.setenv("ROS_DOMAIN_ID", str(domain))
        monkeypatch.setenv("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
        monkeypatch.delenv("ROS_STATIC_PEERS", raising=False)
        yield domain


@pytest.fixture(scope="module")
def ros_domain_module() -> int:
    """``ros_domain`` for a module whose tests share one graph flight (a module fixture)."""
    with _claimed_domain() as domain, pytest.MonkeyPatch.context() as mp:
        mp.setenv("ROS_DOMAIN_ID", str(domain))
        mp.setenv("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
        mp.delenv("ROS_STATIC_PEERS", raising=False)
        yield domain


@pytest.fixture
def ros_domain_pair(ros_domain) -> tuple[int, int]:
    """Two ROS_DOMAIN_IDs of this test's own (``ros_domain`` and one more), for graphs flown
    side by side; localhost-only discovery as ``ros_domain``."""
    with _claimed_domain() as other:
        yield ros_domain, other


@pytest.fixture
def ros_context(ros_domain):
    """A fresh, initialised rclpy Context on the test's own domain."""
    import rclpy
    from rclpy.context import Context

    ctx = Context()
    rclpy.init(context=ctx, domain_id=ros_domain)
    try:
        yield ctx
    finally:
        ctx.try_shutdown()


def pytest_collection_modifyitems(config, items):
    for item in items:
        group = "graph" if item.get_closest_marker("graph") else item.nodeid.split("::")[0]
        item.add_marker(pytest.mark.xdist_group(group))


def pytest_runtest_setup(item):
    if "PYTEST_XDIST_WORKER" in os.environ and hasattr(os, "SCHED_IDLE"):
        policy = os.SCHED_OTHER if item.get_closest_marker("graph") else os.SCHED_IDLE
        try:
            os.sched_setscheduler(0, policy, os.sched_param(0))
        except OSError:
            pass                # not allowed back to SCHED_OTHER: the test runs as it is


@pytest.fixture
def spin_nodes(ros_context):
    """``spin_nodes(*nodes) -> executor``: a single-threaded executor on the test's context
    with ``nodes`` added (the nodes under test and their peers); at the test's end each
    executor is shut down and its nodes destroyed."""
    from coquad_ros.executors import make_executor

    made = []

    def spin(*nodes):
        ex = make_executor(ros_context, kind="single")
        for node in nodes:
            ex.add_node(node)
        made.append((ex, nodes))
        return ex

    try:
        yield spin
    finally:
        for ex, nodes in made:
            ex.shutdown()
            for node in nodes:
                node.destroy_node()


def _clean_fastdds_shm() -> None:
    """Killed processes leave Fast DDS shared-memory segments behind; drop the zombies only."""
    tool = shutil.which("fastdds")
    if tool:
        subprocess.run([tool, "shm", "clean"], capture_output=True, timeout=60, check=False)


@pytest.fixture(scope="session", autouse=True)
def fastdds_shm_hygiene():
    _clean_fastdds_shm()
    yield
    _clean_fastdds_shm()
