"""Seed 004 shipped configs: the fitted MT model reproduces Table 3, the drags follow Table 5.

Expectations come from the paper (seed 004): Table 3 natural frequencies and mode shapes (3rd gear
engaged, overdrive unloaded), Table 4 unloaded-gear inertias and backlash, Table 5 mean clutch
deflections and the drag distribution of case I / II. The shipped YAML must also be exactly what
``tools/fit_mt_rattle.py`` derives (it is generated; re-running the fit is deterministic).
"""

from __future__ import annotations

import importlib.util
import math
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml
from scipy.linalg import eigh

REPO = Path(__file__).resolve().parents[2]
MODEL = REPO / "config" / "models" / "mt_3rd_overdrive.yaml"
SCENARIOS = REPO / "config" / "scenarios"
BASE = SCENARIOS / "mt_rattle_3rd_overdrive.yaml"
SHIPPED = [
    "mt_rattle_3rd_overdrive", "mt_rattle_3rd_unloaded_1st", "mt_rattle_3rd_unloaded_2nd",
    "mt_rattle_td4_150", "mt_rattle_td4_200", "mt_rattle_td4_220", "mt_rattle_td4_1000",
    "mt_rattle_drag_case_1", "mt_rattle_drag_case_2",
]

# --- paper data (seed 004) -------------------------------------------------------------------
from transmission_sim.paper.seed004 import TABLE3_BODIES  # 004 Table 3 as printed, one owner
from transmission_sim.paper.seed004 import TABLE3_HZ, TABLE3_SHAPES

BODIES = list(TABLE3_BODIES)
TABLE5_MEAN_DEG = {100: 3.97, 150: 4.08, 200: 4.27, 220: 4.32}
ENGINE_RPM = 950.0  # Table 2, severe rattle


def _load_tool():
    spec = importlib.util.spec_from_file_location("fit_mt_rattle", REPO / "tools" / "fit_mt_rattle.py")
    mod = importlib.util.module_from_spec(spec)
    assert spec.loader is not None
    sys.modules["fit_mt_rattle"] = mod      # dataclasses look the module up by name
    spec.loader.exec_module(mod)
    return mod


@pytest.fixture(scope="module")
def tool():
    return _load_tool()


@pytest.fixture(scope="module")
def derived(tool):
    return tool.derive()


def _yaml(path: Path) -> dict:
    return yaml.safe_load(path.read_text())


def _by_name(items: list[dict]) -> dict[str, dict]:
    return {i["name"]: i for i in items}


def _shapes_agree(freqs: np.ndarray, shapes: np.ndarray) -> None:
    """Frequencies within 3 % of Table 3; per mode the largest entry is a Table 3 largest entry
    (within 0.03) with sign +, and the significant Table 3 entries (|u| >= 0.1 after max-abs
    normalisation) have the model's sign and the same order by size (0.03 ties allowed).
    Mode 5's counter-shaft entry (+0.023) is not significant; its Table 3 sign is impossible
    (all entries >= 0 cannot be M-orthogonal to the rigid mode)."""
    assert len(freqs) == 5
    for f, ft in zip(freqs, TABLE3_HZ):
        assert abs(f / ft - 1.0) < 0.03, (f, ft)
    t = TABLE3_SHAPES / TABLE3_SHAPES[np.argmax(np.abs(TABLE3_SHAPES), axis=0), range(5)]
    s = shapes / shapes[np.argmax(np.abs(shapes), axis=0), range(5)]
    for j in range(5):
        im = int(np.argmax(np.abs(s[:, j])))
        assert abs(t[im, j]) >= np.abs(t[:, j]).max() - 0.03 and t[im, j] > 0, (j + 1, BODIES[im])
        sig = [i for i in range(6) if abs(t[i, j]) >= 0.1]
        for i in sig:
            assert np.sign(s[i, j]) == np.sign(t[i, j]), (j + 1, BODIES[i], s[i, j], t[i, j])
        for a in sig:
            for b in sig:
                if abs(t[a, j]) > abs(t[b, j]) + 0.03:
                    assert abs(s[a, j]) > abs(s[b, j]), (j + 1, BODIES[a], BODIES[b])


