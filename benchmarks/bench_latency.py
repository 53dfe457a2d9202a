"""Benchmark ``latency``: external-TCU latency, command published -> first state reflecting it (issue 5).

Setup: ``transmission-sim run`` of ``dct_upshift_1_to_4`` in realtime mode with ``tcu.kind=external``
(every node in its own process, recording on, ``STEP_S`` = 4 ms exchange step), and this process as the
external TCU: an rclpy node that publishes /tcu/command and subscribes /driveline/state.

Marker: the brake pressure. The TCU holds the scenario's first command (1st gear, K1 closed) with
an engine torque request of 30 N m, and toggles the brake pressure between 12 and 13 bar every
``TOGGLE_S``. The front brakes slip on the rolling wheels, so a slipping brake transmits exactly
its capacity (``friction_clutch``): ``|coupling_torque_nm[brake_fl]| = 1.2e-4 N m/Pa * p``, i.e.
144 or 156 N m. The latency of one toggle is the monotonic time from ``publish()`` to the arrival
of the first /driveline/state whose brake_fl torque equals the new capacity (to 0.5 N m), both
seen by this process. It contains the DDS hop to the integrator, the wait for the next step
start (up to one exchange step: the command is held from the step start after its arrival), the
step and the DDS hop back. The drive torque and the brakes about balance, so the wheels keep
rolling for the whole run.

Rows: median, p99 and max over the toggles and the number of toggles measured and missed; the
run's real-time factor and pacing line are in the JSON. Run alone: ``tools/ros_env.sh python benchmarks/bench_latency.py [--quick]``.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from common import ROOT, BenchResult, Row  # noqa: E402

SCENARIO = ROOT / "config" / "scenarios" / "dct_upshift_1_to_4.yaml"
STEP_S = 0.004  # exchange step: a TCU task rate; at 1 ms the DCT node set saturates the 2 cores
TOGGLE_S = 0.02
PRESSURES_PA = (12.0e5, 13.0e5)
GAIN_NM_PA = 1.2e-4  # brake_fl torque_per_pressure_nm_pa (config/models/dct_7speed.yaml)
ENGINE_TORQUE_NM = 30.0
MATCH_NM = 0.5
SCENARIO_TEXT = """\
base: {base}
name: dct_external_tcu
overrides:
  tcu:                       # the whole tcu block: no replay node, the bench is the TCU
    kind: external
    command:                 # held until the bench's first command: 1st gear, K1 closed
      engine_torque_request_nm: 30.0
      throttle: 0.2
      clutches: {{K1: 85.0, K2: 0.0}}
      sleeves: {{fork_13: -8.2e-3, fork_24: 0.0}}
