"""The FMU of a scenario (issue 18): FMPy, the importer users have, runs it with the scenario's own
inputs in its input table and gets every output equal to ``simulate``'s bag, bit for bit; FMPy's
validation finds nothing; units, starts and parameters come from the scenario's files.

The references are the bags of ``simulate`` (the offline run the nodes are checked against) and the
model YAML files as written; the FMU's variables are listed from FMPy's reading of its
modelDescription.xml, not from our own code.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from transmission_sim.bag import BagReader
from transmission_sim.bag.tcu_replay import tcu_schedule
from transmission_sim.fmu import build_fmu
from transmission_sim.fmu.variables import input_values
from transmission_sim.model import load_scenario
from transmission_sim.simulate import simulate

fmpy = pytest.importorskip("fmpy")
from fmpy import read_model_description, simulate_fmu  # noqa: E402
from fmpy.validation import validate_fmu  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
DEFAULT = ROOT / "config" / "scenarios" / "mt_rattle_3rd_vehicle_950rpm.yaml"
UPSHIFT = ROOT / "config" / "scenarios" / "dct_upshift_1_to_4.yaml"


def _input_table(scenario, names: list[str]) -> np.ndarray:
    """The scenario's inputs of every step, one row per step start t_k (held over the step)."""
    n, dt = scenario.run.n_steps, scenario.run.exchange_step_s
    command_at = tcu_schedule(scenario)
    rows = []
    for k in range(n):
        v = input_values(scenario.engine_input(k, k * dt), command_at(k, k * dt))
        rows.append(tuple([k * dt] + [v[name] for name in names]))
    return np.array(rows, dtype=[("time", np.float64)] + [(name, np.float64) for name in names])


def _bag_outputs(bag: Path) -> list[dict[str, float]]:
    """Per step, the FMU's output names -> the bag's values (state at the end of the step, the last
    mesh and housing sample of the step)."""
    with BagReader(bag) as reader:
        states = [m for _, _, m in reader.messages(["/driveline/state"])]
        housing = [m for _, _, m in reader.messages(["/housing/acceleration"])] if "/housing/acceleration" in reader.topics() else []
    out = []
    for k, m in enumerate(states):
        meshes = list(m.mesh_names)
        shape = (int(m.samples_per_step), len(meshes))
        row = {f"speed_rad_s.{b}": m.speed_rad_s[j] for j, b in enumerate(m.body_names)}
        row |= {f"angle_rad.{b}": m.angle_rad[j] for j, b in enumerate(m.body_names)}
        row |= {f"coupling_torque_nm.{c}": m.coupling_torque_nm[j] for j, c in enumerate(m.coupling_names)}
        force, disp = np.reshape(m.mesh_force_n, shape), np.reshape(m.mesh_displacement_m, shape)
        row |= {f"mesh_force_n.{x}": force[-1, j] for j, x in enumerate(meshes)}
        row |= {f"mesh_displacement_m.{x}": disp[-1, j] for j, x in enumerate(meshes)}
        if housing:
            h = housing[k]
            acc = np.reshape(h.acceleration_m_s2, (int(h.samples_per_step), len(h.channel_names)))
            row |= {f"housing_acceleration_m_s2.{c}": acc[-1, j] for j, c in enumerate(h.channel_names)}
        out.append(row)
    return out


def _fmpy_equals_simulate(scenario_path: Path, seconds: float, tmp: Path, start_values: dict | None = None,
                          fmi: int = 2) -> int:
    overrides = {"run.duration_s": seconds}
    fmu = build_fmu(scenario_path, tmp / "driveline.fmu", overrides, fmi_version=fmi)
    md = read_model_description(str(fmu))
    inputs = [v.name for v in md.modelVariables if v.causality == "input"]
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    bag_overrides = overrides | (start_values or {})
    scenario = load_scenario(scenario_path, overrides=bag_overrides)
    simulate(scenario, tmp / "bag", overrides=bag_overrides)
    dt = scenario.run.exchange_step_s
    result = simulate_fmu(str(fmu), start_time=0.0, stop_time=scenario.run.n_steps * dt, step_size=dt,
                          output_interval=dt, input=_input_table(scenario, inputs), output=outputs,
                          start_values=start_values or {}, fmi_type="CoSimulation")
    expected = _bag_outputs(tmp / "bag")
    assert len(result) == len(expected) + 1  # row 0: after initialization
    assert set(expected[0]) == set(outputs)
    for k, row in enumerate(expected):
        got = result[k + 1]
        assert got["time"] == pytest.approx((k + 1) * dt, abs=1e-9)
        different = {n: (got[n], ref) for n, ref in row.items() if not got[n] == ref}  # bit for bit
        assert not different, (k, list(different.items())[:3])
    return len(expected)


@pytest.mark.slow
@pytest.mark.parametrize("fmi", [2, 3])
def test_fmpy_runs_the_default_scenario_bit_for_bit_as_simulate(tmp_path, fmi):
    assert _fmpy_equals_simulate(DEFAULT, 0.3, tmp_path, fmi=fmi) == 300


