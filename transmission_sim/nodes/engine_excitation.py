"""engine_excitation: publishes the engine excitation of every exchange step.

Ports: input /clock; output /engine/excitation (EngineExcitation for step k: mean torque plus
harmonics in the crank-angle domain, 004 eq. 21, from ``Scenario.engine_input``).
"""

from __future__ import annotations

import sys

from transmission_sim.nodes import convert
from transmission_sim.nodes.clock_source import ClockDrivenSource, source_loop
from transmission_sim.nodes.runtime import StopFlag, run_node
from transmission_sim_msgs.msg import EngineExcitation


def make_node(stop: StopFlag) -> ClockDrivenSource:
    node = ClockDrivenSource("engine_excitation", "/engine/excitation", EngineExcitation, stop)
    scenario = node.scenario
    node.make = lambda step, t_ns: convert.engine_excitation_msg(
        EngineExcitation, step, t_ns, scenario.engine_input(step=step, time_s=t_ns / convert.NS_PER_S))
    return node


def main(args: list[str] | None = None) -> None:
    sys.exit(run_node(make_node, source_loop, "engine_excitation", args))


if __name__ == "__main__":
    main()
