"""Per-process CPU time and peak RSS from /proc (Linux), sampled while a graph runs."""

from __future__ import annotations

import os
from pathlib import Path
import re
import subprocess
import threading
import time

_TICK = os.sysconf("SC_CLK_TCK")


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


class Sampler:
    """Polls the given pids every ``period_s``; keeps each one's last CPU time and peak RSS."""

    def __init__(self, period_s: float = 0.2) -> None:
        self.period_s = period_s
        self.pids: dict[str, int] = {}
        self.cpu: dict[str, float] = {}
        self.rss: dict[str, float] = {}
        self.marks: dict[str, dict[str, float]] = {}
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)

    def start(self) -> Sampler:
        self._thread.start()
        return self

    def mark(self, name: str) -> None:
        """Snapshot CPU times now (e.g. at the start of the measured window)."""
        self.sample()
        self.marks[name] = dict(self.cpu)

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


_PID_RE = re.compile(r"(\w+) \(pid (\d+)\)")


def run_launcher(argv: list[str], sampler: Sampler | None = None, env=None,
                 timeout_s: float = 1200.0) -> tuple[int, str]:
    """Run scripts/coquad_launch.py ``argv``; feed the children's pids to ``sampler``.

    Marks ``start`` when the launcher reports the graph connected and ``end`` when it reports
    the mission flown (before it stops the nodes), so CPU times cover the flight only.
    """
    root = Path(__file__).resolve().parents[1]
    proc = subprocess.Popen(["python", str(root / "scripts" / "coquad_launch.py"), *argv],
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
        if time.monotonic() > deadline:
            proc.kill()
            break
    return proc.wait(), "".join(out)
