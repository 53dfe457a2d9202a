"""Seed 002 (wet DCT gear rattle on the bench, with and without the 4th preselected) beside the model.

What this page runs at build time (nothing of the model's numbers is stored here):

1. **Ramps** (002 Section 3.2, Figures 10-15; Table 2): ``dct_rattle_1st`` and
   ``dct_rattle_1st_preselect_4th`` on 002's own time axis (A = 1500 rad/s^2 x t / 90 s), but only
   the first 20 s (A up to 333 rad/s^2; every onset time 002 prints lies before 13 s). Per time
   window: RI = RMS(F v) (002 eq. 22-23) and impact condition of each idle pair, the 50 Hz
   acceleration amplitude of the input shafts; the onsets as ``tools/seed002_ramp_windows.py``
   reads them (first window from which the condition stays single- / double-sided).
2. **Preselection at held amplitude** (002 Table 1, Figure 17, Section 3.2.2): both scenarios with
   the ramp held at A = 150 and 1500 rad/s^2, as ensembles (engine mean torque x (1 + k 1e-9),
   ``transmission_sim.sweep.ensemble``): the 90 s ramp end is replaced by its amplitude.
3. **Section 3.3 studies** (Figures 18-21 along their parameter): the shipped one-axis studies
   ``config/studies/seed002_{viscosity,drag,torque_fluctuation,idle_inertia}.yaml`` through
   ``run_sweep``, every point, 5 of the study's 10 ensemble members.
4. **Backlash coupling** (Figures 18 and 20): the four corners of
   ``seed002_viscosity_x_backlash.yaml`` and ``seed002_torque_fluctuation_x_backlash.yaml``
   (lowest / highest value of both axes), 5 members each.

A trend is claimed only where the 95 % intervals of the ensemble means separate
(``analysis.ensemble.trend``). The model data are choices (docs/seed_002_fit.md: 002 gives no
ratios, inertias, stiffnesses, oil or drag geometry), so numbers are predictions on chosen inputs
and the studies compare directions. Only the bench excitation was set to match (calibrated).
"""

from __future__ import annotations

import dataclasses
import json
import math
import shutil
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from transmission_sim.analysis import classify_impacts, read_mesh_series, rattle_index
from transmission_sim.analysis.ensemble import MetricStats, trend
from transmission_sim.analysis.order_tracking import order_amplitude
from transmission_sim.model import load_scenario
from transmission_sim.model.elements.wet_clutch_drag import wet_clutch_drag_torque
from transmission_sim.paper.core import (
    Comparison,
    NotReproduced,
    PaperError,
    SeedPage,
    figure_path,
    relative_difference,
)
from transmission_sim.simulate import simulate
from transmission_sim.sweep import Axis, SweepPlan, ValueSpec, load_study, run_sweep

__all__ = ["build"]

ROOT = Path(__file__).resolve().parents[2]
SCENARIOS = ROOT / "config" / "scenarios"
STUDIES = ROOT / "config" / "studies"
SCN_1ST = SCENARIOS / "dct_rattle_1st.yaml"
SCN_PRE = SCENARIOS / "dct_rattle_1st_preselect_4th.yaml"
LOADED = "gear_1"                 # the power-flow pair (002 Table 1: x), out of the idle indices
INNER = ("gear_3", "gear_5", "gear_7")
OUTER = ("gear_2", "gear_4", "gear_6", "gear_R")
RANK = {"none": 0, "single-sided": 1, "double-sided": 2}
A_FULL = 1500.0                   # 002 Table 2: rad/s^2 at the end of the 0-90 s ramp
RAMP_END_S = 90.0
RI5 = "gear_5.rattle_index_w"
LOSS = "total_power_loss_w"       # passive couplings: the scenario's indices.exclude drops load motor and speed hold
OVERALL = "overall_rattle_index_sqrt_w"   # idle pairs only (indices.exclude drops gear_1), 002 eq. 24


def _pair(mesh: str) -> str:
    """``gear_5`` -> ``5th``."""
    n = mesh.split("_")[1]
    return {"1": "1st", "2": "2nd", "3": "3rd", "R": "R"}.get(n, f"{n}th")


# --- ramps ---------------------------------------------------------------------------------------

def _edges(duration: float) -> list[float]:
    """Windows 0.5 s wide to 4 s, then 1 s wide (the tool's default edges, 1 s steps past 12 s)."""
    edges = [0.5 * k for k in range(1, 9)] + [float(t) for t in range(5, int(duration) + 1)]
    return [e for e in edges if e <= duration + 1e-9]


def _ramp(work: Path, scenario: Path, duration: float) -> dict[str, Any]:
    """Run ``scenario`` for ``duration`` s of its 90 s ramp; windowed indices and onsets."""
    scn = load_scenario(scenario, overrides={"run.duration_s": duration})
    bag = work / "runs" / f"ramp_{scenario.stem}"
    simulate(scn, bag)
    eng = scn.engine
    harmonic = eng.harmonics[0]
    i_dyno = next(b.inertia_kg_m2 for b in scn.model.bodies if b.name == eng.body)
    s = read_mesh_series(bag, skip_s=0.0)
    idle = [m for m in s.meshes if m.name != LOADED]
    ts = s.step_time_s
    ie = s.body_names.index(eng.body)
    shafts = [b for b in ("input1", "input2") if b in s.body_names]
    windows = []
    edges = _edges(duration)
    for lo, hi in zip(edges[:-1], edges[1:]):
        k = (ts > lo) & (ts <= hi)
        w: dict[str, Any] = {"lo_s": lo, "hi_s": hi,
                             "A_rad_s2": eng.ramp.scale(0.5 * (lo + hi)) * harmonic.amplitude_nm / i_dyno,
                             "shaft_50hz_rad_s2": {b: order_amplitude(ts[k], s.angle_rad[k, ie],
                                                                      s.speed_rad_s[k, s.body_names.index(b)],
                                                                      harmonic.order) for b in shafts},
                             "ri_w": {}, "condition": {}}
        for m in idle:
            j = (m.time_s > lo) & (m.time_s <= hi)
            w["ri_w"][m.name] = rattle_index(m.force_n[j], m.velocity_m_s[j])
            w["condition"][m.name] = classify_impacts(m.displacement_m[j], m.half_backlash_m).condition
        windows.append(w)
    onsets: dict[str, dict[int, float | None]] = {}
    for m in idle:
        onsets[m.name] = {}
        for level in (1, 2):
            start = None
            for w in windows:
                ok = RANK[w["condition"][m.name]] >= level
                start = (start if start is not None else w["lo_s"]) if ok else None
            onsets[m.name][level] = start
    (work / "runs" / f"ramp_{scenario.stem}_windows.json").write_text(
        json.dumps({"windows": windows, "onsets": onsets}, indent=1) + "\n")
    return {"windows": windows, "onsets": onsets, "duration": duration, "first_s": edges[0]}


