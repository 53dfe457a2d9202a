"""Driveline elements: one module per element type (dataclass, YAML keys, force law).

Each module's docstring gives the equation with paper and equation number, units and limits.
``ELEMENT_TYPES`` maps the YAML ``type`` of a coupling to its dataclass.
"""

from __future__ import annotations

from typing import Union

from .base import GROUND, Element, NlElement
from .body import Body
from .clutch_damper import ClutchDamper
from .drag import Drag
from .dual_mass_flywheel import DualMassFlywheel
from .engine_map import EngineMap
from .firing_torque import FiringTorque
from .friction_clutch import FrictionClutch
from .friction_damper import FrictionDamper
from .gear_mesh import GearMesh, StiffnessHarmonic
from .mesh_support import MeshSupport
from .idle_gear_drag import IdleGearDrag
from .load_torque import LoadTorque
from .planetary_set import PlanetarySet
from .relative_drag import RelativeDrag
from .shaft import Shaft
from .speed_controller import SpeedController
from .splined_hub import SplinedHub
from .synchronizer import Synchronizer
from .torsional_backlash import TorsionalBacklash
from .vehicle import RoadLoad, Tyre
from .viscous_load import ViscousLoad
from .wet_clutch_drag import WetClutchDrag

__all__ = [
    "COUPLING_TYPES",
    "ELEMENT_TYPES",
    "GROUND",
    "NL_TYPES",
    "Body",
    "ClutchDamper",
    "Coupling",
    "Drag",
    "Element",
    "FiringTorque",
    "FrictionClutch",
    "GearMesh",
    "MeshSupport",
    "LoadTorque",
    "NlElement",
    "PlanetarySet",
    "RelativeDrag",
    "Shaft",
    "StiffnessHarmonic",
    "Synchronizer",
    "TorsionalBacklash",
    "ViscousLoad",
]

# The registry. Every coupling type's class subclasses base.Element; compile, modes, initial state,
# kinematics and the stability estimate iterate model.couplings and call its hooks.
# Speed/angle couplings of the kernel's "nl" slot (base.NlElement, docs/shifting_elements.md):
# registering one is its line here; nl_dispatch builds the kernel dispatch from this tuple.
NL_TYPES: tuple[type[NlElement], ...] = (EngineMap, Tyre, RoadLoad, DualMassFlywheel, WetClutchDrag, IdleGearDrag,
                                         SpeedController, FrictionDamper, SplinedHub, FiringTorque)  # fmt: skip

Coupling = Union[
    Shaft,
    ClutchDamper,
    GearMesh,
    MeshSupport,
    Drag,
    RelativeDrag,
    LoadTorque,
    ViscousLoad,
    FrictionClutch,
    Synchronizer,
    TorsionalBacklash,
    PlanetarySet,
    NlElement,
]

COUPLING_TYPES: tuple[type[Element], ...] = (ClutchDamper, Shaft, GearMesh, MeshSupport, Drag, RelativeDrag, LoadTorque, ViscousLoad,
                                             FrictionClutch, Synchronizer, TorsionalBacklash, PlanetarySet, *NL_TYPES)  # fmt: skip

ELEMENT_TYPES: dict[str, type[Element]] = {cls.TYPE: cls for cls in COUPLING_TYPES}


def _check_registry() -> None:
    ids = [cls.KERNEL_ID for cls in NL_TYPES]
    if len(set(ids)) != len(ids):  # pragma: no cover - a registration mistake, caught at import
        raise ImportError(f"nl element KERNEL_IDs are not unique: {dict(zip((c.TYPE for c in NL_TYPES), ids))}")
    if len(ELEMENT_TYPES) != len(COUPLING_TYPES):  # pragma: no cover
        raise ImportError("two coupling types share one YAML type name")


_check_registry()
