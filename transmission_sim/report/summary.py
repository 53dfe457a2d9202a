"""The summary page of a report, as Markdown and as HTML (same content).

Sections: run facts (bag, scenario, overrides, duration, topics), the index table of
:class:`~transmission_sim.analysis.IndexTable` (one row per index, named by its field of
:class:`~transmission_sim.analysis.MeshIndices`, one column per mesh; displacements in um), the
overall values, the event windows, the shift events and the clunk table (a run with a TCU and
housing acceleration), the sound table with an audio player per event (``report --sound``) and
the figures.
"""

from __future__ import annotations

import dataclasses
import html
import json
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Final

from transmission_sim.analysis import MeshIndices
from transmission_sim.bag.run_end import RUN_END_KEY, incomplete_note
from transmission_sim.report.data import RunData

__all__ = ["INDEX_UNITS", "OVERALL_INDICES", "UM_FIELDS", "Section", "SoundPage", "clunk_rows", "index_rows",
           "sections", "shift_rows", "to_html", "to_markdown"]

INDEX_UNITS: Final[dict[str, tuple[str, str]]] = {
    "half_backlash_m": ("m", "half backlash x_b"),
    "force_mean_n": ("N", "mesh force, mean"),
    "force_max_n": ("N", "mesh force, max"),
    "force_min_n": ("N", "mesh force, min"),
    "displacement_min_m": ("m", "relative displacement delta, min"),
    "displacement_max_m": ("m", "relative displacement delta, max"),
    "impact_condition": ("-", "none / single-sided / double-sided"),
    "impact_count": ("-", "entries into contact (drive + coast)"),
    "drive_impacts": ("-", "entries into the drive flank"),
    "coast_impacts": ("-", "entries into the coast flank"),
    "free_fraction": ("-", "share of samples inside the backlash"),
    "rel_acceleration_ptp_m_s2": ("m/s^2", "relative acceleration, peak-to-peak"),
    "rel_acceleration_ptp_rad_s2": ("rad/s^2", "driven gear angular relative acceleration, p-p"),
    "rattle_index_w": ("W", "rattle index RMS(F v), 002 eq. 22-23"),
    "power_loss_w": ("W", "mean loss power of the mesh coupling"),
    "dte_mean_m": ("m", "dynamic transmission error (delta + support x), mean"),
    "dte_rms_m": ("m", "dynamic transmission error, RMS about its mean"),
    "dte_ptp_m": ("m", "dynamic transmission error, peak-to-peak"),
}
"""Unit and description of each per-mesh index (field of MeshIndices)."""

OVERALL_INDICES: Final = (
    ("overall_rattle_index", "W^0.5", "sqrt(sum RI_i), 002 eq. 24"),
    ("total_power_loss_w", "W", "mean over steps of the summed coupling loss powers"),
    ("skip_s", "s", "transient skipped"),
    ("analysed_s", "s", "span of the analysed samples"),
)


def _fmt(value: Any) -> str:
    if isinstance(value, bool) or value is None:
        return str(value)
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return "-" if not math.isfinite(value) else f"{value:.5g}"
    return str(value)


UM_FIELDS: Final = ("half_backlash_m", "displacement_min_m", "displacement_max_m", "dte_mean_m", "dte_rms_m",
                     "dte_ptp_m")
"""Displacement indices, shown in um on the page (``indices.json`` keeps SI metres)."""


def index_rows(run: RunData) -> list[tuple[str, str, str, list[str]]]:
    """Per-mesh index rows: (name, unit, description, value per mesh); every field but ``name``.
    Displacements (:data:`UM_FIELDS`) are shown in um under their name without ``_m``."""
    rows = []
    for field in dataclasses.fields(MeshIndices):
        if field.name == "name":
            continue
        unit, what = INDEX_UNITS.get(field.name, ("", ""))
        values = [getattr(m, field.name) for m in run.indices.meshes]
        name = field.name
        if name in UM_FIELDS:
            name, unit = name[: -len("_m")], "um"
            values = [v * 1e6 if isinstance(v, float) else v for v in values]
        rows.append((name, unit, what, [_fmt(v) for v in values]))
    return rows


