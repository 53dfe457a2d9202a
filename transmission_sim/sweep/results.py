"""Point results on disk and the sweep tables (results.json, results.csv).

Layout of a sweep directory::

    DIR/sweep.json                  the plan of the last run (scenario, axes, mode, fixed overrides)
    DIR/points/<id>/result.json     one finished point: id, overrides, status, error, metrics, bag
    DIR/points/<id>/timing.json     wall and CPU time and worker of that run (not part of the results)
    DIR/points/<id>/bag/            the point's rosbag2 bag
    DIR/results.json, results.csv   every point of the plan in plan order (pending ones too)
    DIR/plots/*.png                 see :mod:`.plots`

With an ensemble (:mod:`.ensemble`) ``points/<id>/`` holds the members (their own ids; a
member's ``result.json`` also has its ``member`` k), and each row of ``results.*`` is a plan point
aggregated over its members: the means under the metric names, and in ``results.csv`` after each
numeric metric ``<metric>.std``, ``<metric>.ci_low``, ``<metric>.ci_high`` (95 % interval of the
mean) and a ``members_ok`` column; ``results.json`` also holds the ``trend`` lines.

``result.json`` is written atomically (a temporary file in the same directory, then
``os.replace``), so a point either has a complete result or none; a point with a result is
finished and never recomputed (failed points only with ``retry_failed``). Everything in
``results.*`` is deterministic: the same plan gives byte-identical tables whether it ran in one
go, resumed, or on a Dask cluster (timings live in ``timing.json``).
"""

from __future__ import annotations

import csv
import io
import json
import os
import tempfile
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from transmission_sim.sweep.plan import Point, SweepPlan

if TYPE_CHECKING:  # .ensemble imports numpy: not at import time, see worker.py
    from transmission_sim.sweep.ensemble import Groups

__all__ = [
    "FINISHED",
    "atomic_write_text",
    "point_dir",
    "read_result",
    "result_record",
    "table_rows",
    "write_result",
    "write_tables",
]

FINISHED = ("ok", "failed")
"""Statuses of a finished point."""


def atomic_write_text(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` through a temporary file in the same directory + ``os.replace``."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "w") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise


def point_dir(out: Path, point_id: str) -> Path:
    """``out/points/<id>``."""
    return out / "points" / point_id


def read_result(out: Path, point_id: str) -> dict[str, Any] | None:
    """The stored result of a point, ``None`` if it has none (or an unreadable one)."""
    path = point_dir(out, point_id) / "result.json"
    try:
        data = json.loads(path.read_text())
    except (FileNotFoundError, json.JSONDecodeError):
        return None
    return data if isinstance(data, dict) and data.get("status") in FINISHED else None


def result_record(point: Point, status: str, metrics: dict[str, Any] | None = None,
                  error: str | None = None, bag: bool = True) -> dict[str, Any]:
    """The content of a point's ``result.json`` (an ensemble member's also says its ``member`` k)."""
    record = {"id": point.id, "overrides": point.overrides, "status": status, "error": error,
              "metrics": metrics or {}, "bag": f"points/{point.id}/bag" if bag else None}
    if point.member is not None:
        record["member"] = point.member
    return record


def write_result(out: Path, record: dict[str, Any], timing: dict[str, Any] | None = None) -> None:
    """Write a point's ``result.json`` atomically (and its ``timing.json``)."""
    d = point_dir(out, record["id"])
    if timing is not None:
        atomic_write_text(d / "timing.json", json.dumps(timing, indent=2, sort_keys=True) + "\n")
    atomic_write_text(d / "result.json", json.dumps(record, indent=2, allow_nan=False) + "\n")


def table_rows(plan: SweepPlan, points: Sequence[Point], out: Path,
               groups: Groups | None = None) -> list[dict[str, Any]]:
    """One row per plan point: index, id, overrides, status, error, metrics, bag; with ``groups``
    (the members of each point, :func:`~.ensemble.ensemble_groups`) aggregated over its members."""
    if groups is not None:
        from transmission_sim.sweep.ensemble import ensemble_row

        return [ensemble_row(p, groups[p.id], {m.id: read_result(out, m.id) for m in groups[p.id]})
                for p in points]
    rows = []
    for p in points:
        stored = read_result(out, p.id)
        if stored is None:
            rows.append({"index": p.index, "id": p.id, "overrides": p.overrides, "status": "pending",
                         "error": None, "metrics": {}, "bag": None})
        else:
            rows.append({"index": p.index, **stored})
    return rows


def _metric_names(rows: Sequence[dict[str, Any]]) -> list[str]:
    names: list[str] = []
    for r in rows:
        for k in r["metrics"]:
            if k not in names:
                names.append(k)
    return names


def _csv_value(v: Any) -> str:
    if v is None:
        return ""
    if isinstance(v, float):
        return repr(v)
    return str(v)


_STAT_COLUMNS = ("std", "ci_low", "ci_high")
"""Per numeric metric of an ensemble row: the ``stats`` fields written after its mean."""


def _columns(rows: Sequence[dict[str, Any]], metrics: Sequence[str],
             ensemble: bool) -> list[tuple[str, str, str | None]]:
    """CSV columns ``(header, metric, stats field or None for the value)``."""
    if not ensemble:
        return [(m, m, None) for m in metrics]
    numeric = {k for r in rows for k in r.get("stats", {})}
    cols: list[tuple[str, str, str | None]] = []
    for m in metrics:
        cols.append((m, m, None))
        cols.extend((f"{m}.{f}", m, f) for f in _STAT_COLUMNS if m in numeric)
    return cols


def write_tables(plan: SweepPlan, points: Sequence[Point], out: Path,
                 groups: Groups | None = None) -> tuple[Path, Path, list[dict[str, Any]], list[str]]:
    """Write ``results.json`` and ``results.csv`` (atomically) and return their paths, the rows and
    the ensemble trend lines of the plan's ``trend`` metrics (``[]`` without an ensemble).

    ``groups``: the members of each point of an ensemble plan (:func:`table_rows`)."""
    rows = table_rows(plan, points, out, groups)
    metrics = _metric_names(rows)
    counts = {s: sum(1 for r in rows if r["status"] == s) for s in ("ok", "failed", "pending")}
    doc = {**plan.to_dict(), "metrics": metrics, "counts": counts, "points": rows}
    ensemble = groups is not None
    trend: list[str] = []
    if ensemble:
        from transmission_sim.sweep.ensemble import trend_lines

        trend = [line for key in plan.trend for line in trend_lines(plan, points, rows, key)]
        doc["trend"] = trend
    json_path, csv_path = out / "results.json", out / "results.csv"
    atomic_write_text(json_path, json.dumps(doc, indent=2, allow_nan=False) + "\n")
    param_cols = [a.path for a in plan.axes] + [p for a in plan.axes for p, _ in a.linked]
    cols = _columns(rows, metrics, ensemble)
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["index", "id", "status", *param_cols, *(c[0] for c in cols),
                *(["members_ok"] if ensemble else []), "error"])
    for r in rows:
        values = [r["metrics"].get(m) if f is None else r.get("stats", {}).get(m, {}).get(f) for _, m, f in cols]
        ok_members = [sum(m["status"] == "ok" for m in r.get("members", []))] if ensemble else []
        w.writerow([r["index"], r["id"], r["status"],
                    *(_csv_value(r["overrides"].get(c)) for c in param_cols),
                    *(_csv_value(v) for v in values), *ok_members,
                    _csv_value(r["error"])])
    atomic_write_text(csv_path, buf.getvalue())
    return json_path, csv_path, rows, trend
