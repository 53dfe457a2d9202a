"""Foxglove's own decoders, for the tests (issue 12): ``npm ci`` of ``tools/foxglove_decode``
(``@mcap/core``, ``@foxglove/rosmsg``, ``@foxglove/rosmsg2-serialization``, pinned with their
integrity hashes in its package-lock.json), ``node decode.mjs``, and a bit-for-bit comparison of
what they decode with ``mcap_ros2``'s messages."""

from __future__ import annotations

import json
import math
import shutil
import struct
import subprocess
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
DECODER = ROOT / "tools" / "foxglove_decode"


def npm_ci() -> Path:
    """``npm ci`` of the pinned Foxglove decoders (node and npm are on every machine of this kind)."""
    npm = shutil.which("npm")
    assert npm is not None and shutil.which("node") is not None, "node and npm are needed for this test"
    done = subprocess.run([npm, "ci", "--no-audit", "--no-fund", "--loglevel=error"], cwd=DECODER,
                          capture_output=True, text=True, timeout=600)  # fmt: skip
    assert done.returncode == 0, done.stderr
    return DECODER / "decode.mjs"


def foxglove_decode(decoder: Path, mode: str, path: Path) -> list[dict[str, Any]]:
    """Run ``node decode.mjs MODE PATH``; one dict per message, in file order."""
    done = subprocess.run(["node", str(decoder), mode, str(path)], capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    return [json.loads(line) for line in done.stdout.splitlines()]


def from_foxglove(value: Any) -> Any:
    """Undo decode.mjs's JSON escapes: {"int": "..."} (a bigint) and {"float": "NaN" | "-0" ...}."""
    if isinstance(value, dict):
        if set(value) == {"int"}:
            return int(value["int"])
        if set(value) == {"float"}:
            return float(value["float"].replace("Infinity", "inf"))
        return {k: from_foxglove(v) for k, v in value.items()}
    if isinstance(value, list):
        return [from_foxglove(v) for v in value]
    return value


def plain(msg: Any) -> Any:
    """An ``mcap_ros2`` message as dicts, lists and scalars."""
    if hasattr(msg, "__slots__"):
        return {k: plain(getattr(msg, k)) for k in msg.__slots__}
    if isinstance(msg, (bytes, bytearray)):
        return list(msg)
    if isinstance(msg, (list, tuple)):
        return [plain(v) for v in msg]
    return msg


def assert_same(fox: Any, ref: Any, where: str) -> None:
    """Equal structure and values; a float equal in its 64 bits (any NaN equals any NaN)."""
    if isinstance(ref, dict):
        assert isinstance(fox, dict) and set(fox) == set(ref), f"{where}: fields {fox!r} vs {ref!r}"
        for k in ref:
            assert_same(fox[k], ref[k], f"{where}.{k}")
    elif isinstance(ref, list):
        assert isinstance(fox, list) and len(fox) == len(ref), f"{where}: lengths differ"
        for i, (a, b) in enumerate(zip(fox, ref)):
            assert_same(a, b, f"{where}[{i}]")
    elif isinstance(ref, float):
        assert isinstance(fox, (int, float)), f"{where}: {fox!r} is not a number"
        a = float(fox)
        assert (math.isnan(a) and math.isnan(ref)) or struct.pack("<d", a) == struct.pack("<d", ref), (
            f"{where}: Foxglove {a!r}, mcap_ros2 {ref!r}")
    else:
        assert fox == ref and type(fox) is type(ref), f"{where}: Foxglove {fox!r}, mcap_ros2 {ref!r}"
