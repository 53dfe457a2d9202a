#!/usr/bin/env python3
"""Seed 004 in the vehicle: the fitted 6-DOF gearbox plus the driveline the paper leaves out.

004 compares its reduced model with a 3rd-gear run-up of the vehicle (Table 2) and names what the
model lacks: "the driveline and vehicle inertias are not considered". This tool builds that
driveline around the gearbox of ``config/models/mt_3rd_overdrive.yaml`` (the Table 3 fit of
``tools/fit_mt_rattle.py``, copied unchanged except for the clutch damper's drive stage) and writes

- ``config/models/mt_3rd_vehicle.yaml``: gearbox + propshaft (two U-joints) + final drive + half
  shafts + rear wheels + tyres + vehicle with rolling resistance and aerodynamic drag, and the
  firing torque of 004 eq. 21 with 24 harmonics whose amplitude depends on speed and load;
- ``config/scenarios/mt_rattle_3rd_vehicle_950rpm.yaml`` (the default demo) and ``..._850rpm.yaml``:
  the two engine speeds of Table 2 held steady (a road grade takes the engine torque);
- ``config/scenarios/mt_runup_3rd_vehicle.yaml``: the 3rd-gear run-up itself, 750 rpm upwards at a
  constant engine torque on a level road;
- ``config/studies/seed004_vehicle_td4_drag.yaml``: 004 Table 5's c_4 rows on the 950 rpm vehicle.

Calibrated (two numbers, both on the 950 rpm row of Table 2, the "severe rattle" speed):

1. the clutch damper's drive-stage stiffness k_c2: the drive-stage clutch mode of the vehicle
   driveline (flywheel against gearbox, the vehicle held by the half shafts) is put on the 950 rpm
   firing frequency, 47.5 Hz: Table 2's levels peak at 950 rpm, and the paper explains the
   "acceleration burst ... at 950 rpm" by the vehicle, not by the gearbox;
2. the gas part A_x of the firing-torque amplitude: bisected (``--calibrate``) so that the
   overdrive pair's peak-to-peak relative acceleration at 950 rpm equals the vehicle's 863 m/s^2.

Everything else is a prediction: the 850 rpm row, the engaged and headset levels and impact
conditions at 950 rpm, Table 4's overdrive row and Table 5's impact conditions (docs/seed_004_fit.md).

Usage:
    python tools/fit_mt_vehicle.py              # print the derived values and the modes
    python tools/fit_mt_vehicle.py --calibrate  # re-run both calibrations (about 15 s)
    python tools/fit_mt_vehicle.py --compare    # the 950 rpm point with and without the driveline
    python tools/fit_mt_vehicle.py --write      # write the model, the scenarios and the study
"""
from __future__ import annotations

import argparse
import functools
import math
import sys
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
sys.path.insert(0, str(REPO / "tools"))

from fit_mt_rattle import base_radius_m, yfloat  # noqa: E402 - the 6-DOF files' gear geometry and YAML float form

GEARBOX_PATH = REPO / "config" / "models" / "mt_3rd_overdrive.yaml"
MODEL_PATH = REPO / "config" / "models" / "mt_3rd_vehicle.yaml"
SCENARIO_DIR = REPO / "config" / "scenarios"
STUDY_PATH = REPO / "config" / "studies" / "seed004_vehicle_td4_drag.yaml"

RPM = math.pi / 30.0
G = 9.80665

