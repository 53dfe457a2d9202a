"""Sweep throughput on N local workers against one (for ``make bench``; issue 6 floor: 1.8x on 2 free cores).

::

    tools/ros_env.sh python -m transmission_sim.sweep.bench [--points 16] [--duration 1.5] [--workers 2]

Runs the same plan (the seed 004 T_D4 drag values, ``--points`` of them, ``--duration`` s each)
once on 1 worker and once on ``--workers`` workers, each into a fresh temporary directory, and
reports points per second, the speed-up, whether the two results.json are identical, and the
1-minute load average before each run (the floor only means something when the cores are free).
The pool start-up (spawn, imports, numba cache load) is part of the measured time, as it is for a
user: about 2 s per pool (spawn, imports, numba cache), against about 0.65 s per 1.5 s point, so
few points cannot reach the floor (8 points: 1.70x, 16 points: 1.83x on 2 free cores). Prints one
JSON object.

The speed-up splits into two factors, both reported::

    speedup = utilisation * workers * (cpu_per_point_1 / cpu_per_point_n)

- ``utilisation`` = sum of the points' CPU time / (workers x compute time): how well the sweep
  keeps its workers busy (pool start-up, the parent's bookkeeping, the last point alone);
- ``cpu_per_point_1 / cpu_per_point_n``: how much slower one point runs when the other core is
  busy too. This is the machine's, not the sweep's: on the 2-vCPU development VM two independent
  ``simulate`` processes each take 10-40 % more CPU time than one alone (shared host core
  resources), which caps the speed-up below 2 whatever the sweep does.
"""

from __future__ import annotations

import argparse
import json
import os
import tempfile
from pathlib import Path
from typing import Any

from transmission_sim.sweep.plan import SweepPlan, axes_from_cli
from transmission_sim.sweep.runner import run_sweep

__all__ = ["BENCH_SCENARIO", "throughput"]

BENCH_SCENARIO = Path(__file__).resolve().parents[2] / "config" / "scenarios" / "mt_rattle_3rd_overdrive.yaml"
C4_BASE = 0.0112188


def _plan(points: int, duration_s: float, scenario: Path) -> SweepPlan:
    values = ",".join(repr(round(C4_BASE * (1 + 9 * i / max(points - 1, 1)), 9)) for i in range(points))
    axes = axes_from_cli([("set", f"model.couplings.drag_unloaded.coefficient_nms_rad={values}")])
    return SweepPlan(scenario=scenario, axes=axes,
                     fixed={"run.duration_s": duration_s, "indices.skip_s": min(0.5, duration_s / 2)})


def throughput(points: int = 16, duration_s: float = 1.5, workers: int = 2,
               scenario: Path = BENCH_SCENARIO) -> dict[str, Any]:
    """Measure the sweep throughput on 1 and on ``workers`` local workers (module docstring)."""
    plan = _plan(points, duration_s, scenario)
    out: dict[str, Any] = {"points": points, "duration_s": duration_s, "cpu_count": os.cpu_count()}
    texts = {}
    with tempfile.TemporaryDirectory(prefix="sweep_bench_") as tmp:
        for n in (1, workers):
            load = os.getloadavg()[0]
            res = run_sweep(plan, Path(tmp) / f"w{n}", workers=n, progress=None)
            if res.ok != points:
                raise RuntimeError(f"bench sweep on {n} worker(s): {res.failed} failed points")
            cpu = [json.loads(p.read_text())["cpu_time_s"] for p in (Path(tmp) / f"w{n}" / "points").glob("*/timing.json")]
            out[f"workers_{n}"] = {"compute_time_s": res.compute_time_s,
                                   "points_per_s": points / res.compute_time_s,
                                   "cpu_per_point_s": sum(cpu) / len(cpu),
                                   "utilisation": sum(cpu) / (n * res.compute_time_s),
                                   "load_average_1min_before": load}
            texts[n] = (Path(tmp) / f"w{n}" / "results.json").read_text()
    out["speedup"] = out[f"workers_{workers}"]["points_per_s"] / out["workers_1"]["points_per_s"]
    out["cpu_per_point_ratio"] = out["workers_1"]["cpu_per_point_s"] / out[f"workers_{workers}"]["cpu_per_point_s"]
    out["identical_results"] = texts[1] == texts[workers]
    return out


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m transmission_sim.sweep.bench", description=__doc__.splitlines()[0])
    p.add_argument("--points", type=int, default=16)
    p.add_argument("--duration", type=float, default=1.5, help="run.duration_s per point (s)")
    p.add_argument("--workers", type=int, default=2)
    args = p.parse_args(argv)
    print(json.dumps(throughput(args.points, args.duration, args.workers), indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
