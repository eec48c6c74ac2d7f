#!/usr/bin/env python3
"""Campaign throughput: the in-process runner against the bare cores, and workers.

1. Real-time factor at 250 Hz, one core, the set-point mission (TLQR), side by side in
   alternating rounds: the cores chained as ``bench/core.py`` chains them; the runner
   (``coquad_campaign.runner.Flight``) without a sink; the runner keeping the record
   (``record.Record``); a whole case (``case.fly``: parameters, flight, run directory,
   metrics, no run.mcap) and the same with run.mcap written.
2. A campaign of ``--cases`` cases (``--seconds`` each) with 1 and 2 local workers, and on Ray
   (``--ray``: 'local' starts a private instance, 'auto' joins ``ray start --head``): wall
   time and speed-up.

    python bench/campaign.py --seconds 10 --rounds 3 --cases 20 [--ray auto]
"""

from __future__ import annotations

import argparse
from pathlib import Path
import statistics
import tempfile
import time

import common
import core

RATE_HZ = common.RATE_HZ


def runner_rtf(seconds: float, sink: bool):
    from coquad_campaign.case import plan_of
    from coquad_campaign.record import Record
    from coquad_campaign.runner import Flight
    plan = plan_of(["--duration", str(seconds)])

    def run() -> float:
        f = Flight(plan.node_parameters)
        f.run(Record(f.model) if sink else None)
        return f.real_time_factor
    return run


def case_rtf(seconds: float, record: bool, tmp: Path):
    from coquad_campaign.case import fly

    def run() -> float:
        t0 = time.perf_counter()
        fly(["--duration", str(seconds)], tmp / f"case_{record}", record=record)
        return seconds / (time.perf_counter() - t0)
    return run


def campaign_wall(cases: int, seconds: float, tmp: Path, **how) -> float:
    from coquad_campaign import execute, spec
    camp = spec.from_dict({"base": {"duration_s": seconds},
                           "factors": {"controller": ["tlqr", "pd"],
                                       "sim:seed": list(range(cases // 2))}, "record": False})
    out = Path(tempfile.mkdtemp(dir=tmp))
    t0 = time.perf_counter()
    execute.run(camp.cases, out, record=False, say=lambda _s: None, **how)
    return time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seconds", type=float, default=10.0, help="simulated seconds per flight")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--cases", type=int, default=20)
    ap.add_argument("--ray", default=None, help="also on Ray: 'local' or 'auto' or ADDRESS")
    a = ap.parse_args()
    tmp = Path(tempfile.mkdtemp(prefix="coquad_bench_campaign_"))
    bare = core.coquad_runner(a.seconds)
    runs = {"cores chained (bench/core.py)": lambda: a.seconds / bare()[1],
            "runner, no sink": runner_rtf(a.seconds, False),
            "runner, record kept": runner_rtf(a.seconds, True),
            "case: flight + run dir + metrics": case_rtf(a.seconds, False, tmp),
            "case, run.mcap written too": case_rtf(a.seconds, True, tmp)}
    rtf = {k: [] for k in runs}
    for i in range(a.rounds):
        for name, run in runs.items():
            rtf[name].append(run())
        print(f"  round {i + 1}: " + "  ".join(f"{v[-1]:.1f}" for v in rtf.values()), flush=True)
    print(f"\none core, {a.seconds:g} s simulated at {RATE_HZ:g} Hz, median of {a.rounds} "
          "alternating rounds")
    base = statistics.median(rtf["cores chained (bench/core.py)"])
    common.table(["what", "RTF", "vs cores"],
                 [[k, f"{statistics.median(v):.1f}", f"{statistics.median(v) / base:.2f}"]
                  for k, v in rtf.items()], align="lrr")
    walls = {"local, 1 worker": campaign_wall(a.cases, a.seconds, tmp, workers=1),
             "local, 2 workers": campaign_wall(a.cases, a.seconds, tmp, workers=2)}
    if a.ray:
        import ray
        if a.ray == "local":
            ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
        walls["ray, 2 CPUs (warm-up run)"] = campaign_wall(a.cases, a.seconds, tmp, ray=a.ray)
        walls["ray, 2 CPUs"] = campaign_wall(a.cases, a.seconds, tmp, ray=a.ray)
    one = walls["local, 1 worker"]
    print(f"\ncampaign of {a.cases} cases x {a.seconds:g} s simulated (no run.mcap)")
    common.table(["execution", "wall [s]", "speed-up vs 1 worker"],
                 [[k, f"{w:.1f}", f"{one / w:.2f}"] for k, w in walls.items()], align="lrr")


if __name__ == "__main__":
    main()
