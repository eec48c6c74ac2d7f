"""OS scheduling of one child process (priority and CPUs), applied before it starts (one that
only yields, once the graph is connected: ``deferred``).

On a machine with few cores, the lockstep's critical path (sim -> controller -> allocator ->
sim) competes with the processes off it (guidance has a whole step of slack, the recorder only
listens). A niceness above 0 for those lets the critical path win every contended wake-up, and
keeping them on one CPU leaves the others to the critical path; ``fifo`` (SCHED_FIFO, for
real-time mode) takes the critical path out of the time-sharing scheduler. Threads the child
creates later (the DDS threads) inherit all of it.

    parse_priority("nice:10")   parse_priority("fifo:50")   parse_cpus("1")   parse_cpus("0-2,5")
"""

from __future__ import annotations

from dataclasses import dataclass, replace
import os
import resource

NICE_RANGE = (-20, 19)
FIFO_RANGE = (1, 99)


@dataclass(frozen=True)
class Placement:
    """How one process is scheduled; None fields are inherited from the launcher."""

    nice: int | None = None
    fifo: int | None = None
    cpus: frozenset[int] | None = None

    def __str__(self) -> str:
        parts = [f"nice {self.nice}" if self.nice is not None else "",
                 f"SCHED_FIFO {self.fifo}" if self.fifo is not None else "",
                 f"CPUs {format_cpus(self.cpus)}" if self.cpus is not None else ""]
        return ", ".join(p for p in parts if p) or "inherited"

    def apply(self) -> None:
        """Set it on the calling process (a child's pre-exec). Raises OSError if refused."""
        if self.cpus is not None:
            os.sched_setaffinity(0, self.cpus)
        if self.fifo is not None:
            os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(self.fifo))
        elif os.sched_getscheduler(0) == os.SCHED_FIFO:    # not inherited from the parent
            os.sched_setscheduler(0, os.SCHED_OTHER, os.sched_param(0))
        if self.nice is not None:
            os.setpriority(os.PRIO_PROCESS, 0, self.nice)


def parse_priority(text: str, base: Placement = Placement()) -> Placement:
    """``nice:N`` (absolute niceness, -20..19) or ``fifo:P`` (1..99) over ``base``."""
    kind, sep, value = text.partition(":")
    ranges = {"nice": NICE_RANGE, "fifo": FIFO_RANGE}
    if not sep or kind not in ranges:
        raise ValueError(f"{text!r}: expected nice:N or fifo:P")
    try:
        v = int(value)
    except ValueError:
        raise ValueError(f"{text!r}: {value!r} is not an integer") from None
    lo, hi = ranges[kind]
    if not lo <= v <= hi:
        raise ValueError(f"{text!r}: {kind} must be in {lo}..{hi}")
    if kind == "nice":
        return replace(base, nice=v, fifo=None)
    return replace(base, nice=None, fifo=v)


def parse_cpus(text: str, base: Placement = Placement()) -> Placement:
    """A CPU list as ``taskset -c`` takes it (``1``, ``0-2,5``), ``first`` or ``last`` (of
    the CPUs this process may use), over ``base``."""
    allowed = os.sched_getaffinity(0)
    if text in ("first", "last"):
        return replace(base, cpus=frozenset({(min if text == "first" else max)(allowed)}))
    cpus: set[int] = set()
    try:
        for part in text.split(","):
            lo, sep, hi = part.partition("-")
            cpus.update(range(int(lo), int(hi if sep else lo) + 1))
    except ValueError:
        raise ValueError(f"{text!r}: expected a CPU list like 1 or 0-2,5, first or last") from None
    if not cpus or not cpus <= allowed:
        raise ValueError(f"{text!r}: this process may use CPUs {format_cpus(allowed)} only")
    return replace(base, cpus=frozenset(cpus))


def deferred(p: Placement) -> tuple[Placement, Placement | None]:
    """(what a child starts with, what it gets once the graph is connected, or None: nothing
    later). A placement that only yields (a niceness above this process's, no SCHED_FIFO)
    waits for the connection: on a loaded host a yielding node (the recorder at nice 10 on one
    CPU) starves through its start-up (imports, DDS discovery) while every other node starts,
    and the whole graph waits for its subscriptions; what its placement is for is the flight."""
    mine = os.getpriority(os.PRIO_PROCESS, 0)
    if p.fifo is None and p.nice is not None and p.nice > mine:
        return Placement(nice=mine, cpus=frozenset(os.sched_getaffinity(0))), p
    return p, None


def apply_to(pid: int, p: Placement) -> None:
    """Set ``p``'s CPUs and niceness on every thread of the running process ``pid`` (each
    thread has its own: the DDS threads it started have to be set one by one; threads it
    starts later inherit them). A thread that ended meanwhile is skipped; OSError if refused
    or if the process is gone."""
    for tid in (int(t) for t in os.listdir(f"/proc/{pid}/task")):
        try:
            if p.cpus is not None:
                os.sched_setaffinity(tid, p.cpus)
            if p.nice is not None:
                os.setpriority(os.PRIO_PROCESS, tid, p.nice)
        except ProcessLookupError:
            continue


def format_cpus(cpus) -> str:
    return ",".join(str(c) for c in sorted(cpus))


def check_allowed(p: Placement) -> str | None:
    """Why this process could not give ``p`` to a child, or None if it can."""
    if p.fifo is not None and not _privileged() \
            and resource.getrlimit(resource.RLIMIT_RTPRIO)[0] < p.fifo:
        return f"SCHED_FIFO {p.fifo} needs root, CAP_SYS_NICE or 'ulimit -r {p.fifo}'"
    if (p.nice is not None and p.nice < os.getpriority(os.PRIO_PROCESS, 0)
            and not _privileged()
            and p.nice < 20 - resource.getrlimit(resource.RLIMIT_NICE)[0]):
        return f"nice {p.nice}: a niceness below this process's needs root or CAP_SYS_NICE"
    return None


def _privileged() -> bool:
    """Root or CAP_SYS_NICE (bit 23 of the effective capabilities)."""
    if os.geteuid() == 0:
        return True
    try:
        with open("/proc/self/status") as f:
            caps = next(line for line in f if line.startswith("CapEff:"))
    except (OSError, StopIteration):
        return False
    return bool(int(caps.split()[1], 16) >> 23 & 1)
