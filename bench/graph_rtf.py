#!/usr/bin/env python3
"""Lockstep RTF of the full coquad graph vs the bare ring and the transport floor
(bench/floor.py), N agents.

For each N, alternates ring, floor and graph runs (same machine, same minute: the machine is
shared and noisy), ``--repeat`` times each, and prints medians, the ratios graph/ring (the
reference: the least a process-per-node lockstep loop pays) and graph/floor (of medians
and the median of the paired ratios), the per-node CPU per step and the lossless check of the
flight record (every per-step topic recorded once per step). ``--sensing`` (not ideal) flies
the graph with the estimator and compares it with the four-process ring. ``--direct`` adds, in
each round, the same graph started without the launcher's monitor (bench/graph_direct.py).

    python bench/graph_rtf.py --agents 2 4 8 --repeat 3 --duration 20 --domain-id 122
    python bench/graph_rtf.py --agents 2 --sensing mocap
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path
import statistics

import common
import floor
import graph_direct

from coquad_bringup import placement as placements
from coquad_ros.graph import SENSING_PROFILES


def run_graph(n: int, duration_s: float, domain_id: int, out: Path, extra=(),
              rate_hz: float = common.RATE_HZ) -> dict:
    s = common.Sampler(0.2).start()
    rc, log = common.fly(n, duration_s, out, domain_id, extra, s)
    s.stop()
    run = json.loads((out / "run.json").read_text())
    counts = json.loads((out / "record_counts.json").read_text())
    steps = common.steps_of(duration_s, rate_hz)
    ok, why = common.lossless(counts, steps, n)
    return {"rc": rc, "rtf": run["real_time_factor"], "lossless": ok, "loss": why,
            "cpu_ms_per_step": s.cpu_ms_per_step(steps),
            "steady_cpu_ms_per_step": s.steady_cpu_ms_per_step(duration_s, rate_hz),
            "rss_mib": dict(s.rss)}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--agents", type=int, nargs="+", default=[2, 4, 8])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--duration", type=float, default=20.0)
    ap.add_argument("--rate", type=float, default=common.RATE_HZ,
                    help="control rate [Hz] of the graph, the ring and the floor")
    ap.add_argument("--domain-id", type=int, default=122)
    ap.add_argument("--out", type=Path, default=Path("/tmp/bench-graph"))
    ap.add_argument("--json", type=Path, help="write the results here")
    ap.add_argument("--set", action="append", default=[], help="passed to the launcher")
    ap.add_argument("--priority", action="append", default=[], metavar="NODE=SPEC",
                    help="passed to the launcher (see its --help); the floor's process of "
                         "the same role gets the same")
    ap.add_argument("--cpus", action="append", default=[], metavar="NODE=LIST",
                    help="passed to the launcher; the floor's process of the same role gets "
                         "the same")
    ap.add_argument("--floor-scheduling", choices=("same", "default"), default="same",
                    help="'default': the floor's processes keep the OS default scheduling")
    ap.add_argument("--direct", action="store_true",
                    help="also run the graph without the launcher's monitor")
    ap.add_argument("--sensing", choices=SENSING_PROFILES, default="ideal",
                    help="the graph's --sensing; not ideal: the reference is the 4-process ring")
    a = ap.parse_args()
    if not (math.isfinite(a.rate) and a.rate > 0):
        ap.error(f"--rate {a.rate:g}: must be a finite rate > 0 [Hz]")
    extra = (["--set", f"**:control_rate_hz={a.rate!r}"] + common.forward("--set", a.set)
             + common.forward("--priority", a.priority)
             + common.forward("--cpus", a.cpus) + ["--sensing", a.sensing])
    ring_shape = "ring" if a.sensing == "ideal" else "ring4"
    from coquad_ros.graph import NODE_NAMES
    placement = placements.parse_placements(a.priority, a.cpus, NODE_NAMES)
    floor_placement = placement if a.floor_scheduling == "same" else {}
    print(common.scheduling_line(placement) + f" (floor: {a.floor_scheduling})", flush=True)
    steps = common.steps_of(a.duration, a.rate)
    results = {}
    for n in a.agents:
        fl, gr, ratios, cpus, loss, dr, dcpus, dloss = [], [], [], [], [], [], [], []
        steady = []
        rings, ring_ratios = [], []
        for r in range(a.repeat):
            ring = floor.run_floor(n, steps, a.rate, a.domain_id + 3,
                                   a.out / f"ring{n}", placement=floor_placement,
                                   shape=ring_shape)["real_time_factor"]
            f = floor.run_floor(n, steps, a.rate, a.domain_id + 1, a.out / f"floor{n}",
                                placement=floor_placement)
            g = run_graph(n, a.duration, a.domain_id, a.out / f"graph{n}", extra, a.rate)
            fl.append(f["real_time_factor"])
            gr.append(g["rtf"])
            ratios.append(g["rtf"] / f["real_time_factor"])
            rings.append(ring)
            ring_ratios.append(g["rtf"] / ring)
            cpus.append(g["cpu_ms_per_step"])
            steady.append(g["steady_cpu_ms_per_step"])
            loss.append(g["loss"])
            line = (f"  N={n} run {r + 1}: {ring_shape} RTF {ring:.2f}  floor RTF {fl[-1]:.2f}  "
                    f"graph RTF {gr[-1]:.2f}  graph/{ring_shape} {ring_ratios[-1]:.2f}  "
                    f"graph/floor {ratios[-1]:.2f}  record {g['loss']}")
            if a.direct:
                d = graph_direct.run_direct(n, a.duration, a.domain_id + 2,
                                            a.out / f"direct{n}", extra, rate_hz=a.rate)
                ok, why = common.lossless(d["counts"], steps, n)
                dr.append(d["rtf"] / f["real_time_factor"])
                dcpus.append(d["cpu_ms_per_step"])
                dloss.append(why)
                line += f"  | no monitor: RTF {d['rtf']:.2f} ratio {dr[-1]:.2f} record {why}"
            print(line, flush=True)
        cpu = {k: statistics.median(c[k] for c in cpus) for k in cpus[0]}
        steady = [c for c in steady if c]
        steady_cpu = {k: statistics.median(c[k] for c in steady) for k in steady[0]} \
            if steady else {}
        results[n] = {"ring_shape": ring_shape, "ring_rtf": statistics.median(rings),
                      "ring_runs": rings,
                      "median_paired_ring_ratio": statistics.median(ring_ratios),
                      "floor_rtf": statistics.median(fl), "graph_rtf": statistics.median(gr),
                      "ratio_of_medians": statistics.median(gr) / statistics.median(fl),
                      "median_paired_ratio": statistics.median(ratios),
                      "floor_runs": fl, "graph_runs": gr, "cpu_ms_per_step": cpu,
                      "steady_cpu_ms_per_step": steady_cpu, "steady_runs": len(steady),
                      "lossless": all(x == "ok" for x in loss), "loss": loss}
        if a.direct:
            results[n]["direct_median_paired_ratio"] = statistics.median(dr)
            results[n]["direct_ratios"] = dr
            results[n]["direct_loss"] = dloss
            results[n]["direct_cpu_ms_per_step"] = {
                k: statistics.median(c[k] for c in dcpus) for k in dcpus[0]}
    print(f"\nlockstep RTF, set-point mission, {a.duration:g} s at {a.rate:g} Hz, sensing "
          f"{a.sensing}, median of {a.repeat} alternating runs")
    common.table(["agents", f"{ring_shape} RTF", "floor RTF", "graph RTF",
                  f"graph/{ring_shape} (median paired)", "graph/floor (median paired)",
                  "no monitor: graph/floor", "lossless"],
                 [[str(n), f"{r['ring_rtf']:.2f}", f"{r['floor_rtf']:.2f}",
                   f"{r['graph_rtf']:.2f}", f"{r['median_paired_ring_ratio']:.2f}",
                   f"{r['median_paired_ratio']:.2f}",
                   f"{r['direct_median_paired_ratio']:.2f}" if a.direct else "-",
                   "yes" if r["lossless"] else "NO"] for n, r in results.items()],
                 align="rrrrrrrc")
    if len(results) > 1:
        lo, hi = min(results), max(results)
        print(f"\nRTF({hi} agents) / RTF({lo} agents) = "
              f"{results[hi]['graph_rtf'] / results[lo]['graph_rtf']:.2f} (graph), "
              f"{results[hi]['floor_rtf'] / results[lo]['floor_rtf']:.2f} (floor)")
    print("\nCPU per step, ms (median), from the graph connected to the mission flown")
    names = list(next(iter(results.values()))["cpu_ms_per_step"])
    common.table(["agents", *names, "total"],
                 [[str(n), *common.totalled(r["cpu_ms_per_step"], names, ".3f")]
                  for n, r in results.items()])
    steady_rows = [[str(n), *common.totalled(r["steady_cpu_ms_per_step"], names, ".3f")]
                   for n, r in results.items() if r["steady_cpu_ms_per_step"]]
    print("\nCPU per step, ms (median), steady state: between the first and the last progress "
          "line in flight (a flight of at least 3 progress lines, 2 s of wall apart)")
    if steady_rows:
        common.table(["agents", *names, "total"], steady_rows)
    else:
        print("(no flight long enough: raise --duration)")
    if a.json:
        a.json.write_text(json.dumps(results, indent=1))


if __name__ == "__main__":
    main()
