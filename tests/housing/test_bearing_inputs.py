"""FRF sets on bearing force components (000's method): names, errors, and the DCT bag round trip.

The round trip recomputes the housing acceleration of a ``simulate`` bag offline, from the bag's
own /driveline/bearing_forces through the one-shot FFT convolution (``housing_acceleration``), and
compares it with the streamed /housing/acceleration of the same bag.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from transmission_sim.bag import BagReader
from transmission_sim.model import compile_scenario, load_scenario
from transmission_sim.model.housing import (HousingError, force_columns, force_input_names, housing_acceleration,
                                            load_frf_set)
from transmission_sim.model.setup import build_housing
from transmission_sim.simulate import simulate

ROOT = Path(__file__).resolve().parents[2]
UPSHIFT = ROOT / "config" / "scenarios" / "dct_upshift_1_to_4.yaml"
DCT_FRF = ROOT / "config" / "frf" / "synthetic_dct_housing.yaml"
BEARINGS = ("A_ps", "B_ps", "C_ss", "D_ss", "E_si", "F_si", "G_diff", "H_diff")  # dct_7speed_geometry.yaml


def test_names_and_columns_follow_the_bearing_forces_layout() -> None:
    names = force_input_names(["m1", "m2"], ["A", "B"])
    assert names == ("m1", "m2", "A_x", "A_y", "A_z", "B_x", "B_y", "B_z")
    mesh = np.array([[1.0, 2.0], [3.0, 4.0]])
    bearing = np.arange(12.0).reshape(2, 2, 3)  # [sample][bearing][xyz]
    cols = force_columns(mesh, bearing)
    assert cols.shape == (2, 8)
    assert cols[1, names.index("B_y")] == bearing[1, 1, 1]
    assert cols[0, names.index("m2")] == 2.0


def test_shipped_dct_set_reads_every_bearing_component() -> None:
    frf = load_frf_set(DCT_FRF)
    assert set(frf.inputs) == {f"{b}_{a}" for b in BEARINGS for a in "xyz"}
    scenario = load_scenario(UPSHIFT)
    housing = build_housing(scenario, compile_scenario(scenario))
    assert housing is not None and housing.needs_bearing_forces and not housing.needs_mesh_forces


def _frf_with_input(tmp_path: Path, name: str) -> Path:
    raw = yaml.safe_load(DCT_FRF.read_text())
    raw["inputs"][3] = name
    for p in raw["paths"]:
        if p["input"] == "B_ps_x":
            p["input"] = name
    path = tmp_path / "frf.yaml"
    path.write_text(yaml.safe_dump(raw, sort_keys=False))
    return path


def test_bearing_missing_in_the_model_names_file_and_item(tmp_path: Path) -> None:
    frf_path = _frf_with_input(tmp_path, "Z_gone_x")
    scenario = load_scenario(UPSHIFT, overrides={"housing.frf": str(frf_path)})
    with pytest.raises(HousingError) as info:
        build_housing(scenario, compile_scenario(scenario))
    assert info.value.file == str(frf_path) and info.value.key == "inputs[3]"
    assert "'Z_gone'" in info.value.problem and "A_ps" in info.value.problem


def test_validate_exits_2_on_a_missing_bearing(tmp_path: Path) -> None:
    frf_path = _frf_with_input(tmp_path, "Z_gone_y")
    scen = {"base": str(UPSHIFT), "name": "broken", "housing": {"frf": str(frf_path)}}
    path = tmp_path / "scenario.yaml"
    path.write_text(yaml.safe_dump(scen))
    res = subprocess.run([sys.executable, "-m", "transmission_sim.cli", "validate", str(path)],
                         capture_output=True, text=True, timeout=300)
    assert res.returncode == 2, res.stderr
    line = res.stderr.strip().splitlines()
    assert len(line) == 1 and str(frf_path) in line[0] and "inputs[3]" in line[0] and "Z_gone" in line[0]


def test_streamed_bag_equals_offline_convolution_of_its_bearing_forces(tmp_path: Path) -> None:
    overrides = {"run.duration_s": 0.3}
    scenario = load_scenario(UPSHIFT, overrides=overrides)
    simulate(scenario, tmp_path / "bag", overrides=overrides)
    forces, acc = [], []
    with BagReader(tmp_path / "bag") as bag:
        for topic, _, msg in bag.messages(["/driveline/bearing_forces", "/housing/acceleration"]):
            if topic == "/driveline/bearing_forces":
                assert list(msg.bearing_names) == list(BEARINGS)
                forces.append(np.asarray(msg.force_n).reshape(msg.samples_per_step, len(BEARINGS), 3))
            else:
                acc.append(np.asarray(msg.acceleration_m_s2).reshape(msg.samples_per_step, 3))
    f = np.concatenate(forces)
    a = np.concatenate(acc)
    assert f.shape[0] == a.shape[0] == 300 * scenario.run.samples_per_step
    frf = load_frf_set(DCT_FRF)
    names = tuple(f"{b}_{x}" for b in BEARINGS for x in "xyz")
    offline = housing_acceleration(f.reshape(f.shape[0], -1), frf, names, 1.0 / scenario.run.output_rate_hz)
    assert np.max(np.abs(a)) > 1.0  # the shift schedule's preselection (0.13 s) moves the housing
    assert np.max(np.abs(a - offline)) <= 1e-9 * np.max(np.abs(offline))


def test_run_refuses_a_missing_bearing_before_any_node_starts(tmp_path: Path) -> None:
    frf_path = _frf_with_input(tmp_path, "Z_gone_z")
    path = tmp_path / "scenario.yaml"
    path.write_text(yaml.safe_dump({"base": str(UPSHIFT), "name": "broken", "housing": {"frf": str(frf_path)}}))
    out = tmp_path / "bag"
    res = subprocess.run([sys.executable, "-m", "transmission_sim.cli", "run", str(path), "--out", str(out)],
                         capture_output=True, text=True, timeout=300)
    assert res.returncode == 2, res.stderr
    assert "inputs[3]" in res.stderr and "Z_gone" in res.stderr and str(frf_path) in res.stderr
    assert not out.exists() and not (tmp_path / "bag.logs").exists()
