"""Gear-rattle indices per mesh, from the high-rate mesh series of a bag (pure numpy).

For each gear mesh with half backlash x_b, relative displacement delta (m), relative velocity
v = d(delta)/dt (m/s), relative acceleration a = d2(delta)/dt2 (m/s^2), mesh force F (N) and
driven-gear base radius r_b (m):

- **Mesh force** mean / max / min (N), **relative displacement** min / max (m; mm in the text
  table), as seed 004 Table 4.
- **Contact sets** (each sample belongs to exactly one):
  drive flank C+ = {delta > x_b}, free flight G = {|delta| <= x_b}, coast flank C- = {delta < -x_b}.
- **Impacts**: an impact is an entry into a contact set: sample i is a drive-flank impact if
  delta_i in C+ and delta_{i-1} not in C+ (it came from G, or crossed the whole gap from C-
  within one sample), likewise for the coast flank. ``impact_count`` = drive + coast impacts.
  The first sample is never an impact (its history is unknown).
- **Impact condition** (seed 004 Tables 4-5, 002 Section 3.2):
  - ``"double-sided"``: both C+ and C- are visited (the teeth touch both flanks);
  - ``"single-sided"``: exactly one of C+, C- is visited and ``impact_count >= 1`` (the pair
    leaves that flank into G and re-impacts the same flank);
  - ``"none"``: no impact: the pair stays on one flank throughout (C- or C+ only, never in G),
    floats in G without touching, or only leaves contact once without coming back.
  A transient that ends in contact counts as one impact: skip it with ``skip_s``.
- **Peak-to-peak relative acceleration**: ``max(a) - min(a)`` along the line of action (m/s^2,
  seed 004 Table 5), and the driven gear's angular relative acceleration ``(max(a) - min(a)) / r_b``
  (rad/s^2, seed 004 Table 2 reports theta_ddot_p on a peak-to-peak basis). Seed 004 removes the
  engine firing orders from *measured* signals before taking peak-to-peak; no filtering is
  applied here.
- **Rattle index** (seed 002 eq. 22-23): meshing power dP = F * v (W), RI = RMS(dP) =
  sqrt(mean(dP^2)) over the samples (W).
- **Overall rattle index** (seed 002 eq. 24, as printed): RI_overall = sqrt(sum_i RI_i), the
  square root of the sum of the per-mesh indices (unit W^(1/2)). Taken literally from the paper;
  it ranks runs the same way as sum_i RI_i.
- **Power loss**: mean over the retained steps of ``coupling_loss_power_w`` of the coupling that
  carries the mesh's name (W); NaN when the bag has no such coupling. The total is the mean over
  steps of the sum over all couplings (the system power loss P_d of seed 002 eq. 25 as far as the
  model reports dissipation).
- **Dynamic transmission error** (003 eq. 7-8, 001 Figures 12-15): ``DTE = r_a*theta_a - r_b*theta_b``
  per sample (m): the mesh's delta, plus the support displacement of a mesh on a compliant support
  (``odte.transmission_error_m``); its mean, RMS about the mean (the ODTE) and peak-to-peak (m; um
  in the text table). Support rows (``<mesh>.support``) have their own row but stay out of the
  overall rattle index.
"""

from __future__ import annotations

import json
import math
from collections.abc import Collection
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np
import numpy.typing as npt

from transmission_sim.analysis.errors import AnalysisError
from transmission_sim.analysis.odte import odte_summary, transmission_error_m
from transmission_sim.analysis.series import EXCLUDE_KEY, DrivelineSeries, MeshSeries, read_mesh_series
from transmission_sim.bag.reader import BagReader
from transmission_sim.model.elements.mesh_support import is_support_row

__all__ = [
    "ImpactCondition",
    "ImpactSummary",
    "IndexTable",
    "MeshIndices",
    "classify_impacts",
    "contact_state",
    "indices_from_bag",
    "indices_of_mesh",
    "mesh_indices",
    "overall_rattle_index",
    "peak_to_peak",
    "rattle_index",
]

ImpactCondition = Literal["none", "single-sided", "double-sided"]

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True)
class ImpactSummary:
    """Contact and impact counts of one displacement series.

    Attributes:
        condition: ``"none"``, ``"single-sided"`` or ``"double-sided"`` (module docstring).
        drive_impacts: Entries into C+ = {delta > x_b}.
        coast_impacts: Entries into C- = {delta < -x_b}.
        drive_fraction, free_fraction, coast_fraction: Share of samples in C+, G, C- (-).
    """

    condition: ImpactCondition
    drive_impacts: int
    coast_impacts: int
    drive_fraction: float
    free_fraction: float
    coast_fraction: float

    @property
    def impact_count(self) -> int:
        """Total number of impacts (entries into contact)."""
        return self.drive_impacts + self.coast_impacts


