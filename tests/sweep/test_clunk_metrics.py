"""Clunk metrics of a sweep point: keys per shift-event window, the grouped bar chart, plan checks.

A one-point DCT sweep of 0.25 s runs the upshift schedule's 2nd-gear preselection (dogs at about
0.14 s), so its clunk metrics must hold that gear-engagement window.
"""

from __future__ import annotations

import json
import math
import struct
from pathlib import Path

import pytest

from transmission_sim.analysis.clunk import ClunkRow, ClunkTable
from transmission_sim.sweep import SweepError, SweepPlan, axes_from_cli, run_sweep
from transmission_sim.sweep.worker import clunk_metrics_of

ROOT = Path(__file__).resolve().parents[2]
UPSHIFT = ROOT / "config" / "scenarios" / "dct_upshift_1_to_4.yaml"


def _row(kind: str, element: str, start: float, channel: str, p2p: float) -> ClunkRow:
    return ClunkRow(kind, element, start + 0.01, math.nan, start, start + 0.06, channel, 10, p2p, p2p / 4, "ok")


def test_keys_number_repeated_windows_in_time_order() -> None:
    table = ClunkTable((
        _row("cross_shift", "K1->K2", 0.5, "p1_mag", 30.0),
        _row("cross_shift", "K1->K2", 0.5, "p1_x", 20.0),
        _row("gear_engagement", "sync_2", 0.8, "p1_mag", 7.0),
        _row("cross_shift", "K1->K2", 2.0, "p1_mag", 40.0),
        _row("torque_zero_crossing", "mesh_1", 2.5, "p1_mag", math.nan),
    ))
    m = clunk_metrics_of(table)
    assert m["clunk.cross_shift:K1->K2.p1_mag.peak_to_peak_m_s2"] == 30.0
    assert m["clunk.cross_shift:K1->K2.p1_x.rms_m_s2"] == 5.0
    assert m["clunk.cross_shift:K1->K2#2.p1_mag.peak_to_peak_m_s2"] == 40.0
    assert m["clunk.gear_engagement:sync_2.p1_mag.peak_to_peak_m_s2"] == 7.0
    assert m["clunk.torque_zero_crossing:mesh_1.p1_mag.peak_to_peak_m_s2"] is None  # NaN -> None (JSON)
    assert len(m) == 10


def test_unknown_metric_kind_is_refused() -> None:
    with pytest.raises(SweepError, match="metrics"):
        SweepPlan(scenario=UPSHIFT, axes=axes_from_cli([("set", "run.seed=1,2")]), metrics=("noise",))


def test_dct_point_reports_the_preselection_window_and_plots(tmp_path: Path) -> None:
    plan = SweepPlan(scenario=UPSHIFT, axes=axes_from_cli([("set", "model.bodies.gear2.inertia_kg_m2=0.0015,0.0016")]),
                     fixed={"run.duration_s": 0.25}, metrics=("clunk",))
    out = run_sweep(plan, tmp_path / "sweep", workers=2, progress=None)
    assert (out.ok, out.failed) == (2, 0)
    rows = json.loads(out.results_json.read_text())["points"]
    for r in rows:
        p2p = r["metrics"]["clunk.gear_engagement:sync_2.p1_mag.peak_to_peak_m_s2"]
        assert p2p is not None and p2p > 0.0
        assert not any(k.startswith("overall_rattle") for k in r["metrics"])  # rattle not asked for
    png = tmp_path / "sweep" / "plots" / "clunk_peak_to_peak_p1_mag.png"
    assert png in out.plots and png.stat().st_size > 5000
    assert struct.unpack(">II", png.read_bytes()[16:24]) == (1000, 400)
    with pytest.raises(SweepError, match="metrics"):  # resuming with other metrics would mix tables
        run_sweep(SweepPlan(scenario=UPSHIFT, axes=plan.axes, fixed=plan.fixed, metrics=("rattle", "clunk")),
                  tmp_path / "sweep", workers=0, progress=None)


SOUND = ROOT / "config" / "sound" / "synthetic_sound_p1.csv"


def test_sound_metrics_need_their_transfer_set_and_only_they() -> None:
    axes = axes_from_cli([("set", "run.seed=1,2")])
    with pytest.raises(SweepError, match="sound_transfer"):
        SweepPlan(scenario=UPSHIFT, axes=axes, metrics=("clunk", "sound"))
    with pytest.raises(SweepError, match="sound_transfer"):
        SweepPlan(scenario=UPSHIFT, axes=axes, metrics=("clunk",), sound_transfer=SOUND)
    with pytest.raises(SweepError, match="no such file"):
        SweepPlan(scenario=UPSHIFT, axes=axes, metrics=("sound",), sound_transfer=ROOT / "nope.csv")


def test_the_seed000_studies_report_loudness_beside_the_clunk_indices() -> None:
    from transmission_sim.sweep import load_study

    for name in ("seed000_idle_inertia_upshift", "seed000_idle_inertia_downshift"):
        plan = load_study(ROOT / "config" / "studies" / f"{name}.yaml")
        assert plan.metrics == ("clunk", "sound") and plan.sound_transfer.resolve() == SOUND


def test_a_dct_point_reports_the_loudness_of_the_preselection_window(tmp_path: Path) -> None:
    plan = SweepPlan(scenario=UPSHIFT, axes=axes_from_cli([("set", "model.bodies.gear2.inertia_kg_m2=0.0015,0.0016")]),
                     fixed={"run.duration_s": 0.25}, metrics=("clunk", "sound"), sound_transfer=SOUND)
    out = run_sweep(plan, tmp_path / "sweep", workers=2, progress=None)
    assert (out.ok, out.failed) == (2, 0)
    for r in json.loads(out.results_json.read_text())["points"]:
        m = r["metrics"]
        assert m["sound.gear_engagement:sync_2.loudness_max_sone"] >= m["sound.gear_engagement:sync_2.loudness_n5_sone"] > 0
        assert m["sound.run.loudness_sone"] > 0 and m["sound.run.sharpness_acum"] > 0
    assert tmp_path / "sweep" / "plots" / "sound_loudness_max.png" in out.plots
