#!/usr/bin/env python3
"""Real-time mode: state-to-last-command latency and missed control periods, 250 and 500 Hz.

Flies the set-point mission with ``--mode realtime`` for ``--duration`` seconds per rate and
reads the sim's own counters on ``/diagnostics`` (its last status): the latency from each
state's publish to the moment every agent had answered it (``answer_p50_ms``,
``answer_p99_ms``, ``answer_max_ms``, on the sim's monotonic clock); the periods it missed: at
a tick, an agent is *missing* when no command answering the state just integrated from has
arrived (``agent_j.missing``), *late* when it answers an older step; and its step timer's
ticks that never came (``ticks_skipped``: the sim itself stalled past a period, the plant fell
behind the wall clock by as many steps), as a share of the wall clock's periods (steps +
skipped); the controller's references that came too late for their state
(``stale_references``). Before each rate, ``--host-seconds`` of ``host_jitter``'s pinned busy
loops say what each CPU lost to the host just then: the targets of docs/performance.md hold
on a host losing less than 1 %; and ``/proc/stat``'s steal over the launch, start to exit,
what the host took while the graph ran (a pause of the whole VM shows as skipped periods).

``--probe`` adds a node in this process (same domain, CONTROL QoS) that stamps, on its own
clock, the arrival of ``coquad/state`` step k and of the last ``agent_j/cmd`` answering step
k, a cross-check of the sim's latency from outside, and says where the steps answered later
than a period fall; it adds a reader to each of those topics (one delivery more for the sim
and the allocator a step, on the chain).

    python bench/realtime.py --rates 250 500 --duration 60 --domain-id 127
    python bench/realtime.py --rates 500 --duration 15 --domain-id 127 --fifo 50 --cpu-latency 0
"""

from __future__ import annotations

import argparse
import json
import math
import os
from pathlib import Path
import statistics
import threading
import time

import common
import host_jitter

from coquad_bringup import placement as placements
from coquad_sim.host_steal import read_steal_ms


class Probe:
    """A node in this process on rclpy's default context (this process has no other), spun
    in a thread on the executor every coquad node spins."""

    def __init__(self, n_agents: int, domain_id: int, chain: bool) -> None:
        from diagnostic_msgs.msg import DiagnosticArray
        import rclpy

        from coquad_interfaces.msg import AgentCommand, SystemState
        from coquad_ros import qos, topics
        from coquad_ros.node_main import make_executor

        rclpy.init(domain_id=domain_id)
        self.node = rclpy.create_node("bench_probe")
        self.ctx = self.node.context
        self.n = n_agents
        self.t_state: dict[int, float] = {}
        self.count: dict[int, int] = {}
        self.latency_s: list[float] = []
        self.over_steps: list[int] = []          # steps answered later than ``period_s``
        self.period_s = float("inf")
        self.sim_diag: dict[str, str] = {}
        self.controller_diag: dict[str, str] = {}
        if chain:
            self.node.create_subscription(SystemState, topics.STATE, self._on_state,
                                          qos.CONTROL)
            for j in range(n_agents):
                self.node.create_subscription(AgentCommand, topics.agent_command(j + 1),
                                              self._on_cmd, qos.CONTROL)
        self.node.create_subscription(DiagnosticArray, topics.DIAGNOSTICS, self._on_diag,
                                      qos.TELEMETRY)
        self.ex = make_executor()
        self.ex.add_node(self.node)
        self._stop = False
        self.thread = threading.Thread(target=self._spin, daemon=True)
        self.thread.start()

    def _spin(self) -> None:
        while not self._stop and self.ctx.ok():
            self.ex.spin_once(timeout_sec=0.1)

    def _on_state(self, msg) -> None:
        k = msg.step
        self.t_state[k] = time.monotonic()
        self.count[k] = 0
        if len(self.t_state) > 2000:
            for old in [s for s in self.t_state if s < k - 1000]:
                self.t_state.pop(old, None)
                self.count.pop(old, None)

    def _on_cmd(self, msg) -> None:
        k = msg.step
        if k not in self.count:
            return
        self.count[k] += 1
        if self.count[k] == self.n:
            latency = time.monotonic() - self.t_state[k]
            self.latency_s.append(latency)
            if latency > self.period_s:
                self.over_steps.append(k)

    def _on_diag(self, msg) -> None:
        for s in msg.status:
            if s.name.startswith("sim"):
                self.sim_diag = {kv.key: kv.value for kv in s.values}
            elif s.name == "controller":
                self.controller_diag = {kv.key: kv.value for kv in s.values}

    def close(self) -> None:
        self._stop = True
        self.thread.join()
        self.node.destroy_node()
        import rclpy
        rclpy.try_shutdown()          # the default context; the next probe gets a new one


