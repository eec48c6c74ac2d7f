#!/usr/bin/env python3
"""The transport floor: a bare rclpy relay chain shaped like the lockstep graph, doing no work.

Same processes (sim, guidance, controller, allocator, recorder), same message types (so the
same sizes), same topics, hops, QoS profiles (coquad_ros.qos) and executor pattern
(EventsExecutor in a ``spin_once`` loop) per step as the coquad lockstep graph:

    sim        /clock, /coquad/state (+ odometry every odometry_decimation steps, markers every
               25) -> wait for N cmds
    guidance   state -> /coquad/reference + /coquad/position_reference
    controller state -> /coquad/system_command + /coquad/tracking_error
    allocator  system_command -> N x /agent_j/cmd
    recorder   every topic, raw bytes, counted (no file)

Nobody reads /clock (the graph's nodes take their time from their inputs' stamps).
Nothing is computed: every callback copies the step and stamp and publishes a preallocated
message. The sim reports ``steps / wall`` for the measured window, so the RTF of the floor is
``steps * period / wall``.

``--shape ring``: the least a process-per-node lockstep loop must pay (the graph's reference):
three processes, sim -> controller -> allocator -> sim, carrying only the contract's state,
system command and agent commands; no /clock, no telemetry, no recorder. ``--shape ring4``:
the same with the estimator's hop (sim -> estimator -> controller -> allocator -> sim): the sim
writes each agent's IMU sample and the step's sensor manifest (coquad/sensor_step), the
estimator answers the manifest with the state.

    python bench/floor.py --agents 2 --steps 5000 --domain-id 121      # prints one JSON line
    python bench/floor.py --shape ring --agents 2 --steps 5000
"""

from __future__ import annotations

import argparse
import json
import os
from pathlib import Path
import signal
import sys
import time

import common

#: processes of each shape, the sim first
SHAPES = {"graph": common.NODES, "ring": ("sim", "controller", "allocator"),
          "ring4": ("sim", "estimator", "controller", "allocator")}
ROLES = tuple(dict.fromkeys(r for roles in SHAPES.values() for r in roles))


def _executor():
    """The nodes' executor (coquad_ros's one factory); FLOOR_EXECUTOR=single: rclpy's
    SingleThreadedExecutor instead (the comparison of
    docs/decisions/0008-events-executor-default-transport.md)."""
    from coquad_ros.executors import make_executor
    return make_executor(kind=os.environ.get("FLOOR_EXECUTOR", "events"))


def _spin(node, stop=lambda: False) -> None:
    ex = _executor()
    ex.add_node(node)
    while node.context.ok() and not stop():
        ex.spin_once(timeout_sec=0.5)


def role_main(role: str, n: int, steps: int, rate_hz: float, out: Path | None,
              shape: str = "graph") -> None:
    import rclpy
    from rclpy.node import Node

    from coquad_interfaces.msg import (
        AgentCommand,
        AttitudeReference,
        PositionReference,
        SystemCommand,
        SystemState,
        TrackingError,
    )
    from coquad_ros import qos, topics

    rclpy.init()
    node = Node(f"floor_{role}")
    def nop(_m):
        return None
    graph = shape == "graph"

    if role == "guidance":
        ref, pos = AttitudeReference(), PositionReference()
        p_ref = node.create_publisher(AttitudeReference, topics.REFERENCE, qos.CONTROL)
        p_pos = node.create_publisher(PositionReference, topics.POSITION_REFERENCE,
                                      qos.TELEMETRY)

        def on_state(m):
            ref.header.stamp = pos.header.stamp = m.header.stamp
            ref.step = pos.step = m.step
            p_ref.publish(ref)
            p_pos.publish(pos)
        node.create_subscription(SystemState, topics.STATE, on_state, qos.CONTROL)
    elif role == "estimator":
        from coquad_interfaces.msg import SensorStep
        est = SystemState()
        p_est = node.create_publisher(SystemState, topics.STATE, qos.CONTROL)

        def on_manifest(m):
            est.header.stamp, est.step = m.header.stamp, m.step
            p_est.publish(est)
        node.create_subscription(SensorStep, topics.SENSOR_STEP, on_manifest, qos.CONTROL)
        _imu_readers(node, n, nop)
    elif role == "controller":
        cmd, err = SystemCommand(), TrackingError()
        p_cmd = node.create_publisher(SystemCommand, topics.SYSTEM_COMMAND, qos.CONTROL)
        p_err = node.create_publisher(TrackingError, topics.TRACKING_ERROR, qos.TELEMETRY) \
            if graph else None

        def on_state(m):
            cmd.header.stamp = err.header.stamp = m.header.stamp
            cmd.step = err.step = m.step
            p_cmd.publish(cmd)
            if p_err is not None:
                p_err.publish(err)
        node.create_subscription(SystemState, topics.STATE, on_state, qos.CONTROL)
        if graph:
            node.create_subscription(AttitudeReference, topics.REFERENCE, nop, qos.CONTROL)
    elif role == "allocator":
        msgs = [AgentCommand() for _ in range(n)]
        pubs = [node.create_publisher(AgentCommand, topics.agent_command(j + 1), qos.CONTROL)
                for j in range(n)]

        def on_cmd(m):
            for a, p in zip(msgs, pubs):
                a.header.stamp, a.step = m.header.stamp, m.step
                p.publish(a)
        node.create_subscription(SystemCommand, topics.SYSTEM_COMMAND, on_cmd, qos.CONTROL)
    elif role == "recorder":
        _recorder(node, n, out)
    else:
        _sim(node, n, steps, rate_hz, out, shape)
        return
    try:
        _spin(node)
    except (KeyboardInterrupt, Exception):
        pass


