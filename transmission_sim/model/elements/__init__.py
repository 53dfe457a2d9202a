"""Driveline elements: one module per element type (dataclass, YAML keys, force law).

Each module's docstring gives the equation with paper and equation number, units and limits.
``ELEMENT_TYPES`` maps the YAML ``type`` of a coupling to its dataclass.
"""

from __future__ import annotations

from typing import Union

from .body import Body
from .clutch_damper import ClutchDamper
from .drag import Drag
from .gear_mesh import GearMesh, StiffnessHarmonic
from .load_torque import LoadTorque
from .relative_drag import RelativeDrag
from .shaft import Shaft
from .viscous_load import ViscousLoad

__all__ = [
    "ELEMENT_TYPES",
    "Body",
    "ClutchDamper",
    "Coupling",
    "Drag",
    "GearMesh",
    "LoadTorque",
    "RelativeDrag",
    "Shaft",
    "StiffnessHarmonic",
    "ViscousLoad",
]

Coupling = Union[Shaft, ClutchDamper, GearMesh, Drag, RelativeDrag, LoadTorque, ViscousLoad]

ELEMENT_TYPES: dict[str, type] = {
    cls.TYPE: cls for cls in (ClutchDamper, Shaft, GearMesh, Drag, RelativeDrag, LoadTorque, ViscousLoad)
}
