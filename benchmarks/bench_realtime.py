"""Benchmark ``realtime``: the integrator paced on the wall clock (``run --realtime``).

One realtime run of the default scenario per exchange step (1 ms, the issue-5 target, and 4 ms),
every node in its own process, recording on; reports the achieved real-time factor, overruns,
dropped deadlines, late inputs per topic and the step-start jitter p50 / p99 / max from the run
summary (``nodes/pacing.py`` defines them). Issue-5 floors at 1 ms: real-time factor within 1 %
of 1.0 and p99 jitter <= 1 ms.

Then (not with ``--quick``) the issue-16 acceptance runs (``hil_acceptance``): 60 s realtime at a
5 ms exchange step of the default scenario and of ``dct_upshift_1_to_4``, every node in its own
process, an ``echo`` inspector and a Foxglove client on the bridge attached for the whole run;
rows against the floors (RTF within 1 %, p99 jitter <= 1 ms, overruns and late inputs < 0.1 %),
which apply where the integrator's CPU per step is <= 50 % of the period.

Also measured first, with no simulation running, two busy loops that read the monotonic clock
and count the gaps between consecutive reads (``platform_stalls``):

- a SCHED_OTHER loop: the baseline of what the platform (hypervisor, other tasks) takes from a
  process;
- a SCHED_FIFO loop, reported apart with the RT throttling setting read from /proc
  (``sched_rt_runtime_us`` of ``sched_rt_period_us``): a FIFO task that keeps its CPU busy is
  stopped by Linux for the rest of every period beyond the runtime (about 50 ms a second with the
  default 950000 / 1000000 us). Those gaps are the loop's own throttling, not the platform's; an
  earlier version of this benchmark measured only this loop and took its 50 ms gaps for
  hypervisor stalls (issue 16).
"""

from __future__ import annotations

import os
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np

from common import DEFAULT_SCENARIO, BenchResult, Row


RT_THROTTLING = ("/proc/sys/kernel/sched_rt_runtime_us", "/proc/sys/kernel/sched_rt_period_us")


def rt_throttling() -> dict:
    """Linux RT throttling: a SCHED_FIFO task may run ``runtime_us`` of every ``period_us`` (-1:
    no limit); beyond it the scheduler stops it for the rest of the period."""
    out = {}
    for path in RT_THROTTLING:
        try:
            out[Path(path).name] = int(Path(path).read_text().split()[0])
        except (OSError, ValueError, IndexError):
            out[Path(path).name] = None
    return out


def platform_stalls(duration_s: float, fifo: bool = False, threshold_s: float = 0.002) -> dict:
    """Gaps above ``threshold_s`` between consecutive monotonic-clock reads of a busy loop.

    The baseline is a SCHED_OTHER loop (``fifo`` False): what the platform (hypervisor, other
    tasks) takes from a process. A SCHED_FIFO loop (``fifo`` True) keeps its CPU busy and so meets
    the RT throttling (:func:`rt_throttling`: about 50 ms of every second with the default
    950000 / 1000000 us), which is the loop's own doing, not the platform's: reported apart."""
    applied = False
    old = None
    if fifo:
        try:
            old = os.sched_getscheduler(0), os.sched_getparam(0)
            os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(10))
            applied = True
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
        if applied and old is not None:
            os.sched_setscheduler(0, old[0], old[1])
    g = np.array(gaps) * 1e3
    return {"duration_s": duration_s, "policy": "SCHED_FIFO" if applied else "SCHED_OTHER",
            "fifo_refused": fifo and not applied, "threshold_ms": threshold_s * 1e3, "gaps": int(g.size),
            "gaps_per_s": g.size / duration_s, "max_gap_ms": float(g.max()) if g.size else 0.0,
            "stalled_fraction": float(g.sum() / 1e3 / duration_s)}


def run(quick: bool, domain_id: int | None = None) -> BenchResult:
    from transmission_sim.launcher import run_nodes
    from transmission_sim.model import load_scenario

    if domain_id is None and os.environ.get("ROS_DOMAIN_ID", "").isdigit():
        domain_id = int(os.environ["ROS_DOMAIN_ID"])
    duration_s = 3.0 if quick else 10.0
    loop_s = 2.0 if quick else 5.0
    stalls = platform_stalls(loop_s)
    fifo = platform_stalls(loop_s, fifo=True)
    throttle = rt_throttling()
    res = BenchResult(data={"duration_s": duration_s, "runs": {}, "platform_stalls": stalls,
                            "fifo_loop_stalls": fifo, "rt_throttling": throttle})
    res.rows.append(Row("platform stalls > 2 ms (SCHED_OTHER busy loop)", stalls["gaps_per_s"], "per s"))
    res.rows.append(Row("platform stall max (SCHED_OTHER)", stalls["max_gap_ms"], "ms"))
    res.rows.append(Row("platform stalled time (SCHED_OTHER)", stalls["stalled_fraction"] * 100.0, "%"))
    tag = (f"{fifo['policy']} busy loop, RT throttling {throttle['sched_rt_runtime_us']} of "
           f"{throttle['sched_rt_period_us']} us")
    res.rows.append(Row(f"stalls > 2 ms ({tag})", fifo["gaps_per_s"], "per s"))
    res.rows.append(Row(f"stall max ({tag})", fifo["max_gap_ms"], "ms"))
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
    if not quick:
        for scenario in (DEFAULT_SCENARIO, DEFAULT_SCENARIO.with_name("dct_upshift_1_to_4.yaml")):
            hil_acceptance(res, scenario, HIL_STEP_MS, HIL_DURATION_S, domain_id)
    return res


