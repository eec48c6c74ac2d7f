"""Read the tables of a topic contract document (coquad's is docs/interfaces.md).

A driver or a replacement node can check itself against the same tables the coquad tests use.
"""

from __future__ import annotations

from pathlib import Path
import re


class ContractDoc:
    """The Nodes, Topics, Services and QoS profiles tables of one markdown contract."""

    def __init__(self, path: Path):
        self.path = Path(path)
        self._text = self.path.read_text(encoding="utf-8")

    def _table(self, section: str) -> list[list[str]]:
        m = re.search(rf"^## {re.escape(section)}\n(.*?)(?=^## |\Z)", self._text, re.S | re.M)
        if not m:
            raise AssertionError(f"{self.path} has no section '## {section}'")
        rows = [line for line in m.group(1).splitlines() if line.startswith("|")]
        return [[c.strip() for c in r.strip("|").split("|")] for r in rows[2:]]  # skip header

    def nodes(self) -> dict[str, tuple[str, str]]:
        """node -> (package, executable)."""
        return {r[0]: (r[1], r[2]) for r in self._table("Nodes")}

    def topics(self, n_agents: int) -> dict[str, dict]:
        """Fully qualified topic -> {type, qos, publishers, subscribers,
        optional_subscribers}, agent rows expanded. An optional subscriber is written with the
        parameter that makes it read in parentheses: ``allocator (faults.detect)``."""
        out = {}
        for name, type_, qos, pubs, subs in self._table("Topics"):
            for j in (range(1, n_agents + 1) if "agent_j" in name else [None]):
                topic = name.replace("agent_j", f"agent_{j}") if j else name
                out[topic] = _row(type_, qos, pubs, subs)
        return out

    def sensing_topics(self, n_agents: int, sensing: str) -> dict[str, dict]:
        """The topics with a sensing profile: the ``Topics`` table, its rows
        replaced and completed by those of ``Topics with sensing`` whose profiles cell names
        ``sensing``; ``ideal`` is the ``Topics`` table."""
        out = self.topics(n_agents)
        if sensing == "ideal":
            return out
        for profiles, name, type_, qos, pubs, subs in self._table("Topics with sensing"):
            if sensing not in _names(profiles):
                continue
            for j in (range(1, n_agents + 1) if "agent_j" in name else [None]):
                topic = name.replace("agent_j", f"agent_{j}") if j else name
                out[topic] = _row(type_, qos, pubs, subs)
        return out

    def services(self) -> dict[str, tuple[str, str]]:
        """service -> (type, server)."""
        return {r[0]: (r[1], r[2]) for r in self._table("Services")}

    def qos(self) -> dict[str, tuple[str, str, str]]:
        """profile -> (reliability, durability, history)."""
        return {r[0]: (r[1], r[2], r[3]) for r in self._table("QoS profiles")}


def _names(cell: str) -> tuple[str, ...]:
    return tuple(sorted(n.strip() for n in cell.split(",") if n.strip()))


def _row(type_: str, qos: str, pubs: str, subs: str) -> dict:
    """One topic's row: the subscribers cell split into the readers that always read and the
    optional ones (``name (parameter)``)."""
    names = _names(subs)
    return {"type": type_, "qos": qos, "publishers": _names(pubs),
            "subscribers": tuple(n for n in names if "(" not in n),
            "optional_subscribers": tuple(sorted(n.split("(")[0].strip()
                                         for n in names if "(" in n))}
