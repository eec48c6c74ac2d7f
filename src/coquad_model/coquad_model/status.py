"""A node's status as a value: what a core returns and a node publishes on ``/diagnostics``
(``coquad_ros.diagnostics.status_message``). Pure: no message types, so that the cores that
make statuses never import ROS."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

#: levels of diagnostic_msgs/DiagnosticStatus
OK, WARN, ERROR = 0, 1, 2


@dataclass(frozen=True)
class Status:
    """One status: ``name`` (the status's name on /diagnostics), ``level`` (OK, WARN, ERROR),
    a human ``message`` and key-values (stringified when published)."""

    name: str
    level: int
    message: str
    values: tuple[tuple[str, Any], ...]


@dataclass(frozen=True)
class Event:
    """Something a core noticed that a node logs: ``key`` groups events for throttling,
    ``level`` ``info``, ``warning`` or ``error``."""

    key: str
    level: str
    text: str
