"""The figure of ``transmission-sim indices BAG --order-track --plot FILE.png``.

Two panels against the mean engine speed of each window (rpm,
:class:`~transmission_sim.analysis.order_tracking.OrderWindow`): the relative acceleration
peak-to-peak along the line of action per mesh (m/s^2, log axis), and the rattle index
RI = RMS(F v) per mesh (W, 002 eq. 22-23; log axis when the values span more than two decades).
One colour per mesh, windows joined in time order (a shift that drops the speed shows as a line
going back); the marker says the window's impact condition. Object API on the Agg canvas, as
:mod:`.figures`; the figure is 10 x 7 in at :data:`~transmission_sim.report.figures.DPI`.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Final

os.environ.setdefault("MPLBACKEND", "Agg")

import numpy as np  # noqa: E402
from matplotlib import colormaps  # noqa: E402
from matplotlib.axes import Axes  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402

from transmission_sim.analysis.indices import ImpactCondition  # noqa: E402
from transmission_sim.analysis.order_tracking import OrderTrackTable  # noqa: E402
from transmission_sim.report.figures import DPI  # noqa: E402

__all__ = ["ORDER_FIGSIZE_IN", "order_tracked", "write_order_figure"]

ORDER_FIGSIZE_IN: Final = (10.0, 7.0)
"""Figure size (in): width, height (two panels)."""

_MARKERS: Final[dict[ImpactCondition, tuple[str, str]]] = {
    "none": ("o", "none"),
    "single-sided": ("^", "single-sided"),
    "double-sided": ("s", "double-sided"),
}
_LOG_SPAN: Final = 100.0  # RI on a log axis when max / min of the positive values exceeds this


def _style(j: int, n: int) -> tuple[tuple[float, float, float, float], str]:
    """Colour and line style of mesh j of n: tab10 / tab20 colours, dashed once they repeat."""
    cmap = colormaps["tab10" if n <= 10 else "tab20"]
    return cmap(j % cmap.N), "-" if j < cmap.N else "--"


def _panel(ax: Axes, table: OrderTrackTable, field: str, always_log: bool) -> None:
    rpm = np.array([w.engine_speed_mean_rpm for w in table.windows])
    positive = []
    for j, name in enumerate(table.mesh_names):
        y = np.array([getattr(w.meshes[j], field) for w in table.windows], dtype=float)
        y = np.where(y > 0.0, y, np.nan)  # a log axis cannot show 0
        positive += [v for v in y if np.isfinite(v)]
        colour, line = _style(j, len(table.mesh_names))
        ax.plot(rpm, y, color=colour, ls=line, lw=0.8, label=name)
        for cond, (marker, _) in _MARKERS.items():
            sel = np.array([w.meshes[j].impact_condition == cond for w in table.windows])
            if sel.any():
                ax.plot(rpm[sel], y[sel], ls="none", marker=marker, ms=5, color=colour,
                        mfc="none" if cond == "none" else colour)
    if always_log or (positive and max(positive) / min(positive) > _LOG_SPAN):
        ax.set_yscale("log")
    ax.grid(True, which="both", alpha=0.3)


def order_tracked(table: OrderTrackTable) -> Figure:
    """Relative acceleration p-p (m/s^2) and RI (W) per mesh against engine speed (rpm)."""
    fig = Figure(figsize=ORDER_FIGSIZE_IN, dpi=DPI, layout="constrained")
    ax_acc, ax_ri = fig.subplots(2, 1, sharex=True)
    _panel(ax_acc, table, "rel_acceleration_ptp_m_s2", always_log=True)
    _panel(ax_ri, table, "rattle_index_w", always_log=False)
    revs = table.cycles_per_window * table.revolutions_per_cycle
    name = Path(table.bag_path).name or table.bag_path
    ax_acc.set_title(f"{name}: order tracked, windows of {table.cycles_per_window:g} engine cycles = {revs:g} "
                     f"crank rev ({table.engine_body!r}), {table.skip_s:g} s skipped", fontsize=10)
    ax_acc.set_ylabel("relative acceleration p-p (m/s^2)")
    ax_ri.set_ylabel("rattle index RI = RMS(F v) (W)")
    ax_ri.set_xlabel("mean engine speed of the window (rpm)")
    n = len(table.mesh_names)
    ax_acc.legend(title="mesh", loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7, title_fontsize=8,
                  ncol=1 if n <= 12 else 2, frameon=False)
    ax_ri.legend(handles=[Line2D([], [], ls="none", marker=m, color="0.3", mfc="none" if c == "none" else "0.3",
                                 label=label) for c, (m, label) in _MARKERS.items()],
                 title="impact condition", loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8,
                 title_fontsize=8, frameon=False)
    return fig


def write_order_figure(table: OrderTrackTable, path: Path) -> None:
    """Draw :func:`order_tracked` into the new PNG file ``path`` (never overwritten).

    Raises:
        FileExistsError: ``path`` exists.
    """
    fig = order_tracked(table)
    with open(path, "xb") as out:  # "x": refuses an existing file
        try:
            fig.savefig(out, dpi=DPI, format="png")
        except BaseException:
            out.close()
            path.unlink(missing_ok=True)
            raise
