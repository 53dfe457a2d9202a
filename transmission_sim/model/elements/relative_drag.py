"""Relative drag: viscous drag between two bodies (unloaded gear on its shaft).

Torque on body_a (004 eq. 23, body_a = unloaded gear UO, body_b = output shaft EO)::

    T_D4 = -c * (omega_a - omega_b)     tau_a = T_D4, tau_b = -T_D4
    transmitted torque T = -tau_a = c * (omega_a - omega_b)

Units: ``coefficient_nms_rad`` (N m s/rad). Limits: coefficient >= 0.
Loss power ``c * (omega_a - omega_b)**2`` (W).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, ClassVar

from ..fields import Fields
from ..codes import KIND_RELDRAG
from .base import Element, LinearTerm, body_ref, twist_term

__all__ = ["RelativeDrag"]


@dataclass(frozen=True)
class RelativeDrag(Element):
    """Viscous drag between ``body_a`` and ``body_b``."""

    TYPE: ClassVar[str] = "relative_drag"

    name: str
    body_a: str
    body_b: str
    coefficient_nms_rad: float

    def linear_terms(self) -> list[LinearTerm]:
        return [twist_term(self.body_a, self.body_b, 0.0, self.coefficient_nms_rad)]


    def compile_into(self, rows: Any) -> tuple[int, int]:
        return KIND_RELDRAG, rows.add(reldrag_body=(rows.body(self.body_a), rows.body(self.body_b)),
                                      reldrag_par=self.coefficient_nms_rad)

    def mean_torques(self, speed_rad_s: Mapping[str, float]) -> list[tuple[str, float]]:
        td = self.coefficient_nms_rad * (speed_rad_s[self.body_a] - speed_rad_s[self.body_b])  # 004 eq. 23
        return [(self.body_a, -td), (self.body_b, td)]

    @classmethod
    def from_fields(cls, f: Fields, bodies: Sequence[str]) -> RelativeDrag:
        el = cls(
            name=f.string("name"),
            body_a=body_ref(f, "body_a", bodies),
            body_b=body_ref(f, "body_b", bodies),
            coefficient_nms_rad=f.number("coefficient_nms_rad", ge=0.0),
        )
        f.done()
        return el
