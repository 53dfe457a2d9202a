"""Seed 004 in the vehicle (tools/fit_mt_vehicle.py): the gearbox is the Table 3 fit unchanged, the
driveline balances as the vehicle's equations say, and the 950 rpm point rattles as the vehicle does.

Independent numbers: the gearbox couplings are compared with the 6-DOF model's; the rigid-body
acceleration of the run-up start comes from Newton's law written out here (engine torque minus the
drags and road load referred to the crank, over the inertias referred to the crank with the tooth
ratios); the steady points hold their speed (power balance); Table 2: at 950 rpm the vehicle's
overdrive pair rattles ("severe rattle"), so the model's must leave and re-enter its flank.
"""

from __future__ import annotations

import importlib.util
import math
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from transmission_sim.analysis.indices import classify_impacts
from transmission_sim.model import build_simulator, compile_scenario, load_scenario

REPO = Path(__file__).resolve().parents[2]
SCENARIOS = REPO / "config" / "scenarios"
RPM = math.pi / 30.0


def _tool():
    spec = importlib.util.spec_from_file_location("fit_mt_vehicle", REPO / "tools" / "fit_mt_vehicle.py")
    mod = importlib.util.module_from_spec(spec)
    sys.modules["fit_mt_vehicle"] = mod
    spec.loader.exec_module(mod)
    return mod


def test_shipped_files_are_the_tools_output():
    tool = _tool()
    assert tool.MODEL_PATH.read_text() == tool.model_yaml()
    for name, text in tool.scenario_texts().items():
        assert (SCENARIOS / f"{name}.yaml").read_text() == text, name
    assert tool.STUDY_PATH.read_text() == tool.study_text()


def test_gearbox_is_the_table_3_fit_with_a_drive_stage():
    gearbox = yaml.safe_load((REPO / "config" / "models" / "mt_3rd_overdrive.yaml").read_text())
    vehicle = yaml.safe_load((REPO / "config" / "models" / "mt_3rd_vehicle.yaml").read_text())
    assert vehicle["bodies"][:6] == gearbox["bodies"]
    by_name = {c["name"]: c for c in vehicle["couplings"]}
    for c in gearbox["couplings"]:
        got = dict(by_name[c["name"]])
        if c["name"] == "clutch":
            assert got.pop("stage2_stiffness_nm_rad") > 10 * c["stage1_stiffness_nm_rad"]  # a drive stage
            c = {k: v for k, v in c.items() if k != "stage2_stiffness_nm_rad"}
        assert got == c


def _run(path: Path, seconds: float, overrides: dict | None = None):
    scn = load_scenario(path, overrides={"run.duration_s": seconds, **(overrides or {})})
    cm = compile_scenario(scn)
    sim = build_simulator(scn, cm)
    outs = [sim.step(scn.engine_input(k, k * scn.run.exchange_step_s), scn.tcu_input(k, 0.0)) for k in range(scn.run.n_steps)]
    return scn, cm, outs


def _referred(scn) -> tuple[float, float]:
    """(inertia referred to the crank (kg m^2), drag + road torque referred to the crank (N m)) of the
    vehicle model at the run-up start speed, from the tooth ratios (rigid driveline)."""
    g = {c.name: c for c in scn.model.couplings}
    hs, g3, od, fd = (g[n] for n in ("headset", "gear_3rd", "gear_unloaded", "final_drive"))
    r_ct = hs.teeth_a / hs.teeth_b          # counter / engine
    r_eo = r_ct * g3.teeth_a / g3.teeth_b   # output / engine
    r_uo = r_ct * od.teeth_a / od.teeth_b   # unloaded gear / engine
    r_w = r_eo * fd.teeth_a / fd.teeth_b    # wheels / engine
    ratio = {"flywheel": 1.0, "hub": 1.0, "input": 1.0, "counter": r_ct, "output": r_eo, "unloaded": r_uo,
             "pinion": r_eo, "diff": r_w, "wheels": r_w, "vehicle": r_w}
    inertia = {b.name: b.inertia_kg_m2 for b in scn.model.bodies}
    j = sum(inertia[b] * r**2 for b, r in ratio.items())
    w = scn.initial.speed_rpm * RPM
    drag = (g["drag_input"].coefficient_nms_rad * w + g["drag_counter"].coefficient_nms_rad * (r_ct * w) * r_ct
            + g["drag_output"].coefficient_nms_rad * (r_eo * w) * r_eo
            + g["drag_unloaded"].coefficient_nms_rad * (r_uo - r_eo) * w * (r_uo - r_eo))
    road = (g["road_load"].torque_nm + g["air_drag"].coefficient_nms_rad * r_w * w) * r_w
    return j, drag + road


