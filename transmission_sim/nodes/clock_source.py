"""A request-driven source node: on an input request for step k (topic
:data:`INPUT_REQUEST_TOPIC`, the start time t_k of the step), publish the message of step k
(lockstep) or of every step up to k + ``lead_steps`` not yet published (realtime).

Used by ``engine_excitation`` and ``tcu_replay``: both are pure functions of (step, time) from the
scenario, wrapped in the same ports. Messages are held back until every node named in
``readers`` (parameter, default "driveline_integrator,recorder") is matched, and go out once per
batch of requests (the integrator requests up to ``lookahead`` steps ahead, see
driveline_integrator); the pause that gathers a batch is ``batch_pause_s``.

The requests are not /clock: /clock is the sim time of the newest published state (what a node
with ``use_sim_time`` may rely on), while a request may run ahead of it so that the sources
answer in batches (issue 12).

Realtime: the integrator requests step k when it starts and does not wait for its inputs, so an
answer to request k can only reach step k + 1 or later. The values are functions of (step, time),
so the source publishes ahead instead: ``lead_steps`` (parameter, 0 in lockstep) steps beyond the
newest request, and the integrator applies the message of step k at step k.

``pace`` wall (parameter) makes the node an external player instead: no requests, step k goes out
at wall time t0 + t_k from when its readers are matched, as ``ros2 bag play`` would play it.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

from rclpy.node import Node
from rosgraph_msgs.msg import Clock

from transmission_sim.bag import cdr
from transmission_sim.model import ModelError
from transmission_sim.nodes import convert
from transmission_sim.nodes.pacing import steps_to_publish
from transmission_sim.nodes.qos import STEP_QOS
from transmission_sim.nodes.runtime import HeldPublisher, StopFlag, load_node_scenario, readers_parameter, spin_batched


PACES = ("request", "wall")
"""``pace`` parameter: answer the integrator's input requests (the node set of a run), or play
every step on the wall clock from when the readers are matched (an external player)."""

INPUT_REQUEST_TOPIC = "/driveline/input_request"
"""rosgraph_msgs/Clock: the start time t_k of a step whose inputs the integrator asks for."""


class ClockDrivenSource(Node):
    """Ports: input :data:`INPUT_REQUEST_TOPIC`; output ``topic`` (one message per step, stamp =
    the requested step's start time)."""

    def __init__(self, name: str, topic: str, msg_type: type, stop: StopFlag) -> None:
        super().__init__(name)
        self.scenario = load_node_scenario(self)
        self.step_ns = int(round(self.scenario.run.exchange_step_s * convert.NS_PER_S))
        self.received = 0
        self.batch_pause_s = float(self.declare_parameter("batch_pause_s", 0.002).value)
        self.lead_steps = max(0, int(self.declare_parameter("lead_steps", 0).value))
        self.n_steps = self.scenario.run.n_steps
        self.published = -1  # newest step published
        self.make: Callable[[int, int], Any] | None = None
        self.pace = str(self.declare_parameter("pace", "request").value)
        if self.pace not in PACES:
            raise ModelError("ros parameters", "pace", f"{self.pace!r} is not one of {', '.join(PACES)}")
        self.out = HeldPublisher(self, msg_type, topic, STEP_QOS, readers_parameter(self))
        if self.pace == "request":
            self.sub = self.create_subscription(Clock, INPUT_REQUEST_TOPIC, self._on_request, STEP_QOS, raw=True)
            self.get_logger().info(f"up: {topic} answers {INPUT_REQUEST_TOPIC} (lead {self.lead_steps} steps)")
        else:
            self.get_logger().info(f"up: {topic} played on the wall clock, {self.n_steps} steps, once its readers "
                                   f"({', '.join(self.out.readers)}) are matched")

    def _on_request(self, data: bytes) -> None:
        t_ns = cdr.stamp_ns(data)  # raw: the stamp read straight from the CDR bytes
        if t_ns is None:
            self.get_logger().error(f"{INPUT_REQUEST_TOPIC}: a message of {len(data)} bytes is not little-endian CDR")
            return
        step, rem = divmod(t_ns, self.step_ns)
        if rem:
            self.get_logger().error(f"{INPUT_REQUEST_TOPIC} {t_ns} ns is not on the exchange grid of {self.step_ns} ns")
            return
        assert self.make is not None
        self.received += 1
        for s in steps_to_publish(self.published, step, self.lead_steps, self.n_steps):
            self.out.publish(self.make(s, s * self.step_ns))
            self.published = s


def source_loop(node: ClockDrivenSource, executor: Any, stop: StopFlag) -> None:
    """``pace`` request: spin in batches until stopped; messages built in the request callback go
    out per batch. ``pace`` wall: :func:`play_loop`."""
    if node.pace == "wall":
        play_loop(node, executor, stop)
        return
    spin_batched(executor, stop, lambda: node.received, pause_s=node.batch_pause_s, after=node.out.flush)


def play_loop(node: ClockDrivenSource, executor: Any, stop: StopFlag) -> None:
    """Publish the message of step k at wall time t0 + t_k, t0 = when the readers are matched, as
    ``ros2 bag play`` plays a bag: an external player that answers nothing (the HIL case of a
    recorded TCU bag driving a realtime run, ``tcu: {kind: external}``)."""
    assert node.make is not None
    while not stop.is_set and not node.out.ready():
        executor.spin_once(timeout_sec=0.05)
    t0 = time.monotonic()
    for k in range(node.n_steps):
        while not stop.is_set and (wait := t0 + k * node.step_ns / convert.NS_PER_S - time.monotonic()) > 0:
            executor.spin_once(timeout_sec=wait)
        if stop.is_set:
            break
        node.out.publish(node.make(k, k * node.step_ns))
        node.out.flush()
        node.published = k
    node.out.flush(force=True)
    node.get_logger().info(f"played {node.published + 1} of {node.n_steps} steps")
