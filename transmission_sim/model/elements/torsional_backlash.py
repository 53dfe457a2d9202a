"""Torsional backlash: a spring-damper with a clearance (Modelica Rotational ``ElastoBacklash``).

Relative angle ``d = theta_a - theta_b - d_0`` (rad; ``d_0`` = 0 for this element, the dog-gap
centre for the dog teeth of a synchronizer). With half clearance ``b``::

    T = k * f(d, b) + c * dd * h        tau_a = -T, tau_b = +T       (003 eq. 1-3, 6)

- exact form: ``f = d - b`` (d > b), ``0`` (|d| <= b), ``d + b`` (d < -b); ``h`` = 1 in contact,
  0 in the clearance (003 eq. 6, the backlash function in rotation instead of along the line of
  action); contact and separation are located inside the substep (``kernel.py``). With
  ``damping: always`` h = 1 everywhere: 003 eq. 1-3 write the damping ``c_1 (r_D dtheta_D - r_1
  dtheta_1)`` outside the backlash function, so it also acts across the open clearance.
- smoothed form: 004 eq. 14 in rotation with ``xi(x) = 2/pi*atan(sigma_rad*x)``.

003 uses it as the engaging clearance (synchronizer sleeve / spline) in series with the gear pair:
at the input shaft (CI, between driver and gear), at the output (CO, between gear and load), or
none (NC).

Units: stiffness (N m/rad), damping (N m s/rad), half clearance (rad), sigma_rad (1/rad).
Limits: k >= 0, c >= 0, b >= 0, sigma > 0. Loss power ``c * dd**2 * h`` (W).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, ClassVar, Literal

from ..codes import KIND_BACKLASH
from ..errors import ModelError
from ..fields import Fields
from .gear_mesh import backlash_region, clearance_law
from .base import LinearTerm, TwistElement, body_ref, invert_monotone, packed, twist_term

__all__ = ["BL_C", "BL_DAMP_ALWAYS", "BL_K", "BL_SIGMA", "BL_WIDTH", "BL_XB", "TorsionalBacklash", "pack_backlash"]

# packed row (CompiledModel.bl_par columns), also the dog teeth of a synchronizer
BL_K = 0               # contact stiffness (N m/rad)
BL_C = 1               # damping (N m s/rad)
BL_XB = 2              # half clearance (rad)
BL_SIGMA = 3           # smoothing (1/rad)
BL_DAMP_ALWAYS = 4     # 1.0: damping also in the gap, 0.0: in contact only
BL_WIDTH = 5


def pack_backlash(stiffness_nm_rad: float, damping_nms_rad: float, half_clearance_rad: float, sigma_rad: float,
                  damping_always: bool = False) -> tuple[float, ...]:
    """The kernel row of one backlash row (``BL_*`` columns)."""
    return packed(BL_WIDTH, {
        BL_K: stiffness_nm_rad, BL_C: damping_nms_rad, BL_XB: half_clearance_rad, BL_SIGMA: sigma_rad,
        BL_DAMP_ALWAYS: 1.0 if damping_always else 0.0,
    })  # fmt: skip


@dataclass(frozen=True)
class TorsionalBacklash(TwistElement):
    """Elasto-backlash between ``body_a`` and ``body_b``."""

    TYPE: ClassVar[str] = "torsional_backlash"

    name: str
    body_a: str
    body_b: str
    stiffness_nm_rad: float
    half_clearance_rad: float
    damping_nms_rad: float = 0.0
    contact: Literal["exact", "smoothed"] = "exact"
    sigma_rad: float = 1.0e6
    damping: Literal["contact", "always"] = "contact"

    @classmethod
    def from_fields(cls, f: Fields, bodies: Sequence[str]) -> TorsionalBacklash:
        el = cls(
            name=f.string("name"),
            body_a=body_ref(f, "body_a", bodies),
            body_b=body_ref(f, "body_b", bodies),
            stiffness_nm_rad=f.number("stiffness_nm_rad", ge=0.0),
            half_clearance_rad=f.number("half_clearance_rad", ge=0.0),
            damping_nms_rad=f.number("damping_nms_rad", 0.0, ge=0.0),
            contact=f.choice("contact", ("exact", "smoothed"), "exact"),  # type: ignore[arg-type]
            sigma_rad=f.number("sigma_rad", 1.0e6, gt=0.0),
            damping=f.choice("damping", ("contact", "always"), "contact"),  # type: ignore[arg-type]
        )
        if el.body_a == el.body_b:
            raise f.error("body_b", f"needs two different bodies, got {el.body_b!r} twice")
        f.done()
        return el

    def linear_terms(self) -> list[LinearTerm]:
        """In contact (clearance closed)."""
        return [twist_term(self.body_a, self.body_b, self.stiffness_nm_rad, self.damping_nms_rad)]


    def compile_into(self, rows: Any) -> tuple[int, int]:
        exact = (rows.contact or self.contact) == "exact"
        return KIND_BACKLASH, rows.add(bl_body=(rows.body(self.body_a), rows.body(self.body_b)), bl_par=self.pack(),
                                       bl_exact=1 if exact else 0, bl_sync=-1)  # fmt: skip

    def static_deflection(self, cm: Any, row: int, force: float, key: str) -> float:
        """Twist (rad) at which the clearance law carries torque ``force`` at rest (003 eq. 6 / 004 eq. 14)."""
        p = [float(x) for x in cm.bl_par[row]]
        xb = p[BL_XB]
        if force == 0.0:
            return 0.0
        if p[BL_K] == 0.0:
            raise ModelError(cm.model.source_path, key, "zero-stiffness backlash cannot carry the mean torque")
        exact = int(cm.bl_exact[row])

        def torque(d: float) -> float:
            return clearance_law(d, 0.0, p[BL_K], p[BL_C], xb, p[BL_SIGMA], p[BL_DAMP_ALWAYS], exact,
                                 backlash_region(d, xb))[0]  # 003 eq. 6 / 004 eq. 14 # fmt: skip

        return invert_monotone(torque, force, max(xb, 1e-6) * 2)

    def pack(self) -> tuple[float, ...]:
        return pack_backlash(self.stiffness_nm_rad, self.damping_nms_rad, self.half_clearance_rad, self.sigma_rad,
                             self.damping == "always")

