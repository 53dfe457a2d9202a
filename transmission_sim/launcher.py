"""``transmission-sim run``: start the node set as separate processes on loopback DDS.

Start order: recorder, housing_estimator, engine_excitation, tcu_replay (or tcu_controller for
``tcu.kind: controller``), driveline_integrator (the lockstep master waits until every peer is
matched). Each node is
``python -m transmission_sim.nodes.<name> --ros-args -p scenario:=... -p overrides:=...`` with its
output in ``<out>.logs/<name>.log`` while running (moved to ``<out>/logs/`` at the end).

Supervision: when the integrator finishes, the recorder closes the bag by itself once the last
step has arrived; the other nodes are then stopped with SIGINT. When any node dies first, the run
fails naming it, and the others get SIGINT (SIGKILL after ``NODE_STOP_WAIT_S``), so the recorder
finalizes what it has; a recorder that ends before the last step fails the run too, and the bag
says how many steps it holds (``bag/run_end.py``). SIGINT / SIGTERM to this process are forwarded
the same way; if this process dies without a word (SIGKILL), every node gets SIGTERM from the
kernel (PR_SET_PDEATHSIG). Only processes started here are signalled, by PID.

DDS: every child gets ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST (unless ``discovery="subnet"``)
with the loopback Fast DDS profile (nodes/dds_profile.py), and the run's own ROS_DOMAIN_ID.
"""

from __future__ import annotations

import ctypes
import json
import os
import shutil
import signal
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from collections.abc import Callable
from typing import Any

import yaml

from transmission_sim.bag.run_end import COMPLETE, RUN_END_KEY, STEPS_RECORDED_KEY
from transmission_sim.nodes.dds_profile import apply_localhost_profile
from transmission_sim.nodes.pacing import DEFAULT_RT_PRIORITY, realtime_source_parameters
from transmission_sim.nodes.proc_stat import cpu_time_s, peak_rss_mb, proc_stat
from transmission_sim.simulate import run_metadata, run_topics

END_REASON_FILE = "run_end_reason"
"""Written by the launcher into the logs before it stops the nodes of a failed run; the recorder
records its text as the run's end (nodes/recorder.py, parameter ``end_reason_file``)."""
PROGRESS_FILE = "progress"
"""The integrator's "<steps done> <steps planned>", in the logs (parameter ``progress``)."""
NODE_ORDER = ("recorder", "housing_estimator", "engine_excitation", "tcu_replay", "tcu_controller",
              "driveline_integrator")
INTEGRATOR = "driveline_integrator"
LOCKSTEP_HELPER_NICE = 10
"""Lockstep: the nice value of every node but the integrator. The integrator is the critical path
of the exchange (the others work on its outputs in batches); on 2 CPUs the other four processes
preempting it cost about a fifth of the lockstep speed (DCT upshift, all nodes: RTF 0.93-1.20 at
nice 5, 1.13-1.47 at 10, 1.10-1.32 at 15, four runs each). A lower priority needs no privilege and,
unlike SCHED_FIFO for the integrator (which starved tools that join later: the Foxglove bridge got
no frame in 20 s), leaves a CPU share to ``topics``, ``echo`` and the bridge."""


EXIT_FAILURE = 1
EXIT_TIMEOUT = 3  # nodes/runtime.py: a lockstep timeout
NODE_STOP_WAIT_S = 1.5
"""How long the nodes (but the recorder) get to exit after SIGINT before SIGKILL: a node that is
stopped (SIGSTOP) or hung must not hold the end of a failed run (the recorder gets 30 s to
finalize the bag)."""
PR_SET_PDEATHSIG = 1  # linux/prctl.h


class RunError(RuntimeError):
    """A node failed or the run could not be completed; the message names the node. ``code`` is the
    command's exit code: 3 for a lockstep timeout, else 1."""

    def __init__(self, message: str, code: int = EXIT_FAILURE) -> None:
        super().__init__(message)
        self.code = code


def _die_with_launcher(launcher_pid: int) -> Any:
    """``preexec_fn`` of a node: SIGTERM to the node when the launcher dies, even by SIGKILL
    (PR_SET_PDEATHSIG; the nodes stop on SIGTERM as on SIGINT, the recorder finalizing its bag)."""

    def arm() -> None:
        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(PR_SET_PDEATHSIG, signal.SIGTERM, 0, 0, 0)
        if os.getppid() != launcher_pid:  # the launcher died before the line above
            os.kill(os.getpid(), signal.SIGTERM)

    return arm


