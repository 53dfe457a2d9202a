"""Bad FRF files, model mismatches and bad batches raise HousingError naming file and key."""

from __future__ import annotations

import copy
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml

from transmission_sim.model.housing import (
    HousingError,
    HousingEstimator,
    impulse_responses,
    load_frf_set,
)

from .conftest import MESHES, SHIPPED_FRF, single_mode_set


def write(tmp_path: Path, data: Any) -> Path:
    p = tmp_path / "frf.yaml"
    p.write_text(yaml.safe_dump(data), encoding="utf-8")
    return p


@pytest.fixture
def shipped() -> dict[str, Any]:
    return yaml.safe_load(SHIPPED_FRF.read_text(encoding="utf-8"))


def test_housing_error_is_not_a_value_error() -> None:
    assert issubclass(HousingError, Exception)
    assert not issubclass(HousingError, ValueError)
    err = HousingError("a.yaml", "paths[0]", "bad")
    assert str(err) == "a.yaml: paths[0]: bad"
    assert (err.file, err.key, err.problem) == ("a.yaml", "paths[0]", "bad")


def test_input_missing_from_model_names_file_and_input() -> None:
    frf = load_frf_set(SHIPPED_FRF)
    with pytest.raises(HousingError) as info:
        HousingEstimator(frf, ["headset", "gear_3rd"], 5e-5)
    assert info.value.file == str(SHIPPED_FRF)
    assert info.value.key == "inputs[2]"
    assert "'gear_unloaded'" in str(info.value) and str(SHIPPED_FRF) in str(info.value)


def test_mode_above_nyquist(tmp_path: Path) -> None:
    frf = load_frf_set(SHIPPED_FRF)
    with pytest.raises(HousingError) as info:
        HousingEstimator(frf, MESHES, 1.0 / 10_000.0)  # Nyquist 5 kHz < the 5400 Hz mode
    assert info.value.file == str(SHIPPED_FRF)
    assert info.value.key.endswith(".natural_frequency_hz") and info.value.key.startswith("paths[")
    assert "Nyquist" in info.value.problem


def test_taps_too_short_for_the_decay() -> None:
    with pytest.raises(HousingError, match=r"taps >= \d+") as info:
        impulse_responses(single_mode_set(200.0, 0.01, 0.1), 5e-5, taps=2048)
    assert info.value.key == "paths[0].modes[0]"


@pytest.mark.parametrize(
    ("edit", "key", "text"),
    [
        (lambda d: d["paths"][4]["modes"][1].update(damping_ratio=1.5),
         "paths[4].modes[1].damping_ratio", "(0, 1)"),
        (lambda d: d["paths"][0]["modes"][0].update(natural_frequency_hz=-3.0),
         "paths[0].modes[0].natural_frequency_hz", "> 0"),
        (lambda d: d["paths"][2]["modes"][0].update(modal_constant_m_s2_n="big"),
         "paths[2].modes[0].modal_constant_m_s2_n", "finite number"),
        (lambda d: d["paths"][2]["modes"][0].pop("damping_ratio"),
         "paths[2].modes[0].damping_ratio", "missing"),
        (lambda d: d["paths"][1]["modes"][0].update(q=1), "paths[1].modes[0].q", "unknown key"),
        (lambda d: d.pop("paths"), "paths", "missing"),
        (lambda d: d["paths"].pop(3), "paths", "headset -> p1_y"),
        (lambda d: d["paths"].append(copy.deepcopy(d["paths"][0])), "paths[9]", "second path"),
        (lambda d: d["paths"][5].update(input="reverse"), "paths[5].input", "unknown input 'reverse'"),
        (lambda d: d["paths"][5].update(output="p2_x"), "paths[5].output", "unknown output"),
        (lambda d: d.update(inputs=["headset", "headset", "gear_unloaded"]), "inputs[1]", "duplicate"),
        (lambda d: d.update(outputs=[]), "outputs", "non-empty list"),
        (lambda d: d.update(name=""), "name", "non-empty string"),
        (lambda d: d.update(colour="red"), "colour", "unknown key"),
        (lambda d: d["paths"][0].update(modes={"a": 1}), "paths[0].modes", "expected a list"),
    ],
)
def test_bad_file_names_file_and_key(
    tmp_path: Path, shipped: dict[str, Any], edit: Callable[[dict[str, Any]], object], key: str, text: str
) -> None:
    edit(shipped)
    p = write(tmp_path, shipped)
    with pytest.raises(HousingError) as info:
        load_frf_set(p)
    assert info.value.file == str(p)
    assert info.value.key == key
    assert text in info.value.problem
    assert str(info.value).startswith(f"{p}: {key}: ")


def test_unreadable_and_invalid_yaml(tmp_path: Path) -> None:
    with pytest.raises(HousingError, match="cannot read") as info:
        load_frf_set(tmp_path / "none.yaml")
    assert info.value.key == "<file>"
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: [unclosed\n", encoding="utf-8")
    with pytest.raises(HousingError, match="invalid YAML"):
        load_frf_set(bad)
    top = tmp_path / "list.yaml"
    top.write_text("- 1\n", encoding="utf-8")
    with pytest.raises(HousingError, match="expected a mapping"):
        load_frf_set(top)


def test_bad_batches_and_arguments() -> None:
    frf = load_frf_set(SHIPPED_FRF)
    est = HousingEstimator(frf, MESHES, 5e-5)
    with pytest.raises(HousingError, match=r"shape \(samples, 3\)") as info:
        est.process(np.zeros((20, 2)))
    assert info.value.key == "forces"
    with pytest.raises(HousingError, match="non-finite"):
        est.process(np.full((20, 3), np.nan))
    with pytest.raises(HousingError) as info:
        HousingEstimator(frf, MESHES, 5e-5, taps=8)
    assert info.value.key == "taps"
    with pytest.raises(HousingError) as info:
        HousingEstimator(frf, MESHES, 0.0)
    assert info.value.key == "sample_period_s"
    with pytest.raises(HousingError) as info:
        HousingEstimator(frf, ["headset", "headset", "gear_3rd", "gear_unloaded"], 5e-5)
    assert info.value.key == "input_names"


def test_yaml_1_2_floats_and_in_memory_sets(tmp_path: Path) -> None:
    """``2e-2`` is a number (YAML 1.2), not the string PyYAML's 1.1 resolver would make of it."""
    p = tmp_path / "one.yaml"
    p.write_text(
        "name: synthetic_one\ndescription: not measured\ninputs: [headset]\noutputs: [p1_x]\n"
        "paths:\n  - {input: headset, output: p1_x, modes: [{natural_frequency_hz: 2e3, "
        "damping_ratio: 3e-2, modal_constant_m_s2_n: 2e-2}]}\n",
        encoding="utf-8",
    )
    frf = load_frf_set(p)
    assert frf.path("headset", "p1_x").modes[0].modal_constant_m_s2_n == 0.02
    assert frf.file == str(p) and frf.source == ""
