"""Idle gear drag: oil churning, needle-bearing and synchronizer-cone shear drag (002 eq. 10-15).

``T = scale * (T_c + T_r + T_s)`` (002 eq. 15), transmitted from body_a (the idle gear) to body_b;
each part is optional (a YAML sub-block), all act on the speed ``dw = omega_a - omega_b``::

    tau_a = -T, tau_b = +T, loss power T * dw >= 0 (every part has the sign of dw)

Which body_b: churning is drag against the oil in the sump, i.e. against the **housing**, and acts
on the absolute gear speed; the bearing and the synchronizer cone shear act between the gear and
**its shaft** (relative speed, reaction on the shaft). One (T) pair cannot do both, so
``churning:`` is only accepted with ``body_b: ground``; write one element to ground (churning, and
the bearing/cone parts too if the shaft is not modelled) and one to the shaft (bearing, cone).

**Churning** (``churning:``, 002 eq. 10-12, Changenet's law), omega = dw (= omega_a)::

    T_c = 0.5 * rho * omega**2 * S_m * r_p**3 * C_m                          (002 eq. 10)
    Fr  = omega**2 * r_p / g,   Re = omega * r_p**2 / nu,   nu = eta / rho     (002 eq. 11-12)
    C_m = 1.366 * (h/2r_p)**0.45 * (V/8r_p**3)**0.1 * Fr**-0.6 * Re**-0.21                (Re <= 6000)
    C_m = 3.644 * (h/2r_p)**0.1 * (V/8r_p**3)**-0.35 * Fr**-0.88 * (b/2r_p)**0.85         (Re >= 9000)

- 6000 < Re < 9000 (002 gives no law): C_m is interpolated linearly in Re between the two laws.
- T_c grows like |omega|**0.59 (laminar) at low speed: its slope is infinite at omega = 0, so below
  ``linear_below_rad_s`` (default 1 rad/s) T_c is linear through zero (RK4 stays stable).

**Rolling (needle) bearing** (``bearing:``, 002 eq. 13, Palmgren / ISO TR 14179-2 in SI units:
T in N m, nu in m^2/s, dN in rpm, d_m in m; the printed constants 10^3, 0.002 and 16 are the
N mm / mm^2/s / mm constants converted, 1e3 * 0.002**(2/3) = 15.87 ~ 16)::

    T_r = 1e3 * f0 * (nu*dN)**(2/3) * d_m**3     (nu*dN >= 0.002),   16 * f0 * d_m**3   (below)
    dN  = |dw| * 30/pi (rpm)

  taken here as ``max(16 f0 d_m^3, 1e3 f0 (nu dN)^(2/3) d_m^3)`` (continuous; differs from the
  printed switch only for nu*dN in [0.002, 0.00202]) and given the sign of dw by
  ``tanh(dw / smoothing_rad_s)`` (the low-speed branch is a dry-friction-like constant; default
  smoothing 1 rad/s).

**Synchronizer cone oil shear** (``synchronizer:``, 002 eq. 14), Couette shear in the gap j_c
between the blocker-ring cone and the gear cone (mean radius R, cone length L)::

    T_s = 4 pi^2 mu L R^3 dN / (30 j_c) = cone_surfaces * 2 pi mu L R^3 dw / j_c

  The printed 4 pi^2/30 per rpm is twice the single-surface Couette torque 2 pi mu L R^3 dw / j_c,
  i.e. two sheared cone surfaces (double cone): ``cone_surfaces`` (default 2 reproduces eq. 14).

``scale`` (-, default 1) multiplies the sum: the drag-torque knob of 002 Figure 19.

Units: eta (Pa s), rho (kg/m^3), lengths and radii (m), S_m (m^2), V (m^3), speeds (rad/s).
Limits: eta > 0, rho > 0, geometry > 0 (immersion depth, volume, area > 0), f0 >= 0, scale >= 0.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import ClassVar

from numba import njit

from ..fields import Fields
from .base import GROUND, NlElement, body_or_ground, body_ref

__all__ = [
    "BearingDrag",
    "ChurningDrag",
    "ConeShearDrag",
    "IdleGearDrag",
    "churning_coefficient",
    "idle_gear_drag_torque",
]

GRAVITY_M_S2 = 9.80665
_RPM_PER_RAD_S = 30.0 / math.pi


@dataclass(frozen=True)
class ChurningDrag:
    """``churning:`` - gear dipping into the oil sump (002 eq. 10-12)."""

    pitch_radius_m: float          # r_p
    immersed_area_m2: float        # S_m
    immersion_depth_m: float       # h
    oil_volume_m3: float           # V
    face_width_m: float            # b
    linear_below_rad_s: float = 1.0


@dataclass(frozen=True)
class BearingDrag:
    """``bearing:`` - needle bearing of the idle gear on its shaft (002 eq. 13)."""

    lubrication_factor: float      # f0 (ISO TR 14179-2)
    mean_diameter_m: float         # d_m
    smoothing_rad_s: float = 1.0


@dataclass(frozen=True)
class ConeShearDrag:
    """``synchronizer:`` - oil shear in the open synchronizer cone (002 eq. 14)."""

    cone_length_m: float           # L
    cone_radius_m: float           # R (mean)
    clearance_m: float             # j_c
    cone_surfaces: int = 2


@dataclass(frozen=True)
class IdleGearDrag(NlElement):
    """Drag of idle gear ``body_a`` against ``body_b`` (its shaft, or ``ground``)."""

    TYPE: ClassVar[str] = "idle_gear_drag"
    KERNEL_ID: ClassVar[int] = 3

    name: str
    body_a: str
    body_b: str
    dynamic_viscosity_pa_s: float
    density_kg_m3: float
    churning: ChurningDrag | None = None
    bearing: BearingDrag | None = None
    synchronizer: ConeShearDrag | None = None
    scale: float = 1.0

    @classmethod
    def from_fields(cls, f: Fields, bodies: Sequence[str]) -> IdleGearDrag:
        name = f.string("name")
        body_a = body_ref(f, "body_a", bodies)
        body_b = body_or_ground(f, "body_b", bodies, default=GROUND)
        churning = bearing = sync = None
        if f.get("churning", None) is not None:
            c = f.sub("churning")
            churning = ChurningDrag(
                pitch_radius_m=c.number("pitch_radius_m", gt=0.0),
                immersed_area_m2=c.number("immersed_area_m2", gt=0.0),
                immersion_depth_m=c.number("immersion_depth_m", gt=0.0),
                oil_volume_m3=c.number("oil_volume_m3", gt=0.0),
                face_width_m=c.number("face_width_m", gt=0.0),
                linear_below_rad_s=c.number("linear_below_rad_s", 1.0, gt=0.0),
            )
            c.done()
            if body_b != GROUND:
                raise f.error(
                    "churning",
                    f"churning acts against the housing: needs body_b: ground, got {body_b!r} "
                    "(put churning in a second idle_gear_drag to ground)",
                )
        if f.get("bearing", None) is not None:
            b = f.sub("bearing")
            bearing = BearingDrag(
                lubrication_factor=b.number("lubrication_factor", ge=0.0),
                mean_diameter_m=b.number("mean_diameter_m", gt=0.0),
                smoothing_rad_s=b.number("smoothing_rad_s", 1.0, gt=0.0),
            )
            b.done()
        if f.get("synchronizer", None) is not None:
            s = f.sub("synchronizer")
            sync = ConeShearDrag(
                cone_length_m=s.number("cone_length_m", gt=0.0),
                cone_radius_m=s.number("cone_radius_m", gt=0.0),
                clearance_m=s.number("clearance_m", gt=0.0),
                cone_surfaces=s.integer("cone_surfaces", 2, ge=1),
            )
            s.done()
        el = cls(
            name=name,
            body_a=body_a,
            body_b=body_b,
            dynamic_viscosity_pa_s=f.number("dynamic_viscosity_pa_s", gt=0.0),
            density_kg_m3=f.number("density_kg_m3", gt=0.0),
            churning=churning,
            bearing=bearing,
            synchronizer=sync,
            scale=f.number("scale", 1.0, ge=0.0),
        )
        if churning is None and bearing is None and sync is None:
            raise f.error("churning", "give at least one of churning, bearing, synchronizer")
        if el.body_a == el.body_b:
            raise f.error("body_b", f"a drag needs two different bodies, got {el.body_b!r} twice")
        f.done()
        return el

    @property
    def kinematic_viscosity_m2_s(self) -> float:
        return self.dynamic_viscosity_pa_s / self.density_kg_m3

    def kernel_row(self) -> tuple[float, ...]:
        """The ``p`` of :func:`idle_gear_drag_torque` (geometry factors of eq. 12 folded in)::

        [0] scale, [1] nu (m^2/s),
        [2] churning on, [3] 0.5*rho*S_m*r_p^3, [4] r_p, [5] c_low, [6] c_high, [7] linear_below,
        [8] bearing on, [9] f0*d_m^3, [10] smoothing,
        [11] cone shear coefficient cone_surfaces*2*pi*mu*L*R^3/j_c (N m s/rad)
        """
        row = [self.scale, self.kinematic_viscosity_m2_s] + [0.0] * 10
        c = self.churning
        if c is not None:
            r = c.pitch_radius_m
            hr = c.immersion_depth_m / (2.0 * r)
            vr = c.oil_volume_m3 / (8.0 * r**3)
            br = c.face_width_m / (2.0 * r)
            row[2] = 1.0
            row[3] = 0.5 * self.density_kg_m3 * c.immersed_area_m2 * r**3  # 002 eq. 10
            row[4] = r
            row[5] = 1.366 * hr**0.45 * vr**0.1  # 002 eq. 12, Re <= 6000 geometry factor
            row[6] = 3.644 * hr**0.1 * vr**-0.35 * br**0.85  # 002 eq. 12, Re >= 9000 geometry factor
            row[7] = c.linear_below_rad_s
        b = self.bearing
        if b is not None:
            row[8] = 1.0
            row[9] = b.lubrication_factor * b.mean_diameter_m**3  # 002 eq. 13
            row[10] = b.smoothing_rad_s
        s = self.synchronizer
        if s is not None:
            row[11] = (
                s.cone_surfaces * 2.0 * math.pi * self.dynamic_viscosity_pa_s * s.cone_length_m * s.cone_radius_m**3
                / s.clearance_m
            )  # 002 eq. 14
        return tuple(row)


@njit(cache=True, _nrt=False)
def churning_coefficient(w, nu, r, c_low, c_high):
    """C_m (-) at |omega| = ``w`` > 0 (002 eq. 11-12), linear in Re between 6000 and 9000."""
    fr = w * w * r / GRAVITY_M_S2  # 002 eq. 11
    re = w * r * r / nu  # 002 eq. 12
    if re <= 6000.0:
        return c_low * fr**-0.6 * re**-0.21  # 002 eq. 12, laminar
    hi = c_high * fr**-0.88  # 002 eq. 12, turbulent
    if re >= 9000.0:
        return hi
    lo = c_low * fr**-0.6 * re**-0.21
    lam = (re - 6000.0) / 3000.0
    return (1.0 - lam) * lo + lam * hi


@njit(cache=True, _nrt=False)
def idle_gear_drag_torque(d, wa, wb, p, u):  # noqa: ARG001 - d, u unused (uniform nl signature)
    """(T, loss_w): drag torque (N m) from the idle gear (body_a) to body_b and its loss (W)."""
    dw = wa - wb
    aw = abs(dw)
    nu = p[1]
    t = 0.0
    if p[2] > 0.0:  # churning, 002 eq. 10-12
        w_lin = p[7]
        if aw >= w_lin:
            t += p[3] * dw * aw * churning_coefficient(aw, nu, p[4], p[5], p[6])  # 002 eq. 10
        else:
            t += p[3] * w_lin * churning_coefficient(w_lin, nu, p[4], p[5], p[6]) * dw  # linear below w_lin
    if p[8] > 0.0:  # bearing, 002 eq. 13
        x = nu * aw * _RPM_PER_RAD_S
        mag = 16.0 * p[9]  # 002 eq. 13, nu*dN < 0.002
        hi = 1.0e3 * p[9] * x ** (2.0 / 3.0)  # 002 eq. 13, nu*dN >= 0.002
        if hi > mag:
            mag = hi
        t += mag * math.tanh(dw / p[10])
    t += p[11] * dw  # 002 eq. 14
    t *= p[0]  # 002 eq. 15 (sum), times scale
    return t, t * dw


# the compiled law of each element class above (NlElement.LAW)
IdleGearDrag.LAW = staticmethod(idle_gear_drag_torque)
