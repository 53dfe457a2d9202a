"""Seed 004 (light-truck manual transmission, unloaded-gear drive rattle) beside the model.

Two models, as docs/seed_004_fit.md describes them:

- the **reduced 6-DOF gearbox** of 004 eq. 1-23 (``config/scenarios/mt_rattle_*.yaml``, written by
  ``tools/fit_mt_rattle.py``): 004 Table 3 (modes, fitted), Table 4 (unloaded 1st / 2nd /
  overdrive), Table 5 (T_D4 at 100 ... 1000 %: clutch motion, impacts, relative accelerations) and
  the drag cases I / II of Figures 5 and 7. It does not rattle at the baseline (the fit doc gives
  the reason from 004's own data); the comparison shows that.
- the **vehicle model** (``mt_rattle_3rd_vehicle_*``, ``mt_runup_3rd_vehicle``, written by
  ``tools/fit_mt_vehicle.py``): the same gearbox with the driveline 004 leaves out, calibrated on
  Table 2's 950 rpm overdrive level; Table 2 at 850 / 950 rpm, the run-up, and Table 5's c_4 rows on
  the vehicle (``config/studies/seed004_vehicle_td4_drag.yaml``).

Rattle is chaotic in some of these configurations (drag case II; a 1e-9 change of the engine torque
moves a 1 s rattle index by up to 79 %), so every run here is an **ensemble** through the sweep
machinery (``transmission_sim.sweep``: members with the engine mean torque times 1 + k 1e-9, the
same members as ``transmission-sim ensemble SCENARIO --runs N``), reported as mean [95 % interval of
the mean], and a trend is claimed only where the intervals separate
(``transmission_sim.analysis.ensemble.trend``). Only member 0's bag of each configuration is kept
under ``work/runs`` (the other members keep their ``result.json``), to hold the page directory to
about a hundred MB.
"""

from __future__ import annotations

import dataclasses
import json
import math
import shutil
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from transmission_sim.analysis import read_mesh_series
from transmission_sim.analysis.ensemble import ConditionCounts, EnsembleStats, MetricStats, trend
from transmission_sim.model import load_scenario, modal_analysis
from transmission_sim.paper.core import Comparison, NotReproduced, SeedPage, relative_difference
from transmission_sim.sweep.ensemble import ensemble_groups, row_stats
from transmission_sim.sweep.plan import SweepPlan, load_study
from transmission_sim.sweep.results import point_dir, read_result
from transmission_sim.sweep.runner import run_sweep

__all__ = ["build"]

ROOT = Path(__file__).resolve().parents[2]
SCENARIOS = ROOT / "config" / "scenarios"
STUDIES = ROOT / "config" / "studies"

# --- 004 as printed (quoted from the paper text) ---------------------------------------------------
TABLE3_HZ = (15.0, 959.0, 3184.0, 5228.0, 7564.0)
TABLE3_BODIES = ("flywheel", "hub", "input", "counter", "output", "unloaded")
TABLE3_SHAPES = np.array([   # rows = bodies above, columns = modes 1..5
    [-0.007, 0.000, 0.000, 0.000, 0.000],
    [0.999, 1.000, -0.010, -0.001, 0.000],
    [1.000, -0.850, 1.000, 0.206, 0.002],
    [1.000, -0.973, -0.142, -0.165, 0.023],
    [1.000, -0.987, -0.512, 1.458, 0.004],
    [1.000, -0.975, -0.158, -0.197, 1.124],
])
# Table 5 rows: (label, scenario, c_4 percent, mean delta_m1 (deg), dynamic range (text),
# (unloaded, engaged, headset) as (condition, m/s^2), all as printed.
TABLE5 = (
    ("100 % (Baseline)", "mt_rattle_3rd_overdrive", 100, "3.97", "0.59 - 7.35",
     (("Single-Sided", "910"), ("Single-Sided", "425"), ("Single-Sided", "245"))),
    ("150 %", "mt_rattle_td4_150", 150, "4.08", "0.72 - 7.45",
     (("Single-Sided", "535"), ("Single-Sided", "305"), ("Single-Sided", "245"))),
    ("200 %", "mt_rattle_td4_200", 200, "4.27", "0.90 - 7.65",
     (("Single-Sided", "155"), ("None", "55"), ("Single-Sided", "125"))),
    ("220 %", "mt_rattle_td4_220", 220, "4.32", "0.96 - 7.68",
     (("None", "0.6"), ("None", "1.1"), ("None", "4.0"))),
    ("1000 %", "mt_rattle_td4_1000", 1000, "6.04", "1.92 - 10.17 (transition)",
     (("Single-Sided", "475"), ("Single-Sided", "525"), ("Single-Sided", "295"))),
)
PAIRS = ("gear_unloaded", "gear_3rd", "headset")  # Table 5 column order: unloaded, engaged, headset
# Table 4: gear -> (scenario, mean / max / min force (N) as printed, displacement min / max (mm) or
# None where the extraction lost the cells, impact condition as printed or from the text)
TABLE4 = (
    ("1st", "mt_rattle_3rd_unloaded_1st", ("10", "20", "0"), None,
     "no impacts (text: 'does not produce any impacts'; the row's cells are lost)"),
    ("2nd", "mt_rattle_3rd_unloaded_2nd", ("50", "190", "0"), ("-0.0501", "-0.0436"), "Single-Sided"),
    ("overdrive", "mt_rattle_3rd_overdrive", ("172", "436", "0"), ("-0.0501", "-0.0143"), "Single-Sided"),
)
# Table 2 (vehicle A, 3rd-gear run-up): rad/s^2 p-p, and m/s^2 where printed
TABLE2_RAD = {850: {"gear_3rd": 500.0, "headset": 1000.0, "gear_unloaded": 2300.0},
              950: {"gear_3rd": 1800.0, "headset": 2000.0, "gear_unloaded": 5000.0}}
