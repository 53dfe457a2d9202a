"""Benchmark ``ros``: lockstep steps/s with every node in its own process, recording on.

``launcher.run_nodes`` on the default scenario (1 ms exchange step, 1e-5 s substep, 20 kHz mesh
samples, recorder writing the MCAP bag) for ``duration_s`` of sim time into a temporary
directory, with DDS on loopback (ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST) and ROS_DOMAIN_ID from
``--domain-id`` / $ROS_DOMAIN_ID (else the launcher's per-run default). The nodes warm their numba
kernels up before the lockstep starts, so the stepping loop that the integrator times holds no JIT.

Full mode runs it twice and reports the run with the higher real-time factor (both are in the
JSON, the other one's factor also in the table); quick mode runs once for 3 s.

Reported from the RunSummary: the integrator's real-time factor (sim time / wall time of the
stepping loop), steps/s = steps / that wall time, the launcher's total wall time (process start to
bag closed), the integrator's time waiting for inputs, and every node's peak RSS (VmHWM). From the
integrator's ~1 Hz /diagnostics in the bag: the wall time of the first report (it comes after step
0, so it shows a slow first step) and the real-time factor between the first and the last report.
The CPU time (user + system) of every node is sampled from /proc (children of this process only);
node CPU seconds / launcher wall = the number of CPUs the node set kept busy, to set against nproc.

Floor (issue): real-time factor >= 1.
"""

from __future__ import annotations

import json
import os
import tempfile
import threading
import time
from pathlib import Path

from common import DEFAULT_SCENARIO, BenchResult, Row

FLOOR_RTF = 1.0


class _CpuSampler(threading.Thread):
    """Samples the CPU time (utime + stime) of this process's children (the nodes) from /proc."""

    def __init__(self) -> None:
        super().__init__(daemon=True)
        self.cpu_s: dict[str, float] = {}
        self._halt = threading.Event()
        self._tick = os.sysconf("SC_CLK_TCK")

    def stop(self) -> None:
        self._halt.set()
        self.join(5.0)

    def run(self) -> None:
        me = os.getpid()
        while not self._halt.is_set():
            for d in Path("/proc").iterdir():
                if not d.name.isdigit():
                    continue
                try:
                    stat = (d / "stat").read_text()
                    fields = stat[stat.rindex(")") + 2:].split()
                    if int(fields[1]) != me:
                        continue
                    cmd = (d / "cmdline").read_bytes().split(b"\0")
                except (OSError, ValueError):
                    continue
                name = next((c.decode().rsplit(".", 1)[-1] for c in cmd if c.startswith(b"transmission_sim.nodes.")), "")
                if name:
                    cpu = (int(fields[11]) + int(fields[12])) / self._tick
                    self.cpu_s[name] = max(self.cpu_s.get(name, 0.0), cpu)
            self._halt.wait(0.2)


def _diagnostics_profile(bag: Path) -> list[dict]:
    """(steps, sim_time_s, wall_time_s) of every ~1 Hz /diagnostics report of the integrator."""
    from transmission_sim.bag import BagReader

    prof = []
    try:
        with BagReader(bag) as r:
            for _, _, msg in r.messages(["/diagnostics"]):
                for st in msg.status:
                    kv = {x.key: x.value for x in st.values}
                    if "sim_time_s" in kv and "wall_time_s" in kv:
                        prof.append({"steps": int(kv.get("steps", 0)), "sim_time_s": float(kv["sim_time_s"]),
                                     "wall_time_s": float(kv["wall_time_s"])})
    except Exception:  # noqa: BLE001 - the profile is a diagnostic extra
        return []
    return prof


def _steady_rtf(profile: list[dict]) -> float | None:
    """Real-time factor between the first and the last diagnostics report (skips the first step)."""
    if len(profile) < 2:
        return None
    a, b = profile[0], profile[-1]
    return (b["sim_time_s"] - a["sim_time_s"]) / (b["wall_time_s"] - a["wall_time_s"])


