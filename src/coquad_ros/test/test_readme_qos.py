"""The QoS table of this package's README is qos.py's: every profile it defines, each with its
reliability, durability and history, and nothing else."""

from __future__ import annotations

from pathlib import Path
import re

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from coquad_ros import qos

README = Path(__file__).resolve().parents[1] / "README.md"
RELIABILITY = {ReliabilityPolicy.RELIABLE: "reliable",
               ReliabilityPolicy.BEST_EFFORT: "best effort"}
DURABILITY = {DurabilityPolicy.VOLATILE: "volatile",
              DurabilityPolicy.TRANSIENT_LOCAL: "transient local"}


def _described(p: QoSProfile) -> tuple[str, str, str]:
    history = ("keep all" if p.history == HistoryPolicy.KEEP_ALL
               else f"keep last {p.depth}")
    return RELIABILITY[p.reliability], DURABILITY[p.durability], history


def test_the_readme_lists_every_profile_as_defined():
    rows = {}
    for line in README.read_text().splitlines():
        m = re.match(r"\| `([A-Z_]+)` \| ([^|]+) \| ([^|]+) \| ([^|]+) \|", line)
        if m:
            rows[m.group(1)] = tuple(x.strip() for x in m.groups()[1:])
    defined = {name: _described(p) for name, p in vars(qos).items()
               if isinstance(p, QoSProfile) and not name.startswith("_")}
    assert rows == defined
