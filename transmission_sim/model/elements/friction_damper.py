"""Coulomb friction damper: a dry friction torque of fixed magnitude across two bodies.

The common NVH add-on between two rotating parts (a friction ring in a clutch hub, a pre-damper
friction washer, a friction damper on an idle gear, a lay-shaft brake): it takes energy out of the
relative oscillation without adding stiffness. Relative speed ``dv = omega_a - omega_b`` (body_b
may be ``ground``: a drag brake on body_a)::

    T = T_c * tanh(dv / v_s) + c * dv        tau_a = -T, tau_b = +T

``T_c`` (``friction_torque_nm``) is the Coulomb torque, ``v_s`` (``stick_speed_rad_s``) the slip
speed below which the sign function is smoothed (regularised Coulomb friction, as the friction
terms of 002 T_DMF and 004 eq. 11-12 in this project), ``c`` an optional viscous part. The
relative deceleration of two free inertias J_a, J_b sliding at dv > 0 is
``T_c (1/J_a + 1/J_b)`` (constant): they stop sliding at ``t = dv_0 / (T_c (1/J_a + 1/J_b))``.

Pitfall: near dv = 0 the smoothed law acts as a viscous damper of ``T_c / v_s`` (N m s/rad); RK4
is stable only while ``substep * T_c / v_s * (1/J_a + 1/J_b) < ~2.8``. A smaller ``v_s`` holds the
bodies closer together at standstill (less creep) but needs a smaller substep.

Loss power ``T * dv >= 0`` (W). Units: N m, rad/s, N m s/rad. Limits: T_c >= 0, v_s > 0, c >= 0.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import ClassVar

from numba import njit

from ..fields import Fields
from .base import NlElement, body_or_ground, body_ref

__all__ = ["FrictionDamper", "friction_damper_torque"]


@dataclass(frozen=True)
class FrictionDamper(NlElement):
    """Coulomb friction damper between ``body_a`` and ``body_b`` (or ground)."""

    TYPE: ClassVar[str] = "friction_damper"
    KERNEL_ID: ClassVar[int] = 8
    EXAMPLE: ClassVar[dict] = {"body_a": "a", "body_b": "b", "friction_torque_nm": 4.0, "stick_speed_rad_s": 0.01,
                               "damping_nms_rad": 0.0}  # yaml_schema.py, docs/elements.md # fmt: skip

    name: str
    body_a: str
    body_b: str
    friction_torque_nm: float          # T_c
    stick_speed_rad_s: float = 0.1     # v_s
    damping_nms_rad: float = 0.0       # c

    @classmethod
    def from_fields(cls, f: Fields, bodies: Sequence[str]) -> FrictionDamper:
        el = cls(
            name=f.string("name"),
            body_a=body_ref(f, "body_a", bodies),
            body_b=body_or_ground(f, "body_b", bodies),
            friction_torque_nm=f.number("friction_torque_nm", ge=0.0),
            stick_speed_rad_s=f.number("stick_speed_rad_s", 0.1, gt=0.0),
            damping_nms_rad=f.number("damping_nms_rad", 0.0, ge=0.0),
        )
        if el.body_a == el.body_b:
            raise f.error("body_b", f"a friction damper needs two different bodies, got {el.body_b!r} twice")
        f.done()
        return el

    def kernel_row(self) -> tuple[float, ...]:
        """(T_c, v_s, c) - the ``p`` of :func:`friction_damper_torque`."""
        return (self.friction_torque_nm, self.stick_speed_rad_s, self.damping_nms_rad)


@njit(cache=True, _nrt=False)
def friction_damper_torque(d, wa, wb, p, u):  # noqa: ARG001 - d, u unused (uniform nl signature)
    """(T, loss_w): friction torque (N m) from body_a to body_b and its loss power (W)."""
    dv = wa - wb
    t = p[0] * math.tanh(dv / p[1]) + p[2] * dv  # regularised Coulomb friction + viscous part
    return t, t * dv


# the compiled law of each element class above (NlElement.LAW)
FrictionDamper.LAW = staticmethod(friction_damper_torque)
