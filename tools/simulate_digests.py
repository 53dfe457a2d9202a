#!/usr/bin/env python3
"""Digests of the ``simulate`` bag of every shipped scenario: the bitwise reference of a kernel change.

Each scenario runs offline for the duration in ``RUNS`` (long enough to hold its events: the DCT
upshift and the AT power shift run whole), and every topic's messages (log time + CDR bytes) are
hashed. A kernel refactoring that is meant to change nothing must reproduce every digest;
``tests/model/test_simulate_digests.py`` compares against ``tests/model/data/simulate_digests.json``,
which was written by this tool from the code *before* the change (issue 20).

Usage: tools/ros_env.sh python tools/simulate_digests.py [--write FILE] [--check FILE] [NAME ...]
"""

from __future__ import annotations

import argparse
import hashlib
import json
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SCENARIOS = ROOT / "config" / "scenarios"

# scenario -> sim time (s) hashed; None = the scenario's own duration
RUNS: dict[str, float | None] = {
    "at8_d2_to_d3": None,
    "at8_d2_to_d3_dte": 0.3,
    "dct_closed_loop": 0.3,
    "dct_downshift_4_to_1": 0.3,
    "dct_rattle_1st": 0.3,
    "dct_rattle_1st_preselect_4th": 0.3,
    "dct_upshift_1_to_4": None,
    "gear_pair_ci": 0.02,
    "gear_pair_co": 0.02,
    "gear_pair_nc": 0.02,
    "mt_rattle_3rd_overdrive": 0.3,
    "mt_rattle_3rd_unloaded_1st": 0.2,
    "mt_rattle_3rd_unloaded_2nd": 0.2,
    "mt_rattle_drag_case_1": 0.2,
    "mt_rattle_drag_case_2": 0.2,
    "mt_rattle_td4_1000": 0.2,
    "mt_rattle_td4_150": 0.2,
    "mt_rattle_td4_200": 0.2,
    "mt_rattle_td4_220": 0.2,
    "mt_rattle_3rd_vehicle_850rpm": 0.2,
    "mt_rattle_3rd_vehicle_950rpm": 0.2,
    "mt_runup_3rd_vehicle": 0.2,
    "spur_pair_dte": 0.2,
}
# variants run with overrides: name -> (shipped scenario, sim time (s), overrides). Smoothed contact
# takes the plain-RK4 kernel (kernel.advance_plain), which no shipped scenario uses as shipped.
VARIANTS: dict[str, tuple[str, float, dict[str, object]]] = {
    "mt_rattle_3rd_overdrive@smoothed": ("mt_rattle_3rd_overdrive", 0.3, {"run.contact": "smoothed"}),
    "gear_pair_nc@smoothed": ("gear_pair_nc", 0.02, {"run.contact": "smoothed"}),
}


def scenario_digest(name: str, work: Path) -> dict[str, str]:
    """sha256 per topic of the ``simulate`` bag of scenario or variant ``name`` (its duration)."""
    from transmission_sim.bag import BagReader
    from transmission_sim.model import load_scenario
    from transmission_sim.simulate import simulate

    if name in VARIANTS:
        base, duration, extra = VARIANTS[name]
        overrides = {"run.duration_s": duration, **extra}
    else:
        base, duration = name, RUNS[name]
        overrides = {} if duration is None else {"run.duration_s": duration}
    path = SCENARIOS / f"{base}.yaml"
    scenario = load_scenario(path, overrides=overrides)
    out = work / name
    simulate(scenario, out, overrides=overrides)
    hashes: dict[str, hashlib._Hash] = {}
    with BagReader(out) as reader:
        for topic, time_ns, _, raw in reader.raw_messages():
            h = hashes.setdefault(topic, hashlib.sha256())
            h.update(time_ns.to_bytes(8, "little", signed=True))
            h.update(len(raw).to_bytes(8, "little"))
            h.update(bytes(raw))
    return {topic: h.hexdigest() for topic, h in sorted(hashes.items())}


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("names", nargs="*", help="scenarios (default: all of RUNS)")
    p.add_argument("--write", type=Path, help="write the digests as JSON to this file")
    p.add_argument("--check", type=Path, help="compare with the digests in this JSON file")
    a = p.parse_args(argv)
    names = a.names or sorted(RUNS) + sorted(VARIANTS)
    unknown = [n for n in names if n not in RUNS and n not in VARIANTS]
    if unknown:
        print(f"simulate_digests: unknown scenario(s) {', '.join(unknown)}", file=sys.stderr)
        return 2
    shipped = sorted(f.stem for f in SCENARIOS.glob("*.yaml"))
    if not a.names and shipped != sorted(RUNS):
        print(f"simulate_digests: RUNS does not list every shipped scenario: {sorted(set(shipped) ^ set(RUNS))}",
              file=sys.stderr)
        return 2
    with tempfile.TemporaryDirectory() as tmp:
        result = {n: scenario_digest(n, Path(tmp)) for n in names}
    if a.write:
        a.write.write_text(json.dumps({"runs_s": {n: RUNS[n] if n in RUNS else VARIANTS[n][1] for n in names},
                                             "digests": result}, indent=1) + "\n")
    bad = 0
    if a.check:
        ref = json.loads(a.check.read_text())["digests"]
        for n in names:
            for topic, d in result[n].items():
                if ref.get(n, {}).get(topic) != d:
                    print(f"{n}: {topic}: differs")
                    bad += 1
    if not a.write and not a.check:
        print(json.dumps(result, indent=1))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
