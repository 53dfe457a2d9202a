"""Whether numba's on-disk cache already holds the compiled kernels (so a command can say, before
it sits silent for a minute or more, that it is compiling).

numba keys its cache on the source file's path and modification time; ``tools/ros_env.sh`` puts
the source tree first on ``PYTHONPATH`` so that the installed commands and pytest share one cache,
and points ``NUMBA_CACHE_DIR`` at a directory keyed on the model sources.
"""

from __future__ import annotations

from pathlib import Path

__all__ = ["COMPILE_NOTICE", "kernels_cached"]

COMPILE_NOTICE = ("compiling the numba kernels of this element set (once per checkout and model/ edit: "
                  "about 20-40 s on a 2-vCPU VM; cached afterwards)")  # fmt: skip


def kernels_cached(cm) -> bool:
    """True if numba's cache holds the stepping and output kernels that the compiled model ``cm``
    runs on (``kernel.integrator_for``: the fast or the full right-hand side), True if it cannot
    tell."""
    from .kernel import coupling_outputs, integrator_for

    advance, _ = integrator_for(cm.kernel_args())
    try:
        return all(_in_cache(f) for f in (advance, coupling_outputs))
    except AttributeError:  # another numba layout: do not claim a compile
        return True


def _in_cache(dispatcher) -> bool:
    """Whether the cache index holds an entry of this function's current source."""
    cache = dispatcher._cache
    key = cache._index_key(None, dispatcher.targetctx.codegen())[1:]
    return any(k[1:] == key for k in cache._cache_file._load_index())