def test_run_up_accelerates_as_newton_says():
    scn, cm, outs = _run(SCENARIOS / "mt_runup_3rd_vehicle.yaml", 1.0)
    j, load = _referred(scn)
    alpha = (scn.engine.mean_torque_nm - load) / j  # rad/s^2 at the crank
    v = cm.body_index("vehicle")
    w_v = np.array([o.speed_rad_s[v] for o in outs])
    t = np.array([o.time_s for o in outs])
    slope = np.polyfit(t, w_v, 1)[0]  # the vehicle body filters the firing harmonics out
    r_w = w_v[0] / outs[0].speed_rad_s[cm.body_index("flywheel")]
    assert slope / r_w == pytest.approx(alpha, rel=0.02)
    assert alpha * 30 / math.pi == pytest.approx(50.0, rel=0.2)  # the scenario's stated ~50 rpm/s


@pytest.mark.parametrize("rpm", [850, 950])
def test_steady_points_hold_their_speed(rpm):
    scn, cm, outs = _run(SCENARIOS / f"mt_rattle_3rd_vehicle_{rpm}rpm.yaml", 1.5)
    v = cm.body_index("vehicle")
    w_v = np.array([o.speed_rad_s[v] for o in outs[500:]])
    nominal = outs[0].speed_rad_s[v]
    assert abs(w_v.mean() / nominal - 1.0) < 2e-3


def test_overdrive_pair_rattles_at_950_rpm():
    """Table 2, 950 rpm: 'severe rattle' in the vehicle. The calibration targets its level; that the
    pair leaves and re-enters the flank again and again is what any calibrated model must show."""
    scn, cm, outs = _run(SCENARIOS / "mt_rattle_3rd_vehicle_950rpm.yaml", 2.0)
    j = list(cm.mesh_names).index("gear_unloaded")
    x_b = next(c.half_backlash_m for c in scn.model.couplings if c.name == "gear_unloaded")
    disp = np.concatenate([o.mesh_displacement_m[:, j] for o in outs if o.time_s > scn.indices.skip_s])
    imp = classify_impacts(disp, x_b)
    assert imp.condition in ("single-sided", "double-sided")
    assert imp.impact_count >= 47  # at least one impact per firing period (47.5 Hz) over the second analysed


def test_run_up_rattles_at_950_rpm_and_not_at_850(tmp_path):
    """Table 2 as the vehicle was measured: a 3rd-gear run-up, 'no rattle' at 850 rpm, 'severe
    rattle' at 950 rpm. The model's overdrive pair, order tracked in windows of 4 engine cycles,
    must impact in a window around 950 rpm; 850 rpm is reported as the model's prediction (in
    contact: docs/seed_004_fit.md), and checked here so that a change to it is seen."""
    from transmission_sim.analysis.order_tracking import order_track_from_bag
    from transmission_sim.simulate import simulate

    scn = load_scenario(SCENARIOS / "mt_runup_3rd_vehicle.yaml", overrides={"run.duration_s": 4.8})
    simulate(scn, tmp_path / "bag")
    table = order_track_from_bag(tmp_path / "bag")
    od = [m.name for m in table.windows[0].meshes].index("gear_unloaded")

    def condition_near(rpm: float) -> str:
        w = min(table.windows, key=lambda w: abs(w.engine_speed_mean_rpm - rpm))
        assert abs(w.engine_speed_mean_rpm - rpm) < 20.0, (rpm, w.engine_speed_mean_rpm)
        return w.meshes[od].impact_condition

    assert condition_near(950.0) in ("single-sided", "double-sided")
    assert condition_near(850.0) == "none"
