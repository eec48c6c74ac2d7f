#!/usr/bin/env python3
"""What one delivery costs: a writer process publishing the state's bytes at a fixed rate to
``--readers`` reader processes, each process's CPU per message and its threads' context
switches per message (the DDS event thread ``dds.ev``, the shared-memory listener
``dds.shm``, the Python thread), for each arm, alternating rounds:

- ``profile``: the graph's Fast DDS profile (``config/fastdds.xml``: writers acknowledge in
  batches, docs/decisions/0017-writer-acknowledgements.md) against the same profile without
  its default writer (Fast DDS's writer defaults: a heartbeat on every sample once the
  history is full, no nack suppression);
- ``reader``: how the reader takes: the EventsExecutor as the nodes spin it (``spin_once``),
  a 10 ms poll of ``take_message`` without an executor, or no take at all (the DDS receive
  alone).

    python bench/delivery.py --arm profile --readers 2 --rate 1000 --seconds 6 --rounds 3
"""

from __future__ import annotations

import argparse
import glob
import json
import os
from pathlib import Path
import re
import statistics
import subprocess
import sys
import tempfile
import time
import xml.etree.ElementTree as ET

import common

ARMS = {"profile": ("batched", "fast_dds_defaults"), "reader": ("spin_once", "poll", "none")}


def thread_switches(pid: int) -> dict[str, int]:
    """Context switches (voluntary + involuntary) of ``pid``'s threads by name, digits
    dropped (``dds.shm.7411`` -> ``dds.shm.N``)."""
    out: dict[str, int] = {}
    for task in glob.glob(f"/proc/{pid}/task/*"):
        try:
            name = re.sub(r"\d+", "N", Path(task, "comm").read_text().strip())
            n = sum(int(line.split()[1]) for line in Path(task, "status").read_text().splitlines()
                    if "ctxt_switches" in line)
        except OSError:
            continue
        out[name] = out.get(name, 0) + n
    return out


