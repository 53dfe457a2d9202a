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
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

os.environ.setdefault("MPLBACKEND", "Agg")

import numpy as np  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from transmission_sim.report import figures as F  # noqa: E402
from transmission_sim.report import nvh as N  # noqa: E402
from transmission_sim.report.data import RunData, read_run  # noqa: E402
from transmission_sim.report.errors import ReportError  # noqa: E402
from transmission_sim.report.partial import partial_dir  # noqa: E402
from transmission_sim.analysis.errors import AnalysisError  # noqa: E402
from transmission_sim.report.summary import SoundPage, to_html, to_markdown  # noqa: E402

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


def _rate(time_s: Any) -> float:
    """Sample rate (Hz) of a uniformly sampled series."""
    return 1.0 / float(np.median(np.diff(time_s)))


def _housing_channels(run: RunData) -> list[tuple[str, Any]]:
    """The housing channels after the indices' skip (all samples when fewer than 64 remain)."""
    h = run.housing
    assert h is not None
    keep = h.time_s >= float(h.time_s[0]) + run.indices.skip_s
    if np.count_nonzero(keep) < 64:
        keep = np.ones_like(keep)
    return [(c, h.acceleration_m_s2[keep, j]) for j, c in enumerate(h.channel_names)]


def figure_plan(run: RunData) -> tuple[list[tuple[str, str, Callable[[], Figure]]], list[str]]:
    """The figures a run gets: (file name, caption, draw function), plus notes on what is left out."""
    plan: list[tuple[str, str, Callable[[], Figure]]] = [
        ("speeds.png", "Body speeds", lambda: F.speeds(run)),
        ("coupling_torques.png", "Coupling torques (clutch damper, shafts, drags)",
         lambda: F.coupling_torques(run)),
    ]
    notes: list[str] = list(run.notes)
    tcu = run.tcu
    if tcu is not None and tcu.clutch_names:
        plan.append(("tcu_clutches.png", "Clutch capacities (TCU command)", lambda: F.tcu_clutches(run)))
    if tcu is not None and tcu.sleeve_names:
        plan.append(("tcu_sleeves.png", "Sleeve positions (TCU command)", lambda: F.tcu_sleeves(run)))
    if tcu is None or not (tcu.clutch_names or tcu.sleeve_names):
        notes.append("No clutch capacities or sleeve positions in /tcu/command: no TCU figures.")
    engine = run.engine
    for m in run.series.meshes:
        n, s = m.name, _safe(m.name)
        plan += [
            (f"mesh_{s}_force.png", f"Mesh force, {n}", lambda n=n: F.mesh_force(run, n)),
            (f"mesh_{s}_displacement.png", f"Relative displacement with backlash limits and impacts, {n}",
             lambda n=n: F.mesh_displacement(run, n)),
            (f"mesh_{s}_acceleration.png", f"Relative acceleration, {n}",
             lambda n=n: F.mesh_acceleration(run, n)),
        ]
        if engine is not None and m.time_s.size >= 64:
            plan.append((f"mesh_{s}_campbell.png", f"Relative acceleration, Campbell diagram, {n}",
                         lambda m=m: N.campbell(m.acceleration_m_s2, _rate(m.time_s), float(m.time_s[0]), engine,
                                                f"Relative acceleration {m.name}")))
    if engine is not None and engine.orders and run.series.meshes and run.series.meshes[0].time_s.size >= 64:
        plan.append(("mesh_order_cuts.png", f"Relative acceleration, engine order {engine.orders[0]:g} per mesh",
                     lambda: N.order_cuts([(m.name, m.acceleration_m_s2) for m in run.series.meshes],
                                          _rate(run.series.meshes[0].time_s), float(run.series.meshes[0].time_s[0]),
                                          replace(engine, orders=engine.orders[:1]), "Relative acceleration")))
    h = run.housing
    if h is not None and h.time_s.size >= 16:
        plan += [
            ("housing_acceleration.png", "Housing acceleration", lambda: F.housing_acceleration(run)),
            ("housing_psd.png", "Housing acceleration spectrum (Welch PSD)", lambda: F.housing_psd(run)),
            ("housing_third_octave.png", "Housing acceleration, 1/3-octave band levels",
             lambda: N.third_octave_figure(_housing_channels(run), 1.0 / h.sample_period_s,
                                           f"Housing acceleration after {run.indices.skip_s:g} s")),
        ]
        if engine is not None:
            plan += [(f"housing_campbell_{_safe(c)}.png", f"Housing acceleration, Campbell diagram, {c}",
                      lambda j=j, c=c: N.campbell(h.acceleration_m_s2[:, j], 1.0 / h.sample_period_s,
                                                  float(h.time_s[0]), engine, f"Housing acceleration {c}"))
                     for j, c in enumerate(h.channel_names)]
        if engine is not None and engine.orders:
            plan.append(("housing_order_cuts.png", "Housing acceleration, engine-order cuts",
                         lambda: N.order_cuts([(c, h.acceleration_m_s2[:, j]) for j, c in enumerate(h.channel_names)],
                                              1.0 / h.sample_period_s, float(h.time_s[0]), engine,
                                              "Housing acceleration")))
        if engine is None:
            plan += [(f"housing_spectrogram_{_safe(c)}.png", f"Housing acceleration spectrogram, {c}",
                      lambda c=c: F.housing_spectrogram(run, c)) for c in h.channel_names]
    else:
        notes.append("No /housing/acceleration samples: no housing figures.")
    if run.series.meshes:
        plan.append(("rattle_index.png", "Rattle index per mesh", lambda: F.rattle_index_bars(run)))
    return plan, notes


