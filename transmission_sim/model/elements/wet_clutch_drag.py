"""Wet clutch drag: viscous drag torque across an open wet multi-plate clutch (002 eq. 16-21).

body_a = one half of the open clutch (e.g. the drum on the DMF secondary), body_b = the other half
(the driven plates on their input shaft). Slip ``dw = omega_a - omega_b``, reference speed
``w = omega_b`` (002 names "w and dw" the speeds of the driven disc and the slip; the printed
sentence is garbled, this is the reading that keeps ``D > 0`` below). Per friction gap of
clearance h, between inner radius r_i and outer radius r_o, with oil flow Q per gap::

    D    = w**2 + w*dw + 0.3*dw**2                      (> 0 unless w = dw = 0)
    r_u  = sqrt(6*Q*eta / (rho*pi*h**3*D))              (m, unclamped critical radius, 002 eq. 16)
    r*   = min(max(r_u, r_i), r_o)                      (002 eq. 16)
    phi(r) = (r_u / r)**2                               (oil volume fraction beyond r*, 002 eq. 19)
    T_oil  = pi*eta*dw*N/(2h) * (r*^4 - r_i^4)                                 (002 eq. 17)
    T_mix  = 2*pi*eta*dw*N/h * int_{r*}^{r_o} phi(r) r^3 dr
           = pi*eta*dw*N/h * r_u**2 * (r_o**2 - r*^2)                          (002 eq. 18)
    T_mist = 2*pi*eta_m*dw*N/h * int_{r*}^{r_o} (1 - phi(r)) r^3 dr
           = 2*pi*eta_m*dw*N/h * ((r_o^4 - r*^4)/4 - r_u**2*(r_o**2 - r*^2)/2)  (002 eq. 20)
    T      = T_oil + T_mix + T_mist                     tau_a = -T, tau_b = +T  (002 eq. 21)

States (002 Figure 5), from the slip through D: **oil film** ``r_u >= r_o`` (full film, T_oil
only, grows linearly with dw), **mixed** ``r_i < r_u < r_o`` (film inside r*, oil/mist outside),
**mist** ``r_u <= r_i`` (no full film; T_oil = 0). T is continuous across both boundaries.

Pitfall: 002 eq. 20 prints the oil viscosity eta_0 in T_mist. Then T_mix + T_mist would be the
full-film torque over [r*, r_o] at every speed, and the drag could never fall with speed as 002
Figure 6 shows. The mist term carries the viscosity of the oil mist (air with droplets):
``mist_viscosity_pa_s``, default 1.8e-5 Pa s (air, 20 degC), so the gap's effective viscosity is
``phi*eta + (1 - phi)*eta_m``.

Loss power ``T * dw >= 0`` (W). Units: radii, clearance (m), Q (m^3/s, per friction gap),
viscosities (Pa s), density (kg/m^3). Limits: 0 < r_i < r_o, N >= 1 (number of friction faces =
oil gaps), h > 0, Q >= 0, eta > 0, rho > 0, eta_m >= 0. Surface tension is not used (002 does not).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import ClassVar, Literal

from numba import njit

from ..fields import Fields
from .base import NlElement, body_or_ground, body_ref

__all__ = ["WetClutchDrag", "wet_clutch_drag_torque"]

DragState = Literal["oil-film", "mixed", "mist"]


@dataclass(frozen=True)
class WetClutchDrag(NlElement):
    """Drag of the open wet clutch between ``body_a`` and ``body_b``."""

    TYPE: ClassVar[str] = "wet_clutch_drag"
    KERNEL_ID: ClassVar[int] = 2

    name: str
    body_a: str
    body_b: str
    inner_radius_m: float
    outer_radius_m: float
    friction_faces: int
    clearance_m: float
    oil_flow_m3_s: float
    dynamic_viscosity_pa_s: float
    density_kg_m3: float
    mist_viscosity_pa_s: float = 1.8e-5

    @classmethod
    def from_fields(cls, f: Fields, bodies: Sequence[str]) -> WetClutchDrag:
        el = cls(
            name=f.string("name"),
            body_a=body_ref(f, "body_a", bodies),
            body_b=body_or_ground(f, "body_b", bodies),
            inner_radius_m=f.number("inner_radius_m", gt=0.0),
            outer_radius_m=f.number("outer_radius_m", gt=0.0),
            friction_faces=f.integer("friction_faces", ge=1),
            clearance_m=f.number("clearance_m", gt=0.0),
            oil_flow_m3_s=f.number("oil_flow_m3_s", ge=0.0),
            dynamic_viscosity_pa_s=f.number("dynamic_viscosity_pa_s", gt=0.0),
            density_kg_m3=f.number("density_kg_m3", gt=0.0),
            mist_viscosity_pa_s=f.number("mist_viscosity_pa_s", 1.8e-5, ge=0.0),
        )
        if not el.inner_radius_m < el.outer_radius_m:
            raise f.error(
                "inner_radius_m", f"must be < outer_radius_m = {el.outer_radius_m:g}, got {el.inner_radius_m:g}"
            )
        if el.body_a == el.body_b:
            raise f.error("body_b", f"a clutch drag needs two different bodies, got {el.body_b!r} twice")
        f.done()
        return el

    def kernel_row(self) -> tuple[float, ...]:
        """(r_i, r_o, N, h, Q, eta, rho, eta_m) - the ``p`` of :func:`wet_clutch_drag_torque`."""
        return (
            self.inner_radius_m,
            self.outer_radius_m,
            float(self.friction_faces),
            self.clearance_m,
            self.oil_flow_m3_s,
            self.dynamic_viscosity_pa_s,
            self.density_kg_m3,
            self.mist_viscosity_pa_s,
        )

    def state_at(self, omega_a_rad_s: float, omega_b_rad_s: float) -> DragState:
        """Lubrication state at the given speeds (plain Python, for reports and tests)."""
        w, dw = omega_b_rad_s, omega_a_rad_s - omega_b_rad_s
        den = w * w + w * dw + 0.3 * dw * dw  # 002 eq. 16
        h = self.clearance_m
        num = 6.0 * self.oil_flow_m3_s * self.dynamic_viscosity_pa_s  # 002 eq. 16
        scale = self.density_kg_m3 * math.pi * h**3 * den
        if num >= self.outer_radius_m**2 * scale:
            return "oil-film"
        if num > self.inner_radius_m**2 * scale:
            return "mixed"
        return "mist"


@njit(cache=True, _nrt=False)
def wet_clutch_drag_torque(d, wa, wb, p, u):  # noqa: ARG001 - d, u unused (uniform nl signature)
    """(T, loss_w): drag torque (N m) from body_a to body_b and its loss power (W)."""
    ri = p[0]
    ro = p[1]
    n = p[2]
    h = p[3]
    q = p[4]
    eta = p[5]
    rho = p[6]
    eta_m = p[7]
    w = wb
    dw = wa - wb
    den = rho * math.pi * h * h * h * (w * w + w * dw + 0.3 * dw * dw)  # 002 eq. 16
    num = 6.0 * q * eta  # 002 eq. 16
    ro2 = ro * ro
    ri2 = ri * ri
    if num >= ro2 * den:  # oil-film state (also w = dw = 0): r* = r_o
        t = math.pi * eta * dw * n / (2.0 * h) * (ro2 * ro2 - ri2 * ri2)  # 002 eq. 17
        return t, t * dw
    ru2 = num / den  # r_u**2, 002 eq. 16
    rs2 = ru2 if ru2 > ri2 else ri2  # r*^2 clamped to r_i (mist state), 002 eq. 16
    t_oil = math.pi * eta * dw * n / (2.0 * h) * (rs2 * rs2 - ri2 * ri2)  # 002 eq. 17
    t_mix = math.pi * eta * dw * n / h * ru2 * (ro2 - rs2)  # 002 eq. 18-19
    t_mist = (
        2.0 * math.pi * eta_m * dw * n / h * (0.25 * (ro2 * ro2 - rs2 * rs2) - 0.5 * ru2 * (ro2 - rs2))
    )  # 002 eq. 20
    t = t_oil + t_mix + t_mist  # 002 eq. 21
    return t, t * dw


# the compiled law of each element class above (NlElement.LAW)
WetClutchDrag.LAW = staticmethod(wet_clutch_drag_torque)
