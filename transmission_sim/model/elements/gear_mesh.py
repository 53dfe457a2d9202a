"""Gear mesh: two gears in mesh with backlash, time-varying mesh stiffness and mesh damping.

Along the line of action (body_a = driver with base radius r_a, body_b = driven, r_b)::

    delta = r_a*theta_a - r_b*theta_b          (m, positive when the driver leads; 004 delta_3..5)
    F     = k(phi) * f(delta, x_b) + c * ddelta * h       (N, positive on the drive flank)
    tau_a = -r_a * F,  tau_b = +r_b * F,  transmitted torque T = r_a * F

- backlash, exact form (004 eq. 13): ``f = delta - x_b`` (delta > x_b), ``0`` (|delta| <= x_b),
  ``delta + x_b`` (delta < -x_b); the damping acts only in contact (h = 1 in contact, 0 in the gap;
  004 eq. 13), or with ``damping: always`` also in the gap (h = 1: the linear viscous mesh damping
  of 003 eq. 1-3, which is not multiplied by the backlash function).
  The kernel freezes the contact state inside an RK4 step and locates contact / separation inside
  the step, so no corner of f lies inside an RK4 stage (see ``kernel.py``).
- backlash, smoothed form (004 eq. 14): ``f = delta + ((delta-x_b)*xi(delta-x_b) - (delta+x_b)*xi(delta+x_b))/2``
  with ``xi(x) = 2/pi*atan(sigma_1*x)``; damping weighted by ``h = 1 + (xi(delta-x_b) - xi(delta+x_b))/2``.
- time-varying stiffness (003 eq. 4, time replaced by the mesh phase ``phi = teeth_a*theta_a``)::

      k(phi) = k_m + sum_r A_r * cos(order_r * phi - phase_r)

- mesh profile (optional ``profile:`` block, ``mesh_profile.py``; spur meshes): k(phi) from the
  contact ratio (single / double pair contact) instead of ``stiffness_harmonics``, and tip relief
  as a no-load transmission error e(phi) (m): the law above takes ``delta - e(phi)`` (and its rate)
  in place of delta, ``F = k(phi) * f(delta - e, x_b) + ...`` (the 001 profile-modification study).
- support (optional ``support_body``): a translational body (``mass_kg``, coordinate x in m along
  the line of action) that carries the driven gear's centre; the mesh then deflects by
  ``delta = r_a*theta_a - r_b*theta_b - x`` and pushes the support with ``+F``; ``mesh_support.py``
  ties it to the housing. The transmission error ``r_a*theta_a - r_b*theta_b`` is then the mesh's
  deflection plus x (support stiffness in series, the 001 support-stiffness study).
- mesh damping (003 eq. 5): ``c = 2*zeta*sqrt(k_m * m_e)``, ``m_e = I_a*I_b / (I_a*r_b**2 + I_b*r_a**2)``
  (kg), unless ``damping_ns_m`` gives c directly.

- force components (000 eq. 1): ``pressure_angle_rad`` (normal pressure angle, default 20 deg) and
  ``helix_angle_rad`` (default 0, spur) split F into tangential, radial and axial parts
  (:meth:`GearMesh.force_components`), the inputs of the bearing reactions (000 eq. 2).
- oil film (002 eq. 7-9): optional ``oil_film:`` block (``oil_film.py``), a squeeze-film force
  added to F while the teeth are in the backlash gap.

Units: radii (m), stiffness (N/m), half backlash x_b (m), sigma_1 (1/m), damping (N s/m), angles (rad).
Limits: radii > 0, k_m >= 0, ``k_m - sum |A_r| >= 0`` (k never negative), x_b >= 0, zeta >= 0,
sigma_1 > 0; teeth_a is required when harmonics are given; when both tooth counts are given their
ratio must match the base-radius ratio within 2 %. Loss power ``c * ddelta**2 * h`` (W).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, ClassVar, Literal

import numpy as np
from numba import njit

from ..codes import KIND_MESH
from ..errors import ModelError
from ..fields import Fields
from .mesh_profile import MeshProfile
from .oil_film import pack_oil
from .base import Element, LinearTerm, Tie, _tie, body_ref, invert_monotone, packed, xi

__all__ = [
    "HARM_AMPLITUDE",
    "HARM_ERROR",
    "HARM_KIND",
    "HARM_ORDER",
    "HARM_PHASE",
    "HARM_STIFFNESS",
    "HARM_WIDTH",
    "MESH_WIDTH",
    "damping_weight",
    "clearance_law",
    "pack_mesh",
    "GearMesh",
    "StiffnessHarmonic",
    "backlash_exact",
    "backlash_region",
    "backlash_smoothed",
    "mesh_error",
    "mesh_stiffness",
    "mesh_terms",
]

# packed row of a mesh (CompiledModel.mesh_par columns); planetary meshes use the same row
MESH_RA = 0            # coefficient of theta_a in delta: base radius r_a (m)
MESH_RB = 1            # minus the coefficient of theta_b: base radius r_b (m)
MESH_K = 2             # mean mesh stiffness k_m (N/m)
MESH_C = 3             # mesh damping c (N s/m)
MESH_XB = 4            # half backlash x_b (m)
MESH_SIGMA = 5         # smoothing sigma_1 (1/m)
MESH_RC = 6            # coefficient of the third body (planetary carrier) in delta (m), 0 for none
MESH_DAMP_ALWAYS = 7   # 1.0: damping also in the gap (damping: always), 0.0: in contact only
MESH_WIDTH = 8
MESH_BODY_C = 2        # mesh_body column of the third body (-1 for none)
# rows of CompiledModel.mesh_harm (mesh j owns mesh_harm_start[j]:mesh_harm_start[j + 1])
HARM_ORDER = 0         # order * teeth_a (per rad of the driver)
HARM_AMPLITUDE = 1     # stiffness amplitude (N/m), or transmission-error amplitude (m)
HARM_PHASE = 2         # phase (rad)
HARM_KIND = 3          # HARM_STIFFNESS or HARM_ERROR
HARM_WIDTH = 4
HARM_STIFFNESS = 0.0   # a term of k(phi) (003 eq. 4)
HARM_ERROR = 1.0       # a term of the no-load transmission error e(phi) (mesh_profile.py)


def pack_mesh(r_a_m: float, r_b_m: float, stiffness_n_m: float, damping_ns_m: float, half_backlash_m: float,
              sigma_1_m: float, r_c_m: float = 0.0, damping_always: bool = False) -> tuple[float, ...]:
    """The kernel row of one mesh (``MESH_*`` columns): delta = r_a theta_a - r_b theta_b + r_c theta_c."""
    return packed(MESH_WIDTH, {
        MESH_RA: r_a_m, MESH_RB: r_b_m, MESH_K: stiffness_n_m, MESH_C: damping_ns_m, MESH_XB: half_backlash_m,
        MESH_SIGMA: sigma_1_m, MESH_RC: r_c_m, MESH_DAMP_ALWAYS: 1.0 if damping_always else 0.0,
    })  # fmt: skip


def add_mesh_row(rows: Any, name: str, bodies: tuple[int, int, int], row: tuple[float, ...], exact: bool,
                 harmonics: Sequence[Any], teeth_a: int | None, angles: tuple[float, float],
                 oil: tuple[float, ...], errors: Sequence[tuple[float, float, float]] = ()) -> int:
    """Append one mesh (gear mesh or planetary mesh) to the compiled rows; returns its mesh row.
    ``harmonics``: stiffness terms (``StiffnessHarmonic``); ``errors``: transmission-error terms
    ``(order, amplitude m, phase rad)`` over the mesh phase."""
    j = rows.add(mesh_body=bodies, mesh_par=row, mesh_exact=1 if exact else 0, mesh_oil=oil, mesh_angles_rad=angles,
                 mesh_names=name)  # fmt: skip
    z = float(teeth_a or 0)
    rows.extend(mesh_harm=[(h.order * z, h.amplitude_n_m, h.phase_rad, HARM_STIFFNESS) for h in harmonics]
                + [(order * z, amp, phase, HARM_ERROR) for order, amp, phase in errors])
    rows.add(mesh_harm_start=rows.count("mesh_harm"))
    return j


@dataclass(frozen=True)
class StiffnessHarmonic:
    """One Fourier term of the mesh stiffness over the mesh phase (003 eq. 4)."""

    order: float
    amplitude_n_m: float
    phase_rad: float = 0.0


@dataclass(frozen=True)
class GearMesh(Element):
    """Gear pair ``body_a`` (driver) -> ``body_b`` (driven)."""

    TYPE: ClassVar[str] = "gear_mesh"

    name: str
    body_a: str
    body_b: str
    base_radius_a_m: float
    base_radius_b_m: float
    stiffness_n_m: float
    half_backlash_m: float
    teeth_a: int | None = None
    teeth_b: int | None = None
    damping_ratio: float = 0.0
    damping_ns_m: float | None = None
    stiffness_harmonics: tuple[StiffnessHarmonic, ...] = ()
    contact: Literal["exact", "smoothed"] = "smoothed"
    sigma_1_m: float = 1.0e8
    pressure_angle_rad: float = 0.3490658503988659
    helix_angle_rad: float = 0.0
    oil_film: Any = None  # elements.oil_film.OilFilm or None
    damping: Literal["contact", "always"] = "contact"
    profile: MeshProfile | None = None
    support_body: str | None = None

    def force_components(self, force_n: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(tangential, radial, axial) force (N) from the mesh force F (000 eq. 1).

        F is the force along the transverse line of action (torque = r_b * F). With the normal
        pressure angle ``alpha_n``, the helix angle ``beta`` and the transverse pressure angle
        ``alpha_t = atan(tan(alpha_n) / cos(beta))``::

            F_t = F * cos(alpha_t),  F_r = F * sin(alpha_t),  F_a = F_t * tan(beta)     (000 eq. 1)

        so ``F_t * r_pitch = F * r_b`` (r_b = r_pitch * cos(alpha_t)).
        """
        f = np.asarray(force_n, dtype=np.float64)
        alpha_t = math.atan(math.tan(self.pressure_angle_rad) / math.cos(self.helix_angle_rad))
        f_t = f * math.cos(alpha_t)  # 000 eq. 1, tangential
        return f_t, f * math.sin(alpha_t), f_t * math.tan(self.helix_angle_rad)  # 000 eq. 1, radial, axial

    @classmethod
    def from_fields(cls, f: Fields, bodies: Sequence[str]) -> GearMesh:
        harmonics = []
        for i, raw in enumerate(f.sequence("stiffness_harmonics", [])):
            h = f.item("stiffness_harmonics", i, raw)
            harmonics.append(
                StiffnessHarmonic(
                    order=h.number("order", gt=0.0),
                    amplitude_n_m=h.number("amplitude_n_m"),
                    phase_rad=h.number("phase_rad", 0.0),
                )
            )
            h.done()
        teeth_a = f.integer("teeth_a", None, ge=1) if f.get("teeth_a", None) is not None else None
        teeth_b = f.integer("teeth_b", None, ge=1) if f.get("teeth_b", None) is not None else None
        damping_ns_m = f.get("damping_ns_m", None)
        if damping_ns_m is not None:
            damping_ns_m = f.number("damping_ns_m", ge=0.0)
            if f.has("damping_ratio"):
                raise f.error("damping_ns_m", "give either damping_ratio or damping_ns_m, not both")
        el = cls(
            name=f.string("name"),
            body_a=body_ref(f, "body_a", bodies),
            body_b=body_ref(f, "body_b", bodies),
            base_radius_a_m=f.number("base_radius_a_m", gt=0.0),
            base_radius_b_m=f.number("base_radius_b_m", gt=0.0),
            stiffness_n_m=f.number("stiffness_n_m", ge=0.0),
            half_backlash_m=f.number("half_backlash_m", ge=0.0),
            teeth_a=teeth_a,
            teeth_b=teeth_b,
            damping_ratio=f.number("damping_ratio", 0.0, ge=0.0),
            damping_ns_m=damping_ns_m,
            stiffness_harmonics=tuple(harmonics),
            contact=f.choice("contact", ("exact", "smoothed"), "smoothed"),  # type: ignore[arg-type]
            sigma_1_m=f.number("sigma_1_m", 1.0e8, gt=0.0),
            damping=f.choice("damping", ("contact", "always"), "contact"),  # type: ignore[arg-type]
            pressure_angle_rad=f.number("pressure_angle_rad", 0.3490658503988659, gt=0.0, le=0.8),
            helix_angle_rad=f.number("helix_angle_rad", 0.0, ge=-0.8, le=0.8),
            oil_film=_oil_film(f),
            profile=MeshProfile.from_fields(f.sub("profile")) if f.has("profile") else None,
            support_body=body_ref(f, "support_body", bodies) if f.has("support_body") else None,
        )
        if el.support_body in (el.body_a, el.body_b):
            raise f.error("support_body", f"the support is a body of its own, not {el.support_body!r}")
        if el.profile is not None and harmonics:
            raise f.error("profile", "give either stiffness_harmonics or a profile (contact ratio), not both")
        if el.profile is not None and teeth_a is None:
            raise f.error("teeth_a", "required key is missing (needed for the profile: the mesh phase)")
        if el.body_a == el.body_b:
            raise f.error("body_b", f"a mesh needs two different bodies, got {el.body_b!r} twice")
        if harmonics and teeth_a is None:
            raise f.error("teeth_a", "required key is missing (needed for stiffness_harmonics)")
        amp = sum(abs(h.amplitude_n_m) for h in harmonics)
        if amp > el.stiffness_n_m:
            raise f.error(
                "stiffness_harmonics",
                f"sum of |amplitude_n_m| = {amp:g} exceeds stiffness_n_m = {el.stiffness_n_m:g} (k would go negative)",
            )
        if teeth_a is not None and teeth_b is not None:
            ratio_teeth = teeth_b / teeth_a
            ratio_radii = el.base_radius_b_m / el.base_radius_a_m
            if abs(ratio_teeth / ratio_radii - 1.0) > 0.02:
                raise f.error(
                    "teeth_b",
                    f"tooth ratio teeth_b/teeth_a = {ratio_teeth:.4g} does not match the base-radius ratio "
                    f"{ratio_radii:.4g} (2 % tolerance)",
                )
        f.done()
        return el

    def linear_terms(self) -> list[LinearTerm]:
        """Mean stiffness k_m on delta = r_a theta_a - r_b theta_b (- x of the support), in contact (004 eq. 3-7)."""
        support = ((self.support_body, -1.0),) if self.support_body else ()
        return [LinearTerm(((self.body_a, self.base_radius_a_m), (self.body_b, -self.base_radius_b_m), *support),
                           self.stiffness_n_m)]

    def terms(self) -> tuple[tuple[Any, ...], list[tuple[float, float, float]]]:
        """(stiffness harmonics, transmission-error terms) the kernel gets: from the profile if given."""
        if self.profile is None:
            return self.stiffness_harmonics, []
        k = tuple(StiffnessHarmonic(o, a, ph) for o, a, ph in self.profile.stiffness_terms(self.stiffness_n_m))
        return k, self.profile.error_terms()


    def compile_into(self, rows: Any) -> tuple[int, int]:
        a, b = rows.body(self.body_a), rows.body(self.body_b)
        sigma = rows.sigma_1_m if rows.sigma_1_m is not None else self.sigma_1_m
        row = pack_mesh(self.base_radius_a_m, self.base_radius_b_m, self.stiffness_n_m,
                        self.damping_coefficient_ns_m(rows.inertia(a), rows.inertia(b)), self.half_backlash_m, sigma,
                        damping_always=self.damping == "always")  # fmt: skip
        support = rows.body(self.support_body) if self.support_body else -1
        if support >= 0:  # delta = r_a theta_a - r_b theta_b - x (third-body coefficient -1)
            row = row[:MESH_RC] + (-1.0,) + row[MESH_RC + 1:]
        harmonics, errors = self.terms()
        return KIND_MESH, add_mesh_row(rows, self.name, (a, b, support), row, (rows.contact or self.contact) == "exact",
                                       harmonics, self.teeth_a, (self.pressure_angle_rad, self.helix_angle_rad),
                                       pack_oil(self.oil_film), errors)  # fmt: skip

    def ratio_edge(self) -> tuple[str, str, float]:
        return self.body_a, self.body_b, self.base_radius_a_m / self.base_radius_b_m

    def speed_ties(self) -> list[Tie]:
        return [_tie((self.body_a, self.base_radius_a_m), (self.body_b, -self.base_radius_b_m))]

    def static_edge(self) -> tuple[str, float, str, float]:
        return self.body_a, self.base_radius_a_m, self.body_b, -self.base_radius_b_m  # delta = r_a th_a - r_b th_b

    def static_deflection(self, cm: Any, row: int, force: float, key: str) -> float:
        """Mesh deflection delta (m) at which the law carries mesh force ``force`` (N) at rest, mean
        stiffness (004 eq. 13 / 14); zero force sits at the centre of the backlash. On a compliant
        support, the deflection between the gears: delta + F / k_s (mesh_support.py)."""
        p = [float(x) for x in cm.mesh_par[row]]
        km, xb = p[MESH_K], p[MESH_XB]
        if force == 0.0:
            return 0.0
        if km == 0.0:
            raise ModelError(cm.model.source_path, key, "zero-stiffness mesh cannot carry the mean torque")
        exact = int(cm.mesh_exact[row])

        def mesh_force(d: float) -> float:
            return clearance_law(d, 0.0, km, p[MESH_C], xb, p[MESH_SIGMA], p[MESH_DAMP_ALWAYS], exact,
                                 backlash_region(d, xb))[0]  # 004 eq. 13 / 14, mean stiffness # fmt: skip

        delta = invert_monotone(mesh_force, force, max(xb, 1e-6) * 2)
        if self.support_body is None:
            return delta
        # r_a theta_a - r_b theta_b = delta + x, with the support's x = F / k_s (mesh_support.py)
        support = next(c for c in cm.model.couplings if getattr(c, "mesh", None) == self.name
                       and getattr(c, "body", None) == self.support_body)
        return delta + support.support_position_m(force)

    def effective_mass_kg(self, inertia_a_kg_m2: float, inertia_b_kg_m2: float) -> float:
        """m_e = I_a*I_b / (I_a*r_b^2 + I_b*r_a^2) (kg), 003 eq. 5."""
        ia, ib = inertia_a_kg_m2, inertia_b_kg_m2
        return ia * ib / (ia * self.base_radius_b_m**2 + ib * self.base_radius_a_m**2)  # 003 eq. 5

    def damping_coefficient_ns_m(self, inertia_a_kg_m2: float, inertia_b_kg_m2: float) -> float:
        """Mesh damping c (N s/m): ``damping_ns_m`` if given, else 2*zeta*sqrt(k_m*m_e) (003 eq. 5)."""
        if self.damping_ns_m is not None:
            return self.damping_ns_m
        m_e = self.effective_mass_kg(inertia_a_kg_m2, inertia_b_kg_m2)
        return 2.0 * self.damping_ratio * math.sqrt(self.stiffness_n_m * m_e)  # 003 eq. 5

    def stiffness_at(self, theta_a_rad: float) -> float:
        """k(phi) (N/m) at driver angle ``theta_a_rad`` (003 eq. 4), plain Python."""
        phi = (self.teeth_a or 0) * theta_a_rad
        return self.stiffness_n_m + sum(
            h.amplitude_n_m * math.cos(h.order * phi - h.phase_rad) for h in self.terms()[0]
        )  # 003 eq. 4


