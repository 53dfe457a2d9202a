"""Oil film in the backlash gap of a gear mesh: entrainment and squeeze force (002 eq. 7-9).

Not a coupling of its own: the optional ``oil_film:`` sub-block of a ``gear_mesh``. Along the
mesh's line of action (gear_mesh.py: ``delta = r_a*theta_a - r_b*theta_b``, half backlash x_b,
F > 0 pushes on the drive flank, tau_a = -r_a F, tau_b = +r_b F) the two flank gaps are::

    h+ = x_b - delta     (drive flank),     h- = x_b + delta     (coast flank)      (002 eq. 9)

Each flank whose gap is open (h > 0) carries a film force that pushes the flanks apart (002 eq. 7)::

    h_s  = max(h, h_min)                                       (saturation, 002 eq. 7)
    F_h  = A / h_s + B * h_s**-1.5 * (-dh/dt)   if dh/dt < 0   (squeeze while the gap closes)
    F_h  = A / h_s                              if dh/dt >= 0  (entrainment only; no suction)
    A    = 2 * L * eta_0 * r_eq * u              (N m, entrainment / "coiling" term)
    B    = 3*pi/sqrt(2) * L * eta_0 * r_eq**1.5  (N s m^0.5, squeeze / "extrusion" term)
    F    = F_h(h+) - F_h(h-)                     (N, along the line of action)

with ``dh+/dt = -ddelta``, ``dh-/dt = +ddelta``. A flank in contact (h <= 0) carries no film
force: there the elastic contact force of gear_mesh acts (002 eq. 4). ``u`` is the entrainment
(suction) speed of 002 eq. 8, ``u = (v_p + v_g) * cos(beta) / cos(beta_b)``, taken as a constant
of the operating point: at the pitch point ``v_p + v_g = 2 * omega_p * r_bp * tan(alpha_t)``.

Readings of the garbled print (say so when comparing with 002):

- eq. 9 prints the gap of the *nearer* flank only, which makes the entrainment force jump from
  +A/x_b to -A/x_b at delta = 0. Both flanks' films are summed here: F is continuous and odd,
  F(-delta, -ddelta) = -F(delta, ddelta), and near a flank the far film is small (A/h ratio).
- eq. 9 divides by cos(alpha_n)*cos(beta) (pitch-circle arc -> normal gap); here the gap, like
  delta and x_b, is measured along gear_mesh's transverse line of action (base radii), so that
  factor is already in delta; for a helical pair fold cos(beta_b) into L or r_eq if wanted.
- h_max (eq. 3-4, "the central film thickness at which the meshing force begins") is a change of
  the *contact* backlash (c_b - h_max), not of the film law: it is not used here.

Loss power: the squeeze part dissipates ``B h_s^-1.5 (dh/dt)^2 >= 0`` (W); the entrainment part
``A / h_s`` depends on delta only (stored, like a spring). 002 eq. 25 reports ``P_o = |F dh/dt|``,
which counts both.

Units: eta_0 (Pa s), L, r_eq, h_min (m), u (m/s). Limits: all > 0 except u >= 0.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from numba import njit

from ..fields import Fields
from .base import packed

__all__ = ["OIL_WIDTH", "OilFilm", "oil_film_force_loss", "pack_oil"]

# packed row (CompiledModel.mesh_oil columns, one row per mesh)
OIL_ON = 0             # 1.0: this mesh has a film, 0.0: none (the other columns are 0)
OIL_A = 1              # entrainment coefficient A (N m)
OIL_B = 2              # squeeze coefficient B (N s/m^0.5)
OIL_HMIN = 3           # minimum film thickness h_min (m)
OIL_WIDTH = 4


@dataclass(frozen=True)
class OilFilm:
    """``oil_film:`` sub-block of a gear_mesh (002 eq. 7-9)."""

    dynamic_viscosity_pa_s: float   # eta_0
    contact_length_m: float         # L (length of the contact line)
    curvature_radius_m: float       # r_eq (equivalent radius of curvature at the contact)
    entrainment_speed_m_s: float    # u (002 eq. 8)
    min_film_m: float               # h_min (002: 10 * R_a)

    @classmethod
    def from_fields(cls, f: Fields) -> OilFilm:
        """Read the ``oil_film:`` mapping ``f`` (keys as the field names)."""
        el = cls(
            dynamic_viscosity_pa_s=f.number("dynamic_viscosity_pa_s", gt=0.0),
            contact_length_m=f.number("contact_length_m", gt=0.0),
            curvature_radius_m=f.number("curvature_radius_m", gt=0.0),
            entrainment_speed_m_s=f.number("entrainment_speed_m_s", ge=0.0),
            min_film_m=f.number("min_film_m", gt=0.0),
        )
        f.done()
        return el

    def kernel_row(self) -> tuple[float, float, float]:
        """(A, B, h_min) - the last three arguments of :func:`oil_film_force_loss`."""
        eta, length, r = self.dynamic_viscosity_pa_s, self.contact_length_m, self.curvature_radius_m
        a = 2.0 * length * eta * r * self.entrainment_speed_m_s  # 002 eq. 7, entrainment
        b = 3.0 * math.pi / math.sqrt(2.0) * length * eta * r**1.5  # 002 eq. 7, squeeze
        return (a, b, self.min_film_m)


def pack_oil(film: OilFilm | None) -> tuple[float, ...]:
    """The kernel row of one mesh's film (``OIL_*`` columns); zeros for a mesh without one."""
    if film is None:
        return packed(OIL_WIDTH, {OIL_ON: 0.0, OIL_A: 0.0, OIL_B: 0.0, OIL_HMIN: 0.0})
    a, b, hmin = film.kernel_row()
    return packed(OIL_WIDTH, {OIL_ON: 1.0, OIL_A: a, OIL_B: b, OIL_HMIN: hmin})


@njit(cache=True, _nrt=False)
def oil_film_force_loss(d, dd, xb, a, b, hmin):
    """(F, loss_w): film force (N, gear_mesh sign) at delta ``d`` (m), rate ``dd`` (m/s), and the
    squeeze loss (W); ``a, b, hmin`` = ``OilFilm.kernel_row()`` (scalars, not a row view: a view in
    the kernel's mesh loop costs a reference count per evaluation)."""
    force = 0.0
    loss = 0.0
    hp = xb - d  # 002 eq. 9, drive flank
    if hp > 0.0:
        h = hp if hp > hmin else hmin  # 002 eq. 7, h_min saturation
        force += a / h  # 002 eq. 7, entrainment
        if dd > 0.0:  # dh+/dt = -dd < 0: squeeze
            sq = b * h**-1.5 * dd  # 002 eq. 7, squeeze
            force += sq
            loss += sq * dd
    hm = xb + d  # 002 eq. 9, coast flank
    if hm > 0.0:
        h = hm if hm > hmin else hmin  # 002 eq. 7, h_min saturation
        force -= a / h  # 002 eq. 7, entrainment
        if dd < 0.0:  # dh-/dt = dd < 0: squeeze
            sq = b * h**-1.5 * dd  # 002 eq. 7, squeeze (negative: pushes toward the drive flank)
            force += sq
            loss += sq * dd
    return force, loss
