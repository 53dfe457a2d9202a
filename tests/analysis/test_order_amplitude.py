"""order_amplitude: the acceleration amplitude of one order of a speed signal, against a signal
built by hand (speed w0 + (A / W) sin(W t + phi), W = order * w0: acceleration amplitude A)."""

import math

import numpy as np
import pytest

from transmission_sim.analysis.order_tracking import order_amplitude


@pytest.mark.parametrize(("order", "amplitude", "phase"), [(2.0, 150.0, 0.3), (4.0, 1500.0, -1.2)])
def test_order_amplitude_of_a_pure_order_by_hand(order, amplitude, phase):
    w0 = 2 * math.pi * 25.0  # 1500 rpm
    t = np.arange(0.0, 0.4, 1e-5)  # 10 revolutions: whole periods of every order
    angle = w0 * t
    w = order * w0
    speed = w0 + amplitude / w * np.sin(w * t + phase) + 0.01 * amplitude / w * np.sin(3 * w * t)  # + another order
    assert order_amplitude(t, angle, speed, order) == pytest.approx(amplitude, rel=1e-3)
    assert order_amplitude(t, angle, speed, order + 1.0) == pytest.approx(0.0, abs=1e-3 * amplitude)