# --- vehicle (004 Table 1: light truck 3/4 ton, V6 turbo diesel, rear-wheel drive, two U-joints) --
# Chosen values for a vehicle of that class; 004 gives none of them.
VEHICLE_MASS_KG = 2700.0
ROLLING_RADIUS_M = 0.38
ROLLING_RESISTANCE = 0.012
DRAG_AREA_M2 = 0.45 * 3.2           # C_d * A
AIR_DENSITY = 1.2
AXLE_TEETH = (11, 41)               # hypoid pinion / ring: 3.727
AXLE_MODULE_M = 4.5e-3              # spur stand-in for the hypoid set: base radius = m z cos(20 deg) / 2 (fit_mt_rattle)
AXLE_MESH_STIFFNESS = 6.0e8         # N/m
AXLE_HALF_BACKLASH_M = 1.0e-4
PROPSHAFT_STIFFNESS = 2.0e4         # N m/rad: steel tube 76 x 2 mm, 1.3 m (GJ/L 3.9e4) in series with U-joints and pinion
PROPSHAFT_DAMPING = 2.0
PINION_INERTIA = 0.02               # kg m^2: pinion, yoke, half the propshaft
DIFF_INERTIA = 0.06                 # ring gear, case, differential gears
HALFSHAFT_STIFFNESS = 1.6e4         # both axle shafts together (locked differential, straight ahead), 8e3 each
HALFSHAFT_DAMPING = 10.0
WHEEL_INERTIA = 4.0                 # both rear wheels with tyres and brake drums
FRONT_WHEEL_INERTIA = 3.0           # both front wheels, on the vehicle body
TYRE_STIFFNESS = 8.0e4              # both tyres, torsional (sidewall) stiffness, N m/rad
TYRE_SLIP_STIFFNESS_PER_LOAD = 15.0  # C_kappa / F_z of each tyre (-)
REAR_AXLE_LOAD_SHARE = 0.5

# --- engine and operating point ------------------------------------------------------------------
ENGINE_TORQUE_NM = 100.0            # light acceleration: a third of a ~300 N m V6 diesel
ENGINE_MAX_TORQUE_NM = 300.0        # throttle x = T_m / T_max drives the gas part of the firing torque
FIRINGS_PER_REV = 3                 # V6 four-stroke
N_HARMONICS = 24                    # 004 eq. 21
HARMONIC_DECAY = 1.0                # T_pj = T_p1 / j, as the 6-DOF scenarios
# reciprocating inertia, 3rd crank order of six cylinders: 6 * (3 lambda / 4) * m_rec * r^2 * omega^2
RECIP_MASS_KG, CRANK_RADIUS_M, CON_ROD_RATIO = 1.1, 0.046, 0.30
AMPLITUDE_PER_SPEED2 = 6 * 0.75 * CON_ROD_RATIO * RECIP_MASS_KG * CRANK_RADIUS_M**2  # N m s^2
STEADY_RPM = (950.0, 850.0)
RUNUP_START_RPM = 750.0
RUNUP_DURATION_S = 10.0

# --- calibration (docs/seed_004_fit.md, "Vehicle driveline") ------------------------------------
CALIBRATION_RPM = 950.0
TARGET_OD_PTP_M_S2 = 863.0          # 004 Table 2, 950 rpm, overdrive pair (vehicle)
CLUTCH_MODE_TARGET_HZ = CALIBRATION_RPM / 60.0 * FIRINGS_PER_REV  # 47.5 Hz
CALIBRATION_DURATION_S, CALIBRATION_SKIP_S = 3.0, 1.0
#: Results of --calibrate, written into the files (rounded): re-run it after changing anything above.
STAGE2_STIFFNESS = 1170.0           # N m/rad (20.4 N m/deg); drive-stage clutch mode, see report()
AMPLITUDE_PER_THROTTLE = 80.0       # N m per unit throttle, A_x (bisection: 80.04)

TD4_PERCENT = (100, 150, 200, 220, 1000)


def throttle() -> float:
    return ENGINE_TORQUE_NM / ENGINE_MAX_TORQUE_NM


@functools.cache
def overall_ratio() -> float:
    """Engine speed / wheel speed in 3rd gear (gearbox ratios from the gearbox model's base radii)."""
    from transmission_sim.model import load_model
    from transmission_sim.model.kinematics import rigid_ratios

    gearbox = load_model(GEARBOX_PATH)
    r, _ = rigid_ratios(gearbox, "flywheel")
    return float(1.0 / r[list(gearbox.body_names).index("output")]) * AXLE_TEETH[1] / AXLE_TEETH[0]


def _model(tree: dict) -> object:
    """A model description from a parsed model mapping (no file)."""
    from transmission_sim.model.schema import model_from_dict

    return model_from_dict(tree, file="<tools/fit_mt_vehicle.py>")


def balancing_load_nm(model: object, engine_rpm: float, body: str, extra_w: float = 0.0) -> float:
    """Constant load torque on ``body`` (N m) that holds ``engine_rpm`` steady at the engine torque:
    the power balance sum_i T_i omega_i = T_L omega_body over the rigid speeds (drags, air drag),
    less ``extra_w`` (W) of further dissipation."""
    from transmission_sim.model import compile_model
    from transmission_sim.model.initial import mean_torques
    from transmission_sim.model.kinematics import rigid_ratios

    cm = compile_model(model)
    r, _ = rigid_ratios(model, "flywheel")
    w = r * engine_rpm * RPM
    return float((np.dot(mean_torques(cm, "flywheel", ENGINE_TORQUE_NM, w), w) - extra_w) / w[cm.body_index(body)])