TABLE2_M_S2 = {"gear_3rd": 101.0, "headset": 189.0, "gear_unloaded": 863.0}
PAIR_NAMES = {"gear_unloaded": "overdrive (unloaded)", "gear_3rd": "engaged 3rd", "headset": "headset"}
A_X_PATH = "model.couplings.firing.amplitude_per_throttle_nm"
A_X = 80.0  # calibrated gas part of the firing torque (config/models/mt_3rd_vehicle.yaml)


@dataclass(frozen=True)
class _Settings:
    duration_s: float | None   # None: the scenarios' own (3 s, indices after 1 s)
    t5_runs: int               # members per Table 5 row, reduced model
    case2_runs: int            # members of drag case II (chaotic: 18 give a 10 % interval)
    table4_runs: int
    vehicle_runs: int
    vehicle_study_runs: int | None  # None: the study's own (5)
    brackets: bool             # the calibration's +-1 % on A_x
    runup: bool
    workers: int               # sweep worker processes; 0 = in this process (no pool start-up)


FULL = _Settings(None, 10, 18, 4, 4, None, True, True, 2)  # 2: the machine's cores, as `--jobs 2` in the fit docs
QUICK = _Settings(1.5, 2, 2, 2, 2, 2, False, False, 0)


# --- runs ------------------------------------------------------------------------------------
@dataclass(frozen=True)
class _Ens:
    """An ensemble's statistics and member 0's bag (the unperturbed scenario)."""

    stats: EnsembleStats
    bag0: Path
    runs: int

    def m(self, name: str) -> MetricStats:
        return self.stats.metric(name)

    def cond(self, mesh: str) -> ConditionCounts:
        return next(c for c in self.stats.conditions if c.mesh == mesh)


def _run_plan(plan: SweepPlan, out: Path, workers: int) -> list[_Ens]:
    """Run an ensemble plan into ``out``; per plan point its statistics (other members' bags pruned)."""
    run_sweep(plan, out, workers=workers, progress=None)
    groups, errors = ensemble_groups(plan, plan.points())
    if errors:
        raise RuntimeError(f"{out}: {next(iter(errors.values()))}")
    result = []
    for p in plan.points():
        members = groups[p.id]
        records = [read_result(out, m.id) for m in members]
        ok = [r for r in records if r is not None and r["status"] == "ok"]
        if len(ok) < 2:
            bad = next((r for r in records if r is not None and r["status"] != "ok"), None)
            raise RuntimeError(f"{out}: point {p.id}: {len(ok)} members ok ({bad and bad.get('error')})")
        for m in members:
            if m.member:  # k >= 1: keep result.json, drop the bag
                shutil.rmtree(point_dir(out, m.id) / "bag", ignore_errors=True)
        first = next(m for m in members if m.member == 0)
        result.append(_Ens(row_stats(ok), point_dir(out, first.id) / "bag", len(members)))
    return result


def _ensemble(work: Path, tag: str, scenario: str, runs: int, s: _Settings,
              overrides: dict[str, Any] | None = None) -> _Ens:
    """``transmission-sim ensemble config/scenarios/<scenario>.yaml --runs <runs>`` into work/runs/<tag>."""
    fixed = dict(overrides or {})
    if s.duration_s is not None:
        fixed["run.duration_s"] = s.duration_s
    plan = SweepPlan(scenario=SCENARIOS / f"{scenario}.yaml", axes=(), fixed=fixed, name=tag,
                     metrics=("indices",), ensemble=runs)
    (ens,) = _run_plan(plan, work / "runs" / tag, s.workers)
    return ens


def _clutch_motion(bag: Path) -> tuple[float, float, float]:
    """(mean, min, max) of delta_1 = theta_F - theta_H (deg) after the scenario's indices.skip_s."""
    series = read_mesh_series(bag, skip_s=None)
    names = list(series.body_names)
    d = np.degrees(series.angle_rad[:, names.index("flywheel")] - series.angle_rad[:, names.index("hub")])
    return float(d.mean()), float(d.min()), float(d.max())


# --- formatting ------------------------------------------------------------------------------
def _n(x: float) -> str:
    if not math.isfinite(x):
        return "-"
    a = abs(x)
    if a >= 100:
        return f"{x:.0f}"
    if a >= 10:
        return f"{x:.1f}"
    if a >= 1:
        return f"{x:.2f}"
    return f"{x:.2g}"


def _iv(s: MetricStats, scale: float = 1.0) -> str:
    """``mean [low, high]`` (95 % interval of the mean)."""
    return f"{_n(s.mean * scale)} [{_n(s.ci_low * scale)}, {_n(s.ci_high * scale)}]"


def _condition(c: ConditionCounts) -> str:
    """The majority condition, with the counts when the members disagree."""
    total = c.none + c.single_sided + c.double_sided
    counts = c.counts
    if counts[c.majority] == total:  # type: ignore[index]
        return str(c.majority)
    return f"{c.majority} ({'/'.join(str(v) for v in counts.values())} none/single/double)"


def _cell(e: _Ens, mesh: str) -> str:
    return f"{_condition(e.cond(mesh))} {_iv(e.m(f'{mesh}.rel_acceleration_ptp_m_s2'))}"


def _same_condition(paper: str, model: str | None) -> bool:
    return paper.lower() == str(model).lower()


