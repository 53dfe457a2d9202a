"""Build one seed's page: run its module, write summary.md / summary.html / comparisons.json.

The page is written into a hidden ``.DIR.partial-<pid>`` directory (``report.partial``) and renamed to ``DIR`` at the
end, so an interrupted or failed build leaves nothing that looks like a finished page (as
``report``).
"""

from __future__ import annotations

import dataclasses
import html
import importlib
import json
import time
from collections.abc import Callable
from pathlib import Path
from typing import Final

from transmission_sim.paper.core import PaperError, SeedPage
from transmission_sim.report.partial import partial_dir

__all__ = ["SEEDS", "to_html", "to_markdown", "write_paper"]

SEEDS: Final[dict[str, str]] = {
    "000": "transmission_sim.paper.seed000",
    "001": "transmission_sim.paper.seed001",
    "002": "transmission_sim.paper.seed002",
    "003": "transmission_sim.paper.seed003",
    "004": "transmission_sim.paper.seed004",
}
"""Seed number -> module with ``build(work: Path, quick: bool) -> SeedPage``."""

_COLUMNS = ("item", "quantity", "paper", "model", "difference", "basis")


def _builder(seed: str) -> Callable[[Path, bool], SeedPage]:
    if seed not in SEEDS:
        raise PaperError(f"unknown seed {seed!r} (seeds: {', '.join(SEEDS)})")
    try:
        module = importlib.import_module(SEEDS[seed])
    except ModuleNotFoundError as err:
        raise PaperError(f"seed {seed}: no page module yet ({SEEDS[seed]})") from err
    return module.build  # type: ignore[no-any-return]


def write_paper(seed: str, out: Path | str, quick: bool = False) -> tuple[Path, SeedPage, float]:
    """Run seed ``seed``'s reproductions and write its page into the new directory ``out``.

    Returns (page directory, the page, wall time in s).

    Raises:
        PaperError: unknown seed, ``out`` exists, or the build failed.
    """
    out = Path(out)
    if out.exists():
        raise PaperError(f"{out}: output already exists; choose a new --out")
    build = _builder(seed)
    t0 = time.monotonic()
    with partial_dir(out, PaperError) as tmp:
        page = build(tmp, quick)
        elapsed = time.monotonic() - t0
        (tmp / "summary.md").write_text(to_markdown(page, elapsed, quick))
        (tmp / "summary.html").write_text(to_html(page, elapsed, quick))
        (tmp / "comparisons.json").write_text(json.dumps(_as_dict(page, elapsed, quick), indent=2) + "\n")
    return out, page, elapsed


def _as_dict(page: SeedPage, elapsed_s: float, quick: bool) -> dict[str, object]:
    return {"seed": page.seed, "title": page.title, "quick": quick, "elapsed_s": round(elapsed_s, 1),
            "comparisons": [dataclasses.asdict(c) for c in page.comparisons],
            "not_reproduced": [dataclasses.asdict(n) for n in page.not_reproduced],
            "commands": list(page.commands), "notes": list(page.notes)}


def _counts(page: SeedPage) -> str:
    kinds = [c.basis for c in page.comparisons]
    parts = [f"{kinds.count(k)} {k}" for k in ("predicted", "calibrated", "chosen") if kinds.count(k)]
    return (f"{len(page.comparisons)} results compared ({', '.join(parts) or 'none'}), "
            f"{len(page.not_reproduced)} not reproduced")


