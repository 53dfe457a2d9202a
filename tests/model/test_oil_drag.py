"""Seed 002 lubrication elements: oil film (eq. 7-9), idle-gear drag (eq. 10-15), wet clutch drag
(eq. 16-21), dual-mass flywheel (T_DMF) and the dyno speed hold.

Reference numbers are evaluated from the paper's printed formulas (or by quadrature of its
integrals), not from the element code.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from transmission_sim.model.elements.dual_mass_flywheel import DualMassFlywheel, dual_mass_flywheel_torque
from transmission_sim.model.elements.idle_gear_drag import IdleGearDrag, idle_gear_drag_torque
from transmission_sim.model.elements.oil_film import OilFilm, oil_film_force_loss
from transmission_sim.model.elements.speed_controller import SpeedController, speed_controller_torque
from transmission_sim.model.elements.wet_clutch_drag import WetClutchDrag, wet_clutch_drag_torque
from transmission_sim.model.errors import ModelError
from transmission_sim.model.fields import Fields


def oil_film_force(d, dd, xb, a, b, hmin):
    return oil_film_force_loss(d, dd, xb, a, b, hmin)[0]


U = np.zeros(0)
G = 9.80665


def row(el) -> np.ndarray:
    return np.asarray(el.kernel_row(), dtype=np.float64)


def build(cls, raw, bodies=("gear", "shaft", "drum", "dyno")):
    return cls.from_fields(Fields(raw, "<test>", "couplings[0]"), bodies)


# --- oil film, 002 eq. 7-9 --------------------------------------------------------------------

ETA, L_C, R_EQ, U_E, H_MIN, XB = 0.05, 0.02, 0.01, 5.0, 5.0e-6, 1.0e-4
FILM = OilFilm(
    dynamic_viscosity_pa_s=ETA, contact_length_m=L_C, curvature_radius_m=R_EQ, entrainment_speed_m_s=U_E,
    min_film_m=H_MIN,
)


def eq7(h, dh_dt):
    """002 eq. 7 as printed (h already saturated)."""
    f = 2 * L_C * ETA * R_EQ / h * U_E
    if dh_dt < 0:
        f -= 3 * math.pi * L_C * ETA / math.sqrt(2) * (R_EQ / h) ** 1.5 * dh_dt
    return f


def test_oil_film_at_one_gap():
    p = row(FILM)
    d, dd = 5.0e-5, 0.1  # drive gap 50 um closing at 0.1 m/s, coast gap 150 um opening
    # by hand: A = 2*0.02*0.05*0.01*5 = 1e-4 N m -> 1e-4/5e-5 = 2 N; B = 3 pi/sqrt2 * 1e-3 * 1e-3
    # = 6.6643e-6 -> B * (5e-5)^-1.5 * 0.1 = 1.8850 N; coast film 1e-4/1.5e-4 = 0.6667 N
    assert oil_film_force(d, dd, XB, *p) == pytest.approx(2.0 + 1.88496 - 0.666667, rel=1e-5)
    assert oil_film_force(d, dd, XB, *p) == pytest.approx(eq7(XB - d, -dd) - eq7(XB + d, dd), rel=1e-12)


def test_oil_film_saturation_contact_and_symmetry():
    p = row(FILM)
    # inside h_min the film thickness saturates at h_min (002 eq. 7)
    d = XB - 1.0e-6
    assert oil_film_force(d, 0.2, XB, *p) == pytest.approx(eq7(H_MIN, -0.2) - eq7(XB + d, 0.2), rel=1e-12)
    # drive flank in contact: only the coast film (gap x_b + d) remains (002 eq. 4)
    d = XB + 1.0e-6
    assert oil_film_force(d, 0.2, XB, *p) == pytest.approx(-eq7(XB + d, 0.2), rel=1e-12)
    # centred, at rest: the two entrainment films cancel
    assert oil_film_force(0.0, 0.0, XB, *p) == pytest.approx(0.0, abs=1e-12)
    for d, dd in [(3e-5, 0.05), (-7e-5, 0.3), (9.9e-5, -0.01)]:
        assert oil_film_force(-d, -dd, XB, *p) == pytest.approx(-oil_film_force(d, dd, XB, *p), rel=1e-12)


def test_oil_film_loss_is_squeeze_power():
    p = row(FILM)
    for d in np.linspace(-1.2 * XB, 1.2 * XB, 41):
        for dd in np.linspace(-0.5, 0.5, 21):
            f, loss = oil_film_force_loss(d, dd, XB, *p)
            assert loss >= 0.0
            # what is not lost is the entrainment force, a function of d only
            f0, _ = oil_film_force_loss(d, 0.0, XB, *p)
            assert loss == pytest.approx((f - f0) * dd, rel=1e-9, abs=1e-15)


# --- idle gear drag, 002 eq. 10-15 ------------------------------------------------------------

RHO, MU = 850.0, 0.0255  # nu = 3e-5 m^2/s
CHURN = {"pitch_radius_m": 0.05, "immersed_area_m2": 2.0e-3, "immersion_depth_m": 0.02,
         "oil_volume_m3": 1.0e-3, "face_width_m": 0.02}


def churning_by_hand(w, law=None):
    r = 0.05
    fr = w * w * r / G  # eq. 11
    re = w * r * r / (MU / RHO)  # eq. 12
    law = law or ("laminar" if re <= 6000 else "turbulent")
    if law == "laminar":
        c = 1.366 * (0.02 / (2 * r)) ** 0.45 * (1e-3 / (8 * r**3)) ** 0.1 * fr**-0.6 * re**-0.21
    else:
        c = 3.644 * (0.02 / (2 * r)) ** 0.1 * (1e-3 / (8 * r**3)) ** -0.35 * fr**-0.88 * (0.02 / (2 * r)) ** 0.85
    return 0.5 * RHO * w * w * 2.0e-3 * r**3 * c  # eq. 10


def test_churning_at_one_speed():
    el = build(IdleGearDrag, {"name": "d", "body_a": "gear", "dynamic_viscosity_pa_s": MU, "density_kg_m3": RHO,
                              "churning": CHURN})
    p = row(el)
    # 50 rad/s: Re = 50*0.0025/3e-5 = 4167 (laminar), Fr = 12.75; V/8r^3 = 1, h/2r = 0.2
    # C = 1.366 * 0.2^0.45 * 12.75^-0.6 * 4167^-0.21 = 1.366*0.4847*0.2171*0.1737 = 0.02498
    # T = 0.5*850*2500*2e-3*1.25e-4*C = 0.2656*C = 6.634e-3 N m
    assert idle_gear_drag_torque(0.0, 50.0, 0.0, p, U)[0] == pytest.approx(6.634e-3, rel=1e-3)
    assert idle_gear_drag_torque(0.0, 50.0, 0.0, p, U)[0] == pytest.approx(churning_by_hand(50.0), rel=1e-12)
    # 200 rad/s: Re = 16667 (turbulent branch)
    assert idle_gear_drag_torque(0.0, 200.0, 0.0, p, U)[0] == pytest.approx(churning_by_hand(200.0), rel=1e-12)
    assert idle_gear_drag_torque(0.0, -200.0, 0.0, p, U)[0] == pytest.approx(-churning_by_hand(200.0), rel=1e-12)
    # 80 rad/s: Re = 6667, between the laws (002 gives none): linear in Re between them
    lam = (80.0 * 0.0025 / 3e-5 - 6000.0) / 3000.0
    lo = churning_by_hand(80.0, "laminar")
    hi = churning_by_hand(80.0, "turbulent")
    assert idle_gear_drag_torque(0.0, 80.0, 0.0, p, U)[0] == pytest.approx((1 - lam) * lo + lam * hi, rel=1e-12)
    # linear through zero below 1 rad/s
    t1 = idle_gear_drag_torque(0.0, 1.0, 0.0, p, U)[0]
    assert idle_gear_drag_torque(0.0, 0.25, 0.0, p, U)[0] == pytest.approx(0.25 * t1, rel=1e-12)


def test_churning_needs_ground():
    with pytest.raises(ModelError, match="churning"):
        build(IdleGearDrag, {"name": "d", "body_a": "gear", "body_b": "shaft", "dynamic_viscosity_pa_s": MU,
                             "density_kg_m3": RHO, "churning": CHURN})


def test_bearing_and_cone_shear_relative_speed():
    el = build(IdleGearDrag, {"name": "d", "body_a": "gear", "body_b": "shaft", "dynamic_viscosity_pa_s": MU,
                              "density_kg_m3": RHO,
                              "bearing": {"lubrication_factor": 3.0, "mean_diameter_m": 0.03}})
    p = row(el)
    # gear 300 rad/s on a shaft at 200 rad/s: dN = 100*30/pi = 954.9 rpm, nu*dN = 0.02865 >= 0.002
    t_hand = 1e3 * 3.0 * (3e-5 * 954.93) ** (2 / 3) * 0.03**3  # eq. 13 = 7.583e-3 N m
    t, loss = idle_gear_drag_torque(0.0, 300.0, 200.0, p, U)
    assert t == pytest.approx(7.583e-3, rel=1e-3)
    assert t == pytest.approx(t_hand * math.tanh(100.0), rel=1e-5)
    assert loss == pytest.approx(t * 100.0, rel=1e-12)
    # 5 rad/s slip: nu*dN = 1.43e-3 < 0.002 -> 16 f0 d_m^3 = 1.296e-3 N m (times tanh(5/1))
    t_low = 16 * 3.0 * 0.03**3 * math.tanh(5.0)
    assert idle_gear_drag_torque(0.0, 205.0, 200.0, p, U)[0] == pytest.approx(t_low, rel=1e-12)

    el = build(IdleGearDrag, {"name": "d", "body_a": "gear", "body_b": "shaft", "dynamic_viscosity_pa_s": MU,
                              "density_kg_m3": RHO,
                              "synchronizer": {"cone_length_m": 0.01, "cone_radius_m": 0.04, "clearance_m": 1e-4}})
    p = row(el)
    dn = 100.0  # rpm
    t_hand = 4 * math.pi**2 * MU * 0.01 * 0.04**3 * dn / (30 * 1e-4)  # eq. 14 as printed = 2.148e-2 N m
    assert idle_gear_drag_torque(0.0, 200.0 + dn * math.pi / 30, 200.0, p, U)[0] == pytest.approx(t_hand, rel=1e-12)
    assert t_hand == pytest.approx(2.148e-2, rel=1e-3)


def test_idle_gear_drag_sum_scale_and_loss_grid():
    base = {"name": "d", "body_a": "gear", "dynamic_viscosity_pa_s": MU, "density_kg_m3": RHO,
            "churning": CHURN, "bearing": {"lubrication_factor": 3.0, "mean_diameter_m": 0.03},
            "synchronizer": {"cone_length_m": 0.01, "cone_radius_m": 0.04, "clearance_m": 1e-4}}
    parts = []
    for key in ("churning", "bearing", "synchronizer"):
        raw = {k: v for k, v in base.items() if k not in {"churning", "bearing", "synchronizer"} - {key}}
        parts.append(row(build(IdleGearDrag, raw)))
    full = row(build(IdleGearDrag, base))
    scaled = row(build(IdleGearDrag, {**base, "scale": 2.5}))
    for w in np.linspace(-400.0, 400.0, 81):
        t, loss = idle_gear_drag_torque(0.0, w, 0.0, full, U)
        t_sum = sum(idle_gear_drag_torque(0.0, w, 0.0, q, U)[0] for q in parts)
        assert t == pytest.approx(t_sum, rel=1e-12, abs=1e-18)  # eq. 15
        assert idle_gear_drag_torque(0.0, w, 0.0, scaled, U)[0] == pytest.approx(2.5 * t, rel=1e-12, abs=1e-18)
        assert loss >= 0.0


# --- wet clutch drag, 002 eq. 16-21 -----------------------------------------------------------

WCD = {"name": "k2", "body_a": "drum", "body_b": "shaft", "inner_radius_m": 0.06, "outer_radius_m": 0.085,
       "friction_faces": 8, "clearance_m": 1.5e-4, "oil_flow_m3_s": 4.0e-7, "dynamic_viscosity_pa_s": 0.02,
       "density_kg_m3": 850.0, "mist_viscosity_pa_s": 1.8e-5}


def clutch_by_quadrature(dw, w=0.0):
    """002 eq. 16-21 with the integrals of eq. 18 and 20 done numerically."""
    ri, ro, n, h, q, eta, rho, eta_m = 0.06, 0.085, 8, 1.5e-4, 4.0e-7, 0.02, 850.0, 1.8e-5
    d = w * w + w * dw + 0.3 * dw * dw
    ru = math.sqrt(6 * q * eta / (rho * math.pi * h**3 * d))  # eq. 16
    rs = min(max(ru, ri), ro)  # eq. 16
    t = math.pi * eta * dw * n / (2 * h) * (rs**4 - ri**4)  # eq. 17
    r = np.linspace(rs, ro, 20001)
    phi = 6 * eta * q / (rho * math.pi * r**2 * h**3 * d)  # eq. 19
    t += 2 * math.pi * eta * dw * n / h * np.trapezoid(phi * r**3, r)  # eq. 18
    t += 2 * math.pi * eta_m * dw * n / h * np.trapezoid((1 - phi) * r**3, r)  # eq. 20
    return t


def test_wet_clutch_states_at_boundaries():
    el = build(WetClutchDrag, WCD)
    p = row(el)
    # with the driven side at rest (w = 0): D = 0.3 dw^2 and r_u = r_o / r_i at
    k = math.sqrt(6 * 4.0e-7 * 0.02 / (850.0 * math.pi * (1.5e-4) ** 3 * 0.3))  # 4.213 m/s
    dw_film, dw_mist = k / 0.085, k / 0.06  # 49.57 and 70.22 rad/s
    assert dw_film == pytest.approx(49.57, rel=1e-3)
    full_film = math.pi * 0.02 * 8 / (2 * 1.5e-4) * (0.085**4 - 0.06**4)  # eq. 17 at r* = r_o, per rad/s
    eps = 1e-6
    assert el.state_at(dw_film * (1 - eps), 0.0) == "oil-film"
    assert el.state_at(dw_film * (1 + eps), 0.0) == "mixed"
    assert el.state_at(dw_mist * (1 - eps), 0.0) == "mixed"
    assert el.state_at(dw_mist * (1 + eps), 0.0) == "mist"
    assert wet_clutch_drag_torque(0.0, 30.0, 0.0, p, U)[0] == pytest.approx(full_film * 30.0, rel=1e-12)
    # continuous across both boundaries
    for dwb in (dw_film, dw_mist):
        lo = wet_clutch_drag_torque(0.0, dwb * (1 - eps), 0.0, p, U)[0]
        hi = wet_clutch_drag_torque(0.0, dwb * (1 + eps), 0.0, p, U)[0]
        assert hi == pytest.approx(lo, rel=1e-5)
    assert wet_clutch_drag_torque(0.0, dw_film, 0.0, p, U)[0] == pytest.approx(full_film * dw_film, rel=1e-9)
    # mixed and mist values against quadrature of eq. 18 / 20
    for dw in (55.0, 65.0, 80.0, 150.0):
        assert wet_clutch_drag_torque(0.0, dw, 0.0, p, U)[0] == pytest.approx(clutch_by_quadrature(dw), rel=1e-6)
    # 002 Figure 6: rises in the oil-film state, peaks just past it, falls in mixed / mist
    t = [wet_clutch_drag_torque(0.0, dw, 0.0, p, U)[0] for dw in (10.0, 30.0, dw_film, 55.0, 65.0, 80.0, 150.0, 300.0)]
    assert t[0] < t[1] < t[2] < t[3]
    assert t[3] > t[4] > t[5] > t[6] > t[7]
    # driven side turning (w = 100 rad/s) changes D: quadrature again
    t_ref = clutch_by_quadrature(40.0, 100.0)
    assert wet_clutch_drag_torque(0.0, 140.0, 100.0, p, U)[0] == pytest.approx(t_ref, rel=1e-6)


def test_wet_clutch_loss_grid():
    p = row(build(WetClutchDrag, WCD))
    for wa in np.linspace(-300.0, 300.0, 31):
        for wb in np.linspace(-300.0, 300.0, 31):
            t, loss = wet_clutch_drag_torque(0.0, wa, wb, p, U)
            assert loss >= 0.0 and math.isfinite(t)
            assert loss == pytest.approx(t * (wa - wb), rel=1e-12, abs=1e-300)
    assert wet_clutch_drag_torque(0.0, 0.0, 0.0, p, U) == (0.0, 0.0)


# --- dual-mass flywheel (002 T_DMF) -----------------------------------------------------------

DMF = {"name": "dmf", "body_a": "dyno", "body_b": "drum", "stage1_stiffness_nm_rad": 300.0,
       "stage2_stiffness_nm_rad": 900.0, "free_play_half_angle_rad": 0.02, "stage2_angle_rad": 0.2,
       "friction_torque_nm": 10.0, "sigma_rad": 1.0e4, "sigma_velocity_s_rad": 100.0}


def test_dmf_torque_points():
    p = row(build(DualMassFlywheel, DMF))
    t = dual_mass_flywheel_torque
    assert t(0.01, 0.0, 0.0, p, U)[0] == pytest.approx(0.0, abs=1e-9)  # free play
    assert t(0.1, 0.0, 0.0, p, U)[0] == pytest.approx(300 * (0.1 - 0.02), rel=1e-9)  # stage 1: 24 N m
    assert t(0.3, 0.0, 0.0, p, U)[0] == pytest.approx(300 * 0.18 + 900 * 0.1, rel=1e-9)  # stage 2: 144 N m
    assert t(-0.3, 0.0, 0.0, p, U)[0] == pytest.approx(-144.0, rel=1e-9)
    # at the stage corner the tanh-smoothed law still passes through K1*(t1 - t0)
    assert t(0.2, 0.0, 0.0, p, U)[0] == pytest.approx(54.0, rel=1e-6)
    # friction on the sliding speed: +M0 * tanh(100 * 1) = 10 N m, loss 10 W at 1 rad/s
    tt, loss = t(0.1, 101.0, 100.0, p, U)
    assert tt == pytest.approx(24.0 + 10.0 * math.tanh(100.0), rel=1e-9)
    assert loss == pytest.approx(10.0 * math.tanh(100.0) * 1.0, rel=1e-12)


def test_dmf_loss_grid_and_speed_factor():
    p = row(build(DualMassFlywheel, {**DMF, "damping_nms_rad": 0.5}))
    for d in np.linspace(-0.4, 0.4, 17):
        for dv in np.linspace(-5.0, 5.0, 21):
            _, loss = dual_mass_flywheel_torque(d, 150.0 + dv, 150.0, p, U)
            assert loss >= 0.0
    q = row(build(DualMassFlywheel, {**DMF, "speed_factor_s2_rad2": 1.0e-5}))
    scale = 1 + 1.0e-5 * 150.0**2  # 1.225
    assert dual_mass_flywheel_torque(0.3, 150.0, 150.0, q, U)[0] == pytest.approx(144.0 * scale, rel=1e-9)
    with pytest.raises(ModelError, match="free_play_half_angle_rad"):
        build(DualMassFlywheel, {**DMF, "free_play_half_angle_rad": 0.3})


# --- dyno speed hold --------------------------------------------------------------------------


def test_speed_controller():
    el = build(SpeedController, {"name": "hold", "body_a": "dyno", "gain_nms_rad": 20.0,
                                 "reference_speed_rad_s": 157.08})
    assert el.body_b == "ground"
    t, absorbed = speed_controller_torque(0.0, 160.0, 0.0, row(el), U)
    assert t == pytest.approx(20.0 * (160.0 - 157.08), rel=1e-12)
    assert absorbed == pytest.approx(t * 160.0, rel=1e-12)
    with pytest.raises(ModelError, match="body_b"):
        build(SpeedController, {"name": "h", "body_a": "dyno", "body_b": "drum", "gain_nms_rad": 1.0,
                                "reference_speed_rad_s": 1.0})


# --- registry -----------------------------------------------------------------------------------


def test_registered_in_schema_and_dispatch():
    from transmission_sim.model.elements import ELEMENT_TYPES, NL_TYPES
    from transmission_sim.model.elements.nl_dispatch import nl_torque

    raws = [DMF, WCD, {"name": "d", "body_a": "gear", "body_b": "shaft", "dynamic_viscosity_pa_s": MU,
                       "density_kg_m3": RHO, "bearing": {"lubrication_factor": 3.0, "mean_diameter_m": 0.03}},
            {"name": "hold", "body_a": "dyno", "gain_nms_rad": 20.0, "reference_speed_rad_s": 157.08}]
    laws = [dual_mass_flywheel_torque, wet_clutch_drag_torque, idle_gear_drag_torque, speed_controller_torque]
    for cls, raw, law in zip((DualMassFlywheel, WetClutchDrag, IdleGearDrag, SpeedController), raws, laws):
        assert ELEMENT_TYPES[cls.TYPE] is cls and cls in NL_TYPES
        p = row(build(cls, raw))
        assert nl_torque(cls.KERNEL_ID, 0.15, 160.0, 120.0, p, U) == law(0.15, 160.0, 120.0, p, U)