def _oil_film(f: Fields) -> Any:
    if not f.has("oil_film"):
        return None
    from .oil_film import OilFilm  # the oil film element of 002 eq. 7-9

    return OilFilm.from_fields(f.sub("oil_film"))


@njit(cache=True, _nrt=False)
def backlash_region(d: float, xb: float) -> int:
    """Contact state at ``d``: +1 drive flank, -1 coast flank, 0 in the gap (004 eq. 13)."""
    if d > xb:
        return 1
    if d < -xb:
        return -1
    return 0


@njit(cache=True, _nrt=False)
def backlash_exact(d: float, xb: float, mode: int) -> tuple[float, float]:
    """Exact (f, h) in contact state ``mode`` (004 eq. 13); h = 1 in contact, 0 in the gap."""
    if mode > 0:
        return d - xb, 1.0  # 004 eq. 13, delta > x_b
    if mode < 0:
        return d + xb, 1.0  # 004 eq. 13, delta < -x_b
    return 0.0, 0.0  # 004 eq. 13, |delta| <= x_b


@njit(cache=True, _nrt=False)
def backlash_smoothed(d: float, xb: float, sigma: float) -> tuple[float, float]:
    """Smoothed (f, h) (004 eq. 14); h is the matching smoothed contact indicator."""
    x_m = xi(d - xb, sigma)  # 004 eq. 11b
    x_p = xi(d + xb, sigma)  # 004 eq. 11b
    f = d + 0.5 * ((d - xb) * x_m - (d + xb) * x_p)  # 004 eq. 14
    h = 1.0 + 0.5 * (x_m - x_p)  # d f/d delta of eq. 14 without the xi' terms
    return f, h


