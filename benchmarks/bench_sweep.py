"""Benchmark ``sweep``: sweep throughput on 2 workers against 1 (issue 6 floor: 1.8x, cores free).

Thin wrapper around ``transmission_sim.sweep.bench.throughput`` (same plan on 1 and on 2 local
workers, pool start-up included, results checked identical). Quick mode: 8 points instead of 32,
which cannot reach the floor (pool start-up is not amortized; see that module's docstring).
"""

from __future__ import annotations

from common import BenchResult, Row

from transmission_sim.sweep.bench import throughput


def run(quick: bool) -> BenchResult:
    data = throughput(points=8 if quick else 32, duration_s=1.5, workers=2)
    res = BenchResult(data=data)
    res.rows.append(Row("sweep 1 worker", data["workers_1"]["points_per_s"], "points/s"))
    res.rows.append(Row("sweep 2 workers", data["workers_2"]["points_per_s"], "points/s"))
    res.rows.append(Row("sweep speed-up 2 vs 1 workers", data["speedup"], "x", floor=None if quick else 1.8))
    res.rows.append(Row("sweep 2 workers: utilisation (CPU busy / 2 x wall)", data["workers_2"]["utilisation"], "-"))
    res.rows.append(Row("sweep CPU per point, 1 worker / 2 workers (machine)", data["cpu_per_point_ratio"], "-"))
    res.rows.append(Row("sweep results identical 1 vs 2 workers", float(data["identical_results"]), "bool"))
    return res
