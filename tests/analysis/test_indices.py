"""Indices on synthetic series with answers derived by hand (not from the implementation)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from transmission_sim.analysis import (
    AnalysisError,
    MeshSeries,
    classify_impacts,
    contact_state,
    indices_of_mesh,
    overall_rattle_index,
    peak_to_peak,
    rattle_index,
)

X_B = 5.0e-5  # half backlash (m), 004 Table 4
F_HZ = 50.0
N_PERIODS = 7
PER_PERIOD = 400  # samples per period, divisible by 4 so sin hits exactly +-1


def t_grid(per_period: int = PER_PERIOD, periods: int = N_PERIODS) -> np.ndarray:
    return np.arange(periods * per_period) / (per_period * F_HZ)


def sine(amplitude: float, offset: float = 0.0, phase: float = 0.0) -> np.ndarray:
    return offset + amplitude * np.sin(2 * np.pi * F_HZ * t_grid() + phase)


def test_contact_state_sets() -> None:
    d = np.array([2 * X_B, X_B, 0.0, -X_B, -2 * X_B, X_B * (1 + 1e-9)])
    assert contact_state(d, X_B).tolist() == [1, 0, 0, 0, -1, 1]


def test_stays_on_drive_flank_is_none() -> None:
    # delta = x_b + 3e-5 + 2e-5 sin: min = x_b + 1e-5 > x_b, never leaves C+.
    s = classify_impacts(sine(2e-5, X_B + 3e-5), X_B)
    assert s.condition == "none"
    assert s.impact_count == 0
    assert s.drive_fraction == 1.0


def test_stays_on_coast_flank_is_none() -> None:
    s = classify_impacts(sine(1e-5, -X_B - 2e-5), X_B)
    assert (s.condition, s.impact_count, s.coast_fraction) == ("none", 0, 1.0)


def test_floating_without_touching_is_none() -> None:
    s = classify_impacts(sine(0.5 * X_B), X_B)
    assert (s.condition, s.impact_count, s.free_fraction) == ("none", 0, 1.0)


def test_dip_into_gap_is_single_sided_one_impact_per_period() -> None:
    # delta = x_b + 1e-5 + 4e-5 sin(wt): starts in C+ (sin = 0), min = x_b - 3e-5 = 2e-5 > -x_b.
    # Each period: leaves C+ while sin < -1/4 and re-enters before the period ends -> 1 impact.
    delta = sine(4e-5, X_B + 1e-5)
    assert delta.min() > -X_B
    s = classify_impacts(delta, X_B)
    assert s.condition == "single-sided"
    assert (s.drive_impacts, s.coast_impacts) == (N_PERIODS, 0)
    # Time outside C+ per period: sin(x) < -1/4 for x in (pi + asin(1/4), 2 pi - asin(1/4)).
    free = (np.pi - 2 * np.arcsin(0.25)) / (2 * np.pi)
    assert s.free_fraction == pytest.approx(free, abs=2.0 / PER_PERIOD)


def test_coast_side_single_sided_like_004_table4() -> None:
    # 004 Table 4, 2nd gear: delta between -0.0501 mm and -0.0436 mm with x_b = 0.05 mm.
    lo, hi = -0.0501e-3, -0.0436e-3
    delta = sine((hi - lo) / 2, (hi + lo) / 2)
    s = classify_impacts(delta, X_B)
    assert s.condition == "single-sided"
    assert (s.drive_impacts, s.coast_impacts) == (0, N_PERIODS)


def test_crossing_both_flanks_is_double_sided() -> None:
    # delta = 2 x_b sin(wt): starts in G; each period one entry into C+ and one into C-.
    s = classify_impacts(sine(2 * X_B), X_B)
    assert s.condition == "double-sided"
    assert (s.drive_impacts, s.coast_impacts) == (N_PERIODS, N_PERIODS)
    assert s.impact_count == 2 * N_PERIODS


def test_gap_crossed_within_one_sample_counts() -> None:
    s = classify_impacts(np.array([2 * X_B, -2 * X_B, 2 * X_B]), X_B)
    assert (s.condition, s.drive_impacts, s.coast_impacts) == ("double-sided", 1, 1)


def test_transient_into_contact_counts_one_impact() -> None:
    s = classify_impacts(np.array([0.0, 0.0, 2 * X_B, 2 * X_B]), X_B)
    assert (s.condition, s.impact_count) == ("single-sided", 1)


def test_leaving_contact_for_good_is_none() -> None:
    s = classify_impacts(np.array([2 * X_B, 2 * X_B, 0.0, 0.0]), X_B)
    assert (s.condition, s.impact_count) == ("none", 0)


def test_empty_series() -> None:
    s = classify_impacts(np.zeros(0), X_B)
    assert s.condition == "none" and s.impact_count == 0
    assert math.isnan(peak_to_peak([]))
    assert math.isnan(rattle_index([], []))


def test_negative_backlash_rejected() -> None:
    with pytest.raises(AnalysisError, match="half backlash"):
        contact_state([0.0], -1.0)


def test_peak_to_peak_of_sine() -> None:
    # 400 samples per period hit sin = +1 and -1 exactly: p-p = 2 A.
    assert peak_to_peak(sine(455.0, 12.0)) == pytest.approx(910.0, rel=1e-12)


def test_rattle_index_in_phase() -> None:
    # F = F0 sin, v = V0 sin: dP = F0 V0 sin^2; mean(sin^4) = 3/8 over full periods
    # (exact for uniform sampling with >= 5 samples per period) -> RI = F0 V0 sqrt(3/8).
    f0, v0 = 200.0, 0.03
    ri = rattle_index(sine(f0), sine(v0))
    assert ri == pytest.approx(f0 * v0 * math.sqrt(3.0 / 8.0), rel=1e-12)


def test_rattle_index_in_quadrature() -> None:
    # F = F0 sin, v = V0 cos: dP = F0 V0 sin(2wt)/2, RMS = F0 V0 / (2 sqrt 2).
    f0, v0 = 200.0, 0.03
    ri = rattle_index(sine(f0), sine(v0, phase=np.pi / 2))
    assert ri == pytest.approx(f0 * v0 / (2 * math.sqrt(2.0)), rel=1e-12)


def test_rattle_index_constant() -> None:
    assert rattle_index(np.full(10, -3.0), np.full(10, 2.0)) == pytest.approx(6.0)


def test_rattle_index_shape_mismatch() -> None:
    with pytest.raises(AnalysisError, match="shape"):
        rattle_index(np.zeros(3), np.zeros(4))


def test_overall_rattle_index_is_sqrt_of_sum() -> None:
    # 002 eq. 24 as printed: sqrt(sum RI_i).
    assert overall_rattle_index([4.0, 12.0]) == pytest.approx(4.0)
    assert overall_rattle_index([9.0]) == pytest.approx(3.0)


def test_indices_of_mesh() -> None:
    r_b = 0.04
    delta = sine(4e-5, X_B + 1e-5)
    mesh = MeshSeries(
        name="overdrive",
        time_s=t_grid(),
        displacement_m=delta,
        velocity_m_s=sine(0.02),
        acceleration_m_s2=sine(455.0),
        force_n=sine(132.0, 172.0),
        half_backlash_m=X_B,
        output_base_radius_m=r_b,
    )
    ix = indices_of_mesh(mesh, power_loss_w=1.5)
    assert ix.name == "overdrive"
    assert ix.force_mean_n == pytest.approx(172.0)
    assert ix.force_max_n == pytest.approx(304.0)
    assert ix.force_min_n == pytest.approx(40.0)
    assert ix.displacement_min_m == pytest.approx(X_B + 1e-5 - 4e-5)
    assert ix.displacement_max_m == pytest.approx(X_B + 5e-5)
    assert (ix.impact_condition, ix.impact_count) == ("single-sided", N_PERIODS)
    assert ix.rel_acceleration_ptp_m_s2 == pytest.approx(910.0)
    assert ix.rel_acceleration_ptp_rad_s2 == pytest.approx(910.0 / r_b)
    # F v = (172 + 132 s) 0.02 s, s = sin: mean((F v)^2) = 0.02^2 (172^2/2 + 132^2 * 3/8).
    ri = 0.02 * math.sqrt(172.0**2 / 2 + 132.0**2 * 3.0 / 8.0)
    assert ix.rattle_index_w == pytest.approx(ri, rel=1e-12)
    assert ix.power_loss_w == 1.5
    json.dumps(ix.__dict__)
