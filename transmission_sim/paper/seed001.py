"""Seed 001 (8-speed power-split AT, D2 -> D3 power shift, DTE studies) beside the model.

Runs ``at8_d2_to_d3`` whole (001 Figure 6 speeds, the shift), then the two DTE studies on
``at8_d2_to_d3_dte`` in steady D2 (001 Figures 14-15): the G8 support stiffness and the G6/G10 tip
relief (config/studies/seed001_*.yaml, here run point by point through ``simulate``). 001 prints
no gear or support data (its Tables 2-3 lost their bodies), so the model's values are choices
(docs/seed_001_fit.md) and the comparison is of directions and proportions.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from transmission_sim.analysis import indices_from_bag
from transmission_sim.model import load_scenario
from transmission_sim.paper.core import Comparison, NotReproduced, SeedPage, relative_difference
from transmission_sim.sweep.plan import load_study
from transmission_sim.simulate import simulate

__all__ = ["build"]

ROOT = Path(__file__).resolve().parents[2]
SCENARIOS = ROOT / "config" / "scenarios"
STUDIES = ROOT / "config" / "studies"
RPM = 30.0 / math.pi


def _speeds_rpm(bag: Path, bodies: tuple[str, ...], times_s: tuple[float, ...]) -> dict[tuple[str, float], float]:
    """Speed (rpm) of each body at the end of the step nearest each time (``analysis.read_mesh_series``)."""
    from transmission_sim.analysis.series import read_mesh_series

    series = read_mesh_series(bag, skip_s=0.0)
    out: dict[tuple[str, float], float] = {}
    for t in times_s:
        k = int(np.argmin(np.abs(series.step_time_s - t)))
        for b in bodies:
            out[(b, t)] = float(series.speed_rad_s[k, series.body_names.index(b)]) * RPM
    return out


def _study_points(name: str, quick: bool) -> tuple[object, list[tuple[float, dict[str, object]]]]:
    """(study plan, [(axis value, overrides)]) of one single-axis study file."""
    plan = load_study(STUDIES / f"{name}.yaml")
    path = plan.axes[0].path
    overrides = [(float(p.overrides[path]), dict(p.overrides)) for p in plan.points()]
    if quick:
        overrides = [overrides[0], overrides[-1]]
    return plan, overrides


def _dte_runs(work: Path, study: str, mesh: str, quick: bool) -> list[tuple[float, object, Path]]:
    """(axis value, MeshIndices of ``mesh``, bag) per point of ``study`` (its scenario, duration, set)."""
    plan, points = _study_points(study, quick)
    out = []
    for i, (value, ovr) in enumerate(points):
        scn = load_scenario(plan.scenario, overrides=ovr)
        bag = work / "runs" / f"{study}_{i}"
        simulate(scn, bag, overrides=ovr)
        table = indices_from_bag(bag)
        out.append((value, next(m for m in table.meshes if m.name == mesh), bag))
    return out


def _dte_figure(runs: list[tuple[float, object, Path]], mesh: str, label: str, path: Path,
                window_s: tuple[float, float] = (0.55, 0.6)) -> None:
    """DTE of ``mesh`` (um) over ``window_s`` for the first and last point of a study."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from transmission_sim.analysis.odte import transmission_error_m
    from transmission_sim.analysis.series import read_mesh_series

    fig, ax = plt.subplots(figsize=(9, 3.6), layout="constrained")
    for value, _, bag in (runs[0], runs[-1]):
        series = read_mesh_series(bag, skip_s=0.0)
        t = series.mesh(mesh).time_s
        keep = (t >= window_s[0]) & (t <= window_s[1])
        ax.plot(t[keep] * 1e3, transmission_error_m(series, mesh)[keep] * 1e6, lw=0.9, label=f"{label} = {value:.3g}")
    ax.set_xlabel("time (ms)")
    ax.set_ylabel(f"DTE {mesh} (um)")
    ax.grid(alpha=0.3)
    ax.legend(loc="upper right")
    fig.savefig(path, dpi=110)
    plt.close(fig)


