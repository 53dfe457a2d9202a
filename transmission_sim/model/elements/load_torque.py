"""Load torque: a constant torque opposing positive rotation of one body (vehicle load).

Torque on the body: ``tau = -T_L``; reported torque ``T = T_L``.

Units: ``torque_nm`` (N m), any sign (negative = the load drives the body, e.g. coast).
Reported "loss" power is the power absorbed by the load, ``T_L * omega`` (W); it is negative
when the load drives the body.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, ClassVar

from numba import njit

from ..fields import Fields
from ..codes import KIND_LOAD
from .base import Element, LinearTerm, body_ref, packed

__all__ = ["LOAD_WIDTH", "LoadTorque", "load_law", "pack_load"]

# packed row (CompiledModel.load_par columns), shared with viscous_load
LOAD_TORQUE = 0        # constant torque T_L (N m)
LOAD_C = 1             # viscous coefficient c (N m s/rad)
LOAD_WIDTH = 2


def pack_load(torque_nm: float, coefficient_nms_rad: float) -> tuple[float, ...]:
    """The kernel row of one load (``LOAD_*`` columns)."""
    return packed(LOAD_WIDTH, {LOAD_TORQUE: torque_nm, LOAD_C: coefficient_nms_rad})


@dataclass(frozen=True)
class LoadTorque(Element):
    """Constant load torque on ``body``."""

    TYPE: ClassVar[str] = "load_torque"

    name: str
    body: str
    torque_nm: float

    def linear_terms(self) -> list[LinearTerm]:
        return []  # a constant torque: no stiffness, no damping


    def compile_into(self, rows: Any) -> tuple[int, int]:
        return KIND_LOAD, rows.add(load_body=rows.body(self.body), load_par=self.pack())

    def mean_torques(self, speed_rad_s: Mapping[str, float]) -> list[tuple[str, float]]:  # noqa: ARG002
        return [(self.body, -self.torque_nm)]

    @classmethod
    def from_fields(cls, f: Fields, bodies: Sequence[str]) -> LoadTorque:
        el = cls(name=f.string("name"), body=body_ref(f, "body", bodies), torque_nm=f.number("torque_nm"))
        f.done()
        return el

    def pack(self) -> tuple[float, ...]:
        return pack_load(self.torque_nm, 0.0)


@njit(cache=True, _nrt=False)
def load_law(w, t_l, c):
    """(T, loss_w): torque taken from the body (N m) at its speed ``w`` (rad/s), ``T = T_L + c w``
    (LOAD_TORQUE, LOAD_C), and the power it takes (W)."""
    t = t_l + c * w
    return t, t * w
