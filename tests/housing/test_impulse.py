"""Impulse responses: IFFT (000 eq. 5) against the analytic modal response and the inertance."""

from __future__ import annotations

import numpy as np
import pytest

from transmission_sim.model.housing import (
    HousingMode,
    impulse_responses,
    load_frf_set,
    modal_impulse_response,
    modal_inertance,
)

from .conftest import SHIPPED_FRF, single_mode_set

DT_S = 5.0e-5


def dtft(h: np.ndarray, f_hz: np.ndarray) -> np.ndarray:
    return np.exp(-2j * np.pi * np.outer(f_hz, np.arange(h.size)) * DT_S) @ h


def test_analytic_impulse_response_transforms_to_the_stated_inertance() -> None:
    """D + integral s(t) exp(-i w t) dt (trapezoid, 1 us steps) equals the stated inertance
    A(f) = sum_r -w^2 A_r / (w_r^2 - w^2 + 2 i zeta_r w_r w)."""
    modes = [HousingMode(1500.0, 0.03, 0.2), HousingMode(3200.0, 0.05, -0.07)]
    dt = 1.0e-6
    t = np.arange(0, 0.1, dt)
    d, s = modal_impulse_response(modes, t)
    assert d == pytest.approx(0.13)
    w_trap = np.full(t.size, dt)
    w_trap[0] = w_trap[-1] = dt / 2
    f = np.array([100.0, 800.0, 1500.0, 2400.0, 3200.0, 6000.0])
    numeric = d + np.exp(-2j * np.pi * np.outer(f, t)) @ (s * w_trap)
    exact = modal_inertance(modes, f)
    np.testing.assert_allclose(numeric, exact, rtol=2e-4, atol=2e-6)
    assert modal_impulse_response(modes, np.array([-1e-3]))[1][0] == 0.0


def test_ifft_impulse_response_matches_analytic() -> None:
    f_r, zeta, a_r = 1500.0, 0.03, 0.2
    h = impulse_responses(single_mode_set(f_r, zeta, a_r), DT_S, taps=2048)[:, 0, 0]
    d, s = modal_impulse_response([HousingMode(f_r, zeta, a_r)], np.arange(h.size) * DT_S)
    # away from t = 0 (Gibbs ringing of the jump decays like 1/n) and before the tail taper
    n = np.arange(40, 1792)
    assert np.max(np.abs(h[n] - DT_S * s[n])) < 2e-3 * np.max(np.abs(DT_S * s))
    # DC gain exactly 0; the pulse at n = 0 carries the feedthrough D
    assert abs(h.sum()) < 1e-12 * np.abs(h).sum()
    assert h[0] == pytest.approx(d + DT_S * s[0] / 2, rel=0.05)
    # FIR frequency response against the inertance: at resonance and in the band around it
    f = np.array([f_r])
    np.testing.assert_allclose(dtft(h, f), modal_inertance([HousingMode(f_r, zeta, a_r)], f), rtol=1e-3)
    band = np.linspace(200.0, 6000.0, 60)
    exact = modal_inertance([HousingMode(f_r, zeta, a_r)], band)
    err = np.abs(dtft(h, band) - exact)
    assert np.max(err) < 0.01 * np.max(np.abs(exact))


def test_shipped_set_impulse_responses_are_real_causal_and_zero_mean() -> None:
    frf = load_frf_set(SHIPPED_FRF)
    h = impulse_responses(frf, DT_S, taps=2048)
    assert h.shape == (2048, 3, 3)
    assert h.dtype == np.float64
    np.testing.assert_allclose(h.sum(axis=0), 0.0, atol=1e-12)
    assert np.max(np.abs(h[-1])) < 1e-8  # tapered to zero at the end
    f = np.array([1380.0, 2150.0, 3050.0, 4200.0])
    for o in range(3):
        for i in range(3):
            exact = modal_inertance(frf.paths[o][i].modes, f)
            np.testing.assert_allclose(dtft(h[:, o, i], f), exact, rtol=0.02, atol=0.01 * np.abs(exact).max())


@pytest.mark.parametrize("taps", [1024, 2048, 4096])
def test_taps_are_configurable(taps: int) -> None:
    h = impulse_responses(single_mode_set(2000.0, 0.03, 0.1), DT_S, taps=taps)
    assert h.shape == (taps, 1, 1)
