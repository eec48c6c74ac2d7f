"""The PX4 stand-in plant's start, on one rclpy context (no graph): a bridge that matches a
vehicle's odometry only after state 0 went out still hears of it."""

from __future__ import annotations

import time

from coquad_px4 import qos_ros
from coquad_px4 import topics as px4_topics
from coquad_px4.messages_ros import px4_class
from coquad_testing.px4_standin import ODOMETRY_RESEND_S, Px4StandInPlant
from coquad_testing.standins import default_model


def _spin_until(executor, done, timeout_s: float) -> bool:
    deadline = time.monotonic() + timeout_s
    while not done() and time.monotonic() < deadline:
        executor.spin_once(timeout_sec=0.05)
    return done()


def test_held_at_state_0_a_vehicle_not_heard_from_gets_its_odometry_again(ros_context,
                                                                           spin_nodes):
    import rclpy
    from std_srvs.srv import Trigger

    from coquad_ros import topics

    plant = Px4StandInPlant(default_model(), 1.0, context=ros_context)
    peer = rclpy.create_node("late_bridge", context=ros_context)
    ex = spin_nodes(plant, peer)
    client = peer.create_client(Trigger, "/" + topics.START)
    assert client.wait_for_service(timeout_sec=10.0)
    fut = client.call_async(Trigger.Request())
    assert _spin_until(ex, fut.done, 10.0) and fut.result().success
    # a reader of vehicle 1's odometry that comes after state 0's sample went out
    v1, v2 = plant.vehicles
    t = plant.release.topic(px4_topics.VEHICLE_ODOMETRY)
    heard: list[int] = []
    peer.create_subscription(px4_class(t), f"{v1.ns}/{t.name}",
                             lambda msg: heard.append(msg.timestamp_sample), qos_ros.PX4_READER)
    assert _spin_until(ex, lambda: len(heard) >= 1, 5.0 + 2 * ODOMETRY_RESEND_S), \
        "state 0's odometry was never sent again"
    assert set(heard) == {0} and plant.step == 0
    # heard from: no more
    v1.cmdr.on_heartbeat(time.monotonic(), True)     # the plant's steady clock
    n = len(heard)
    _spin_until(ex, lambda: False, 3 * ODOMETRY_RESEND_S)
    assert len(heard) <= n + 1                 # at most one already on its way
