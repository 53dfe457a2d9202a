"""A result directory that appears whole or not at all (``report`` and ``paper`` pages)."""

from __future__ import annotations

import os
import shutil
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path

__all__ = ["partial_dir"]


@contextmanager
def partial_dir(out: Path, error: Callable[[str], Exception]) -> Iterator[Path]:
    """Yield a hidden ``.NAME.partial-PID`` directory beside ``out``, renamed to ``out`` when the
    block ends; on any exception it is removed, so nothing half-written looks finished.

    Raises:
        ``error(message)`` if ``out`` appeared meanwhile.
    """
    tmp = out.parent / f".{out.name}.partial-{os.getpid()}"
    if tmp.exists():
        shutil.rmtree(tmp)
    tmp.mkdir(parents=True)
    try:
        yield tmp
        if out.exists():
            raise error(f"{out}: output appeared while it was being written")
        tmp.rename(out)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
