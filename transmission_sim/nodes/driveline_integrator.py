"""driveline_integrator: the lockstep master around ``model.Simulator``.

Ports
    inputs   /engine/excitation (EngineExcitation, step k), /tcu/command (TcuCommand, step k),
             /housing/acceleration (flow control only, in lockstep when ``housing`` is true: the
             estimator may lag at most ``housing_window`` steps behind; not subscribed in realtime,
             where no step waits for it)
    outputs  /driveline/input_request (rosgraph_msgs/Clock: start time t_k of a step whose inputs
             are wanted, up to ``lookahead`` steps ahead; nodes/clock_source.py),
             /driveline/state (DrivelineState, step k, stamp t_(k+1): its values are those at the
             end of the step), /clock (= the stamp of the newest /driveline/state, sent once every
             reader has acknowledged that state: a node with use_sim_time never gets a time whose
             state has not reached it),
             /driveline/bearing_forces (BearingForces, step k, when the model has a ``geometry:``;
             bearing reactions of 000 eq. 2-3 at the mesh-sample rate), /diagnostics (about 1 Hz)

Order inside exchange step k (lockstep)::

    wait until excitation[k] and command[k] are held (and housing[k - housing_window] when
        ``housing``), at most ``run.lockstep_timeout_s``, else fail naming the silent topic(s)
    keep the inputs requested up to step k + lookahead (refilled in bursts of lookahead/2)
    publish /clock up to t_k (state k - 1's stamp) once every reader has acknowledged that state
    out = simulator.step(excitation[k], command[k])      # N substeps of RK4
    publish /driveline/state for step k (stamp t_(k+1))          (after the last step: /clock = t_n)

The inputs of step k are functions of (k, t_k) (scenario schedules, replayed bags), so requesting
later steps before step k is integrated changes no number: it lets the sources answer
in bursts, which saves a process wake-up per message on a small machine. ``lookahead`` = 1 is
the strict one-step-at-a-time exchange; a closed-loop TCU that answers /driveline/state k with
its command for k+1 works with any lookahead, since step k+1 still waits for that command.

Realtime mode (``mode`` = realtime, the HIL surrogate): step k starts at its absolute deadline
t0 + k*dt on the monotonic clock (``nodes.pacing``, late-step policy ``late_policy``); the node
sleeps until then and runs the executor events queued meanwhile (one wake-up per step, not one per
input message), and publishes the input request t_k every ``REALTIME_REQUEST_EVERY`` steps. The schedule-driven sources publish ahead of it (``lead_steps``,
nodes/clock_source.py), so step k uses the message of step k of each, else the newest one before
it (counted late for that topic); an external TCU's newest command is used whatever its step
(late when older than step k-1). A topic with nothing for 1 s of wall time is reported silent on
/diagnostics (level WARN). ``rt_priority`` > 0 asks for SCHED_FIFO and
``cpu`` >= 0 pins the process; the log says when the OS refuses. Counters (real-time factor,
overruns, dropped deadlines, late inputs per topic, jitter p50/p99/max) go to /diagnostics about
once a second and into the summary. In both modes /diagnostics also carries, per node, its CPU
time per exchange step over the last second and its headroom, 1 - CPU per step / period
(``proc_stat.CpuWindow``; the nodes are this process and ``peers``, "name:pid,..." from the launcher).

Before step 0 the node waits until every expected peer is matched on its topics (engine and TCU
publishers, their input-request subscriptions, the housing estimator and the recorder), so that no step
is sent into the void. At the end it writes a JSON summary (``summary`` parameter) with the step
count and the wall time of the stepping loop; about once a second it replaces the file named by the
``progress`` parameter with "<steps done> <steps planned>" (the launcher's progress line).
"""

from __future__ import annotations

import ctypes
import gc
import json
import os
import sys
import time
from pathlib import Path
from typing import Any, NamedTuple

from rclpy.duration import Duration
from rclpy.node import Node
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from rosgraph_msgs.msg import Clock

