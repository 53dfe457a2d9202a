"""Process plumbing shared by the nodes: rclpy start-up, signals, spinning, exit codes.

Every node runs the same way: ``rclpy.init`` without rclpy's own signal handlers, SIGINT and
SIGTERM set a stop flag, the node's loop drives an ``EventsExecutor`` with
``spin_once(timeout_sec=...)`` (rclpy 7.1.6: ``spin()`` busy-loops and ignores signals), and on
the way out the node is destroyed and ``rclpy.try_shutdown()`` is called. Configuration errors
exit with code 2, a lockstep timeout with 3, any other failure with 1.
"""

from __future__ import annotations

import json
import os
import signal
import sys
import threading
import time
import traceback
from collections.abc import Callable
from typing import Any

import rclpy
from rclpy.exceptions import InvalidParameterTypeException
from rclpy.duration import Duration
from rclpy.experimental import EventsExecutor
from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy_impl
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions

from transmission_sim.model import ModelError, load_scenario
from transmission_sim.nodes.dds_profile import apply_localhost_profile

EXIT_OK = 0
EXIT_FAILURE = 1
EXIT_BAD_INPUT = 2
EXIT_TIMEOUT = 3


class LockstepTimeout(RuntimeError):
    """An input topic stayed silent longer than the lockstep timeout."""


class StopFlag:
    """Set by SIGINT / SIGTERM; the node loops poll it between ``spin_once`` calls."""

    def __init__(self) -> None:
        self._event = threading.Event()
        self.signal_name = ""

    def install(self) -> None:
        for sig in (signal.SIGINT, signal.SIGTERM):
            signal.signal(sig, self._handler)

    def _handler(self, signum: int, _frame: Any) -> None:
        self.signal_name = signal.Signals(signum).name
        self._event.set()

    @property
    def is_set(self) -> bool:
        return self._event.is_set()


def _string_parameter(node: Node, name: str, default: str) -> str:
    """Declare the string parameter ``name``; a value of another type is a ModelError naming it."""
    try:
        return str(node.declare_parameter(name, default).value)
    except InvalidParameterTypeException as err:
        raise ModelError("ros parameters", name, f"must be a string: {err}") from err


def load_node_scenario(node: Node) -> Any:
    """Declare and read the ``scenario`` and ``overrides`` parameters; return the Scenario."""
    path = _string_parameter(node, "scenario", "")
    overrides_text = _string_parameter(node, "overrides", "{}")
    if not path:
        raise ModelError("ros parameters", "scenario", "no scenario file given (-p scenario:=FILE.yaml)")
    try:
        overrides = json.loads(overrides_text)
    except json.JSONDecodeError as err:
        raise ModelError(path, "overrides (ros parameter)", f"not a JSON object: {err}") from err
    if not isinstance(overrides, dict):
        raise ModelError(path, "overrides (ros parameter)", f"not a JSON object, got {type(overrides).__name__}")
    return load_scenario(path, overrides=overrides)


def missing_endpoints(node: Node, topic: str, names: tuple[str, ...], kind: str, matched: int) -> list[str]:
    """Names of ``names`` that are not yet ``kind`` ("subscriber"/"publisher") of ``topic``.

    Both the graph (which node it is) and the local match count (``matched``: DDS has matched
    our endpoint with that many peers) must agree, so that an inspector joining early is not
    taken for the recorder, and no step is sent before the named readers can receive it.
    """
    infos = (node.get_subscriptions_info_by_topic(topic) if kind == "subscriber"
             else node.get_publishers_info_by_topic(topic))
    present = {info.node_name for info in infos}
    missing = [n for n in names if n not in present]
    if not missing and matched < len(names):
        missing = [f"{len(names) - matched} of {', '.join(names)} (not matched yet)"]
    return missing


