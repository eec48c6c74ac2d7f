"""coquad's Fast DDS profile (config/fastdds.xml): who gets it, and what it sets."""

import os
from pathlib import Path
import subprocess
import sys
import xml.etree.ElementTree as ET

import pytest

from coquad_bringup import config, planning
from coquad_bringup.cli import parse_args

NS = {"f": "http://www.eprosima.com"}
ROOT = Path(__file__).resolve().parents[3]


def test_the_launcher_sets_the_profile_only_when_none_is_set():
    env = {}
    assert config.middleware_environment(env) == str(config.fastdds_profile_file())
    assert env == {"FASTDDS_DEFAULT_PROFILES_FILE": str(config.fastdds_profile_file())}
    for name in config.FASTDDS_PROFILE_VARIABLES:
        mine = {name: "/my/profiles.xml"}
        assert config.middleware_environment(mine) == "/my/profiles.xml"
        assert mine == {name: "/my/profiles.xml"}


def test_the_profile_is_the_default_participant_announcing_every_second():
    tree = ET.parse(config.fastdds_profile_file())
    (participant,) = tree.getroot().findall("f:profiles/f:participant", NS)
    assert participant.get("is_default_profile") == "true"
    discovery = participant.find("f:rtps/f:builtin/f:discovery_config", NS)
    assert discovery.find("f:leaseAnnouncement/f:sec", NS).text == "1"
    # the lease (how long a silent participant is kept) stays Fast DDS's 20 s
    assert discovery.find("f:leaseDuration", NS) is None


def _profile_in_shell(env: dict) -> str:
    """FASTDDS_DEFAULT_PROFILES_FILE after ``source scripts/env.sh`` ('unset' if not set)."""
    return subprocess.run(
        ["bash", "-c", "source scripts/env.sh && echo ${FASTDDS_DEFAULT_PROFILES_FILE:-unset}"],
        cwd=ROOT, env=env, capture_output=True, text=True, check=True).stdout.strip()


def test_the_workspace_shell_points_at_the_same_file():
    env = {k: v for k, v in os.environ.items() if k not in config.FASTDDS_PROFILE_VARIABLES}
    assert Path(_profile_in_shell(env)).resolve() == config.fastdds_profile_file().resolve()
    assert _profile_in_shell(dict(env, FASTRTPS_DEFAULT_PROFILES_FILE="/my/p.xml")) == "unset"


def _writers(path: Path | None = None) -> dict:
    tree = ET.parse(path or config.fastdds_profile_file())
    return {w.get("profile_name"): w for w in tree.getroot().findall("f:profiles/f:data_writer",
                                                                     NS)}


def _ns(element) -> int:
    return int(element.find("f:sec", NS).text) * 1_000_000_000 + int(
        element.find("f:nanosec", NS).text)


def test_every_other_writer_acknowledges_in_batches():
    """The default writer: no heartbeat on each sample, one every 20 ms while a sample is
    unacknowledged, requests for a sample just sent ignored for 10 ms
    (docs/decisions/0017-writer-acknowledgements.md)."""
    (default,) = [w for w in _writers().values() if w.get("is_default_profile") == "true"]
    assert default.find("f:qos/f:disable_heartbeat_piggyback", NS).text == "true"
    assert _ns(default.find("f:times/f:heartbeat_period", NS)) == 20_000_000
    assert _ns(default.find("f:times/f:nack_supression_duration", NS)) == 10_000_000
    # a repair must come well within a writer's history: 100 samples, 200 ms at 500 Hz
    from coquad_ros import qos
    assert _ns(default.find("f:times/f:heartbeat_period", NS)) * 1e-9 < 0.25 * (
        qos.CONTROL.depth / 500.0)


def _run_profile(tmp_path) -> Path:
    path = tmp_path / config.RUN_FASTDDS_PROFILE
    path.write_text(config.fastdds_profile_for(["/team_a/agent_1/status", "/agent_17/status"]))
    return path


