"""Realtime mode: wall-clock pacing with held inputs, counters in the summary and on /diagnostics.

A 4 ms exchange step keeps the five processes well within two cores, so the pacing itself is
what is tested. Bounds from the definitions: a paced run can never be faster than real time
(steps never start before their deadline, so sim/wall <= n/(n-1)), jitter is >= 0.
"""

from pathlib import Path

import pytest

from transmission_sim.bag import BagReader
from transmission_sim.launcher import run_nodes
from transmission_sim.model import load_scenario

from .test_run import SCENARIO

pytestmark = [pytest.mark.ros, pytest.mark.slow]


def test_realtime_run_is_paced_and_reports_its_counters(tmp_path):
    overrides = {"run.duration_s": 2.0, "run.exchange_step_s": 0.004}
    scenario = load_scenario(SCENARIO, overrides=overrides)
    n = 500
    reported = []
    summary = run_nodes(SCENARIO, scenario, overrides, tmp_path / "bag", realtime=True, progress=reported.append)
    assert summary.steps == n
    # the progress line's input: sim time done as the integrator reports it (about 1 Hz), never backwards
    assert reported == sorted(reported) and 0.5 <= max(reported) <= 2.0
    assert summary.message_counts["/driveline/state"] == n
    assert 0.9 <= summary.real_time_factor <= n / (n - 1) + 1e-9
    rt = summary.realtime
    assert rt["late_policy"] == "catch_up"
    assert 0.0 <= rt["jitter_p50_ms"] <= rt["jitter_p99_ms"] <= rt["jitter_max_ms"]
    assert set(rt["late_inputs"]) == {"/engine/excitation", "/tcu/command"}
    # /clock waits for the states' acknowledgement: a whole number of 4 ms steps behind, the mean
    # no more than the longest, and never a heartbeat period (Fast DDS's 3 s) behind
    assert 0.0 <= rt["clock_lag_mean_ms"] <= rt["clock_lag_max_ms"] < 1000.0
    assert rt["clock_lag_max_ms"] / 4.0 == pytest.approx(round(rt["clock_lag_max_ms"] / 4.0))
    assert "/clock after its state" in summary.to_text()
    # headroom per node: CPU time per step, every node measured, a node cannot use more than the wall time
    assert set(summary.cpu_per_step_ms) == {"recorder", "housing_estimator", "engine_excitation", "tcu_replay",
                                           "driveline_integrator"}
    wall_per_step_ms = summary.wall_time_s / n * 1e3
    assert all(0.0 < ms < 2 * wall_per_step_ms + 1e3 * 5.0 / n for ms in summary.cpu_per_step_ms.values())
    assert "CPU per step" in summary.to_text()
    with BagReader(tmp_path / "bag") as reader:
        values = [(kv.key, kv.value) for _, _, msg in reader.messages(["/diagnostics"]) for st in msg.status
                  for kv in st.values]  # fmt: skip
        steps = [m.step for _, _, m in reader.messages(["/driveline/state"])]
        housing_steps = [m.step for _, _, m in reader.messages(["/housing/acceleration"])]
    keys = {k for k, _ in values}
    assert {"real_time_factor", "overruns", "jitter_p99_ms", "late_inputs /tcu/command"} <= keys
    # /diagnostics: every node's CPU per step and headroom = 1 - CPU per step / period, over the last second
    for node in summary.cpu_per_step_ms:
        assert {f"cpu_per_step_ms {node}", f"headroom {node}"} <= keys, node
        for k, v in values:
            if k == f"cpu_per_step_ms {node}":
                cpu_ms = float(v)
            elif k == f"headroom {node}":
                assert float(v) == pytest.approx(1.0 - cpu_ms / 4.0, abs=1e-3)  # 4 ms period
    assert steps == list(range(n))
    # in realtime only the recorder reads /housing/acceleration (the integrator follows it in lockstep
    # only): the estimator still sends every step, and the bag holds them all
    assert housing_steps == list(range(n))
    # the settings a paced run depends on, as in effect (issue 16), with the throttling read from /proc
    setup = next(line for line in (tmp_path / "bag" / "logs" / "driveline_integrator.log").read_text().splitlines()
                 if "realtime set-up:" in line)
    runtime = Path("/proc/sys/kernel/sched_rt_runtime_us").read_text().strip()
    assert (f"RT throttling {runtime} of" in setup or runtime == "-1") and "memory" in setup and "isolated CPUs" in setup


def test_a_step_too_short_for_this_machine_is_refused_in_one_line(tmp_path):
    """Issue 16: 20 us exchange steps (2 RK4 substeps each) cannot be held by any Python node; the
    run is refused before a node starts, naming the measured cost and a step that could be held."""
    import subprocess
    import sys

    out = tmp_path / "bag"
    args = [sys.executable, "-m", "transmission_sim.cli", "run", str(SCENARIO), "--realtime", "--out", str(out),
            "--duration", "1", "--set", "run.exchange_step_s=2e-5", "--set", "run.output_rate_hz=50000"]
    res = subprocess.run(args, capture_output=True, text=True, timeout=300)
    assert res.returncode == 2, res.stderr
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and "run.exchange_step_s: this machine cannot hold 0.02 ms in realtime" in lines[0]
    assert "could be held" in lines[0] or "no exchange step" in lines[0]
    assert not out.exists() and not (tmp_path / "bag.logs").exists()  # no node started
