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


EXTERNAL_DCT_TCU = ("{kind: external, command: {throttle: 0.2, clutches: {K1: 85.0, K2: 0.0}, "
                    "sleeves: {fork_13: -8.2e-3, fork_24: 0.0}}}")
"""The DCT's TCU replaced as a whole: an external one; until it speaks, 1st gear with K1 closed."""


def test_a_recorded_tcu_bag_played_by_an_external_player_drives_a_realtime_run(tmp_path):
    """As ``ros2 bag play`` would: the DCT upshift's recorded /tcu/command (a ``simulate`` bag) is
    played on the wall clock by a player that answers nothing (tcu_replay with ``pace:=wall``,
    started before the run, as a HIL bench's TCU is), into a realtime run with ``tcu.kind:
    external``. The run ends in 4th gear as the recording does (engine / differential speed ratio),
    where the command it holds until the TCU speaks would have kept it in 1st; and the commands it
    recorded are the played ones."""
    from transmission_sim.model import load_scenario
    from transmission_sim.simulate import simulate

    dct = SCENARIO.with_name("dct_upshift_1_to_4.yaml")
    step = {"run.exchange_step_s": 0.005}
    simulate(load_scenario(dct, overrides=step), tmp_path / "recorded", overrides=step)  # 6.48 s, 1296 commands
    player_log = tmp_path / "player.log"
    with open(player_log, "wb") as sink:
        player = subprocess.Popen(
            [sys.executable, "-m", "transmission_sim.nodes.tcu_replay", "--ros-args", "-p", f"scenario:={dct}",
             "-p", "exchange_step_s:=0.005", "-p", f"set:=['tcu={{kind: bag, path: {tmp_path / 'recorded'}}}']",
             "-p", "pace:=wall"], stdout=sink, stderr=subprocess.STDOUT, env=dict(os.environ))  # fmt: skip
    try:
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and b"up:" not in player_log.read_bytes():
            time.sleep(0.1)
        assert b"played on the wall clock" in player_log.read_bytes(), player_log.read_text()
        run = subprocess.run([sys.executable, "-m", "transmission_sim.cli", "run", str(dct), "--out",
                              str(tmp_path / "run"), "--realtime", "--force", "--quiet", "--duration", "7.5",
                              "--set", "run.exchange_step_s=0.005", "--set", f"tcu={EXTERNAL_DCT_TCU}"],
                             capture_output=True, text=True, timeout=300)  # fmt: skip
        assert run.returncode == 0, run.stderr
        player.wait(timeout=60)  # it ends by itself once every step is played
    finally:
        if player.poll() is None:
            player.kill()
            player.wait()
    assert b"played 1296 of 1296 steps" in player_log.read_bytes(), player_log.read_text()

    def last_ratio(bag):
        with BagReader(bag) as r:
            *_, (_, _, last) = r.messages(["/driveline/state"])
        names = list(last.body_names)
        return last.speed_rad_s[names.index("engine")] / last.speed_rad_s[names.index("diff")]

    with BagReader(tmp_path / "recorded") as r:
        played = {m.step: list(m.clutch_capacity_nm) for _, _, m in r.messages(["/tcu/command"])}
        first = next(iter(played.values()))
    with BagReader(tmp_path / "run") as r:
        got = {m.step: list(m.clutch_capacity_nm) for _, _, m in r.messages(["/tcu/command"])}
    assert len(got) >= 0.95 * len(played) and all(got[k] == played[k] for k in got)  # the player's commands
    assert last_ratio(tmp_path / "run") == pytest.approx(last_ratio(tmp_path / "recorded"), rel=0.03)  # 4th gear
    assert first == [85.0, 0.0]  # held alone, this command (K1 closed, 1st) would not have shifted at all
