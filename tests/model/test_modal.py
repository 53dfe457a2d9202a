"""Natural frequencies against closed forms, in the modal analysis and in the time domain."""

from __future__ import annotations

import math

import numpy as np

from transmission_sim.model import modal_analysis

from .helpers import model, run, simulator, state

I1, I2, K = 0.2, 0.05, 2.0e4
F_TWO = math.sqrt(K * (1 / I1 + 1 / I2)) / (2 * math.pi)  # two inertias on a spring


def two_inertia():
    return model({"a": I1, "b": I2}, [{"type": "shaft", "name": "s", "body_a": "a", "body_b": "b", "stiffness_nm_rad": K}])


def test_two_inertias_modal_frequency_and_shape():
    modes = modal_analysis(two_inertia())
    assert modes.rigid_mode_count == 1
    assert modes.frequencies_hz.shape == (1,)
    assert math.isclose(modes.frequencies_hz[0], F_TWO, rel_tol=1e-10)
    shape = modes.shapes[:, 0]
    # momentum: I1*x1 + I2*x2 = 0, largest entry +1 -> b = 1, a = -I2/I1
    assert math.isclose(shape[1], 1.0)
    assert math.isclose(shape[0], -I2 / I1, rel_tol=1e-10)
    assert np.allclose(modes.rigid_shapes[:, 0], 1.0)


def test_two_inertias_time_domain_zero_crossings():
    _, sim = simulator(two_inertia(), exchange=1e-4, substep=1e-6)
    twist0 = 1e-3
    outs = run(sim, 2000, initial=state([twist0 * I2 / (I1 + I2), -twist0 * I1 / (I1 + I2)], [0.0, 0.0]))
    t = np.array([o.time_s for o in outs])
    d = np.array([o.angle_rad[0] - o.angle_rad[1] for o in outs])
    i = np.nonzero(np.sign(d[1:]) != np.sign(d[:-1]))[0]
    tz = t[i] - d[i] * (t[i + 1] - t[i]) / (d[i + 1] - d[i])  # linear interpolation of crossings
    period = 2 * np.mean(np.diff(tz))
    assert len(tz) > 10
    assert math.isclose(1 / period, F_TWO, rel_tol=1e-4)


def test_gear_pair_frequency_uses_effective_mass():
    ia, ib, ra, rb, k = 0.004, 0.008, 0.03, 0.045, 1.0e8
    m = model(
        {"a": ia, "b": ib},
        [{"type": "gear_mesh", "name": "g", "body_a": "a", "body_b": "b", "base_radius_a_m": ra,
          "base_radius_b_m": rb, "stiffness_n_m": k, "half_backlash_m": 0.0}],
    )  # fmt: skip
    m_e = 1.0 / (ra**2 / ia + rb**2 / ib)
    modes = modal_analysis(m)
    assert math.isclose(modes.frequencies_hz[0], math.sqrt(k / m_e) / (2 * math.pi), rel_tol=1e-10)
    # referred to rigid ratios (ratio_b = ra/rb): the rigid mode would be all ones;
    # the flexible one conserves momentum: ia*x_a*1 + ib*x_b*(ra/rb)^2 ... check orthogonality to ones
    s = modes.shapes[:, 0]
    ratio = np.array([1.0, ra / rb])
    assert abs(np.sum(np.array([ia, ib]) * ratio**2 * s)) < 1e-12 * ia


def test_six_dof_model_has_five_modes_and_unit_rigid_mode(six_dof):
    modes = modal_analysis(six_dof)
    assert modes.rigid_mode_count == 1
    assert modes.frequencies_hz.shape == (5,)
    assert np.all(np.diff(modes.frequencies_hz) > 0)
    assert np.allclose(np.max(modes.shapes, axis=0), 1.0)
