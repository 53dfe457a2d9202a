"""The generated JSON Schemas (schema/) and element reference page (docs/elements.md): they match
a fresh generation from the code, the jsonschema validator accepts every shipped model and
scenario, and it rejects what the loaders reject (a misspelled key, a bound broken, an unknown
coupling type)."""

from __future__ import annotations

import copy
import json
from pathlib import Path

import pytest
from jsonschema import Draft202012Validator
from referencing import Registry, Resource

from transmission_sim.model import ModelError
from transmission_sim.model.elements import ELEMENT_TYPES
from transmission_sim.model.schema import model_from_dict
from transmission_sim.model.yamlio import read_yaml

ROOT = Path(__file__).resolve().parents[2]
MODEL = json.loads((ROOT / "schema" / "model.schema.json").read_text())
SCENARIO = json.loads((ROOT / "schema" / "scenario.schema.json").read_text())
REGISTRY = Registry().with_resource("transmission_sim/model.schema.json", Resource.from_contents(MODEL))
MODELS = [p for p in sorted((ROOT / "config" / "models").glob("*.yaml")) if "bodies" in read_yaml(p)]


def _errors(schema, doc):
    Draft202012Validator.check_schema(schema)
    return list(Draft202012Validator(schema, registry=REGISTRY).iter_errors(doc))


def test_shipped_files_are_the_generated_ones():
    import sys

    sys.path.insert(0, str(ROOT / "tools"))
    from gen_schema import generated

    for path, text in generated().items():
        assert path.read_text() == text, f"{path.relative_to(ROOT)} is stale: run tools/gen_schema.py --write"


def test_every_coupling_type_is_in_the_schema_and_the_reference():
    types = MODEL["properties"]["couplings"]["items"]["properties"]["type"]["enum"]
    assert sorted(types) == sorted(ELEMENT_TYPES)
    page = (ROOT / "docs" / "elements.md").read_text()
    for t in ELEMENT_TYPES:
        assert f"## `{t}`" in page


@pytest.mark.parametrize("path", MODELS, ids=lambda p: p.name)
def test_shipped_models_validate(path):
    assert _errors(MODEL, read_yaml(path)) == []


@pytest.mark.parametrize("path", sorted((ROOT / "config" / "scenarios").glob("*.yaml")), ids=lambda p: p.name)
def test_shipped_scenarios_validate(path):
    assert _errors(SCENARIO, read_yaml(path)) == []


def _mesh_model():
    return read_yaml(ROOT / "config" / "models" / "gear_pair_nc.yaml")


def _first_mesh(doc):
    return next(c for c in doc["couplings"] if c["type"] == "gear_mesh")


@pytest.mark.parametrize(("edit", "what"), [
    (lambda c: c.update(stiffnes_n_m=c.pop("stiffness_n_m")), "stiffnes{1,2}_n_m"),
    (lambda c: c.update(stiffness_n_m=-1.0), "stiffness_n_m"),
    (lambda c: c.update(contact="sharp"), "contact"),
    (lambda c: c.update(type="gear_meshh"), "type"),
])  # fmt: skip
def test_schema_and_loader_reject_the_same_mistakes(edit, what):
    doc = copy.deepcopy(_mesh_model())
    edit(_first_mesh(doc))
    assert _errors(MODEL, doc), f"schema accepted a model with a bad {what}"
    with pytest.raises(ModelError, match=what):
        model_from_dict(doc, "<edited>")


def test_a_misspelled_scenario_key_is_rejected():
    doc = read_yaml(ROOT / "config" / "scenarios" / "gear_pair_nc.yaml")
    doc = copy.deepcopy(doc)
    doc.setdefault("run", {})["duraton_s"] = 1.0
    assert _errors(SCENARIO, doc)