def clunk_rows(run: RunData) -> list[list[str]]:
    """Clunk table rows of the magnitude channels (``<point>_mag``): kind, element, event, window,
    channel, p-p and RMS (m/s^2), status; the per-axis rows are in ``indices --clunk --json``."""
    if run.clunk is None:
        return []
    rows = [r for r in run.clunk.rows if r.channel.endswith("_mag")] or list(run.clunk.rows)
    return [[r.kind, r.element, f"{r.event_s:.4f}", f"{r.start_s:.4f}-{r.end_s:.4f}", r.channel,
             _fmt(r.peak_to_peak_m_s2), _fmt(r.rms_m_s2), r.status] for r in rows]


CLUNK_HEADER: Final = ("event", "element", "event (s)", "window (s)", "channel", "p-p (m/s^2)", "RMS (m/s^2)", "status")
SHIFT_HEADER: Final = ("time (s)", "event", "element", "command (s)", "delay (ms)", "detail")


def shift_rows(run: RunData) -> list[list[str]]:
    """Shift-event rows (000 kinds): time, kind, element, command time, delay (ms), detail."""
    out = []
    for e in run.shift_events:
        has_cmd = math.isfinite(e.command_time_s)
        out.append([f"{e.time_s:.4f}", e.kind.value, e.element, f"{e.command_time_s:.4f}" if has_cmd else "-",
                    f"{1e3 * (e.time_s - e.command_time_s):.1f}" if has_cmd else "-", e.detail])
    return out


@dataclass(frozen=True)
class Section:
    """A table of the page: title, a sentence before it, header and rows; a cell of an ``audio``
    column is a WAV file name (an audio player in the HTML page, a link in Markdown)."""

    title: str
    intro: str
    header: tuple[str, ...]
    rows: tuple[tuple[str, ...], ...]
    audio_column: int = -1


@dataclass(frozen=True)
class SoundPage:
    """What ``report --sound`` adds: the sound table and the WAV file of the run and of each event."""

    table: Any  # transmission_sim.sound.table.SoundTable
    run_wav: str
    event_wavs: tuple[str, ...]


def sections(run: RunData, sound: SoundPage | None = None) -> list[Section]:
    """The tables after the event windows: shift events, clunk, sound (those the run has)."""
    out = []
    if run.shift_events:
        out.append(Section("Shift events", "Seed 000 event kinds found in /tcu/command and /driveline/state "
                           "(analysis/shift_events.py); delay = event - command.", SHIFT_HEADER,
                           tuple(tuple(r) for r in shift_rows(run))))
    if run.clunk is not None:
        synth = " The housing FRF set is SYNTHETIC: compare variants, not absolute values." \
            if run.clunk.frf_set.startswith("synthetic") else ""
        out.append(Section("Clunk per event window", "Peak-to-peak and RMS of the housing acceleration magnitude "
                           "per shift-event window (10 ms before to 50 ms after; cross-shifts span both clutches)."
                           + synth, CLUNK_HEADER, tuple(tuple(r) for r in clunk_rows(run))))
    if sound is not None:
        t = sound.table
        note = " SYNTHETIC transfer or FRF set: for listening and ranking, not absolute levels." if t.synthetic else ""
        rows = [("run", f"after {t.skip_s:g} s", "", f"{t.run.start_s:.3f}-{t.run.end_s:.3f}", *_sound_cells(t.run),
                 sound.run_wav)]
        rows += [(str(r.number), r.kind, r.element, f"{r.metrics.start_s:.3f}-{r.metrics.end_s:.3f}",
                  *_sound_cells(r.metrics), wav) for r, wav in zip(t.rows, sound.event_wavs, strict=True)]
        out.append(Section("Sound at the microphone",
                           f"Microphone {t.microphone} through {t.transfer} ({', '.join(t.channels)}): level, "
                           "ISO 532-1 loudness (stationary N, time-varying max and N5), DIN 45692 sharpness, "
                           "Daniel & Weber roughness (- for windows under 0.2 s). Each event's sound is played "
                           "with 0.25 s before and after it; the WAV's JSON sidecar states its full scale in Pa."
                           + note, SOUND_HEADER, tuple(rows), audio_column=len(SOUND_HEADER) - 1))
    return out


