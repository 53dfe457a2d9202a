"""The summary page of a report, as Markdown and as HTML (same content).

Sections: run facts (bag, scenario, overrides, duration, topics), the index table of
:class:`~transmission_sim.analysis.IndexTable` (one row per index, named by its field of
:class:`~transmission_sim.analysis.MeshIndices`, one column per mesh), the overall values, the
event windows and the figures.
"""

from __future__ import annotations

import dataclasses
import html
import json
import math
from collections.abc import Sequence
from typing import Any, Final

from transmission_sim.analysis import MeshIndices
from transmission_sim.bag.run_end import RUN_END_KEY, incomplete_note
from transmission_sim.report.data import RunData

__all__ = ["INDEX_UNITS", "OVERALL_INDICES", "index_rows", "to_html", "to_markdown"]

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


def index_rows(run: RunData) -> list[tuple[str, str, str, list[str]]]:
    """Per-mesh index rows: (field name, unit, description, value per mesh); every field but ``name``."""
    rows = []
    for field in dataclasses.fields(MeshIndices):
        if field.name == "name":
            continue
        unit, what = INDEX_UNITS.get(field.name, ("", ""))
        rows.append((field.name, unit, what,
                     [_fmt(getattr(m, field.name)) for m in run.indices.meshes]))
    return rows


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


def to_markdown(run: RunData, figures: Sequence[tuple[str, str]], notes: Sequence[str] = ()) -> str:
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
    if notes:
        out += ["", "## Notes", ""] + [f"- {n}" for n in notes]
    out += ["", "## Figures", ""]
    for file, caption in figures:
        out += [f"### {caption}", "", f"![{caption}]({file})", ""]
    return "\n".join(out).rstrip() + "\n"


def to_html(run: RunData, figures: Sequence[tuple[str, str]], notes: Sequence[str] = ()) -> str:
    """The summary page as a self-contained HTML file (images referenced by relative path)."""
    e = html.escape
    title = run.custom_data.get("transmission_sim.scenario", run.bag_path.name)
    meshes = [m.name for m in run.indices.meshes]
    parts = [
        "<!DOCTYPE html>", '<html lang="en"><head><meta charset="utf-8">',
        f"<title>Run report: {e(title)}</title>",
        "<style>body{font-family:sans-serif;max-width:1060px;margin:1em auto}"
        "table{border-collapse:collapse;margin:0.5em 0}td,th{border:1px solid #ccc;padding:2px 6px}"
        "td.n{text-align:right;font-family:monospace}img{width:1000px;height:400px}</style>",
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
    if notes:
        parts += ["<h2>Notes</h2>", "<ul>"] + [f"<li>{e(n)}</li>" for n in notes] + ["</ul>"]
    parts.append("<h2>Figures</h2>")
    for file, caption in figures:
        parts += [f"<h3>{e(caption)}</h3>", f'<img src="{e(file)}" alt="{e(caption)}">']
    parts += [f"<!-- index table as JSON: {e(json.dumps(run.indices.to_dict()))} -->", "</body></html>"]
    return "\n".join(parts) + "\n"
