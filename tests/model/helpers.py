"""Small builders shared by the model tests (models as dicts, simulators, runs)."""

from __future__ import annotations

import numpy as np

from transmission_sim.model import EngineInput, Simulator, TcuInput, compile_model
from transmission_sim.model.schema import model_from_dict
from transmission_sim.model.signals import InitialState


def model(bodies: dict[str, float], couplings: list[dict], name: str = "t"):
    return model_from_dict(
        {"name": name, "bodies": [{"name": k, "inertia_kg_m2": v} for k, v in bodies.items()], "couplings": couplings},
        file="<test>",
    )


def simulator(m, *, exchange=1e-3, substep=1e-5, rate=None, engine="a", contact=None, sigma_1_m=None):
    cm = compile_model(m, contact=contact, sigma_1_m=sigma_1_m)
    rate = rate if rate is not None else 1.0 / exchange
    return cm, Simulator(cm, exchange, substep, rate, engine)


def no_engine() -> EngineInput:
    return EngineInput(0.0, [], [], [])


def run(sim, steps, engine=None, initial=None):
    """Run ``steps`` steps; returns the list of StepOutput."""
    if initial is not None:
        sim.reset(initial)
    engine = engine or no_engine()
    return [sim.step(engine, TcuInput()) for _ in range(steps)]


def state(angles, speeds) -> InitialState:
    return InitialState(np.asarray(angles, float), np.asarray(speeds, float))
