"""The live view with real clients of the Foxglove WebSocket protocol (the ``websockets``
library on the SDK's subprotocol): one lockstep flight with ``--foxglove``, a client that
reads and one that subscribes to every channel and never reads.

- the reading client sees every channel of the graph's registry with its ``ros2msg``
  schema (the recorder's), subscribes ``/coquad/state`` and decodes (CDR) states equal,
  field for field, to the record's states of the same steps;
- the record of that flight is the in-process runner's, message for message, on every
  per-step topic and the odometry: the view and its stalled client changed nothing;
- the view's status in the record counts what it handed to the server for each client.
"""

import asyncio
import itertools
import json
import socket
import struct

from mcap.reader import make_reader
import pytest
from rclpy.serialization import deserialize_message

from coquad_interfaces.msg import SystemState
from coquad_ros.msgdefs import message_class, message_definition
from coquad_testing import in_process
from coquad_testing.graph_run import assert_flown, start_launcher
from coquad_viz.channels_ros import channel_table
from coquad_viz.view import STATUS_NAME

pytestmark = pytest.mark.graph

DURATION_S = 3
MISSION = ("--set", "guidance:setpoint_xy_ned_m=[2.0,1.0]", "--duration", str(DURATION_S),
           "--no-report")
PER_STEP = ["/coquad/state", "/coquad/reference", "/coquad/position_reference",
            "/coquad/system_command", "/coquad/tracking_error", "/agent_1/cmd", "/agent_2/cmd",
            "/coquad/odom", "/coquad/markers", "/coquad/reference_markers"]
SUBPROTOCOL = "foxglove.sdk.v1"
#: [s] wall: the graph connects in about 8 s on this host, the flight lasts a few more
CLIENT_TIMEOUT_S = 120.0
MESSAGE_DATA = 0x01
#: [s] wall, between the attempts to connect while the view is not up yet
RETRY_S = 0.05
#: [messages] a small server backlog, so that the stalled client overflows it (it is offered
#: thousands); the reading client rarely has more than a few in flight
BACKLOG = 64


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def recorded(path, topic):
    with open(path, "rb") as f:
        return [deserialize_message(m.data, message_class(s.name))
                for s, _, m in make_reader(f).iter_messages(topics=[topic])]


async def connect(url, **kw):
    """The first connection to ``url`` and its iterator (the view starts with the graph: a
    connection is refused until then, and websockets' connect iterator retries it every
    ``RETRY_S``; the connection stays open while the iterator is held, not advanced)."""
    from websockets.asyncio.client import connect as ws_connect
    connections = aiter(ws_connect(url, subprotocols=[SUBPROTOCOL], max_size=None,
                                   ping_interval=None,    # the stalled one answers no ping
                                   reconnect_delays=lambda: itertools.repeat(RETRY_S), **kw))
    return await anext(connections), connections


async def advertised(ws):
    """serverInfo, then the channels of the advertise messages until every topic is in."""
    info = json.loads(await ws.recv())
    assert info["op"] == "serverInfo", info
    channels = {}
    while len(channels) < len(channel_table(2)):
        msg = json.loads(await ws.recv())
        if msg["op"] == "advertise":
            channels.update({c["topic"]: c for c in msg["channels"]})
    return channels


async def clients(url, launcher_done):
    reader, held = await connect(url)
    # never read: websockets stops taking from the socket once its queue holds one frame
    stalled, held_too = await connect(url, max_queue=1)
    channels = await advertised(reader)
    stalled_channels = await advertised(stalled)
    await stalled.send(json.dumps({"op": "subscribe", "subscriptions": [
        {"id": i, "channelId": c["id"]} for i, c in enumerate(stalled_channels.values())]}))
    await reader.send(json.dumps({"op": "subscribe", "subscriptions": [
        {"id": 7, "channelId": channels["/coquad/state"]["id"]}]}))
    states = []
    try:
        while not launcher_done.is_set():
            frame = await asyncio.wait_for(reader.recv(), CLIENT_TIMEOUT_S)
            if isinstance(frame, bytes) and frame[0] == MESSAGE_DATA:
                sub, _t_ns = struct.unpack_from("<IQ", frame, 1)
                assert sub == 7
                states.append(deserialize_message(frame[13:], SystemState))
    except Exception:   # noqa: BLE001 - the server closes the connection when the view stops
        pass
    await reader.close()
    stalled.transport.abort()
    return channels, states