SOUND_HEADER: Final = ("#", "event", "element", "window (s)", "L_p (dB)", "N (sone)", "N max (sone)",
                       "N5 (sone)", "S (acum)", "R (asper)", "audio")


def _sound_cells(m: Any) -> tuple[str, ...]:
    return tuple(_fmt(float(v)) for v in (m.spl_db, m.loudness_sone, m.loudness_max_sone, m.loudness_n5_sone,
                                          m.sharpness_acum, m.roughness_asper))


def _md_section(sec: Section) -> list[str]:
    out = ["", f"## {sec.title}", "", sec.intro, ""]
    if not sec.rows:
        return out + ["None."]
    out += ["| " + " | ".join(sec.header) + " |", "|" + "---|" * len(sec.header)]
    for row in sec.rows:
        cells = [f"[{c}]({c})" if j == sec.audio_column and c else _md_cell(c) for j, c in enumerate(row)]
        out.append("| " + " | ".join(cells) + " |")
    return out


def _html_section(sec: Section) -> list[str]:
    e = html.escape
    out = [f"<h2>{e(sec.title)}</h2>", f"<p>{e(sec.intro)}</p>"]
    if not sec.rows:
        return out + ["<p>None.</p>"]
    out.append("<table><tr>" + "".join(f"<th>{e(h)}</th>" for h in sec.header) + "</tr>")
    for row in sec.rows:
        cells = []
        for j, c in enumerate(row):
            if j == sec.audio_column and c:
                cells.append(f'<td><audio controls preload="none" src="{e(c)}"></audio></td>')
            else:
                cls = ' class="n"' if c[:1].isdigit() or c[:1] == "-" and c[1:2].isdigit() else ""
                cells.append(f"<td{cls}>{e(c)}</td>")
        out.append("<tr>" + "".join(cells) + "</tr>")
    return out + ["</table>"]


def _facts(run: RunData) -> list[tuple[str, str]]:
    s = run.series
    custom = run.custom_data
    end = float(s.step_time_s[-1]) if s.step_time_s.size else math.nan
    facts = [
        ("bag", str(run.bag_path)),
        ("scenario", custom.get("transmission_sim.scenario", "(not recorded)")),
        ("scenario file", custom.get("transmission_sim.scenario_path", "(not recorded)")),
        ("overrides", custom.get("transmission_sim.overrides", "{}")),
        ("simulated", f"{end:.6g} s, {s.step_time_s.size} steps"),
        ("run ended", incomplete_note(custom) or custom.get(RUN_END_KEY, "(not recorded)")),
        ("bodies", ", ".join(s.body_names)),
        ("meshes", ", ".join(m.name for m in s.meshes)),
        ("indices skip", f"{run.indices.skip_s:g} s (analysed {run.indices.analysed_s:.6g} s)"),
    ]
    if run.housing is not None:
        synth = " (SYNTHETIC, not measured)" if run.housing.frf_set.startswith("synthetic") else ""
        facts.append(("housing FRF set", run.housing.frf_set + synth))
    facts.append(("topics", ", ".join(f"{t} ({n})" for t, (_, n) in sorted(run.topics.items()))))
    return facts


def _overall(run: RunData) -> list[tuple[str, str, str, str]]:
    return [(name, unit, what, _fmt(getattr(run.indices, name))) for name, unit, what in OVERALL_INDICES]


def _md_cell(text: str) -> str:
    return text.replace("|", "\\|")


