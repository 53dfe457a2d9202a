"""Backlash: zero force in the gap, smoothed -> exact as sigma grows, exact contact instant."""

from __future__ import annotations

import math

import numpy as np
import pytest

from transmission_sim.model.elements.gear_mesh import backlash_smoothed

from .helpers import model, run, simulator, state

IA, IB, RA, RB, K, XB = 0.004, 0.008, 0.03, 0.045, 1.0e8, 5.0e-5
M_E = 1.0 / (RA**2 / IA + RB**2 / IB)  # effective mass along the line of action
OMEGA = math.sqrt(K / M_E)


def pair(contact, **extra):
    mesh = {"type": "gear_mesh", "name": "g", "body_a": "a", "body_b": "b", "base_radius_a_m": RA,
            "base_radius_b_m": RB, "stiffness_n_m": K, "half_backlash_m": XB, "contact": contact}  # fmt: skip
    mesh.update(extra)
    return model({"a": IA, "b": IB}, [mesh])


def test_exact_form_has_zero_force_inside_the_gap():
    h = 1e-5
    _, sim = simulator(pair("exact"), exchange=1e-3, substep=h, rate=1 / h)
    v = 0.02  # m/s relative: crosses 1.6 x_b in 4 ms, stays inside the gap
    outs = run(sim, 4, initial=state([-0.8 * XB / RA, 0.0], [v / RA, 0.0]))
    d = np.concatenate([o.mesh_displacement_m[:, 0] for o in outs])
    f = np.concatenate([o.mesh_force_n[:, 0] for o in outs])
    assert np.all(np.abs(d) < XB)
    assert np.all(f == 0.0)
    assert np.all(np.concatenate([o.mesh_acceleration_m_s2[:, 0] for o in outs]) == 0.0)
    assert np.allclose(np.diff(d), v * h, rtol=1e-9)


def test_smoothed_force_in_the_gap_vanishes_as_sigma_grows():
    d = 0.5 * XB
    residual = [abs(backlash_smoothed(d, XB, s)[0]) for s in (1e6, 1e7, 1e8, 1e9)]
    assert all(b < a for a, b in zip(residual, residual[1:]))
    assert residual[-1] < 1e-3 * residual[0]
    # outside the gap the smoothed form approaches delta - x_b
    assert math.isclose(backlash_smoothed(3 * XB, XB, 1e9)[0], 2 * XB, rel_tol=1e-6)


@pytest.mark.parametrize("frac", [0.37, 0.5, 0.91])
def test_exact_contact_instant_and_contact_motion_match_the_closed_form(frac):
    """A free pair crossing the gap at constant relative speed v hits at t_c = (x_b - delta_0)/v,
    then (no damping) delta - x_b = v/omega * sin(omega (t - t_c)) for half a period, flies back at -v
    after separating and hits the coast flank 2 x_b / v later."""
    h = 1e-5
    v = 0.1  # m/s
    t_c = (3 + frac) * h  # contact inside substep 3
    delta0 = XB - v * t_c
    _, sim = simulator(pair("exact"), exchange=1e-3, substep=h, rate=1 / h)
    outs = run(sim, 2, initial=state([delta0 / RA, 0.0], [v / RA, 0.0]))
    t = np.arange(200) * h
    d = np.concatenate([o.mesh_displacement_m[:, 0] for o in outs])
    f = np.concatenate([o.mesh_force_n[:, 0] for o in outs])
    t_sep = t_c + math.pi / OMEGA
    before = t < t_c
    during = (t > t_c) & (t < t_sep)
    after = (t > t_sep) & (t < t_sep + 2 * XB / v - h)  # before the coast-flank hit
    assert np.all(f[before] == 0.0)
    assert np.all(f[during] > 0.0)
    amp = v / OMEGA
    expected = XB + amp * np.sin(OMEGA * (t[during] - t_c))
    assert np.max(np.abs(d[during] - expected)) < 1e-5 * amp
    assert np.allclose(f[during], K * (d[during] - XB), rtol=1e-12)
    # contact instant from the first loaded sample, within a tiny fraction of a substep
    i = int(np.argmax(during))
    t_est = t[i] - math.asin(f[i] / (K * amp)) / OMEGA
    assert abs(t_est - t_c) < 1e-3 * h
    # free flight back after separation
    assert np.all(f[after] == 0.0)
    assert np.allclose(d[after], XB - v * (t[after] - t_sep), atol=1e-5 * amp)
    assert outs[0].n_events == 2  # contact and separation in the first 1 ms
    assert t_sep + 2 * XB / v < 2e-3 and np.any(f[t > t_sep + 2 * XB / v] < 0.0)  # coast flank


def test_without_event_location_the_contact_instant_would_be_missed():
    """Sanity check of the test above: the smoothed form at a modest sigma is measurably off."""
    h = 1e-5
    v = 0.1
    t_c = 3.37 * h
    _, sim = simulator(pair("smoothed", sigma_1_m=1e6), exchange=1e-3, substep=h, rate=1 / h)
    outs = run(sim, 1, initial=state([(XB - v * t_c) / RA, 0.0], [v / RA, 0.0]))
    f = outs[0].mesh_force_n[:, 0]
    assert f[1] != 0.0  # force before contact: smoothing leaks into the gap
