"""Order-tracked rattle indices: the indices of :mod:`.indices` per window of engine cycles (pure numpy).

A run-up (engine speed ramping, e.g. 750 -> 1500 rpm in 3rd gear) is read against engine speed.
The retained samples of a run (after ``indices.skip_s``) are cut into consecutive windows of the
same crank angle

    Delta_theta = cycles * revolutions_per_cycle * 2 pi   (rad),

by default 4 cycles of a four-stroke engine (2 crank revolutions = 4 pi rad per cycle): 16 pi rad,
8 revolutions, so every window holds the same number of firing events whatever the speed.

**Crank angle.** theta_c is the angle of the scenario's engine body (``engine.body``: the body the
engine torque acts on, whose angle is the crank angle, ``model.simulator``), recorded at the step
rate (the end t_k of every exchange step, ``/driveline/state`` ``angle_rad`` and ``speed_rad_s``).
The mesh series are sampled at the output rate, several samples per step (:mod:`.series`); at a
sample time t the crank angle is the cubic Hermite interpolant of the angle and the speed at the
step ends t_k <= t < t_(k+1) either side:

    theta_c(t) = h00(s) theta_k + h10(s) h omega_k + h01(s) theta_(k+1) + h11(s) h omega_(k+1),
    s = (t - t_k) / h,  h = t_(k+1) - t_k,
    h00 = 2s^3 - 3s^2 + 1,  h10 = s^3 - 2s^2 + s,  h01 = -2s^3 + 3s^2,  h11 = s^3 - s^2,

and the crank speed is its derivative (exact for a constant angular acceleration). The samples of
the first retained step lie before its end, the first knot: they use the first segment extended
backwards (less than one exchange step).

**Windows.** theta_0 = theta_c(t_0) at the first retained sample t_0; boundary j = 0 .. N is the
time t_j at which theta_c(t_j) = theta_0 + j Delta_theta (Newton iterations on the interpolant
from a linear first guess), with

    N = floor((theta_c(t_end) - theta_0) / Delta_theta),   t_end = end of the last retained step.

Window j holds the mesh samples with t_j <= t < t_(j+1); the windows tile [t_0, t_N] without gaps,
the rest of the run (less than Delta_theta of crank angle) is not used. The crank must turn
forward (omega > 0 at every retained step) for the windows to be defined.

**Per window** (:class:`OrderWindow`): ``start_s`` = t_j, ``end_s`` = t_(j+1) (s); the mean engine
speed, the time average of the crank speed over the window,

    n_mean = (30 / pi) * Delta_theta / (t_(j+1) - t_j)   (rpm),

the least and largest crank speed at the window's samples and boundaries (rpm); per mesh the
:class:`.indices.MeshIndices` of the window's samples (:func:`.indices.indices_of_mesh`, same
definitions as the whole-run table): relative acceleration peak-to-peak along the line of action
(m/s^2) and of the driven gear (divided by its base radius r_b, rad/s^2), rattle index
RI = RMS(F v) (002 eq. 22-23, W), impact condition and count, mesh force mean / max / min (N),
and the mean loss power of the mesh coupling over the steps that end in (t_j, t_(j+1)] (W, NaN
without such a step). An impact at a window's first sample is not counted (its history lies in
the previous window, as for the first sample of a run), so the windows' impact counts sum to at
most the whole-run count of :func:`.indices.mesh_indices`.

**Speed bins** (the run-up table, :func:`bin_windows`): windows grouped by their mean speed into
bins [k w, (k + 1) w) rpm of width w (default 25 rpm); per bin and mesh (:class:`MeshBin`): the
largest window peak-to-peak (a peak hold: a level per window, not growing with the number of
windows in the bin), RI over the bin's samples sqrt(sum_j n_j RI_j^2 / sum_j n_j) (n_j samples in
window j), the most severe window condition (double-sided > single-sided > none), the summed
impact count and the sample-weighted mean force. Empty bins are left out.
"""

from __future__ import annotations

