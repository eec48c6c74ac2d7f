#!/usr/bin/env python3
"""How often this machine takes a CPU away from a process that never sleeps: the floor under
every real-time number of docs/performance.md. Not a test.

One busy loop per CPU, pinned, reads the monotonic clock back to back for ``--seconds``; a
gap between two reads longer than ``GAP_US`` is time the loop did not run (an interrupt, the
kernel, or, in a virtual machine, the hypervisor running something else). ``/proc/stat``'s
steal column, where the hypervisor reports it, says how much of that was the host's
(``coquad_sim.host_steal``; docs/performance.md, "Real time", has what this host does). A
control chain that must answer within a period misses it whenever such a gap on its CPU
outlasts the slack it had, so the rate of gaps longer than a period bounds the missed
periods from below whatever the graph does (cyclictest and hwlatdetect measure the same
thing; this needs neither).

    python bench/host_jitter.py --seconds 10 [--cpus 0 1]
"""

from __future__ import annotations

import argparse
import os
import time

import common

from coquad_sim.host_steal import read_steal_ms

GAP_US = 50
BOUNDS_US = (200, 1000, 2000, 4000)


def loop(cpu: int, seconds: float, conn) -> None:
    os.sched_setaffinity(0, {cpu})
    clock = time.perf_counter_ns
    threshold = GAP_US * 1000
    gaps = []
    last = clock()
    end = last + int(seconds * 1e9)
    while last < end:
        t = clock()
        if t - last > threshold:
            gaps.append(t - last)
        last = t
    conn.send(gaps)
    conn.close()


def measure(seconds: float, cpus: list[int]) -> list[list[int]]:
    """The gaps [ns] of one busy loop per CPU of ``cpus``, all at once (the graph's processes
    share the CPUs at once), for ``seconds``."""
    import multiprocessing as mp

    pipes, procs = [], []
    for cpu in cpus:
        parent, child = mp.Pipe(duplex=False)
        p = mp.Process(target=loop, args=(cpu, seconds, child))
        p.start()
        pipes.append(parent)
        procs.append(p)
    results = [pipe.recv() for pipe in pipes]
    for p in procs:
        p.join()
    return results


def lost_pct(gaps: list[int], seconds: float) -> float:
    """The share of wall time [%] the loop did not run."""
    return 100.0 * sum(gaps) / (seconds * 1e9)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seconds", type=float, default=10.0)
    ap.add_argument("--cpus", type=int, nargs="+", default=sorted(os.sched_getaffinity(0)))
    a = ap.parse_args()
    before = read_steal_ms()
    results = measure(a.seconds, a.cpus)
    after = read_steal_ms()
    print(f"gaps in a pinned busy loop, {a.seconds:g} s per CPU, all CPUs at once "
          f"(load average {os.getloadavg()[0]:.2f} after); per second of wall time")
    header = ["CPU", f"> {GAP_US} us", *(f"> {b / 1000:g} ms" for b in BOUNDS_US),
              "max [ms]", "time lost", "host steal [ms]"]
    rows = []
    for cpu, gaps in zip(a.cpus, results):
        per_s = [len(gaps) / a.seconds] + [sum(g > b * 1000 for g in gaps) / a.seconds
                                           for b in BOUNDS_US]
        rows.append([str(cpu), *(f"{v:.1f}" for v in per_s),
                     f"{max(gaps, default=0) / 1e6:.2f}",
                     f"{lost_pct(gaps, a.seconds):.2f} %",
                     f"{after[cpu] - before[cpu]:.0f}" if cpu in after else "-"])
    common.table(header, rows)
    print("a chain pinned to one CPU at R Hz misses at least (gaps > 1/R per second) / R of "
          "its periods")


if __name__ == "__main__":
    main()
