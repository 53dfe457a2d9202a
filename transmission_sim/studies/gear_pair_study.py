"""Seed 003 study front end: sweep the chosen configurations and write CSV, JSON and PNG.

One call for ``tools/gear_pair_sweep.py`` and a ``transmission-sim`` subcommand alike::

    result, paths = run_study(out_dir, scenarios, settings, directions, workers, load_inertia_ratio, log)

The linear mesh frequency (modal analysis of the NC model at the same load inertia ratio, mean
stiffness k_0, teeth in contact) is stored in the JSON ``extra`` and marked on the plot.

003's two studies (Figures 9-13: load inertia ratio i_L = 1, 10, 50 at T_D = 100 N m; Figures
14-16: T_D = 100, 200, 300 N m at i_L = 10) are lists of :class:`StudyCase`
(:data:`LOAD_INERTIA_STUDY`, :data:`DRIVE_TORQUE_STUDY`); :func:`run_cases` sweeps every case and
configuration in one process pool and writes one ``run_study``-style directory per case, and
:func:`primary_resonance` reads the jumps and the overlap width of the primary resonance off an
up and a down continuation.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from transmission_sim.model import load_scenario, modal_analysis
from transmission_sim.studies.gear_pair_output import check_outputs, write_results
from transmission_sim.studies.gear_pair_sweep import (
    CONFIGS,
    DIRECTIONS,
    DirectionResult,
    SweepPoint,
    SweepResult,
    SweepSettings,
    drive_torque_overrides,
    load_inertia_overrides,
    run_gear_pair_sweep,
)

__all__ = [
    "DRIVE_TORQUE_STUDY",
    "LOAD_INERTIA_STUDY",
    "QUICK",
    "PrimaryResonance",
    "StudyCase",
    "case_overrides",
    "default_scenarios",
    "linear_mesh_frequency_hz",
    "primary_resonance",
    "run_cases",
    "run_study",
]

QUICK = SweepSettings(start_hz=100.0, step_hz=100.0, count=60, steps_per_frequency=20_000, skip_steps=10_000)
"""Smoke-test grid: 60 frequencies 100 Hz apart over the same range, 2e4 steps (1e4 skipped)."""


def default_scenarios(scenario_dir: str | Path) -> dict[str, Path]:
    """``{"nc": DIR/gear_pair_nc.yaml, "ci": ..., "co": ...}``."""
    return {c: Path(scenario_dir) / f"gear_pair_{c}.yaml" for c in CONFIGS}


def linear_mesh_frequency_hz(nc_scenario: str | Path, overrides: Mapping[str, Any] | None = None) -> float:
    """Lowest non-zero natural frequency of the scenario's model (Hz), teeth in contact."""
    return float(modal_analysis(load_scenario(nc_scenario, overrides).model).frequencies_hz[0])


@dataclass(frozen=True)
class StudyCase:
    """One operating point of 003's studies: load inertia ratio i_L = I_L / I_D and drive torque T_D
    (with the balancing T_L = T_D, :func:`drive_torque_overrides`)."""

    load_inertia_ratio: float = 1.0
    drive_torque_nm: float = 100.0

    @property
    def label(self) -> str:
        """Directory name, e.g. ``iL10_T100``."""
        return f"iL{self.load_inertia_ratio:g}_T{self.drive_torque_nm:g}"


LOAD_INERTIA_STUDY: tuple[StudyCase, ...] = tuple(StudyCase(r, 100.0) for r in (1.0, 10.0, 50.0))
"""003 Figures 9-13: i_L = 1, 10, 50 at T_D = 100 N m."""

DRIVE_TORQUE_STUDY: tuple[StudyCase, ...] = tuple(StudyCase(10.0, t) for t in (100.0, 200.0, 300.0))
"""003 Figures 14-16: T_D = 100, 200, 300 N m at i_L = 10."""


def case_overrides(
    config: str, load_inertia_ratio: float = 1.0, drive_torque_nm: float | None = None
) -> dict[str, Any]:
    """Scenario overrides of configuration ``config`` at i_L (if not 1) and T_D (if given)."""
    out: dict[str, Any] = {}
    if load_inertia_ratio != 1.0:
        out.update(load_inertia_overrides(config, load_inertia_ratio))
    if drive_torque_nm is not None:
        out.update(drive_torque_overrides(drive_torque_nm))
    return out


