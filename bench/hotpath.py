#!/usr/bin/env python3
"""Per-step Python cost of each node's hot-path callback, in one process, without transport.

Builds the real ``sim``, ``guidance``, ``controller`` and ``allocator`` nodes (default
parameters, own domain, nothing spun) and drives one lockstep step at a time by calling their
subscription callbacks directly (found by topic in ``node.subscriptions``, rclpy's public
API), chaining the messages each one publishes: state k ->
guidance -> reference k; state k + reference k-1 -> controller -> system command k ->
allocator -> agent_j/cmd k -> sim (step k+1). The recorder's callback is timed on the raw
bytes of every per-step message.

``--publish stub`` (default) replaces every publisher's ``publish`` (``node.publishers``) with a
capture, so the
numbers are the Python in the callbacks (message conversion, cores, bookkeeping);
``--publish real`` keeps rclpy's publish (serialisation and DDS write, no subscriber).

    python bench/hotpath.py --steps 5000 --rounds 5 --domain-id 165
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path
import statistics
import tempfile
import time

import common
import rclpy
from rclpy.context import Context
from rclpy.serialization import serialize_message

from coquad_ros import topics
from coquad_tools.recorder import Recorder


def _capture(pub, sink: list, real: bool):
    orig = pub.publish

    def publish(msg):
        sink.append(msg)
        if real:
            orig(msg)
    pub.publish = publish


def _absolute(topic: str) -> str:
    return topic if topic.startswith("/") else "/" + topic


def _publishers(node, topic: str) -> list:
    """``node``'s publishers of ``topic`` (a graph name, relative to the root)."""
    return [p for p in node.publishers if p.topic_name == _absolute(topic)]


def _info(node, topic: str) -> dict | None:
    """The message info of ``topic``'s (first) writer, as the executor passes it to a
    callback of two arguments."""
    writers = node.get_publishers_info_by_topic(topic)
    return {"publisher_gid": {"data": bytes(writers[0].endpoint_gid)}} if writers else None


def _callback(node, topic: str):
    """The callback of ``node``'s subscription to ``topic``: what the executor calls."""
    subs = [s.callback for s in node.subscriptions if s.topic_name == _absolute(topic)]
    assert len(subs) == 1, (node.get_name(), topic, len(subs))
    return subs[0]


def build(ctx, real: bool):
    from rclpy.parameter import Parameter

    from coquad_control.allocator_node import AllocatorNode
    from coquad_control.controller_node import ControllerNode
    from coquad_guidance.guidance_node import GuidanceNode
    from coquad_sim.sim_node import SimNode
    # no back-pressure: nothing spins the recorder's progress
    sim = SimNode(context=ctx, parameter_overrides=[Parameter("record_window_steps", value=0)])
    gui, ctl, alc = (GuidanceNode(context=ctx), ControllerNode(context=ctx),
                     AllocatorNode(context=ctx))
    out = {"state": [], "clock": [], "odom": [], "ref": [], "pos": [], "cmd": [], "err": [],
           "agent": [], "other": []}
    for node, topic, key in (
            (sim, topics.STATE, "state"), (sim, topics.CLOCK, "clock"),
            (sim, topics.ODOMETRY, "odom"), (sim, topics.MARKERS, "other"),
            (sim, topics.DIAGNOSTICS, "other"), (gui, topics.REFERENCE, "ref"),
            (gui, topics.POSITION_REFERENCE, "pos"), (gui, topics.DIAGNOSTICS, "other"),
            (ctl, topics.SYSTEM_COMMAND, "cmd"), (ctl, topics.TRACKING_ERROR, "err"),
            *((alc, topics.agent_command(j + 1), "agent") for j in range(sim.core.n_agents))):
        pubs = _publishers(node, topic)
        assert len(pubs) == 1, (node.get_name(), topic, len(pubs))
        _capture(pubs[0], out[key], real)
    return sim, gui, ctl, alc, out