from transmission_sim.bag import cdr, encoders
from transmission_sim.bag.typestore import TOPICS, typestore
from transmission_sim.model import ModelError, build_simulator, compile_scenario
from transmission_sim.nodes import convert
from transmission_sim.nodes.clock_source import INPUT_REQUEST_TOPIC
from transmission_sim.nodes.diagnostics import diagnostic_array
from transmission_sim.nodes.proc_stat import CpuWindow
from transmission_sim.nodes.pacing import POLICIES, REALTIME_REQUEST_EVERY, RealtimePacer, take_input
from transmission_sim.nodes.qos import DIAGNOSTICS_QOS, STEP_QOS
from transmission_sim.nodes.runtime import (LockstepTimeout, StopFlag, load_node_scenario, missing_endpoints,
                                            run_node, spin_until)
from transmission_sim.model.bearings import bearing_map_of, step_bearing_forces
from transmission_sim.model.housing import load_frf_set
from transmission_sim.model.setup import frf_reads
from transmission_sim_msgs.msg import BearingForces, DrivelineState, EngineExcitation, HousingAcceleration, TcuCommand

GC_EVERY_STEPS = 50
"""Realtime: collect the two young GC generations every this many steps (automatic collection is off)."""
GC_FULL_EVERY = 20
"""... and every this many times a full collection (objects frozen at the start are never scanned)."""
GC_SLACK_S = 0.0005
"""... but only when the next deadline is at least this far away (s)."""
DRAIN_MAX_EVENTS = 200
"""Realtime: at most this many queued executor events are run at the start of a step."""



class Held(NamedTuple):
    """An input message as the integrator holds it: its step and its model input (EngineInput or TcuInput)."""

    step: int
    value: Any


