"""Splined hub with circumferential clearance and a preload (anti-rattle) spring.

A hub on a splined shaft (a clutch hub on the input shaft, a synchronizer hub, a sliding gear)
has a few tenths of a degree of spline clearance; an anti-rattle spring (wave spring, O-ring,
preload ring) holds the teeth against one flank until the oscillating torque beats the preload.
The transmitted torque from ``body_a`` (shaft) to ``body_b`` (hub), ``d = theta_a - theta_b``,
``dv = omega_a - omega_b``::

    T = T_p + k_p d + k_t g(d) + c_t g'(d) dv          tau_a = -T, tau_b = +T
    g(d) = s(d - phi) - s(-d - phi),  s(x) = (x + sqrt(x**2 + eps**2)) / 2

``g`` is the clearance (dead-zone) function of 003 eq. 6 / 004 eq. 14 with a C-infinity corner of
width ``eps`` (``smoothing_rad``): ``g -> d - phi`` past the flank, 0 inside the clearance
``|d| < phi`` (``half_clearance_rad``), and ``g'`` in [0, 1] is the share of tooth contact that
weights the tooth damping ``c_t`` (the "damping in contact only" choice of 004 eq. 14). The
preload spring ``T_p + k_p d`` (``preload_torque_nm``, ``preload_stiffness_nm_rad``) acts across
the whole clearance; the sign of ``T_p`` picks the flank it loads. Potential energy
``V = T_p d + k_p d**2 / 2 + k_t G(d)`` with ``G' = g``; ``modes`` linearises with the teeth in
contact (tangent ``k_p + k_t``), the counterpart of a closed backlash.

Pitfall: the corner stiffness changes over ``eps``; RK4 needs a substep well below the contact
period ``2 pi sqrt(J_eff / k_t)`` (the stability estimate takes ``k_p + k_t``).

Loss power ``c_t g'(d) dv**2 >= 0`` (W). Units: rad, N m, N m/rad, N m s/rad. Limits: phi >= 0,
k_t > 0, c_t >= 0, k_p >= 0, eps > 0.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import ClassVar

from numba import njit

from ..fields import Fields
from .base import NlElement, body_ref

__all__ = ["SplinedHub", "splined_hub_torque"]


@dataclass(frozen=True)
class SplinedHub(NlElement):
    """Spline clearance with tooth stiffness and a preload spring between ``body_a`` and ``body_b``."""

    TYPE: ClassVar[str] = "splined_hub"
    KERNEL_ID: ClassVar[int] = 9
    EXAMPLE: ClassVar[dict] = {"body_a": "a", "body_b": "b", "half_clearance_rad": 0.004, "tooth_stiffness_nm_rad": 2.0e5,
                               "tooth_damping_nms_rad": 2.0, "preload_torque_nm": 3.0, "preload_stiffness_nm_rad": 50.0,
                               "smoothing_rad": 1.0e-6}  # yaml_schema.py, docs/elements.md # fmt: skip

    name: str
    body_a: str
    body_b: str
    half_clearance_rad: float          # phi
    tooth_stiffness_nm_rad: float      # k_t
    tooth_damping_nms_rad: float = 0.0  # c_t
    preload_torque_nm: float = 0.0     # T_p
    preload_stiffness_nm_rad: float = 0.0  # k_p
    smoothing_rad: float = 1.0e-6      # eps

    @classmethod
    def from_fields(cls, f: Fields, bodies: Sequence[str]) -> SplinedHub:
        el = cls(
            name=f.string("name"),
            body_a=body_ref(f, "body_a", bodies),
            body_b=body_ref(f, "body_b", bodies),
            half_clearance_rad=f.number("half_clearance_rad", ge=0.0),
            tooth_stiffness_nm_rad=f.number("tooth_stiffness_nm_rad", gt=0.0),
            tooth_damping_nms_rad=f.number("tooth_damping_nms_rad", 0.0, ge=0.0),
            preload_torque_nm=f.number("preload_torque_nm", 0.0),
            preload_stiffness_nm_rad=f.number("preload_stiffness_nm_rad", 0.0, ge=0.0),
            smoothing_rad=f.number("smoothing_rad", 1.0e-6, gt=0.0),
        )
        if el.body_a == el.body_b:
            raise f.error("body_b", f"a splined hub needs two different bodies, got {el.body_b!r} twice")
        f.done()
        return el

    def linear_twist_rad(self) -> float:
        """Teeth in contact on the positive flank, 1000 corner widths past it (g' = 1 - 2.5e-7)."""
        return self.half_clearance_rad + 1000.0 * self.smoothing_rad

    def kernel_row(self) -> tuple[float, ...]:
        """(phi, k_t, c_t, T_p, k_p, eps) - the ``p`` of :func:`splined_hub_torque`."""
        return (self.half_clearance_rad, self.tooth_stiffness_nm_rad, self.tooth_damping_nms_rad,
                self.preload_torque_nm, self.preload_stiffness_nm_rad, self.smoothing_rad)  # fmt: skip


@njit(cache=True, _nrt=False)
def splined_hub_torque(d, wa, wb, p, u):  # noqa: ARG001 - u unused (uniform nl signature)
    """(T, loss_w): torque (N m) from body_a to body_b and the tooth damping loss (W)."""
    phi, k_t, c_t, t_p, k_p, eps = p[0], p[1], p[2], p[3], p[4], p[5]
    xp = d - phi
    xm = -d - phi
    rp = math.sqrt(xp * xp + eps * eps)
    rm = math.sqrt(xm * xm + eps * eps)
    g = 0.5 * (xp + rp) - 0.5 * (xm + rm)  # smoothed dead zone, 003 eq. 6 / 004 eq. 14
    contact = 0.5 * (1.0 + xp / rp) + 0.5 * (1.0 + xm / rm)  # g'(d) in [0, 1]
    dv = wa - wb
    damp = c_t * contact * dv
    return t_p + k_p * d + k_t * g + damp, damp * dv


# the compiled law of each element class above (NlElement.LAW)
SplinedHub.LAW = staticmethod(splined_hub_torque)
