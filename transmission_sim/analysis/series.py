"""Time series of a recorded run, read from the ``/driveline/state`` topic of a bag.

Two rates:

- step rate (one value per exchange step k, at the END of the step, ``time_s`` of the message):
  body angles and speeds, coupling torques and loss powers;
- sample rate (``samples_per_step`` samples per step, period ``sample_period_s``): per gear mesh
  the relative displacement delta (m), velocity (m/s), acceleration (m/s^2) along the line of
  action and the mesh force F (N).

Sample times: sample i of step k is the state at ``t_i = t_k + i * sample_period_s`` for
i = 0 .. samples_per_step-1, where ``t_k`` is the start of the step: the Simulator writes a
sample at the start of every (substeps / samples)-th substep, so sample 0 is the start-of-step
state (see ``model.simulator``). The header stamp is the END of the step, t_(k+1) = ``time_s``,
the time of the step-rate values (DrivelineState.msg); ``t_k`` = stamp - stamp / (k + 1), exact
in integer nanoseconds on the exchange grid (:func:`step_start_ns`).

``skip_s`` drops the start-up transient: only samples (and steps) with
``t >= t_first + skip_s`` are kept, where ``t_first`` is the start of the first step in the bag
(s). ``skip_s=None`` takes the value the run stored in the bag's
``custom_data`` under :data:`SKIP_KEY` (the scenario's ``indices.skip_s``), else 0.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any, Final

import numpy as np
import numpy.typing as npt

from transmission_sim.analysis.errors import AnalysisError
from transmission_sim.bag import BagError, BagReader

__all__ = ["EXCLUDE_KEY", "SKIP_KEY", "STATE_TOPIC", "DrivelineSeries", "MeshSeries", "read_mesh_series", "stored_skip_s"]

STATE_TOPIC: Final = "/driveline/state"

SKIP_KEY: Final = "indices.skip_s"
EXCLUDE_KEY: Final = "indices.exclude"
"""``custom_data`` key: JSON list of couplings left out of the overall indices (``indices.exclude``)."""
"""``custom_data`` key of metadata.yaml holding the default transient to skip (s, as text)."""

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True)
class MeshSeries:
    """High-rate series of one gear mesh (driver a, driven b; see docs/internal_api.md).

    Attributes:
        name: Mesh (coupling) name.
        time_s: Sample times (s), shape (n,).
        displacement_m: delta = r_a*theta_a - r_b*theta_b (m), > x_b on the drive flank.
        velocity_m_s: d(delta)/dt (m/s).
        acceleration_m_s2: d2(delta)/dt2 (m/s^2).
        force_n: Mesh force along the line of action (N), positive on the drive flank.
        half_backlash_m: x_b (m).
        output_base_radius_m: Base radius r_b of the driven gear (m).
    """

    name: str
    time_s: FloatArray
    displacement_m: FloatArray
    velocity_m_s: FloatArray
    acceleration_m_s2: FloatArray
    force_n: FloatArray
    half_backlash_m: float
    output_base_radius_m: float


@dataclass(frozen=True)
class DrivelineSeries:
    """All series of a run read from one bag.

    Attributes:
        bag_path: The bag read.
        skip_s: Transient skipped (s).
        meshes: Per mesh, model order.
        step_time_s: End-of-step times (s), shape (n_steps,).
        body_names: Bodies, model order.
        angle_rad, speed_rad_s: Shape (n_steps, n_bodies).
        coupling_names: Couplings, model order.
        coupling_torque_nm, coupling_loss_power_w: Shape (n_steps, n_couplings).
    """

    bag_path: Path
    skip_s: float
    meshes: tuple[MeshSeries, ...]
    step_time_s: FloatArray
    body_names: tuple[str, ...]
    angle_rad: FloatArray
    speed_rad_s: FloatArray
    coupling_names: tuple[str, ...]
    coupling_torque_nm: FloatArray
    coupling_loss_power_w: FloatArray

    def mesh(self, name: str) -> MeshSeries:
        """Return the series of mesh ``name``.

        Raises:
            AnalysisError: No such mesh.
        """
        for m in self.meshes:
            if m.name == name:
                return m
        names = ", ".join(m.name for m in self.meshes) or "none"
        raise AnalysisError(f"{self.bag_path}: no mesh {name!r} (meshes: {names})")


def step_start_ns(msg: Any) -> int:
    """Start t_k (ns) of the step of a DrivelineState, whose stamp is its end t_(k+1) = (k+1) dt:
    stamp - stamp // (k + 1)."""
    end_ns = int(msg.header.stamp.sec) * 1_000_000_000 + int(msg.header.stamp.nanosec)
    return end_ns - end_ns // (int(msg.step) + 1)


def _seconds(time_ns: int) -> float:
    """``sec + nanosec * 1e-9`` of a stamp, the form the time axes have always been built in."""
    sec, nanosec = divmod(time_ns, 1_000_000_000)
    return sec + nanosec * 1e-9


def stored_skip_s(path: Path, custom_data: dict[str, str]) -> float:
    """The run's ``indices.skip_s`` as recorded in metadata.yaml (:data:`SKIP_KEY`), else 0 (s)."""
    stored = custom_data.get(SKIP_KEY, "0")
    try:
        return float(stored)
    except ValueError as err:
        raise AnalysisError(f"{path}: metadata.yaml custom_data {SKIP_KEY!r} = {stored!r} is not a number") from err