def run(steps: int, real: bool, ctx) -> dict[str, float]:
    sim, gui, ctl, alc, out = build(ctx, real)
    tmp = tempfile.NamedTemporaryFile(suffix=".mcap", delete=False)
    rec = Recorder(Path(tmp.name), ".*", context=ctx)
    rec_cbs = {s.topic_name: s.callback for s in rec.subscriptions}
    # each topic's message info as DDS gives it: its writer in this process (the gates
    # look the writer up once, then admit it at the cost of a dict lookup)
    infos = {t: _info(rec, t) for t in rec_cbs}
    gui_state, ctl_state = _callback(gui, topics.STATE), _callback(ctl, topics.STATE)
    ctl_ref, alc_cmd = _callback(ctl, topics.REFERENCE), _callback(alc, topics.SYSTEM_COMMAND)
    n = sim.core.n_agents
    sim_cmds = [_callback(sim, topics.agent_command(j + 1)) for j in range(n)]
    i_state, i_ref = infos[_absolute(topics.STATE)], infos[_absolute(topics.REFERENCE)]
    i_cmd = infos[_absolute(topics.SYSTEM_COMMAND)]
    i_agents = [infos[_absolute(topics.agent_command(j + 1))] for j in range(n)]
    pc = time.perf_counter_ns
    t = {"sim": 0, "guidance": 0, "controller": 0, "allocator": 0, "recorder": 0}
    sim.driver.start()              # publishes state 0 (not waiting for the graph's matches)
    for _ in range(steps):
        state = out["state"][-1]
        t0 = pc()
        gui_state(state, i_state)
        t1 = pc()
        ctl_state(state, i_state)
        ctl_ref(out["ref"][-1], i_ref)                     # reference k, used by state k+1
        t3 = pc()
        alc_cmd(out["cmd"][-1], i_cmd)
        t4 = pc()
        for cb, m, info in zip(sim_cmds, out["agent"][-n:], i_agents):
            cb(m, info)
        t5 = pc()
        t["guidance"] += t1 - t0
        t["controller"] += t3 - t1
        t["allocator"] += t4 - t3
        t["sim"] += t5 - t4
        if rec_cbs:
            last = {t: out[key][-1] for t, key in (
                (topics.STATE, "state"), (topics.ODOMETRY, "odom"), (topics.REFERENCE, "ref"),
                (topics.POSITION_REFERENCE, "pos"), (topics.SYSTEM_COMMAND, "cmd"),
                (topics.TRACKING_ERROR, "err")) if out[key]}
            sent = [*last.items(), *((topics.agent_command(j + 1), m)
                                     for j, m in enumerate(out["agent"][-n:]))]
            # a node that publishes bytes (coquad_ros.wire) has serialized already
            datas = [(rec_cbs["/" + t], m if isinstance(m, bytes) else serialize_message(m),
                      infos.get("/" + t))
                     for t, m in sent if "/" + t in rec_cbs]
            t6 = pc()
            for cb, d, info in datas:
                cb(d, info)
            t["recorder"] += pc() - t6
        for v in out.values():
            if len(v) > 64:
                del v[:-32]
    assert sim.step == steps, f"the sim stepped {sim.step} of {steps} steps"
    rec.destroy_node()
    os.unlink(tmp.name)
    for node in (sim, gui, ctl, alc):
        node.destroy_node()
    return {k: v / steps / 1e3 for k, v in t.items()}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--steps", type=int, default=5000)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--publish", choices=("stub", "real"), default="stub")
    ap.add_argument("--domain-id", type=int, default=165)
    a = ap.parse_args()
    os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    ctx = Context()
    rclpy.init(context=ctx, domain_id=a.domain_id)
    rounds = []
    try:
        for _ in range(a.rounds):
            rounds.append(run(a.steps, a.publish == "real", ctx))
    finally:
        rclpy.shutdown(context=ctx)
    names = list(rounds[0])
    med = {k: statistics.median(r[k] for r in rounds) for k in names}
    print(f"hot-path callback cost, us per step (median of {a.rounds} rounds of {a.steps} "
          f"steps, publish {a.publish}; recorder = its callbacks on the 6+N per-step messages)")
    common.table([*names, "total"], [common.totalled(med, names, ".1f")])


if __name__ == "__main__":
    main()