def _name_pid(item: str) -> tuple[str, int]:
    """("name", pid) of one ``peers`` entry "name:pid"; ModelError naming the parameter otherwise."""
    name, _, pid = item.partition(":")
    if not name or not pid.isdigit():
        raise ModelError("driveline_integrator", "parameter 'peers'", f"entry {item!r} is not name:pid")
    return name, int(pid)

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
        self.progress_path = str(self.declare_parameter("progress", "").value)  # "" = none
        self.mode = str(self.declare_parameter("mode", "lockstep").value)
        self.late_policy = str(self.declare_parameter("late_policy", "catch_up").value)
        self.rt_priority = int(self.declare_parameter("rt_priority", 0).value)
        self.cpu = int(self.declare_parameter("cpu", -1).value)
        peers = str(self.declare_parameter("peers", "").value)  # "name:pid,...": the other nodes of the run
        pids = dict(_name_pid(item) for item in peers.split(",") if item)
        self.cpu_window = CpuWindow({**pids, "driveline_integrator": os.getpid()}, self.scenario.run.exchange_step_s)
        if self.mode not in ("lockstep", "realtime"):
            raise ModelError("driveline_integrator", "parameter 'mode'", f"{self.mode!r} is neither 'lockstep' nor 'realtime'")
        if self.late_policy not in POLICIES:
            raise ModelError("driveline_integrator", "parameter 'late_policy'",
                             f"{self.late_policy!r} is not one of {', '.join(POLICIES)}")
        self.rejected_commands = 0  # /tcu/command messages refused by the model (Actuation)
        run = self.scenario.run
        self.model = compile_scenario(self.scenario)
        self.sim = build_simulator(self.scenario, self.model)
        self.bearing_map = bearing_map_of(self.model)  # None without a geometry: no bearing forces
        # which of our outputs the housing estimator subscribes to (what its FRF set reads)
        reads_mesh = reads_bearings = False
        if self.expect_housing and self.scenario.housing.frf is not None:
            reads_mesh, reads_bearings = frf_reads(load_frf_set(self.scenario.housing.frf), self.model.mesh_names)
        self.housing_reads = (("/driveline/state",) if reads_mesh else ()) + (
            ("/driveline/bearing_forces",) if reads_bearings else ())
        self.step_ns = int(round(run.exchange_step_s * convert.NS_PER_S))
        self.n_steps = int(round(run.duration_s / run.exchange_step_s))
        self.timeout_s = float(run.lockstep_timeout_s)

        self.excitation: dict[int, Held] = {}  # step -> EngineInput of that step
        self.command: dict[int, Held] = {}  # step -> TcuInput of that step
        self._last_input: dict[str, tuple[bytes, Any]] = {}  # topic -> (message after its step, input)
        self.external_tcu = self.scenario.tcu.kind == "external"
        self.housing_done = -1
        self.events = 0  # input messages handled (realtime: the drain at a step start stops when none comes)
        self.arrival = {"/engine/excitation": 0.0, "/tcu/command": 0.0}  # monotonic time of the newest input
        self.input_wait_s = 0.0  # wall time spent waiting for inputs (s)

        # high-rate messages go out as CDR bytes from the arrays (bag.encoders, the bytes the bag holds)
        self.encode_clock = encoders.ClockEncoder()
        self.encode_state = encoders.DrivelineStateEncoder.of_model(self.model, self.sim.sample_period_s,
                                                                  self.sim.samples_per_step)
        self.encode_bearings = (None if self.bearing_map is None else encoders.BearingForcesEncoder(
            self.bearing_map.bearing_names, self.sim.sample_period_s, self.sim.samples_per_step))
        self.clock_pub = self.create_publisher(Clock, "/clock", STEP_QOS)
        self.request_pub = self.create_publisher(Clock, INPUT_REQUEST_TOPIC, STEP_QOS)
        self.clock_steps = 0  # /clock has been published up to t_(clock_steps)
        self.clock_lag_max_steps = 0  # the most steps a /clock went out after its state (acknowledgement wait)
        self.clock_lag_sum_steps = 0  # summed over every /clock, for the mean
        self.state_pub = self.create_publisher(DrivelineState, "/driveline/state", STEP_QOS)
        self.bearing_pub = (None if self.bearing_map is None else  # no geometry: the topic does not exist
                            self.create_publisher(BearingForces, "/driveline/bearing_forces", STEP_QOS))
        self.diag_pub = self.create_publisher(DiagnosticArray, "/diagnostics", DIAGNOSTICS_QOS)
        # raw: rosbags decodes these small messages several times faster than rclpy builds its objects
        self.ex_sub = self.create_subscription(EngineExcitation, "/engine/excitation", self._on_excitation, STEP_QOS,
                                               raw=True)
        self.cmd_sub = self.create_subscription(TcuCommand, "/tcu/command", self._on_command, STEP_QOS, raw=True)
        # flow control only, in lockstep: raw, so that only the step is read (no deserialization per
        # step). Realtime steps never wait for the estimator, so the subscription would only cost a
        # delivery per step (issue 13); the recorder alone waits for the last housing message.
        self.follow_housing = self.expect_housing and self.mode == "lockstep"
        self.housing_sub = (self.create_subscription(HousingAcceleration, "/housing/acceleration", self._on_housing,
                                                     STEP_QOS, raw=True) if self.follow_housing else None)

    # callbacks take one argument (EventsExecutor, rclpy 7.1.6)
    def _on_excitation(self, data: bytes) -> None:
        self.events += 1
        held = self._decode("/engine/excitation", data, convert.engine_input)
        if held is not None:
            self.excitation[held.step] = held
            self.arrival["/engine/excitation"] = time.monotonic()

    def _on_command(self, data: bytes) -> None:
        self.events += 1
        held = self._decode("/tcu/command", data, convert.tcu_input)
        if held is not None:
            self.command[held.step] = held
            self.arrival["/tcu/command"] = time.monotonic()

    def _decode(self, topic: str, data: bytes, to_input: Any) -> Held | None:
        """The step and model input of a raw ``topic`` message, decoded (rosbags) and converted only
        when its fields after the step differ from the previous message's (a replayed command or a
        steady excitation repeats them step after step); None (logged, dropped) if it does not decode."""
        found = cdr.step_and_rest(data)
        last = self._last_input.get(topic)
        if found is not None and last is not None and found[1] == last[0]:
            return Held(found[0], last[1])
        try:
            msg = typestore().deserialize_cdr(data, TOPICS[topic])
            value = to_input(msg)
        except Exception as err:  # a foreign publisher's malformed message: the step waits, then times out naming it
            self.get_logger().error(f"{topic}: dropped a message of {len(data)} bytes that does not decode as "
                                    f"{TOPICS[topic]}: {err}")
            return None
        if found is not None:
            self._last_input[topic] = (found[1], value)
        return Held(int(msg.step), value)

    def _on_housing(self, data: bytes) -> None:
        self.events += 1
        step = cdr.step(data)
        if step is not None:
            self.housing_done = max(self.housing_done, step)

    def missing_peers(self) -> list[str]:
        """Peers (by node name) not yet matched on each topic, in words, for the start-up wait.

        With an external TCU (``tcu.kind: external``) no tcu_replay is expected; in lockstep some
        publisher on /tcu/command must exist (it answers the input requests), in realtime none is needed:
        the scenario's command is held until the TCU speaks. With the closed-loop controller
        (``tcu.kind: controller``) tcu_controller publishes /tcu/command and reads /driveline/state
        (no requests): state 0 must not be sent before it is matched.
        """
        closed_loop = self.scenario.tcu.kind == "controller"
        tcu_node = "tcu_controller" if closed_loop else "tcu_replay"
        request_readers = ("engine_excitation",) + (() if self.external_tcu or closed_loop else ("tcu_replay",))
        clock_readers = ("recorder",) if self.expect_recorder else ()
        state_readers = (("housing_estimator",) if "/driveline/state" in self.housing_reads else ()) + (
            ("recorder",) if self.expect_recorder else ()) + (("tcu_controller",) if closed_loop else ())
        checks = [
            ("/engine/excitation", ("engine_excitation",), "publisher", self.ex_sub.get_publisher_count()),
            (INPUT_REQUEST_TOPIC, request_readers, "subscriber", self.request_pub.get_subscription_count()),
            ("/clock", clock_readers, "subscriber", self.clock_pub.get_subscription_count()),
            ("/driveline/state", state_readers, "subscriber", self.state_pub.get_subscription_count()),
        ]
        if "/driveline/bearing_forces" in self.housing_reads:
            checks.append(("/driveline/bearing_forces", ("housing_estimator",), "subscriber",
                           self.bearing_pub.get_subscription_count()))
        if not self.external_tcu:
            checks.append(("/tcu/command", (tcu_node,), "publisher", self.cmd_sub.get_publisher_count()))
        if self.follow_housing:
            checks.append(("/housing/acceleration", ("housing_estimator",), "publisher",
                           self.housing_sub.get_publisher_count()))
        missing = []
        if self.external_tcu and self.mode == "lockstep" and self.cmd_sub.get_publisher_count() < 1:
            missing.append(f"/tcu/command: no publisher (the external TCU must answer {INPUT_REQUEST_TOPIC} in lockstep)")
        for topic, names, kind, matched in checks:
            for name in missing_endpoints(self, topic, names, kind, matched):
                missing.append(f"{topic}: {kind} {name} missing")
        return missing

    def _missing(self, step: int) -> list[str]:
        """The input topics step ``step`` still waits for."""
        silent = []
        if step not in self.excitation:
            silent.append("/engine/excitation")
        if step not in self.command:
            silent.append("/tcu/command")
        if self.follow_housing and self.housing_done < step - self.housing_window:
            silent.append("/housing/acceleration")
        return silent

    def wait_for(self, executor: Any, step: int) -> None:
        """Spin until the inputs of ``step`` are held; raise LockstepTimeout naming silent topics."""
        def ready() -> bool:
            return not self._missing(step)

        t0 = time.monotonic()
        if not spin_until(executor, self.stop, ready, self.timeout_s, poll_s=0.01):
            if self.stop.is_set:
                return
            silent = self._missing(step)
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
    log.info(f"{node.mode} start: {node.n_steps} steps of {node.step_ns} ns")
    try:
        summary = lockstep_loop(node, executor, stop) if node.mode == "lockstep" else realtime_loop(node, executor, stop)
    except Exception:  # a failed step: the states before it still reach the recorder, in bounded time (a
        _wait_acknowledged(node, FAILURE_ACK_WAIT_S)  # dead reader never acknowledges; a live one within ms)
        raise
    if node.follow_housing and summary["steps"] == node.n_steps:
        spin_until(executor, stop, lambda: node.housing_done >= node.n_steps - 1, node.timeout_s)
    _wait_acknowledged(node, node.timeout_s)
    summary.update(steps_planned=node.n_steps, mode=node.mode, input_wait_s=node.input_wait_s,
                   interrupted=bool(stop.is_set), rejected_commands=node.rejected_commands)
    if node.summary_path:
        Path(node.summary_path).write_text(json.dumps(summary, indent=2) + "\n")
    log.info(f"{node.mode} done: {json.dumps(summary)}")


