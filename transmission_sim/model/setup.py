"""From a loaded scenario to a ready simulator: the one place that applies its run settings.

``compile_scenario`` compiles the scenario's model with its ``run.contact`` / ``run.sigma_1_m``
overrides; ``build_simulator`` makes the Simulator with its step settings, warms the JIT up
(so nothing compiles inside a timed or lockstep loop) and resets it to the scenario's initial
state. ``build_housing`` makes the scenario's housing estimator with the force columns its FRF
set reads (mesh forces and/or bearing components). The offline ``simulate``, the integrator and
housing nodes and ``validate`` all start here, which is what keeps a ROS run and an offline run of
the same scenario on the same numbers.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from .bearings import BearingMap, bearing_map_of
from .compile import CompiledModel, compile_model
from .housing import HousingError, HousingEstimator, force_columns, force_input_names, load_frf_set
from .simulator import Simulator

__all__ = ["HousingChannel", "build_housing", "build_simulator", "compile_scenario", "frf_reads"]


def compile_scenario(scenario: Any) -> CompiledModel:
    """The scenario's model compiled with its run-wide contact form and sigma_1."""
    return compile_model(scenario.model, contact=scenario.run.contact, sigma_1_m=scenario.run.sigma_1_m)


def build_simulator(scenario: Any, model: CompiledModel) -> Simulator:
    """A warmed-up Simulator of ``model`` with the scenario's steps, at its initial state."""
    run = scenario.run
    sim = Simulator(model, exchange_step_s=run.exchange_step_s, substep_s=run.substep_s,
                    output_rate_hz=run.output_rate_hz, engine_body=scenario.engine.body)
    sim.warm_up()
    sim.reset(scenario.initial_state(model))
    return sim


@dataclass(frozen=True, eq=False)
class HousingChannel:
    """A scenario's housing estimator and which force arrays it reads.

    ``needs_bearing_forces``: the FRF set reads ``<bearing>_x|y|z`` columns (then the model has a
    geometry and ``bearing_map`` is set); ``needs_mesh_forces``: it reads gear-mesh columns.
    """

    frf: Any  # FrfSet | FrfTable
    estimator: HousingEstimator
    bearing_map: BearingMap | None
    needs_mesh_forces: bool
    needs_bearing_forces: bool

    def process(self, mesh_force_n: np.ndarray, bearing_force_n: np.ndarray | None) -> np.ndarray:
        """Acceleration (samples, outputs) in m/s^2 of one step's mesh forces (samples, meshes) and
        bearing forces (samples, bearings, 3), N; ``bearing_force_n`` None for a model without geometry."""
        if bearing_force_n is None and self.bearing_map is not None:
            raise HousingError(self.frf.file, "forces", "bearing forces missing for a model with a geometry")
        return self.estimator.process(force_columns(mesh_force_n, bearing_force_n))


def frf_reads(frf: Any, mesh_names: tuple[str, ...]) -> tuple[bool, bool]:
    """(reads gear-mesh forces, reads bearing components) of an FRF set: its inputs that name a mesh
    of the model, and the others (``<bearing>_x|y|z``; :func:`build_housing` checks they exist)."""
    meshes = set(mesh_names)
    return any(i in meshes for i in frf.inputs), any(i not in meshes for i in frf.inputs)


def build_housing(scenario: Any, model: CompiledModel) -> HousingChannel | None:
    """The housing estimator of ``scenario`` (None without ``housing.frf``).

    Raises:
        HousingError: the FRF file is invalid, names a mesh or bearing the model lacks, or has a
            band the output rate cannot represent.
    """
    if scenario.housing.frf is None:
        return None
    frf = load_frf_set(scenario.housing.frf)
    bmap = bearing_map_of(model)
    names = force_input_names(model.mesh_names, bmap.bearing_names if bmap is not None else ())
    run = scenario.run
    est = HousingEstimator(frf, names, 1.0 / run.output_rate_hz, block_samples=run.samples_per_step)
    reads_mesh, reads_bearings = frf_reads(frf, model.mesh_names)
    return HousingChannel(frf, est, bmap, needs_mesh_forces=reads_mesh, needs_bearing_forces=reads_bearings)
