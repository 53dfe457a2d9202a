"""`run --foxglove`: the bridge starts once the stepping has started, serves the simulator topics
on 127.0.0.1 to a WebSocket client, and the run still ends normally with a complete bag."""

import asyncio
import json
import socket
import threading

import pytest
import websockets

from transmission_sim.bag import BagReader
from transmission_sim.launcher import run_nodes
from transmission_sim.model import load_scenario

from .test_run import SCENARIO

pytestmark = [pytest.mark.ros, pytest.mark.slow]


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


async def _advertised(port: int, timeout_s: float) -> list[dict]:
    deadline = asyncio.get_event_loop().time() + timeout_s
    while True:
        try:
            async with websockets.connect(f"ws://127.0.0.1:{port}",
                                          subprotocols=["foxglove.sdk.v1", "foxglove.websocket.v1"]) as ws:
                channels: list[dict] = []
                while asyncio.get_event_loop().time() < deadline:
                    msg = await asyncio.wait_for(ws.recv(), timeout=deadline - asyncio.get_event_loop().time())
                    if isinstance(msg, str) and json.loads(msg).get("op") == "advertise":
                        channels += json.loads(msg)["channels"]
                        if any(c["topic"] == "/driveline/state" for c in channels):
                            return channels
                return channels
        except (OSError, websockets.exceptions.InvalidStatus, websockets.exceptions.InvalidHandshake):
            if asyncio.get_event_loop().time() > deadline:
                return []
            await asyncio.sleep(0.3)


def test_run_with_foxglove_serves_the_topics(tmp_path):
    port = _free_port()
    overrides = {"run.duration_s": 30.0}
    scenario = load_scenario(SCENARIO, overrides=overrides)
    result = {}

    def client():
        result["channels"] = asyncio.run(_advertised(port, 60.0))

    th = threading.Thread(target=client)
    th.start()
    summary = run_nodes(SCENARIO, scenario, overrides, tmp_path / "bag", foxglove_port=port)
    th.join(timeout=90)
    channels = {c["topic"]: c for c in result.get("channels", [])}
    assert "/driveline/state" in channels, result
    state = channels["/driveline/state"]
    assert state["encoding"] == "cdr" and state["schemaEncoding"] == "ros2msg"
    assert "float64[] mesh_force_n" in state["schema"]
    assert summary.steps == 30000
    with BagReader(tmp_path / "bag") as reader:
        assert reader.count("/driveline/state") == 30000
    assert (tmp_path / "bag" / "logs" / "foxglove_bridge.log").exists()