def wheel_speed_rad_s(engine_rpm: float) -> float:
    return engine_rpm * RPM / overall_ratio()


def rolling_torque_nm() -> float:
    """Rolling resistance at the wheels (N m): f_r m g r_w."""
    return ROLLING_RESISTANCE * VEHICLE_MASS_KG * G * ROLLING_RADIUS_M


def aero_coefficient_nms_rad() -> float:
    """Aerodynamic drag linearised at 950 rpm in 3rd (N m s/rad at the wheel): F = 1/2 rho C_d A v^2
    -> T = r_w F = c omega_w with c = 1/2 rho C_d A r_w^3 omega_w0 (exact at omega_w0)."""
    w0 = wheel_speed_rad_s(CALIBRATION_RPM)
    return 0.5 * AIR_DENSITY * DRAG_AREA_M2 * ROLLING_RADIUS_M**3 * w0


def tyre_damping_nms_rad() -> float:
    """Linearised slip damping of both rear tyres at 950 rpm: r_w^2 C_kappa / v (N m s/rad)."""
    fz = REAR_AXLE_LOAD_SHARE * VEHICLE_MASS_KG * G / 2.0
    c_kappa = 2 * TYRE_SLIP_STIFFNESS_PER_LOAD * fz
    v = wheel_speed_rad_s(CALIBRATION_RPM) * ROLLING_RADIUS_M
    return ROLLING_RADIUS_M**2 * c_kappa / v


def gearbox_lines() -> tuple[list[str], list[str]]:
    """(body lines, coupling lines) of the shipped 6-DOF gearbox model, unchanged."""
    text = GEARBOX_PATH.read_text()
    body_part = text.split("\nbodies:\n", 1)[1].split("\ncouplings:\n", 1)[0]
    coupling_part = text.split("\ncouplings:\n", 1)[1]
    return body_part.rstrip("\n").split("\n"), coupling_part.rstrip("\n").split("\n")


