"""housing_estimator: housing acceleration from the batched forces of step k (seed 000 eq. 4-6).

Ports: inputs /driveline/state (step k: ``mesh_force_n`` [sample][mesh]) and, when the FRF set
reads bearing components ``<bearing>_x|y|z``, /driveline/bearing_forces (step k:
``force_n`` [sample][bearing][xyz]); output /housing/acceleration (step k, same stamp,
[sample][channel]). Step k is processed once every input it needs has arrived (the two topics
are joined on ``step``; each arrives in step order). The FRF set is the scenario's ``housing.frf``
file; the shipped ones are synthetic (their name says so and travels in ``frf_set``). The
convolution is streaming (``model.housing.HousingEstimator``): its history carries over from step
to step, so the output equals the offline convolution of the whole run and the ``simulate`` bag.
Messages are held back until every node named in ``readers`` is matched (parameter, default
"driveline_integrator,recorder").
"""

from __future__ import annotations

import sys
from typing import Any

import numpy as np
from rclpy.node import Node

from transmission_sim.model import compile_scenario
from transmission_sim.model.setup import build_housing
from transmission_sim.nodes import convert
from transmission_sim.nodes.qos import STEP_QOS
from transmission_sim.nodes.runtime import (HeldPublisher, StopFlag, load_node_scenario, readers_parameter, run_node,
                                            spin_batched)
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
        self.n_bearings = len(self.housing.bearing_map.bearing_names) if self.housing.bearing_map else 0
        self.received = 0
        self.states: dict[int, Any] = {}  # step -> DrivelineState waiting for its bearing forces
        self.bearings: dict[int, np.ndarray] = {}  # step -> bearing forces waiting for the state
        self.out = HeldPublisher(self, HousingAcceleration, "/housing/acceleration", STEP_QOS,
                                 readers_parameter(self))
        self.sub = self.create_subscription(DrivelineState, "/driveline/state", self._on_state, STEP_QOS)
        if self.housing.bearing_map is not None:
            self.bearing_sub = self.create_subscription(BearingForces, "/driveline/bearing_forces",
                                                        self._on_bearings, STEP_QOS)

    def _on_state(self, msg: Any) -> None:
        self.received += 1
        self.states[int(msg.step)] = msg
        self._drain(int(msg.step))

    def _on_bearings(self, msg: Any) -> None:
        self.received += 1
        n = int(msg.samples_per_step)
        self.bearings[int(msg.step)] = np.asarray(msg.force_n, dtype=np.float64).reshape(n, self.n_bearings, 3)
        self._drain(int(msg.step))

    def _drain(self, step: int) -> None:
        """Process step ``step`` once its state (and bearing forces, with a geometry) are in."""
        if step not in self.states or (self.housing.bearing_map is not None and step not in self.bearings):
            return
        msg = self.states.pop(step)
        forces = self.bearings.pop(step, None)
        acc = self.housing.process(convert.mesh_forces(msg), forces)
        self.out.publish(convert.housing_acceleration_msg(
            HousingAcceleration, step, convert.stamp_ns(msg.header.stamp), self.sample_period_s,
            tuple(self.housing.estimator.output_names), acc, self.housing.frf.name))


def loop(node: HousingEstimatorNode, executor: Any, stop: StopFlag) -> None:
    spin_batched(executor, stop, lambda: node.received, after=node.out.flush)


def main(args: list[str] | None = None) -> None:
    sys.exit(run_node(HousingEstimatorNode, loop, "housing_estimator", args))


if __name__ == "__main__":
    main()