# --- 004 Table 3 -----------------------------------------------------------------------------
def _largest(u: np.ndarray) -> str:
    """The body (or ``a=b=...`` for entries within 0.03 of each other) with the largest |entry|."""
    top = np.abs(u).max()
    return "=".join(TABLE3_BODIES[i] for i in range(len(u)) if abs(u[i]) >= top - 0.03)


def _table3() -> list[Comparison]:
    scn = load_scenario(SCENARIOS / "mt_rattle_3rd_overdrive.yaml")
    modes = modal_analysis(scn.model)
    f = np.asarray(modes.frequencies_hz)
    keep = f > 1.0
    freqs, shapes = f[keep], np.asarray(modes.shapes)[:, keep]
    assert tuple(modes.body_names) == TABLE3_BODIES
    out = [Comparison(f"Table 3, mode {j + 1}", "natural frequency (Hz), 3rd engaged, OD unloaded",
                      f"{TABLE3_HZ[j]:g}", f"{freqs[j]:.1f}", relative_difference(freqs[j], TABLE3_HZ[j]),
                      "calibrated", "" if j else
                      "modal_analysis of mt_rattle_3rd_overdrive: I_H, I_IN, I_CT, I_EO, k_c1, k_s and the three "
                      "mesh stiffnesses fitted by tools/fit_mt_rattle.py to the five frequencies and the shapes "
                      "(I_UO and x_b from Table 4, I_F held at a 0.12 kg m^2 prior)")
           for j in range(5)]
    t = TABLE3_SHAPES / TABLE3_SHAPES[np.argmax(np.abs(TABLE3_SHAPES), axis=0), range(5)]
    s = shapes / shapes[np.argmax(np.abs(shapes), axis=0), range(5)]
    # the model's largest entry is one of Table 3's largest (within 0.03), with the same sign (+1)
    top = [int(np.argmax(np.abs(s[:, j]))) for j in range(5)]
    dominant = sum(1 for j, im in enumerate(top) if abs(t[im, j]) >= np.abs(t[:, j]).max() - 0.03 and t[im, j] > 0)
    sig = [(i, j) for j in range(5) for i in range(6) if abs(t[i, j]) >= 0.1]
    same = sum(1 for i, j in sig if np.sign(s[i, j]) == np.sign(t[i, j]))
    out += [
        Comparison("Table 3, mode shapes", "largest entry per mode; sign of the significant entries (|u| >= 0.1)",
                   f"largest: {', '.join(_largest(t[:, j]) for j in range(5))}; "
                   f"{len(sig)} significant entries",
                   f"largest the same body in {dominant} of 5 modes; {same} of {len(sig)} significant entries "
                   "with the paper's sign", f"{same}/{len(sig)} signs agree", "calibrated",
                   "shapes referred to the input (theta_i / rigid ratio_i), each mode max-abs normalised as Table 3 "
                   "(mode 4 of Table 3 divided by its 1.458); the hub-to-unloaded entries are fit residuals"),
        Comparison("Table 3, mode 1", "flywheel entry of the 15 Hz mode (-)", "-0.007", f"{s[0, 0]:.3f}",
                   relative_difference(s[0, 0], -0.007), "predicted",
                   "not fitted: -0.007 would need I_F ~ 1.3 kg m^2 and a ~6000 N m firing harmonic for Table 5's "
                   "clutch range, so I_F is a 0.12 kg m^2 prior (docs/seed_004_fit.md); same sign, smallest entry"),
        Comparison("Table 3, mode 5", "counter-shaft entry (-)", "0.023", f"{s[3, 4]:.3f}", "opposite sign",
                   "calibrated", "fitted with the others, but Table 3's mode 5 has every entry >= 0, which no mode "
                   "M-orthogonal to the rigid mode can have: compared by size only"),
    ]
    return out