def _matrices_from_yaml(model: dict) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """M, K (004 eq. 7-8, internal_api sign convention) and rigid ratios from a model YAML tree."""
    names = [b["name"] for b in model["bodies"]]
    idx = {n: i for i, n in enumerate(names)}
    m = np.diag([b["inertia_kg_m2"] for b in model["bodies"]])
    k = np.zeros((6, 6))
    ratio = np.ones(6)
    for c in model["couplings"]:
        if c["type"] in ("shaft", "clutch_damper"):
            kk = c.get("stiffness_nm_rad", c.get("stage1_stiffness_nm_rad"))
            a, b = idx[c["body_a"]], idx[c["body_b"]]
            k[a, a] += kk
            k[b, b] += kk
            k[a, b] -= kk
            k[b, a] -= kk
        elif c["type"] == "gear_mesh":
            a, b = idx[c["body_a"]], idx[c["body_b"]]
            ra, rb, kk = c["base_radius_a_m"], c["base_radius_b_m"], c["stiffness_n_m"]
            k[a, a] += kk * ra * ra
            k[b, b] += kk * rb * rb
            k[a, b] -= kk * ra * rb
            k[b, a] -= kk * ra * rb
            ratio[b] = ratio[a] * ra / rb   # bodies are listed driver before driven
    return m, k, ratio


# --- the fit tool ----------------------------------------------------------------------------
def test_fit_frequencies_within_3_percent_of_table3(tool):
    res = tool.fit()
    for f, ft in zip(res.freqs_hz, TABLE3_HZ):
        assert abs(f / ft - 1.0) < 0.03, (f, ft)


def test_fit_is_within_1_percent_and_shapes_agree(tool):
    res = tool.fit()
    assert max(abs(f / ft - 1.0) for f, ft in zip(res.freqs_hz, TABLE3_HZ)) < 0.01
    _shapes_agree(res.freqs_hz, res.shapes)


def test_fit_parameters_are_plausible(tool):
    p = tool.fit().params
    assert 0.1 <= p["I_F"] <= 0.5
    for n in ("k_GH", "k_GE", "k_GU"):
        assert 1e8 <= p[n] <= 1e9
    for n in ("I_H", "I_IN", "I_CT", "I_EO"):
        assert 1e-5 <= p[n] <= 5e-2
    assert 1e3 <= p["k_s"] <= 1e5


def test_fit_is_deterministic(tool):
    assert tool.fit().params == tool.fit().params


def test_gear_ratios_are_light_truck_like(tool):
    r = tool.Gears.for_unloaded("overdrive").rigid_ratios()
    assert 1.3 < 1.0 / r[4] < 1.7        # 3rd overall ~1.5
    assert 0.7 < 1.0 / r[5] < 0.9        # overdrive ~0.8
    assert r[5] > r[4]                   # OD faster than the output shaft: 'drag' type
    for unl in ("first", "second"):
        r = tool.Gears.for_unloaded(unl).rigid_ratios()
        assert r[5] < r[4]               # 1st/2nd slower than the output shaft: 'push' type


# --- the shipped YAML is what the tool derives ------------------------------------------------
def test_shipped_model_is_generated_by_the_fit(tool, derived):
    assert MODEL.read_text() == tool.model_yaml(derived)


def test_shipped_scenarios_are_generated_by_the_fit(tool, derived):
    texts = tool.scenario_texts(derived)
    assert sorted(texts) == sorted(SHIPPED)
    for name, text in texts.items():
        assert (SCENARIOS / f"{name}.yaml").read_text() == text, name


def test_shipped_model_matrices_reproduce_table3():
    m, k, ratio = _matrices_from_yaml(_yaml(MODEL))
    w2, phi = eigh(k, m)
    assert abs(w2[0]) < 1e-6 * w2[1]          # one rigid mode
    freqs = np.sqrt(w2[1:]) / (2 * math.pi)
    _shapes_agree(freqs, phi[:, 1:] / ratio[:, None])


