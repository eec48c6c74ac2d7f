"""What the benches share: /proc sampling, running the graph, CPU per step, the record check,
tables. Its siblings ``import common`` (Python puts the directory of ``python bench/X.py`` first
on the module path); launcher code comes from its package (coquad_bringup), never re-typed here.

- ``Sampler``: per-process CPU time and peak RSS from /proc (Linux), sampled while a graph runs;
  ``Sampler.cpu_ms_per_step`` is the one CPU-per-step formula.
- ``run_launcher`` / ``fly``: the launcher (``python -m coquad_bringup``) with its children's
  pids fed to a sampler and the flight window marked.
- ``env_for``: the environment of a graph on one ROS domain.
- ``lossless``: the flight-record check (every per-step topic recorded once per step).
- ``table``, ``totalled``, ``scheduling_line``, ``forward``: output and option plumbing.
"""

from __future__ import annotations

import os
from pathlib import Path
import re
import subprocess
import sys
import threading
import time

from coquad_model.params import DEFAULT_CONTROL_RATE_HZ as RATE_HZ
from coquad_ros import topics

NODES = ("sim", "guidance", "controller", "allocator", "recorder")
_TICK = os.sysconf("SC_CLK_TCK")


# --- /proc -------------------------------------------------------------------------------

def cpu_s(pid: int) -> float | None:
    """utime + stime of ``pid`` in seconds (None once it is gone)."""
    try:
        fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    except OSError:
        return None
    return (int(fields[11]) + int(fields[12])) / _TICK


def peak_rss_mib(pid: int) -> float | None:
    """VmHWM (peak resident set) of ``pid`` in MiB."""
    try:
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) / 1024.0
    except OSError:
        return None
    return None


def cpu_ms_per_step(start: dict[str, float], end: dict[str, float],
                    steps: int) -> dict[str, float]:
    """CPU time per step [ms] of each process between two snapshots of CPU seconds."""
    return {k: (end[k] - start[k]) / steps * 1e3 for k in end if k in start}


class Sampler:
    """Polls the given pids every ``period_s``; keeps each one's last CPU time and peak RSS."""

    def __init__(self, period_s: float = 0.2) -> None:
        self.period_s = period_s
        self.pids: dict[str, int] = {}
        self.cpu: dict[str, float] = {}
        self.rss: dict[str, float] = {}
        self.marks: dict[str, dict[str, float]] = {}
        #: (sim time [s], CPU times) at each of the launcher's progress lines
        self.progress: list[tuple[float, dict[str, float]]] = []
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)

    def start(self) -> Sampler:
        self._thread.start()
        return self

    def mark(self, name: str) -> None:
        """Snapshot CPU times now (e.g. at the start of the measured window)."""
        self.sample()
        self.marks[name] = dict(self.cpu)

    def cpu_ms_per_step(self, steps: int) -> dict[str, float]:
        """CPU per step [ms] of each process between the marks ``start`` and ``end``."""
        return cpu_ms_per_step(self.marks.get("start", {}), self.marks.get("end", {}), steps)

    def progress_mark(self, sim_t_s: float) -> None:
        """Snapshot CPU times at a progress line of the launcher (sim time ``sim_t_s``)."""
        self.sample()
        self.progress.append((sim_t_s, dict(self.cpu)))

    def steady_cpu_ms_per_step(self, duration_s: float,
                               rate_hz: float = RATE_HZ) -> dict[str, float]:
        """CPU per step [ms] of each process between the first and the last progress line in
        flight (sim time past 0, short of ``duration_s``): the flight's steady state, without
        the connection, the start and the end ({} with fewer than two such lines)."""
        inside = [(t, c) for t, c in self.progress if 0.0 < t < duration_s - 0.05]
        if len(inside) < 2 or inside[-1][0] <= inside[0][0]:
            return {}
        (t0, c0), (t1, c1) = inside[0], inside[-1]
        return cpu_ms_per_step(c0, c1, round((t1 - t0) * rate_hz))

    def sample(self) -> None:
        for name, pid in list(self.pids.items()):
            c, r = cpu_s(pid), peak_rss_mib(pid)
            if c is not None:
                self.cpu[name] = c
            if r is not None:
                self.rss[name] = max(r, self.rss.get(name, 0.0))

    def _run(self) -> None:
        while not self._stop.is_set():
            self.sample()
            time.sleep(self.period_s)

    def stop(self) -> None:
        self._stop.set()
        self._thread.join()


# --- running the graph -------------------------------------------------------------------

def steps_of(duration_s: float, rate_hz: float = RATE_HZ) -> int:
    return round(duration_s * rate_hz)


def env_for(domain_id: int) -> dict:
    """This process's environment for a graph on ROS domain ``domain_id`` (localhost only
    unless set otherwise, unbuffered Python, as the launcher gives its children)."""
    env = dict(os.environ, ROS_DOMAIN_ID=str(domain_id), PYTHONUNBUFFERED="1")
    env.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    return env


