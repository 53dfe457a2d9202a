"""One function per report figure; every figure has the same fixed size.

Each function takes :class:`~transmission_sim.report.data.RunData` (and a mesh or channel name
where there is one per mesh / channel) and returns a :class:`matplotlib.figure.Figure` of
:data:`FIGSIZE_IN` inches at :data:`DPI`, i.e. :data:`FIGURE_PIXELS` when saved with
``fig.savefig(path, dpi=DPI)`` (no ``bbox_inches="tight"``, which would change the size).
Figures are built with the object API (no pyplot state), on the Agg canvas.

Time histories show the whole run; the transient the indices skip is shaded grey and the
run's event windows (shifts) are shaded in colour and labelled. Long high-rate series are drawn
as a min/max envelope per pixel column (:func:`envelope`), so impacts stay visible.
"""

from __future__ import annotations

import math
import os
from typing import Final

os.environ.setdefault("MPLBACKEND", "Agg")

import numpy as np  # noqa: E402
import numpy.typing as npt  # noqa: E402
from matplotlib.axes import Axes  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from transmission_sim.report.data import RunData  # noqa: E402

__all__ = [
    "DPI",
    "FIGSIZE_IN",
    "FIGURE_PIXELS",
    "RPM_PER_RAD_S",
    "coupling_torques",
    "envelope",
    "housing_acceleration",
    "housing_psd",
    "housing_spectrogram",
    "impact_times",
    "line_style",
    "mesh_acceleration",
    "mesh_displacement",
    "mesh_force",
    "new_figure",
    "place_legend",
    "rattle_index_bars",
    "speeds",
    "tcu_clutches",
    "tcu_sleeves",
]

FIGSIZE_IN: Final = (10.0, 4.0)
"""Figure size (in): width, height."""
DPI: Final = 100
"""Resolution of the saved PNGs (dots per inch)."""
FIGURE_PIXELS: Final = (int(FIGSIZE_IN[0] * DPI), int(FIGSIZE_IN[1] * DPI))
"""Saved PNG size (px): width, height = 1000 x 400."""

RPM_PER_RAD_S: Final = 60.0 / (2.0 * math.pi)
ENVELOPE_POINTS: Final = 2000

FloatArray = npt.NDArray[np.float64]


def new_figure() -> tuple[Figure, Axes]:
    """A figure of the fixed size with one axes and a constrained layout."""
    fig = Figure(figsize=FIGSIZE_IN, dpi=DPI, layout="constrained")
    return fig, fig.add_subplot()


def envelope(t: FloatArray, y: FloatArray,
             max_points: int = ENVELOPE_POINTS) -> tuple[FloatArray, FloatArray]:
    """Min/max envelope of ``y(t)`` in at most ``max_points`` bins (as a zig-zag line).

    Series with at most ``2 * max_points`` samples are returned unchanged.
    """
    n = y.size
    if n <= 2 * max_points:
        return t, y
    size = int(math.ceil(n / max_points))
    m = n // size
    yb = y[: m * size].reshape(m, size)
    tb = t[: m * size].reshape(m, size)
    t_out = np.repeat(tb[:, 0], 2)
    y_out = np.empty(2 * m)
    y_out[0::2] = yb.min(axis=1)
    y_out[1::2] = yb.max(axis=1)
    if m * size < n:
        t_out = np.concatenate([t_out, t[m * size:][[0, -1]]])
        y_out = np.concatenate([y_out, [y[m * size:].min(), y[m * size:].max()]])
    return t_out, y_out


def _t0(run: RunData) -> float:
    """Start of the run (s): the first step's start stamp."""
    s = run.series
    if s.meshes and s.meshes[0].time_s.size:
        return float(s.meshes[0].time_s[0])
    return float(s.step_time_s[0]) if s.step_time_s.size else 0.0


