"""Model YAML (config/models/*.yaml) -> validated, frozen :class:`ModelDescription`.

Keys and units are listed in docs/internal_api.md ("YAML: model file"); every element's keys,
units and limits are in its module under ``elements/``. Errors are :class:`ModelError` naming
the file and key path, e.g. ``couplings[2].body_b``.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from .elements import ELEMENT_TYPES, GROUND, Body, Coupling, GearMesh
from .elements.mesh_support import support_problems
from .errors import ModelError
from .fields import Asked, Fields
from .geometry import Geometry, load_geometry, load_geometry_file
from .yamlio import read_yaml

__all__ = ["ModelDescription", "load_model", "model_from_dict"]


@dataclass(frozen=True)
class ModelDescription:
    """A driveline: bodies (state order) and the couplings between them (model order)."""

    name: str
    bodies: tuple[Body, ...]
    couplings: tuple[Coupling, ...]
    description: str = ""
    source: str = ""
    source_path: str = "<dict>"
    geometry: Geometry | None = None  # shafts, gears, bearings (geometry.py); None: no bearing forces

    @property
    def body_names(self) -> tuple[str, ...]:
        return tuple(b.name for b in self.bodies)

    @property
    def coupling_names(self) -> tuple[str, ...]:
        return tuple(c.name for c in self.couplings)

    def body_index(self, name: str) -> int:
        """State index of body ``name`` (ValueError if unknown)."""
        return self.body_names.index(name)

    def coupling(self, name: str) -> Coupling:
        for c in self.couplings:
            if c.name == name:
                return c
        raise KeyError(name)


def load_model(path: str | Path, overrides: Mapping[str, Any] | None = None) -> ModelDescription:
    """Load and validate a model YAML file.

    Args:
        path: the model file.
        overrides: optional dotted-path overrides *inside the model*, bodies and couplings by
            name, e.g. ``{"couplings.drag_od.coefficient_nms_rad": 1.2e-3}``.

    Raises:
        ModelError: on any invalid content, naming the file and key.
    """
    from .overrides import apply_overrides  # local: overrides imports nothing from here

    raw = read_yaml(Path(path))
    if overrides:
        raw = apply_overrides(raw, overrides, file=path, prefix="")
    return model_from_dict(raw, file=str(path))


def model_from_dict(raw: object, file: str = "<dict>", log: list[Asked] | None = None) -> ModelDescription:
    """Validate a parsed model mapping (``file`` is only used in error messages; ``log`` receives
    every key read, see :class:`~transmission_sim.model.fields.Fields`)."""
    f = Fields(raw, file, "", log)
    name = f.string("name")
    description = str(f.get("description", "") or "")
    source = str(f.get("source", "") or "")

    bodies: list[Body] = []
    raw_bodies = f.sequence("bodies")
    if not raw_bodies:
        raise f.error("bodies", "at least one body is required")
    for i, rb in enumerate(raw_bodies):
        body = Body.from_fields(f.item("bodies", i, rb))
        if body.name == GROUND:
            raise ModelError(file, f"bodies[{i}].name", f"{GROUND!r} is reserved for the housing (do not declare it)")
        if body.name in (b.name for b in bodies):
            raise ModelError(file, f"bodies[{i}].name", f"duplicate body name {body.name!r}")
        bodies.append(body)
    body_names = tuple(b.name for b in bodies)

    couplings: list[Coupling] = []
    for i, rc in enumerate(f.sequence("couplings", [])):
        cf = f.item("couplings", i, rc)
        kind = cf.get("type")
        cls = ELEMENT_TYPES.get(kind) if isinstance(kind, str) else None
        if cls is None:
            raise cf.error("type", f"unknown element type {kind!r} (known types: {', '.join(sorted(ELEMENT_TYPES))})")
        el = cls.from_fields(cf, body_names)  # type: ignore[attr-defined]
        if el.name in (c.name for c in couplings):
            raise ModelError(file, f"couplings[{i}].name", f"duplicate coupling name {el.name!r}")
        if el.name in body_names:
            raise ModelError(file, f"couplings[{i}].name", f"coupling name {el.name!r} is also a body name")
        couplings.append(el)
    for i, key, what in support_problems(couplings):
        raise ModelError(file, f"couplings[{i}].{key}", what)
    geometry = _geometry(f, file, couplings, body_names)
    f.done()
    return ModelDescription(
        name=name,
        bodies=tuple(bodies),
        couplings=tuple(couplings),
        description=description,
        source=source,
        source_path=file,
        geometry=geometry,
    )


def _geometry(f: Fields, file: str, couplings: list[Coupling], body_names: tuple[str, ...]) -> Geometry | None:
    """``geometry:`` inline, or the name of a file next to the model file whose top key is ``geometry:``."""
    raw = f.get("geometry", None)
    meshes = {c.name: c for c in couplings if isinstance(c, GearMesh)}
    names = {"meshes": meshes, "body_names": body_names, "coupling_names": tuple(c.name for c in couplings)}
    if isinstance(raw, str):
        path = Path(raw) if Path(raw).is_absolute() or file.startswith("<") else Path(file).parent / raw
        if not path.is_file():
            raise f.error("geometry", f"geometry file {str(path)!r} does not exist")
        return load_geometry_file(path, list(meshes), **names)
    return load_geometry(raw, file, list(meshes), **names)
