#!/usr/bin/env python3
"""The faults campaign's table (docs/faults.md): each case, TLQR and PD side by side.

    python scripts/coquad_campaign.py campaigns/faults.yaml --out runs/campaigns/faults
    python scripts/faults_table.py runs/campaigns/faults
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from coquad_tools.analysis import metric_text


def _f(v) -> str:
    return metric_text(v, missing="-")


def _cell(m: dict) -> list[str]:
    fm = m.get("faults") or {}
    circle = m.get("circle") or {}
    sr = m.get("step_response") or {}
    final = None
    if sr.get("x") and sr.get("y"):
        final = (sr["x"]["final_error_m"] ** 2 + sr["y"]["final_error_m"] ** 2) ** 0.5
    return [m["verdict"]["status"], _f(fm.get("latency_s")), _f(fm.get("altitude_drop_m")),
            _f(fm.get("error_10s_m")),
            _f(fm.get("circle_radial_rms_after_m") if fm else circle.get("rms_radial_error_m")),
            _f(final)]


def table(out: Path) -> str:
    cases = json.loads((out / "cases.json").read_text())
    rows: dict[str, dict[str, list[str]]] = {}
    for c in cases:
        m = json.loads((out / "cases" / c["id"] / "metrics.json").read_text())
        rows.setdefault(c["factors"]["case"], {})[c["controller"]] = _cell(m)
    head = ["verdict", "acted after [s]", "altitude drop [m]", "error 10 s later [m]",
            "circle RMS radial (after the fault) [m]", "final error [m]"]
    lines = ["| case | " + " | ".join(f"{h} TLQR / PD" for h in head) + " |",
             "|---|" + "---|" * len(head)]
    for name, by in rows.items():
        t, p = by.get("tlqr", ["-"] * len(head)), by.get("pd", ["-"] * len(head))
        lines.append(f"| {name} | " + " | ".join(f"{a} / {b}" for a, b in zip(t, p)) + " |")
    return "\n".join(lines)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("campaign_dir", type=Path)
    print(table(ap.parse_args().campaign_dir))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
