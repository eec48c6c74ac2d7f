#!/usr/bin/env python3
"""Per-step Python cost of each node's hot-path callback, in one process, without transport.

Builds the real ``sim``, ``guidance``, ``controller`` and ``allocator`` nodes (default
parameters, own domain, nothing spun) and drives one lockstep step at a time by calling their
subscription callbacks directly, chaining the messages each one publishes: state k ->
guidance -> reference k; state k + reference k-1 -> controller -> system command k ->
allocator -> agent_j/cmd k -> sim (step k+1). The recorder's callback is timed on the raw
bytes of every per-step message.

``--publish stub`` (default) replaces every publisher's ``publish`` with a capture, so the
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


def build(ctx, real: bool):
    from coquad_control.allocator_node import AllocatorNode
    from coquad_control.controller_node import ControllerNode
    from coquad_guidance.guidance_node import GuidanceNode
    from coquad_sim.sim_node import SimNode
    sim, gui = SimNode(context=ctx), GuidanceNode(context=ctx)
    ctl, alc = ControllerNode(context=ctx), AllocatorNode(context=ctx)
    out = {"state": [], "clock": [], "odom": [], "ref": [], "pos": [], "cmd": [], "err": [],
           "agent": [], "other": []}
    _capture(sim._state_pub, out["state"], real)
    _capture(sim._clock_pub, out["clock"], real)
    _capture(sim._odom_pub, out["odom"], real)
    _capture(sim._marker_pub, out["other"], real)
    _capture(sim._diag_pub, out["other"], real)
    _capture(gui._ref_pub, out["ref"], real)
    _capture(gui._pos_pub, out["pos"], real)
    _capture(gui._diag_pub, out["other"], real)
    _capture(ctl._cmd_pub, out["cmd"], real)
    _capture(ctl._err_pub, out["err"], real)
    for p in alc._pubs:
        _capture(p, out["agent"], real)
    return sim, gui, ctl, alc, out


def run(steps: int, real: bool, ctx) -> dict[str, float]:
    sim, gui, ctl, alc, out = build(ctx, real)
    tmp = tempfile.NamedTemporaryFile(suffix=".mcap", delete=False)
    rec = Recorder(Path(tmp.name), ".*", context=ctx)
    rec_cbs, infos = {}, {}
    for s in rec._subs:
        rec_cbs[s.topic_name] = s.callback
        # the message info of the topic's writer (the node of this process), as DDS gives it
        writers = rec.get_publishers_info_by_topic(s.topic_name)
        if writers:
            infos[s.topic_name] = {"publisher_gid": {"data": bytes(writers[0].endpoint_gid)}}
    pc = time.perf_counter_ns
    t = {"sim": 0, "guidance": 0, "controller": 0, "allocator": 0, "recorder": 0}
    sim.gate.window_steps = 0      # no back-pressure: nothing spins the recorder's progress
    sim._start()                                   # publishes state 0
    for _ in range(steps):
        state = out["state"][-1]
        t0 = pc()
        gui._on_state(state)
        t1 = pc()
        ctl._on_state(state)
        ctl._on_reference(out["ref"][-1])           # reference k, used by state k+1
        t3 = pc()
        alc._on_command(out["cmd"][-1])
        t4 = pc()
        n = sim.core.n_agents
        for j, m in enumerate(out["agent"][-n:]):
            sim._on_command(j, m)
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
            datas = [(rec_cbs["/" + t], serialize_message(m), infos.get("/" + t))
                     for t, m in sent if "/" + t in rec_cbs]
            t6 = pc()
            for cb, d, info in datas:
                cb(d, info)
            t["recorder"] += pc() - t6
        for v in out.values():
            if len(v) > 64:
                del v[:-32]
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
