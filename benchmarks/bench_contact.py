"""Benchmark ``contact``: how the per-mesh rattle indices move with sigma_1 and the substep.

Scenario config/scenarios/mt_rattle_td4_200.yaml (drag c_4 at 200 %: gear_3rd rattles
double-sided, gear_unloaded single-sided), run for ``duration_s`` from its initial state, the first
``skip_s`` dropped, indices per mesh computed with ``transmission_sim.analysis.indices_of_mesh`` on
the 20 kHz sample arrays (impact count, peak-to-peak relative acceleration along the line of
action, rattle index RI = RMS(F v)). ``contact`` = the form of every mesh and of the clutch damper
(``compile_model(..., contact=...)``).

Reference: exact form at substep 1e-6 s. Compared:
- the reference again with the ``unloaded`` gear's initial angle moved by 1e-9 rad (its mesh
  displacement by 2.4e-11 m): how far a perturbation far below any discretisation error moves
  the indices, i.e. the noise floor of every other row (rattle is chaotic);
- exact at 1e-5, 5e-6, 2e-6 s (substep convergence of the event-located form);
- smoothed at the scenario's sigma_1 = 1e10 1/m at 1e-5 .. 1e-6 s (substep convergence);
- smoothed at 1e-6 s and at 1e-5 s with sigma_1 = 1e8, 1e9, 1e10, 1e11 1/m (smoothing error).
Each cell: value (deviation from the reference: impacts as a difference, the others in %).
Rattle is a chaotic motion: runs that differ in the last digits drift apart after a few impacts,
so the indices of a finite window only converge statistically; compare every deviation with the
``perturbed`` row before reading it as a discretisation or smoothing error.
"""

from __future__ import annotations

import time

import numpy as np

from common import RATTLE_SCENARIO, BenchResult, mesh_samples, setup

REFERENCE = ("exact", None, 1e-6)
PERTURB_BODY = "unloaded"
PERTURB_RAD = 1e-9


def _cases() -> list[tuple[str, str, float | None, float]]:
    cases = [("reference", *REFERENCE), ("perturbed", *REFERENCE)]
    cases += [("exact dt", "exact", None, dt) for dt in (1e-5, 5e-6, 2e-6)]
    cases += [("smoothed dt", "smoothed", 1e10, dt) for dt in (1e-5, 5e-6, 2e-6, 1e-6)]
    for dt in (1e-6, 1e-5):
        cases += [("smoothed sigma", "smoothed", s, dt) for s in (1e8, 1e9, 1e11)]
    return cases


def _indices(contact: str, sigma: float | None, dt: float, n_steps: int, n_skip: int,
             perturb: bool = False) -> dict:
    from transmission_sim.analysis import MeshSeries, indices_of_mesh
    from transmission_sim.model.signals import InitialState

    scn, cm, sim, ex, cmd = setup(RATTLE_SCENARIO, contact=contact, sigma_1_m=sigma, substep_s=dt)
    if perturb:
        init = scn.initial_state(cm)
        angle = init.angle_rad.copy()
        angle[cm.body_index(PERTURB_BODY)] += PERTURB_RAD
        sim.reset(InitialState(angle, init.speed_rad_s, init.rigid_acceleration_rad_s2))
    t0 = time.perf_counter()
    for _ in range(n_skip):
        sim.step(ex, cmd)
    outs = [sim.step(ex, cmd) for _ in range(n_steps - n_skip)]
    wall = time.perf_counter() - t0
    s = mesh_samples(outs)
    t = np.arange(s["force_n"].shape[0]) * sim.sample_period_s
    meshes = {}
    for j, name in enumerate(cm.mesh_names):
        ms = MeshSeries(name, t, s["displacement_m"][:, j], s["velocity_m_s"][:, j],
                        s["acceleration_m_s2"][:, j], s["force_n"][:, j],
                        float(cm.mesh_half_backlash_m[j]), float(cm.mesh_output_base_radius_m[j]))
        mi = indices_of_mesh(ms)
        meshes[name] = {"impact_condition": mi.impact_condition, "impact_count": mi.impact_count,
                        "drive_impacts": mi.drive_impacts, "coast_impacts": mi.coast_impacts,
                        "rel_acceleration_ptp_m_s2": mi.rel_acceleration_ptp_m_s2,
                        "rattle_index_w": mi.rattle_index_w, "free_fraction": mi.free_fraction}
    sigma_used = float(cm.mesh_par[0, 5])
    return {"contact": contact, "sigma_1_m": sigma_used if contact == "smoothed" else None, "substep_s": dt,
            "wall_s": wall, "meshes": meshes}