def model_yaml(stage2: float = STAGE2_STIFFNESS, a_x: float = AMPLITUDE_PER_THROTTLE) -> str:
    """Text of config/models/mt_3rd_vehicle.yaml."""
    bodies, couplings = gearbox_lines()
    couplings = [ln.replace("stage2_stiffness_nm_rad: 311.3,", f"stage2_stiffness_nm_rad: {yfloat(stage2)},   # drive stage, calibrated")
                 for ln in couplings]
    if not any("drive stage, calibrated" in ln for ln in couplings):
        raise SystemExit(f"{GEARBOX_PATH}: the clutch line with stage2_stiffness_nm_rad: 311.3 was not found")
    zp, zr = AXLE_TEETH
    i_vehicle = VEHICLE_MASS_KG * ROLLING_RADIUS_M**2 + FRONT_WHEEL_INERTIA
    return (
        "# Seed 004 in the vehicle: the 6-DOF gearbox of mt_3rd_overdrive.yaml (Table 3 fit) plus the\n"
        "# driveline 004 leaves out (\"the driveline and vehicle inertias are not considered\"):\n"
        "# propshaft with two U-joints, hypoid final drive, half shafts, rear wheels, tyres, vehicle with\n"
        "# rolling resistance and aerodynamic drag (004 Table 1: light truck 3/4 ton, V6 turbo diesel, RWD),\n"
        "# and the firing torque of 004 eq. 21 with 24 harmonics (amplitude by speed and load).\n"
        "# GENERATED by tools/fit_mt_vehicle.py --write; do not edit by hand (tests compare).\n"
        "# Calibrated on 004 Table 2 at 950 rpm: clutch drive stage k_c2 (clutch mode on the 47.5 Hz firing\n"
        "# frequency) and the firing torque's gas part (overdrive pair 863 m/s^2); docs/seed_004_fit.md.\n"
        f"# Overall ratio in 3rd: {overall_ratio():.4f} (gearbox 1.466 x axle {zr}/{zp}).\n"
        "name: mt_3rd_vehicle\n"
        "description: >-\n"
        "  Seed 004 light truck in 3rd gear: 6-DOF gearbox (3rd engaged, overdrive unloaded) with\n"
        "  propshaft, final drive, half shafts, wheels, tyres and vehicle; 24-harmonic firing torque.\n"
        'source: "seed 004 eq. 1-23, Table 3 (gearbox fit), Table 2 (calibration at 950 rpm), Table 1 (vehicle class)"\n'
        "bodies:\n"
        + "\n".join(bodies) + "\n"
        f"  - {{name: pinion, inertia_kg_m2: {yfloat(PINION_INERTIA)}}}     # axle pinion, yoke, half the propshaft\n"
        f"  - {{name: diff, inertia_kg_m2: {yfloat(DIFF_INERTIA)}}}       # ring gear, case and differential gears\n"
        f"  - {{name: wheels, inertia_kg_m2: {yfloat(WHEEL_INERTIA)}}}      # both rear wheels + tyres + drums\n"
        f"  - {{name: vehicle, inertia_kg_m2: {yfloat(i_vehicle)}}}  # m r_w^2 = {VEHICLE_MASS_KG:g} * {ROLLING_RADIUS_M:g}^2, + front wheels\n"
        "couplings:\n"
        + "\n".join(couplings) + "\n"
        "  # --- driveline (not in 004; values for a vehicle of the Table 1 class, docs/seed_004_fit.md)\n"
        "  - {type: shaft, name: propshaft, body_a: output, body_b: pinion,\n"
        f"     stiffness_nm_rad: {yfloat(PROPSHAFT_STIFFNESS)}, damping_nms_rad: {yfloat(PROPSHAFT_DAMPING)}}}\n"
        f"  - {{type: gear_mesh, name: final_drive, body_a: pinion, body_b: diff,   # hypoid {zr}/{zp} as a spur pair\n"
        f"     base_radius_a_m: {yfloat(base_radius_m(zp, AXLE_MODULE_M))}, base_radius_b_m: {yfloat(base_radius_m(zr, AXLE_MODULE_M))}, "
        f"teeth_a: {zp}, teeth_b: {zr},\n"
        f"     stiffness_n_m: {yfloat(AXLE_MESH_STIFFNESS)}, damping_ratio: 0.05,\n"
        f"     half_backlash_m: {yfloat(AXLE_HALF_BACKLASH_M)}, stiffness_harmonics: [], contact: smoothed, sigma_1_m: 1.0e+10}}\n"
        "  - {type: shaft, name: halfshafts, body_a: diff, body_b: wheels,   # both sides, straight ahead\n"
        f"     stiffness_nm_rad: {yfloat(HALFSHAFT_STIFFNESS)}, damping_nms_rad: {yfloat(HALFSHAFT_DAMPING)}}}\n"
        "  - {type: shaft, name: tyres, body_a: wheels, body_b: vehicle,   # sidewall spring; slip damping r^2 C_kappa / v at 950 rpm\n"
        f"     stiffness_nm_rad: {yfloat(TYRE_STIFFNESS)}, damping_nms_rad: {yfloat(tyre_damping_nms_rad())}}}\n"
        f"  - {{type: load_torque, name: road_load, body: vehicle, torque_nm: {yfloat(rolling_torque_nm())}}}"
        f"   # rolling resistance f_r m g r_w, f_r = {ROLLING_RESISTANCE:g}; a grade adds to it\n"
        f"  - {{type: viscous_load, name: air_drag, body: vehicle, coefficient_nms_rad: {yfloat(aero_coefficient_nms_rad())}}}"
        "   # 1/2 rho C_d A v^2, linearised at 950 rpm\n"
        "  # --- engine: 004 eq. 21, T_p1 = A_x * throttle + A_w * omega^2, T_pj = T_p1 / j\n"
        f"  - {{type: firing_torque, name: firing, body_a: flywheel, firings_per_revolution: {FIRINGS_PER_REV}, harmonics: {N_HARMONICS},\n"
        f"     amplitude_nm: 0.0, amplitude_per_throttle_nm: {yfloat(a_x)},   # gas part, calibrated\n"
        f"     amplitude_per_speed2_nm_s2: {yfloat(AMPLITUDE_PER_SPEED2)},   # 6 (3 lambda / 4) m_rec r^2: reciprocating inertia\n"
        f"     decay_exponent: {yfloat(HARMONIC_DECAY)}, phase_rad: 1.5708}}\n"
    )


