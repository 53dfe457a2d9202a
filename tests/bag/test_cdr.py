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


def test_step_and_rest_separates_stamp_and_step_from_the_fields_after_them() -> None:
    import numpy as np

    from transmission_sim.bag import encoders

    enc = encoders.TcuCommandEncoder()
    a = enc(3, 3_000_000, float("nan"), 0.5, 0.0, ("c1",), np.array([120.0]), ("s",), np.array([0.004]))
    b = enc(4, 4_000_000, float("nan"), 0.5, 0.0, ("c1",), np.array([120.0]), ("s",), np.array([0.004]))
    c = enc(5, 5_000_000, float("nan"), 0.5, 0.0, ("c1",), np.array([120.5]), ("s",), np.array([0.004]))
    (sa, ra), (sb, rb), (sc, rc) = cdr.step_and_rest(a), cdr.step_and_rest(b), cdr.step_and_rest(c)
    assert (sa, sb, sc) == (3, 4, 5)
    assert ra == rb and rb != rc  # the same command at two steps, then another capacity
    assert len(ra) == len(a) - 28  # encapsulation 4, stamp 8, empty frame_id 4 + 1, pad 3, step 8
