"""A node's ROS clock driven by the stamps of its step input instead of a ``/clock`` reader.

With ``use_sim_time`` true, rclpy's time source subscribes to ``/clock``: one more delivery,
two more wake-ups (the DDS receive thread, then the executor) and a Python callback per step
in every process on the lockstep path, for a time those nodes already receive. Every message
of step k carries the sim's t_k, the value ``/clock`` carries for that step
(docs/interfaces.md), so the node sets its clock from that stamp and drops the ``/clock``
reader: ``node.get_clock().now()`` is sim time as before, and it is exactly the time of the
step being handled (``/clock`` may run one step ahead of a node's queue). With
``use_sim_time`` false nothing changes: the node keeps the wall clock; set true again at run
time, the time source's new ``/clock`` reader is dropped again.
"""

from __future__ import annotations

from rclpy.clock import ClockType
from rclpy.node import Node
from rclpy.time import Time
from rclpy.time_source import CLOCK_TOPIC

__all__ = ["StepClock"]


class StepClock:
    """Sets ``node``'s ROS clock from the stamps it is given (``tick``)."""

    def __init__(self, node: Node) -> None:
        self._node = node
        self._clock = node.get_clock()
        self._drop_reader()
        node.add_post_set_parameters_callback(self._on_parameters)

    def _drop_reader(self) -> None:
        for sub in list(self._node.subscriptions):
            if sub.topic_name == CLOCK_TOPIC:
                self._node.destroy_subscription(sub)     # rclpy's time source's reader

    def _on_parameters(self, params) -> None:
        if any(p.name == "use_sim_time" for p in params):
            self._drop_reader()

    def tick(self, stamp) -> None:
        """The node now handles the step stamped ``stamp`` (builtin_interfaces/Time)."""
        self._clock.set_ros_time_override(Time.from_msg(stamp))

    def tick_ns(self, stamp_ns: int) -> None:
        """The node now handles the step stamped ``stamp_ns`` [ns]."""
        self._clock.set_ros_time_override(Time(nanoseconds=stamp_ns,
                                               clock_type=ClockType.ROS_TIME))