def _shade(ax: Axes, run: RunData) -> None:
    """Shade the skipped transient and the event windows, label the events."""
    t0 = _t0(run)
    if run.indices.skip_s > 0.0:
        ax.axvspan(t0, t0 + run.indices.skip_s, color="0.88", zorder=0,
                   label=f"skipped by indices ({run.indices.skip_s:g} s)")
    for i, ev in enumerate(run.events):
        ax.axvspan(ev.start_s, ev.end_s, color="tab:orange", alpha=0.18, zorder=0,
                   label="event window" if i == 0 else None)
        # inside the axes, three heights in turn: neighbouring labels and the title never overlap
        ax.annotate(ev.name, xy=(0.5 * (ev.start_s + ev.end_s), 0.98 - 0.06 * (i % 3)),
                    xycoords=("data", "axes fraction"), ha="center", va="top", fontsize=7, color="tab:orange",
                    bbox={"boxstyle": "round,pad=0.1", "fc": "white", "ec": "none", "alpha": 0.7})


LEGEND_INSIDE_MAX: Final = 8
"""Legends with more entries go to a panel right of the axes, in columns of LEGEND_ROWS."""
LEGEND_ROWS: Final = 16


def _finish(ax: Axes, title: str, ylabel: str, xlabel: str = "time (s)", legend: bool = True) -> None:
    ax.set_title(title, fontsize=10)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(True, alpha=0.3)
    if legend:
        place_legend(ax)


def place_legend(ax: Axes) -> None:
    """Up to LEGEND_INSIDE_MAX entries inside the axes where they hide least; more in a panel
    right of the axes (columns of LEGEND_ROWS), so the plot keeps its size and every entry stays
    readable."""
    handles, labels = ax.get_legend_handles_labels()
    if not handles:
        return
    if len(handles) <= LEGEND_INSIDE_MAX:
        ax.legend(loc="best", fontsize=8, framealpha=0.8)
    else:
        ax.figure.legend(handles, labels, loc="outside right upper", fontsize=7, framealpha=0.8,
                         ncols=math.ceil(len(handles) / LEGEND_ROWS))