def _a_of(t: float) -> float:
    return A_FULL * t / RAMP_END_S


def _onset_text(t: float | None, duration: float) -> str:
    return f"none lasting in 0-{duration:g} s" if t is None else f"from {t:g} s (A {_a_of(t):.0f})"


# --- ensembles through the sweep machinery ------------------------------------------------------

def _subset(axis: Axis, idx: Sequence[int]) -> Axis:
    values = tuple(axis.spec.values[i] for i in idx)
    linked = tuple((p, tuple(v[i] for i in idx)) for p, v in axis.linked)
    return Axis(axis.path, ValueSpec("list", values, ",".join(str(v) for v in values)), linked)


def _sweep(work: Path, label: str, plan: SweepPlan) -> list[dict[str, Any]]:
    """Run ``plan`` in this process into ``work/runs/label``; its ok rows (one per point, in plan order).

    The member bags are removed afterwards (results.json / results.csv / plots stay)."""
    out = work / "runs" / label
    outcome = run_sweep(plan, out, workers=0, progress=None)
    if outcome.failed or outcome.pending:
        raise PaperError(f"seed 002 sweep {label}: {outcome.failed} failed, {outcome.pending} pending ({out})")
    rows = json.loads(outcome.results_json.read_text())["points"]
    for bag in (out / "points").glob("*/bag"):
        shutil.rmtree(bag, ignore_errors=True)
    return rows


def _study(work: Path, name: str, members: int, quick: dict[str, float] | None,
           pick: Sequence[int] | None = None) -> tuple[SweepPlan, list[dict[str, Any]]]:
    """A shipped study with ``members`` per point, optionally the values ``pick`` of every axis."""
    plan = load_study(STUDIES / f"{name}.yaml")
    fixed = dict(plan.fixed)
    if quick:
        fixed.update(quick)
    axes = tuple(_subset(a, pick) for a in plan.axes) if pick is not None else plan.axes
    plan = dataclasses.replace(plan, axes=axes, fixed=fixed, ensemble=members)
    return plan, _sweep(work, name if pick is None else f"{name}_corners", plan)


def _held(work: Path, scenario: Path, scales: Sequence[float], members: int,
          timing: dict[str, float]) -> list[dict[str, Any]]:
    """Ensembles of ``scenario`` with its ramp held at each of ``scales`` (all indices)."""
    axis = Axis("engine.ramp.from_scale", ValueSpec("list", tuple(scales), ",".join(f"{s:g}" for s in scales)),
                (("engine.ramp.to_scale", tuple(scales)),))
    plan = SweepPlan(scenario=scenario, axes=(axis,), fixed=dict(timing), name=f"{scenario.stem}_held",
                     metrics=("indices",), ensemble=members)
    return _sweep(work, f"held_{scenario.stem}", plan)


def _st(row: dict[str, Any], key: str) -> MetricStats:
    return MetricStats.from_dict(row["stats"][key])


def _ci(s: MetricStats, fmt: str = "{:.3g}") -> str:
    if not math.isfinite(s.ci_low):
        return fmt.format(s.mean)
    return f"{fmt.format(s.mean)} [{fmt.format(s.ci_low)}, {fmt.format(s.ci_high)}]"


def _steps(rows: Sequence[dict[str, Any]], key: str) -> list[str]:
    return [trend(_st(a, key), _st(b, key)) for a, b in zip(rows, rows[1:])]


def _word(t: str) -> str:
    return {"up": "up", "down": "down", "none": "no claim"}[t]


def _r2(x: Sequence[float], y: Sequence[float]) -> float:
    """R^2 of the least-squares line y = a + b x (NaN below 3 points)."""
    if len(x) < 3:
        return math.nan
    xa, ya = np.asarray(x, float), np.asarray(y, float)
    b, a = np.polyfit(xa, ya, 1)
    res = ya - (a + b * xa)
    tot = ya - ya.mean()
    return float(1.0 - (res @ res) / (tot @ tot)) if tot @ tot > 0 else math.nan


def _axis_values(plan: SweepPlan, rows: Sequence[dict[str, Any]], j: int = 0) -> list[float]:
    return [float(r["overrides"][plan.axes[j].path]) for r in rows]


def _trend_text(values: Sequence[str], steps: Sequence[str]) -> str:
    return ", ".join(f"{a} -> {b}: {_word(t)}" for a, b, t in zip(values, values[1:], steps))


def _ratio_interval(num: MetricStats, den: MetricStats) -> tuple[float, float, float]:
    """(mean ratio, conservative low, high) of num / den from the two intervals."""
    return (num.mean / den.mean, num.ci_low / den.ci_high if den.ci_high > 0 else math.nan,
            num.ci_high / den.ci_low if den.ci_low > 0 else math.inf)


# --- the page ----------------------------------------------------------------------------------

