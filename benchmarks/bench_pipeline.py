"""Benchmark ``pipeline``: what the pipeline costs beyond the physics (issue 13), in one run.

For each scenario (the default ``mt_rattle_3rd_vehicle_950rpm``, ``dct_upshift_1_to_4`` and the
closed-loop ``dct_closed_loop``), back to back on the same machine:

- **kernel**: ``Simulator.step`` over the scenario's own engine and TCU inputs (computed ahead,
  nothing recorded), best of two; also the time inside the compiled ``advance`` alone;
- **simulate**: the offline ``simulate`` command's loop into a bag (recording on), best of two;
- **lockstep**: every node in its own process (``launcher.run_nodes``), recording on; the
  integrator's stepping loop gives the real-time factor, best of two.

The shares of ``simulate`` are measured apart with the same inputs (no profiler: cProfile
inflates Python-call-heavy code several-fold and put the bag writer at twice its real share):
``Simulator.step``, the housing estimator and the bearing forces, each as its own time over the
``simulate`` wall time, and the rest of that wall time (the bag: message building, CDR
serialization, MCAP write, zstd). ``simulate`` runs the housing estimator and the bag in a writer
thread that overlaps the integration (``bag.background``), so the shares are of work, not of a
sequence, and the rest is what the overlap did not hide (never below 0).

Floors (issue 13): simulate RTF >= 0.5 x kernel RTF, lockstep RTF >= 0.5 x simulate RTF (goal
0.7 x), for the default and the DCT upshift; the closed loop is reported.

Per node, the steady CPU per step of every lockstep run, from the integrator's /diagnostics in
its bag (``cpu_per_step_ms <node>`` over one-second windows from /proc, counted from the first
step: start-up, imports and DDS discovery are not per-step costs).

Then the realtime node set (issue 13's HIL case): ``dct_upshift_1_to_4`` at 1 ms for 60 s (10 s
with ``--quick``; the TCU log's last command is held past its 6.48 s), every node in its own
process, recording on: the five processes' CPU together (CPUs, the same /diagnostics windows;
ceiling 1.0, shown as "headroom" = 1 - CPUs with floor 0), the real-time factor, step-start
jitter and step busy time p99, how long /clock trails the state it dates (it waits for the
states' acknowledgement by every reader), and the platform stalls of a SCHED_OTHER busy loop measured just
before (``bench_realtime.platform_stalls``).
"""

from __future__ import annotations

import os
import shutil
import tempfile
import time
from pathlib import Path

from common import ROOT, BenchResult, Row

SCENARIOS = (("mt_rattle_3rd_vehicle_950rpm", 3.0), ("dct_upshift_1_to_4", 2.0), ("dct_closed_loop", 1.0))
FLOOR_SIMULATE_OVER_KERNEL = 0.5
FLOOR_LOCKSTEP_OVER_SIMULATE = 0.5


def _inputs(scn):
    from transmission_sim.bag.tcu_replay import tcu_schedule

    n, dt = scn.run.n_steps, scn.run.exchange_step_s
    if scn.tcu.kind == "controller":
        return [scn.engine_input(k, k * dt) for k in range(n)], None
    command_at = tcu_schedule(scn)
    return [scn.engine_input(k, k * dt) for k in range(n)], [command_at(k, k * dt) for k in range(n)]


def kernel(scn) -> dict:
    """Simulator.step wall time over the run, and the compiled advance's share of it."""
    from transmission_sim.control.loop import closed_loop_tcu
    from transmission_sim.model import build_simulator, compile_scenario
    from transmission_sim.model.setup import build_housing

    cm = compile_scenario(scn)
    sim = build_simulator(scn, cm)
    engines, commands = _inputs(scn)
    loop = closed_loop_tcu(scn, cm)
    advance, inside = sim._advance_call, [0.0]  # the compiled entry point, resolved by the warm-up step

    def timed(*args):
        t = time.perf_counter()
        r = advance(*args)
        inside[0] += time.perf_counter() - t
        return r

    sim._advance_call = timed
    outs = []
    t0 = time.perf_counter()
    for k in range(scn.run.n_steps):
        cmd = commands[k] if loop is None else loop.command_at(k, k * scn.run.exchange_step_s)
        out = sim.step(engines[k], cmd)
        if loop is not None:
            loop.observe(out)
        outs.append(out)
    step_s = time.perf_counter() - t0
    housing = build_housing(scn, cm)
    t0 = time.perf_counter()
    if housing is not None:
        from transmission_sim.model.bearings import step_bearing_forces

        for out in outs:
            forces = step_bearing_forces(housing.bearing_map, cm.coupling_names, out) if housing.bearing_map else None
            housing.process(out.mesh_force_n, forces)
    housing_s = time.perf_counter() - t0
    sim_s = scn.run.n_steps * scn.run.exchange_step_s
    return {"step_s": step_s, "advance_s": inside[0], "housing_s": housing_s, "sim_time_s": sim_s,
            "kernel_rtf": sim_s / step_s, "advance_rtf": sim_s / inside[0]}


