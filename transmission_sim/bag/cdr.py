"""Fields read straight from serialized (CDR) messages, without deserializing them. Pure.

A ROS 2 message on the wire is a 4-byte encapsulation header (byte 1: 0x01 CDR_LE, 0x03 PL_CDR_LE)
followed by the fields, each aligned to its size relative to the end of that header. Every
simulator message starts with a ``std_msgs/Header`` (or, for /clock, a ``builtin_interfaces/Time``),
and the msg_defs messages carry ``uint64 step`` right after the Header: the recorder, the
integrator's flow control and the inspection tools read those two without a typestore.
"""

from __future__ import annotations

import struct

__all__ = ["stamp_ns", "step", "step_and_rest"]

_NS = 1_000_000_000
_TIME = struct.Struct("<iI")
_U32 = struct.Struct("<I")
_U64 = struct.Struct("<Q")
_FRAME_ID_AT = 4 + 8  # Header.stamp (int32 sec, uint32 nanosec), then frame_id


def _little_endian(data: bytes) -> bool:
    return len(data) >= 12 and data[1] in (0x01, 0x03)


def stamp_ns(data: bytes) -> int | None:
    """Stamp (ns) of a message whose first field is a Time or a Header; None unless little-endian CDR."""
    if not _little_endian(data):
        return None
    sec, nanosec = _TIME.unpack_from(data, 4)
    return sec * _NS + nanosec


def step(data: bytes) -> int | None:
    """``step`` of a msg_defs message (the uint64 after the Header); None unless little-endian CDR."""
    found = step_and_rest(data)
    return None if found is None else found[0]


def step_and_rest(data: bytes) -> tuple[int, bytes] | None:
    """``step`` of a msg_defs message and the bytes after it (every field but the Header and the
    step: equal rests are equal messages up to stamp and step); None unless little-endian CDR."""
    if not _little_endian(data) or len(data) < _FRAME_ID_AT + 4:
        return None
    (n,) = _U32.unpack_from(data, _FRAME_ID_AT)  # frame_id: uint32 length (with the NUL), bytes
    offset = _FRAME_ID_AT + 4 + n
    offset += (-(offset - 4)) % 8  # uint64 aligned to 8 after the encapsulation header
    if len(data) < offset + 8:
        return None
    return int(_U64.unpack_from(data, offset)[0]), data[offset + 8 :]