def read_mesh_series(bag_path: Path | str, skip_s: float | None = 0.0) -> DrivelineSeries:
    """Read the ``/driveline/state`` series of a bag.

    Args:
        bag_path: rosbag2 directory.
        skip_s: Transient to skip from the start of the run (s, >= 0); ``None``: the bag's
            ``custom_data[SKIP_KEY]`` if present, else 0.

    Raises:
        AnalysisError: The bag cannot be read, has no ``/driveline/state`` messages, the names or
            batch sizes change between messages, or nothing is left after ``skip_s``.
    """
    path = Path(bag_path)
    try:
        with BagReader(path) as reader:
            if skip_s is None:
                skip_s = stored_skip_s(path, reader.custom_data)
            if not skip_s >= 0.0:
                raise AnalysisError(f"{path}: skip_s must be >= 0 s, got {skip_s!r}")
            msgs = [m for _, _, m in reader.messages([STATE_TOPIC])]
    except BagError as err:
        raise AnalysisError(str(err)) from err
    if not msgs:
        raise AnalysisError(f"{path}: topic {STATE_TOPIC!r} has no messages")

    first = msgs[0]
    body_names = tuple(first.body_names)
    coupling_names = tuple(first.coupling_names)
    mesh_names = tuple(first.mesh_names)
    n_mesh = len(mesh_names)
    x_b = np.asarray(first.mesh_half_backlash_m, dtype=np.float64)
    r_out = np.asarray(first.mesh_output_base_radius_m, dtype=np.float64)
    t_first = _seconds(step_start_ns(first))
    t_skip = t_first + float(skip_s)

    step_t, angles, speeds, torques, losses = [], [], [], [], []
    sample_t: list[FloatArray] = []
    batches: dict[str, list[FloatArray]] = {
        "mesh_displacement_m": [],
        "mesh_velocity_m_s": [],
        "mesh_acceleration_m_s2": [],
        "mesh_force_n": [],
    }
    for msg in msgs:
        where = f"{path}: {STATE_TOPIC} step {msg.step}"
        if (
            tuple(msg.body_names) != body_names
            or tuple(msg.coupling_names) != coupling_names
            or tuple(msg.mesh_names) != mesh_names
        ):
            raise AnalysisError(f"{where}: body, coupling or mesh names differ from step "
                                f"{first.step}")
        n_s = int(msg.samples_per_step)
        for key in batches:
            if len(getattr(msg, key)) != n_s * n_mesh:
                raise AnalysisError(
                    f"{where}: {key} has {len(getattr(msg, key))} values, expected "
                    f"samples_per_step*len(mesh_names) = {n_s}*{n_mesh}"
                )
        if msg.time_s >= t_skip:
            step_t.append(msg.time_s)
            angles.append(msg.angle_rad)
            speeds.append(msg.speed_rad_s)
            torques.append(msg.coupling_torque_nm)
            losses.append(msg.coupling_loss_power_w)
        if n_s == 0 or n_mesh == 0:
            continue
        t = _seconds(step_start_ns(msg)) + np.arange(n_s) * msg.sample_period_s
        keep = t >= t_skip
        if not keep.any():
            continue
        sample_t.append(t[keep])
        for key, out in batches.items():
            out.append(np.asarray(getattr(msg, key), dtype=np.float64).reshape(n_s, n_mesh)[keep])

    if not step_t and not sample_t:
        raise AnalysisError(
            f"{path}: nothing left after skipping {skip_s} s (run ends at "
            f"{msgs[-1].time_s} s)"
        )

    def stack(rows: list[FloatArray], n: int) -> FloatArray:
        return np.asarray(rows, dtype=np.float64).reshape(len(rows), n)

    time_s = np.concatenate(sample_t) if sample_t else np.zeros(0)
    cols = {
        k: (np.concatenate(v) if v else np.zeros((0, n_mesh))) for k, v in batches.items()
    }
    meshes = tuple(
        MeshSeries(
            name=name,
            time_s=time_s,
            displacement_m=np.ascontiguousarray(cols["mesh_displacement_m"][:, j]),
            velocity_m_s=np.ascontiguousarray(cols["mesh_velocity_m_s"][:, j]),
            acceleration_m_s2=np.ascontiguousarray(cols["mesh_acceleration_m_s2"][:, j]),
            force_n=np.ascontiguousarray(cols["mesh_force_n"][:, j]),
            half_backlash_m=float(x_b[j]),
            output_base_radius_m=float(r_out[j]),
        )
        for j, name in enumerate(mesh_names)
    )
    return DrivelineSeries(
        bag_path=path,
        skip_s=float(skip_s),
        meshes=meshes,
        step_time_s=np.asarray(step_t, dtype=np.float64),
        body_names=body_names,
        angle_rad=stack(angles, len(body_names)),
        speed_rad_s=stack(speeds, len(body_names)),
        coupling_names=coupling_names,
        coupling_torque_nm=stack(torques, len(coupling_names)),
        coupling_loss_power_w=stack(losses, len(coupling_names)),
    )
