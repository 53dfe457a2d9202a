"""Benchmark ``shifting``: the shifting scenarios of issue 3.

- ``dct_upshift_1_to_4`` (seed 000), default substep: real-time factor of the integrator alone
  (offline ``Simulator.step`` loop with the scenario's TCU schedule, kernels warm; target 5) and
  with every node in its own process (``launcher.run_nodes``, lockstep, recording on; floor 1;
  three runs, the best one against the floor as the ``ros`` benchmark does, the median in a row
  of its own: on the 2-vCPU VM single runs spread from 0.7 to 1.07).
  Quick mode: the first 2 s of the manoeuvre; full mode: all 6.48 s.
- The seed 003 sweep (``gear_pair_sweep.py``): 3 configurations x 237 frequencies x 1e5 steps
  of 1e-6 s on both cores, extrapolated from a reduced sweep (floor: under 60 s).

DDS stays on loopback (ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST), ROS_DOMAIN_ID from ``--domain-id``.
"""

from __future__ import annotations

import json
import os
import tempfile
import time
from pathlib import Path

from common import ROOT, BenchResult, Row

SCENARIO = ROOT / "config" / "scenarios" / "dct_upshift_1_to_4.yaml"
TARGET_INTEGRATOR_RTF = 5.0
FLOOR_NODES_RTF = 1.0


def _integrator_alone(duration_s: float) -> dict:
    from transmission_sim.bag.tcu_replay import tcu_schedule
    from transmission_sim.model import build_simulator, compile_scenario, load_scenario

    scn = load_scenario(SCENARIO, overrides={"run.duration_s": duration_s})
    cm = compile_scenario(scn)
    sim = build_simulator(scn, cm)
    command_at = tcu_schedule(scn)
    n = scn.run.n_steps
    dt = scn.run.exchange_step_s
    inputs = [(scn.engine_input(k, k * dt), command_at(k, k * dt)) for k in range(n)]
    t0 = time.perf_counter()
    c0 = time.process_time()
    for ex, cmd in inputs:
        sim.step(ex, cmd)
    wall = time.perf_counter() - t0
    cpu = time.process_time() - c0
    return {"steps": n, "sim_time_s": n * dt, "wall_s": wall, "cpu_s": cpu, "real_time_factor": n * dt / wall,
            "real_time_factor_cpu": n * dt / cpu, "substeps_per_step": sim.substeps_per_step,
            "events": [int(x) for x in sim.event_counts]}


def _nodes(duration_s: float, domain_id: int | None) -> dict:
    from transmission_sim.launcher import run_nodes
    from transmission_sim.model import load_scenario

    overrides = {"run.duration_s": duration_s}
    scn = load_scenario(SCENARIO, overrides=overrides)
    with tempfile.TemporaryDirectory(prefix="tsim_bench_shift_") as tmp:
        out = Path(tmp) / "bag"
        t0 = time.monotonic()
        summary = run_nodes(SCENARIO, scn, overrides, out, domain_id=domain_id)
        total = time.monotonic() - t0
        integ_file = out / "logs" / "integrator_summary.json"
        integ = json.loads(integ_file.read_text()) if integ_file.exists() else {}
    return {"steps": summary.steps, "real_time_factor": summary.real_time_factor,
            "connect_wall_s": summary.connect_wall_s,
            "launcher_total_s": total,
            "input_wait_s": integ.get("input_wait_s"), "rejected_commands": integ.get("rejected_commands"),
            "peak_rss_mb": summary.peak_rss_mb}


def run(quick: bool, domain_id: int | None = None) -> BenchResult:
    from gear_pair_sweep import bench_gear_pair_sweep

    duration_s = 2.0 if quick else 6.48
    if domain_id is None and os.environ.get("ROS_DOMAIN_ID", "").isdigit():
        domain_id = int(os.environ["ROS_DOMAIN_ID"])
    load0 = os.getloadavg()[0]
    alone = _integrator_alone(duration_s)
    runs = [_nodes(duration_s, domain_id) for _ in range(1 if quick else 3)]
    nodes = max(runs, key=lambda r: r["real_time_factor"])
    sweep = bench_gear_pair_sweep(quick)
    res = BenchResult(data={"scenario": str(SCENARIO), "duration_s": duration_s, "integrator_alone": alone,
                            "nodes": nodes, "nodes_runs": runs, "gear_pair_sweep": sweep["data"],
                            "loadavg_1min_before": load0})
    res.rows.append(Row("dct_upshift integrator alone real-time factor (target 5)", alone["real_time_factor"], "-"))
    res.rows.append(Row("dct_upshift all nodes real-time factor (best of 3)", nodes["real_time_factor"], "-",
                        FLOOR_NODES_RTF))
    rtfs = sorted(r["real_time_factor"] for r in runs)
    res.rows.append(Row("dct_upshift all nodes real-time factor, median run", rtfs[len(rtfs) // 2], "-"))
    res.rows.append(Row("dct_upshift all nodes real-time factor, worst run", rtfs[0], "-"))
    res.rows.extend(Row(**r) for r in sweep["rows"])
    return res
