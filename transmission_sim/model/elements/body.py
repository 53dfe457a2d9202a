"""Body: one rigid rotating inertia, or one translating mass (one degree of freedom).

Equation of motion (004 eq. 15-20, generalised): ``I * d2theta/dt2 = sum of coupling torques``;
for a translational body (``mass_kg`` instead of ``inertia_kg_m2``): ``m * d2x/dt2 = sum of
coupling forces``, the same equation in other units. A translational body carries a gear centre
along a mesh's line of action (``gear_mesh.support_body``, ``mesh_support.py``); its coordinate x
(m) and velocity (m/s) travel in the ``angle_rad`` / ``speed_rad_s`` slots of the state.

Units: ``inertia_kg_m2`` (kg m^2) or ``mass_kg`` (kg). Limits: > 0, exactly one of the two.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

from ..fields import Fields

__all__ = ["Body"]


@dataclass(frozen=True)
class Body:
    """One inertia (or mass); its coordinate and rate are state entries in model order."""

    KEYS: ClassVar[tuple[str, ...]] = ("name", "inertia_kg_m2", "mass_kg")

    name: str
    inertia_kg_m2: float  # the generalized inertia: kg m^2, or kg for a translational body
    translational: bool = False

    @classmethod
    def from_fields(cls, f: Fields) -> Body:
        name = f.string("name")
        if f.has("mass_kg"):
            if f.has("inertia_kg_m2"):
                raise f.error("mass_kg", "give inertia_kg_m2 (rotating) or mass_kg (translational), not both")
            body = cls(name=name, inertia_kg_m2=f.number("mass_kg", gt=0.0), translational=True)
        else:
            body = cls(name=name, inertia_kg_m2=f.number("inertia_kg_m2", gt=0.0))
        f.done()
        return body
