"""Ensembles (issue 19): the perturbed members, a chaotic case whose ensemble mean is reproducible,
the ``ensemble`` command end to end, and sweeps whose points are ensembles."""

from __future__ import annotations

import csv
import json
import math
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import yaml

from transmission_sim.analysis.ensemble import metric_stats
from transmission_sim.sweep import SweepError, SweepPlan, axes_from_cli, load_study, run_sweep
from transmission_sim.sweep.ensemble import ensemble_groups, members

from .conftest import ROOT, SCENARIO, TINY

CASE_2 = ROOT / "config" / "scenarios" / "mt_rattle_drag_case_2.yaml"
T0_CASE_2 = 5.39212  # engine.mean_torque_nm in mt_rattle_drag_case_2.yaml
C4 = "model.couplings.drag_unloaded.coefficient_nms_rad"
RI_UNLOADED = "gear_unloaded.rattle_index_w"
T_975_1 = 12.706  # Student t, 1 degree of freedom (printed table)


def _ensemble(scenario: Path, runs: int, first: int = 0, fixed: dict | None = None, **kw) -> SweepPlan:
    return SweepPlan(scenario=scenario, axes=(), fixed=dict(fixed or {}), ensemble=runs, ensemble_first=first, **kw)


def _member_values(out: Path, row: dict, key: str) -> list[float]:
    return [json.loads((out / "points" / m["id"] / "result.json").read_text())["metrics"][key] for m in row["members"]]


def test_members_perturb_the_mean_torque_deterministically():
    plan = _ensemble(CASE_2, 4, fixed={"run.duration_s": 0.1})
    groups, errors = ensemble_groups(plan, plan.points())
    (point,) = plan.points()
    group = groups[point.id]
    assert not errors
    assert [m.member for m in group] == [0, 1, 2, 3]
    for m in group:
        assert m.overrides["engine.mean_torque_nm"] == T0_CASE_2 * (1 + m.member * 1e-9)
        assert m.overrides["run.duration_s"] == 0.1 and (m.index, m.coords) == (point.index, point.coords)
    assert group[0].overrides["engine.mean_torque_nm"] == T0_CASE_2  # k = 0: the unperturbed run
    assert len({m.id for m in group}) == 4 and point.id not in {m.id for m in group}
    again, _ = ensemble_groups(plan, plan.points())
    assert again == groups  # the same N and scenario: the same members
    shifted, _ = ensemble_groups(_ensemble(CASE_2, 4, first=4, fixed={"run.duration_s": 0.1}), plan.points())
    assert [m.member for m in shifted[point.id]] == [4, 5, 6, 7]
    assert not {m.id for m in shifted[point.id]} & {m.id for m in group}  # an independent set
    # on top of the point's own torque
    plan_t = _ensemble(CASE_2, 2, fixed={"engine.mean_torque_nm": 6.0})
    (pt,) = plan_t.points()
    assert ensemble_groups(plan_t, [pt])[0][pt.id][1].overrides["engine.mean_torque_nm"] == 6.0 * (1 + 1e-9)


def test_ensemble_keeps_the_point_ids_and_refuses_what_is_not_a_perturbation(tmp_path):
    axes = axes_from_cli([("set", f"{C4}=0.0112188,0.0224376")])
    plain = SweepPlan(scenario=SCENARIO, axes=axes, fixed=dict(TINY))
    ens = SweepPlan(scenario=SCENARIO, axes=axes, fixed=dict(TINY), ensemble=3)
    assert [p.id for p in ens.points()] == [p.id for p in plain.points()]
    assert "ensemble" not in plain.to_dict() and ens.to_dict()["ensemble"]["runs"] == 3
    with pytest.raises(SweepError, match="ensemble must be >= 2"):
        SweepPlan(scenario=SCENARIO, axes=axes, ensemble=1)
    with pytest.raises(SweepError, match="eps"):
        SweepPlan(scenario=SCENARIO, axes=axes, ensemble=2, ensemble_eps=0.0)
    with pytest.raises(SweepError, match="not a small perturbation"):
        members(plain.points()[0], 5.0, runs=3, eps=0.6)
    zero = _ensemble(SCENARIO, 2, fixed={"engine.mean_torque_nm": 0.0})
    groups, errors = ensemble_groups(zero, zero.points())
    (p,) = zero.points()
    assert groups[p.id] == (p,) and "is 0 N m" in errors[p.id]
    with pytest.raises(SweepError, match="every point of the sweep is invalid"):
        run_sweep(zero, tmp_path / "zero", workers=0, progress=None)
    assert not (tmp_path / "zero").exists()


