"""The CDR bytes of coquad's messages, written and read without rclpy's message objects.

A precompiled layout (``HeaderedLayout``) of a message that starts with ``std_msgs/Header``
and has only fixed-size fields after it (primitives and fixed arrays of them: every per-step
contract message, ``SystemState``, ``SystemCommand``, ``AgentCommand`` ...), compiled from the
field types rosidl gives (``Msg.get_fields_and_field_types()``): one ``struct`` format per
frame id. ``rclpy``'s ``Publisher.publish`` takes these bytes as an already serialized
message, a ``raw=True`` subscription hands them over, and ``HeaderedLayout.read`` reads them
back: the message on the wire is the one rclpy would write (test_wire.py checks it byte for
byte against ``rclpy.serialization.serialize_message``).

The layout, as Fast DDS (Fast CDR, plain CDR = XCDR1) writes a ROS 2 message:

- the 4-byte encapsulation header (OMG DDS-XTypes 1.3, 7.6.3.1.2; RTPS 2.5, 10.2):
  ``00 01`` CDR little endian (``00 00`` big endian), then the options ``00 00``;
- then the fields in their ``.msg`` order, each primitive aligned to its own size (1, 2, 4
  or 8 bytes) counted from the end of the encapsulation header (OMG CORBA 3.3 part 2, 9.3.1
  "Alignment"); a string is a uint32 length that counts its terminating NUL, then its bytes
  and the NUL; a fixed array is its elements, no length; ``builtin_interfaces/Time`` is
  int32 sec, uint32 nanosec; no padding after the last field.

The padding bytes' value is not specified (CDR): Fast CDR leaves whatever its buffer held
there (seen: ``serialize_message`` of an empty frame id carries stale bytes), this module
writes zeros; a reader never looks at them.

Pure: no rclpy, no message classes.
"""

from __future__ import annotations

import struct

#: the encapsulation header of little-endian plain CDR, the only one Fast DDS writes here
CDR_LE = b"\x00\x01\x00\x00"
_ENCAPSULATION = 4

#: rosidl field type -> struct code (the primitives of a fixed-layout message)
PRIMITIVES = {"double": "d", "float": "f", "int64": "q", "uint64": "Q", "int32": "i",
              "uint32": "I", "int16": "h", "uint16": "H", "int8": "b", "uint8": "B",
              "octet": "B", "char": "B", "boolean": "?"}
HEADER = "std_msgs/Header"

_TIME_LE, _TIME_BE = struct.Struct("<iI"), struct.Struct(">iI")
_CLOCK = struct.Struct("<4siI")
_U32_LE, _U32_BE = struct.Struct("<I"), struct.Struct(">I")


def _little_endian(data) -> bool:
    """Byte 1 of the encapsulation header: 1 for little endian (CDR_LE), 0 for big."""
    return data[1] == 1


def cdr_pad(pos: int, size: int) -> int:
    """Bytes that align offset ``pos`` (from the start of the buffer) to ``size``, counted
    from the end of the encapsulation header."""
    return -(pos - _ENCAPSULATION) % size


def _fixed_fields(fields: dict[str, str]) -> list[tuple[str, str, int]]:
    """(name, struct code, count) of each field after the header; ValueError for a field
    without a fixed size (a string, a sequence, a nested message)."""
    out = []
    for name, typ in fields.items():
        base, _, count = typ.partition("[")
        if base not in PRIMITIVES or (count and not count[:-1].isdigit()):
            raise ValueError(f"{name}: {typ} has no fixed layout")
        out.append((name, PRIMITIVES[base], int(count[:-1]) if count else 1))
    return out


def _format(fields: list[tuple[str, str, int]], start: int) -> tuple[str, tuple[int, ...]]:
    """The struct format (padding as ``x``) of ``fields`` starting at buffer offset
    ``start``, and the offsets of its padding bytes."""
    fmt, pos, padding = "", start, []
    for _name, code, count in fields:
        size = struct.calcsize(code)
        pad = cdr_pad(pos, size)
        padding += range(pos, pos + pad)
        fmt += "x" * pad + (f"{count}{code}" if count > 1 else code)
        pos += pad + size * count
    return fmt, tuple(padding)