# --- 004 Table 5 and drag cases on the reduced model -----------------------------------------
def _table5(work: Path, s: _Settings) -> tuple[list[Comparison], dict[int, _Ens]]:
    ens: dict[int, _Ens] = {}
    out: list[Comparison] = []
    phi = next(c for c in load_scenario(SCENARIOS / "mt_rattle_3rd_overdrive.yaml").model.couplings
               if c.name == "clutch").transition_angle_rad
    for label, scenario, pct, p_mean, p_range, p_pairs in TABLE5:
        e = _ensemble(work, f"t5_{pct}", scenario, s.t5_runs, s)
        ens[pct] = e
        mean, lo, hi = _clutch_motion(e.bag0)
        stage2 = " (stage 2 reached)" if math.radians(hi) > phi else ""
        p_lo, p_hi = (float(x) for x in p_range.split(" (")[0].split(" - "))
        base = pct == 100
        out.append(Comparison(
            f"Table 5, T_D4 {label}", "clutch motion: mean delta_m1; dynamic range (deg)",
            f"{p_mean}; {p_range}", f"{mean:.2f}; {lo:.2f} - {hi:.2f}{stage2}",
            f"mean {relative_difference(mean, float(p_mean))}, range width "
            f"{relative_difference(hi - lo, p_hi - p_lo)}",
            "calibrated" if base else "predicted",
            ("T_m = k_c1 x 3.97 deg (mean) and T_p1 = 545.5 N m for the 6.76 deg linear range were set on this row; "
             if base else
             "c_4 scaled and T_m re-balanced to the drags; nothing fitted on this row; "
             if pct != 1000 else
             "phi_11 = 8.5 deg was placed between this row's 'transition' and the 220 % maximum 7.68 deg, "
             "k_c2 = 4 k_c1 chosen (not fitted on this row); ")
            + f"theta_F - theta_H of member 0 ({scenario}), {_window(s)}"))
    for (label, scenario, pct, _, _, p_pairs) in TABLE5:
        e = ens[pct]
        model = [_cell(e, m) for m in PAIRS]
        agree = sum(_same_condition(pc, e.cond(m).majority) for (pc, _), m in zip(p_pairs, PAIRS))
        levels = " / ".join(relative_difference(e.m(f"{m}.rel_acceleration_ptp_m_s2").mean, float(pv))
                            for (_, pv), m in zip(p_pairs, PAIRS))
        out.append(Comparison(
            f"Table 5, T_D4 {label}", "impact condition and relative acceleration p-p (m/s^2): unloaded / engaged / headset",
            " / ".join(f"{c} {v}" for c, v in p_pairs), " / ".join(model),
            f"conditions {agree}/3 agree; levels {levels}", "predicted",
            f"reduced 6-DOF model ({scenario}), ensemble of {e.runs}, {_window(s)}; p-p along the line of action; "
            "mean [95 % interval of the mean]" + ("" if pct != 100 else
                                                  "; 004's text gives the same three numbers for Figures 4-6")))
    a, b = ens[100].m("gear_unloaded.rattle_index_w"), ens[220].m("gear_unloaded.rattle_index_w")
    tr = trend(a, b)
    out.append(Comparison(
        "Table 5, trend", "unloaded-pair rattle with more T_D4 (100 % -> 220 %)",
        "lower drag favours rattle: 910 -> 0.6 m/s^2, Single-Sided -> None",
        f"RI {_iv(a)} -> {_iv(b)} W: {tr if tr != 'none' else 'no trend (intervals overlap)'}",
        "same direction" if tr == "down" else "opposite" if tr == "up" else "not told apart", "predicted",
        "ensemble means of the unloaded-pair rattle index RMS(F v); a trend only where the 95 % intervals separate. "
        "The reduced model is quiet at 100-150 % and rattles at 200-220 %, where the drag-type T_D4 has unloaded the "
        "engaged 3rd gear (004 eq. 19; docs/seed_004_fit.md, 'Table 5 check')"))
    return out, ens


def _window(s: _Settings) -> str:
    return ("3 s runs, indices after 1 s" if s.duration_s is None
            else f"{s.duration_s:g} s runs, indices after 1 s (--quick)")


def _drag_cases(work: Path, s: _Settings, case1: _Ens) -> list[Comparison]:
    e2 = _ensemble(work, "drag_case_2", "mt_rattle_drag_case_2", s.case2_runs, s)
    a, b = case1.m("overall_rattle_index_sqrt_w"), e2.m("overall_rattle_index_sqrt_w")
    tr = trend(a, b)
    conds = lambda e: " / ".join(_condition(e.cond(m)) for m in ("headset", "gear_3rd", "gear_unloaded"))  # noqa: E731
    return [
        Comparison("Figure 7 (drag case II vs case I)", "overall rattle index RI_overall (W^0.5), case I -> case II",
                   "case II 'more favorable to rattle'",
                   f"{_iv(a)} -> {_iv(b)}: {tr if tr != 'none' else 'no trend (intervals overlap)'}",
                   "same direction" if tr == "up" else "opposite" if tr == "down" else "not told apart", "predicted",
                   f"case I = the baseline ensemble ({case1.runs} members), case II = mt_rattle_drag_case_2 "
                   f"(T_D1 / T_D2 shares swapped, {e2.runs} members; chaotic), {_window(s)}; 002 eq. 24 overall index"),
        Comparison("Figure 7 (drag case II vs case I)", "impact conditions: headset / engaged / unloaded",
                   "single-sided impacts become double-sided; headset closer to the backlash transition",
                   f"case I: {conds(case1)}; case II: {conds(e2)}",
                   ("case II double-sided: same" if e2.cond("headset").majority == "double-sided"
                    else "case II not double-sided: differs")
                   + ("; case I quiet: differs" if case1.cond("gear_unloaded").majority == "none" else ""),
                   "predicted",
                   "majority over the members; 004's case I is single-sided, the model's case I does not rattle"),
    ]


def _table4(work: Path, s: _Settings, od: _Ens, vehicle: _Ens) -> list[Comparison]:
    out: list[Comparison] = []
    for gear, scenario, p_force, p_disp, p_cond in TABLE4:
        e = od if gear == "overdrive" else _ensemble(work, f"t4_{gear}", scenario, s.table4_runs, s)
        out += _table4_rows(f"Table 4, {gear} gear unloaded", e, p_force, p_disp, p_cond,
                            f"reduced 6-DOF model ({scenario}), ensemble of {e.runs}, {_window(s)}; "
                            + ("the unloaded pair swapped, I_UO from Table 4, every fitted value kept"
                               if gear != "overdrive" else "mean force = T_D4 / R_UO with the case I drag share"))
    out += _table4_rows("Table 4, overdrive (vehicle model, 950 rpm)", vehicle, *TABLE4[2][2:],
                        f"mt_rattle_3rd_vehicle_950rpm, ensemble of {vehicle.runs}, {_window(s)}: 004's Table 4 is "
                        "from its reduced model, this is the same gearbox with the driveline; the mean force is the "
                        "same drag share, the maximum follows from the impacts", condition_basis="calibrated")
    return out


