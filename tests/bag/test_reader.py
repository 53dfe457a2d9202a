"""BagReader errors name the path / topic."""

from __future__ import annotations

from pathlib import Path

import pytest

from transmission_sim.bag import BagError, BagReader


def test_missing_directory(tmp_path: Path) -> None:
    with pytest.raises(BagError, match="does not exist"):
        BagReader(tmp_path / "nope")


def test_not_a_directory(tmp_path: Path) -> None:
    f = tmp_path / "file.mcap"
    f.write_bytes(b"")
    with pytest.raises(BagError, match="not a bag directory"):
        BagReader(f)


def test_no_metadata(tmp_path: Path) -> None:
    with pytest.raises(BagError, match="no metadata.yaml"):
        BagReader(tmp_path)


def test_broken_metadata(tmp_path: Path) -> None:
    (tmp_path / "metadata.yaml").write_text("rosbag2_bagfile_information: {version: 9}\n")
    with pytest.raises(BagError, match=str(tmp_path)):
        BagReader(tmp_path).open()


def test_unknown_topic_is_named(bag_path: Path) -> None:
    with BagReader(bag_path) as r:
        with pytest.raises(BagError, match="'/not/there'.*topics: /clock"):
            list(r.messages(["/not/there"]))
        with pytest.raises(BagError, match="/not/there"):
            r.count("/not/there")


def test_topic_filter(bag_path: Path) -> None:
    with BagReader(bag_path) as r:
        got = {t for t, _, _ in r.messages(["/clock", "/tcu/command"])}
        assert got == {"/clock", "/tcu/command"}
        assert {t for t, _, _ in r.messages("/clock")} == {"/clock"}


def test_not_open(bag_path: Path) -> None:
    r = BagReader(bag_path)
    with pytest.raises(BagError, match="not open"):
        r.topics()