class HeaderedLayout:
    """The CDR layout of one message type: ``std_msgs/Header header`` then fixed-size fields.

    ``fields``: the type's ``get_fields_and_field_types()`` (rosidl's, in ``.msg`` order).
    ``names``: the fields after the header; ``read`` returns them flat, arrays expanded.
    """

    def __init__(self, fields: dict[str, str]) -> None:
        items = list(fields.items())
        if not items or items[0][1] != HEADER:
            raise ValueError(f"the first field must be a {HEADER}, got {items[:1]}")
        self.body = _fixed_fields(dict(items[1:]))
        self.names = tuple(n for n, _c, _k in self.body)
        # the body's format depends on where it starts: the frame id's length mod 8
        self._readers: dict[tuple[bool, int], struct.Struct] = {}

    def _body(self, start: int, little: bool) -> struct.Struct:
        key = (little, start % 8)
        s = self._readers.get(key)
        if s is None:
            fmt, _padding = _format(self.body, start)
            # a body at any start with the same remainder mod 8 has the same format
            s = self._readers[key] = struct.Struct(("<" if little else ">") + fmt)
        return s

    def writer(self, frame_id: str) -> HeaderedWriter:
        """The writer of this type's messages framed ``frame_id``."""
        return HeaderedWriter(self, frame_id)

    def size(self, frame_id: str) -> int:
        """Bytes of a message framed ``frame_id``."""
        start = 16 + len(frame_id.encode()) + 1
        return start + self._body(start, True).size

    def read(self, data) -> tuple:
        """``(sec, nanosec, *fields)`` of a serialized message (arrays expanded, in field
        order; either byte order)."""
        little = _little_endian(data)
        (n,) = (_U32_LE if little else _U32_BE).unpack_from(data, 12)
        sec, nsec = (_TIME_LE if little else _TIME_BE).unpack_from(data, 4)
        return (sec, nsec, *self._body(16 + n, little).unpack_from(data, 16 + n))


class HeaderedWriter:
    """Writes the CDR bytes of one ``HeaderedLayout`` message type with one frame id."""

    def __init__(self, layout: HeaderedLayout, frame_id: str) -> None:
        self.layout, self.frame_id = layout, frame_id
        raw = frame_id.encode()
        if b"\x00" in raw:
            raise ValueError(f"frame id {frame_id!r}: a CDR string holds no NUL")
        self._frame, self._length = raw + b"\x00", len(raw) + 1
        body, padding = _format(layout.body, 16 + self._length)
        self._struct = struct.Struct(f"<4siII{self._length}s{body}")
        #: byte offsets of the padding bytes (their value is not specified by CDR)
        self.padding = padding

    @property
    def size(self) -> int:
        return self._struct.size

    def pack(self, sec: int, nanosec: int, *values) -> bytes:
        """The message with stamp ``sec``, ``nanosec`` and the fields after the header, flat
        (``HeaderedLayout.names`` order, arrays expanded)."""
        return self._struct.pack(CDR_LE, sec, nanosec, self._length, self._frame, *values)


def clock_message(sec: int, nanosec: int) -> bytes:
    """The bytes of a ``rosgraph_msgs/Clock`` at ``sec``, ``nanosec`` (its one field, a
    ``builtin_interfaces/Time``)."""
    return _CLOCK.pack(CDR_LE, sec, nanosec)


def header_step(data) -> int:
    """``step`` of a serialized coquad message that starts ``std_msgs/Header header; uint64
    step`` (SystemState, AttitudeReference, AgentCommand, ...): after the frame id, aligned
    to 8 bytes from the end of the encapsulation header."""
    little = _little_endian(data)
    (n,) = (_U32_LE if little else _U32_BE).unpack_from(data, 12)
    pos = 16 + n
    pos += cdr_pad(pos, 8)
    return struct.unpack_from("<Q" if little else ">Q", data, pos)[0]


def stamp_ns(data, offset: int = _ENCAPSULATION) -> int:
    """Nanoseconds of a serialized rosgraph_msgs/Clock, or the header stamp of a message
    that starts with ``std_msgs/Header`` (int32 sec, uint32 nanosec after the encapsulation
    header); ``offset``: where the stamp is (8: the first element's of a sequence of such
    messages, a MarkerArray)."""
    sec, nsec = (_TIME_LE if _little_endian(data) else _TIME_BE).unpack_from(data, offset)
    return sec * 1_000_000_000 + nsec
