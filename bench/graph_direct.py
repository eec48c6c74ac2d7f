#!/usr/bin/env python3
"""The lockstep graph without the launcher's monitor: same nodes, commands and parameters.

``scripts/coquad_launch.py`` watches the flight through a node that reads the newest
``coquad/state`` and ``coquad/position_reference`` every 0.1 s: on 2 cores, a process that
competes with the graph (``graph_rtf.py`` measures its CPU). This script starts the same node
processes with the launcher's own ``node_command``, ``write_overrides`` and scheduling
(``--priority``, ``--cpus``), with ``sim:autostart=true`` instead of the start
service, and subscribes to nothing. The RTF is the sim's: simulated duration over the wall
time between its ``start:`` and ``finished:`` log lines (rcutils stamps them with the wall
clock). Then it stops the nodes (recorder last) and checks the record as graph_rtf.py does.

    python bench/graph_direct.py --agents 2 --duration 20 --domain-id 164
"""

from __future__ import annotations

import argparse
import json
import os
from pathlib import Path
import re
import signal
import subprocess
import sys
import time

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "scripts"))
sys.path.insert(0, str(Path(__file__).resolve().parent))
import coquad_launch  # noqa: E402
import procstat  # noqa: E402

NODES = ("sim", "allocator", "controller", "guidance", "recorder")
_STAMP = re.compile(r"\[(\d+\.\d+)\] \[sim\]: (start|finished)")


def run_direct(n: int, duration_s: float, domain_id: int, out: Path, extra=(),
               timeout_s: float = 600.0) -> dict:
    out.mkdir(parents=True, exist_ok=True)
    args = coquad_launch.parse_args(["--duration", str(duration_s), "--agents", str(n),
                                     "--out", str(out), "--set", "sim:autostart=true",
                                     *extra])
    overrides = out / "launch_params.yaml"
    coquad_launch.write_overrides(args, overrides)
    env = dict(os.environ, ROS_DOMAIN_ID=str(domain_id), PYTHONUNBUFFERED="1")
    env.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    (out / "record_counts.json").unlink(missing_ok=True)
    logs = {name: out / f"{name}.log" for name in NODES}
    sampler = procstat.Sampler(0.2).start()
    procs = {}
    for name in NODES:
        procs[name] = subprocess.Popen(
            coquad_launch.node_command(name, args, overrides, out), env=env,
            stdout=open(logs[name], "wb"), stderr=subprocess.STDOUT,
            preexec_fn=args.placement[name].apply)
        sampler.pids[name] = procs[name].pid
    stamps: dict[str, float] = {}
    deadline = time.monotonic() + timeout_s
    try:
        while "finished" not in stamps and time.monotonic() < deadline:
            time.sleep(0.2)
            for t, what in _STAMP.findall(logs["sim"].read_text(errors="replace")):
                if what not in stamps:
                    stamps[what] = float(t)
                    sampler.mark("start" if what == "start" else "end")
            if any(p.poll() is not None for p in procs.values()):
                break
        time.sleep(3.0)   # the sim has stopped stepping: the recorder catches up (it lags)
    finally:
        for group in ([p for k, p in procs.items() if k != "recorder"], [procs["recorder"]]):
            for p in group:
                if p.poll() is None:
                    p.send_signal(signal.SIGINT)
            for p in group:
                try:
                    p.wait(timeout=15)
                except subprocess.TimeoutExpired:
                    p.kill()
        sampler.stop()
    if "start" not in stamps or "finished" not in stamps:
        raise RuntimeError(f"the sim did not start and finish; see {logs['sim']}")
    steps = round(duration_s * 250.0)
    counts = json.loads((out / "record_counts.json").read_text())
    marks = sampler.marks
    cpu = {k: (marks["end"][k] - marks["start"][k]) / steps * 1e3
           for k in marks.get("end", {}) if k in marks.get("start", {})}
    return {"rtf": duration_s / (stamps["finished"] - stamps["start"]), "counts": counts,
            "cpu_ms_per_step": cpu, "rss_mib": dict(sampler.rss)}


def main() -> None:
    import graph_rtf
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--agents", type=int, default=2)
    ap.add_argument("--duration", type=float, default=20.0)
    ap.add_argument("--domain-id", type=int, default=164)
    ap.add_argument("--out", type=Path, default=Path("/tmp/bench-graph-direct"))
    a = ap.parse_args()
    r = run_direct(a.agents, a.duration, a.domain_id, a.out)
    ok, why = graph_rtf.lossless(r["counts"], round(a.duration * 250.0), a.agents)
    print(json.dumps({"rtf": r["rtf"], "record": why, "cpu_ms_per_step": r["cpu_ms_per_step"]}))


if __name__ == "__main__":
    main()
