"""Scenario loading: base + overrides resolution, run checks, TCU schedules."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from transmission_sim.model import ModelError, load_scenario

DATA = Path(__file__).parent / "data"


def test_base_and_overrides_resolve_in_order():
    s = load_scenario(DATA / "scenario_child.yaml", overrides={"run.duration_s": "0.02", "engine.mean_torque_nm": 4})
    assert s.name == "test_child"
    assert s.run.duration_s == 0.02  # command line, parsed from a string
    assert s.run.contact == "exact"  # child's own keys merge into the base's run mapping
    assert s.run.substep_s == 1e-5 and s.run.output_rate_hz == 20000  # kept from the base
    assert s.engine.mean_torque_nm == 4.0
    assert s.engine.harmonics[0].amplitude_nm == 40.0  # child's overrides
    assert s.engine.harmonics[1].amplitude_nm == 10.0
    assert s.model.coupling("drag_od").coefficient_nms_rad == 6.0e-3  # model override by coupling name
    assert s.model.bodies[5].inertia_kg_m2 == 3.0e-4  # model override by body name
    assert s.housing.frf == (DATA / "../frf/none.yaml").resolve()  # relative to the base file
    assert s.indices.skip_s == 0.01
    assert s.run.samples_per_step == 20 and s.run.substeps_per_step == 100 and s.run.n_steps == 20


def test_cli_model_override_and_inputs():
    s = load_scenario(DATA / "scenario_base.yaml", overrides={"model.couplings.drag_od.coefficient_nms_rad": "1e-3"})
    assert s.model.coupling("drag_od").coefficient_nms_rad == 1e-3
    ex = s.engine_input(step=3, time_s=3e-3)
    assert ex.mean_torque_nm == 3.0 and list(ex.order) == [3.0, 6.0] and list(ex.phase_rad) == [0.0, 0.0]
    cmd = s.tcu_input(step=0, time_s=0.0)
    assert cmd.throttle == 0.2 and math.isnan(cmd.engine_torque_request_nm)


def test_override_of_unknown_coupling_names_the_key():
    with pytest.raises(ModelError) as info:
        load_scenario(DATA / "scenario_base.yaml", overrides={"model.couplings.nope.coefficient_nms_rad": 1.0})
    assert "overrides.model.couplings.nope.coefficient_nms_rad" in str(info.value)
    assert "drag_od" in str(info.value)


def test_misspelt_override_key_is_rejected_by_the_schema():
    with pytest.raises(ModelError, match=r"run\.duraton_s: unknown key"):
        load_scenario(DATA / "scenario_base.yaml", overrides={"run.duraton_s": 1.0})


@pytest.mark.parametrize(
    ("override", "key", "fragment"),
    [
        ({"run.substep_s": 3e-5}, "run.exchange_step_s", "integer multiple"),
        ({"run.output_rate_hz": 30000}, "run.output_rate_hz", "divisible"),
        ({"run.output_rate_hz": 500}, "run.output_rate_hz", "integer >= 1"),
        ({"run.duration_s": -1.0}, "run.duration_s", "> 0"),
        ({"run.contact": "fuzzy"}, "run.contact", "exact, smoothed"),
        ({"engine.body": "crank"}, "engine.body", "unknown body 'crank'"),
        ({"tcu.kind": "carrier_pigeon"}, "tcu.kind", "unknown value"),
    ],
)
def test_run_and_section_errors_name_file_and_key(override, key, fragment):
    with pytest.raises(ModelError) as info:
        load_scenario(DATA / "scenario_base.yaml", overrides=override)
    assert str(info.value).startswith(f"{DATA / 'scenario_base.yaml'}: {key}: "), str(info.value)
    assert fragment in str(info.value)


def _csv_scenario(tmp_path, text):
    (tmp_path / "sched.csv").write_text(text)
    (tmp_path / "s.yaml").write_text(
        f"name: c\nbase: {DATA / 'scenario_base.yaml'}\ntcu: {{kind: csv, path: sched.csv, command: {{throttle: 0.1}}}}\n"
    )
    return tmp_path / "s.yaml"


def test_tcu_csv_zero_order_hold(tmp_path):
    s = load_scenario(_csv_scenario(tmp_path, "time_s,throttle,clutch.c1\n0.0,0.2,100\n0.010,0.5,50\n0.02,0.0,0\n"))
    assert s.tcu.kind == "csv"
    assert s.tcu_input(0, 0.0).throttle == 0.2
    assert s.tcu_input(9, 0.009).throttle == 0.2
    assert s.tcu_input(10, 0.010).throttle == 0.5
    late = s.tcu_input(99, 0.099)
    assert late.throttle == 0.0 and late.clutch_names == ("c1",) and np.array_equal(late.clutch_capacity_nm, [0.0])
    assert math.isnan(late.engine_torque_request_nm)


@pytest.mark.parametrize(
    ("text", "where"),
    [
        ("time_s,throttle\n0.0,0.1\n0.01,0.2\n0.005,0.3\n", "row 4, column 'time_s'"),
        ("time_s,throttle\n0.0,nan\n", "row 2, column 'throttle'"),
        ("time_s,throttel\n0.0,0.1\n", "column 'throttel'"),
        ("throttle\n0.1\n", "<header>"),
        ("time_s,throttle\n0.0\n", "row 2"),
    ],
)
def test_tcu_csv_errors_name_file_row_and_column(tmp_path, text, where):
    with pytest.raises(ModelError) as info:
        load_scenario(_csv_scenario(tmp_path, text))
    assert str(info.value).startswith(f"{tmp_path / 'sched.csv'}: {where}"), str(info.value)


def test_bag_tcu_is_left_to_the_bag_layer(tmp_path):
    (tmp_path / "s.yaml").write_text(f"name: b\nbase: {DATA / 'scenario_base.yaml'}\ntcu: {{kind: bag, path: rec}}\n")
    s = load_scenario(tmp_path / "s.yaml")
    assert s.tcu.path == (tmp_path / "rec").resolve()
    with pytest.raises(ModelError, match="bag layer"):
        s.tcu_input(0, 0.0)


def test_circular_base(tmp_path):
    (tmp_path / "a.yaml").write_text("name: a\nbase: b.yaml\n")
    (tmp_path / "b.yaml").write_text("name: b\nbase: a.yaml\n")
    with pytest.raises(ModelError, match="circular base"):
        load_scenario(tmp_path / "a.yaml")


def test_initial_state_of_the_scenario():
    from transmission_sim.model import compile_model

    s = load_scenario(DATA / "scenario_base.yaml")
    cm = compile_model(s.model, contact=s.run.contact, sigma_1_m=s.run.sigma_1_m)
    ini = s.initial_state(cm)
    assert math.isclose(ini.speed_rad_s[0], 950 * math.pi / 30)
    assert ini.angle_rad[0] == 0.0 and np.all(ini.angle_rad[1:] < 0)  # driven side lags under drive torque


def test_an_override_ending_in_plus_appends_to_a_list():
    from transmission_sim.model.overrides import apply_overrides

    raw = {"bodies": [{"name": "a"}], "run": {"x": 1}}
    out = apply_overrides(raw, {"bodies+": [{"name": "b"}, {"name": "c"}]}, file="<t>")
    assert [b["name"] for b in out["bodies"]] == ["a", "b", "c"] and [b["name"] for b in raw["bodies"]] == ["a"]
    with pytest.raises(ModelError, match="appending with '\\+' needs a list at 'run'"):
        apply_overrides(raw, {"run+": [1]}, file="<t>")
    with pytest.raises(ModelError, match="and a list value"):
        apply_overrides(raw, {"bodies+": {"name": "d"}}, file="<t>")
