"""Running a campaign's cases: a local process pool (default), a Ray cluster, or graphs.

Each case's result lands as the case finishes: ``DIR/cases/ID/result.json`` (written
atomically, last), beside its run directory (run.mcap, run.json, metrics.json, ...). A case
with a result.json is done: re-running the campaign skips it, so an interrupted campaign
resumes where it stopped. A case that fails or crashes is a result with its reason; the
others go on. Progress (done/total, failures, ETA) is one line per finished case on stderr.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
import json
import multiprocessing
import os
from pathlib import Path
import sys
import time

from coquad_campaign.spec import Case

RESULT = "result.json"
#: ROS domains of concurrent graph cases (the tests' lock-file domains are 1..100)
GRAPH_DOMAINS = range(120, 201)


def case_dir(out: Path, case: Case) -> Path:
    return Path(out) / "cases" / case.id


def load_result(out: Path, case: Case) -> dict | None:
    try:
        return json.loads((case_dir(out, case) / RESULT).read_text())
    except (OSError, ValueError):
        return None


def save_result(out: Path, case: Case, result: dict) -> dict:
    result = {"id": case.id, "seed": case.seed, "controller": case.controller,
              "scenario": case.scenario, "repetition": case.repetition,
              "factors": case.factors, "argv": case.argv, **result}
    d = case_dir(out, case)
    d.mkdir(parents=True, exist_ok=True)
    tmp = d / (RESULT + ".tmp")
    tmp.write_text(json.dumps(result, indent=1, default=str))
    os.replace(tmp, d / RESULT)
    return result


PR_SET_PDEATHSIG = 1          # prctl(2) option: the signal a process gets when its parent dies


def die_with_parent(parent_pid: int) -> None:
    """A pool worker's initializer: the worker is killed (SIGKILL) when the campaign process
    dies, even by SIGKILL, instead of flying on as an orphan (Linux ``prctl(2)``
    PR_SET_PDEATHSIG; elsewhere only the check below). A parent already gone: exit now."""
    if sys.platform.startswith("linux"):
        import ctypes
        import signal
        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(PR_SET_PDEATHSIG, int(signal.SIGKILL), 0, 0, 0)
    if os.getppid() != parent_pid:
        os._exit(1)


def process_pool(workers: int) -> ProcessPoolExecutor:
    """The local pool: spawned workers (no state shared with this process) that die with it."""
    return ProcessPoolExecutor(max_workers=workers,
                               mp_context=multiprocessing.get_context("spawn"),
                               initializer=die_with_parent, initargs=(os.getpid(),))


def fly_case(argv: list[str], out: str, figures: bool, record: bool) -> dict:
    """One in-process case (what a pool worker or a Ray task runs)."""
    from coquad_campaign.case import safe_fly
    return safe_fly(argv, Path(out), figures, record)


class Progress:
    """done/total, failures and the ETA from the mean wall time per case so far."""

    def __init__(self, total: int, skipped: int, stream=sys.stderr) -> None:
        self.total, self.done, self.failed = total, skipped, 0
        self.started = time.monotonic()
        self.fresh = 0
        self.stream = stream

    def update(self, result: dict) -> str:
        self.done += 1
        self.fresh += 1
        self.failed += not result.get("success")
        elapsed = time.monotonic() - self.started
        left = (self.total - self.done) * elapsed / self.fresh
        width = 24
        bar = "#" * round(width * self.done / self.total) if self.total else ""
        line = (f"[{bar:<{width}}] {self.done}/{self.total}  failed {self.failed}  "
                f"ETA {int(left) // 60}:{int(left) % 60:02d}  {result['id']} "
                f"{result.get('status')}")
        print(line, file=self.stream, flush=True)
        return line


def _drain(futures: dict, out: Path, progress: Progress, results: list) -> None:
    done, _ = wait(list(futures), return_when=FIRST_COMPLETED)
    for fut in done:
        case = futures.pop(fut)
        try:
            r = fut.result()
        except Exception as exc:  # noqa: BLE001 - a dead worker is that case's failure
            r = {"status": "crashed", "exit_code": None, "success": False,
                 "summary": f"worker failed: {type(exc).__name__}: {exc}"}
        results.append(save_result(out, case, r))
        progress.update(results[-1])


def run_local(cases: list[Case], out: Path, workers: int, figures: bool, record: bool,
              progress: Progress) -> list[dict]:
    """The cases on a process pool of ``workers`` (spawned: no state shared with this one)."""
    results: list[dict] = []
    with process_pool(workers) as pool:
        futures: dict[Future, Case] = {}
        for case in cases:
            futures[pool.submit(fly_case, case.argv, str(case_dir(out, case)), figures,
                                record)] = case
        while futures:
            _drain(futures, out, progress, results)
    return results


def run_ray(cases: list[Case], out: Path, address: str, figures: bool, record: bool,
            progress: Progress) -> list[dict]:
    """The cases as Ray tasks (one CPU each) on the cluster at ``address`` ("auto": the one
    ``ray start`` runs here; "local": a private instance of this machine)."""
    import ray
    if not ray.is_initialized():
        kwargs = {} if address == "local" else {"address": address}
        ray.init(log_to_driver=False, include_dashboard=False, **kwargs)
    task = ray.remote(num_cpus=1, max_retries=0)(fly_case)
    refs = {task.remote(c.argv, str(case_dir(out, c).resolve()), figures, record): c
            for c in cases}
    results: list[dict] = []
    while refs:
        ready, _ = ray.wait(list(refs), num_returns=1)
        for ref in ready:
            case = refs.pop(ref)
            try:
                r = ray.get(ref)
            except Exception as exc:  # noqa: BLE001 - a failed task is that case's failure
                r = {"status": "crashed", "exit_code": None, "success": False,
                     "summary": f"ray task failed: {type(exc).__name__}: "
                                f"{str(exc).splitlines()[0] if str(exc) else ''}"}
            results.append(save_result(out, case, r))
            progress.update(results[-1])
    return results


def run_graph(cases: list[Case], out: Path, workers: int, figures: bool,
              progress: Progress, domains: Iterable[int] = GRAPH_DOMAINS) -> list[dict]:
    """Each case as a full ROS 2 graph (the launcher), ``workers`` at a time, each concurrent
    case on its own ROS domain."""
    from concurrent.futures import ThreadPoolExecutor
    import queue

    from coquad_campaign.case import graph_fly
    free: queue.Queue[int] = queue.Queue()
    for d in list(domains)[:workers]:
        free.put(d)

    def one(case: Case) -> dict:
        domain = free.get()
        try:
            return graph_fly(case.argv, case_dir(out, case), domain, figures)
        finally:
            free.put(domain)

    results: list[dict] = []
    with ThreadPoolExecutor(max_workers=workers) as pool:
        futures = {pool.submit(one, c): c for c in cases}
        while futures:
            _drain(futures, out, progress, results)
    return results


def run(cases: list[Case], out: Path, *, workers: int | None = None, ray: str | None = None,
        graph: bool = False, figures: bool = False, record: bool = True,
        say: Callable[[str], None] = print) -> list[dict]:
    """Fly the cases not done yet; return every case's result (done before or now)."""
    out = Path(out)
    results = {c.id: r for c in cases if (r := load_result(out, c)) is not None}
    todo = [c for c in cases if c.id not in results]
    workers = workers or os.cpu_count() or 1
    where = (f"Ray ({ray})" if ray else f"{workers} graph(s) at a time" if graph
             else f"{workers} local worker(s)")
    say(f"{len(cases)} cases: {len(results)} done before, {len(todo)} to fly on {where}")
    progress = Progress(len(cases), len(results))
    if todo:
        if ray:
            fresh = run_ray(todo, out, ray, figures, record, progress)
        elif graph:
            fresh = run_graph(todo, out, workers, figures, progress)
        else:
            fresh = run_local(todo, out, workers, figures, record, progress)
        results.update({r["id"]: r for r in fresh})
    return [results[c.id] for c in cases]
