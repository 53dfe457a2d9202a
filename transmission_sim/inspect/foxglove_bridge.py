"""foxglove_bridge: the simulator topics, raw, -> a foxglove-sdk WebSocket server on 127.0.0.1.

Ports
    inputs   the simulator topics (``transmission_sim.bag.TOPICS``, or ``--topic``), subscribed raw
             (serialized CDR, no deserialization), BEST_EFFORT (``--reliable`` for RELIABLE)
    output   one Foxglove channel per topic on a WebSocket server (protocol
             ``foxglove.websocket.v1``) bound to ``--host`` (default 127.0.0.1), ``--port``
             (default 8765; 0 = any free port, printed at start): message encoding ``cdr``, schema
             = the ros2msg text with dependencies (``transmission_sim.bag.message_definition``,
             the text the bags embed), schema encoding ``ros2msg``, schema name ``pkg/msg/Type``.

Each message is forwarded as received (CDR with its encapsulation header, as in the MCAP bags),
with log time = its sim-time stamp (``--time sim``, default: the header stamp, ``/clock``'s clock),
so live panels and recorded bags line up; ``--time wall`` uses the wall clock instead.

Every channel is advertised at start, before any data, so a client sees all of them at once.
ROS subscriptions are lazy: a topic is subscribed only while at least one Foxglove client
subscribes to its channel (``--eager`` subscribes to everything from the start), so an idle
bridge costs the simulation nothing.

Run::

    python -m transmission_sim.inspect.foxglove_bridge [--port 8765] [--topic /driveline/state ...]
    transmission-sim foxglove [--port 8765]

then open Foxglove -> "Open connection" -> Foxglove WebSocket -> ``ws://127.0.0.1:8765``. SIGINT /
SIGTERM stop it (exit 0). Bad input (unknown topic, port in use) exits 2 with one line.
"""

from __future__ import annotations

import argparse
import os
import sys
import threading
import time
from collections import Counter
from typing import Any

from transmission_sim.inspect.errors import InspectError
from transmission_sim.nodes.dds_profile import apply_localhost_profile
from transmission_sim.inspect.stats import cdr_stamp_ns

__all__ = ["DEFAULT_PORT", "FoxgloveBridge", "add_arguments", "main", "run_bridge"]

DEFAULT_PORT = 8765
NODE_NAME = "ts_foxglove_bridge"


