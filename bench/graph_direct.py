#!/usr/bin/env python3
"""The lockstep graph without the launcher's monitor: same nodes, commands and parameters.

The launcher (``python -m coquad_bringup``) watches the flight through a node that reads the
newest ``coquad/state`` and ``coquad/position_reference`` every 0.1 s: on 2 cores, a process
that competes with the graph (``graph_rtf.py`` measures its CPU). This script starts the same
node processes with the launcher's own ``parse_args``, ``planning.plan``, ``node_command``
and ``Child`` (scheduling: ``--priority``, ``--cpus``), with ``sim:autostart=true`` instead of
the start service, and subscribes to nothing. The RTF is the sim's: simulated duration over
the wall time between its ``start:`` and ``finished:`` log lines (rcutils stamps them with the
wall clock). Then it stops the nodes as the launcher does (``stop_children``: recorder last)
and checks the record as graph_rtf.py does.

    python bench/graph_direct.py --agents 2 --duration 20 --domain-id 164
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
import re
import time

import common

from coquad_bringup import cli, planning, supervisor

_STAMP = re.compile(r"\[(\d+\.\d+)\] \[sim\]: (start|finished)")


def run_direct(n: int, duration_s: float, domain_id: int, out: Path, extra=(),
               timeout_s: float = 600.0, rate_hz: float = common.RATE_HZ) -> dict:
    out.mkdir(parents=True, exist_ok=True)
    args = cli.parse_args(["--duration", str(duration_s), "--agents", str(n), "--out", str(out),
                           "--set", "sim:autostart=true", *extra])
    params = out / "launch_params.yaml"
    plan = planning.plan(args)
    params.write_text(plan.overrides_yaml)
    env = common.env_for(domain_id)
    (out / "record_counts.json").unlink(missing_ok=True)
    sampler = common.Sampler(0.2).start()
    children = []
    stamps: dict[str, float] = {}
    try:
        for name in plan.nodes:         # the launcher's start order
            children.append(supervisor.Child(
                name, supervisor.node_command(name, args, params, out), env,
                out / f"{name}.log", plan.placement[name]))
            sampler.pids[name] = children[-1].proc.pid
        sim_log = next(c.log_path for c in children if c.name == "sim")
        deadline = time.monotonic() + timeout_s
        while "finished" not in stamps and time.monotonic() < deadline:
            time.sleep(0.2)
            for t, what in _STAMP.findall(sim_log.read_text(errors="replace")):
                if what not in stamps:
                    stamps[what] = float(t)
                    sampler.mark("start" if what == "start" else "end")
            if any(c.poll() is not None for c in children):
                break
        time.sleep(3.0)   # the sim has stopped stepping: the recorder catches up (it lags)
    finally:
        supervisor.stop_children(children, common.say)
        sampler.stop()
    if "start" not in stamps or "finished" not in stamps:
        raise RuntimeError(f"the sim did not start and finish; see {out / 'sim.log'}")
    counts = json.loads((out / "record_counts.json").read_text())
    return {"rtf": duration_s / (stamps["finished"] - stamps["start"]), "counts": counts,
            "cpu_ms_per_step": sampler.cpu_ms_per_step(common.steps_of(duration_s, rate_hz)),
            "rss_mib": dict(sampler.rss)}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--agents", type=int, default=2)
    ap.add_argument("--duration", type=float, default=20.0)
    ap.add_argument("--domain-id", type=int, default=164)
    ap.add_argument("--out", type=Path, default=Path("/tmp/bench-graph-direct"))
    a = ap.parse_args()
    r = run_direct(a.agents, a.duration, a.domain_id, a.out)
    ok, why = common.lossless(r["counts"], common.steps_of(a.duration), a.agents)
    print(json.dumps({"rtf": r["rtf"], "record": why, "cpu_ms_per_step": r["cpu_ms_per_step"]}))


if __name__ == "__main__":
    main()
