"""Typestore for the transmission_sim topics: ROS 2 Jazzy types plus the msg_defs types.

The ``.msg`` files in ``msg_defs/msg`` are the single source of truth: the same text feeds rosidl
(rclpy typesupport) and this rosbags typestore. They are found, in this order:

1. ``$TRANSMISSION_SIM_MSG_DIR`` if set (a directory holding the ``*.msg`` files);
2. the repository checkout, ``<repo>/msg_defs/msg`` next to the ``transmission_sim`` package;
3. the ament index of an installed interface package:
   ``<prefix>/share/transmission_sim_msgs/msg/*.msg`` for every prefix in ``$AMENT_PREFIX_PATH``;
4. package data ``transmission_sim/bag/msg/*.msg``, if an installer copied the files there
   (nothing is kept there by hand).
"""

from __future__ import annotations

import functools
import os
from pathlib import Path
from typing import Final

from rosbags.typesys import Stores, get_types_from_msg, get_typestore
from rosbags.typesys.store import Typestore

from transmission_sim.bag.errors import BagError

__all__ = [
    "MSG_PACKAGE",
    "MSG_NAMES",
    "STEP_DEPTH",
    "TOPICS",
    "TOPIC_DEPTH",
    "find_msg_dir",
    "message_definition",
    "type_hash",
    "typestore",
]

MSG_PACKAGE: Final = "transmission_sim_msgs"
"""ROS package name of the interface package built from ``msg_defs``."""

MSG_NAMES: Final = (
    "EngineExcitation",
    "TcuCommand",
    "DrivelineState",
    "BearingForces",
    "HousingAcceleration",
)
"""The message types defined in ``msg_defs/msg``."""

TOPICS: Final[dict[str, str]] = {
    "/clock": "rosgraph_msgs/msg/Clock",
    "/engine/excitation": f"{MSG_PACKAGE}/msg/EngineExcitation",
    "/tcu/command": f"{MSG_PACKAGE}/msg/TcuCommand",
    "/driveline/state": f"{MSG_PACKAGE}/msg/DrivelineState",
    "/driveline/bearing_forces": f"{MSG_PACKAGE}/msg/BearingForces",
    "/housing/acceleration": f"{MSG_PACKAGE}/msg/HousingAcceleration",
    "/diagnostics": "diagnostic_msgs/msg/DiagnosticArray",
}
"""Topic name -> message type of every topic the simulator publishes and records."""

STEP_DEPTH: Final = 10_000
"""History depth (KEEP_LAST, RELIABLE, VOLATILE) of every step topic: deep enough that no step is
lost while a slower reader (the recorder) catches up (nodes/qos.py)."""

TOPIC_DEPTH: Final[dict[str, int]] = {**{t: STEP_DEPTH for t in TOPICS}, "/diagnostics": 100}
"""History depth each simulator topic is published with; the bags record it as the offered QoS."""


_PACKAGE_DIR: Final = Path(__file__).resolve().parent
"""``transmission_sim/bag``; the repository root is two levels up in a checkout."""


def _has_all_msgs(directory: Path) -> bool:
    return all((directory / f"{name}.msg").is_file() for name in MSG_NAMES)


def _candidate_dirs() -> list[Path]:
    candidates: list[Path] = []
    env_dir = os.environ.get("TRANSMISSION_SIM_MSG_DIR")
    if env_dir:
        candidates.append(Path(env_dir))
    candidates.append(_PACKAGE_DIR.parents[1] / "msg_defs" / "msg")
    for prefix in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep):
        if prefix:
            candidates.append(Path(prefix) / "share" / MSG_PACKAGE / "msg")
    candidates.append(_PACKAGE_DIR / "msg")
    return candidates


def find_msg_dir() -> Path:
    """Return the directory holding the ``*.msg`` files of ``transmission_sim_msgs``.

    Raises:
        BagError: No candidate directory holds all of :data:`MSG_NAMES`; the message lists the
            directories searched.
    """
    candidates = _candidate_dirs()
    for directory in candidates:
        if _has_all_msgs(directory):
            return directory
    searched = ", ".join(str(c) for c in candidates)
    msg = (
        f"message definitions of {MSG_PACKAGE} not found: none of [{searched}] holds "
        f"{', '.join(n + '.msg' for n in MSG_NAMES)}; set TRANSMISSION_SIM_MSG_DIR or "
        f"source the workspace that installs {MSG_PACKAGE}"
    )
    raise BagError(msg)


@functools.lru_cache(maxsize=1)
def _cached_typestore() -> Typestore:
    msg_dir = find_msg_dir()
    store = get_typestore(Stores.ROS2_JAZZY)
    types = {}
    for name in MSG_NAMES:
        path = msg_dir / f"{name}.msg"
        try:
            text = path.read_text(encoding="utf-8")
            types.update(get_types_from_msg(text, f"{MSG_PACKAGE}/msg/{name}"))
        except (OSError, UnicodeDecodeError) as err:
            raise BagError(f"{path}: cannot read message definition: {err}") from err
        except Exception as err:  # rosbags raises its own TypesysError on parse failures
            raise BagError(f"{path}: invalid message definition: {err}") from err
    try:
        store.register(types)
    except Exception as err:
        raise BagError(f"{msg_dir}: cannot register message types: {err}") from err
    return store


def typestore() -> Typestore:
    """Return the typestore: ``Stores.ROS2_JAZZY`` plus the msg_defs types.

    The msg_defs types are registered as ``transmission_sim_msgs/msg/<Name>``. The store is
    built once per process and shared (rosbags typestores are read-only after registration).

    Raises:
        BagError: The ``.msg`` files are missing or do not parse.
    """
    return _cached_typestore()


def message_definition(msgtype: str) -> str:
    """Return the ros2msg schema text of ``msgtype`` with its dependencies concatenated.

    The format is the one rosbag2's MCAP storage plugin embeds as schema data (encoding
    ``ros2msg``, rosbag2 docs/message_definition_encoding.md): the type's own text, then for each
    dependency a line of 80 ``=``, a line ``MSG: pkg/Type`` and that type's text. The texts are
    regenerated from the parsed types (comments are not kept; field types keep the short
    ``pkg/Type`` form of .msg files).

    The dependency headers name ``pkg/Type`` as the fields do: Foxglove's decoders
    (``@foxglove/rosmsg``) look a field's type up by that exact name and refuse
    ``MSG: pkg/msg/Type`` ("Expected 1 top level type definition for 'std_msgs/Header' but
    found 0"), while ``mcap_ros2``, rosbags and rosbag2 read both forms (issue 12;
    tests/bag/test_foxglove_decode.py decodes every channel with Foxglove's own packages).

    Raises:
        BagError: ``msgtype`` is not in the typestore.
    """
    try:
        text, _ = typestore().generate_msgdef(msgtype, ros_version=2)
    except KeyError as err:
        raise BagError(f"unknown message type {msgtype!r}") from err
    except Exception as err:
        raise BagError(f"cannot generate message definition of {msgtype!r}: {err}") from err
    return text


def type_hash(msgtype: str) -> str:
    """Return the RIHS01 type description hash of ``msgtype`` (``RIHS01_<hex>``).

    Raises:
        BagError: ``msgtype`` is not in the typestore.
    """
    try:
        return typestore().hash_rihs01(msgtype)
    except KeyError as err:
        raise BagError(f"unknown message type {msgtype!r}") from err