@pytest.mark.slow
@pytest.mark.parametrize("fmi", [2, 3])
def test_fmpy_runs_the_dct_upshift_through_its_first_shift_bit_for_bit(tmp_path, fmi):
    # 1.2 s: the 2nd-gear preselection (0.13 s) and the K1 -> K2 cross-shift (0.69-0.93 s), the TCU
    # inputs changing every step of the shift
    assert _fmpy_equals_simulate(UPSHIFT, 1.2, tmp_path, fmi=fmi) == 1200


def _default_model() -> dict:
    scenario = yaml.safe_load(DEFAULT.read_text())
    return yaml.safe_load((DEFAULT.parent / scenario["model"]).resolve().read_text())


@pytest.mark.slow
def test_a_parameter_set_in_fmpy_is_the_same_run_as_that_override(tmp_path):
    stated = next(b for b in _default_model()["bodies"] if b["name"] == "unloaded")["inertia_kg_m2"]
    path = "model.bodies.unloaded.inertia_kg_m2"
    fmu = build_fmu(DEFAULT, tmp_path / "p.fmu", {"run.duration_s": 0.05})
    assert float(next(v for v in read_model_description(str(fmu)).modelVariables if v.name == path).start) == stated
    (tmp_path / "run").mkdir()
    assert _fmpy_equals_simulate(DEFAULT, 0.1, tmp_path / "run", {path: 1.3 * stated}) == 100


@pytest.mark.parametrize("fmi", [2, 3])
def test_the_model_description_passes_fmpys_validation_with_units_and_starts(tmp_path, fmi):
    fmu = build_fmu(DEFAULT, tmp_path / "d.fmu", {"run.duration_s": 0.05}, fmi_version=fmi)
    assert validate_fmu(str(fmu)) == []
    md = read_model_description(str(fmu))
    assert md.fmiVersion == f"{fmi}.0" and md.coSimulation.modelIdentifier == "TransmissionSim"
    assert "driveline" in md.description and md.author == "transmission_sim"
    assert md.coSimulation.canHandleVariableCommunicationStepSize is False
    assert float(md.defaultExperiment.stopTime) == 0.05 and float(md.defaultExperiment.stepSize) == 1e-3
    by_name = {v.name: v for v in md.modelVariables}
    model = _default_model()
    for body in model["bodies"]:  # every body: its speed out, its inertia a parameter with the file's value
        assert by_name[f"speed_rad_s.{body['name']}"].unit == "rad/s"
        p = by_name[f"model.bodies.{body['name']}.inertia_kg_m2"]
        assert p.causality == "parameter" and p.unit == "kg.m2" and float(p.start) == body["inertia_kg_m2"]
    for c in model["couplings"]:
        assert by_name[f"coupling_torque_nm.{c['name']}"].unit == "N.m"
        if c["type"] == "gear_mesh":
            assert by_name[f"mesh_displacement_m.{c['name']}"].unit == "m"
            assert float(by_name[f"model.couplings.{c['name']}.half_backlash_m"].start) == c["half_backlash_m"]
    units = {u.name: u for u in md.unitDefinitions}
    assert units["N.m"].baseUnit.kg == 1 and units["N.m"].baseUnit.m == 2 and units["N.m"].baseUnit.s == -2
    assert all(v.description for v in md.modelVariables)


def test_bad_requests_exit_2_and_write_nothing(tmp_path):
    def cli(*args: str) -> subprocess.CompletedProcess[str]:
        return subprocess.run([sys.executable, "-m", "transmission_sim.cli", "fmu", *args], capture_output=True,
                              text=True, cwd=ROOT)

    r = cli(str(DEFAULT), "--out", str(tmp_path / "a.fmu"), "--fmi", "4")
    assert r.returncode == 2 and "--fmi" in r.stderr and not (tmp_path / "a.fmu").exists()
    r = cli(str(DEFAULT), "--out", str(tmp_path / "a.fmu"), "--set", "model.bodies.nope.inertia_kg_m2=1")
    assert r.returncode == 2 and "nope" in r.stderr and not (tmp_path / "a.fmu").exists()
    (tmp_path / "b.fmu").write_text("mine")
    r = cli(str(DEFAULT), "--out", str(tmp_path / "b.fmu"))
    assert r.returncode == 2 and "already exists" in r.stderr and (tmp_path / "b.fmu").read_text() == "mine"


@pytest.mark.slow
@pytest.mark.parametrize("fmi", [2, 3])
def test_a_communication_step_other_than_the_exchange_step_is_refused(tmp_path, fmi):
    fmu = build_fmu(DEFAULT, tmp_path / "s.fmu", {"run.duration_s": 0.01}, fmi_version=fmi)
    messages = []
    with pytest.raises(Exception, match=f"fmi{fmi}DoStep"):
        simulate_fmu(str(fmu), start_time=0.0, stop_time=0.01, step_size=5e-4, output_interval=5e-4,
                     fmi_type="CoSimulation", debug_logging=True,
                     logger=lambda *args: messages.append(args[-1].decode() if isinstance(args[-1], bytes) else str(args[-1])))
    assert any("exchange step 0.001 s" in m for m in messages), messages[-3:]