@dataclass(frozen=True)
class RunSummary:
    steps: int
    sim_time_s: float
    wall_time_s: float
    real_time_factor: float
    bag_path: Path
    message_counts: dict[str, int]
    domain_id: int
    interrupted: bool = False
    connect_wall_s: float = 0.0  # lockstep: from the start to step 0's inputs held (the end of DDS discovery)
    realtime: dict[str, Any] = field(default_factory=dict)  # pacing counters of a realtime run
    failures: list[str] = field(default_factory=list)
    peak_rss_mb: dict[str, float] = field(default_factory=dict)
    steps_recorded: int = 0  # steps in the bag whole (bag/run_end.py)
    run_end: str = ""  # how the recorder ended: "complete", "stopped by SIGINT", ...
    cpu_per_step_ms: dict[str, float] = field(default_factory=dict)  # each node's CPU time / steps recorded
    exchange_step_ms: float = 0.0

    def to_text(self) -> str:
        lines = [
            f"steps            {self.steps}",
            f"sim time         {self.sim_time_s:.3f} s",
            f"wall time        {self.wall_time_s:.3f} s (stepping loop"
            + (")" if self.realtime else f", after the nodes connected in {self.connect_wall_s:.3f} s)"),
            f"real-time factor {self.real_time_factor:.3f}",
            f"ROS_DOMAIN_ID    {self.domain_id}",
            f"bag              {self.bag_path}",
        ]
        if self.run_end != COMPLETE:
            lines.insert(0, f"run ended        {self.run_end or 'not recorded'}: {self.steps_recorded} steps recorded")
        lines += [f"  {topic:<26} {count} messages" for topic, count in sorted(self.message_counts.items())]
        if self.realtime:
            r = self.realtime
            lines += [f"realtime         overruns {r['overruns']}, dropped deadlines {r['dropped_deadlines']}, "
                      f"jitter p50 {r['jitter_p50_ms']:.3f} / p99 {r['jitter_p99_ms']:.3f} / max {r['jitter_max_ms']:.3f} ms, "
                      f"step time p99 {r.get('step_p99_ms', 0.0):.3f} / max {r.get('step_max_ms', 0.0):.3f} ms, "
                      f"late inputs {r['late_inputs']} (policy {r['late_policy']}), "
                      f"/clock after its state mean {r.get('clock_lag_mean_ms', 0.0):.2f} / max {r.get('clock_lag_max_ms', 0.0):.0f} ms"]
        lines += ["peak RSS         " + ", ".join(f"{n} {mb:.0f} MB" for n, mb in self.peak_rss_mb.items())]
        if self.cpu_per_step_ms and self.exchange_step_ms > 0:  # headroom: step CPU against the period
            lines += ["CPU per step     " + ", ".join(f"{n} {ms:.3g} ms ({ms / self.exchange_step_ms:.0%})"
                                                   for n, ms in self.cpu_per_step_ms.items())]
        return "\n".join(lines)


def node_set(scenario: Any) -> tuple[str, ...]:
    """The nodes to start, in order: no tcu_replay when the scenario names an external TCU or the
    closed-loop controller (then tcu_controller, only then), no housing_estimator when it names no
    FRF set (``housing.frf``)."""
    return tuple(
        n
        for n in NODE_ORDER
        if not (n == "tcu_replay" and scenario.tcu.kind in ("external", "controller"))
        and not (n == "tcu_controller" and scenario.tcu.kind != "controller")
        and not (n == "housing_estimator" and scenario.housing.frf is None)
    )


def _yaml_string(text: str) -> str:
    """A ROS parameter value that YAML reads back as exactly this string."""
    return "'" + text.replace("'", "''") + "'"


def default_domain_id() -> int:
    env = os.environ.get("ROS_DOMAIN_ID")
    if env and env.isdigit():
        return int(env)
    return 1 + os.getpid() % 100


