"""The recorder's progress (the lockstep back-pressure): the newest step every per-step topic
has reached, computed once per batch and reported on entering each block of steps, however
many steps one batch moved."""

from __future__ import annotations

import rclpy
from rclpy.serialization import serialize_message

from coquad_interfaces.msg import AttitudeReference, SystemState
from coquad_ros import qos, topics
from coquad_tools.recorder import PROGRESS_EVERY_STEPS, Recorder


def test_progress_is_the_slowest_topic_reported_once_per_block(ros_context, tmp_path):
    writers = [(topics.STATE, SystemState), (topics.REFERENCE, AttitudeReference)]
    helper = rclpy.create_node("writers", context=ros_context)
    pubs = [helper.create_publisher(t, name, qos.CONTROL) for name, t in writers]
    rec = Recorder(tmp_path / "run.mcap", ".*", context=ros_context)
    try:
        rec.discover()
        callbacks = {s.topic_name: s.callback for s in rec.subscriptions}
        assert {"/" + name for name, _ in writers} <= set(callbacks)
        # the message info of the helper's writers (the one writer of each: a replaced role's)
        infos = {name: {"publisher_gid": {"data": bytes(i.endpoint_gid)}}
                 for name, _ in writers for i in rec.get_publishers_info_by_topic("/" + name)
                 if i.node_name == "writers"}
        sent = []
        progress, = (p for p in rec.publishers if p.topic_name == "/" + topics.RECORD_PROGRESS)
        progress.publish = lambda m: sent.append((m.step, m.messages))   # reused msg

        def batch(state_to: int, reference_to: int) -> None:
            for name, t, last in ((topics.STATE, SystemState, state_to),
                                  (topics.REFERENCE, AttitudeReference, reference_to)):
                for k in range(batch.reached.get(name, -1) + 1, last + 1):
                    msg = t()
                    msg.step = k
                    msg.header.stamp.nanosec = k * 4_000_000
                    callbacks["/" + name](serialize_message(msg), infos[name])
                batch.reached[name] = last
            rec.update_progress()
        batch.reached = {}

        batch(12, 11)                          # one batch: 0..12 and 0..11
        assert rec.recorded_step == 11 and [k for k, _ in sent] == [11]
        batch(16, 15)                          # still in the block 10..19: no report
        assert rec.recorded_step == 15 and len(sent) == 1
        batch(23, 2 * PROGRESS_EVERY_STEPS + 3)   # jumps over 20: reported on entering 20..29
        assert [k for k, _ in sent] == [11, 23]
        assert sent[-1][1] == 24 + 24          # every message written so far
    finally:
        rec.destroy_node()
        for p in pubs:
            helper.destroy_publisher(p)
        helper.destroy_node()