def build(work: Path, quick: bool) -> SeedPage:  # noqa: PLR0915 - one page, one list
    (work / "runs").mkdir()
    t_build = time.monotonic()
    stage: dict[str, float] = {}
    members = 2 if quick else 5
    short = {"run.duration_s": 0.4, "indices.skip_s": 0.2} if quick else None
    held_timing = dict(short) if short else {"run.duration_s": 1.5, "indices.skip_s": 0.5}
    pick_1axis = (0, -1) if quick else None
    comparisons: list[Comparison] = []

    # --- 1. ramps ----------------------------------------------------------------------------
    t0 = time.monotonic()
    ramp_s = 1.5 if quick else 20.0
    r1 = _ramp(work, SCN_1ST, ramp_s)
    rp = _ramp(work, SCN_PRE, ramp_s)
    stage["ramps"] = time.monotonic() - t0

    last = r1["windows"][-1]
    a_in = last["shaft_50hz_rad_s2"]["input1"]
    ratios = [w["shaft_50hz_rad_s2"]["input1"] / w["A_rad_s2"] for w in r1["windows"] if w["A_rad_s2"] >= 30.0]
    comparisons.append(Comparison(
        "Table 2 (test conditions)", "50 Hz angular-acceleration amplitude of the inner input shaft (rad/s^2)",
        "\"Increase from 0 to 1500 rad/ s^2 in 0–90 s\" "
        f"(at {last['lo_s']:g}-{last['hi_s']:g} s: {last['A_rad_s2']:.0f})",
        f"{a_in:.0f}" + (f" (a_in / A = {min(ratios):.3f}-{max(ratios):.3f} over the windows with A >= 30)" if ratios else ""),
        relative_difference(a_in, last["A_rad_s2"]), "calibrated",
        "the bench's order torque is set to I_dyno x A on the 1 kg m^2 dyno with a rigid bench shaft (scenario "
        "overrides), so the input follows 002's ramp by construction, less the share of the input inertias "
        "(a_in / A = I_dyno / (I_dyno + input inertias), scenario header); measured as the projection of the input1 speed "
        f"on the 2nd engine order over each window of the dct_rattle_1st ramp run (0-{ramp_s:g} s of 002's 90 s)"))

    def onset_row(item: str, quantity: str, paper: str, paper_t: float | None, ramp: dict[str, Any],
                  mesh: str, level: int, note: str) -> None:
        t = ramp["onsets"][mesh][level]
        other = ramp["onsets"][mesh][3 - level]
        model = (f"{'double-sided' if level == 2 else 'impacts'}: {_onset_text(t, ramp['duration'])}; "
                 f"{'impacts' if level == 2 else 'double-sided'}: {_onset_text(other, ramp['duration'])}")
        if paper_t is None:   # "throughout"
            diff = ("same" if t == ramp["first_s"] else "later" if t is not None else "not reached")
        else:
            diff = relative_difference(t, paper_t) if t is not None else "not reached"
        comparisons.append(Comparison(item, quantity, paper, model, diff, "predicted", note))

    ramp_note = (f"single run of {{scn}}, 0-{ramp_s:g} s of 002's 0-90 s ramp (A = 1500 t / 90 rad/s^2); windows "
                 "0.5 s wide to 4 s, 1 s wide after; onset = start of the first window from which the condition stays "
                 "at least single- / double-sided to the end of the run (chaotic: no interval, a window or so of "
                 "scatter); the drags and idle inertias that set the onsets are chosen (002 gives neither)")
    n1 = ramp_note.format(scn="dct_rattle_1st")
    npre = ramp_note.format(scn="dct_rattle_1st_preselect_4th")
    onset_row("Section 3.2.1, Figure 10a,b", "3rd pair: start of double-sided rattle (s)",
              "\"Within 0–10 s ... a single-sided rattle occurs\"; \"a sudden change occurs around 10.9 s\" "
              "(double-sided from 10.9 s, A 182)", 10.9, r1, "gear_3", 2, n1)
    onset_row("Section 3.2.1, Figure 10c,d", "5th pair: first impacts (s)",
              "\"within 0–2.83 s\" no contact (oil film only); single-sided from 2.83 s (A 47)", 2.83, r1, "gear_5", 1, n1)
    onset_row("Section 3.2.1, Figure 10c,d", "5th pair: start of double-sided rattle (s)",
              "\"at 9.2 s ... the 5th gear begins to oscillate back and forth between the two sides\" (A 153)",
              9.2, r1, "gear_5", 2, n1)
    t3, t7 = r1["onsets"]["gear_3"], r1["onsets"]["gear_7"]
    same_seq = t7[2] is not None and t7[1] is not None and t7[1] <= t7[2]
    comparisons.append(Comparison(
        "Section 3.2.1, Figure 11", "7th pair: rattle sequence along the ramp",
        "\"reflects a phenomenon similar to that of the 3rd gear pair\"",
        f"7th: impacts {_onset_text(t7[1], ramp_s)}, double-sided {_onset_text(t7[2], ramp_s)}; "
        f"3rd: impacts {_onset_text(t3[1], ramp_s)}, double-sided {_onset_text(t3[2], ramp_s)}",
        "same sequence" if same_seq else "differs", "predicted", n1))
    onset_row("Section 3.2.2, Figure 12a,b", "2nd pair (4th preselected): start of double-sided rattle (s)",
              "\"in the range of 0–13 s\" single-sided, \"in the range of 13–45 s\" double-sided (A 217)",
              13.0, rp, "gear_2", 2, npre)
    for mesh, fig in (("gear_4", "Figure 13a,b"), ("gear_6", "Figure 14a,b")):
        onset_row(f"Section 3.2.2, {fig}", f"{_pair(mesh)} pair (4th preselected): start of double-sided rattle (s)",
                  "\"the 4th and 6th gears both behave as double-sided rattling during the overall torque fluctuation "
                  "change\" (from the start)", None, rp, mesh, 2, npre)
    onset_row("Section 3.2.2, Figure 14c,d", "7th pair (4th preselected): first impacts (s)",
              "\"Except for the 7th gear from 0 to 9.6 s, the gear pair is tightly fitted on the non-drive side, and "
              "the gear does not rattle\" (A 160)", 9.6, rp, "gear_7", 1, npre)
    lp = rp["windows"][-1]
    amp = lp["shaft_50hz_rad_s2"]
    shaft_ratio = amp["input2"] / amp["input1"]
    comparisons.append(Comparison(
        "Section 3.2.2 / Summary (2)", "50 Hz acceleration amplitude, outer input shaft / inner input shaft (-)",
        "\"the torque fluctuation excitation transmitted to the external input shaft 2 is larger\" (amplified by "
        "the 1st and 4th gear ratios)",
        f"{shaft_ratio:.2f} ({amp['input2']:.0f} / {amp['input1']:.0f} rad/s^2 at {lp['lo_s']:g}-{lp['hi_s']:g} s)",
        "same direction" if shaft_ratio > 1.0 else "opposite", "predicted",
        "projection of the input2 and input1 speeds on the 2nd engine order, last window of the preselected ramp "
        "run; the output shafts are lumped with equal final drives (docs/seed_002_fit.md), so the outer shaft "
        "follows out1 through the 4th pair"))

    # --- 2. preselection at held amplitude ---------------------------------------------------
    t0 = time.monotonic()
    scales = (1.0,) if quick else (0.1, 1.0)
    h1 = _held(work, SCN_1ST, scales, members, held_timing)
    hp = _held(work, SCN_PRE, scales, members, held_timing)
    stage["preselection"] = time.monotonic() - t0
    full1, fullp = h1[-1], hp[-1]
    held_note = (f"ensembles of {members} members (engine mean torque x (1 + k 1e-9)), ramp held at A = "
                 + " and ".join(f"{A_FULL * s:g}" for s in scales)
                 + f" rad/s^2, {held_timing['run.duration_s']:g} s runs, indices after {held_timing['indices.skip_s']:g} s; "
                 "mean [95 % interval]; change claimed only where the intervals separate")

    def conds(row: dict[str, Any], meshes: Sequence[str]) -> dict[str, str]:
        return {m: row["conditions"][m]["majority"] for m in meshes}

    c1 = conds(full1, (LOADED, *INNER))
    comparisons.append(Comparison(
        "Table 1, condition 1st", "pairs that rattle at A = 1500 rad/s^2 (majority impact condition)",
        "3rd, 5th, 7th: o (rattling possible); 1st: × (the other pairs are not in the 8-DOF model)",
        "; ".join(f"{_pair(m)} {c}" for m, c in c1.items()),
        "same" if c1[LOADED] == "none" and all(c1[m] != "none" for m in INNER) else "differs", "predicted", held_note))
    cp = conds(fullp, (LOADED, *INNER, *OUTER))
    comparisons.append(Comparison(
        "Table 1, condition 1st pre-selection 4th", "pairs that rattle at A = 1500 rad/s^2 (majority impact condition)",
        "2nd, 3rd, 4th, 5th, 6th, 7th, R: o; 1st: ×",
        "; ".join(f"{_pair(m)} {c}" for m, c in cp.items()),
        "same" if cp[LOADED] == "none" and all(cp[m] != "none" for m in (*INNER, *OUTER)) else "differs",
        "predicted", held_note))

    parts, same_inner = [], True
    for m in INNER:
        a, b = _st(full1, f"{m}.rattle_index_w"), _st(fullp, f"{m}.rattle_index_w")
        t = trend(a, b)
        change = b.mean / a.mean - 1.0
        same_inner &= t == "none" or abs(change) < 0.1
        parts.append(f"{_pair(m)} {_ci(a)} -> {_ci(b)} ({100 * change:+.0f} %, {_word(t)})")
    comparisons.append(Comparison(
        "Section 3.2.2, Figure 17", "RI of the inner-shaft idle pairs, without -> with 4th preselected, A = 1500 (W)",
        "\"the preselected gear strategy has little effect on the dynamics of the 3rd, 5th, and 7th gear pairs\"",
        "; ".join(parts), "same" if same_inner else "differs (a change > 10 % with separated intervals)",
        "predicted", held_note))

    parts, ups = [], 0
    for r1row, rprow in zip(h1, hp):
        a, b = _st(r1row, OVERALL), _st(rprow, OVERALL)
        t = trend(a, b)
        ups += t == "up"
        scale = float(r1row["overrides"]["engine.ramp.from_scale"])
        parts.append(f"A {A_FULL * scale:g}: {_ci(a)} -> {_ci(b)} (x{b.mean / a.mean:.2f}, {_word(t)})")
    comparisons.append(Comparison(
        "Section 3.2.2, Figure 17", "overall rattle index RI_overall (002 eq. 24, idle pairs), without -> with 4th "
        "preselected (W^0.5)",
        "\"the selection of the pre-gear aggravates the rattle of DCT\"", "; ".join(parts),
        "same trend" if ups == len(parts) else ("no claim at some A" if ups else "no claim / opposite"),
        "predicted", held_note))

    def outer_vs_inner(key: str) -> tuple[str, str]:
        inner = {m: _st(fullp, f"{m}.{key}") for m in INNER}
        words, more = [], 0
        for o in OUTER:
            s = _st(fullp, f"{o}.{key}")
            t = [trend(i, s) for i in inner.values()]
            w = ("above all three inner" if all(x == "up" for x in t) else
                 "below all three inner" if all(x == "down" for x in t) else "within the inner range")
            more += w.startswith("above")
            words.append(f"{_pair(o)} {_ci(s)} ({w})")
        inner_txt = ", ".join(f"{_pair(m)} {_ci(s)}" for m, s in inner.items())
        diff = "same" if more == len(OUTER) else f"differs: {more} of {len(OUTER)} outer pairs above the inner ones"
        return f"{'; '.join(words)}; inner: {inner_txt}", diff

    model, diff = outer_vs_inner("force_max_n")
    comparisons.append(Comparison(
        "Section 3.2.2, Figures 12-15", "peak mesh force of the outer-shaft pairs against the inner ones, 4th "
        "preselected, A = 1500 (N)",
        "\"compared with the 3rd, 5th, and 7th gears, the gear meshing force F_m of the 2nd, 4th, 6th, and R gear "
        "pairs is larger\"", model, diff, "predicted", held_note + "; force_max_n of the whole analysed span"))
    model, diff = outer_vs_inner("rattle_index_w")
    comparisons.append(Comparison(
        "Section 3.2.2, Figures 16-17", "RI of the outer-shaft pairs against the inner ones, 4th preselected, "
        "A = 1500 (W)",
        "\"thus causing the 2nd, 4th, 6th and R gear pairs to rattle more seriously\"", model, diff, "predicted",
        held_note + "; docs/seed_002_fit.md: the 2nd and R wheels turn slowly against output shaft 2, their drags "
        "are small and the outer shaft is not amplified here"))

    # --- 3. Section 3.3 one-axis studies ----------------------------------------------------
    t0 = time.monotonic()
    studies = {}
    for name in ("seed002_viscosity", "seed002_drag", "seed002_torque_fluctuation", "seed002_idle_inertia"):
        studies[name] = _study(work, name, members, short, pick_1axis)
    stage["studies"] = time.monotonic() - t0
    dur = short["run.duration_s"] if short else 1.5
    skip = short["indices.skip_s"] if short else 0.5
    study_note = ("config/studies/{name}.yaml, every point{pts}, {m} of its 10 ensemble members, {d:g} s runs, "
                  "indices after {s:g} s; mean [95 % interval]; a step is up / down only where the intervals separate")

    def snote(name: str, extra: str = "") -> str:
        return study_note.format(name=name, pts=" (quick: first and last)" if quick else "", m=members, d=dur,
                                 s=skip) + extra

    # viscosity (Figure 18, along viscosity at the shipped backlash)
    plan, rows = studies["seed002_viscosity"]
    eta = [v * 1e3 for v in _axis_values(plan, rows)]
    steps = _steps(rows, RI5)
    ends = trend(_st(rows[0], RI5), _st(rows[-1], RI5))
    against = [f"{a:.3g} -> {b:.3g}" for a, b, t in zip(eta, eta[1:], steps) if t == "up"]
    comparisons.append(Comparison(
        "Figure 18a / Section 3.3", "5th-pair RI against oil viscosity eta_0 (film + drags), A = 150 (W)",
        "\"appropriately increasing the dynamic viscosity can effectively reduce or restrain the gear rattle "
        "strength\"",
        f"{eta[0]:.3g} -> {eta[-1]:.3g} mPa s: {_ci(_st(rows[0], RI5))} -> {_ci(_st(rows[-1], RI5))}; steps: "
        + _trend_text([f"{e:.3g}" for e in eta], steps),
        ("same trend" if ends == "down" else "opposite" if ends == "up" else "no claim")
        + (f" (but up at {', '.join(against)} mPa s)" if against and ends == "down" else ""),
        "predicted", snote("seed002_viscosity", "; the viscosity is set in the 5th pair's oil film and its drags")))
    loss = [_st(r, LOSS).mean for r in rows]
    r2 = _r2(eta, loss)
    slope = (loss[-1] - loss[0]) / (eta[-1] - eta[0])
    comparisons.append(Comparison(
        "Figure 18b / Section 3.3", "system power loss against eta_0, A = 150 (W)",
        "\"Under different backlashes, the power loss changes roughly linearly with the change in lubricant "
        "viscosity\"",
        f"{loss[0]:.1f} -> {loss[-1]:.1f} W over {eta[0]:.3g} -> {eta[-1]:.3g} mPa s ({slope:.2f} W per mPa s"
        + (f", straight-line fit R^2 = {r2:.3f}" if math.isfinite(r2) else "") + ")",
        ("same (linear)" if r2 >= 0.95 else f"not linear (R^2 {r2:.2f})") if math.isfinite(r2) else
        ("same direction" if loss[-1] > loss[0] else "opposite"),
        "predicted", snote("seed002_viscosity", "; loss = mean passive dissipation of every coupling but the load "
                           "motor and the dyno speed hold (idle meshes, drags, shafts); the 5th pair's drags carry "
                           "its change")))

    # drag (Figure 19)
    plan, rows = studies["seed002_drag"]
    sc = _axis_values(plan, rows)
    steps = _steps(rows, RI5)
    a, b = _st(rows[0], RI5), _st(rows[-1], RI5)
    ends = trend(a, b)
    rises = [f"{x:g} -> {y:g} x" for x, y, t in zip(sc, sc[1:], steps) if t == "up"]
    comparisons.append(Comparison(
        "Figure 19a / Section 3.3", "5th-pair RI against the drag torque of the 5th idle wheel (scale of its "
        "bearing, cone and churning drags), A = 150 (W)",
        "\"a larger drag torque can effectively suppress the rattling\"",
        f"{sc[0]:g} -> {sc[-1]:g} x: {_ci(a)} -> {_ci(b)} (x{b.mean / a.mean:.3g}); steps: "
        + _trend_text([f"{x:g}" for x in sc], steps),
        ("same trend across the drag threshold" if ends == "down" else "opposite" if ends == "up" else "no claim")
        + (f"; opposite below it ({', '.join(rises)}: up, not in 002)" if rises else ""),
        "predicted", snote("seed002_drag", "; the range 0.25-8 x is chosen to cross the threshold T_d = I_5 alpha_w "
                           "(about 3 x the shipped 0.067 N m at A = 150, docs/seed_002_fit.md) above which the drag "
                           "holds the wheel on its drive flank; 002 gives no drag values, so its range cannot be "
                           "placed against it")))
    la, lb = _st(rows[0], LOSS), _st(rows[-1], LOSS)
    comparisons.append(Comparison(
        "Figure 19b / Section 3.3", "system power loss against the 5th-wheel drag scale, A = 150 (W)",
        "\"an excessive drag torque will increase the power dissipation of the system\"",
        f"{sc[0]:g} -> {sc[-1]:g} x: {_ci(la, '{:.1f}')} -> {_ci(lb, '{:.1f}')} W",
        {"up": "same trend", "down": "opposite", "none": "no claim"}[trend(la, lb)], "predicted",
        snote("seed002_drag", "; loss as in Figure 18b")))

    # torque fluctuation (Figure 20, along the amplitude)
    plan, rows = studies["seed002_torque_fluctuation"]
    amp_nm = _axis_values(plan, rows)
    steps = _steps(rows, RI5)
    ri = [_st(r, RI5).mean for r in rows]
    r2 = _r2(amp_nm, ri)
    all_up = all(t == "up" for t in steps)
    comparisons.append(Comparison(
        "Figure 20a / Section 3.3", "5th-pair RI against the torque fluctuation I_dyno A (W)",
        "\"the torque wave has a great influence on the system rattling, with the change in torque fluctuation "
        "showing the trend of linear increase\"",
        f"{amp_nm[0]:g} -> {amp_nm[-1]:g} N m: {_ci(_st(rows[0], RI5))} -> {_ci(_st(rows[-1], RI5))} "
        f"(x{ri[-1] / ri[0]:.3g} for x{amp_nm[-1] / amp_nm[0]:.3g})"
        + (f"; straight-line fit R^2 = {r2:.3f}" if math.isfinite(r2) else "")
        + "; steps: " + _trend_text([f"{x:g}" for x in amp_nm], steps),
        ("same trend" if all_up else "rises, not at every step" if steps.count("up") else "no claim")
        + (" (close to linear)" if math.isfinite(r2) and r2 >= 0.95 else ""),
        "predicted", snote("seed002_torque_fluctuation", "; A = 150-1500 rad/s^2 held")))

    # idle inertia (Figure 21)
    plan, rows = studies["seed002_idle_inertia"]
    inertia = _axis_values(plan, rows)
    steps = _steps(rows, RI5)
    comparisons.append(Comparison(
        "Figure 21a / Section 3.3", "5th-pair RI against the 5th idle-wheel inertia, A = 150 (W)",
        "\"With the increase in the moment of inertia, the rattling strength of the gear ... show an increasing "
        "trend\"",
        f"{inertia[0] * 1e3:.3g} -> {inertia[-1] * 1e3:.3g} g m^2: {_ci(_st(rows[0], RI5))} -> "
        f"{_ci(_st(rows[-1], RI5))}; steps: " + _trend_text([f"{x * 1e3:.3g}" for x in inertia], steps),
        "same trend" if all(t == "up" for t in steps) else
        ("rises, not at every step" if trend(_st(rows[0], RI5), _st(rows[-1], RI5)) == "up" else "no claim"),
        "predicted", snote("seed002_idle_inertia")))
    la, lb = _st(rows[0], LOSS), _st(rows[-1], LOSS)
    t = trend(la, lb)
    change = lb.mean / la.mean - 1.0
    comparisons.append(Comparison(
        "Figure 21b / Section 3.3", "system power loss against the 5th idle-wheel inertia, A = 150 (W)",
        "\"... and the power loss of the system show an increasing trend, but the influence on the power loss is "
        "limited\"",
        f"{_ci(la, '{:.2f}')} -> {_ci(lb, '{:.2f}')} W ({100 * change:+.2f} %, {_word(t)})",
        ("same (up, limited)" if t == "up" else "limited, opposite direction" if t == "down" else
         "limited; no direction claim") if abs(change) < 0.1 else f"not limited ({100 * change:+.0f} %)",
        "predicted", snote("seed002_idle_inertia", "; loss as in Figure 18b; 'limited' read as a change below "
                           "10 % (the viscosity study changes it by " + f"{100 * (loss[-1] / loss[0] - 1):+.0f} %)")))

    # --- 4. backlash coupling: the corners of the Figure 18 and 20 maps ---------------------
    t0 = time.monotonic()
    vplan, vrows = _study(work, "seed002_viscosity_x_backlash", members, short, (0, -1))
    tplan, trows = _study(work, "seed002_torque_fluctuation_x_backlash", members, short, (0, -1))
    stage["corners"] = time.monotonic() - t0

    def corners(plan: SweepPlan, rows: list[dict[str, Any]]) -> dict[tuple[int, int], dict[str, Any]]:
        out = {}
        for r in rows:
            i = 0 if float(r["overrides"][plan.axes[0].path]) == float(plan.axes[0].spec.values[0]) else 1
            j = 0 if float(r["overrides"][plan.axes[1].path]) == float(plan.axes[1].spec.values[0]) else 1
            out[(i, j)] = r
        return out

    corner_note = ("config/studies/{name}.yaml, its four corners only (lowest / highest value of both axes), "
                   f"{members} members each, {dur:g} s runs, indices after {skip:g} s")
    vc = corners(vplan, vrows)
    e_lo, e_hi = (float(v) * 1e3 for v in (vplan.axes[0].spec.values[0], vplan.axes[0].spec.values[-1]))
    b_lo, b_hi = (float(v) * 1e6 for v in (vplan.axes[1].spec.values[0], vplan.axes[1].spec.values[-1]))
    rl = _ratio_interval(_st(vc[(0, 1)], RI5), _st(vc[(0, 0)], RI5))
    rh = _ratio_interval(_st(vc[(1, 1)], RI5), _st(vc[(1, 0)], RI5))
    if rh[1] > rl[2]:
        diff = "opposite (the backlash matters more at high viscosity; ratio intervals separate)"
    elif rh[2] < rl[1]:
        diff = "same trend (ratio intervals separate)"
    else:
        diff = "no claim (ratio intervals overlap)"
    vnote = corner_note.format(name="seed002_viscosity_x_backlash")
    comparisons.append(Comparison(
        "Figure 18a / Section 3.3", f"backlash influence: RI_5 at {b_hi:.0f} um / at {b_lo:.0f} um half backlash, "
        f"at eta_0 = {e_lo:.3g} and {e_hi:.3g} mPa s (-)",
        "\"with the increase in η_0 , the influence of the backlash on the gear rattling vibration becomes smaller "
        "and smaller\"",
        f"x{rl[0]:.3g} [{rl[1]:.3g}, {rl[2]:.3g}] at {e_lo:.3g} mPa s; x{rh[0]:.3g} [{rh[1]:.3g}, {rh[2]:.3g}] at "
        f"{e_hi:.3g} mPa s", diff, "predicted",
        vnote + "; ratio bounds from the two intervals (low / high, high / low); docs/seed_002_fit.md: the film acts "
        "within a few h_min of the flank, so a wide gap's free flight is undamped whatever the oil"))
    ups = [trend(_st(vc[(i, 0)], RI5), _st(vc[(i, 1)], RI5)) for i in (0, 1)]
    comparisons.append(Comparison(
        "Figure 18a / Section 3.3", f"5th-pair RI, half backlash {b_lo:.0f} -> {b_hi:.0f} um, A = 150 (W)",
        "\"when the backlash is small, ... the rattling vibration phenomenon of the gear is improved\"",
        "; ".join(f"at {e:.3g} mPa s: {_ci(_st(vc[(i, 0)], RI5))} -> {_ci(_st(vc[(i, 1)], RI5))} ({_word(u)})"
                  for i, e, u in ((0, e_lo, ups[0]), (1, e_hi, ups[1]))),
        "same trend" if all(u == "up" for u in ups) else "no claim / differs", "predicted", vnote))
    dl = [(_st(vc[(i, 1)], LOSS).mean / _st(vc[(i, 0)], LOSS).mean - 1.0) for i in (0, 1)]
    comparisons.append(Comparison(
        "Figure 18b / Section 3.3", f"system power loss, half backlash {b_lo:.0f} -> {b_hi:.0f} um (W)",
        "\"the coupling effect of viscosity and backlash has a great influence on the power loss of the system\"",
        "; ".join(f"at {e:.3g} mPa s: {_st(vc[(i, 0)], LOSS).mean:.2f} -> {_st(vc[(i, 1)], LOSS).mean:.2f} W "
                  f"({100 * d:+.2f} %)" for i, e, d in ((0, e_lo, dl[0]), (1, e_hi, dl[1]))),
        "differs: no backlash coupling" if max(abs(d) for d in dl) < 0.05 else "same (backlash changes the loss)",
        "predicted",
        vnote + "; the drags carry the loss and do not see the backlash; the mesh losses (contact damping + squeeze "
        "film) are small; 002's P_o = |F dh/dt| with the entrainment part would be needed for a coupling "
        "(docs/seed_002_fit.md)"))

    tc = corners(tplan, trows)
    a_lo, a_hi = float(tplan.axes[0].spec.values[0]), float(tplan.axes[0].spec.values[-1])
    tb_lo, tb_hi = (float(v) * 1e6 for v in (tplan.axes[1].spec.values[0], tplan.axes[1].spec.values[-1]))
    top = _st(tc[(1, 1)], RI5)
    others = [_st(tc[k], RI5) for k in ((0, 0), (0, 1), (1, 0))]
    worst = all(trend(o, top) == "up" for o in others)
    tnote = corner_note.format(name="seed002_torque_fluctuation_x_backlash")
    comparisons.append(Comparison(
        "Figure 20a / Section 3.3", "5th-pair RI at the corners of torque fluctuation x half backlash (W)",
        "\"when the torque fluctuation and backlash are both large, the gear rattling will become very serious\"",
        "; ".join(f"{a:g} N m, {bb:.0f} um: {_ci(_st(tc[k], RI5))}" for k, a, bb in
                  (((0, 0), a_lo, tb_lo), ((0, 1), a_lo, tb_hi), ((1, 0), a_hi, tb_lo), ((1, 1), a_hi, tb_hi))),
        "same (largest with both large, intervals separate)" if worst else "no claim", "predicted", tnote))
    tl = [_st(tc[k], LOSS).mean for k in ((0, 0), (0, 1), (1, 0), (1, 1))]
    spread = (max(tl) - min(tl)) / min(tl)
    comparisons.append(Comparison(
        "Figure 20b / Section 3.3", "system power loss over the corners of torque fluctuation x half backlash (W)",
        "\"the coupling effect of the two has a limited impact on the power loss of the system\"",
        f"{min(tl):.1f}-{max(tl):.1f} W (spread {100 * spread:.1f} %)",
        "same (limited)" if spread < 0.1 else f"not limited ({100 * spread:.0f} %)", "predicted",
        tnote + "; loss as in Figure 18b; 'limited' read as a spread below 10 % of the smallest corner"))

    # --- 5. Figure 6: wet clutch drag against relative speed (element law, no run) ----------
    scn = load_scenario(SCN_PRE)
    k2 = next(c for c in scn.model.couplings if c.TYPE == "wet_clutch_drag")
    p = np.array(k2.kernel_row(), dtype=np.float64)
    dws = np.linspace(1.0, 600.0, 600)
    torque = np.array([wet_clutch_drag_torque(0.0, dw, 0.0, p, np.zeros(1))[0] for dw in dws])
    state = [k2.state_at(dw, 0.0) for dw in dws]
    film = np.array([s == "oil-film" for s in state])
    mist = np.array([s == "mist" for s in state])
    rising = bool(film.any() and np.all(np.diff(torque[film]) > 0))
    falling = bool(mist.any() and np.all(np.diff(torque[mist]) < 0))
    i_pk = int(np.argmax(torque))
    mixed = dws[np.array([s == "mixed" for s in state])]
    mixed_txt = f"mixed {mixed[0]:.0f}-{mixed[-1]:.0f} rad/s" if mixed.size else "no mixed state"
    if rising and falling and state[i_pk] == "mixed":
        fig6 = "same shape, but the drag still rises over the first part of the mixed state"
    elif rising and falling:
        fig6 = "same shape"
    else:
        fig6 = "differs"
    comparisons.append(Comparison(
        "Figure 6 / Section 2.3", "open wet clutch (K2) drag torque against relative speed, driven plates at rest (N m)",
        "\"when the lubricating oil between the clutch discs is in the state of oil film, with the increase of in the "
        "relative speed, the drag torque gradually increases; when the lubricating oil is in a mixed state or an oil "
        "mist state, the drag torque gradually decreases with the increase in the relative rotational speed\"",
        f"oil film 1-{dws[film][-1]:.0f} rad/s ({'rising' if rising else 'not monotonic'}); {mixed_txt}, peak "
        f"{torque[i_pk]:.2f} N m at {dws[i_pk]:.0f} rad/s ({state[i_pk]}); mist from {dws[mist][0]:.0f} rad/s "
        f"({'falling' if falling else 'not monotonic'}) to {torque[-1]:.2f} N m at {dws[-1]:.0f} rad/s",
        fig6, "chosen",
        "wet_clutch_drag_torque (002 eq. 16-21, mist viscosity in eq. 20) of the model's K2_drag, evaluated on "
        "1-600 rad/s slip; the clutch geometry, gap and oil flow are chosen (002 prints none), so only the shape "
        "compares; at the bench point (drum 157, outer shaft 48 rad/s) the gap is in the mist state"))

    # --- figure ------------------------------------------------------------------------------
    figures: tuple[tuple[str, str], ...] = ()
    figure_note = ""
    try:
        figures = (_figure(work, r1, rp, studies, vplan, vc),)
    except Exception as err:  # the figure is a convenience; the table is the result
        figure_note = f" The figure was not drawn: {type(err).__name__}: {err}."

    stage["total"] = time.monotonic() - t_build

    not_reproduced = (
        NotReproduced("Section 3.2 / Figures 10-17 after t = 20 s of the ramp (A > 333 rad/s^2)",
                      "the page runs the first 20 s of 002's 90 s ramp (the full ramps take about 4-7 min on the "
                      "shared 2-core machine); every onset time 002 prints lies before 13 s, and the full-amplitude "
                      "comparison is made with held-amplitude ensembles at A = 1500 instead. The full-ramp window "
                      "table is in docs/seed_002_fit.md (commands below)"),
        NotReproduced("Figure 8 (bench casing vibration; \"after 50 s, the casing vibration acceleration under the "
                      "pre-selection gear is significantly higher\")",
                      "a measurement; the model's housing FRF is synthetic (config/frf/synthetic_dct002_housing.yaml), "
                      "so housing acceleration is not compared; the rattle-index comparison at A = 1500 (the "
                      "amplitude after 50 s of the ramp is 833-1500) stands in for it"),
        NotReproduced("Figure 9 (50 Hz angular-acceleration amplitude of the idle gears, simulation against test)",
                      "the values are only in the figure (the text gives none) and there is no test data here; the "
                      "input-shaft amplitude against Table 2 is compared instead"),
        NotReproduced("Figure 4 (time-varying mesh stiffness of the 1st and 4th pairs, potential-energy method, eq. 6)",
                      "not computed: the model uses a chosen mean stiffness 4e8 N/m with one +-10 % harmonic at the "
                      "tooth-mesh order (002 Figure 4's shape, not its values, which are not printed)"),
        NotReproduced("Figure 16 (rattle-index time histories; jumps \"basically correspond\" to the double-sided "
                      "onsets)",
                      "the windowed RI along the ramps is computed and written (runs/ramp_*_windows.json) but the "
                      "coincidence of RI jumps with the onsets is not turned into a comparison"),
        NotReproduced("Figures 19 and 21 against backlash (contour maps)",
                      "002 states no backlash effect for them (their claims along drag and inertia are compared "
                      "above); the project's 6 x 6 maps (seed002_drag_x_backlash.yaml, "
                      "seed002_idle_inertia_x_backlash.yaml, 180 runs each) are not rerun by this page; results in "
                      "docs/seed_002_fit.md, section 'Figures 19-21'"),
        NotReproduced("Figures 18 and 20 inside the maps (contour levels)",
                      "only the four corners of each map are run here (time budget); 002 prints no contour values"),
    )
    commands = (
        "tools/ros_env.sh transmission-sim simulate config/scenarios/dct_rattle_1st.yaml --duration 20 --out /tmp/ramp_1st",
        "tools/ros_env.sh transmission-sim simulate config/scenarios/dct_rattle_1st_preselect_4th.yaml --duration 20 --out /tmp/ramp_pre4",
        "tools/ros_env.sh python tools/seed002_ramp_windows.py /tmp/ramp_1st --edges 0.5,1,1.5,2,2.5,3,3.5,4,5,6,7,8,9,10,11,12,13,14,15,16,17,18,19,20",
        "(drop --duration for 002's whole 90 s ramp, and the --edges for the tool's default windows)",
        "tools/ros_env.sh transmission-sim sweep config/scenarios/dct_rattle_1st.yaml --set engine.ramp.from_scale=0.1,1 "
        "--link engine.ramp.to_scale=0.1,1 --set indices.skip_s=0.5 --duration 1.5 --ensemble 5 --metrics indices "
        "--workers 1 --out /tmp/held_1st",
        "(same with config/scenarios/dct_rattle_1st_preselect_4th.yaml --out /tmp/held_pre4)",
        "tools/ros_env.sh transmission-sim sweep --study config/studies/seed002_viscosity.yaml --ensemble 5 --workers 1 --out /tmp/seed002_viscosity",
        "(same for seed002_drag, seed002_torque_fluctuation, seed002_idle_inertia; without --ensemble: the studies' 10 members)",
        "tools/ros_env.sh transmission-sim sweep --study config/studies/seed002_viscosity_x_backlash.yaml --workers 1 --out /tmp/seed002_vxb",
        "(the whole map; this page runs its four corners, as for seed002_torque_fluctuation_x_backlash)",
        "tools/ros_env.sh python tools/seed002_ramp_windows.py --sweep /tmp/seed002_vxb --png /tmp/seed002_vxb/seed002_5th",
    )
    notes = (
        "002 prints no transmission data (ratios, gear geometry, inertias, stiffnesses, oil, drag and clutch "
        "geometry): every model value is a choice (docs/seed_002_fit.md). Only the bench excitation of Table 2 is "
        "matched by construction (calibrated); onsets and trends are predictions on the chosen data, and the "
        "Section 3.3 trends are compared as directions.",
        "Rattle is chaotic: the held-amplitude runs and the studies are ensembles (engine mean torque x (1 + k 1e-9)), "
        "and a step or a change is claimed only where the 95 % intervals separate. The ramp onsets come from one run "
        "each and carry no interval.",
        "RI_overall is 002 eq. 24 over the idle pairs (the scenario's indices.exclude leaves out the loaded 1st pair); "
        "the power loss is the mean dissipation of every coupling except the load motor and the dyno speed hold "
        "(idle meshes incl. the oil-film squeeze, idle-gear and clutch drags, shafts): the model's P_d of 002 eq. 25.",
        ("Run times of this build: " + ", ".join(f"{k} {v:.0f} s" for k, v in stage.items())
         + (". --quick: 1.5 s ramps, ensembles of 2, 0.4 s runs (indices after 0.2 s), first and last study points: "
            "a smoke test of the page, not its numbers." if quick else
            ". Shortened against the faithful run: 20 s of the 90 s ramps; 5 of the studies' 10 members; corners of "
            "the maps only; run in one process (sweep workers=0). The study bags are deleted after the build "
            "(results.json / results.csv and plots stay under runs/).") + figure_note),
    )
    return SeedPage("002", "Dynamic analysis of gear rattling of a dual-clutch transmission (preselection, oil "
                    "film, drag torques)", tuple(comparisons), not_reproduced, commands, figures, notes)


