"""Benchmark ``kernel``: RK4 substeps per second through ``Simulator.step``.

Default scenario model (config/scenarios/mt_rattle_3rd_overdrive.yaml), exchange step 1 ms, mesh
samples at 20 kHz, from the scenario's initial state, for both contact forms
(``compile_model(..., contact='smoothed'|'exact')``, which also sets the clutch-damper form) at
substep 1e-5 s and 1e-6 s. After the warm-up each case steps until at least ``window_s`` of wall
time has passed; that is repeated ``repeats`` times (continuing from the state reached) and the
best window is reported (the median is in the JSON). The rate includes the per-step Python
work of ``Simulator.step`` (buffer allocation, copies, finiteness check, StepOutput).

Floor (issue): >= 1,000,000 substeps/s at 1e-5 smoothed, i.e. a real-time factor >= 10.
"""

from __future__ import annotations

import statistics
import time

from common import DEFAULT_SCENARIO, BenchResult, Row, setup

FLOOR_SUBSTEPS_PER_S = 1.0e6
CASES = (("smoothed", 1e-5), ("smoothed", 1e-6), ("exact", 1e-5), ("exact", 1e-6))


def measure(contact: str, substep_s: float, window_s: float, repeats: int) -> dict:
    scn, cm, sim, ex, cmd = setup(DEFAULT_SCENARIO, contact=contact, substep_s=substep_s)
    windows = []
    events = 0
    for _ in range(repeats):
        n = 0
        t0 = time.perf_counter()
        while True:
            for _ in range(10):
                events += sim.step(ex, cmd).n_events
            n += 10
            wall = time.perf_counter() - t0
            if wall >= window_s:
                break
        windows.append({"steps": n, "wall_s": wall, "substeps": n * sim.substeps_per_step,
                        "substeps_per_s": n * sim.substeps_per_step / wall,
                        "real_time_factor": n * sim.exchange_step_s / wall})
    rates = [w["substeps_per_s"] for w in windows]
    best = max(windows, key=lambda w: w["substeps_per_s"])
    return {
        "contact": contact, "substep_s": substep_s, "substeps_per_step": sim.substeps_per_step,
        "exchange_step_s": sim.exchange_step_s, "windows": windows,
        "substeps_per_s": best["substeps_per_s"], "substeps_per_s_median": statistics.median(rates),
        "real_time_factor": best["real_time_factor"],
        "step_wall_us": 1e6 * best["wall_s"] / best["steps"], "mode_switches_located": events,
    }


def run(quick: bool) -> BenchResult:
    window_s, repeats = (0.3, 1) if quick else (1.0, 3)
    res = BenchResult(data={"scenario": str(DEFAULT_SCENARIO), "window_s": window_s, "repeats": repeats,
                            "cases": []})
    for contact, dt in CASES:
        m = measure(contact, dt, window_s, repeats)
        res.data["cases"].append(m)
        floor = FLOOR_SUBSTEPS_PER_S if (contact, dt) == ("smoothed", 1e-5) else None
        res.rows.append(Row(f"kernel {contact} dt={dt:g}", m["substeps_per_s"], "substeps/s", floor))
        res.rows.append(Row(f"kernel {contact} dt={dt:g} real-time factor", m["real_time_factor"], "-",
                            10.0 if floor else None))
    return res
