"""Whether numba's on-disk cache already holds the compiled kernels (so a command can say, before
it sits silent for a minute or more, that it is compiling).

numba keys its cache on the source file's path and modification time; ``tools/ros_env.sh`` puts
the source tree first on ``PYTHONPATH`` so that the installed commands and pytest share one cache,
and points ``NUMBA_CACHE_DIR`` at a directory keyed on the model sources.
"""

from __future__ import annotations

from pathlib import Path

__all__ = ["COMPILE_NOTICE", "kernels_cached"]

COMPILE_NOTICE = ("compiling the numba kernels (once per checkout and model/ edit: about 1-2 min on a "
                  "2-vCPU VM; cached afterwards)")  # fmt: skip


def kernels_cached() -> bool:
    """True if the cache index of the stepping and output kernels exists (True if it cannot tell)."""
    from .kernel import advance, coupling_outputs

    try:
        return all(Path(f._cache._cache_file._index_path).exists() for f in (advance, coupling_outputs))
    except AttributeError:  # another numba layout: do not claim a compile
        return True
