"""Faults during ``transmission-sim run`` end in a true exit code, a finished bag that says how many
steps it holds, and no node left running (issue 17, rows 1, 3, 4 and 5).

Each test starts the CLI as a user would, waits until the lockstep is stepping, then hurts one
process it started (by PID: the launcher, or one of the launcher's children found in /proc)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from transmission_sim.bag import BagReader
from transmission_sim.bag.run_end import RUN_END_KEY, STEPS_PLANNED_KEY, STEPS_RECORDED_KEY
from transmission_sim.launcher import EXIT_TIMEOUT, stepping_started

pytestmark = [pytest.mark.ros, pytest.mark.slow]

ROOT = Path(__file__).resolve().parents[2]
SCENARIO = ROOT / "config" / "scenarios" / "mt_rattle_3rd_overdrive.yaml"
DURATION_S = 600.0  # far longer than any test waits: the run is always cut short
N_STEPS = int(DURATION_S / 1e-3)
TIMEOUT_S = 4.0  # run.lockstep_timeout_s of these runs


def _start(tmp_path: Path, *extra: str) -> tuple[subprocess.Popen, Path]:
    bag = tmp_path / "bag"
    proc = subprocess.Popen([sys.executable, "-m", "transmission_sim.cli", "run", str(SCENARIO), "--out", str(bag),
                             "--duration", str(DURATION_S), "--set", f"run.lockstep_timeout_s={TIMEOUT_S}", *extra],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, cwd=ROOT)
    log = tmp_path / "bag.logs" / "driveline_integrator.log"
    deadline = time.monotonic() + 180  # a cold numba cache makes the first start-up slow
    while time.monotonic() < deadline and not stepping_started(log) and proc.poll() is None:
        time.sleep(0.1)
    assert stepping_started(log), "the run did not start stepping"
    time.sleep(1.5)  # let it record some steps
    return proc, bag


def _nodes(launcher_pid: int) -> dict[str, int]:
    """node name -> PID of the launcher's children (from /proc)."""
    kids = Path(f"/proc/{launcher_pid}/task/{launcher_pid}/children").read_text().split()
    out = {}
    for pid in map(int, kids):
        try:
            cmd = Path(f"/proc/{pid}/cmdline").read_bytes().split(b"\0")
        except OSError:
            continue
        for part in cmd:
            if part.startswith(b"transmission_sim.nodes."):
                out[part.decode().rsplit(".", 1)[1]] = pid
    return out


def _alive(pid: int) -> bool:
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return False
    return stat.rsplit(")", 1)[1].split()[0] != "Z"


def _run_end(bag: Path) -> tuple[str, int, int, int]:
    with BagReader(bag) as reader:
        custom = reader.custom_data
        states = reader.count("/driveline/state")
    return custom[RUN_END_KEY], int(custom[STEPS_RECORDED_KEY]), int(custom[STEPS_PLANNED_KEY]), states


def test_recorder_stopped_by_sigterm_fails_the_run_and_the_bag_says_how_much_it_holds(tmp_path):
    proc, bag = _start(tmp_path)
    nodes = _nodes(proc.pid)
    os.kill(nodes["recorder"], signal.SIGTERM)
    _, err = proc.communicate(timeout=60)
    err = err.decode()
    assert proc.returncode == 1, err
    assert "node recorder exited with code 0 before the run was complete" in err
    end, recorded, planned, states = _run_end(bag)
    assert end == "stopped by SIGTERM"
    assert planned == N_STEPS
    assert 0 < recorded <= states < N_STEPS  # every step up to `recorded` is in the bag, the run was cut short
    assert f"{recorded} of {N_STEPS} steps" in err
    # indices and report say so (row 5)
    res = subprocess.run([sys.executable, "-m", "transmission_sim.cli", "indices", str(bag), "--skip", "0"],
                         capture_output=True, text=True, cwd=ROOT, timeout=300)
    assert res.returncode == 0, res.stderr
    note = f"the run did not complete (stopped by SIGTERM): {recorded} of {N_STEPS} steps recorded"
    assert note in res.stderr
    res = subprocess.run([sys.executable, "-m", "transmission_sim.cli", "report", str(bag), "--out", str(tmp_path / "rep"),
                          "--skip", "0"],
                         capture_output=True, text=True, cwd=ROOT, timeout=600)
    assert res.returncode == 0, res.stderr
    assert note in res.stderr
    assert note in (tmp_path / "rep" / "summary.md").read_text()