def run_study(
    out_dir: str | Path,
    scenarios: Mapping[str, str | Path],
    settings: SweepSettings | None = None,
    directions: Sequence[str] = DIRECTIONS,
    workers: int | None = 2,
    load_inertia_ratio: float = 1.0,
    drive_torque_nm: float | None = None,
    log: Callable[[str], None] | None = None,
    command: str = "",
) -> tuple[SweepResult, tuple[Path, ...]]:
    """Sweep ``scenarios`` (configuration key -> scenario file) and write the three files.

    Args:
        out_dir: output directory (created; existing output files are never replaced).
        scenarios: keys among ``nc``, ``ci``, ``co`` (the key picks the load-inertia overrides).
        settings: frequency grid (default 003's; :data:`QUICK` for a smoke test).
        directions: ``up`` and/or ``down``.
        workers: processes.
        load_inertia_ratio: i_L = I_L / I_D (003: 1, 10, 50).
        drive_torque_nm: T_D with the balancing T_L (003: 100, 200, 300 N m); None: the scenarios'.
        log: progress lines (e.g. ``print``).
        command: the command line, stored in the JSON.

    Raises:
        StudyError, ModelError: bad settings, scenarios or an existing output file.
    """
    settings = settings or SweepSettings()
    check_outputs(Path(out_dir))  # before the sweep, not after it
    say = log or (lambda _msg: None)
    overrides = {c: case_overrides(c, load_inertia_ratio, drive_torque_nm) for c in scenarios}
    extra: dict[str, Any] = {"load_inertia_ratio": load_inertia_ratio, "drive_torque_nm": drive_torque_nm,
                             "command": command}  # fmt: skip
    if "nc" in scenarios:
        extra["linear_mesh_frequency_hz"] = linear_mesh_frequency_hz(scenarios["nc"], overrides.get("nc"))
        say(f"linear mesh frequency (NC modal analysis, k_0): {extra['linear_mesh_frequency_hz']:.1f} Hz")
    f = settings.frequencies_hz("up")
    say(f"{settings.count} frequencies {f[0]:g}-{f[-1]:g} Hz, {settings.steps_per_frequency} steps each; "
        f"{len(scenarios)} x {len(directions)} continuations on {workers} workers")  # fmt: skip
    t0 = time.monotonic()

    def progress(r: DirectionResult) -> None:
        p = r.peak()
        say(f"{r.config} {r.direction:4s} done in {r.wall_time_s:6.1f} s (t+{time.monotonic() - t0:5.1f} s): "
            f"peak {p.odte_rms_m * 1e6:7.2f} um RMS at {p.frequency_hz:6.0f} Hz")  # fmt: skip

    result = run_gear_pair_sweep(scenarios, settings, directions, workers, overrides, progress)
    say(f"{result.substeps:.3g} substeps in {result.wall_time_s:.1f} s on {result.workers} workers "
        f"(CPU {result.cpu_time_s:.1f} s)")  # fmt: skip
    paths = write_results(result, Path(out_dir), extra)
    for p in paths:
        say(f"wrote {p}")
    return result, paths


def _relabel(run: DirectionResult, config: str) -> DirectionResult:
    points = tuple(dataclasses.replace(p, config=config) for p in run.points)
    return dataclasses.replace(run, config=config, points=points)


