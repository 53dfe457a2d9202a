"""housing_estimator: housing acceleration from the batched forces of step k (seed 000 eq. 4-6).

Ports: inputs /driveline/state (step k: ``mesh_force_n`` [sample][mesh]) when the FRF set reads
gear meshes, /driveline/bearing_forces (step k: ``force_n`` [sample][bearing][xyz]) when it reads
bearing components ``<bearing>_x|y|z``; output /housing/acceleration (step k, stamped t_k, the
time of its first sample, as /driveline/bearing_forces; [sample][channel]). Step k is processed once every input it needs has arrived (two topics are
joined on ``step``; each arrives in step order). The FRF set is the scenario's ``housing.frf``
file; the shipped ones are synthetic (their name says so and travels in ``frf_set``). The
convolution is streaming (``model.housing.HousingEstimator``): its history carries over from step
to step, so the output equals the offline convolution of the whole run and the ``simulate`` bag.
The steps completed in one batch of messages (``runtime.spin_batched``) are convolved in one call
(the streaming convolution gives the same bits however the samples are split) and published one
message per step. Messages are held back until every node named in ``readers`` is matched
(parameter, default "driveline_integrator,recorder").
"""

from __future__ import annotations

import sys
from typing import Any

import numpy as np
from rclpy.node import Node

from transmission_sim.bag import encoders
from transmission_sim.model import compile_scenario
from transmission_sim.model.simulator import step_counts
from transmission_sim.model.setup import build_housing
from transmission_sim.nodes import convert
from transmission_sim.nodes.qos import STEP_QOS
from transmission_sim.nodes.runtime import (HeldPublisher, StopFlag, drain, load_node_scenario, readers_parameter,
                                            run_node, spin_batched)
from transmission_sim_msgs.msg import BearingForces, DrivelineState, HousingAcceleration


class HousingEstimatorNode(Node):
    def __init__(self, stop: StopFlag) -> None:
        super().__init__("housing_estimator")
        scenario = load_node_scenario(self)
        model = compile_scenario(scenario)
        self.housing = build_housing(scenario, model)
        if self.housing is None:
            raise ValueError("housing_estimator: the scenario has no housing.frf")
        self.sample_period_s = 1.0 / scenario.run.output_rate_hz
        self.step_ns = int(round(scenario.run.exchange_step_s * convert.NS_PER_S))
        self.n_meshes = len(model.mesh_names)
        self.n_bearings = len(self.housing.bearing_map.bearing_names) if self.housing.bearing_map else 0
        # only the topics the FRF set reads: a bearing-force set never decodes the large DrivelineState
        self.needs = (("/driveline/state",) if self.housing.needs_mesh_forces else ()) + (
            ("/driveline/bearing_forces",) if self.housing.needs_bearing_forces else ())
        self.received = 0
        # runtime.spin_batched: 5 ms of messages per wake-up (2 ms cost about 0.1 ms of CPU per 1 ms step
        # more, issue 13); the integrator's housing_window of 50 steps covers the housing estimator's lag
        self.batch_pause_s = float(self.declare_parameter("batch_pause_s", 0.005).value)
        self.parts: dict[int, dict[str, Any]] = {}  # step -> what has arrived of it
        self.complete: list[tuple[int, int, np.ndarray, np.ndarray | None]] = []  # (step, stamp ns, mesh, bearings)
        self.out = HeldPublisher(self, HousingAcceleration, "/housing/acceleration", STEP_QOS,
                                 readers_parameter(self))
        # raw in, raw out: the inputs are read at their fixed offsets in the CDR bytes of this model's
        # layout (bag.encoders), the output is written the same way
        run = scenario.run
        _, self.samples_per_step = step_counts(run.exchange_step_s, run.substep_s, run.output_rate_hz)
        self.encode = encoders.HousingAccelerationEncoder(self.housing.estimator.output_names, self.sample_period_s,
                                                          self.samples_per_step, self.housing.frf.name)
        if "/driveline/state" in self.needs:
            self.state_layout = encoders.DrivelineStateEncoder.of_model(model, self.sample_period_s,
                                                                        self.samples_per_step)
            self.sub = self.create_subscription(DrivelineState, "/driveline/state", self._on_state, STEP_QOS, raw=True)
        if "/driveline/bearing_forces" in self.needs:
            self.bearing_layout = encoders.BearingForcesEncoder(self.housing.bearing_map.bearing_names,
                                                                self.sample_period_s, self.samples_per_step)
            self.bearing_sub = self.create_subscription(BearingForces, "/driveline/bearing_forces",
                                                        self._on_bearings, STEP_QOS, raw=True)

    def _on_state(self, data: bytes) -> None:
        self.received += 1
        step, force = self.state_layout.decode(data, "step", "mesh_force_n")
        self._arrived(step, "/driveline/state", force.reshape(self.samples_per_step, self.n_meshes))

    def _on_bearings(self, data: bytes) -> None:
        self.received += 1
        step, force = self.bearing_layout.decode(data, "step", "force_n")
        self._arrived(step, "/driveline/bearing_forces", force.reshape(self.samples_per_step, self.n_bearings, 3))

    def _arrived(self, step: int, topic: str, forces: np.ndarray) -> None:
        """Queue step ``step`` once every topic it needs has arrived (each arrives in step order)."""
        parts = self.parts.setdefault(step, {})
        parts[topic] = forces
        if len(parts) < len(self.needs):
            return
        del self.parts[step]
        stamp = step * self.step_ns  # a batch is stamped with its first sample: the start of the step
        n = self.samples_per_step
        mesh = parts["/driveline/state"] if "/driveline/state" in parts else np.zeros((n, self.n_meshes))
        bearings = parts["/driveline/bearing_forces"] if "/driveline/bearing_forces" in parts else (
            np.zeros((n, self.n_bearings, 3)) if self.n_bearings else None)
        self.complete.append((step, stamp, mesh, bearings))

    def flush(self, force: bool = False) -> None:
        """Convolve the queued steps in one call, publish one message per step, send what is held
        (``force``: at a stop, to the readers matched so far)."""
        if self.complete:
            steps = self.complete
            self.complete = []
            mesh = np.concatenate([s[2] for s in steps])
            bearings = np.concatenate([s[3] for s in steps]) if steps[0][3] is not None else None
            acc = self.housing.process(mesh, bearings)
            start = 0
            for step, stamp, m, _ in steps:
                n = m.shape[0]
                self.out.publish(self.encode(step, stamp, acc[start:start + n]))
                start += n
        self.out.flush(force)


def loop(node: HousingEstimatorNode, executor: Any, stop: StopFlag) -> None:
    spin_batched(executor, stop, lambda: node.received, pause_s=node.batch_pause_s, after=node.flush)
    drain(executor, lambda: node.received)  # steps that arrived before a stop are still estimated and sent
    node.flush(force=True)
    print(f"housing_estimator: stopped after {node.received} inputs", flush=True)


def main(args: list[str] | None = None) -> None:
    sys.exit(run_node(HousingEstimatorNode, loop, "housing_estimator", args))


if __name__ == "__main__":
    main()