class HeldPublisher:
    """A publisher that holds messages until every node named in ``readers`` is matched.

    DDS does not replay volatile samples to late joiners, so a lockstep step published before
    the recorder (say) is matched would be lost to it.
    """

    def __init__(self, node: Node, msg_type: type, topic: str, qos: Any, readers: tuple[str, ...]) -> None:
        self.node = node
        self.pub = node.create_publisher(msg_type, topic, qos)
        self.readers = readers
        self.pending: list[Any] = []
        self._ready = False

    def ready(self) -> bool:
        """True once every named reader is matched (checked until it first holds)."""
        if not self._ready:
            self._ready = not missing_endpoints(self.node, self.pub.topic_name, self.readers, "subscriber",
                                                self.pub.get_subscription_count())
            if self._ready:
                self.node.get_logger().info(f"{self.pub.topic_name}: readers matched ({', '.join(self.readers)})")
        return self._ready

    def publish(self, msg: Any) -> None:
        self.pending.append(msg)

    def flush(self, force: bool = False) -> None:
        """Send what is held once the readers are matched (``force``: at a stop, to whoever is)."""
        if self.pending and (force or self.ready()):
            for msg in self.pending:
                self.pub.publish(msg)
            self.pending.clear()
        if force:  # the process ends next: reliable samples not yet acknowledged would be lost with it
            self.pub.wait_for_all_acked(Duration(seconds=1.0))


def readers_parameter(node: Node) -> tuple[str, ...]:
    """The ``readers`` parameter: comma-separated node names a held publisher waits for."""
    text = str(node.declare_parameter("readers", "driveline_integrator,recorder").value)
    return tuple(n for n in text.split(",") if n)


def spin_until(executor: Any, stop: StopFlag, done: Callable[[], bool], timeout_s: float,
               poll_s: float = 0.05) -> bool:
    """Spin until ``done()`` or the stop flag or ``timeout_s`` (monotonic); True when done."""
    deadline = time.monotonic() + timeout_s
    while not done():
        if stop.is_set:
            return False
        remaining = deadline - time.monotonic()
        if remaining <= 0.0:
            return False
        executor.spin_once(timeout_sec=min(poll_s, remaining))
    return True


def spin_batched(executor: Any, stop: StopFlag, counter: Callable[[], int], pause_s: float = 0.002,
                 done: Callable[[], bool] = lambda: False, after: Callable[[], None] = lambda: None) -> None:
    """Spin in batches until stopped or ``done()``: wait for one event, pause ``pause_s`` so that
    more messages queue up in DDS, then handle all queued ones (``counter()`` counts handled
    messages) and call ``after()``. One wake-up per batch instead of one per message: the nodes
    share two cores, and each process wake-up costs more than handling a message.
    """
    while not stop.is_set and not done():
        executor.spin_once(timeout_sec=0.05)
        time.sleep(pause_s)
        while True:
            before = counter()
            executor.spin_once(timeout_sec=0.0)
            if counter() == before:
                break
        after()


def drain(executor: Any, counter: Callable[[], int], quiet_s: float = 0.05, limit_s: float = 0.5) -> None:
    """After a stop: handle what has already arrived (until nothing came for ``quiet_s``, at most
    ``limit_s``), so that a node stopped at the end of a failed run still passes on its inputs."""
    end = time.monotonic() + limit_s
    last, quiet_since = counter(), time.monotonic()
    while time.monotonic() < end and time.monotonic() - quiet_since < quiet_s:
        executor.spin_once(timeout_sec=0.01)
        if counter() != last:
            last, quiet_since = counter(), time.monotonic()


def run_node(make_node: Callable[[StopFlag], Node], loop: Callable[[Node, Any, StopFlag], None],
             name: str, args: list[str] | None = None) -> int:
    """Start rclpy, build the node, run ``loop(node, executor, stop)``, clean up; return exit code."""
    stop = StopFlag()
    apply_localhost_profile(os.environ)  # however the node is started (dds_profile.py)
    try:
        rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    except _rclpy_impl.RCLError as err:  # e.g. a -p value that is not YAML: bad input, not a crash
        print(f"{name}: error: command line: {err}", file=sys.stderr)
        return EXIT_BAD_INPUT
    stop.install()
    node = None
    code = EXIT_OK
    try:
        node = make_node(stop)
        executor = EventsExecutor()
        executor.add_node(node)
        loop(node, executor, stop)
    except ModelError as err:
        print(f"{name}: error: {err}", file=sys.stderr)
        code = EXIT_BAD_INPUT
    except LockstepTimeout as err:
        print(f"{name}: error: {err}", file=sys.stderr)
        code = EXIT_TIMEOUT
    except Exception:  # a node dying must say why in its log
        traceback.print_exc()
        code = EXIT_FAILURE
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    return code
