"""The live view's channel table, and the shipped layout against it: every topic a panel
shows is a channel, every field path a field of that topic's message."""

import json
from pathlib import Path
import re

import pytest

from coquad_ros.graph import STEP_TOPICS, resolve, topic_specs
from coquad_ros.msgdefs import message_definition
from coquad_viz.channels_ros import NOT_VIEWED, channel_table

LAYOUT = Path(__file__).resolve().parents[1] / "layouts" / "coquad.json"


@pytest.mark.parametrize("sensing", ["ideal", "mocap"])
def test_every_topic_but_the_clock_with_the_records_schema(sensing):
    table = channel_table(3, sensing, "/lab")
    want = [t for t in topic_specs(3, sensing) if t.name not in NOT_VIEWED]
    assert [c.topic for c in table] == [resolve(t.name, "/lab") for t in want]
    assert "/lab/coquad/state" in {c.topic for c in table}
    assert not any(c.topic.endswith("/clock") for c in table)
    for c, t in zip(table, want):
        assert (c.type, c.qos) == (t.type, t.qos)
        assert c.schema == message_definition(t.type)
    per_step = {c.topic for c in table if c.per_step}
    assert per_step == {resolve(t, "/lab") for t in STEP_TOPICS} | {
        f"/lab/agent_{j}/cmd" for j in (1, 2, 3)}


def _fields(definition: str) -> dict[str, list[str]]:
    """The top-level fields of a ros2msg definition: name -> [type, ...]."""
    top = definition.split("=" * 80)[0]
    out = {}
    for line in top.splitlines():
        tokens = line.split("#", 1)[0].split()
        if len(tokens) >= 2 and "=" not in tokens[1]:
            out[tokens[1]] = tokens[0]
    return out


def _panels():
    return json.loads(LAYOUT.read_text())["configById"]


def test_the_layouts_plots_name_channels_and_their_fields():
    types = {c.topic: c for c in channel_table(4)}
    paths = [p["value"] for k, cfg in _panels().items() if k.startswith("Plot!")
             for p in cfg["paths"]]
    assert len(paths) >= 20
    for path in paths:
        m = re.fullmatch(r"(/[\w/]+)\.(\w+)(\[\d\])?", path)
        assert m, path
        topic, field, index = m.groups()
        assert topic in types, path
        ftype = _fields(types[topic].schema).get(field)
        assert ftype is not None, path
        assert (index is not None) == ftype.endswith("]"), path


def test_the_layout_has_the_3d_view_on_the_markers_and_the_diagnostics():
    panels = _panels()
    view = panels["3D!coquad"]
    assert view["followTf"] == "map" and view["topics"]["/coquad/markers"]["visible"]
    assert view["topics"]["/coquad/reference_markers"]["visible"]
    assert panels["DiagnosticSummary!coquad"]["topicToRender"] == "/diagnostics"
    leaves = re.findall(r'"([\w]+![\w]+)"', json.dumps(json.loads(LAYOUT.read_text())["layout"]))
    assert set(leaves) == set(panels)


def test_each_messages_time_is_read_from_its_bytes_where_its_header_is():
    from geometry_msgs.msg import Vector3Stamped
    from rclpy.serialization import serialize_message
    from visualization_msgs.msg import Marker, MarkerArray

    from coquad_ros.wire import stamp_ns
    offsets = {c.topic: c.stamp_offset for c in channel_table(2)}
    assert offsets["/coquad/state"] == offsets["/diagnostics"] == 4
    assert offsets["/coquad/markers"] == 8
    w = Vector3Stamped()
    w.header.stamp.sec, w.header.stamp.nanosec = 3, 4_000
    assert stamp_ns(serialize_message(w), offsets["/coquad/wind"]) == 3_000_004_000
    m = Marker()
    m.header.stamp.sec, m.header.stamp.nanosec = 7, 25
    data = serialize_message(MarkerArray(markers=[m, Marker()]))
    assert stamp_ns(data, offsets["/coquad/markers"]) == 7_000_000_025
