"""Clutch damper torque (004 eq. 9-12) at hand-computed points."""

from __future__ import annotations

import math

import numpy as np
import pytest

from transmission_sim.model import TcuInput
from transmission_sim.model.elements.clutch_damper import (
    clutch_stage_region,
    clutch_torque_exact,
    clutch_torque_smoothed,
)

from .helpers import model, no_engine, simulator, state

K1, K2, PHI, H1, H2 = 100.0, 1000.0, 0.1, 2.0, 6.0

# (delta, direction, T_c by hand from eq. 10 + eq. 11):
#   stage 1: k1*d +- H1/2;  d > phi: k1*phi + k2*(d-phi) + (H2 - H1/2 | -H1/2);
#   d < -phi: -k1*phi + k2*(d+phi) + (H1/2 | -(H2 - H1/2))
HAND = [
    (0.05, +1, 5.0 + 1.0),
    (0.05, -1, 5.0 - 1.0),
    (-0.05, +1, -5.0 + 1.0),
    (0.2, +1, 110.0 + 5.0),
    (0.2, -1, 110.0 - 1.0),
    (-0.2, +1, -110.0 + 1.0),
    (-0.2, -1, -110.0 - 5.0),
]


@pytest.mark.parametrize(("d", "direction", "expected"), HAND)
def test_exact_torque_matches_hand_values(d, direction, expected):
    t, _ = clutch_torque_exact(d, K1, K2, PHI, H1, H2, clutch_stage_region(d, PHI), direction)
    assert math.isclose(t, expected, rel_tol=1e-12)


@pytest.mark.parametrize(("d", "direction", "expected"), HAND)
def test_smoothed_matches_exact_far_from_corners(d, direction, expected):
    t, _ = clutch_torque_smoothed(d, direction * 1.0, K1, K2, PHI, H1, H2, 1e6, 1e6)
    assert math.isclose(t, expected, rel_tol=1e-4)


def test_friction_part_is_half_the_loop_width_of_each_stage():
    for d, h in ((0.05, H1), (0.2, H2), (-0.2, H2)):
        _, tf = clutch_torque_exact(d, K1, K2, PHI, H1, H2, clutch_stage_region(d, PHI), 1)
        assert math.isclose(tf, h / 2)


@pytest.mark.parametrize("form", ["exact", "smoothed"])
def test_reported_torque_and_loss_of_a_clutch_in_the_simulator(form):
    m = model(
        {"a": 0.1, "b": 0.1},
        [{"type": "clutch_damper", "name": "c", "body_a": "a", "body_b": "b", "stage1_stiffness_nm_rad": K1,
          "stage2_stiffness_nm_rad": K2, "transition_angle_rad": PHI, "hysteresis1_nm": H1,
          "hysteresis2_nm": H2, "form": form, "sigma_velocity_s_rad": 1e3}],
    )  # fmt: skip
    _, sim = simulator(m, exchange=1e-6, substep=1e-6)
    sim.reset(state([0.2, 0.0], [1.0, 0.0]))
    out = sim.step(no_engine(), TcuInput())
    d = out.angle_rad[0] - out.angle_rad[1]
    dv = out.speed_rad_s[0] - out.speed_rad_s[1]
    assert dv > 0
    assert math.isclose(out.coupling_torque_nm[0], K1 * PHI + K2 * (d - PHI) + H2 - H1 / 2, rel_tol=1e-3)
    assert math.isclose(out.coupling_loss_power_w[0], H2 / 2 * dv, rel_tol=1e-3)
    assert np.all(np.isfinite(out.speed_rad_s))
