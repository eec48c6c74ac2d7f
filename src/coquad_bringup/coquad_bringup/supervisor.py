"""Child processes: start with OS scheduling, die with the launcher, stop in order."""

from __future__ import annotations

import ctypes
import os
from pathlib import Path
import signal
import subprocess
import threading
import time

from ament_index_python.packages import get_package_prefix

from coquad_bringup import scheduling

STOP_TIMEOUTS_S = (8.0, 3.0)        # SIGINT -> SIGTERM, SIGTERM -> SIGKILL


def _pre_exec(placement: scheduling.Placement | None):
    def run() -> None:
        """Child pre-exec: get SIGKILL when the launcher dies, whatever killed it."""
        libc = ctypes.CDLL("libc.so.6", use_errno=True)
        libc.prctl(1, signal.SIGKILL)   # PR_SET_PDEATHSIG
        if os.getppid() == 1:           # the launcher died before prctl took effect
            os._exit(1)
        if placement is not None:
            placement.apply()
    return run


class Child:
    """One node's process; ``respawn()`` starts it again with the same command and log."""

    def __init__(self, name: str, cmd: list[str], env: dict, log_path: Path,
                 placement: scheduling.Placement | None = None):
        self.name, self.cmd, self.log_path = name, cmd, log_path
        self._env, self._placement = env, placement
        self.respawns = 0
        self._log = open(log_path, "wb")
        # a yielding placement once the graph is connected (``connected``), not through the
        # start-up (scheduling.deferred)
        first, self._later = (placement, None) if placement is None else \
            scheduling.deferred(placement)
        self.proc = self._spawn(first)

    def _spawn(self, placement: scheduling.Placement | None) -> subprocess.Popen:
        return subprocess.Popen(self.cmd, env=self._env, stdout=self._log,
                                stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                                preexec_fn=_pre_exec(placement))

    def connected(self) -> None:
        """The graph is connected: a deferred placement now applies (every thread). A child
        that has died meanwhile is left to the launcher's death check."""
        if self._later is not None and self.poll() is None:
            try:
                scheduling.apply_to(self.proc.pid, self._later)
            except FileNotFoundError:
                pass
            self._later = None

    def respawn(self) -> None:
        self._log.write(f"\n[coquad_launch] {self.name} exited ({self.proc.returncode}): "
                        "respawned\n".encode())
        self._log.flush()
        self.respawns += 1
        self.proc = self._spawn(self._placement)

    def poll(self):
        return self.proc.poll()

    def close_log(self) -> None:
        self._log.close()

    def tail(self, n: int = 15) -> str:
        try:
            lines = self.log_path.read_text(errors="replace").splitlines()
        except OSError:
            return ""
        return "\n".join("    " + line for line in lines[-n:])


def node_command(name: str, args, overrides: Path, out: Path) -> list[str]:
    """The command line of node ``name`` of a ``LaunchRequest`` (its params and namespace)."""
    from coquad_ros.graph import ROLES
    spec = ROLES[name]
    exe = [str(Path(get_package_prefix(spec.package)) / "lib" / spec.package / spec.executable)]
    if name == "recorder":
        exe += ["--out", str(out / "run.mcap"), "--summary", str(out / "record_counts.json")]
    ros = ["--ros-args", "-r", f"__node:={name}", "--params-file", str(args.params),
           "--params-file", str(overrides)]
    if args.ros_namespace:
        ros += ["-r", f"__ns:={args.ros_namespace}"]
    return exe + ros


def stop_children(children: list[Child], say) -> None:
    """SIGINT everyone (recorder last, so it keeps what the others sent), then escalate."""
    order = [c for c in children if c.name != "recorder"] + \
            [c for c in children if c.name == "recorder"]
    for group in (order[:-1], order[-1:]) if order and order[-1].name == "recorder" \
            else (order,):
        live = [c for c in group if c.poll() is None]
        for c in live:
            c.proc.send_signal(signal.SIGINT)
        for sig, timeout in ((signal.SIGTERM, STOP_TIMEOUTS_S[0]),
                             (signal.SIGKILL, STOP_TIMEOUTS_S[1])):
            deadline = time.monotonic() + timeout
            for c in live:
                try:
                    c.proc.wait(timeout=max(0.0, deadline - time.monotonic()))
                except subprocess.TimeoutExpired:
                    pass
            live = [c for c in live if c.poll() is None]
            for c in live:
                say(f"{c.name} did not stop, sending {sig.name}")
                c.proc.send_signal(sig)
        for c in live:
            c.proc.wait()
    for c in children:
        c.close_log()


def wait_for_exit(children: list[Child], timeout_s: float) -> None:
    """Wait up to ``timeout_s`` for a child to exit (the flight loop's poll interval)."""
    live = [c for c in children if c.poll() is None]
    if not live:
        threading.Event().wait(timeout_s)
        return
    try:
        live[0].proc.wait(timeout=timeout_s)
    except subprocess.TimeoutExpired:
        pass