def writer(rate_hz: float, seconds: float) -> None:
    import rclpy
    from rclpy.node import Node

    from coquad_interfaces.msg import SystemState
    from coquad_ros import qos
    from coquad_ros.conversions import state_writer
    rclpy.init()
    node = Node("delivery_writer")
    pub = node.create_publisher(SystemState, "/delivery/state", qos.CONTROL)
    w, values = state_writer(), [0.1] * 15
    t0, k = time.monotonic(), 0
    while time.monotonic() - t0 < seconds:
        k += 1
        pub.publish(w.pack(k // 1000, k % 1000, k, *values))
        if (wait := t0 + k / rate_hz - time.monotonic()) > 0:
            time.sleep(wait)


def reader(how: str, seconds: float) -> None:
    import rclpy
    from rclpy.node import Node

    from coquad_interfaces.msg import SystemState
    from coquad_ros import qos
    from coquad_ros.executors import make_executor
    rclpy.init()
    node = Node("delivery_reader")
    taken = [0]
    sub = node.create_subscription(SystemState, "/delivery/state",
                                   lambda data: taken.__setitem__(0, taken[0] + 1),
                                   qos.CONTROL, raw=True)
    end = time.monotonic() + seconds
    if how == "spin_once":
        ex = make_executor()
        ex.add_node(node)
        while time.monotonic() < end:
            ex.spin_once(timeout_sec=0.1)
    elif how == "poll":
        while time.monotonic() < end:
            time.sleep(0.01)
            while True:
                with sub.handle:
                    if sub.handle.take_message(SystemState, True) is None:
                        break
                taken[0] += 1
    else:
        time.sleep(seconds)
    print(json.dumps({"taken": taken[0]}), flush=True)


def defaults_profile(directory: Path) -> Path:
    """The graph's profile without its default writer (Fast DDS's writer defaults), written
    into ``directory``."""
    from coquad_bringup import config
    tree = ET.parse(config.fastdds_profile_file())
    profiles = tree.getroot().find("{http://www.eprosima.com}profiles")
    for w in list(profiles):
        if w.get("is_default_profile") == "true" and w.tag.endswith("data_writer"):
            profiles.remove(w)
    path = directory / "fastdds_writer_defaults.xml"
    tree.write(path)
    return path


def run(arm: str, readers: int, rate_hz: float, seconds: float, profile: Path,
        warm_s: float = 3.0) -> dict:
    """One run of ``arm`` with the Fast DDS profile file ``profile``."""
    env = dict(os.environ, FASTDDS_DEFAULT_PROFILES_FILE=str(profile))
    how = arm if arm in ARMS["reader"] else "spin_once"
    me = [sys.executable, __file__]
    rs = [subprocess.Popen(me + ["--role", "reader", "--how", how,
                                 "--seconds", str(seconds + warm_s + 4)],
                           stdout=subprocess.PIPE, env=env, text=True) for _ in range(readers)]
    time.sleep(2.0)
    w = subprocess.Popen(me + ["--role", "writer", "--rate", str(rate_hz),
                               "--seconds", str(seconds + warm_s + 1)], env=env)
    procs = [w, *rs]
    time.sleep(warm_s)
    c0, s0 = [common.cpu_s(p.pid) for p in procs], [thread_switches(p.pid) for p in procs]
    time.sleep(seconds)
    c1, s1 = [common.cpu_s(p.pid) for p in procs], [thread_switches(p.pid) for p in procs]
    w.wait()
    taken = [json.loads(p.communicate()[0])["taken"] for p in rs]
    n = rate_hz * seconds

    def switches(i: int) -> dict[str, float]:
        return {k: (s1[i].get(k, v) - v) / n for k, v in s0[i].items()}
    return {"us": [1e6 * (b - a) / n for a, b in zip(c0, c1)],
            "switches": [switches(i) for i in range(len(procs))], "taken": taken}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--role", choices=("writer", "reader"), help=argparse.SUPPRESS)
    ap.add_argument("--how", default="spin_once", help=argparse.SUPPRESS)
    ap.add_argument("--arm", choices=tuple(ARMS), default="profile")
    ap.add_argument("--readers", type=int, default=2)
    ap.add_argument("--rate", type=float, default=1000.0, help="messages per second [Hz]")
    ap.add_argument("--seconds", type=float, default=6.0, help="measured window per run [s]")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--domain-id", type=int, default=118)
    a = ap.parse_args()
    if a.readers < 1 or a.rounds < 1 or a.rate <= 0.0 or a.seconds <= 0.0:
        ap.error("--readers and --rounds must be at least 1, --rate and --seconds positive")
    if a.role == "writer":
        return writer(a.rate, a.seconds)
    if a.role == "reader":
        return reader(a.how, a.seconds)
    os.environ["ROS_DOMAIN_ID"] = str(a.domain_id)
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    from coquad_bringup import config
    scratch = tempfile.TemporaryDirectory()
    defaults = defaults_profile(Path(scratch.name))
    results: dict[str, list[dict]] = {arm: [] for arm in ARMS[a.arm]}
    for r in range(a.rounds):
        for arm in (ARMS[a.arm] if r % 2 == 0 else ARMS[a.arm][::-1]):
            profile = defaults if arm == "fast_dds_defaults" else config.fastdds_profile_file()
            res = run(arm, a.readers, a.rate, a.seconds, profile)
            results[arm].append(res)
            print(f"  round {r + 1} {arm}: writer {res['us'][0]:.1f} us, readers "
                  + ", ".join(f"{u:.1f}" for u in res["us"][1:]) + " us a message", flush=True)
    print(f"\n{a.readers} readers, {a.rate:g} messages/s, {a.seconds:g} s a run, median of "
          f"{a.rounds} alternating rounds; CPU per message [us], context switches per message")

    def med(arm: str, f) -> str:
        return f"{statistics.median(f(x) for x in results[arm]):.2f}"
    rows = []
    for arm in ARMS[a.arm]:
        rows.append([arm, med(arm, lambda x: x["us"][0]),
                     med(arm, lambda x: statistics.mean(x["us"][1:])),
                     med(arm, lambda x: x["switches"][0].get("dds.ev.N", 0.0)),
                     med(arm, lambda x: x["switches"][0].get("dds.shm.N", 0.0)),
                     med(arm, lambda x: statistics.mean(s.get("dds.ev.N", 0.0)
                                                        for s in x["switches"][1:])),
                     med(arm, lambda x: statistics.mean(s.get("dds.shm.N", 0.0)
                                                        for s in x["switches"][1:])),
                     med(arm, lambda x: statistics.mean(s.get("python", 0.0)
                                                        for s in x["switches"][1:]))])
    common.table(["arm", "writer CPU", "reader CPU", "writer dds.ev", "writer dds.shm",
                  "reader dds.ev", "reader dds.shm", "reader Python thread"], rows, "lrrrrrrr")


if __name__ == "__main__":
    main()
