"""BagWriter: never overwrites, unfinished bags do not look valid, finalize is idempotent."""

from __future__ import annotations

import os
import signal
from pathlib import Path
from typing import Any

import pytest
from rosbags.rosbag2 import Reader as RosbagsReader

from transmission_sim.bag import BagError, BagReader, BagWriter, builders, typestore


def test_refuses_existing_directory(tmp_path: Path) -> None:
    path = tmp_path / "bag"
    path.mkdir()
    with pytest.raises(BagError, match=str(path)):
        BagWriter(path)


def test_refuses_existing_file(tmp_path: Path) -> None:
    path = tmp_path / "bag"
    path.write_text("keep me")
    with pytest.raises(BagError, match="not overwriting"):
        BagWriter(path)
    assert path.read_text() == "keep me"


def test_refuses_path_created_between_init_and_open(tmp_path: Path) -> None:
    path = tmp_path / "bag"
    w = BagWriter(path)
    path.mkdir()
    (path / "x").write_text("keep")
    with pytest.raises(BagError, match=str(path)):
        w.open()
    assert (path / "x").read_text() == "keep"


def test_second_bag_at_same_path_refused(tmp_path: Path) -> None:
    path = tmp_path / "bag"
    with BagWriter(path) as w:
        w.add_topic("/clock")
        w.write_message("/clock", 0, builders.clock_msg(0))
    before = {p.name: p.read_bytes() for p in path.iterdir()}
    with pytest.raises(BagError):
        BagWriter(path)
    assert {p.name: p.read_bytes() for p in path.iterdir()} == before


def test_unfinished_bag_is_not_valid(tmp_path: Path) -> None:
    path = tmp_path / "bag"
    w = BagWriter(path)
    w.open()
    w.add_topic("/clock")
    for k in range(5):
        w.write_message("/clock", k, builders.clock_msg(k))
    # Not closed: like a recorder killed with SIGKILL.
    assert not (path / "metadata.yaml").exists()
    with pytest.raises(BagError, match="metadata.yaml"):
        BagReader(path)
    with pytest.raises(Exception):
        with RosbagsReader(path):
            pass
    w.finalize()
    with BagReader(path) as r:
        assert r.count("/clock") == 5


def test_finalize_is_idempotent_and_blocks_writes(tmp_path: Path) -> None:
    path = tmp_path / "bag"
    w = BagWriter(path)
    w.open()
    w.add_topic("/clock")
    w.write_message("/clock", 7, builders.clock_msg(7))
    w.finalize()
    meta = (path / "metadata.yaml").read_bytes()
    w.finalize()
    w.finalize()
    assert (path / "metadata.yaml").read_bytes() == meta
    assert w.finalized
    with pytest.raises(BagError, match="finalized"):
        w.write_message("/clock", 8, builders.clock_msg(8))


def test_exception_in_with_block_still_finalizes(tmp_path: Path) -> None:
    path = tmp_path / "bag"
    with pytest.raises(RuntimeError):
        with BagWriter(path) as w:
            w.add_topic("/clock")
            w.write_message("/clock", 1, builders.clock_msg(1))
            raise RuntimeError("boom")
    with BagReader(path) as r:
        assert r.count("/clock") == 1


def test_finalize_from_signal_handler_during_write_is_deferred(tmp_path: Path) -> None:
    path = tmp_path / "bag"
    w = BagWriter(path)
    w.open()
    w.add_topic("/clock")
    raw = bytes(typestore().serialize_cdr(builders.clock_msg(3), "rosgraph_msgs/msg/Clock"))

    old = signal.signal(signal.SIGINT, lambda *_: w.finalize())
    try:
        writer = w._writer
        assert writer is not None
        real_write = writer.write

        def write_and_signal(*args: Any) -> None:
            os.kill(os.getpid(), signal.SIGINT)  # handler runs here, inside BagWriter.write
            real_write(*args)

        writer.write = write_and_signal  # type: ignore[method-assign]
        w.write("/clock", 3, raw)
    finally:
        signal.signal(signal.SIGINT, old)
    assert w.finalized
    with BagReader(path) as r:
        assert [t for _, t, _ in r.messages()] == [3]


def test_errors_name_topic(tmp_path: Path) -> None:
    with BagWriter(tmp_path / "bag") as w:
        with pytest.raises(BagError, match="/nope"):
            w.write("/nope", 0, b"")
        with pytest.raises(BagError, match="/custom"):
            w.add_topic("/custom")
        with pytest.raises(BagError, match="no_such/msg/Type"):
            w.add_topic("/custom", "no_such/msg/Type")
        w.add_topic("/clock")
        with pytest.raises(BagError, match="already added"):
            w.add_topic("/clock", "std_msgs/msg/Header")
        with pytest.raises(BagError, match="/clock"):
            w.write_message("/clock", 0, builders.header(0))
        with pytest.raises(BagError, match="negative"):
            w.write("/clock", -1, b"")


def test_custom_topic_type(tmp_path: Path) -> None:
    path = tmp_path / "bag"
    with BagWriter(path) as w:
        w.add_topic("/extra", "std_msgs/msg/Header")
        w.write_message("/extra", 5, builders.header(5, "frame"))
    with BagReader(path) as r:
        assert r.topics() == {"/extra": ("std_msgs/msg/Header", 1)}
        (_, t, msg), = list(r.messages())
        assert t == 5 and msg.frame_id == "frame"


def test_deferred_finalize_runs_even_if_the_write_fails(tmp_path: Path) -> None:
    path = tmp_path / "bag"
    w = BagWriter(path)
    w.open()
    w.add_topic("/clock")
    old = signal.signal(signal.SIGINT, lambda *_: w.finalize())
    try:
        writer = w._writer
        assert writer is not None

        def signal_then_fail(*args: Any) -> None:
            os.kill(os.getpid(), signal.SIGINT)
            raise OSError("disk full")

        writer.write = signal_then_fail  # type: ignore[method-assign]
        with pytest.raises(BagError, match="disk full"):
            w.write("/clock", 3, b"\x00\x01\x00\x00" + bytes(8))
    finally:
        signal.signal(signal.SIGINT, old)
    assert w.finalized
    with BagReader(path) as r:
        assert r.count("/clock") == 0