def test_chaotic_case_ensemble_mean_is_reproducible(tmp_path):
    """Seed 004 drag case II, 1.0 s runs, indices over the last 0.5 s: the rattle index of the
    unloaded gear of 10 members (k = 0..9) against that of 30 independent ones (k = 10..39).

    Why these numbers. With the members independent and their mean close to normal,
    (mean_B - mean_A) / (s_A sqrt(1/N + 1/M)) is Student-t with N - 1 degrees of freedom, so
    mean_B lies inside A's interval of confidence c with probability
    P = P(|T_{N-1}| < t_{(1+c)/2, N-1} / sqrt(1 + N/M)). For c = 0.95 that is at most 0.95 (as M -> oo,
    B's mean -> the true mean) and 0.92 for N = 10, M = 30: a check of the 95 % interval would fail on
    about one model change in twelve without anything being wrong. So the check uses A's 99.9 %
    interval: P = 0.9975 (t_{.9995,9} = 4.781, / sqrt(4/3) = 4.14). Resampling 200 measured members
    of this very window (CV 0.34, skewness 0.5) gave 0.996 for this check, and 0.915 for the 95 % one.
    That the case is chaotic: the 10 members must all differ and spread by more than 5 % of their
    mean (measured CV 0.34; a case that is not chaotic spreads by about eps = 1e-9, and with
    sigma / mu = 0.34 the chance of a sample CV below 0.05 is P(chi2_9 < 9 (0.05 / 0.34)^2) = 5e-7).
    Cost: 40 runs of 1 s at about 0.5-0.9 s each on 2 cores, 20-35 s.
    """
    window = {"run.duration_s": 1.0, "indices.skip_s": 0.5}
    n, m = 10, 30
    out_a, out_b = tmp_path / "a", tmp_path / "b"
    a = run_sweep(_ensemble(CASE_2, n, 0, window), out_a, workers=2, progress=None)
    b = run_sweep(_ensemble(CASE_2, m, n, window), out_b, workers=2, progress=None)
    assert (a.ok, a.computed, b.ok, b.computed) == (1, n, 1, m)
    (row_a,) = json.loads((out_a / "results.json").read_text())["points"]
    (row_b,) = json.loads((out_b / "results.json").read_text())["points"]
    assert {x["member"] for x in row_a["members"]} == set(range(n))
    assert {x["member"] for x in row_b["members"]} == set(range(n, n + m))
    ri_a, ri_b = _member_values(out_a, row_a, RI_UNLOADED), _member_values(out_b, row_b, RI_UNLOADED)

    assert len(set(ri_a)) == n, "members with the same rattle index: the perturbation did not act"
    cv = np.std(ri_a, ddof=1) / np.mean(ri_a)
    assert cv > 0.05, f"not chaotic: members spread by {cv:.2g} of their mean"

    mean_b = float(np.mean(ri_b))
    wide = metric_stats(RI_UNLOADED, ri_a, confidence=0.999)
    assert wide.contains(mean_b), (wide.interval, mean_b)
    # the row's statistics are those of its members (95 %, what the command and the sweep report)
    stats_a = row_a["stats"][RI_UNLOADED]
    assert stats_a["n"] == n and stats_a["mean"] == pytest.approx(np.mean(ri_a))
    assert stats_a["ci_low"] < stats_a["mean"] < stats_a["ci_high"]
    assert row_b["metrics"][RI_UNLOADED] == pytest.approx(mean_b)


def _cli(*args: str) -> list[str]:
    return [sys.executable, "-m", "transmission_sim.cli", "ensemble", *args]


SHORT = ("--duration", "0.3", "--set", "indices.skip_s=0.1")


