"""The PX4 release lines (``coquad_px4.releases``) against the definitions they name.

* ``src/px4_msgs``: every file is the one its README names (SHA-256 per file, copied byte for
  byte from a PX4/px4_msgs tag), and ``CMakeLists.txt`` builds exactly those;
* the table: per line, each topic's name follows PX4's rule (v1.15: no versioning; v1.16 and
  later: ``<topic>_v<MESSAGE_VERSION>`` for a version > 0, PX4 user guide v1.16 "PX4 ROS 2
  Message Translation Node"), its layout exists, and every field the bridge uses has the same
  name and type in every line's layout (so the bridge, ``health.py`` and the stand-in read and
  write them alike);
* v1.16's table and layouts are v1.17's (what lets the graph fly v1.17 for both);
* v1.15's VehicleStatus (``VehicleStatusV0``) is not v1.16's on the wire but travels under
  the same DDS type name (PX4's); the hint names the line PX4 does publish.
"""

from __future__ import annotations

import hashlib
from pathlib import Path
import re

import pytest

from coquad_px4 import releases
from coquad_px4 import topics as px4_topics
from coquad_px4.config import bridge_config, default_values
from coquad_px4.releases import FIELDS_USED, LINES, MESSAGES, RELEASES, line_hint

PX4_MSGS = Path(__file__).resolve().parents[1] / "src" / "px4_msgs"
HASH_LINE = re.compile(r"^\s+([0-9a-f]{64})  (msg/\S+\.msg)  (v\d+\.\d+\.\d+):(msg/\S+\.msg)$")


def _listed() -> dict[str, tuple[str, str]]:
    rows = [HASH_LINE.match(line) for line in (PX4_MSGS / "README.md").read_text().splitlines()]
    return {m[2]: (m[1], f"{m[3]}:{m[4]}") for m in rows if m}


def test_every_vendored_definition_is_the_tags_file():
    listed = _listed()
    files = sorted(str(p.relative_to(PX4_MSGS)) for p in (PX4_MSGS / "msg").glob("*.msg"))
    assert files == sorted(listed), "src/px4_msgs/msg and its README's hash list differ"
    for path, (sha, source) in listed.items():
        got = hashlib.sha256((PX4_MSGS / path).read_bytes()).hexdigest()
        assert got == sha, f"{path} is not {source} any more (edited?): sha256 {got}"
    built = re.findall(r'"(msg/\w+\.msg)"', (PX4_MSGS / "CMakeLists.txt").read_text())
    assert sorted(built) == files


def _layout(topic):
    px4 = pytest.importorskip("px4_msgs.msg")
    return getattr(px4, topic.layout)


@pytest.mark.parametrize("line", LINES)
def test_each_topic_name_follows_px4s_rule_for_its_layout(line):
    r = RELEASES[line]
    assert set(r.topics) == set(MESSAGES)
    for base, topic in r.topics.items():
        layout = _layout(topic)
        if line == "v1.15":
            assert topic.name == base, "PX4 v1.15 has no message versioning"
        else:                   # an unversioned definition has no MESSAGE_VERSION at all
            version = getattr(layout, "MESSAGE_VERSION", 0)
            assert topic.version == version
            assert topic.name == (f"{base}_v{version}" if version else base)


def test_the_lines_differ_where_the_tags_do():
    status = {line: RELEASES[line].topic(px4_topics.VEHICLE_STATUS) for line in LINES}
    assert status["v1.15"].name == "fmu/out/vehicle_status"
    assert status["v1.15"].layout == "VehicleStatusV0"
    assert status["v1.16"] == status["v1.17"]
    assert status["v1.16"].name == "fmu/out/vehicle_status_v1"
    for base in set(MESSAGES) - {px4_topics.VEHICLE_STATUS}:
        assert {RELEASES[line].topic(base) for line in LINES} == {releases.Px4Topic(base)}


def test_v1_16_is_v1_17_on_the_wire():
    """v1.16's table is v1.17's (every topic's name, version, message and layout) and every
    layout serializes alike, so the graph's v1.17 flight (test_px4_graph) flies v1.16 too: the
    bridge and the stand-in take from the line nothing but its table (``releases.release``)."""
    px4 = pytest.importorskip("px4_msgs.msg")
    from rclpy.serialization import deserialize_message, serialize_message
    old, new = RELEASES["v1.16"], RELEASES["v1.17"]
    assert old.topics == new.topics
    for base, topic in new.topics.items():
        mine = old.topic(base)
        assert (mine.name, mine.version, mine.message, mine.layout) == (
            topic.name, topic.version, topic.message, topic.layout)
        a, b = getattr(px4, mine.layout), getattr(px4, topic.layout)
        assert a.get_fields_and_field_types() == b.get_fields_and_field_types()
        # the same size, and each reads the other's bytes (not the bytes themselves: Fast CDR
        # leaves stale bytes in the alignment padding)
        assert len(serialize_message(a())) == len(serialize_message(b()))
        assert deserialize_message(serialize_message(b()), a) == a()
        assert deserialize_message(serialize_message(a()), b) == b()


