"""From a loaded scenario to a ready simulator: the one place that applies its run settings.

``compile_scenario`` compiles the scenario's model with its ``run.contact`` / ``run.sigma_1_m``
overrides; ``build_simulator`` makes the Simulator with its step settings, warms the JIT up
(so nothing compiles inside a timed or lockstep loop) and resets it to the scenario's initial
state. The offline ``simulate``, the integrator node and ``validate`` all start here, which is
what keeps a ROS run and an offline run of the same scenario on the same numbers.
"""

from __future__ import annotations

from typing import Any

from .compile import CompiledModel, compile_model
from .simulator import Simulator

__all__ = ["build_simulator", "compile_scenario"]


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
