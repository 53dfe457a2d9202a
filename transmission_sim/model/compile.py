"""Model description -> :class:`CompiledModel`: flat float64 / int64 arrays per element type.

This is the one boundary between the dataclasses and the numba kernels (``kernel.py``). One row
per element, model order within each family; each ``*_par`` row is built by the element module's
``pack()`` and read through its column constants, so the layout has one owner:

==========  ==================  ==========================================================
family      ``*_body`` (int64)  ``*_par`` (float64) row
==========  ==================  ==========================================================
shaft       (a, b)              ``SHAFT_*``, ``elements/shaft.py``
clutch      (a, b)              ``CD_*``, ``elements/clutch_damper.py``
mesh        (a, b, c)           ``MESH_*``, ``elements/gear_mesh.py``; ``mesh_harm``: ``HARM_*``;
                                ``mesh_oil``: ``OIL_*``, ``elements/oil_film.py``
drag        (body,)             c (N m s/rad)
reldrag     (a, b)              c (N m s/rad)
load        (body,)             ``LOAD_*``, ``elements/load_torque.py`` (load_torque, viscous_load)
nl          (a, b)              ``kernel_row()`` of the element (NL_WIDTH columns), ``nl_kind`` = KERNEL_ID
backlash    (a, b)              ``BL_*``, ``elements/torsional_backlash.py`` (also synchronizer dogs)
friction    (a, b)              ``FC_*``, ``elements/friction_clutch.py`` (also synchronizer cones)
sync        ``sy_int``: ``SY_GEAR`` .. ``SY_BACKLASH_ROW``; ``sy_par``: ``SY_*``, ``elements/synchronizer.py``
planetary   ``pl_range``: ``PL_FIRST``, ``PL_COUNT`` (rows of the mesh arrays), ``elements/planetary_set.py``
==========  ==================  ==========================================================

Body index -1 is ``ground`` (angle and speed 0). A mesh's third body (``mesh_body[:, MESH_BODY_C]``,
-1 for none) enters with coefficient ``MESH_RC``: ``delta = r_a*theta_a - r_b*theta_b + r_c*theta_c``
(planetary meshes, ``planetary_set.py``). ``fc_src`` is the index into the actuator vector ``u``
of a friction element's capacity (``codes.U_BRAKE`` for brakes; -1 for a synchronizer cone, whose
capacity follows its phase); ``fc_sync`` / ``bl_sync`` name the synchronizer a cone / dog row
belongs to (-1 for none). Actuator vector layout: ``actuation.py``; integer codes: ``codes.py``.

``clutch_exact`` / ``mesh_exact`` / ``bl_exact`` are 1 for the exact form. ``coupling_kind`` /
``coupling_local`` map each coupling (model order) to its family code (``KIND_*``) and its row in
that family's arrays. :meth:`CompiledModel.kernel_args` hands the kernel these arrays as one
:class:`~transmission_sim.model.arrays.ModelArrays`, by name.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from .arrays import CouplingMap, ModelArrays
from . import codes
from .elements.base import NL_WIDTH
from .elements import (
    GROUND,
    NL_TYPES,
    ClutchDamper,
    Drag,
    FrictionClutch,
    GearMesh,
    LoadTorque,
    PlanetarySet,
    RelativeDrag,
    Shaft,
    Synchronizer,
    TorsionalBacklash,
    ViscousLoad,
)
from .elements.clutch_damper import CD_WIDTH
from .elements.friction_clutch import FC_WIDTH, pack_friction
from .elements.gear_mesh import MESH_RB, MESH_WIDTH, MESH_XB, pack_mesh
from .elements.load_torque import LOAD_WIDTH
from .elements.oil_film import OIL_WIDTH, pack_oil
from .elements.planetary_set import PL_COUNT, PL_FIRST
from .elements.shaft import SHAFT_WIDTH
from .elements.synchronizer import (
    SY_BACKLASH_ROW,
    SY_FRICTION_ROW,
    SY_GEAR,
    SY_INT_WIDTH,
    SY_SHAFT,
    SY_SIDE,
    SY_U,
    SY_WIDTH,
)
from .elements.torsional_backlash import BL_WIDTH, pack_backlash
from .errors import ModelError
from .kinematics import rigid_ratios
from .schema import ModelDescription

__all__ = [
    "NL_WIDTH",
    "CompiledModel",
    "compile_model",
]

_NL_CLASSES = tuple(NL_TYPES)


def _ro(a: np.ndarray) -> np.ndarray:
    a = np.ascontiguousarray(a)
    a.setflags(write=False)
    return a


@dataclass(frozen=True, eq=False)
class CompiledModel:
    """Flat arrays of one driveline, ready for ``kernel.py`` (all arrays read-only)."""

    model: ModelDescription
    body_names: tuple[str, ...]
    coupling_names: tuple[str, ...]
    coupling_types: tuple[str, ...]
    mesh_names: tuple[str, ...]
    inertia_kg_m2: np.ndarray
    inv_inertia: np.ndarray
    rigid_ratio: np.ndarray
    rigid_group: np.ndarray
    shaft_body: np.ndarray
    shaft_par: np.ndarray
    clutch_body: np.ndarray
    clutch_par: np.ndarray
    clutch_exact: np.ndarray
    mesh_body: np.ndarray
    mesh_par: np.ndarray
    mesh_exact: np.ndarray
    mesh_harm: np.ndarray
    mesh_harm_start: np.ndarray
    drag_body: np.ndarray
    drag_par: np.ndarray
    reldrag_body: np.ndarray
    reldrag_par: np.ndarray
    load_body: np.ndarray
    load_par: np.ndarray
    nl_kind: np.ndarray
    nl_body: np.ndarray
    nl_par: np.ndarray
    bl_body: np.ndarray
    bl_par: np.ndarray
    bl_exact: np.ndarray
    bl_sync: np.ndarray
    fc_body: np.ndarray
    fc_par: np.ndarray
    fc_src: np.ndarray
    fc_sync: np.ndarray
    sy_int: np.ndarray
    sy_par: np.ndarray
    mesh_oil: np.ndarray
    pl_range: np.ndarray
    coupling_kind: np.ndarray
    coupling_local: np.ndarray
    clutch_inputs: tuple[str, ...]
    sleeve_names: tuple[str, ...]
    sleeve_travel_m: np.ndarray
    sleeve_initial_m: np.ndarray
    mesh_angles_rad: np.ndarray

    @property
    def n_bodies(self) -> int:
        return len(self.body_names)

    @property
    def n_meshes(self) -> int:
        return len(self.mesh_names)

    @property
    def n_inputs(self) -> int:
        """Length of the actuator vector u (actuation.py)."""
        return codes.U_FIRST_CLUTCH + len(self.clutch_inputs) + len(self.sleeve_names)

    @property
    def any_exact(self) -> bool:
        """True if any element needs the event-located integration (exact contact, stick-slip)."""
        return bool(
            self.mesh_exact.any() or self.clutch_exact.any() or self.bl_exact.any() or self.fc_body.shape[0] > 0
        )

    @property
    def mesh_half_backlash_m(self) -> np.ndarray:
        """Half backlash x_b per mesh (m)."""
        return _ro(self.mesh_par[:, MESH_XB].copy())

    @property
    def mesh_output_base_radius_m(self) -> np.ndarray:
        """Base radius of the driven gear per mesh (m)."""
        return _ro(np.abs(self.mesh_par[:, MESH_RB]))

    def body_index(self, name: str) -> int:
        try:
            return self.body_names.index(name)
        except ValueError:
            raise ModelError(
                self.model.source_path, "body", f"unknown body {name!r} (bodies: {', '.join(self.body_names)})"
            ) from None

    def kernel_args(self) -> ModelArrays:
        """The arrays the kernel functions take, as one named record (``arrays.ModelArrays``)."""
        return ModelArrays(**{name: getattr(self, name) for name in ModelArrays._fields})

    def coupling_map(self) -> CouplingMap:
        """Coupling -> family rows, the extra argument of ``kernel.coupling_outputs``."""
        return CouplingMap(**{name: getattr(self, name) for name in CouplingMap._fields})


def compile_model(
    model: ModelDescription,
    contact: Literal["exact", "smoothed"] | None = None,
    sigma_1_m: float | None = None,
) -> CompiledModel:
    """Flatten ``model`` into arrays.

    Args:
        model: validated description.
        contact: if given, overrides the form of every gear mesh (``contact``), torsional
            backlash (``contact``) and clutch damper (``form``) for the whole run.
        sigma_1_m: if given, overrides ``sigma_1_m`` (1/m) of every gear mesh.
    """
    if contact not in (None, "exact", "smoothed"):
        raise ModelError(model.source_path, "contact", f"unknown contact form {contact!r} (choices: exact, smoothed)")
    if sigma_1_m is not None and not sigma_1_m > 0:
        raise ModelError(model.source_path, "sigma_1_m", f"must be > 0, got {sigma_1_m!r}")
    names = model.body_names
    idx = {n: i for i, n in enumerate(names)}
    idx[GROUND] = -1
    inertia = np.array([b.inertia_kg_m2 for b in model.bodies], dtype=np.float64)
    shaft_b, shaft_p, cl_b, cl_p, cl_x = [], [], [], [], []
    me_b, me_p, me_x, harm, harm_start, me_oil, me_ang = [], [], [], [], [0], [], []
    dr_b, dr_p, rd_b, rd_p, ld_b, ld_p = [], [], [], [], [], []
    nl_k, nl_b, nl_p = [], [], []
    bl_b, bl_p, bl_x, bl_s = [], [], [], []
    fc_b, fc_p, fc_s, fc_y = [], [], [], []
    sy_i, sy_p, pl_r = [], [], []
    kinds, local, mesh_names = [], [], []
    clutch_inputs = [c.name for c in model.couplings if isinstance(c, FrictionClutch) and c.command == "clutch"]
    sleeves: list[str] = []
    sleeve_travel: list[float] = []
    sleeve_init: list[float] = []
    for i, c in enumerate(model.couplings):
        if isinstance(c, Synchronizer):
            if c.sleeve not in sleeves:
                sleeves.append(c.sleeve)
                sleeve_travel.append(c.travel_m)
                sleeve_init.append(c.initial_position_m)
            else:
                s = sleeves.index(c.sleeve)
                sleeve_travel[s] = min(sleeve_travel[s], c.travel_m)
                if sleeve_init[s] != c.initial_position_m:
                    raise ModelError(
                        model.source_path,
                        f"couplings[{i}].initial_position_m",
                        f"sleeve {c.sleeve!r}: differs from the other synchronizer on this sleeve",
                    )
    sides: dict[tuple[str, int], str] = {}
    for i, c in enumerate(model.couplings):
        if isinstance(c, Synchronizer):
            other = sides.setdefault((c.sleeve, c.side), c.name)
            if other != c.name:
                raise ModelError(
                    model.source_path,
                    f"couplings[{i}].side",
                    f"sleeve {c.sleeve!r} side {c.side:+d} is already used by synchronizer {other!r}",
                )

    def add_mesh(name, bodies, row, exact, harmonics, teeth_a, angles, oil):
        me_b.append(bodies)
        me_p.append(row)
        me_x.append(1 if exact else 0)
        for h in harmonics:
            harm.append((h.order * float(teeth_a or 0), h.amplitude_n_m, h.phase_rad))
        harm_start.append(len(harm))
        me_oil.append(oil)
        me_ang.append(angles)
        mesh_names.append(name)

    no_oil = pack_oil(None)

    for c in model.couplings:
        if isinstance(c, Shaft):
            kinds.append(codes.KIND_SHAFT)
            local.append(len(shaft_b))
            shaft_b.append((idx[c.body_a], idx[c.body_b]))
            shaft_p.append(c.pack())
        elif isinstance(c, ClutchDamper):
            kinds.append(codes.KIND_CLUTCH)
            local.append(len(cl_b))
            cl_b.append((idx[c.body_a], idx[c.body_b]))
            cl_p.append(c.pack())
            cl_x.append(1 if (contact or c.form) == "exact" else 0)
        elif isinstance(c, GearMesh):
            kinds.append(codes.KIND_MESH)
            local.append(len(me_b))
            a, b = idx[c.body_a], idx[c.body_b]
            row = pack_mesh(
                c.base_radius_a_m, c.base_radius_b_m, c.stiffness_n_m, c.damping_coefficient_ns_m(inertia[a], inertia[b]),
                c.half_backlash_m, sigma_1_m if sigma_1_m is not None else c.sigma_1_m,
                damping_always=c.damping == "always",
            )  # fmt: skip
            add_mesh(c.name, (a, b, -1), row, (contact or c.contact) == "exact", c.stiffness_harmonics, c.teeth_a,
                     (c.pressure_angle_rad, c.helix_angle_rad), pack_oil(c.oil_film))  # fmt: skip
        elif isinstance(c, PlanetarySet):
            kinds.append(codes.KIND_PLANETARY)
            local.append(len(pl_r))
            span = {PL_FIRST: len(me_b), PL_COUNT: 2 * len(c.planets)}
            pl_r.append(tuple(span[q] for q in range(len(span))))
            for name, a, b, cc, ca, cb, ccc in c.mesh_coefficients():
                row = pack_mesh(ca, -cb, c.stiffness_n_m, c.damping_ns_m, c.half_backlash_m,
                                sigma_1_m if sigma_1_m is not None else 1.0e10, r_c_m=ccc)  # fmt: skip
                add_mesh(name, (idx[a], idx[b], idx[cc]), row, (contact or "exact") == "exact", (), None, (0.0, 0.0),
                         no_oil)  # fmt: skip
        elif isinstance(c, Drag):
            kinds.append(codes.KIND_DRAG)
            local.append(len(dr_b))
            dr_b.append(idx[c.body])
            dr_p.append(c.coefficient_nms_rad)
        elif isinstance(c, RelativeDrag):
            kinds.append(codes.KIND_RELDRAG)
            local.append(len(rd_b))
            rd_b.append((idx[c.body_a], idx[c.body_b]))
            rd_p.append(c.coefficient_nms_rad)
        elif isinstance(c, LoadTorque):
            kinds.append(codes.KIND_LOAD)
            local.append(len(ld_b))
            ld_b.append(idx[c.body])
            ld_p.append(c.pack())
        elif isinstance(c, ViscousLoad):
            kinds.append(codes.KIND_LOAD)
            local.append(len(ld_b))
            ld_b.append(idx[c.body])
            ld_p.append(c.pack())
        elif isinstance(c, TorsionalBacklash):
            kinds.append(codes.KIND_BACKLASH)
            local.append(len(bl_b))
            bl_b.append((idx[c.body_a], idx[c.body_b]))
            bl_p.append(c.pack())
            bl_x.append(1 if (contact or c.contact) == "exact" else 0)
            bl_s.append(-1)
        elif isinstance(c, FrictionClutch):
            kinds.append(codes.KIND_FRICTION)
            local.append(len(fc_b))
            fc_b.append((idx[c.body_a], idx[c.body_b]))
            fc_p.append(pack_friction(c.kiss_point_offset_nm, c.torque_per_pressure_nm_pa, c.initial_capacity_nm))
            fc_s.append(codes.U_BRAKE if c.command == "brake_pressure" else codes.U_FIRST_CLUTCH + clutch_inputs.index(c.name))
            fc_y.append(-1)
        elif isinstance(c, Synchronizer):
            kinds.append(codes.KIND_SYNC)
            k = len(sy_i)
            local.append(k)
            g, sh = idx[c.gear], idx[c.shaft]
            wiring = {SY_GEAR: g, SY_SHAFT: sh, SY_U: codes.U_FIRST_CLUTCH + len(clutch_inputs) + sleeves.index(c.sleeve),
                      SY_SIDE: c.side, SY_FRICTION_ROW: len(fc_b), SY_BACKLASH_ROW: len(bl_b)}  # fmt: skip
            sy_i.append(tuple(wiring[q] for q in range(SY_INT_WIDTH)))
            sy_p.append(c.pack())
            fc_b.append((g, sh))
            fc_p.append(pack_friction(0.0, 0.0, 0.0))
            fc_s.append(-1)
            fc_y.append(k)
            bl_b.append((g, sh))
            bl_p.append(pack_backlash(c.dog_stiffness_nm_rad, c.dog_damping_nms_rad, c.dog_half_clearance_rad, 1.0e6))
            bl_x.append(1)
            bl_s.append(k)
        elif isinstance(c, _NL_CLASSES):
            kinds.append(codes.KIND_NL)
            local.append(len(nl_k))
            row = tuple(float(x) for x in c.kernel_row())
            if len(row) > NL_WIDTH:  # pragma: no cover - element modules keep within NL_WIDTH
                raise ModelError(model.source_path, c.name, f"kernel_row() has {len(row)} > {NL_WIDTH} values")
            nl_k.append(int(c.KERNEL_ID))
            nl_b.append((idx[c.body_a], idx[c.body_b]))
            nl_p.append(row + (0.0,) * (NL_WIDTH - len(row)))
        else:  # pragma: no cover - schema only builds the types above
            raise TypeError(f"no compiler for {type(c).__name__}")

    def f2(rows: list, cols: int) -> np.ndarray:
        return _ro(np.array(rows, dtype=np.float64).reshape(len(rows), cols))

    def i2(rows: list, cols: int) -> np.ndarray:
        return _ro(np.array(rows, dtype=np.int64).reshape(len(rows), cols))

    def i1(rows: list) -> np.ndarray:
        return _ro(np.array(rows, dtype=np.int64).reshape(len(rows)))

    ratios, group = rigid_ratios(model)
    return CompiledModel(
        model=model,
        body_names=names,
        coupling_names=model.coupling_names,
        coupling_types=tuple(type(c).TYPE for c in model.couplings),
        mesh_names=tuple(mesh_names),
        inertia_kg_m2=_ro(inertia),
        inv_inertia=_ro(1.0 / inertia),
        rigid_ratio=_ro(ratios),
        rigid_group=_ro(group),
        shaft_body=i2(shaft_b, 2),
        shaft_par=f2(shaft_p, SHAFT_WIDTH),
        clutch_body=i2(cl_b, 2),
        clutch_par=f2(cl_p, CD_WIDTH),
        clutch_exact=i1(cl_x),
        mesh_body=i2(me_b, 3),
        mesh_par=f2(me_p, MESH_WIDTH),
        mesh_exact=i1(me_x),
        mesh_harm=f2(harm, 3),
        mesh_harm_start=i1(harm_start),
        drag_body=i1(dr_b),
        drag_par=_ro(np.array(dr_p, dtype=np.float64).reshape(len(dr_p))),
        reldrag_body=i2(rd_b, 2),
        reldrag_par=_ro(np.array(rd_p, dtype=np.float64).reshape(len(rd_p))),
        load_body=i1(ld_b),
        load_par=f2(ld_p, LOAD_WIDTH),
        nl_kind=i1(nl_k),
        nl_body=i2(nl_b, 2),
        nl_par=f2(nl_p, NL_WIDTH),
        bl_body=i2(bl_b, 2),
        bl_par=f2(bl_p, BL_WIDTH),
        bl_exact=i1(bl_x),
        bl_sync=i1(bl_s),
        fc_body=i2(fc_b, 2),
        fc_par=f2(fc_p, FC_WIDTH),
        fc_src=i1(fc_s),
        fc_sync=i1(fc_y),
        sy_int=i2(sy_i, SY_INT_WIDTH),
        sy_par=f2(sy_p, SY_WIDTH),
        mesh_oil=f2(me_oil, OIL_WIDTH),
        pl_range=i2(pl_r, 2),
        coupling_kind=i1(kinds),
        coupling_local=i1(local),
        clutch_inputs=tuple(clutch_inputs),
        sleeve_names=tuple(sleeves),
        sleeve_travel_m=_ro(np.array(sleeve_travel, dtype=np.float64)),
        sleeve_initial_m=_ro(np.array(sleeve_init, dtype=np.float64)),
        mesh_angles_rad=f2(me_ang, 2),
    )
