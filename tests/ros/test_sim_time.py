"""/clock means what ROS means (issue 12): the sim time of the newest published state, so a node
with ``use_sim_time`` never sees a time for which no state exists yet; and each state's stamp is
the time its values refer to (the end of its step, ``time_s``).

An external rclpy node joins a realtime run with ``use_sim_time`` and, for every /clock and
/driveline/state it takes, compares its own ``now()`` (and each /clock it receives) with the newest
state stamp that has reached it: before judging, it takes every state waiting in its subscription.
That is the guarantee the integrator gives (it sends /clock only once every reader has
acknowledged the state it dates, docs/internal_api.md "Time"). A node that processes states more
slowly than they come does see ``now()`` ahead of the states it has *processed*: rclpy's time
source keeps only the newest /clock (depth 1).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
import time

import pytest

from transmission_sim.bag import BagReader
from transmission_sim.launcher import stepping_started

from .test_run import ROOT, SCENARIO

pytestmark = [pytest.mark.ros, pytest.mark.slow]

OBSERVER = textwrap.dedent('''
    import json, struct, sys, time
    import rclpy
    from rclpy.parameter import Parameter
    from rclpy.qos import QoSProfile, ReliabilityPolicy, HistoryPolicy
    from rosgraph_msgs.msg import Clock
    from transmission_sim_msgs.msg import DrivelineState

    rclpy.init()
    node = rclpy.create_node("ts_sim_time_observer")
    qos = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=10000, reliability=ReliabilityPolicy.RELIABLE)
    seen = {"newest_state_ns": -1, "states": 0, "clocks": 0, "checks": 0, "ahead": [], "max_now_ns": 0, "max_clock_ns": 0}

    def drain():  # take every state that has reached this node before judging the clock
        with state_sub.handle:
            while (info := state_sub.handle.take_message(state_sub.msg_type, True)) is not None:
                on_state(info[0], judge=False)

    def check(where):
        drain()
        if seen["states"] == 0:
            return
        now = node.get_clock().now().nanoseconds
        seen["checks"] += 1
        seen["max_now_ns"] = max(seen["max_now_ns"], now)
        if now > 0 and now > seen["newest_state_ns"]:
            seen["ahead"].append([where, now, seen["newest_state_ns"]])

    def on_state(data, judge=True):  # raw CDR: the stamp is all it needs (CDR header 4 bytes, then sec, nanosec)
        sec, nanosec = struct.unpack_from("<iI", data, 4)
        seen["states"] += 1
        seen["newest_state_ns"] = max(seen["newest_state_ns"], sec * 10**9 + nanosec)
        if judge:
            check("state")

    def on_clock(msg):
        seen["clocks"] += 1
        value = msg.clock.sec * 10**9 + msg.clock.nanosec
        seen["max_clock_ns"] = max(seen["max_clock_ns"], value)
        if seen["states"] == 0:  # joined between a state and its /clock: that state is not ours to have
            return
        check("clock")
        if value > seen["newest_state_ns"]:
            seen["ahead"].append(["clock message", value, seen["newest_state_ns"]])

    state_sub = node.create_subscription(DrivelineState, "/driveline/state", on_state, qos, raw=True)
    node.create_subscription(Clock, "/clock", on_clock, qos)
    # use_sim_time after the data subscription: rclpy serves ready subscriptions in creation order,
    # so a state that has arrived is taken before a later /clock (docs/internal_api.md, "Time")
    node.set_parameters([Parameter("use_sim_time", value=True)])
    print("observer up", flush=True)
    deadline = time.monotonic() + float(sys.argv[1])
    last = None  # ends by itself 2 s after the last message (a signal would end rclpy first)
    while time.monotonic() < deadline and (last is None or time.monotonic() - last < 2.0):
        before = seen["states"] + seen["clocks"]
        rclpy.spin_once(node, timeout_sec=0.05)
        if seen["states"] + seen["clocks"] != before:
            last = time.monotonic()
    seen["ahead"] = seen["ahead"][:5]
    print(json.dumps(seen), flush=True)
''')


def test_sim_time_never_runs_ahead_of_the_newest_state(tmp_path):
    out = tmp_path / "bag"
    observer = subprocess.Popen([sys.executable, "-c", OBSERVER, "45"], stdout=subprocess.PIPE, text=True,
                                env=dict(os.environ), cwd=ROOT)
    try:
        assert observer.stdout.readline().strip() == "observer up"
        run = subprocess.run([sys.executable, "-m", "transmission_sim.cli", "run", str(SCENARIO), "--out", str(out),
                              "--duration", "3", "--quiet",
                              "--realtime", "--set", "run.exchange_step_s=0.004", "--force"], capture_output=True, text=True, timeout=300, cwd=ROOT)
        assert run.returncode == 0, run.stderr
        report = json.loads(observer.communicate(timeout=60)[0].strip().splitlines()[-1])
    finally:
        if observer.poll() is None:
            observer.kill()
    # it followed the run (750 steps; DDS discovery of the late joiner takes some of the first ones)
    assert report["states"] > 300 and report["clocks"] > 300, report
    assert report["ahead"] == [], report  # now() never exceeded the newest state stamp it had
    with BagReader(out) as r:
        clocks = [t for _, t, _ in r.messages(["/clock"])]
        states = {t: m for _, t, m in r.messages(["/driveline/state"])}
    assert report["max_clock_ns"] == max(states) == 3_000_000_000  # the clock ends at the last state: t_end
    assert 0 < report["max_now_ns"] <= 3_000_000_000
    assert set(clocks) == set(states)  # every /clock is the stamp of a state
    assert all(t == round(m.time_s * 1e9) for t, m in states.items())  # stamp = the time of the values
