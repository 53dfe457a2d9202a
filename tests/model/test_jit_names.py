"""Kernels compiled into numba's cache by different processes give the same numbers in one process.

The stepping kernels are built by factories (``kernel._stages_of``, ``kernel._advance_of``,
``elements.nl_dispatch._link``). numba names a compiled function's symbol after its qualified name
and a per-process counter, so closures of one factory compiled in two processes could share a
symbol; a process that then loaded both cached entry points linked one body into both. Seen in
issue 13: with a fresh cache, ``advance_fast`` compiled by one process (the MT gearbox) and
``advance_full`` by another (the AT), the AT's step after the MT's warm-up ran the MT's right-hand
side (no friction rows, no planetary sets) and blew up at step 7. Which processes compile what
depends on the order of tests and commands, so the check here is the cause: every closure that
is compiled into a cached entry point has a name of its own.
"""

from __future__ import annotations

from transmission_sim.model import kernel
from transmission_sim.model.elements import nl_dispatch


def test_every_factory_closure_has_its_own_name() -> None:
    names = [kernel._stages_fast.py_func.__qualname__, kernel._stages_full.py_func.__qualname__,
             kernel._stages_plain.py_func.__qualname__, kernel._advance_fast.py_func.__qualname__,
             kernel._advance_full.py_func.__qualname__]
    fn, links = nl_dispatch.nl_torque, []
    while hasattr(fn, "py_func") and fn.py_func.__closure__:
        links.append(fn.py_func.__qualname__)
        fn = dict(zip(fn.py_func.__code__.co_freevars, (c.cell_contents for c in fn.py_func.__closure__)))["rest"]
    assert len(links) >= 2
    assert len(set(names + links)) == len(names + links)

