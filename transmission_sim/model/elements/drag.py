"""Drag: viscous drag of one body to ground (oil churning, bearing drag).

Torque on the body (004 eq. 22a-c)::

    T_D = -c * omega          reported torque T = c * omega (taken from the body)

Units: ``coefficient_nms_rad`` (N m s/rad). Limits: coefficient >= 0.
Loss power ``c * omega**2`` (W).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, ClassVar

from numba import njit

from ..fields import Fields
from ..codes import KIND_DRAG
from .base import Element, LinearTerm, body_ref

__all__ = ["Drag", "viscous_law"]


@dataclass(frozen=True)
class Drag(Element):
    """Viscous drag of ``body`` to ground."""

    TYPE: ClassVar[str] = "drag"

    name: str
    body: str
    coefficient_nms_rad: float

    def linear_terms(self) -> list[LinearTerm]:
        return [LinearTerm(((self.body, 1.0),), 0.0, self.coefficient_nms_rad)]  # to ground


    def compile_into(self, rows: Any) -> tuple[int, int]:
        return KIND_DRAG, rows.add(drag_body=rows.body(self.body), drag_par=self.coefficient_nms_rad)

    def mean_torques(self, speed_rad_s: Mapping[str, float]) -> list[tuple[str, float]]:
        return [(self.body, -(self.coefficient_nms_rad * speed_rad_s[self.body]))]  # 004 eq. 22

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
