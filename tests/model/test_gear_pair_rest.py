"""Seed 003 sweep started from rest at every frequency (``SweepSettings(start="rest")``).

Each point is an independent run from the undeformed state, so the up and the down sweep must
give the same number at each frequency (unlike continuation, whose branches differ). In the
overlap band, 003's finding holds under this procedure: the engaging clearance's start-up impacts
leave CI on the low branch while NC reaches the large-amplitude one.
"""

from __future__ import annotations

from pathlib import Path

from transmission_sim.studies.gear_pair_sweep import SweepSettings, sweep_direction

ROOT = Path(__file__).resolve().parents[2]


def _scenario(c: str) -> Path:
    return ROOT / "config" / "scenarios" / f"gear_pair_{c}.yaml"


def test_points_from_rest_do_not_depend_on_the_sweep_direction() -> None:
    s = SweepSettings(start_hz=1600.0, step_hz=100.0, count=3, steps_per_frequency=20_000, skip_steps=10_000,
                      start="rest")
    up = {p.frequency_hz: p.odte_rms_m for p in sweep_direction(_scenario("nc"), "nc", "up", s).points}
    down = {p.frequency_hz: p.odte_rms_m for p in sweep_direction(_scenario("nc"), "nc", "down", s).points}
    assert up.keys() == down.keys()
    for f in up:
        assert up[f] == down[f]  # same start, same steps: bitwise the same run


def test_clearance_keeps_ci_below_nc_in_the_overlap_band_from_rest() -> None:
    s = SweepSettings(start_hz=1700.0, step_hz=25.0, count=1, start="rest")  # 1e5 steps as 003
    nc = sweep_direction(_scenario("nc"), "nc", "up", s).points[0]
    ci = sweep_direction(_scenario("ci"), "ci", "up", s).points[0]
    assert ci.odte_rms_m < 0.5 * nc.odte_rms_m