import json
import math
from collections.abc import Sequence
from dataclasses import asdict, dataclass, replace
from pathlib import Path
from typing import Any, Final

import numpy as np
import numpy.typing as npt

from transmission_sim.analysis.errors import AnalysisError
from transmission_sim.analysis.indices import ImpactCondition, MeshIndices, indices_of_mesh
from transmission_sim.analysis.run_scenario import scenario_of_bag
from transmission_sim.analysis.series import STATE_TOPIC, DrivelineSeries, read_mesh_series
from transmission_sim.bag import BagError, BagReader

__all__ = [
    "DEFAULT_BIN_WIDTH_RPM",
    "DEFAULT_CYCLES",
    "DEFAULT_REVOLUTIONS_PER_CYCLE",
    "MeshBin",
    "OrderTrackTable",
    "OrderWindow",
    "SpeedBin",
    "bin_windows",
    "crank_angle",
    "order_amplitude",
    "order_track",
    "order_track_from_bag",
]

DEFAULT_CYCLES: Final = 4.0
"""Engine cycles per window (-)."""
DEFAULT_REVOLUTIONS_PER_CYCLE: Final = 2.0
"""Crank revolutions per engine cycle (-): 2 for a four-stroke engine (4 pi rad), 1 for a two-stroke."""
DEFAULT_BIN_WIDTH_RPM: Final = 25.0
"""Width of the engine-speed bins of the run-up table (rpm)."""

RPM_PER_RAD_S: Final = 30.0 / math.pi
_NEWTON_ITERATIONS: Final = 4
_SEVERITY: Final[dict[ImpactCondition, int]] = {"none": 0, "single-sided": 1, "double-sided": 2}

FloatArray = npt.NDArray[np.float64]


def order_amplitude(time_s: npt.ArrayLike, angle_ref_rad: npt.ArrayLike, speed_rad_s: npt.ArrayLike,
                    order: float) -> float:
    """Acceleration amplitude (rad/s^2) of ``speed_rad_s`` at ``order`` x the reference angle: the
    projection of the speed (mean removed) on cos / sin of ``order * angle_ref``, times the order's
    mean angular frequency (seed 002's 50 Hz input-shaft amplitude, docs/seed_002_fit.md)."""
    t = np.asarray(time_s, dtype=np.float64)
    ph = order * np.asarray(angle_ref_rad, dtype=np.float64)
    x = np.asarray(speed_rad_s, dtype=np.float64)
    x = x - np.mean(x)  # the mean must go: the phase is not uniform in time
    c = 2.0 * np.mean(x * np.cos(ph))
    s = 2.0 * np.mean(x * np.sin(ph))
    omega = (ph[-1] - ph[0]) / (t[-1] - t[0])
    return float(omega * math.hypot(c, s))


