"""Closed-form check: a one-degree-of-freedom housing against scipy.signal.lsim.

The oscillator m x'' + c x' + k x = F with output y = x'' = (F - c x' - k x) / m has the inertance
-w^2 (1/m) / (w_r^2 - w^2 + 2 i zeta w_r w): one mode with A_r = 1/m. Its state space is built by
hand (state [x, x'], D = 1/m) and simulated by lsim on a grid 16x finer than the output grid with
the continuous band-limited force, so lsim gives the exact response to that force (its linear
interpolation error is ~(w dt/16)^2/12 < 1e-4 here); the estimator only sees the 20 kHz samples.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy import signal

from transmission_sim.model.housing import HousingEstimator, frf_set_from_mapping, housing_acceleration

from .conftest import Multisine, frf_mapping, mode, single_mode_set

FS_HZ = 20_000.0
DT_S = 1.0 / FS_HZ
OVERSAMPLE = 16


def oscillator(mass_kg: float, f_hz: float, zeta: float) -> tuple[np.ndarray, ...]:
    """(A, B, C, D) of a force-driven mass-spring-damper whose output is its acceleration."""
    wr = 2.0 * np.pi * f_hz
    k = mass_kg * wr**2
    c = 2.0 * zeta * wr * mass_kg
    a = np.array([[0.0, 1.0], [-k / mass_kg, -c / mass_kg]])
    b = np.array([[0.0], [1.0 / mass_kg]])
    cm = np.array([[-k / mass_kg, -c / mass_kg]])  # x'' = -k/m x - c/m x' + F/m
    d = np.array([[1.0 / mass_kg]])
    return a, b, cm, d


def lsim_acceleration(force, n: int, mass_kg: float, f_hz: float, zeta: float) -> np.ndarray:
    """Acceleration at the n output samples, by lsim on the fine grid with the continuous force."""
    t_fine = np.arange((n - 1) * OVERSAMPLE + 1) * (DT_S / OVERSAMPLE)
    _, y, _ = signal.lsim(oscillator(mass_kg, f_hz, zeta), force(t_fine), t_fine)
    return np.asarray(y)[::OVERSAMPLE]


def rel_rms(a: np.ndarray, ref: np.ndarray) -> float:
    return float(np.sqrt(np.mean((a - ref) ** 2) / np.mean(ref**2)))


@pytest.mark.parametrize(("f_hz", "zeta", "mass_kg"), [(1000.0, 0.02, 8.0), (1500.0, 0.03, 5.0)])
def test_single_mode_equals_lsim(f_hz: float, zeta: float, mass_kg: float) -> None:
    n = 4000  # 0.2 s
    force = Multisine(seed=1, f_max_hz=4000.0, rms_n=100.0, mean_n=2000.0)
    ref = lsim_acceleration(force, n, mass_kg, f_hz, zeta)
    frf = single_mode_set(f_hz, zeta, 1.0 / mass_kg)
    f_samples = force(np.arange(n) * DT_S)[:, None]

    offline = housing_acceleration(f_samples, frf, ["headset"], DT_S)[:, 0]
    assert rel_rms(offline, ref) < 1e-3

    est = HousingEstimator(frf, ["headset"], DT_S)
    streamed = np.concatenate([est.process(f_samples[k : k + 20]) for k in range(0, n, 20)])[:, 0]
    assert rel_rms(streamed, ref) < 1e-3
    # the 2000 N mean force gives no mean acceleration
    assert abs(np.mean(streamed[1000:])) < 1e-3 * np.std(ref)


def test_miso_superposition_equals_lsim() -> None:
    """Two meshes through two different modes into one channel; columns in model order with a
    third mesh that is not an FRF input (ignored)."""
    n = 3000
    m1, m2 = (1000.0, 0.02, 8.0), (1500.0, 0.03, 5.0)
    frf = frf_set_from_mapping(
        frf_mapping(
            ["gear_unloaded", "headset"],
            ["p1_y"],
            {
                ("gear_unloaded", "p1_y"): [mode(m1[0], m1[1], 1 / m1[2])],
                ("headset", "p1_y"): [mode(m2[0], m2[1], 1 / m2[2])],
            },
        )
    )
    f_od = Multisine(seed=2, f_max_hz=3500.0, rms_n=80.0, mean_n=-500.0)
    f_hs = Multisine(seed=3, f_max_hz=3500.0, rms_n=120.0, mean_n=3000.0)
    ref = lsim_acceleration(f_od, n, m1[2], m1[0], m1[1]) + lsim_acceleration(f_hs, n, m2[2], m2[0], m2[1])
    t = np.arange(n) * DT_S
    forces = np.column_stack([f_hs(t), np.full(n, 1.0e4), f_od(t)])  # headset, gear_3rd, gear_unloaded
    names = ["headset", "gear_3rd", "gear_unloaded"]
    est = HousingEstimator(frf, names, DT_S, taps=2048)
    streamed = np.concatenate([est.process(forces[k : k + 20]) for k in range(0, n, 20)])[:, 0]
    assert est.output_names == ("p1_y",)
    assert rel_rms(streamed, ref) < 1e-3