def test_command_writes_ensemble_json_and_prints_the_table(tmp_path):
    out = tmp_path / "ens"
    result = subprocess.run(_cli(str(CASE_2), "--runs", "2", *SHORT, "--jobs", "2", "--out", str(out)),
                            cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr
    doc = json.loads((out / "ensemble.json").read_text())
    assert doc["ensemble"]["runs"] == 2 and doc["ensemble"]["first"] == 0
    assert [m["member"] for m in doc["members"]] == [0, 1]
    assert [m["engine.mean_torque_nm"] for m in doc["members"]] == [T0_CASE_2, T0_CASE_2 * (1 + 1e-9)]
    assert all(m["status"] == "ok" and (out / m["bag"] / "metadata.yaml").is_file() for m in doc["members"])
    x = [m["metrics"][RI_UNLOADED] for m in doc["members"]]
    st = doc["statistics"]["metrics"][RI_UNLOADED]
    half = T_975_1 * abs(x[0] - x[1]) / 2  # s = |x0 - x1| / sqrt(2), half-width t s / sqrt(2)
    assert st["mean"] == pytest.approx((x[0] + x[1]) / 2)
    assert (st["ci_low"], st["ci_high"]) == pytest.approx((st["mean"] - half, st["mean"] + half), rel=1e-3)
    assert "gear_unloaded.rel_acceleration_ptp_rad_s2" in doc["statistics"]["metrics"]  # every index
    cond = doc["statistics"]["conditions"]["gear_unloaded"]
    assert cond["none"] + cond["single-sided"] + cond["double-sided"] == 2
    row = next(line for line in result.stdout.splitlines() if line.startswith("gear_unloaded"))
    assert f"{st['mean']:.4g} [" in row and cond["majority"] in row
    assert "ensemble.json" in result.stdout
    assert not list(out.glob(".*.tmp"))
    # again with more members: only the new one runs
    more = subprocess.run(_cli(str(CASE_2), "--runs", "3", *SHORT, "--jobs", "1", "--out", str(out)),
                          cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert more.returncode == 0, more.stderr
    assert "1 run in" in more.stdout and "2 reused" in more.stdout
    assert len(json.loads((out / "ensemble.json").read_text())["members"]) == 3


def test_command_bad_input_exits_2_naming_it(tmp_path):
    cases = [
        (("--runs", "0"), "--runs"),
        (("--runs", "4", "--jobs", "-1"), "--jobs"),
        (("--runs", "4", "--eps", "0"), "--eps"),
        (("--runs", "4", "--first", "-2"), "--first"),
        (("--runs", "4", "--set", "engine.mean_torque_nm=0"), "engine.mean_torque_nm"),
        (("--runs", "4", "--set", "model.couplings.nope.coefficient_nms_rad=1"), "nope"),
    ]
    for i, (extra, named) in enumerate(cases):
        result = subprocess.run(_cli(str(CASE_2), *extra, "--out", str(tmp_path / f"o{i}")),
                                cwd=ROOT, capture_output=True, text=True, timeout=120)
        assert result.returncode == 2, (extra, result.stderr)
        lines = result.stderr.strip().splitlines()
        assert len(lines) == 1 and named in lines[0], (extra, result.stderr)
        assert not (tmp_path / f"o{i}").exists()
    missing = subprocess.run(_cli(str(tmp_path / "missing.yaml"), "--runs", "2", "--out", str(tmp_path / "m")),
                             cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert missing.returncode == 2 and "missing.yaml" in missing.stderr


def test_ctrl_c_keeps_finished_members_and_leaves_no_ensemble_json(tmp_path):
    out = tmp_path / "ens"
    common = ("--duration", "0.5", "--set", "indices.skip_s=0.1", "--jobs", "1", "--out", str(out))
    args = _cli(str(CASE_2), "--runs", "6", *common)
    done = subprocess.run(_cli(str(CASE_2), "--runs", "2", *common), cwd=ROOT, capture_output=True, text=True,
                          timeout=300)
    assert done.returncode == 0 and (out / "ensemble.json").is_file()  # an earlier, finished command
    # SIGINT at its default in the child (a background job starts with SIGINT ignored), see test_cli
    proc = subprocess.Popen(args, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.monotonic() + 120
    while len(list(out.glob("points/*/result.json"))) < 3 and time.monotonic() < deadline and proc.poll() is None:
        time.sleep(0.05)
    assert proc.poll() is None, proc.communicate()
    proc.send_signal(signal.SIGINT)
    _, stderr = proc.communicate(timeout=60)
    assert proc.returncode == 130, stderr
    finished = len(list(out.glob("points/*/result.json")))
    assert 3 <= finished < 6
    assert not (out / "ensemble.json").exists()  # it described the earlier command only
    rerun = subprocess.run(args, cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert rerun.returncode == 0, rerun.stderr
    assert f"{finished} reused" in rerun.stdout
    assert len(json.loads((out / "ensemble.json").read_text())["members"]) == 6


def test_sweep_points_as_ensembles_report_intervals_and_the_trend(tmp_path):
    study = tmp_path / "study.yaml"
    study.write_text(yaml.safe_dump({
        "name": "tiny_ensemble", "scenario": str(SCENARIO), "ensemble": 2, "set": dict(TINY),
        "parameters": [{"path": C4, "values": [0.0112188, 0.0224376]}]}))
    out = tmp_path / "sweep"
    result = subprocess.run([sys.executable, "-m", "transmission_sim.cli", "sweep", "--study", str(study),
                             "--workers", "2", "--out", str(out)], cwd=ROOT, capture_output=True, text=True,
                            timeout=300)
    assert result.returncode == 0, result.stderr
    doc = json.loads((out / "results.json").read_text())
    assert doc["ensemble"]["runs"] == 2 and doc["counts"] == {"ok": 2, "failed": 0, "pending": 0}
    key = "overall_rattle_index_sqrt_w"
    for row in doc["points"]:
        assert len(row["members"]) == 2 and all(m["status"] == "ok" for m in row["members"])
        x = _member_values(out, row, key)
        mean, half = (x[0] + x[1]) / 2, T_975_1 * abs(x[0] - x[1]) / 2
        assert row["metrics"][key] == pytest.approx(mean)
        st = row["stats"][key]
        assert st["n"] == 2 and st["ci_low"] == pytest.approx(mean - half, rel=1e-3, abs=1e-12)
        assert row["metrics"]["gear_unloaded.impact_condition"] in ("none", "single-sided", "double-sided")
    assert len(list((out / "points").glob("*/result.json"))) == 4
    assert doc["trend"][0].startswith(f"{key} along {C4}")
    assert len(doc["trend"]) == 2 and doc["trend"][1].startswith("0.01122 -> 0.02244: ")
    assert "trend " in result.stdout and doc["trend"][1] in result.stdout
    assert "2 ensemble members each" in result.stdout
    with open(out / "results.csv") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 2
    for r, row in zip(rows, doc["points"], strict=True):
        assert float(r[f"{key}.ci_high"]) == row["stats"][key]["ci_high"]
        assert r["members_ok"] == "2" and math.isfinite(float(r[f"{key}.std"]))
    assert (out / "plots" / "overall_rattle_index_sqrt_w.png").is_file()


def test_sweep_cli_ensemble_option():
    from transmission_sim.sweep.command import plan_from_args

    from .test_plan import _args

    plan = plan_from_args(_args(str(SCENARIO), "--set", f"{C4}=1,2", "--ensemble", "4", "--out", "x"))
    assert plan.ensemble == 4
    with pytest.raises(SweepError, match="--ensemble must be >= 2"):
        plan_from_args(_args(str(SCENARIO), "--set", f"{C4}=1,2", "--ensemble", "1", "--out", "x"))


def test_shipped_rattle_studies_ask_for_ensembles_and_zero_turns_it_off():
    from transmission_sim.sweep.command import plan_from_args

    from .test_plan import _args

    studies = Path(__file__).resolve().parents[2] / "config" / "studies"
    for f in sorted(studies.glob("seed00[24]_*.yaml")):
        assert load_study(f).ensemble >= 5, f.name  # every rattle study reports intervals
    td4 = str(studies / "seed004_td4_drag.yaml")
    assert plan_from_args(_args("--study", td4, "--out", "x")).ensemble == 10
    assert plan_from_args(_args("--study", td4, "--ensemble", "0", "--out", "x")).ensemble == 0


def test_study_names_the_metrics_its_trend_lines_judge(tmp_path):
    study = tmp_path / "s.yaml"
    base = {"scenario": str(SCENARIO), "ensemble": 2, "parameters": [{"path": C4, "values": [1.0, 2.0]}]}
    study.write_text(yaml.safe_dump({**base, "trend": ["gear_unloaded.rattle_index_w"]}))
    assert load_study(study).trend == ("gear_unloaded.rattle_index_w",)
    study.write_text(yaml.safe_dump(base))
    assert load_study(study).trend == ("overall_rattle_index_sqrt_w",)
    study.write_text(yaml.safe_dump({**base, "trend": "gear_5"}))
    with pytest.raises(SweepError, match="trend: expected a list of metric names"):
        load_study(study)
