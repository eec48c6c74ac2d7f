"""Real time on a virtual machine: how much CPU time the hypervisor took from the sim's CPUs
while it flew (Linux ``/proc/stat``, the steal column: time a vCPU wanted to run and the host
ran something else). A host that pauses the VM stalls the step timer whatever the graph
does: the periods it skips (``TickTiming.skipped``) are then the host's, and the status says
so beside them.

    steal = HostSteal()      # the CPUs this process may run on when the timer starts
    steal.begin()            # the step timer starts
    steal.taken_ms()         # [ms] since, summed over those CPUs (None: not reported here)
    steal.end()              # the flight ended: taken_ms() stays what it was then
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
import os
from pathlib import Path

STAT = Path("/proc/stat")


def read_steal_ms(stat: Path = STAT) -> dict[int, float]:
    """Each CPU's steal so far [ms] (USER_HZ ticks, 10 ms on Linux); empty where the file or
    its steal column is missing (not Linux, an old kernel)."""
    try:
        lines = stat.read_text().splitlines()
    except OSError:
        return {}
    tick_ms = 1000.0 / os.sysconf("SC_CLK_TCK")
    out = {}
    for line in lines:
        f = line.split()
        if len(f) > 8 and f[0].startswith("cpu") and f[0][3:].isdigit():
            out[int(f[0][3:])] = int(f[8]) * tick_ms
    return out


def own_cpus() -> frozenset[int]:
    """The CPUs this process may run on now (its affinity; empty where not known)."""
    try:
        return frozenset(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        return frozenset()


class HostSteal:
    """The steal of ``cpus`` from ``begin`` to ``end`` (``read``: every CPU's steal so far,
    [ms]). ``cpus`` None: this process's CPUs when ``begin`` is called (a launcher may place
    the process after its start)."""

    def __init__(self, cpus: Iterable[int] | None = None,
                 read: Callable[[], dict[int, float]] = read_steal_ms) -> None:
        self.cpus = None if cpus is None else frozenset(cpus)
        self.read = read
        self._base: float | None = None
        self._ended: float | None = None

    def _total(self) -> float | None:
        steal = self.read()
        if not self.cpus or not self.cpus <= steal.keys():
            return None
        return sum(steal[c] for c in self.cpus)

    def begin(self) -> None:
        if self.cpus is None:
            self.cpus = own_cpus()
        self._base, self._ended = self._total(), None

    def end(self) -> None:
        self._ended = self.taken_ms()

    def taken_ms(self) -> float | None:
        """[ms] stolen from the CPUs since ``begin`` (until ``end``); None before it or where
        not reported."""
        if self._ended is not None or self._base is None:
            return self._ended
        now = self._total()
        return None if now is None else now - self._base
