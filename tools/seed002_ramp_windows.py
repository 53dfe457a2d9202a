#!/usr/bin/env python3
# Windowed seed-002 indices along the excitation ramp of a dct_rattle_* bag, or per point of a sweep:
#   tools/ros_env.sh python tools/seed002_ramp_windows.py BAG [--edges 0.5,1,2,...] [--json OUT]
#   tools/ros_env.sh python tools/seed002_ramp_windows.py --sweep DIR [--pair gear_5] [--png PREFIX]
"""Windowed seed-002 indices along the excitation ramp of a ``dct_rattle_*`` bag.

Per time window: the bench amplitude A (rad/s^2, the scenario's ramp at the window centre,
``A = scale * amplitude_nm / I_dyno``), the measured 2nd-order (50 Hz) acceleration amplitude of
the inner input shaft (projection of its speed on the excitation order), per idle mesh the
rattle index RI = RMS(F v) (002 eq. 22-23, W) and impact condition (``analysis.indices``), the
overall index sqrt(sum RI_i) over the *idle* meshes (002 eq. 24; the loaded 1st pair is left
out, ``--loaded``), and the power loss of 002 eq. 25 as the model reports it: idle meshes
(contact damping + film squeeze), idle-gear and clutch drags, and every passive coupling
(everything except the load and speed-hold motors, which are sources/sinks, not losses).

The scenario (file + overrides) is read back from the bag's metadata, so the ramp, the dyno
body and the coupling types need not be given. Last lines: per mesh the start of the first
window from which on the condition stays single-sided-or-worse / double-sided.

``--sweep DIR`` (a ``transmission-sim sweep`` output): one line per point over its analysed span
(after the point's ``indices.skip_s``): the pair's RI and condition, the overall index over the
idle meshes and the pair's power loss ``P_pair`` = mesh (contact damping + film squeeze, P_o)
+ the drags on the pair's idle wheel (bearing + cone shear + churning, P_v + P_c of 002 eq. 25).
With two varied parameters, ``--png PREFIX`` draws ``PREFIX_ri.png`` and ``PREFIX_loss.png``
(002 Figure 18-21 style contour maps; the sweep's own plots show the total including the load).
"""
from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import numpy as np

from transmission_sim.analysis.indices import classify_impacts, overall_rattle_index, rattle_index
from transmission_sim.analysis.order_tracking import order_amplitude
from transmission_sim.analysis.run_scenario import scenario_of_bag
from transmission_sim.analysis.series import read_mesh_series
from transmission_sim.bag import BagReader

ACTIVE = ("load_torque", "speed_controller")        # sources / sinks, not dissipation
DRAGS = ("idle_gear_drag", "wet_clutch_drag")
RANK = {"none": 0, "single-sided": 1, "double-sided": 2}


def scenario_of(bag: str):
    """The scenario the bag was run from (``analysis.run_scenario.scenario_of_bag``)."""
    with BagReader(bag) as r:
        meta = r.custom_data
    return scenario_of_bag(Path(bag), meta, "seed002_ramp_windows needs its engine orders")