@njit(cache=True, _nrt=False)
def mesh_stiffness(theta_a: float, k_m: float, harm: np.ndarray, i0: int, i1: int) -> float:
    """k (N/m) at driver angle ``theta_a``; harm rows = (order*teeth_a, amplitude, phase, kind), 003 eq. 4."""
    k = k_m
    for j in range(i0, i1):
        if harm[j, HARM_KIND] == HARM_STIFFNESS:
            k += harm[j, HARM_AMPLITUDE] * math.cos(harm[j, HARM_ORDER] * theta_a - harm[j, HARM_PHASE])  # 003 eq. 4, 2*pi*r*f_m*t -> r*z_a*theta_a
    return k


@njit(cache=True, _nrt=False)
def mesh_terms(theta_a: float, omega_a: float, k_m: float, harm: np.ndarray, i0: int,
               i1: int) -> tuple[float, float, float]:
    """(k (N/m), e (m), de/dt (m/s)) in one pass over the mesh's rows: ``mesh_stiffness`` and
    ``mesh_error`` together (the force law needs both; the same sums in the same order)."""
    k = k_m
    e = 0.0
    de = 0.0
    for j in range(i0, i1):
        arg = harm[j, HARM_ORDER] * theta_a - harm[j, HARM_PHASE]
        if harm[j, HARM_KIND] == HARM_STIFFNESS:
            k += harm[j, HARM_AMPLITUDE] * math.cos(arg)  # 003 eq. 4
        else:
            e += harm[j, HARM_AMPLITUDE] * math.cos(arg)  # mesh_profile.py: e(phi) series
            de -= harm[j, HARM_AMPLITUDE] * harm[j, HARM_ORDER] * omega_a * math.sin(arg)
    return k, e, de