def contact_state(displacement_m: npt.ArrayLike, half_backlash_m: float) -> npt.NDArray[np.int8]:
    """Return per sample +1 (delta > x_b, drive flank), 0 (|delta| <= x_b), -1 (delta < -x_b)."""
    delta = np.asarray(displacement_m, dtype=np.float64)
    x_b = float(half_backlash_m)
    if not x_b >= 0.0:
        raise AnalysisError(f"half backlash must be >= 0 m, got {x_b!r}")
    state = np.zeros(delta.shape, dtype=np.int8)
    state[delta > x_b] = 1
    state[delta < -x_b] = -1
    return state


def classify_impacts(displacement_m: npt.ArrayLike, half_backlash_m: float) -> ImpactSummary:
    """Classify the contact history of a relative displacement series (module docstring).

    Args:
        displacement_m: delta samples (m), in time order.
        half_backlash_m: x_b (m).
    """
    state = contact_state(displacement_m, half_backlash_m)
    n = state.size
    if n == 0:
        return ImpactSummary("none", 0, 0, math.nan, math.nan, math.nan)
    prev, cur = state[:-1], state[1:]
    drive = int(np.count_nonzero((cur == 1) & (prev != 1)))
    coast = int(np.count_nonzero((cur == -1) & (prev != -1)))
    visits_drive = bool(np.any(state == 1))
    visits_coast = bool(np.any(state == -1))
    condition: ImpactCondition
    if visits_drive and visits_coast:
        condition = "double-sided"
    elif (visits_drive or visits_coast) and drive + coast >= 1:
        condition = "single-sided"
    else:
        condition = "none"
    return ImpactSummary(
        condition=condition,
        drive_impacts=drive,
        coast_impacts=coast,
        drive_fraction=float(np.count_nonzero(state == 1)) / n,
        free_fraction=float(np.count_nonzero(state == 0)) / n,
        coast_fraction=float(np.count_nonzero(state == -1)) / n,
    )


def peak_to_peak(values: npt.ArrayLike) -> float:
    """``max - min`` of the samples (same unit); NaN for an empty series."""
    x = np.asarray(values, dtype=np.float64)
    if x.size == 0:
        return math.nan
    return float(np.max(x) - np.min(x))


def rattle_index(force_n: npt.ArrayLike, velocity_m_s: npt.ArrayLike) -> float:
    """RI = RMS(F * v) (W), seed 002 eq. 22-23; NaN for an empty series.

    Raises:
        AnalysisError: The two series differ in length.
    """
    f = np.asarray(force_n, dtype=np.float64)
    v = np.asarray(velocity_m_s, dtype=np.float64)
    if f.shape != v.shape:
        raise AnalysisError(f"force ({f.shape}) and velocity ({v.shape}) differ in shape")
    if f.size == 0:
        return math.nan
    power_w = f * v
    return float(np.sqrt(np.mean(power_w * power_w)))


def overall_rattle_index(rattle_indices_w: npt.ArrayLike) -> float:
    """RI_overall = sqrt(sum_i RI_i) (W^(1/2)), seed 002 eq. 24 as printed."""
    ri = np.asarray(rattle_indices_w, dtype=np.float64)
    if ri.size == 0:
        return math.nan
    return float(np.sqrt(np.sum(ri)))


@dataclass(frozen=True)
class MeshIndices:
    """Indices of one gear mesh (see the module docstring for definitions)."""

    name: str
    half_backlash_m: float
    force_mean_n: float
    force_max_n: float
    force_min_n: float
    displacement_min_m: float
    displacement_max_m: float
    impact_condition: ImpactCondition
    impact_count: int
    drive_impacts: int
    coast_impacts: int
    free_fraction: float
    rel_acceleration_ptp_m_s2: float
    rel_acceleration_ptp_rad_s2: float
    rattle_index_w: float
    power_loss_w: float
    dte_mean_m: float = math.nan  # transmission error r_a theta_a - r_b theta_b (+ support, odte.py): mean (m)
    dte_rms_m: float = math.nan   # ... RMS about its mean, the ODTE of 003 eq. 8 (m)
    dte_ptp_m: float = math.nan   # ... peak-to-peak (m)


def _stat(fn: Any, x: FloatArray) -> float:
    return float(fn(x)) if x.size else math.nan


