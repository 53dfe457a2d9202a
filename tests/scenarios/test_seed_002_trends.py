"""Seed 002 Section 3.3 trends on the 5th idle pair: the drag threshold and the shipped studies.

Expectations come from the physics of an idle wheel in its backlash and from 002's text, not from
earlier outputs:

- **Drag threshold** (quasi-static, no oil film): a drag torque T_d decelerates the free wheel by
  T_d / I_5. The pinion pushes the wheel on its drive flank and decelerates at most at the
  wheel-side acceleration amplitude alpha_w = alpha_in * r_a / r_b of the 50 Hz excitation. If
  T_d > I_5 alpha_w the drag keeps the wheel on the flank (no separation, no rattle); if
  T_d < I_5 alpha_w the pinion runs away from it every cycle. T_d is computed here by hand from
  002 eq. 10-15 and the model file's geometry at the rigid operating speeds; alpha_in from the
  rigid input inertia that the bench's order torque I_dyno * A accelerates.
- **002 Section 3.3** (Figures 18-21): rattle falls with oil viscosity and with drag torque ("a
  larger drag torque can effectively suppress the rattling"), and rises with the idle-gear inertia
  and with the torque fluctuation. Each shipped one-axis study must show its trend between its
  first and its last point.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from transmission_sim.analysis.indices import classify_impacts, indices_from_bag
from transmission_sim.analysis.series import read_mesh_series
from transmission_sim.model.scenario import load_scenario
from transmission_sim.model.yamlio import read_yaml
from transmission_sim.simulate import simulate
from transmission_sim.sweep.plan import load_study

REPO = Path(__file__).resolve().parents[2]
SCENARIO = REPO / "config/scenarios/dct_rattle_1st.yaml"
MODEL = REPO / "config/models/dct_002_1st.yaml"
STUDIES = REPO / "config/studies"
A_RAD_S2 = 150.0                 # scale 0.1 of 002 Table 2's 1500 rad/s^2
INPUT_RPM = 1500.0               # 002 Table 2
F_EXC_HZ = 50.0                  # 2nd order at 1500 rpm
GRAVITY = 9.81


def _model_parts() -> tuple[dict, dict]:
    """(bodies by name, couplings by name) of the shipped 1st-gear model file."""
    raw = read_yaml(MODEL)
    bodies = {b["name"]: b for b in raw["bodies"]}
    return bodies, {c["name"]: c for c in raw["couplings"]}


def _drag_torque_nm(w_wheel: float, w_shaft: float) -> float:
    """Drag on the 5th wheel at scale 1 (N m): eq. 13 + 14 against out1, eq. 10-12 against ground."""
    _, c = _model_parts()
    d, ch = c["drag_5"], c["drag_5_churning"]
    nu = d["dynamic_viscosity_pa_s"] / d["density_kg_m3"]
    dn_rpm = (w_wheel - w_shaft) * 30.0 / math.pi
    b, s = d["bearing"], d["synchronizer"]
    t_r = 1e3 * b["lubrication_factor"] * (nu * dn_rpm) ** (2.0 / 3.0) * b["mean_diameter_m"] ** 3  # eq. 13 (SI)
    t_s = (4.0 * math.pi**2 * d["dynamic_viscosity_pa_s"] * s["cone_length_m"] * s["cone_radius_m"] ** 3
           * dn_rpm / (30.0 * s["clearance_m"]))  # eq. 14
    g = ch["churning"]
    r, w = g["pitch_radius_m"], w_wheel
    nu_c = ch["dynamic_viscosity_pa_s"] / ch["density_kg_m3"]
    re = w * r * r / nu_c
    assert re >= 9000.0  # the turbulent branch of eq. 12 applies at 1500 rpm
    fr = w * w * r / GRAVITY
    c_m = (3.644 * (g["immersion_depth_m"] / (2 * r)) ** 0.1 * (g["oil_volume_m3"] / (8 * r**3)) ** -0.35
           * fr**-0.88 * (g["face_width_m"] / (2 * r)) ** 0.85)  # eq. 12
    t_c = 0.5 * ch["density_kg_m3"] * w * w * g["immersed_area_m2"] * r**3 * c_m  # eq. 10
    return t_r + t_s + t_c  # eq. 15


def _operating_point() -> dict[str, float]:
    bodies, c = _model_parts()
    g1, g5 = c["gear_1"], c["gear_5"]
    w_in = INPUT_RPM * math.pi / 30.0
    ratio_5 = g5["base_radius_a_m"] / g5["base_radius_b_m"]   # wheel speed / pinion speed
    ratio_1 = g1["base_radius_a_m"] / g1["base_radius_b_m"]
    w_wheel, w_out = w_in * ratio_5, w_in * ratio_1           # 1st wheel dogged to out1
    # rigid input at 50 Hz: dyno + drum + inner input shaft + the 1st-gear path reflected (the idle
    # wheels float in their backlash; the half shaft's 11 Hz mode isolates the load)
    inertia_in = (sum(bodies[n]["inertia_kg_m2"] for n in ("dyno", "drum", "input1"))
                  + (bodies["wheel1"]["inertia_kg_m2"] + bodies["out1"]["inertia_kg_m2"]) * ratio_1**2)
    alpha_in = A_RAD_S2 * bodies["dyno"]["inertia_kg_m2"] / inertia_in
    t_d = _drag_torque_nm(w_wheel, w_out)
    t_inertia = bodies["gear5"]["inertia_kg_m2"] * alpha_in * ratio_5
    return {"alpha_in": alpha_in, "t_d": t_d, "threshold_scale": t_inertia / t_d}


def _run(tmp: Path, tag: str, overrides: dict) -> Path:
    bag = tmp / tag
    simulate(load_scenario(SCENARIO, overrides=overrides), bag, overrides=overrides)
    return bag


def _amplitude(t: np.ndarray, x: np.ndarray, f_hz: float) -> float:
    """Amplitude of the f_hz component of x(t) by least squares on cos, sin and a line."""
    w = 2 * math.pi * f_hz
    basis = np.column_stack([np.cos(w * t), np.sin(w * t), np.ones_like(t), t - t.mean()])
    coef, *_ = np.linalg.lstsq(basis, x, rcond=None)
    return float(math.hypot(coef[0], coef[1]))


@pytest.fixture(scope="module")
def threshold_runs(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("drag_threshold")
    op = _operating_point()
    out = {}
    for ratio in (0.5, 1.5):
        s = ratio * op["threshold_scale"]
        ovr = {"engine.ramp.from_scale": 0.1, "engine.ramp.to_scale": 0.1,
               "run.duration_s": 1.0, "indices.skip_s": 0.4,
               "model.couplings.gear_5.oil_film.dynamic_viscosity_pa_s": 1e-9,   # no film: the bare threshold
               "model.couplings.drag_5.scale": s, "model.couplings.drag_5_churning.scale": s}
        out[ratio] = (s, _run(tmp, f"ratio_{ratio:g}", ovr))
    return op, out


def test_drag_torque_and_excitation_are_the_hand_computed_ones(threshold_runs):
    op, runs = threshold_runs
    s, bag = runs[1.5]
    series = read_mesh_series(bag, skip_s=0.4)
    cols = [series.coupling_names.index(n) for n in ("drag_5", "drag_5_churning")]
    mean_drag = float(np.mean(series.coupling_torque_nm[:, cols].sum(axis=1)))
    assert mean_drag == pytest.approx(s * op["t_d"], rel=0.02)
    w_in = series.speed_rad_s[:, series.body_names.index("input1")]
    alpha = 2 * math.pi * F_EXC_HZ * _amplitude(series.step_time_s, w_in, F_EXC_HZ)
    assert alpha == pytest.approx(op["alpha_in"], rel=0.03)


def test_drag_above_the_inertia_torque_holds_the_wheel_on_its_flank(threshold_runs):
    _, runs = threshold_runs
    got = {}
    for ratio, (_, bag) in runs.items():
        m = read_mesh_series(bag, skip_s=0.4).mesh("gear_5")
        imp = classify_impacts(m.displacement_m, m.half_backlash_m)
        opening = m.half_backlash_m - float(m.displacement_m.min())   # deepest excursion off the drive flank (m)
        ri = next(x.rattle_index_w for x in indices_from_bag(bag).meshes if x.name == "gear_5")
        got[ratio] = (imp, opening, ri, m.half_backlash_m)
    imp, opening, ri_low, x_b = got[0.5]
    assert opening > 2 * x_b and imp.coast_impacts >= 10   # below the threshold: flies across the gap
    imp, opening, ri_high, x_b = got[1.5]
    assert opening < 0.02 * x_b                            # above: stays on the drive flank (um of mesh vibration)
    assert ri_high < ri_low / 100.0


def _ri_5(tmp: Path, tag: str, overrides: dict) -> float:
    bag = _run(tmp, tag, overrides)
    return next(m.rattle_index_w for m in indices_from_bag(bag).meshes if m.name == "gear_5")


@pytest.mark.parametrize(("study", "direction", "factor"), [
    ("seed002_viscosity", "falls", 1.5),
    ("seed002_drag", "falls", 5.0),
    ("seed002_idle_inertia", "rises", 2.0),
    ("seed002_torque_fluctuation", "rises", 5.0),
])
def test_shipped_study_shows_the_002_trend(tmp_path, study, direction, factor):
    plan = load_study(STUDIES / f"{study}.yaml")
    assert plan.scenario.resolve() == SCENARIO.resolve()
    points = plan.points()
    first = _ri_5(tmp_path, "first", points[0].overrides)
    last = _ri_5(tmp_path, "last", points[-1].overrides)
    if direction == "falls":
        assert last * factor < first, (first, last)
    else:
        assert last > factor * first, (first, last)