def steady_load_nm(engine_rpm: float, c4_scale: float = 1.0) -> float:
    """Road-load torque at the vehicle (N m, rolling + grade) that holds ``engine_rpm`` steady at the
    engine torque, with c_4 scaled by ``c4_scale`` (:func:`balancing_load_nm`)."""
    import yaml

    from transmission_sim.model.kinematics import rigid_ratios

    tree = yaml.safe_load(model_yaml())
    next(c for c in tree["couplings"] if c["name"] == "road_load")["torque_nm"] = 0.0
    model = _model(tree)
    c4 = next(c.coefficient_nms_rad for c in model.couplings if c.name == "drag_unloaded")
    r, _ = rigid_ratios(model, "flywheel")
    names = list(model.body_names)
    dw = (r[names.index("unloaded")] - r[names.index("output")]) * engine_rpm * RPM
    extra = (c4_scale - 1.0) * c4 * dw**2  # the larger T_D4's extra power
    return balancing_load_nm(model, engine_rpm, "vehicle", extra)


def grade_rad(load_nm: float) -> float:
    """Road grade (rad) that the part of ``load_nm`` above the rolling resistance stands for."""
    return math.asin((load_nm - rolling_torque_nm()) / (VEHICLE_MASS_KG * G * ROLLING_RADIUS_M))


_RUN = (
    "run:\n"
    "  duration_s: {duration}\n"
    "  exchange_step_s: 1.0e-3\n"
    "  substep_s: 1.0e-5          # RK4: highest mode 7.6 kHz (gearbox), omega*h = 0.48\n"
    "  output_rate_hz: 20000\n"
    "  contact: exact            # 004 eq. 13, contact instants located inside the substep\n"
    "  sigma_1_m: 1.0e+10\n"
    "  seed: 0\n"
    "  lockstep_timeout_s: 10.0\n"
)


def _engine_and_tcu() -> str:
    return (
        "engine:\n"
        "  body: flywheel\n"
        f"  mean_torque_nm: {yfloat(ENGINE_TORQUE_NM)}     # light acceleration; the alternating part is the model's firing element\n"
        "  harmonics: []\n"
        "tcu:\n"
        "  kind: constant\n"
        f"  command: {{engine_torque_request_nm: .nan, throttle: {yfloat(throttle())}, brake_pressure_pa: 0.0,\n"
        "            clutches: {}, sleeves: {}}\n"
    )


def scenario_texts() -> dict[str, str]:
    """Text of every scenario this tool writes."""
    out = {}
    for rpm in STEADY_RPM:
        load = steady_load_nm(rpm)
        role = ("calibration speed: Table 2 'severe rattle'; the default demo" if rpm == CALIBRATION_RPM
                else "prediction: Table 2 'no rattle' speed")
        name = f"mt_rattle_3rd_vehicle_{rpm:.0f}rpm"
        out[name] = (
            f"# Seed 004 in the vehicle at {rpm:.0f} rpm in 3rd gear, held steady ({role}).\n"
            f"# Engine {ENGINE_TORQUE_NM:g} N m; the road grade of {math.degrees(grade_rad(load)):.2f} deg takes what the drags, rolling\n"
            "# resistance and air drag leave (steady state of a 004 Table 2 run-up point).\n"
            "# GENERATED by tools/fit_mt_vehicle.py --write; see docs/seed_004_fit.md.\n"
            f"name: {name}\n"
            "description: >-\n"
            f"  Seed 004 light truck, 3rd gear, {rpm:.0f} rpm steady at {ENGINE_TORQUE_NM:g} N m (uphill), overdrive unloaded,\n"
            "  with propshaft, axle, wheels and vehicle; 24-harmonic firing torque.\n"
            "model: ../models/mt_3rd_vehicle.yaml\n"
            "overrides:\n"
            f'  "model.couplings.road_load.torque_nm": {yfloat(load)}   # rolling resistance + grade\n'
            + _RUN.format(duration="3.0") + _engine_and_tcu() +
            "initial:\n"
            f"  speed_rpm: {rpm:.0f}\n"
            "  static_equilibrium: true\n"
            "housing:\n"
            "  frf: ../frf/synthetic_mt_housing.yaml\n"
            "  output_rate_hz: 20000\n"
            "indices:\n"
            "  skip_s: 1.0                # start-up transient of the 7, 23 and 47 Hz driveline modes\n"
        )
    out["mt_runup_3rd_vehicle"] = (
        f"# Seed 004 Table 2: 3rd-gear run-up of the light truck from {RUNUP_START_RPM:.0f} rpm on a level road at\n"
        f"# {ENGINE_TORQUE_NM:g} N m engine torque (about 50 rpm/s), through 850 and 950 rpm.\n"
        "# GENERATED by tools/fit_mt_vehicle.py --write; see docs/seed_004_fit.md.\n"
        "#   transmission-sim indices BAG --order-track   # indices against engine speed\n"
        "name: mt_runup_3rd_vehicle\n"
        "description: >-\n"
        f"  Seed 004 light truck, 3rd-gear run-up from {RUNUP_START_RPM:.0f} rpm at {ENGINE_TORQUE_NM:g} N m, overdrive unloaded,\n"
        "  vehicle driveline and 24-harmonic firing torque (004 Table 2).\n"
        "model: ../models/mt_3rd_vehicle.yaml\n"
        + _RUN.format(duration=yfloat(RUNUP_DURATION_S)) + _engine_and_tcu() +
        "initial:\n"
        f"  speed_rpm: {RUNUP_START_RPM:.0f}\n"
        "  static_equilibrium: true   # solved in the uniformly accelerating frame (model/initial.py)\n"
        "housing:\n"
        "  frf: ../frf/synthetic_mt_housing.yaml\n"
        "  output_rate_hz: 20000\n"
        "indices:\n"
        "  skip_s: 0.5\n"
    )
    return out


