#!/usr/bin/env python3
"""Seed 003 gear-pair mesh-frequency sweep: NC, CI, CO, up and down, ODTE per frequency.

    tools/ros_env.sh python tools/gear_pair_sweep.py --out DIR [--quick] [--workers 2]
        [--configs nc,ci,co] [--directions up,down] [--load-inertia-ratio 1] [--drive-torque 100]
        [--start-hz 100 --step-hz 25 --count 237 --steps 100000 --skip 50000]

Defaults are 003's numbers (237 frequencies 25 Hz apart from 100 Hz, 1e5 RK4 steps of 1e-6 s per
frequency, the last 5e4 acquired). ``--quick``: 60 frequencies 100 Hz apart, 2e4 steps (1e4
skipped). Scenarios: config/scenarios/gear_pair_{nc,ci,co}.yaml. Writes
DIR/gear_pair_sweep.{csv,json,png} (never overwrites) and prints the peaks.
Library: transmission_sim.studies (gear_pair_study.run_study).
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from transmission_sim.model import ModelError  # noqa: E402
from transmission_sim.studies.errors import StudyError  # noqa: E402
from transmission_sim.studies.gear_pair_study import QUICK, default_scenarios, run_study  # noqa: E402
from transmission_sim.studies.gear_pair_sweep import CONFIGS, DIRECTIONS, SweepSettings  # noqa: E402


def _list(text: str, choices: tuple[str, ...], what: str) -> list[str]:
    items = [x.strip() for x in text.split(",") if x.strip()]
    bad = [x for x in items if x not in choices]
    if bad or not items:
        print(f"gear_pair_sweep: --{what}: expected some of {', '.join(choices)}, got {text!r}", file=sys.stderr)
        raise SystemExit(2)
    return items


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", type=Path, required=True, help="output directory (files in it are never overwritten)")
    ap.add_argument("--quick", action="store_true", help="60 frequencies 100 Hz apart, 2e4 steps each")
    ap.add_argument("--workers", type=int, default=2, help="processes (default 2)")
    ap.add_argument("--configs", default=",".join(CONFIGS), help="comma list of nc, ci, co")
    ap.add_argument("--directions", default=",".join(DIRECTIONS), help="comma list of up, down")
    ap.add_argument("--load-inertia-ratio", type=float, default=1.0, help="i_L = I_L / I_D (003: 1, 10, 50)")
    ap.add_argument("--drive-torque", type=float, default=None, help="T_D (N m) with T_L = T_D (003: 100, 200, 300)")
    ap.add_argument("--start-hz", type=float, default=None)
    ap.add_argument("--step-hz", type=float, default=None)
    ap.add_argument("--count", type=int, default=None)
    ap.add_argument("--steps", type=int, default=None, help="RK4 substeps per frequency")
    ap.add_argument("--skip", type=int, default=None, help="substeps skipped before acquisition")
    ap.add_argument("--start", choices=("continue", "rest"), default=None,
                    help="continue: each frequency from the previous one's state (default); rest: each from the "
                         "undeformed state (independent runs, docs/seed_003_fit.md)")
    args = ap.parse_args(argv)

    configs = _list(args.configs, CONFIGS, "configs")
    directions = _list(args.directions, DIRECTIONS, "directions")
    given = dict(start_hz=args.start_hz, step_hz=args.step_hz, count=args.count,
                 steps_per_frequency=args.steps, skip_steps=args.skip, start=args.start)  # fmt: skip
    scenarios = default_scenarios(ROOT / "config" / "scenarios")
    try:
        base = QUICK if args.quick else SweepSettings()
        settings = dataclasses.replace(base, **{k: v for k, v in given.items() if v is not None})
        command = " ".join(["tools/gear_pair_sweep.py", *(sys.argv[1:] if argv is None else argv)])
        run_study(args.out, {c: scenarios[c] for c in configs}, settings, directions, args.workers,
                  args.load_inertia_ratio, args.drive_torque, log=lambda m: print(f"[gear_pair_sweep] {m}", flush=True),
                  command=command)  # fmt: skip
    except (StudyError, ModelError) as err:
        print(f"gear_pair_sweep: {err}", file=sys.stderr)
        return 2  # bad input
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
