"""Synchronizer with dog clutch between an idle gear and its shaft, driven by the sleeve position.

One sleeve (fork) serves up to two synchronizers, one per side: this one engages when
``x = side * sleeve_position`` (m, the commanded position seen from this gear) passes its
positions. Phases (000 shift phases: pre-sync, sync, free-fly, "double bump", lock-up):

0. neutral     ``x < cone_position_m``: no torque.
1. cone        ``x >= cone_position_m`` and the speeds differ: the blocker ring holds the sleeve at
               the cone; the cone is a friction clutch (exact stick-slip machinery of
               ``friction_clutch``) of capacity ``T_cone = mu * F_ax * R_c / sin(alpha)`` (cone
               clutch torque from the axial force F_ax, mean cone radius R_c, cone half angle alpha).
               With constant torques the slip ``w = omega_gear - omega_shaft`` reaches 0 after
               ``t = J_eq * |w_0| / T_cone``. ``cone_force_rise_s`` > 0 lets the fork force
               (and so T_cone) rise linearly from zero over that time after cone contact, held
               per exchange step (a fork actuator does not apply its force as a step; 000).
2. free-fly    the slip has reached 0: the blocker releases, the cone opens (no torque) and the
               sleeve moves on to the commanded position.
3. dogs        ``x >= dog_position_m`` after synchronization: the dog teeth are in mesh, a torsional
               clearance (``torsional_backlash`` law) on ``d = theta_gear - theta_shaft - d_0`` with
               ``d_0`` the centre of the dog gap nearest to the relative angle at engagement
               (pitch ``2 pi / dog_teeth``); a tooth landing outside the clearance is indexed by
               the chamfers until its flank touches (``|d| = clearance``, no overlap). The
               residual slip closes the clearance: the engagement impact ("double bump").
Moving the sleeve back below ``dog_position_m`` disengages (phase 2), below ``cone_position_m``
returns to neutral. Phase changes from the command happen at the start of an exchange step; the
end of synchronization is located inside the substep.

Units: positions and travel (m), force (N), radius (m), angle (rad), dog stiffness (N m/rad),
dog damping (N m s/rad), half clearance (rad), rise time (s). Limits: 0 < cone_position_m < dog_position_m <=
travel_m, 0 < cone_half_angle_rad <= 1.5, friction >= 0, F_ax >= 0, dog_teeth >= 1, stiffness > 0.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, ClassVar

from ..codes import KIND_SYNC
from ..fields import Fields
from .friction_clutch import pack_friction
from .torsional_backlash import pack_backlash
from .base import Element, LinearTerm, Tie, body_ref, packed, tie_pair, twist_term

__all__ = ["SY_INT_WIDTH", "SY_WIDTH", "Synchronizer"]

# integer row (CompiledModel.sy_int columns)
SY_GEAR = 0            # body index of the gear
SY_SHAFT = 1           # body index of the shaft
SY_U = 2               # index of the sleeve position in the actuator vector u
SY_SIDE = 3            # +1 / -1: which way of the sleeve engages this gear
SY_FRICTION_ROW = 4    # row of the cone in the friction arrays
SY_BACKLASH_ROW = 5    # row of the dog teeth in the backlash arrays
SY_INT_WIDTH = 6
# float row (CompiledModel.sy_par columns)
SY_CONE_M = 0          # sleeve position of cone contact (m)
SY_DOG_M = 1           # sleeve position of dog engagement (m)
SY_TRAVEL_M = 2        # fork travel (m)
SY_CONE_TORQUE = 3     # cone capacity mu F R / sin(alpha) (N m)
SY_DOG_PITCH = 4       # dog pitch (rad)
SY_RISE_S = 5          # cone force rise time (s)
SY_WIDTH = 6


@dataclass(frozen=True)
class Synchronizer(Element):
    """Cone synchronizer + dog clutch of ``gear`` on ``shaft``, one side of sleeve ``sleeve``."""

    TYPE: ClassVar[str] = "synchronizer"
    FIXED_RATIO: ClassVar[bool] = False  # no static equilibrium under it (initial.py)

    name: str
    gear: str
    shaft: str
    sleeve: str
    side: int
    cone_position_m: float
    dog_position_m: float
    travel_m: float
    friction: float
    cone_radius_m: float
    cone_half_angle_rad: float
    axial_force_n: float
    dog_teeth: int
    dog_half_clearance_rad: float
    dog_stiffness_nm_rad: float
    dog_damping_nms_rad: float = 0.0
    initial_position_m: float = 0.0
    cone_force_rise_s: float = 0.0

    @property
    def cone_torque_nm(self) -> float:
        """T_cone = mu * F_ax * R_c / sin(alpha) (N m), the cone clutch capacity."""
        return self.friction * self.axial_force_n * self.cone_radius_m / math.sin(self.cone_half_angle_rad)

    @property
    def dog_pitch_rad(self) -> float:
        return 2.0 * math.pi / self.dog_teeth

    @property
    def engaged_at_start(self) -> bool:
        """True if the sleeve starts at or beyond the dogs of this gear."""
        return self.side * self.initial_position_m >= self.dog_position_m

    def linear_terms(self) -> list[LinearTerm]:
        """The dog teeth in contact if engaged at the start, else nothing (cone open)."""
        if not self.engaged_at_start:
            return []
        return [twist_term(self.gear, self.shaft, self.dog_stiffness_nm_rad, self.dog_damping_nms_rad)]


    def declare_inputs(self, rows: Any) -> None:
        """One sleeve input per sleeve name (travel: the smaller of its two sides)."""
        rows.add_sleeve(self.sleeve, self.side, self.travel_m, self.initial_position_m, self.name)

    def compile_into(self, rows: Any) -> tuple[int, int]:
        """The synchronizer row plus its cone (a friction row) and its dogs (a backlash row)."""
        g, sh = rows.body(self.gear), rows.body(self.shaft)
        k = rows.count("sy_int")
        wiring = {SY_GEAR: g, SY_SHAFT: sh, SY_U: rows.sleeve_input(self.sleeve), SY_SIDE: self.side,
                  SY_FRICTION_ROW: rows.count("fc_body"), SY_BACKLASH_ROW: rows.count("bl_body")}  # fmt: skip
        rows.add(sy_int=tuple(wiring[q] for q in range(SY_INT_WIDTH)), sy_par=self.pack())
        rows.add(fc_body=(g, sh), fc_par=pack_friction(0.0, 0.0, 0.0), fc_src=-1, fc_sync=k)
        rows.add(bl_body=(g, sh), bl_exact=1, bl_sync=k,
                 bl_par=pack_backlash(self.dog_stiffness_nm_rad, self.dog_damping_nms_rad, self.dog_half_clearance_rad,
                                      1.0e6))  # fmt: skip
        return KIND_SYNC, k

    def speed_ties(self) -> list[Tie]:
        """Gear and shaft together if the sleeve starts at or beyond the dogs."""
        return [tie_pair(self.gear, self.shaft)] if self.engaged_at_start else []

    def pack(self) -> tuple[float, ...]:
        """The float kernel row (``SY_*`` columns); the integer row is wired by compile.py."""
        return packed(SY_WIDTH, {
            SY_CONE_M: self.cone_position_m, SY_DOG_M: self.dog_position_m, SY_TRAVEL_M: self.travel_m,
            SY_CONE_TORQUE: self.cone_torque_nm, SY_DOG_PITCH: self.dog_pitch_rad, SY_RISE_S: self.cone_force_rise_s,
        })  # fmt: skip

    @classmethod
    def from_fields(cls, f: Fields, bodies: Sequence[str]) -> Synchronizer:
        side = f.integer("side")
        if side not in (-1, 1):
            raise f.error("side", f"must be +1 or -1, got {side!r}")
        el = cls(
            name=f.string("name"),
            gear=body_ref(f, "gear", bodies),
            shaft=body_ref(f, "shaft", bodies),
            sleeve=f.string("sleeve"),
            side=side,
            cone_position_m=f.number("cone_position_m", gt=0.0),
            dog_position_m=f.number("dog_position_m", gt=0.0),
            travel_m=f.number("travel_m", gt=0.0),
            friction=f.number("friction", ge=0.0),
            cone_radius_m=f.number("cone_radius_m", gt=0.0),
            cone_half_angle_rad=f.number("cone_half_angle_rad", gt=0.0, le=1.5),
            axial_force_n=f.number("axial_force_n", ge=0.0),
            dog_teeth=f.integer("dog_teeth", ge=1),
            dog_half_clearance_rad=f.number("dog_half_clearance_rad", ge=0.0),
            dog_stiffness_nm_rad=f.number("dog_stiffness_nm_rad", gt=0.0),
            dog_damping_nms_rad=f.number("dog_damping_nms_rad", 0.0, ge=0.0),
            initial_position_m=f.number("initial_position_m", 0.0),
            cone_force_rise_s=f.number("cone_force_rise_s", 0.0, ge=0.0),
        )
        if el.gear == el.shaft:
            raise f.error("shaft", f"gear and shaft must differ, got {el.shaft!r} twice")
        if not el.cone_position_m < el.dog_position_m <= el.travel_m:
            raise f.error(
                "dog_position_m",
                f"need cone_position_m < dog_position_m <= travel_m, got {el.cone_position_m:g}, "
                f"{el.dog_position_m:g}, {el.travel_m:g}",
            )
        if abs(el.initial_position_m) > el.travel_m:
            raise f.error("initial_position_m", f"|{el.initial_position_m:g}| exceeds travel_m = {el.travel_m:g}")
        if el.dog_half_clearance_rad >= 0.5 * el.dog_pitch_rad:
            raise f.error("dog_half_clearance_rad", f"must be below half the dog pitch {0.5 * el.dog_pitch_rad:g} rad")
        f.done()
        return el