@pytest.mark.parametrize("message", sorted(FIELDS_USED))
def test_the_fields_the_bridge_uses_are_alike_in_every_line(message):
    base = next(b for b, m in MESSAGES.items() if m == message)
    kinds = []
    for line in LINES:
        fields = _layout(RELEASES[line].topic(base)).get_fields_and_field_types()
        missing = [f for f in FIELDS_USED[message] if f not in fields]
        assert not missing, f"{line} {message}: no {missing}"
        kinds.append({f: fields[f] for f in FIELDS_USED[message]})
    assert all(k == kinds[0] for k in kinds), kinds


def test_v1_15_status_is_its_own_layout_on_the_wire():
    px4 = pytest.importorskip("px4_msgs.msg")
    from rclpy.serialization import deserialize_message, serialize_message
    old = px4.VehicleStatusV0(nav_state=14, arming_state=2, failsafe=True,
                              rc_calibration_in_progress=False, pre_flight_checks_pass=True)
    data = serialize_message(old)
    # the two bools v1.16 removed, padded: 88 bytes against 84
    assert (len(data), len(serialize_message(px4.VehicleStatus()))) == (88, 84)
    back = deserialize_message(data, px4.VehicleStatusV0)
    assert (back.nav_state, back.arming_state, back.failsafe, back.pre_flight_checks_pass) == (
        14, 2, True, True)
    # read as v1.16's, the fields after the removed ones shift: v1.15 needs its own layout
    wrong = deserialize_message(data, px4.VehicleStatus)
    assert (wrong.nav_state, wrong.failsafe) == (14, True)
    assert wrong.pre_flight_checks_pass is False


def test_the_hint_names_the_line_px4_publishes():
    on = {"fmu/out/vehicle_status": 0, "fmu/out/vehicle_status_v1": 1}
    assert line_hint("v1.17", on) == ""
    assert line_hint("v1.16", on) == ""
    hint = line_hint("v1.15", on)
    assert "fmu/out/vehicle_status_v1" in hint and "['v1.16', 'v1.17']" in hint
    assert "['v1.15']" in line_hint("v1.17", {"fmu/out/vehicle_status": 1})
    assert line_hint("v1.15", {}) == ""            # no PX4 at all: nothing to say about lines
    assert releases.status_topics() == ("fmu/out/vehicle_status", "fmu/out/vehicle_status_v1")


def test_px4_release_is_one_parameter_with_the_newest_by_default():
    assert default_values()["px4_release"] == LINES[-1] == releases.DEFAULT_LINE
    from coquad_model.vehicle import QuadrotorSpec
    cfg = bridge_config(default_values() | {"px4_release": "v1.15"}, QuadrotorSpec())
    assert cfg.release is RELEASES["v1.15"]
    with pytest.raises(ValueError, match="px4_release"):
        bridge_config(default_values() | {"px4_release": "1.16"}, QuadrotorSpec())
    with pytest.raises(ValueError, match="supported PX4 release line"):
        releases.release("v1.18")


#: one line's VehicleStatus writer and reader in one node (``messages_ros.px4_class``): the
#: sample read, and the type the ROS graph sees on the topic (from the DDS type name)
PAIR = """
import json, sys, time
import rclpy
from rclpy.node import Node
from coquad_px4 import qos_ros, topics
from coquad_px4.messages_ros import px4_class
from coquad_px4.releases import RELEASES
topic = RELEASES[sys.argv[1]].topic(topics.VEHICLE_STATUS)
rclpy.init()
node = Node("px4_status_pair", namespace="px4_1")
got = []
node.create_subscription(px4_class(topic), topic.name, got.append, qos_ros.FROM_PX4)
writer = node.create_publisher(px4_class(topic), topic.name, qos_ros.PX4_WRITER)
sample = writer.msg_type(nav_state=14, arming_state=2, failsafe=True, pre_flight_checks_pass=True)
deadline = time.monotonic() + 10.0
while not got and time.monotonic() < deadline:
    writer.publish(sample)
    rclpy.spin_once(node, timeout_sec=0.05)
m = got[-1]
print(json.dumps({"class": type(m).__name__, "values": [m.nav_state, m.arming_state, m.failsafe,
                  m.pre_flight_checks_pass], "types": dict(node.get_topic_names_and_types())}))
"""


@pytest.mark.parametrize("line", LINES)
def test_a_status_written_on_a_line_is_read_on_it(line, ros_domain):
    """Through DDS, in a process of its own (a process keeps the first type registered under a
    DDS type name, and v1.15's ``VehicleStatusV0`` has the name of ``VehicleStatus``): the
    stand-in's writer and the bridge's reader of one line agree, and on the wire the type is
    PX4's ``VehicleStatus`` in every line."""
    import json
    import subprocess
    import sys
    r = subprocess.run([sys.executable, "-c", PAIR, line], capture_output=True, text=True,
                       timeout=60)
    assert r.returncode == 0, r.stderr[-3000:]
    out = json.loads(r.stdout.strip().splitlines()[-1])
    topic = RELEASES[line].topic(px4_topics.VEHICLE_STATUS)
    assert out["class"] == topic.layout and out["values"] == [14, 2, True, True]
    assert out["types"][f"/px4_1/{topic.name}"] == ["px4_msgs/msg/VehicleStatus"], out
