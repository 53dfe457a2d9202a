"""Dynamic transmission error (DTE) and its oscillating component (ODTE), seed 003 eq. 7-8.

- **DTE** (003 eq. 7): the relative displacement at the mesh along the line of action,
  ``DTE = r_1*theta_1 - r_2*theta_2`` (m). It is the gear mesh's ``delta``, recorded in the bag
  as ``/driveline/state`` ``mesh_displacement_m`` (one sample per substep at
  ``output_rate_hz = 1/substep_s``). It includes the half backlash b on the drive flank
  (``DTE = b + deflection`` in contact); the ODTE does not depend on that offset. For a mesh on
  a compliant support (``mesh_support.py``) the mesh deflects by ``delta = DTE - x``, and the DTE
  is ``delta`` plus the support's displacement x, the mesh row ``<mesh>.support``
  (:func:`transmission_error_m`).
- **ODTE** (003 eq. 8): printed, after text extraction, as ``sqrt(1/N sum (DTE_{i+1} - DTE_i)^2)``.
  Read literally that is the RMS of the step-to-step increment, ``~ dt * RMS(d DTE/dt)``,
  which scales with the time step and is not a displacement amplitude. 003 calls the ODTE "the
  oscillating component of the DTE" and compares it with Kahraman & Blankenship's measured
  ``A_rms`` (its Figure 6), the RMS of the DTE about its mean. The bar over the mean was lost
  in extraction; this module uses that reading::

      ODTE_rms = sqrt(1/N * sum_i (DTE_i - mean(DTE))^2)                  (m)

  with the peak-to-peak ``max(DTE) - min(DTE)`` (m) alongside. :func:`dte_increment_rms` gives
  the literal reading for comparison.

N is the number of samples after the transient (003: the last 5e4 of 1e5 steps per frequency).
Plain numpy functions over 1-D arrays; empty input gives NaN.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import numpy.typing as npt

from transmission_sim.analysis.errors import AnalysisError
from transmission_sim.analysis.series import DrivelineSeries, read_mesh_series
from transmission_sim.model.elements.mesh_support import is_support_row, support_row_name

__all__ = [
    "OdteSummary",
    "dte_increment_rms",
    "dynamic_transmission_error",
    "odte_from_bag",
    "odte_peak_to_peak",
    "odte_rms",
    "odte_summary",
    "transmission_error_m",
]


@dataclass(frozen=True)
class OdteSummary:
    """ODTE of one DTE record (m).

    Attributes:
        samples: N, number of DTE samples used.
        mean_m: mean DTE (m), includes the half backlash on the drive flank.
        rms_m: ODTE, RMS of DTE about its mean (m), 003 eq. 8.
        peak_to_peak_m: max - min of DTE (m).
    """

    samples: int
    mean_m: float
    rms_m: float
    peak_to_peak_m: float


def _vector(dte_m: npt.ArrayLike) -> np.ndarray:
    x = np.asarray(dte_m, dtype=np.float64)
    if x.ndim != 1:
        raise ValueError(f"expected a 1-D DTE series, got shape {x.shape}")
    return x


def dynamic_transmission_error(
    radius_1_m: float, angle_1_rad: npt.ArrayLike, radius_2_m: float, angle_2_rad: npt.ArrayLike
) -> np.ndarray:
    """DTE = r_1*theta_1 - r_2*theta_2 (m), 003 eq. 7 (angles about the rigid rotation, or absolute)."""
    return radius_1_m * np.asarray(angle_1_rad, dtype=np.float64) - radius_2_m * np.asarray(
        angle_2_rad, dtype=np.float64
    )  # 003 eq. 7


def odte_rms(dte_m: npt.ArrayLike) -> float:
    """ODTE = sqrt(mean((DTE - mean(DTE))^2)) (m), 003 eq. 8 (reading in the module docstring)."""
    x = _vector(dte_m)
    if x.size == 0:
        return math.nan
    dev = x - x.mean()
    return float(math.sqrt(np.dot(dev, dev) / x.size))  # 003 eq. 8


def odte_peak_to_peak(dte_m: npt.ArrayLike) -> float:
    """max(DTE) - min(DTE) (m); NaN for an empty series."""
    x = _vector(dte_m)
    if x.size == 0:
        return math.nan
    return float(x.max() - x.min())


def dte_increment_rms(dte_m: npt.ArrayLike) -> float:
    """003 eq. 8 as extracted: sqrt(1/(N-1) * sum (DTE_{i+1} - DTE_i)^2) (m per sample step)."""
    x = _vector(dte_m)
    if x.size < 2:
        return math.nan
    inc = np.diff(x)
    return float(math.sqrt(np.dot(inc, inc) / inc.size))  # 003 eq. 8, literal


def odte_summary(dte_m: npt.ArrayLike) -> OdteSummary:
    """N, mean, ODTE RMS and peak-to-peak of one DTE record."""
    x = _vector(dte_m)
    return OdteSummary(
        samples=int(x.size),
        mean_m=float(x.mean()) if x.size else math.nan,
        rms_m=odte_rms(x),
        peak_to_peak_m=odte_peak_to_peak(x),
    )


def transmission_error_m(series: DrivelineSeries, mesh: str) -> np.ndarray:
    """DTE of mesh ``mesh`` per sample (m): its deflection, plus its support's displacement when the
    run has a ``<mesh>.support`` row (the transmission error in series with the support)."""
    names = {m.name for m in series.meshes}
    dte = series.mesh(mesh).displacement_m
    support = support_row_name(mesh)
    return dte + series.mesh(support).displacement_m if support in names else dte


def odte_from_bag(bag_path: Path | str, mesh: str | None = None, skip_s: float | None = None) -> OdteSummary:
    """ODTE of one mesh of a recorded run (``/driveline/state`` ``mesh_displacement_m``).

    Args:
        bag_path: rosbag2 directory.
        mesh: mesh name; default the only mesh of the run.
        skip_s: transient to skip (s); ``None``: the run's ``indices.skip_s``.

    Raises:
        AnalysisError: unreadable bag, unknown mesh, or several meshes and none named.
    """
    series = read_mesh_series(bag_path, skip_s=skip_s)
    if mesh is None:
        gears = [m.name for m in series.meshes if not is_support_row(m.name)]
        if len(gears) != 1:
            raise AnalysisError(f"{series.bag_path}: name the mesh for the ODTE (meshes: {', '.join(gears) or 'none'})")
        mesh = gears[0]
    return odte_summary(transmission_error_m(series, mesh))
