"""coquad_campaign: fly a campaign file's cases and summarise them.

    coquad_campaign FILE --out DIR [--workers N] [--ray auto|ADDRESS|local] [--graph]
                    [--list] [--max-cases N] [--force]

DIR gets campaign.yaml (a copy), cases.json (every case: id, seed, factors, launcher
arguments), cases/ID/ (each case's run directory and result.json), summary.csv and report.md
(+ figures). Re-running skips the cases already done; a DIR holding another campaign's cases
is refused unless --force. Every factor's values are checked before the first flight (also
for --list), and a campaign of more than 10000 cases needs --max-cases. Exit codes: 0 every
case within its tolerances, 1 bad usage, 6 some case failed or crashed, 4 interrupted.
"""

from __future__ import annotations

import argparse
from dataclasses import asdict
import json
import os
from pathlib import Path
import shutil
import sys

EXIT_OK, EXIT_USAGE, EXIT_INTERRUPTED, EXIT_FAILED = 0, 1, 4, 6


def parse_args(argv: list[str] | None = None) -> argparse.Namespace:
    p = argparse.ArgumentParser(prog="coquad_campaign", description=__doc__.split("\n\n")[0])
    p.add_argument("file", type=Path, help="campaign file (YAML), e.g. campaigns/paper.yaml")
    p.add_argument("--out", type=Path, required=True, help="campaign directory")
    p.add_argument("--workers", type=int, default=None,
                   help="concurrent cases (default: one per core)")
    p.add_argument("--ray", metavar="auto|ADDRESS|local", default=None,
                   help="run the cases as Ray tasks on this cluster ('auto': the one 'ray "
                        "start' runs here; 'local': a private instance)")
    p.add_argument("--graph", action="store_true",
                   help="fly each case as a full ROS 2 graph (the launcher), each concurrent "
                        "case on its own ROS domain")
    p.add_argument("--no-figures", action="store_true", help="no campaign figures")
    p.add_argument("--list", action="store_true", help="print the cases and exit")
    p.add_argument("--max-cases", type=int, default=None, metavar="N",
                   help="fly up to N cases (default: refuse a campaign of more than "
                        "10000)")
    p.add_argument("--force", action="store_true",
                   help="write into an --out that holds another campaign's cases (its "
                        "summary and report are replaced)")
    a = p.parse_args(argv)
    if a.workers is not None and a.workers < 1:
        p.error("--workers must be >= 1")
    if a.max_cases is not None and a.max_cases < 1:
        p.error("--max-cases must be >= 1")
    if a.ray and a.graph:
        p.error("--ray and --graph: choose one")
    return a


def main(argv: list[str] | None = None) -> int:
    from coquad_campaign import checks, execute, spec, summary
    a = parse_args(argv)
    if a.file.is_dir():
        print(f"coquad_campaign: {a.file} is a directory, not a campaign file",
              file=sys.stderr)
        return EXIT_USAGE
    try:
        camp = spec.load(a.file, max_cases=a.max_cases or spec.MAX_CASES)
        checks.check(camp)
    except spec.CampaignError as exc:
        print(f"coquad_campaign: {exc}", file=sys.stderr)
        return EXIT_USAGE
    if a.list:
        print(f"{camp.name}: {len(camp.cases)} cases", file=sys.stderr)
        for c in camp.cases:
            print(c.id, c.controller, json.dumps(c.factors), " ".join(c.argv))
        return EXIT_OK
    out = a.out
    other = other_campaign(out, camp.cases)
    if other and not a.force:
        print(f"coquad_campaign: --out {out} holds another campaign ({other}); give another "
              "--out, or --force to replace its summary and report", file=sys.stderr)
        return EXIT_USAGE
    print(f"[coquad_campaign] {camp.name}: {len(camp.cases)} cases -> {out}", flush=True)
    (out / "cases").mkdir(parents=True, exist_ok=True)
    if a.file.resolve() != (out / "campaign.yaml").resolve():
        shutil.copyfile(a.file, out / "campaign.yaml")
    (out / "cases.json").write_text(json.dumps([asdict(c) for c in camp.cases], indent=1))

    def say(text: str) -> None:
        print(f"[coquad_campaign] {text}", flush=True)

    try:
        results = execute.run(camp.cases, out, workers=a.workers, ray=a.ray, graph=a.graph,
                              figures=camp.figures, record=camp.record, say=say)
    except KeyboardInterrupt:
        say("interrupted: the cases done so far are kept; run again to resume")
        return EXIT_INTERRUPTED
    paths = summary.write(out, camp.name, results, make_figures=not a.no_figures)
    failed = [r for r in results if not r.get("success")]
    say(f"{len(results) - len(failed)}/{len(results)} cases within tolerances; "
        + ", ".join(str(p) for p in paths[:2]))
    return EXIT_FAILED if failed else EXIT_OK


def other_campaign(out: Path, cases) -> str:
    """Why ``out`` holds another campaign's cases ('' if none, or the same: it resumes)."""
    try:
        before = json.loads((out / "cases.json").read_text())
    except FileNotFoundError:
        return ""
    except (OSError, ValueError) as exc:
        return f"its cases.json is unreadable: {exc}"
    old_ids = {c.get("id") for c in before if isinstance(c, dict)}
    new_ids = {c.id for c in cases}
    if old_ids == new_ids:
        return ""
    return (f"{len(old_ids)} cases, {len(old_ids & new_ids)} of them in this one of "
            f"{len(new_ids)}")


if __name__ == "__main__":
    os.environ.setdefault("PYTHONUNBUFFERED", "1")
    sys.exit(main())
