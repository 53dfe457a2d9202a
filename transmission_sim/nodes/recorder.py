"""recorder: raw subscriptions of the run's simulator topics -> one rosbag2 MCAP bag.

Ports: inputs /clock, /engine/excitation, /tcu/command, /driveline/state,
/driveline/bearing_forces, /housing/acceleration, /diagnostics (parameter ``topics``: the ones
this run publishes, ``simulate.run_topics``), all subscribed raw (serialized CDR), so recording costs no deserialization. log_time = sim time: the message's header stamp
(the /clock time for /clock), read straight from the CDR bytes.

The bag is finalized (metadata.yaml written) when the last step has arrived on every
``complete_topics`` topic, or on SIGINT / SIGTERM, or when the node fails: what was recorded is
kept, and ``custom_data`` says how the run ended and how many steps were recorded whole
(``bag/run_end.py``). Parameters: ``bag`` (output directory, must not exist), ``final_step`` (index of the last
exchange step, -1 = record until stopped), ``complete_topics`` (comma-separated), ``final_clock_ns``
(the last /clock, the end of the last step, that completes the bag too; -1 = none), ``custom_data``
(JSON object of strings for metadata.yaml), ``end_reason_file`` (a file the launcher writes the cause
of a failed run into before it stops the nodes: a stop by signal is then recorded as that failure).
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any

from rclpy.node import Node
from rosgraph_msgs.msg import Clock

from transmission_sim.bag import TOPICS, BagWriter, cdr
from transmission_sim.bag.run_end import COMPLETE, run_end_data
from transmission_sim.nodes.qos import DIAGNOSTICS_QOS, STEP_QOS
from transmission_sim.nodes.runtime import StopFlag, run_node, spin_batched
from transmission_sim_msgs.msg import (BearingForces, DrivelineState, EngineExcitation,
                                       HousingAcceleration, TcuCommand)
from diagnostic_msgs.msg import DiagnosticArray

CLASSES = {
    "/clock": Clock,
    "/engine/excitation": EngineExcitation,
    "/tcu/command": TcuCommand,
    "/driveline/state": DrivelineState,
    "/driveline/bearing_forces": BearingForces,
    "/housing/acceleration": HousingAcceleration,
    "/diagnostics": DiagnosticArray,
}


class Recorder(Node):
    def __init__(self, stop: StopFlag) -> None:
        super().__init__("recorder")
        path = str(self.declare_parameter("bag", "").value)
        self.final_step = int(self.declare_parameter("final_step", -1).value)
        # runtime.spin_batched: 5 ms of messages per wake-up (2 ms cost about 0.05 ms of CPU per 1 ms step
        # more, issue 13); nothing waits for the recorder's callbacks (DDS acknowledges on receipt)
        self.batch_pause_s = float(self.declare_parameter("batch_pause_s", 0.005).value)
        self.final_clock_ns = int(self.declare_parameter("final_clock_ns", -1).value)  # -1: not awaited
        self.newest_clock_ns = -1
        complete = str(self.declare_parameter("complete_topics", "/driveline/state").value)
        custom = json.loads(str(self.declare_parameter("custom_data", "{}").value))
        self.end_reason_file = str(self.declare_parameter("end_reason_file", "").value)
        topics = [t for t in str(self.declare_parameter("topics", ",".join(CLASSES)).value).split(",") if t]
        unknown = [t for t in topics if t not in CLASSES]
        if unknown:
            raise ValueError(f"parameter 'topics': {', '.join(unknown)} not among {', '.join(CLASSES)}")
        self.complete_topics = [t for t in complete.split(",") if t]
        if not path:
            raise ValueError("parameter 'bag': no output directory given")
        self.writer = BagWriter(path)
        self.writer.open()
        for key, value in custom.items():
            self.writer.set_custom_data(str(key), str(value))
        self.last_step = {t: -1 for t in self.complete_topics}
        self.received = 0
        self.subs = []
        for topic in topics:  # what this run publishes (simulate.run_topics): no channel that stays empty
            cls = CLASSES[topic]
            self.writer.add_topic(topic, TOPICS[topic])
            qos = DIAGNOSTICS_QOS if topic == "/diagnostics" else STEP_QOS
            self.subs.append(self.create_subscription(cls, topic, self._callback(topic), qos, raw=True))

    def _callback(self, topic: str) -> Any:
        track = topic in self.last_step
        clock = topic == "/clock"

        def on_message(data: bytes) -> None:
            self.received += 1
            if self.writer.finalized:
                return
            stamp = cdr.stamp_ns(data)
            if stamp is None:  # not little-endian CDR: no sim time to file it under
                self.get_logger().error(f"{topic}: a message that is not little-endian CDR was not recorded")
                return
            self.writer.write(topic, stamp, data)
            if clock:
                self.newest_clock_ns = max(self.newest_clock_ns, stamp)
            if track:
                self.last_step[topic] = max(self.last_step[topic], cdr.step(data) or 0)
        return on_message

    def complete(self) -> bool:
        return (self.final_step >= 0 and all(s >= self.final_step for s in self.last_step.values())
                and self.newest_clock_ns >= self.final_clock_ns)  # the last /clock follows the last state

    def steps_recorded(self) -> int:
        """Steps recorded on every ``complete_topics`` topic (the lowest last step + 1)."""
        return min(self.last_step.values(), default=-1) + 1


def loop(node: Recorder, executor: Any, stop: StopFlag) -> None:
    end = "recorder failed"
    try:
        spin_batched(executor, stop, lambda: node.received, pause_s=node.batch_pause_s, done=node.complete)
        # drain what is already queued (e.g. diagnostics) before closing
        for _ in range(5):
            executor.spin_once(timeout_sec=0.01)
        end = f"stopped by {stop.signal_name}" if stop.is_set else "stopped"
        reason = _read_reason(node.end_reason_file)
        if stop.is_set and reason:
            end = reason  # the launcher stopped the run because a node failed: that is how it ended
    finally:
        if node.complete() or (node.final_step < 0 and stop.is_set):  # open-ended: complete when stopped
            end = COMPLETE
        planned = node.final_step + 1 if node.final_step >= 0 else -1
        for key, value in run_end_data(end, node.steps_recorded(), planned).items():
            node.writer.set_custom_data(key, value)
        node.writer.finalize()
        counts = {t: node.writer.count(t) for t in node.writer.topics()}
        print(f"recorder: bag finalized: {counts}", flush=True)


def _read_reason(path: str) -> str:
    """The one-line cause of a failed run the launcher left in ``path`` ('' if none)."""
    try:
        return " ".join(Path(path).read_text(errors="replace").split()) if path else ""
    except OSError:
        return ""


def main(args: list[str] | None = None) -> None:
    sys.exit(run_node(Recorder, loop, "recorder", args))


if __name__ == "__main__":
    main()
