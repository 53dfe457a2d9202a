"""driveline_integrator: the lockstep master around ``model.Simulator``.

Ports
    inputs   /engine/excitation (EngineExcitation, step k), /tcu/command (TcuCommand, step k),
             /housing/acceleration (flow control only, when ``housing`` is true: the estimator
             may lag at most ``housing_window`` steps behind)
    outputs  /clock (sim time at the start of step k), /driveline/state (DrivelineState, step k),
             /diagnostics (about 1 Hz of wall time)

Order inside exchange step k (lockstep)::

    wait until excitation[k] and command[k] are held (and housing[k - housing_window] when
        ``housing``), at most ``run.lockstep_timeout_s``, else fail naming the silent topic(s)
    keep /clock announced up to step k + lookahead (refilled in bursts of lookahead/2)
    out = simulator.step(excitation[k], command[k])      # N substeps of RK4
    publish /driveline/state for step k (stamp t_k)

The inputs of step k are functions of (k, t_k) (scenario schedules, replayed bags), so announcing
later steps on /clock before step k is integrated changes no number: it lets the sources answer
in bursts, which saves a process wake-up per message on a small machine. ``lookahead`` = 1 is
the strict one-step-at-a-time exchange; a closed-loop TCU that answers /driveline/state k with
its command for k+1 works with any lookahead, since step k+1 still waits for that command.

Before step 0 the node waits until every expected peer is matched on its topics (engine and TCU
publishers, their /clock subscriptions, the housing estimator and the recorder), so that no step
is sent into the void. At the end it writes a JSON summary (``summary`` parameter) with the step
count and the wall time of the stepping loop.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path
from typing import Any

from rclpy.node import Node
from rosgraph_msgs.msg import Clock

from transmission_sim.model import Simulator, compile_model
from transmission_sim.nodes import convert
from transmission_sim.nodes.diagnostics import diagnostic_array
from transmission_sim.nodes.qos import DIAGNOSTICS_QOS, STEP_QOS
from transmission_sim.nodes.runtime import (LockstepTimeout, StopFlag, load_node_scenario, missing_endpoints,
                                            run_node, spin_until)
from transmission_sim_msgs.msg import DrivelineState, EngineExcitation, HousingAcceleration, TcuCommand


class DrivelineIntegrator(Node):
    def __init__(self, stop: StopFlag) -> None:
        super().__init__("driveline_integrator")
        self.stop = stop
        self.scenario = load_node_scenario(self)
        self.expect_housing = bool(self.declare_parameter("housing", True).value)
        self.expect_recorder = bool(self.declare_parameter("recorder", True).value)
        self.housing_window = int(self.declare_parameter("housing_window", 50).value)
        self.lookahead = max(1, int(self.declare_parameter("lookahead", 64).value))
        self.startup_timeout_s = float(self.declare_parameter("startup_timeout_s", 60.0).value)
        self.summary_path = str(self.declare_parameter("summary", "").value)
        run = self.scenario.run
        self.model = compile_model(self.scenario.model, contact=run.contact, sigma_1_m=run.sigma_1_m)
        self.sim = Simulator(self.model, exchange_step_s=run.exchange_step_s, substep_s=run.substep_s,
                             output_rate_hz=run.output_rate_hz, engine_body=self.scenario.engine.body)
        self.sim.warm_up()
        self.sim.reset(self.scenario.initial_state(self.model))
        self.step_ns = int(round(run.exchange_step_s * convert.NS_PER_S))
        self.n_steps = int(round(run.duration_s / run.exchange_step_s))
        self.timeout_s = float(run.lockstep_timeout_s)

        self.excitation: dict[int, Any] = {}
        self.command: dict[int, Any] = {}
        self.housing_done = -1
        self.input_wait_s = 0.0  # wall time spent waiting for inputs (s)

        self.clock_pub = self.create_publisher(Clock, "/clock", STEP_QOS)
        self.state_pub = self.create_publisher(DrivelineState, "/driveline/state", STEP_QOS)
        self.diag_pub = self.create_publisher(type(diagnostic_array(0, "", "", {})), "/diagnostics", DIAGNOSTICS_QOS)
        self.ex_sub = self.create_subscription(EngineExcitation, "/engine/excitation", self._on_excitation, STEP_QOS)
        self.cmd_sub = self.create_subscription(TcuCommand, "/tcu/command", self._on_command, STEP_QOS)
        self.housing_sub = self.create_subscription(HousingAcceleration, "/housing/acceleration", self._on_housing, STEP_QOS)

    # callbacks take one argument (EventsExecutor, rclpy 7.1.6)
    def _on_excitation(self, msg: Any) -> None:
        self.excitation[int(msg.step)] = msg

    def _on_command(self, msg: Any) -> None:
        self.command[int(msg.step)] = msg

    def _on_housing(self, msg: Any) -> None:
        self.housing_done = max(self.housing_done, int(msg.step))

    def missing_peers(self) -> list[str]:
        """Peers (by node name) not yet matched on each topic, in words, for the start-up wait."""
        clock_readers = ("engine_excitation", "tcu_replay") + (("recorder",) if self.expect_recorder else ())
        state_readers = (("housing_estimator",) if self.expect_housing else ()) + (
            ("recorder",) if self.expect_recorder else ())
        checks = [
            ("/engine/excitation", ("engine_excitation",), "publisher", self.ex_sub.get_publisher_count()),
            ("/tcu/command", ("tcu_replay",), "publisher", self.cmd_sub.get_publisher_count()),
            ("/clock", clock_readers, "subscriber", self.clock_pub.get_subscription_count()),
            ("/driveline/state", state_readers, "subscriber", self.state_pub.get_subscription_count()),
        ]
        if self.expect_housing:
            checks.append(("/housing/acceleration", ("housing_estimator",), "publisher",
                           self.housing_sub.get_publisher_count()))
        missing = []
        for topic, names, kind, matched in checks:
            for name in missing_endpoints(self, topic, names, kind, matched):
                missing.append(f"{topic}: {kind} {name} missing")
        return missing

    def wait_for(self, executor: Any, step: int) -> None:
        """Spin until the inputs of ``step`` are held; raise LockstepTimeout naming silent topics."""
        def ready() -> bool:
            return (step in self.excitation and step in self.command
                    and (not self.expect_housing or self.housing_done >= step - self.housing_window))

        t0 = time.monotonic()
        if not spin_until(executor, self.stop, ready, self.timeout_s, poll_s=0.01):
            if self.stop.is_set:
                return
            silent = []
            if step not in self.excitation:
                silent.append("/engine/excitation")
            if step not in self.command:
                silent.append("/tcu/command")
            if self.expect_housing and self.housing_done < step - self.housing_window:
                silent.append("/housing/acceleration")
            raise LockstepTimeout(
                f"lockstep step {step}: no message for step {step} on {', '.join(silent)} "
                f"within {self.timeout_s:g} s (run.lockstep_timeout_s)")
        self.input_wait_s += time.monotonic() - t0


def loop(node: DrivelineIntegrator, executor: Any, stop: StopFlag) -> None:
    log = node.get_logger()
    if not spin_until(executor, stop, lambda: not node.missing_peers(), node.startup_timeout_s, poll_s=0.05):
        if stop.is_set:
            return
        raise LockstepTimeout("start-up: " + "; ".join(node.missing_peers())
                              + f" after {node.startup_timeout_s:g} s")
    log.info(f"lockstep start: {node.n_steps} steps of {node.step_ns} ns")
    t_start = time.monotonic()
    next_diag = t_start + 1.0
    first_step_s = 0.0  # wall time of step 0: mostly DDS matching of the sources with the recorder
    done = 0
    announced = 0  # /clock has been published for every step < announced

    def announce(upto: int) -> None:
        nonlocal announced
        while announced < min(upto, node.n_steps):
            node.clock_pub.publish(Clock(clock=convert.stamp(announced * node.step_ns)))
            announced += 1

    announce(node.lookahead)
    for k in range(node.n_steps):
        if stop.is_set:
            break
        t_ns = k * node.step_ns
        node.wait_for(executor, k)
        if stop.is_set:
            break
        if announced - (k + 1) < (node.lookahead + 1) // 2:
            announce(k + 1 + node.lookahead)
        ex = convert.engine_input(node.excitation.pop(k))
        cmd = convert.tcu_input(node.command.pop(k))
        out = node.sim.step(ex, cmd)
        node.state_pub.publish(convert.driveline_state_msg(DrivelineState, t_ns, node.model, out))
        done = k + 1
        now = time.monotonic()
        if k == 0:
            first_step_s = now - t_start
        if now >= next_diag:
            next_diag = now + 1.0
            wall = now - t_start
            node.diag_pub.publish(diagnostic_array(t_ns, "driveline_integrator", "lockstep", {
                "steps": done, "sim_time_s": done * node.step_ns / convert.NS_PER_S,
                "wall_time_s": round(wall, 3),
                "real_time_factor": round(done * node.step_ns / convert.NS_PER_S / wall, 4)}))
    if node.expect_housing and done == node.n_steps:
        spin_until(executor, stop, lambda: node.housing_done >= node.n_steps - 1, node.timeout_s)
    wall = time.monotonic() - t_start
    summary = {"steps": done, "steps_planned": node.n_steps,
               "sim_time_s": done * node.step_ns / convert.NS_PER_S, "wall_time_s": wall,
               "real_time_factor": (done * node.step_ns / convert.NS_PER_S) / wall if wall > 0 else 0.0,
               "first_step_wall_s": first_step_s,
               "steady_real_time_factor": ((done - 1) * node.step_ns / convert.NS_PER_S) / (wall - first_step_s)
               if done > 1 and wall > first_step_s else 0.0,
               "input_wait_s": node.input_wait_s,
               "interrupted": bool(stop.is_set)}
    if node.summary_path:
        Path(node.summary_path).write_text(json.dumps(summary, indent=2) + "\n")
    log.info(f"lockstep done: {json.dumps(summary)}")


def main(args: list[str] | None = None) -> None:
    sys.exit(run_node(DrivelineIntegrator, loop, "driveline_integrator", args))


if __name__ == "__main__":
    main()