def _imu_readers(node, n: int, cb) -> list:
    from sensor_msgs.msg import Imu

    from coquad_ros import qos, topics
    return [node.create_subscription(Imu, topics.agent_imu(j + 1), cb, qos.CONTROL)
            for j in range(n)]


def _recorder(node, n: int, out: Path | None) -> None:
    from coquad_ros import qos
    from coquad_ros.graph import topic_specs
    from coquad_ros.msgdefs import message_class
    # every topic the graph's recorder records (docs/interfaces.md, as data)
    spec = [(message_class(t.type), t.name) for t in topic_specs(n) if "recorder" in t.subscribers]
    counts = {}
    subs = []
    for t, name in spec:
        counts[name] = 0

        def cb(_data, name=name):
            counts[name] += 1
        subs.append(node.create_subscription(t, name, cb, qos.RECORDER, raw=True))

    def dump(*_a):
        if out is not None:
            out.write_text(json.dumps(counts))
        os._exit(0)
    signal.signal(signal.SIGINT, dump)
    signal.signal(signal.SIGTERM, dump)


def _sim(node, n: int, steps: int, rate_hz: float, out: Path | None, shape: str) -> None:
    from nav_msgs.msg import Odometry
    from rosgraph_msgs.msg import Clock
    from sensor_msgs.msg import Imu
    from visualization_msgs.msg import Marker, MarkerArray

    from coquad_interfaces.msg import AgentCommand, SensorStep, SystemState
    from coquad_ros import qos, topics
    graph = shape == "graph"
    clock, state, odom = Clock(), SystemState(), Odometry()
    markers = MarkerArray(markers=[Marker() for _ in range(n + 1)])
    imus = [Imu() for _ in range(n)]
    manifest = SensorStep(topics=[topics.agent_imu(j + 1) for j in range(n)], counts=[1] * n)
    if graph:
        p_clock = node.create_publisher(Clock, topics.CLOCK, qos.CLOCK)
        p_odom = node.create_publisher(Odometry, topics.ODOMETRY, qos.TELEMETRY)
        p_mark = node.create_publisher(MarkerArray, topics.MARKERS, qos.TELEMETRY)
    if shape == "ring4":
        p_imu = [node.create_publisher(Imu, topics.agent_imu(j + 1), qos.CONTROL)
                 for j in range(n)]
        p_first = p_step = node.create_publisher(SensorStep, topics.SENSOR_STEP, qos.CONTROL)
    else:
        p_first = p_state = node.create_publisher(SystemState, topics.STATE, qos.CONTROL)
    period_ns = round(1e9 / rate_hz)
    odom_every = common.odometry_decimation()
    st = {"k": 0, "got": 0, "done": False, "t0": 0.0, "t1": 0.0}

    def publish(k):
        sec, ns = divmod(k * period_ns, 1_000_000_000)
        if shape == "ring4":
            for imu, p in zip(imus, p_imu):
                imu.header.stamp.sec, imu.header.stamp.nanosec = sec, ns
                p.publish(imu)
            manifest.header.stamp.sec, manifest.header.stamp.nanosec = sec, ns
            manifest.step = k
            p_step.publish(manifest)
            return
        state.header.stamp.sec, state.header.stamp.nanosec = sec, ns
        state.step = k
        if graph:
            clock.clock.sec, clock.clock.nanosec = sec, ns
            p_clock.publish(clock)
        p_state.publish(state)
        if graph:
            if k % odom_every == 0:
                odom.header.stamp = state.header.stamp
                p_odom.publish(odom)
            if k % 25 == 0:
                p_mark.publish(markers)

    def on_cmd(m):
        if m.step != st["k"] or st["done"]:
            return
        st["got"] += 1
        if st["got"] == n:
            st["got"] = 0
            st["k"] += 1
            if st["k"] >= steps:
                st["t1"] = time.perf_counter()
                st["done"] = True
                return
            publish(st["k"])
    subs = [node.create_subscription(AgentCommand, topics.agent_command(j + 1), on_cmd,
                                     qos.CONTROL) for j in range(n)]
    deadline = time.monotonic() + 60.0
    ex = _executor()
    ex.add_node(node)
    # connected: every relay (and the recorder) sees our topics, every agent topic has a
    # publisher
    readers = 3 if graph else 1
    while time.monotonic() < deadline:
        ex.spin_once(timeout_sec=0.05)
        if (p_first.get_subscription_count() >= readers
                and (shape != "ring4" or all(p.get_subscription_count() for p in p_imu))
                and all(s.get_publisher_count() > 0 for s in subs)
                and node.count_subscribers(topics.agent_command(n)) >= (2 if graph else 1)):
            break
    time.sleep(1.0)           # let discovery of every reader settle (recorder, reliable)
    st["t0"] = time.perf_counter()
    publish(0)
    while not st["done"]:
        ex.spin_once(timeout_sec=0.5)
        if time.perf_counter() - st["t0"] > 600:
            break
    wall = st["t1"] - st["t0"]
    res = {"agents": n, "steps": steps, "rate_hz": rate_hz, "wall_s": wall,
           "real_time_factor": steps / rate_hz / wall if wall > 0 else None}
    if out is not None:
        out.write_text(json.dumps(res))
    time.sleep(0.3)   # let the recorder get the last messages


