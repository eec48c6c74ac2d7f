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


def status_message(status, stamp_ns: int | None = None) -> DiagnosticArray:
    """A ``coquad_model.status.Status`` as the DiagnosticArray nodes publish (stamped
    ``stamp_ns`` when given, else the caller stamps it)."""
    arr = status_array(status.name, bytes([status.level]), status.message, status.values)
    if stamp_ns is not None:
        arr.header.stamp.sec, arr.header.stamp.nanosec = divmod(stamp_ns, 1_000_000_000)
    return arr