def indices_of_mesh(mesh: MeshSeries, power_loss_w: float = math.nan, dte_m: Any = None) -> MeshIndices:
    """Compute the indices of one mesh series.

    Args:
        mesh: The high-rate series.
        power_loss_w: Mean loss power of the mesh coupling (W), NaN if unknown.
        dte_m: Its transmission error per sample (m, ``odte.transmission_error_m``); default the
            mesh's own displacement (a rigidly supported mesh).
    """
    dte = odte_summary(mesh.displacement_m if dte_m is None else dte_m)
    impacts = classify_impacts(mesh.displacement_m, mesh.half_backlash_m)
    ptp = peak_to_peak(mesh.acceleration_m_s2)
    r_out = mesh.output_base_radius_m
    return MeshIndices(
        name=mesh.name,
        half_backlash_m=mesh.half_backlash_m,
        force_mean_n=_stat(np.mean, mesh.force_n),
        force_max_n=_stat(np.max, mesh.force_n),
        force_min_n=_stat(np.min, mesh.force_n),
        displacement_min_m=_stat(np.min, mesh.displacement_m),
        displacement_max_m=_stat(np.max, mesh.displacement_m),
        impact_condition=impacts.condition,
        impact_count=impacts.impact_count,
        drive_impacts=impacts.drive_impacts,
        coast_impacts=impacts.coast_impacts,
        free_fraction=impacts.free_fraction,
        rel_acceleration_ptp_m_s2=ptp,
        rel_acceleration_ptp_rad_s2=ptp / r_out if r_out > 0.0 else math.nan,
        rattle_index_w=rattle_index(mesh.force_n, mesh.velocity_m_s),
        power_loss_w=float(power_loss_w),
        dte_mean_m=dte.mean_m,
        dte_rms_m=dte.rms_m,
        dte_ptp_m=dte.peak_to_peak_m,
    )


def _json_value(x: Any) -> Any:
    if isinstance(x, float) and not math.isfinite(x):
        return None
    return x


@dataclass(frozen=True)
class IndexTable:
    """Indices of every mesh of a run plus the overall values.

    Attributes:
        bag_path: Bag analysed ("" if built from series not read from a bag).
        skip_s: Transient skipped (s).
        analysed_s: Span of the retained samples (s).
        meshes: Per mesh, model order.
        overall_rattle_index: seed 002 eq. 24 (W^(1/2)).
        total_power_loss_w: Mean over steps of the summed coupling loss powers (W); NaN if none.
    """

    bag_path: str
    skip_s: float
    analysed_s: float
    meshes: tuple[MeshIndices, ...]
    overall_rattle_index: float
    total_power_loss_w: float

    _COLUMNS = (
        ("mesh", "", lambda m: m.name),
        ("x_b [um]", "{:.2f}", lambda m: m.half_backlash_m * 1e6),
        ("F mean [N]", "{:.1f}", lambda m: m.force_mean_n),
        ("F max [N]", "{:.1f}", lambda m: m.force_max_n),
        ("F min [N]", "{:.1f}", lambda m: m.force_min_n),
        ("delta min [um]", "{:.2f}", lambda m: m.displacement_min_m * 1e6),
        ("delta max [um]", "{:.2f}", lambda m: m.displacement_max_m * 1e6),
        ("impact", "", lambda m: m.impact_condition),
        ("impacts [-]", "{:d}", lambda m: m.impact_count),
        ("acc p-p [m/s^2]", "{:.4g}", lambda m: m.rel_acceleration_ptp_m_s2),
        ("acc p-p [rad/s^2]", "{:.4g}", lambda m: m.rel_acceleration_ptp_rad_s2),
        ("DTE p-p [um]", "{:.3f}", lambda m: m.dte_ptp_m * 1e6),
        ("RI [W]", "{:.4g}", lambda m: m.rattle_index_w),
        ("P loss [W]", "{:.4g}", lambda m: m.power_loss_w),
    )

    def to_text(self) -> str:
        """Aligned plain-text table, units in the headers, then the overall values."""
        headers = [c[0] for c in self._COLUMNS]
        rows = []
        for m in self.meshes:
            row = []
            for _, fmt, get in self._COLUMNS:
                value = get(m)
                if isinstance(value, float) and math.isnan(value):
                    row.append("-")
                else:
                    row.append(fmt.format(value) if fmt else str(value))
            rows.append(row)
        widths = [max(len(h), *(len(r[i]) for r in rows)) if rows else len(h)
                  for i, h in enumerate(headers)]

        def line(cells: list[str]) -> str:
            return "  ".join(
                c.ljust(w) if i in (0, 7) else c.rjust(w)
                for i, (c, w) in enumerate(zip(cells, widths, strict=True))
            ).rstrip()

        out = []
        if self.bag_path:
            out.append(f"bag: {self.bag_path}")
        out.append(f"skipped: {self.skip_s:g} s, analysed: {self.analysed_s:.6g} s")
        out.append(line(headers))
        out.append(line(["-" * w for w in widths]))
        out.extend(line(r) for r in rows)
        out.append(f"overall rattle index RI_overall = sqrt(sum RI_i) (002 eq. 24): "
                   f"{self.overall_rattle_index:.4g} W^0.5")
        loss = ("-" if math.isnan(self.total_power_loss_w)
                else f"{self.total_power_loss_w:.4g} W")
        out.append(f"total power loss (mean of sum over couplings): {loss}")
        return "\n".join(out) + "\n"

    def to_dict(self) -> dict[str, Any]:
        """Plain dict (SI units, field names carry them); NaN becomes None."""
        return {
            "bag_path": self.bag_path,
            "skip_s": self.skip_s,
            "analysed_s": _json_value(self.analysed_s),
            "overall_rattle_index_sqrt_w": _json_value(self.overall_rattle_index),
            "total_power_loss_w": _json_value(self.total_power_loss_w),
            "meshes": [{k: _json_value(v) for k, v in asdict(m).items()} for m in self.meshes],
        }

    def to_json(self, indent: int | None = 2) -> str:
        """JSON text of :meth:`to_dict` (strict JSON: NaN written as null)."""
        return json.dumps(self.to_dict(), indent=indent, allow_nan=False)