def to_markdown(run: RunData, figures: Sequence[tuple[str, str]], notes: Sequence[str] = (),
                sound: SoundPage | None = None) -> str:
    """The summary page in Markdown; ``figures`` = (file name, caption)."""
    title = run.custom_data.get("transmission_sim.scenario", run.bag_path.name)
    out = [f"# Run report: {title}", ""]
    out += [f"- **{k}**: {_md_cell(v)}" for k, v in _facts(run)]
    meshes = [m.name for m in run.indices.meshes]
    out += ["", "## Indices per mesh", "",
            "| index | unit | meaning | " + " | ".join(meshes) + " |",
            "|---|---|---|" + "---:|" * len(meshes)]
    for name, unit, what, values in index_rows(run):
        out.append(f"| `{name}` | {unit} | {what} | " + " | ".join(values) + " |")
    out += ["", "## Overall", "", "| index | unit | meaning | value |", "|---|---|---|---:|"]
    out += [f"| `{n}` | {u} | {w} | {v} |" for n, u, w, v in _overall(run)]
    out += ["", "## Event windows", ""]
    if run.events:
        out += ["| event | start (s) | end (s) |", "|---|---:|---:|"]
        out += [f"| {_md_cell(e.name)} | {e.start_s:.4f} | {e.end_s:.4f} |" for e in run.events]
    else:
        out.append("None in this run (no `transmission_sim.events` in metadata.yaml, constant TCU command).")
    for sec in sections(run, sound):
        out += _md_section(sec)
    if notes:
        out += ["", "## Notes", ""] + [f"- {n}" for n in notes]
    out += ["", "## Figures", ""]
    for file, caption in figures:
        out += [f"### {caption}", "", f"![{caption}]({file})", ""]
    return "\n".join(out).rstrip() + "\n"


def to_html(run: RunData, figures: Sequence[tuple[str, str]], notes: Sequence[str] = (),
            sound: SoundPage | None = None) -> str:
    """The summary page as a self-contained HTML file (images referenced by relative path)."""
    e = html.escape
    title = run.custom_data.get("transmission_sim.scenario", run.bag_path.name)
    meshes = [m.name for m in run.indices.meshes]
    parts = [
        "<!DOCTYPE html>", '<html lang="en"><head><meta charset="utf-8">',
        f"<title>Run report: {e(title)}</title>",
        "<style>body{font-family:sans-serif;max-width:1060px;margin:1em auto}"
        "table{border-collapse:collapse;margin:0.5em 0}td,th{border:1px solid #ccc;padding:2px 6px}"
        "td.n{text-align:right;font-family:monospace;white-space:nowrap}audio{height:28px}img{width:1000px;height:400px}</style>",
        "</head><body>", f"<h1>Run report: {e(title)}</h1>", "<ul>",
    ]
    parts += [f"<li><b>{e(k)}</b>: {e(v)}</li>" for k, v in _facts(run)]
    parts += ["</ul>", "<h2>Indices per mesh</h2>", "<table><tr><th>index</th><th>unit</th><th>meaning</th>"
              + "".join(f"<th>{e(m)}</th>" for m in meshes) + "</tr>"]
    for name, unit, what, values in index_rows(run):
        parts.append(f"<tr><td><code>{e(name)}</code></td><td>{e(unit)}</td><td>{e(what)}</td>"
                     + "".join(f'<td class="n">{e(v)}</td>' for v in values) + "</tr>")
    parts += ["</table>", "<h2>Overall</h2>",
              "<table><tr><th>index</th><th>unit</th><th>meaning</th><th>value</th></tr>"]
    parts += [f'<tr><td><code>{e(n)}</code></td><td>{e(u)}</td><td>{e(w)}</td><td class="n">{e(v)}</td></tr>'
              for n, u, w, v in _overall(run)]
    parts += ["</table>", "<h2>Event windows</h2>"]
    if run.events:
        parts.append("<table><tr><th>event</th><th>start (s)</th><th>end (s)</th></tr>")
        parts += [f'<tr><td>{e(ev.name)}</td><td class="n">{ev.start_s:.4f}</td>'
                  f'<td class="n">{ev.end_s:.4f}</td></tr>' for ev in run.events]
        parts.append("</table>")
    else:
        parts.append("<p>None in this run (no <code>transmission_sim.events</code> in metadata.yaml, "
                     "constant TCU command).</p>")
    for sec in sections(run, sound):
        parts += _html_section(sec)
    if notes:
        parts += ["<h2>Notes</h2>", "<ul>"] + [f"<li>{e(n)}</li>" for n in notes] + ["</ul>"]
    parts.append("<h2>Figures</h2>")
    for file, caption in figures:
        parts += [f"<h3>{e(caption)}</h3>", f'<img src="{e(file)}" alt="{e(caption)}">']
    parts += [f"<!-- index table as JSON: {e(json.dumps(run.indices.to_dict()))} -->", "</body></html>"]
    return "\n".join(parts) + "\n"
