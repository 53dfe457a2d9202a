"""What a driveline FMU does, whatever the FMI version: the scenario, the variable values, the
initialization and one communication step (the pythonfmu slaves of :mod:`.slave` and
:mod:`.slave3` are thin adapters around :class:`DrivelineCore`).

The FMU's resources hold this package's scenario files (``config/``) and ``fmu.json``::

    {"scenario": "config/scenarios/NAME.yaml", "overrides": {"run.duration_s": 3.0, ...}}

- instantiate: the scenario is loaded from the resources and the variables are listed
  (:func:`transmission_sim.fmu.variables.scenario_variables`);
- exit initialization: parameters set away from their start values become overrides; the
  scenario is loaded again with them, and the simulator (``model.setup.build_simulator``: warmed
  up, at the scenario's initial state) and the housing estimator are built;
- ``step(h)``: h must be the scenario's exchange step (to 1e-9 relative): one ``Simulator.step``
  with the inputs held over it; the outputs are then those of the step's end (``simulate``
  computes the same numbers: tests/fmu/test_fmu.py).
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path
from typing import Any

import numpy as np

from transmission_sim.fmu.variables import FMI_UNITS, FmuVariable, scenario_variables

__all__ = ["DESCRIPTION", "STEP_TOLERANCE", "DrivelineCore", "SlaveMixin", "keep_module_dict", "unit_definitions"]

STEP_TOLERANCE = 1e-9
"""Relative tolerance of a communication step against the exchange step."""
DESCRIPTION = "transmission_sim driveline (torsional dynamics, gear rattle and clunk)"

_KEPT: list[Any] = []
"""One reference to the slave script module's dict per instance (see :func:`keep_module_dict`)."""


def keep_module_dict(cls: type) -> None:
    """Give back the reference pythonfmu takes from the slave script module's dict.

    Its binary's ``findClass`` (pythonfmu-export ``PySlaveInstance``, 0.7.0; pythonfmu3 0.3.4 has
    the same code) gets the dict with ``PyModule_GetDict`` (a borrowed reference) and ends with
    ``Py_DECREF(pGlobals)``: every instantiation releases the module's dict once too often.
    Without this, after the first FMU run in a process the module held a freed dict
    (``<module '?'>``) and the next instantiation failed or crashed. The script (build.py) holds
    one extra reference to its dict; each instance adds the one its instantiation took, so FMPy
    can run FMUs one after another in one process (tests/fmu/test_fmu.py)."""
    module = sys.modules.get(cls.__module__)
    if module is not None:
        _KEPT.append(vars(module))


def unit_definitions(variables: list[FmuVariable], extra: tuple[str, ...] = ()) -> list[tuple[str, dict[str, int], float]]:
    """(FMI unit name, SI base-unit exponents, factor) of every unit the variables use (and of the
    ``extra`` unit names), by name."""
    used = {v.unit for v in variables if v.unit} | set(extra)
    return sorted((u for u in FMI_UNITS.values() if u[0] in used), key=lambda u: u[0])


