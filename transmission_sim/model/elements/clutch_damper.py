"""Clutch damper: multi-stage torsional spring with hysteresis (clutch disc / torsional damper).

Relative displacement and velocity ``delta_1 = theta_a - theta_b``, ``ddelta_1 = omega_a - omega_b``
(body_a = flywheel F, body_b = clutch hub H). Transmitted torque (004 eq. 9)::

    T_c = T_c1(delta_1) + T_c2(delta_1, ddelta_1)         tau_a = -T_c, tau_b = +T_c

Exact form (``form: exact``), piecewise:

- eq. 10a-c  ``T_c1 = k1*phi + k2*(d - phi)`` (d > phi), ``k1*d`` (|d| <= phi), ``-k1*phi + k2*(d + phi)`` (d < -phi)
- eq. 11     ``T_c2 = H2/2 + (H2-H1)/2 * sgn(d - phi)`` (dd > 0), ``-H2/2 + (H2-H1)/2 * sgn(d + phi)`` (dd < 0);
  at dd == 0 the mean of both loci, ``(H2-H1)/4 * (sgn(d-phi) + sgn(d+phi))`` (eq. 12 at xi(dd) = 0).

The kernel integrates the exact form with the stage (d vs +-phi) and the direction (sign of dd)
frozen inside an RK4 step and locates each switch inside the step (see ``kernel.py``).

Smoothed form (``form: smoothed``, the default, eq. 12) with ``xi(x, s) = 2/pi * atan(s*x)``::

    T_c = k2*d + (k2-k1)/2 * ((d-phi)*xi(d-phi, s) - (d+phi)*xi(d+phi, s))
          + H2/2 * xi(dd, s_v) + (H2-H1)/4 * (xi(d+phi, s)*(1 - xi(dd, s_v)) + xi(d-phi, s)*(1 + xi(dd, s_v)))

Pitfall: the paper's eq. 12 prints ``xi(delta_1, sigma)`` in the hysteresis terms; eq. 11, which
eq. 12 smooths, switches on the sign of the *velocity*, so ``xi(ddelta_1, sigma_v)`` is used here.
The velocity smoothing acts like a viscous damper of ``H2*sigma_v/pi`` (N m s/rad) near dd = 0; RK4
is stable only while ``substep * H2 * sigma_v / (pi * I_min) < ~2.8``, hence its own, much smaller,
``sigma_velocity_s_rad`` (default 100 s/rad) instead of the paper's sigma = 1e6.

Loss power: in the second stage eq. 11 is not centred on zero: its mean of the two loci,
``T_c2(d, 0) = (H2-H1)/4 * (sgn(d-phi) + sgn(d+phi))``, depends on d only and is a conservative
(stored-energy) step. Only the friction part ``T_f = T_c2(d, dd) - T_c2(d, 0)`` (= +-H1/2 in stage 1,
+-H2/2 in stage 2; between those in the smoothed form) dissipates: loss power ``T_f * dd >= 0``.

Units: stiffness (N m/rad), transition angle (rad), hysteresis H1, H2 (N m, loop width of each
stage), ``sigma`` (1/rad), ``sigma_velocity_s_rad`` (s/rad).
Limits: stiffnesses >= 0, transition angle >= 0, H1 >= 0, H2 >= 0, sigmas > 0.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, ClassVar, Literal

from numba import njit

from ..codes import KIND_CLUTCH
from ..fields import Fields
from .base import LinearTerm, TwistElement, body_ref, invert_monotone, packed, twist_term, xi

__all__ = ["CD_WIDTH", "ClutchDamper", "clutch_damper_law", "clutch_stage_region", "clutch_torque_exact",
           "clutch_torque_smoothed"]  # fmt: skip

# packed row (CompiledModel.clutch_par columns)
CD_K1 = 0        # stage-1 stiffness k_c1 (N m/rad)
CD_K2 = 1        # stage-2 stiffness k_c2 (N m/rad)
CD_PHI = 2       # transition angle phi (rad)
CD_H1 = 3        # stage-1 hysteresis H1 (N m)
CD_H2 = 4        # stage-2 hysteresis H2 (N m)
CD_SIGMA = 5     # smoothing of the angle (1/rad)
CD_SIGMA_V = 6   # smoothing of the speed (s/rad)
CD_WIDTH = 7


@dataclass(frozen=True)
class ClutchDamper(TwistElement):
    """Two-stage clutch damper with hysteresis between ``body_a`` and ``body_b``."""

    TYPE: ClassVar[str] = "clutch_damper"

    name: str
    body_a: str
    body_b: str
    stage1_stiffness_nm_rad: float
    stage2_stiffness_nm_rad: float
    transition_angle_rad: float
    hysteresis1_nm: float = 0.0
    hysteresis2_nm: float = 0.0
    sigma: float = 1.0e6
    sigma_velocity_s_rad: float = 100.0
    form: Literal["exact", "smoothed"] = "smoothed"

    @classmethod
    def from_fields(cls, f: Fields, bodies: Sequence[str]) -> ClutchDamper:
        el = cls(
            name=f.string("name"),
            body_a=body_ref(f, "body_a", bodies),
            body_b=body_ref(f, "body_b", bodies),
            stage1_stiffness_nm_rad=f.number("stage1_stiffness_nm_rad", ge=0.0),
            stage2_stiffness_nm_rad=f.number("stage2_stiffness_nm_rad", ge=0.0),
            transition_angle_rad=f.number("transition_angle_rad", ge=0.0),
            hysteresis1_nm=f.number("hysteresis1_nm", 0.0, ge=0.0),
            hysteresis2_nm=f.number("hysteresis2_nm", 0.0, ge=0.0),
            sigma=f.number("sigma", 1.0e6, gt=0.0),
            sigma_velocity_s_rad=f.number("sigma_velocity_s_rad", 100.0, gt=0.0),
            form=f.choice("form", ("exact", "smoothed"), "smoothed"),  # type: ignore[arg-type]
        )
        f.done()
        return el

    def linear_terms(self) -> list[LinearTerm]:
        """Stage 1 (k_c1, 004 eq. 1-2); the hysteresis is friction, not damping."""
        return [twist_term(self.body_a, self.body_b, self.stage1_stiffness_nm_rad)]


    def compile_into(self, rows: Any) -> tuple[int, int]:
        exact = (rows.contact or self.form) == "exact"
        return KIND_CLUTCH, rows.add(clutch_body=(rows.body(self.body_a), rows.body(self.body_b)), clutch_par=self.pack(),
                                     clutch_exact=1 if exact else 0)  # fmt: skip

    def static_deflection(self, cm: Any, row: int, force: float, key: str) -> float:  # noqa: ARG002
        """Twist (rad) at which the law carries torque ``force`` at rest (004 eq. 10-12)."""
        p = [float(x) for x in cm.clutch_par[row]]
        exact = int(cm.clutch_exact[row])
        phi = p[CD_PHI]

        def torque(d: float) -> float:
            return clutch_damper_law(d, 0.0, p[CD_K1], p[CD_K2], phi, p[CD_H1], p[CD_H2], p[CD_SIGMA], p[CD_SIGMA_V],
                                     exact, clutch_stage_region(d, phi), 0)[0]  # 004 eq. 10-12 # fmt: skip

        return invert_monotone(torque, force, max(phi, 1e-3))

    def pack(self) -> tuple[float, ...]:
        """The kernel row of this damper (``CD_*`` columns)."""
        return packed(CD_WIDTH, {
            CD_K1: self.stage1_stiffness_nm_rad, CD_K2: self.stage2_stiffness_nm_rad, CD_PHI: self.transition_angle_rad,
            CD_H1: self.hysteresis1_nm, CD_H2: self.hysteresis2_nm, CD_SIGMA: self.sigma,
            CD_SIGMA_V: self.sigma_velocity_s_rad,
        })  # fmt: skip


@njit(cache=True, _nrt=False)
def clutch_stage_region(d: float, phi: float) -> int:
    """Stage of the exact form at ``d``: +1 above ``phi``, -1 below ``-phi``, else 0."""
    if d > phi:
        return 1
    if d < -phi:
        return -1
    return 0


@njit(cache=True, _nrt=False)
def clutch_torque_exact(
    d: float, k1: float, k2: float, phi: float, h1: float, h2: float, stage: int, direction: int
) -> tuple[float, float]:
    """Exact-form (T_c, T_f) (N m) in the given stage and direction (eq. 10-11); T_f = friction part."""
    if stage > 0:
        tc1 = k1 * phi + k2 * (d - phi)  # 004 eq. 10a
        s_minus = 1.0  # sgn(d - phi), 004 eq. 11a
    elif stage < 0:
        tc1 = -k1 * phi + k2 * (d + phi)  # 004 eq. 10c
        s_minus = -1.0
    else:
        tc1 = k1 * d  # 004 eq. 10b
        s_minus = -1.0
    s_plus = -1.0 if stage < 0 else 1.0  # sgn(d + phi), 004 eq. 11a
    tc2_mid = 0.25 * (h2 - h1) * (s_minus + s_plus)  # 004 eq. 12 at xi(ddelta) = 0 (mean of both loci)
    if direction > 0:
        tc2 = 0.5 * h2 + 0.5 * (h2 - h1) * s_minus  # 004 eq. 11 (ddelta > 0)
    elif direction < 0:
        tc2 = -0.5 * h2 + 0.5 * (h2 - h1) * s_plus  # 004 eq. 11 (ddelta < 0)
    else:
        tc2 = tc2_mid
    return tc1 + tc2, tc2 - tc2_mid  # 004 eq. 9


@njit(cache=True, _nrt=False)
def clutch_torque_smoothed(
    d: float, dv: float, k1: float, k2: float, phi: float, h1: float, h2: float, sigma: float, sigma_v: float
) -> tuple[float, float]:
    """Smoothed (T_c, T_f) (N m), 004 eq. 12 with xi of the velocity in the hysteresis terms."""
    x_m = xi(d - phi, sigma)  # 004 eq. 11b
    x_p = xi(d + phi, sigma)  # 004 eq. 11b
    x_v = xi(dv, sigma_v)  # 004 eq. 11b (sign of ddelta_1, eq. 11)
    tc1 = k2 * d + 0.5 * (k2 - k1) * ((d - phi) * x_m - (d + phi) * x_p)  # 004 eq. 12, stiffness terms
    tc2 = 0.5 * x_v * h2 + 0.25 * (h2 - h1) * (x_p * (1.0 - x_v) + x_m * (1.0 + x_v))  # 004 eq. 12, hysteresis
    t_f = x_v * (0.5 * h2 + 0.25 * (h2 - h1) * (x_m - x_p))  # tc2 - tc2(ddelta = 0): friction part
    return tc1 + tc2, t_f  # 004 eq. 9


@njit(cache=True, _nrt=False)
def clutch_damper_law(d, dv, k1, k2, phi, h1, h2, sigma, sigma_v, exact, stage, direction):
    """(T, loss_w): transmitted torque (N m) at twist ``d`` (rad) and rate ``dv`` (rad/s), and the
    friction loss ``T_f * dv`` (W); ``k1 .. sigma_v`` = the CD_* columns; ``exact``: the exact form
    in ``stage`` and ``direction`` (frozen modes), else the smoothed form."""
    if exact:
        t, t_f = clutch_torque_exact(d, k1, k2, phi, h1, h2, stage, direction)  # 004 eq. 10-11
    else:
        t, t_f = clutch_torque_smoothed(d, dv, k1, k2, phi, h1, h2, sigma, sigma_v)  # 004 eq. 12
    return t, t_f * dv