def pct(xs: list[float], p: float) -> float:
    s = sorted(xs)
    return s[min(len(s) - 1, int(round(p / 100.0 * (len(s) - 1))))]


def where(steps: list[int], rate_hz: float) -> dict[str, int]:
    """Where the steps answered later than a period fall: the first 0.1 s, the steps of the
    25-step telemetry (k = 0, 1 mod 25), each second's first steps (k = 0..2 mod rate), the
    rest."""
    start = round(0.1 * rate_hz)
    second = round(rate_hz)
    out = {"start": 0, "k%25<2": 0, "k%rate<3": 0, "other": 0}
    for k in steps:
        key = ("start" if k < start else "k%rate<3" if k % second < 3
               else "k%25<2" if k % 25 < 2 else "other")
        out[key] += 1
    return out


def run(rate_hz: float, duration_s: float, domain_id: int, out: Path, n: int,
        extra=(), probe_chain: bool = False, host_s: float = 0.0) -> dict:
    cpus = sorted(os.sched_getaffinity(0))
    host = ([host_jitter.lost_pct(g, host_s) for g in host_jitter.measure(host_s, cpus)]
            if host_s > 0 else [])
    probe = Probe(n, domain_id, probe_chain)
    probe.period_s = 1.0 / rate_hz
    steal = read_steal_ms()
    try:
        rc, log = common.fly(n, duration_s, out, domain_id,
                             ["--mode", "realtime", "--set", f"**:control_rate_hz={rate_hz}",
                              *extra])
        time.sleep(0.2)
    finally:
        probe.close()
    steal_after = read_steal_ms()
    d = probe.sim_diag
    steps = int(d.get("step", 0)) or 1
    missing = [int(d.get(f"agent_{j + 1}.missing", 0)) for j in range(n)]
    late = [int(d.get(f"agent_{j + 1}.late", 0)) for j in range(n)]
    skipped = int(d.get("ticks_skipped", 0))
    # the rate must have reached every node: the logs name it
    logs = {p.stem: p.read_text(errors="replace") for p in (out / "logs").glob("*.log")}
    rate_seen = {k: (f"{rate_hz:g} Hz" in v) for k, v in logs.items()
                 if k in ("sim", "controller")}
    res = {"rate_hz": rate_hz, "rc": rc, "steps": steps, "host_lost_pct": host,
           "host_steal_ms": [steal_after[c] - steal[c] for c in cpus if c in steal_after],
           "answered": int(d.get("answered_steps", 0)),
           **{f"{k}_ms": float(d.get(f"answer_{k}_ms", "nan")) for k in ("p50", "p99", "max")},
           "missed_pct_sim": 100.0 * max(missing) / steps, "missing": missing, "late": late,
           "skipped_pct_sim": 100.0 * skipped / (steps + skipped),
           "ticks": {k: d.get(k) for k in ("ticks_late", "ticks_skipped", "tick_late_max_ms",
                                             "host_steal_ms")},
           "references": {k: probe.controller_diag.get(k)
                          for k in ("stale_references", "reference_timeouts")},
           "rate_in_logs": rate_seen}
    lat = probe.latency_s
    if probe_chain and lat:
        period = 1.0 / rate_hz
        res["probe"] = {"samples": len(lat), "p50_ms": pct(lat, 50) * 1e3,
                        "p99_ms": pct(lat, 99) * 1e3, "max_ms": max(lat) * 1e3,
                        "mean_ms": statistics.fmean(lat) * 1e3,
                        "over_period_pct": 100.0 * sum(x > period for x in lat) / len(lat),
                        "over_where": where(probe.over_steps, rate_hz)}
    return res


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--rates", type=float, nargs="+", default=[250.0, 500.0])
    ap.add_argument("--duration", type=float, default=60.0)
    ap.add_argument("--agents", type=int, default=2)
    ap.add_argument("--domain-id", type=int, default=127)
    ap.add_argument("--out", type=Path, default=Path("/tmp/bench-realtime"))
    ap.add_argument("--json", type=Path)
    ap.add_argument("--priority", action="append", default=[], metavar="NODE=SPEC",
                    help="passed to the launcher, e.g. sim=fifo:50 (see its --help)")
    ap.add_argument("--cpus", action="append", default=[], metavar="NODE=LIST",
                    help="passed to the launcher")
    ap.add_argument("--set", action="append", default=[], metavar="NODE:NAME=VALUE",
                    help="passed to the launcher")
    ap.add_argument("--fifo", type=int, metavar="P", default=None,
                    help="passed to the launcher: the critical path on SCHED_FIFO P, one CPU")
    ap.add_argument("--cpu-latency", type=int, metavar="US", default=None,
                    help="passed to the launcher: CPU latency request (/dev/cpu_dma_latency)")
    ap.add_argument("--probe", action="store_true",
                    help="also stamp the state and the commands on a probe node (a reader more "
                    "on each: the chain's cost rises)")
    ap.add_argument("--host-seconds", type=float, default=3.0,
                    help="the host's busy-loop check before each rate [s] (0: none)")
    a = ap.parse_args()
    if a.host_seconds < 0:
        ap.error(f"--host-seconds {a.host_seconds:g}: must be >= 0")
    for r in a.rates:
        if not (math.isfinite(r) and r > 0):
            ap.error(f"--rates {r:g}: every rate must be a finite rate > 0 [Hz]")
    from coquad_ros.graph import NODE_NAMES
    placement = placements.parse_placements(a.priority, a.cpus, NODE_NAMES, a.fifo)
    # the probe (this process) keeps the default: with --fifo it shares the CPUs the chain
    # leaves and may stamp a state late (docs/performance.md); the sim's counters do not
    print(common.scheduling_line(placement), flush=True)
    extra = common.forward("--priority", a.priority) + common.forward("--cpus", a.cpus)
    extra += ["--fifo", str(a.fifo)] if a.fifo is not None else []
    extra += ["--cpu-latency", str(a.cpu_latency)] if a.cpu_latency is not None else []
    extra += common.forward("--set", a.set)
    res = [run(r, a.duration, a.domain_id, a.out / f"{r:g}", a.agents, extra, a.probe,
               a.host_seconds) for r in a.rates]
    print(f"\nreal-time mode, set-point mission, {a.duration:g} s, {a.agents} agents; latency = "
          "state k published -> every agent has answered step k (the sim's clock)")
    common.table(["control rate", "answered steps", "p50 [ms]", "p99 [ms]", "max [ms]",
                  "missed periods", "skipped periods", "host lost, per CPU",
                  "host steal in the run [ms]"],
                 [[f"{r['rate_hz']:g} Hz", str(r["answered"]), f"{r['p50_ms']:.3f}",
                   f"{r['p99_ms']:.3f}", f"{r['max_ms']:.2f}", f"{r['missed_pct_sim']:.3f} %",
                   f"{r['skipped_pct_sim']:.3f} %",
                   " / ".join(f"{x:.2f} %" for x in r["host_lost_pct"]) or "-",
                   " / ".join(f"{x:.0f}" for x in r["host_steal_ms"]) or "-"] for r in res])
    for r in res:
        print(f"  {r['rate_hz']:g} Hz: missing per agent {r['missing']}, late {r['late']}, "
              f"step timer {r['ticks']}, controller {r['references']}, rate in node logs "
              f"{r['rate_in_logs']}")
        q = r.get("probe")
        if q:
            print(f"  probe: {q['samples']} samples, p50 {q['p50_ms']:.2f} ms, p99 "
                  f"{q['p99_ms']:.2f} ms, max {q['max_ms']:.2f} ms, over a period "
                  f"{q['over_period_pct']:.3f} % ({q['over_where']})")
    if a.json:
        a.json.write_text(json.dumps(res, indent=1))


if __name__ == "__main__":
    main()
