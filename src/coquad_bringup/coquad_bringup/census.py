"""Isolation: a graph refuses a domain that already holds coquad nodes it did not start.

Two graphs on one domain and namespace would pair up (one start call starts both sims, each
controller hears both plants), so the launcher counts the coquad nodes it discovers in its
namespace before it starts any node, and again while it runs. Nodes stated to run elsewhere
(``--without NODE``; with ``--only``, every node not started here) may be there, once each.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterable

from coquad_ros.graph import NODE_NAMES

LAUNCHER = "launcher"


def _full(name: str, namespace: str) -> str:
    ns = "/" + namespace.strip("/") if namespace.strip("/") else ""
    return f"{ns}/{name}"


def _in_namespace(nodes: Iterable[tuple[str, str]], namespace: str) -> Counter:
    ns = "/" + namespace.strip("/") if namespace.strip("/") else "/"
    return Counter(name for name, node_ns in nodes if (node_ns or "/") == ns)


def before_start(nodes: Iterable[tuple[str, str]], namespace: str,
                 elsewhere: set[str], distributed: bool) -> list[str]:
    """Coquad nodes already in the namespace that this launcher must not share it with.

    ``nodes``: (name, namespace) of every node discovered; ``elsewhere``: nodes the run expects
    from another host or a driver; ``distributed``: other launchers are expected (``--only``).
    """
    seen = _in_namespace(nodes, namespace)
    allowed = set(elsewhere) | ({LAUNCHER} if distributed else set())
    found = [_full(n, namespace) for n in (*NODE_NAMES, LAUNCHER)
             if seen[n] and (n not in allowed or seen[n] > 1)]
    return found


def duplicates(nodes: Iterable[tuple[str, str]], namespace: str, distributed: bool,
               respawned: dict[str, int] | None = None,
               planned: Iterable[str] | None = None) -> list[str]:
    """Coquad node names that appear more than once in the namespace (two graphs met), and
    with ``planned`` (the roles of this flight: started here or elsewhere) a role's name
    that the flight does not have: such a node would be taken for that role's writer
    (coquad_ros.writers: the estimator's ``coquad/state`` in a flight without estimator).
    ``respawned``: node -> times this launcher started it again; a killed process's node
    stays in the graph until DDS notices it is gone, so those extra copies are expected."""
    seen = _in_namespace(nodes, namespace)
    names = NODE_NAMES if distributed else (*NODE_NAMES, LAUNCHER)
    extra = respawned or {}
    out = [f"{_full(n, namespace)} x{seen[n]}" for n in names
           if seen[n] > 1 + extra.get(n, 0)]
    if planned is not None:
        out += [f"{_full(n, namespace)} (not in this flight)" for n in NODE_NAMES
                if seen[n] and n not in set(planned)]
    return out


def refusal(found: list[str], domain: int | None) -> str:
    where = f"domain {domain if domain is not None else 0}"
    return (f"{where} already holds coquad nodes this launcher did not start: "
            f"{', '.join(found)} (another graph?); pick another --domain-id or --namespace, "
            "or name the nodes that run elsewhere with --without NODE (or --only)")
