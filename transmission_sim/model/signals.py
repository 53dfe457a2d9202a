"""Records exchanged once per exchange step: inputs (engine, TCU) and the step output.

Field names follow the message fields of msg_defs (EngineExcitation, TcuCommand, DrivelineState).
Arrays are float64 and read-only; a :class:`StepOutput` holds fresh arrays the caller may keep.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

__all__ = ["EngineInput", "InitialState", "StepOutput", "TcuInput"]


def _f64(values: Any) -> np.ndarray:
    a = np.array(values, dtype=np.float64).reshape(-1)
    a.setflags(write=False)
    return a


@dataclass(frozen=True)
class EngineInput:
    """Engine excitation in the crank-angle domain (004 eq. 21)::

    T_E = mean_torque_nm + sum_j amplitude_nm[j] * sin(order[j] * theta_crank + phase_rad[j])

    Attributes:
        mean_torque_nm: T_m (N m).
        order: harmonic order per crank revolution (-).
        amplitude_nm: T_pj (N m).
        phase_rad: phi_j (rad).
    """

    mean_torque_nm: float
    order: np.ndarray = field(default_factory=lambda: _f64([]))
    amplitude_nm: np.ndarray = field(default_factory=lambda: _f64([]))
    phase_rad: np.ndarray = field(default_factory=lambda: _f64([]))

    def __post_init__(self) -> None:
        for name in ("order", "amplitude_nm", "phase_rad"):
            object.__setattr__(self, name, _f64(getattr(self, name)))
        if not (len(self.order) == len(self.amplitude_nm) == len(self.phase_rad)):
            raise ValueError(
                f"EngineInput: order, amplitude_nm, phase_rad must have equal lengths, got "
                f"{len(self.order)}, {len(self.amplitude_nm)}, {len(self.phase_rad)}"
            )
        object.__setattr__(self, "mean_torque_nm", float(self.mean_torque_nm))

    def torque_nm(self, crank_angle_rad: float) -> float:
        """T_E (N m) at a crank angle (plain Python, for tests and plots)."""
        return self.mean_torque_nm + float(
            np.sum(self.amplitude_nm * np.sin(self.order * crank_angle_rad + self.phase_rad))
        )  # 004 eq. 21


@dataclass(frozen=True)
class TcuInput:
    """TCU command for one exchange step (fields of TcuCommand.msg).

    The current element set has no actuated clutch, brake or synchronizer, so the driveline
    integrator accepts and ignores it; it is carried so that recorded and replayed commands
    stay aligned with the steps.
    """

    engine_torque_request_nm: float = math.nan
    throttle: float = 0.0
    brake_pressure_pa: float = 0.0
    clutch_names: tuple[str, ...] = ()
    clutch_capacity_nm: np.ndarray = field(default_factory=lambda: _f64([]))
    sleeve_names: tuple[str, ...] = ()
    sleeve_position_m: np.ndarray = field(default_factory=lambda: _f64([]))

    def __post_init__(self) -> None:
        object.__setattr__(self, "clutch_names", tuple(self.clutch_names))
        object.__setattr__(self, "sleeve_names", tuple(self.sleeve_names))
        object.__setattr__(self, "clutch_capacity_nm", _f64(self.clutch_capacity_nm))
        object.__setattr__(self, "sleeve_position_m", _f64(self.sleeve_position_m))
        if len(self.clutch_names) != len(self.clutch_capacity_nm):
            raise ValueError("TcuInput: clutch_names and clutch_capacity_nm must have equal lengths")
        if len(self.sleeve_names) != len(self.sleeve_position_m):
            raise ValueError("TcuInput: sleeve_names and sleeve_position_m must have equal lengths")


@dataclass(frozen=True, eq=False)
class InitialState:
    """State to start (reset) a simulation from.

    Attributes:
        angle_rad: body angles (n_bodies,), model order.
        speed_rad_s: body speeds (n_bodies,).
        rigid_acceleration_rad_s2: acceleration of the engine body in the mean motion (0 when the
            mean torques balance; see ``initial.py``).
    """

    angle_rad: np.ndarray
    speed_rad_s: np.ndarray
    rigid_acceleration_rad_s2: float = 0.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "angle_rad", _f64(self.angle_rad))
        object.__setattr__(self, "speed_rad_s", _f64(self.speed_rad_s))
        if self.angle_rad.shape != self.speed_rad_s.shape:
            raise ValueError("InitialState: angle_rad and speed_rad_s must have the same length")


@dataclass(frozen=True, eq=False)
class StepOutput:
    """Result of exchange step ``step`` (fields of DrivelineState.msg).

    Attributes:
        step: exchange step index k.
        time_s: sim time at the END of the step (s).
        angle_rad, speed_rad_s: body state at the end of the step (n_bodies,).
        coupling_torque_nm, coupling_loss_power_w: per coupling at the end of the step (n_couplings,).
        mesh_displacement_m, mesh_velocity_m_s, mesh_acceleration_m_s2, mesh_force_n: high-rate
            samples (samples_per_step, n_meshes); row q is at ``t_start + q * sample_period_s``.
        sample_period_s: 1 / output_rate_hz (s).
        n_events: number of contact / stage switches located inside the step (exact forms).
    """

    step: int
    time_s: float
    angle_rad: np.ndarray
    speed_rad_s: np.ndarray
    coupling_torque_nm: np.ndarray
    coupling_loss_power_w: np.ndarray
    mesh_displacement_m: np.ndarray
    mesh_velocity_m_s: np.ndarray
    mesh_acceleration_m_s2: np.ndarray
    mesh_force_n: np.ndarray
    sample_period_s: float
    n_events: int = 0

    @property
    def samples_per_step(self) -> int:
        return int(self.mesh_displacement_m.shape[0])
