"""Pure driveline numerics for transmission_sim: model schema, compiled kernels, stepper, modes.

No ROS import anywhere in this package. Layers: YAML -> frozen dataclasses (``schema``,
``elements``, ``scenario``) -> flat arrays (``compile``) -> numba kernels (``kernel``) stepped by
:class:`Simulator`; ``modal`` linearises, ``initial`` finds the mean operating state.
See docs/internal_api.md for the contract and the sign convention.
"""

from __future__ import annotations

from .compile import CompiledModel, compile_model
from .errors import ModelError
from .modal import Modes, modal_analysis
from .scenario import load_scenario
from .schema import load_model
from .setup import build_simulator, compile_scenario
from .signals import EngineInput, StepOutput, TcuInput
from .simulator import Simulator

__all__ = [
    "CompiledModel",
    "EngineInput",
    "ModelError",
    "Modes",
    "Simulator",
    "StepOutput",
    "TcuInput",
    "build_simulator",
    "compile_model",
    "compile_scenario",
    "load_model",
    "load_scenario",
    "modal_analysis",
]
