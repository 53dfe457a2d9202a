"""Viscous load: a load torque proportional to speed (road load linearised about a speed).

Torque on the body: ``tau = -c * omega``; reported torque ``T = c * omega``.

Units: ``coefficient_nms_rad`` (N m s/rad). Limits: coefficient >= 0.
Loss (absorbed) power ``c * omega**2`` (W).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import ClassVar

from ..fields import Fields
from .base import LinearTerm, body_ref
from .load_torque import pack_load

__all__ = ["ViscousLoad"]


@dataclass(frozen=True)
class ViscousLoad:
    """Viscous load on ``body``."""

    TYPE: ClassVar[str] = "viscous_load"

    name: str
    body: str
    coefficient_nms_rad: float

    def linear_terms(self) -> list[LinearTerm]:
        return [LinearTerm(((self.body, 1.0),), 0.0, self.coefficient_nms_rad)]  # to ground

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
