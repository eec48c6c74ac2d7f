#!/usr/bin/env python3
"""Per-file pytest time from JUnit XML files (``pytest --junitxml=FILE``), slowest first.

    python scripts/test_times.py before.xml                # one run: file, tests, seconds
    python scripts/test_times.py before.xml after.xml      # side by side, with the change

A file's time is the sum of its tests' times (setup and teardown included, as pytest
reports them); the total line adds them all, so it is pytest's time without collection.
"""

from __future__ import annotations

import argparse
from collections import defaultdict
from pathlib import Path
import xml.etree.ElementTree as ET

ROOT = Path(__file__).resolve().parents[1]


def test_file(classname: str) -> str:
    """The test file of a JUnit classname (``test.test_x`` or ``test.test_x.TestClass``)."""
    parts = classname.split(".")
    for n in range(len(parts), 0, -1):
        path = Path(*parts[:n]).with_suffix(".py")
        if (ROOT / path).is_file():
            return path.as_posix()
    return classname


def per_file(xml: Path) -> dict[str, tuple[int, float]]:
    """File -> (tests, seconds) of one JUnit XML file."""
    tests: dict[str, int] = defaultdict(int)
    seconds: dict[str, float] = defaultdict(float)
    for case in ET.parse(xml).getroot().iter("testcase"):
        f = test_file(case.get("classname", ""))
        tests[f] += 1
        seconds[f] += float(case.get("time", 0.0))
    return {f: (tests[f], seconds[f]) for f in tests}


def mmss(s: float) -> str:
    return f"{int(s // 60)}:{s % 60:04.1f}"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("xml", nargs="+", type=Path, help="one or two JUnit XML files")
    ap.add_argument("--top", type=int, default=0, help="only the N slowest files (0: all)")
    args = ap.parse_args(argv)
    if len(args.xml) > 2:
        ap.error("at most two files: before and after")
    runs = [per_file(x) for x in args.xml]
    files = sorted(set().union(*runs), key=lambda f: -max(r.get(f, (0, 0.0))[1] for r in runs))
    if args.top:
        files = files[:args.top]
    head = "| file | " + " | ".join(f"tests ({x.name}) | s ({x.name})" for x in args.xml)
    head += " | change [s] |" if len(runs) == 2 else " |"
    print(head)
    print("|---|" + "---:|---:|" * len(runs) + ("---:|" if len(runs) == 2 else ""))
    for f in files:
        cells = [r.get(f, (0, 0.0)) for r in runs]
        row = f"| {f} | " + " | ".join(f"{n} | {s:.1f}" for n, s in cells)
        row += f" | {cells[1][1] - cells[0][1]:+.1f} |" if len(runs) == 2 else " |"
        print(row)
    totals = [(sum(n for n, _ in r.values()), sum(s for _, s in r.values())) for r in runs]
    row = "| **total** | " + " | ".join(f"{n} | {s:.1f} ({mmss(s)})" for n, s in totals)
    row += f" | {totals[1][1] - totals[0][1]:+.1f} |" if len(runs) == 2 else " |"
    print(row)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
