"""Pure builders: plain values -> rosbags message objects of the simulator topics.

The offline ``simulate`` command writes its bag with these, so it produces the same messages the
ROS nodes publish. Nothing here touches a bag or ROS. Float arrays become contiguous float64
numpy arrays; batched [sample][mesh] (or [sample][bearing][axis], [sample][channel]) arrays are
flattened row-major as the ``.msg`` comments require. Stamps are integer nanoseconds.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import numpy.typing as npt

from transmission_sim.bag.errors import BagError
from transmission_sim.bag.typestore import MSG_PACKAGE, typestore

__all__ = [
    "bearing_forces_msg",
    "clock_msg",
    "diagnostic_array_msg",
    "diagnostic_status",
    "driveline_state_msg",
    "engine_excitation_msg",
    "header",
    "housing_acceleration_msg",
    "tcu_command_msg",
    "time_msg",
    "time_parts",
]

_NS_PER_S = 1_000_000_000

ArrayLike = npt.ArrayLike


def _type(name: str) -> Any:
    return typestore().types[name]


def _f64(values: ArrayLike, what: str) -> npt.NDArray[np.float64]:
    arr = np.ascontiguousarray(np.asarray(values, dtype=np.float64).reshape(-1))
    return arr


def _names(values: Sequence[str], what: str) -> list[str]:
    names = [str(v) for v in values]
    return names


def _check_len(arr: Any, n: int, what: str) -> None:
    if len(arr) != n:
        raise BagError(f"message builder: {what} has {len(arr)} elements, expected {n}")


def time_parts(time_ns: int) -> tuple[int, int]:
    """(sec, nanosec) of builtin_interfaces/Time for a time (ns, >= 0, within int32 seconds)."""
    t = int(time_ns)
    if t < 0:
        raise BagError(f"message time: negative time {t} ns")
    sec, nanosec = divmod(t, _NS_PER_S)
    if sec > 2**31 - 1:
        raise BagError(f"message time: {t} ns does not fit builtin_interfaces/Time")
    return sec, nanosec


def time_msg(time_ns: int) -> Any:
    """builtin_interfaces/Time from a time (ns, >= 0)."""
    sec, nanosec = time_parts(time_ns)
    return _type("builtin_interfaces/msg/Time")(sec=sec, nanosec=nanosec)


def header(stamp_ns: int, frame_id: str = "") -> Any:
    """std_msgs/Header with ``stamp`` = ``stamp_ns`` (ns)."""
    return _type("std_msgs/msg/Header")(stamp=time_msg(stamp_ns), frame_id=frame_id)


def clock_msg(time_ns: int) -> Any:
    """rosgraph_msgs/Clock for sim time ``time_ns`` (ns)."""
    return _type("rosgraph_msgs/msg/Clock")(clock=time_msg(time_ns))


def engine_excitation_msg(
    step: int,
    stamp_ns: int,
    mean_torque_nm: float,
    order: ArrayLike,
    amplitude_nm: ArrayLike,
    phase_rad: ArrayLike,
) -> Any:
    """transmission_sim_msgs/EngineExcitation for step ``step`` (stamp = start of step, ns)."""
    order_a = _f64(order, "order")
    amp = _f64(amplitude_nm, "amplitude_nm")
    phase = _f64(phase_rad, "phase_rad")
    _check_len(amp, len(order_a), "amplitude_nm")
    _check_len(phase, len(order_a), "phase_rad")
    return _type(f"{MSG_PACKAGE}/msg/EngineExcitation")(
        header=header(stamp_ns),
        step=int(step),
        mean_torque_nm=float(mean_torque_nm),
        order=order_a,
        amplitude_nm=amp,
        phase_rad=phase,
    )


def tcu_command_msg(
    step: int,
    stamp_ns: int,
    engine_torque_request_nm: float = float("nan"),
    throttle: float = 0.0,
    brake_pressure_pa: float = 0.0,
    clutches: Mapping[str, float] | None = None,
    sleeves: Mapping[str, float] | None = None,
) -> Any:
    """transmission_sim_msgs/TcuCommand; ``clutches``/``sleeves`` map name -> N m / m."""
    clutches = dict(clutches or {})
    sleeves = dict(sleeves or {})
    return _type(f"{MSG_PACKAGE}/msg/TcuCommand")(
        header=header(stamp_ns),
        step=int(step),
        engine_torque_request_nm=float(engine_torque_request_nm),
        throttle=float(throttle),
        brake_pressure_pa=float(brake_pressure_pa),
        clutch_names=list(clutches),
        clutch_capacity_nm=_f64(list(clutches.values()), "clutch_capacity_nm"),
        sleeve_names=list(sleeves),
        sleeve_position_m=_f64(list(sleeves.values()), "sleeve_position_m"),
    )


def driveline_state_msg(
    step: int,
    stamp_ns: int,
    time_s: float,
    body_names: Sequence[str],
    angle_rad: ArrayLike,
    speed_rad_s: ArrayLike,
    coupling_names: Sequence[str],
    coupling_torque_nm: ArrayLike,
    coupling_loss_power_w: ArrayLike,
    mesh_names: Sequence[str],
    mesh_half_backlash_m: ArrayLike,
    mesh_output_base_radius_m: ArrayLike,
    sample_period_s: float,
    samples_per_step: int,
    mesh_displacement_m: ArrayLike,
    mesh_velocity_m_s: ArrayLike,
    mesh_acceleration_m_s2: ArrayLike,
    mesh_force_n: ArrayLike,
) -> Any:
    """transmission_sim_msgs/DrivelineState.

    Args:
        step: Exchange step index k.
        stamp_ns: Sim time at the start of step k (ns).
        time_s: Sim time at the end of step k (s).
        body_names, angle_rad, speed_rad_s: Per body, model order.
        coupling_names, coupling_torque_nm, coupling_loss_power_w: Per coupling, model order.
        mesh_names, mesh_half_backlash_m, mesh_output_base_radius_m: Per mesh, model order.
        sample_period_s: Period of the batched mesh samples (s).
        samples_per_step: Samples per mesh in this message.
        mesh_displacement_m, mesh_velocity_m_s, mesh_acceleration_m_s2, mesh_force_n:
            Shape (samples_per_step, n_meshes) or already flat row-major.

    Raises:
        BagError: An array length does not match its names / samples_per_step.
    """
    bodies = _names(body_names, "body_names")
    couplings = _names(coupling_names, "coupling_names")
    meshes = _names(mesh_names, "mesh_names")
    n_s = int(samples_per_step)
    fields: dict[str, Any] = {}
    for key, values, n in (
        ("angle_rad", angle_rad, len(bodies)),
        ("speed_rad_s", speed_rad_s, len(bodies)),
        ("coupling_torque_nm", coupling_torque_nm, len(couplings)),
        ("coupling_loss_power_w", coupling_loss_power_w, len(couplings)),
        ("mesh_half_backlash_m", mesh_half_backlash_m, len(meshes)),
        ("mesh_output_base_radius_m", mesh_output_base_radius_m, len(meshes)),
        ("mesh_displacement_m", mesh_displacement_m, n_s * len(meshes)),
        ("mesh_velocity_m_s", mesh_velocity_m_s, n_s * len(meshes)),
        ("mesh_acceleration_m_s2", mesh_acceleration_m_s2, n_s * len(meshes)),
        ("mesh_force_n", mesh_force_n, n_s * len(meshes)),
    ):
        arr = _f64(values, key)
        _check_len(arr, n, key)
        fields[key] = arr
    return _type(f"{MSG_PACKAGE}/msg/DrivelineState")(
        header=header(stamp_ns),
        step=int(step),
        time_s=float(time_s),
        body_names=bodies,
        coupling_names=couplings,
        mesh_names=meshes,
        sample_period_s=float(sample_period_s),
        samples_per_step=n_s,
        **fields,
    )


def bearing_forces_msg(
    step: int,
    stamp_ns: int,
    sample_period_s: float,
    samples_per_step: int,
    bearing_names: Sequence[str],
    force_n: ArrayLike,
) -> Any:
    """transmission_sim_msgs/BearingForces; ``force_n`` shape (samples, bearings, 3) or flat."""
    names = _names(bearing_names, "bearing_names")
    arr = _f64(force_n, "force_n")
    _check_len(arr, int(samples_per_step) * len(names) * 3, "force_n")
    return _type(f"{MSG_PACKAGE}/msg/BearingForces")(
        header=header(stamp_ns),
        step=int(step),
        sample_period_s=float(sample_period_s),
        samples_per_step=int(samples_per_step),
        bearing_names=names,
        force_n=arr,
    )


def housing_acceleration_msg(
    step: int,
    stamp_ns: int,
    sample_period_s: float,
    samples_per_step: int,
    channel_names: Sequence[str],
    acceleration_m_s2: ArrayLike,
    frf_set: str,
) -> Any:
    """transmission_sim_msgs/HousingAcceleration; acceleration shape (samples, channels) or flat."""
    names = _names(channel_names, "channel_names")
    arr = _f64(acceleration_m_s2, "acceleration_m_s2")
    _check_len(arr, int(samples_per_step) * len(names), "acceleration_m_s2")
    return _type(f"{MSG_PACKAGE}/msg/HousingAcceleration")(
        header=header(stamp_ns),
        step=int(step),
        sample_period_s=float(sample_period_s),
        samples_per_step=int(samples_per_step),
        channel_names=names,
        acceleration_m_s2=arr,
        frf_set=str(frf_set),
    )


def diagnostic_status(
    name: str,
    level: int = 0,
    message: str = "",
    hardware_id: str = "",
    values: Mapping[str, str] | None = None,
) -> Any:
    """diagnostic_msgs/DiagnosticStatus; ``level`` 0 OK, 1 WARN, 2 ERROR, 3 STALE."""
    if int(level) not in (0, 1, 2, 3):
        raise BagError(f"message builder: diagnostic level {level!r} not in 0..3")
    kv = _type("diagnostic_msgs/msg/KeyValue")
    return _type("diagnostic_msgs/msg/DiagnosticStatus")(
        level=int(level),
        name=str(name),
        message=str(message),
        hardware_id=str(hardware_id),
        values=[kv(key=str(k), value=str(v)) for k, v in (values or {}).items()],
    )


def diagnostic_array_msg(stamp_ns: int, statuses: Sequence[Any]) -> Any:
    """diagnostic_msgs/DiagnosticArray of ``statuses`` (see :func:`diagnostic_status`)."""
    return _type("diagnostic_msgs/msg/DiagnosticArray")(
        header=header(stamp_ns), status=list(statuses)
    )