def _table4_rows(item: str, e: _Ens, p_force: tuple[str, str, str], p_disp: tuple[str, str] | None,
                 p_cond: str, note: str, condition_basis: str = "predicted") -> list[Comparison]:
    k = "gear_unloaded"
    fm, fx, fn = (e.m(f"{k}.force_{q}_n").mean for q in ("mean", "max", "min"))
    # 004 counts the driven-side contact at -x_b (delta_5 = R_UI theta_CT + R_UO theta_UO); the model's
    # drive flank is +x_b (docs/internal_api.md), so its displacement is shown with the sign flipped
    d_lo = -e.m(f"{k}.displacement_max_m").mean * 1e3
    d_hi = -e.m(f"{k}.displacement_min_m").mean * 1e3
    cond = e.cond(k)
    p_word = "none" if p_cond.startswith("no impacts") else p_cond
    return [
        Comparison(item, "unloaded-pair mesh force mean / max / min (N)", " / ".join(p_force),
                   f"{fm:.1f} / {fx:.1f} / {fn:.1f}", f"mean {relative_difference(fm, float(p_force[0]))}",
                   "predicted", note),
        Comparison(item, "impact condition; relative displacement min .. max (mm, 004's sign)",
                   f"{p_cond}" + (f"; {p_disp[0]} .. {p_disp[1]}" if p_disp else ""),
                   f"{_condition(cond)} ({_n(e.m(f'{k}.impact_count').mean)} impacts); {d_lo:.4f} .. {d_hi:.4f}",
                   "same condition" if _same_condition(p_word, cond.majority) else "condition differs",
                   condition_basis,  # type: ignore[arg-type]
                   ("the rattle follows from the Table 2 calibration at 950 rpm (the overdrive level); "
                    if condition_basis == "calibrated" else "")
                   + "means over the members; the model's displacement negated to 004's sign (drive contact at -x_b). "
                   + ("A coast-flank position (+0.05 mm here) means the push-type T_D4 holds the gear on its other "
                      "flank." if d_hi > 0.0 else "")),
    ]


# --- 004 Table 2 and Table 5 on the vehicle model --------------------------------------------
def _vehicle(work: Path, s: _Settings) -> tuple[list[Comparison], dict[int, _Ens], dict[tuple[int, float], _Ens]]:
    steady = {rpm: _ensemble(work, f"vehicle_{rpm}", f"mt_rattle_3rd_vehicle_{rpm}rpm", s.vehicle_runs, s)
              for rpm in (950, 850)}
    brackets: dict[tuple[int, float], _Ens] = {}
    if s.brackets:
        for rpm in (950, 850):
            for ax in (0.99 * A_X, 1.01 * A_X):
                brackets[(rpm, ax)] = _ensemble(work, f"vehicle_{rpm}_ax{ax:g}", f"mt_rattle_3rd_vehicle_{rpm}rpm", 2,
                                                s, {A_X_PATH: round(ax, 6)})

    def bracket(rpm: int, mesh: str) -> str:
        if not brackets:
            return ""
        v = [brackets[(rpm, ax)].m(f"{mesh}.rel_acceleration_ptp_m_s2").mean for ax in (0.99 * A_X, 1.01 * A_X)]
        return f" {{A_x -1 %: {_n(v[0])}, +1 %: {_n(v[1])}}}"

    e950, e850 = steady[950], steady[850]
    out: list[Comparison] = []
    for mesh in ("gear_unloaded", "gear_3rd", "headset"):
        od = mesh == "gear_unloaded"
        st = e950.m(f"{mesh}.rel_acceleration_ptp_m_s2")
        out.append(Comparison(
            "Table 2, 950 rpm", f"{PAIR_NAMES[mesh]} pair: relative acceleration p-p (m/s^2)",
            f"{TABLE2_RAD[950][mesh]:.0f} rad/s^2 ({TABLE2_M_S2[mesh]:g} m/s^2)",
            f"{_iv(st)}{bracket(950, mesh)}", relative_difference(st.mean, TABLE2_M_S2[mesh]),
            "calibrated" if od else "predicted",
            (f"mt_rattle_3rd_vehicle_950rpm, ensemble of {e950.runs}, {_window(s)}. "
             + ("The firing torque's gas part A_x = 80.0 N m was bisected onto 863 m/s^2 (and k_c2 put the drive-stage "
                "clutch mode on the 47.5 Hz firing frequency)"
                + ("; the braces give A_x -+1 %, 2 members each: the calibration's uncertainty, the members "
                   "themselves agree (periodic impacts, not chaos)" if brackets else "")
                if od else "nothing fitted on this pair; 004's reduced model gave "
                + ("425" if mesh == "gear_3rd" else "245") + " m/s^2 here"))))
    c950, c850 = e950.cond("gear_unloaded"), e850.cond("gear_unloaded")
    out += [
        Comparison("Table 2, 950 rpm", "noise perception / overdrive impact condition", "Severe Rattle",
                   f"{_condition(c950)}, {_n(e950.m('gear_unloaded.impact_count').mean)} impacts in the window",
                   "same" if c950.majority != "none" else "differs", "calibrated",
                   "follows from the level calibration above (the onset is just below the calibrated A_x)"),
        Comparison("Table 2, 850 rpm", "noise perception / overdrive impact condition", "No Rattle",
                   f"{_condition(c850)}, p-p {_iv(e850.m('gear_unloaded.rel_acceleration_ptp_m_s2'))} m/s^2"
                   f"{bracket(850, 'gear_unloaded')}",
                   "same" if c850.majority == "none" else "differs", "predicted",
                   f"mt_rattle_3rd_vehicle_850rpm (road grade holds 850 rpm), ensemble of {e850.runs}, {_window(s)}"),
    ]
    ratios = {m: e850.m(f"{m}.rel_acceleration_ptp_m_s2").mean / e950.m(f"{m}.rel_acceleration_ptp_m_s2").mean
              for m in PAIRS}
    out.append(Comparison(
        "Table 2, 850 / 950 rpm", "ratio of the p-p relative accelerations: unloaded / engaged / headset",
        " / ".join(f"{TABLE2_RAD[850][m] / TABLE2_RAD[950][m]:.2f}" for m in PAIRS),
        " / ".join(f"{ratios[m]:.2g}" for m in PAIRS),
        " / ".join(relative_difference(ratios[m], TABLE2_RAD[850][m] / TABLE2_RAD[950][m]) for m in PAIRS),
        "predicted",
        "ratios of ensemble means; Table 2's rad/s^2 columns compared only as ratios (their m/s^2 / rad/s^2 "
        "quotients, 0.056 / 0.094 / 0.17 m, are no radius of these gears). The model switches from contact to "
        "impacts; the vehicle's levels change by about 2x (its pickups had the 3rd/6th/9th orders removed)"))
    return out, steady, brackets