def line_style(j: int, n: int) -> dict[str, object]:
    """Colour and dash of line j of n: tab10 for up to 10 lines, else tab20 with a second dash
    pattern once its 20 colours are used, so no two lines of a figure look alike."""
    from matplotlib import colormaps

    cmap = colormaps["tab10" if n <= 10 else "tab20"]
    return {"color": cmap(j % cmap.N), "ls": ("-", "--", ":")[(j // cmap.N) % 3]}


def speeds(run: RunData) -> Figure:
    """Body speeds (rpm) over time, every body of the model."""
    fig, ax = new_figure()
    s = run.series
    _shade(ax, run)
    for j, name in enumerate(s.body_names):
        ax.plot(s.step_time_s, s.speed_rad_s[:, j] * RPM_PER_RAD_S, lw=0.9, label=name,
                **line_style(j, len(s.body_names)))
    _finish(ax, "Body speeds (/driveline/state speed_rad_s)", "speed (rpm)")
    return fig


def coupling_torques(run: RunData) -> Figure:
    """Transmitted torque (N m) of every coupling that is not a gear mesh (clutch damper, shafts, drags)."""
    fig, ax = new_figure()
    s = run.series
    mesh_names = {m.name for m in s.meshes}
    _shade(ax, run)
    shown = [(j, name) for j, name in enumerate(s.coupling_names) if name not in mesh_names]
    for i, (j, name) in enumerate(shown):
        ax.plot(s.step_time_s, s.coupling_torque_nm[:, j], lw=0.9, label=name, **line_style(i, len(shown)))
    _finish(ax, "Coupling torques: clutch / damper, shafts, drags (/driveline/state coupling_torque_nm)",
            "transmitted torque (N m)")
    return fig


def mesh_force(run: RunData, mesh: str) -> Figure:
    """Mesh force F (N) along the line of action of one mesh."""
    fig, ax = new_figure()
    m = run.series.mesh(mesh)
    _shade(ax, run)
    ax.plot(*envelope(m.time_s, m.force_n), lw=0.6, color="tab:blue", label="F")
    ax.axhline(0.0, color="k", lw=0.6)
    _finish(ax, f"Mesh force, {mesh} (positive = drive flank)", "mesh force F (N)")
    return fig


def mesh_displacement(run: RunData, mesh: str) -> Figure:
    """Relative displacement delta (um) of one mesh with the backlash limits +-x_b."""
    fig, ax = new_figure()
    m = run.series.mesh(mesh)
    xb_um = m.half_backlash_m * 1e6
    _shade(ax, run)
    # the limits behind the trace (delta sits on +x_b while the drive flank is in contact)
    ax.axhline(+xb_um, color="tab:red", lw=0.8, ls=(0, (4, 3)), zorder=1, label=f"+x_b = {xb_um:.4g} um (drive flank)")
    ax.axhline(-xb_um, color="tab:green", lw=0.8, ls=(0, (4, 3)), zorder=1, label=f"-x_b = {-xb_um:.4g} um (coast flank)")
    ax.plot(*envelope(m.time_s, m.displacement_m * 1e6), lw=0.6, color="tab:blue", zorder=3, label="delta")
    drive, coast = impact_times(m.time_s, m.displacement_m, m.half_backlash_m)
    if drive.size:
        ax.plot(drive, np.full(drive.size, xb_um), "v", ms=3, color="tab:red", zorder=4,
                label=f"drive-flank impacts, whole run ({drive.size})")
    if coast.size:
        ax.plot(coast, np.full(coast.size, -xb_um), "^", ms=3, color="tab:green", zorder=4,
                label=f"coast-flank impacts, whole run ({coast.size})")
    _finish(ax, f"Relative displacement along the line of action, {mesh}",
            "relative displacement delta (um)")
    return fig


def impact_times(time_s: FloatArray, displacement_m: FloatArray, half_backlash_m: float) -> tuple[FloatArray, FloatArray]:
    """Times (s) of the drive- and coast-flank impacts: entries into delta > x_b and delta < -x_b
    (the samples :func:`transmission_sim.analysis.indices.classify_impacts` counts)."""
    from transmission_sim.analysis.indices import contact_state

    state = contact_state(displacement_m, half_backlash_m)
    entered = np.flatnonzero(state[1:] != state[:-1]) + 1
    return time_s[entered[state[entered] == 1]], time_s[entered[state[entered] == -1]]


def mesh_acceleration(run: RunData, mesh: str) -> Figure:
    """Relative acceleration (m/s^2) along the line of action of one mesh."""
    fig, ax = new_figure()
    m = run.series.mesh(mesh)
    _shade(ax, run)
    ax.plot(*envelope(m.time_s, m.acceleration_m_s2), lw=0.6, color="tab:purple", label="d2(delta)/dt2")
    _finish(ax, f"Relative acceleration along the line of action, {mesh}",
            "relative acceleration (m/s^2)")
    return fig


def housing_acceleration(run: RunData) -> Figure:
    """Housing acceleration (m/s^2) of every channel, event windows shaded."""
    fig, ax = new_figure()
    h = run.housing
    assert h is not None
    _shade(ax, run)
    for j, name in enumerate(h.channel_names):
        ax.plot(*envelope(h.time_s, h.acceleration_m_s2[:, j]), lw=0.6, label=name)
    note = " [SYNTHETIC FRF set]" if h.frf_set.startswith("synthetic") else ""
    _finish(ax, f"Housing acceleration (FRF set {h.frf_set}){note}", "acceleration (m/s^2)")
    return fig


def _analysed(run: RunData) -> tuple[FloatArray, FloatArray]:
    """Housing samples after the skipped transient (all samples if fewer than 64 remain)."""
    h = run.housing
    assert h is not None
    keep = h.time_s >= _t0(run) + run.indices.skip_s
    if np.count_nonzero(keep) < 64:
        keep = np.ones_like(keep)
    return h.time_s[keep], h.acceleration_m_s2[keep]


def housing_psd(run: RunData) -> Figure:
    """Welch power spectral density ((m/s^2)^2/Hz) of every housing channel, analysed window."""
    from scipy.signal import welch

    fig, ax = new_figure()
    h = run.housing
    assert h is not None
    _, acc = _analysed(run)
    fs = 1.0 / h.sample_period_s
    nperseg = int(min(4096, acc.shape[0]))
    for j, name in enumerate(h.channel_names):
        f, pxx = welch(acc[:, j], fs=fs, nperseg=nperseg)
        ax.semilogy(f[1:], np.maximum(pxx[1:], 1e-30), lw=0.8, label=name)
    df = fs / nperseg
    _finish(ax, f"Housing acceleration PSD (Welch, Hann, {nperseg} samples, df = {df:.3g} Hz, "
                f"after {run.indices.skip_s:g} s)", "PSD ((m/s^2)^2/Hz)", xlabel="frequency (Hz)")
    return fig


def housing_spectrogram(run: RunData, channel: str) -> Figure:
    """Spectrogram (dB re 1 (m/s^2)^2/Hz) of one housing channel over the whole run."""
    from scipy.signal import spectrogram

    fig, ax = new_figure()
    h = run.housing
    assert h is not None
    j = h.channel_names.index(channel)
    x = h.acceleration_m_s2[:, j]
    fs = 1.0 / h.sample_period_s
    nperseg = int(min(512, max(16, x.size // 8)))
    f, t, sxx = spectrogram(x, fs=fs, nperseg=nperseg, noverlap=nperseg * 3 // 4)
    db = 10.0 * np.log10(np.maximum(sxx, 1e-30))
    top = float(np.max(db)) if db.size else 0.0
    mesh = ax.pcolormesh(t + float(h.time_s[0]), f, db, shading="auto", cmap="magma",
                         vmin=top - 80.0, vmax=top, rasterized=True)
    fig.colorbar(mesh, ax=ax, label="PSD (dB re 1 (m/s^2)^2/Hz)")
    for ev in run.events:
        ax.axvline(ev.start_s, color="w", lw=0.8, ls="--")
        ax.axvline(ev.end_s, color="w", lw=0.8, ls="--")
    _finish(ax, f"Housing acceleration spectrogram, {channel} ({nperseg}-sample Hann windows)",
            "frequency (Hz)", legend=False)
    return fig


def rattle_index_bars(run: RunData) -> Figure:
    """Rattle index RI (W, seed 002 eq. 22-23) per mesh as bars, value on each bar."""
    fig, ax = new_figure()
    table = run.indices
    names = [m.name for m in table.meshes]
    ri = np.array([m.rattle_index_w for m in table.meshes], dtype=float)
    bars = ax.bar(names, np.nan_to_num(ri, nan=0.0), color="tab:blue")
    finite = ri[np.isfinite(ri) & (ri > 0)]
    if finite.size and finite.max() / finite.min() > 100.0:
        ax.set_yscale("log")
    many = len(names) > LEGEND_INSIDE_MAX  # slanted names and upright values, so neighbours never overlap
    for bar, value in zip(bars, ri, strict=True):
        ax.annotate("-" if not math.isfinite(value) else f"{value:.3g} W",
                    xy=(bar.get_x() + bar.get_width() / 2, max(bar.get_height(), 1e-30)),
                    ha="center", va="bottom", fontsize=7 if many else 9, rotation=90 if many else 0)
    if many:
        ax.set_xticks(range(len(names)), names, rotation=45, ha="right", fontsize=7)
        ax.margins(y=0.25)
    _finish(ax, f"Rattle index per mesh after {table.skip_s:g} s "
                f"(RI_overall = {table.overall_rattle_index:.4g} W^0.5, 002 eq. 24)",
            "rattle index RI (W)", xlabel="gear mesh", legend=False)
    return fig


def tcu_clutches(run: RunData) -> Figure:
    """Clutch torque capacities (N m) commanded by the TCU."""
    fig, ax = new_figure()
    tcu = run.tcu
    assert tcu is not None
    _shade(ax, run)
    for j, name in enumerate(tcu.clutch_names):
        ax.step(tcu.time_s, tcu.clutch_capacity_nm[:, j], where="post", lw=0.9, label=name)
    _finish(ax, "Clutch capacities (/tcu/command clutch_capacity_nm)", "capacity (N m)")
    return fig


def tcu_sleeves(run: RunData) -> Figure:
    """Synchronizer sleeve / fork positions (mm) commanded by the TCU."""
    fig, ax = new_figure()
    tcu = run.tcu
    assert tcu is not None
    _shade(ax, run)
    for j, name in enumerate(tcu.sleeve_names):
        ax.step(tcu.time_s, tcu.sleeve_position_m[:, j] * 1e3, where="post", lw=0.9, label=name)
    _finish(ax, "Sleeve positions (/tcu/command sleeve_position_m)", "position (mm)")
    return fig