def run_floor(n: int, steps: int, rate_hz: float, domain_id: int, workdir: Path,
              sampler=None, placement: dict | None = None, shape: str = "graph") -> dict:
    """Start the processes of ``shape`` (5 for the floor), run ``steps`` lockstep steps, return
    the sim's result plus the recorder's counts (graph shape). ``placement``: {role:
    coquad_bringup.scheduling.Placement}, as the launcher gives the graph's nodes of the same
    names (``--priority``, ``--cpus``). The processes are started and stopped as the launcher
    does its nodes (coquad_bringup.supervisor: they die with this process; SIGINT, recorder
    last, then SIGTERM, SIGKILL)."""
    from coquad_bringup.supervisor import Child, stop_children
    placement = placement or {}
    workdir.mkdir(parents=True, exist_ok=True)
    env = common.env_for(domain_id)
    children = []
    try:
        for role in SHAPES[shape]:
            out = workdir / f"{role}.json"
            out.unlink(missing_ok=True)
            children.append(Child(
                role, [sys.executable, __file__, "--role", role, "--agents", str(n), "--steps",
                       str(steps), "--rate", str(rate_hz), "--out", str(out), "--shape", shape],
                env, workdir / f"{role}.log", placement.get(role)))
        if sampler is not None:
            sampler.pids.update({c.name: c.proc.pid for c in children})
        children[0].proc.wait(timeout=900)          # the sim
    finally:
        stop_children(children, common.say)
    res = json.loads((workdir / "sim.json").read_text())
    rec = workdir / "recorder.json"
    res["record_counts"] = json.loads(rec.read_text()) if rec.exists() else None
    return res


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--role", choices=ROLES)
    ap.add_argument("--agents", type=int, default=2)
    ap.add_argument("--steps", type=int, default=5000)
    ap.add_argument("--rate", type=float, default=common.RATE_HZ)
    ap.add_argument("--out", type=Path)
    ap.add_argument("--domain-id", type=int, default=121)
    ap.add_argument("--repeat", type=int, default=1)
    ap.add_argument("--shape", choices=tuple(SHAPES), default="graph")
    a = ap.parse_args()
    if a.role:
        role_main(a.role, a.agents, a.steps, a.rate, a.out, a.shape)
        return
    for _ in range(a.repeat):
        r = run_floor(a.agents, a.steps, a.rate, a.domain_id, Path(f"/tmp/floor{a.domain_id}"),
                      shape=a.shape)
        print(json.dumps(r), flush=True)


if __name__ == "__main__":
    main()
