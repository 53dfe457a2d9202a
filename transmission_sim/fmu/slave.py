"""The co-simulation slave inside a driveline FMU (pythonfmu ``Fmi2Slave``, FMI 2.0).

The FMU's resources hold this package's scenario files (``config/``) and ``fmu.json``::

    {"scenario": "config/scenarios/NAME.yaml", "overrides": {"run.duration_s": 3.0, ...}}

Life cycle (FMI 2.0 co-simulation):

- instantiate: the scenario is loaded from the resources and the variables are registered
  (:func:`transmission_sim.fmu.variables.scenario_variables`);
- exit initialization: parameters set away from their start values become overrides; the
  scenario is loaded again with them, and the simulator (``model.setup.build_simulator``: warmed
  up, at the scenario's initial state) and the housing estimator are built;
- ``doStep(t, h)``: h must be the scenario's exchange step (to 1e-9 relative), and t the start of
  the next step: one ``Simulator.step`` with the inputs held over it, then the outputs are those
  of the step's end (``simulate`` computes the same numbers; tests/fmu/test_fmu.py).

The importing machine needs a CPython 3.11 with this package installed (the slave imports
``transmission_sim``; pythonfmu's binary loads that interpreter).
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np
from pythonfmu import DefaultExperiment, Fmi2Causality, Fmi2Slave, Fmi2Variability, Real

from transmission_sim.fmu.variables import FMI_UNITS, FmuVariable, scenario_variables

__all__ = ["DrivelineSlave", "STEP_TOLERANCE"]

STEP_TOLERANCE = 1e-9
"""Relative tolerance of a communication step against the exchange step."""

_KEPT: list[Any] = []
"""One reference to the slave script module's dict per instance (see :func:`_keep_module_dict`)."""


def _keep_module_dict(cls: type) -> None:
    """Give back the reference pythonfmu 0.7.0 takes from the slave script module's dict.

    Its binary's ``findClass`` (pythonfmu-export ``PySlaveInstance``) gets the dict with
    ``PyModule_GetDict`` (a borrowed reference) and ends with ``Py_DECREF(pGlobals)``: every
    instantiation releases the module's dict once too often. Without this, after the first FMU run
    in a process the module held a freed dict (``<module '?'>``) and the next instantiation failed
    or crashed. The script (build.py) holds one extra reference to its dict; each instance adds the
    one its instantiation took, so FMPy can run FMUs one after another in one process
    (tests/fmu/test_fmu.py)."""
    import sys

    module = sys.modules.get(cls.__module__)
    if module is not None:
        _KEPT.append(vars(module))


