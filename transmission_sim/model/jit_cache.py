"""Whether numba's on-disk cache already holds the compiled kernels (so a command can say, before
it sits silent for a minute or more, that it is compiling).

numba keys its cache on the source file's path and modification time; ``tools/ros_env.sh`` puts
the source tree first on ``PYTHONPATH`` so that the installed commands and pytest share one cache,
and points ``NUMBA_CACHE_DIR`` at a directory keyed on the model sources.
"""

from __future__ import annotations

from pathlib import Path

__all__ = ["COMPILE_NOTICE", "entry_point", "kernels_cached", "own_name"]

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


def own_name(name: str):
    """Decorator: give a closure that a factory compiles its own ``__name__`` and ``__qualname__``.

    numba names a compiled function's symbol after its qualified name and a per-process counter.
    Two closures of one factory (``kernel._stages_of``, ``kernel._advance_of``,
    ``elements.nl_dispatch._link``) compiled in two processes into two cached entry points can get
    the same symbol, and a process that loads both links one body into both: the AT's
    ``advance_full`` ran the ``_rhs_fast`` stages after a warm-up of ``advance_fast`` had loaded
    first (silently wrong numbers, found in issue 13). Distinct names keep the symbols distinct
    whichever process compiled them (``tests/model/test_jit_names.py``)."""

    def rename(fn):
        fn.__name__ = name
        fn.__qualname__ = name
        return fn

    return rename


def entry_point(dispatcher, args: tuple):
    """The compiled function of ``dispatcher`` for the types of ``args`` (compiled, or loaded from the
    cache, on first use), to be called with arguments of exactly those types.

    A call through the dispatcher types every argument first: with the kernels' ~60 arrays in named
    tuples a call of ``coupling_outputs`` took 12.6 us that way and 3.8 us through its compiled
    function (issue 13). :class:`Simulator`
    resolves its two kernels once and passes them arrays it owns, whose types never change."""
    key = tuple(dispatcher.typeof_pyval(a) for a in args)
    if key not in dispatcher.overloads:
        dispatcher.compile(key)
    return dispatcher.overloads[key].entry_point
