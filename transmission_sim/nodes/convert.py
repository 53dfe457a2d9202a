"""Conversions between rclpy messages and the model's input/output records.

Pure functions apart from the message classes they fill; field names are those of
``msg_defs/msg/*.msg`` and of the rosbags builders in ``transmission_sim.bag.builders``, so a ROS
run and an offline run write the same decoded values.
"""

from __future__ import annotations

import array
from typing import Any

import numpy as np
from builtin_interfaces.msg import Time
from std_msgs.msg import Header

from transmission_sim.bag.tcu_replay import tcu_input_from_msg
from transmission_sim.model import CompiledModel, EngineInput, StepOutput, TcuInput

NS_PER_S = 1_000_000_000


def stamp(time_ns: int) -> Time:
    """builtin_interfaces/Time from integer nanoseconds."""
    sec, nanosec = divmod(int(time_ns), NS_PER_S)
    return Time(sec=sec, nanosec=nanosec)


def stamp_ns(t: Any) -> int:
    """Integer nanoseconds of a builtin_interfaces/Time."""
    return int(t.sec) * NS_PER_S + int(t.nanosec)


def header(time_ns: int) -> Header:
    return Header(stamp=stamp(time_ns), frame_id="")


def _f64(values: Any) -> array.array:
    return array.array("d", np.ascontiguousarray(values, dtype=np.float64).ravel().tobytes())


def engine_excitation_msg(cls: type, step: int, time_ns: int, ex: EngineInput) -> Any:
    msg = cls()
    msg.header = header(time_ns)
    msg.step = int(step)
    msg.mean_torque_nm = float(ex.mean_torque_nm)
    msg.order = _f64(ex.order)
    msg.amplitude_nm = _f64(ex.amplitude_nm)
    msg.phase_rad = _f64(ex.phase_rad)
    return msg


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


def driveline_state_msg(cls: type, time_ns: int, cm: CompiledModel, out: StepOutput) -> Any:
    """DrivelineState of step ``out.step``; ``time_ns`` = sim time at the END of the step, the time
    its scalar values refer to (the batched mesh samples are the ``samples_per_step`` sample
    periods before it, DrivelineState.msg)."""
    msg = cls()
    msg.header = header(time_ns)
    msg.step = int(out.step)
    msg.time_s = float(out.time_s)
    msg.body_names = list(cm.body_names)
    msg.angle_rad = _f64(out.angle_rad)
    msg.speed_rad_s = _f64(out.speed_rad_s)
    msg.coupling_names = list(cm.coupling_names)
    msg.coupling_torque_nm = _f64(out.coupling_torque_nm)
    msg.coupling_loss_power_w = _f64(out.coupling_loss_power_w)
    msg.mesh_names = list(cm.mesh_names)
    msg.mesh_half_backlash_m = _f64(cm.mesh_half_backlash_m)
    msg.mesh_output_base_radius_m = _f64(cm.mesh_output_base_radius_m)
    msg.sample_period_s = float(out.sample_period_s)
    msg.samples_per_step = int(out.mesh_force_n.shape[0])
    msg.mesh_displacement_m = _f64(out.mesh_displacement_m)
    msg.mesh_velocity_m_s = _f64(out.mesh_velocity_m_s)
    msg.mesh_acceleration_m_s2 = _f64(out.mesh_acceleration_m_s2)
    msg.mesh_force_n = _f64(out.mesh_force_n)
    return msg


def bearing_forces_msg(cls: type, time_ns: int, step: int, sample_period_s: float,
                       bearing_names: tuple[str, ...], force_n: np.ndarray) -> Any:
    """BearingForces of one step; ``force_n`` [sample][bearing][xyz] (N, on the housing)."""
    msg = cls()
    msg.header = header(time_ns)
    msg.step = int(step)
    msg.sample_period_s = float(sample_period_s)
    msg.samples_per_step = int(force_n.shape[0])
    msg.bearing_names = list(bearing_names)
    msg.force_n = _f64(force_n)
    return msg


def mesh_forces(msg: Any) -> np.ndarray:
    """Batched mesh forces of a DrivelineState as an array [sample, mesh] (N)."""
    return np.asarray(msg.mesh_force_n, dtype=np.float64).reshape(int(msg.samples_per_step), len(msg.mesh_names))


def housing_acceleration_msg(cls: type, step: int, time_ns: int, sample_period_s: float,
                             channel_names: tuple[str, ...], acc: np.ndarray, frf_set: str) -> Any:
    msg = cls()
    msg.header = header(time_ns)
    msg.step = int(step)
    msg.sample_period_s = float(sample_period_s)
    msg.samples_per_step = int(acc.shape[0])
    msg.channel_names = list(channel_names)
    msg.acceleration_m_s2 = _f64(acc)
    msg.frf_set = frf_set
    return msg
