"""The FMI 2.0 co-simulation slave inside a driveline FMU (pythonfmu 0.7.0 ``Fmi2Slave``), an
adapter around :class:`transmission_sim.fmu.core.DrivelineCore`.

The importing machine needs a CPython 3.11 with this package installed (the slave imports
``transmission_sim``; pythonfmu's binary loads that interpreter).
"""

from __future__ import annotations

from typing import Any

from pythonfmu import DefaultExperiment, Fmi2Causality, Fmi2Slave, Fmi2Variability, Real

from transmission_sim.fmu.core import SlaveMixin, unit_definitions

__all__ = ["DrivelineSlave"]

_CAUSALITY = {"input": Fmi2Causality.input, "output": Fmi2Causality.output, "parameter": Fmi2Causality.parameter}


class DrivelineSlave(SlaveMixin, Fmi2Slave):
    """A scenario's driveline as an FMI 2.0 co-simulation slave."""

    def __init__(self, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        core = self.start_core(DefaultExperiment)
        for i, v in enumerate(core.variables):
            variability = Fmi2Variability.fixed if v.causality == "parameter" else Fmi2Variability.discrete
            self.register_variable(Real(v.name, causality=_CAUSALITY[v.causality], variability=variability,
                                        description=v.description, getter=lambda i=i: float(core.values[i]),
                                        setter=None if v.causality == "output" else (lambda x, i=i: core.set(i, x))),
                                   nested=False)

    def do_step(self, current_time: float, step_size: float) -> bool:
        self.core.step(step_size)  # a wrong step raises: fmi2Error with the message logged
        return True

    def to_xml(self, model_options: dict[str, str] | None = None) -> Any:
        """pythonfmu's modelDescription with units (``<UnitDefinitions>``), the output initial
        unknowns (FMI 2.0 sec. 2.2.8) and ``NaN`` spelled as xs:double spells it."""
        from xml.etree.ElementTree import Element, SubElement

        root = super().to_xml(model_options or {})
        defs = Element("UnitDefinitions")
        for name, exps, factor in unit_definitions(self.core.variables):
            unit = SubElement(defs, "Unit", name=name)
            base = {k: str(e) for k, e in exps.items()} | ({"factor": repr(factor)} if factor != 1.0 else {})
            SubElement(unit, "BaseUnit", base)
        root.insert(list(root).index(root.find("CoSimulation")) + 1, defs)
        initial = SubElement(root.find("ModelStructure"), "InitialUnknowns")
        for i, v in enumerate(self.core.variables):
            if v.causality == "output":
                SubElement(initial, "Unknown", index=str(i + 1))
        by_var = {v.name: v for v in self.core.variables}
        for sv in root.find("ModelVariables"):
            real = sv.find("Real")
            if by_var[sv.get("name")].unit:
                real.set("unit", by_var[sv.get("name")].unit)
            if real.get("start") == "nan":
                real.set("start", "NaN")
        return root
