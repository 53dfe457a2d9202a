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
==========  ==================  ======================================================

``mesh_harm`` rows are (order * teeth_a, amplitude N/m, phase rad) and mesh j owns rows
``mesh_harm_start[j]:mesh_harm_start[j+1]``. ``clutch_exact`` / ``mesh_exact`` are 1 for the exact
form. ``coupling_kind`` / ``coupling_local`` map each coupling (model order) to its type code
(``KIND_*``) and its row in that type's arrays.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from .elements import ClutchDamper, Drag, GearMesh, LoadTorque, RelativeDrag, Shaft, ViscousLoad
from .errors import ModelError
from .kinematics import rigid_ratios
from .schema import ModelDescription

__all__ = [
    "KIND_CLUTCH",
    "KIND_DRAG",
    "KIND_LOAD",
    "KIND_MESH",
    "KIND_RELDRAG",
    "KIND_SHAFT",
    "CompiledModel",
    "compile_model",
]

KIND_SHAFT, KIND_CLUTCH, KIND_MESH, KIND_DRAG, KIND_RELDRAG, KIND_LOAD = range(6)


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
    coupling_kind: np.ndarray
    coupling_local: np.ndarray

    @property
    def n_bodies(self) -> int:
        return len(self.body_names)

    @property
    def n_meshes(self) -> int:
        return len(self.mesh_names)

    @property
    def any_exact(self) -> bool:
        """True if any mesh or clutch damper uses the exact (event-located) form."""
        return bool(self.mesh_exact.any() or self.clutch_exact.any())

    @property
    def mesh_half_backlash_m(self) -> np.ndarray:
        """Half backlash x_b per mesh (m)."""
        return _ro(self.mesh_par[:, 4].copy())

    @property
    def mesh_output_base_radius_m(self) -> np.ndarray:
        """Base radius of the driven gear per mesh (m)."""
        return _ro(self.mesh_par[:, 1].copy())

    def body_index(self, name: str) -> int:
        try:
            return self.body_names.index(name)
        except ValueError:
            raise ModelError(
                self.model.source_path, "body", f"unknown body {name!r} (bodies: {', '.join(self.body_names)})"
            ) from None

    def kernel_args(self) -> tuple[np.ndarray, ...]:
        """The model arrays in the order the kernel functions take them."""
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
        )


def compile_model(
    model: ModelDescription,
    contact: Literal["exact", "smoothed"] | None = None,
    sigma_1_m: float | None = None,
) -> CompiledModel:
    """Flatten ``model`` into arrays.

    Args:
        model: validated description.
        contact: if given, overrides the form of every gear mesh (``contact``) and every clutch
            damper (``form``) for the whole run.
        sigma_1_m: if given, overrides ``sigma_1_m`` (1/m) of every gear mesh.
    """
    if contact not in (None, "exact", "smoothed"):
        raise ModelError(model.source_path, "contact", f"unknown contact form {contact!r} (choices: exact, smoothed)")
    if sigma_1_m is not None and not sigma_1_m > 0:
        raise ModelError(model.source_path, "sigma_1_m", f"must be > 0, got {sigma_1_m!r}")
    names = model.body_names
    idx = {n: i for i, n in enumerate(names)}
    inertia = np.array([b.inertia_kg_m2 for b in model.bodies], dtype=np.float64)
    shaft_b, shaft_p, cl_b, cl_p, cl_x = [], [], [], [], []
    me_b, me_p, me_x, harm, harm_start = [], [], [], [], [0]
    dr_b, dr_p, rd_b, rd_p, ld_b, ld_p = [], [], [], [], [], []
    kinds, local, mesh_names = [], [], []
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
            me_b.append((a, b))
            damping = c.damping_coefficient_ns_m(inertia[a], inertia[b])
            me_p.append(
                (
                    c.base_radius_a_m,
                    c.base_radius_b_m,
                    c.stiffness_n_m,
                    damping,
                    c.half_backlash_m,
                    sigma_1_m if sigma_1_m is not None else c.sigma_1_m,
                )
            )
            me_x.append(1 if (contact or c.contact) == "exact" else 0)
            for h in c.stiffness_harmonics:
                harm.append((h.order * float(c.teeth_a or 0), h.amplitude_n_m, h.phase_rad))
            harm_start.append(len(harm))
            mesh_names.append(c.name)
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
        else:  # pragma: no cover - schema only builds the types above
            raise TypeError(f"no compiler for {type(c).__name__}")

    def f2(rows: list, cols: int) -> np.ndarray:
        return _ro(np.array(rows, dtype=np.float64).reshape(len(rows), cols))

    def i2(rows: list, cols: int) -> np.ndarray:
        return _ro(np.array(rows, dtype=np.int64).reshape(len(rows), cols))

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
        clutch_exact=_ro(np.array(cl_x, dtype=np.int64)),
        mesh_body=i2(me_b, 2),
        mesh_par=f2(me_p, 6),
        mesh_exact=_ro(np.array(me_x, dtype=np.int64)),
        mesh_harm=f2(harm, 3),
        mesh_harm_start=_ro(np.array(harm_start, dtype=np.int64)),
        drag_body=_ro(np.array(dr_b, dtype=np.int64)),
        drag_par=_ro(np.array(dr_p, dtype=np.float64)),
        reldrag_body=i2(rd_b, 2),
        reldrag_par=_ro(np.array(rd_p, dtype=np.float64)),
        load_body=_ro(np.array(ld_b, dtype=np.int64)),
        load_par=f2(ld_p, 2),
        coupling_kind=_ro(np.array(kinds, dtype=np.int64)),
        coupling_local=_ro(np.array(local, dtype=np.int64)),
    )
