"""Seed 000 (dry 7-speed DCT, clunk during gear shifts, 2nd idle-gear inertia) beside the model.

Runs the two shipped studies ``config/studies/seed000_idle_inertia_{upshift,downshift}.yaml``
(each the 2nd idle-gear inertia -7 / -3.5 / 0 / +3.5 / +7 % on ``dct_upshift_1_to_4`` /
``dct_downshift_4_to_1``, ``metrics: [clunk]``) through the sweep runner in this process, one
point after the other; the normal-production (NP) point of each is the shipped scenario itself,
and its bag gives the event, bearing-force and synchronizer results. ``dct_closed_loop`` runs once
for 000's open-loop remark. 000 prints no parameter values and no number for any result (Figures
21-24 are bar charts described in words), so the comparisons are of directions, orderings and
timings, and nothing was fitted on any of them (docs/seed_000_fit.md: "Everything numeric below is
a choice"; docs/seed_000_housing.md: the FRFs are synthetic, only the comparison between variants
means something).

``quick``: 1.6 s of each manoeuvre (the first cross-shift and the 2nd / 3rd engagements of the
upshift, the 4-3 shift and the 2nd engagement of the downshift) and three study points (-7 %, NP,
+7 %); the rows whose windows lie later are left out.
"""

from __future__ import annotations

import dataclasses
import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from transmission_sim.analysis.clunk import housing_series_from_bag, windows_from_events
from transmission_sim.analysis.shift_events import EventKind, ShiftEvent, shift_events_from_bag, sync_paths
from transmission_sim.bag import BagReader
from transmission_sim.model import load_scenario
from transmission_sim.model.elements import RoadLoad, Synchronizer
from transmission_sim.paper.core import Comparison, NotReproduced, PaperError, SeedPage, figure_path
from transmission_sim.simulate import simulate
from transmission_sim.sweep.plan import load_study
from transmission_sim.sweep.plots import clunk_windows
from transmission_sim.sweep.runner import run_sweep
from transmission_sim.sweep.values import spec_from_yaml

__all__ = ["build"]

ROOT = Path(__file__).resolve().parents[2]
SCENARIOS = ROOT / "config" / "scenarios"
STUDIES = ROOT / "config" / "studies"
UP, DOWN = "seed000_idle_inertia_upshift", "seed000_idle_inertia_downshift"
QUICK_S = 1.6
"""Quick runs: the first cross-shift of the upshift ends (K1 off) at 0.88 s, its 3rd engagement is at
1.47 s; the downshift's 2nd engagement at 1.24 s (docs/seed_000_fit.md)."""
CHANNEL = "p1_mag"
"""The clunk channel compared: |a| at the housing point p1 (the only point of the synthetic FRF set)."""
RPM = 30.0 / math.pi
SYNC_SLIP_RAD_S = 1.0
"""A gear counts as synchronized with its shaft below this slip (the shift-event finder's default)."""
PEAKS, PEAK_SEP_S = 10, 0.02
"""The largest housing-acceleration peaks examined, at least 20 ms apart (one per shock)."""
AVG_S = 0.02
"""Moving mean (s) of the bearing loads and clutch torques for their crossover (the released 1st
path rattles through its clearances during and after the torque phase)."""


# --- runs --------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Variant:
    pct: float              # inertia change against NP (%)
    value: float            # inertia (kg m^2)
    metrics: dict[str, Any]
    bag: Path


@dataclass(frozen=True)
class Study:
    name: str
    scenario: Path
    model: Any
    variants: tuple[Variant, ...]
    np: Variant
    duration_s: float

    def p2p(self, v: Variant, window: str) -> float | None:
        x = v.metrics.get(f"clunk.{window}.{CHANNEL}.peak_to_peak_m_s2")
        return float(x) if x is not None else None

    def change(self, v: Variant, window: str) -> float | None:
        """Relative change of the window's peak-to-peak against NP (None: window missing)."""
        a, b = self.p2p(v, window), self.p2p(self.np, window)
        return a / b - 1.0 if a is not None and b else None

    def windows(self) -> list[str]:
        """Gear-engagement and cross-shift window labels of the NP point, in time order."""
        return clunk_windows([{"metrics": self.np.metrics}], CHANNEL)

    def others(self) -> list[Variant]:
        return [v for v in self.variants if v is not self.np]


