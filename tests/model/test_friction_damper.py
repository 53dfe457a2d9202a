"""Coulomb friction damper (elements/friction_damper.py), the element added by issue 20 to show
that a new coupling type is its module, one registry line and its tests.

Closed forms: two free inertias sliding at dv0 decelerate relative to each other at
T_c (1/J_a + 1/J_b) and stop at t* = dv0 / (T_c (1/J_a + 1/J_b)); momentum is conserved; the
kinetic energy lost equals the integrated loss power; a damper adds no stiffness to ``modes``;
its smoothing enters the RK4 stability estimate as T_c / v_s."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

from transmission_sim.model import ModelError, Simulator, compile_model, modal_analysis

from .helpers import model, run, simulator, state

JA, JB, TC, VS = 0.02, 0.05, 4.0, 0.01
DV0 = 30.0


def damper_model(**extra):
    return model({"a": JA, "b": JB}, [{"type": "friction_damper", "name": "fd", "body_a": "a", "body_b": "b",
                                        "friction_torque_nm": TC, "stick_speed_rad_s": VS, **extra}])  # fmt: skip


def test_sliding_decelerates_at_the_coulomb_rate_and_stops_at_t_star():
    _, sim = simulator(damper_model(), exchange=1e-3, substep=1e-5)
    outs = run(sim, 200, initial=state([0.0, 0.0], [DV0, 0.0]))
    t = np.array([o.time_s for o in outs])
    dv = np.array([o.speed_rad_s[0] - o.speed_rad_s[1] for o in outs])
    rate = TC * (1 / JA + 1 / JB)
    t_star = DV0 / rate  # 0.107 s
    sliding = dv > 50 * VS  # tanh(dv/v_s) = 1 to double precision there
    assert np.allclose(dv[sliding], DV0 - rate * t[sliding], rtol=1e-9, atol=1e-9)
    assert abs(dv[t > t_star + 0.01]).max() < VS  # stuck (creep below the smoothing speed)
    momentum = JA * np.array([o.speed_rad_s[0] for o in outs]) + JB * np.array([o.speed_rad_s[1] for o in outs])
    assert np.allclose(momentum, JA * DV0, rtol=1e-12)


def test_energy_lost_equals_the_integrated_loss_power():
    _, sim = simulator(damper_model(damping_nms_rad=0.01), exchange=1e-4, substep=1e-5)
    outs = run(sim, 2000, initial=state([0.0, 0.0], [DV0, 0.0]))
    ke0 = 0.5 * JA * DV0**2
    ke = np.array([0.5 * JA * o.speed_rad_s[0] ** 2 + 0.5 * JB * o.speed_rad_s[1] ** 2 for o in outs])
    loss = np.array([o.coupling_loss_power_w[0] for o in outs])
    assert np.all(loss >= 0.0)
    lost = ke0 - ke[-1]
    assert lost == pytest.approx(ke0 * (1 - JA / (JA + JB)), rel=1e-6)  # stuck: both at the common speed
    # trapezoid on the end-of-step powers plus the first half step from the initial state
    p0 = (TC * math.tanh(DV0 / VS) + 0.01 * DV0) * DV0
    integrated = 1e-4 * (0.5 * (p0 + loss[0]) + np.sum(0.5 * (loss[1:] + loss[:-1])))
    assert integrated == pytest.approx(lost, rel=2e-3)


def test_no_stiffness_in_modes_and_a_stability_warning_for_a_sharp_law():
    modes = modal_analysis(damper_model())
    assert modes.rigid_mode_count == 2  # a friction damper does not tie the bodies elastically
    # T_c / v_s = 400 N m s/rad on (1/J_a + 1/J_b) = 70: rate 2.8e4 1/s, times 1e-4 s = 2.8 > 2.78,
    # beyond the RK4 limit: refused; at 9e-5 s, 2.52: near it, a warning
    with pytest.raises(ModelError, match="RK4 stability limit"):
        Simulator(compile_model(damper_model()), exchange_step_s=1e-3, substep_s=1e-4, output_rate_hz=1e3,
                  engine_body="a")  # fmt: skip
    with pytest.warns(RuntimeWarning, match="stability"):
        Simulator(compile_model(damper_model()), exchange_step_s=0.9e-3, substep_s=0.9e-4, output_rate_hz=1e3 / 0.9,
                  engine_body="a")  # fmt: skip
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        Simulator(compile_model(damper_model()), exchange_step_s=1e-3, substep_s=1e-5, output_rate_hz=1e3,
                  engine_body="a")  # fmt: skip


@pytest.mark.parametrize(("key", "value"), [("friction_torque_nm", -1.0), ("stick_speed_rad_s", 0.0)])
def test_bad_parameter_names_the_key(key, value):
    with pytest.raises(ModelError, match=key):
        damper_model(**{key: value})
