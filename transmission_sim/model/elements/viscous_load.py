"""Viscous load: a load torque proportional to speed (road load linearised about a speed).

Torque on the body: ``tau = -c * omega``; reported torque ``T = c * omega``.

Units: ``coefficient_nms_rad`` (N m s/rad). Limits: coefficient >= 0.
Loss (absorbed) power ``c * omega**2`` (W).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, ClassVar

from ..fields import Fields
from ..codes import KIND_LOAD
from .base import Element, LinearTerm, body_ref
from .load_torque import pack_load

__all__ = ["ViscousLoad"]


@dataclass(frozen=True)
class ViscousLoad(Element):
    """Viscous load on ``body``."""

    TYPE: ClassVar[str] = "viscous_load"
    EXAMPLE: ClassVar[dict] = {"body": "b", "coefficient_nms_rad": 0.02}  # yaml_schema.py, docs/elements.md

    name: str
    body: str
    coefficient_nms_rad: float

    def linear_terms(self) -> list[LinearTerm]:
        return [LinearTerm(((self.body, 1.0),), 0.0, self.coefficient_nms_rad)]  # to ground


    def compile_into(self, rows: Any) -> tuple[int, int]:
        return KIND_LOAD, rows.add(load_body=rows.body(self.body), load_par=self.pack())

    def mean_torques(self, speed_rad_s: Mapping[str, float]) -> list[tuple[str, float]]:
        return [(self.body, -(self.coefficient_nms_rad * speed_rad_s[self.body]))]

    @classmethod
    def from_fields(cls, f: Fields, bodies: Sequence[str]) -> ViscousLoad:
        el = cls(
            name=f.string("name"),
            body=body_ref(f, "body", bodies),
            coefficient_nms_rad=f.number("coefficient_nms_rad", ge=0.0),
        )
        f.done()
        return el

    def pack(self) -> tuple[float, ...]:
        return pack_load(0.0, self.coefficient_nms_rad)