def _integrate(node: DrivelineIntegrator, k: int, ex_held: Held, cmd_held: Held) -> None:
    """One step; a /tcu/command the model refuses (bad capacity, sleeve out of travel, ...) is logged
    with its field and step, counted, and the step runs on the last accepted command."""
    ex = ex_held.value
    try:
        out = node.sim.step(ex, cmd_held.value)
    except ModelError as err:
        if err.file != "TcuCommand":
            raise
        node.rejected_commands += 1
        node.get_logger().error(f"/tcu/command rejected, holding the previous command: {err.key}: {err.what}")
        out = node.sim.step(ex, None)
    if node.bearing_pub is not None:  # bearing reactions (000 eq. 2-3); before the state, which ends a run
        forces = step_bearing_forces(node.bearing_map, node.model.coupling_names, out)
        node.bearing_pub.publish(node.encode_bearings(k, k * node.step_ns, forces))
    end_ns = (k + 1) * node.step_ns  # the state's values are those at the end of the step
    node.state_pub.publish(node.encode_state(
        out.step, end_ns, out.time_s, out.angle_rad, out.speed_rad_s, out.coupling_torque_nm, out.coupling_loss_power_w,
        out.mesh_displacement_m, out.mesh_velocity_m_s, out.mesh_acceleration_m_s2, out.mesh_force_n))


