"""Bad input: one clear line naming the file and the key, exit code 2, nothing written.

The broken files are made from the shipped model by changing one thing each; the expectations
(which key must be named) follow from the change, not from the program's output.
"""

import subprocess
import sys
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[2]
MODEL = ROOT / "config" / "models" / "mt_3rd_overdrive.yaml"
SCENARIO = ROOT / "config" / "scenarios" / "mt_rattle_3rd_overdrive.yaml"


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "transmission_sim.cli", *args],
                          capture_output=True, text=True, timeout=120)


def _broken_scenario(tmp_path, edit):
    model = yaml.safe_load(MODEL.read_text())
    edit(model)
    model_path = tmp_path / "broken_model.yaml"
    model_path.write_text(yaml.safe_dump(model, sort_keys=False))
    scenario = yaml.safe_load(SCENARIO.read_text())
    scenario["model"] = str(model_path)
    scenario["housing"]["frf"] = str(ROOT / "config" / "frf" / "synthetic_mt_housing.yaml")
    path = tmp_path / "broken_scenario.yaml"
    path.write_text(yaml.safe_dump(scenario, sort_keys=False))
    return path, model_path


def _coupling(model, name):
    return next(c for c in model["couplings"] if c["name"] == name)


CASES = {
    "negative inertia": (lambda m: m["bodies"][1].update(inertia_kg_m2=-0.004), "inertia_kg_m2"),
    "unknown element type": (lambda m: _coupling(m, "input_shaft").update(type="hydraulic_shaft"), "type"),
    "mesh to a missing body": (lambda m: _coupling(m, "headset").update(body_b="countershaft"), "body_b"),
    "missing required key": (lambda m: _coupling(m, "gear_3rd").pop("stiffness_n_m"), "stiffness_n_m"),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_validate_names_file_and_key(tmp_path, case):
    edit, key = CASES[case]
    scenario, model = _broken_scenario(tmp_path, edit)
    result = _cli("validate", str(scenario))
    assert result.returncode == 2, result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    assert str(model) in lines[0] or model.name in lines[0]
    assert key in lines[0]


@pytest.mark.parametrize("case", sorted(CASES))
def test_simulate_on_bad_input_writes_nothing(tmp_path, case):
    edit, _ = CASES[case]
    scenario, _ = _broken_scenario(tmp_path, edit)
    result = _cli("simulate", str(scenario), "--out", str(tmp_path / "bag"))
    assert result.returncode == 2
    assert not (tmp_path / "bag").exists()


def test_existing_output_is_refused(tmp_path):
    (tmp_path / "bag").mkdir()
    result = _cli("simulate", str(SCENARIO), "--out", str(tmp_path / "bag"), "--duration", "0.01")
    assert result.returncode == 2
    assert "already exists" in result.stderr
    assert list((tmp_path / "bag").iterdir()) == []


def test_unknown_override_path_is_named(tmp_path):
    result = _cli("validate", str(SCENARIO), "--set", "model.couplings.no_such_coupling.stiffness_nm_rad=1")
    assert result.returncode == 2
    assert "no_such_coupling" in result.stderr


def test_missing_scenario_file(tmp_path):
    result = _cli("validate", str(tmp_path / "nope.yaml"))
    assert result.returncode == 2
    assert "nope.yaml" in result.stderr
