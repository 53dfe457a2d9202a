"""Seed 003 (gear pair with clearance configurations NC / CI / CO, Liu et al. 2018) beside the model.

Runs 003's two studies on ``config/scenarios/gear_pair_{nc,ci,co}.yaml`` through
``transmission_sim.studies`` (``run_cases``): the load inertia ratio i_L = 1, 10, 50 at
T_D = 100 N m (003 Figures 5, 7-13) and the drive torque T_D = 100, 200, 300 N m at i_L = 10
(Figures 14-16), five operating points, each configuration swept in mesh frequency

- with continuation, up and down (each frequency starts from the previous one's state: the
  jumps and the overlap of the primary resonance), and
- from rest, up (each frequency an independent run from the undeformed state: the reading of
  003's Figure 4 under which the engaging clearance lowers the CI / CO response,
  docs/seed_003_fit.md).

The grids are shorter than 003's (100-6000 Hz every 25 Hz, 1e5 steps, 5e4 skipped) so that the
page builds in minutes on two cores; ``tools/gear_pair_sweep.py`` runs 003's grid. Every model
number below is computed from this build's sweeps. Nothing was fitted on these results
(docs/seed_003_fit.md): rows are ``predicted``, or ``chosen`` where the number depends on the size
of the engaging clearance, which 003 does not give.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

from transmission_sim.paper.core import Comparison, NotReproduced, SeedPage, figure_path, relative_difference
from transmission_sim.studies.gear_pair_study import (
    DRIVE_TORQUE_STUDY,
    LOAD_INERTIA_STUDY,
    PrimaryResonance,
    StudyCase,
    case_overrides,
    default_scenarios,
    linear_mesh_frequency_hz,
    primary_resonance,
    run_cases,
)
from transmission_sim.studies.gear_pair_sweep import CONFIGS, SweepResult, SweepSettings
from transmission_sim.studies.gear_pair_table import TABLE_1

__all__ = ["FULL", "QUICK", "build"]

ROOT = Path(__file__).resolve().parents[2]
SCENARIOS = ROOT / "config" / "scenarios"


@dataclass(frozen=True)
class Plan:
    """The two sweeps of the page: continuation (up and down) and from rest (up)."""

    continuation: SweepSettings
    rest: SweepSettings


FULL = Plan(
    continuation=SweepSettings(start_hz=500.0, step_hz=25.0, count=121, steps_per_frequency=50_000, skip_steps=25_000),
    rest=SweepSettings(start_hz=500.0, step_hz=50.0, count=61, steps_per_frequency=50_000, skip_steps=25_000,
                       start="rest"),  # fmt: skip
)
"""500-3500 Hz; continuation every 25 Hz, from rest every 50 Hz; 5e4 RK4 steps of 1e-6 s per
frequency, the last 2.5e4 acquired (003: 1e5 / 5e4; the jumps of NC at i_L = 10 are the same
with either)."""

QUICK = Plan(
    continuation=SweepSettings(start_hz=600.0, step_hz=100.0, count=25, steps_per_frequency=10_000, skip_steps=5_000),
    rest=SweepSettings(start_hz=600.0, step_hz=200.0, count=13, steps_per_frequency=10_000, skip_steps=5_000,
                       start="rest"),  # fmt: skip
)
"""600-3000 Hz every 100 Hz (from rest every 200 Hz), 1e4 steps (5e3 acquired): a smoke test of the page,
coarse numbers."""

BRANCH_RATIO = 1.5
"""A jump / a second branch: ODTE RMS differing by more than this factor."""

PAPER_JUMPS_HZ = (800.0, 1300.0, 2500.0)  # 003 Figure 5 text: "jumps appear around 800, 1300, and 2500 Hz"


def _settings_args(s: SweepSettings) -> str:
    out = f"--start-hz {s.start_hz:g} --step-hz {s.step_hz:g} --count {s.count} --steps {s.steps_per_frequency} " \
          f"--skip {s.skip_steps}"  # fmt: skip
    return out + (" --start rest --directions up" if s.start == "rest" else "")


def _hz(x: float) -> str:
    return f"{x:.0f}" if math.isfinite(x) else "-"


def _um(x_m: float) -> str:
    return f"{x_m * 1e6:.2f}"


def _rel_list(models: Sequence[float], papers: Sequence[float]) -> str:
    return " / ".join(relative_difference(m, p) for m, p in zip(models, papers))


def _direction(values: Sequence[float], tol: float, words: tuple[str, str] = ("falls", "rises")) -> str:
    """``about constant`` (all within ``tol``), else ``falls`` / ``rises`` (or ``words``) from first to last."""
    if not all(math.isfinite(v) for v in values):
        return "undefined"
    if max(values) - min(values) <= tol:
        return "about constant"
    return words[0] if values[-1] < values[0] else words[1]


def _verdict(model: str, paper: str, paper_text: str = "") -> str:
    return f"{model} (003: {paper_text or paper}): " + ("same" if model == paper else "differs")


_NARROW = ("narrows", "widens")


def _vs(a: float, b: float, tol: float = 0.05) -> str:
    """``below`` / ``above`` / ``equal`` of ``a`` against ``b`` (equal within ``tol``)."""
    if a < (1.0 - tol) * b:
        return "below"
    if a > (1.0 + tol) * b:
        return "above"
    return "equal"


def _jumps(result: SweepResult, config: str) -> list[tuple[str, float, float, float]]:
    """(direction, frequency before, frequency after, ODTE ratio) of every jump of both sweeps."""
    out = []
    for d in ("up", "down"):
        pts = result.run(config, d).points  # in sweep order
        for a, b in zip(pts, pts[1:]):
            r = b.odte_rms_m / a.odte_rms_m
            if r > BRANCH_RATIO or r < 1.0 / BRANCH_RATIO:
                out.append((d, a.frequency_hz, b.frequency_hz, r))
    return out


class _Log:
    """Progress lines on stderr and in runs/sweeps.log."""

    def __init__(self, path: Path) -> None:
        self.path = path

    def __call__(self, msg: str) -> None:
        print(f"[paper 003] {msg}", file=sys.stderr, flush=True)
        with open(self.path, "a", encoding="utf-8") as fh:
            fh.write(msg + "\n")


def _figure(path: Path, cases: Sequence[StudyCase], label: Callable[[StudyCase], str], cont: dict,
            rest: dict, fn: dict, title: str) -> None:  # fmt: skip
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 3, figsize=(14, 7.5), sharex=True, sharey="row")
    for j, c in enumerate(CONFIGS):
        top, bottom = axes[0, j], axes[1, j]
        for k, case in enumerate(cases):
            col = f"C{k}"
            for d, ls in (("up", "-"), ("down", "--")):
                pts = sorted(cont[case].run(c, d).points, key=lambda p: p.frequency_hz)
                top.plot([p.frequency_hz for p in pts], [p.odte_rms_m * 1e6 for p in pts], color=col, ls=ls, lw=1.0,
                         label=f"{label(case)} {d}")  # fmt: skip
            pts = sorted(rest[case].run(c, "up").points, key=lambda p: p.frequency_hz)
            bottom.plot([p.frequency_hz for p in pts], [p.odte_rms_m * 1e6 for p in pts], color=col, lw=1.0,
                        marker=".", ms=3, label=label(case))  # fmt: skip
            for ax in (top, bottom):
                ax.axvline(fn[case], color=col, lw=0.6, ls=":")
        top.set_title(f"{c.upper()}: continuation (solid up, dashed down)", loc="left", fontsize=10)
        bottom.set_title(f"{c.upper()}: each frequency from rest", loc="left", fontsize=10)
        bottom.set_xlabel("mesh frequency (Hz)")
        for ax in (top, bottom):
            ax.grid(alpha=0.3)
    axes[0, 0].set_ylabel("ODTE RMS (um)")
    axes[1, 0].set_ylabel("ODTE RMS (um)")
    axes[0, 0].legend(fontsize=7, loc="upper right", ncol=1)
    axes[1, 0].legend(fontsize=7, loc="upper right")
    fig.suptitle(title + " (dotted: linear mesh frequency of NC)", fontsize=11)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def build(work: Path, quick: bool) -> SeedPage:
    runs = work / "runs"
    runs.mkdir()
    log = _Log(runs / "sweeps.log")
    plan = QUICK if quick else FULL
    scenarios = default_scenarios(SCENARIOS)
    cases = tuple(dict.fromkeys(LOAD_INERTIA_STUDY + DRIVE_TORQUE_STUDY))
    c1, c10, c50 = LOAD_INERTIA_STUDY
    t100, t200, t300 = DRIVE_TORQUE_STUDY
    assert c10 == t100

    n_cont = len(cases) * len(CONFIGS) * 2
    log(f"continuation sweeps: {len(cases)} cases x {len(CONFIGS)} configurations x up/down = {n_cont} runs, "
        f"{plan.continuation.count} frequencies, {plan.continuation.steps_per_frequency} steps each")  # fmt: skip
    cont = run_cases(runs / "continuation", scenarios, cases, plan.continuation, ("up", "down"), 2, log,
                     "transmission-sim paper 003")  # fmt: skip
    log(f"from-rest sweeps: {len(cases) * len(CONFIGS)} runs, {plan.rest.count} frequencies")
    rest = run_cases(runs / "rest", scenarios, cases, plan.rest, ("up",), 2, log, "transmission-sim paper 003")

    fn = {k: linear_mesh_frequency_hz(scenarios["nc"], case_overrides("nc", k.load_inertia_ratio, k.drive_torque_nm))
          for k in cases}  # fmt: skip
    pr: dict[StudyCase, dict[str, PrimaryResonance]] = {
        k: {c: primary_resonance(cont[k], c, fn[k], BRANCH_RATIO) for c in CONFIGS} for k in cases
    }
    rpk = {k: {c: rest[k].run(c, "up").peak() for c in CONFIGS} for k in cases}  # from rest: largest ODTE
    # engaging clearance: at how many frequencies it switched (opened or closed), per case
    def _switching(c: str, k: StudyCase) -> tuple[int, int]:
        pts = [q for d in ("up", "down") for q in cont[k].run(c, d).points]
        return sum(q.clearance_events > 0 for q in pts), len(pts)

    sw = {(c, k): _switching(c, k) for c in ("ci", "co") for k in cases}
    opened = [q for k in cases for c in ("ci", "co") for d in ("up", "down") for q in cont[k].run(c, d).points
              if q.clearance_events > 0]  # fmt: skip
    per_period = max((q.clearance_events / (q.frequency_hz * (plan.continuation.steps_per_frequency * 1e-6))
                      for q in opened), default=0.0)  # fmt: skip
    rest_pts = [q for k in cases for c in ("ci", "co") for q in rest[k].run(c, "up").points]
    rest_open = sum(q.clearance_events > 0 for q in rest_pts)

    def _sw_text(c: str) -> str:
        if all(sw[(c, k)][0] == 0 for k in cases):
            return f"{c.upper()}: at none of the frequencies of any operating point"
        return f"{c.upper()}: at " + ", ".join(f"{sw[(c, k)][0]} of {sw[(c, k)][1]} ({k.label})" for k in cases)

    never = (f"the engaging clearance opened or closed ({_sw_text('ci')}; {_sw_text('co')}); "
             f"where it did, the teeth were separating at {sum(q.gap_fraction > 0 for q in opened)} of "
             f"{len(opened)} frequencies, up to {per_period:.1f} switches per mesh period; from rest it switched at "
             f"{rest_open} of {len(rest_pts)} frequencies")  # fmt: skip
    def _rest_departure(c: str, k: StudyCase) -> float:
        """Lowest frequency above f_n where the from-rest ODTE exceeds the up continuation's by BRANCH_RATIO."""
        up = {q.frequency_hz: q.odte_rms_m for q in cont[k].run(c, "up").points}
        for q in sorted(rest[k].run(c, "up").points, key=lambda q: q.frequency_hz):
            if q.frequency_hz > fn[k] and q.frequency_hz in up and q.odte_rms_m > BRANCH_RATIO * up[q.frequency_hz]:
                return q.frequency_hz
        return math.nan

    top_hz = plan.rest.frequencies_hz("up")[-1]
    departures = "; ".join(
        f"{c.upper()} " + ", ".join(
            f"{k.label} {_hz(_rest_departure(c, k)) if math.isfinite(_rest_departure(c, k)) else f'none to {top_hz:g}'}"
            for k in cases) for c in CONFIGS)  # fmt: skip
    all_cont = [q for k in cases for r in cont[k].runs for q in r.points]
    coast, n_cont_pts = sum(q.coast_fraction > 0 for q in all_cont), len(all_cont)
    cont_dev = max(abs(pr[k][c].peak_odte_rms_m / pr[k]["nc"].peak_odte_rms_m - 1.0) for k in cases
                   for c in ("ci", "co"))  # fmt: skip
    step = plan.continuation.step_hz
    ov_tol = max(100.0, 2 * step)  # 'about constant' for overlap widths (003 rounds them to 100 Hz)
    grid = (f"continuation {plan.continuation.start_hz:g}-{plan.continuation.frequencies_hz('up')[-1]:g} Hz every "
            f"{step:g} Hz, {plan.continuation.steps_per_frequency:.2g} steps ({plan.continuation.skip_steps:.2g} "
            f"skipped)")  # fmt: skip
    rgrid = (f"from rest {plan.rest.start_hz:g}-{plan.rest.frequencies_hz('up')[-1]:g} Hz every {plan.rest.step_hz:g} "
             f"Hz, {plan.rest.steps_per_frequency:.2g} steps")  # fmt: skip
    ov_def = (f"overlap = the band below the up sweep's jump where the down sweep is still on the upper branch "
              f"(ODTE > {BRANCH_RATIO:g} x the up sweep's), resolution {step:g} Hz; 'about constant' = within "
              f"{ov_tol:g} Hz")  # fmt: skip
    cmp: list[Comparison] = []

    # --- Table 1: linear mesh frequency; Figure 6 caption: the measured one -------------------------
    r_b, i_g = TABLE_1.base_radius_m, TABLE_1.gear_inertia_kg_m2
    f_hand = math.sqrt(TABLE_1.mean_stiffness_n_m * r_b**2 / i_g) / (2 * math.pi)  # m_e = (2 I)/2 / r_b^2
    f1 = fn[c1]
    cmp += [
        Comparison("Table 1 (derived)", "linear mesh frequency f_n, NC, i_L = 1 (Hz)",
                   f"{f_hand:.0f} (not printed: sqrt(k_0/m_e)/2pi with k_0 = 420e6 N/m, 2.8 kg discs of 75 mm pitch "
                   "radius, driver and load as the gears; 003: primary resonance at f_m ~ f_n)",
                   f"{f1:.1f}", relative_difference(f1, f_hand), "predicted",
                   "modal analysis of config/models/gear_pair_nc.yaml (teeth in contact, k_0); the gear inertia "
                   "m r_p^2 / 2 is a reading (003 prints the mass only)"),
        Comparison("Figure 6 caption (measured, ref. 9)", "natural frequency f_n, ICR = 1.77 (Hz)",
                   "2900 (Kahraman and Blankenship's test gears)", f"{f1:.1f}", relative_difference(f1, 2900.0),
                   "predicted", "003 says its Table 1 pair is that of the experiments; the model's f_n follows from "
                   "Table 1 and the solid-disc inertia reading"),
    ]

    # --- Figure 5: NC at i_L = 1 ----------------------------------------------------------------
    p = pr[c1]["nc"]
    jumps = _jumps(cont[c1], "nc")
    mids = [0.5 * (a + b) for _, a, b, _ in jumps]
    jump_text = "; ".join(f"{d} " + ", ".join(f"{a:.0f}->{b:.0f} (x{r:.1f})" for dd, a, b, r in jumps if dd == d)
                          for d in ("up", "down") if any(j[0] == d for j in jumps)) or "none"  # fmt: skip
    nearest = ", ".join(f"{pj:.0f}: {min(mids, key=lambda m: abs(m - pj)) - pj:+.0f} Hz" for pj in PAPER_JUMPS_HZ) \
        if mids else "no jumps"  # fmt: skip
    cmp += [
        Comparison("Figure 5 (NC, i_L = 1)", "overlap width of the primary resonance (Hz)", "about 900",
                   f"{p.overlap_hz:.0f} ({p.jump_down_hz:.0f}-{p.jump_up_hz:.0f} Hz)",
                   relative_difference(p.overlap_hz, 900.0), "predicted",
                   f"{grid}; {ov_def}. Damping outside the backlash function as 003 eq. 1-3 write it (contact-only "
                   "damping gives about 1600 Hz, docs/seed_003_fit.md); 003's full grid gives 875 Hz"),
        Comparison("Figure 5 (NC, i_L = 1)", "jump frequencies (Hz)", "around 800, 1300 and 2500",
                   jump_text, f"nearest model jump to {nearest}", "predicted",
                   f"changes of ODTE RMS by more than x{BRANCH_RATIO:g} between neighbouring frequencies of the up "
                   f"and down continuations ({grid}); 003 does not say in which sweep each of its jumps is"),
        Comparison("Figure 5 (NC, i_L = 1)", "primary resonance against f_n", "at f_m ~ f_n, bent to the left "
                   "(softening)", f"up-sweep jump at {p.jump_up_hz:.0f} Hz = {p.jump_up_hz / f1:.2f} f_n, upper branch "
                   f"down to {p.jump_down_hz:.0f} Hz; largest ODTE {_um(p.peak_odte_rms_m)} um RMS at "
                   f"{p.peak_frequency_hz:.0f} Hz", "same (softening)" if p.jump_up_hz < f1 else "differs",
                   "predicted", "the teeth separate over the resonance (single-sided impacts): a softening "
                   "nonlinearity bends the peak below f_n"),
    ]

    # --- Figures 7-8 and the abstract: CI and CO at i_L = 1 --------------------------------------
    pc, pi, po = (pr[c1][c] for c in CONFIGS)
    rc, ri, ro = (rpk[c1][c] for c in CONFIGS)
    cmp += [
        Comparison("Figures 7-8 (i_L = 1)", "CI against CO, largest ODTE RMS (um)", "little difference",
                   f"continuation CI {_um(pi.peak_odte_rms_m)} / CO {_um(po.peak_odte_rms_m)}; from rest CI "
                   f"{_um(ri.odte_rms_m)} at {ri.frequency_hz:.0f} Hz / CO {_um(ro.odte_rms_m)} at "
                   f"{ro.frequency_hz:.0f} Hz",
                   f"CI vs CO {relative_difference(pi.peak_odte_rms_m, po.peak_odte_rms_m)} (continuation), "
                   f"{relative_difference(ri.odte_rms_m, ro.odte_rms_m)} (from rest)", "predicted",
                   "at i_L = 1 CI and CO are mirror images (I_D = I_1 = I_2 = I_L, T_D = T_L), whatever the "
                   f"clearance size; {grid}; {rgrid}"),
        Comparison("Figures 7-8 (i_L = 1)", "CI / CO overlap width (Hz)", "about 500 (narrower than NC's 900)",
                   f"CI {pi.overlap_hz:.0f} / CO {po.overlap_hz:.0f} (NC {pc.overlap_hz:.0f})",
                   f"{relative_difference(pi.overlap_hz, 500.0)} / {relative_difference(po.overlap_hz, 500.0)}",
                   "predicted", f"under continuation {never}. Closed, the clearance (k_1 r^2 = 120 k_0 r^2) is a stiff "
                   "link and CI / CO follow NC's branches; in CI it carries the drive torque and could only open "
                   "if gear 1 outran the driver, which the drive-flank mesh force cannot do"),
        Comparison("Abstract, Figures 5, 7-8", "CI and CO resonance amplitude against NC, continuation (um RMS)",
                   "lower than NC", f"NC {_um(pc.peak_odte_rms_m)}, CI {_um(pi.peak_odte_rms_m)}, CO "
                   f"{_um(po.peak_odte_rms_m)}", f"CI {relative_difference(pi.peak_odte_rms_m, pc.peak_odte_rms_m)}, "
                   f"CO {relative_difference(po.peak_odte_rms_m, pc.peak_odte_rms_m)} (003: lower)", "predicted",
                   "largest ODTE RMS of the up and down continuations; see the row above for the clearance"),
        Comparison("Abstract, Figures 5, 7-8", "CI and CO resonance amplitude against NC, each frequency from rest "
                   "(um RMS)", "lower than NC", f"NC {_um(rc.odte_rms_m)} at {rc.frequency_hz:.0f} Hz, CI "
                   f"{_um(ri.odte_rms_m)} at {ri.frequency_hz:.0f} Hz, CO {_um(ro.odte_rms_m)} at "
                   f"{ro.frequency_hz:.0f} Hz", f"CI {relative_difference(ri.odte_rms_m, rc.odte_rms_m)}, CO "
                   f"{relative_difference(ro.odte_rms_m, rc.odte_rms_m)} (003: lower)", "chosen",
                   f"{rgrid}: the driver (load) strikes through the clearance in the start-up transient and the run "
                   "settles on the lower branch; depends on the clearance size 2 b_1 (not in 003; taken = the gear "
                   "backlash on the base radius)"),
    ]

    # --- Figure 9: NC against i_L ---------------------------------------------------------------
    nc = [pr[k]["nc"] for k in LOAD_INERTIA_STUDY]
    fns = [fn[k] for k in LOAD_INERTIA_STUDY]
    lin_note = "linear f_n (modal analysis of NC) " + " / ".join(f"{f:.0f}" for f in fns) + " Hz at i_L = 1 / 10 / 50"
    for k, paper_hz in ((c10, 1900.0), (c50, 1700.0)):
        q = pr[k]["nc"]
        cmp.append(Comparison(f"Figure 9 (NC, i_L = {k.load_inertia_ratio:g})", "primary resonance frequency (Hz)",
                              f"about {paper_hz:.0f}", f"{q.jump_up_hz:.0f} (up-sweep jump; linear f_n {fn[k]:.0f})",
                              relative_difference(q.jump_up_hz, paper_hz), "predicted",
                              "the frequency at which the up continuation jumps onto the resonance branch (the "
                              f"right edge of the bent peak); against the linear f_n: "
                              f"{relative_difference(fn[k], paper_hz)}; {grid}"))  # fmt: skip
    cmp += [
        Comparison("Figure 9 (NC, i_L = 10 / 50)", "overlap width (Hz)", "about 600 / 600",
                   f"{nc[1].overlap_hz:.0f} / {nc[2].overlap_hz:.0f}",
                   _rel_list([nc[1].overlap_hz, nc[2].overlap_hz], [600.0, 600.0]), "predicted", ov_def),
        Comparison("Figure 9 (NC), trend in i_L = 1 -> 10 -> 50", "primary resonance frequency and overlap (Hz)",
                   "resonance falls (~f_n -> 1900 -> 1700); overlap narrows (900 -> 600 -> 600)",
                   "jump " + " -> ".join(_hz(q.jump_up_hz) for q in nc) + "; overlap "
                   + " -> ".join(_hz(q.overlap_hz) for q in nc),
                   "resonance " + _verdict(_direction([q.jump_up_hz for q in nc], step), "falls") + "; overlap "
                   + _verdict(_direction([q.overlap_hz for q in nc], ov_tol, _NARROW), "narrows"),
                   "predicted", f"{lin_note}; the heavier load lowers the mesh mode's reduced inertia"),
    ]

    # --- Figures 10-11: CI and CO against i_L (continuation) -------------------------------------
    ci = [pr[k]["ci"] for k in LOAD_INERTIA_STUDY]
    co = [pr[k]["co"] for k in LOAD_INERTIA_STUDY]
    cmp += [
        Comparison("Figure 10 (CI), i_L = 1 -> 10 -> 50", "primary resonance frequency; overlap width (Hz)",
                   "resonance falls to about 1900 (10) and 1800 (50); overlap does not change very much",
                   "jump " + " -> ".join(_hz(q.jump_up_hz) for q in ci) + "; overlap "
                   + " -> ".join(_hz(q.overlap_hz) for q in ci),
                   f"{_rel_list([ci[1].jump_up_hz, ci[2].jump_up_hz], [1900.0, 1800.0])}; overlap "
                   + _verdict(_direction([q.overlap_hz for q in ci], ov_tol, _NARROW), "about constant"), "predicted",
                   f"{grid}"),
        Comparison("Figure 11 (CO), i_L = 1 -> 10 -> 50", "overlap width (Hz)", "changes with increasing load "
                   "inertia", " -> ".join(_hz(q.overlap_hz) for q in co) + " (jump "
                   + " -> ".join(_hz(q.jump_up_hz) for q in co) + ")",
                   _direction([q.overlap_hz for q in co], ov_tol, _NARROW) + " (003: changes): "
                   + ("differs" if _direction([q.overlap_hz for q in co], ov_tol) == "about constant" else "same"),
                   "predicted", f"{grid}; CO's overlap against NC's at i_L = 1 / 10 / 50: "
                   + " / ".join(f"{co[i].overlap_hz - nc[i].overlap_hz:+.0f}" for i in range(3))
                   + " Hz (the CO clearance opened and closed at i_L = "
                   + (", ".join(f"{k.load_inertia_ratio:g}" for k in LOAD_INERTIA_STUDY if sw[("co", k)][0]) or "none")
                   + ": note of 'Figures 7-8')"),
    ]

    # --- Figures 12-13: configurations compared at i_L = 10 and 50 (from rest) -----------------------
    for fig, k in (("Figure 12", c10), ("Figure 13", c50)):
        r, q = rpk[k], pr[k]
        order = sorted(CONFIGS, key=lambda c: -r[c].odte_rms_m)
        rest_txt = " / ".join(f"{_um(r[c].odte_rms_m)} at {r[c].frequency_hz:.0f} Hz" for c in CONFIGS)
        cont_txt = " / ".join(_um(q[c].peak_odte_rms_m) for c in CONFIGS)
        ci_co = relative_difference(r["ci"].odte_rms_m, r["co"].odte_rms_m)
        diff = (f"from rest: largest {order[0].upper()}, CI vs CO {ci_co} (CI "
                f"{_vs(r['ci'].odte_rms_m, r['co'].odte_rms_m)} CO); continuation: CI "
                f"{relative_difference(q['ci'].peak_odte_rms_m, q['nc'].peak_odte_rms_m)}, CO "
                f"{relative_difference(q['co'].peak_odte_rms_m, q['nc'].peak_odte_rms_m)} vs NC")  # fmt: skip
        cmp.append(Comparison(f"{fig} (i_L = {k.load_inertia_ratio:g})", "largest ODTE RMS, NC / CI / CO (um)",
                              "greater for CI (vibration greater with the clearance at the input shaft)",
                              f"from rest {rest_txt}; continuation {cont_txt}", diff, "chosen",
                              f"{rgrid}; from rest the result depends on the clearance size (not in 003); "
                              f"{grid}"))  # fmt: skip

    # --- Figure 14: NC against T_D at i_L = 10 --------------------------------------------------
    nt = [pr[k]["nc"] for k in DRIVE_TORQUE_STUDY]
    amp = [q.peak_odte_rms_m for q in nt]
    cmp += [
        Comparison("Figure 14 (NC, i_L = 10), T_D = 100 / 200 / 300 N m", "largest ODTE RMS (um)",
                   "resonance amplitudes clearly increase", " / ".join(_um(a) for a in amp) + " (x"
                   + " / x".join(f"{a / amp[0]:.2f}" for a in amp) + ")",
                   "same direction" if amp[0] < amp[1] < amp[2] else "differs", "predicted",
                   f"continuation; with b = 200 um far beyond the DTE swing the teeth only separate (back-flank "
                   f"contact in {coast} of {n_cont_pts} continuation points, all cases and configurations), and the "
                   "single-sided-impact equation is homogeneous in (DTE - b, T_D): the response scales with T_D"),
        Comparison("Figure 14 (NC, i_L = 10), T_D = 100 / 200 / 300 N m", "primary resonance frequency (Hz)",
                   "does not change much", " / ".join(_hz(q.jump_up_hz) for q in nt) + " (up-sweep jump)",
                   _verdict(_direction([q.jump_up_hz for q in nt], step), "about constant"),
                   "predicted", grid),
        Comparison("Figure 14 (NC, i_L = 10), T_D = 100 / 200 / 300 N m", "overlap width (Hz)",
                   "about 600 / 300 / 100 (narrows)", " / ".join(_hz(q.overlap_hz) for q in nt),
                   _rel_list([q.overlap_hz for q in nt], [600.0, 300.0, 100.0]) + "; overlap "
                   + _verdict(_direction([q.overlap_hz for q in nt], ov_tol, _NARROW), "narrows"), "predicted",
                   f"{ov_def}; scaling with T_D (row above) leaves the branches and jumps where they are"),
    ]

    # --- Figures 15-16 and their summary -----------------------------------------------------------
    ct = [pr[k]["ci"] for k in DRIVE_TORQUE_STUDY]
    ot = [pr[k]["co"] for k in DRIVE_TORQUE_STUDY]
    rest_gain = {c: rpk[t300][c].odte_rms_m / rpk[t100][c].odte_rms_m for c in CONFIGS}
    cont_gain = {c: pr[t300][c].peak_odte_rms_m / pr[t100][c].peak_odte_rms_m for c in CONFIGS}

    def _more(gain: dict[str, float]) -> str:
        if gain["ci"] > 1.05 * gain["nc"]:
            return "more pronounced: same"
        return ("as NC's" if gain["ci"] > gain["nc"] / 1.05 else "less than NC's") + ": differs"

    cmp += [
        Comparison("Figure 15 (CI, i_L = 10), T_D = 100 -> 300 N m", "growth of the largest ODTE RMS, CI against NC",
                   "more pronounced than in NC", f"from rest CI x{rest_gain['ci']:.2f}, NC x{rest_gain['nc']:.2f}; "
                   f"continuation CI x{cont_gain['ci']:.2f}, NC x{cont_gain['nc']:.2f}",
                   "from rest: " + _more(rest_gain) + "; continuation: " + _more(cont_gain), "chosen",
                   f"{rgrid} (depends on the clearance size, not in 003); {grid}"),
        Comparison("Figure 15 (CI, i_L = 10), T_D = 100 / 200 / 300 N m", "overlap width (Hz)",
                   "narrows, much less than NC's", " / ".join(_hz(q.overlap_hz) for q in ct),
                   _verdict(_direction([q.overlap_hz for q in ct], ov_tol, _NARROW), "narrows",
                            "narrows, less than NC"),
                   "predicted",
                   f"continuation, {ov_def}"),
        Comparison("Figure 16 (CO, i_L = 10), T_D = 100 / 200 / 300 N m", "primary resonance frequency (Hz)",
                   "about the same at 100 and 200, clearly higher at 300",
                   " / ".join(_hz(q.jump_up_hz) for q in ot) + " (up-sweep jump)",
                   "no rise at 300: differs" if not ot[2].jump_up_hz > ot[1].jump_up_hz + step
                   else "rises at 300: same",
                   "predicted", f"{grid}"),
    ]
    summ = [f"{k.drive_torque_nm:g} N m: " + " / ".join(_um(rpk[k][c].odte_rms_m) for c in CONFIGS)
            for k in DRIVE_TORQUE_STUDY]  # fmt: skip
    ci_gt_co = sum(_vs(rpk[k]["ci"].odte_rms_m, rpk[k]["co"].odte_rms_m) == "above" for k in DRIVE_TORQUE_STUDY)
    below = sum(_vs(rpk[k][c].odte_rms_m, rpk[k]["nc"].odte_rms_m) == "below" for k in DRIVE_TORQUE_STUDY
                for c in ("ci", "co"))  # fmt: skip
    ok = below == 6 and ci_gt_co == 3
    cmp.append(Comparison("Figures 14-16 (i_L = 10), summary", "largest ODTE RMS from rest, NC / CI / CO (um)",
                          "CI and CO below NC at every torque; CI above CO", "; ".join(summ),
                          f"CI, CO below NC in {below} of 6; CI above CO in {ci_gt_co} of 3: "
                          + ("same" if ok else "differs"), "chosen",
                          f"{rgrid}; 'below' / 'above' by more than 5 %; depends on the clearance size (not in 003). "
                          f"Under continuation CI and CO peaks are within {100 * cont_dev:.1f} % of NC's at every "
                          "operating point"))  # fmt: skip

    # --- figures -----------------------------------------------------------------------------------
    figures = []
    name = "seed003_load_inertia.png"
    _figure(figure_path(work, name), LOAD_INERTIA_STUDY, lambda k: f"i_L {k.load_inertia_ratio:g}", cont, rest, fn,
            "003 Figures 9-13: ODTE RMS against mesh frequency, i_L = 1 / 10 / 50, T_D = 100 N m")  # fmt: skip
    figures.append((name, "ODTE RMS against mesh frequency for i_L = 1, 10, 50 (T_D = 100 N m): NC, CI, CO under "
                          "continuation (top, up and down) and from rest (bottom), as 003 Figures 9-13"))  # fmt: skip
    name = "seed003_drive_torque.png"
    _figure(figure_path(work, name), DRIVE_TORQUE_STUDY, lambda k: f"T_D {k.drive_torque_nm:g}", cont, rest, fn,
            "003 Figures 14-16: ODTE RMS against mesh frequency, T_D = 100 / 200 / 300 N m, i_L = 10")  # fmt: skip
    figures.append((name, "ODTE RMS against mesh frequency for T_D = 100, 200, 300 N m (i_L = 10): NC, CI, CO "
                          "under continuation (top) and from rest (bottom), as 003 Figures 14-16"))  # fmt: skip

    not_reproduced = (
        NotReproduced("Chaos (Figures 5, 7-11, 14-16: NC chaotic within 3900-5600 Hz; CI / CO after 2900 Hz; after "
                      "about 2400 / 2000 Hz at i_L = 10 / 50; onset falling with T_D)",
                      "no Poincare sections, bifurcation maps or Lyapunov exponents are computed, and the page's "
                      f"grid stops at {top_hz:g} Hz. Above f_n the from-rest runs land, point to point, on responses "
                      f"well above the continuation's (> x{BRANCH_RATIO:g}) from (Hz): {departures} - where 003 sees "
                      "chaos after about 2400 Hz (NC, i_L = 10 / 50), but not shown to be chaotic. The full-range "
                      "from-rest run shows an irregular NC response at 4500-5300 Hz at i_L = 1 (docs/seed_003_fit.md)"),
        NotReproduced("'Fluctuations' of the CI / CO responses (abstract, Figures 12-16, conclusion)",
                      "003 defines no measure of fluctuation; the from-rest curves in the figures show the scatter "
                      "point to point, but no number is compared"),
        NotReproduced("Figure 6 (measured forced-response curves of three gear pairs, ref. 9)",
                      "a measurement of another paper with ICR 1.37 / 1.77 / 2.01; only its f_n of ICR 1.77 is "
                      "compared above"),
        NotReproduced("Figure 3 (k(t) at 2500 Hz)",
                      "no numbers in the text; the model's eq. 4 harmonics are checked against the rectangular "
                      "single/double-pair stiffness in tests/model/test_gear_pair.py"),
        NotReproduced("003's own grid (100-6000 Hz every 25 Hz, 1e5 steps, Figures 5, 7-16)",
                      "shortened here (notes); tools/gear_pair_sweep.py runs it (i_L = 1: overlap 875 Hz, "
                      "docs/seed_003_fit.md)"),
    )

    tool = "tools/ros_env.sh python tools/gear_pair_sweep.py"
    ca, ra = _settings_args(plan.continuation), _settings_args(plan.rest)
    commands = [f"{tool} --out /tmp/g003_{k.label} --load-inertia-ratio {k.load_inertia_ratio:g} --drive-torque "
                f"{k.drive_torque_nm:g} {ca}" for k in cases]  # fmt: skip
    commands += [f"{tool} --out /tmp/g003_{k.label}_rest --load-inertia-ratio {k.load_inertia_ratio:g} "
                 f"--drive-torque {k.drive_torque_nm:g} {ra}" for k in cases]  # fmt: skip
    commands += [f"{tool} --out /tmp/g003_full   # 003's grid at i_L = 1, T_D = 100 N m (about 1-2 min on 2 cores)",
                 "tools/ros_env.sh transmission-sim paper 003 --out /tmp/paper003"]  # fmt: skip

    notes = (
        f"Grids (shortened so that the page builds in minutes on 2 vCPUs): {grid}; {rgrid}. 003 sweeps "
        "100-6000 Hz every 25 Hz with 1e5 RK4 steps of 1e-6 s per frequency, 5e4 skipped. Halving the steps "
        "moved no jump of NC at i_L = 10 on the 25 Hz grid (checked once against 1e5 steps, not in this build); "
        "the page's range holds every primary resonance and its overlap, not the chaotic bands. Run outputs (CSV, "
        "JSON, PNG per operating point) are in runs/continuation/ and runs/rest/.",
        "003's Figure 4 runs 'the subroutine at each meshing frequency' without saying whether a frequency starts "
        f"from the previous one's state. Under continuation the largest ODTE of CI and CO is within "
        f"{100 * cont_dev:.1f} % of NC's at every i_L and T_D (note of 'Figures 7-8' for when the engaging "
        "clearance opens); started from rest, the start-up impacts through the "
        "clearance leave CI and CO on the lower branch, which is 003's finding at i_L = 1. Both readings are on "
        "the page; which one 003 used is not in its text (docs/seed_003_fit.md, issue 3).",
        "Primary resonance frequency here = where the up continuation jumps onto the resonance branch; the "
        "upper branch then grows towards lower frequencies to the down sweep's jump (softening). 003 does not "
        "say how it reads its 'primary resonant frequency' off the curves.",
        "Readings (transmission_sim/studies/gear_pair_table.py): backlash b = 200 um (Table 1 prints '200 mm'), "
        "gear inertia m r_p^2 / 2, engaging clearances 2 b_1 = 2 b_2 = the gear backlash on the base radius "
        "(not in 003), their damping by eq. 5. i_L changes the output body (NC, CI) or the load body (CO).",
    )
    return SeedPage("003", "Effect of clearance configuration on gear system dynamics (NC / CI / CO gear pair)",
                    tuple(cmp), not_reproduced, tuple(commands), tuple(figures), notes)
