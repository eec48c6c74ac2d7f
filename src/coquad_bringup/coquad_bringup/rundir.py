"""The run directory: checked before anything starts, the previous run set aside, then
run.json, the record's repair, the report and the verdict's exit code.

A previous run's results are never deleted before the new run has started: ``set_aside``
moves them into ``DIR/.previous_run/`` before the nodes start, ``drop_aside`` deletes them
once the sim has started, and ``restore_aside`` puts them back if it never did (the graph did
not connect, a node died before the start, Ctrl-C). A launcher killed (SIGKILL) before the
start leaves ``.previous_run/``: the next launch restores it first. A launcher killed in
flight leaves a run.mcap without run.json (its end lost): the next launch repairs it and keeps
that run in ``DIR/interrupted-YYYYmmdd-HHMMSS/`` instead of deleting it.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
import shutil
import subprocess
import sys
import time

from coquad_bringup.exits import EXIT_IO, EXIT_REPORT

#: what a previous run left that this run writes again (set aside, deleted when it starts)
RESULTS = ("run.mcap", "metrics.json", "report.md", "run.json", "record_counts.json",
           "launch_params.yaml", "fastdds.xml")
ASIDE = ".previous_run"


class RunDirError(Exception):
    """The run directory cannot be written (read-only, disk full): one line for the user."""


def _why(exc: OSError) -> str:
    return exc.strerror or str(exc)


def prepare(out: Path) -> None:
    """Create ``out`` and ``out/logs`` and prove it writable; delete nothing."""
    try:
        (out / "logs").mkdir(parents=True, exist_ok=True)
        probe = out / ".coquad_write_probe"
        probe.write_bytes(b"coquad")
        probe.unlink()
    except OSError as exc:
        raise RunDirError(f"--out {out}: cannot write there ({_why(exc)})") from None


def clear_previous(out: Path) -> None:
    """The previous run's results, just before this run starts its nodes."""
    try:
        for name in RESULTS:
            (out / name).unlink(missing_ok=True)
        for png in out.glob("*.png"):
            png.unlink()
    except OSError as exc:
        raise RunDirError(f"--out {out}: cannot clear the previous run ({_why(exc)})") from None


def _results(out: Path) -> list[Path]:
    return [out / n for n in RESULTS if (out / n).exists()] + sorted(out.glob("*.png"))


def _move(paths: list[Path], into: Path) -> None:
    into.mkdir(exist_ok=True)
    for p in paths:
        p.replace(into / p.name)


def restore_aside(out: Path) -> bool:
    """Put the previous run set aside back (this run's results deleted); False if none."""
    aside = out / ASIDE
    if not aside.is_dir():
        return False
    try:
        for p in _results(out):
            p.unlink()
        _move(list(aside.iterdir()), out)
        aside.rmdir()
    except OSError as exc:
        raise RunDirError(f"--out {out}: cannot restore the previous run from {aside} "
                          f"({_why(exc)})") from None
    return True


def set_aside(out: Path, say) -> None:
    """Before this run's nodes start: the previous run's results into ``DIR/.previous_run``,
    a run whose launcher was killed in flight (run.mcap without run.json) repaired and kept."""
    from coquad_tools.record_repair import NotMcapError, repair
    if restore_aside(out):
        say(f"restored the run set aside in {out / ASIDE} by a launch that never started")
    mcap = out / "run.mcap"
    try:
        if mcap.is_file() and not (out / "run.json").is_file():
            try:
                r = repair(mcap)
                how = (f"repaired ({r.error}), {r.messages} messages" if r.repaired
                       else f"{r.messages} messages")
            except (NotMcapError, OSError) as exc:
                how = f"not repaired: {exc}"
            stamp = time.strftime("%Y%m%d-%H%M%S", time.localtime(mcap.stat().st_mtime))
            keep = out / f"interrupted-{stamp}"
            _move(_results(out), keep)
            say(f"the previous run in {out} never finished (its launcher was killed): kept in "
                f"{keep} ({how})")
            return
        if _results(out):
            _move(_results(out), out / ASIDE)
    except OSError as exc:
        raise RunDirError(f"--out {out}: cannot set the previous run aside ({_why(exc)})") \
            from None


def drop_aside(out: Path) -> None:
    """The run has started: the previous run's results, set aside, are deleted."""
    shutil.rmtree(out / ASIDE, ignore_errors=True)


def write_text(path: Path, text: str) -> None:
    try:
        path.write_text(text)
    except OSError as exc:
        raise RunDirError(f"cannot write {path} ({_why(exc)})") from None


def write_run_json(out: Path, info: dict, wall_s: float, rtf: float, code: int,
                   reason: str) -> None:
    info = {**info, "wall_time_s": round(wall_s, 3),
            "real_time_factor": round(rtf, 3) if math.isfinite(rtf) else None,
            "exit": {"code": code, "reason": reason}}
    write_text(out / "run.json", json.dumps(info, indent=1))


def check_record(out: Path, say) -> None:
    """A record the recorder could not finish (killed, disk full) is rewritten complete."""
    from coquad_tools.record_repair import repair
    path = out / "run.mcap"
    if not path.exists():
        return
    try:
        r = repair(path)
    except (OSError, ValueError) as exc:
        why = _why(exc) if isinstance(exc, OSError) else str(exc)
        say(f"run.mcap is incomplete and could not be repaired ({why}); it is left as it is")
        return
    if r.repaired:
        say(f"run.mcap had no summary ({r.error}): repaired, {r.messages} messages kept")


def report(out: Path, figures: bool, say) -> int:
    """Run the report; return the verdict's exit code (EXIT_REPORT if it failed)."""
    cmd = [sys.executable, "-m", "coquad_tools.report", str(out)]
    if not figures:
        cmd += ["--no-figures", "-q"]
    r = subprocess.run(cmd)
    if r.returncode != 0:
        say(f"report failed (exit {r.returncode})")
        return EXIT_REPORT
    try:
        verdict = json.loads((out / "metrics.json").read_text())["verdict"]
    except (OSError, ValueError, KeyError) as exc:
        say(f"no verdict in metrics.json ({exc})")
        return EXIT_REPORT
    say(f"verdict: {verdict['summary']}")
    return int(verdict["exit_code"])


def fail(exc: RunDirError) -> int:
    print(f"[coquad_launch] {exc}", file=sys.stderr, flush=True)
    return EXIT_IO
