"""Model description -> :class:`CompiledModel`: flat float64 / int64 arrays per element type.

This is the one boundary between the dataclasses and the numba kernels (``kernel.py``).
:func:`compile_model` is a loop over the couplings: each element's ``compile_into(rows)`` (its
module, ``elements/base.Element``) appends its rows to :class:`Rows` and returns its family code
and row. One row per element, model order within each family; each ``*_par`` row is built by the
element module's ``pack()`` and read through its column constants, so the layout has one owner.
Each row array is one field of :class:`CompiledModel` that names its dtype, width and family:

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

from dataclasses import dataclass, field, fields
from typing import Any, Literal

import numpy as np

from . import codes
from .arrays import CouplingMap, ModelArrays
from .elements import GROUND
from .elements.base import NL_WIDTH
from .elements.clutch_damper import CD_WIDTH
from .elements.friction_clutch import FC_WIDTH
from .elements.gear_mesh import MESH_RB, MESH_WIDTH, MESH_XB
from .elements.load_torque import LOAD_WIDTH
from .elements.oil_film import OIL_WIDTH
from .elements.shaft import SHAFT_WIDTH
from .elements.synchronizer import SY_INT_WIDTH, SY_WIDTH
from .elements.torsional_backlash import BL_WIDTH
from .errors import ModelError
from .kinematics import rigid_ratios
from .schema import ModelDescription

__all__ = [
    "NL_WIDTH",
    "CompiledModel",
    "Rows",
    "compile_model",
]


def _ro(a: np.ndarray) -> np.ndarray:
    a = np.ascontiguousarray(a)
    a.setflags(write=False)
    return a


def _rows(dtype: type, width: int = 0, family: str = "") -> Any:
    """A row array of :class:`CompiledModel` filled by :class:`Rows`: (n,) for ``width`` 0, else
    (n, width); arrays of one ``family`` have one row per element of it (checked)."""
    return field(metadata={"dtype": dtype, "width": width, "family": family})


@dataclass(frozen=True, eq=False)
class CompiledModel:
    """Flat arrays of one driveline, ready for ``kernel.py`` (all arrays read-only)."""

    model: ModelDescription
    body_names: tuple[str, ...]
    coupling_names: tuple[str, ...]
    coupling_types: tuple[str, ...]
    inertia_kg_m2: np.ndarray
    inv_inertia: np.ndarray
    rigid_ratio: np.ndarray
    rigid_group: np.ndarray
    clutch_inputs: tuple[str, ...]
    sleeve_names: tuple[str, ...]
    sleeve_travel_m: np.ndarray
    sleeve_initial_m: np.ndarray
    # the rows the elements' compile_into() write (Rows.add), one array per name
    mesh_names: tuple[str, ...] = _rows(str, family="mesh")
    shaft_body: np.ndarray = _rows(np.int64, 2, "shaft")
    shaft_par: np.ndarray = _rows(np.float64, SHAFT_WIDTH, "shaft")
    clutch_body: np.ndarray = _rows(np.int64, 2, "clutch")
    clutch_par: np.ndarray = _rows(np.float64, CD_WIDTH, "clutch")
    clutch_exact: np.ndarray = _rows(np.int64, 0, "clutch")
    mesh_body: np.ndarray = _rows(np.int64, 3, "mesh")
    mesh_par: np.ndarray = _rows(np.float64, MESH_WIDTH, "mesh")
    mesh_exact: np.ndarray = _rows(np.int64, 0, "mesh")
    mesh_oil: np.ndarray = _rows(np.float64, OIL_WIDTH, "mesh")
    mesh_angles_rad: np.ndarray = _rows(np.float64, 2, "mesh")
    mesh_harm: np.ndarray = _rows(np.float64, 4)  # HARM_WIDTH
    mesh_harm_start: np.ndarray = _rows(np.int64)
    drag_body: np.ndarray = _rows(np.int64, 0, "drag")
    drag_par: np.ndarray = _rows(np.float64, 0, "drag")
    reldrag_body: np.ndarray = _rows(np.int64, 2, "reldrag")
    reldrag_par: np.ndarray = _rows(np.float64, 0, "reldrag")
    load_body: np.ndarray = _rows(np.int64, 0, "load")
    load_par: np.ndarray = _rows(np.float64, LOAD_WIDTH, "load")
    nl_kind: np.ndarray = _rows(np.int64, 0, "nl")
    nl_body: np.ndarray = _rows(np.int64, 2, "nl")
    nl_par: np.ndarray = _rows(np.float64, NL_WIDTH, "nl")
    bl_body: np.ndarray = _rows(np.int64, 2, "bl")
    bl_par: np.ndarray = _rows(np.float64, BL_WIDTH, "bl")
    bl_exact: np.ndarray = _rows(np.int64, 0, "bl")
    bl_sync: np.ndarray = _rows(np.int64, 0, "bl")
    fc_body: np.ndarray = _rows(np.int64, 2, "fc")
    fc_par: np.ndarray = _rows(np.float64, FC_WIDTH, "fc")
    fc_src: np.ndarray = _rows(np.int64, 0, "fc")
    fc_sync: np.ndarray = _rows(np.int64, 0, "fc")
    sy_int: np.ndarray = _rows(np.int64, SY_INT_WIDTH, "sy")
    sy_par: np.ndarray = _rows(np.float64, SY_WIDTH, "sy")
    pl_range: np.ndarray = _rows(np.int64, 2, "pl")
    coupling_kind: np.ndarray = _rows(np.int64, 0, "coupling")
    coupling_local: np.ndarray = _rows(np.int64, 0, "coupling")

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


class Rows:
    """The growing row lists of one compile (what an element's ``compile_into()`` writes to).

    ``add(name=value, ...)`` appends one row to each named array of :class:`CompiledModel` and
    returns the row index; ``body(name)`` is a body's state index (-1 for ``ground``). ``contact``
    and ``sigma_1_m`` are the run's overrides (None: each element's own)."""

    def __init__(self, model: ModelDescription, contact: str | None, sigma_1_m: float | None) -> None:
        self.model = model
        self.contact = contact
        self.sigma_1_m = sigma_1_m
        self._body = {n: i for i, n in enumerate(model.body_names)}
        self._body[GROUND] = -1
        self._inertia = [b.inertia_kg_m2 for b in model.bodies]
        self._lists: dict[str, list[Any]] = {f.name: [] for f in fields(CompiledModel) if "family" in f.metadata}
        self._lists["mesh_harm_start"].append(0)
        self.clutch_inputs: list[str] = []
        self.sleeves: dict[str, list[float]] = {}  # name -> [travel_m, initial_position_m]
        self._sides: dict[tuple[str, int], str] = {}
        self.index = 0  # the coupling being compiled (error keys)

    def body(self, name: str) -> int:
        return self._body[name]

    def inertia(self, index: int) -> float:
        return self._inertia[index]

    def count(self, name: str) -> int:
        """Rows in array ``name`` so far (the index the next ``add`` of it gets)."""
        return len(self._lists[name])

    def add(self, **rows: Any) -> int:
        first = next(iter(rows))
        j = len(self._lists[first])
        for name, value in rows.items():
            self._lists[name].append(value)
        return j

    def extend(self, **rows: Any) -> None:
        for name, values in rows.items():
            self._lists[name].extend(values)

    def error(self, key: str, what: str) -> ModelError:
        return ModelError(self.model.source_path, f"couplings[{self.index}].{key}", what)

    def add_clutch_input(self, name: str) -> None:
        self.clutch_inputs.append(name)

    def clutch_input(self, name: str) -> int:
        """Index of clutch ``name``'s capacity in the actuator vector u (actuation.py)."""
        return codes.U_FIRST_CLUTCH + self.clutch_inputs.index(name)

    def add_sleeve(self, sleeve: str, side: int, travel_m: float, initial_m: float, owner: str) -> None:
        other = self._sides.setdefault((sleeve, side), owner)
        if other != owner:
            raise self.error("side", f"sleeve {sleeve!r} side {side:+d} is already used by synchronizer {other!r}")
        if sleeve not in self.sleeves:
            self.sleeves[sleeve] = [travel_m, initial_m]
            return
        s = self.sleeves[sleeve]
        s[0] = min(s[0], travel_m)
        if s[1] != initial_m:
            raise self.error("initial_position_m", f"sleeve {sleeve!r}: differs from the other synchronizer on this sleeve")

    def sleeve_input(self, sleeve: str) -> int:
        """Index of sleeve ``sleeve``'s position in u (after every clutch input)."""
        return codes.U_FIRST_CLUTCH + len(self.clutch_inputs) + list(self.sleeves).index(sleeve)

    def arrays(self) -> dict[str, Any]:
        """Every row array, typed and shaped per its :class:`CompiledModel` field, read-only."""
        out: dict[str, Any] = {}
        length: dict[str, tuple[str, int]] = {}
        for f in fields(CompiledModel):
            if "family" not in f.metadata:
                continue
            rows, family = self._lists[f.name], f.metadata["family"]
            if family and length.setdefault(family, (f.name, len(rows)))[1] != len(rows):  # pragma: no cover
                raise AssertionError(f"{f.name}: {len(rows)} rows, {length[family][0]}: {length[family][1]}")
            if f.metadata["dtype"] is str:
                out[f.name] = tuple(rows)
                continue
            shape = (len(rows), f.metadata["width"]) if f.metadata["width"] else (len(rows),)
            out[f.name] = _ro(np.array(rows, dtype=f.metadata["dtype"]).reshape(shape))
        return out


