"""Live inspection against a running simulation: topics, echo, hz, diag, and the Foxglove bridge.

One ROS run of the default scenario runs in the background for the whole module (the session's
ROS_DOMAIN_ID, loopback discovery: tests/conftest.py). The inspectors join once the
integrator has done its first step, so that there is traffic to see. The run gets 60 s
of sim time so it is still stepping when the last test ends; it is stopped with SIGINT.
"""

import asyncio
import json
import os
import signal
import struct
import subprocess
import sys
import time
from pathlib import Path

import pytest

from transmission_sim.bag import TOPICS, message_definition, typestore
from transmission_sim.launcher import stepping_started

pytestmark = [pytest.mark.ros, pytest.mark.slow]

ROOT = Path(__file__).resolve().parents[2]
SCENARIO = ROOT / "config" / "scenarios" / "mt_rattle_3rd_overdrive.yaml"


def _cli(*args, timeout=60):
    return subprocess.run([sys.executable, "-m", "transmission_sim.cli", *args], capture_output=True,
                          text=True, timeout=timeout, cwd=ROOT)


@pytest.fixture(scope="module")
def live_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("live") / "run"
    log = open(out.with_name("run.out"), "wb")
    # lockstep runs as fast as the machine goes: 60 s of sim took 38 s on a Zen 4 EPYC, less than
    # these tests take (85 s), and the later ones found no topics. 600 s outlasts them on any of
    # these machines; the teardown interrupts it (the bag keeps what was recorded).
    proc = subprocess.Popen([sys.executable, "-m", "transmission_sim.cli", "run", str(SCENARIO),
                             "--out", str(out), "--duration", "600"],
                            stdout=log, stderr=subprocess.STDOUT, cwd=ROOT, env=dict(os.environ))
    integrator_log = out.with_name(out.name + ".logs") / "driveline_integrator.log"
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and proc.poll() is None:
        if stepping_started(integrator_log):
            break
        time.sleep(0.2)
    else:
        proc.kill()
        proc.wait()
        pytest.fail(f"the run did not start stepping: {out.with_name('run.out').read_text()}")
    yield out
    if proc.poll() is None:
        proc.send_signal(signal.SIGINT)
    try:
        rc = proc.wait(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
        log.close()
    assert rc in (0, 130), out.with_name("run.out").read_text()
    assert (out / "metadata.yaml").exists()  # the bag keeps what was recorded


def test_topics(live_run):
    # one call, no retry: it waits until the graph has settled, so every topic of the run is there
    # with its publisher and both subscribers, and no warning that the list may be incomplete
    from transmission_sim.model import load_scenario
    from transmission_sim.simulate import run_topics

    r = _cli("topics", "--json", "--duration", "1.0")
    assert r.returncode == 0, r.stderr
    assert "may be incomplete" not in r.stderr
    rows = {row["topic"]: row for row in map(json.loads, r.stdout.splitlines())}
    assert set(run_topics(load_scenario(SCENARIO))) <= set(rows)
    state = rows["/driveline/state"]
    # every endpoint of a known participant can take longer to be matched on a loaded machine
    # (CI: the recorder's subscription 1 s after its participant): ask again for the counts, bounded
    for _ in range(5):
        if state.get("publishers") == 1 and state.get("subscribers", 0) >= 2:
            break
        r = _cli("topics", "--json", "--duration", "1.0")
        assert r.returncode == 0, r.stderr
        rows = {row["topic"]: row for row in map(json.loads, r.stdout.splitlines())}
        state = rows.get("/driveline/state", {})
    assert state["type"] == "transmission_sim_msgs/msg/DrivelineState"
    assert state["publishers"] == 1 and state["subscribers"] >= 2  # housing estimator, recorder
    assert state["rate_hz"] > 0
    assert rows["/clock"]["type"] == "rosgraph_msgs/msg/Clock" and rows["/clock"]["rate_hz"] > 0
    assert "/rosout" not in rows
    text = _cli("topics", "--duration", "0")
    assert text.returncode == 0 and text.stdout.splitlines()[0].split() == ["topic", "type", "pubs", "subs", "rate", "(Hz)"]


def test_echo_field_once(live_run):
    r = _cli("echo", "/driveline/state", "--field", "step", "--once")
    assert r.returncode == 0, r.stderr
    assert int(r.stdout.strip()) >= 0


def test_echo_message_and_nested_field(live_run):
    r = _cli("echo", "/driveline/state", "--once")
    assert r.returncode == 0, r.stderr
    assert "body_names: [flywheel, hub, input, counter, output, unloaded]" in r.stdout
    assert "mesh_force_n: [" in r.stdout and "# 60 values" in r.stdout
    r = _cli("echo", "/driveline/state", "--field", "header.stamp.nanosec", "--count", "2")
    assert r.returncode == 0, r.stderr
    values = r.stdout.split("---")
    assert len(values) == 2 and all(int(v) % 1_000_000 == 0 for v in values)  # on the 1 ms grid


def test_hz_clock(live_run):
    r = _cli("hz", "/clock", "--duration", "2", "--json", "--reliable")  # best effort may drop in /clock bursts
    assert r.returncode == 0, r.stderr
    stats = json.loads(r.stdout)
    assert 50.0 < stats["rate_hz"] < 20_000.0, stats  # lockstep: machine-paced, about 1 kHz here
    assert stats["sim_rate_hz"] == pytest.approx(1000.0)  # stamps 1 ms apart
    assert 0.0 <= stats["min_s"] <= stats["max_s"] and stats["std_s"] >= 0.0
    assert stats["real_time_factor"] > 0.0


def test_diag_once(live_run):
    r = _cli("diag", "--once")
    assert r.returncode == 0, r.stderr
    assert "driveline_integrator: OK lockstep" in r.stdout
    assert any(line.split()[:1] == ["steps"] for line in r.stdout.splitlines())


def test_unknown_topic_and_field(live_run):
    r = _cli("echo", "/no/such/topic", "--once", "--discovery-timeout", "1")
    assert r.returncode == 2
    assert r.stderr.strip().count("\n") == 0 and "/no/such/topic" in r.stderr and "not found" in r.stderr
    r = _cli("echo", "/driveline/state", "--field", "spead_rad_s", "--once")
    assert r.returncode == 2 and "spead_rad_s" in r.stderr and "/driveline/state" in r.stderr


async def _foxglove_client(port):
    import websockets

    async with websockets.connect(f"ws://127.0.0.1:{port}",
                                  subprotocols=["foxglove.sdk.v1", "foxglove.websocket.v1"]) as ws:
        subprotocol = ws.subprotocol
        info = json.loads(await asyncio.wait_for(ws.recv(), 10))
        channels = {}
        while len(channels) < len(TOPICS):
            msg = json.loads(await asyncio.wait_for(ws.recv(), 10))
            if msg["op"] == "advertise":
                channels.update({c["topic"]: c for c in msg["channels"]})
        await ws.send(json.dumps({"op": "subscribe",
                                  "subscriptions": [{"id": 7, "channelId": channels["/driveline/state"]["id"]}]}))
        while True:
            frame = await asyncio.wait_for(ws.recv(), 20)
            if isinstance(frame, bytes) and frame[0] == 0x01:  # MessageData
                return subprotocol, info, channels, frame


def test_foxglove_bridge(live_run):
    bridge = subprocess.Popen([sys.executable, "-m", "transmission_sim.inspect.foxglove_bridge", "--port", "0"],
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, cwd=ROOT)
    try:
        first = bridge.stdout.readline()
        assert first.startswith("foxglove bridge: ws://127.0.0.1:"), first
        port = int(first.split("ws://127.0.0.1:")[1].split()[0])
        subprotocol, info, channels, frame = asyncio.run(_foxglove_client(port))
    finally:
        bridge.send_signal(signal.SIGINT)
        rest, _ = bridge.communicate(timeout=30)
    assert bridge.returncode == 0, rest
    assert subprotocol == "foxglove.sdk.v1"  # foxglove-sdk 0.30: the v1 protocol under its new name
    assert info["op"] == "serverInfo"
    assert set(channels) == set(TOPICS)
    for topic, msgtype in TOPICS.items():
        c = channels[topic]
        assert (c["encoding"], c["schemaName"], c["schemaEncoding"]) == ("cdr", msgtype, "ros2msg")
        assert c["schema"] == message_definition(msgtype)
    assert "float64[] speed_rad_s" in channels["/driveline/state"]["schema"]
    assert "MSG: std_msgs/Header\n" in channels["/driveline/state"]["schema"]
    op, sub_id, log_time = struct.unpack_from("<BIQ", frame, 0)
    assert sub_id == 7
    msg = typestore().deserialize_cdr(frame[13:], "transmission_sim_msgs/msg/DrivelineState")
    assert log_time == (msg.step + 1) * 1_000_000  # log time = sim-time stamp: the end of the step
    assert list(msg.body_names)[0] == "flywheel"


async def _first_frame_per_channel(port, want, timeout_s=30.0):
    """Subscribe to every advertised channel; the advertised channels and, per topic in ``want``,
    the first MessageData frame's (log time, CDR payload)."""
    import websockets

    async with websockets.connect(f"ws://127.0.0.1:{port}",
                                  subprotocols=["foxglove.sdk.v1", "foxglove.websocket.v1"]) as ws:
        channels, frames, by_sub = {}, {}, {}
        deadline = time.monotonic() + timeout_s
        while set(frames) < want and time.monotonic() < deadline:
            msg = await asyncio.wait_for(ws.recv(), timeout_s)
            if isinstance(msg, bytes):
                if msg[0] == 0x01:  # MessageData: op, subscription id, log time, payload
                    _, sub_id, log_time = struct.unpack_from("<BIQ", msg, 0)
                    frames.setdefault(by_sub[sub_id], (log_time, msg[13:]))
                continue
            data = json.loads(msg)
            if data["op"] == "advertise":
                new = [c for c in data["channels"] if c["topic"] not in channels]
                channels.update({c["topic"]: c for c in new})
                by_sub.update({100 + c["id"]: c["topic"] for c in new})
                await ws.send(json.dumps({"op": "subscribe",
                                          "subscriptions": [{"id": 100 + c["id"], "channelId": c["id"]} for c in new]}))
        return channels, frames


def test_foxglove_decoders_read_the_bridge_as_mcap_ros2_does(live_run, foxglove_decoder, tmp_path):
    """Foxglove's own decoders, given the schemas the bridge advertises, decode a frame of every
    topic the run publishes to the values mcap_ros2 decodes from the same schema and bytes."""
    import base64

    from foxglove_decoders import assert_same, foxglove_decode, from_foxglove, plain
    from mcap.records import Schema
    from mcap_ros2.decoder import DecoderFactory

    from transmission_sim.model import load_scenario
    from transmission_sim.simulate import run_topics

    want = set(run_topics(load_scenario(SCENARIO)))
    bridge = subprocess.Popen([sys.executable, "-m", "transmission_sim.inspect.foxglove_bridge", "--port", "0"],
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, cwd=ROOT)
    try:
        first = bridge.stdout.readline()
        port = int(first.split("ws://127.0.0.1:")[1].split()[0])
        channels, frames = asyncio.run(_first_frame_per_channel(port, want))
    finally:
        bridge.send_signal(signal.SIGINT)
        bridge.communicate(timeout=30)
    assert set(frames) == want
    request = {"channels": {t: {"schemaName": channels[t]["schemaName"], "schema": channels[t]["schema"]}
                            for t in frames},
               "frames": [{"topic": t, "log_time_ns": lt, "cdr_base64": base64.b64encode(cdr).decode()}
                          for t, (lt, cdr) in sorted(frames.items())]}
    (tmp_path / "frames.json").write_text(json.dumps(request))
    decoded = foxglove_decode(foxglove_decoder, "frames", tmp_path / "frames.json")
    factory = DecoderFactory()  # caches a decoder per schema id: the channel ids are unique
    assert [d["topic"] for d in decoded] == sorted(frames)
    for d in decoded:
        c = channels[d["topic"]]
        decode = factory.decoder_for("cdr", Schema(id=c["id"], name=c["schemaName"], encoding="ros2msg",
                                                   data=c["schema"].encode()))
        assert_same(from_foxglove(d["value"]), plain(decode(frames[d["topic"]][1])), d["topic"])


def test_topics_says_when_the_graph_is_still_changing(tmp_path):
    """A node that keeps adding publishers: ``topics`` cannot see a settled graph within its
    discovery timeout and says its list may be incomplete."""
    script = (
        "import time, rclpy\n"
        "from std_msgs.msg import Header\n"
        "rclpy.init()\n"
        "node = rclpy.create_node('ts_growing_graph')\n"
        "pubs = [node.create_publisher(Header, '/growing/t0', 1)]\n"
        "print('growing', flush=True)\n"
        "for i in range(1, 400):\n"
        "    pubs.append(node.create_publisher(Header, f'/growing/t{i}', 1))\n"
        "    time.sleep(0.1)\n"
    )
    from transmission_sim.nodes.dds_profile import apply_localhost_profile

    env = dict(os.environ)
    apply_localhost_profile(env)  # the transports the inspector uses (nodes/dds_profile.py)
    grower = subprocess.Popen([sys.executable, "-c", script], cwd=ROOT, stdout=subprocess.PIPE, text=True, env=env)
    try:
        assert grower.stdout.readline().strip() == "growing"  # up (rclpy imported) and adding publishers
        time.sleep(1.0)
        # under CI load (the live run's nodes busy on both cores) a fresh inspector may not have
        # discovered the grower's participant yet: ask again, bounded (the grower runs for 40 s)
        for _ in range(3):
            r = _cli("topics", "--duration", "0", "--discovery-timeout", "3")
            if r.returncode != 0 or "/growing/t" in r.stdout:
                break
    finally:
        grower.kill()
        grower.wait()
    assert r.returncode == 0, r.stderr
    assert "/growing/t" in r.stdout, r.stdout  # the growing node was discovered ...
    assert "still changing after 3 s" in r.stderr and "may be incomplete" in r.stderr, r.stderr  # ... and seen growing