def _vehicle_table5(work: Path, s: _Settings) -> tuple[list[Comparison], list[tuple[int, _Ens]]]:
    plan = load_study(STUDIES / "seed004_vehicle_td4_drag.yaml")
    if s.vehicle_study_runs is not None:
        fixed = dict(plan.fixed)
        if s.duration_s is not None:
            fixed["run.duration_s"] = s.duration_s
        plan = dataclasses.replace(plan, ensemble=s.vehicle_study_runs, fixed=fixed)
    rows = _run_plan(plan, work / "runs" / "vehicle_td4", s.workers)
    c4 = [float(v) for v in plan.axes[0].spec.values]
    pct = [round(100 * v / c4[0]) for v in c4]
    out: list[Comparison] = []
    for (label, _, p, _, _, p_pairs), e in zip(TABLE5, rows):
        assert p in pct
        agree = sum(_same_condition(pc, e.cond(m).majority) for (pc, _), m in zip(p_pairs, PAIRS))
        out.append(Comparison(
            f"Table 5, T_D4 {label} (vehicle model, 950 rpm)",
            "impact condition and relative acceleration p-p (m/s^2): unloaded / engaged / headset",
            " / ".join(f"{c} {v}" for c, v in p_pairs), " / ".join(_cell(e, m) for m in PAIRS),
            f"conditions {agree}/3 agree", "calibrated" if p == 100 else "predicted",
            f"study seed004_vehicle_td4_drag (road load re-balanced), ensemble of {e.runs}, {_window(s)}; "
            "004's rows are from its reduced model without the driveline"
            + ("; the unloaded-pair level of this row is the Table 2 calibration point (863 m/s^2), the engaged "
               "and headset cells are predicted" if p == 100 else "")))
    a, b = rows[0].m("gear_unloaded.rattle_index_w"), rows[1].m("gear_unloaded.rattle_index_w")
    tr = trend(a, b)
    last_rattle = max((p for p, e in zip(pct, rows) if e.cond("gear_unloaded").majority != "none"), default=None)
    out.append(Comparison(
        "Table 5, trend (vehicle model, 950 rpm)", "unloaded-pair rattle with more T_D4 (100 % -> 150 %)",
        "lower drag favours rattle; impacts end between 200 % and 220 %",
        f"RI {_iv(a)} -> {_iv(b)} W: {tr if tr != 'none' else 'no trend (intervals overlap)'}; last row with "
        f"impacts: {last_rattle} %", "same direction" if tr == "down" else "opposite" if tr == "up"
        else "not told apart", "predicted",
        "the 950 rpm point is calibrated just above the onset, so a 50 % larger drag already holds the overdrive "
        "gear on its flank: the threshold is lower than 004's"))
    return out, list(zip(pct, rows))


def _runup(work: Path) -> tuple[Comparison, list[tuple[float, float, str]]]:
    from transmission_sim.analysis import order_track_from_bag
    from transmission_sim.simulate import simulate

    bag = work / "runs" / "runup" / "bag"
    bag.parent.mkdir(parents=True)
    simulate(load_scenario(SCENARIOS / "mt_runup_3rd_vehicle.yaml"), bag)
    table = order_track_from_bag(bag)
    j = [m.name for m in table.windows[0].meshes].index("gear_unloaded")
    rows = [(w.engine_speed_mean_rpm, w.meshes[j].rel_acceleration_ptp_m_s2, w.meshes[j].impact_condition)
            for w in table.windows]
    hit = [r for r in rows if r[2] != "none"]
    quiet = [r for r in rows if r[2] == "none"]
    near850 = min(rows, key=lambda r: abs(r[0] - 850.0))
    band = (f"impacts in {len(hit)} windows, {hit[0][0]:.0f} - {hit[-1][0]:.0f} rpm (p-p up to "
            f"{max(r[1] for r in hit):.0f} m/s^2)" if hit else "no impacts")
    model = (f"{band}; none elsewhere in {rows[0][0]:.0f} - {rows[-1][0]:.0f} rpm (quiet p-p up to "
             f"{max(r[1] for r in quiet):.1f} m/s^2); window at {near850[0]:.0f} rpm: {near850[2]}")
    ok = bool(hit) and near850[2] == "none" and min(abs(r[0] - 950.0) for r in hit) < 30.0
    return Comparison("Table 2, 3rd-gear run-up", "engine speeds where the overdrive pair rattles",
                      "850 rpm: No Rattle; 950 rpm: Severe Rattle", model, "same" if ok else "differs", "predicted",
                      "mt_runup_3rd_vehicle (100 N m on a level road, about 50 rpm/s, 10 s), one run (the vehicle "
                      "response is periodic, not chaotic), order tracked in windows of 4 engine cycles"), rows


