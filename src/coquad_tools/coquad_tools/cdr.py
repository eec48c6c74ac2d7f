"""What the recorder reads from a serialized message without deserialising it (CDR)."""

from __future__ import annotations

import struct

_TIME_LE, _TIME_BE = struct.Struct("<iI"), struct.Struct(">iI")


def header_step(data: bytes) -> int:
    """``step`` of a serialized coquad message that starts ``std_msgs/Header header; uint64
    step`` (SystemState, AttitudeReference, AgentCommand, ...). CDR: 4-byte encapsulation
    header, then int32 sec, uint32 nanosec, string frame_id (uint32 length + bytes), then the
    uint64 step, aligned to 8 bytes from the end of the encapsulation header."""
    le = data[1] == 1
    (n,) = struct.unpack_from("<I" if le else ">I", data, 12)
    pos = 16 + n
    pos += -(pos - 4) % 8
    return struct.unpack_from("<Q" if le else ">Q", data, pos)[0]


def stamp_ns(data: bytes, offset: int = 4) -> int:
    """Nanoseconds of a serialized rosgraph_msgs/Clock, or the header stamp of a message
    that starts with ``std_msgs/Header`` (CDR: 4-byte header, int32 sec, uint32 nanosec;
    byte 1 of the header is 1 for little endian); ``offset``: where the stamp is (8: the
    first element's of a sequence of such messages)."""
    sec, nsec = (_TIME_LE if data[1] == 1 else _TIME_BE).unpack_from(data, offset)
    return sec * 1_000_000_000 + nsec