def study_text() -> str:
    """config/studies/seed004_vehicle_td4_drag.yaml: 004 Table 5's c_4 rows on the 950 rpm vehicle."""
    c4 = 0.0112188
    values = [c4 * p / 100.0 for p in TD4_PERCENT]
    loads = [steady_load_nm(CALIBRATION_RPM, c4_scale=p / 100.0) for p in TD4_PERCENT]
    return (
        "# Seed 004 Table 5 on the vehicle: viscous drag c_4 of the unloaded overdrive gear at 100, 150,\n"
        "# 200, 220 and 1000 % of the baseline, 950 rpm steady in 3rd gear with the vehicle driveline.\n"
        "# The road load moves with c_4 (linked) so that the engine torque still holds 950 rpm.\n"
        "# GENERATED by tools/fit_mt_vehicle.py --write; see docs/seed_004_fit.md.\n"
        "#   transmission-sim sweep --study config/studies/seed004_vehicle_td4_drag.yaml --out /tmp/td4v\n"
        "name: seed004_vehicle_td4_drag\n"
        "description: >-\n"
        "  Seed 004 Table 5 rows (c_4 at 100-1000 %) on the 950 rpm vehicle driveline: impact conditions\n"
        "  and relative accelerations per mesh (predictions; nothing here was calibrated).\n"
        "scenario: ../scenarios/mt_rattle_3rd_vehicle_950rpm.yaml\n"
        "mode: grid\n"
        "ensemble: 5                  # perturbed members per point (docs/reports_and_sweeps.md); this point is periodic, not chaotic\n"
        "trend: [gear_unloaded.rattle_index_w, overall_rattle_index_sqrt_w]\n"
        "duration_s: 3.0\n"
        "set:\n"
        "  indices.skip_s: 1.0\n"
        "parameters:\n"
        "  - path: model.couplings.drag_unloaded.coefficient_nms_rad\n"
        f"    values: [{', '.join(yfloat(v) for v in values)}]\n"
        "    linked:\n"
        f"      model.couplings.road_load.torque_nm: [{', '.join(yfloat(v) for v in loads)}]\n"
    )


def write_all() -> list[Path]:
    MODEL_PATH.write_text(model_yaml())
    paths = [MODEL_PATH]
    for name, text in scenario_texts().items():
        p = SCENARIO_DIR / f"{name}.yaml"
        p.write_text(text)
        paths.append(p)
    STUDY_PATH.write_text(study_text())
    paths.append(STUDY_PATH)
    return paths


