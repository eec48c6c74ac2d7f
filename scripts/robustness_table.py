#!/usr/bin/env python3
"""The comparison table and overlay figures of docs/robustness.md from a flown
campaigns/wind.yaml: per controller form and condition, the final horizontal and
altitude errors (mean over the last 5 s, as the targets say), the RMS position tracking error
(against the position reference), the peak agent thrust and the saturated time.

    python scripts/coquad_campaign.py campaigns/wind.yaml --out runs/campaigns/wind
    python scripts/robustness_table.py runs/campaigns/wind --figures docs/figures/robustness
"""

from __future__ import annotations

import argparse
import csv
import json
from pathlib import Path

import numpy as np

LABEL = {("tlqr", "paper"): "TLQR", ("tlqr", "integral"): "TLQR + I",
         ("pd", "paper"): "PD", ("pd", "integral"): "PD + I"}


def case_numbers(d: Path) -> dict:
    from coquad_tools.recording import read_run
    f = read_run(d)
    run = json.loads((d / "run.json").read_text())
    m = json.loads((d / "metrics.json").read_text())
    goal = np.asarray(run["goal_ned_m"])
    t, p = f.state.t_s, f.state["position_ned_m"]
    last = t >= t[-1] - 5.0
    e_h = np.hypot(p[:, 0] - goal[0], p[:, 1] - goal[1])
    return {"t": t, "e_h": e_h,
            "final_h_m": float(e_h[last].mean()),
            "final_z_m": float(np.abs(p[last, 2] - goal[2]).mean()),
            "rms_m": m["tracking"]["position_error_norm_rms_m"],
            "peak_thrust_n": max(a["thrust_peak_n"] for a in m["agents"].values()),
            "saturated_s": m["saturation"]["any_s"]}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("campaign", type=Path)
    ap.add_argument("--figures", type=Path, default=None)
    a = ap.parse_args()
    rows = list(csv.DictReader(open(a.campaign / "summary.csv")))
    conditions = list(dict.fromkeys(r["condition"] for r in rows))
    got = {}
    for r in rows:
        got[(LABEL[(r["controller"], r["form"])], r["condition"])] = case_numbers(
            a.campaign / "cases" / r["id"])
    print("| condition | controller | final horizontal [m] | final altitude [m] | "
          "RMS tracking [m] | peak agent thrust [N] | saturated [s] |")
    print("|---|---|---|---|---|---|---|")
    for c in conditions:
        for lab in LABEL.values():
            n = got[(lab, c)]
            print(f"| {c} | {lab} | {n['final_h_m']:.3f} | {n['final_z_m']:.4f} | "
                  f"{n['rms_m']:.3f} | {n['peak_thrust_n']:.2f} | {n['saturated_s']:.2f} |")
    if a.figures:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        a.figures.mkdir(parents=True, exist_ok=True)
        for c in conditions:
            fig, ax = plt.subplots(figsize=(7, 3.2))
            for lab in LABEL.values():
                n = got[(lab, c)]
                ax.plot(n["t"], n["e_h"], label=lab, lw=1)
            ax.set_yscale("log")
            ax.set_ylim(1e-4, 100)
            ax.set_xlabel("t [s]")
            ax.set_ylabel("horizontal distance to goal [m]")
            ax.set_title(c)
            ax.axhline(0.10, color="k", ls=":", lw=0.8)
            ax.grid(True, which="both", alpha=0.3)
            ax.legend(fontsize=8)
            fig.tight_layout()
            name = c.replace(" + ", "_").replace(" ", "_")
            fig.savefig(a.figures / f"{name}.png", dpi=90)
            plt.close(fig)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
