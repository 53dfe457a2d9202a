"""bag.cdr: stamp and step read from serialized messages equal the values serialized (round trip).

The messages are serialized by rosbags (an independent CDR implementation), with frame_id
lengths 0-9 so that the uint64 ``step`` lands on every alignment case after the string.
"""

from __future__ import annotations

import dataclasses

import pytest

from transmission_sim.bag import TOPICS, builders, cdr, typestore


def _raw(msg, topic: str) -> bytes:
    return bytes(typestore().serialize_cdr(msg, TOPICS[topic]))


@pytest.mark.parametrize("frame_id", ["x" * n for n in range(10)])
def test_step_and_stamp_after_any_frame_id(frame_id):
    msg = builders.housing_acceleration_msg(2**40 + 7, 3_000_000_123, 1e-4, 1, ["a"], [1.0], "set")
    msg = dataclasses.replace(msg, header=builders.header(3_000_000_123, frame_id))
    data = _raw(msg, "/housing/acceleration")
    assert cdr.step(data) == 2**40 + 7
    assert cdr.stamp_ns(data) == 3_000_000_123


def test_clock_stamp():
    assert cdr.stamp_ns(_raw(builders.clock_msg(5_000_000_001), "/clock")) == 5_000_000_001


def test_not_little_endian_or_too_short_gives_none():
    data = _raw(builders.housing_acceleration_msg(4, 1, 1e-4, 1, ["a"], [1.0], "s"), "/housing/acceleration")
    big = data[:1] + b"\x00" + data[2:]  # CDR_BE encapsulation id
    assert cdr.step(big) is None and cdr.stamp_ns(big) is None
    assert cdr.step(data[:18]) is None and cdr.stamp_ns(data[:8]) is None