def drive_stage_modes_hz(stage2: float = STAGE2_STIFFNESS) -> list[float]:
    """Natural frequencies (Hz) of the vehicle model linearised in the clutch's drive stage."""
    import yaml

    from transmission_sim.model import modal_analysis

    tree = yaml.safe_load(model_yaml(stage2=stage2))
    clutch = next(c for c in tree["couplings"] if c["name"] == "clutch")
    clutch["stage1_stiffness_nm_rad"] = stage2  # modal_analysis linearises on stage 1
    return [float(f) for f in modal_analysis(_model(tree)).frequencies_hz]


def steady_indices(model_text: str, scenario_text: str, overrides: dict | None = None) -> dict[str, tuple[float, str]]:
    """{mesh: (peak-to-peak relative acceleration (m/s^2), impact condition)} of a run of the scenario
    text (its ``model:`` line must read ``m.yaml``) with the model text: offline, nothing kept,
    ``CALIBRATION_DURATION_S`` long, the first ``CALIBRATION_SKIP_S`` skipped."""
    import tempfile

    from transmission_sim.analysis.indices import classify_impacts, peak_to_peak
    from transmission_sim.model import build_simulator, compile_scenario, load_scenario

    with tempfile.TemporaryDirectory() as tmp:
        (Path(tmp) / "m.yaml").write_text(model_text)
        (Path(tmp) / "s.yaml").write_text(scenario_text.replace("frf: ../frf/synthetic_mt_housing.yaml", "frf: null"))
        scn = load_scenario(Path(tmp) / "s.yaml", overrides={"run.duration_s": CALIBRATION_DURATION_S, **(overrides or {})})
    cm = compile_scenario(scn)
    sim = build_simulator(scn, cm)
    acc, disp = [], []
    for k in range(scn.run.n_steps):
        out = sim.step(scn.engine_input(k, k * scn.run.exchange_step_s), scn.tcu_input(k, 0.0))
        if out.time_s > CALIBRATION_SKIP_S:
            acc.append(out.mesh_acceleration_m_s2)
            disp.append(out.mesh_displacement_m)
    a, d = np.concatenate(acc), np.concatenate(disp)
    x_b = {c.name: c.half_backlash_m for c in scn.model.couplings if c.TYPE == "gear_mesh"}
    return {n: (peak_to_peak(a[:, j]), classify_impacts(d[:, j], x_b[n]).condition) for j, n in enumerate(cm.mesh_names)}


def _vehicle_scenario(rpm: float) -> str:
    return scenario_texts()[f"mt_rattle_3rd_vehicle_{rpm:.0f}rpm"].replace("../models/mt_3rd_vehicle.yaml", "m.yaml")


def od_ptp_m_s2(a_x: float, rpm: float = CALIBRATION_RPM) -> tuple[float, str]:
    """(p-p relative acceleration of the overdrive pair (m/s^2), its impact condition) of the steady
    run at ``rpm`` with gas part ``a_x``."""
    return steady_indices(model_yaml(a_x=a_x), _vehicle_scenario(rpm))["gear_unloaded"]


def without_driveline() -> tuple[str, float]:
    """(model text, output load (N m)) of the vehicle model with the driveline removed: the six
    gearbox bodies, their couplings and the firing torque, and the road load of the 950 rpm point
    carried by the output shaft directly (the power balance at the rigid speeds)."""
    import yaml

    m = yaml.safe_load(model_yaml())
    gearbox = {b["name"] for b in yaml.safe_load(GEARBOX_PATH.read_text())["bodies"]}
    m["bodies"] = [b for b in m["bodies"] if b["name"] in gearbox]
    m["couplings"] = [c for c in m["couplings"]
                      if {c.get("body", c.get("body_a")), c.get("body_b", "ground")} <= gearbox | {"ground"}]
    m["couplings"].append({"type": "load_torque", "name": "road_load", "body": "output", "torque_nm": 0.0})
    load = balancing_load_nm(_model(m), CALIBRATION_RPM, "output")
    return yaml.safe_dump(m, sort_keys=False), load


