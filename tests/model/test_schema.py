"""Model validation: every error is a ModelError naming the file and the key."""

from __future__ import annotations

import math

import pytest
import yaml

from transmission_sim.model import ModelError, compile_model, load_model

GOOD = {
    "name": "m",
    "bodies": [{"name": "a", "inertia_kg_m2": 0.004}, {"name": "b", "inertia_kg_m2": 0.008}],
    "couplings": [
        {"type": "gear_mesh", "name": "g", "body_a": "a", "body_b": "b", "base_radius_a_m": 0.03,
         "base_radius_b_m": 0.045, "teeth_a": 20, "teeth_b": 30, "stiffness_n_m": 1.0e8, "damping_ratio": 0.05,
         "half_backlash_m": 5e-5,
         "stiffness_harmonics": [{"order": 1, "amplitude_n_m": 1.0e7, "phase_rad": 0.3},
                                 {"order": 2, "amplitude_n_m": 5.0e6, "phase_rad": -1.0}]},
        {"type": "drag", "name": "d", "body": "b", "coefficient_nms_rad": 1e-3},
    ],
}  # fmt: skip


def write(tmp_path, data):
    p = tmp_path / "model.yaml"
    p.write_text(yaml.safe_dump(data))
    return p


def expect_error(tmp_path, data, key, fragment):
    p = write(tmp_path, data)
    with pytest.raises(ModelError) as info:
        load_model(p)
    msg = str(info.value)
    assert msg.startswith(f"{p}: {key}: "), msg
    assert fragment in msg, msg
    return msg


def variant(**changes):
    import copy

    d = copy.deepcopy(GOOD)
    for path, value in changes.items():
        node = d
        parts = path.split("/")
        for part in parts[:-1]:
            node = node[int(part)] if part.isdigit() else node[part]
        last = parts[-1]
        if value is None:
            del node[int(last) if last.isdigit() else last]
        else:
            node[int(last) if last.isdigit() else last] = value
    return d


def test_good_model_loads(tmp_path):
    m = load_model(write(tmp_path, GOOD))
    assert m.body_names == ("a", "b")
    assert m.coupling_names == ("g", "d")


def test_yaml_12_floats_are_numbers(tmp_path):
    p = tmp_path / "m.yaml"
    p.write_text("name: m\nbodies: [{name: a, inertia_kg_m2: 4e-3}]\n")
    assert load_model(p).bodies[0].inertia_kg_m2 == 4e-3


def test_negative_inertia(tmp_path):
    expect_error(tmp_path, variant(**{"bodies/1/inertia_kg_m2": -1.0}), "bodies[1].inertia_kg_m2", "must be > 0")


def test_unknown_element_type_lists_known_types(tmp_path):
    msg = expect_error(tmp_path, variant(**{"couplings/1/type": "flux_capacitor"}), "couplings[1].type", "'flux_capacitor'")
    for t in ("gear_mesh", "shaft", "clutch_damper", "drag", "relative_drag", "load_torque", "viscous_load"):
        assert t in msg


def test_mesh_to_missing_body(tmp_path):
    msg = expect_error(tmp_path, variant(**{"couplings/0/body_b": "foo"}), "couplings[0].body_b", "unknown body 'foo'")
    assert "(bodies: a, b)" in msg


def test_missing_required_key(tmp_path):
    expect_error(tmp_path, variant(**{"couplings/0/stiffness_n_m": None}), "couplings[0].stiffness_n_m", "required")


def test_unknown_key(tmp_path):
    expect_error(tmp_path, variant(**{"couplings/1/coefficent_nms_rad": 1.0}), "couplings[1].coefficent_nms_rad", "unknown key")


def test_negative_stiffness_and_bad_sigma(tmp_path):
    expect_error(tmp_path, variant(**{"couplings/0/stiffness_n_m": -1.0}), "couplings[0].stiffness_n_m", ">= 0")
    expect_error(tmp_path, variant(**{"couplings/0/sigma_1_m": 0.0}), "couplings[0].sigma_1_m", "> 0")


def test_stiffness_harmonics_cannot_make_k_negative(tmp_path):
    msg = expect_error(
        tmp_path, variant(**{"couplings/0/stiffness_harmonics/0/amplitude_n_m": 9.9e7}), "couplings[0].stiffness_harmonics", "negative"
    )
    assert "1.04e+08" in msg


def test_tooth_ratio_must_match_radius_ratio(tmp_path):
    expect_error(tmp_path, variant(**{"couplings/0/teeth_b": 40}), "couplings[0].teeth_b", "does not match")


def test_duplicate_names(tmp_path):
    expect_error(tmp_path, variant(**{"couplings/1/name": "g"}), "couplings[1].name", "duplicate")


def test_time_varying_stiffness_equals_fourier_series_at_hand_points(tmp_path):
    from transmission_sim.model.elements.gear_mesh import mesh_stiffness

    cm = compile_model(load_model(write(tmp_path, GOOD)))
    for theta in (0.0, 0.01, 0.1234, -2.0):
        phi = 20 * theta  # mesh phase z_a * theta_a
        by_hand = 1.0e8 + 1.0e7 * math.cos(phi - 0.3) + 5.0e6 * math.cos(2 * phi + 1.0)  # 003 eq. 4
        k = mesh_stiffness(theta, cm.mesh_par[0, 2], cm.mesh_harm, cm.mesh_harm_start[0], cm.mesh_harm_start[1])
        assert math.isclose(k, by_hand, rel_tol=1e-13)
        assert math.isclose(cm.model.coupling("g").stiffness_at(theta), by_hand, rel_tol=1e-13)


def test_mesh_damping_from_damping_ratio(tmp_path):
    cm = compile_model(load_model(write(tmp_path, GOOD)))
    m_e = 0.004 * 0.008 / (0.004 * 0.045**2 + 0.008 * 0.03**2)  # 003 eq. 5
    assert math.isclose(cm.mesh_par[0, 3], 2 * 0.05 * math.sqrt(1.0e8 * m_e), rel_tol=1e-13)
    assert list(cm.mesh_half_backlash_m) == [5e-5]
    assert list(cm.mesh_output_base_radius_m) == [0.045]
    assert cm.mesh_names == ("g",)
    assert math.isclose(cm.rigid_ratio[1], 0.03 / 0.045)


def test_contact_override_in_compile(tmp_path):
    m = load_model(write(tmp_path, GOOD))
    assert compile_model(m).mesh_exact.tolist() == [0]
    assert compile_model(m, contact="exact").mesh_exact.tolist() == [1]
    assert compile_model(m, sigma_1_m=3e7).mesh_par[0, 5] == 3e7
    with pytest.raises(ModelError):
        compile_model(m, contact="fuzzy")
