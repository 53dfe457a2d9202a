"""Ensemble statistics on synthetic data with answers derived by hand (not from the implementation)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from transmission_sim.analysis import AnalysisError, IndexTable, MeshIndices
from transmission_sim.analysis.ensemble import (
    ConditionCounts,
    MetricStats,
    ensemble_stats,
    index_metrics,
    intervals_separate,
    metric_stats,
    stats_of_tables,
    trend,
)

# Student t quantiles from a printed table (e.g. NIST/SEMATECH e-Handbook 1.3.6.7.2), not from scipy
T_975 = {1: 12.706, 4: 2.776, 9: 2.262}
T_995_4 = 4.604


def test_t_interval_of_a_fixed_sample_by_hand():
    # x = 1..5: mean 3, s^2 = (4 + 1 + 0 + 1 + 4) / 4 = 2.5, half-width t_{.975,4} sqrt(2.5 / 5)
    s = metric_stats("x", [1.0, 2.0, 3.0, 4.0, 5.0])
    half = T_975[4] * math.sqrt(2.5 / 5)
    assert (s.n, s.missing, s.mean) == (5, 0, 3.0)
    assert s.std == pytest.approx(math.sqrt(2.5), rel=1e-12)
    assert s.ci_low == pytest.approx(3.0 - half, abs=1e-3)
    assert s.ci_high == pytest.approx(3.0 + half, abs=1e-3)
    assert s.half_width == pytest.approx(half, abs=1e-3)
    assert s.relative_half_width == pytest.approx(half / 3.0, abs=1e-3)
    wide = metric_stats("x", [1.0, 2.0, 3.0, 4.0, 5.0], confidence=0.99)
    assert wide.half_width == pytest.approx(T_995_4 * math.sqrt(0.5), abs=1e-3)


def test_two_members_use_one_degree_of_freedom():
    # x = (2, 4): mean 3, s = sqrt(2), half-width 12.706 * sqrt(2) / sqrt(2) = 12.706
    s = metric_stats("x", [2, 4])
    assert s.mean == 3.0 and s.std == pytest.approx(math.sqrt(2.0))
    assert s.interval == pytest.approx((3.0 - T_975[1], 3.0 + T_975[1]), abs=1e-3)


def test_missing_values_are_left_out_and_counted():
    s = metric_stats("x", [1.0, None, 2.0, float("nan"), 3.0])
    assert (s.n, s.missing, s.mean, s.std) == (3, 2, 2.0, 1.0)
    one = metric_stats("x", [7.0, None])
    assert one.mean == 7.0 and math.isnan(one.std) and math.isnan(one.ci_low)
    assert not one.contains(7.0)  # no interval, no claim
    none = metric_stats("x", [])
    assert none.n == 0 and math.isnan(none.mean)


def test_bad_input_is_named():
    with pytest.raises(AnalysisError, match="confidence"):
        metric_stats("x", [1.0, 2.0], confidence=1.0)
    with pytest.raises(AnalysisError, match="'ri'.*'a lot'"):
        metric_stats("ri", [1.0, "a lot"])
    with pytest.raises(AnalysisError, match="g.impact_condition.*'sideways'"):
        ensemble_stats([{"g.impact_condition": "sideways"}])


def test_interval_covers_a_known_mean_95_percent_of_the_time():
    # 4000 samples of 10 from N(5, 2^2): the fraction of intervals holding 5 is binomial with
    # p = 0.95, sd sqrt(0.95 * 0.05 / 4000) = 0.0034; +-0.015 is 4.4 sd (fixed seed: deterministic)
    rng = np.random.default_rng(19)
    draws = rng.normal(5.0, 2.0, size=(4000, 10))
    hits = sum(metric_stats("x", list(row)).contains(5.0) for row in draws)
    assert abs(hits / 4000 - 0.95) < 0.015
    # the interval of a larger sample is narrower by about sqrt(10 / 40) (t: 2.262 vs 2.023)
    widths = [metric_stats("x", list(rng.normal(5.0, 2.0, size=n))).half_width for n in (10, 40) for _ in range(200)]
    assert np.mean(widths[200:]) / np.mean(widths[:200]) == pytest.approx(2.023 / 2.262 * 0.5, rel=0.1)


def test_intervals_separate_and_trend():
    assert intervals_separate((0.0, 1.0), (1.5, 2.0))
    assert intervals_separate((1.5, 2.0), (0.0, 1.0))
    assert not intervals_separate((0.0, 1.0), (1.0, 2.0))  # a common end point
    assert not intervals_separate((0.0, 1.0), (0.5, 0.7))
    assert not intervals_separate((0.0, math.nan), (5.0, 6.0))  # undefined: no claim

    def stats(low: float, high: float) -> MetricStats:
        return MetricStats("x", 4, 0, 0.5 * (low + high), 1.0, low, high, 0.95)

    assert trend(stats(0, 1), stats(2, 3)) == "up"
    assert trend(stats(2, 3), stats(0, 1)) == "down"
    assert trend(stats(0, 2), stats(1, 3)) == "none"


def test_condition_counts_and_majority_ties_to_the_more_severe():
    c = ConditionCounts("g", none=1, single_sided=3, double_sided=2)
    assert c.majority == "single-sided"
    assert ConditionCounts("g", 2, 2, 0).majority == "single-sided"
    assert ConditionCounts("g", 2, 0, 2).majority == "double-sided"
    assert ConditionCounts("g", 1, 1, 1).majority == "double-sided"
    assert ConditionCounts("g", 0, 0, 0, missing=3).majority is None


def _mesh(name: str, ri: float, impacts: int, condition: str) -> MeshIndices:
    return MeshIndices(name=name, half_backlash_m=5e-5, force_mean_n=10.0 * ri, force_max_n=100.0, force_min_n=-1.0,
                       displacement_min_m=-6e-5, displacement_max_m=6e-5, impact_condition=condition,  # type: ignore[arg-type]
                       impact_count=impacts, drive_impacts=impacts, coast_impacts=0, free_fraction=0.5,
                       rel_acceleration_ptp_m_s2=1000.0 * ri, rel_acceleration_ptp_rad_s2=2e4 * ri,
                       rattle_index_w=ri, power_loss_w=math.nan)


def _table(ri_a: float, ri_b: float, impacts: int, cond_b: str) -> IndexTable:
    meshes = (_mesh("a", ri_a, 10, "double-sided"), _mesh("b", ri_b, impacts, cond_b))
    return IndexTable(bag_path="", skip_s=0.0, analysed_s=1.0, meshes=meshes,
                      overall_rattle_index=math.sqrt(ri_a + ri_b), total_power_loss_w=5.0)


def test_index_metrics_hold_every_numeric_index():
    m = index_metrics(_table(4.0, 0.5, 3, "single-sided"))
    assert m["overall_rattle_index_sqrt_w"] == pytest.approx(math.sqrt(4.5))
    assert m["b.impact_condition"] == "single-sided"
    for field in ("rattle_index_w", "rel_acceleration_ptp_m_s2", "rel_acceleration_ptp_rad_s2", "impact_count",
                  "force_mean_n", "force_max_n", "force_min_n", "displacement_min_m", "free_fraction"):
        assert f"b.{field}" in m
    assert "b.half_backlash_m" not in m and "b.name" not in m
    assert m["b.power_loss_w"] is None  # NaN -> None, as in the sweep metrics


def test_statistics_of_index_tables():
    # RI of mesh b over 4 runs: 0.2, 0.4, 0.6, 0.8 -> mean 0.5, s^2 = (0.09 + 0.01 + 0.01 + 0.09) / 3
    tables = [_table(4.0, ri, n, c) for ri, n, c in
              ((0.2, 1, "single-sided"), (0.4, 2, "single-sided"), (0.6, 3, "double-sided"), (0.8, 0, "none"))]
    st = stats_of_tables(tables)
    ri = st.metric("b.rattle_index_w")
    s = math.sqrt(0.2 / 3)
    assert (st.runs, ri.n, ri.mean) == (4, 4, pytest.approx(0.5))
    assert ri.std == pytest.approx(s)
    assert ri.half_width == pytest.approx(3.182 * s / 2, abs=1e-3)  # t_{.975,3} = 3.182
    assert st.metric("b.impact_count").mean == pytest.approx(1.5)
    assert st.metric("a.rattle_index_w").std == 0.0  # identical runs: a zero-width interval
    assert st.meshes == ("a", "b")
    b = st.conditions[1]
    assert (b.none, b.single_sided, b.double_sided, b.majority) == (1, 2, 1, "single-sided")
    with pytest.raises(AnalysisError, match="no metric 'c.rattle_index_w'"):
        st.metric("c.rattle_index_w")
    doc = json.loads(st.to_json())
    assert doc["metrics"]["b.rattle_index_w"]["mean"] == pytest.approx(0.5)
    assert doc["conditions"]["b"] == {"mesh": "b", "none": 1, "single-sided": 2, "double-sided": 1, "missing": 0,
                                      "majority": "single-sided"}
    assert doc["metrics"]["b.power_loss_w"]["n"] == 0 and doc["metrics"]["b.power_loss_w"]["mean"] is None
    assert MetricStats.from_dict(doc["metrics"]["b.rattle_index_w"]) == ri
    text = st.to_text()
    assert "ensemble of 4 runs" in text and "95 % interval" in text
    row_b = next(line for line in text.splitlines() if line.startswith("b "))
    assert "0.5 [" in row_b and "1/2/1" in row_b and "single-sided" in row_b
    assert f"{100 * ri.relative_half_width:.1f} %" in row_b


def test_members_missing_a_metric_count_as_missing():
    st = ensemble_stats([{"x": 1.0, "label": "a"}, {"x": 3.0}, {"y": 2.0}])
    assert st.metric("x").n == 2 and st.metric("x").missing == 1
    assert st.get("label") is None  # text that is not a condition is not a metric
