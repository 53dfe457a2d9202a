"""Offline run of a scenario: the same physics and the same bag as ``run``, without ROS.

Order inside exchange step k (identical to the lockstep ROS run)::

    excitation[k] = Scenario.engine_input(k, t_k)          (engine_excitation node)
    command[k]    = tcu_schedule(scenario)(k, t_k)          (tcu_replay node), or with
                    tcu.kind controller: controller.command(k, out[k - 1])   (tcu_controller node)
    out = Simulator.step(excitation[k], command[k])         (driveline_integrator node)
    state[k], stamped t_(k+1): the values at the end of the step; then /clock = t_(k+1)
    bearings[k]   = step_bearing_forces(out)                   (driveline_integrator node, with a geometry)
    housing[k]    = HousingChannel.process(out.mesh_force_n, bearings[k])   (housing_estimator node)

Every message is serialized by ``bag.encoders`` (CDR straight from the arrays, the bytes rosbags
writes) and written with its stamp as log time into a rosbag2 MCAP bag through ``bag.BagWriter``: the time its values refer to (t_k for the inputs of step k and the batches
that start at t_k, t_(k+1) for the state at the end of step k and /clock), so
``indices`` and ``report`` cannot tell the two apart, and lockstep ROS runs can be checked
against this one value by value. Ctrl-C finalizes the bag with the steps done so far. The messages
are built and written by one background thread (``bag.background``), in order, while the next
step integrates with the GIL released; a step's messages are handed over in one piece.
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from transmission_sim.analysis.series import EXCLUDE_KEY, SKIP_KEY
from transmission_sim.bag import TOPICS, BagWriter, encoders
from transmission_sim.bag.background import BackgroundWriter
from transmission_sim.bag.run_end import COMPLETE, run_end_data
from transmission_sim.bag.tcu_replay import tcu_schedule
from transmission_sim.control import closed_loop_tcu
from transmission_sim.model import build_simulator, compile_scenario
from transmission_sim.model.setup import build_housing
from transmission_sim.model.actuation import Actuation
from transmission_sim.model.bearings import bearing_map_of, step_bearing_forces

NS_PER_S = 1_000_000_000


@dataclass(frozen=True)
class SimulateSummary:
    steps: int
    sim_time_s: float
    wall_time_s: float
    bag_path: Path
    interrupted: bool

    @property
    def real_time_factor(self) -> float:
        return self.sim_time_s / self.wall_time_s if self.wall_time_s > 0 else 0.0


def run_topics(scenario: Any) -> list[str]:
    """The topics a run of ``scenario`` publishes and records, in :data:`TOPICS` order: every run
    has the clock, inputs, state and (nodes only) diagnostics; ``/driveline/bearing_forces`` only
    with a model ``geometry:`` (000 eq. 2-3), ``/housing/acceleration`` only with ``housing.frf``.
    No topic is created that could never carry a message (issue 12)."""
    absent = set()
    if scenario.model.geometry is None:
        absent.add("/driveline/bearing_forces")
    if scenario.housing.frf is None:
        absent.add("/housing/acceleration")
    return [t for t in TOPICS if t not in absent]


def run_metadata(scenario: Any, overrides: dict[str, Any] | None = None) -> dict[str, str]:
    """``custom_data`` written into metadata.yaml of every bag: what made it, how to index it."""
    return {
        "transmission_sim.scenario": str(scenario.name),
        "transmission_sim.scenario_path": str(scenario.source_path),
        "transmission_sim.overrides": json.dumps(overrides or {}, sort_keys=True),
        SKIP_KEY: repr(float(scenario.indices.skip_s)),
        EXCLUDE_KEY: json.dumps(list(scenario.indices.exclude)),
    }


def simulate(scenario: Any, out: Path, progress: Callable[[int, int], None] | None = None,
             overrides: dict[str, Any] | None = None) -> SimulateSummary:
    """Run ``scenario`` offline into the bag directory ``out`` (must not exist)."""
    run = scenario.run
    model = compile_scenario(scenario)
    sim = build_simulator(scenario, model)
    loop = closed_loop_tcu(scenario, model)  # tcu.kind controller: command k from the output of step k - 1
    command_at = tcu_schedule(scenario) if loop is None else loop.command_at
    sample_period_s = 1.0 / run.output_rate_hz
    housing = build_housing(scenario, model)  # None without housing.frf
    step_ns = int(round(run.exchange_step_s * NS_PER_S))
    n_steps = int(round(run.duration_s / run.exchange_step_s))
    bmap = housing.bearing_map if housing is not None else bearing_map_of(model)  # 000 eq. 2-3, with a geometry
    check = Actuation(model)  # every command validated before anything is written (ModelError)
    for k in range(n_steps if loop is None else 0):  # closed-loop commands are checked by each step
        check.update(command_at(k, k * step_ns / NS_PER_S), k)

    done = 0
    interrupted = False
    t0 = time.monotonic()
    with BagWriter(out) as writer:
        for topic in run_topics(scenario):  # as the recorder, but /diagnostics, which only nodes publish
            if topic != "/diagnostics":
                writer.add_topic(topic, TOPICS[topic])
        for key, value in run_metadata(scenario, overrides).items():
            writer.set_custom_data(key, value)
        end = COMPLETE
        bg = BackgroundWriter(writer)  # builds and writes the messages while the next step integrates
        raised = False  # the loop itself raised (that error propagates, not a later one of the thread)
        # CDR straight from the arrays (bag.encoders): the bytes rosbags would write for these messages
        encode_excitation, encode_command = encoders.EngineExcitationEncoder(), encoders.TcuCommandEncoder()
        encode_clock = encoders.ClockEncoder()
        encode_state = encoders.DrivelineStateEncoder.of_model(model, sim.sample_period_s, sim.samples_per_step)
        encode_bearings = (encoders.BearingForcesEncoder(bmap.bearing_names, sim.sample_period_s, sim.samples_per_step)
                           if bmap is not None else None)
        encode_housing = (encoders.HousingAccelerationEncoder(housing.estimator.output_names, sample_period_s,
                                                              sim.samples_per_step, housing.frf.name)
                          if housing is not None else None)

        def _step_messages(k: int, ex: Any, cmd: Any, out_k: Any) -> Iterator[tuple[str, int, bytes]]:
            """The messages of step k in the order the nodes publish them, each built when the
            previous one is written (a failure leaves the earlier ones of the step in the bag)."""
            t_ns, end_ns = k * step_ns, (k + 1) * step_ns  # the state's values are those at the end of the step
            yield "/engine/excitation", t_ns, encode_excitation(k, t_ns, ex.mean_torque_nm, ex.order, ex.amplitude_nm,
                                                                ex.phase_rad)
            yield "/tcu/command", t_ns, encode_command(
                k, t_ns, cmd.engine_torque_request_nm, cmd.throttle, cmd.brake_pressure_pa, cmd.clutch_names,
                cmd.clutch_capacity_nm, cmd.sleeve_names, cmd.sleeve_position_m)
            yield "/driveline/state", end_ns, encode_state(
                k, end_ns, out_k.time_s, out_k.angle_rad, out_k.speed_rad_s, out_k.coupling_torque_nm,
                out_k.coupling_loss_power_w, out_k.mesh_displacement_m, out_k.mesh_velocity_m_s,
                out_k.mesh_acceleration_m_s2, out_k.mesh_force_n)
            yield "/clock", end_ns, encode_clock(end_ns)  # the newest state's time
            forces = None  # bearing forces (driveline_integrator node), housing acceleration (housing_estimator)
            if bmap is not None:
                forces = step_bearing_forces(bmap, model.coupling_names, out_k)
                yield "/driveline/bearing_forces", t_ns, encode_bearings(k, t_ns, forces)
            if housing is not None:
                yield "/housing/acceleration", t_ns, encode_housing(k, t_ns, housing.process(out_k.mesh_force_n, forces))

        try:
            for k in range(n_steps):
                t_ns = k * step_ns
                t_s = t_ns / NS_PER_S
                ex = scenario.engine_input(step=k, time_s=t_s)
                cmd = command_at(k, t_s)
                out_k = sim.step(ex, cmd)  # first: a step that fails leaves no message of it in the bag
                if loop is not None:
                    loop.observe(out_k)
                bg.submit_many(k, _step_messages, k, ex, cmd, out_k)  # one hand-over per step (issue 13)
                done = k + 1
                if progress is not None:
                    progress(done, n_steps)
        except KeyboardInterrupt:
            interrupted = True
            end = "interrupted (SIGINT)"
        except BaseException as err:  # the bag keeps the steps before the failure and says so
            raised = True
            done = done if bg.failed_step is None else min(done, bg.failed_step)  # a message of that step failed
            end = f"failed at step {done}: " + " ".join(str(err).split())
            raise
        finally:
            late: BaseException | None = None
            try:
                bg.close()  # everything submitted is written before the run's end is recorded
            except BaseException as err:  # a message of the last steps failed in the writer thread
                late = err
                done = min(done, bg.failed_step if bg.failed_step is not None else done)
                end = f"failed at step {done}: " + " ".join(str(err).split())
            for key, value in run_end_data(end, done, n_steps).items():
                writer.set_custom_data(key, value)
            if late is not None and not raised and not interrupted:
                raise late
    wall = time.monotonic() - t0
    return SimulateSummary(done, done * step_ns / NS_PER_S, wall, Path(out), interrupted)