def test_launcher_killed_every_node_exits_within_2_s_and_the_bag_is_finished(tmp_path):
    proc, bag = _start(tmp_path)
    nodes = _nodes(proc.pid)
    assert {"recorder", "driveline_integrator", "engine_excitation", "tcu_replay", "housing_estimator"} <= set(nodes)
    proc.kill()
    proc.wait()
    t_dead = time.monotonic()
    while time.monotonic() - t_dead < 10.0 and any(_alive(p) for p in nodes.values()):
        time.sleep(0.05)
    left = {n: p for n, p in nodes.items() if _alive(p)}
    for p in left.values():  # never leave them behind, whatever the assertion says
        os.kill(p, signal.SIGKILL)
    assert not left, f"still running 10 s after the launcher died: {left}"
    assert time.monotonic() - t_dead <= 2.0 + 0.1, "a node took more than 2 s to exit"
    end, recorded, _, states = _run_end(bag)  # the recorder finalized on the kernel's SIGTERM
    assert end == "stopped by SIGTERM"
    assert 0 < recorded <= states


def test_lockstep_timeout_exits_3_within_the_timeout_plus_2_s(tmp_path):
    """The integrator gives up ``lockstep_timeout_s`` after its first missing input (the source
    may have sent a few steps ahead of the stop: 1 s of slack), and the launcher then needs at
    most 2 s to stop the rest, SIGKILL the stopped node, finalize the bag and exit."""
    proc, bag = _start(tmp_path)
    nodes = _nodes(proc.pid)
    os.kill(nodes["engine_excitation"], signal.SIGSTOP)  # a source that hangs: no excitation any more
    t_stop = time.monotonic()
    t_integrator = None
    try:
        while proc.poll() is None and time.monotonic() - t_stop < 60.0:
            if t_integrator is None and not _alive(nodes["driveline_integrator"]):
                t_integrator = time.monotonic()
            time.sleep(0.01)
        t_end = time.monotonic()
        _, err = proc.communicate(timeout=60)
        source_left = _alive(nodes["engine_excitation"])
    finally:
        if _alive(nodes["engine_excitation"]):
            os.kill(nodes["engine_excitation"], signal.SIGKILL)
    err = err.decode()
    assert proc.returncode == EXIT_TIMEOUT, err
    assert "/engine/excitation" in err  # the integrator names the silent topic
    assert t_integrator is not None and t_integrator - t_stop <= TIMEOUT_S + 1.0
    assert t_end - t_integrator <= 2.0, f"the launcher ended {t_end - t_integrator:.1f} s after the integrator"
    assert not source_left, "the stopped source was left behind"
    end, recorded, _, _ = _run_end(bag)
    assert end.startswith(f"failed: node driveline_integrator exited with code {EXIT_TIMEOUT}") and recorded > 0
    assert "/engine/excitation" in end  # the bag names the cause too, not the launcher's SIGINT


def test_recorder_killed_the_launcher_recovers_the_bag_and_says_so(tmp_path):
    """SIGKILL of the recorder (row 2): the launcher said "no bag written" while most steps were in
    the unfinished .mcap; now it rebuilds the bag from every complete message and says how many."""
    proc, bag = _start(tmp_path)
    nodes = _nodes(proc.pid)
    time.sleep(2.0)  # more than one 1 MiB chunk on disk
    os.kill(nodes["recorder"], signal.SIGKILL)
    _, err = proc.communicate(timeout=60)
    err = err.decode()
    assert proc.returncode == 1, err
    assert "node recorder exited with code -9" in err and "bag recovered from its unfinished file" in err
    end, recorded, planned, states = _run_end(bag)
    assert end.startswith("recovered after the writer died")
    assert planned == N_STEPS and 0 < recorded and states > 0
    assert f"{recorded} of {N_STEPS} steps" in err


def test_an_integration_failure_ends_the_run_naming_it_and_keeps_every_step_before_it(tmp_path):
    # row 6 through the nodes: 1e4 N m on the flywheel passes the plausible-speed bound within 0.2 s
    bag = tmp_path / "bag"
    res = subprocess.run([sys.executable, "-m", "transmission_sim.cli", "run", str(SCENARIO), "--out", str(bag),
                          "--duration", "0.2", "--set", "engine.mean_torque_nm=1e4"],
                         capture_output=True, text=True, cwd=ROOT, timeout=300)  # fmt: skip
    assert res.returncode == 1, res.stderr
    assert "node driveline_integrator exited with code 2" in res.stderr and "integration failed at t =" in res.stderr
    failed_step = int(res.stderr.split("Simulator: step ")[1].split(":")[0])
    assert 0 < failed_step < 200
    end, recorded, planned, states = _run_end(bag)
    assert end.startswith("failed: node driveline_integrator exited with code 2") and "beyond the plausible" in end
    with BagReader(bag) as reader:
        housing = reader.count("/housing/acceleration")
    assert (recorded, planned) == (failed_step, 200)
    assert states == housing == failed_step  # the estimator passes on what it had when the run stopped