def test_live_view_serves_the_record_and_changes_nothing(ros_domain, tmp_path):
    port = free_port()
    proc = start_launcher(tmp_path / "graph", ros_domain, *MISSION, "--foxglove", str(port),
                          "--set", f"viz:backlog_messages={BACKLOG}",
                          "--set", "viz:status_period_s=0.2")

    async def run():
        done = asyncio.Event()
        loop = asyncio.get_running_loop()
        waiter = loop.run_in_executor(None, proc.wait, 300)
        task = asyncio.ensure_future(clients(f"ws://127.0.0.1:{port}", done))
        code = await waiter
        done.set()
        return code, await asyncio.wait_for(task, CLIENT_TIMEOUT_S)

    try:
        code, (channels, states) = asyncio.run(run())
    finally:
        proc.kill()
    output = proc.stdout.read()
    graph = tmp_path / "graph"
    assert_flown(code, graph, output)

    for c in channel_table(2):
        ch = channels[c.topic]
        assert (ch["encoding"], ch["schemaName"], ch["schemaEncoding"]) == \
            ("cdr", c.type, "ros2msg"), c.topic
        assert ch["schema"] == message_definition(c.type), c.topic
    record_states = {s.step: s for s in recorded(graph / "run.mcap", "/coquad/state")}
    # connected before the flight started (the graph connects in seconds, the view in less),
    # so the live states span the flight; the view is lossy by design (best-effort readers,
    # a bounded server backlog per client): on a loaded host some are dropped, in order
    print(f"\nread live {len(states)} of {len(record_states)} states, steps "
          f"{states[0].step}..{states[-1].step}")
    last = max(record_states)
    assert states[0].step <= 25 and states[-1].step >= last - 25, \
        f"the live states span steps {states[0].step}..{states[-1].step} of 0..{last}"
    assert len(states) >= 0.5 * len(record_states), \
        f"the client read {len(states)} of {len(record_states)} states"
    assert all(a.step < b.step for a, b in zip(states, states[1:]))
    for s in states:
        assert s == record_states[s.step], f"step {s.step}: the live state differs"

    runner = in_process.fly(tmp_path / "runner", *MISSION)
    assert_flown(runner.code, runner.out, runner.output)
    for topic in PER_STEP:
        g, r = (recorded(x / "run.mcap", topic) for x in (graph, runner.out))
        n = min(len(g), len(r))
        assert n >= len(r) - 1 and g[:n] == r[:n], f"{topic}: the record differs"

    views = [s for d in recorded(graph / "run.mcap", "/diagnostics") for s in d.status
             if s.name == STATUS_NAME]
    assert views, "no status of the view in the record"
    last = {kv.key: kv.value for kv in views[-1].values}
    offered = sorted(int(v) for k, v in last.items() if k.endswith(".offered"))
    assert len(offered) == 2 and offered[0] > 100, last
    print(f"\nview status: {views[-1].message}; offered per client {offered}, "
          f"outbox full reports {last['outbox_full_reports']}, lost {last['lost']}")


def test_the_view_killed_in_flight_leaves_the_flight_and_its_record_whole(ros_domain,
                                                                          tmp_path):
    """kill -9 of the viz node in flight: the launcher says so once and flies on to the end;
    the record is complete (the launcher's verdict finds nothing lost, no node died)."""
    import os
    import signal

    from coquad_testing.launch_watch import WatchedLauncher
    out = tmp_path / "run"
    # long enough for a progress line (every 2 s of wall) in flight at lockstep RTF 5
    w = WatchedLauncher(start_launcher(
        out, ros_domain, "--set", "guidance:setpoint_xy_ned_m=[2.0,1.0]", "--duration", "20",
        "--no-report", "--foxglove", str(free_port()), quiet=False), "launcher --foxglove")
    try:
        pids = w.child_pids()
        w.wait_for_line(r"t = +([1-9]|\d\d+)\.\d s", 150.0, "a progress line after 1 s")
        os.kill(pids["viz"], signal.SIGKILL)
        code = w.wait(120.0, "the end of the flight without the view")
    finally:
        w.stop()
    assert_flown(code, out, w.output)
    assert w.output.count("viz died (exit code -9): the flight flies on without it") == 1, \
        w.output
    run = json.loads((out / "run.json").read_text())
    assert run["exit"]["reason"] == "mission flown", run["exit"]