def child_env(domain_id: int, discovery: str) -> dict[str, str]:
    env = dict(os.environ)
    env["ROS_DOMAIN_ID"] = str(domain_id)
    env["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "SUBNET" if discovery == "subnet" else "LOCALHOST"
    apply_localhost_profile(env)  # receive sockets on 127.0.0.1, not 0.0.0.0 (nodes/dds_profile.py)
    env.setdefault("RMW_IMPLEMENTATION", "rmw_fastrtps_cpp")
    env["PYTHONUNBUFFERED"] = "1"
    # One BLAS thread per node: five processes share the cores, and idle OpenBLAS worker threads
    # spin, which starves the lockstep chain (measured: housing_estimator at 50 % CPU without this).
    for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        env.setdefault(var, "1")
    # publish() hands each sample to a Fast DDS thread instead of sending it to every reader in the
    # caller: the integrator's three publishes per step cost about 0.2 ms each when sent in its own
    # loop (cProfile, DCT). Lockstep DCT all nodes: RTF 0.85 / 0.75 synchronous against 1.01 / 0.81
    # asynchronous (two interleaved pairs). Same samples, same order per topic.
    # Not synchronous in realtime either, although the five DCT processes at 1 ms used less CPU
    # so (1.48 / 1.61 CPUs against 1.86 / 1.87, two interleaved pairs, issue 13): a synchronous
    # writer sends no heartbeat with its samples, so readers acknowledge only at the periodic
    # heartbeat (3 s), and /clock, sent once the states are acknowledged, lagged by up to 3 s (a
    # 3 s realtime run of the default scenario took 5.9 s to finish against 3.0 s asynchronous).
    # A 5 ms writer heartbeat (a data_writer default profile) bounds that lag but keeps little of
    # the saving: 60 s realtime DCT at 1 ms, interleaved, 1.16 / 1.22 CPUs against 1.22 / 1.29
    # asynchronous, and /clock after its state 43 / 36 ms mean (447 / 330 max) against 9 / 12 ms
    # (97 / 121 max) asynchronous (session 12, the integrator's clock_lag_mean_ms / _max_ms).
    env.setdefault("RMW_FASTRTPS_PUBLICATION_MODE", "ASYNCHRONOUS")
    return env


def node_parameters(scenario_path: Path, scenario: Any, overrides: dict[str, Any], out: Path, logs: Path,
                    realtime: bool = False, late_policy: str = "catch_up", rt_priority: int = DEFAULT_RT_PRIORITY,
                    cpu: int = -1) -> dict[str, dict[str, Any]]:
    """The ROS parameters of every node of :func:`node_set`, plain values: what ``run`` passes on
    the command line and the launch file (launch/transmission_sim.launch.py) passes to launch_ros,
    so that both start the same node set with the same parameters."""
    n_steps = int(round(scenario.run.duration_s / scenario.run.exchange_step_s))
    with_housing = scenario.housing.frf is not None
    common = {"scenario": str(scenario_path), "overrides": json.dumps(overrides)}
    extra: dict[str, dict[str, Any]] = {
        "recorder": {"bag": str(out), "final_step": n_steps - 1, "end_reason_file": str(logs / END_REASON_FILE),
                     "final_clock_ns": n_steps * int(round(scenario.run.exchange_step_s * 1e9)),
                     "topics": ",".join(run_topics(scenario)),
                     "complete_topics": "/driveline/state" + (",/housing/acceleration" if with_housing else ""),
                     "custom_data": json.dumps(run_metadata(scenario, overrides))},
        "driveline_integrator": {"summary": str(logs / "integrator_summary.json"), "progress": str(logs / PROGRESS_FILE),
                                 "mode": "realtime" if realtime else "lockstep",
                                 "late_policy": late_policy, "rt_priority": rt_priority, "cpu": cpu,
                                 "housing": with_housing},
    }
    if realtime:  # scheduled inputs go out REALTIME_LEAD_STEPS ahead of the request (nodes/clock_source.py)
        extra["engine_excitation"] = realtime_source_parameters()
        extra["tcu_replay"] = realtime_source_parameters()
        if with_housing:  # the integrator follows /housing/acceleration only in lockstep (flow control)
            extra["housing_estimator"] = {"readers": "recorder"}
    return {name: common | extra.get(name, {}) for name in node_set(scenario)}


def node_command(name: str, params: dict[str, Any]) -> list[str]:
    """``python -m transmission_sim.nodes.NAME --ros-args -p KEY:=VALUE ...``; strings quoted so
    that YAML reads them back as exactly themselves."""
    cmd = [sys.executable, "-m", f"transmission_sim.nodes.{name}", "--ros-args"]
    for key, value in params.items():
        cmd += ["-p", f"{key}:={_yaml_string(value) if isinstance(value, str) else value}"]
    return cmd


def _bag_counts(bag: Path) -> tuple[dict[str, int], dict[str, str]]:
    """Messages per topic and ``custom_data`` of a finalized bag, from its metadata.yaml (the
    rosbag2 layout; opening the MCAP for this took half a second)."""
    info = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    counts = {t["topic_metadata"]["name"]: int(t["message_count"]) for t in info.get("topics_with_message_count", [])}
    return counts, {str(k): str(v) for k, v in (info.get("custom_data") or {}).items()}


def lower_priority(pid: int, nice: int) -> None:
    """Set the nice value of a just-started process (its main thread; the threads it starts later
    inherit it). Best effort: a refusal only costs speed."""
    try:
        os.setpriority(os.PRIO_PROCESS, pid, nice)
    except OSError:
        pass


def stepping_started(integrator_log: Path) -> bool:
    """True once the integrator has logged its first step (lockstep) or the start of its pacing
    (realtime), i.e. once every peer has matched and messages flow."""
    try:
        text = integrator_log.read_text(errors="replace")
        return "first step done" in text or "pacing starts" in text
    except OSError:
        return False


def _tail(path: Path, lines: int = 6) -> str:
    try:
        text = path.read_text(errors="replace").strip().splitlines()
    except OSError:
        return ""
    return "\n    ".join(text[-lines:])


def _error_line(log: Path) -> str:
    """The last ``error:`` line of a node's log (else its last line), on one line."""
    lines = _tail(log, 40).split("\n    ")
    found = [ln for ln in lines if "error:" in ln] or lines[-1:]
    return " ".join(found[-1].split()) if found else "no log"


def _progress_steps(path: Path) -> int:
    """Steps done as the integrator last wrote them into ``path`` (0 before the first write)."""
    try:
        return int(path.read_text().split()[0])
    except (OSError, ValueError, IndexError):
        return 0


def run_nodes(scenario_path: Path, scenario: Any, overrides: dict[str, Any], out: Path,
              domain_id: int | None = None, discovery: str = "localhost",
              kill_after_s: dict[str, float] | None = None, realtime: bool = False,
              late_policy: str = "catch_up", rt_priority: int = DEFAULT_RT_PRIORITY, cpu: int = -1,
              foxglove_port: int | None = None, progress: Callable[[float], None] | None = None) -> RunSummary:
    """Run the node set on ``scenario`` into the bag ``out``; raise RunError when a node fails.

    ``realtime`` paces the integrator on the wall clock (``late_policy``, ``rt_priority``, ``cpu``:
    see nodes/driveline_integrator.py). In lockstep every node but the integrator runs at nice
    ``LOCKSTEP_HELPER_NICE``. ``foxglove_port`` starts the Foxglove bridge
    (inspect/foxglove_bridge.py, WebSocket on 127.0.0.1) once the stepping has started, so it is
    never taken for one of the lockstep peers; its exit is not a run failure, and it is stopped
    first. ``progress`` is called with the sim time done (s) as the integrator reports it, about
    once a second (``progress.Progress.update``). ``kill_after_s`` (tests only) sends SIGKILL to the named node that many seconds after the
    stepping started (the integrator's first-step log line), to test a node dying mid-run.
    """
    out = Path(out).absolute()
    logs = out.with_name(out.name + ".logs")
    if out.exists() or logs.exists():
        raise FileExistsError(f"{out}: output already exists; choose a new --out")
    logs.mkdir(parents=True)
    domain_id = default_domain_id() if domain_id is None else domain_id
    env = child_env(domain_id, discovery)
    n_steps = int(round(scenario.run.duration_s / scenario.run.exchange_step_s))
    summary_file = logs / "integrator_summary.json"  # as node_parameters names it for the integrator
    params = node_parameters(scenario_path.absolute(), scenario, overrides, out, logs, realtime, late_policy,
                             rt_priority, cpu)
    procs: dict[str, subprocess.Popen[bytes]] = {}
    files = {}
    interrupted = {"signal": ""}

    def forward(signum: int, _frame: Any) -> None:
        interrupted["signal"] = signal.Signals(signum).name

    old = {s: signal.signal(s, forward) for s in (signal.SIGINT, signal.SIGTERM)}
    failures: list[str] = []
    peaks: dict[str, float] = {}
    cpu_s: dict[str, float] = {}  # CPU time (user + system) of each node, last seen alive
    bridge: subprocess.Popen[bytes] | None = None  # the Foxglove bridge, when asked for
    t_start = time.monotonic()
    try:
        for name in node_set(scenario):
            files[name] = open(logs / f"{name}.log", "wb")
            if name == INTEGRATOR:  # started last: it reports every node's CPU headroom on /diagnostics
                params[name]["peers"] = ",".join(f"{n}:{p.pid}" for n, p in procs.items())
            procs[name] = subprocess.Popen(
                node_command(name, params[name]),
                stdout=files[name], stderr=subprocess.STDOUT, env=env, stdin=subprocess.DEVNULL,
                preexec_fn=_die_with_launcher(os.getpid()))
            if not realtime and name != INTEGRATOR:
                lower_priority(procs[name].pid, LOCKSTEP_HELPER_NICE)
            if name == "recorder":
                _wait_for(lambda: out.exists() or procs["recorder"].poll() is not None, 30.0)
        killed = dict(kill_after_s or {})
        started_at = None
        finished_at = None
        while True:
            time.sleep(0.05)
            now = time.monotonic()
            for name, p in procs.items():
                rss = peak_rss_mb(p.pid) if p.poll() is None else None
                if rss is not None:
                    peaks[name] = max(peaks.get(name, 0.0), rss)
                cpu = cpu_time_s(p.pid) if p.poll() is None else None
                if cpu is not None:
                    cpu_s[name] = cpu
            if (killed or foxglove_port is not None) and started_at is None \
                    and stepping_started(logs / f"{INTEGRATOR}.log"):
                started_at = now
                if foxglove_port is not None:
                    files["foxglove_bridge"] = open(logs / "foxglove_bridge.log", "wb")
                    bridge = subprocess.Popen(
                        [sys.executable, "-m", "transmission_sim.inspect.foxglove_bridge", "--port", str(foxglove_port)],
                        stdout=files["foxglove_bridge"], stderr=subprocess.STDOUT, env=env, stdin=subprocess.DEVNULL)
            if progress is not None:
                progress(_progress_steps(logs / PROGRESS_FILE) * scenario.run.exchange_step_s)
            for name, after in list(killed.items()):
                if started_at is not None and now - started_at >= after and procs[name].poll() is None:
                    procs[name].kill()
                    del killed[name]
            if interrupted["signal"]:
                break
            dead = [n for n, p in procs.items() if p.poll() is not None]
            bad = [n for n in dead if procs[n].returncode != 0 or n not in (INTEGRATOR, "recorder")
                   or (n == "recorder" and INTEGRATOR not in dead and not _bag_complete(out))]  # the rest is lost
            if bad:
                for n in bad:
                    early = " before the run was complete" if n == "recorder" else ""
                    failures.append(f"node {n} exited with code {procs[n].returncode}{early} "
                                    f"(log {out / 'logs' / (n + '.log')}):\n    {_tail(logs / (n + '.log'))}")
                if "recorder" not in dead:  # the recorder finalizes the bag with the cause, not "stopped by SIGINT"
                    n = bad[0]
                    (logs / END_REASON_FILE).write_text(
                        f"failed: node {n} exited with code {procs[n].returncode}: {_error_line(logs / (n + '.log'))}")
                break
            if INTEGRATOR in dead:
                finished_at = finished_at or now
                if "recorder" in dead or now - finished_at > scenario.run.lockstep_timeout_s + 10.0:
                    break
    finally:
        if bridge is not None and bridge.poll() is None:
            bridge.send_signal(signal.SIGINT)
            _wait_proc(bridge, 10.0)
        for name in reversed(NODE_ORDER[1:]):  # the recorder last: it records what the others pass on as they stop
            p = procs.get(name)
            if p is not None and p.poll() is None:
                p.send_signal(signal.SIGINT if not _stopped(p.pid) else signal.SIGKILL)  # a stopped node cannot stop itself
        deadline = time.monotonic() + NODE_STOP_WAIT_S
        for name in reversed(NODE_ORDER[1:]):
            p = procs.get(name)
            if p is not None and p.poll() is None:
                _wait_proc(p, max(0.0, deadline - time.monotonic()))
        rec = procs.get("recorder")
        if rec is not None and rec.poll() is None:
            rec.send_signal(signal.SIGINT if not _stopped(rec.pid) else signal.SIGKILL)  # a run stopped early keeps what has arrived
            _wait_proc(rec, 30.0)  # finalizing the bag
        for f in files.values():
            f.close()
        for s, h in old.items():
            signal.signal(s, h)
        if out.exists():
            shutil.move(str(logs), str(out / "logs"))
            logs = out / "logs"
            summary_file = logs / "integrator_summary.json"
    with_housing = scenario.housing.frf is not None
    if rec is not None and rec.returncode not in (0, None) and not any("recorder" in f for f in failures):
        failures.append(f"node recorder exited with code {rec.returncode} (log {logs / 'recorder.log'})")
    recovered = None
    if out.is_dir() and not (out / "metadata.yaml").exists() and any(out.glob("*.mcap")):
        recovered = _recover(out, run_metadata(scenario, overrides), n_steps)  # the recorder died (SIGKILL)
    counts, custom = _bag_counts(out) if (out / "metadata.yaml").exists() else ({}, {})
    recorded = int(custom.get(STEPS_RECORDED_KEY, counts.get("/driveline/state", 0)))
    end = custom.get(RUN_END_KEY, "")
    if counts and end != COMPLETE and not interrupted["signal"] and not failures:
        failures.append(f"node recorder ended before the run was complete ({end or 'no run end recorded'}): "
                        f"{recorded} of {n_steps} steps recorded (log {logs / 'recorder.log'})")
    integ = json.loads(summary_file.read_text()) if summary_file.exists() else {}
    summary = RunSummary(
        steps=int(integ.get("steps", counts.get("/driveline/state", 0))),
        sim_time_s=float(integ.get("sim_time_s", 0.0)),
        wall_time_s=float(integ.get("wall_time_s", time.monotonic() - t_start)),
        real_time_factor=float(integ.get("real_time_factor", 0.0)),
        connect_wall_s=float(integ.get("connect_wall_s", 0.0)),
        realtime={k: integ[k] for k in ("overruns", "dropped_deadlines", "jitter_p50_ms", "jitter_p99_ms",
                                        "jitter_max_ms", "step_p99_ms", "step_max_ms", "late_inputs", "late_policy",
                                        "clock_lag_mean_ms", "clock_lag_max_ms") if k in integ},
        bag_path=out, message_counts=counts, domain_id=domain_id,
        interrupted=bool(interrupted["signal"]), failures=failures, peak_rss_mb=peaks,
        steps_recorded=recorded, run_end=end,
        cpu_per_step_ms={n: c / max(recorded, 1) * 1e3 for n, c in cpu_s.items()},
        exchange_step_ms=scenario.run.exchange_step_s * 1e3)
    if out.exists():
        (out / "run_summary.json").write_text(json.dumps({**summary.__dict__, "bag_path": str(out)}, indent=2) + "\n")
    if failures:
        timeout = INTEGRATOR in procs and procs[INTEGRATOR].returncode == EXIT_TIMEOUT
        bag = (f"bag finalized with {recorded} of {n_steps} steps: {out}" if counts else f"no bag written at {out}")
        if recovered is not None:
            bag = f"bag recovered from its unfinished file: {recovered.messages} messages kept, {recorded} of {n_steps} steps: {out}"
        raise RunError("\n".join(failures) + "\n" + bag, EXIT_TIMEOUT if timeout else EXIT_FAILURE)
    return summary


def _recover(bag: Path, custom: dict[str, str], n_steps: int) -> Any:
    """The bag of a recorder that died, rebuilt from its complete messages (bag/recover.py); None if
    nothing could be read."""
    from transmission_sim.bag import BagError
    from transmission_sim.bag.recover import recover

    try:
        return recover(bag, custom_data=custom, planned_steps=n_steps)
    except BagError:
        return None


def _bag_complete(bag: Path) -> bool:
    """True if the recorder finalized ``bag`` with every step of the run (bag/run_end.py)."""
    try:
        return _bag_counts(bag)[1].get(RUN_END_KEY) == COMPLETE
    except (OSError, KeyError, TypeError, yaml.YAMLError):
        return False


def _stopped(pid: int) -> bool:
    """True if the process is stopped (SIGSTOP, a debugger): state T or t in /proc."""
    fields = proc_stat(pid)
    return fields is not None and fields[0] in ("T", "t")


def _wait_for(cond: Any, timeout_s: float) -> None:
    deadline = time.monotonic() + timeout_s
    while not cond() and time.monotonic() < deadline:
        time.sleep(0.05)


def _wait_proc(p: subprocess.Popen[bytes], timeout_s: float) -> None:
    try:
        p.wait(timeout=timeout_s)
    except subprocess.TimeoutExpired:
        p.kill()
        p.wait()
