"""Typestore: msg_defs types registered, topics, schema text, msg directory lookup."""

from __future__ import annotations

import importlib
from pathlib import Path

import pytest

from transmission_sim.bag import MSG_NAMES, TOPICS, BagError, find_msg_dir, message_definition
from transmission_sim.bag import type_hash, typestore

typestore_module = importlib.import_module("transmission_sim.bag.typestore")

REPO = Path(__file__).resolve().parents[2]


def test_every_topic_type_is_registered() -> None:
    store = typestore()
    for msgtype in TOPICS.values():
        assert msgtype in store.fielddefs
    assert set(TOPICS) == {
        "/clock", "/engine/excitation", "/tcu/command", "/driveline/state",
        "/driveline/bearing_forces", "/housing/acceleration", "/diagnostics",
    }


def test_fields_follow_the_msg_files() -> None:
    store = typestore()
    for name in MSG_NAMES:
        text = (REPO / "msg_defs" / "msg" / f"{name}.msg").read_text()
        expected = [line.split("#")[0].split()[1] for line in text.splitlines()
                    if line.split("#")[0].strip()]
        fields = [f for f, _ in store.fielddefs[f"transmission_sim_msgs/msg/{name}"][1]]
        assert fields == expected


def test_message_definition_concatenates_dependencies() -> None:
    text = message_definition("transmission_sim_msgs/msg/DrivelineState")
    assert text.startswith("std_msgs/Header header\nuint64 step\n")
    sep = "=" * 80 + "\n"
    assert sep + "MSG: std_msgs/Header\n" in text
    assert sep + "MSG: builtin_interfaces/Time\n" in text


def test_type_hash_is_rihs01() -> None:
    h = type_hash("transmission_sim_msgs/msg/TcuCommand")
    assert h.startswith("RIHS01_") and len(h) == len("RIHS01_") + 64


def test_unknown_type_is_named() -> None:
    with pytest.raises(BagError, match="nope/msg/Nothing"):
        message_definition("nope/msg/Nothing")


def test_msg_dir_found_in_repo_checkout() -> None:
    assert find_msg_dir() == REPO / "msg_defs" / "msg"


def test_msg_dir_from_ament_prefix(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    share = tmp_path / "install" / "share" / "transmission_sim_msgs" / "msg"
    share.mkdir(parents=True)
    for name in MSG_NAMES:
        (share / f"{name}.msg").write_text((REPO / "msg_defs" / "msg" / f"{name}.msg").read_text())
    monkeypatch.setattr(typestore_module, "_PACKAGE_DIR", tmp_path / "site" / "ts" / "bag")
    monkeypatch.setenv("AMENT_PREFIX_PATH", f"/nonexistent:{tmp_path / 'install'}")
    monkeypatch.delenv("TRANSMISSION_SIM_MSG_DIR", raising=False)
    assert find_msg_dir() == share


def test_missing_msg_dir_lists_what_was_searched(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(typestore_module, "_PACKAGE_DIR", tmp_path / "ts" / "bag")
    monkeypatch.setenv("AMENT_PREFIX_PATH", "")
    monkeypatch.setenv("TRANSMISSION_SIM_MSG_DIR", str(tmp_path / "empty"))
    with pytest.raises(BagError, match="TRANSMISSION_SIM_MSG_DIR") as info:
        find_msg_dir()
    assert str(tmp_path / "empty") in str(info.value)