def sweep_table(out_dir: str, pair: str, loaded: set[str], png: str | None) -> None:
    """Per-point seed-002 indices of a sweep directory (module docstring)."""
    res = json.load(open(f"{out_dir}/results.json"))
    varied = [ax["path"] for ax in res["parameters"]]
    rows = []
    scn = kinds = drag_names = None
    for p in res["points"]:
        if p["status"] != "ok":
            continue
        bag = f"{out_dir}/{p['bag']}"
        if scn is None:
            scn = scenario_of(bag)
            kinds = {c.name: c.TYPE for c in scn.model.couplings}
            wheel = next(c.body_b for c in scn.model.couplings if c.name == pair)
            drag_names = [c.name for c in scn.model.couplings
                          if kinds[c.name] in DRAGS and getattr(c, "body_a", None) == wheel]
        s = read_mesh_series(bag, skip_s=None)
        idle = [m for m in s.meshes if m.name not in loaded]
        ri = {m.name: rattle_index(m.force_n, m.velocity_m_s) for m in idle}
        mp = s.mesh(pair)
        cn = list(s.coupling_names)
        loss = s.coupling_loss_power_w.mean(axis=0)
        rows.append({"values": [p["overrides"][v] for v in varied], "ri_pair_w": ri[pair],
                     "condition": classify_impacts(mp.displacement_m, mp.half_backlash_m).condition,
                     "ri_overall_idle_sqrt_w": overall_rattle_index(list(ri.values())),
                     "p_pair_mesh_w": float(loss[cn.index(pair)]),
                     "p_pair_drag_w": float(sum(loss[cn.index(n)] for n in drag_names)),
                     "p_passive_w": float(sum(loss[j] for j, n in enumerate(cn) if kinds[n] not in ACTIVE))})
    print(" ".join(f"{'.'.join(v.split('.')[-2:])[-28:]:>28s}" for v in varied)
          + f"  RI_{pair}  condition     RI_overall_idle  P_mesh  P_drag  P_pair  P_passive (W)")
    for r in rows:
        print(" ".join(f"{v:28.4g}" for v in r["values"])
              + f"  {r['ri_pair_w']:8.3g}  {r['condition']:12s}  {r['ri_overall_idle_sqrt_w']:15.3g}"
              f"  {r['p_pair_mesh_w']:6.3g}  {r['p_pair_drag_w']:6.3g}"
              f"  {r['p_pair_mesh_w'] + r['p_pair_drag_w']:6.3g}  {r['p_passive_w']:9.4g}")
    if png and len(varied) == 2:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        xs = sorted({r["values"][0] for r in rows})
        ys = sorted({r["values"][1] for r in rows})
        for key, label, fname in (("ri_pair_w", f"rattle index {pair} (W)", "ri"),
                                  ("p_pair", f"power loss {pair}: mesh + drags (W)", "loss")):
            z = np.full((len(ys), len(xs)), np.nan)
            for r in rows:
                val = r[key] if key != "p_pair" else r["p_pair_mesh_w"] + r["p_pair_drag_w"]
                z[ys.index(r["values"][1]), xs.index(r["values"][0])] = val
            fig, ax = plt.subplots(figsize=(6, 4.5), dpi=100)
            pos = z[np.isfinite(z) & (z > 0)]
            norm = (matplotlib.colors.LogNorm(pos.min(), pos.max())
                    if pos.size and pos.max() > 100 * pos.min() else None)
            cm = ax.pcolormesh(xs, ys, z, shading="nearest", norm=norm)
            cs = ax.contour(xs, ys, z, colors="k", linewidths=0.6, norm=norm)
            ax.clabel(cs, fontsize=7, fmt="%.3g")
            fig.colorbar(cm, ax=ax, label=label)
            ax.set_xscale("log")
            ax.set_yscale("log")
            ax.set_xlabel(varied[0].split(".", 2)[-1], fontsize=8)
            ax.set_ylabel(varied[1].split(".", 2)[-1], fontsize=8)
            ax.set_title(f"{res['name']}: {label}", fontsize=9)
            fig.tight_layout()
            fig.savefig(f"{png}_{fname}.png")
            plt.close(fig)
            print(f"wrote {png}_{fname}.png")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("bag", nargs="?")
    ap.add_argument("--sweep", help="sweep output directory: one line per point")
    ap.add_argument("--pair", default="gear_5", help="mesh of the --sweep table (002: the 5th pair)")
    ap.add_argument("--png", help="--sweep with two parameters: write PREFIX_ri.png, PREFIX_loss.png")
    ap.add_argument("--edges", default="0.5,1,1.5,2,2.5,3,3.5,4,5,6,7,8,9,10,11,12,14,16,18,20,25,30,40,50,60,70,80,90",
                    help="window edges (s)")
    ap.add_argument("--loaded", default="gear_1", help="comma list of loaded meshes left out")
    ap.add_argument("--json", help="write the table as JSON here")
    a = ap.parse_args()
    if a.sweep:
        sweep_table(a.sweep, a.pair, set(a.loaded.split(",")), a.png)
        return
    if not a.bag:
        ap.error("give a BAG or --sweep DIR")
    scn = scenario_of(a.bag)
    eng = scn.engine
    i_dyno = next(b.inertia_kg_m2 for b in scn.model.bodies if b.name == eng.body)
    h = eng.harmonics[0]
    kinds = {c.name: c.TYPE for c in scn.model.couplings}
    loaded = set(a.loaded.split(","))
    s = read_mesh_series(a.bag, skip_s=0.0)
    idle = [m for m in s.meshes if m.name not in loaded]
    names = [m.name for m in idle]
    cn = list(s.coupling_names)
    j_mesh = [cn.index(n) for n in names]
    j_drag = [j for j, n in enumerate(cn) if kinds[n] in DRAGS]
    j_pass = [j for j, n in enumerate(cn) if kinds[n] not in ACTIVE]
    ib, ie = s.body_names.index("input1"), s.body_names.index(eng.body)
    edges = [float(x) for x in a.edges.split(",")]
    ts = s.step_time_s
    rows = []
    print("window_s    A_mid a_in_50Hz " + " ".join(f"{n:>13s}" for n in names)
          + "  RI_overall  P_mesh  P_drag P_passive (W)")
    for lo, hi in zip(edges[:-1], edges[1:]):
        tc = 0.5 * (lo + hi)
        amp = (eng.ramp.scale(tc) if eng.ramp else 1.0) * h.amplitude_nm / i_dyno
        k = (ts > lo) & (ts <= hi)
        a_in = order_amplitude(ts[k], s.angle_rad[k, ie], s.speed_rad_s[k, ib], h.order)
        ri, cond = [], []
        for m in idle:
            j = (m.time_s > lo) & (m.time_s <= hi)
            ri.append(rattle_index(m.force_n[j], m.velocity_m_s[j]))
            cond.append(classify_impacts(m.displacement_m[j], m.half_backlash_m).condition)
        loss = s.coupling_loss_power_w[k]
        row = {"lo_s": lo, "hi_s": hi, "A_rad_s2": amp, "input1_50hz_rad_s2": a_in,
               "ri_w": dict(zip(names, ri)), "condition": dict(zip(names, cond)),
               "ri_overall_sqrt_w": overall_rattle_index(ri),
               "p_mesh_w": float(loss[:, j_mesh].sum(axis=1).mean()),
               "p_drag_w": float(loss[:, j_drag].sum(axis=1).mean()) if j_drag else 0.0,
               "p_passive_w": float(loss[:, j_pass].sum(axis=1).mean())}
        rows.append(row)
        cells = " ".join(f"{r:8.3g} {c[:4]:>4s}" for r, c in zip(ri, cond))
        print(f"{lo:4.1f}-{hi:4.1f} {amp:7.0f} {a_in:9.0f} {cells}  {row['ri_overall_sqrt_w']:10.3g}"
              f"  {row['p_mesh_w']:6.3g}  {row['p_drag_w']:6.3g}  {row['p_passive_w']:8.3g}")
    for n in names:
        out = []
        for level in (1, 2):
            start = None
            for r in rows:
                ok = RANK[r["condition"][n]] >= level
                start = (start if start is not None else r["lo_s"]) if ok else None
            a_start = (eng.ramp.scale(start) if eng.ramp else 1.0) * h.amplitude_nm / i_dyno if start is not None else 0.0
            out.append("-" if start is None else f"{start:g} s (A {a_start:.0f} rad/s^2)")
        print(f"{n}: impacts from {out[0]}, double-sided from {out[1]} (and stays)")
    if a.json:
        with open(a.json, "w") as f:
            json.dump(rows, f, indent=1)


if __name__ == "__main__":
    main()
