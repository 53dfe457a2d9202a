"""engine_excitation: publishes the engine excitation of every exchange step.

Ports: input /clock; output /engine/excitation (EngineExcitation for step k: mean torque plus
harmonics in the crank-angle domain, 004 eq. 21, from ``Scenario.engine_input``).
"""

from __future__ import annotations

import sys

from transmission_sim.bag import encoders
from transmission_sim.nodes import convert
from transmission_sim.nodes.clock_source import ClockDrivenSource, source_loop
from transmission_sim.nodes.runtime import StopFlag, run_node
from transmission_sim_msgs.msg import EngineExcitation


def make_node(stop: StopFlag) -> ClockDrivenSource:
    node = ClockDrivenSource("engine_excitation", "/engine/excitation", EngineExcitation, stop)
    scenario, encode = node.scenario, encoders.EngineExcitationEncoder()  # CDR bytes straight from the arrays

    def make(step: int, t_ns: int) -> bytes:
        ex = scenario.engine_input(step=step, time_s=t_ns / convert.NS_PER_S)
        return encode(step, t_ns, ex.mean_torque_nm, ex.order, ex.amplitude_nm, ex.phase_rad)

    node.make = make
    return node


def main(args: list[str] | None = None) -> None:
    sys.exit(run_node(make_node, source_loop, "engine_excitation", args))


if __name__ == "__main__":
    main()