ENGINE_ORDERS = (2.0, 4.0)  # firing order of the 4-cylinder four-stroke and its first harmonic
MESH_HARMONICS = (1, 2, 3)


def dte_sources_um(bag: Path, mesh: str, pinion: str, teeth: int,
                   window_s: tuple[float, float]) -> tuple[float, float, float]:
    """(engine part, gear part, mesh frequency Hz) of the DTE fluctuation of ``mesh`` in ``window_s``, as RMS (um):
    the DTE's spectrum (mean removed, Hann window) summed over the bins within 5 % of the engine
    orders ``ENGINE_ORDERS`` (engine speed) and of the mesh harmonics ``MESH_HARMONICS`` (mesh
    frequency = ``teeth`` x pinion speed), both from the mean speeds in the window. 001 Figures 12-13
    say which source dominates the DTE of each pair in D2 and D3."""
    from transmission_sim.analysis.odte import transmission_error_m
    from transmission_sim.analysis.series import read_mesh_series

    series = read_mesh_series(bag, skip_s=0.0)
    t = series.mesh(mesh).time_s
    keep = (t >= window_s[0]) & (t < window_s[1])
    x = transmission_error_m(series, mesh)[keep]
    x = (x - x.mean()) * np.hanning(x.size)
    dt = float(t[1] - t[0])
    spec = np.abs(np.fft.rfft(x)) ** 2
    f = np.fft.rfftfreq(x.size, dt)
    steps = (series.step_time_s >= window_s[0]) & (series.step_time_s < window_s[1])
    rev_hz = series.speed_rad_s[steps].mean(axis=0) / (2 * np.pi)
    engine_hz = rev_hz[series.body_names.index("engine")]
    mesh_hz = teeth * rev_hz[series.body_names.index(pinion)]

    rms = float(np.std(x) / np.sqrt(np.mean(np.hanning(x.size) ** 2)))  # RMS of the fluctuation, window corrected

    def band(centres: list[float]) -> float:  # RMS of the fluctuation's share within 5 % of the centres
        sel = np.zeros(f.size, dtype=bool)
        for c in centres:
            sel |= np.abs(f - abs(c)) <= 0.05 * abs(c)
        return float(np.sqrt(spec[sel].sum() / spec.sum())) * rms

    gear = band([k * mesh_hz for k in MESH_HARMONICS]) if abs(mesh_hz) >= 5.0 else 0.0
    return band([o * engine_hz for o in ENGINE_ORDERS]) * 1e6, gear * 1e6, float(abs(mesh_hz))


