"""Every participant the launcher starts is localhost-only unless the user asks for a network
run: its own (the monitor's, made in this process) as well as its children's."""

import os

import pytest

from coquad_bringup import flight, planning
from coquad_bringup.cli import parse_args


class _SeenError(Exception):
    pass


def _range_at_monitor(monkeypatch, tmp_path) -> str | None:
    seen = {}

    def fake_monitor(request, domain):
        # what rclpy.init in the monitor would read
        seen["range"] = os.environ.get("ROS_AUTOMATIC_DISCOVERY_RANGE")
        raise _SeenError

    monkeypatch.setattr(flight, "Monitor", fake_monitor)
    with pytest.raises(_SeenError):
        flight.fly(parse_args(["--out", str(tmp_path / "run")]))
    return seen["range"]


def test_launcher_participant_localhost_with_only_setup_bash(monkeypatch, tmp_path):
    monkeypatch.delenv("ROS_AUTOMATIC_DISCOVERY_RANGE", raising=False)
    assert _range_at_monitor(monkeypatch, tmp_path) == "LOCALHOST"


def test_network_run_asked_for_is_kept(monkeypatch, tmp_path):
    monkeypatch.setenv("ROS_AUTOMATIC_DISCOVERY_RANGE", "SUBNET")
    assert _range_at_monitor(monkeypatch, tmp_path) == "SUBNET"
    env = planning.environment(parse_args(["--out", str(tmp_path / "run")]), os.environ)
    assert env["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "SUBNET"
