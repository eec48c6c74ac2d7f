#!/usr/bin/env python3
"""Peak resident memory (VmHWM from /proc) of every node of the graph during a lockstep run.

    python bench/memory.py --agents 2 8 --duration 20 --domain-id 128
"""

from __future__ import annotations

import argparse
from pathlib import Path
import sys

sys.path.insert(0, str(Path(__file__).resolve().parent))
import procstat  # noqa: E402

NODES = ("sim", "guidance", "controller", "allocator", "recorder")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--agents", type=int, nargs="+", default=[2, 8])
    ap.add_argument("--duration", type=float, default=20.0)
    ap.add_argument("--domain-id", type=int, default=128)
    ap.add_argument("--out", type=Path, default=Path("/tmp/bench-memory"))
    a = ap.parse_args()
    rows = {}
    for n in a.agents:
        s = procstat.Sampler(0.1).start()
        procstat.run_launcher(["--duration", str(a.duration), "--agents", str(n), "--out",
                               str(a.out / str(n)), "--domain-id", str(a.domain_id),
                               "--quiet", "--no-report"], s)
        s.stop()
        rows[n] = s.rss
    print(f"\npeak RSS per node [MiB] (VmHWM), lockstep set-point, {a.duration:g} s")
    print("| agents | " + " | ".join(NODES) + " | total |")
    print("|---:|" + "---:|" * (len(NODES) + 1))
    for n, r in rows.items():
        print(f"| {n} | " + " | ".join(f"{r.get(k, float('nan')):.1f}" for k in NODES)
              + f" | {sum(r.get(k, 0.0) for k in NODES):.1f} |")


if __name__ == "__main__":
    main()