def _md_cell(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def to_markdown(page: SeedPage, elapsed_s: float, quick: bool) -> str:
    """The page as Markdown: summary table, notes, figures, not reproduced, commands."""
    lines = [f"# Seed {page.seed}: {page.title}", "",
             f"{_counts(page)}. Built in {elapsed_s:.0f} s{' (--quick: shortened runs)' if quick else ''}.", "",
             "Basis: **predicted** = nothing was fitted on this result; **calibrated** = a parameter was "
             "chosen so that it matches; **chosen** = the paper gives no value, only the direction or shape "
             "compares.", "",
             "| " + " | ".join(_COLUMNS) + " |", "|" + "---|" * len(_COLUMNS)]
    for c in page.comparisons:
        lines.append("| " + " | ".join(_md_cell(getattr(c, k)) for k in _COLUMNS) + " |")
    notes = [(c.item, c.note) for c in page.comparisons if c.note]
    if notes:
        lines += ["", "## How each number was obtained", ""]
        lines += [f"- **{_md_cell(item)}**: {note}" for item, note in notes]
    if page.notes:
        lines += ["", "## Notes", ""] + [f"{n}\n" for n in page.notes]
    for file, caption in page.figures:
        lines += ["", f"![{caption}]({file})", "", f"*{caption}*"]
    lines += ["", "## Not reproduced", ""]
    lines += [f"- **{_md_cell(n.item)}**: {n.reason}" for n in page.not_reproduced] or ["- (none)"]
    if page.commands:
        lines += ["", "## Reproduce by hand", "", "```"] + list(page.commands) + ["```"]
    return "\n".join(lines) + "\n"


_CSS = """body{font-family:sans-serif;max-width:1200px;margin:2em auto;padding:0 1em;color:#222}
table{border-collapse:collapse;margin:1em 0;font-size:0.92em}th,td{border:1px solid #bbb;padding:4px 8px;
text-align:left;vertical-align:top}th{background:#eee}td.predicted{background:#e8f4e8}
td.calibrated{background:#fff4dc}td.chosen{background:#eef0f8}img{max-width:100%;border:1px solid #ddd}
figcaption{font-style:italic;margin-bottom:1.5em}pre{background:#f6f6f6;padding:0.8em;overflow-x:auto}"""


def to_html(page: SeedPage, elapsed_s: float, quick: bool) -> str:
    """The same page as self-contained HTML (figures by relative path)."""
    e = html.escape
    rows = "".join("<tr>" + "".join(f'<td class="{e(c.basis)}">{e(getattr(c, k))}</td>' if k == "basis"
                                    else f"<td>{e(getattr(c, k))}</td>" for k in _COLUMNS) + "</tr>"
                   for c in page.comparisons)
    head = "".join(f"<th>{k}</th>" for k in _COLUMNS)
    parts = [f"<!doctype html><html><head><meta charset='utf-8'><title>Seed {e(page.seed)}</title>"
             f"<style>{_CSS}</style></head><body>",
             f"<h1>Seed {e(page.seed)}: {e(page.title)}</h1>",
             f"<p>{e(_counts(page))}. Built in {elapsed_s:.0f} s{' (--quick: shortened runs)' if quick else ''}.</p>",
             "<p>Basis: <b>predicted</b> = nothing was fitted on this result; <b>calibrated</b> = a parameter "
             "was chosen so that it matches; <b>chosen</b> = the paper gives no value, only the direction or "
             "shape compares.</p>",
             f"<table><tr>{head}</tr>{rows}</table>"]
    notes = [(c.item, c.note) for c in page.comparisons if c.note]
    if notes:
        parts.append("<h2>How each number was obtained</h2><ul>"
                     + "".join(f"<li><b>{e(i)}</b>: {e(n)}</li>" for i, n in notes) + "</ul>")
    if page.notes:
        parts.append("<h2>Notes</h2>" + "".join(f"<p>{e(n)}</p>" for n in page.notes))
    for file, caption in page.figures:
        parts.append(f"<figure><img src='{e(file)}' alt='{e(caption)}'><figcaption>{e(caption)}</figcaption></figure>")
    parts.append("<h2>Not reproduced</h2><ul>"
                 + ("".join(f"<li><b>{e(n.item)}</b>: {e(n.reason)}</li>" for n in page.not_reproduced) or "<li>(none)</li>")
                 + "</ul>")
    if page.commands:
        parts.append("<h2>Reproduce by hand</h2><pre>" + e("\n".join(page.commands)) + "</pre>")
    parts.append("</body></html>\n")
    return "\n".join(parts)
