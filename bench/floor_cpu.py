#!/usr/bin/env python3
"""CPU time per step of each floor process (bench/floor.py), to set beside the graph's;
``--shape ring`` (or ``ring4``): of the bare ring's processes, the graph's reference.

The floor's processes are sampled from /proc for their whole life; the start-up CPU (imports,
discovery) is measured by a run of ``--short`` steps and subtracted, so the numbers are per
lockstep step of the relay chain.

    python bench/floor_cpu.py --agents 2 --steps 10000 --domain-id 168 [--shape ring]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import common
import floor


def total_cpu(n: int, steps: int, domain_id: int, out: Path, shape: str
              ) -> tuple[dict, float]:
    s = common.Sampler(0.1).start()
    res = floor.run_floor(n, steps, common.RATE_HZ, domain_id, out, sampler=s, shape=shape)
    s.stop()
    return dict(s.cpu), res["real_time_factor"]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--agents", type=int, default=2)
    ap.add_argument("--steps", type=int, default=10000)
    ap.add_argument("--short", type=int, default=250)
    ap.add_argument("--domain-id", type=int, default=168)
    ap.add_argument("--shape", choices=tuple(floor.SHAPES), default="graph")
    a = ap.parse_args()
    out = Path("/tmp/bench-floor-cpu")
    short, _ = total_cpu(a.agents, a.short, a.domain_id, out, a.shape)
    full, rtf = total_cpu(a.agents, a.steps, a.domain_id, out, a.shape)
    per = common.cpu_ms_per_step(short, full, a.steps - a.short)
    label = "floor" if a.shape == "graph" else a.shape
    print(f"{label} CPU per step, ms, N = {a.agents}, {a.steps} steps (RTF {rtf:.2f}), "
          f"start-up ({a.short} steps) subtracted")
    common.table([*per, "total"], [common.totalled(per, per, ".3f")])


if __name__ == "__main__":
    main()
