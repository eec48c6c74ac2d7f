"""Every coquad message type crosses a process boundary."""

import subprocess
import sys

import numpy as np
import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor

from coquad_interfaces import msg as cm
from coquad_ros import qos

MESSAGE_TYPES = ["AgentCommand", "SystemState", "AttitudeReference", "PositionReference",
                 "SystemCommand", "TrackingError"]


def filled(name: str):
    """An instance with every numeric field set to a distinct, recognisable value."""
    m = getattr(cm, name)()
    value = 1.0
    for field, kind in m.get_fields_and_field_types().items():
        if kind.startswith("double["):
            setattr(m, field, np.arange(3) + value)
        elif kind == "double":
            setattr(m, field, value)
        elif kind == "uint64":
            setattr(m, field, 42)
        elif kind == "boolean":
            setattr(m, field, True)
        value += 10.0
    m.header.frame_id = name
    return m


def publish_every_type() -> None:
    """The other process of the test below: ``python test_interfaces.py`` publishes one
    filled message of every type on iface/<Type> at 20 Hz until interrupted."""
    rclpy.init()
    node = rclpy.create_node("iface_publisher")
    pubs = {n: node.create_publisher(getattr(cm, n), "iface/" + n, qos.CONTROL)
            for n in MESSAGE_TYPES}

    def tick():
        for n, p in pubs.items():
            p.publish(filled(n))
    node.create_timer(0.05, tick)
    ex = SingleThreadedExecutor()
    ex.add_node(node)
    try:
        ex.spin()
    except KeyboardInterrupt:
        pass


@pytest.mark.graph
def test_every_message_type_between_two_processes(ros_context):
    proc = subprocess.Popen([sys.executable, __file__])
    node = rclpy.create_node("iface_subscriber", context=ros_context)
    futures = {}
    for name in MESSAGE_TYPES:
        fut = rclpy.task.Future()
        futures[name] = fut
        node.create_subscription(getattr(cm, name), "iface/" + name,
                                 lambda m, f=fut: f.done() or f.set_result(m), qos.CONTROL)
    ex = SingleThreadedExecutor(context=ros_context)
    ex.add_node(node)
    try:
        for name, fut in futures.items():
            ex.spin_until_future_complete(fut, timeout_sec=30.0)
            assert fut.done(), f"no {name} received from the other process within 30 s"
            got, want = fut.result(), filled(name)
            for field in want.get_fields_and_field_types():
                np.testing.assert_array_equal(np.asarray(getattr(got, field) if field != "header"
                                                         else got.header.frame_id),
                                              np.asarray(getattr(want, field) if field != "header"
                                                         else want.header.frame_id))
    finally:
        proc.terminate()
        proc.wait(timeout=10)
        node.destroy_node()


if __name__ == "__main__":
    publish_every_type()