FAILURE_ACK_WAIT_S = 0.5
"""Longest wait for the acknowledgements before a failure ends the integrator (s)."""


def _wait_acknowledged(node: DrivelineIntegrator, wait_s: float) -> None:
    """Wait up to ``wait_s`` until every reader has acknowledged what was published.

    Published asynchronously (RMW_FASTRTPS_PUBLICATION_MODE, launcher.child_env): a node that exits
    right after its last publish can take that sample with it. A closed-loop run's recorder missed
    the last /driveline/state under load, and a run whose integration failed at step k kept only
    k - 1 states (CI, session 12). So this is done at the end of a run and before a failure ends
    the node."""
    unacked = [p.topic_name for p in (node.clock_pub, node.state_pub, node.bearing_pub)
               if p is not None and not p.wait_for_all_acked(Duration(seconds=wait_s))]
    if unacked:
        node.get_logger().warning(f"not acknowledged by every reader within {wait_s:g} s: "
                                  f"{', '.join(unacked)}")


def _publish_clock(node: DrivelineIntegrator, steps_done: int, wait_s: float = 0.0) -> None:
    """/clock up to the stamp of the newest published state, t_(steps_done), once every reader of
    the states has acknowledged them (waiting up to ``wait_s``; 0: only if they already have).
    Called when a step begins and after the last one (with the run's timeout): a reader on sim time
    thus never gets a /clock before the state it dates has reached it (DDS keeps no order between
    two topics, and a state is larger than a /clock). Every step's /clock is sent, in order, so the
    bag holds one per state, as the ``simulate`` bag does."""
    if steps_done <= node.clock_steps:
        return
    if not node.state_pub.wait_for_all_acked(Duration(seconds=wait_s)):
        return  # not yet: the next step tries again
    for k in range(node.clock_steps + 1, steps_done + 1):
        node.clock_pub.publish(node.encode_clock(k * node.step_ns))
    lag = steps_done - (node.clock_steps + 1)  # steps between state clock_steps+1's publish and its /clock
    node.clock_lag_max_steps = max(node.clock_lag_max_steps, lag)
    n = steps_done - node.clock_steps  # each of the n clocks waited lag, lag-1, ..., 0 steps
    node.clock_lag_sum_steps += n * (n - 1) // 2
    node.clock_steps = steps_done


