"""Running sweeps: resuming recomputes nothing finished, failing points are recorded, plots.

Each point is a 0.05 s run of the shipped seed 004 scenario (see conftest.TINY).
"""

from __future__ import annotations

import json
import struct
from pathlib import Path

import pytest

from transmission_sim.sweep import SweepError, SweepPlan, axes_from_cli, run_sweep

from .conftest import FRF, SCENARIO, TINY

C4 = "model.couplings.drag_unloaded.coefficient_nms_rad"
XB = "model.couplings.gear_unloaded.half_backlash_m"


def _plan(*items: tuple[str, str]) -> SweepPlan:
    return SweepPlan(scenario=SCENARIO, axes=axes_from_cli(list(items)), fixed=dict(TINY))


def _mtimes(out: Path) -> dict[str, int]:
    return {p.parent.name: p.stat().st_mtime_ns for p in (out / "points").glob("*/result.json")}


def _bag_mtimes(out: Path) -> dict[str, int]:
    return {p.parent.parent.name: p.stat().st_mtime_ns for p in (out / "points").glob("*/bag/metadata.yaml")}


def _png_size(path: Path) -> tuple[int, int]:
    head = path.read_bytes()[:24]
    assert head[:8] == b"\x89PNG\r\n\x1a\n"
    return struct.unpack(">II", head[16:24])


def test_resume_recomputes_nothing_finished(tmp_path):
    out = tmp_path / "sweep"
    # "interrupted" sweep: only the first half of the c4 values ran
    first = run_sweep(_plan(("set", f"{C4}=0.0112188,0.0224376"), ("set", f"{XB}=5e-5")), out,
                      workers=2, progress=None)
    assert (first.total, first.computed, first.ok) == (2, 2, 2)
    done_before = _mtimes(out)
    bags_before = _bag_mtimes(out)
    assert len(done_before) == 2 and len(bags_before) == 2

    full = _plan(("set", f"{C4}=0.0112188,0.0224376,0.0336564,0.0448752"), ("set", f"{XB}=5e-5"))
    second = run_sweep(full, out, workers=2, progress=None)
    assert (second.total, second.computed, second.reused, second.ok) == (4, 2, 2, 4)
    after = _mtimes(out)
    for pid, mtime in done_before.items():
        assert after[pid] == mtime, "a finished point was rewritten"
    for pid, mtime in bags_before.items():
        assert _bag_mtimes(out)[pid] == mtime, "a finished point was simulated again"

    results = (out / "results.json").read_text()
    third = run_sweep(full, out, workers=2, progress=None)
    assert (third.computed, third.reused) == (0, 4)
    assert _mtimes(out) == after
    assert (out / "results.json").read_text() == results


def test_partial_bag_of_an_interrupted_point_is_replaced(tmp_path):
    out = tmp_path / "sweep"
    plan = _plan(("set", f"{C4}=0.0112188,0.0224376"))
    pts = plan.points()
    # what a killed worker leaves: a bag directory without metadata.yaml and no result.json
    partial = out / "points" / pts[1].id / "bag"
    partial.mkdir(parents=True)
    (partial / "partial.mcap").write_bytes(b"not finished")
    outcome = run_sweep(plan, out, workers=0, progress=None)
    assert (outcome.computed, outcome.ok) == (2, 2)
    assert (partial / "metadata.yaml").is_file()
    assert not (partial / "partial.mcap").exists()


def test_failing_points_are_recorded_and_the_rest_finish(tmp_path):
    out = tmp_path / "sweep"
    missing_frf = tmp_path / "no_such_frf.yaml"
    # inertia -0.001: rejected when the scenario loads; missing FRF file: fails inside simulate
    plan = _plan(("set", "model.bodies.hub.inertia_kg_m2=0.004362,-0.001"),
                 ("set", f"housing.frf={FRF},{missing_frf}"))
    outcome = run_sweep(plan, out, workers=2, progress=None)
    assert (outcome.total, outcome.ok, outcome.failed, outcome.pending) == (4, 1, 3, 0)
    doc = json.loads((out / "results.json").read_text())
    by_cfg = {(p["overrides"]["model.bodies.hub.inertia_kg_m2"], p["overrides"]["housing.frf"]): p
              for p in doc["points"]}
    good = by_cfg[(0.004362, str(FRF))]
    assert good["status"] == "ok" and good["error"] is None
    assert good["metrics"]["overall_rattle_index_sqrt_w"] > 0
    for frf in (str(FRF), str(missing_frf)):
        bad = by_cfg[(-0.001, frf)]
        assert bad["status"] == "failed"
        assert "inertia_kg_m2" in bad["error"]
    runtime = by_cfg[(0.004362, str(missing_frf))]
    assert runtime["status"] == "failed"
    assert "no_such_frf.yaml" in runtime["error"]
    csv_lines = (out / "results.csv").read_text().splitlines()
    assert len(csv_lines) == 5 and csv_lines[0].startswith("index,id,status,")
    assert sum(",failed," in line for line in csv_lines) == 3
    # failed points are finished: not rerun unless asked
    again = run_sweep(plan, out, workers=0, progress=None)
    assert again.computed == 0
    retry = run_sweep(plan, out, workers=0, progress=None, retry_failed=True)
    assert retry.computed == 3 and retry.failed == 3


def test_every_point_invalid_is_an_error_and_writes_nothing(tmp_path):
    out = tmp_path / "sweep"
    plan = _plan(("set", "model.couplings.no_such_coupling.coefficient_nms_rad=1,2"))
    with pytest.raises(SweepError, match="no_such_coupling"):
        run_sweep(plan, out, workers=0, progress=None)
    assert not out.exists()


def test_other_scenario_in_the_same_directory_is_refused(tmp_path):
    out = tmp_path / "sweep"
    run_sweep(_plan(("set", f"{C4}=0.0112188")), out, workers=0, progress=None)
    other = SweepPlan(scenario=SCENARIO.parent / "mt_rattle_td4_1000.yaml",
                      axes=axes_from_cli([("set", f"{C4}=0.0112188")]), fixed=dict(TINY))
    with pytest.raises(SweepError, match="belongs to scenario"):
        run_sweep(other, out, workers=0, progress=None)


def test_plots_one_and_two_parameters(tmp_path):
    one = run_sweep(_plan(("set", f"{C4}=0.0112188,0.0224376")), tmp_path / "one", workers=0, progress=None)
    two = run_sweep(_plan(("set", f"{C4}=0.0112188,0.0224376"), ("set", f"{XB}=log:2e-5:8e-5:2")),
                    tmp_path / "two", workers=0, progress=None)
    meshes = ("headset", "gear_3rd", "gear_unloaded")
    expected = {"overall_rattle_index_sqrt_w.png", "total_power_loss_w.png",
                *(f"{m}_rattle_index_w.png" for m in meshes)}
    for outcome in (one, two):
        assert {p.name for p in outcome.plots} == expected
        for p in outcome.plots:
            assert p.stat().st_size > 0
            assert _png_size(p) == (1000, 400)
