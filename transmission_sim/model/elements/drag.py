"""Drag: viscous drag of one body to ground (oil churning, bearing drag).

Torque on the body (004 eq. 22a-c)::

    T_D = -c * omega          reported torque T = c * omega (taken from the body)

Units: ``coefficient_nms_rad`` (N m s/rad). Limits: coefficient >= 0.
Loss power ``c * omega**2`` (W).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import ClassVar

from numba import njit

from ..fields import Fields
from .base import LinearTerm, body_ref

__all__ = ["Drag", "viscous_law"]


@dataclass(frozen=True)
class Drag:
    """Viscous drag of ``body`` to ground."""

    TYPE: ClassVar[str] = "drag"

    name: str
    body: str
    coefficient_nms_rad: float

    def linear_terms(self) -> list[LinearTerm]:
        return [LinearTerm(((self.body, 1.0),), 0.0, self.coefficient_nms_rad)]  # to ground

    @classmethod
    def from_fields(cls, f: Fields, bodies: Sequence[str]) -> Drag:
        el = cls(
            name=f.string("name"),
            body=body_ref(f, "body", bodies),
            coefficient_nms_rad=f.number("coefficient_nms_rad", ge=0.0),
        )
        f.done()
        return el


@njit(cache=True, _nrt=False)
def viscous_law(w, c):
    """(T, loss_w): viscous torque ``c w`` (N m) at (relative) speed ``w`` (rad/s) and its loss (W);
    drag to ground (004 eq. 22) and relative drag (004 eq. 23)."""
    t = c * w
    return t, t * w