class DrivelineCore:
    """The scenario, the values of every variable (by index) and the stepping (module docstring)."""

    def __init__(self, resources: str | Path) -> None:
        from transmission_sim.model import load_scenario
        from transmission_sim.model.scenario import model_tree_of
        from transmission_sim.model.setup import build_housing, compile_scenario

        spec = json.loads((Path(resources) / "fmu.json").read_text())
        self.scenario_path = Path(resources) / spec["scenario"]
        self.overrides: dict[str, Any] = dict(spec.get("overrides") or {})
        scenario = load_scenario(self.scenario_path, overrides=self.overrides or None)
        model = compile_scenario(scenario)
        housing = build_housing(scenario, model)
        channels = tuple(housing.estimator.output_names) if housing is not None else ()
        command_at = _command_source(scenario, model)
        self.variables = scenario_variables(scenario, model, model_tree_of(self.scenario_path, self.overrides or None),
                                            scenario.engine_input(0, 0.0), command_at(0, 0.0), channels)
        self.values = np.array([math.nan if v.start is None else v.start for v in self.variables])
        self.duration_s = scenario.run.duration_s
        self.step_s = scenario.run.exchange_step_s
        self._tcu0 = command_at(0, 0.0)
        self._n_harmonics = len(scenario.engine_input(0, 0.0).order)
        self._index = {v.source: i for i, v in enumerate(self.variables)}
        self._sim: Any = None

    def set(self, i: int, value: float) -> None:
        self.values[i] = float(value)

    def initialize(self) -> None:
        """Exit initialization: parameters -> overrides, the simulator and housing estimator built."""
        from transmission_sim.model import load_scenario
        from transmission_sim.model.bearings import bearing_map_of
        from transmission_sim.model.setup import build_housing, build_simulator, compile_scenario

        overrides = dict(self.overrides)
        for i, v in enumerate(self.variables):
            if v.causality == "parameter" and self.values[i] != v.start:
                overrides[v.name] = float(self.values[i])
        scenario = load_scenario(self.scenario_path, overrides=overrides or None)
        self._model = compile_scenario(scenario)
        self._sim = build_simulator(scenario, self._model)
        self._housing = build_housing(scenario, self._model)
        self._bmap = self._housing.bearing_map if self._housing is not None else bearing_map_of(self._model)
        n = self._model.n_bodies  # before the first step: the initial state; torques and samples NaN
        y = self._sim.state
        for j in range(n):
            self.values[self._index[("angle", j)]] = y[j]
            self.values[self._index[("speed", j)]] = y[n + j]

    def step(self, step_size: float) -> None:
        """One communication step of ``step_size`` s (module docstring).

        Raises:
            ValueError: ``step_size`` is not the exchange step (the slave reports an error status).
        """
        from transmission_sim.model.bearings import step_bearing_forces
        from transmission_sim.model.signals import EngineInput, TcuInput

        if not math.isclose(step_size, self.step_s, rel_tol=STEP_TOLERANCE):
            raise ValueError(f"communication step {step_size!r} s: this FMU steps by the scenario's exchange "
                             f"step {self.step_s!r} s")
        val, idx, nh = self.values, self._index, self._n_harmonics
        ex = EngineInput(mean_torque_nm=val[idx[("engine", "mean_torque_nm")]],
                         order=[val[idx[("engine_array", ("order", j))]] for j in range(nh)],
                         amplitude_nm=[val[idx[("engine_array", ("amplitude_nm", j))]] for j in range(nh)],
                         phase_rad=[val[idx[("engine_array", ("phase_rad", j))]] for j in range(nh)])
        t0 = self._tcu0
        cmd = TcuInput(engine_torque_request_nm=val[idx[("tcu", "engine_torque_request_nm")]],
                       throttle=val[idx[("tcu", "throttle")]], brake_pressure_pa=val[idx[("tcu", "brake_pressure_pa")]],
                       clutch_names=t0.clutch_names,
                       clutch_capacity_nm=[val[idx[("clutch", j)]] for j in range(len(t0.clutch_names))],
                       sleeve_names=t0.sleeve_names,
                       sleeve_position_m=[val[idx[("sleeve", j)]] for j in range(len(t0.sleeve_names))])
        out = self._sim.step(ex, cmd)
        for group, array in (("angle", out.angle_rad), ("speed", out.speed_rad_s), ("torque", out.coupling_torque_nm),
                             ("mesh_force", out.mesh_force_n[-1]), ("mesh_displacement", out.mesh_displacement_m[-1])):
            for j, x in enumerate(array):
                val[idx[(group, j)]] = x
        if self._housing is not None:
            forces = step_bearing_forces(self._bmap, self._model.coupling_names, out) if self._bmap is not None else None
            acc = self._housing.process(out.mesh_force_n, forces)
            for j, x in enumerate(acc[-1]):
                val[idx[("housing", j)]] = x


class SlaveMixin:
    """What the FMI 2 and FMI 3 slaves share: the core, the default experiment, initialization."""

    author = "transmission_sim"
    description = DESCRIPTION
    core: DrivelineCore
    resources: str

    def start_core(self, default_experiment: Any) -> DrivelineCore:
        """Build the core from the FMU's resources; ``default_experiment`` is the library's class."""
        keep_module_dict(type(self))
        self.author, self.description = SlaveMixin.author, SlaveMixin.description  # pythonfmu3 reads the instance's
        self.core = DrivelineCore(self.resources)
        self.default_experiment = default_experiment(start_time=0.0, stop_time=self.core.duration_s,
                                                     step_size=self.core.step_s)
        return self.core

    def exit_initialization_mode(self) -> None:
        self.core.initialize()


def _command_source(scenario: Any, model: Any) -> Any:
    """The scenario's TCU command of a step (the starts and the clutch / sleeve names): its
    schedule, or for a closed-loop TCU its first command."""
    from transmission_sim.bag.tcu_replay import tcu_schedule
    from transmission_sim.control.loop import closed_loop_tcu

    loop = closed_loop_tcu(scenario, model)
    return tcu_schedule(scenario) if loop is None else loop.command_at