def _run_study(runs: Path, name: str, quick: bool) -> Study:
    """Run one shipped study (in this process, point by point) and collect its points."""
    plan = load_study(STUDIES / f"{name}.yaml")
    (axis,) = plan.axes
    scn = load_scenario(plan.scenario)
    body = axis.path.split(".")[2]  # model.bodies.<body>.inertia_kg_m2
    base = next(b.inertia_kg_m2 for b in scn.model.bodies if b.name == body)
    values = list(axis.spec.values)
    if not any(math.isclose(v, base, rel_tol=1e-9) for v in values):
        raise PaperError(f"{name}: no study point at the model's {body} inertia {base}")
    duration = float(plan.fixed.get("run.duration_s", scn.run.duration_s))
    if quick:
        values = [values[0], base, values[-1]]
        duration = min(duration, QUICK_S)
        plan = dataclasses.replace(plan, axes=(dataclasses.replace(axis, spec=spec_from_yaml(values, "quick")),),
                                   fixed={**plan.fixed, "run.duration_s": duration})
    outcome = run_sweep(plan, runs / plan.name, workers=0, progress=None)
    if outcome.failed or outcome.pending:
        raise PaperError(f"{name}: {outcome.failed} failed, {outcome.pending} pending points ({outcome.out})")
    doc = json.loads(outcome.results_json.read_text())
    variants = tuple(Variant(100.0 * (float(p["overrides"][axis.path]) / base - 1.0), float(p["overrides"][axis.path]),
                             p["metrics"], outcome.out / p["bag"]) for p in doc["points"])
    np_point = next(v for v in variants if math.isclose(v.value, base, rel_tol=1e-9))
    return Study(plan.name, Path(plan.scenario), scn.model, variants, np_point, duration)


def _state(bag: Path) -> dict[str, Any]:
    """Step-end time, body speeds and coupling torques of ``/driveline/state``."""
    with BagReader(bag) as reader:
        msgs = sorted((m for _, _, m in reader.messages(["/driveline/state"])), key=lambda m: m.step)
    return {"t": np.array([m.time_s for m in msgs]),
            "w": {n: np.array([m.speed_rad_s[j] for m in msgs]) for j, n in enumerate(msgs[0].body_names)},
            "T": {n: np.array([m.coupling_torque_nm[j] for m in msgs]) for j, n in enumerate(msgs[0].coupling_names)}}


def _bearing_radial(bag: Path, model: Any) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """Step start times and, per shaft, the sum over its bearings of the radial (x, y) force on the
    housing (N), step means of ``/driveline/bearing_forces``."""
    t, f = [], []
    with BagReader(bag) as reader:
        for _, _, m in reader.messages(["/driveline/bearing_forces"]):
            names = list(m.bearing_names)
            t.append(m.header.stamp.sec + m.header.stamp.nanosec * 1e-9)
            f.append(np.asarray(m.force_n).reshape(int(m.samples_per_step), len(names), 3).mean(axis=0))
    order = np.argsort(t)
    radial = np.hypot(np.array(f)[order, :, 0], np.array(f)[order, :, 1])
    per_shaft: dict[str, np.ndarray] = {}
    for b in model.geometry.bearings:
        per_shaft[b.shaft] = per_shaft.get(b.shaft, 0.0) + radial[:, names.index(b.name)]
    return np.asarray(t)[order], per_shaft


def _mean(x: np.ndarray, dt: float) -> np.ndarray:
    k = max(1, int(round(AVG_S / dt)))
    return np.convolve(x, np.ones(k) / k, mode="same")


def _first(events: list[ShiftEvent], kind: EventKind, element: str | None = None, after: float = -math.inf) -> ShiftEvent | None:
    return next((e for e in events if e.kind == kind and (element is None or e.element == element) and e.time_s >= after),
                None)


def _cross_shifts(events: list[ShiftEvent]) -> list[Any]:
    return [w for w in windows_from_events(events) if w.kind == "cross_shift"]


def _pct(p: float) -> str:
    return f"{p:+.3g} %"


def _chg(c: float) -> str:
    """A relative change as percent (one decimal below 1 %, so that a sign is never hidden in "-0 %")."""
    return f"{100.0 * c:+.1f} %" if abs(c) < 0.01 else f"{100.0 * c:+.0f} %"


def _sign(x: float) -> int:
    return 1 if x > 0 else (-1 if x < 0 else 0)


# --- rows --------------------------------------------------------------------------------------


def _direction_row(item: str, quantity: str, study: Study, window: str, expected: dict[float, int], paper: str,
                   note: str) -> Comparison | None:
    """Change of one window's peak-to-peak per variant against NP, judged against the paper's
    worse (+1) / better (-1) per inertia change (%)."""
    np_val = study.p2p(study.np, window)
    if np_val is None:
        return None
    parts, same, n, near = [], 0, 0, 0
    for v in sorted(study.others(), key=lambda v: v.pct):
        c = study.change(v, window)
        if c is None:
            parts.append(f"{_pct(v.pct)}: -")
            continue
        parts.append(f"{_pct(v.pct)}: {_chg(c)}")
        want = expected.get(round(v.pct, 1))
        if want is not None:
            n += 1
            same += _sign(c) == want
            near += abs(c) < 0.01
    if n == 0:
        return None
    return Comparison(item, quantity, paper, f"{'; '.join(parts)} (NP {np_val:.0f} m/s^2)",
                      f"{same} of {n} same direction" + (f" ({near} within 1 %)" if near else ""), "predicted", note)