def _one_run(scn, overrides: dict, domain_id: int | None) -> dict:
    from transmission_sim.launcher import run_nodes

    with tempfile.TemporaryDirectory(prefix="tsim_bench_ros_") as tmp:
        out = Path(tmp) / "bag"
        sampler = _CpuSampler()
        sampler.start()
        load0 = os.getloadavg()[0]
        t0 = time.monotonic()
        try:
            summary = run_nodes(DEFAULT_SCENARIO, scn, overrides, out, domain_id=domain_id)
        finally:
            sampler.stop()
        total = time.monotonic() - t0
        integ_file = out / "logs" / "integrator_summary.json"
        integ = json.loads(integ_file.read_text()) if integ_file.exists() else {}
        bag_mb = sum(p.stat().st_size for p in out.glob("*.mcap")) / 1e6
        profile = _diagnostics_profile(out)
    wall = summary.wall_time_s
    return {
        "steps": summary.steps, "sim_time_s": summary.sim_time_s, "wall_time_s": wall,
        "real_time_factor": summary.real_time_factor, "steps_per_s": summary.steps / wall if wall > 0 else 0.0,
        "launcher_total_s": total, "input_wait_s": integ.get("input_wait_s"),
        "input_wait_share": integ["input_wait_s"] / wall if integ.get("input_wait_s") is not None and wall else None,
        "domain_id": summary.domain_id, "message_counts": summary.message_counts, "bag_mb": bag_mb,
        "peak_rss_mb": summary.peak_rss_mb, "diagnostics_profile": profile,
        "first_report_wall_s": profile[0]["wall_time_s"] if profile else None,
        "steady_real_time_factor": _steady_rtf(profile),
        "node_cpu_s": sampler.cpu_s, "node_cpu_total_s": sum(sampler.cpu_s.values()),
        "cpus_busy": sum(sampler.cpu_s.values()) / total if total > 0 else None,
        "loadavg_1min_before": round(load0, 2), "loadavg_1min_after": round(os.getloadavg()[0], 2),
    }


def run(quick: bool, domain_id: int | None = None) -> BenchResult:
    from transmission_sim.model import load_scenario

    duration_s, repeats = (3.0, 1) if quick else (10.0, 2)
    overrides = {"run.duration_s": duration_s}
    scn = load_scenario(DEFAULT_SCENARIO, overrides=overrides)
    if domain_id is None and os.environ.get("ROS_DOMAIN_ID", "").isdigit():
        domain_id = int(os.environ["ROS_DOMAIN_ID"])
    runs = [_one_run(scn, overrides, domain_id) for _ in range(repeats)]
    best = max(runs, key=lambda r: r["real_time_factor"])
    res = BenchResult(data={
        "scenario": str(DEFAULT_SCENARIO), "duration_s": duration_s, "exchange_step_s": scn.run.exchange_step_s,
        "substep_s": scn.run.substep_s, "repeats": repeats, "runs": runs, "best": runs.index(best),
        "real_time_factor": best["real_time_factor"], "steps_per_s": best["steps_per_s"],
        "real_time_factor_all": [r["real_time_factor"] for r in runs], "peak_rss_mb": best["peak_rss_mb"],
    })
    res.rows.append(Row("ros lockstep real-time factor", best["real_time_factor"], "-", FLOOR_RTF))
    res.rows.append(Row("ros lockstep steps/s", best["steps_per_s"], "steps/s"))
    if len(runs) > 1:
        worst = min(runs, key=lambda r: r["real_time_factor"])
        res.rows.append(Row("ros lockstep real-time factor, worse run", worst["real_time_factor"], "-"))
    if best["steady_real_time_factor"] is not None:
        res.rows.append(Row("ros real-time factor after 1st diagnostics", best["steady_real_time_factor"], "-"))
    if best["input_wait_share"] is not None:
        res.rows.append(Row("ros integrator input wait share", best["input_wait_share"], "-"))
    res.rows.append(Row("ros launcher total wall (incl. start-up)", best["launcher_total_s"], "s"))
    res.rows.append(Row("ros node CPU time / launcher wall", best["cpus_busy"], "CPUs"))
    for name, mb in best["peak_rss_mb"].items():
        res.rows.append(Row(f"ros peak RSS {name}", mb, "MB"))
    return res
