"""Dual-mass flywheel: two-stage arc-spring damper with free play and dry friction (002 T_DMF).

Relative angle and speed ``v = theta_a - theta_b``, ``dv = omega_a - omega_b`` (body_a = primary
mass with the engine, body_b = secondary mass with the clutch drum). Transmitted torque (002,
T_DMF under eq. 2, ``tanh`` smoothing of the piecewise-linear characteristic)::

    T_k = K2*v + (K2 - K1)/2 * [(v - t1)*tanh(s*(v - t1)) - (v + t1)*tanh(s*(v + t1))]
               + K1/2        * [(v - t0)*tanh(s*(v - t0)) - (v + t0)*tanh(s*(v + t0))]
    T_f = M0 * tanh(s_v * dv)                       (dry friction of the damper)
    T_c = c * dv                                    (optional viscous damping)
    T   = T_k + T_f + T_c                           tau_a = -T, tau_b = +T

For ``s -> inf`` T_k is piecewise linear (check: all tanh = +-1): ``0`` for ``|v| <= t0`` (free
play), ``K1*(v - t0)`` for ``t0 < v <= t1``, ``K1*(t1 - t0) + K2*(v - t1)`` for ``v > t1``, odd in v.
So ``t0`` (theta_D0, "idle travel angle") is the half free play and ``t1`` (theta_D1) is the
angle, measured from the centre like t0, where the second stage starts (t1 > t0).

Pitfall (same as 004 eq. 12, see clutch_damper.py): the paper prints the friction term as
``M0*tanh(sigma*theta)``, a function of the *angle*, which is a conservative step and dissipates
nothing. A dry-friction torque acts against the sliding *speed*, so ``tanh(s_v * dv)`` is used,
with its own ``sigma_velocity_s_rad``. Near dv = 0 it behaves like a viscous damper of
``M0*s_v`` (N m s/rad): RK4 is stable only while ``substep * M0 * s_v / I_min < ~2.8``.
002 gives ``M0 = (0.05 ~ 0.1) * M_emax`` (maximum engine torque).

Optional speed-dependent stiffness (000: "the DMF model takes into account the variation of the
elastic and damping characteristics with the rotational speed"; 000 gives no law): both stage
stiffnesses and the friction torque scale with the primary speed as ``(1 + kappa * omega_a**2)``
(centrifugal load on the arc springs), ``kappa = speed_factor_s2_rad2`` (default 0: off).

Loss power ``(T_f + T_c) * dv >= 0`` (W); the spring part stores energy.

Units: stiffness (N m/rad), angles (rad), M0 (N m), c (N m s/rad), ``sigma_rad`` (1/rad),
``sigma_velocity_s_rad`` (s/rad), ``speed_factor_s2_rad2`` (s^2/rad^2).
Limits: K1, K2 >= 0, 0 <= t0 < t1, M0 >= 0, c >= 0, sigmas > 0, kappa >= 0.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import ClassVar

from numba import njit

from ..fields import Fields
from .base import NlElement, body_ref

__all__ = ["DualMassFlywheel", "dual_mass_flywheel_torque"]


@dataclass(frozen=True)
class DualMassFlywheel(NlElement):
    """Two-stage DMF damper with free play and dry friction between ``body_a`` and ``body_b``."""

    TYPE: ClassVar[str] = "dual_mass_flywheel"
    KERNEL_ID: ClassVar[int] = 1
    RIGID: ClassVar[bool] = True  # initial speeds: both sides together (kinematics.constrained_speeds)

    name: str
    body_a: str
    body_b: str
    stage1_stiffness_nm_rad: float                 # K_D1
    stage2_stiffness_nm_rad: float                 # K_D2
    stage2_angle_rad: float                        # theta_D1
    free_play_half_angle_rad: float = 0.0          # theta_D0
    friction_torque_nm: float = 0.0                # M0
    damping_nms_rad: float = 0.0                   # c
    sigma_rad: float = 1.0e3                       # s (1/rad)
    sigma_velocity_s_rad: float = 100.0            # s_v (s/rad)
    speed_factor_s2_rad2: float = 0.0              # kappa

    @classmethod
    def from_fields(cls, f: Fields, bodies: Sequence[str]) -> DualMassFlywheel:
        el = cls(
            name=f.string("name"),
            body_a=body_ref(f, "body_a", bodies),
            body_b=body_ref(f, "body_b", bodies),
            stage1_stiffness_nm_rad=f.number("stage1_stiffness_nm_rad", ge=0.0),
            stage2_stiffness_nm_rad=f.number("stage2_stiffness_nm_rad", ge=0.0),
            stage2_angle_rad=f.number("stage2_angle_rad", gt=0.0),
            free_play_half_angle_rad=f.number("free_play_half_angle_rad", 0.0, ge=0.0),
            friction_torque_nm=f.number("friction_torque_nm", 0.0, ge=0.0),
            damping_nms_rad=f.number("damping_nms_rad", 0.0, ge=0.0),
            sigma_rad=f.number("sigma_rad", 1.0e3, gt=0.0),
            sigma_velocity_s_rad=f.number("sigma_velocity_s_rad", 100.0, gt=0.0),
            speed_factor_s2_rad2=f.number("speed_factor_s2_rad2", 0.0, ge=0.0),
        )
        if el.body_a == el.body_b:
            raise f.error("body_b", f"a DMF needs two different bodies, got {el.body_b!r} twice")
        if not el.free_play_half_angle_rad < el.stage2_angle_rad:
            raise f.error(
                "free_play_half_angle_rad",
                f"must be < stage2_angle_rad = {el.stage2_angle_rad:g}, got {el.free_play_half_angle_rad:g}",
            )
        f.done()
        return el

    def linear_twist_rad(self) -> float:
        """Twist where ``modes`` linearises the law: the middle of stage 1 (free play closed, the
        counterpart of a closed backlash); the tangent there is K1 (002 T_DMF)."""
        return 0.5 * (self.free_play_half_angle_rad + self.stage2_angle_rad)

    def kernel_row(self) -> tuple[float, ...]:
        """(K1, K2, t0, t1, M0, c, s, s_v, kappa) - the ``p`` of :func:`dual_mass_flywheel_torque`."""
        return (
            self.stage1_stiffness_nm_rad,
            self.stage2_stiffness_nm_rad,
            self.free_play_half_angle_rad,
            self.stage2_angle_rad,
            self.friction_torque_nm,
            self.damping_nms_rad,
            self.sigma_rad,
            self.sigma_velocity_s_rad,
            self.speed_factor_s2_rad2,
        )


@njit(cache=True, _nrt=False)
def dual_mass_flywheel_torque(d, wa, wb, p, u):  # noqa: ARG001 - u unused (uniform nl signature)
    """(T, loss_w): DMF torque (N m) from body_a to body_b at twist ``d`` (rad), and the loss (W)."""
    k1 = p[0]
    k2 = p[1]
    t0 = p[2]
    t1 = p[3]
    m0 = p[4]
    c = p[5]
    s = p[6]
    s_v = p[7]
    scale = 1.0 + p[8] * wa * wa  # 000: speed-dependent characteristics (optional, kappa = 0: off)
    dv = wa - wb
    t_k = k2 * d + 0.5 * (k2 - k1) * (
        (d - t1) * math.tanh(s * (d - t1)) - (d + t1) * math.tanh(s * (d + t1))
    )  # 002 T_DMF, second-stage terms
    t_k += 0.5 * k1 * ((d - t0) * math.tanh(s * (d - t0)) - (d + t0) * math.tanh(s * (d + t0)))  # 002 T_DMF, free play
    t_f = m0 * scale * math.tanh(s_v * dv)  # 002 T_DMF, M0 term (on the sliding speed, see docstring)
    t_c = c * dv
    return scale * t_k + t_f + t_c, (t_f + t_c) * dv


# the compiled law of each element class above (NlElement.LAW)
DualMassFlywheel.LAW = staticmethod(dual_mass_flywheel_torque)
