"""coquad_ros.wire writes the bytes rclpy writes, and reads what rclpy writes."""

import math
import random
import struct

import pytest
from rclpy.serialization import deserialize_message, serialize_message

from coquad_interfaces import msg as coquad_msg
from coquad_interfaces.msg import AgentCommand, SystemCommand
from coquad_ros.wire import HeaderedLayout, clock_message, header_step, stamp_ns

#: the per-step messages with a header and a step (every one with a fixed layout)
TYPES = tuple(getattr(coquad_msg, name) for name in (
    "SystemState", "SystemCommand", "AgentCommand", "AttitudeReference", "PositionReference",
    "TrackingError"))
#: doubles a random message draws from besides uniform ones: the bit patterns that a float
#: conversion could lose (NaN and its payload, the sign of zero, infinities, subnormals)
SPECIAL = (math.nan, -math.nan, struct.unpack("<d", b"\x01\x00\x00\x00\x00\x00\xf8\x7f")[0],
           -0.0, 0.0, math.inf, -math.inf, 5e-324, -2.2250738585072014e-308,
           1.7976931348623157e308)
FRAMES = ("", "a", "ab", "abc", "ned", "base_frd", "agent_1", "agent_12", "x" * 7, "x" * 8,
          "x" * 9, "x" * 31, "\u00e9t\u00e9")


def _random_value(rng: random.Random, typ: str):
    if typ == "double":
        return rng.choice(SPECIAL) if rng.random() < 0.3 else rng.uniform(-1e3, 1e3)
    if typ == "boolean":
        return rng.random() < 0.5
    if typ == "uint64":
        return rng.choice((0, 1, 2**64 - 1, rng.randrange(2**64)))
    raise AssertionError(f"no generator for {typ}")


def _random_message(cls, rng: random.Random):
    """A message of ``cls`` with every field random, and its fields flat (``read``'s
    order)."""
    m = cls()
    m.header.frame_id = rng.choice(FRAMES)
    m.header.stamp.sec = rng.choice((0, -1, 2**31 - 1, -2**31, rng.randrange(-2**31, 2**31)))
    m.header.stamp.nanosec = rng.choice((0, 999_999_999, rng.randrange(2**32)))
    flat = []
    for name, typ in list(cls.get_fields_and_field_types().items())[1:]:
        base, _, count = typ.partition("[")
        if count:
            v = [_random_value(rng, base) for _ in range(int(count[:-1]))]
        else:
            v = _random_value(rng, base)
        setattr(m, name, v)
        flat += v if count else [v]
    return m, flat


def _same(a, b) -> bool:
    """Equal as CDR writes them: doubles bit for bit (NaN payloads, -0.0)."""
    if isinstance(a, float) or isinstance(b, float):
        return struct.pack("<d", a) == struct.pack("<d", b)
    return a == b


@pytest.mark.parametrize("cls", TYPES, ids=lambda c: c.__name__)
def test_writes_rclpys_bytes_and_reads_them_back(cls):
    rng = random.Random(cls.__name__)
    layout = HeaderedLayout(cls.get_fields_and_field_types())
    assert layout.names == tuple(cls.get_fields_and_field_types())[1:]
    for _ in range(300):
        m, flat = _random_message(cls, rng)
        stamp = (m.header.stamp.sec, m.header.stamp.nanosec)
        ref = serialize_message(m)
        w = layout.writer(m.header.frame_id)
        mine = w.pack(*stamp, *flat)
        assert len(mine) == len(ref) == w.size == layout.size(m.header.frame_id)
        # every byte but the padding, whose value CDR leaves unspecified
        keep = [i for i in range(len(ref)) if i not in set(w.padding)]
        assert bytes(mine[i] for i in keep) == bytes(ref[i] for i in keep)
        assert all(mine[i] == 0 for i in w.padding)
        back = layout.read(ref)
        assert back[:2] == stamp and all(_same(a, b) for a, b in zip(back[2:], flat, strict=True))
        # rclpy reads ours as its own
        again = deserialize_message(mine, cls)
        assert again.header.frame_id == m.header.frame_id
        assert all(_same(a, b) for a, b in zip(layout.read(serialize_message(again)),
                                               (*stamp, *flat), strict=True))
        assert header_step(mine) == m.step and stamp_ns(mine) == stamp[0] * 10**9 + stamp[1]


def test_padding_sits_where_the_frame_id_leaves_the_step_unaligned():
    layout = HeaderedLayout(AgentCommand.get_fields_and_field_types())
    # 4 encapsulation + 8 stamp + 4 length + "agent_1\0" (8) = 24, 20 from the
    # encapsulation's end: 4 bytes to the step's 8
    assert layout.writer("agent_1").padding == (24, 25, 26, 27)
    # "ned\0" (4) ends at 20, 16 from the encapsulation's end: aligned
    assert layout.writer("ned").padding == ()
    # + "\0" (1) = 17: 3 bytes to 20
    assert layout.writer("").padding == (17, 18, 19)
    assert layout.writer("").size == 20 + 8 + 4 * 8 + 1


def test_reads_big_endian_too():
    """A big-endian writer's bytes (``00 00`` encapsulation), built by hand."""
    layout = HeaderedLayout(SystemCommand.get_fields_and_field_types())
    data = (b"\x00\x00\x00\x00" + struct.pack(">iII", -3, 7, 4) + b"ned\x00"
            + struct.pack(">Q4d", 2**40 + 1, 1.5, -0.0, math.inf, 2.0))
    sec, nsec, step, *u = layout.read(data)
    assert (sec, nsec, step) == (-3, 7, 2**40 + 1) and header_step(data) == step
    assert [struct.pack(">d", v) for v in u] == [struct.pack(">d", v)
                                                   for v in (1.5, -0.0, math.inf, 2.0)]


@pytest.mark.parametrize("fields, why", [
    ({"step": "uint64"}, "the first field must be"),
    ({"header": "std_msgs/Header", "name": "string"}, "no fixed layout"),
    ({"header": "std_msgs/Header", "v": "sequence<double>"}, "no fixed layout"),
    ({"header": "std_msgs/Header", "p": "geometry_msgs/Point"}, "no fixed layout"),
])
def test_refuses_a_type_without_a_fixed_layout(fields, why):
    with pytest.raises(ValueError, match=why):
        HeaderedLayout(fields)


def test_refuses_a_frame_id_cdr_cannot_hold():
    layout = HeaderedLayout(SystemCommand.get_fields_and_field_types())
    with pytest.raises(ValueError, match="NUL"):
        layout.writer("a\x00b")


def test_writes_rclpys_clock():
    from rosgraph_msgs.msg import Clock
    rng = random.Random(3)
    for sec, nsec in [(0, 0), (2**31 - 1, 999_999_999), (-2**31, 2**32 - 1)] + [
            (rng.randrange(-2**31, 2**31), rng.randrange(2**32)) for _ in range(100)]:
        m = Clock()
        m.clock.sec, m.clock.nanosec = sec, nsec
        assert clock_message(sec, nsec) == serialize_message(m)
        assert stamp_ns(clock_message(sec, nsec)) == sec * 1_000_000_000 + nsec
