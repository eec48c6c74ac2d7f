"""The sensor messages of the graph, from the sensor kinds (``coquad_model.sensor_kinds``:
each kind's topics, message types, frames, fill and parse): a sample becomes a message (the
sim, a driver), a message a reading (the estimator). The sim's node, the estimator's node and
the in-process runner all go through these functions, so a campaign flight reads the very
floats the graph does. Here the kinds' type names become message classes and their frames
frame ids.

The numbers a message carries besides a sample (the GNSS origin, the variances a driver
reports) come from a ``config`` with the attributes of ``SensorMessageConfig`` (the kinds'
``message_fields``); parsing needs only the GNSS origin, the sea-level pressure and the
odometry variances used where a message says "unknown".
"""

from __future__ import annotations

from dataclasses import dataclass, make_dataclass

from coquad_interfaces.msg import SensorStep
from coquad_model.sensing import PROFILE_KINDS
from coquad_model.sensor_kinds import KINDS as SENSOR_KINDS
from coquad_model.sensor_kinds import kind, odometry
from coquad_ros import topics
from coquad_ros.msgdefs import message_class

__all__ = ["KIND_CHANNELS", "Channel", "SensorMessageConfig", "SensorTopic", "fill_agent_odometry",
           "fill_manifest", "frd", "ned", "new_manifest", "odometry_data", "sample_messages",
           "sensor_topics"]

frd, ned = kind.frd, kind.ned
#: ``agent_j/odometry``: an agent's odometry sample into its message (the PX4 bridge's too),
#: and back into the odometry reading
fill_agent_odometry, odometry_data = odometry.fill, odometry.parse


def _from_sensing(cls, c):
    """From the sim's ``sensing.*`` values (``c[name]`` without the prefix)."""
    return cls(**{f.replace(".", "_"): c[f] for k in SENSOR_KINDS.values()
                  for f in k.message_fields})


#: what sensor messages carry besides the samples: a field ``<kind>_<name>`` for each of the
#: kinds' ``message_fields`` (the sim's ``sensing.<kind>.<name>``)
SensorMessageConfig = make_dataclass(
    "SensorMessageConfig",
    [(f.replace(".", "_"), float) for k in SENSOR_KINDS.values() for f in k.message_fields],
    frozen=True,
    namespace={"__module__": __name__, "from_sensing": classmethod(_from_sensing),
               "__doc__": "What sensor messages carry besides the samples (each field as the "
                          "sim's ``sensing.*`` parameter of the same dotted name)."})


@dataclass(frozen=True)
class Channel:
    """A sensor kind's channel (``coquad_model.sensor_kinds.Channel``) with its message
    class ``msg_type``."""

    spec: kind.Channel
    msg_type: type

    name = property(lambda self: self.spec.name)
    type_name = property(lambda self: self.spec.type_name)
    world = property(lambda self: self.spec.world)
    body_child = property(lambda self: self.spec.body_child)
    fill = property(lambda self: self.spec.fill)
    parse = property(lambda self: self.spec.parse)

    def topic(self, j: int) -> str:
        """The topic of agent ``j`` (1-based), relative: ``agent_j/<path>``."""
        return topics.agent_topic(j, self.spec.path)


#: the channels of each sensor kind, with their message classes
KIND_CHANNELS: dict[str, tuple[Channel, ...]] = {
    name: tuple(Channel(ch, message_class(ch.type_name)) for ch in k.channels)
    for name, k in SENSOR_KINDS.items()}


@dataclass(frozen=True)
class SensorTopic:
    """One agent's topic of one channel."""

    name: str           # topic name (relative)
    channel: Channel
    agent: int          # 0-based


def sensor_topics(profile: str, n_agents: int) -> list[SensorTopic]:
    """Every sensor topic of ``profile`` in publication order: kind, channel, agent."""
    return [SensorTopic(ch.topic(j), ch, j - 1) for k in PROFILE_KINDS[profile]
            for ch in KIND_CHANNELS[k] for j in range(1, n_agents + 1)]


def sample_messages(samples, config) -> list[tuple[str, object]]:
    """``(topic, message)`` of each sample (``coquad_sim.sensors.Sample``), in order: a kind
    with several channels gives one message on each."""
    out = []
    for s in samples:
        sec, nsec = divmod(s.stamp_ns, 1_000_000_000)
        j = s.agent + 1
        for ch in KIND_CHANNELS[s.kind]:
            msg = ch.msg_type()
            msg.header.stamp.sec, msg.header.stamp.nanosec = sec, nsec
            msg.header.frame_id = topics.WORLD_FRAME_ENU if ch.world else topics.agent_frame(j)
            if ch.body_child:
                msg.child_frame_id = topics.agent_flu_frame(j)
            ch.fill(msg, s.data, config)
            out.append((ch.topic(j), msg))
    return out


def new_manifest(topic_names: list[str]) -> SensorStep:
    """The manifest ``coquad/sensor_step`` of a sim publishing ``topic_names`` (in order)."""
    m = SensorStep(topics=list(topic_names))
    m.header.frame_id = topics.WORLD_FRAME_NED
    return m


def fill_manifest(m: SensorStep, step: int, stamp_ns_: int, messages) -> SensorStep:
    """Step ``step``'s manifest: how many of ``messages`` (``(topic, message)``, as
    ``sample_messages`` gives them) went to each of its topics."""
    counts = dict.fromkeys(m.topics, 0)
    for name, _msg in messages:
        counts[name] += 1
    m.header.stamp.sec, m.header.stamp.nanosec = divmod(stamp_ns_, 1_000_000_000)
    m.step = step
    m.counts = list(counts.values())
    return m
