"""The ``transmission-sim ensemble`` subcommand: N perturbed runs of one scenario and their statistics.

::

    transmission-sim ensemble SCENARIO --runs N --out DIR [--duration S] [--set PATH=VALUE ...]
                              [--jobs J] [--eps E] [--first K]

Members k = K .. K + N - 1 (default K = 0) run the scenario with ``engine.mean_torque_nm`` times
``1 + k * E`` (default E = 1e-9, :mod:`.ensemble`) offline, on J local processes (default: all
cores; 0: in this process): each member is one point of the sweep machinery
(``worker.run_point``: ``simulate`` -> ``indices_from_bag``, every numeric index), so ``DIR`` is a
sweep directory of one configuration (``DIR/points/<member id>/``): finished members are kept and
running the command again, also with a larger N, computes only the missing ones. Then::

    DIR/ensemble.json   scenario, overrides, runs, first, eps, perturbation, confidence,
                        members: [{member, id, engine.mean_torque_nm, status, error, bag, metrics}],
                        statistics: analysis.ensemble.EnsembleStats.to_dict() over the ok members

written through a temporary file and a rename, and the per-mesh table on stdout (mean and 95 %
interval of RI, relative acceleration p-p and impact count; the impact-condition counts).

Exit codes: 0 (also with some failed members: named on stderr and in ensemble.json); 1 fewer than
2 members ok; 2 bad input, named (``--runs``, ``--jobs``, ``--eps``, ``--first``, the scenario
file, a ``--set`` item), nothing written; 130 Ctrl-C: finished members stay, and an
``ensemble.json`` of an earlier command is removed so that no file describes a run that did not
finish.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path
from typing import Any

from transmission_sim.sweep.errors import SweepError

__all__ = ["ENSEMBLE_JSON", "add_arguments", "run"]

ENSEMBLE_JSON = "ensemble.json"

EXIT_RUN_FAILED = 1


def add_arguments(p: argparse.ArgumentParser) -> None:
    """Add the ensemble arguments to a (sub)parser."""
    from transmission_sim.sweep.plan import ENSEMBLE_EPS

    p.add_argument("scenario", help="scenario YAML (config/scenarios/...)")
    p.add_argument("--runs", type=int, required=True, metavar="N", help="ensemble members (>= 2)")
    p.add_argument("--out", required=True, metavar="DIR",
                   help="ensemble directory: members' bags and results, ensemble.json (created, or resumed)")
    p.add_argument("--duration", type=float, metavar="S", help="override run.duration_s of every member (s)")
    p.add_argument("--set", action="append", metavar="PATH=VALUE",
                   help="override a scenario or model value by dotted path (the perturbation acts on top)")
    p.add_argument("--jobs", type=int, metavar="J", help="local worker processes (default: all cores; 0: in-process)")
    p.add_argument("--eps", type=float, default=ENSEMBLE_EPS, metavar="E",
                   help=f"member k runs engine.mean_torque_nm * (1 + k * E) (default {ENSEMBLE_EPS:g})")
    p.add_argument("--first", type=int, default=0, metavar="K",
                   help="k of the first member (default 0, the unperturbed run; K = N draws an independent set)")


def _check(args: argparse.Namespace) -> None:
    """Option checks that name the option (SweepError)."""
    if args.runs < 2:
        raise SweepError(f"--runs must be >= 2 (an interval needs two members), got {args.runs}")
    if args.jobs is not None and args.jobs < 0:
        raise SweepError(f"--jobs must be >= 0, got {args.jobs}")
    if not (math.isfinite(args.eps) and args.eps > 0.0):
        raise SweepError(f"--eps must be a finite number > 0, got {args.eps!r}")
    if args.first < 0:
        raise SweepError(f"--first must be >= 0, got {args.first}")
    if args.duration is not None and not (math.isfinite(args.duration) and args.duration > 0.0):
        raise SweepError(f"--duration must be > 0 s, got {args.duration!r}")
    if not Path(args.scenario).is_file():
        raise SweepError(f"{args.scenario}: scenario file does not exist")


def _document(plan: Any, out: Path) -> tuple[dict[str, Any], Any]:
    """ensemble.json's content and the statistics, from the members' stored results."""
    from transmission_sim.sweep.ensemble import PERTURBED_PATH, ensemble_groups, row_stats
    from transmission_sim.sweep.results import read_result

    groups, _ = ensemble_groups(plan, plan.points())
    (group,) = groups.values()
    members = []
    for m in group:
        rec = read_result(out, m.id) or {"status": "pending", "error": None, "metrics": {}, "bag": None}
        members.append({"member": m.member, "id": m.id, PERTURBED_PATH: m.overrides[PERTURBED_PATH],
                        "status": rec["status"], "error": rec.get("error"), "bag": rec.get("bag"),
                        "metrics": rec.get("metrics") or {}})
    stats = row_stats([r for r in members if r["status"] == "ok"])
    doc = {**{k: plan.to_dict()[k] for k in ("scenario", "fixed_overrides", "ensemble")},
           "confidence": stats.confidence, "members": members, "statistics": stats.to_dict()}
    return doc, stats


def run(args: argparse.Namespace) -> int:
    """Run the ensemble (module docstring); the exit code."""
    from transmission_sim.model.overrides import parse_set_items
    from transmission_sim.sweep.ensemble import base_torque_nm, members
    from transmission_sim.sweep.plan import Point, SweepPlan
    from transmission_sim.sweep.results import atomic_write_text
    from transmission_sim.sweep.runner import run_sweep

    _check(args)
    overrides = parse_set_items(args.set or [])
    if args.duration is not None:
        overrides["run.duration_s"] = float(args.duration)
    scenario = Path(args.scenario)
    try:
        t0 = base_torque_nm(scenario, overrides)
        members(Point("", 0, overrides, ()), t0, args.runs, args.eps, args.first)  # the eps bound
    except SweepError as err:
        raise SweepError(f"{scenario}: {err}") from err
    plan = SweepPlan(scenario=scenario, axes=(), fixed=overrides, name="ensemble", metrics=("indices",),
                     ensemble=args.runs, ensemble_eps=args.eps, ensemble_first=args.first)
    out = Path(args.out)
    try:
        outcome = run_sweep(plan, out, workers=args.jobs, progress=sys.stderr)
    except KeyboardInterrupt:
        (out / ENSEMBLE_JSON).unlink(missing_ok=True)
        raise
    doc, stats = _document(plan, out)
    path = out / ENSEMBLE_JSON
    atomic_write_text(path, json.dumps(doc, indent=2, allow_nan=False) + "\n")
    failed = [m for m in doc["members"] if m["status"] != "ok"]
    print(stats.to_text(), end="")
    print(f"members          {len(doc['members']) - len(failed)} ok, {len(failed)} failed; {outcome.computed} run in "
          f"{outcome.compute_time_s:.1f} s on {outcome.workers} worker(s), {outcome.reused} reused\n"
          f"ensemble         {path}", flush=True)
    if failed:
        print(f"transmission-sim: {len(failed)} of {len(doc['members'])} members failed; member "
              f"{failed[0]['member']}: {failed[0]['error']}", file=sys.stderr)
    return EXIT_RUN_FAILED if len(doc["members"]) - len(failed) < 2 else 0
