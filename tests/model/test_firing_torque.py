"""Firing torque (elements/firing_torque.py): 004 eq. 21 on the crank angle with the stated
amplitude law T_p1 = A_0 + A_x x + A_w omega^2, T_pj = T_p1 j^-q.

Closed forms: the law against the plain sum of sines written out here; its mean over one firing
period is zero; the amplitude scales as the law says with throttle and speed; a free flywheel
turning fast under one harmonic swings by T_p1 / (I z omega) (rad/s), the forced response of an
inertia to a torque of frequency z omega."""

from __future__ import annotations

import math

import numpy as np
import pytest

from transmission_sim.model import ModelError
from transmission_sim.model.elements.firing_torque import FiringTorque, firing_torque
from transmission_sim.model.elements.nl_dispatch import nl_torque
from transmission_sim.model.schema import model_from_dict

from .helpers import model, run, simulator, state

KEYS = {"type": "firing_torque", "name": "firing", "body_a": "a", "firings_per_revolution": 3, "harmonics": 24,
        "amplitude_nm": 20.0, "amplitude_per_throttle_nm": 80.0, "amplitude_per_speed2_nm_s2": 3.0e-3,
        "decay_exponent": 1.3}


def element(**extra) -> FiringTorque:
    m = model({"a": 0.1}, [{**KEYS, **extra}])
    return next(c for c in m.couplings if c.name == "firing")


def by_hand(theta, omega, x, a0, ax, aw, q, z, phases):
    """sum_j (a0 + ax x + aw omega^2) j^-q sin(j z theta + phi_j), x clamped to [0, 1]."""
    t1 = a0 + ax * min(max(x, 0.0), 1.0) + aw * omega**2
    return sum(t1 * j ** (-q) * math.sin(j * z * theta + ph) for j, ph in enumerate(phases, start=1))


@pytest.mark.parametrize("theta, omega, x", [(0.0, 99.5, 1 / 3), (0.37, 50.0, 0.0), (12.9, 150.0, 0.8), (-3.1, 80.0, 1.7)])
def test_law_equals_the_sum_of_sines(theta, omega, x):
    rng = np.random.default_rng(7)
    phases = list(rng.uniform(-math.pi, math.pi, 24))
    el = element(phases_rad=phases)
    expected = by_hand(theta, omega, x, 20.0, 80.0, 3.0e-3, 1.3, 3, phases)
    assert el.torque_nm(theta, omega, x) == pytest.approx(expected, rel=1e-12, abs=1e-11)


def test_default_phase_is_a_cosine_start_and_the_sign_drives_the_crank():
    el = element()
    # theta = 0, phases pi/2: every harmonic at its crest, T_E = T_p1 * sum j^-q
    t1 = 20.0 + 80.0 / 3 + 3.0e-3 * 100.0**2
    assert el.first_amplitude_nm(100.0, 1 / 3) == pytest.approx(t1, rel=1e-14)
    assert el.torque_nm(0.0, 100.0, 1 / 3) == pytest.approx(t1 * sum(j**-1.3 for j in range(1, 25)), rel=1e-12)
    # nl slot: T = -T_E (tau_a = +T_E drives body_a), loss = T * omega
    p = np.array(el.kernel_row())
    u = np.array([1 / 3, 0.0, math.nan])
    t, loss = firing_torque(0.0, 100.0, 0.0, p, u)
    assert t == pytest.approx(-el.torque_nm(0.0, 100.0, 1 / 3), rel=1e-14) and loss == pytest.approx(t * 100.0, rel=1e-14)
    assert nl_torque(FiringTorque.KERNEL_ID, 0.3, 100.0, 0.0, p, u) == firing_torque(0.3, 100.0, 0.0, p, u)


def test_mean_over_one_firing_period_is_zero():
    el = element(phase_rad=0.4)
    period = 2 * math.pi / 3
    theta = np.linspace(0.0, period, 4001)[:-1]
    values = np.array([el.torque_nm(th, 99.5, 0.5) for th in theta])
    assert abs(values.mean()) < 1e-9 * np.abs(values).max()


def test_amplitude_law_in_throttle_and_speed():
    el = element(amplitude_nm=0.0, amplitude_per_speed2_nm_s2=0.0)
    # gas part only: proportional to the throttle, held beyond full throttle
    assert el.torque_nm(0.1, 99.0, 0.5) == pytest.approx(0.5 * el.torque_nm(0.1, 99.0, 1.0), rel=1e-13)
    assert el.torque_nm(0.1, 99.0, 1.4) == el.torque_nm(0.1, 99.0, 1.0)
    inertia = element(amplitude_nm=0.0, amplitude_per_throttle_nm=0.0)
    # inertia part only: quadruples when the speed doubles
    assert inertia.torque_nm(0.1, 200.0, 0.3) == pytest.approx(4.0 * inertia.torque_nm(0.1, 100.0, 0.3), rel=1e-13)


def test_flywheel_swing_under_one_harmonic():
    # I dw/dt = T_p1 sin(z w0 t + phi): w = w0 - T_p1 / (I z w0) cos(...) with phi = 0 from theta = 0
    i, w0, t_p1, z = 0.12, 100.0, 30.0, 3
    m = model({"a": i}, [{**KEYS, "harmonics": 1, "amplitude_nm": t_p1, "amplitude_per_throttle_nm": 0.0,
                          "amplitude_per_speed2_nm_s2": 0.0, "phase_rad": 0.0}])
    _, sim = simulator(m, exchange=1e-3, substep=1e-5)
    outs = run(sim, 200, initial=state([0.0], [w0]))
    w = np.array([o.speed_rad_s[0] for o in outs])
    swing = t_p1 / (i * z * w0)  # 0.833 rad/s; the speed change it causes shifts the frequency by < 1 %
    assert 0.5 * (w.max() - w.min()) == pytest.approx(swing, rel=0.02)
    assert w.mean() == pytest.approx(w0 + swing, rel=1e-3)  # from theta = 0, phi = 0: w = w0 + swing (1 - cos)


@pytest.mark.parametrize("extra, key, words", [
    ({"harmonics": 25}, "harmonics", "at most 24"),
    ({"harmonics": 0}, "harmonics", ">= 1"),
    ({"phases_rad": [0.1, 0.2]}, "phases_rad", "one phase per harmonic (24), got 2"),
    ({"phases_rad": [0.0] * 24, "phase_rad": 0.0}, "phases_rad", "not both"),
    ({"firings_per_revolution": 0}, "firings_per_revolution", "> 0"),
    ({"body_b": "a"}, "body_b", "two different bodies"),
])
def test_bad_keys_are_named(extra, key, words):
    with pytest.raises(ModelError) as err:
        model_from_dict({"name": "t", "bodies": [{"name": "a", "inertia_kg_m2": 0.1}], "couplings": [{**KEYS, **extra}]},
                        file="m.yaml")
    assert key in str(err.value) and words in str(err.value) and "m.yaml" in str(err.value)


def test_no_stiffness_and_no_mean_torque():
    el = element()
    assert el.linear_terms() == [] and el.mean_torques({"a": 100.0}) == []