class _Demand:
    """foxglove ServerListener: how many client subscriptions each topic has (server thread)."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._count: Counter[str] = Counter()

    def on_subscribe(self, client: Any, channel: Any) -> None:
        with self._lock:
            self._count[channel.topic] += 1

    def on_unsubscribe(self, client: Any, channel: Any) -> None:
        with self._lock:
            self._count[channel.topic] = max(0, self._count[channel.topic] - 1)

    def wanted(self) -> set[str]:
        with self._lock:
            return {t for t, n in self._count.items() if n > 0}


def _make_channels(topics: dict[str, str]) -> dict[str, Any]:
    """One foxglove Channel per topic (encoding cdr, schema ros2msg with dependencies)."""
    import foxglove

    from transmission_sim.bag import BagError, message_definition

    channels = {}
    for topic, msgtype in topics.items():
        try:
            text = message_definition(msgtype)
        except BagError as err:
            raise InspectError(f"topic {topic}: {err}") from err
        channels[topic] = foxglove.Channel(
            topic, message_encoding="cdr",
            schema=foxglove.Schema(name=msgtype, encoding="ros2msg", data=text.encode("utf-8")))
    return channels


class FoxgloveBridge:
    """The ROS side: raw subscriptions that log into the foxglove channels.

    Built as a plain class around an rclpy node so that the server, the channels and the
    subscriptions are created in one place and torn down in reverse order.
    """

    def __init__(self, node: Any, topics: dict[str, str], channels: dict[str, Any], demand: _Demand | None,
                 qos: Any, time_mode: str) -> None:
        from transmission_sim.inspect.graph import import_message

        self.node = node
        self.topics = topics
        self.channels = channels
        self.demand = demand  # None = eager
        self.qos = qos
        self.time_mode = time_mode
        self.forwarded = 0
        self._classes = {t: import_message(m, t) for t, m in topics.items()}
        self._stamped = {t: list(c.get_fields_and_field_types().values())[:1] in (["std_msgs/Header"],
                                                                                 ["builtin_interfaces/Time"])
                         for t, c in self._classes.items()}
        self._last_stamp = 0
        self.subs: dict[str, Any] = {}
        self.sync()

    def _callback(self, topic: str) -> Any:
        channel = self.channels[topic]
        stamped = self._stamped[topic]
        sim = self.time_mode == "sim"

        def on_raw(data: bytes) -> None:
            if sim:
                stamp = cdr_stamp_ns(data) if stamped else None
                if stamp is None:
                    stamp = self._last_stamp
                self._last_stamp = max(self._last_stamp, stamp)
            else:
                stamp = time.time_ns()
            channel.log(data, log_time=stamp)
            self.forwarded += 1
        return on_raw

    def sync(self) -> None:
        """Subscribe the topics some client wants (all when eager); drop the others."""
        wanted = set(self.topics) if self.demand is None else self.demand.wanted() & set(self.topics)
        for topic in sorted(set(self.subs) - wanted):
            self.node.destroy_subscription(self.subs.pop(topic))
        for topic in sorted(wanted - set(self.subs)):
            self.subs[topic] = self.node.create_subscription(
                self._classes[topic], topic, self._callback(topic), self.qos, raw=True)


def add_arguments(p: argparse.ArgumentParser) -> None:
    """Options of the bridge (shared by ``python -m`` and ``transmission-sim foxglove``)."""
    p.add_argument("--port", type=int, default=DEFAULT_PORT,
                   help=f"WebSocket port (default {DEFAULT_PORT}; 0 = any free port, printed at start)")
    p.add_argument("--host", default="127.0.0.1",
                   help="address to bind (default 127.0.0.1; anything else exposes the simulation)")
    p.add_argument("--topic", action="append", metavar="TOPIC",
                   help="forward only this simulator topic (repeatable; default: all of them)")
    p.add_argument("--time", choices=("sim", "wall"), default="sim",
                   help="log time of forwarded messages: sim-time stamp (default) or wall clock")
    p.add_argument("--eager", action="store_true",
                   help="subscribe every topic from the start (default: only while a client watches it)")
    p.add_argument("--reliable", action="store_true", help="subscribe RELIABLE instead of BEST_EFFORT")
    p.add_argument("--domain-id", type=int, default=None, metavar="N", help="ROS_DOMAIN_ID to join (default: $ROS_DOMAIN_ID)")


def _select_topics(requested: list[str] | None) -> dict[str, str]:
    from transmission_sim.bag import TOPICS

    if not requested:
        return dict(TOPICS)
    out = {}
    for topic in requested:
        t = topic if topic.startswith("/") else "/" + topic
        if t not in TOPICS:
            raise InspectError(f"--topic {topic}: not a simulator topic (topics: {', '.join(TOPICS)})")
        out[t] = TOPICS[t]
    return out


def run_bridge(args: argparse.Namespace) -> int:
    """Start the server and the node, forward until SIGINT / SIGTERM; return the exit code."""
    import foxglove

    from transmission_sim.inspect.graph import inspector_qos
    from transmission_sim.nodes.runtime import run_node, spin_batched

    if not 0 <= args.port <= 65535:
        raise InspectError(f"--port {args.port}: not a TCP port")
    topics = _select_topics(args.topic)
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    apply_localhost_profile(os.environ)  # DDS receive sockets on 127.0.0.1 (nodes/dds_profile.py)
    if args.domain_id is not None:
        if not 0 <= args.domain_id <= 232:
            raise InspectError(f"--domain-id {args.domain_id}: must be 0..232")
        os.environ["ROS_DOMAIN_ID"] = str(args.domain_id)
    channels = _make_channels(topics)
    demand = None if args.eager else _Demand()
    try:
        server = foxglove.start_server(name="transmission_sim", host=args.host, port=args.port,
                                       server_listener=demand)
    except RuntimeError as err:
        raise InspectError(f"--host {args.host} --port {args.port}: cannot start the WebSocket server: {err}") from err
    print(f"foxglove bridge: ws://{args.host}:{server.port} ({len(channels)} channels, "
          f"ROS_DOMAIN_ID {os.environ.get('ROS_DOMAIN_ID', '0')}, "
          f"{'eager' if args.eager else 'lazy'} subscriptions)", flush=True)
    holder: dict[str, FoxgloveBridge] = {}

    def make_node(stop: Any) -> Any:
        from rclpy.node import Node

        node = Node(NODE_NAME, start_parameter_services=False)
        holder["bridge"] = FoxgloveBridge(node, topics, channels, demand,
                                          inspector_qos(depth=1000, reliable=args.reliable), args.time)
        return node

    def loop(node: Any, executor: Any, stop: Any) -> None:
        bridge = holder["bridge"]
        spin_batched(executor, stop, lambda: bridge.forwarded, pause_s=0.005, after=bridge.sync)

    try:
        code = run_node(make_node, loop, "foxglove_bridge", [])
    finally:
        server.stop()
        for channel in channels.values():
            channel.close()
    bridge = holder.get("bridge")
    print(f"foxglove bridge: stopped, {bridge.forwarded if bridge else 0} messages forwarded", flush=True)
    return code


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m transmission_sim.inspect.foxglove_bridge",
                                     description=__doc__.splitlines()[0])
    add_arguments(parser)
    args = parser.parse_args(argv)
    try:
        return run_bridge(args)
    except InspectError as err:
        print(f"foxglove_bridge: error: {err}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