@njit(cache=True, _nrt=False)
def mesh_error(theta_a: float, omega_a: float, harm: np.ndarray, i0: int, i1: int) -> tuple[float, float]:
    """(e (m), de/dt (m/s)): the no-load transmission error at driver angle ``theta_a`` and its rate
    at driver speed ``omega_a`` (mesh_profile.py; order-0 row = the mean)."""
    e = 0.0
    de = 0.0
    for j in range(i0, i1):
        if harm[j, HARM_KIND] == HARM_ERROR:
            w = harm[j, HARM_ORDER]
            arg = w * theta_a - harm[j, HARM_PHASE]
            e += harm[j, HARM_AMPLITUDE] * math.cos(arg)  # mesh_profile.py: e(phi) series
            de -= harm[j, HARM_AMPLITUDE] * w * omega_a * math.sin(arg)
    return e, de


@njit(cache=True, _nrt=False)
def damping_weight(hc, always):
    """Weight of the viscous term: the contact weight ``hc`` of the backlash function, or 1 in the
    gap too with ``damping: always`` (``always`` = 1.0; 003 eq. 1-3 write c outside f_b)."""
    return hc + always * (1.0 - hc)


@njit(cache=True, _nrt=False)
def clearance_law(d, dd, k, c, xb, sigma, always, exact, mode):
    """(F, loss_w) of an elastic contact with clearance: a gear mesh (N along the line of action, d in
    m) or a torsional backlash / dog row (N m, d in rad from the gap centre). ``k`` stiffness, ``c``
    damping, ``xb`` half clearance, ``sigma`` smoothing, ``always`` 1.0 for damping also in the gap
    (the MESH_* / BL_* columns); ``exact``: 004 eq. 13 (003 eq. 6) in contact ``mode``, else eq. 14.
    Oil film not included (oil_film.py)."""
    if exact:
        f, hc = backlash_exact(d, xb, mode)  # 004 eq. 13
    else:
        f, hc = backlash_smoothed(d, xb, sigma)  # 004 eq. 14
    w = damping_weight(hc, always)  # 003 eq. 1-3 with damping: always
    cdd = c * dd
    return k * f + cdd * w, cdd * dd * w  # F = k f + c ddelta (in contact)
