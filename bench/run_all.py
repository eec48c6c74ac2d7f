#!/usr/bin/env python3
"""Run every coquad benchmark and print its tables (``make bench``). Not a test.

Installs requirements-bench.txt (RotorPy, for bench/core.py) into the running venv if
rotorpy is missing. Each benchmark uses its own ROS domain id (--domain-base + offset).

    python bench/run_all.py [--quick] [--domain-base 120]

The real-time bench runs twice: at the launcher's default scheduling and with the real-time
set-up (SCHED_FIFO, the CPU latency request; skipped, and said so, where this process may not
grant them).
"""

from __future__ import annotations

import argparse
import importlib.util
from pathlib import Path
import subprocess
import sys

from coquad_bringup import cpu_latency, profiles
from coquad_bringup.scheduling import Placement, check_allowed

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
# the real-time set-up (docs/performance.md; the launcher's profile `realtime`, whose rate the
# bench's --rates replace): the critical path on SCHED_FIFO, idle CPUs polling; no node reads
# /clock, so no use_sim_time override is needed
_REALTIME = profiles.load("realtime").options
REALTIME_SETUP = ("--fifo", str(_REALTIME["fifo"]), "--cpu-latency", str(_REALTIME["cpu_latency"]))


def ensure_rotorpy() -> None:
    if importlib.util.find_spec("rotorpy") is None:
        print("installing requirements-bench.txt (rotorpy) into the venv", flush=True)
        subprocess.run([sys.executable, "-m", "pip", "install", "-q", "-r",
                        str(ROOT / "requirements-bench.txt")], check=True)


def run(script: str, *args: str) -> int:
    print(f"\n## {script} {' '.join(args)}\n", flush=True)
    return subprocess.run([sys.executable, str(HERE / script), *args]).returncode


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="shorter runs, one repeat")
    ap.add_argument("--domain-base", type=int, default=120)
    a = ap.parse_args()
    ensure_rotorpy()
    d = a.domain_base
    q = a.quick
    codes = [
        run("core.py", "--seconds", "4" if q else "10", "--rounds", "2" if q else "5"),
        run("graph_rtf.py", "--agents", "2", "4", "8", "--repeat", "1" if q else "3",
            "--duration", "10" if q else "20", "--domain-id", str(d + 2)),
        run("host_jitter.py", "--seconds", "5" if q else "10"),
        run("allocation.py", "--steps", "500" if q else "2000"),
        run("realtime.py", "--rates", "250", "500", "--duration", "15" if q else "60",
            "--domain-id", str(d + 7)),
    ]
    refused = check_allowed(Placement(fifo=_REALTIME["fifo"])) or cpu_latency.check_allowed()
    if refused:
        print(f"\n## realtime.py with the real-time set-up: skipped ({refused})\n", flush=True)
    else:
        codes.append(run("realtime.py", "--rates", "250", "500", "--duration",
                         "15" if q else "60", "--domain-id", str(d + 7), *REALTIME_SETUP))
    codes.append(run("memory.py", "--agents", "2", "8", "--duration", "10" if q else "20",
                     "--domain-id", str(d + 8)))
    return max(codes)


if __name__ == "__main__":
    sys.exit(main())