HIL_STEP_MS = 5
"""Exchange step of the 60 s acceptance runs: the integrator's CPU per step is <= 50 % of it on the
AMD EPYC 2.0 GHz VM (1 ms needs a machine about 3x faster, docs/realtime_setup.md)."""
HIL_DURATION_S = 60.0


def hil_acceptance(res: BenchResult, scenario: Path, step_ms: int, duration_s: float, domain_id: int | None) -> None:
    """A realtime run of ``scenario`` with an ``echo`` inspector and a Foxglove client on the
    bridge attached for the whole run; rows against the issue-16 floors (RTF within 1 %, p99
    jitter <= 1 ms, overruns and late inputs < 0.1 %)."""
    import subprocess
    import sys
    import threading

    from transmission_sim.launcher import default_domain_id, run_nodes, stepping_started
    from transmission_sim.model import load_scenario

    domain = domain_id if domain_id is not None else default_domain_id()
    port = 20000 + os.getpid() % 20000
    overrides = {"run.duration_s": duration_s, "run.exchange_step_s": step_ms * 1e-3}
    scn = load_scenario(scenario, overrides=overrides)
    stop = threading.Event()
    frames = [0]
    with tempfile.TemporaryDirectory(prefix="tsim_bench_hil_") as tmp:
        log = Path(tmp) / "bag.logs" / "driveline_integrator.log"

        def attach() -> None:  # once stepping: echo in its own process, a Foxglove client here
            while not stop.is_set() and not stepping_started(log):
                time.sleep(0.1)
            env = dict(os.environ, ROS_DOMAIN_ID=str(domain), ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST")
            echo = subprocess.Popen([sys.executable, "-m", "transmission_sim.cli", "echo", "/driveline/state",
                                     "--field", "speed_rad_s"], env=env, stdout=subprocess.DEVNULL,
                                    stderr=subprocess.DEVNULL)  # fmt: skip
            try:
                _foxglove_client(port, stop, frames)
            finally:
                echo.terminate()
                echo.wait(timeout=30)

        t = threading.Thread(target=attach, daemon=True)
        t.start()
        try:
            s = run_nodes(scenario, scn, overrides, Path(tmp) / "bag", domain_id=domain, realtime=True,
                          foxglove_port=port)
        finally:
            stop.set()
            t.join(timeout=60)
    rt = s.realtime
    n = max(s.steps, 1)
    late = sum(rt["late_inputs"].values())
    tag = f"HIL {scenario.stem} {step_ms} ms {duration_s:g} s + echo + Foxglove"
    integ_share = s.cpu_per_step_ms.get("driveline_integrator", 0.0) / step_ms
    res.data["runs"][f"hil_{scenario.stem}_{step_ms}ms"] = {
        "real_time_factor": s.real_time_factor, **rt, "steps": s.steps, "foxglove_frames": frames[0],
        "cpu_per_step_ms": s.cpu_per_step_ms}
    res.rows.append(Row(f"{tag}: integrator CPU per step / period", integ_share * 100.0, "%", None))
    res.rows.append(Row(f"{tag}: real-time factor", s.real_time_factor, "-"))
    res.rows.append(Row(f"{tag}: jitter p99", rt["jitter_p99_ms"], "ms"))
    res.rows.append(Row(f"{tag}: overruns", rt["overruns"] / n * 100.0, "% of steps"))
    res.rows.append(Row(f"{tag}: late inputs", late / n * 100.0, "% of steps"))
    res.rows.append(Row(f"{tag}: Foxglove frames received", float(frames[0]), "frames"))
    ok = (abs(s.real_time_factor - 1.0) <= 0.01 and rt["jitter_p99_ms"] <= 1.0 and rt["overruns"] / n < 1e-3
          and late / n < 1e-3 and frames[0] > 0)
    # The floors hold where the integrator's CPU per step is <= 50 % of the period (issue 16); a
    # scenario heavier than that on the machine at hand is reported, not held to them (its
    # physics alone takes that share whatever the step: substeps per step grow with the step).
    applies = integ_share <= 0.5
    res.rows.append(Row(f"{tag}: every issue-16 floor met" + ("" if applies else " (n/a: CPU share > 50 %)"),
                        float(ok), "bool", 1.0 if applies else None))


def _foxglove_client(port: int, stop: Any, frames: list[int]) -> None:
    """Subscribe to every channel the bridge advertises and count message frames until ``stop``."""
    import asyncio
    import json

    import websockets
    import websockets.exceptions

    async def client() -> None:
        while not stop.is_set():
            try:
                async with websockets.connect(f"ws://127.0.0.1:{port}",
                                              subprotocols=["foxglove.sdk.v1", "foxglove.websocket.v1"]) as ws:
                    subscribed: set[int] = set()
                    while not stop.is_set():
                        try:
                            msg = await asyncio.wait_for(ws.recv(), 0.5)
                        except asyncio.TimeoutError:
                            continue
                        if isinstance(msg, bytes):
                            frames[0] += msg[:1] == b"\x01"
                            continue
                        data = json.loads(msg)
                        if data.get("op") == "advertise":
                            new = [c["id"] for c in data["channels"] if c["id"] not in subscribed]
                            subscribed.update(new)
                            await ws.send(json.dumps({"op": "subscribe", "subscriptions": [
                                {"id": 100 + cid, "channelId": cid} for cid in new]}))
            except (OSError, websockets.exceptions.ConnectionClosed):
                await asyncio.sleep(0.2)  # the bridge is not up yet, or has stopped

    asyncio.run(client())
