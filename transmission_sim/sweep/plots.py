"""Sweep plots: one PNG per metric (overall rattle index, rattle index per mesh, power loss).

- one varied parameter, grid: bars at the parameter values (failed points marked);
- two varied parameters, grid: a colour map (``pcolormesh``, nearest shading) over the two
  parameters with contour lines on top (3 x 3 points or more), log axes for ``log:`` ranges and a
  log colour scale when the metric spans more than two decades;
- samples mode: the points as a line over one parameter, or as coloured markers over two;
- more than two varied parameters: no plot (the tables hold the results);
- ``clunk`` metrics, one varied parameter, grid: per magnitude channel (``<point>_mag``) one grouped
  bar chart of the peak-to-peak housing acceleration per shift-event window (gear engagements and
  cross-shifts on the x axis, one bar per parameter value: 000 Figures 21 / 22);
- ``sound`` metrics, one varied parameter, grid: the same grouped bars of the maximum
  time-varying loudness (ISO 532-1) per shift-event window.

Axes with a single value are fixed and do not count. Figures have the report size
(:data:`transmission_sim.report.figures.FIGURE_PIXELS`).

An ensemble sweep (:mod:`.ensemble`) draws the mean of each point with its 95 % interval of the
mean as an error bar (bars and sample lines); a colour map shows the means.
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

os.environ.setdefault("MPLBACKEND", "Agg")

import numpy as np  # noqa: E402

from transmission_sim.report.figures import DPI, new_figure  # noqa: E402
from transmission_sim.sweep.plan import Axis, SweepPlan  # noqa: E402

__all__ = ["CLUNK_PLOT_KINDS", "METRIC_LABELS", "clunk_windows", "plot_metrics", "plotted_metrics", "sound_windows"]

CLUNK_PLOT_KINDS = ("gear_engagement", "cross_shift")
"""Window kinds drawn in the clunk comparison (000 Figure 21 / 22: the gear-engaging phases)."""

METRIC_LABELS = {
    "overall_rattle_index_sqrt_w": ("overall rattle index RI_overall", "W^0.5"),
    "total_power_loss_w": ("total power loss", "W"),
    "rattle_index_w": ("rattle index RI", "W"),
}


def plotted_metrics(rows: Sequence[dict[str, Any]]) -> list[tuple[str, str, str]]:
    """(metric key, title, unit) of the plotted metrics present in ``rows``."""
    keys: list[str] = []
    for r in rows:
        for k in r["metrics"]:
            if k not in keys:
                keys.append(k)
    out = [("overall_rattle_index_sqrt_w", *METRIC_LABELS["overall_rattle_index_sqrt_w"])]
    for k in keys:
        if k.endswith(".rattle_index_w"):
            mesh = k[: -len(".rattle_index_w")]
            out.append((k, f"rattle index RI, {mesh}", "W"))
    for k in keys:  # metrics: indices. The gear meshes' DTE: planetary and support rows (names with a dot) left out
        for suffix, what in ((".dte_mean_m", "mean"), (".dte_ptp_m", "peak-to-peak")):
            mesh = k[: -len(suffix)]
            if k.endswith(suffix) and "." not in mesh:
                out.append((k, f"dynamic transmission error, {what}, {mesh}", "m"))
    out.append(("total_power_loss_w", *METRIC_LABELS["total_power_loss_w"]))
    return [m for m in out if m[0] in keys]


def _value(row: dict[str, Any], key: str) -> float:
    v = row["metrics"].get(key) if row["status"] == "ok" else None
    return float(v) if isinstance(v, int | float) else math.nan


def _errors(rows: Sequence[dict[str, Any]], key: str, means: np.ndarray,
            at: Sequence[int]) -> np.ndarray | None:
    """``yerr`` (2 x n: mean - ci_low, ci_high - mean) for ``means[at[i]]`` from the rows' ensemble
    ``stats``; ``None`` when no row has an interval (no ensemble)."""
    err = np.zeros((2, means.size))
    found = False
    for i, r in zip(at, rows, strict=True):
        s = r.get("stats", {}).get(key) if r["status"] == "ok" else None
        if s and s.get("ci_low") is not None and math.isfinite(means[i]):
            err[:, i] = (means[i] - s["ci_low"], s["ci_high"] - means[i])
            found = True
    return err if found else None


def _ensemble_note(rows: Sequence[dict[str, Any]], bars: bool = True) -> str:
    """Title suffix of an ensemble sweep ("" otherwise)."""
    n = max((len(r.get("members", [])) for r in rows), default=0)
    if not n:
        return ""
    return f"\nmean of {n} ensemble members" + (", error bars: 95 % interval of the mean" if bars else "")


def _axis_label(axis: Axis) -> str:
    return axis.path


def _linked_note(axes: Sequence[Axis]) -> str:
    """Title suffix naming the linked paths (kept out of the axis labels, which must fit)."""
    parts = [f"{p} with {a.path.rsplit('.', 1)[-1]}" for a in axes for p, _ in a.linked]
    return ("\nlinked: " + "; ".join(parts)) if parts else ""


def _log_axis(axis: Axis) -> bool:
    """Log scale for ``log:`` ranges and for positive numeric lists spaced more evenly in log."""
    if axis.spec.kind == "log":
        return True
    if axis.spec.kind != "list" or not axis.spec.numeric or len(axis.spec.values) < 3:
        return False
    v = np.asarray(axis.spec.values, dtype=float)
    if not (np.all(v > 0) and v.max() / v.min() >= 10.0):
        return False

    def spread(d: np.ndarray) -> float:
        return float(np.std(d) / abs(np.mean(d))) if np.mean(d) != 0 else math.inf

    return spread(np.diff(np.log(v))) < spread(np.diff(v))


def _fmt(v: Any) -> str:
    return f"{v:.4g}" if isinstance(v, float) else str(v)


def _file(key: str) -> str:
    return "".join(c if c.isalnum() or c in "-_" else "_" for c in key) + ".png"


def _bars(plan: SweepPlan, axis: Axis, j: int, rows: Sequence[dict[str, Any]], key: str,
          title: str, unit: str) -> Any:
    fig, ax = new_figure()
    labels = [_fmt(v) for v in axis.spec.values]
    values = np.full(len(labels), math.nan)
    for r in rows:
        values[r["coords"][j]] = _value(r, key)
    x = np.arange(len(labels))
    yerr = _errors(rows, key, values, [r["coords"][j] for r in rows])
    ax.bar(x, np.nan_to_num(values, nan=0.0), color="tab:blue", yerr=yerr, capsize=4 if yerr is not None else 0)
    for xi, v in zip(x, values, strict=True):
        ok = math.isfinite(v)
        ax.annotate(f"{v:.3g}" if ok else "failed / pending", xy=(xi, v if ok else 0.0),
                    ha="center", va="bottom", fontsize=8, color="k" if ok else "tab:red")
    ax.set_xticks(x, labels, rotation=30 if len(labels) > 8 else 0, fontsize=8)
    ax.set_xlabel(_axis_label(axis))
    ax.set_ylabel(f"{title} ({unit})")
    ax.set_title(f"{title} over {axis.path}{_linked_note([axis])}{_ensemble_note(rows)}", fontsize=10)
    ax.grid(True, axis="y", alpha=0.3)
    return fig


def _windows(rows: Sequence[dict[str, Any]], prefix: str, suffix: str) -> list[str]:
    """Window labels ``<kind>:<element>[#n]`` of the plotted kinds in keys ``<prefix><window><suffix>``."""
    out: list[str] = []
    for r in rows:
        for k in r["metrics"]:
            if k.startswith(prefix) and k.endswith(suffix):
                w = k[len(prefix): -len(suffix)]
                if w.split(":", 1)[0] in CLUNK_PLOT_KINDS and w not in out:
                    out.append(w)
    return out


def clunk_windows(rows: Sequence[dict[str, Any]], channel: str) -> list[str]:
    """Window labels (``<kind>:<element>[#n]``) of the plotted kinds that have ``channel`` p2p metrics."""
    return _windows(rows, "clunk.", f".{channel}.peak_to_peak_m_s2")


def _clunk_channels(rows: Sequence[dict[str, Any]]) -> list[str]:
    chans: list[str] = []
    for r in rows:
        for k in r["metrics"]:
            if k.startswith("clunk.") and k.endswith("_mag.peak_to_peak_m_s2"):
                c = k[: -len(".peak_to_peak_m_s2")].rsplit(".", 1)[-1]
                if c not in chans:
                    chans.append(c)
    return chans


def sound_windows(rows: Sequence[dict[str, Any]]) -> list[str]:
    """Window labels (``<kind>:<element>[#n]``) of the plotted kinds that have a loudness metric."""
    return _windows(rows, "sound.", ".loudness_max_sone")


def _window_bars(axis: Axis, j: int, rows: Sequence[dict[str, Any]], windows: Sequence[str],
                 key: Any, ylabel: str, title: str) -> Any:
    """Grouped bars: x = shift-event window, one bar per value of ``axis`` (000 Figure 21 / 22);
    ``key(window)`` is the metric drawn."""
    fig, ax = new_figure()
    n = len(axis.spec.values)
    width = 0.8 / max(n, 1)
    x = np.arange(len(windows))
    for i, v in enumerate(axis.spec.values):
        vals = np.full(len(windows), math.nan)
        for r in rows:
            if r["coords"][j] == i:
                vals = np.array([_value(r, key(w)) for w in windows])
        ax.bar(x - 0.4 + (i + 0.5) * width, np.nan_to_num(vals, nan=0.0), width, label=_fmt(v))
    ax.set_xticks(x, [w.replace(":", "\n", 1) for w in windows], fontsize=7)
    ax.set_xlabel("shift-event window (kind, element)")
    ax.set_ylabel(ylabel)
    ax.set_title(f"{title}, by {axis.path}", fontsize=10)
    ax.legend(title=axis.path.rsplit(".", 1)[-1], fontsize=7, title_fontsize=7)
    ax.grid(True, axis="y", alpha=0.3)
    return fig


def _coords(axis: Axis) -> tuple[np.ndarray, list[str] | None]:
    if axis.spec.numeric:
        return np.asarray(axis.spec.values, dtype=float), None
    return np.arange(len(axis.spec.values), dtype=float), [str(v) for v in axis.spec.values]


def _norm(z: np.ndarray) -> Any:
    from matplotlib.colors import LogNorm

    finite = z[np.isfinite(z)]
    if finite.size and finite.min() > 0 and finite.max() / finite.min() > 100.0:
        return LogNorm(vmin=finite.min(), vmax=finite.max())
    return None


def _map(plan: SweepPlan, axes: tuple[tuple[int, Axis], tuple[int, Axis]], rows: Sequence[dict[str, Any]],
         key: str, title: str, unit: str) -> Any:
    (jx, ax_x), (jy, ax_y) = axes
    fig, ax = new_figure()
    x, x_labels = _coords(ax_x)
    y, y_labels = _coords(ax_y)
    z = np.full((y.size, x.size), math.nan)
    for r in rows:
        z[r["coords"][jy], r["coords"][jx]] = _value(r, key)
    norm = _norm(z)
    mesh = ax.pcolormesh(x, y, np.ma.masked_invalid(z), shading="nearest", cmap="viridis", norm=norm)
    fig.colorbar(mesh, ax=ax, label=f"{title} ({unit})")
    if x.size >= 3 and y.size >= 3 and np.isfinite(z).all() and np.ptp(z) > 0:
        levels = np.geomspace(z.min(), z.max(), 8) if norm is not None else 8
        cs = ax.contour(x, y, z, levels=levels, colors="k", linewidths=0.6)
        ax.clabel(cs, fontsize=7, fmt="%.3g")
    for axis, labels, setter, ticks, scale in ((ax_x, x_labels, ax.set_xticks, x, ax.set_xscale),
                                                (ax_y, y_labels, ax.set_yticks, y, ax.set_yscale)):
        if labels is not None:
            setter(ticks, labels)
        elif _log_axis(axis):
            scale("log")
    ax.set_xlabel(_axis_label(ax_x))
    ax.set_ylabel(_axis_label(ax_y))
    failed = int(np.count_nonzero(~np.isfinite(z)))
    ax.set_title(f"{title}" + (f"  ({failed} failed / pending points blank)" if failed else "")
                 + _linked_note([ax_x, ax_y]) + _ensemble_note(rows, bars=False), fontsize=10)
    return fig


def _samples(plan: SweepPlan, axes: Sequence[Axis], rows: Sequence[dict[str, Any]], key: str,
             title: str, unit: str) -> Any:
    fig, ax = new_figure()
    vals = np.array([_value(r, key) for r in rows])
    xs = np.array([float(r["overrides"][axes[0].path]) for r in rows])
    if len(axes) == 1:
        order = np.argsort(xs)
        ax.plot(xs[order], vals[order], "o-", ms=4)
        yerr = _errors(rows, key, vals, range(len(rows)))
        if yerr is not None:
            ax.errorbar(xs[order], vals[order], yerr=yerr[:, order], fmt="none", capsize=3, color="tab:blue")
        ax.set_ylabel(f"{title} ({unit})")
    else:
        ys = np.array([float(r["overrides"][axes[1].path]) for r in rows])
        sc = ax.scatter(xs, ys, c=np.ma.masked_invalid(vals), cmap="viridis", norm=_norm(vals), s=40)
        fig.colorbar(sc, ax=ax, label=f"{title} ({unit})")
        ax.set_ylabel(_axis_label(axes[1]))
        if _log_axis(axes[1]):
            ax.set_yscale("log")
    if _log_axis(axes[0]):
        ax.set_xscale("log")
    ax.set_xlabel(_axis_label(axes[0]))
    ax.set_title(f"{title} (Latin hypercube, {len(rows)} points){_linked_note(axes)}{_ensemble_note(rows)}",
                 fontsize=10)
    ax.grid(True, alpha=0.3)
    return fig


def plot_metrics(plan: SweepPlan, rows: Sequence[dict[str, Any]], out_dir: Path) -> tuple[list[Path], str]:
    """Draw the plots of a sweep into ``out_dir``; return the files and a note ("" if none).

    ``rows`` are the results rows with ``coords`` (see :func:`transmission_sim.sweep.runner`).
    """
    varied_set = {id(a) for a in plan.varied_axes}
    varied = [(j, a) for j, a in enumerate(plan.axes) if id(a) in varied_set]
    if not varied:
        return [], "no varied parameter: nothing to plot"
    if len(varied) > 2:
        return [], f"{len(varied)} varied parameters: no plots (see results.csv)"
    if plan.mode == "samples" and not all(a.spec.numeric for _, a in varied):
        return [], "samples over non-numeric values: no plots"
    out_dir.mkdir(parents=True, exist_ok=True)
    files = []
    for key, title, unit in plotted_metrics(rows):
        if plan.mode == "samples":
            fig = _samples(plan, [a for _, a in varied], rows, key, title, unit)
        elif len(varied) == 1:
            fig = _bars(plan, varied[0][1], varied[0][0], rows, key, title, unit)
        else:
            fig = _map(plan, (varied[0], varied[1]), rows, key, title, unit)
        path = out_dir / _file(key)
        fig.savefig(path, dpi=DPI, format="png")
        files.append(path)
    if plan.mode == "grid" and len(varied) == 1:
        for channel in _clunk_channels(rows):
            if clunk_windows(rows, channel):
                path = out_dir / _file(f"clunk_peak_to_peak_{channel}")
                fig = _window_bars(varied[0][1], varied[0][0], rows, clunk_windows(rows, channel),
                                   lambda w, c=channel: f"clunk.{w}.{c}.peak_to_peak_m_s2",
                                   f"peak-to-peak |a| at {channel[:-4]} (m/s^2)",
                                   "clunk: peak-to-peak housing acceleration per shift event")
                fig.savefig(path, dpi=DPI, format="png")
                files.append(path)
        windows = sound_windows(rows)
        if windows:
            path = out_dir / _file("sound_loudness_max")
            fig = _window_bars(varied[0][1], varied[0][0], rows, windows, lambda w: f"sound.{w}.loudness_max_sone",
                               "loudness N max (sone, ISO 532-1)", "sound: maximum loudness per shift event")
            fig.savefig(path, dpi=DPI, format="png")
            files.append(path)
    return files, ""