class DrivelineSlave(Fmi2Slave):
    """A scenario's driveline as an FMI 2.0 co-simulation slave (module docstring)."""

    author = "transmission_sim"
    description = "transmission_sim driveline (torsional dynamics, gear rattle and clunk)"

    def __init__(self, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        _keep_module_dict(type(self))
        from transmission_sim.model import load_scenario
        from transmission_sim.model.scenario import model_tree_of
        from transmission_sim.model.setup import build_housing, compile_scenario

        spec = json.loads((Path(self.resources) / "fmu.json").read_text())
        self._scenario_path = Path(self.resources) / spec["scenario"]
        self._overrides: dict[str, Any] = dict(spec.get("overrides") or {})
        scenario = load_scenario(self._scenario_path, overrides=self._overrides or None)
        model = compile_scenario(scenario)
        housing = build_housing(scenario, model)
        channels = tuple(housing.estimator.output_names) if housing is not None else ()
        command_at = _command_source(scenario, model)
        self._vars = scenario_variables(scenario, model, model_tree_of(self._scenario_path, self._overrides or None),
                                        scenario.engine_input(0, 0.0), command_at(0, 0.0), channels)
        self._values = np.array([math.nan if v.start is None else v.start for v in self._vars])
        self._tcu0 = command_at(0, 0.0)
        self._n_harmonics = len(scenario.engine_input(0, 0.0).order)
        self._step_s = scenario.run.exchange_step_s
        self.default_experiment = DefaultExperiment(start_time=0.0, stop_time=scenario.run.duration_s,
                                                    step_size=self._step_s)
        self._sim: Any = None
        for i, v in enumerate(self._vars):
            causality = {"input": Fmi2Causality.input, "output": Fmi2Causality.output,
                         "parameter": Fmi2Causality.parameter}[v.causality]
            variability = Fmi2Variability.fixed if v.causality == "parameter" else Fmi2Variability.discrete
            self.register_variable(Real(v.name, causality=causality, variability=variability,
                                        description=v.description,
                                        getter=lambda i=i: float(self._values[i]),
                                        setter=None if v.causality == "output" else
                                        (lambda x, i=i: self._set(i, x))), nested=False)

    def _set(self, i: int, value: float) -> None:
        self._values[i] = float(value)

    # -- FMI ------------------------------------------------------------------------------------
    def exit_initialization_mode(self) -> None:
        from transmission_sim.model import load_scenario
        from transmission_sim.model.bearings import bearing_map_of
        from transmission_sim.model.setup import build_housing, build_simulator, compile_scenario

        overrides = dict(self._overrides)
        for i, v in enumerate(self._vars):
            if v.causality == "parameter" and self._values[i] != v.start:
                overrides[v.name] = float(self._values[i])
        scenario = load_scenario(self._scenario_path, overrides=overrides or None)
        self._model = compile_scenario(scenario)
        self._sim = build_simulator(scenario, self._model)
        self._housing = build_housing(scenario, self._model)
        self._bmap = (self._housing.bearing_map if self._housing is not None else bearing_map_of(self._model))
        self._index = {v.source: i for i, v in enumerate(self._vars)}
        n = self._model.n_bodies  # before the first step: the initial state; torques and samples NaN
        y = self._sim.state
        for j in range(n):
            self._values[self._index[("angle", j)]] = y[j]
            self._values[self._index[("speed", j)]] = y[n + j]

    def do_step(self, current_time: float, step_size: float) -> bool:
        from transmission_sim.model.bearings import step_bearing_forces
        from transmission_sim.model.signals import EngineInput, TcuInput

        if not math.isclose(step_size, self._step_s, rel_tol=STEP_TOLERANCE):  # fmi2Error, the message logged
            raise ValueError(f"communication step {step_size!r} s: this FMU steps by the scenario's exchange "
                             f"step {self._step_s!r} s")
        val, idx = self._values, self._index
        ex = EngineInput(mean_torque_nm=val[idx[("engine", "mean_torque_nm")]],
                         order=[val[idx[("engine_array", ("order", j))]] for j in range(self._n_harmonics)],
                         amplitude_nm=[val[idx[("engine_array", ("amplitude_nm", j))]] for j in range(self._n_harmonics)],
                         phase_rad=[val[idx[("engine_array", ("phase_rad", j))]] for j in range(self._n_harmonics)])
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
        return True

    # -- modelDescription -------------------------------------------------------------------------
    def to_xml(self, model_options: dict[str, str] | None = None) -> Any:
        """pythonfmu's modelDescription with the units of :mod:`.variables` and their definitions."""
        from xml.etree.ElementTree import Element, SubElement

        root = super().to_xml(model_options or {})
        units = {v.unit for v in self._vars if v.unit}
        defs = Element("UnitDefinitions")
        by_name = {name: (exps, factor) for name, exps, factor in FMI_UNITS.values()}
        for name in sorted(units):
            exps, factor = by_name[name]
            unit = SubElement(defs, "Unit", name=name)
            base = {k: str(e) for k, e in exps.items()}
            if factor != 1.0:
                base["factor"] = repr(factor)
            SubElement(unit, "BaseUnit", base)
        root.insert(list(root).index(root.find("CoSimulation")) + 1, defs)
        structure = root.find("ModelStructure")  # FMI 2.0 sec. 2.2.8: outputs computed at initialization
        initial = SubElement(structure, "InitialUnknowns")
        for i, v in enumerate(self._vars):
            if v.causality == "output":
                SubElement(initial, "Unknown", index=str(i + 1))
        by_var = {v.name: v for v in self._vars}
        for sv in root.find("ModelVariables"):
            v: FmuVariable = by_var[sv.get("name")]
            real = sv.find("Real")
            if v.unit:
                real.set("unit", v.unit)
            if real.get("start") == "nan":  # xs:double spells it NaN
                real.set("start", "NaN")
        return root


def _command_source(scenario: Any, model: Any) -> Any:
    """The scenario's TCU command of a step (the starts and the clutch / sleeve names): its
    schedule, or for a closed-loop TCU its first command."""
    from transmission_sim.bag.tcu_replay import tcu_schedule
    from transmission_sim.control.loop import closed_loop_tcu

    loop = closed_loop_tcu(scenario, model)
    return tcu_schedule(scenario) if loop is None else loop.command_at
