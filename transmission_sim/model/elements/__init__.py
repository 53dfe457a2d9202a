"""Driveline elements: one module per element type (dataclass, YAML keys, force law).

Each module's docstring gives the equation with paper and equation number, units and limits.
``ELEMENT_TYPES`` maps the YAML ``type`` of a coupling to its dataclass.
"""

from __future__ import annotations

from typing import Union

from .base import GROUND
from .body import Body
from .clutch_damper import ClutchDamper
from .drag import Drag
from .dual_mass_flywheel import DualMassFlywheel
from .engine_map import EngineMap
from .friction_clutch import FrictionClutch
from .friction_damper import FrictionDamper
from .gear_mesh import GearMesh, StiffnessHarmonic
from .idle_gear_drag import IdleGearDrag
from .load_torque import LoadTorque
from .planetary_set import PlanetarySet
from .relative_drag import RelativeDrag
from .shaft import Shaft
from .speed_controller import SpeedController
from .synchronizer import Synchronizer
from .torsional_backlash import TorsionalBacklash
from .vehicle import RoadLoad, Tyre
from .viscous_load import ViscousLoad
from .wet_clutch_drag import WetClutchDrag

__all__ = [
    "ELEMENT_TYPES",
    "GROUND",
    "NL_TYPES",
    "Body",
    "ClutchDamper",
    "Coupling",
    "Drag",
    "FrictionClutch",
    "GearMesh",
    "LoadTorque",
    "PlanetarySet",
    "RelativeDrag",
    "Shaft",
    "StiffnessHarmonic",
    "Synchronizer",
    "TorsionalBacklash",
    "ViscousLoad",
]

# Speed/angle couplings of the kernel's "nl" slot (docs/shifting_elements.md): each class has
# TYPE, KERNEL_ID, body_a, body_b (may be "ground"), kernel_row(), and its torque law is one
# branch of nl_dispatch.nl_torque. Add one class here and one branch there.
NL_TYPES: tuple[type, ...] = (EngineMap, Tyre, RoadLoad, DualMassFlywheel, WetClutchDrag, IdleGearDrag, SpeedController,
                              FrictionDamper)  # fmt: skip

Coupling = Union[
    Shaft,
    ClutchDamper,
    GearMesh,
    Drag,
    RelativeDrag,
    LoadTorque,
    ViscousLoad,
    FrictionClutch,
    Synchronizer,
    TorsionalBacklash,
    PlanetarySet,
]

ELEMENT_TYPES: dict[str, type] = {
    cls.TYPE: cls
    for cls in (
        ClutchDamper,
        Shaft,
        GearMesh,
        Drag,
        RelativeDrag,
        LoadTorque,
        ViscousLoad,
        FrictionClutch,
        Synchronizer,
        TorsionalBacklash,
        PlanetarySet,
        *NL_TYPES,
    )
}
