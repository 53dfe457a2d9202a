"""Plans: grid order, linked parameters, Latin hypercube strata, point ids, study files."""

from __future__ import annotations

import json

import numpy as np
import pytest
import yaml

from transmission_sim.sweep import SweepError, SweepPlan, axes_from_cli, load_study, point_id

from .conftest import MODEL, ROOT, SCENARIO

STUDIES = ROOT / "config" / "studies"


def test_grid_is_full_factorial_first_axis_slowest():
    axes = axes_from_cli([("set", "a.x=1,2"), ("set", "b.y=10,20,30")])
    plan = SweepPlan(scenario=SCENARIO, axes=axes, fixed={"run.duration_s": 0.1})
    pts = plan.points()
    assert [(p.overrides["a.x"], p.overrides["b.y"]) for p in pts] == [
        (1, 10), (1, 20), (1, 30), (2, 10), (2, 20), (2, 30)]
    assert all(p.overrides["run.duration_s"] == 0.1 for p in pts)
    assert [p.coords for p in pts][:2] == [(0, 0), (0, 1)]
    assert len({p.id for p in pts}) == 6


def test_linked_values_move_with_their_axis():
    axes = axes_from_cli([("set", "c=1,2,3"), ("link", "t=10,20,30"), ("set", "xb=5,6")])
    pts = SweepPlan(scenario=SCENARIO, axes=axes).points()
    assert len(pts) == 6
    assert all(p.overrides["t"] == 10 * p.overrides["c"] for p in pts)


def test_link_needs_same_length_and_a_set_before():
    with pytest.raises(SweepError, match="--link t=1,2"):
        axes_from_cli([("set", "c=1,2,3"), ("link", "t=1,2")])
    with pytest.raises(SweepError, match="--link must follow"):
        axes_from_cli([("link", "t=1,2")])
    with pytest.raises(SweepError, match="expected PATH=VALUES"):
        axes_from_cli([("set", "no_equals_sign")])


def test_point_id_depends_on_values_not_on_order():
    a = point_id({"x": 1.0, "y": "exact"})
    assert a == point_id({"y": "exact", "x": 1.0})
    assert a != point_id({"x": 1.5, "y": "exact"})
    assert len(a) == 16 and int(a, 16) >= 0
    # the same plan twice gives the same ids (what resuming and Dask rely on)
    axes = axes_from_cli([("set", "x=0:1:3")])
    ids1 = [p.id for p in SweepPlan(scenario=SCENARIO, axes=axes).points()]
    ids2 = [p.id for p in SweepPlan(scenario=SCENARIO, axes=axes_from_cli([("set", "x=0,0.5,1")])).points()]
    assert ids1 == ids2


def test_latin_hypercube_one_point_per_stratum():
    n = 8
    axes = axes_from_cli([("set", "u=0:1:2"), ("set", "v=log:1:100:2"), ("set", "w=a,b,c,d")])
    plan = SweepPlan(scenario=SCENARIO, axes=axes, mode="samples", samples=n, seed=3)
    pts = plan.points()
    assert len(pts) == n
    u = np.array([p.overrides["u"] for p in pts])
    v = np.array([p.overrides["v"] for p in pts])
    assert sorted(np.floor(u * n).astype(int)) == list(range(n))
    assert sorted(np.floor(np.log10(v) / 2 * n).astype(int)) == list(range(n))   # log-uniform over 1..100
    w = [p.overrides["w"] for p in pts]
    assert sorted(w) == ["a", "a", "b", "b", "c", "c", "d", "d"]                   # 8 strata over 4 items
    again = [p.overrides for p in SweepPlan(scenario=SCENARIO, axes=axes, mode="samples", samples=n, seed=3).points()]
    assert again == [p.overrides for p in pts]
    other = [p.overrides for p in SweepPlan(scenario=SCENARIO, axes=axes, mode="samples", samples=n, seed=4).points()]
    assert other != again


def test_plan_rejects_duplicates_and_clashes():
    with pytest.raises(SweepError, match="swept twice"):
        SweepPlan(scenario=SCENARIO, axes=axes_from_cli([("set", "x=1,2"), ("set", "x=3")]))
    with pytest.raises(SweepError, match="both swept and fixed"):
        SweepPlan(scenario=SCENARIO, axes=axes_from_cli([("set", "x=1,2")]), fixed={"x": 1})
    with pytest.raises(SweepError, match="no parameter"):
        SweepPlan(scenario=SCENARIO, axes=())


