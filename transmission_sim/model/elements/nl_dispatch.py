"""Kernel dispatch of the speed/angle couplings ("nl" slot, docs/shifting_elements.md).

``nl_torque(kind, d, wa, wb, p, u) -> (T, loss_w)`` calls the law (``LAW``) of the registered
element type whose ``KERNEL_ID`` is ``kind``: ``d = theta_a - theta_b`` (rad), ``wa``, ``wb``
(rad/s), ``p`` the element's ``kernel_row()`` (float64), ``u`` the step's actuator inputs. ``T``
is transmitted from body_a to body_b (tau_a = -T, tau_b = +T). An unregistered id returns NaN so
that a wiring mistake cannot pass silently.

The dispatch is built from the registry (``NL_TYPES`` in ``elements/__init__.py``), one compiled
``if kind == KERNEL_ID`` link per type, so registering a type is one line there and nothing here.
numba's cache of a caller does not see a changed registry; ``tools/ros_env.sh`` keys the cache
directory on every ``model/`` source, the registry included.
"""

from __future__ import annotations

import math
from typing import Any

from numba import njit

from ..jit_cache import own_name
from . import NL_TYPES

__all__ = ["nl_torque"]


@njit(cache=True, _nrt=False)
def _unregistered(kind, d, wa, wb, p, u):  # noqa: ARG001 - uniform nl signature
    return math.nan, math.nan


def _link(kernel_id: int, law: Any, rest: Any) -> Any:
    """``law`` if ``kind == kernel_id``, else the rest of the chain."""

    @njit(cache=True, _nrt=False)
    @own_name(f"link_{kernel_id}")
    def link(kind, d, wa, wb, p, u):
        if kind == kernel_id:
            return law(d, wa, wb, p, u)
        return rest(kind, d, wa, wb, p, u)

    return link


def _chain(types: tuple[type, ...]) -> Any:
    fn = _unregistered
    for cls in reversed(types):
        fn = _link(int(cls.KERNEL_ID), cls.LAW, fn)  # type: ignore[attr-defined]
    return fn


nl_torque = _chain(NL_TYPES)
