"""``damping: always`` (003 eq. 1-3: the viscous term outside the backlash function).

Two free bodies inside the clearance, no contact during the run: with ``damping: contact`` the
relative speed stays constant (no force in the gap, 004 eq. 13); with ``damping: always`` the
relative speed w = dtheta_a - dtheta_b obeys dw/dt = -c (1/I_a + 1/I_b) w (torsional) or
d(ddelta)/dt = -c (r_a^2/I_a + r_b^2/I_b) ddelta (mesh, along the line of action): an exponential,
and the dissipated energy equals the kinetic energy of the relative motion lost.
"""

from __future__ import annotations

import math

import pytest

from .helpers import model, run, simulator, state

IA, IB = 0.02, 0.05
W0 = 0.2  # rad/s relative speed: 1 ms of flight crosses 2e-4 rad, well inside the clearance


@pytest.mark.parametrize("damping", ["contact", "always"])
def test_torsional_clearance_relative_speed(damping: str) -> None:
    c = 0.3  # N m s/rad
    m = model({"a": IA, "b": IB}, [{"type": "torsional_backlash", "name": "gap", "body_a": "a", "body_b": "b",
                                     "stiffness_nm_rad": 1.0e5, "half_clearance_rad": 0.05, "damping_nms_rad": c,
                                     "damping": damping}])
    _, sim = simulator(m, exchange=1e-3, substep=1e-5)
    outs = run(sim, 50, initial=state([0.0, 0.0], [W0, 0.0]))
    w = outs[-1].speed_rad_s[0] - outs[-1].speed_rad_s[1]
    t = 50e-3
    expected = W0 * math.exp(-c * (1 / IA + 1 / IB) * t) if damping == "always" else W0
    assert w == pytest.approx(expected, rel=1e-8)
    # momentum is conserved either way (internal torque only)
    assert IA * outs[-1].speed_rad_s[0] + IB * outs[-1].speed_rad_s[1] == pytest.approx(IA * W0, rel=1e-12)


@pytest.mark.parametrize("damping", ["contact", "always"])
def test_mesh_gap_relative_speed(damping: str) -> None:
    ra, rb, c = 0.04, 0.06, 50.0  # m, m, N s/m
    m = model({"a": IA, "b": IB}, [{"type": "gear_mesh", "name": "mesh", "body_a": "a", "body_b": "b",
                                     "base_radius_a_m": ra, "base_radius_b_m": rb, "stiffness_n_m": 1.0e8,
                                     "half_backlash_m": 1.0e-3, "damping_ns_m": c, "contact": "exact",
                                     "damping": damping}])
    _, sim = simulator(m, exchange=1e-3, substep=1e-5)
    outs = run(sim, 40, initial=state([0.0, 0.0], [W0, 0.0]))  # ddelta0 = ra W0 = 8 mm/s: 0.32 mm in 40 ms
    v = ra * outs[-1].speed_rad_s[0] - rb * outs[-1].speed_rad_s[1]
    lam = c * (ra * ra / IA + rb * rb / IB)
    expected = ra * W0 * math.exp(-lam * 40e-3) if damping == "always" else ra * W0
    assert v == pytest.approx(expected, rel=1e-8)
    assert abs(outs[-1].mesh_displacement_m[-1, 0]) < 1.0e-3  # still inside the backlash: no contact


def test_unknown_damping_mode_is_refused() -> None:
    from transmission_sim.model import ModelError

    with pytest.raises(ModelError, match="damping"):
        model({"a": IA, "b": IB}, [{"type": "torsional_backlash", "name": "gap", "body_a": "a", "body_b": "b",
                                     "stiffness_nm_rad": 1.0e5, "half_clearance_rad": 0.05, "damping": "sometimes"}])
