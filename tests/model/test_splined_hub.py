"""Splined hub with clearance and preload (elements/splined_hub.py): added as the module, its line
in NL_TYPES and these tests, nothing else (issue 20).

Closed forms: the law at points inside and past the clearance by hand; with no tooth damping the
energy 1/2 J_a w_a^2 + 1/2 J_b w_b^2 + V(d) is constant, with V from the integral of the smoothed
dead zone written out here (S below); momentum is conserved; the hub released at rest swings to
the turning point where V(d) = V(0); with the teeth in contact ``modes`` gives the two-inertia
frequency of k_t + k_p."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from transmission_sim.model import ModelError, modal_analysis
from transmission_sim.model.elements.nl_dispatch import nl_torque
from transmission_sim.model.elements.splined_hub import SplinedHub, splined_hub_torque

from .helpers import model, run, simulator, state

JA, JB = 0.01, 0.004
PHI, KT, KP, TP, EPS = 0.01, 2.0e4, 50.0, 3.0, 2.0e-4  # eps: the corner takes ~40 substeps to cross
U = np.zeros(8)


def hub_model(**extra):
    keys = {"half_clearance_rad": PHI, "tooth_stiffness_nm_rad": KT, "preload_torque_nm": TP,
            "preload_stiffness_nm_rad": KP, "smoothing_rad": EPS, **extra}  # fmt: skip
    return model({"a": JA, "b": JB}, [{"type": "splined_hub", "name": "hub", "body_a": "a", "body_b": "b", **keys}])


def _row(c_t=0.0, eps=1e-9):
    return np.array([PHI, KT, c_t, TP, KP, eps])


def _S(x):
    """Antiderivative of s(x) = (x + sqrt(x^2 + eps^2)) / 2."""
    r = math.sqrt(x * x + EPS * EPS)
    return 0.25 * (x * x + x * r + EPS * EPS * math.asinh(x / EPS))


def potential(d):
    """V(d) = T_p d + k_p d^2 / 2 + k_t G(d), G(d) = int_0^d g = S(d - phi) + S(-d - phi) - 2 S(-phi)."""
    return TP * d + 0.5 * KP * d * d + KT * (_S(d - PHI) + _S(-d - PHI) - 2.0 * _S(-PHI))


def test_law_by_hand_inside_and_past_the_clearance():
    # a sharp corner (eps = 1e-9 rad: the dead zone is eps^2 / (4 |x|) < 1e-16 rad inside)
    # inside: the preload spring only
    t, loss = splined_hub_torque(0.004, 3.0, 1.0, _row(c_t=2.0), U)
    assert t == pytest.approx(TP + KP * 0.004, rel=1e-12) and loss == pytest.approx(0.0, abs=1e-12)
    # past the positive flank by 0.01 rad: the teeth carry k_t * 0.01, the tooth damping the full c_t dv
    t, loss = splined_hub_torque(PHI + 0.01, 3.0, 1.0, _row(c_t=2.0), U)
    assert t == pytest.approx(TP + KP * (PHI + 0.01) + KT * 0.01 + 2.0 * 2.0, rel=1e-9)
    assert loss == pytest.approx(2.0 * 2.0**2, rel=1e-9)
    # past the negative flank by 0.02 rad
    t, _ = splined_hub_torque(-PHI - 0.02, 0.0, 0.0, _row(), U)
    assert t == pytest.approx(TP - KP * (PHI + 0.02) - KT * 0.02, rel=1e-9)
    assert nl_torque(SplinedHub.KERNEL_ID, 0.013, 1.0, 0.5, _row(1.0), U) == splined_hub_torque(0.013, 1.0, 0.5, _row(1.0), U)


def test_released_at_rest_the_preload_swings_the_hub_energy_and_momentum_conserved():
    # one swing (about 4.4 ms through the clearance, 1.2 ms on the teeth, 4.4 ms back), sampled every
    # substep so that the sampled extremes are the turning points to ~1e-9 rad
    _, sim = simulator(hub_model(), exchange=1e-6, substep=1e-6)
    outs = run(sim, 12000, initial=state([0.0, 0.0], [0.0, 0.0]))
    wa = np.array([o.speed_rad_s[0] for o in outs])
    wb = np.array([o.speed_rad_s[1] for o in outs])
    d = np.array([o.angle_rad[0] - o.angle_rad[1] for o in outs])
    assert np.allclose(JA * wa + JB * wb, 0.0, atol=1e-12)
    energy = 0.5 * JA * wa**2 + 0.5 * JB * wb**2 + np.array([potential(x) for x in d])
    assert np.abs(energy).max() < 1e-6 * TP * PHI  # of the energy the preload puts in over the clearance
    # T_p > 0 drives d negative: through the clearance onto the negative flank, turning where V = V(0) = 0
    turn = brentq(potential, -PHI - 0.01, -PHI)
    assert d.min() == pytest.approx(turn, rel=1e-6)
    assert d[-3000:].max() == pytest.approx(0.0, abs=1e-8)  # and back to the start (no loss)


def test_modes_with_the_teeth_in_contact():
    modes = modal_analysis(hub_model())
    assert modes.rigid_mode_count == 1
    f = math.sqrt((KT + KP) * (1 / JA + 1 / JB)) / (2 * math.pi)
    assert modes.frequencies_hz[0] == pytest.approx(f, rel=1e-6)


@pytest.mark.parametrize(("key", "value"), [("half_clearance_rad", -1e-3), ("tooth_stiffness_nm_rad", 0.0),
                                            ("smoothing_rad", 0.0), ("preload_stiffness_nm_rad", -1.0)])  # fmt: skip
def test_bad_parameter_names_the_key(key, value):
    with pytest.raises(ModelError, match=key):
        hub_model(**{key: value})


def test_same_body_twice_is_rejected():
    with pytest.raises(ModelError, match="body_b"):
        model({"a": JA}, [{"type": "splined_hub", "name": "hub", "body_a": "a", "body_b": "a",
                           "half_clearance_rad": PHI, "tooth_stiffness_nm_rad": KT}])  # fmt: skip
