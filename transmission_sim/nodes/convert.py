"""Conversions between rclpy messages and the model's input records.

Pure functions apart from the message classes they fill; field names are those of
``msg_defs/msg/*.msg`` and of the rosbags builders in ``transmission_sim.bag.builders``, so a ROS
run and an offline run write the same decoded values. The high-rate messages are not built here:
the nodes publish the CDR bytes of ``transmission_sim.bag.encoders`` (issue 13); what is left is
the TcuCommand of the closed-loop controller and the external-TCU latency benchmark, the Header
of the diagnostics, and the inputs the integrator takes from decoded messages.
"""

from __future__ import annotations

import array
from typing import Any

import numpy as np
from builtin_interfaces.msg import Time
from std_msgs.msg import Header

from transmission_sim.bag.tcu_replay import tcu_input_from_msg
from transmission_sim.model import EngineInput, TcuInput

NS_PER_S = 1_000_000_000


def stamp(time_ns: int) -> Time:
    """builtin_interfaces/Time from integer nanoseconds."""
    sec, nanosec = divmod(int(time_ns), NS_PER_S)
    return Time(sec=sec, nanosec=nanosec)


def header(time_ns: int) -> Header:
    return Header(stamp=stamp(time_ns), frame_id="")


def _f64(values: Any) -> array.array:
    return array.array("d", np.ascontiguousarray(values, dtype=np.float64).ravel().tobytes())


def engine_input(msg: Any) -> EngineInput:
    return EngineInput(
        mean_torque_nm=float(msg.mean_torque_nm),
        order=np.asarray(msg.order, dtype=np.float64),
        amplitude_nm=np.asarray(msg.amplitude_nm, dtype=np.float64),
        phase_rad=np.asarray(msg.phase_rad, dtype=np.float64),
    )


def tcu_command_msg(cls: type, step: int, time_ns: int, cmd: TcuInput) -> Any:
    msg = cls()
    msg.header = header(time_ns)
    msg.step = int(step)
    msg.engine_torque_request_nm = float(cmd.engine_torque_request_nm)
    msg.throttle = float(cmd.throttle)
    msg.brake_pressure_pa = float(cmd.brake_pressure_pa)
    msg.clutch_names = list(cmd.clutch_names)
    msg.clutch_capacity_nm = _f64(cmd.clutch_capacity_nm)
    msg.sleeve_names = list(cmd.sleeve_names)
    msg.sleeve_position_m = _f64(cmd.sleeve_position_m)
    return msg


tcu_input = tcu_input_from_msg  # TcuCommand (rclpy or rosbags object) -> TcuInput