def lockstep_loop(node: DrivelineIntegrator, executor: Any, stop: StopFlag) -> dict[str, Any]:
    """The lockstep exchange (module docstring); returns the summary counters.

    The stepping clock starts once step 0's inputs are held: each source holds its messages until
    it is matched with all of its readers, so the wait for them is the rest of the DDS discovery
    (0.04-1.9 s on the development VM), reported as ``connect_wall_s``, not stepping time.
    """
    done = 0
    announced = 0  # the inputs of every step < announced have been requested

    def announce(upto: int) -> None:
        nonlocal announced
        while announced < min(upto, node.n_steps):
            node.request_pub.publish(node.encode_clock(announced * node.step_ns))
            announced += 1

    announce(node.lookahead)
    t_connect = time.monotonic()
    if node.n_steps:
        node.wait_for(executor, 0)
    t_start = time.monotonic()
    connect_s = t_start - t_connect
    node.input_wait_s = 0.0  # the wait for step 0 is start-up, not an input wait of the stepping
    next_diag = t_start + 1.0
    node.cpu_window.sample(0)  # the CPU shares on /diagnostics count from the first step, not the start-up
    for k in range(node.n_steps):
        if stop.is_set:
            break
        node.wait_for(executor, k)
        if stop.is_set:
            break
        if announced - (k + 1) < (node.lookahead + 1) // 2:
            announce(k + 1 + node.lookahead)
        _publish_clock(node, k)  # up to state k - 1, the newest published, once acknowledged
        _integrate(node, k, node.excitation.pop(k), node.command.pop(k))
        done = k + 1
        now = time.monotonic()
        if k == 0:
            node.get_logger().info(f"peers connected after {connect_s:.3f} s, first step done")
        if now >= next_diag:
            next_diag = now + 1.0
            wall = now - t_start
            write_progress(node.progress_path, done, node.n_steps)
            node.diag_pub.publish(diagnostic_array(k * node.step_ns, "driveline_integrator", "lockstep", {
                "steps": done, "sim_time_s": done * node.step_ns / convert.NS_PER_S,
                "wall_time_s": round(wall, 3),
                "real_time_factor": round(done * node.step_ns / convert.NS_PER_S / wall, 4),
                **node.cpu_window.sample(done)}))
    wall = time.monotonic() - t_start
    _publish_clock(node, done, node.timeout_s)
    sim_s = done * node.step_ns / convert.NS_PER_S
    return {"steps": done, "sim_time_s": sim_s, "wall_time_s": wall,
            "real_time_factor": sim_s / wall if wall > 0 else 0.0, "connect_wall_s": connect_s}


def write_progress(path: str, done: int, planned: int) -> None:
    """``"<steps done> <steps planned>"`` into ``path`` (parameter ``progress``, the launcher's
    progress line), replaced whole so that a reader never sees half a line; about once a second."""
    if not path:
        return
    tmp = f"{path}.tmp"
    try:
        with open(tmp, "w") as f:
            f.write(f"{done} {planned}\n")
        os.replace(tmp, path)
    except OSError:
        pass  # progress is a courtesy: a full disk must not stop the run


def _request_realtime(node: DrivelineIntegrator) -> None:
    """Realtime: SCHED_FIFO and CPU pinning when asked for; say in the log what the OS refused.

    Not in lockstep: there the integrator never waits for a deadline, so at SCHED_FIFO it holds a
    CPU for the whole run, and a tool that joins later (``topics``, ``echo``, the Foxglove bridge)
    was not served within 20 s on 2 CPUs. The launcher lowers the other nodes' priority instead
    (launcher.LOCKSTEP_HELPER_NICE).
    """
    log = node.get_logger()
    if node.cpu >= 0:
        try:
            os.sched_setaffinity(0, {node.cpu})
            log.info(f"pinned to CPU {node.cpu}")
        except OSError as err:
            log.warning(f"CPU pinning to {node.cpu} refused by the OS: {err}")
    if node.rt_priority > 0:
        try:
            os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(node.rt_priority))
            log.info(f"SCHED_FIFO priority {node.rt_priority}")
        except (OSError, AttributeError) as err:
            log.warning(f"real-time priority {node.rt_priority} refused by the OS: {err}; running at normal priority")
    else:
        log.info("real-time priority not requested (rt_priority = 0): normal scheduling")
    locked = _lock_memory()
    log.info("realtime set-up: " + "; ".join(platform_rt_settings(locked)))


