"""Joining the ROS graph as an inspector: domain, discovery wait, message types, QoS.

An inspector is one rclpy node (``ts_inspect_<pid>``) on ``$ROS_DOMAIN_ID`` (or ``domain_id``),
with ``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST`` unless the caller set it. It is driven by an
``EventsExecutor`` with ``spin_once(timeout_sec=...)`` (rclpy 7.1.6).

QoS (see ``transmission_sim/nodes/qos.py``): the simulator publishes RELIABLE, VOLATILE, keep last
10000 on the step topics and keep last 100 on ``/diagnostics``. An inspector subscribes
BEST_EFFORT by default, VOLATILE, keep last ``depth``: a RELIABLE writer matches a BEST_EFFORT
reader, and a best-effort reader never asks the simulator for retransmissions, so a slow
inspector cannot load the lockstep chain. ``reliable=True`` asks for every sample instead.

The simulator's start-up check names its peers (graph node name and DDS match), so an inspector
may join at any time without being taken for the recorder (docs/live_inspection.md).
"""

from __future__ import annotations

import importlib
import os
import time
from collections.abc import Callable
from typing import Any

from transmission_sim.inspect.errors import InspectError
from transmission_sim.nodes.dds_profile import apply_localhost_profile

__all__ = ["DISCOVERY_TIMEOUT_S", "HIDDEN_TOPICS", "GraphSession", "import_message", "inspector_qos"]

DISCOVERY_TIMEOUT_S = 5.0
"""How long a command waits for a topic to appear in the graph, or for the graph to settle,
before giving up (s)."""

GRAPH_SETTLE_S = 1.0
"""The graph counts as completely discovered once it has not changed for this long (s): Fast
DDS announces a new participant five times 0.1 s apart, then every 3 s, so a participant missed
in the first burst shows up within about a second on a loaded machine."""

HIDDEN_TOPICS = ("/parameter_events", "/rosout")
"""Topics every rclpy node creates; ``topics`` hides them unless ``--all``."""


def import_message(msgtype: str, topic: str = "") -> type:
    """The rclpy message class of ``pkg/msg/Type`` (importlib of ``pkg.msg``).

    Raises:
        InspectError: Malformed name, or the package / type is not importable; names the topic.
    """
    where = f"topic {topic}: " if topic else ""
    parts = msgtype.split("/")
    if len(parts) == 2:
        parts = [parts[0], "msg", parts[1]]
    if len(parts) != 3 or not all(parts):
        raise InspectError(f"{where}message type {msgtype!r} is not of the form pkg/msg/Type")
    pkg, kind, name = parts
    try:
        module = importlib.import_module(f"{pkg}.{kind}")
    except ImportError as err:
        raise InspectError(
            f"{where}message type {msgtype} is unknown here: cannot import {pkg}.{kind} ({err}); "
            f"build and source the package that defines it (tools/ros_env.sh does it for transmission_sim_msgs)"
        ) from err
    cls = getattr(module, name, None)
    if not isinstance(cls, type):
        raise InspectError(f"{where}message type {msgtype} is unknown here: {pkg}.{kind} has no {name}")
    return cls


def inspector_qos(depth: int = 1000, reliable: bool = False) -> Any:
    """QoS of an inspector subscription (see the module docstring)."""
    from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

    return QoSProfile(
        history=HistoryPolicy.KEEP_LAST,
        depth=int(depth),
        reliability=ReliabilityPolicy.RELIABLE if reliable else ReliabilityPolicy.BEST_EFFORT,
        durability=DurabilityPolicy.VOLATILE,
    )