def mesh_indices(series: DrivelineSeries, exclude: Collection[str] = ()) -> IndexTable:
    """Compute the :class:`IndexTable` of every mesh of a run.

    ``exclude``: couplings left out of the overall rattle index (a loaded mesh) and of the summed
    loss power (a load motor, a speed hold), e.g. seed 002's idle-gear-only overall index (eq. 24).
    Their own rows stay in the table."""
    loss_by_name = {}
    for j, name in enumerate(series.coupling_names):
        col = series.coupling_loss_power_w[:, j]
        loss_by_name[name] = float(np.mean(col)) if col.size else math.nan
    meshes = tuple(
        indices_of_mesh(m, loss_by_name.get(m.name, math.nan), transmission_error_m(series, m.name))
        for m in series.meshes
    )
    exclude = {*exclude, *(m.name for m in meshes if is_support_row(m.name))}  # a support is no gear mesh
    keep = [j for j, name in enumerate(series.coupling_names) if name not in exclude]
    loss = series.coupling_loss_power_w[:, keep]
    total = float(np.mean(np.sum(loss, axis=1))) if loss.size else math.nan
    times = series.meshes[0].time_s if series.meshes else series.step_time_s
    analysed = float(times[-1] - times[0]) if times.size else 0.0
    return IndexTable(
        bag_path=str(series.bag_path),
        skip_s=series.skip_s,
        analysed_s=analysed,
        meshes=meshes,
        overall_rattle_index=overall_rattle_index([m.rattle_index_w for m in meshes if m.name not in exclude]),
        total_power_loss_w=total,
    )


def indices_from_bag(
    bag_path: Path | str, skip_s: float | None = None, exclude: Collection[str] | None = None
) -> IndexTable:
    """Read a bag and compute its :class:`IndexTable`.

    Args:
        bag_path: rosbag2 directory.
        skip_s: Transient to skip (s); ``None``: the value stored in the bag's custom_data
            (``indices.skip_s``, see :mod:`.series`), else 0.
        exclude: couplings left out of the overall values (:func:`mesh_indices`); ``None``: the
            scenario's ``indices.exclude`` stored in the bag's custom_data, else none.

    Raises:
        AnalysisError: See :func:`~transmission_sim.analysis.series.read_mesh_series`.
    """
    series = read_mesh_series(bag_path, skip_s=skip_s)
    if exclude is None:
        with BagReader(bag_path) as reader:
            stored = reader.custom_data.get(EXCLUDE_KEY, "[]")
        try:
            exclude = [str(x) for x in json.loads(stored)]
        except (ValueError, TypeError) as err:
            raise AnalysisError(f"{bag_path}: metadata.yaml custom_data {EXCLUDE_KEY!r} = {stored!r} is not a "
                                "JSON list of coupling names") from err
    return mesh_indices(series, exclude)