def compare() -> str:
    """The 950 rpm point with the driveline, without it, and the shipped reduced model."""
    rows = [("vehicle model (mt_rattle_3rd_vehicle_950rpm)", steady_indices(model_yaml(), _vehicle_scenario(CALIBRATION_RPM)))]
    text, load = without_driveline()
    rows.append((f"driveline removed, {load:.1f} N m on the output",
                 steady_indices(text, _vehicle_scenario(CALIBRATION_RPM), {"model.couplings.road_load.torque_nm": load})))
    reduced = (SCENARIO_DIR / "mt_rattle_3rd_overdrive.yaml").read_text().replace("../models/mt_3rd_overdrive.yaml", "m.yaml")
    rows.append(("reduced model (mt_rattle_3rd_overdrive)", steady_indices(GEARBOX_PATH.read_text(), reduced)))
    lines = ["p-p relative acceleration (m/s^2) and impact condition at 950 rpm:"]
    for label, res in rows:
        lines.append(f"  {label}: " + ", ".join(f"{n} {v[0]:.4g} {v[1]}" for n, v in res.items()))
    return "\n".join(lines)


def calibrate_stage2() -> float:
    """k_c2 (N m/rad) whose drive-stage clutch mode (the third mode) is at the 950 rpm firing frequency."""
    from scipy.optimize import brentq

    return float(brentq(lambda k: drive_stage_modes_hz(k)[2] - CLUTCH_MODE_TARGET_HZ, 400.0, 4000.0, xtol=0.5))


def calibrate() -> float:
    """Bisect A_x (N m per unit throttle) for the overdrive pair's 863 m/s^2 at 950 rpm."""
    lo, hi = 40.0, 100.0
    for _ in range(12):
        mid = 0.5 * (lo + hi)
        ptp, cond = od_ptp_m_s2(mid)
        print(f"  A_x = {mid:8.3f} N m: overdrive {ptp:9.1f} m/s^2, {cond}", flush=True)
        lo, hi = (mid, hi) if ptp < TARGET_OD_PTP_M_S2 else (lo, mid)
    return 0.5 * (lo + hi)


def report() -> str:
    w950 = CALIBRATION_RPM * RPM
    import yaml

    firing = next(c for c in _model(yaml.safe_load(model_yaml())).couplings if c.name == "firing")
    t_p1 = firing.first_amplitude_nm(w950, throttle())  # the element's own amplitude law
    f = drive_stage_modes_hz()
    lines = [
        f"overall ratio 3rd {overall_ratio():.4f}; wheel speed at 950 rpm {wheel_speed_rad_s(950):.3f} rad/s "
        f"({wheel_speed_rad_s(950) * ROLLING_RADIUS_M * 3.6:.1f} km/h)",
        f"rolling resistance {rolling_torque_nm():.2f} N m at the wheels; air drag c = {aero_coefficient_nms_rad():.4g} N m s/rad; "
        f"tyre slip damping {tyre_damping_nms_rad():.4g} N m s/rad",
        *(f"steady {rpm:.0f} rpm: road load {steady_load_nm(rpm):.2f} N m (grade {math.degrees(grade_rad(steady_load_nm(rpm))):.3f} deg)"
          for rpm in STEADY_RPM),
        f"firing torque at 950 rpm: T_p1 = {AMPLITUDE_PER_THROTTLE:g} * {throttle():.4f} + {AMPLITUDE_PER_SPEED2:.4g} * {w950:.2f}^2 "
        f"= {t_p1:.2f} N m (gas {AMPLITUDE_PER_THROTTLE * throttle():.2f}, inertia {AMPLITUDE_PER_SPEED2 * w950**2:.2f})",
        f"drive-stage modes (k_c2 = {STAGE2_STIFFNESS:g} N m/rad): " + ", ".join(f"{x:.1f}" for x in f[:6]) + " Hz"
        f" (target clutch mode {CLUTCH_MODE_TARGET_HZ:.1f} Hz)",
    ]
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--write", action="store_true", help="write the model, the scenarios and the study")
    ap.add_argument("--calibrate", action="store_true", help="re-run both calibrations")
    ap.add_argument("--compare", action="store_true", help="the 950 rpm point with and without the driveline")
    args = ap.parse_args(argv)
    print(report())
    if args.calibrate:
        print(f"calibrated k_c2 = {calibrate_stage2():.1f} N m/rad (clutch mode {CLUTCH_MODE_TARGET_HZ:.1f} Hz)")
        print(f"calibrated A_x = {calibrate():.3f} N m per unit throttle")
    if args.compare:
        print(compare())
    if args.write:
        for p in write_all():
            print(f"wrote {p.relative_to(REPO)}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