# --- figure ----------------------------------------------------------------------------------
def _figure(work: Path, t5: dict[int, _Ens], vt5: list[tuple[int, _Ens]], steady: dict[int, _Ens],
            runup: list[tuple[float, float, str]] | None) -> tuple[str, str]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    floor = 0.1
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(12, 5.6))
    pct = [row[2] for row in TABLE5]
    x = {p: i for i, p in enumerate(pct)}  # Table 5's rows, evenly spaced
    ax1.plot(range(len(pct)), [max(float(row[5][0][1]), floor) for row in TABLE5], "ks", ms=8,
             label="004 Table 5 (its reduced model)")
    for data, style, label, dx in ((sorted(t5.items()), "o-", "reduced 6-DOF model", -0.06),
                                   (vt5, "^-", "vehicle model, 950 rpm", 0.06)):
        xs = [x[p] + dx for p, _ in data]
        st = [e.m("gear_unloaded.rel_acceleration_ptp_m_s2") for _, e in data]
        mean = np.array([max(s.mean, floor) for s in st])
        err = np.array([[max(s.mean - s.ci_low, 0.0) for s in st], [max(s.ci_high - s.mean, 0.0) for s in st]])
        ax1.errorbar(xs, mean, yerr=err, fmt=style, capsize=3, label=label + " (mean, 95 % interval)")
    ax1.set_yscale("log")
    ax1.set_xticks(range(len(pct)), [f"{p} %" for p in pct])
    ax1.set_xlabel("drag coefficient c_4 of T_D4 (Table 5 row, % of baseline)")
    ax1.set_ylabel("unloaded (overdrive) pair: rel. acceleration p-p (m/s^2)")
    ax1.set_title("Table 5: T_D4 against unloaded-gear rattle")
    ax1.grid(True, which="both", alpha=0.3)
    ax1.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=2)
    if runup:
        rpm = [r[0] for r in runup]
        ax2.plot(rpm, [max(r[1], floor) for r in runup], "-", color="0.5", lw=1, label="run-up, per 4 engine cycles")
        hit = [r for r in runup if r[2] != "none"]
        ax2.plot([r[0] for r in hit], [r[1] for r in hit], "r.", ms=8, label="run-up window with impacts")
    for rpm_, e in sorted(steady.items()):
        s = e.m("gear_unloaded.rel_acceleration_ptp_m_s2")
        ax2.plot([rpm_], [max(s.mean, floor)], "bo", ms=8, label="steady point (ensemble mean)" if rpm_ == 850 else None)
    ax2.plot([950], [863], "k*", ms=13, label="vehicle, Table 2 (863 m/s^2; 850 rpm: 'No Rattle')")
    ax2.set_yscale("log")
    ax2.set_xlabel("engine speed (rpm)")
    ax2.set_ylabel("overdrive pair: rel. acceleration p-p (m/s^2)")
    ax2.set_title("Table 2: vehicle model, 3rd gear")
    ax2.grid(True, which="both", alpha=0.3)
    ax2.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=2)
    fig.tight_layout()
    name = "seed004_rattle.png"
    fig.savefig(work / name, dpi=110)
    plt.close(fig)
    return name, ("Left: 004 Table 5's unloaded-pair level against the T_D4 drag, with the reduced 6-DOF model and the "
                  "vehicle model (values below 0.1 m/s^2 drawn at 0.1). Right: the overdrive pair in the vehicle model "
                  "against engine speed" + (", the 3rd-gear run-up and the steady points" if runup else
                                            " (steady points only: --quick skips the run-up)") + ", with Table 2.")