def build(work: Path, quick: bool) -> SeedPage:
    (work / "runs").mkdir()
    comparisons: list[Comparison] = []

    # --- 001 Figure 6: the D2 -> D3 shift speeds -------------------------------------------------
    duration = 0.7 if quick else 1.6
    scn = load_scenario(SCENARIOS / "at8_d2_to_d3.yaml", overrides={"run.duration_s": duration})
    bag = work / "runs" / "at8_d2_to_d3"
    simulate(scn, bag)
    times = (0.6, duration)
    w = _speeds_rpm(bag, ("input", "output"), times)
    for body, t, paper, basis, note in (
        ("input", 0.6, 1520.0, "calibrated", "initial.speed_rpm 1430 chosen so that the car reaches it at the shift start"),
        ("output", 0.6, 650.0, "calibrated", "D2 ratio from tooth numbers chosen to give 1520 / 650 (Willis 2.3385)"),
        ("input", duration, 1190.0, "calibrated", "D3 ratio from tooth numbers chosen to give 1190 / 730 (Willis 1.6298)"),
        ("output", duration, 730.0, "calibrated", "the schedule's timing and the vehicle were tuned so that the run ends "
                                                  "at 001's speeds (docs/seed_001_fit.md, Result)"),
    ):
        if quick and t != 0.6:
            continue
        model = w[(body, t)]
        comparisons.append(Comparison(f"Figure 6, t = {t:g} s", f"{body} speed (rpm)", f"{paper:g}", f"{model:.1f}",
                                      relative_difference(model, paper), basis, note))  # type: ignore[arg-type]

    # --- 001 Figure 15: support stiffness --------------------------------------------------------
    sup = _dte_runs(work, "seed001_support_stiffness", "G5_G8", quick)
    soft, stiff = sup[0][1], sup[-1][1]
    _dte_figure(sup, "G5_G8", "G8 support k_s (N/m)", work / "dte_support.png")
    xb = soft.half_backlash_m
    mean_ratio = (soft.dte_mean_m - xb) / (stiff.dte_mean_m - xb)
    ptp_ratio = soft.dte_ptp_m / stiff.dte_ptp_m
    comparisons += [
        Comparison("Figure 15", "G5/G8 DTE, soft -> stiff support, elastic mean (um)", "7 -> 1 (factor 7)",
                   f"{(soft.dte_mean_m - xb) * 1e6:.2f} -> {(stiff.dte_mean_m - xb) * 1e6:.2f} (factor {mean_ratio:.1f})",
                   relative_difference(mean_ratio, 7.0), "calibrated",
                   f"k_s {sup[0][0]:.3g} -> {sup[-1][0]:.3g} N/m; the soft value is chosen so that the static TE is 7x "
                   "the rigid one (1 + k_m/k_s); mean DTE minus the half backlash, steady D2 0.3-0.6 s"),
        Comparison("Figure 15", "G5/G8 DTE, soft -> stiff support, peak-to-peak (um)", "7 -> 1 (factor 7)",
                   f"{soft.dte_ptp_m * 1e6:.2f} -> {stiff.dte_ptp_m * 1e6:.2f} (factor {ptp_ratio:.1f})",
                   relative_difference(ptp_ratio, 7.0), "predicted",
                   "nothing fitted on the fluctuation: it keeps the engine 2nd order and the contact-ratio stiffness"),
        Comparison("Figure 15", "direction: stiffer support lowers the DTE", "lower", 
                   "lower" if stiff.dte_ptp_m < soft.dte_ptp_m and stiff.dte_mean_m < soft.dte_mean_m else "not lower",
                   "same direction" if stiff.dte_ptp_m < soft.dte_ptp_m else "opposite", "predicted"),
    ]

    # --- 001 Figure 14: tip relief on G6/G10 -------------------------------------------------------
    rel = _dte_runs(work, "seed001_tip_relief", "G6_G10", quick)
    base, relieved = rel[0][1], rel[-1][1]
    _dte_figure(rel, "G6_G10", "tip relief C_a (m)", work / "dte_tip_relief.png")
    shift_um = (relieved.dte_mean_m - base.dte_mean_m) * 1e6
    width_change = relieved.dte_ptp_m / base.dte_ptp_m - 1.0
    comparisons += [
        Comparison("Figure 14", "G6/G10 DTE band moves with the profile modification (um)",
                   "(-2, -4) -> (0, 2): up by about 4", f"up by {shift_um:.2f} (C_a {rel[-1][0] * 1e6:g} um)",
                   "same direction" if shift_um > 0 else "opposite", "chosen",
                   "linear tip relief at both tips over 0.3 base pitches, contact ratio 1.6 (001's Table 2 values lost): "
                   "the amount is a choice, the direction and the unchanged width are predictions"),
        Comparison("Figure 14", "G6/G10 DTE amplitude (peak-to-peak)", "changes little",
                   f"{base.dte_ptp_m * 1e6:.2f} -> {relieved.dte_ptp_m * 1e6:.2f} um ({100 * width_change:+.1f} %)",
                   "same" if abs(width_change) < 0.1 else "differs", "predicted"),
    ]

    # --- 001 Figures 12-13: which source dominates each pair's DTE, in D2 and in D3 -----------------
    dte_bag = work / "runs" / "at8_d2_to_d3_dte"
    dte_duration = 0.7 if quick else 1.6
    simulate(load_scenario(SCENARIOS / "at8_d2_to_d3_dte.yaml", overrides={"run.duration_s": dte_duration}), dte_bag,
             overrides={"run.duration_s": dte_duration})
    windows = {"D2": (0.3, 0.6)} if quick else {"D2": (0.3, 0.6), "D3": (1.35, 1.6)}
    paper_says = {("G5_G8", "D2"): "engine", ("G6_G10", "D2"): "engine", ("G5_G8", "D3"): "engine",
                  ("G6_G10", "D3"): "gear"}  # 001: in D2 both from the engine; in D3 G6/G10 from the gear itself
    for (mesh, pinion, teeth) in (("G5_G8", "pinion_g5", 38), ("G6_G10", "pinion_g6", 30)):
        for gear, window in windows.items():
            engine_um, gear_um, mesh_hz = dte_sources_um(dte_bag, mesh, pinion, teeth, window)
            dominant = "engine" if engine_um > gear_um else "gear"
            expected = paper_says[(mesh, gear)]
            held = f"; {pinion} is held in {gear} (mesh frequency {mesh_hz:.2g} Hz): no mesh excitation" if mesh_hz < 5.0 else ""
            comparisons.append(Comparison(
                "Figure 12" if mesh == "G5_G8" else "Figure 13", f"{mesh} DTE in {gear}: dominant source",
                f"{expected} (001: " + ("engine speed fluctuation" if expected == "engine" else "the gear itself") + ")",
                f"{dominant} (engine orders {engine_um:.3f} um rms, mesh harmonics {gear_um:.3f} um rms)",
                "same" if dominant == expected else "differs", "predicted",
                f"at8_d2_to_d3_dte, {window[0]:g}-{window[1]:g} s: DTE spectrum within 5 % of engine orders 2, 4 and of "
                f"mesh harmonics 1-3 (paper.seed001.dte_sources_um){held}"))

    not_reproduced = (
        NotReproduced("Table 2 / Table 3 (profile modification and support stiffness values)",
                      "their bodies were lost in the text extraction (only captions remain): the values here are choices"),
        NotReproduced("Vehicle test: G5/G8 and P1 vibration -7.4 / -4.4 dB, noise -3 to 6 %",
                      "a measurement on the car; the model has no housing FRF or acoustics for the 8AT"),
        NotReproduced("Figure 7 (clutch torques through the shift, shape)",
                      "compared in docs/seed_001_fit.md (shift point 0.647 s, B1 breakaway 0.733 s) but not as a number 001 prints"),
    )
    commands = (
        "tools/ros_env.sh transmission-sim simulate config/scenarios/at8_d2_to_d3.yaml --out /tmp/at8",
        "tools/ros_env.sh transmission-sim simulate config/scenarios/at8_d2_to_d3_dte.yaml --out /tmp/at8_dte",
        "tools/ros_env.sh transmission-sim sweep --study config/studies/seed001_support_stiffness.yaml --out /tmp/seed001_support",
        "tools/ros_env.sh transmission-sim sweep --study config/studies/seed001_tip_relief.yaml --out /tmp/seed001_relief",
    )
    notes = ("001 gives no gear, shaft, bearing or clutch data; every model value is a choice satisfying its statements "
             "(docs/seed_001_fit.md). The speeds of Figure 6 are matched by construction (calibrated); the DTE "
             "comparisons are of direction and proportion.",)
    figures = (("dte_support.png", "001 Figure 15 analogue: G5/G8 dynamic transmission error in steady D2, soft and "
                                   "stiff G8 support (mesh deflection + support displacement)"),
               ("dte_tip_relief.png", "001 Figure 14 analogue: G6/G10 dynamic transmission error in steady D2 without and "
                                      "with tip relief: the band moves up, its width stays"))
    return SeedPage("001", "Vibration of an 8-speed automatic transmission during power shifting", tuple(comparisons),
                    not_reproduced, commands, figures, notes)
