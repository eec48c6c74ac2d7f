"""recorder: write every topic of the coquad graph to an MCAP file (ros2msg schemas, CDR).

Subscribes to every topic it discovers (every /agent_j/cmd included), taking the serialized
bytes as they come (no deserialisation in the hot path), and writes them with the full message
definitions, so that Foxglove, PlotJuggler and ``ros2 bag`` open the file. ``/clock`` is not
recorded: its t_k is the stamp of state k (``ros2 bag play --clock`` makes a clock again), and
a reader would cost the sim one more delivery per step. ``log_time`` is the time at receipt:
with ``use_sim_time`` the sim time of the newest state (or ground truth) received, parsed from
its CDR bytes, else the wall clock. The recorder turns ``use_sim_time`` off on itself, so that
rclpy's time source drops its ``/clock`` reader (its timers run on the wall clock).

    ros2 run coquad_tools recorder --out run.mcap [--topics-regex '.*'] [ROS args]

It is part of the step protocol's back-pressure (docs/interfaces.md): it publishes
``coquad/record_progress``, the newest step that every per-step topic it has seen has reached
in the record (``coquad_ros.graph.STEP_TOPICS``, agent commands, and by its stamps the
odometry; ``coquad_tools.record_progress``), on entering each block of
``record_progress.PROGRESS_EVERY_STEPS`` steps and every ``PROGRESS_PERIOD_S`` if it moved.
In lockstep the sim does not run further ahead than ``sim.record_window_steps``, so no
writer's history (``CONTROL``/``TELEMETRY``: keep last 100) is overwritten before the
recorder has it, however busy the machine, and a sample the transport dropped is repaired
(DDS resends it) before it could be lost: the sim waits for it.

Every ``FLUSH_PERIOD_S`` of wall time the chunk in progress is written out, so a crash (the
recorder killed, the machine down) loses at most that much; ``coquad_tools.record_repair``
makes such a file complete again (the launcher does it). A write that fails (disk full) stops
the recording with one line and exit code 3; what was flushed before stays readable.

A contract topic is recorded from its planned writer only (``coquad_ros.writer_gate``): a
foreign writer's messages are not written, so they never count as the flight; who they came
from and how many were refused is the record's metadata ``REFUSED_METADATA`` (topic and
writer -> count; written at each flush that has news, and at the end), which the verdict
reads.

On SIGINT or SIGTERM it first drains what DDS has already delivered (until no message came
for ``DRAIN_QUIET_S``), then closes the file and prints one line per topic with its count.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
import re
import signal
import sys
import time

from mcap.writer import CompressionType, Writer
import rclpy
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

from coquad_interfaces.msg import RecordProgress
from coquad_ros import qos, topics
from coquad_ros.graph import (
    AGENT_COMMAND_PATTERN,
    STAMPED_STEP_TOPICS,
    STEP_TOPICS,
    resolve,
)
from coquad_ros.msgdefs import message_class, message_definition
from coquad_ros.node_main import make_executor
from coquad_ros.wire import header_step, stamp_ns
from coquad_ros.writer_gate import WriterGate
from coquad_ros.writers import UNKNOWN_NODE
from coquad_tools.record_progress import ProgressTracker
from coquad_tools.recording import REFUSED_METADATA

# Discovery is periodic: topics that appear later (a node started late) are still recorded.
DISCOVERY_PERIOD_S = 0.2
FLUSH_PERIOD_S = 1.0
PROGRESS_PERIOD_S = 0.2
EXIT_WRITE_FAILED = 3
DRAIN_QUIET_S, DRAIN_MAX_S = 0.3, 10.0
#: [s] the recorder takes what came in batches this far apart: one wake-up of its thread per
#: batch instead of one per message (it only listens; the back-pressure window is 50 steps)
BATCH_PERIOD_S = 0.005
DRAIN_BATCH_MAX = 10_000
SKIP = ("/rosout", "/parameter_events")
#: not recorded (see the module docstring)
NOT_RECORDED = (topics.CLOCK,)


class Recorder(Node):
    def __init__(self, out: Path, topics_regex: str, **kwargs):
        super().__init__("recorder", **kwargs)
        self._pattern = re.compile(topics_regex)
        self._file = open(out, "wb")
        self._writer = Writer(self._file, compression=CompressionType.ZSTD)
        self._writer.start(profile="ros2", library="coquad_tools.recorder")
        self._channels: dict[str, int] = {}
        self._schemas: dict[str, int] = {}
        self.counts: dict[str, int] = {}
        self.received = 0          # messages taken, every topic (written or not)
        self._subs = []
        self.writers = WriterGate(self)
        self._refused_written: list = []    # the refusals the metadata holds
        self.last_message_wall = time.monotonic()
        self._sim_time = bool(self.get_parameter("use_sim_time").value)
        #: [ns] sim time: the stamp of the newest state or ground truth (sim time only)
        self.sim_time_ns = 0
        #: the write error that stopped the recording (disk full), else None
        self.failed: OSError | None = None
        ns = self.get_namespace()
        self._step_topics = {resolve(t, ns) for t in STEP_TOPICS}
        self._stamped_topics = {resolve(t, ns) for t in STAMPED_STEP_TOPICS}
        self._state_topic = resolve(topics.STATE, ns)
        self._time_topics = {self._state_topic, resolve(topics.GROUND_TRUTH, ns)}
        #: (step, stamp [ns]) of the newest state: how the stamps of /clock and the odometry
        #: map to steps
        self._step_stamp: tuple[int, int] | None = None
        self._agent_topic = re.compile(re.escape(resolve("", ns)) + AGENT_COMMAND_PATTERN + "$")
        self.progress = ProgressTracker()
        self._progress_msg = RecordProgress()
        self._progress_pub = self.create_publisher(RecordProgress, topics.RECORD_PROGRESS,
                                                   qos.CONTROL)
        if self._sim_time:
            self.set_parameters([Parameter("use_sim_time", Parameter.Type.BOOL, False)])
        self.create_timer(PROGRESS_PERIOD_S, self._publish_progress, clock=rclpy.clock.Clock())
        self.create_timer(FLUSH_PERIOD_S, self._flush, clock=rclpy.clock.Clock())
        self.create_timer(DISCOVERY_PERIOD_S, self.discover,
                          clock=rclpy.clock.Clock())  # wall clock: discovery before /clock runs
        self.discover()

    def discover(self) -> None:
        """Subscribe to the topics that have appeared (every ``DISCOVERY_PERIOD_S``)."""
        if self.failed is not None:
            return
        for name, types in self.get_topic_names_and_types():
            if name in self._channels or name.endswith(SKIP) or name in NOT_RECORDED \
                    or not self._pattern.fullmatch(name):
                continue
            if not self.count_publishers(name):
                continue
            self._add(name, types[0])

    def _set_time(self, data: bytes) -> int:
        ns = stamp_ns(data)
        if ns > self.sim_time_ns:
            self.sim_time_ns = ns
        return self.sim_time_ns

    def _add(self, topic: str, type_name: str) -> None:
        if type_name not in self._schemas:
            self._schemas[type_name] = self._writer.register_schema(
                name=type_name, encoding="ros2msg",
                data=message_definition(type_name).encode())
        channel = self._writer.register_channel(
            topic=topic, message_encoding="cdr", schema_id=self._schemas[type_name],
            metadata={"offered_qos_profiles": ""})
        self._channels[topic] = channel
        self.counts[topic] = 0
        msg_type = message_class(type_name)
        write = self._writer.add_message
        counts = self.counts
        monotonic = time.monotonic
        if not self._sim_time:
            def stamp(_data) -> int:
                return time.time_ns()      # the ROS time of a node without sim time
        elif topic in self._time_topics:
            stamp = self._set_time
        else:
            def stamp(_data) -> int:
                return self.sim_time_ns
        track = self._tracker(topic)
        step_of = header_step if (topic in self._step_topics
                                  or self._agent_topic.match(topic)) else None

        def on_message(data: bytes, channel=channel, topic=topic) -> None:
            self.received += 1
            self.last_message_wall = monotonic()
            t = stamp(data)
            try:
                write(channel_id=channel, log_time=t, publish_time=t, data=data,
                      sequence=counts[topic])
            except OSError as exc:
                self._fail(exc)
                return
            counts[topic] += 1
            if track is not None:
                track(data)

        self._subs.append(self.create_subscription(
            msg_type, topic, self.writers.wrap(topic, on_message, step_of),
            self._profile_for(topic), raw=True))

    def _profile_for(self, topic: str) -> QoSProfile:
        """RECORDER, transient local where every writer offers it: their history then reaches
        the recorder even if a writer matched it only after its first samples (nothing lost);
        best effort where every writer is (no reliable reader matches those); volatile
        otherwise, which matches any writer (a driver's, a tool's)."""
        infos = self.get_publishers_info_by_topic(topic)
        if infos and all(i.qos_profile.reliability == ReliabilityPolicy.BEST_EFFORT
                         for i in infos):
            # a reliable reader does not match a best-effort writer (PX4's uXRCE-DDS ones)
            return qos.keep_last(qos.RECORDER.depth, ReliabilityPolicy.BEST_EFFORT,
                                 DurabilityPolicy.VOLATILE)
        if infos and all(i.qos_profile.durability == DurabilityPolicy.TRANSIENT_LOCAL
                         for i in infos):
            return qos.keep_last(qos.RECORDER.depth, qos.RECORDER.reliability,
                                 DurabilityPolicy.TRANSIENT_LOCAL)
        return qos.RECORDER

    def _tracker(self, topic: str):
        """What a message of ``topic`` says of the record's progress (None: nothing)."""
        reached = self.progress.reached
        if topic in self._step_topics or self._agent_topic.match(topic):
            is_state = topic == self._state_topic

            def track(data: bytes) -> None:
                k = header_step(data)
                reached(topic, k, self.last_message_wall)
                if is_state and k > 0:
                    self._step_stamp = (k, stamp_ns(data))
        elif topic in self._stamped_topics:
            # the step from the stamp, not from a count: a subscription that matched after
            # the first messages (or a sample the transport lost for good) would leave a count
            # behind for ever and hold the sim back with it. Only the sim's: a replacement
            # plant may stamp the odometry at its own pace. Decided at the messages: the graph
            # may not name the writer yet at the subscription, and a sim's topic left untracked
            # would hold the sim for ever once the state's writer (an estimator) dies.
            sim_writer = self._written_by_sim(topic)

            def track(data: bytes) -> None:
                nonlocal sim_writer
                if sim_writer is None:
                    sim_writer = self._written_by_sim(topic)
                if not sim_writer or self._step_stamp is None:
                    return                      # not the sim's, or no state with its stamp yet
                k_ref, ns_ref = self._step_stamp
                reached(topic, round(stamp_ns(data) * k_ref / ns_ref), self.last_message_wall)
        else:
            return None
        return track

    def _written_by_sim(self, topic: str) -> bool | None:
        """Is ``topic``'s one writer this graph's sim? None: not known yet (no writer in the
        graph, or one it does not name yet)."""
        infos = self.get_publishers_info_by_topic(topic)
        if not infos or any(i.node_name in ("", UNKNOWN_NODE) for i in infos):
            return None
        return len(infos) == 1 and infos[0].node_name == "sim" and \
            infos[0].node_namespace == self.get_namespace()

    @property
    def recorded_step(self) -> int:
        """The newest step every live per-step topic has reached in the record."""
        return self.progress.recorded_step

    def update_progress(self) -> None:
        """The record's progress from what the messages taken since the last call moved (once
        per batch: ``drain``)."""
        if self.progress.update(time.monotonic()):
            self._publish_progress()

    def _publish_progress(self) -> None:
        if not self.progress.due(time.monotonic()) or self.failed is not None:
            return
        m = self._progress_msg
        m.step = self.progress.reported()
        m.messages = sum(self.counts.values())
        m.header.stamp.sec, m.header.stamp.nanosec = divmod(self.sim_time_ns, 1_000_000_000)
        self._progress_pub.publish(m)

    def _write_refusals(self) -> None:
        refused = self.writers.values()
        if refused != self._refused_written:
            self._writer.add_metadata(REFUSED_METADATA, {k: str(n) for k, n in refused})
            self._refused_written = refused

    def _flush(self) -> None:
        if self.failed is None:
            try:
                self._write_refusals()
                self._writer.flush()
            except OSError as exc:
                self._fail(exc)

    def _fail(self, exc: OSError) -> None:
        """Stop recording after a failed write: every further write would fail too."""
        if self.failed is None:
            self.failed = exc
            for sub in self._subs:
                self.destroy_subscription(sub)
            self._subs.clear()

    def close(self) -> None:
        if self._file.closed:
            return
        if self.failed is None:
            try:
                self._write_refusals()
                self._writer.finish()
            except OSError as exc:
                self.failed = exc
        try:
            self._file.close()
        except OSError as exc:
            self.failed = self.failed or exc

    def destroy_node(self) -> None:
        self.close()
        super().destroy_node()