def _figure(work: Path, r1: dict[str, Any], rp: dict[str, Any], studies: dict[str, Any], vplan: SweepPlan,
            vc: dict[tuple[int, int], dict[str, Any]]) -> tuple[str, str]:
    """Six panels: overall RI along the ramps, the four studies (mean and interval), the viscosity corners."""
    import matplotlib
    import matplotlib.ticker

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from transmission_sim.analysis import overall_rattle_index

    fig, axs = plt.subplots(2, 3, figsize=(13, 7.5), dpi=100)
    ax = axs[0, 0]
    for ramp, label in ((r1, "1st"), (rp, "1st, 4th preselected")):
        a = [w["A_rad_s2"] for w in ramp["windows"]]
        ax.plot(a, [overall_rattle_index(list(w["ri_w"].values())) for w in ramp["windows"]], "o-", ms=3, label=label)
    ax.plot([w["A_rad_s2"] for w in r1["windows"]], [math.sqrt(w["ri_w"]["gear_5"]) for w in r1["windows"]],
            "k:", lw=1, label="sqrt(RI_5), 1st")
    ax.set_xlabel("A (rad/s^2), 002 ramp")
    ax.set_ylabel("RI_overall (W^0.5)")
    ax.set_title("(a) ramp windows, single runs", fontsize=9)
    ax.legend(fontsize=7)
    panels = (("seed002_viscosity", "(b) viscosity (mPa s)", 1e3, True),
              ("seed002_drag", "(c) drag scale (-)", 1.0, True),
              ("seed002_torque_fluctuation", "(d) torque fluctuation I_dyno A (N m)", 1.0, False),
              ("seed002_idle_inertia", "(e) 5th idle inertia (g m^2)", 1e3, False))
    for ax, (name, title, f, logx) in zip((axs[0, 1], axs[0, 2], axs[1, 0], axs[1, 1]), panels):
        plan, rows = studies[name]
        x = [v * f for v in _axis_values(plan, rows)]
        s = [_st(r, RI5) for r in rows]
        m = np.array([q.mean for q in s])
        err = np.array([[q.mean - q.ci_low for q in s], [q.ci_high - q.mean for q in s]])
        ax.errorbar(x, m, yerr=np.nan_to_num(err), fmt="o-", ms=4, capsize=3)
        if logx:
            ax.set_xscale("log")
            ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        if name == "seed002_drag":
            ax.set_yscale("log")
        ax.set_xlabel(title.split(") ", 1)[1])
        ax.set_ylabel("RI_5 (W)")
        ax.set_title(f"{title.split(' ', 1)[0]} {name}, A = 150" if name != "seed002_torque_fluctuation"
                     else f"{title.split(' ', 1)[0]} {name}", fontsize=9)
    ax = axs[1, 2]
    bl = [float(v) * 1e6 for v in (vplan.axes[1].spec.values[0], vplan.axes[1].spec.values[-1])]
    for i in (0, 1):
        eta = float(vplan.axes[0].spec.values[0 if i == 0 else -1]) * 1e3
        s = [_st(vc[(i, j)], RI5) for j in (0, 1)]
        err = np.array([[q.mean - q.ci_low for q in s], [q.ci_high - q.mean for q in s]])
        ax.errorbar(bl, [q.mean for q in s], yerr=np.nan_to_num(err), fmt="o-", capsize=3, label=f"eta_0 {eta:.3g} mPa s")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    ax.set_xlabel("half backlash (um)")
    ax.set_ylabel("RI_5 (W)")
    ax.set_title("(f) viscosity x backlash corners, A = 150", fontsize=9)
    ax.legend(fontsize=7)
    fig.suptitle("Seed 002 beside the model: rattle along the bench ramp and the Section 3.3 studies "
                 "(ensemble means, 95 % intervals)", fontsize=10)
    fig.tight_layout()
    name = "seed002_rattle.png"
    fig.savefig(figure_path(work, name))
    plt.close(fig)
    return name, ("(a) overall rattle index per window along the first part of the 002 ramp, without and with the "
                  "4th preselected; (b-e) 5th-pair rattle index over the four Section 3.3 studies (Figures 18-21 "
                  "along their parameter); (f) against the half backlash at the lowest and highest viscosity "
                  "(Figure 18a corners). Error bars: 95 % intervals of the ensemble means.")
