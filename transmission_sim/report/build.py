"""``transmission-sim report BAG_DIR --out DIR``: read the bag, draw every figure, write the summary.

Output directory::

    DIR/summary.md, DIR/summary.html    the summary page (same content)
    DIR/indices.json                    IndexTable.to_json()
    DIR/*.png                           one figure per topic, FIGURE_PIXELS each

Order: read the bag (a bad bag fails before anything is written), draw into a hidden sibling
directory ``.DIR.partial-<pid>``, then rename it to ``DIR``; an interrupted report leaves no
``DIR`` that looks complete. ``DIR`` must not exist.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

os.environ.setdefault("MPLBACKEND", "Agg")

from matplotlib.figure import Figure  # noqa: E402

from transmission_sim.report import figures as F  # noqa: E402
from transmission_sim.report.data import RunData, read_run  # noqa: E402
from transmission_sim.report.errors import ReportError  # noqa: E402
from transmission_sim.report.partial import partial_dir  # noqa: E402
from transmission_sim.report.summary import to_html, to_markdown  # noqa: E402

__all__ = ["ReportResult", "figure_plan", "make_report"]


@dataclass(frozen=True)
class ReportResult:
    """What :func:`make_report` wrote.

    Attributes:
        out: The report directory.
        figures: (file name, caption) per PNG, in page order.
        notes: Figures left out and why.
    """

    out: Path
    figures: tuple[tuple[str, str], ...]
    notes: tuple[str, ...]


def _safe(name: str) -> str:
    return "".join(c if c.isalnum() or c in "-_" else "_" for c in name)


def figure_plan(run: RunData) -> tuple[list[tuple[str, str, Callable[[], Figure]]], list[str]]:
    """The figures a run gets: (file name, caption, draw function), plus notes on what is left out."""
    plan: list[tuple[str, str, Callable[[], Figure]]] = [
        ("speeds.png", "Body speeds", lambda: F.speeds(run)),
        ("coupling_torques.png", "Coupling torques (clutch damper, shafts, drags)",
         lambda: F.coupling_torques(run)),
    ]
    notes: list[str] = []
    tcu = run.tcu
    if tcu is not None and tcu.clutch_names:
        plan.append(("tcu_clutches.png", "Clutch capacities (TCU command)", lambda: F.tcu_clutches(run)))
    if tcu is not None and tcu.sleeve_names:
        plan.append(("tcu_sleeves.png", "Sleeve positions (TCU command)", lambda: F.tcu_sleeves(run)))
    if tcu is None or not (tcu.clutch_names or tcu.sleeve_names):
        notes.append("No clutch capacities or sleeve positions in /tcu/command: no TCU figures.")
    for m in run.series.meshes:
        n, s = m.name, _safe(m.name)
        plan += [
            (f"mesh_{s}_force.png", f"Mesh force, {n}", lambda n=n: F.mesh_force(run, n)),
            (f"mesh_{s}_displacement.png", f"Relative displacement with backlash limits, {n}",
             lambda n=n: F.mesh_displacement(run, n)),
            (f"mesh_{s}_acceleration.png", f"Relative acceleration, {n}",
             lambda n=n: F.mesh_acceleration(run, n)),
        ]
    if run.housing is not None and run.housing.time_s.size >= 16:
        plan += [
            ("housing_acceleration.png", "Housing acceleration", lambda: F.housing_acceleration(run)),
            ("housing_psd.png", "Housing acceleration spectrum (Welch PSD)", lambda: F.housing_psd(run)),
        ]
        plan += [(f"housing_spectrogram_{_safe(c)}.png", f"Housing acceleration spectrogram, {c}",
                  lambda c=c: F.housing_spectrogram(run, c)) for c in run.housing.channel_names]
    else:
        notes.append("No /housing/acceleration samples: no housing figures.")
    if run.series.meshes:
        plan.append(("rattle_index.png", "Rattle index per mesh", lambda: F.rattle_index_bars(run)))
    return plan, notes


def make_report(bag_path: Path | str, out: Path | str, skip_s: float | None = None,
                progress: Callable[[int, int], None] | None = None) -> ReportResult:
    """Write the report of ``bag_path`` into the new directory ``out``.

    Args:
        bag_path: rosbag2 directory.
        out: Report directory; must not exist.
        skip_s: Transient skipped by the indices (s); ``None``: the run's ``indices.skip_s``.
        progress: Called with (figures drawn, figures planned) after each figure.

    Raises:
        ReportError: ``out`` exists, or the bag cannot be read or analysed.
    """
    out = Path(out)
    if out.exists():
        raise ReportError(f"{out}: output already exists; choose a new --out")
    run = read_run(bag_path, skip_s=skip_s)
    plan, notes = figure_plan(run)
    with partial_dir(out, ReportError) as tmp:
        written = []
        for file, caption, draw in plan:
            fig = draw()
            fig.savefig(tmp / file, dpi=F.DPI, format="png")
            written.append((file, caption))
            if progress is not None:
                progress(len(written), len(plan))
        (tmp / "summary.md").write_text(to_markdown(run, written, notes))
        (tmp / "summary.html").write_text(to_html(run, written, notes))
        (tmp / "indices.json").write_text(run.indices.to_json() + "\n")
    return ReportResult(out, tuple(written), tuple(notes))