@pytest.mark.parametrize("which", ["installed", "a run's own"])
def test_fast_dds_reads_the_whole_profile(ros_domain, tmp_path, which):
    """Fast DDS ignores a profile it cannot parse, saying so on stderr: a misspelt tag would
    leave every writer on its defaults."""
    path = config.fastdds_profile_file() if which == "installed" else _run_profile(tmp_path)
    code = ("import rclpy; from rclpy.node import Node; from std_msgs.msg import String; "
            "rclpy.init(); n = Node('profile_check'); "
            "n.create_publisher(String, 'profile_check', 10).publish(String()); "
            "n.create_subscription(String, 'profile_check', print, 10); print('created')")
    env = dict(os.environ, FASTDDS_DEFAULT_PROFILES_FILE=str(path),
               ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST")
    r = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                       timeout=60)
    assert r.returncode == 0 and "created" in r.stdout, r.stderr
    assert "Error" not in r.stderr, r.stderr


def test_every_agent_report_writer_heartbeats_every_millisecond():
    from coquad_ros import topics
    writers = {k: w for k, w in _writers().items() if w.get("is_default_profile") != "true"}
    assert set(writers) == {"/" + topics.agent_status(j) for j in range(1, 17)}
    for w in writers.values():
        period = w.find("f:times/f:heartbeat_period", NS)
        assert (period.find("f:sec", NS).text, period.find("f:nanosec", NS).text) == (
            "0", "1000000")


def _canonical(element) -> str:
    return ET.canonicalize(ET.tostring(element), strip_text=True)


def test_a_runs_own_profile_names_its_report_writers_and_keeps_the_rest(tmp_path):
    path = _run_profile(tmp_path)
    installed, own = _writers(), _writers(path)
    named = {k for k, w in own.items() if w.get("is_default_profile") != "true"}
    assert named == {"/team_a/agent_1/status", "/agent_17/status"}
    template = _canonical(installed["/agent_1/status"].find("f:times", NS))
    assert all(_canonical(own[name].find("f:times", NS)) == template for name in named)
    # the participant and the default writer as installed
    for xpath in ("f:profiles/f:participant", "f:profiles/f:data_writer[@is_default_profile]"):
        assert _canonical(ET.parse(path).getroot().find(xpath, NS)) == _canonical(
            ET.parse(config.fastdds_profile_file()).getroot().find(xpath, NS))


@pytest.mark.parametrize(("argv", "own"), [
    ([], False),                                   # agents 1, 2 without a namespace: installed
    (["--agents", "16"], False),
    (["--agents", "17"], True),
    (["--namespace", "team_a"], True),
])
def test_a_run_the_installed_profile_does_not_cover_gets_its_own(tmp_path, argv, own):
    out = tmp_path / "run"
    base = {k: v for k, v in os.environ.items() if k not in config.FASTDDS_PROFILE_VARIABLES}
    p = planning.plan(parse_args(["--out", str(out), *argv]), base)
    profile = p.environment["FASTDDS_DEFAULT_PROFILES_FILE"]
    if own:
        assert profile == str(out.resolve() / config.RUN_FASTDDS_PROFILE)
        ns = "/team_a" if "--namespace" in argv else ""
        writers = ET.fromstring(p.fastdds_profile_xml).iter(f"{{{NS['f']}}}data_writer")
        assert {w.get("profile_name") for w in writers if not w.get("is_default_profile")} == {
            f"{ns}/agent_{j}/status" for j in range(1, p.n_agents + 1)}
    else:
        assert profile == str(config.fastdds_profile_file()) and p.fastdds_profile_xml is None
    # a profile the user names is kept, whatever the run
    mine = planning.plan(parse_args(["--out", str(out), *argv]),
                         dict(base, FASTDDS_DEFAULT_PROFILES_FILE="/my/profiles.xml"))
    assert mine.environment["FASTDDS_DEFAULT_PROFILES_FILE"] == "/my/profiles.xml"
    assert mine.fastdds_profile_xml is None
