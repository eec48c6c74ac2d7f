"""Readers and writers of PX4's topics as a release line speaks them (node-side; the table is
``releases.py``). Used by the bridge and by the tests' stand-in PX4, which plays the other side.

An endpoint has PX4's DDS type (``Px4Topic.message``: ``px4_msgs::msg::dds_::<Message>_``, the
name PX4's uXRCE-DDS client registers) and the line's fields (``Px4Topic.layout``). When they
differ (``Px4Topic.serialized``: v1.15's ``VehicleStatus`` is ``VehicleStatusV0`` here) the
samples travel as serialized CDR of the layout (``rclpy.serialization``), so the endpoint
matches PX4's and carries the line's bytes.
"""

from __future__ import annotations

from rclpy.serialization import deserialize_message, serialize_message

from coquad_px4.releases import Px4Topic
from px4_msgs import msg as px4_msg


def layout_class(topic: Px4Topic):
    """The px4_msgs class of ``topic``'s fields on its line (to build and read samples)."""
    return getattr(px4_msg, topic.layout)


class Px4Writer:
    """A publisher of ``topic`` on ``name`` (``topic.name`` in a namespace, or relative)."""

    def __init__(self, node, topic: Px4Topic, qos, name: str | None = None) -> None:
        self.topic = topic
        self.message = layout_class(topic)
        self._pub = node.create_publisher(getattr(px4_msg, topic.message), name or topic.name,
                                          qos)

    def publish(self, msg) -> None:
        """Publish ``msg``, an instance of ``self.message`` (the line's fields)."""
        self._pub.publish(serialize_message(msg) if self.topic.serialized else msg)


def px4_reader(node, topic: Px4Topic, callback, qos, name: str | None = None):
    """A subscription to ``topic`` on ``name`` whose ``callback`` receives instances of the
    line's layout (``layout_class``)."""
    dds = getattr(px4_msg, topic.message)
    if not topic.serialized:
        return node.create_subscription(dds, name or topic.name, callback, qos)
    layout = layout_class(topic)
    return node.create_subscription(
        dds, name or topic.name, lambda data: callback(deserialize_message(data, layout)), qos,
        raw=True)
