"""A sweep through a Dask LocalCluster on loopback gives exactly the files of the local run."""

from __future__ import annotations

import sys

import pytest

from transmission_sim.sweep import SweepPlan, axes_from_cli, run_sweep

from .conftest import SCENARIO, TINY, clean_sys_path

distributed = pytest.importorskip("distributed")


@pytest.fixture(scope="module")
def cluster():
    saved = sys.path
    sys.path = clean_sys_path()  # the nanny-spawned workers inherit it (see conftest)
    try:
        lc = distributed.LocalCluster(n_workers=2, threads_per_worker=1, host="127.0.0.1",
                                      dashboard_address=None, processes=True)
    finally:
        sys.path = saved
    try:
        assert lc.scheduler_address.startswith("tcp://127.0.0.1:")
        yield lc
    finally:
        lc.close()


def test_dask_gives_exactly_the_local_results(tmp_path, cluster):
    plan = SweepPlan(scenario=SCENARIO, axes=axes_from_cli([
        ("set", "model.couplings.drag_unloaded.coefficient_nms_rad=0.0112188,0.0224376"),
        ("set", "model.couplings.gear_unloaded.half_backlash_m=3e-5,5e-5"),
    ]), fixed=dict(TINY))
    local = run_sweep(plan, tmp_path / "local", workers=2, progress=None)
    dask = run_sweep(plan, tmp_path / "dask", scheduler=cluster.scheduler_address, progress=None)
    assert (local.ok, dask.ok) == (4, 4)
    assert dask.workers == cluster.scheduler_address
    for name in ("results.json", "results.csv"):
        assert (tmp_path / "dask" / name).read_text() == (tmp_path / "local" / name).read_text(), name
    for p in plan.points():
        a = (tmp_path / "local" / "points" / p.id / "result.json").read_text()
        b = (tmp_path / "dask" / "points" / p.id / "result.json").read_text()
        assert a == b
        assert (tmp_path / "dask" / "points" / p.id / "bag" / "metadata.yaml").is_file()
    # resuming through Dask recomputes nothing
    again = run_sweep(plan, tmp_path / "dask", scheduler=cluster.scheduler_address, progress=None)
    assert (again.computed, again.reused) == (0, 4)
