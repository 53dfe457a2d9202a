"""Planetary gear set: sun, ring, carrier and N planets with compliant sun-planet and ring-planet meshes.

All member angles are absolute and in one physical direction (planets: spin about their own axis).
Base radii ``r_s``, ``r_p``, ``r_r`` (m). Mesh deflections along the lines of action, from the
no-slip conditions in the carrier frame (planet i, each mesh with the gear_mesh backlash law)::

    delta_sp = r_s*(theta_s - theta_c) + r_p*(theta_p - theta_c)     (sun on planet, external)
    delta_rp = r_r*(theta_r - theta_c) - r_p*(theta_p - theta_c)     (ring on planet, internal)
    F = k * f(delta, x_b) + c * ddelta * h,   tau_j = -(d delta / d theta_j) * F

Both forces are positive when the sun drives against a held ring (the drive flanks; a massless
planet then carries F_rp = F_sp, and the ring reaction is ``(r_r / r_s) * T_sun``).

With both deflections zero the Willis equation follows: (w_r - w_c)/(w_s - w_c) = -r_s/r_r =
-z_s/z_r. Each mesh is compiled as a three-body mesh (``kernel.py``: delta = c_a*theta_a +
c_b*theta_b + c_c*theta_c) named ``<set>.sun_<planet>`` and ``<set>.ring_<planet>``; the planets'
orbital inertia belongs in the carrier's inertia (the gyroscopic coupling is neglected, as in
lumped torsional planetary models). The set's reported torque is the torque on the sun.

Units: radii (m), stiffness (N/m), damping (N s/m), half backlash (m). Limits: radii > 0 with
``r_r = r_s + 2 r_p`` within 2 % (coaxial), k > 0, c >= 0, x_b >= 0, at least one planet.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, ClassVar

from ..codes import KIND_PLANETARY
from ..fields import Fields
from .gear_mesh import add_mesh_row, pack_mesh
from .oil_film import pack_oil
from .base import Element, LinearTerm, Tie, _tie, body_ref

__all__ = ["PL_COUNT", "PL_FIRST", "PlanetarySet"]

# CompiledModel.pl_range columns: the set's meshes are mesh rows first .. first + count - 1
# (sun-planet, planet-ring per planet: the sun meshes are the even offsets)
PL_FIRST = 0
PL_COUNT = 1


@dataclass(frozen=True)
class PlanetarySet(Element):
    """Simple planetary set (one planet row)."""

    TYPE: ClassVar[str] = "planetary_set"
    FIXED_RATIO: ClassVar[bool] = False  # no static equilibrium under it (initial.py)

    name: str
    sun: str
    ring: str
    carrier: str
    planets: tuple[str, ...]
    sun_base_radius_m: float
    planet_base_radius_m: float
    ring_base_radius_m: float
    stiffness_n_m: float
    half_backlash_m: float = 0.0
    damping_ns_m: float = 0.0

    def linear_terms(self) -> list[LinearTerm]:
        """One three-body term per mesh (sun-planet, planet-ring), in contact."""
        return [LinearTerm(((a, ca), (b, cb), (c, cc)), self.stiffness_n_m, self.damping_ns_m)
                for _, a, b, c, ca, cb, cc in self.mesh_coefficients()]


    def compile_into(self, rows: Any) -> tuple[int, int]:
        """A ``pl_range`` row plus two mesh rows per planet (sun-planet, planet-ring), exact contact
        unless the run overrides the contact form."""
        span = {PL_FIRST: rows.count("mesh_body"), PL_COUNT: 2 * len(self.planets)}
        k = rows.add(pl_range=tuple(span[q] for q in range(len(span))))
        sigma = rows.sigma_1_m if rows.sigma_1_m is not None else 1.0e10
        for name, a, b, cc, ca, cb, ccc in self.mesh_coefficients():
            row = pack_mesh(ca, -cb, self.stiffness_n_m, self.damping_ns_m, self.half_backlash_m, sigma, r_c_m=ccc)
            add_mesh_row(rows, name, (rows.body(a), rows.body(b), rows.body(cc)), row, (rows.contact or "exact") == "exact",
                         (), None, (0.0, 0.0), pack_oil(None))  # fmt: skip
        return KIND_PLANETARY, k

    def speed_ties(self) -> list[Tie]:
        return [_tie((a, ca), (b, cb), (cc, ccc)) for _, a, b, cc, ca, cb, ccc in self.mesh_coefficients()]

    def mesh_coefficients(self) -> list[tuple[str, str, str, str, float, float, float]]:
        """(mesh name, a, b, carrier, c_a, c_b, c_c) per mesh: delta = c_a th_a + c_b th_b + c_c th_c."""
        rs, rp, rr = self.sun_base_radius_m, self.planet_base_radius_m, self.ring_base_radius_m
        rows = []
        for p in self.planets:
            rows.append((f"{self.name}.sun_{p}", self.sun, p, self.carrier, rs, rp, -(rs + rp)))
            rows.append((f"{self.name}.ring_{p}", self.ring, p, self.carrier, rr, -rp, rp - rr))
        return rows

    @classmethod
    def from_fields(cls, f: Fields, bodies: Sequence[str]) -> PlanetarySet:
        planets = f.sequence("planets")
        if not planets:
            raise f.error("planets", "at least one planet body is required")
        names = []
        for i, p in enumerate(planets):
            if not isinstance(p, str) or p not in bodies:
                raise f.error(f"planets[{i}]", f"unknown body {p!r} (bodies: {', '.join(bodies)})")
            names.append(p)
        el = cls(
            name=f.string("name"),
            sun=body_ref(f, "sun", bodies),
            ring=body_ref(f, "ring", bodies),
            carrier=body_ref(f, "carrier", bodies),
            planets=tuple(names),
            sun_base_radius_m=f.number("sun_base_radius_m", gt=0.0),
            planet_base_radius_m=f.number("planet_base_radius_m", gt=0.0),
            ring_base_radius_m=f.number("ring_base_radius_m", gt=0.0),
            stiffness_n_m=f.number("stiffness_n_m", gt=0.0),
            half_backlash_m=f.number("half_backlash_m", 0.0, ge=0.0),
            damping_ns_m=f.number("damping_ns_m", 0.0, ge=0.0),
        )
        members = [el.sun, el.ring, el.carrier, *el.planets]
        if len(set(members)) != len(members):
            raise f.error("planets", f"sun, ring, carrier and planets must be distinct bodies, got {members}")
        coax = el.sun_base_radius_m + 2.0 * el.planet_base_radius_m
        if abs(coax / el.ring_base_radius_m - 1.0) > 0.02:
            raise f.error(
                "ring_base_radius_m",
                f"r_s + 2 r_p = {coax:g} m does not match ring_base_radius_m = {el.ring_base_radius_m:g} (2 %)",
            )
        f.done()
        return el
