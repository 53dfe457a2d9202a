"""Benchmark ``realtime``: the integrator paced on the wall clock (``run --realtime``).

One realtime run of the default scenario per exchange step (1 ms, the issue-5 target, and 4 ms),
every node in its own process, recording on; reports the achieved real-time factor, overruns,
dropped deadlines, late inputs per topic and the step-start jitter p50 / p99 / max from the run
summary (``nodes/pacing.py`` defines them). Issue-5 floors at 1 ms: real-time factor within 1 %
of 1.0 and p99 jitter <= 1 ms.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from common import DEFAULT_SCENARIO, BenchResult, Row


def run(quick: bool, domain_id: int | None = None) -> BenchResult:
    from transmission_sim.launcher import run_nodes
    from transmission_sim.model import load_scenario

    if domain_id is None and os.environ.get("ROS_DOMAIN_ID", "").isdigit():
        domain_id = int(os.environ["ROS_DOMAIN_ID"])
    duration_s = 3.0 if quick else 10.0
    res = BenchResult(data={"duration_s": duration_s, "runs": {}})
    for step_ms in (1, 4):
        overrides = {"run.duration_s": duration_s, "run.exchange_step_s": step_ms * 1e-3}
        scn = load_scenario(DEFAULT_SCENARIO, overrides=overrides)
        load0 = os.getloadavg()[0]
        with tempfile.TemporaryDirectory(prefix="tsim_bench_rt_") as tmp:
            s = run_nodes(DEFAULT_SCENARIO, scn, overrides, Path(tmp) / "bag", domain_id=domain_id, realtime=True)
        rt = s.realtime
        res.data["runs"][f"{step_ms}ms"] = {"real_time_factor": s.real_time_factor, **rt,
                                            "loadavg_1min_before": round(load0, 2)}
        tag = f"realtime {step_ms} ms"
        rtf_ok = abs(s.real_time_factor - 1.0) <= 0.01
        res.rows.append(Row(f"{tag} |real-time factor - 1| <= 1 %", float(rtf_ok), "bool", 1.0 if step_ms == 1 else None))
        res.rows.append(Row(f"{tag} real-time factor", s.real_time_factor, "-"))
        res.rows.append(Row(f"{tag} jitter p50", rt["jitter_p50_ms"], "ms"))
        res.rows.append(Row(f"{tag} jitter p99", rt["jitter_p99_ms"], "ms"))
        res.rows.append(Row(f"{tag} jitter max", rt["jitter_max_ms"], "ms"))
        res.rows.append(Row(f"{tag} overruns", rt["overruns"] / max(s.steps, 1) * 100.0, "% of steps"))
        res.rows.append(Row(f"{tag} late inputs /tcu/command", rt["late_inputs"]["/tcu/command"], "steps"))
    return res
