"""Ensembles: N perturbed runs per configuration, their statistics, and the trends they support.

Rattle is chaotic (:mod:`transmission_sim.analysis.ensemble`), so a sweep point with
``ensemble`` N runs as N **members** and reports the mean and the 95 % interval of the mean of
every metric over them instead of one run.

**Perturbation** (deterministic: the same N, ``first`` and scenario give the same members). Member
k, ``k = first .. first + N - 1``, runs the point's overrides plus::

    engine.mean_torque_nm = T_0 * (1 + k * eps)        (eps = 1e-9 by default)

with T_0 the point's mean engine torque (the scenario's after the point's own overrides, so a
swept or linked torque is perturbed too). k = 0 is the unperturbed run. Why this one knob: every
scenario has it (``engine.mean_torque_nm`` is required); a relative change of 1e-9 (5e-9 N m on
seed 004's 5.39 N m) is far below anything known of a real configuration, so the members are one
configuration to every precision that matters, and the rattle dynamics themselves amplify the
difference (drag case II: members part within about 0.3 s). The harmonic phases are left alone:
a second knob would not change what is sampled (the spread of a chaotic response), only make
the members harder to reproduce by hand. ``first`` shifts k, so ``first = N`` draws an
independent set of N members. T_0 = 0 is refused (every member would be the same run), and so
is a factor ``1 + k * eps`` outside (0.5, 2) (that is a different configuration, not a
perturbation).

A case that is not chaotic gives members that agree to about eps and an interval of width about
0: its single run is reproducible, and the ensemble shows it.

**Ids.** A member is a configuration like any point: its id is :func:`~.plan.point_id` of its
overrides, so rerunning with a larger N computes only the new members, and a member equal to an
earlier plain point (the same overrides) reuses its result. The points of the plan keep the ids
they have without ``ensemble``; in ``results.*`` each point row aggregates its members.

**Point row** (``results.json``): ``status`` ``pending`` while any member is, ``failed`` with
fewer than 2 ok members, else ``ok`` (failed members named in ``error``); ``metrics`` the means
(the majority for ``<mesh>.impact_condition``); ``stats`` per metric mean / std / interval;
``conditions`` per mesh the condition counts; ``members`` k, id and status of each member.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from transmission_sim.analysis.ensemble import (
    CONFIDENCE,
    OVERALL_KEY,
    EnsembleStats,
    MetricStats,
    ensemble_stats,
    trend,
)
from transmission_sim.sweep.errors import SweepError
from transmission_sim.sweep.plan import ENSEMBLE_EPS, Point, SweepPlan, point_id

__all__ = [
    "ENSEMBLE_EPS",
    "PERTURBED_PATH",
    "base_torque_nm",
    "ensemble_groups",
    "ensemble_row",
    "member_torque_nm",
    "members",
    "row_stats",
    "trend_lines",
]

PERTURBED_PATH = "engine.mean_torque_nm"
"""The override each member perturbs."""

Groups = dict[str, tuple[Point, ...]]


def member_torque_nm(base_torque_nm: float, k: int, eps: float = ENSEMBLE_EPS) -> float:
    """T_k = T_0 * (1 + k * eps) (N m)."""
    return float(base_torque_nm) * (1.0 + k * eps)


def base_torque_nm(scenario: Path | str, overrides: Mapping[str, Any]) -> float:
    """T_0: ``engine.mean_torque_nm`` of ``scenario`` with ``overrides`` (N m).

    Raises:
        SweepError: The scenario does not load (``"<Type>: <message>"``, as a point's error), or T_0 = 0.
    """
    from transmission_sim.model import ModelError, load_scenario

    try:
        t0 = float(load_scenario(scenario, overrides=dict(overrides)).engine.mean_torque_nm)
    except (ModelError, OSError, ValueError, TypeError, KeyError) as err:
        raise SweepError(f"{type(err).__name__}: {err}") from err
    if t0 == 0.0:
        raise SweepError(f"{PERTURBED_PATH} is 0 N m: the ensemble perturbation T_0 * (1 + k * eps) "
                         "would make every member the same run")
    return t0


def members(point: Point, base_torque_nm: float, runs: int, eps: float = ENSEMBLE_EPS,
            first: int = 0) -> tuple[Point, ...]:
    """The members ``k = first .. first + runs - 1`` of ``point`` (module docstring).

    Raises:
        SweepError: A factor ``1 + k * eps`` outside (0.5, 2).
    """
    last = first + runs - 1
    for k in (first, last):
        if not 0.5 < 1.0 + k * eps < 2.0:
            raise SweepError(f"ensemble member {k}: torque factor 1 + k * eps = {1.0 + k * eps:g} is not a "
                             "small perturbation; use a smaller eps")
    out = []
    for k in range(first, first + runs):
        overrides = {**point.overrides, PERTURBED_PATH: member_torque_nm(base_torque_nm, k, eps)}
        out.append(Point(point_id(overrides), point.index, overrides, point.coords, member=k))
    return tuple(out)


def ensemble_groups(plan: SweepPlan, points: Sequence[Point]) -> tuple[Groups, dict[str, str]]:
    """Per point id, its members; a point whose scenario does not load is its own group of one.

    Returns:
        ``(groups, errors)``: ``errors`` maps the id of each point that does not load to its error.

    Raises:
        SweepError: ``plan.ensemble`` is 0, or a bad eps / first (:func:`members`).
    """
    if plan.ensemble < 2:
        raise SweepError(f"ensemble_groups: the plan has no ensemble (ensemble = {plan.ensemble})")
    groups: Groups = {}
    errors: dict[str, str] = {}
    for p in points:
        if p.id in groups:
            continue
        try:
            t0 = base_torque_nm(plan.scenario, p.overrides)
        except SweepError as err:
            groups[p.id], errors[p.id] = (p,), str(err)
            continue
        groups[p.id] = members(p, t0, plan.ensemble, plan.ensemble_eps, plan.ensemble_first)
    return groups, errors


def row_stats(records: Sequence[Mapping[str, Any]], confidence: float = CONFIDENCE) -> EnsembleStats:
    """:func:`~transmission_sim.analysis.ensemble.ensemble_stats` of the ``metrics`` of member records."""
    return ensemble_stats([r.get("metrics") or {} for r in records], confidence)


def _point_metrics(records: Sequence[Mapping[str, Any]], stats: EnsembleStats) -> dict[str, Any]:
    """Means of the numeric metrics and majorities of the conditions, in the members' key order."""
    majority = {f"{c.mesh}.impact_condition": c.majority for c in stats.conditions}
    out: dict[str, Any] = {}
    for r in records:
        for key in r.get("metrics") or {}:
            if key in out:
                continue
            if key in majority:
                out[key] = majority[key]
            elif (s := stats.get(key)) is not None:
                out[key] = s.mean if math.isfinite(s.mean) else None
    return out


def ensemble_row(point: Point, group: Sequence[Point], stored: Mapping[str, Mapping[str, Any] | None],
                 confidence: float = CONFIDENCE) -> dict[str, Any]:
    """The results row of an ensemble point from its members' stored records (module docstring).

    Args:
        point: The plan point.
        group: Its members (:func:`ensemble_groups`), or ``(point,)`` when its scenario does not load.
        stored: Record (``result.json`` content) or ``None`` per member id.
        confidence: Of the intervals.
    """
    row: dict[str, Any] = {"index": point.index, "id": point.id, "overrides": point.overrides,
                           "status": "pending", "error": None, "metrics": {}, "bag": None,
                           "stats": {}, "conditions": {}, "members": []}
    if len(group) == 1 and group[0].member is None:  # the point itself, invalid
        rec = stored.get(point.id)
        if rec is not None:
            row.update(status=rec["status"], error=rec.get("error"))
        return row
    records = [stored.get(m.id) for m in group]
    row["members"] = [{"member": m.member, "id": m.id, "status": r["status"] if r else "pending"}
                      for m, r in zip(group, records, strict=True)]
    if any(r is None for r in records):
        return row
    ok = [r for r in records if r is not None and r["status"] == "ok"]
    failed = [(m, r) for m, r in zip(group, records, strict=True) if r is not None and r["status"] != "ok"]
    first_error = f"; member {failed[0][0].member}: {failed[0][1].get('error')}" if failed else ""
    if len(ok) < 2:
        row.update(status="failed", error=f"{len(ok)} of {len(group)} members ok, an interval needs 2{first_error}")
        return row
    stats = row_stats(ok, confidence)
    row.update(status="ok", error=f"{len(failed)} of {len(group)} members failed{first_error}" if failed else None,
               metrics=_point_metrics(ok, stats),
               stats={s.name: s.to_dict() for s in stats.metrics},
               conditions={c.mesh: c.to_dict() for c in stats.conditions})
    return row


def _fmt(v: Any) -> str:
    return f"{v:.4g}" if isinstance(v, float) else str(v)


def _stats_of(row: Mapping[str, Any], key: str) -> MetricStats | None:
    d = row.get("stats", {}).get(key) if row["status"] == "ok" else None
    return MetricStats.from_dict(d) if d else None


def trend_lines(plan: SweepPlan, points: Sequence[Point], rows: Sequence[Mapping[str, Any]],
                key: str = OVERALL_KEY) -> list[str]:
    """Along the first varied axis, between consecutive points: is there a trend of ``key``?

    A grid gives one run of consecutive points per combination of the other axes (named at the
    start of each line), samples mode one run in the order of the axis value. Each pair reads
    ``up`` / ``down`` where the intervals separate, else ``no claim``. The first line is the
    heading; ``[]`` for a plan without ensemble or without a varied axis.
    """
    if not plan.ensemble or not plan.varied_axes:
        return []
    axis = plan.varied_axes[0]
    j = next(i for i, a in enumerate(plan.axes) if a is axis)
    by_id = {r["id"]: r for r in rows}
    runs: dict[tuple[Any, ...], list[Point]] = {}
    for p in points:
        runs.setdefault(tuple(c for i, c in enumerate(p.coords) if i != j) if plan.mode == "grid" else (), []).append(p)
    pct = round(100 * CONFIDENCE)
    lines = [f"{key} along {axis.path} ({pct} % intervals of {plan.ensemble} members per point; "
             "a trend only where they separate):"]
    others = [a for i, a in enumerate(plan.axes) if i != j and a in plan.varied_axes]
    for run in runs.values():
        run.sort(key=lambda p: p.coords[j] if plan.mode == "grid" else float(p.overrides[axis.path]))
        where = ", ".join(f"{a.path}={_fmt(run[0].overrides[a.path])}" for a in others)
        for a, b in zip(run, run[1:]):
            sa, sb = _stats_of(by_id[a.id], key), _stats_of(by_id[b.id], key)
            if sa is None or sb is None:
                word = "no claim (a point is not ok)"
            else:
                t = trend(sa, sb)
                word = "no claim (intervals overlap)" if t == "none" else f"{t} (intervals separate)"
            lines.append(f"{'at ' + where + ': ' if where else ''}"
                         f"{_fmt(a.overrides[axis.path])} -> {_fmt(b.overrides[axis.path])}: {word}")
    return lines