def run_cases(
    out_dir: str | Path,
    scenarios: Mapping[str, str | Path],
    cases: Sequence[StudyCase],
    settings: SweepSettings | None = None,
    directions: Sequence[str] = DIRECTIONS,
    workers: int | None = 2,
    log: Callable[[str], None] | None = None,
    command: str = "",
) -> dict[StudyCase, SweepResult]:
    """Sweep every configuration of ``scenarios`` at every case of ``cases`` (duplicates run once).

    All (case, configuration, direction) continuations share one process pool, so the workers stay
    busy to the end. Writes ``out_dir/<case.label>/gear_pair_sweep.{csv,json,png}`` per case (as
    :func:`run_study`; the JSON ``wall_time_s`` is the whole pool's). Returns case -> its result,
    whose runs carry the plain configuration keys (``nc``, ``ci``, ``co``).

    Raises:
        StudyError, ModelError: bad settings, scenarios or an existing output file.
    """
    settings = settings or SweepSettings()
    cases = tuple(dict.fromkeys(cases))
    out = Path(out_dir)
    for case in cases:
        check_outputs(out / case.label)
    say = log or (lambda _msg: None)
    keyed: dict[str, str | Path] = {}
    overrides: dict[str, dict[str, Any]] = {}
    for case in cases:
        for c, path in scenarios.items():
            keyed[f"{case.label}/{c}"] = path
            overrides[f"{case.label}/{c}"] = case_overrides(c, case.load_inertia_ratio, case.drive_torque_nm)
    t0 = time.monotonic()
    n_tasks = len(keyed) * len(directions)
    finished = []

    def progress(r: DirectionResult) -> None:
        finished.append(r)
        p = r.peak()
        say(f"{len(finished):3d}/{n_tasks} {r.config} {r.direction} done (t+{time.monotonic() - t0:5.1f} s): "
            f"peak {p.odte_rms_m * 1e6:.2f} um RMS at {p.frequency_hz:.0f} Hz")  # fmt: skip

    pooled = run_gear_pair_sweep(keyed, settings, directions, workers, overrides, progress)
    results: dict[StudyCase, SweepResult] = {}
    for case in cases:
        prefix = f"{case.label}/"
        runs = tuple(_relabel(r, r.config[len(prefix):]) for r in pooled.runs if r.config.startswith(prefix))
        ovr = {c: overrides[prefix + c] for c in scenarios}
        result = SweepResult(settings=settings, runs=runs, workers=pooled.workers, wall_time_s=pooled.wall_time_s,
                             overrides=ovr)  # fmt: skip
        extra: dict[str, Any] = {"load_inertia_ratio": case.load_inertia_ratio,
                                 "drive_torque_nm": case.drive_torque_nm, "command": command,
                                 "cases_in_pool": [k.label for k in cases]}  # fmt: skip
        if "nc" in scenarios:
            extra["linear_mesh_frequency_hz"] = linear_mesh_frequency_hz(scenarios["nc"], ovr["nc"])
        write_results(result, out / case.label, extra)
        results[case] = result
    say(f"{pooled.substeps:.3g} substeps in {pooled.wall_time_s:.1f} s on {pooled.workers} workers "
        f"(CPU {pooled.cpu_time_s:.1f} s)")  # fmt: skip
    return results


@dataclass(frozen=True)
class PrimaryResonance:
    """The primary resonance of one configuration read off its up and down continuation.

    Attributes:
        config: configuration key.
        jump_up_hz: first frequency of the up sweep on the upper branch (the up sweep's jump onto
            the resonance, the highest upward jump at or below ``1.2 f_n``); NaN if no jump.
        jump_down_hz: lowest frequency at which the down sweep is still on that branch (it jumps
            down below it); equals ``jump_up_hz`` when the sweeps do not differ below the jump.
        overlap_hz: ``jump_up_hz - jump_down_hz``, the band of two coexisting responses (003's
            "overlap frequency range"); 0 without hysteresis, NaN without a jump.
        peak_odte_rms_m, peak_frequency_hz: the largest ODTE RMS of either sweep and where.
    """

    config: str
    jump_up_hz: float
    jump_down_hz: float
    overlap_hz: float
    peak_odte_rms_m: float
    peak_frequency_hz: float


def primary_resonance(
    result: SweepResult, config: str, linear_frequency_hz: float, ratio: float = 1.5
) -> PrimaryResonance:
    """Jumps and overlap of the primary resonance of ``config`` (needs its up and down runs).

    A jump is a change of ODTE RMS by more than ``ratio`` between neighbouring frequencies; the two
    sweeps are on different branches where their ODTE differ by more than ``ratio``. The overlap
    is the contiguous band of such frequencies just below the up sweep's jump.
    """
    up = sorted(result.run(config, "up").points, key=lambda p: p.frequency_hz)
    down = {p.frequency_hz: p for p in result.run(config, "down").points}
    peak: SweepPoint = max((*up, *down.values()), key=lambda p: p.odte_rms_m)
    jumps = [b for a, b in zip(up, up[1:])
             if b.odte_rms_m > ratio * a.odte_rms_m and b.frequency_hz <= 1.2 * linear_frequency_hz]  # fmt: skip
    if not jumps:
        return PrimaryResonance(config, math.nan, math.nan, math.nan, peak.odte_rms_m, peak.frequency_hz)
    jump = jumps[-1]
    lowest = jump.frequency_hz
    for p in reversed(up[: up.index(jump)]):
        q = down.get(p.frequency_hz)
        if q is None or not q.odte_rms_m > ratio * p.odte_rms_m:
            break
        lowest = p.frequency_hz
    return PrimaryResonance(config, jump.frequency_hz, lowest, jump.frequency_hz - lowest, peak.odte_rms_m,
                            peak.frequency_hz)  # fmt: skip
