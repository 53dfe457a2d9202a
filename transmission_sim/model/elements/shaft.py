"""Shaft: linear torsional spring-damper between two bodies.

Transmitted torque (004 eq. 16-17, plus a viscous term)::

    T = k * (theta_a - theta_b) + c * (omega_a - omega_b)      tau_a = -T, tau_b = +T

Units: ``stiffness_nm_rad`` (N m/rad), ``damping_nms_rad`` (N m s/rad).
Limits: stiffness >= 0, damping >= 0. Loss power ``c * (omega_a - omega_b)**2`` (W).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, ClassVar

from numba import njit

from ..fields import Fields
from ..codes import KIND_SHAFT
from ..errors import ModelError
from .base import LinearTerm, TwistElement, body_ref, packed, twist_term

__all__ = ["SHAFT_C", "SHAFT_K", "SHAFT_WIDTH", "Shaft", "shaft_law"]

# packed row (CompiledModel.shaft_par columns)
SHAFT_K = 0  # stiffness (N m/rad)
SHAFT_C = 1  # damping (N m s/rad)
SHAFT_WIDTH = 2


@dataclass(frozen=True)
class Shaft(TwistElement):
    """Spring-damper between ``body_a`` and ``body_b``."""

    TYPE: ClassVar[str] = "shaft"

    name: str
    body_a: str
    body_b: str
    stiffness_nm_rad: float
    damping_nms_rad: float = 0.0

    @classmethod
    def from_fields(cls, f: Fields, bodies: Sequence[str]) -> Shaft:
        el = cls(
            name=f.string("name"),
            body_a=body_ref(f, "body_a", bodies),
            body_b=body_ref(f, "body_b", bodies),
            stiffness_nm_rad=f.number("stiffness_nm_rad", ge=0.0),
            damping_nms_rad=f.number("damping_nms_rad", 0.0, ge=0.0),
        )
        f.done()
        return el

    def linear_terms(self) -> list[LinearTerm]:
        return [twist_term(self.body_a, self.body_b, self.stiffness_nm_rad, self.damping_nms_rad)]


    def compile_into(self, rows: Any) -> tuple[int, int]:
        return KIND_SHAFT, rows.add(shaft_body=(rows.body(self.body_a), rows.body(self.body_b)), shaft_par=self.pack())

    def static_deflection(self, cm: Any, row: int, force: float, key: str) -> float:  # noqa: ARG002
        """Twist (rad) at transmitted torque ``force`` (N m): T / k."""
        k = self.stiffness_nm_rad
        if k == 0.0:
            if force != 0.0:
                raise ModelError(cm.model.source_path, key, "zero-stiffness shaft cannot carry the mean torque")
            return 0.0
        return force / k

    def pack(self) -> tuple[float, ...]:
        """The kernel row of this shaft (``SHAFT_*`` columns)."""
        return packed(SHAFT_WIDTH, {SHAFT_K: self.stiffness_nm_rad, SHAFT_C: self.damping_nms_rad})


@njit(cache=True, _nrt=False)
def shaft_law(d_rad, dv_rad_s, k, c):
    """(T, loss_w): transmitted torque (N m) at twist ``d_rad`` and twist rate ``dv_rad_s`` of a
    shaft of stiffness ``k`` (SHAFT_K) and damping ``c`` (SHAFT_C), and the viscous loss (W).
    Scalars, not the packed row: a row in the argument list costs the kernel ~8 % (measured)."""
    cdv = c * dv_rad_s
    return k * d_rad + cdv, cdv * dv_rad_s  # 004 eq. 16 (k_S term) + viscous
