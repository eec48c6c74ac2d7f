#!/usr/bin/env python3
"""Publish and take of the chain's contract messages: rclpy's message objects against their
CDR bytes (``coquad_ros.wire``, through ``coquad_ros.conversions``), in one process.

For the state, the system command and an agent command, each as its node fills or reads it:

- publish: fill the reused message and ``publish`` it (rclpy converts it to C and
  serializes), against ``writer.pack`` and ``publish`` of the bytes; a topic of its own with
  no reader (the conversion and the DDS write, no delivery);
- take: ``take_message`` of a deserializing subscription and the node's conversion to
  floats, against a raw subscription's ``take_message`` and ``read_*``; the samples are
  waited for before the clock starts;
- serialize / deserialize alone (``rclpy.serialization``) against ``pack`` / ``read``.

Thread CPU time (``time.thread_time_ns``: the DDS threads are not counted), ``--count``
messages per round, ``--rounds`` rounds alternating the two forms; the median of the rounds'
means and their spread.

    python bench/wire.py --count 2000 --rounds 7 --domain-id 166
"""

from __future__ import annotations

import argparse
import statistics
import time

import common
import rclpy
from rclpy.context import Context
from rclpy.serialization import deserialize_message, serialize_message

from coquad_interfaces.msg import AgentCommand, SystemCommand, SystemState
from coquad_ros import conversions as cv
from coquad_ros.qos import CONTROL, keep_last

X = [0.1 * i - 0.7 for i in range(15)]
U = [20.5, 0.01, -0.02, 0.003]


def _cases():
    """name -> (message class, its filled message, the writer's bytes, fill+publish input,
    object reader, bytes reader)."""
    s, c, a = cv.new_state(), cv.new_system_command(), cv.new_agent_command(1)
    ws, wc, wa = cv.state_writer(), cv.system_command_writer(), cv.agent_command_writer(1)
    for m in (s, c, a):
        m.header.stamp.sec, m.header.stamp.nanosec, m.step = 12, 345_000_000, 3000
    return {
        "state": (SystemState, lambda: cv.fill_state(s, X),
                  lambda: ws.pack(12, 345_000_000, 3000, *X),
                  cv.state_to_list, cv.read_state),
        "system command": (SystemCommand, lambda: cv.fill_system_command(c, U),
                           lambda: wc.pack(12, 345_000_000, 3000, *U),
                           lambda m: (m.step, m.thrust_n, *m.moment_frd_nm),
                           cv.read_system_command),
        "agent command": (AgentCommand, lambda: cv.fill_agent_command(a, U, False),
                          lambda: wa.pack(12, 345_000_000, 3000, *U, False),
                          lambda m: (m.step, m.thrust_n, m.moment_x_nm, m.moment_y_nm,
                                     m.moment_z_nm),
                          cv.read_agent_command),
    }


def _per_op_us(fn, count: int) -> float:
    t0 = time.thread_time_ns()
    for _ in range(count):
        fn()
    return (time.thread_time_ns() - t0) / count / 1e3


def _take_all(sub, count: int, convert) -> float:
    """us per take + conversion of ``count`` samples waiting in ``sub``."""
    h, cls, raw = sub.handle, sub.msg_type, sub.raw
    t0 = time.thread_time_ns()
    n = 0
    while (taken := h.take_message(cls, raw)) is not None:
        convert(taken[0])
        n += 1
    dt = time.thread_time_ns() - t0
    if n != count:
        raise RuntimeError(f"took {n} of {count} samples")
    return dt / n / 1e3


def _wait_matched(subs) -> None:
    """Until each subscription has matched the writer."""
    end = time.monotonic() + 10.0
    while not all(s.get_publisher_count() for s in subs):
        if time.monotonic() > end:
            raise RuntimeError("the bench's reader did not match its writer")
        time.sleep(0.05)


def _measure(node, cls, fill, pack, to_floats, read, count: int, rounds: int, qos
             ) -> dict[str, list[float]]:
    """us per operation of each path, one value a round."""
    lone = node.create_publisher(cls, f"bench/{cls.__name__}/lone", qos)
    pub = node.create_publisher(cls, f"bench/{cls.__name__}", qos)
    subs = [node.create_subscription(cls, f"bench/{cls.__name__}", lambda _m: None, qos,
                                     raw=raw) for raw in (False, True)]
    msg, data = fill(), pack()
    _wait_matched(subs)
    got: dict[str, list[float]] = {k: [] for k in (
        "publish object", "publish bytes", "take object", "take bytes",
        "serialize", "pack", "deserialize", "read")}
    for _ in range(rounds):
        got["publish object"].append(_per_op_us(lambda: lone.publish(fill()), count))
        got["publish bytes"].append(_per_op_us(lambda: lone.publish(pack()), count))
        for _i in range(count):
            pub.publish(data)
        time.sleep(0.5)     # a bench, not a test: every sample in both readers' queues
        got["take object"].append(_take_all(subs[0], count, to_floats))
        got["take bytes"].append(_take_all(subs[1], count, read))
        got["serialize"].append(_per_op_us(lambda: serialize_message(msg), count))
        got["pack"].append(_per_op_us(pack, count))
        got["deserialize"].append(_per_op_us(lambda: deserialize_message(data, cls), count))
        got["read"].append(_per_op_us(lambda: read(data), count))
    for s in subs:
        node.destroy_subscription(s)
    return got


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--count", type=int, default=2000)
    ap.add_argument("--rounds", type=int, default=7)
    ap.add_argument("--domain-id", type=int, default=166)
    a = ap.parse_args()
    ctx = Context()
    rclpy.init(context=ctx, domain_id=a.domain_id)
    node = rclpy.create_node("wire_bench", context=ctx)
    deep = keep_last(a.count, CONTROL.reliability, CONTROL.durability)
    rows = []
    for name, case in _cases().items():
        got = _measure(node, *case, a.count, a.rounds, deep)
        for obj, raw in (("publish object", "publish bytes"), ("take object", "take bytes"),
                         ("serialize", "pack"), ("deserialize", "read")):
            mo, mr = statistics.median(got[obj]), statistics.median(got[raw])
            rows.append([name, obj, f"{mo:.2f} ({min(got[obj]):.2f}-{max(got[obj]):.2f})",
                         raw, f"{mr:.2f} ({min(got[raw]):.2f}-{max(got[raw]):.2f})",
                         f"{mo - mr:.2f}"])
    print(f"thread CPU per operation, us: median of {a.rounds} rounds (min-max), "
          f"{a.count} messages a round")
    common.table(["message", "object path", "us", "bytes path", "us", "saved"], rows,
                 align="llrlrr")
    node.destroy_node()
    rclpy.shutdown(context=ctx)


if __name__ == "__main__":
    main()