class GraphSession:
    """One inspector node on the graph; a context manager.

    Usage::

        with GraphSession() as g:
            msgtype = g.wait_for_topic("/driveline/state")   # after discovery
            cls = import_message(msgtype, "/driveline/state")
            g.node.create_subscription(cls, "/driveline/state", callback, inspector_qos())
            g.spin_for(1.0)
    """

    def __init__(self, domain_id: int | None = None, name: str | None = None) -> None:
        self.domain_id = domain_id
        self.name = name or f"ts_inspect_{os.getpid()}"
        self.node: Any = None
        self._executor: Any = None
        self._context: Any = None

    def __enter__(self) -> GraphSession:
        os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
        apply_localhost_profile(os.environ)  # DDS receive sockets on 127.0.0.1 (nodes/dds_profile.py)
        if self.domain_id is not None:
            if not 0 <= self.domain_id <= 232:
                raise InspectError(f"--domain-id {self.domain_id}: must be 0..232")
            os.environ["ROS_DOMAIN_ID"] = str(self.domain_id)
        try:
            import rclpy
            from rclpy.context import Context
            from rclpy.experimental import EventsExecutor
            from rclpy.signals import SignalHandlerOptions
        except ImportError as err:
            raise InspectError(f"rclpy is not importable ({err}); run through tools/ros_env.sh") from err
        self._context = Context()
        rclpy.init(context=self._context, domain_id=self.domain_id,
                   signal_handler_options=SignalHandlerOptions.NO)
        try:
            self.node = rclpy.create_node(self.name, context=self._context,
                                          start_parameter_services=False)
            self._executor = EventsExecutor(context=self._context)
            self._executor.add_node(self.node)
        except Exception:
            self.__exit__(None, None, None)
            raise
        return self

    def __exit__(self, *exc: object) -> None:
        import rclpy

        if self._executor is not None:
            self._executor.shutdown(timeout_sec=1.0)
            self._executor = None
        if self.node is not None:
            self.node.destroy_node()
            self.node = None
        if self._context is not None:
            rclpy.try_shutdown(context=self._context)
            self._context = None

    @property
    def domain(self) -> str:
        return os.environ.get("ROS_DOMAIN_ID", "0")

    # -- spinning ---------------------------------------------------------------------------

    def spin_once(self, timeout_s: float = 0.05) -> None:
        self._executor.spin_once(timeout_sec=timeout_s)

    def spin_for(self, seconds: float, poll_s: float = 0.05) -> None:
        """Spin for ``seconds`` of wall time."""
        self.spin_until(lambda: False, seconds, poll_s)

    def spin_until(self, done: Callable[[], bool], timeout_s: float | None, poll_s: float = 0.05) -> bool:
        """Spin until ``done()`` (True) or ``timeout_s`` (False; None = no limit)."""
        deadline = None if timeout_s is None else time.monotonic() + timeout_s
        while not done():
            if deadline is not None:
                remaining = deadline - time.monotonic()
                if remaining <= 0:
                    return False
                self.spin_once(min(poll_s, remaining))
            else:
                self.spin_once(poll_s)
        return True

    # -- graph ------------------------------------------------------------------------------

    def topic_types(self) -> dict[str, list[str]]:
        """``{topic: [types]}`` as currently discovered."""
        return {name: list(types) for name, types in self.node.get_topic_names_and_types()}

    def graph_signature(self) -> tuple[Any, ...]:
        """What discovery has found so far: every node, topic with its types, and endpoint count.
        Discovery is done when this stops changing."""
        types = self.topic_types()
        counts = tuple((t, self.node.count_publishers(t), self.node.count_subscribers(t)) for t in sorted(types))
        nodes = tuple(sorted(self.node.get_node_names_and_namespaces()))
        return tuple(sorted((t, tuple(v)) for t, v in types.items())), counts, nodes

    def wait_for_topics(self, timeout_s: float = DISCOVERY_TIMEOUT_S,
                        settle_s: float = GRAPH_SETTLE_S) -> tuple[dict[str, list[str]], bool]:
        """Discover for up to ``timeout_s``: return once a non-hidden topic has been seen and the
        graph (nodes, topics, endpoint counts: :meth:`graph_signature`) has not changed for
        ``settle_s``. Returns the topics and whether the graph was stable (False: the timeout ended
        while it was still changing, or with no topic: the list may be incomplete)."""
        start = time.monotonic()
        deadline = start + timeout_s
        seen = self.graph_signature()
        last_change = start
        while time.monotonic() < deadline:
            self.spin_once(0.05)
            now = self.graph_signature()
            if now != seen:
                seen, last_change = now, time.monotonic()
            visible = [t for t, _ in seen[0] if t not in HIDDEN_TOPICS]
            if visible and time.monotonic() - last_change >= settle_s:
                return self.topic_types(), True
        return self.topic_types(), False

    def wait_for_topic(self, topic: str, timeout_s: float = DISCOVERY_TIMEOUT_S) -> str:
        """Wait until ``topic`` is in the graph; return its message type name.

        Raises:
            InspectError: Not discovered within ``timeout_s`` (names the topic, the domain and
                what was seen).
        """
        if not topic.startswith("/"):
            topic = "/" + topic
        found: list[str] = []

        def present() -> bool:
            nonlocal found
            found = self.topic_types().get(topic, [])
            return bool(found)

        if not self.spin_until(present, timeout_s, poll_s=0.05):
            seen = sorted(t for t in self.topic_types() if t not in HIDDEN_TOPICS)
            raise InspectError(
                f"topic {topic}: not found on ROS_DOMAIN_ID {self.domain} after {timeout_s:g} s of discovery "
                f"(topics seen: {', '.join(seen) if seen else 'none'})")
        return found[0]

    def endpoint_counts(self, topic: str) -> tuple[int, int]:
        """(publishers, subscriptions) on ``topic``, not counting this inspector's own."""
        def others(infos: list[Any]) -> int:
            return sum(1 for i in infos if not (i.node_name == self.name and i.node_namespace in ("/", "")))
        return (others(self.node.get_publishers_info_by_topic(topic)),
                others(self.node.get_subscriptions_info_by_topic(topic)))
