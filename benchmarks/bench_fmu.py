"""Benchmark ``fmu``: the cost of one FMU communication step against ``Simulator.step`` (issue 18).

For the default scenario and ``dct_upshift_1_to_4`` (2 s each, 0.5 s with ``--quick``), back to back:

- **Simulator.step + housing**: the scenario's own inputs computed ahead, one ``Simulator.step`` and
  the housing estimator per exchange step (what the FMU runs inside a step), best of two;
- **FMU step**: the FMU of the scenario (``transmission-sim fmu``, ``--fmi 2`` and ``--fmi 3``) in
  FMPy's FMI binding (``fmpy.fmi2.FMU2Slave`` / ``fmpy.fmi3.FMU3Slave``), per step the setter of
  every input, ``doStep`` and the getter of every output, as an importing tool drives it; best of
  two.

The ratio FMU / Simulator.step is the FMI overhead (pythonfmu's wrapper calls into Python per
variable). No floor: issue 18 asks for the figure.
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

from common import ROOT, BenchResult, Row

SCENARIOS = (("mt_rattle_3rd_vehicle_950rpm", 2.0), ("dct_upshift_1_to_4", 2.0))


def _inputs(scn):
    from transmission_sim.bag.tcu_replay import tcu_schedule

    n, dt = scn.run.n_steps, scn.run.exchange_step_s
    command_at = tcu_schedule(scn)
    return [scn.engine_input(k, k * dt) for k in range(n)], [command_at(k, k * dt) for k in range(n)]


def simulator_step_s(scn) -> float:
    """Wall time per step of Simulator.step plus the housing estimator (s)."""
    from transmission_sim.model import build_simulator, compile_scenario
    from transmission_sim.model.bearings import step_bearing_forces
    from transmission_sim.model.setup import build_housing

    cm = compile_scenario(scn)
    sim = build_simulator(scn, cm)
    housing = build_housing(scn, cm)
    engines, commands = _inputs(scn)
    t0 = time.perf_counter()
    for k in range(scn.run.n_steps):
        out = sim.step(engines[k], commands[k])
        if housing is not None:
            forces = step_bearing_forces(housing.bearing_map, cm.coupling_names, out) if housing.bearing_map else None
            housing.process(out.mesh_force_n, forces)
    return (time.perf_counter() - t0) / scn.run.n_steps


def fmu_step_s(scn, fmu: Path, fmi: int) -> float:
    """Wall time per communication step of the FMU in FMPy's FMI 2 / FMI 3 binding (s)."""
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave
    from fmpy.fmi3 import FMU3Slave

    from transmission_sim.fmu.variables import input_values

    md = read_model_description(str(fmu))
    d = extract(str(fmu))
    inputs = [v for v in md.modelVariables if v.causality == "input"]
    outputs = [v.valueReference for v in md.modelVariables if v.causality == "output"]
    cls = FMU2Slave if fmi == 2 else FMU3Slave
    slave = cls(guid=md.guid, unzipDirectory=d, modelIdentifier=md.coSimulation.modelIdentifier, instanceName="bench")
    slave.instantiate()
    if fmi == 2:
        slave.setupExperiment(startTime=0.0)
        slave.enterInitializationMode()
        set_values, get_values = slave.setReal, slave.getReal
    else:
        slave.enterInitializationMode(startTime=0.0)
        set_values, get_values = slave.setFloat64, slave.getFloat64
    slave.exitInitializationMode()
    engines, commands = _inputs(scn)
    dt = scn.run.exchange_step_s
    vrs = [v.valueReference for v in inputs]
    rows = []
    for k in range(scn.run.n_steps):
        v = input_values(engines[k], commands[k])
        rows.append([float(v[i.name]) for i in inputs])
    t0 = time.perf_counter()
    for k in range(scn.run.n_steps):
        set_values(vrs, rows[k])
        slave.doStep(currentCommunicationPoint=k * dt, communicationStepSize=dt)
        get_values(outputs)
    wall = time.perf_counter() - t0
    slave.terminate()
    slave.freeInstance()
    return wall / scn.run.n_steps


def run(quick: bool) -> BenchResult:
    from transmission_sim.fmu import build_fmu
    from transmission_sim.model import load_scenario

    res = BenchResult(data={"scenarios": []})
    for name, seconds in SCENARIOS:
        seconds = 0.5 if quick else seconds
        path = ROOT / "config" / "scenarios" / f"{name}.yaml"
        overrides = {"run.duration_s": seconds}
        scn = load_scenario(path, overrides=overrides)
        sim = min(simulator_step_s(scn) for _ in range(2))
        d = {"scenario": name, "duration_s": seconds, "simulator_step_ms": sim * 1e3}
        res.rows.append(Row(f"fmu {name}: Simulator.step + housing per step", sim * 1e3, "ms"))
        for fmi in (2, 3):
            with tempfile.TemporaryDirectory(prefix="tsim_bench_fmu_") as tmp:
                fmu = build_fmu(path, Path(tmp) / "d.fmu", overrides, fmi_version=fmi)
                fmu_s = min(fmu_step_s(scn, fmu, fmi) for _ in range(2))
            d[f"fmi{fmi}_step_ms"] = fmu_s * 1e3
            d[f"fmi{fmi}_over_simulator"] = fmu_s / sim
            res.rows += [Row(f"fmu {name}: FMI {fmi} communication step (set, doStep, get)", fmu_s * 1e3, "ms"),
                         Row(f"fmu {name}: FMI {fmi} step / Simulator.step", fmu_s / sim, "-")]
        res.data["scenarios"].append(d)
    return res
