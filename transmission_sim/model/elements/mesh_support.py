"""Mesh support: the bearing and shaft stiffness that holds a gear centre, along the line of action.

A translational body (``body``, ``mass_kg``, coordinate x in m) carries the driven gear's centre of
the gear mesh ``mesh`` (whose ``support_body`` it is); this element ties it to the housing::

    F_s = k_s * x + c_s * dx/dt          (N, on the support body: -F_s; on the housing: +F_s)

and the mesh pushes it with its own force F (gear_mesh.py: delta = r_a theta_a - r_b theta_b - x).
In static equilibrium ``k_m delta = k_s x = F``, so the transmission error is in series::

    TE = r_a theta_a - r_b theta_b = delta + x = F * (1/k_m + 1/k_s)     (rigid support: F/k_m)

which is how stiffer supports lower the dynamic transmission error (001 Figure 15: 7 -> 1 um).
The support is compiled as a linear mesh row named ``<mesh>.support`` (no backlash, smoothed law,
so no contact events), so its deflection x and force F_s are sampled at the output rate like any
mesh's (its coupling torque, per step, is F_s in N): the transmission error of the mesh is ``mesh_displacement_m[mesh] + mesh_displacement_m[
<mesh>.support]`` (``analysis/transmission_error.py``).

Damping: ``damping_ns_m`` (N s/m), or ``damping_ratio`` zeta with ``c_s = 2 zeta sqrt(k_s m)``.
Units: stiffness (N/m), damping (N s/m), mass of the body (kg). Limits: k_s > 0, c_s >= 0.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, ClassVar

from ..codes import KIND_MESH
from ..fields import Fields
from .base import Element, LinearTerm, Tie, body_ref
from .gear_mesh import add_mesh_row, pack_mesh
from .oil_film import pack_oil

__all__ = ["MeshSupport", "is_support_row", "support_row_name"]

_SUFFIX = ".support"


def support_row_name(mesh: str) -> str:
    """The mesh-row name of the support of gear mesh ``mesh`` (``<mesh>.support``)."""
    return mesh + _SUFFIX


def is_support_row(name: str) -> bool:
    """True for a mesh row that is a support (``<mesh>.support``), not a gear mesh."""
    return name.endswith(_SUFFIX)


@dataclass(frozen=True)
class MeshSupport(Element):
    """Support spring-damper of ``body`` (translational) to the housing, for gear mesh ``mesh``."""

    TYPE: ClassVar[str] = "mesh_support"

    name: str
    mesh: str
    body: str
    stiffness_n_m: float
    damping_ratio: float = 0.0
    damping_ns_m: float | None = None

    @classmethod
    def from_fields(cls, f: Fields, bodies: Sequence[str]) -> MeshSupport:
        damping_ns_m = f.get("damping_ns_m", None)
        if damping_ns_m is not None:
            damping_ns_m = f.number("damping_ns_m", ge=0.0)
            if f.has("damping_ratio"):
                raise f.error("damping_ns_m", "give either damping_ratio or damping_ns_m, not both")
        el = cls(name=f.string("name"), mesh=f.string("mesh"), body=body_ref(f, "body", bodies),
                 stiffness_n_m=f.number("stiffness_n_m", gt=0.0),
                 damping_ratio=f.number("damping_ratio", 0.0, ge=0.0), damping_ns_m=damping_ns_m)  # fmt: skip
        f.done()
        return el

    def damping_coefficient_ns_m(self, mass_kg: float) -> float:
        """c_s (N s/m): ``damping_ns_m`` if given, else 2 zeta sqrt(k_s m)."""
        if self.damping_ns_m is not None:
            return self.damping_ns_m
        return 2.0 * self.damping_ratio * math.sqrt(self.stiffness_n_m * mass_kg)

    def support_position_m(self, mesh_force_n: float) -> float:
        """Static x (m) under the mesh force: k_s x = F (initial.py)."""
        return mesh_force_n / self.stiffness_n_m

    def compile_into(self, rows: Any) -> tuple[int, int]:
        """A linear mesh row on delta = 1 * x (its second body is the support itself with coefficient 0:
        the housing does not move), smoothed with no backlash: f(delta) = delta exactly."""
        s = rows.body(self.body)
        row = pack_mesh(1.0, 0.0, self.stiffness_n_m, self.damping_coefficient_ns_m(rows.inertia(s)), 0.0, 1.0e8,
                        damping_always=True)  # fmt: skip
        return KIND_MESH, add_mesh_row(rows, support_row_name(self.mesh), (s, s, -1), row, False, (), None, (0.0, 0.0),
                                       pack_oil(None))  # fmt: skip

    def linear_terms(self) -> list[LinearTerm]:
        """k_s on x (the damping of a ``damping_ratio`` needs the mass, so only ``damping_ns_m`` is given)."""
        return [LinearTerm(((self.body, 1.0),), self.stiffness_n_m, self.damping_ns_m or 0.0)]

    def speed_ties(self) -> list[Tie]:
        return [((self.body, 1.0),)]  # the support starts at rest


def support_problems(couplings: Sequence[Any]) -> list[tuple[int, str, str]]:
    """(coupling index, key, what is wrong) for supports that do not pair up with their gear mesh:
    each ``mesh_support`` names a ``gear_mesh`` whose ``support_body`` is its ``body``, and each
    ``support_body`` has exactly one support."""
    from .gear_mesh import GearMesh

    meshes = {c.name: c for c in couplings if isinstance(c, GearMesh)}
    problems = []
    held: dict[str, int] = {}
    for i, c in enumerate(couplings):
        if not isinstance(c, MeshSupport):
            continue
        mesh = meshes.get(c.mesh)
        if mesh is None:
            problems.append((i, "mesh", f"no gear_mesh named {c.mesh!r} (gear meshes: {', '.join(meshes) or 'none'})"))
        elif mesh.support_body != c.body:
            problems.append((i, "body", f"gear mesh {c.mesh!r} has support_body {mesh.support_body!r}, not {c.body!r}"))
        elif c.mesh in held:
            problems.append((i, "mesh", f"gear mesh {c.mesh!r} already has the support couplings[{held[c.mesh]}]"))
        else:
            held[c.mesh] = i
    for i, c in enumerate(couplings):
        if isinstance(c, GearMesh) and c.support_body and c.name not in held:
            problems.append((i, "support_body", f"{c.support_body!r} needs a mesh_support (mesh: {c.name}) to the housing"))
    return problems