"""


def _measure(duration_s: float, log_dir: Path) -> dict:
    import rclpy
    from rclpy.executors import SingleThreadedExecutor

    from transmission_sim.launcher import stepping_started
    from transmission_sim.model import load_scenario
    from transmission_sim.nodes import convert
    from transmission_sim.nodes.qos import STEP_QOS
    from transmission_sim_msgs.msg import DrivelineState, TcuCommand

    out = log_dir / "bag"
    scenario = log_dir / "dct_external_tcu.yaml"
    scenario.write_text(SCENARIO_TEXT.format(base=SCENARIO))
    run = subprocess.Popen(
        [sys.executable, "-m", "transmission_sim.cli", "run", str(scenario), "--out", str(out), "--realtime",
         "--duration", str(duration_s), "--set", f"run.exchange_step_s={STEP_S}"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=dict(os.environ))
    base = load_scenario(scenario).tcu.command
    sent: list[tuple[float, float]] = []  # (publish time, expected |torque|)
    got: dict[int, float] = {}  # toggle index -> arrival time of its first state
    state = {"brake": -1, "last": -1}
    rclpy.init()
    node = rclpy.create_node("latency_tcu")
    try:
        pub = node.create_publisher(TcuCommand, "/tcu/command", STEP_QOS)

        def on_state(msg) -> None:  # noqa: ANN001
            now = time.monotonic()
            if state["brake"] < 0:
                state["brake"] = list(msg.coupling_names).index("brake_fl")
            torque = abs(float(msg.coupling_torque_nm[state["brake"]]))
            i = len(sent) - 1
            if i > state["last"] and abs(torque - sent[i][1]) <= MATCH_NM:
                got[i] = now
                state["last"] = i

        node.create_subscription(DrivelineState, "/driveline/state", on_state, STEP_QOS)
        executor = SingleThreadedExecutor()
        executor.add_node(node)
        log = log_dir / "bag.logs" / "driveline_integrator.log"
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and not stepping_started(log) and run.poll() is None:
            executor.spin_once(timeout_sec=0.1)
        if not stepping_started(log):
            err = run.communicate(timeout=30)[1].decode() if run.poll() is not None else ""
            raise RuntimeError(f"the realtime run did not start: {log}: {err[-1500:]}")
        t_end = time.monotonic() + duration_s - 2.0
        step = 0
        next_toggle = time.monotonic() + 1.0  # discovery of the new publisher first
        while time.monotonic() < t_end:
            now = time.monotonic()
            if now >= next_toggle:
                p = PRESSURES_PA[len(sent) % 2]
                msg = convert.tcu_command_msg(TcuCommand, step, 0, base)
                msg.brake_pressure_pa = p
                msg.engine_torque_request_nm = ENGINE_TORQUE_NM
                step += 1
                sent.append((time.monotonic(), GAIN_NM_PA * p))
                pub.publish(msg)
                next_toggle += TOGGLE_S
            executor.spin_once(timeout_sec=max(0.0, min(next_toggle, t_end) - time.monotonic()))
        stdout, err = run.communicate(timeout=120)
    finally:
        node.destroy_node()
        rclpy.shutdown()
        if run.poll() is None:
            run.kill()
            run.wait()
    if run.returncode != 0:
        raise RuntimeError(f"run exited {run.returncode}: {err.decode()[-2000:]}")
    lat = np.array([got[i] - sent[i][0] for i in sorted(got)]) * 1e3
    text = stdout.decode(errors="replace").splitlines()  # the run summary (RunSummary.to_text)
    rtf = next((float(line.split()[2]) for line in text if line.startswith("real-time factor")), float("nan"))
    pacing = next((line[len("realtime"):].strip() for line in text if line.startswith("realtime ")), "")
    return {"toggles": len(sent), "measured": int(lat.size), "missed": len(sent) - int(lat.size),
            "median_ms": float(np.median(lat)) if lat.size else float("nan"),
            "p99_ms": float(np.percentile(lat, 99)) if lat.size else float("nan"),
            "max_ms": float(lat.max()) if lat.size else float("nan"), "real_time_factor": rtf, "pacing": pacing,
            "latencies_ms": lat.round(4).tolist()}


def run(quick: bool, domain_id: int | None = None) -> BenchResult:
    if domain_id is not None:
        os.environ["ROS_DOMAIN_ID"] = str(domain_id)
    os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    duration_s = 6.0 if quick else 12.0
    load0 = os.getloadavg()[0]
    with tempfile.TemporaryDirectory(prefix="tsim_bench_latency_") as tmp:
        data = _measure(duration_s, Path(tmp))
    data["loadavg_1min_before"] = round(load0, 2)
    data["duration_s"] = duration_s
    res = BenchResult(data=data)
    res.rows += [
        Row("external TCU latency median (command -> state)", data["median_ms"], "ms"),
        Row("external TCU latency p99", data["p99_ms"], "ms"),
        Row("external TCU latency max", data["max_ms"], "ms"),
        Row("external TCU toggles measured / missed", float(data["measured"]), f"of {data['toggles']}"),
    ]
    return res


def main() -> None:
    from run import table

    res = run("--quick" in sys.argv[1:])
    print(table(res.rows))
    print({k: v for k, v in res.data.items() if k != "latencies_ms"})


if __name__ == "__main__":
    main()