MCL_CURRENT, MCL_FUTURE = 1, 2  # sys/mman.h


def _lock_memory() -> str:
    """mlockall(MCL_CURRENT | MCL_FUTURE): no page fault inside a paced step (an unlocked page of
    the heap or of numba's code can cost milliseconds to fault in). Returns what happened, for the
    log; refused without CAP_IPC_LOCK beyond RLIMIT_MEMLOCK (8 MB by default), which only costs
    the protection."""
    libc = ctypes.CDLL(None, use_errno=True)
    if libc.mlockall(MCL_CURRENT | MCL_FUTURE) == 0:
        return "memory locked (mlockall)"
    return f"memory not locked (mlockall refused: {os.strerror(ctypes.get_errno())})"


def platform_rt_settings(locked: str) -> list[str]:
    """The platform settings a paced run depends on, as they are in effect now (from /proc and
    /sys): RT throttling, isolated CPUs, this process's scheduling and CPUs, memory locking."""
    def read(path: str) -> str:
        try:
            return Path(path).read_text().strip()
        except OSError:
            return "?"

    runtime, period = read("/proc/sys/kernel/sched_rt_runtime_us"), read("/proc/sys/kernel/sched_rt_period_us")
    throttle = "off" if runtime == "-1" else f"{runtime} of {period} us"
    policy = {os.SCHED_OTHER: "SCHED_OTHER", os.SCHED_FIFO: "SCHED_FIFO"}.get(os.sched_getscheduler(0), "other")
    return [f"scheduling {policy}", f"CPUs {sorted(os.sched_getaffinity(0))}",
            f"RT throttling {throttle}", f"isolated CPUs {read('/sys/devices/system/cpu/isolated') or 'none'}", locked]


def _drain_events(node: DrivelineIntegrator, executor: Any) -> None:
    """Run the executor's queued events (input messages, parameter services) without waiting:
    ``spin_once(0)`` runs one queued event, so call it until a call handles no input message (a
    parameter request ends the drain early; the inputs behind it wait for the next step, they
    arrive ``REALTIME_LEAD_STEPS`` ahead), at most ``DRAIN_MAX_EVENTS`` times."""
    for _ in range(DRAIN_MAX_EVENTS):
        before = node.events
        executor.spin_once(timeout_sec=0.0)
        if node.events == before:
            return


