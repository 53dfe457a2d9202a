"""Body: one rigid rotating inertia (one degree of freedom).

Equation of motion (004 eq. 15-20, generalised): ``I * d2theta/dt2 = sum of coupling torques``.

Units: ``inertia_kg_m2`` (kg m^2). Limits: inertia > 0.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

from ..fields import Fields

__all__ = ["Body"]


@dataclass(frozen=True)
class Body:
    """One inertia; its angle and speed are state entries in model order."""

    KEYS: ClassVar[tuple[str, ...]] = ("name", "inertia_kg_m2")

    name: str
    inertia_kg_m2: float

    @classmethod
    def from_fields(cls, f: Fields) -> Body:
        body = cls(name=f.string("name"), inertia_kg_m2=f.number("inertia_kg_m2", gt=0.0))
        f.done()
        return body