def test_shipped_model_keeps_table4_values():
    model = _yaml(MODEL)
    assert _by_name(model["bodies"])["unloaded"]["inertia_kg_m2"] == pytest.approx(2.0e-4)
    for c in model["couplings"]:
        if c["type"] == "gear_mesh":
            assert c["half_backlash_m"] == pytest.approx(0.05e-3)


def _mean_speeds(model: dict) -> np.ndarray:
    _, _, ratio = _matrices_from_yaml(model)
    return ratio * ENGINE_RPM * 2 * math.pi / 60


def _drag_powers(model: dict) -> dict[str, float]:
    w = _mean_speeds(model)
    idx = {b["name"]: i for i, b in enumerate(model["bodies"])}
    out = {}
    for c in model["couplings"]:
        if c["type"] == "drag":
            out[c["name"]] = c["coefficient_nms_rad"] * w[idx[c["body"]]] ** 2
        elif c["type"] == "relative_drag":
            out[c["name"]] = c["coefficient_nms_rad"] * (w[idx[c["body_a"]]] - w[idx[c["body_b"]]]) ** 2
    return out


def _scenario(name: str) -> tuple[dict, dict]:
    """(scenario tree with `model` = model tree, engine) with base + overrides applied by hand."""
    s = _yaml(SCENARIOS / f"{name}.yaml")
    ov = {}
    if "base" in s:
        ov = s.get("overrides") or {}
        s = _yaml(SCENARIOS / s["base"])
    tree = dict(s)
    tree["model"] = _yaml((SCENARIOS / s["model"]).resolve())
    for path, value in ov.items():
        parts = path.split(".")
        node = tree
        for seg in parts[:-1]:
            node = _by_name(node)[seg] if isinstance(node, list) else node[seg]
        node[parts[-1]] = value
    return tree, tree["engine"]


def test_baseline_drags_follow_case_1_and_balance_the_engine():
    tree, engine = _scenario("mt_rattle_3rd_overdrive")
    p = _drag_powers(tree["model"])
    total = sum(p.values())
    w_f = ENGINE_RPM * 2 * math.pi / 60
    assert engine["mean_torque_nm"] * w_f == pytest.approx(total, rel=1e-4)   # no vehicle load
    shares = {"drag_input": 0.037, "drag_counter": 0.704, "drag_output": 0.185, "drag_unloaded": 0.074}
    for n, s in shares.items():
        assert p[n] / total == pytest.approx(s, rel=1e-3), n
    clutch = _by_name(tree["model"]["couplings"])["clutch"]
    mean_deg = math.degrees(engine["mean_torque_nm"] / clutch["stage1_stiffness_nm_rad"])
    assert mean_deg == pytest.approx(TABLE5_MEAN_DEG[100], abs=0.01)


def test_drag_case_2_swaps_input_and_counter_shares():
    tree, engine = _scenario("mt_rattle_drag_case_2")
    p = _drag_powers(tree["model"])
    total = sum(p.values())
    assert p["drag_input"] / total == pytest.approx(0.704, rel=1e-3)
    assert p["drag_counter"] / total == pytest.approx(0.037, rel=1e-3)
    base, base_engine = _scenario("mt_rattle_3rd_overdrive")
    assert engine["mean_torque_nm"] == pytest.approx(base_engine["mean_torque_nm"], rel=1e-4)
    case1, _ = _scenario("mt_rattle_drag_case_1")
    assert case1["model"] == base["model"]


