"""Benchmark ``realtime``: the integrator paced on the wall clock (``run --realtime``).

One realtime run of the default scenario per exchange step (1 ms, the issue-5 target, and 4 ms),
every node in its own process, recording on; reports the achieved real-time factor, overruns,
dropped deadlines, late inputs per topic and the step-start jitter p50 / p99 / max from the run
summary (``nodes/pacing.py`` defines them). Issue-5 floors at 1 ms: real-time factor within 1 %
of 1.0 and p99 jitter <= 1 ms.

Also measured first, with no simulation running: ``platform stalls``, the gaps a busy loop sees
between two consecutive reads of the monotonic clock (SCHED_FIFO when the OS allows it, so no
process of this machine can preempt it). A gap is time the CPU was taken from the loop by
something below the OS scheduler (the hypervisor, firmware). On the 2-vCPU development VM it
saw about 5 gaps of 2-62 ms per second with the machine idle: no process there can hold a 1 ms
deadline at p99, whatever it does, and the floors above can only be met on a machine whose
stall rows are near zero.
"""

from __future__ import annotations

import os
import tempfile
import time
from pathlib import Path

import numpy as np

from common import DEFAULT_SCENARIO, BenchResult, Row


def platform_stalls(duration_s: float, threshold_s: float = 0.002) -> dict:
    """Gaps above ``threshold_s`` between consecutive monotonic-clock reads of a busy loop."""
    fifo = False
    try:
        old = os.sched_getscheduler(0), os.sched_getparam(0)
        os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(10))
        fifo = True
    except (OSError, AttributeError):
        old = None
    gaps = []
    try:
        t_end = time.monotonic() + duration_s
        last = time.monotonic()
        while last < t_end:
            now = time.monotonic()
            if now - last > threshold_s:
                gaps.append(now - last)
            last = now
    finally:
        if fifo and old is not None:
            os.sched_setscheduler(0, old[0], old[1])
    g = np.array(gaps) * 1e3
    return {"duration_s": duration_s, "sched_fifo": fifo, "threshold_ms": threshold_s * 1e3,
            "gaps": int(g.size), "gaps_per_s": g.size / duration_s, "max_gap_ms": float(g.max()) if g.size else 0.0,
            "stalled_fraction": float(g.sum() / 1e3 / duration_s)}


def run(quick: bool, domain_id: int | None = None) -> BenchResult:
    from transmission_sim.launcher import run_nodes
    from transmission_sim.model import load_scenario

    if domain_id is None and os.environ.get("ROS_DOMAIN_ID", "").isdigit():
        domain_id = int(os.environ["ROS_DOMAIN_ID"])
    duration_s = 3.0 if quick else 10.0
    stalls = platform_stalls(2.0 if quick else 5.0)
    res = BenchResult(data={"duration_s": duration_s, "runs": {}, "platform_stalls": stalls})
    res.rows.append(Row("platform stalls > 2 ms (busy loop, nothing running)", stalls["gaps_per_s"], "per s"))
    res.rows.append(Row("platform stall max", stalls["max_gap_ms"], "ms"))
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