def _sound_page(run: RunData, tmp: Path, transfer_file: Path | str, microphone: str | None) -> SoundPage:
    """Sound table of the run (its clunk windows) and a WAV per event and for the run, into ``tmp``."""
    from transmission_sim.analysis.clunk import housing_series_from_bag, windows_from_events
    from transmission_sim.sound.metrics import METRICS_RATE_HZ
    from transmission_sim.sound.render import EVENT_CONTEXT_S, write_calibrated
    from transmission_sim.sound.table import sound_table
    from transmission_sim.sound.transfer import load_sound_transfer, pressure_at

    try:  # the pressure once: the table's metrics and every WAV come from it
        series = housing_series_from_bag(run.bag_path)
        p = pressure_at(series, load_sound_transfer(transfer_file), microphone, METRICS_RATE_HZ)
        windows = windows_from_events(run.shift_events) if run.shift_events else []
        table = sound_table(run.bag_path, p, str(transfer_file), series.frf_set, run.indices.skip_s, windows)
    except AnalysisError as err:
        raise ReportError(str(err)) from err
    source = f"{table.transfer} ({transfer_file})"

    def wav(name: str, start: float, end: float, event: str) -> str:
        write_calibrated(tmp / name, p, start, end, series, source, event, str(run.bag_path))
        return name

    run_wav = wav("sound_run.wav", table.run.start_s, table.run.end_s, "")
    events = tuple(wav(f"sound_event_{r.number:02d}.wav", r.metrics.start_s - EVENT_CONTEXT_S,
                       r.metrics.end_s + EVENT_CONTEXT_S, f"{r.number}: {r.kind} {r.element}")
                   for r in table.rows)
    return SoundPage(table, run_wav, events)


def make_report(bag_path: Path | str, out: Path | str, skip_s: float | None = None,
                progress: Callable[[int, int], None] | None = None, sound_transfer: Path | str | None = None,
                microphone: str | None = None) -> ReportResult:
    """Write the report of ``bag_path`` into the new directory ``out``.

    Args:
        bag_path: rosbag2 directory.
        out: Report directory; must not exist.
        skip_s: Transient skipped by the indices (s); ``None``: the run's ``indices.skip_s``.
        progress: Called with (figures drawn, figures planned) after each figure.
        sound_transfer, microphone: With a sound-transfer set: the sound table, and a WAV of the
            run and of every event window (:mod:`transmission_sim.sound`) with an audio player each.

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
        sound = None if sound_transfer is None else _sound_page(run, tmp, sound_transfer, microphone)
        (tmp / "summary.md").write_text(to_markdown(run, written, notes, sound))
        (tmp / "summary.html").write_text(to_html(run, written, notes, sound))
        (tmp / "indices.json").write_text(run.indices.to_json() + "\n")
    return ReportResult(out, tuple(written), tuple(notes))
