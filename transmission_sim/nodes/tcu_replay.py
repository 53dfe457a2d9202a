"""tcu_replay: publishes the TCU command of every exchange step.

Ports: input /clock; output /tcu/command (TcuCommand for step k) from the scenario's TCU: a
constant command, a CSV schedule, or a recorded bag replayed with a zero-order hold.
"""

from __future__ import annotations

import sys

from transmission_sim.bag import encoders
from transmission_sim.bag.tcu_replay import tcu_schedule
from transmission_sim.nodes import convert
from transmission_sim.nodes.clock_source import ClockDrivenSource, source_loop
from transmission_sim.nodes.runtime import StopFlag, run_node
from transmission_sim_msgs.msg import TcuCommand


def make_node(stop: StopFlag) -> ClockDrivenSource:
    node = ClockDrivenSource("tcu_replay", "/tcu/command", TcuCommand, stop)
    command_at, encode = tcu_schedule(node.scenario), encoders.TcuCommandEncoder()  # CDR bytes from the arrays

    def make(step: int, t_ns: int) -> bytes:
        cmd = command_at(step, t_ns / convert.NS_PER_S)
        return encode(step, t_ns, cmd.engine_torque_request_nm, cmd.throttle, cmd.brake_pressure_pa,
                      cmd.clutch_names, cmd.clutch_capacity_nm, cmd.sleeve_names, cmd.sleeve_position_m)

    node.make = make
    return node


def main(args: list[str] | None = None) -> None:
    sys.exit(run_node(make_node, source_loop, "tcu_replay", args))


if __name__ == "__main__":
    main()
