"""The CPU budget of a realtime run: can this machine hold the scenario's exchange step?

Before ``run --realtime`` starts any node, :func:`check_realtime_budget` steps the scenario's
model offline (``Simulator.step`` and, with a housing FRF set, the housing estimator's step: the
work the integrator and the housing node do per step) and takes the 90th percentile of the CPU
time per step. When that exceeds ``BUDGET_SHARE`` of the period, the run is refused with one line
that names the measured cost and the smallest of a few longer exchange steps the machine could
hold (``--force`` runs anyway). The measure leaves out DDS (publishing, the other nodes), so it is
a lower bound of what a step costs in the node set: a scenario that passes can still overrun,
one that fails cannot be held.
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

import numpy as np

from transmission_sim.model import ModelError, build_simulator, compile_scenario, load_scenario
from transmission_sim.model.setup import build_housing

__all__ = ["BUDGET_SHARE", "check_realtime_budget", "step_cost_s"]

BUDGET_SHARE = 0.7
"""Largest share of the exchange step the integrator's own step may take in realtime."""
STEPS_MEASURED = 300
LONGER_STEPS = (2, 4, 5, 10, 20)
"""Multiples of the exchange step tried when it cannot be held."""


def step_cost_s(scenario: Any, n_steps: int = STEPS_MEASURED) -> float:
    """CPU time (s, this thread) of one exchange step of the model work, 90th percentile of
    ``n_steps`` steps after one warm-up step (JIT compile or cache load)."""
    model = compile_scenario(scenario)
    sim = build_simulator(scenario, model)
    housing = build_housing(scenario, model)
    dt = scenario.run.exchange_step_s
    costs = np.empty(n_steps)
    for k in range(n_steps + 1):
        t0 = time.thread_time()
        out = sim.step(scenario.engine_input(step=k, time_s=k * dt), None)
        if housing is not None and housing.bearing_map is None:
            housing.process(out.mesh_force_n, None)
        if k > 0:
            costs[k - 1] = time.thread_time() - t0
    return float(np.percentile(costs, 90))


def check_realtime_budget(path: Path, overrides: dict[str, Any]) -> float:
    """Raise ModelError (``run.exchange_step_s``, one line) when the scenario's step costs more
    than ``BUDGET_SHARE`` of its period; returns the measured cost (s) otherwise."""
    scenario = load_scenario(path, overrides=overrides)
    step = scenario.run.exchange_step_s
    cost = step_cost_s(scenario)
    if cost <= BUDGET_SHARE * step:
        return cost
    hint = "no exchange step up to 20x longer could be held either"
    for m in LONGER_STEPS:
        try:
            longer = load_scenario(path, overrides={**overrides, "run.exchange_step_s": step * m})
        except ModelError:  # not a whole number of substeps or output samples
            continue
        c = step_cost_s(longer, n_steps=100)
        if c <= BUDGET_SHARE * step * m:
            hint = f"run.exchange_step_s = {step * m * 1e3:g} ms could be held (step cost {c * 1e3:.3g} ms, {c / (step * m):.0%})"
            break
    raise ModelError(path, "run.exchange_step_s",
                     f"this machine cannot hold {step * 1e3:g} ms in realtime: the integrator's step costs "
                     f"{cost * 1e3:.3g} ms of CPU (p90 of {STEPS_MEASURED} steps, without DDS), {cost / step:.0%} of "
                     f"the period, more than {BUDGET_SHARE:.0%}; {hint}; --force runs anyway")