def _figure(work: Path, up: Study, down: Study, expected: dict[str, dict[str, dict[float, int]]]) -> tuple[str, str]:
    """Change of the peak-to-peak |a| against NP per window and variant, both manoeuvres."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axs = plt.subplots(2, 1, figsize=(11, 7.5), dpi=100, layout="constrained")
    for ax, study, title in ((axs[0], up, "upshift 1-2-3-4 (000 Figure 21)"), (axs[1], down, "downshift 4-3-2-1 (000 Figure 22)")):
        wins = study.windows()
        others = sorted(study.others(), key=lambda v: v.pct)
        width = 0.8 / max(len(others), 1)
        x = np.arange(len(wins))
        for i, v in enumerate(others):
            vals = [study.change(v, w) for w in wins]
            ax.bar(x - 0.4 + (i + 0.5) * width, [100.0 * c if c is not None else 0.0 for c in vals], width,
                   label=f"{_pct(v.pct)}")
        labels = []
        for w in wins:
            exp = expected.get(study.name, {}).get(w)
            tag = ("\npaper: " + " ".join({1: "w", -1: "b"}[exp[round(v.pct, 1)]] if round(v.pct, 1) in exp else "."
                                          for v in others)) if exp else ""
            np_val = study.p2p(study.np, w)
            labels.append(w.replace(":", "\n", 1) + f"\nNP {np_val:.0f}" + tag)
        ax.set_xticks(x, labels, fontsize=7)
        ax.axhline(0.0, color="k", lw=0.8)
        ax.set_ylabel("peak-to-peak |a| at p1, change vs NP (%)")
        ax.set_title(f"{title}: 2nd idle-gear inertia, synthetic FRFs", fontsize=10)
        ax.grid(True, axis="y", alpha=0.3)
        ax.legend(title="2nd idle-gear inertia", fontsize=7, title_fontsize=7, ncol=4)
    name = "seed000_inertia_clunk.png"
    fig.savefig(figure_path(work, name))
    plt.close(fig)
    return (name, "Change of the peak-to-peak housing acceleration |a| at p1 against NP, per gear-engagement and "
                  "cross-shift window, for the four 2nd idle-gear inertia variants (bars). Under each window: the NP "
                  "value (m/s^2) and, where 000's text states it (Figures 21, 22, 24), the paper's direction per variant in bar order "
                  "(w = worse, b = better, . = not stated). Synthetic FRFs: only the changes compare.")


def build(work: Path, quick: bool) -> SeedPage:
    runs = work / "runs"
    runs.mkdir()
    up = _run_study(runs, UP, quick)
    down = _run_study(runs, DOWN, quick)
    model = up.model
    sync_of = {c.gear: c.name for c in model.couplings if isinstance(c, Synchronizer)}
    eng = {g: f"gear_engagement:{sync_of[f'gear{g}']}" for g in (1, 2, 3, 4)}
    ev_up = shift_events_from_bag(up.np.bag, up.model)
    ev_down = shift_events_from_bag(down.np.bag, down.model)
    comparisons: list[Comparison] = []
    w = "worse"
    b = "better"

    # --- 000 Figure 21: upshift, 2nd idle-gear inertia ------------------------------------------
    fig21_note = ("study seed000_idle_inertia_upshift (dct_upshift_1_to_4, synthetic FRFs): peak-to-peak of |a| at p1 in "
                  "the dog-engagement window [t - 0.01, t + 0.05] s of the gear's synchronizer, each variant against NP; "
                  "000's '(n-1)th to nth gearshift' read as the nth gear engagement (the synchronization peaks inside "
                  "the coloured gear-engaging phases, 000 Figure 23)")
    expected = {
        UP: {eng[2]: {-7.0: 1, -3.5: 1, 3.5: -1, 7.0: 1}, eng[3]: {-7.0: -1, -3.5: -1, 3.5: 1, 7.0: 1},
             eng[4]: {-7.0: -1, -3.5: -1, 3.5: -1, 7.0: -1}},
        DOWN: {eng[2]: {-7.0: 1, -3.5: 1, 3.5: -1}},
    }
    rows = [
        _direction_row("Figure 21, 2nd gear engagement (1st to 2nd upshift)",
                       "peak-to-peak |a|, change vs NP per inertia change (%)", up, eng[2], expected[UP][eng[2]],
                       f"-7 / -3.5 %: {w}, +3.5 %: {b}, +7 %: a little {w} (\"inertia reduction of the 2nd gear of both 7% "
                       "and 3.5% worsen the 1st to 2nd gearshift\"; \"an increase of inertia of 3.5% improve the 2nd and 4th "
                       "gear engagement\"; +7 %: \"a little worsening in the 1st to 2nd gearshift\")",
                       fig21_note + (f". The 2nd gear is preselected (dogs in at {e2.time_s:.3f} s) while 1st carries "
                                     "the engine torque" if (e2 := _first(ev_up, EventKind.GEAR_ENGAGEMENT, sync_of["gear2"]))
                                     else "")),
        _direction_row("Figure 21, 3rd gear engagement (2nd to 3rd upshift)",
                       "peak-to-peak |a|, change vs NP per inertia change (%)", up, eng[3], expected[UP][eng[3]],
                       f"-7 / -3.5 %: {b}, +3.5 / +7 %: {w} (\"improve the 2nd to 3rd and the 3rd to 4th gearshifts\"; "
                       "+3.5 %: \"worsen the 3rd one\"; +7 %: \"leads to a worsening of the 3rd gear engagement\")",
                       fig21_note + ". Here 3rd shares the upper shaft with 1st, not with 2nd (000: 2nd and 3rd on one "
                       "secondary shaft; docs/seed_000_fit.md), so 000's path from the 3rd engagement into the preselected "
                       "2nd synchronizer does not exist"),
        _direction_row("Figure 21, 4th gear engagement (3rd to 4th upshift)",
                       "peak-to-peak |a|, change vs NP per inertia change (%)", up, eng[4], expected[UP][eng[4]],
                       f"all four {b}: NP the worst (-7 / -3.5 %: \"improve ... the 3rd to 4th gearshifts\"; +3.5 %: "
                       "\"improve the 2nd and 4th gear engagement\"; +7 %: \"an improvement in the 4th gear engagement\"; "
                       "\"During the 4th gear engagement the NP condition is the worst\")", fig21_note),
    ]
    comparisons += [r for r in rows if r is not None]
    np_eng = [up.p2p(up.np, eng[g]) for g in (2, 3, 4)]
    if all(v is not None for v in np_eng):
        ranked = np_eng[0] > np_eng[1] > np_eng[2]
        comparisons.append(Comparison(
            "Figure 21 (text)", "NP peak-to-peak |a| of the 2nd, 3rd, 4th gear engagements (m/s^2)",
            "2nd the largest, 4th the smallest (\"The first gearshift is the more critical for the clunking noise\"; "
            "4th: \"the peak are smaller respect to the others gear engagements\")",
            " > ".join(f"{v:.0f}" for v in np_eng) if ranked else " / ".join(f"{v:.0f}" for v in np_eng),
            "same ranking" if ranked else "different ranking", "predicted",
            "NP point of the upshift study; absolute values depend on the synthetic FRFs, the ranking on the shocks"))

    # --- 000 Figure 22: downshift ------------------------------------------------------------------
    row = _direction_row(
        "Figure 22, 2nd gear engagement (downshift)", "peak-to-peak |a|, change vs NP per inertia change (%)", down,
        eng[2], expected[DOWN][eng[2]],
        f"-7 / -3.5 %: {w}, +3.5 %: {b} (\"with a worsening for inertia reduction and an improvement for an inertia "
        "increase of 3.5%\"; +7 % not stated)",
        "study seed000_idle_inertia_downshift (dct_downshift_4_to_1: power-on downshifts under braking), dog-engagement "
        "window of sync_2 (2nd preselected after the 4-3 shift"
        + (f", dogs in at {e2d.time_s:.3f} s)" if (e2d := _first(ev_down, EventKind.GEAR_ENGAGEMENT, sync_of["gear2"])) else ")"))
    if row is not None:
        comparisons.append(row)
    both = [(v, next((d for d in down.others() if round(d.pct, 1) == round(v.pct, 1)), None)) for v in up.others()]
    pairs = [(up.change(u, eng[2]), down.change(d, eng[2]), u.pct) for u, d in both if d is not None]
    pairs = [(a, c, p) for a, c, p in pairs if a is not None and c is not None]
    if pairs:
        agree = sum(_sign(a) == _sign(c) for a, c, _ in pairs)
        comparisons.append(Comparison(
            "Figure 22 (text)", "2nd gear engagement: direction of the change vs NP, upshift against downshift",
            "the same (\"Upshift and downshift results are consistent. The trend of the peak analysis of 2nd gear "
            "engagement is very similar between the upshift and downshift manoeuvres\")",
            "; ".join(f"{_pct(p)}: up {_chg(a)}, down {_chg(c)}" for a, c, p in sorted(pairs, key=lambda x: x[2])),
            f"{agree} of {len(pairs)} variants agree", "predicted",
            "the two rows above, side by side"))

    # --- 000 Figures 23-24: -7 % against NP (simulated bars) --------------------------------------
    lo = min(up.others(), key=lambda v: v.pct)
    cross_up = [x for x in up.windows() if x.startswith("cross_shift:")]
    checks = [(f"cross-shift {i + 1}-{i + 2}", x, -1) for i, x in enumerate(cross_up[:2])]
    checks += [("3rd engagement", eng[3], -1), ("2nd engagement", eng[2], 1)]
    got = [(label, up.change(lo, x), want) for label, x, want in checks]
    got = [(label, c, want) for label, c, want in got if c is not None]
    if round(lo.pct, 1) == -7.0 and got:
        comparisons.append(Comparison(
            "Figures 23-24 (simulated)", "-7 % 2nd idle-gear inertia against NP, upshift: change of peak-to-peak |a| (%)",
            "cross-shifts and 3rd engagement better, 2nd engagement worse (\"an inertia reduction leads to positive "
            "benefits for the cross-shift noise, and for the 3rd gear engagement noise, even if a worsening in the 2nd "
            "gear engagement happens\")",
            "; ".join(f"{label}: {_chg(c)}" for label, c, _ in got),
            f"{sum(_sign(c) == want for _, c, want in got)} of {len(got)} same direction", "predicted",
            "upshift study, -7 % point; 000's two cross-shift peaks of Figure 23 read as the 1-2 and 2-3 cross-shifts "
            "(window from the oncoming clutch start to the offgoing clutch end, + 0.05 s)"))

    # --- 000 "Experimental data analysis" (Figures 16-18) and Figure 19: the events ------------------
    kinds = [k for k in EventKind]
    count = lambda ev: ", ".join(f"{k.value} {sum(e.kind == k for e in ev)}" for k in kinds)  # noqa: E731
    n_up = sum(any(e.kind == k for e in ev_up) for k in kinds)
    n_down = sum(any(e.kind == k for e in ev_down) for k in kinds)
    comparisons.append(Comparison(
        "Experimental data analysis (Figures 16-18)", "kinds of gearshift event found in a run",
        "five: \"gear engagement; gear disengagement; oncoming clutch start of engagement during cross-shift; outgoing "
        "clutch end of engagement during cross-shift; zero-crossing of torque on an active (engaged) transmission path "
        "(kiss/touch point)\"",
        f"upshift {n_up} of 5 ({count(ev_up)}); downshift {n_down} of 5 ({count(ev_down)})",
        "same" if n_up == n_down == 5 else "differs", "predicted",
        "analysis.shift_events on the NP bags: clutch starts / ends and disengagements are events of the replayed "
        "commands; dog contacts (sync torque >= 2 N m after synchronization) and torque reversals of engaged paths "
        "(through +-2 N m) come from the dynamics"))

    for study, ev, label in ((up, ev_up, "upshift"), (down, ev_down, "downshift")):
        series = housing_series_from_bag(study.np.bag)
        idx = [j for j, c in enumerate(series.channel_names) if c.startswith(CHANNEL[:-3])]
        mag = np.sqrt((series.acceleration_m_s2[:, idx] ** 2).sum(axis=1))
        picked: list[int] = []
        for i in np.argsort(mag)[::-1]:
            if all(abs(series.time_s[i] - series.time_s[j]) >= PEAK_SEP_S for j in picked):
                picked.append(int(i))
            if len(picked) == PEAKS:
                break
        wins = windows_from_events(ev)
        inside = [i for i in picked if any(x.start_s <= series.time_s[i] <= x.end_s for x in wins)]
        outside = [f"{series.time_s[i]:.3f} s ({mag[i]:.0f} m/s^2)" for i in picked if i not in inside]
        grid = np.arange(0.0, study.duration_s, 1e-3)
        covered = np.zeros(grid.size, dtype=bool)
        for x in wins:
            covered |= (grid >= x.start_s) & (grid <= x.end_s)
        comparisons.append(Comparison(
            "Figure 19 (simulated acceleration)", f"{label}: of the {PEAKS} largest |a| peaks at p1, those inside an event window",
            "\"The peaks of acceleration reported in Figure 19 are clearly distinguishable and correlated to the "
            "torsional events happening in the gearbox during the gearshifts\"",
            f"{len(inside)} of {len(picked)} (the windows cover {100 * covered.mean():.0f} % of the run)"
            + (f"; outside: {', '.join(outside)}" if outside else ""),
            "same" if len(inside) == len(picked) else f"{len(picked) - len(inside)} outside", "predicted",
            f"NP bag of the {label} study: peaks at least {1e3 * PEAK_SEP_S:.0f} ms apart, windows of "
            "clunk.windows_from_events (events -0.01 / +0.05 s, cross-shifts whole). A peak outside any window is a "
            "shock that is none of 000's five events (e.g. the cone torque step when a sleeve reaches the blocker, or "
            "the start of a downshift inertia phase)"))

    st_up = _state(up.np.bag)
    start = _first(ev_up, EventKind.ONCOMING_CLUTCH_START)
    end = _first(ev_up, EventKind.OFFGOING_CLUTCH_END, after=start.time_s) if start else None
    if start is not None and end is not None:
        on, off = start.element, end.element
        zc = [e for e in ev_up if e.kind == EventKind.TORQUE_ZERO_CROSSING and start.time_s <= e.time_s <= end.time_s + 0.03]
        load = next((e for e in zc if e.detail.startswith("+") and e.detail.endswith(f"{on} closed")), None)
        unload = next((e for e in zc if e.detail.startswith("-") and off in e.detail), None)
        if load is not None and unload is not None:
            ordered = load.time_s < unload.time_s
            comparisons.append(Comparison(
                "Figure 18 (cross-shift 1st to 2nd)", "torque reversals of the two paths in the torque phase (s)",
                "first \"start of loading on the oncoming transmission path (even gear clutch and primary shaft)\", then "
                "\"end of loading on the offgoing transmission path (odd gear clutch and primary shaft)\"",
                f"{load.element} + at {load.time_s:.3f}, {unload.element} - at {unload.time_s:.3f} ({on} on "
                f"{start.time_s:.3f}, {off} off {end.time_s:.3f})",
                "same order" if ordered else "opposite order", "predicted",
                "zero crossings of the gear-mesh torques of the engaged paths (NP upshift bag); 000 shows them as steps "
                "of the synchronizer backlash indices"))

        # --- 000 Figure 15: bearing loads move from the upper to the lower secondary shaft
        shaft_of = {body: s.name for s in model.geometry.shafts for body in s.bodies}
        paths = {p.name: p for p in sync_paths(model)}
        # the gears of the shift: the last one engaged on the oncoming clutch's path before it starts, the
        # first one taken out of the offgoing clutch's path after it ends
        g_on = next(paths[e.element].gear for e in reversed(ev_up) if e.kind == EventKind.GEAR_ENGAGEMENT
                    and e.time_s < start.time_s and paths[e.element].clutch == on)
        out_off = next(e for e in ev_up if e.kind == EventKind.GEAR_DISENGAGEMENT and e.time_s > end.time_s
                       and paths[e.element].clutch == off)
        g_off, lock = paths[out_off.element].gear, out_off.time_s
        tb, radial = _bearing_radial(up.np.bag, model)
        dt = float(np.median(np.diff(tb)))
        s_off, s_on = shaft_of[g_off], shaft_of[g_on]
        a_off, a_on = _mean(radial[s_off], dt), _mean(radial[s_on], dt)
        span = (tb >= start.time_s) & (tb <= lock)
        led = span & (a_on > a_off)
        # the crossover: the last step in the span at which the offgoing shaft's bearings still carry more
        last_off = tb[np.nonzero(span & ~led)[0][-1]] if (span & ~led).any() else math.nan
        ts = st_up["t"]
        k_on, k_off = _mean(np.abs(st_up["T"][on]), dt), _mean(np.abs(st_up["T"][off]), dt)
        cross_k = ts[np.nonzero((ts >= start.time_s) & (k_on > k_off))[0]]
        t_k = float(cross_k[0]) if cross_k.size else math.nan
        pre = (tb >= start.time_s - 0.05) & (tb < start.time_s)
        post = (tb > end.time_s) & (tb <= lock)
        comparisons.append(Comparison(
            "Figure 15", f"radial bearing load, {s_off} ({g_off}) -> {s_on} ({g_on}) secondary shaft: "
            "crossover time (s)",
            "at the cross-shift (\"the intersection between the dotted red line and the dotted blue line corresponds to "
            "the time in which the cross-shift of the two clutches happens\"; forces \"firstly absorbed by the bearings "
            "mounted on the upper secondary shaft ... and then by the bearings on the lower secondary shaft\")",
            f"{last_off:.3f} (clutch torques {off} / {on} cross at {t_k:.3f}; torque phase {start.time_s:.3f}-"
            f"{end.time_s:.3f}); {s_off} / {s_on} mean load {radial[s_off][pre].mean():.0f} / {radial[s_on][pre].mean():.0f} N "
            f"before, {radial[s_off][post].mean():.0f} / {radial[s_on][post].mean():.0f} N after",
            f"{1e3 * (last_off - t_k):+.0f} ms from the clutch crossover", "predicted",
            f"/driveline/bearing_forces of the NP upshift (000 eq. 1-3 statics on rigid shafts, chosen geometry), sum of "
            f"|(x, y)| over each shaft's two bearings, {1e3 * AVG_S:.0f} ms moving mean; crossover = last step before "
            "the 1st gear is taken out at which the offgoing shaft still carries more"))

    # --- 000 Figure 14: speeds during synchronization (3rd gear, upshift) -------------------------
    dis = _first(ev_up, EventKind.GEAR_DISENGAGEMENT, sync_of["gear1"])
    e3 = _first(ev_up, EventKind.GEAR_ENGAGEMENT, sync_of["gear3"])
    if dis is not None and e3 is not None:
        ts = st_up["t"]
        shaft3 = next(c.shaft for c in model.couplings if isinstance(c, Synchronizer) and c.gear == "gear3")
        slip = st_up["w"]["gear3"] - st_up["w"][shaft3]
        cone = np.nonzero((ts > dis.time_s) & (ts < e3.command_time_s) & (np.abs(st_up["T"][sync_of["gear3"]]) > 1.0))[0]
        if cone.size:
            i0 = int(cone[0])
            i1 = int(np.searchsorted(ts, e3.command_time_s))
            g0, g1 = st_up["w"]["gear3"][i0] * RPM, st_up["w"]["gear3"][i1] * RPM
            seg = slip[i0:i1 + 1]
            synced = (np.abs(seg) <= SYNC_SLIP_RAD_S) | (np.sign(seg) != np.sign(seg[0]))
            t_sync = float(ts[i0 + int(np.argmax(synced))]) if synced.any() else math.nan
            ok = g1 < g0 and math.isfinite(t_sync)
            comparisons.append(Comparison(
                "Figure 14", "3rd idle gear during synchronization (upshift): speed (rpm) and slip to its shaft (rad/s), "
                "cone contact -> sleeve at the dogs",
                "\"the idle gear angular speed starts to decrease as per effect of the friction torque between the cones "
                "and progressively reaches the synchronizer hub speed\"",
                f"{g0:.0f} -> {g1:.0f} rpm, slip {slip[i0]:+.1f} -> {slip[i1]:+.2f} rad/s ({ts[i0]:.3f} -> {ts[i1]:.3f} s; "
                f"{shaft3} {st_up['w'][shaft3][i1] * RPM:.0f} rpm); synchronized at {t_sync:.3f} s",
                "same" if ok else "differs", "predicted",
                "NP upshift bag; cone contact = first step with |sync torque| > 1 N m after 1st is taken out; "
                f"synchronized = slip within {SYNC_SLIP_RAD_S:g} rad/s or through zero (after it the free path "
                "oscillates in its clearances by about that much). 000's "
                "figure is the 2nd gear; here the 2nd-gear path starts at rest (chosen initial state), so its idle gear "
                "speeds up instead, and the 3rd gear is the like case"))

    # --- 000 "Gearshift manoeuvres" (Figures 10-12) and the open-loop inputs -----------------------
    def shifts(ev: list[ShiftEvent]) -> str:
        return ", ".join(f"{x.element} {x.event_s:.2f} s" for x in _cross_shifts(ev))

    r_w = next(c.rolling_radius_m for c in model.couplings if isinstance(c, RoadLoad))
    v_up = st_up["w"]["vehicle"] * r_w
    st_down = _state(down.np.bag)
    v_down = st_down["w"]["vehicle"] * r_w
    scn_up, scn_down = load_scenario(up.scenario), load_scenario(down.scenario)
    sched = {n: s.tcu.schedule for n, s in (("up", scn_up), ("down", scn_down))}
    col = lambda s, c: s.values[:, list(s.columns).index(c)]  # noqa: E731
    te = max(float(col(s, "engine_torque_request_nm").max()) for s in sched.values())
    pedal = {float(x) for s in sched.values() for x in col(s, "throttle")}
    held: dict[float, float] = {}  # brake level (bar) -> time held (s); the schedule rows are change points
    sd = sched["down"]
    for x, d in zip(col(sd, "brake_pressure_pa"), np.diff(np.append(sd.time_s, down.duration_s))):
        held[round(float(x) / 1e5, 1)] = held.get(round(float(x) / 1e5, 1), 0.0) + float(d)
    brake = sorted(x for x, d in held.items() if x > 0 and d >= 0.1)
    comparisons.append(Comparison(
        "Gearshift manoeuvres (Figures 10-12)", "manoeuvres: cross-shifts (offgoing -> oncoming clutch, start), vehicle speed",
        "\"a series of gearshifts in up-shift (from 1st to 4th gear) and in down-shift (from 4th to 1st) for different "
        "levels of brake pressure and with a GPP (Gas Pedal Position) of 20%\"",
        f"up: cross-shifts {shifts(ev_up)}, vehicle {v_up[0]:.1f} -> {v_up[-1]:.1f} m/s; down: cross-shifts "
        f"{shifts(ev_down)}, vehicle {v_down[0]:.1f} -> {v_down[-1]:.1f} m/s; throttle {', '.join(f'{p:g}' for p in sorted(pedal))}, engine torque up to {te:.0f} N m, "
        f"downshift brake {', '.join(str(x) for x in brake)} bar",
        "-", "chosen",
        "000's recorded TCU variables are not available: the logs are generated by tools/seed000_dct_schedules.py "
        "(closed-loop TCU on a rigid plant, shift at 1700 / 1300 rpm) and replayed open loop, as 000 replays its "
        "recording"))

    cl_overrides = {"run.duration_s": QUICK_S} if quick else {}
    scn_cl = load_scenario(SCENARIOS / "dct_closed_loop.yaml", overrides=cl_overrides)
    bag_cl = runs / "dct_closed_loop"
    summary = simulate(scn_cl, bag_cl, overrides=cl_overrides)
    if summary.interrupted:
        raise PaperError("dct_closed_loop: interrupted")
    ev_cl = shift_events_from_bag(bag_cl, scn_cl.model)
    cs_cl, cs_up = _cross_shifts(ev_cl), _cross_shifts(ev_up)
    n = min(len(cs_cl), len(cs_up))
    if n:
        dts = [1e3 * (a.event_s - c.event_s) for a, c in zip(cs_up[:n], cs_cl[:n])]
        comparisons.append(Comparison(
            "Gearshift manoeuvres (open-loop inputs)", "cross-shift starts, replayed log against closed-loop TCU (s)",
            "\"in the Amesim model the inputs are applied in open-loop due to the lack of the control logic. Therefore, "
            "the input signals to the transmission is not correlated to the actual working status of the system\"",
            "; ".join(f"{c.element} {a.event_s:.3f} vs {c.event_s:.3f}" for a, c in zip(cs_up[:n], cs_cl[:n])),
            f"replay {min(dts):+.0f} .. {max(dts):+.0f} ms from closed loop", "chosen",
            "dct_closed_loop: the example controller (same rules as the planner of the logs) on the detailed model's "
            "measured speeds; the open-loop replay of the shipped log stays this close to it here"))

    # --- not reproduced -------------------------------------------------------------------------
    replay = scn_up.tcu.replay
    not_reproduced = [
        NotReproduced("Figures 7-9 (FEM inertances; E, F dominate below 1500 Hz in X, G, H above)",
                      "000's FEM FRFs are not published; config/frf/synthetic_dct_housing.yaml is invented (SYNTHETIC), "
                      "so no statement about the housing's own dynamics can be compared"),
        NotReproduced("Absolute housing accelerations (Figures 17, 19, 23; the bars of 21, 22, 24)",
                      "the FRFs are synthetic, so the m/s^2 values mean nothing; only changes between variants and "
                      "orderings are compared above (000 itself: \"valid for comparative analysis\")"),
        NotReproduced("Figure 24 (experimental bars) and Figure 17 (measured acceleration)",
                      "measurements on the car; no recording exists here. The simulated half of Figure 24 is compared "
                      "above; \"the improvement over NP is more pronounced in the experimental data\" cannot be"),
        NotReproduced("Figures 10-12 (recorded engine / clutch torques, gear, vehicle speed matched after tuning)",
                      "the TCU recording is not available: the logs are generated, so there is no measured vehicle speed "
                      "to match, and 000's load correlation (additional road slope) and brake-gain estimate have "
                      "nothing to tune against (road grade and brake gains are choices, docs/seed_000_fit.md)"),
        NotReproduced("Input corrections (engine torque delayed tau = 0.2 s, clutch torques + 2 N m, engine torque zeroed "
                      "with both clutches open)",
                      "corrections of a recorded log; the replay options exist (tcu replay engine_torque_delay_s, "
                      "kiss_point_offset_nm, zero_torque_when_open) but the shipped scenarios use "
                      f"{replay.engine_torque_delay_s:g} s, {replay.kiss_point_offset_nm:g} N m, "
                      f"{replay.zero_torque_when_open}: the generated log needs none"),
        NotReproduced("Figure 13 (axial positions of sleeve, rings and plunger; pre-sync, sync, free fly, double bump, "
                      "lock-up)",
                      "the synchronizer here has no plunger or ring degrees of freedom (000: 9 DOF): the sleeve follows the "
                      "commanded fork position and the phases are set by the schedule; only the dog contact after "
                      "synchronization (the events above) is dynamic"),
        NotReproduced("Case study text: lower idle-gear inertia -> higher-velocity dog impacts",
                      "the dog contact lasts less than one 1 ms state sample, so the impact speed and torque are not "
                      "resolved in /driveline/state; the consequence (housing peaks) is compared in Figures 21-22"),
    ]
    if down.p2p(down.np, eng[3]) is None:
        not_reproduced.append(NotReproduced(
            "Figure 22, 3rd gear engagement (\"the NP configuration is the optimal one in both manoeuvres, with a very "
            "light worsening for +-3.5% inertia modification\")",
            "the shipped downshift starts in 4th with 3rd already preselected (sync_3 engaged at t = 0), so it has no "
            "3rd-gear engagement window. For the upshift 000's own text differs (-7 / -3.5 % \"improve the 2nd to 3rd\"); "
            "that reading is compared in the Figure 21 row"))
    if quick:
        not_reproduced.append(NotReproduced(
            "(--quick) later shifts, the +-3.5 % points",
            f"quick runs stop at {QUICK_S:g} s and use three inertia points; run without --quick for every row"))

    commands = (
        "tools/ros_env.sh transmission-sim sweep --study config/studies/seed000_idle_inertia_upshift.yaml "
        "--study config/studies/seed000_idle_inertia_downshift.yaml --out /tmp/seed000_inertia --workers 1",
        "tools/ros_env.sh transmission-sim simulate config/scenarios/dct_upshift_1_to_4.yaml --out /tmp/up",
        "tools/ros_env.sh transmission-sim simulate config/scenarios/dct_downshift_4_to_1.yaml --out /tmp/down",
        "tools/ros_env.sh transmission-sim simulate config/scenarios/dct_closed_loop.yaml --out /tmp/closed",
        "tools/ros_env.sh transmission-sim indices /tmp/up --shift-events --clunk",
    )
    notes = (
        "000 gives the architecture but no parameter value, no recording and no printed number for its results: every "
        "model value is a choice (docs/seed_000_fit.md, docs/seed_000_housing.md), nothing was calibrated on a 000 "
        "result, and the comparisons are of directions, orderings and timings. The housing FRFs are synthetic.",
        "The inertia changes are one deterministic run per variant. The engagement peaks depend on where the sleeve "
        "dog lands in its clearance (docs/seed_000_fit.md, open points), so a change of a few per cent of one idle "
        "gear's inertia can move them either way, not only by the mobility mechanism 000 describes; read the "
        "direction counts with that in mind. The sweep's ensemble option cannot test this here: it perturbs "
        "engine.mean_torque_nm, which these scenarios leave at 0 (the TCU log sets the engine torque).",
    )
    fig_expected = {k: dict(v) for k, v in expected.items()}
    for x in cross_up[:2]:  # Figure 24: -7 % better at the cross-shifts
        fig_expected[UP][x] = {round(lo.pct, 1): -1}
    figures = (_figure(work, up, down, fig_expected),)
    return SeedPage("000", "Dual Clutch Transmission vibrations during gear shift: clunking noise assessment "
                    "(Galvagno et al., SAE 2019-01-1553)", tuple(comparisons), tuple(not_reproduced), commands,
                    figures, notes)