def realtime_loop(node: DrivelineIntegrator, executor: Any, stop: StopFlag) -> dict[str, Any]:
    """Wall-clock paced stepping with held inputs (module docstring); returns the summary counters."""
    _request_realtime(node)
    period_s = node.step_ns / convert.NS_PER_S
    pacer = RealtimePacer(period_s, node.n_steps, node.late_policy)  # type: ignore[arg-type]
    late = {"/engine/excitation": 0, "/tcu/command": 0}
    silent: set[str] = set()
    # step 0 is a handshake: its inputs are awaited as in lockstep, then the wall clock takes over
    node.request_pub.publish(node.encode_clock(0))
    if node.external_tcu:  # hold the scenario's command until the external TCU speaks
        node.command.setdefault(0, Held(0, node.scenario.tcu.command))
    node.wait_for(executor, 0)
    if stop.is_set:
        return {"steps": 0, "sim_time_s": 0.0, "wall_time_s": 0.0, "real_time_factor": 0.0}
    held = {"/engine/excitation": node.excitation.pop(0), "/tcu/command": node.command.pop(0)}
    # No automatic garbage collection while paced: a collection can start inside any step, and a
    # full one over the ~10^5 start-up objects of numba, numpy and rclpy takes milliseconds.
    # Start-up objects are frozen out of the collector; the generations are collected by hand in
    # the slack before a deadline (GC_EVERY_STEPS; every GC_FULL_EVERY-th time a full collection,
    # which after the freeze only scans what the run itself created).
    gc.freeze()
    gc.disable()
    node.get_logger().info("first step inputs held; pacing starts")
    node.cpu_window.sample(0)  # the CPU shares on /diagnostics count from the first step, not the start-up
    pacer.start(time.monotonic())
    next_diag = pacer.deadline(0) + 1.0
    for k in range(node.n_steps):
        if k % GC_EVERY_STEPS == 0 and pacer.deadline(k) - time.monotonic() > GC_SLACK_S:
            gc.collect(2 if k % (GC_EVERY_STEPS * GC_FULL_EVERY) == 0 else 1)
        # sleep to the deadline, then handle what arrived meanwhile: one wake-up per step, not one per
        # input message (spin_once with a timeout returns for each event, ~3 per step, issue 13)
        if (remaining := pacer.deadline(k) - time.monotonic()) > 0:
            time.sleep(remaining)
        _drain_events(node, executor)
        if stop.is_set:
            break
        now = time.monotonic()
        pacer.begin_step(k, now)
        if k > 0:
            if k % REALTIME_REQUEST_EVERY == 0:
                node.request_pub.publish(node.encode_clock(k * node.step_ns))
            _publish_clock(node, k)  # up to state k - 1, the newest published, once acknowledged
        for topic, queue in (("/engine/excitation", node.excitation), ("/tcu/command", node.command)):
            external = topic == "/tcu/command" and node.external_tcu
            msg = take_input(queue, k, any_step=external)
            if msg is not None:
                held[topic] = msg
            if held[topic].step < (k - 1 if external else k):
                late[topic] += 1
            if now - node.arrival[topic] > 1.0:
                silent.add(topic)
            else:
                silent.discard(topic)
        _integrate(node, k, held["/engine/excitation"], held["/tcu/command"])
        end = time.monotonic()
        pacer.end_step(k, end)
        if end >= next_diag:
            next_diag = end + 1.0
            ps = pacer.summary()
            values = {"steps": ps.steps, "real_time_factor": round(ps.real_time_factor, 4),
                      "overruns": ps.overruns, "dropped_deadlines": ps.dropped_deadlines,
                      "jitter_p50_ms": round(ps.jitter_p50_ms, 3), "jitter_p99_ms": round(ps.jitter_p99_ms, 3),
                      "jitter_max_ms": round(ps.jitter_max_ms, 3)}
            values.update({f"late_inputs {t}": n for t, n in late.items()})
            values.update(node.cpu_window.sample(ps.steps))
            level = DiagnosticStatus.WARN if silent else DiagnosticStatus.OK
            message = ("silent: " + ", ".join(sorted(silent))) if silent else "realtime"
            node.diag_pub.publish(diagnostic_array(k * node.step_ns, "driveline_integrator", message, values, level))
            write_progress(node.progress_path, ps.steps, node.n_steps)
    gc.enable()
    ps = pacer.summary()
    steps = ps.steps
    _publish_clock(node, steps, node.timeout_s)
    return {"steps": steps, "sim_time_s": steps * period_s, "wall_time_s": steps * period_s / ps.real_time_factor
            if ps.real_time_factor > 0 else 0.0, "real_time_factor": ps.real_time_factor,
            "overruns": ps.overruns, "dropped_deadlines": ps.dropped_deadlines,
            "jitter_p50_ms": ps.jitter_p50_ms, "jitter_p99_ms": ps.jitter_p99_ms, "jitter_max_ms": ps.jitter_max_ms,
            "step_p99_ms": ps.step_p99_ms, "step_max_ms": ps.step_max_ms, "late_inputs": late, "late_policy": node.late_policy,
            **_clock_lag(node)}


def _clock_lag(node: DrivelineIntegrator) -> dict[str, float]:
    """How long /clock trailed the states it dates (it waits for their acknowledgement, module
    docstring), in ms of exchange steps: the mean over every /clock and the longest."""
    step_ms = node.step_ns / 1e6
    return {"clock_lag_mean_ms": node.clock_lag_sum_steps / max(node.clock_steps, 1) * step_ms,
            "clock_lag_max_ms": node.clock_lag_max_steps * step_ms}


def main(args: list[str] | None = None) -> None:
    sys.exit(run_node(DrivelineIntegrator, loop, "driveline_integrator", args))


if __name__ == "__main__":
    main()