@pytest.mark.parametrize("pct", [150, 200, 220, 1000])
def test_td4_variants_scale_c4_and_rebalance(pct):
    base, _ = _scenario("mt_rattle_3rd_overdrive")
    tree, engine = _scenario(f"mt_rattle_td4_{pct}")
    c4 = _by_name(tree["model"]["couplings"])["drag_unloaded"]["coefficient_nms_rad"]
    c4_0 = _by_name(base["model"]["couplings"])["drag_unloaded"]["coefficient_nms_rad"]
    assert c4 / c4_0 == pytest.approx(pct / 100.0, rel=1e-4)
    w_f = ENGINE_RPM * 2 * math.pi / 60
    assert engine["mean_torque_nm"] * w_f == pytest.approx(sum(_drag_powers(tree["model"]).values()), rel=1e-4)
    if pct in TABLE5_MEAN_DEG:  # stage 1: mean clutch deflection = T_m / k_c1 follows Table 5
        k1 = _by_name(tree["model"]["couplings"])["clutch"]["stage1_stiffness_nm_rad"]
        # linear in c_4 (1 + 0.074*(s-1)): 4.12 / 4.26 / 4.32 deg vs the paper's 4.08 / 4.27 / 4.32
        assert math.degrees(engine["mean_torque_nm"] / k1) == pytest.approx(TABLE5_MEAN_DEG[pct], abs=0.05)


def test_clutch_transition_between_table5_220_and_1000_percent_maxima():
    clutch = _by_name(_yaml(MODEL)["couplings"])["clutch"]
    phi = math.degrees(clutch["transition_angle_rad"])
    assert 7.68 < phi < 10.17      # no second stage at 220 % (max 7.68), second stage at 1000 %
    assert clutch["stage2_stiffness_nm_rad"] > clutch["stage1_stiffness_nm_rad"]
    assert 0 < clutch["hysteresis1_nm"] <= 2 * clutch["hysteresis2_nm"]


@pytest.mark.parametrize(("name", "inertia"), [("mt_rattle_3rd_unloaded_1st", 4.0e-4),
                                               ("mt_rattle_3rd_unloaded_2nd", 3.5e-4)])
def test_unloaded_lower_gear_variants(name, inertia):
    tree, engine = _scenario(name)
    model = tree["model"]
    assert _by_name(model["bodies"])["unloaded"]["inertia_kg_m2"] == pytest.approx(inertia)
    w = _mean_speeds(model)
    assert w[5] < w[4]             # the lower gear turns slower than the output shaft ('push')
    mesh = _by_name(model["couplings"])["gear_unloaded"]
    assert mesh["teeth_b"] / mesh["teeth_a"] == pytest.approx(mesh["base_radius_b_m"] / mesh["base_radius_a_m"], rel=1e-4)
    w_f = ENGINE_RPM * 2 * math.pi / 60
    assert engine["mean_torque_nm"] * w_f == pytest.approx(sum(_drag_powers(model).values()), rel=1e-4)
    base, _ = _scenario("mt_rattle_3rd_overdrive")
    for b in ("flywheel", "hub", "input", "counter", "output"):   # fitted values kept
        assert _by_name(model["bodies"])[b] == _by_name(base["model"]["bodies"])[b]


def test_every_scenario_file_has_a_header_naming_the_paper_table():
    for name in SHIPPED:
        head = (SCENARIOS / f"{name}.yaml").read_text().splitlines()[:3]
        assert head[0].startswith("# Seed 004"), name
        assert any("Table" in line or "Figure" in line for line in head), name


# --- through transmission_sim.model (the loader / modal analysis of the package) --------------
def test_modal_analysis_of_the_loaded_scenario_reproduces_table3():
    from transmission_sim.model import load_scenario, modal_analysis

    scn = load_scenario(str(BASE))
    modes = modal_analysis(scn.model)
    f = np.asarray(modes.frequencies_hz)
    keep = f > 1.0                      # drop the rigid-body mode
    assert list(modes.body_names) == BODIES
    _shapes_agree(f[keep], np.asarray(modes.shapes)[:, keep])


@pytest.mark.parametrize("name", SHIPPED)
def test_every_shipped_scenario_loads_and_compiles(name):
    from transmission_sim.model import compile_model, load_scenario

    scn = load_scenario(str(SCENARIOS / f"{name}.yaml"))
    cm = compile_model(scn.model, contact=scn.run.contact, sigma_1_m=scn.run.sigma_1_m)
    assert cm.body_names == tuple(BODIES)
    assert set(cm.mesh_names) == {"headset", "gear_3rd", "gear_unloaded"}
