"""Mesh support and mesh profile (the 001 DTE studies): transmission error of a gear pair.

Reference values by hand, not from the code:
- pinion r_a = 0.04 m driving a wheel r_b = 0.06 m with T = 100 N m against T_L = T r_b / r_a:
  mesh force F = T / r_a = 2500 N;
- static transmission error TE = r_a theta_a - r_b theta_b: F / k_m on a rigid support, and
  F (1/k_m + 1/k_s) with the support spring k_s in series (mesh_support.py);
- tip relief C_a over L base pitches at contact ratio eps: e(u) from the pairs in contact
  (mesh_profile.py), its mean 0.15 C_a for eps = 1.6, L = 0.3 (integral worked in the test).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from transmission_sim.model import EngineInput, ModelError, Simulator, TcuInput, compile_model
from transmission_sim.model.elements.mesh_profile import MeshProfile
from transmission_sim.model.schema import model_from_dict
from transmission_sim.model.signals import InitialState

R_A, R_B = 0.04, 0.06
K_M, K_S = 4.0e8, 5.0e7
T_IN = 100.0
F = T_IN / R_A  # 2500 N


def _model(support: bool = False, profile: dict | None = None, extra: list | None = None, spring: bool = True):
    bodies = [{"name": "a", "inertia_kg_m2": 0.01}, {"name": "b", "inertia_kg_m2": 0.02}]
    mesh = {"type": "gear_mesh", "name": "m", "body_a": "a", "body_b": "b", "base_radius_a_m": R_A,
            "base_radius_b_m": R_B, "stiffness_n_m": K_M, "damping_ratio": 0.1, "half_backlash_m": 0.0,
            "contact": "exact", "teeth_a": 20, "teeth_b": 30}
    if profile:
        mesh["profile"] = profile
    couplings = [mesh, {"type": "load_torque", "name": "load", "body": "b", "torque_nm": T_IN * R_B / R_A}]
    if support:
        bodies.append({"name": "s", "mass_kg": 2.0})
        mesh["support_body"] = "s"
        if spring:
            couplings.append({"type": "mesh_support", "name": "m_support", "mesh": "m", "body": "s",
                              "stiffness_n_m": K_S, "damping_ratio": 0.2})
    couplings += extra or []
    return model_from_dict({"name": "t", "bodies": bodies, "couplings": couplings}, file="<test>")


def _run(m, steps: int, speed_a_rad_s: float = 0.0, rate: float = 1.0e4):
    cm = compile_model(m)
    sim = Simulator(cm, 1e-3, 1e-5, rate, "a")
    speeds = np.zeros(cm.n_bodies)
    speeds[0], speeds[1] = speed_a_rad_s, speed_a_rad_s * R_A / R_B
    sim.reset(InitialState(np.zeros(cm.n_bodies), speeds))
    engine = EngineInput(T_IN, [], [], [])
    return cm, [sim.step(engine, TcuInput()) for _ in range(steps)]


def test_static_transmission_error_is_f_over_k_rigid_and_in_series_with_the_support():
    cm, outs = _run(_model(), 200)
    assert cm.mesh_names == ("m",)
    assert outs[-1].mesh_displacement_m[-1, 0] == pytest.approx(F / K_M, rel=1e-6)  # 6.25 um
    cm, outs = _run(_model(support=True), 300)
    assert cm.mesh_names == ("m", "m.support")
    delta, x = outs[-1].mesh_displacement_m[-1]
    force, support_force = outs[-1].mesh_force_n[-1]
    assert delta == pytest.approx(F / K_M, rel=1e-6)  # the mesh deflects as before
    assert x == pytest.approx(F / K_S, rel=1e-6)  # the support carries the same force
    assert force == pytest.approx(F, rel=1e-6) and support_force == pytest.approx(F, rel=1e-6)
    assert delta + x == pytest.approx(F * (1 / K_M + 1 / K_S), rel=1e-6)  # 56.25 um: TE in series
    # the support body's coordinate is x, and the gears' own transmission error agrees with it
    y = outs[-1].angle_rad
    assert R_A * y[0] - R_B * y[1] == pytest.approx(F * (1 / K_M + 1 / K_S), rel=1e-6)


def test_a_support_must_pair_with_its_mesh():
    with pytest.raises(ModelError, match="needs a mesh_support"):
        _model(support=True, spring=False)
    with pytest.raises(ModelError, match="no gear_mesh named 'n'"):
        _model(extra=[{"type": "mesh_support", "name": "x", "mesh": "n", "body": "a", "stiffness_n_m": 1e8}])
    with pytest.raises(ModelError, match="has support_body None, not 'a'"):
        _model(extra=[{"type": "mesh_support", "name": "x", "mesh": "m", "body": "a", "stiffness_n_m": 1e8}])


# eps = 1.6, L = 0.3 base pitches, C_a = 10 um: pairs in contact at u are s = u and (u < 0.6) s = u + 1
PROFILE = {"contact_ratio": 1.6, "tip_relief_m": 10e-6, "tip_relief_length": 0.3, "terms": 48}
C_A = 10e-6


@pytest.mark.parametrize(("u", "expected"), [
    (0.05, (C_A * 0.25 / 0.3) / 2),   # entering pair in its relief, leaving pair at s = 1.05 unrelieved
    (0.2, (C_A * 0.1 / 0.3) / 2),
    (0.45, (C_A * 0.15 / 0.3) / 2),   # leaving pair at s = 1.45 in the driver-tip relief (starts at 1.3)
    (0.8, 0.0),                       # one pair, mid-path
])
def test_no_load_transmission_error_of_a_tip_relief_by_hand(u, expected):
    p = MeshProfile(1.6, C_A, 0.3)
    assert float(p.transmission_error_m(np.array([u]))[0]) == pytest.approx(expected, abs=1e-15)
    k = p.stiffness_n_m(np.array([0.3, 0.8]), K_M)
    assert k == pytest.approx([2 * K_M / 1.6, K_M / 1.6])  # two pairs, then one, of k_m / eps each


def test_the_series_follow_the_profile_and_the_mean_error_is_0p15_ca():
    p = MeshProfile(1.6, C_A, 0.3, terms=48)
    terms = p.error_terms()
    assert terms[0][0] == 0.0 and terms[0][1] == pytest.approx(0.15 * C_A, rel=1e-3)  # mean, by hand
    u = np.array([0.1, 0.2, 0.4, 0.5, 0.8, 0.9])  # away from the jumps at u = 0 and u = eps - 1
    series = sum(a * np.cos(o * 2 * np.pi * u - ph) for o, a, ph in terms)
    assert np.max(np.abs(series - p.transmission_error_m(u))) < 0.05 * C_A
    k_series = K_M + sum(a * np.cos(o * 2 * np.pi * u - ph) for o, a, ph in p.stiffness_terms(K_M))
    assert np.max(np.abs(k_series / p.stiffness_n_m(u, K_M) - 1.0)) < 0.06
    grid = np.linspace(0.0, 1.0, 2001)
    k_grid = K_M + sum(a * np.cos(o * 2 * np.pi * grid - ph) for o, a, ph in p.stiffness_terms(K_M))
    assert k_grid.min() > 0.5 * K_M / 1.6  # the Lanczos factors keep k positive


def test_tip_relief_moves_the_transmission_error_band_by_its_mean_quasi_statically():
    """Turning slowly (pinion 2 rev/s: mesh 40 Hz, harmonics up to 1.9 kHz against a 1.86 kHz mesh
    mode, so the lower ones quasi-static), DTE(u) ~ e(u) + F / k(u): the relief moves the band up by
    the mean of e (0.15 C_a = 1.5 um) and leaves its width about as it was (001 Figure 14)."""
    speed = 2 * 2 * math.pi
    no_relief = {**PROFILE, "tip_relief_m": 0.0, "tip_relief_length": 0.0}
    bands = {}
    for name, profile in (("plain", no_relief), ("relief", PROFILE)):
        _, outs = _run(_model(profile=profile), 520, speed_a_rad_s=speed)
        dte = np.concatenate([o.mesh_displacement_m[:, 0] for o in outs[20:]])  # 0.5 s: 20 mesh cycles
        bands[name] = dte
    shift = bands["relief"].mean() - bands["plain"].mean()
    assert shift == pytest.approx(0.15 * C_A, rel=0.03)
    width = [np.percentile(b, 99) - np.percentile(b, 1) for b in bands.values()]
    assert width[1] == pytest.approx(width[0], rel=0.5)  # "the amplitude changes little"
    # static mean without relief: F mean(1/k(u)) with k = 2 k_p on 0.6 of the cycle, k_p on 0.4
    k_p = K_M / 1.6
    assert bands["plain"].mean() == pytest.approx(F * (0.6 / (2 * k_p) + 0.4 / k_p), rel=0.03)
