"""Parse the tables of docs/interfaces.md (the topic contract) for the contract tests."""

from __future__ import annotations

from pathlib import Path
import re

DOC = Path(__file__).resolve().parents[1] / "docs" / "interfaces.md"


def _table(section: str) -> list[list[str]]:
    text = DOC.read_text(encoding="utf-8")
    m = re.search(rf"^## {re.escape(section)}\n(.*?)(?=^## |\Z)", text, re.S | re.M)
    if not m:
        raise AssertionError(f"docs/interfaces.md has no section '## {section}'")
    rows = [line for line in m.group(1).splitlines() if line.startswith("|")]
    return [[c.strip() for c in r.strip("|").split("|")] for r in rows[2:]]   # skip header


def _names(cell: str) -> tuple[str, ...]:
    return tuple(sorted(n.strip() for n in cell.split(",") if n.strip()))


def documented_nodes() -> dict[str, tuple[str, str]]:
    """node -> (package, executable)."""
    return {r[0]: (r[1], r[2]) for r in _table("Nodes")}


def documented_topics(n_agents: int) -> dict[str, dict]:
    """Fully qualified topic -> {type, qos, publishers, subscribers}, agent rows expanded."""
    out = {}
    for name, type_, qos, pubs, subs in _table("Topics"):
        for j in (range(1, n_agents + 1) if "agent_j" in name else [None]):
            topic = name.replace("agent_j", f"agent_{j}") if j else name
            out[topic] = {"type": type_, "qos": qos, "publishers": _names(pubs),
                          "subscribers": _names(subs)}
    return out


def documented_services() -> dict[str, tuple[str, str]]:
    """service -> (type, server)."""
    return {r[0]: (r[1], r[2]) for r in _table("Services")}


def documented_qos() -> dict[str, tuple[str, str, str]]:
    """profile -> (reliability, durability, history)."""
    return {r[0]: (r[1], r[2], r[3]) for r in _table("QoS profiles")}
