"""Model description -> :class:`CompiledModel`: flat float64 / int64 arrays per element type.

This is the one boundary between the dataclasses and the numba kernels (``kernel.py``). Column
layouts (one row per element, model order within each type):

==========  ==================  ======================================================
type        ``*_body`` (int64)  ``*_par`` (float64) columns
==========  ==================  ======================================================
shaft       (a, b)              k (N m/rad), c (N m s/rad)
clutch      (a, b)              k1, k2 (N m/rad), phi (rad), H1, H2 (N m), sigma (1/rad), sigma_v (s/rad)
mesh        (a, b)              r_a, r_b (m), k_m (N/m), c (N s/m), x_b (m), sigma_1 (1/m)
drag        (body,)             c (N m s/rad)
reldrag     (a, b)              c (N m s/rad)
load        (body,)             T_L (N m), c (N m s/rad)   (load_torque: c = 0; viscous_load: T_L = 0)
nl          (a, b)              ``kernel_row()`` of the element (NL_WIDTH columns), ``nl_kind`` = KERNEL_ID
backlash    (a, b)              k (N m/rad), c (N m s/rad), half clearance (rad), sigma (1/rad)
friction    (a, b)              kiss-point offset (N m), torque per pressure (N m/Pa), initial capacity (N m)
sync        ``sy_int`` columns  gear, shaft, u index of the sleeve, side, friction row (cone), backlash row (dogs)
            ``sy_par`` columns  cone position, dog position, travel (m), cone torque (N m), dog pitch (rad),
                                cone force rise time (s)
==========  ==================  ======================================================

Body index -1 is ``ground`` (angle and speed 0). Meshes have a third body (``mesh_body[:, 2]``, -1
for none) with coefficient ``mesh_par[:, 6]``: ``delta = r_a*theta_a - r_b*theta_b + c_c*theta_c``
(planetary meshes, ``planetary_set.py``). ``fc_src`` is the index into the actuator vector ``u``
of a friction element's capacity (``U_BRAKE`` for brakes; -1 for a synchronizer cone, whose
capacity follows its phase); ``fc_sync`` / ``bl_sync`` name the synchronizer a cone / dog row
belongs to (-1 for none). Actuator vector layout: ``actuation.py``.

``mesh_harm`` rows are (order * teeth_a, amplitude N/m, phase rad) and mesh j owns rows
``mesh_harm_start[j]:mesh_harm_start[j+1]``. ``clutch_exact`` / ``mesh_exact`` are 1 for the exact
form. ``coupling_kind`` / ``coupling_local`` map each coupling (model order) to its type code
(``KIND_*``) and its row in that type's arrays.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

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
from .errors import ModelError
from .kinematics import rigid_ratios
from .schema import ModelDescription

__all__ = [
    "KIND_BACKLASH",
    "KIND_CLUTCH",
    "KIND_FRICTION",
    "KIND_NL",
    "KIND_PLANETARY",
    "KIND_SYNC",
    "NL_WIDTH",
    "U_BRAKE",
    "U_FIRST_CLUTCH",
    "U_THROTTLE",
    "U_TORQUE_REQUEST",
    "KIND_DRAG",
    "KIND_LOAD",
    "KIND_MESH",
    "KIND_RELDRAG",
    "KIND_SHAFT",
    "CompiledModel",
    "compile_model",
]

KIND_SHAFT, KIND_CLUTCH, KIND_MESH, KIND_DRAG, KIND_RELDRAG, KIND_LOAD = range(6)
KIND_NL, KIND_BACKLASH, KIND_FRICTION, KIND_SYNC, KIND_PLANETARY = range(6, 11)
NL_WIDTH = 64  # columns of nl_par: the longest kernel_row() of an nl element
U_THROTTLE, U_BRAKE, U_TORQUE_REQUEST, U_FIRST_CLUTCH = 0, 1, 2, 3  # actuator vector u (actuation.py)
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
        return U_FIRST_CLUTCH + len(self.clutch_inputs) + len(self.sleeve_names)

    @property
    def any_exact(self) -> bool:
        """True if any element needs the event-located integration (exact contact, stick-slip)."""
        return bool(
            self.mesh_exact.any() or self.clutch_exact.any() or self.bl_exact.any() or self.fc_body.shape[0] > 0
        )

    @property
    def mesh_half_backlash_m(self) -> np.ndarray:
        """Half backlash x_b per mesh (m)."""
        return _ro(self.mesh_par[:, 4].copy())

    @property
    def mesh_output_base_radius_m(self) -> np.ndarray:
        """Base radius of the driven gear per mesh (m)."""
        return _ro(np.abs(self.mesh_par[:, 1]))

    def body_index(self, name: str) -> int:
        try:
            return self.body_names.index(name)
        except ValueError:
            raise ModelError(
                self.model.source_path, "body", f"unknown body {name!r} (bodies: {', '.join(self.body_names)})"
            ) from None

    def kernel_args(self) -> tuple[np.ndarray, ...]:
        """The model arrays in the order the kernel functions take them (``kernel.py`` unpacks)."""
        return (
            self.inv_inertia,
            self.shaft_body,
            self.shaft_par,
            self.clutch_body,
            self.clutch_par,
            self.clutch_exact,
            self.mesh_body,
            self.mesh_par,
            self.mesh_exact,
            self.mesh_harm,
            self.mesh_harm_start,
            self.drag_body,
            self.drag_par,
            self.reldrag_body,
            self.reldrag_par,
            self.load_body,
            self.load_par,
            self.nl_kind,
            self.nl_body,
            self.nl_par,
            self.bl_body,
            self.bl_par,
            self.bl_exact,
            self.bl_sync,
            self.fc_body,
            self.fc_par,
            self.fc_src,
            self.fc_sync,
            self.sy_int,
            self.sy_par,
            self.mesh_oil,
        )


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

    def add_mesh(name, a, b, cc, ra, rb, rc, k, damping, xb, sigma, exact, harmonics, teeth_a, angles, oil,
                 damping_always=False):
        me_b.append((a, b, cc))
        me_p.append((ra, rb, k, damping, xb, sigma, rc, 1.0 if damping_always else 0.0))
        me_x.append(1 if exact else 0)
        for h in harmonics:
            harm.append((h.order * float(teeth_a or 0), h.amplitude_n_m, h.phase_rad))
        harm_start.append(len(harm))
        me_oil.append(oil)
        me_ang.append(angles)
        mesh_names.append(name)

    n_oil = 0
    for c in model.couplings:
        if isinstance(c, GearMesh) and c.oil_film is not None:
            n_oil = max(n_oil, len(c.oil_film.kernel_row()))
    oil_width = 1 + n_oil
    no_oil = (0.0,) * oil_width

    for c in model.couplings:
        if isinstance(c, Shaft):
            kinds.append(KIND_SHAFT)
            local.append(len(shaft_b))
            shaft_b.append((idx[c.body_a], idx[c.body_b]))
            shaft_p.append((c.stiffness_nm_rad, c.damping_nms_rad))
        elif isinstance(c, ClutchDamper):
            kinds.append(KIND_CLUTCH)
            local.append(len(cl_b))
            cl_b.append((idx[c.body_a], idx[c.body_b]))
            cl_p.append(
                (
                    c.stage1_stiffness_nm_rad,
                    c.stage2_stiffness_nm_rad,
                    c.transition_angle_rad,
                    c.hysteresis1_nm,
                    c.hysteresis2_nm,
                    c.sigma,
                    c.sigma_velocity_s_rad,
                )
            )
            cl_x.append(1 if (contact or c.form) == "exact" else 0)
        elif isinstance(c, GearMesh):
            kinds.append(KIND_MESH)
            local.append(len(me_b))
            a, b = idx[c.body_a], idx[c.body_b]
            oil = no_oil
            if c.oil_film is not None:
                row = tuple(c.oil_film.kernel_row())
                oil = (1.0, *row) + (0.0,) * (n_oil - len(row))
            add_mesh(
                c.name, a, b, -1, c.base_radius_a_m, c.base_radius_b_m, 0.0, c.stiffness_n_m,
                c.damping_coefficient_ns_m(inertia[a], inertia[b]), c.half_backlash_m,
                sigma_1_m if sigma_1_m is not None else c.sigma_1_m, (contact or c.contact) == "exact",
                c.stiffness_harmonics, c.teeth_a, (c.pressure_angle_rad, c.helix_angle_rad), oil,
                c.damping == "always",
            )  # fmt: skip
        elif isinstance(c, PlanetarySet):
            kinds.append(KIND_PLANETARY)
            local.append(len(pl_r))
            pl_r.append((len(me_b), 2 * len(c.planets)))
            for name, a, b, cc, ca, cb, ccc in c.mesh_coefficients():
                add_mesh(
                    name, idx[a], idx[b], idx[cc], ca, -cb, ccc, c.stiffness_n_m, c.damping_ns_m,
                    c.half_backlash_m, sigma_1_m if sigma_1_m is not None else 1.0e10, (contact or "exact") == "exact",
                    (), None, (0.0, 0.0), no_oil,
                )  # fmt: skip
        elif isinstance(c, Drag):
            kinds.append(KIND_DRAG)
            local.append(len(dr_b))
            dr_b.append(idx[c.body])
            dr_p.append(c.coefficient_nms_rad)
        elif isinstance(c, RelativeDrag):
            kinds.append(KIND_RELDRAG)
            local.append(len(rd_b))
            rd_b.append((idx[c.body_a], idx[c.body_b]))
            rd_p.append(c.coefficient_nms_rad)
        elif isinstance(c, LoadTorque):
            kinds.append(KIND_LOAD)
            local.append(len(ld_b))
            ld_b.append(idx[c.body])
            ld_p.append((c.torque_nm, 0.0))
        elif isinstance(c, ViscousLoad):
            kinds.append(KIND_LOAD)
            local.append(len(ld_b))
            ld_b.append(idx[c.body])
            ld_p.append((0.0, c.coefficient_nms_rad))
        elif isinstance(c, TorsionalBacklash):
            kinds.append(KIND_BACKLASH)
            local.append(len(bl_b))
            bl_b.append((idx[c.body_a], idx[c.body_b]))
            bl_p.append((c.stiffness_nm_rad, c.damping_nms_rad, c.half_clearance_rad, c.sigma_rad,
                         1.0 if c.damping == "always" else 0.0))
            bl_x.append(1 if (contact or c.contact) == "exact" else 0)
            bl_s.append(-1)
        elif isinstance(c, FrictionClutch):
            kinds.append(KIND_FRICTION)
            local.append(len(fc_b))
            fc_b.append((idx[c.body_a], idx[c.body_b]))
            fc_p.append((c.kiss_point_offset_nm, c.torque_per_pressure_nm_pa, c.initial_capacity_nm))
            fc_s.append(U_BRAKE if c.command == "brake_pressure" else U_FIRST_CLUTCH + clutch_inputs.index(c.name))
            fc_y.append(-1)
        elif isinstance(c, Synchronizer):
            kinds.append(KIND_SYNC)
            k = len(sy_i)
            local.append(k)
            g, sh = idx[c.gear], idx[c.shaft]
            sy_i.append((g, sh, U_FIRST_CLUTCH + len(clutch_inputs) + sleeves.index(c.sleeve), c.side, len(fc_b), len(bl_b)))
            sy_p.append((c.cone_position_m, c.dog_position_m, c.travel_m, c.cone_torque_nm, c.dog_pitch_rad,
                         c.cone_force_rise_s))
            fc_b.append((g, sh))
            fc_p.append((0.0, 0.0, 0.0))
            fc_s.append(-1)
            fc_y.append(k)
            bl_b.append((g, sh))
            bl_p.append((c.dog_stiffness_nm_rad, c.dog_damping_nms_rad, c.dog_half_clearance_rad, 1.0e6, 0.0))
            bl_x.append(1)
            bl_s.append(k)
        elif isinstance(c, _NL_CLASSES):
            kinds.append(KIND_NL)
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
        shaft_par=f2(shaft_p, 2),
        clutch_body=i2(cl_b, 2),
        clutch_par=f2(cl_p, 7),
        clutch_exact=i1(cl_x),
        mesh_body=i2(me_b, 3),
        mesh_par=f2(me_p, 8),
        mesh_exact=i1(me_x),
        mesh_harm=f2(harm, 3),
        mesh_harm_start=i1(harm_start),
        drag_body=i1(dr_b),
        drag_par=_ro(np.array(dr_p, dtype=np.float64).reshape(len(dr_p))),
        reldrag_body=i2(rd_b, 2),
        reldrag_par=_ro(np.array(rd_p, dtype=np.float64).reshape(len(rd_p))),
        load_body=i1(ld_b),
        load_par=f2(ld_p, 2),
        nl_kind=i1(nl_k),
        nl_body=i2(nl_b, 2),
        nl_par=f2(nl_p, NL_WIDTH),
        bl_body=i2(bl_b, 2),
        bl_par=f2(bl_p, 5),
        bl_exact=i1(bl_x),
        bl_sync=i1(bl_s),
        fc_body=i2(fc_b, 2),
        fc_par=f2(fc_p, 3),
        fc_src=i1(fc_s),
        fc_sync=i1(fc_y),
        sy_int=i2(sy_i, 6),
        sy_par=f2(sy_p, 6),
        mesh_oil=f2(me_oil, oil_width),
        pl_range=i2(pl_r, 2),
        coupling_kind=i1(kinds),
        coupling_local=i1(local),
        clutch_inputs=tuple(clutch_inputs),
        sleeve_names=tuple(sleeves),
        sleeve_travel_m=_ro(np.array(sleeve_travel, dtype=np.float64)),
        sleeve_initial_m=_ro(np.array(sleeve_init, dtype=np.float64)),
        mesh_angles_rad=f2(me_ang, 2),
    )
