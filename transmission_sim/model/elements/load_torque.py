"""Load torque: a constant torque opposing positive rotation of one body (vehicle load).

Torque on the body: ``tau = -T_L``; reported torque ``T = T_L``.

Units: ``torque_nm`` (N m), any sign (negative = the load drives the body, e.g. coast).
Reported "loss" power is the power absorbed by the load, ``T_L * omega`` (W); it is negative
when the load drives the body.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import ClassVar

from ..fields import Fields
from .base import body_ref

__all__ = ["LoadTorque"]


@dataclass(frozen=True)
class LoadTorque:
    """Constant load torque on ``body``."""

    TYPE: ClassVar[str] = "load_torque"

    name: str
    body: str
    torque_nm: float

    @classmethod
    def from_fields(cls, f: Fields, bodies: Sequence[str]) -> LoadTorque:
        el = cls(name=f.string("name"), body=body_ref(f, "body", bodies), torque_nm=f.number("torque_nm"))
        f.done()
        return el
