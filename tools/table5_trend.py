"""Re-run the seed 004 Table 5 variants (T_D4 drag 100 ... 1000 %) offline and print the trend.

For each shipped variant: mean and range of the clutch deflection (deg), and per mesh the impact
condition and the peak-to-peak relative acceleration along the line of action (m/s^2), the
quantities of 004 Table 5. Usage (inside the environment):

    tools/ros_env.sh python tools/table5_trend.py [--duration S] [--json]
"""

from __future__ import annotations

import argparse
import json
import math
import tempfile
from pathlib import Path

from transmission_sim.analysis import indices_from_bag, read_mesh_series
from transmission_sim.model import load_scenario
from transmission_sim.simulate import simulate

ROOT = Path(__file__).resolve().parents[1]
VARIANTS = [("100 %", "mt_rattle_3rd_overdrive"), ("150 %", "mt_rattle_td4_150"),
            ("200 %", "mt_rattle_td4_200"), ("220 %", "mt_rattle_td4_220"), ("1000 %", "mt_rattle_td4_1000")]
PAPER = {"100 %": (3.97, "0.59 - 7.35", 910, 425, 245), "150 %": (4.08, "0.72 - 7.45", 535, 305, 245),
         "200 %": (4.27, "0.90 - 7.65", 155, 55, 125), "220 %": (4.32, "0.96 - 7.68", 0.6, 1.1, 4.0),
         "1000 %": (6.04, "1.92 - 10.17", 475, 525, 295)}


def run_variant(name: str, duration_s: float, workdir: Path) -> dict:
    scenario = load_scenario(ROOT / "config" / "scenarios" / f"{name}.yaml",
                             overrides={"run.duration_s": duration_s})
    bag = workdir / name
    simulate(scenario, bag)
    table = json.loads(indices_from_bag(bag).to_json())
    series = read_mesh_series(bag, skip_s=None)  # the scenario's indices.skip_s, as the indices
    names = list(series.body_names)
    theta = series.angle_rad  # (steps, bodies), end of each step
    delta_deg = [math.degrees(row[names.index("flywheel")] - row[names.index("hub")]) for row in theta]
    meshes = {m["name"]: m for m in table["meshes"]}
    return {"clutch_mean_deg": sum(delta_deg) / len(delta_deg), "clutch_min_deg": min(delta_deg),
            "clutch_max_deg": max(delta_deg),
            "meshes": {n: {"impact": m["impact_condition"], "acc_ptp_m_s2": m["rel_acceleration_ptp_m_s2"]}
                       for n, m in meshes.items()}}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=3.0)
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    results = {}
    with tempfile.TemporaryDirectory() as tmp:
        for label, name in VARIANTS:
            results[label] = run_variant(name, args.duration, Path(tmp))
    if args.json:
        print(json.dumps(results, indent=2))
        return
    print(f"{'T_D4':<7} {'clutch mean / range (deg)':<28} {'unloaded':<24} {'3rd (engaged)':<24} {'headset':<24}"
          f"  paper: mean, range, unloaded / engaged / headset (m/s^2)")
    for label, r in results.items():
        m = r["meshes"]
        cells = [f"{m[k]['impact']:<13} {m[k]['acc_ptp_m_s2']:9.1f}" for k in ("gear_unloaded", "gear_3rd", "headset")]
        p = PAPER[label]
        print(f"{label:<7} {r['clutch_mean_deg']:5.2f}, {r['clutch_min_deg']:5.2f} - {r['clutch_max_deg']:5.2f}        "
              f"{cells[0]}  {cells[1]}  {cells[2]}  {p[0]}, {p[1]}, {p[2]} / {p[3]} / {p[4]}")


if __name__ == "__main__":
    main()