def drain(executor, rec: Recorder) -> None:
    """Run what the executor has queued, until a call runs no message (or a timer ran); then
    the record's progress, once for the batch."""
    for _ in range(DRAIN_BATCH_MAX):
        n = rec.received + rec.writers.seen
        executor.spin_once(timeout_sec=0.0)
        if rec.received + rec.writers.seen == n:
            break
    rec.update_progress()


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv if argv is None else argv)
    ros_args = rclpy.utilities.remove_ros_args(argv)
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", required=True, type=Path, help="MCAP file to write")
    parser.add_argument("--topics-regex", default=".*", help="record topics matching this")
    parser.add_argument("--summary", type=Path, help="write per-topic counts (JSON) here")
    args = parser.parse_args(ros_args[1:])
    args.out.parent.mkdir(parents=True, exist_ok=True)

    # Own signal handling: rclpy's would shut the context down before the queue is drained.
    rclpy.init(args=argv, signal_handler_options=rclpy.signals.SignalHandlerOptions.NO)
    stop = {"flag": False}
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_: stop.update(flag=True))
    try:
        rec = Recorder(args.out, args.topics_regex)
    except OSError as exc:
        print(f"[FATAL] recorder: cannot write {args.out}: {exc.strerror or exc}", flush=True)
        rclpy.try_shutdown()
        return EXIT_WRITE_FAILED
    executor = make_executor()
    executor.add_node(rec)
    try:
        while not stop["flag"] and rclpy.ok() and rec.failed is None:
            executor.spin_once(timeout_sec=0.1)
            drain(executor, rec)
            time.sleep(BATCH_PERIOD_S)
        deadline = time.monotonic() + DRAIN_MAX_S
        while (rec.failed is None and time.monotonic() - rec.last_message_wall < DRAIN_QUIET_S
               and time.monotonic() < deadline):
            executor.spin_once(timeout_sec=0.05)
    finally:
        rec.destroy_node()
        rclpy.try_shutdown()
    print("recorded: " + ", ".join(f"{t} {n}" for t, n in sorted(rec.counts.items())),
          flush=True)
    if refused := rec.writers.values():
        print("not recorded (refused writers): " + ", ".join(f"{k} {n}" for k, n in refused),
              flush=True)
    if rec.failed is not None:
        print(f"[FATAL] recorder: writing {args.out} failed: "
              f"{rec.failed.strerror or rec.failed}; the record ends there", flush=True)
        return EXIT_WRITE_FAILED
    if args.summary:
        try:
            args.summary.write_text(json.dumps(rec.counts, indent=1, sort_keys=True))
        except OSError as exc:
            print(f"[FATAL] recorder: cannot write {args.summary}: {exc.strerror or exc}",
                  flush=True)
            return EXIT_WRITE_FAILED
    return 0


if __name__ == "__main__":
    sys.exit(main())
