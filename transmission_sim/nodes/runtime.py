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
from transmission_sim.model.overrides import run_overrides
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


SCENARIO_PARAMETERS = ("scenario", "overrides", "set", "duration_s", "exchange_step_s")
"""The parameters that choose a node's scenario, read once at start-up (:func:`load_node_scenario`):

- ``scenario`` (string): the scenario YAML;
- ``set`` (string array): overrides ``PATH=VALUE`` as the CLI's ``--set``, VALUE read as YAML,
  e.g. ``-p "set:=['model.couplings.drag_od.coefficient_nms_rad=2e-3']"``;
- ``duration_s``, ``exchange_step_s`` (double, s; 0 = the scenario's): ``run.duration_s`` and
  ``run.exchange_step_s``;
- ``overrides`` (string): the same as a JSON object, any value type (what ``transmission-sim run``
  passes). Applied in this order: ``overrides``, ``set``, then the two typed ones.
"""


def _check_scenario_parameter(param: Any) -> str:
    """Why the value of scenario parameter ``param`` is refused ('' = accepted)."""
    from rclpy.parameter import Parameter

    kind, value = param.type_, param.value
    if param.name in ("duration_s", "exchange_step_s"):
        if kind not in (Parameter.Type.DOUBLE, Parameter.Type.INTEGER):
            return f"{param.name} must be a number of seconds, got {kind.name.lower()} {value!r}"
        if not float(value) >= 0.0 or float(value) == float("inf"):
            return f"{param.name} must be >= 0 s (0: the scenario's), got {value!r}"
    elif param.name == "set":
        if kind not in (Parameter.Type.STRING_ARRAY, Parameter.Type.NOT_SET) and not (
                kind == Parameter.Type.BYTE_ARRAY and not value):
            return f"set must be a list of 'PATH=VALUE' strings, got {kind.name.lower()} {value!r}"
        for item in value or ():
            path, sep, _ = str(item).partition("=")
            if not sep or not path.strip():
                return f"set item {item!r}: expected PATH=VALUE, e.g. run.duration_s=5"
    elif kind != Parameter.Type.STRING:
        return f"{param.name} must be a string, got {kind.name.lower()} {value!r}"
    return ""


def load_node_scenario(node: Node) -> Any:
    """Declare and read the :data:`SCENARIO_PARAMETERS`; return the Scenario.

    Each value is checked by a parameter callback, which returns the reason of a refusal (what
    ``ros2 param set`` prints); the same callback refuses any later change, since the scenario is
    read once, at start-up.

    Raises:
        ModelError: A refused parameter (naming it and why), or the scenario it selects is invalid.
    """
    from rcl_interfaces.msg import ParameterDescriptor, SetParametersResult
    from rclpy.exceptions import InvalidParameterValueException

    started = [False]

    def check(params: list[Any]) -> SetParametersResult:
        for param in params:
            if param.name not in SCENARIO_PARAMETERS:
                continue
            if started[0]:
                return SetParametersResult(successful=False, reason=(
                    f"{param.name} is read once at start-up: restart the node to change it"))
            reason = _check_scenario_parameter(param)
            if reason:
                return SetParametersResult(successful=False, reason=reason)
        return SetParametersResult(successful=True)

    node.add_on_set_parameters_callback(check)
    from rclpy.parameter import Parameter

    defaults = {"scenario": "", "overrides": "{}", "set": Parameter.Type.STRING_ARRAY,
                "duration_s": 0.0, "exchange_step_s": 0.0}
    seconds = ParameterDescriptor(dynamic_typing=True)  # duration_s:=5 (an integer) is fine too
    values = {}
    for name, default in defaults.items():
        try:
            descriptor = seconds if name in ("duration_s", "exchange_step_s") else ParameterDescriptor()
            values[name] = node.declare_parameter(name, default, descriptor).value
        except InvalidParameterValueException as err:
            raise ModelError("ros parameters", name, " ".join(str(err).split())) from err
        except InvalidParameterTypeException as err:
            raise ModelError("ros parameters", name, f"wrong type: {err}") from err
    started[0] = True
    path = str(values["scenario"])
    if not path:
        raise ModelError("ros parameters", "scenario", "no scenario file given (-p scenario:=FILE.yaml)")
    try:
        overrides = json.loads(str(values["overrides"]))
    except json.JSONDecodeError as err:
        raise ModelError(path, "overrides (ros parameter)", f"not a JSON object: {err}") from err
    if not isinstance(overrides, dict):
        raise ModelError(path, "overrides (ros parameter)", f"not a JSON object, got {type(overrides).__name__}")
    overrides = run_overrides(overrides, list(values["set"] or []), values["duration_s"], values["exchange_step_s"],
                              source="ros parameter set")
    scenario = load_scenario(path, overrides=overrides)
    node.get_logger().info(f"scenario {scenario.name}: {scenario.run.n_steps} steps of "
                           f"{scenario.run.exchange_step_s:g} s (substep {scenario.run.substep_s:g} s), overrides "
                           f"{json.dumps(overrides, sort_keys=True)}")
    return scenario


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
