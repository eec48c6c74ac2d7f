"""The recorder's progress (the lockstep back-pressure): the newest step every per-step topic
has reached, computed once per batch and reported on entering each block of steps, however
many steps one batch moved."""

from __future__ import annotations

import rclpy
from rclpy.serialization import serialize_message

from coquad_interfaces.msg import AttitudeReference, SystemState
from coquad_ros import qos, topics
from coquad_tools.record_progress import PROGRESS_EVERY_STEPS
from coquad_tools.recorder import Recorder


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


def test_the_sims_odometry_moves_the_progress_past_a_dead_state_writer(
        ros_context, tmp_path, monkeypatch):
    """The odometry's writer is decided at its messages: the recorder may subscribe before
    the graph names the writer's node. The state's writer (an estimator) then dies: the sim's
    odometry alone carries the progress on, else the sim would be held for ever."""
    from types import SimpleNamespace

    from nav_msgs.msg import Odometry

    from coquad_ros.writers import UNKNOWN_NODE
    import coquad_tools.record_progress as record_progress
    monkeypatch.setattr(record_progress, "BEHIND_SILENT_S", 0.0)
    odom = "/" + topics.ODOMETRY
    helper = rclpy.create_node("estimator", context=ros_context)
    sim = rclpy.create_node("sim", context=ros_context)
    pubs = [helper.create_publisher(SystemState, topics.STATE, qos.CONTROL),
            sim.create_publisher(Odometry, topics.ODOMETRY, qos.TELEMETRY)]
    lagging = [True]

    class LaggingGraph(Recorder):
        """The graph as it may be at the subscription: the sim's writer not named yet."""

        def get_publishers_info_by_topic(self, topic, **kw):
            infos = super().get_publishers_info_by_topic(topic, **kw)
            if lagging[0] and topic == odom:
                return [SimpleNamespace(node_name=UNKNOWN_NODE, node_namespace="",
                                        endpoint_gid=i.endpoint_gid, qos_profile=i.qos_profile)
                        for i in infos]
            return infos
    rec = LaggingGraph(tmp_path / "run.mcap", ".*", context=ros_context)
    graph = helper.get_publishers_info_by_topic
    try:
        rec.discover()
        lagging[0] = False
        callbacks = {s.topic_name: s.callback for s in rec.subscriptions}
        assert odom in callbacks

        def info(topic, node):
            gid, = (bytes(i.endpoint_gid) for i in graph(topic) if i.node_name == node)
            return {"publisher_gid": {"data": gid}}
        state_info, odom_info = info("/" + topics.STATE, "estimator"), info(odom, "sim")
        for k in range(13):                    # the estimate to step 12, then its writer dies
            msg = SystemState()
            msg.step, msg.header.stamp.nanosec = k, k * 4_000_000
            callbacks["/" + topics.STATE](serialize_message(msg), state_info)
        for k in range(41):                    # the sim flies on (its failsafe)
            msg = Odometry()
            msg.header.stamp.nanosec = k * 4_000_000
            callbacks[odom](serialize_message(msg), odom_info)
        rec.update_progress()
        assert rec.recorded_step == 40
    finally:
        rec.destroy_node()
        helper.destroy_publisher(pubs[0])
        sim.destroy_publisher(pubs[1])
        helper.destroy_node()
        sim.destroy_node()
