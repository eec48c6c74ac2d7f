"""coquad's Fast DDS profile (config/fastdds.xml): who gets it, and what it sets."""

import os
from pathlib import Path
import subprocess
import sys
import xml.etree.ElementTree as ET

from coquad_bringup import config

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


def _writers() -> dict:
    tree = ET.parse(config.fastdds_profile_file())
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


def test_fast_dds_reads_the_whole_profile(ros_domain):
    """Fast DDS ignores a profile it cannot parse, saying so on stderr: a misspelt tag would
    leave every writer on its defaults."""
    code = ("import rclpy; from rclpy.node import Node; from std_msgs.msg import String; "
            "rclpy.init(); n = Node('profile_check'); "
            "n.create_publisher(String, 'profile_check', 10).publish(String()); "
            "n.create_subscription(String, 'profile_check', print, 10); print('created')")
    env = dict(os.environ, FASTDDS_DEFAULT_PROFILES_FILE=str(config.fastdds_profile_file()),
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
