"""The FMI 3.0 co-simulation slave inside a driveline FMU (pythonfmu3 0.3.4 ``Fmi3Slave``), an
adapter around :class:`transmission_sim.fmu.core.DrivelineCore` (``--fmi 3``).

The importing machine needs a CPython 3.11 with this package installed.
"""

from __future__ import annotations

from typing import Any

from pythonfmu3 import DefaultExperiment, Fmi3Causality, Fmi3Slave, Fmi3Variability, Float64, Unit

from transmission_sim.fmu.core import SlaveMixin, unit_definitions

__all__ = ["DrivelineSlave3"]

_CAUSALITY = {"input": Fmi3Causality.input, "output": Fmi3Causality.output, "parameter": Fmi3Causality.parameter}


class DrivelineSlave3(SlaveMixin, Fmi3Slave):
    """A scenario's driveline as an FMI 3.0 co-simulation slave."""

    def __init__(self, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        core = self.start_core(DefaultExperiment)
        self.register_units([Unit(name, factor=factor, **exps) for name, exps, factor in unit_definitions(core.variables, ("s",))])
        self.register_variable(Float64("time", causality=Fmi3Causality.independent,
                                       variability=Fmi3Variability.continuous, description="simulation time (s)",
                                       getter=lambda: self._time, unit="s"), nested=False)
        self._time = 0.0
        for i, v in enumerate(core.variables):
            variability = Fmi3Variability.fixed if v.causality == "parameter" else Fmi3Variability.discrete
            self.register_variable(Float64(v.name, causality=_CAUSALITY[v.causality], variability=variability,
                                           description=v.description, unit=v.unit,
                                           getter=lambda i=i: float(core.values[i]),
                                           setter=None if v.causality == "output" else (lambda x, i=i: core.set(i, x))),
                                   nested=False)

    def do_step(self, current_time: float, step_size: float) -> bool:
        self.core.step(step_size)  # a wrong step raises: fmi3Error with the message logged
        self._time = current_time + step_size
        return True

    def to_xml(self, model_options: dict[str, str] | None = None) -> Any:
        """pythonfmu3's modelDescription with ``NaN`` spelled as xs:double spells it."""
        root = super().to_xml(model_options or {})
        for sv in root.find("ModelVariables"):
            if sv.get("start") == "nan":
                sv.set("start", "NaN")
        return root
