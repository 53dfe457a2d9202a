"""Vehicle: tyre longitudinal slip (``tyre``) and road load (``road_load``), two "nl" couplings.

The vehicle is a one-DOF pure longitudinal model (000, "one DOF pure longitudinal model", each
tyre "a transient formulation of Pacejka's magic formulas"). Its translation is an equivalent
rotating body (YAML body, e.g. ``vehicle``) of inertia ``m * r_w**2`` (kg m^2) turning at
``omega_v = v / r_w`` (rad/s), so that ``m * dv/dt = F`` becomes ``m r_w^2 domega_v/dt = r_w F``.
The same rolling radius ``r_w`` is a parameter of both elements and must match the body inertia.

``tyre`` (KERNEL_ID 4), body_a = wheel (omega_w), body_b = vehicle body (omega_v)::

    v_w   = r_w * omega_w,  v = r_w * omega_v              (m/s)
    v_ref = sqrt(v**2 + v_min**2)                          (m/s, smooth minimum speed)
    kappa = (v_w - v) / v_ref                              (-, longitudinal slip, SAE)
    x     = B * kappa
    F_x   = D * sin(C * atan(x - E * (x - atan(x))))       (N, Pacejka magic formula, D = mu * F_z)
    T     = r_w * F_x                                      tau_wheel = -T, tau_vehicle = +T
    loss  = F_x * (v_w - v) >= 0                           (W, slip power)

Small-slip stiffness ``dF_x/dkappa = B*C*D`` (N per unit slip); peak ``D`` at
``B*kappa = tan(pi/(2C))`` for E = 0. What 000 uses and what is kept: 000 runs a *transient*
magic formula (a slip state with a relaxation length); this element is the *steady-state* magic
formula, which keeps no state of its own. The relaxation length acts at low speed like a
longitudinal tyre spring; here the minimum speed ``v_min`` bounds the slip instead: at standstill
``kappa = (v_w - v)/v_min`` and the tyre behaves like a viscous coupling of
``r_w**2 * B*C*D / v_min`` (N m s/rad). Pitfall: that coupling grows as v_min shrinks; RK4 needs
``substep * r_w**2 * B*C*D / (v_min * I_wheel) < ~2.8``. Initial speeds (``RIGID = True``,
``kinematics.constrained_speeds``): the tyre starts rolling without slip, ``omega_w = omega_v``.

``road_load`` (KERNEL_ID 5), body_a = vehicle body, body_b = ``ground``::

    v       = r_w * (omega_a - omega_b)                      (m/s)
    F_roll  = f_r * m * g * cos(alpha) * tanh(v / v_s)       (N, rolling resistance, smooth sign)
    F_aero  = 1/2 * rho * C_d * A * v * |v|                   (N, aerodynamic drag)
    F_grade = m * g * sin(alpha)                              (N, road grade, uphill alpha > 0)
    T       = r_w * (F_roll + F_aero + F_grade)               tau_vehicle = -T
    loss    = (F_roll + F_aero) * v >= 0                      (W; the grade term stores energy)

000 tunes the road load with "an additional road slope" (the grade, either sign) to match the
measured speed; ``grade_rad`` is that knob.

Units: radii (m), loads (N), speeds (m/s), mass (kg), angles (rad), rho (kg/m^3), A (m^2).
Limits: r_w > 0, F_z > 0, mu > 0, B > 0, 0 < C <= 2 and E <= 1 (then sign(F_x) = sign(kappa),
so the tyre is passive), v_min > 0, m > 0, f_r >= 0, C_d >= 0, A >= 0, rho >= 0, v_s > 0,
|alpha| < pi/2.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
from numba import njit

from ..fields import Fields
from .base import GROUND, NlElement, body_or_ground, body_ref

__all__ = ["GRAVITY_M_S2", "RoadLoad", "Tyre", "road_load_torque", "tyre_torque"]

GRAVITY_M_S2 = 9.80665
"""Standard gravity (m/s^2)."""

_NO_INPUT = np.zeros(0)


@dataclass(frozen=True)
class Tyre(NlElement):
    """Longitudinal tyre force between a wheel (``body_a``) and the vehicle body (``body_b``)."""

    TYPE: ClassVar[str] = "tyre"
    KERNEL_ID: ClassVar[int] = 4
    RIGID: ClassVar[bool] = True  # initial speeds: rolling without slip (kinematics.constrained_speeds)

    name: str
    body_a: str
    body_b: str
    rolling_radius_m: float
    normal_load_n: float
    peak_friction: float = 1.0           # mu: D = mu * F_z
    stiffness_factor: float = 10.0       # B (-)
    shape_factor: float = 1.9            # C (-)
    curvature_factor: float = 0.97       # E (-)
    min_speed_m_s: float = 0.5           # v_min

    @classmethod
    def from_fields(cls, f: Fields, bodies: Sequence[str]) -> Tyre:
        el = cls(
            name=f.string("name"),
            body_a=body_ref(f, "body_a", bodies),
            body_b=body_ref(f, "body_b", bodies),
            rolling_radius_m=f.number("rolling_radius_m", gt=0.0),
            normal_load_n=f.number("normal_load_n", gt=0.0),
            peak_friction=f.number("peak_friction", 1.0, gt=0.0),
            stiffness_factor=f.number("stiffness_factor", 10.0, gt=0.0),
            shape_factor=f.number("shape_factor", 1.9, gt=0.0, le=2.0),
            curvature_factor=f.number("curvature_factor", 0.97, le=1.0),
            min_speed_m_s=f.number("min_speed_m_s", 0.5, gt=0.0),
        )
        if el.body_a == el.body_b:
            raise f.error("body_b", f"a tyre needs two different bodies, got {el.body_b!r} twice")
        f.done()
        return el

    @property
    def slip_stiffness_n(self) -> float:
        """dF_x/dkappa at kappa = 0: B*C*D (N per unit slip)."""
        return self.stiffness_factor * self.shape_factor * self.peak_friction * self.normal_load_n

    def kernel_row(self) -> tuple[float, ...]:
        """(r_w, D, B, C, E, v_min) - the ``p`` of :func:`tyre_torque`."""
        return (
            self.rolling_radius_m,
            self.peak_friction * self.normal_load_n,
            self.stiffness_factor,
            self.shape_factor,
            self.curvature_factor,
            self.min_speed_m_s,
        )


@dataclass(frozen=True)
class RoadLoad(NlElement):
    """Rolling resistance, aerodynamic drag and grade on the vehicle body (``body_a``) to ground."""

    TYPE: ClassVar[str] = "road_load"
    KERNEL_ID: ClassVar[int] = 5

    name: str
    body_a: str
    mass_kg: float
    rolling_radius_m: float
    body_b: str = GROUND
    rolling_resistance: float = 0.0      # f_r (-)
    drag_coefficient: float = 0.0        # C_d (-)
    frontal_area_m2: float = 0.0         # A
    air_density_kg_m3: float = 1.2       # rho
    grade_rad: float = 0.0               # alpha, uphill > 0
    smoothing_speed_m_s: float = 0.1     # v_s of the rolling-resistance sign

    @classmethod
    def from_fields(cls, f: Fields, bodies: Sequence[str]) -> RoadLoad:
        el = cls(
            name=f.string("name"),
            body_a=body_ref(f, "body_a", bodies),
            body_b=body_or_ground(f, "body_b", bodies, default=GROUND),
            mass_kg=f.number("mass_kg", gt=0.0),
            rolling_radius_m=f.number("rolling_radius_m", gt=0.0),
            rolling_resistance=f.number("rolling_resistance", 0.0, ge=0.0),
            drag_coefficient=f.number("drag_coefficient", 0.0, ge=0.0),
            frontal_area_m2=f.number("frontal_area_m2", 0.0, ge=0.0),
            air_density_kg_m3=f.number("air_density_kg_m3", 1.2, ge=0.0),
            grade_rad=f.number("grade_rad", 0.0),
            smoothing_speed_m_s=f.number("smoothing_speed_m_s", 0.1, gt=0.0),
        )
        if not abs(el.grade_rad) < 0.5 * math.pi:
            raise f.error("grade_rad", f"must lie strictly between -pi/2 and pi/2, got {el.grade_rad:g}")
        if el.body_a == el.body_b:
            raise f.error("body_b", f"road load needs two different bodies, got {el.body_b!r} twice")
        f.done()
        return el

    @property
    def equivalent_inertia_kg_m2(self) -> float:
        """m * r_w**2 (kg m^2): the vehicle body inertia that matches this element."""
        return self.mass_kg * self.rolling_radius_m**2

    def force_n(self, speed_m_s: float) -> float:
        """F_roll + F_aero + F_grade (N) at vehicle speed ``speed_m_s``, plain Python."""
        p = np.array(self.kernel_row())
        return float(road_load_torque(0.0, speed_m_s / p[0], 0.0, p, _NO_INPUT)[0] / p[0])

    def kernel_row(self) -> tuple[float, ...]:
        """(r_w, f_r m g cos(alpha), 1/2 rho C_d A, m g sin(alpha), v_s) - the ``p`` of
        :func:`road_load_torque`."""
        mg = self.mass_kg * GRAVITY_M_S2
        return (
            self.rolling_radius_m,
            self.rolling_resistance * mg * math.cos(self.grade_rad),
            0.5 * self.air_density_kg_m3 * self.drag_coefficient * self.frontal_area_m2,
            mg * math.sin(self.grade_rad),
            self.smoothing_speed_m_s,
        )


@njit(cache=True, _nrt=False)
def tyre_torque(d, wa, wb, p, u):  # noqa: ARG001 - nl slot signature (d, u unused)
    """(T, loss_w): tyre torque from wheel a to vehicle body b (N m) and slip power (W).

    p = (r_w, D, B, C, E, v_min), see :meth:`Tyre.kernel_row`.
    """
    r = p[0]
    v_w = r * wa  # wheel circumferential speed (m/s)
    v = r * wb  # vehicle speed (m/s)
    v_ref = math.sqrt(v * v + p[5] * p[5])  # smooth max(|v|, v_min)
    slip_v = v_w - v
    x = p[2] * slip_v / v_ref  # B * kappa, kappa = (v_w - v)/|v|
    fx = p[1] * math.sin(p[3] * math.atan(x - p[4] * (x - math.atan(x))))  # 000 tyre: Pacejka magic formula [14]
    return r * fx, fx * slip_v


@njit(cache=True, _nrt=False)
def road_load_torque(d, wa, wb, p, u):  # noqa: ARG001 - nl slot signature (d, u unused)
    """(T, loss_w): road-load torque on the vehicle body (N m, tau_a = -T) and the power dissipated
    by rolling resistance and drag (W).

    p = (r_w, f_r m g cos(alpha), 1/2 rho C_d A, m g sin(alpha), v_s), see :meth:`RoadLoad.kernel_row`.
    """
    r = p[0]
    v = r * (wa - wb)
    f_roll = p[1] * math.tanh(v / p[4])  # 000 vehicle: rolling resistance, smooth sign
    f_aero = p[2] * v * abs(v)  # 000 vehicle: aerodynamic drag 1/2 rho C_d A v^2
    f_grade = p[3]  # 000 vehicle: road slope m g sin(alpha)
    return r * (f_roll + f_aero + f_grade), (f_roll + f_aero) * v


# the compiled law of each element class above (NlElement.LAW)
Tyre.LAW = staticmethod(tyre_torque)
RoadLoad.LAW = staticmethod(road_load_torque)