# --- the page --------------------------------------------------------------------------------
def build(work: Path, quick: bool) -> SeedPage:
    s = QUICK if quick else FULL
    (work / "runs").mkdir()
    comparisons = _table3()
    t5_rows, t5 = _table5(work, s)
    comparisons += t5_rows
    comparisons += _drag_cases(work, s, t5[100])
    veh_rows, steady, _ = _vehicle(work, s)
    comparisons += _table4(work, s, t5[100], steady[950])
    comparisons += veh_rows
    runup_rows = None
    if s.runup:
        c, runup_rows = _runup(work)
        comparisons.append(c)
    vt5_rows, vt5 = _vehicle_table5(work, s)
    comparisons += vt5_rows
    figure = _figure(work, t5, vt5, steady, runup_rows)

    not_reproduced = (
        NotReproduced("Table 3 / text: the expanded 10-DOF model (2328, 6127, 6996, 8328 Hz and the values in "
                      "parentheses)", "the 10-DOF model (counter shaft split into its gears, reverse idler) is not "
                      "built; 004 uses it only to check the 6-DOF model"),
        NotReproduced("Table 2, unloaded 1st and 2nd gear columns (800 / 1300 and 900 / 2400 rad/s^2)",
                      "the vehicle model carries only the overdrive as unloaded gear (004's 6-DOF structure has one); "
                      "the 1st / 2nd variants exist for the reduced model only (Table 4 rows)"),
        NotReproduced("Table 2, absolute rad/s^2 values",
                      "their m/s^2 / rad/s^2 quotients (0.056, 0.094, 0.17 m) are no radius of these gears, so they "
                      "are compared only as 850 / 950 rpm ratios; the levels were measured with the 3rd, 6th and 9th "
                      "engine orders removed, the model's p-p is unfiltered"),
        NotReproduced("Benchmark transmission B (lower rattle severity)", "004 gives no data for it"),
        NotReproduced("Figures 4-8 (time histories of relative acceleration, displacement, clutch torque and mesh "
                      "forces)", "not redrawn; their printed numbers (floating between -0.0501 and 0.0143 mm, 910 / "
                      "245 / 425 m/s^2, the 1000 % clutch transition) are compared in the Table 4 / Table 5 rows"),
        NotReproduced("Table 4, 1st gear: relative displacement and impact-condition cells",
                      "lost in the text extraction; the condition is taken from the text ('does not produce any "
                      "impacts')"),
        NotReproduced("Temperature: +20 degC lowers the viscous drag by 50 %", "a remark with references, not a "
                      "computed result of 004; c_4 below 100 % is not run"),
        NotReproduced("Housing / radiated sound (source-path-receiver)", "004 leaves the paths out; so does this page "
                      "(the scenarios carry a synthetic housing FRF only)"),
    )
    n5, nc, n4, nv = s.t5_runs, s.case2_runs, s.table4_runs, s.vehicle_runs
    ens = "tools/ros_env.sh transmission-sim ensemble config/scenarios/"
    commands = (
        "tools/ros_env.sh python tools/fit_mt_rattle.py          # Table 3 fit and derived values",
        "tools/ros_env.sh python tools/table5_trend.py           # Table 5 clutch motion, one run per row",
        *(f"{ens}{sc}.yaml --runs {n5} --jobs 2 --out /tmp/p004/t5_{p}" for _, sc, p, *_ in TABLE5),
        f"{ens}mt_rattle_drag_case_2.yaml --runs {nc} --jobs 2 --out /tmp/p004/case2",
        *(f"{ens}mt_rattle_3rd_unloaded_{g}.yaml --runs {n4} --jobs 2 --out /tmp/p004/t4_{g}" for g in ("1st", "2nd")),
        *(f"{ens}mt_rattle_3rd_vehicle_{r}rpm.yaml --runs {nv} --jobs 2 --out /tmp/p004/v{r}" for r in (950, 850)),
        f"{ens}mt_rattle_3rd_vehicle_950rpm.yaml --runs 2 --jobs 2 --set {A_X_PATH}=79.2 --out /tmp/p004/v950_lo"
        "   # and 80.8; the same at 850 rpm",
        "tools/ros_env.sh transmission-sim sweep --study config/studies/seed004_vehicle_td4_drag.yaml --out /tmp/p004/td4v",
        "tools/ros_env.sh transmission-sim simulate config/scenarios/mt_runup_3rd_vehicle.yaml --out /tmp/p004/runup",
        "tools/ros_env.sh transmission-sim indices /tmp/p004/runup --order-track",
        "# --quick: --duration 1.5 on each ensemble, --duration 1.5 --ensemble 2 on the sweep; no A_x brackets, no run-up",
    )
    cpu_s = sum(json.loads(f.read_text()).get("cpu_time_s", 0.0)
                for f in (work / "runs").glob("*/points/*/timing.json"))
    n_runs = len(list((work / "runs").glob("*/points/*/result.json"))) + (1 if s.runup else 0)
    notes = (
        "004 gives the gearbox's structure, Table 3's modes, Table 4's unloaded-gear inertias and backlash and "
        "Table 5's clutch motion, but not most inertias and stiffnesses, the radii, the drag coefficients or the "
        "engine harmonics. tools/fit_mt_rattle.py fits the gearbox to Table 3 (calibrated rows) and sets the mean "
        "engine torque and its first harmonic on Table 5's baseline clutch motion; every other reduced-model row is "
        "predicted. The reduced model does not rattle at the baseline and its Table 5 trend is reversed: "
        "docs/seed_004_fit.md derives from 004's own Table 3 / Table 5 data that the clutch spring cannot lift the "
        "overdrive gear off its flank there, and that the drag-type T_D4 unloads the engaged gear (eq. 19).",
        "The vehicle model adds the driveline 004 names as missing; two values are calibrated on Table 2's 950 rpm "
        "row (drive-stage clutch stiffness and the firing torque's gas part, onto the overdrive's 863 m/s^2). Its "
        "850 rpm point, the run-up, the engaged / headset levels and its Table 5 rows are predictions. Near the onset "
        "its overdrive level is steep in the calibrated A_x (the braces in the Table 2 row).",
        "Intervals: 95 % interval of the ensemble mean (Student t) over members whose engine mean torque is "
        "multiplied by 1 + k 1e-9. Zero-width intervals mean the configuration is periodic, not chaotic (the "
        "vehicle points, the quiet reduced-model rows); drag case II is chaotic and needs the larger ensemble.",
        ("Run budget: " + ("--quick: 1.5 s runs (indices over the last 0.5 s), 2 members per configuration, no "
                           "calibration brackets, no run-up; the numbers are a smoke test, not the page's results."
                           if quick else
                           f"the scenarios' own 3 s runs (indices after 1 s); {n5} members per Table 5 row, {nc} for "
                           f"drag case II, {n4} for the Table 4 variants, {nv} per steady vehicle point, 2 per A_x "
                           "bracket, the study's 5 per vehicle Table 5 row, one 10 s run-up; run on 2 worker "
                           "processes.")
         + f" {n_runs} runs, {cpu_s:.0f} s of CPU in the ensemble members"
         + (" (the run-up not counted)" if s.runup else "") + "; the build's "
           "wall time above also depends on what else shares the machine's 2 cores."),
    )
    return SeedPage("004", "Dynamic Interactions Between Loaded and Unloaded Gear Pairs Under Rattle Conditions "
                    "(light-truck manual transmission)", tuple(comparisons), not_reproduced, commands,
                    (figure,), notes)
