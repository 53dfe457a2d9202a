"""housing_estimator: housing acceleration from the batched mesh forces of /driveline/state.

Ports: input /driveline/state (step k: ``mesh_force_n`` [sample][mesh]); output
/housing/acceleration (step k, same stamp, [sample][channel]). The FRF set is the scenario's
``housing.frf`` file; the shipped one is synthetic (its name says so and travels in ``frf_set``).
The convolution is streaming (``model.housing.HousingEstimator``): its history carries over from
step to step, so the output equals the offline convolution of the whole run. Messages are held
back until every node named in ``readers`` is matched (parameter, default "driveline_integrator,recorder").
"""

from __future__ import annotations

import sys
from typing import Any

from rclpy.node import Node

from transmission_sim.model import compile_scenario
from transmission_sim.model.housing import HousingEstimator, load_frf_set
from transmission_sim.nodes import convert
from transmission_sim.nodes.qos import STEP_QOS
from transmission_sim.nodes.runtime import (HeldPublisher, StopFlag, load_node_scenario, readers_parameter, run_node,
                                            spin_batched)
from transmission_sim_msgs.msg import DrivelineState, HousingAcceleration


class HousingEstimatorNode(Node):
    def __init__(self, stop: StopFlag) -> None:
        super().__init__("housing_estimator")
        scenario = load_node_scenario(self)
        model = compile_scenario(scenario)
        self.frf = load_frf_set(scenario.housing.frf)
        self.sample_period_s = 1.0 / scenario.run.output_rate_hz
        self.estimator = HousingEstimator(self.frf, model.mesh_names, self.sample_period_s)
        self.received = 0
        self.out = HeldPublisher(self, HousingAcceleration, "/housing/acceleration", STEP_QOS,
                                 readers_parameter(self))
        self.sub = self.create_subscription(DrivelineState, "/driveline/state", self._on_state, STEP_QOS)

    def _on_state(self, msg: Any) -> None:
        self.received += 1
        acc = self.estimator.process(convert.mesh_forces(msg))
        self.out.publish(convert.housing_acceleration_msg(
            HousingAcceleration, int(msg.step), convert.stamp_ns(msg.header.stamp), self.sample_period_s,
            tuple(self.estimator.output_names), acc, self.frf.name))


def loop(node: HousingEstimatorNode, executor: Any, stop: StopFlag) -> None:
    spin_batched(executor, stop, lambda: node.received, after=node.out.flush)


def main(args: list[str] | None = None) -> None:
    sys.exit(run_node(HousingEstimatorNode, loop, "housing_estimator", args))


if __name__ == "__main__":
    main()
