"""The FMI variables of a scenario's driveline FMU (issue 18): names, units, descriptions, starts.

Pure Python over a loaded scenario (no pythonfmu import), so the interface can be listed and
tested without building an FMU.

- **Inputs** (Real, discrete: one value per communication step, held over the step), the fields of
  the topics with their names and units: ``engine.mean_torque_nm`` and, per harmonic j of the
  scenario's engine (1-based), ``engine.order[j]``, ``engine.amplitude_nm[j]``,
  ``engine.phase_rad[j]`` (``/engine/excitation``); ``tcu.engine_torque_request_nm``,
  ``tcu.throttle``, ``tcu.brake_pressure_pa``, ``tcu.clutch_capacity_nm.<clutch>``,
  ``tcu.sleeve_position_m.<sleeve>`` (``/tcu/command``; clutches and sleeves those of the
  scenario's TCU). Starts: the scenario's own inputs of step 0.
- **Outputs** (Real, discrete): the values at the end of each step, ``angle_rad.<body>``,
  ``speed_rad_s.<body>``, ``coupling_torque_nm.<coupling>`` (``/driveline/state``), and the last
  mesh sample of the step ``mesh_force_n.<mesh>``, ``mesh_displacement_m.<mesh>``, and of the
  housing estimator ``housing_acceleration_m_s2.<channel>`` (``/housing/acceleration``).
- **Parameters** (Real, fixed): every number of a body or coupling entry of the scenario's model
  file, under its ``--set`` path ``model.bodies.<name>.<key>`` / ``model.couplings.<name>.<key>``,
  start = the file's value, unit from the key's suffix (the project's naming rule,
  :data:`transmission_sim.model.yaml_schema.UNIT_SUFFIXES`), description from the element type's
  docstring. A value set before initialization is applied as that override.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Final

__all__ = ["FMI_UNITS", "FmuVariable", "fmi_unit", "input_values", "scenario_variables"]

# our unit text -> (FMI unit name, exponents of kg, m, s, rad, factor): FMI 2 <BaseUnit>
FMI_UNITS: Final[dict[str, tuple[str, dict[str, int], float]]] = {
    "N m s/rad": ("N.m.s/rad", {"kg": 1, "m": 2, "s": -1, "rad": -1}, 1.0),
    "N m s^2": ("N.m.s2", {"kg": 1, "m": 2}, 1.0),
    "1/m": ("1/m", {"m": -1}, 1.0),
    "Pa s": ("Pa.s", {"kg": 1, "m": -1, "s": -1}, 1.0),
    "N m/rad": ("N.m/rad", {"kg": 1, "m": 2, "s": -2, "rad": -1}, 1.0),
    "N m/Pa": ("N.m/Pa", {"m": 3}, 1.0),
    "N s/m": ("N.s/m", {"kg": 1, "s": -1}, 1.0),
    "N/m": ("N/m", {"kg": 1, "s": -2}, 1.0),
    "kg m^2": ("kg.m2", {"kg": 1, "m": 2}, 1.0),
    "m^2/s": ("m2/s", {"m": 2, "s": -1}, 1.0),
    "rad/s": ("rad/s", {"s": -1, "rad": 1}, 1.0),
    "s/rad": ("s/rad", {"s": 1, "rad": -1}, 1.0),
    "m/s": ("m/s", {"m": 1, "s": -1}, 1.0),
    "m/s^2": ("m/s2", {"m": 1, "s": -2}, 1.0),
    "N m": ("N.m", {"kg": 1, "m": 2, "s": -2}, 1.0),
    "rpm": ("rev/min", {"s": -1, "rad": 1}, 2.0 * math.pi / 60.0),
    "rad": ("rad", {"rad": 1}, 1.0),
    "Hz": ("Hz", {"s": -1}, 1.0),
    "Pa": ("Pa", {"kg": 1, "m": -1, "s": -2}, 1.0),
    "kg": ("kg", {"kg": 1}, 1.0),
    "mm": ("mm", {"m": 1}, 1e-3),
    "m": ("m", {"m": 1}, 1.0),
    "s": ("s", {"s": 1}, 1.0),
    "N": ("N", {"kg": 1, "m": 1, "s": -2}, 1.0),
    "W": ("W", {"kg": 1, "m": 2, "s": -3}, 1.0),
    "K": ("K", {"K": 1}, 1.0),
    "degC": ("degC", {"K": 1}, 1.0),
}
"""FMI 2 unit names and their SI base-unit exponents (``<UnitDefinitions>``)."""


def fmi_unit(key: str) -> str | None:
    """The FMI unit of a key by its suffix (``stiffness_nm_rad`` -> ``N.m/rad``); None if unitless."""
    from transmission_sim.model.yaml_schema import UNIT_SUFFIXES

    for suffix, unit in UNIT_SUFFIXES:
        if key.endswith(suffix):
            return FMI_UNITS[unit][0] if unit in FMI_UNITS else None
    return None


@dataclass(frozen=True)
class FmuVariable:
    """One FMI scalar variable.

    Attributes:
        name: FMI name (structured naming, module docstring).
        causality: ``input``, ``output`` or ``parameter``.
        unit: FMI unit name, None for a dimensionless value.
        description: One line.
        start: Start value (inputs and parameters), None for outputs.
        source: Where its value lives: (group, index or key), e.g. ``("speed", 3)``.
    """

    name: str
    causality: str
    unit: str | None
    description: str
    start: float | None
    source: tuple[str, Any]


def _summary(kind: str) -> str:
    from transmission_sim.model.elements import ELEMENT_TYPES

    doc = (ELEMENT_TYPES[kind].__doc__ or "") if kind in ELEMENT_TYPES else ""
    return " ".join(doc.strip().split("\n\n")[0].split())[:120] if doc else kind


def _model_parameters(model_raw: dict[str, Any]) -> list[FmuVariable]:
    out = []
    for group in ("bodies", "couplings"):
        for entry in model_raw.get(group) or []:
            if not isinstance(entry, dict) or "name" not in entry:
                continue
            kind = str(entry.get("type", "body"))
            what = _summary(kind) if group == "couplings" else "body"
            for key, value in entry.items():
                if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(float(value)):
                    continue
                path = f"model.{group}.{entry['name']}.{key}"
                out.append(FmuVariable(path, "parameter", fmi_unit(key), f"{entry['name']} ({what}): {key}",
                                       float(value), ("override", path)))
    return out


def scenario_variables(scenario: Any, model: Any, model_raw: dict[str, Any], step0_engine: Any, step0_tcu: Any,
                       housing_channels: tuple[str, ...]) -> list[FmuVariable]:
    """Every variable of the FMU of ``scenario`` (module docstring), in value-reference order.

    Args:
        scenario: The loaded scenario; model: its CompiledModel; model_raw: its model file as read.
        step0_engine, step0_tcu: The scenario's inputs of step 0 (starts, harmonic count, names).
        housing_channels: The housing estimator's output channels (``()`` without ``housing.frf``).
    """
    v: list[FmuVariable] = [FmuVariable("engine.mean_torque_nm", "input", "N.m", "mean engine torque T_m (004 eq. 21)",
                                        step0_engine.mean_torque_nm, ("engine", "mean_torque_nm"))]
    for j in range(len(step0_engine.order)):
        for field, unit, what in (("order", None, "harmonic order per crank revolution"),
                                  ("amplitude_nm", "N.m", "harmonic amplitude T_pj"),
                                  ("phase_rad", "rad", "harmonic phase phi_j")):
            v.append(FmuVariable(f"engine.{field}[{j + 1}]", "input", unit, f"{what} (004 eq. 21), harmonic {j + 1}",
                                 float(getattr(step0_engine, field)[j]), ("engine_array", (field, j))))
    for field, unit, what in (("engine_torque_request_nm", "N.m", "engine torque request (NaN: the engine's own)"),
                              ("throttle", None, "throttle 0..1"), ("brake_pressure_pa", "Pa", "brake pressure")):
        v.append(FmuVariable(f"tcu.{field}", "input", unit, f"TCU {what}", float(getattr(step0_tcu, field)),
                             ("tcu", field)))
    for j, name in enumerate(step0_tcu.clutch_names):
        v.append(FmuVariable(f"tcu.clutch_capacity_nm.{name}", "input", "N.m", f"torque capacity of clutch {name}",
                             float(step0_tcu.clutch_capacity_nm[j]), ("clutch", j)))
    for j, name in enumerate(step0_tcu.sleeve_names):
        v.append(FmuVariable(f"tcu.sleeve_position_m.{name}", "input", "m", f"position of sleeve / fork {name}",
                             float(step0_tcu.sleeve_position_m[j]), ("sleeve", j)))
    for j, name in enumerate(model.body_names):
        v.append(FmuVariable(f"angle_rad.{name}", "output", "rad", f"angle of body {name}, end of step", None,
                             ("angle", j)))
        v.append(FmuVariable(f"speed_rad_s.{name}", "output", "rad/s", f"speed of body {name}, end of step", None,
                             ("speed", j)))
    for j, name in enumerate(model.coupling_names):
        v.append(FmuVariable(f"coupling_torque_nm.{name}", "output", "N.m",
                             f"transmitted torque of coupling {name}, end of step", None, ("torque", j)))
    for j, name in enumerate(model.mesh_names):
        v.append(FmuVariable(f"mesh_force_n.{name}", "output", "N",
                             f"force of mesh {name} along the line of action, last sample of the step", None,
                             ("mesh_force", j)))
        v.append(FmuVariable(f"mesh_displacement_m.{name}", "output", "m",
                             f"relative displacement of mesh {name}, last sample of the step", None,
                             ("mesh_displacement", j)))
    for j, name in enumerate(housing_channels):
        v.append(FmuVariable(f"housing_acceleration_m_s2.{name}", "output", "m/s2",
                             f"housing acceleration {name}, last sample of the step", None, ("housing", j)))
    return v + _model_parameters(model_raw)


def input_values(engine: Any, tcu: Any) -> dict[str, float]:
    """The FMU's input names -> values of one step's EngineInput and TcuInput (what an importer
    feeds the FMU to run the scenario's own inputs: tests/fmu, benchmarks/bench_fmu.py)."""
    v = {"engine.mean_torque_nm": float(engine.mean_torque_nm),
         "tcu.engine_torque_request_nm": float(tcu.engine_torque_request_nm),
         "tcu.throttle": float(tcu.throttle), "tcu.brake_pressure_pa": float(tcu.brake_pressure_pa)}
    for j in range(len(engine.order)):
        v |= {f"engine.order[{j + 1}]": float(engine.order[j]), f"engine.amplitude_nm[{j + 1}]": float(engine.amplitude_nm[j]),
              f"engine.phase_rad[{j + 1}]": float(engine.phase_rad[j])}
    v |= {f"tcu.clutch_capacity_nm.{c}": float(x) for c, x in zip(tcu.clutch_names, tcu.clutch_capacity_nm, strict=True)}
    v |= {f"tcu.sleeve_position_m.{c}": float(x) for c, x in zip(tcu.sleeve_names, tcu.sleeve_position_m, strict=True)}
    return v