def crank_angle(
    time_s: npt.ArrayLike, step_time_s: FloatArray, angle_rad: FloatArray, speed_rad_s: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """Crank angle (rad) and speed (rad/s) at ``time_s`` from the step-rate knots (module docstring).

    Args:
        time_s: Evaluation times (s).
        step_time_s: Knot times t_k (s), increasing, at least two.
        angle_rad, speed_rad_s: theta_k (rad) and omega_k (rad/s) at the knots.

    Returns:
        (theta_c(t), omega_c(t)); times outside the knots use the end segment extended.
    """
    t = np.asarray(time_s, dtype=np.float64)
    k = np.clip(np.searchsorted(step_time_s, t, side="right") - 1, 0, step_time_s.size - 2)
    h = step_time_s[k + 1] - step_time_s[k]
    s = (t - step_time_s[k]) / h
    th0, th1 = angle_rad[k], angle_rad[k + 1]
    w0, w1 = speed_rad_s[k] * h, speed_rad_s[k + 1] * h
    s2, s3 = s * s, s * s * s
    theta = ((2 * s3 - 3 * s2 + 1) * th0 + (s3 - 2 * s2 + s) * w0
             + (-2 * s3 + 3 * s2) * th1 + (s3 - s2) * w1)
    dtheta_ds = ((6 * s2 - 6 * s) * th0 + (3 * s2 - 4 * s + 1) * w0
                 + (-6 * s2 + 6 * s) * th1 + (3 * s2 - 2 * s) * w1)
    return theta, dtheta_ds / h


@dataclass(frozen=True)
class OrderWindow:
    """One window of ``cycles`` engine cycles (module docstring).

    Attributes:
        index: Window number j, from 0 at the first retained sample.
        start_s, end_s: Boundaries t_j, t_(j+1) (s).
        engine_speed_mean_rpm: (30/pi) Delta_theta / (end_s - start_s) (rpm).
        engine_speed_min_rpm, engine_speed_max_rpm: Crank speed range in the window (rpm).
        sample_count: Mesh samples in [start_s, end_s) (-).
        meshes: Indices of the window's samples per mesh, model order.
    """

    index: int
    start_s: float
    end_s: float
    engine_speed_mean_rpm: float
    engine_speed_min_rpm: float
    engine_speed_max_rpm: float
    sample_count: int
    meshes: tuple[MeshIndices, ...]


@dataclass(frozen=True)
class MeshBin:
    """One mesh in one engine-speed bin (module docstring, "Speed bins").

    Attributes:
        name: Mesh name.
        rel_acceleration_ptp_m_s2: Largest window peak-to-peak along the line of action (m/s^2).
        rel_acceleration_ptp_rad_s2: Largest window peak-to-peak of the driven gear (rad/s^2).
        rattle_index_w: RMS(F v) over the bin's samples (W).
        impact_condition: Most severe window condition.
        impact_count: Summed window impact counts (-).
        force_mean_n: Sample-weighted mean mesh force (N).
    """

    name: str
    rel_acceleration_ptp_m_s2: float
    rel_acceleration_ptp_rad_s2: float
    rattle_index_w: float
    impact_condition: ImpactCondition
    impact_count: int
    force_mean_n: float


@dataclass(frozen=True)
class SpeedBin:
    """The windows whose mean engine speed lies in [low_rpm, high_rpm).

    Attributes:
        low_rpm, high_rpm: Bin edges (rpm).
        window_count, sample_count: Windows and mesh samples in the bin (-).
        engine_speed_mean_rpm: Crank angle over time of the bin's windows (rpm).
        meshes: Per mesh, model order.
    """

    low_rpm: float
    high_rpm: float
    window_count: int
    sample_count: int
    engine_speed_mean_rpm: float
    meshes: tuple[MeshBin, ...]


def _max(values: Sequence[float]) -> float:
    finite = [v for v in values if not math.isnan(v)]
    return max(finite) if finite else math.nan


def _weighted_mean(values: Sequence[float], weights: Sequence[int]) -> float:
    pairs = [(v, n) for v, n in zip(values, weights, strict=True) if not math.isnan(v) and n > 0]
    total = sum(n for _, n in pairs)
    return sum(v * n for v, n in pairs) / total if total else math.nan


def bin_windows(
    windows: Sequence[OrderWindow], bin_width_rpm: float = DEFAULT_BIN_WIDTH_RPM
) -> tuple[SpeedBin, ...]:
    """Group windows by mean engine speed into bins of ``bin_width_rpm`` (module docstring).

    Raises:
        AnalysisError: ``bin_width_rpm`` is not a positive number.
    """
    width = float(bin_width_rpm)
    if not (math.isfinite(width) and width > 0.0):
        raise AnalysisError(f"the engine-speed bin width must be > 0 rpm, got {bin_width_rpm!r}")
    groups: dict[int, list[OrderWindow]] = {}
    for w in windows:
        groups.setdefault(math.floor(w.engine_speed_mean_rpm / width), []).append(w)
    bins = []
    for k in sorted(groups):
        ws = groups[k]
        n = [w.sample_count for w in ws]
        meshes = []
        for j, first in enumerate(ws[0].meshes):
            ms = [w.meshes[j] for w in ws]
            meshes.append(MeshBin(
                name=first.name,
                rel_acceleration_ptp_m_s2=_max([m.rel_acceleration_ptp_m_s2 for m in ms]),
                rel_acceleration_ptp_rad_s2=_max([m.rel_acceleration_ptp_rad_s2 for m in ms]),
                rattle_index_w=math.sqrt(_weighted_mean([m.rattle_index_w ** 2 for m in ms], n)),
                impact_condition=max((m.impact_condition for m in ms), key=_SEVERITY.__getitem__),
                impact_count=sum(m.impact_count for m in ms),
                force_mean_n=_weighted_mean([m.force_mean_n for m in ms], n),
            ))
        duration = sum(w.end_s - w.start_s for w in ws)
        angle = sum(w.engine_speed_mean_rpm * (w.end_s - w.start_s) for w in ws)
        bins.append(SpeedBin(k * width, (k + 1) * width, len(ws), sum(n), angle / duration,
                             tuple(meshes)))
    return tuple(bins)


def _jsonable(x: Any) -> Any:
    """``x`` with every non-finite float replaced by None (strict JSON), containers as lists / dicts."""
    if isinstance(x, float):
        return x if math.isfinite(x) else None
    if isinstance(x, dict):
        return {k: _jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_jsonable(v) for v in x]
    return x


def _cell(fmt: str, value: Any) -> str:
    if isinstance(value, float) and math.isnan(value):
        return "-"
    return fmt.format(value) if fmt else str(value)


Column = tuple[str, str, bool]  # header, format, left-aligned


def _pages(lead: Sequence[Column], lead_rows: Sequence[Sequence[Any]], group_names: Sequence[str],
           group: Sequence[Column], group_rows: Sequence[Sequence[Sequence[Any]]],
           width: int) -> list[str]:
    """A wide table: ``lead`` columns, then ``group`` columns once per group (mesh), the group's
    name above its columns; groups that do not fit in ``width`` characters go on the next page,
    which repeats the lead columns. ``group_rows[r][g]`` are the group cells of row r."""
    sep = "  "

    def widths(cols: Sequence[Column], cells: list[list[str]]) -> list[int]:
        return [max([len(c[0])] + [len(r[i]) for r in cells]) for i, c in enumerate(cols)]

    def join(cols: Sequence[Column], cells: Sequence[str], ws: Sequence[int]) -> str:
        return sep.join(c.ljust(w) if col[2] else c.rjust(w) for col, c, w in zip(cols, cells, ws, strict=True))

    lead_cells = [[_cell(c[1], v) for c, v in zip(lead, row, strict=True)] for row in lead_rows]
    lead_w = widths(lead, lead_cells)
    blocks = []  # per group: (name, text of its header, its dash line, each row)
    for g, name in enumerate(group_names):
        cells = [[_cell(c[1], v) for c, v in zip(group, row[g], strict=True)] for row in group_rows]
        ws = widths(group, cells)
        inner = len(sep.join(" " * w for w in ws))
        if len(name) > inner:
            ws[-1] += len(name) - inner
            inner = len(name)
        blocks.append((name.ljust(inner), join(group, [c[0] for c in group], ws),
                       sep.join("-" * w for w in ws), [join(group, r, ws) for r in cells]))
    lead_head = join(lead, [c[0] for c in lead], lead_w)
    lead_dash = sep.join("-" * w for w in lead_w)
    pages: list[list[tuple[str, str, str, list[str]]]] = [[]]
    used = len(lead_head)
    for b in blocks:
        if pages[-1] and used + len(sep) + len(b[1]) > width:
            pages.append([])
            used = len(lead_head)
        pages[-1].append(b)
        used += len(sep) + len(b[1])
    out: list[str] = []
    for page in pages:
        if out:
            out.append("")
        out.append(sep.join([" " * len(lead_head)] + [b[0] for b in page]).rstrip())
        out.append(sep.join([lead_head] + [b[1] for b in page]).rstrip())
        out.append(sep.join([lead_dash] + [b[2] for b in page]).rstrip())
        for r, cells in enumerate(lead_cells):
            out.append(sep.join([join(lead, cells, lead_w)] + [b[3][r] for b in page]).rstrip())
    return out


_MESH_COLUMNS: Final[tuple[Column, ...]] = (
    ("acc p-p [m/s^2]", "{:.4g}", False), ("RI [W]", "{:.4g}", False), ("impact", "", True))


@dataclass(frozen=True)
class OrderTrackTable:
    """Order-tracked indices of one run: its windows and the run-up table of speed bins.

    Attributes:
        bag_path: Bag analysed (``DrivelineSeries.bag_path``).
        engine_body: Body whose angle is the crank angle.
        skip_s: Transient skipped (s).
        cycles_per_window: Engine cycles per window (-).
        revolutions_per_cycle: Crank revolutions per engine cycle (-).
        window_angle_rad: Delta_theta = cycles * revolutions_per_cycle * 2 pi (rad).
        analysed_s: t_end - t_0, the retained span (s).
        tracked_s: t_N - t_0, the span the windows tile (s).
        windows: Time order.
        bin_width_rpm: Width of the speed bins (rpm).
        bins: Increasing speed, empty bins left out.
    """

    bag_path: str
    engine_body: str
    skip_s: float
    cycles_per_window: float
    revolutions_per_cycle: float
    window_angle_rad: float
    analysed_s: float
    tracked_s: float
    windows: tuple[OrderWindow, ...]
    bin_width_rpm: float
    bins: tuple[SpeedBin, ...]

    @property
    def mesh_names(self) -> tuple[str, ...]:
        """Meshes, model order."""
        return tuple(m.name for m in self.windows[0].meshes) if self.windows else ()

    def to_text(self, width: int = 120) -> str:
        """The window table and the run-up table, per mesh p-p relative acceleration (m/s^2), RI (W)
        and impact condition; meshes that do not fit in ``width`` characters continue below."""
        names = self.mesh_names
        out = [f"bag: {self.bag_path}"] if self.bag_path else []
        revs = self.cycles_per_window * self.revolutions_per_cycle
        out.append(f"order tracked on the angle of {self.engine_body!r}: window = {self.cycles_per_window:g} "
                   f"engine cycles x {self.revolutions_per_cycle:g} crank rev = {revs:g} rev "
                   f"({self.window_angle_rad:.6g} rad)")
        out.append(f"skipped: {self.skip_s:g} s, analysed: {self.analysed_s:.6g} s, "
                   f"{len(self.windows)} windows over {self.tracked_s:.6g} s")
        out.append("")
        out += _pages(
            (("#", "{:d}", False), ("t start [s]", "{:.4f}", False), ("t end [s]", "{:.4f}", False),
             ("n [rpm]", "{:.1f}", False)),
            [(w.index, w.start_s, w.end_s, w.engine_speed_mean_rpm) for w in self.windows],
            names, _MESH_COLUMNS,
            [[(m.rel_acceleration_ptp_m_s2, m.rattle_index_w, m.impact_condition) for m in w.meshes]
             for w in self.windows], width)
        out += ["", f"run-up table: windows binned by mean engine speed ({self.bin_width_rpm:g} rpm bins; "
                    "p-p: largest window, RI: over the bin's samples, impact: most severe window)", ""]
        out += _pages(
            (("bin [rpm]", "", True), ("windows", "{:d}", False), ("n [rpm]", "{:.1f}", False)),
            [(f"{b.low_rpm:g}-{b.high_rpm:g}", b.window_count, b.engine_speed_mean_rpm) for b in self.bins],
            names, _MESH_COLUMNS,
            [[(m.rel_acceleration_ptp_m_s2, m.rattle_index_w, m.impact_condition) for m in b.meshes]
             for b in self.bins], width)
        return "\n".join(out) + "\n"

    def to_dict(self) -> dict[str, Any]:
        """Plain dict (SI units and rpm, field names carry them); NaN becomes None."""
        return _jsonable(asdict(self))  # type: ignore[no-any-return]

    def to_json(self, indent: int | None = 2) -> str:
        """JSON text of :meth:`to_dict` (strict JSON: NaN written as null)."""
        return json.dumps(self.to_dict(), indent=indent, allow_nan=False)


def _check_window(cycles: float, revolutions_per_cycle: float) -> float:
    """Delta_theta (rad) of a window, after checking both counts."""
    for name, value in (("cycles per window", cycles), ("crank revolutions per engine cycle", revolutions_per_cycle)):
        if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
            raise AnalysisError(f"{name} must be a number > 0, got {value!r}")
    return float(cycles) * float(revolutions_per_cycle) * 2.0 * math.pi


def order_track(
    series: DrivelineSeries,
    engine_body: str,
    cycles: float = DEFAULT_CYCLES,
    revolutions_per_cycle: float = DEFAULT_REVOLUTIONS_PER_CYCLE,
    bin_width_rpm: float = DEFAULT_BIN_WIDTH_RPM,
) -> OrderTrackTable:
    """Cut the retained samples of a run into windows of engine cycles (module docstring).

    Args:
        series: The run (after its skip), e.g. from :func:`.series.read_mesh_series`.
        engine_body: Body whose angle is the crank angle (the scenario's ``engine.body``).
        cycles: Engine cycles per window (> 0).
        revolutions_per_cycle: Crank revolutions per engine cycle (> 0; 2 for a four-stroke).
        bin_width_rpm: Width of the run-up table's speed bins (rpm, > 0).

    Raises:
        AnalysisError: A count is not positive; the engine body is not in the series; there are no
            mesh samples or fewer than two steps; the crank does not turn forward; the run is
            shorter than one window.
    """
    window_rad = _check_window(cycles, revolutions_per_cycle)
    where = f"{series.bag_path}: "
    if engine_body not in series.body_names:
        raise AnalysisError(f"{where}engine body {engine_body!r} is not in {STATE_TOPIC} "
                            f"(bodies: {', '.join(series.body_names)})")
    if not series.meshes or series.meshes[0].time_s.size == 0:
        raise AnalysisError(f"{where}{STATE_TOPIC} has no gear mesh samples after skipping "
                            f"{series.skip_s:g} s: nothing to order-track")
    knots_t = series.step_time_s
    if knots_t.size < 2:
        raise AnalysisError(f"{where}{knots_t.size} step(s) left after skipping {series.skip_s:g} s; the "
                            "crank angle needs at least two")
    e = series.body_names.index(engine_body)
    knots_th, knots_w = series.angle_rad[:, e], series.speed_rad_s[:, e]
    if not np.all(knots_w > 0.0):
        k = int(np.argmin(knots_w))
        raise AnalysisError(f"{where}engine body {engine_body!r} turns at {knots_w[k]:.4g} rad/s at "
                            f"t = {knots_t[k]:.6g} s; order tracking needs the crank turning forward "
                            "(speed > 0) over the whole retained run")
    t = series.meshes[0].time_s
    theta, omega = crank_angle(t, knots_t, knots_th, knots_w)
    t_end = max(float(knots_t[-1]), float(t[-1]))
    theta_end = float(crank_angle([t_end], knots_t, knots_th, knots_w)[0][0])
    theta_0 = float(theta[0])
    n_windows = math.floor((theta_end - theta_0) / window_rad)
    if n_windows < 1:
        raise AnalysisError(
            f"{where}the retained run ({t_end - float(t[0]):.4g} s after skipping {series.skip_s:g} s) turns "
            f"{engine_body!r} {(theta_end - theta_0) / (2 * math.pi):.4g} revolutions, less than one window of "
            f"{cycles:g} cycles x {revolutions_per_cycle:g} rev = {window_rad / (2 * math.pi):g} revolutions; "
            "use a longer run, fewer cycles per window or a shorter skip"
        )
    # boundary times: linear inverse on the samples and knots, then Newton on the interpolant
    grid_t = np.union1d(t, knots_t[knots_t <= t_end])
    grid_th = crank_angle(grid_t, knots_t, knots_th, knots_w)[0]
    target = theta_0 + window_rad * np.arange(1, n_windows + 1)
    bounds = np.interp(target, grid_th, grid_t)
    for _ in range(_NEWTON_ITERATIONS):
        th_b, w_b = crank_angle(bounds, knots_t, knots_th, knots_w)
        bounds = bounds - (th_b - target) / w_b
    bounds = np.concatenate([[float(t[0])], bounds])
    first = np.searchsorted(t, bounds, side="left")
    speed_b = crank_angle(bounds, knots_t, knots_th, knots_w)[1]
    losses = series.coupling_loss_power_w
    windows = []
    for j in range(n_windows):
        lo, hi = int(first[j]), int(first[j + 1])
        t0, t1 = float(bounds[j]), float(bounds[j + 1])
        steps = (knots_t > t0) & (knots_t <= t1)
        loss_by_name = {name: float(np.mean(losses[steps, c])) if np.any(steps) else math.nan
                        for c, name in enumerate(series.coupling_names)}
        meshes = tuple(
            indices_of_mesh(
                replace(m, time_s=m.time_s[lo:hi], displacement_m=m.displacement_m[lo:hi],
                        velocity_m_s=m.velocity_m_s[lo:hi], acceleration_m_s2=m.acceleration_m_s2[lo:hi],
                        force_n=m.force_n[lo:hi]),
                loss_by_name.get(m.name, math.nan),
            )
            for m in series.meshes
        )
        speeds = np.concatenate([omega[lo:hi], speed_b[j:j + 2]])
        windows.append(OrderWindow(
            index=j,
            start_s=t0,
            end_s=t1,
            engine_speed_mean_rpm=window_rad / (t1 - t0) * RPM_PER_RAD_S,
            engine_speed_min_rpm=float(np.min(speeds)) * RPM_PER_RAD_S,
            engine_speed_max_rpm=float(np.max(speeds)) * RPM_PER_RAD_S,
            sample_count=hi - lo,
            meshes=meshes,
        ))
    return OrderTrackTable(
        bag_path=str(series.bag_path),
        engine_body=engine_body,
        skip_s=series.skip_s,
        cycles_per_window=float(cycles),
        revolutions_per_cycle=float(revolutions_per_cycle),
        window_angle_rad=window_rad,
        analysed_s=t_end - float(t[0]),
        tracked_s=float(bounds[-1] - bounds[0]),
        windows=tuple(windows),
        bin_width_rpm=float(bin_width_rpm),
        bins=bin_windows(windows, bin_width_rpm),
    )


def order_track_from_bag(
    bag_path: Path | str,
    skip_s: float | None = None,
    cycles: float = DEFAULT_CYCLES,
    revolutions_per_cycle: float = DEFAULT_REVOLUTIONS_PER_CYCLE,
    engine_body: str | None = None,
    bin_width_rpm: float = DEFAULT_BIN_WIDTH_RPM,
) -> OrderTrackTable:
    """Read a bag and compute its :class:`OrderTrackTable`.

    Args:
        bag_path: rosbag2 directory.
        skip_s: Transient to skip (s); ``None``: the run's ``indices.skip_s`` stored in the bag.
        cycles, revolutions_per_cycle, bin_width_rpm: See :func:`order_track`.
        engine_body: Body whose angle is the crank angle; ``None``: the ``engine.body`` of the
            scenario named in the bag's metadata (:func:`.run_scenario.scenario_of_bag`).

    Raises:
        AnalysisError: The bag cannot be read or has no ``/driveline/state`` (see
            :func:`.series.read_mesh_series`), its scenario does not load, or :func:`order_track`
            refuses the run.
    """
    _check_window(cycles, revolutions_per_cycle)
    path = Path(bag_path)
    series = read_mesh_series(path, skip_s=skip_s)
    if engine_body is None:
        try:
            with BagReader(path) as reader:
                custom = reader.custom_data
        except BagError as err:
            raise AnalysisError(str(err)) from err
        engine_body = str(scenario_of_bag(path, custom, "no engine body given").engine.body)
    return order_track(series, engine_body, cycles, revolutions_per_cycle, bin_width_rpm)
