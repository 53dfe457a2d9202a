"""External TCU (HIL): no replay node is started, the simulator runs on whatever arrives on
/tcu/command, holds the last command, and reports the silence when the TCU dies."""

import os
import signal
import subprocess
import sys
import time

import pytest

from transmission_sim.bag import BagReader
from transmission_sim.launcher import stepping_started

from .test_run import SCENARIO

pytestmark = [pytest.mark.ros, pytest.mark.slow]


def test_killed_external_tcu_is_reported_silent_and_the_run_goes_on(tmp_path):
    out = tmp_path / "bag"
    n = 5000  # 20 s at 4 ms: room for a slow start-up of the external TCU
    # The "external TCU": a replay node started by hand, answering the input requests with the same schedule.
    # It is up before the run starts, as a TCU on a HIL bench is. (Started once the run is already
    # stepping, it failed to discover the integrator within 60 s in about 1 of 3 runs on the 2-vCPU
    # VM: a late-joiner DDS discovery problem, docs/live_inspection.md.)
    tcu_log = tmp_path / "tcu.log"
    tcu = run = None
    try:
        with open(tcu_log, "wb") as sink:
            tcu = subprocess.Popen([sys.executable, "-m", "transmission_sim.nodes.tcu_replay", "--ros-args",
                                    "-p", f"scenario:={SCENARIO}", "-p", "overrides:='{\"run.exchange_step_s\": 0.004}'"],
                                   stdout=sink, stderr=subprocess.STDOUT, env=dict(os.environ))
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and b"up:" not in tcu_log.read_bytes():
            time.sleep(0.1)
        assert b"up:" in tcu_log.read_bytes(), f"the external TCU did not start; its log: {tcu_log.read_text()!r}"
        run = subprocess.Popen([sys.executable, "-m", "transmission_sim.cli", "run", str(SCENARIO), "--out", str(out),
                                "--realtime", "--duration", "20", "--set", "run.exchange_step_s=0.004",
                                "--set", "tcu.kind=external"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               env=dict(os.environ))
        log = tmp_path / "bag.logs" / "driveline_integrator.log"
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and not stepping_started(log) and run.poll() is None:
            time.sleep(0.1)
        assert stepping_started(log), "the realtime run did not start"
        assert not (tmp_path / "bag.logs" / "tcu_replay.log").exists()  # no replay node for an external TCU
        deadline = time.monotonic() + 60  # discovery under load
        while time.monotonic() < deadline and b"readers matched" not in tcu_log.read_bytes():
            time.sleep(0.1)
        assert b"readers matched" in tcu_log.read_bytes(), (
            f"the external TCU never matched its readers; its log: {tcu_log.read_text()!r}")
        time.sleep(2.0)  # it publishes for 2 s
        tcu.send_signal(signal.SIGKILL)
        tcu.wait()
        _, err = run.communicate(timeout=120)
    finally:
        for p in (tcu, run):
            if p is not None and p.poll() is None:
                p.kill()
                p.wait()
    assert run.returncode == 0, err.decode()
    with BagReader(out) as reader:
        assert reader.count("/driveline/state") == n  # kept stepping on the held command
        commands = reader.count("/tcu/command")
        diags = [(t, st.message, st.level) for _, t, msg in reader.messages(["/diagnostics"]) for st in msg.status]
    assert 0 < commands < n
    silent = [t for t, message, level in diags if "silent: /tcu/command" in message]
    assert silent, diags
    assert all(level == b"\x01" or level == 1 for t, message, level in diags if "silent" in message)  # WARN
