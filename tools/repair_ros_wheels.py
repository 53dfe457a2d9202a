"""Repair the ROS 2 Jazzy PyPI wheels inside a virtual environment.

The message wheels were built on a manylinux image whose CPython lived in
``/opt/python/cp311-cp311``; their CMake exports still name that machine's
Python and NumPy include directories, so ``find_package(std_msgs)`` in a
downstream rosidl build (our msg_defs) fails.  This script rewrites those
paths, in the venv only, to this interpreter's include directory and the
installed NumPy's include directory.  It is idempotent: a second run finds
nothing to change and says so.

Usage: python tools/repair_ros_wheels.py            (run with the venv's python)
"""

from __future__ import annotations

import sys
import sysconfig
from pathlib import Path

BUILD_PREFIX = "/opt/python/cp311-cp311"


def replacements() -> list[tuple[str, str]]:
    """Return (build-machine path, local path) pairs, longest first."""
    import numpy  # the venv's numpy, the one the generated C extensions compile against

    py_include = sysconfig.get_paths()["include"]
    site = sysconfig.get_paths()["purelib"]
    pairs = [
        (f"{BUILD_PREFIX}/lib/python3.11/site-packages/numpy/_core/include", numpy.get_include()),
        (f"{BUILD_PREFIX}/lib/python3.11/site-packages", site),
        (f"{BUILD_PREFIX}/include/python3.11", py_include),
    ]
    for _, local in pairs:
        if not Path(local).is_dir():
            raise SystemExit(f"repair_ros_wheels: expected directory {local} does not exist")
    return pairs


def repair(prefix: Path) -> int:
    """Rewrite every CMake file under ``prefix/share``; return how many changed."""
    pairs = replacements()
    changed = 0
    for path in sorted((prefix / "share").rglob("*.cmake")):
        text = path.read_text(encoding="utf-8", errors="surrogateescape")
        if BUILD_PREFIX not in text:
            continue
        new = text
        for old, local in pairs:
            new = new.replace(old, local)
        if BUILD_PREFIX in new:
            left = new[new.index(BUILD_PREFIX):].split()[0][:120]
            raise SystemExit(f"repair_ros_wheels: {path}: unknown build-machine path {left!r}")
        path.write_text(new, encoding="utf-8", errors="surrogateescape")
        changed += 1
    return changed


def main() -> int:
    prefix = Path(sys.prefix)
    if prefix == Path(sys.base_prefix):
        print("repair_ros_wheels: refusing to edit a system Python; run it with the venv's python", file=sys.stderr)
        return 2
    changed = repair(prefix)
    print(f"repair_ros_wheels: {changed} CMake file(s) repaired under {prefix / 'share'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