def _table(runs: list[dict], ref: dict, mesh_names: list[str]) -> str:
    head = ["case", "form", "sigma_1 [1/m]", "dt [s]"]
    for m in mesh_names:
        head += [f"{m}: impacts", "acc p-p [m/s^2]", "RI [W]"]
    rows = []
    for r in runs:
        row = [r["case"], r["contact"], "-" if r["sigma_1_m"] is None else f"{r['sigma_1_m']:.0e}",
               f"{r['substep_s']:.0e}"]
        for m in mesh_names:
            v, v0 = r["meshes"][m], ref["meshes"][m]
            if r is ref:
                row += [str(v["impact_count"]), f"{v['rel_acceleration_ptp_m_s2']:.4g}",
                        f"{v['rattle_index_w']:.4g}"]
                continue
            di = v["impact_count"] - v0["impact_count"]

            def pct(key: str) -> str:
                a, b = v[key], v0[key]
                return f"{a:.4g} ({100 * (a - b) / b:+.1f}%)" if b else f"{a:.4g}"

            row += [f"{v['impact_count']} ({di:+d})", pct("rel_acceleration_ptp_m_s2"), pct("rattle_index_w")]
        rows.append(row)
    widths = [max(len(h), *(len(x[i]) for x in rows)) for i, h in enumerate(head)]
    fmt = lambda cells: "  ".join(c.ljust(w) if i < 2 else c.rjust(w) for i, (c, w) in enumerate(zip(cells, widths)))  # noqa: E731
    lines = [fmt(head), fmt(["-" * w for w in widths])] + [fmt(x) for x in rows]
    changed = [f"{r['case']} {r['contact']} sigma {r['sigma_1_m']} dt {r['substep_s']:g}: {m} "
               f"{r['meshes'][m]['impact_condition']} (reference {ref['meshes'][m]['impact_condition']})"
               for r in runs for m in mesh_names
               if r["meshes"][m]["impact_condition"] != ref["meshes"][m]["impact_condition"]]
    lines.append("impact condition as the reference in every run" if not changed
                 else "impact condition differs: " + "; ".join(changed))
    return "\n".join(lines)


def run(quick: bool) -> BenchResult:
    duration_s, skip_s = (1.2, 1.0) if quick else (3.0, 1.0)
    n_steps, n_skip = int(round(duration_s / 1e-3)), int(round(skip_s / 1e-3))
    runs = []
    for case, contact, sigma, dt in _cases():
        r = _indices(contact, sigma, dt, n_steps, n_skip, perturb=case == "perturbed")
        r["case"] = case
        runs.append(r)
    ref = runs[0]
    mesh_names = list(ref["meshes"])
    for r in runs:
        r["deviation"] = {
            m: {"impact_count": r["meshes"][m]["impact_count"] - ref["meshes"][m]["impact_count"],
                **{k: (r["meshes"][m][k] - ref["meshes"][m][k]) / ref["meshes"][m][k]
                   if ref["meshes"][m][k] else None
                   for k in ("rel_acceleration_ptp_m_s2", "rattle_index_w")}}
            for m in mesh_names}
    text = (f"contact: {RATTLE_SCENARIO.name}, {duration_s:g} s run, first {skip_s:g} s skipped, "
            f"reference = exact at dt 1e-6 s; cells: value (deviation from the reference)\n"
            + _table(runs, ref, mesh_names))
    res = BenchResult(data={"scenario": str(RATTLE_SCENARIO), "duration_s": duration_s, "skip_s": skip_s,
                            "reference": {"contact": REFERENCE[0], "substep_s": REFERENCE[2]},
                            "perturbation": {"body": PERTURB_BODY, "angle_rad": PERTURB_RAD}, "runs": runs},
                      text=text)
    return res
