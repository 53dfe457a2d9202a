"""The ``transmission-sim sweep`` subcommand: arguments and what it runs (``cli.py`` stays thin).

::

    transmission-sim sweep SCENARIO --set PATH=VALUES [--link PATH=VALUES] ... [--grid | --samples N]
                           --out DIR [--workers N] [--scheduler tcp://HOST:PORT] [--duration S]
                           [--seed N] [--retry-failed] [--ensemble N]
    transmission-sim sweep --study config/studies/FILE.yaml --out DIR [same options]
    transmission-sim sweep --study A.yaml --study B.yaml --out DIR      # each into DIR/<study name>

An existing ``--out`` of the same scenario is resumed: finished points are not recomputed.
Errors are raised as :class:`~transmission_sim.sweep.errors.SweepError` (a ``ValueError``: exit 2).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from transmission_sim.sweep.errors import SweepError
from transmission_sim.sweep.plan import SweepPlan, axes_from_cli, load_study, scenario_seed

__all__ = ["add_arguments", "plan_from_args", "run"]


class _Ordered(argparse.Action):
    """Append ``(flag kind, text)`` to one list so --set / --link keep their command-line order."""

    def __call__(self, parser: argparse.ArgumentParser, namespace: argparse.Namespace, values: Any,
                 option_string: str | None = None) -> None:
        items = list(getattr(namespace, self.dest, None) or [])
        items.append((self.const, values))
        setattr(namespace, self.dest, items)


def add_arguments(p: argparse.ArgumentParser) -> None:
    """Add the sweep arguments to a (sub)parser."""
    p.add_argument("scenario", nargs="?", help="scenario YAML (or give --study)")
    p.add_argument("--study", action="append",
                   help="study file (config/studies/*.yaml): scenario, parameters, mode, duration; give it "
                        "more than once to run several studies, each into DIR/<study name>")
    p.add_argument("--set", dest="params", action=_Ordered, const="set", metavar="PATH=VALUES",
                   help="swept parameter: a,b,c | start:stop:num | log:start:stop:num "
                        "(e.g. model.couplings.drag_unloaded.coefficient_nms_rad=log:1e-3:1e-1:5)")
    p.add_argument("--link", dest="params", action=_Ordered, const="link", metavar="PATH=VALUES",
                   help="a parameter moving with the --set before it, value by value")
    mode = p.add_mutually_exclusive_group()
    mode.add_argument("--grid", action="store_true", help="full factorial (default)")
    mode.add_argument("--samples", type=int, metavar="N", help="N Latin-hypercube points over the ranges")
    p.add_argument("--seed", type=int, help="Latin-hypercube seed (default: the scenario's run.seed)")
    p.add_argument("--out", required=True, metavar="DIR", help="sweep directory (created, or resumed)")
    p.add_argument("--workers", type=int, metavar="N", help="local worker processes (default: all cores; 0: in-process)")
    p.add_argument("--scheduler", metavar="tcp://HOST:PORT", help="run on this Dask scheduler instead")
    p.add_argument("--duration", type=float, metavar="S", help="override run.duration_s of every point (s)")
    p.add_argument("--retry-failed", action="store_true", help="rerun points whose stored result failed")
    p.add_argument("--metrics", metavar="NAMES", help="comma-separated: rattle (default), clunk (000 clunk indices per shift "
                                     "window; needs housing.frf), indices (every numeric rattle index), sound "
                                     "(loudness per shift window; with --sound-transfer)")
    p.add_argument("--sound-transfer", metavar="FRF", help="the sound-transfer set of --metrics sound (CSV / UFF58, "
                                                          "e.g. config/sound/synthetic_sound_p1.csv)")
    p.add_argument("--ensemble", type=int, metavar="N",
                   help="run every point as N >= 2 members (engine.mean_torque_nm * (1 + k * 1e-9)) and report the "
                        "mean and 95 %% interval of each metric (default: the study's ensemble, else one run; "
                        "0: one run per point even where the study asks for an ensemble)")


def plan_from_args(args: argparse.Namespace, study: str | None = None) -> SweepPlan:
    """Build the plan from the parsed arguments; ``study``: the study file to plan (default the one
    ``--study``, if given; :func:`run` passes each of several).

    Raises:
        SweepError: Naming the argument.
    """
    params = args.params or []
    seed: int | None
    if study is None:
        if len(args.study or []) > 1:
            raise SweepError("plan_from_args: one --study at a time (run() passes each as ``study``)")
        study = (args.study or [None])[0]
    if study:
        if args.scenario:
            raise SweepError("give either SCENARIO or --study, not both")
        plan = load_study(study)
        fixed = dict(plan.fixed)
        axes = list(plan.axes)
        mode, samples, seed = plan.mode, plan.samples, plan.seed
        scenario, name, metrics, ensemble, trend = plan.scenario, plan.name, plan.metrics, plan.ensemble, plan.trend
        sound = plan.sound_transfer
    else:
        if not args.scenario:
            raise SweepError("give a SCENARIO (or --study FILE)")
        scenario, name = Path(args.scenario), ""
        fixed, axes = {}, []
        mode, samples, seed = "grid", 0, None
        metrics, ensemble, trend = ("rattle",), 0, SweepPlan.trend
        sound = None
    if args.metrics:
        metrics = tuple(m.strip() for m in args.metrics.split(",") if m.strip())
    if getattr(args, "sound_transfer", None):
        sound = Path(args.sound_transfer)
    if "sound" not in metrics:
        sound = None  # --metrics without sound over a study that has it
    for a in axes_from_cli(params):
        # a single-valued --set is a fixed override (on top of a study: it replaces the study's)
        if len(a.spec.values) == 1 and not a.linked:
            if a.path in fixed and not args.study:
                raise SweepError(f"--set {a.path} given twice")
            fixed[a.path] = a.spec.values[0]
            axes = [b for b in axes if b.path != a.path]
        else:
            axes.append(a)
    if args.duration is not None:
        if "run.duration_s" in fixed and not args.study:
            raise SweepError("--duration and --set run.duration_s=... both given")
        fixed["run.duration_s"] = float(args.duration)
    if args.samples is not None:
        mode, samples = "samples", int(args.samples)
    elif args.grid:
        mode = "grid"
    if args.seed is not None:
        seed = int(args.seed)
    if args.ensemble is not None:
        if args.ensemble < 2 and args.ensemble != 0:
            raise SweepError(f"--ensemble must be >= 2 members (an interval needs two) or 0 (one run per point), "
                             f"got {args.ensemble}")
        ensemble = args.ensemble
    if not Path(scenario).is_file():
        raise SweepError(f"{scenario}: scenario file does not exist")
    if seed is None:
        seed = scenario_seed(Path(scenario), fixed) if mode == "samples" else 0
    if not axes:
        raise SweepError("no parameter to sweep: give a --set PATH=VALUES with more than one value")
    return SweepPlan(scenario=Path(scenario), axes=tuple(axes),
                     mode=mode, samples=samples,  # type: ignore[arg-type]
                     seed=seed, fixed=fixed, name=name, metrics=metrics, ensemble=ensemble, trend=trend,
                     sound_transfer=sound)


def run(args: argparse.Namespace) -> int:
    """Run the sweep; 0 when every point ran (failed points included), 130 when interrupted."""
    from transmission_sim.sweep.runner import run_sweep

    studies = args.study or [None]
    plans = [plan_from_args(args, s) for s in studies]  # all checked before any runs
    for plan in plans:
        out = Path(args.out) if len(plans) == 1 else Path(args.out) / (plan.name or Path(plan.scenario).stem)
        if len(plans) > 1:
            print(f"study {plan.name}: {out}", flush=True)
        outcome = run_sweep(plan, out, workers=args.workers, scheduler=args.scheduler,
                            progress=sys.stderr, retry_failed=args.retry_failed)
        print(outcome.to_text(), flush=True)
    return 0