def _baseline_c4() -> float:
    model = yaml.safe_load(MODEL.read_text())
    return next(c for c in model["couplings"] if c["name"] == "drag_unloaded")["coefficient_nms_rad"]


def _variant(name: str) -> dict:
    return yaml.safe_load((ROOT / "config" / "scenarios" / name).read_text())["overrides"]


def test_td4_study_spans_100_to_1000_percent_and_rebalances_the_engine():
    plan = load_study(STUDIES / "seed004_td4_drag.yaml")
    assert plan.scenario.resolve() == SCENARIO.resolve()
    assert [a.path for a in plan.varied_axes] == ["model.couplings.drag_unloaded.coefficient_nms_rad"]
    pts = plan.points()
    c4 = np.array([p.overrides["model.couplings.drag_unloaded.coefficient_nms_rad"] for p in pts])
    base = _baseline_c4()
    assert c4[0] == pytest.approx(base, rel=1e-6)
    assert c4[-1] == pytest.approx(10 * base, rel=1e-6)
    assert np.all(np.diff(c4) > 0)
    assert plan.fixed["run.duration_s"] <= 2.0
    # where the study meets the shipped Table 5 variants, it uses their engine torque
    by_c4 = {round(p.overrides["model.couplings.drag_unloaded.coefficient_nms_rad"], 6):
             p.overrides["engine.mean_torque_nm"] for p in pts}
    for name in ("mt_rattle_td4_150.yaml", "mt_rattle_td4_200.yaml", "mt_rattle_td4_220.yaml",
                 "mt_rattle_td4_1000.yaml"):
        ovr = _variant(name)
        c = round(ovr["model.couplings.drag_unloaded.coefficient_nms_rad"], 6)
        assert by_c4[c] == pytest.approx(ovr["engine.mean_torque_nm"], abs=1e-4), name


def test_drag_x_backlash_study_is_a_two_parameter_grid():
    plan = load_study(STUDIES / "seed004_drag_x_backlash.yaml")
    varied = plan.varied_axes
    assert len(varied) == 2
    assert "half_backlash_m" in varied[1].path
    n = len(varied[0].spec.values) * len(varied[1].spec.values)
    assert len(plan.points()) == n >= 16
    assert plan.fixed["run.duration_s"] <= 2.0


def test_every_shipped_study_loads(tmp_path):
    files = sorted(STUDIES.glob("*.yaml"))
    assert files
    for f in files:
        plan = load_study(f)
        assert plan.points(), f
        json.dumps(plan.to_dict())


def test_bad_study_names_file_and_key(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump({"scenario": str(SCENARIO), "parameters": [{"path": "x", "values": "0:1"}]}))
    with pytest.raises(SweepError) as err:
        load_study(bad)
    assert str(bad) in str(err.value) and "parameters[0].values" in str(err.value)
    bad.write_text(yaml.safe_dump({"scenario": str(SCENARIO), "parameters": [], "colour": 1}))
    with pytest.raises(SweepError, match="colour"):
        load_study(bad)


def _args(*argv: str):
    import argparse

    from transmission_sim.sweep.command import add_arguments

    p = argparse.ArgumentParser()
    add_arguments(p)
    return p.parse_args(list(argv))


def test_single_valued_set_is_a_fixed_override():
    from transmission_sim.sweep.command import plan_from_args

    plan = plan_from_args(_args(str(SCENARIO), "--set", "indices.skip_s=0.1", "--set", "run.seed=1,2",
                                "--duration", "0.2", "--out", "x"))
    assert plan.fixed == {"indices.skip_s": 0.1, "run.duration_s": 0.2}
    assert [a.path for a in plan.axes] == ["run.seed"]
    study = plan_from_args(_args("--study", str(STUDIES / "seed004_td4_drag.yaml"), "--set", "indices.skip_s=0.2",
                                 "--duration", "0.3", "--out", "x"))
    assert study.fixed == {"indices.skip_s": 0.2, "run.duration_s": 0.3}
    with pytest.raises(SweepError, match="both given"):
        plan_from_args(_args(str(SCENARIO), "--set", "run.duration_s=1", "--set", "run.seed=1,2",
                             "--duration", "2", "--out", "x"))
    with pytest.raises(SweepError, match="no parameter to sweep"):
        plan_from_args(_args(str(SCENARIO), "--set", "run.seed=1", "--out", "x"))