def simulate_rtf(scn, tmp: Path) -> dict:
    from transmission_sim.simulate import simulate

    walls = []
    for i in range(2):
        out = tmp / f"sim{i}"
        shutil.rmtree(out, ignore_errors=True)
        walls.append(simulate(scn, out).wall_time_s)
    wall = min(walls)
    return {"wall_s": wall, "walls_s": walls, "rtf": scn.run.n_steps * scn.run.exchange_step_s / wall}


def lockstep_rtf(path: Path, scn, overrides: dict, tmp: Path, domain_id: int | None) -> dict:
    from transmission_sim.launcher import run_nodes

    summary = run_nodes(path, scn, overrides, tmp / "ros", domain_id=domain_id)
    return {"rtf": summary.real_time_factor, "wall_s": summary.wall_time_s}


def steady_cpu_ms(bag: Path) -> dict[str, float]:
    """Mean CPU per step (ms) of each node over the integrator's /diagnostics windows (its CPU window
    starts at the first step, so none of them holds the start-up)."""
    from transmission_sim.bag import BagReader

    windows: dict[str, list[float]] = {}
    with BagReader(bag) as reader:
        if "/diagnostics" not in reader.topics():
            return {}
        for _, _, msg in reader.messages(["/diagnostics"]):
            for status in msg.status:
                for kv in status.values:
                    if kv.key.startswith("cpu_per_step_ms "):
                        windows.setdefault(kv.key.split(" ", 1)[1], []).append(float(kv.value))
    return {n: sum(v) / len(v) for n, v in windows.items() if v}


REALTIME = ("dct_upshift_1_to_4", 60.0)
CEILING_REALTIME_CPUS = 1.0


def realtime_cpu(quick: bool, tmp: Path, domain_id: int | None) -> tuple[dict, list[Row]]:
    """The realtime DCT node set at 1 ms: CPUs of the five processes, RTF, jitter, step time."""
    from bench_realtime import platform_stalls

    from transmission_sim.launcher import run_nodes
    from transmission_sim.model import load_scenario

    name, duration = REALTIME
    duration = 10.0 if quick else duration
    path = ROOT / "config" / "scenarios" / f"{name}.yaml"
    overrides = {"run.duration_s": duration, "run.exchange_step_s": 1e-3}
    stalls = platform_stalls(5.0)
    summary = run_nodes(path, load_scenario(path, overrides=overrides), overrides, tmp / "rt", domain_id=domain_id,
                        realtime=True)
    per_node = steady_cpu_ms(tmp / "rt")
    cpus = sum(per_node.values()) / 1.0  # ms of CPU per 1 ms step
    rt = summary.realtime
    tag = f"pipeline realtime {name} 1 ms {duration:g} s"
    data = {"scenario": name, "duration_s": duration, "cpus": cpus, "cpu_per_step_ms": per_node,
            "real_time_factor": summary.real_time_factor, **rt, "platform_stalls": stalls}
    rows = [Row(f"{tag}: five processes' CPU", cpus, "CPUs"),
            Row(f"{tag}: CPU headroom (1 - CPUs, ceiling 1.0 CPU)", CEILING_REALTIME_CPUS - cpus, "CPUs", 0.0),
            Row(f"{tag}: real-time factor", summary.real_time_factor, "-"),
            Row(f"{tag}: step-start jitter p99", rt.get("jitter_p99_ms", float("nan")), "ms"),
            Row(f"{tag}: step busy time p99", rt.get("step_p99_ms", float("nan")), "ms"),
            Row(f"{tag}: /clock after its state, mean", rt.get("clock_lag_mean_ms", float("nan")), "ms"),
            Row(f"{tag}: /clock after its state, longest", rt.get("clock_lag_max_ms", float("nan")), "ms"),
            Row(f"{tag}: platform stalls > 2 ms (SCHED_OTHER loop, 5 s before)", stalls["gaps_per_s"], "1/s"),
            Row(f"{tag}: platform stall longest", stalls["max_gap_ms"], "ms")]
    return data, rows