def compile_model(
    model: ModelDescription,
    contact: Literal["exact", "smoothed"] | None = None,
    sigma_1_m: float | None = None,
) -> CompiledModel:
    """Flatten ``model`` into arrays: each coupling's ``compile_into()`` (its element module)
    writes its rows; ``declare_inputs()`` runs first for the actuator layout.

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
    rows = Rows(model, contact, sigma_1_m)
    for i, c in enumerate(model.couplings):
        rows.index = i
        c.declare_inputs(rows)
    for i, c in enumerate(model.couplings):
        rows.index = i
        kind, local = c.compile_into(rows)
        rows.add(coupling_kind=kind, coupling_local=local)
    inertia = np.array([b.inertia_kg_m2 for b in model.bodies], dtype=np.float64)
    ratios, group = rigid_ratios(model)
    return CompiledModel(
        model=model,
        body_names=model.body_names,
        coupling_names=model.coupling_names,
        coupling_types=tuple(type(c).TYPE for c in model.couplings),
        inertia_kg_m2=_ro(inertia),
        inv_inertia=_ro(1.0 / inertia),
        rigid_ratio=_ro(ratios),
        rigid_group=_ro(group),
        clutch_inputs=tuple(rows.clutch_inputs),
        sleeve_names=tuple(rows.sleeves),
        sleeve_travel_m=_ro(np.array([s[0] for s in rows.sleeves.values()], dtype=np.float64)),
        sleeve_initial_m=_ro(np.array([s[1] for s in rows.sleeves.values()], dtype=np.float64)),
        **rows.arrays(),
    )
