"""One diagnostic status as a DiagnosticArray: the form every coquad node publishes, and the
publisher every node publishes it with. The message form needs no rclpy (the in-process
runner writes the same statuses into its record without a ROS graph)."""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue

from coquad_ros import topics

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


class DiagnosticsPublisher:
    """A node's publisher of its ``coquad_model.status.Status`` on ``topic`` (``/diagnostics``,
    QoS TELEMETRY), one status per message."""

    def __init__(self, node, topic: str = topics.DIAGNOSTICS) -> None:
        from coquad_ros import qos
        self.node = node
        self.publisher = node.create_publisher(DiagnosticArray, topic, qos.TELEMETRY)

    def publish(self, status, stamp_ns: int | None = None) -> None:
        """Publish ``status`` stamped ``stamp_ns`` (default: the node's clock now)."""
        if stamp_ns is None:
            stamp_ns = self.node.get_clock().now().nanoseconds
        self.publisher.publish(status_message(status, stamp_ns))