def run(quick: bool, domain_id: int | None = None) -> BenchResult:
    from transmission_sim.model import load_scenario

    if domain_id is None and os.environ.get("ROS_DOMAIN_ID", "").isdigit():
        domain_id = int(os.environ["ROS_DOMAIN_ID"])
    res = BenchResult(data={"scenarios": []})
    for name, duration in SCENARIOS:
        duration = min(duration, 1.0) if quick else duration
        path = ROOT / "config" / "scenarios" / f"{name}.yaml"
        overrides = {"run.duration_s": duration}
        scn = load_scenario(path, overrides=overrides)
        with tempfile.TemporaryDirectory(prefix="tsim_bench_pipeline_") as tmp:
            k = min((kernel(scn) for _ in range(2)), key=lambda r: r["step_s"])  # best of two, as simulate
            s = simulate_rtf(scn, Path(tmp))
            runs = []
            for i in range(2):  # best of two: a lockstep run moves by 20-30 % from one run to the next here
                shutil.rmtree(Path(tmp) / "ros", ignore_errors=True)
                runs.append(lockstep_rtf(path, scn, overrides, Path(tmp), domain_id))
                runs[-1]["cpu_per_step_ms"] = steady_cpu_ms(Path(tmp) / "ros")
            ls = max(runs, key=lambda r: r["rtf"])
            ls["rtfs"] = [r["rtf"] for r in runs]
        shares = {"Simulator.step": k["step_s"] / s["wall_s"], "housing + bearing forces": k["housing_s"] / s["wall_s"]}
        shares["bag and the rest of the loop"] = max(0.0, 1.0 - sum(shares.values()))
        d = {"scenario": name, "duration_s": duration, "kernel": k, "simulate": s, "lockstep": ls,
             "simulate_over_kernel": s["rtf"] / k["kernel_rtf"], "lockstep_over_simulate": ls["rtf"] / s["rtf"],
             "simulate_shares": shares}
        res.data["scenarios"].append(d)
        floors = name != "dct_closed_loop"
        res.rows += [
            Row(f"pipeline {name}: kernel RTF (Simulator.step)", k["kernel_rtf"], "-"),
            Row(f"pipeline {name}: simulate RTF (recording)", s["rtf"], "-"),
            Row(f"pipeline {name}: lockstep RTF (all nodes, recording)", ls["rtf"], "-"),
            Row(f"pipeline {name}: simulate / kernel", d["simulate_over_kernel"], "-",
                FLOOR_SIMULATE_OVER_KERNEL if floors else None),
            Row(f"pipeline {name}: lockstep / simulate", d["lockstep_over_simulate"], "-",
                FLOOR_LOCKSTEP_OVER_SIMULATE if floors else None),
        ]
        res.text += (f"{name} ({duration:g} s): simulate wall {s['wall_s']:.3f} s = "
                     + ", ".join(f"{key} {100 * v:.0f} %" for key, v in shares.items())
                     + f"; compiled advance {k['advance_s']:.3f} s of Simulator.step {k['step_s']:.3f} s\n"
                     + f"  lockstep CPU per step: " + ", ".join(f"{n} {v:.3f} ms" for n, v in ls["cpu_per_step_ms"].items())
                     + f" (sum {sum(ls['cpu_per_step_ms'].values()):.3f} ms)\n")
    with tempfile.TemporaryDirectory(prefix="tsim_bench_pipeline_rt_") as tmp:
        res.data["realtime"], rows = realtime_cpu(quick, Path(tmp), domain_id)
    res.rows += rows
    rt = res.data["realtime"]
    res.text += (f"realtime {rt['scenario']} 1 ms: CPU per step " + ", ".join(
        f"{n} {v:.3f} ms" for n, v in rt["cpu_per_step_ms"].items()) + f" (sum {rt['cpus']:.3f} CPUs)\n")
    return res


def main(argv: list[str] | None = None) -> None:
    """``python benchmarks/bench_pipeline.py --realtime-only SECONDS``: only the realtime row, for a
    run of that length (interleaved A/B runs of two checkouts; ``make bench`` runs the whole file)."""
    import argparse
    import json

    ap = argparse.ArgumentParser(description=main.__doc__)
    ap.add_argument("--realtime-only", type=float, required=True, metavar="SECONDS")
    args = ap.parse_args(argv)
    global REALTIME
    REALTIME = (REALTIME[0], args.realtime_only)
    with tempfile.TemporaryDirectory(prefix="tsim_bench_pipeline_rt_") as tmp:
        data, rows = realtime_cpu(False, Path(tmp), int(os.environ.get("ROS_DOMAIN_ID", "0") or 0) or None)
    for row in rows:
        print(f"{row.name}: {row.value:.4g} {row.unit}")
    print(json.dumps({k: data[k] for k in ("cpus", "cpu_per_step_ms", "late_inputs") if k in data}))


if __name__ == "__main__":
    main()