def say(text: str) -> None:
    """What coquad_bringup.supervisor.stop_children reports (a child that did not stop)."""
    print(f"[bench] {text}", file=sys.stderr, flush=True)


_PID_RE = re.compile(r"(\w+) \(pid (\d+)\)")
#: the launcher's progress line (every 2 s of wall): its sim time
_PROGRESS_RE = re.compile(r"\] t = +([\d.]+) s  RTF")


def run_launcher(argv: list[str], sampler: Sampler | None = None, env=None,
                 timeout_s: float = 1200.0) -> tuple[int, str]:
    """Run the launcher (``python -m coquad_bringup``) with ``argv``; feed the children's pids
    to ``sampler``.

    Marks ``start`` when the launcher reports the graph connected and ``end`` when it reports
    the mission flown (before it stops the nodes), so CPU times cover the flight only; and the
    CPU times at each progress line (not with ``--quiet``): the steady state.
    """
    proc = subprocess.Popen([sys.executable, "-m", "coquad_bringup", *argv],
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env)
    if sampler is not None:
        # the launcher's monitor subscribes to state and position_reference: on 2 cores its
        # CPU competes with the graph's, so it is measured too (not a graph node)
        sampler.pids["launcher"] = proc.pid
    out = []
    deadline = time.monotonic() + timeout_s
    for line in proc.stdout:
        out.append(line)
        if sampler is not None:
            if "started " in line:
                sampler.pids.update({n: int(p) for n, p in _PID_RE.findall(line)})
            elif "graph connected" in line:
                sampler.mark("start")
            elif "simulated in" in line:
                sampler.mark("end")
            elif (m := _PROGRESS_RE.search(line)) is not None:
                sampler.progress_mark(float(m.group(1)))
        if time.monotonic() > deadline:
            proc.kill()
            break
    return proc.wait(), "".join(out)


def fly(n: int, duration_s: float, out: Path, domain_id: int, extra=(),
        sampler: Sampler | None = None) -> tuple[int, str]:
    """The set-point mission through the launcher, without the report (its progress lines
    mark the steady state: ``Sampler.steady_cpu_ms_per_step``)."""
    return run_launcher(["--duration", str(duration_s), "--agents", str(n), "--out", str(out),
                         "--domain-id", str(domain_id), "--no-report", *extra],
                        sampler)


# --- the flight record -------------------------------------------------------------------

PER_STEP = tuple("/" + t for t in (topics.STATE, topics.REFERENCE, topics.POSITION_REFERENCE))
ANSWERS = tuple("/" + t for t in (topics.SYSTEM_COMMAND, topics.TRACKING_ERROR))
ODOMETRY = "/" + topics.ODOMETRY


def odometry_decimation() -> int:
    """The sim's default ``odometry_decimation`` (the parameter schema)."""
    from coquad_bringup.schema import default_of
    return int(default_of("sim", "odometry_decimation"))


def lossless(counts: dict, steps: int, n: int) -> tuple[bool, str]:
    """Every state-side topic has steps+1 messages (steps 0..steps), the odometry one per
    ``odometry_decimation`` steps; every answer has one per state the graph answered before
    shutdown (steps or steps+1)."""
    bad = [f"{t}={counts.get(t)}" for t in PER_STEP if counts.get(t) != steps + 1]
    if counts.get(ODOMETRY) != steps // odometry_decimation() + 1:
        bad.append(f"{ODOMETRY}={counts.get(ODOMETRY)}")
    answers = list(ANSWERS) + ["/" + topics.agent_command(j + 1) for j in range(n)]
    bad += [f"{t}={counts.get(t)}" for t in answers if counts.get(t) not in (steps, steps + 1)]
    return not bad, ", ".join(bad) or "ok"


# --- output and options ------------------------------------------------------------------

_ALIGN = {"l": "---", "r": "---:", "c": ":---:"}


def table(header, rows, align: str = "") -> None:
    """Print a markdown table; ``align`` one letter per column (l, r, c), right by default."""
    marks = [_ALIGN[align[i] if i < len(align) else "r"] for i in range(len(header))]
    print("| " + " | ".join(header) + " |")
    print("|" + "|".join(marks) + "|")
    for row in rows:
        print("| " + " | ".join(row) + " |")


def totalled(values: dict[str, float], names, fmt: str) -> list[str]:
    """``values`` of ``names`` formatted, then their total (a missing name: nan, not added)."""
    return ([format(values.get(k, float("nan")), fmt) for k in names]
            + [format(sum(values.get(k, 0.0) for k in names), fmt)])


def scheduling_line(placement: dict) -> str:
    return "scheduling: " + "; ".join(f"{k} {v}" for k, v in placement.items())


def forward(option: str, values) -> list[str]:
    """A repeatable option's values as arguments again: ("--set", [a, b]) -> --set a --set b."""
    return [x for v in values for x in (option, v)]
