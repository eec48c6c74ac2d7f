"""One diagnostic status as a DiagnosticArray: the form every coquad node publishes."""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue

OK, WARN, ERROR = DiagnosticStatus.OK, DiagnosticStatus.WARN, DiagnosticStatus.ERROR


def status_array(name: str, level: bytes, message: str,
                 values: Iterable[tuple[str, Any]]) -> DiagnosticArray:
    """A DiagnosticArray holding one status; values are stringified (the caller stamps it)."""
    status = DiagnosticStatus(name=name, hardware_id="coquad", level=level, message=message,
                              values=[KeyValue(key=k, value=str(v)) for k, v in values])
    return DiagnosticArray(status=[status])
