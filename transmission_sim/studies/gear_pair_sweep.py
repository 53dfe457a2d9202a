"""Seed 003 mesh-frequency sweep with continuation (Liu et al. 2018, Figure 4; Figures 5-13).

For one clearance configuration (a scenario: ``config/scenarios/gear_pair_{nc,ci,co}.yaml``)
and one direction, the mesh frequency steps through ``start_hz, start_hz + step_hz, ...``
(``count`` values, reversed for ``down``). At every frequency f::

    1. speed      every body gets the rigid speed increment that brings the momentum-weighted
                  mean speed of the mesh driver to w = 2 pi f / teeth_a (mesh phase teeth_a*theta_a,
                  003 eq. 4):  w_i += ratio_i * (w - sum_j I_j ratio_j w_j / sum_j I_j ratio_j^2);
                  angles, deflections, relative velocities and contact states are kept
                  (continuation: the vibration state of the previous frequency is the start)
    2. integrate  steps_per_frequency RK4 substeps of the scenario's substep_s (003: 1e5 of 1e-6 s),
                  drive torque T_D on the driver, load torque T_L = T_D r_2/r_1 on the output
    3. acquire    the DTE (mesh displacement, 003 eq. 7) of every substep after skip_steps
                  (003: 5e4); ODTE RMS and peak-to-peak (003 eq. 8, analysis.odte)

The first frequency starts from the scenario's initial state at its speed (static equilibrium
for the shipped scenarios). ``start = "rest"`` instead starts *every* frequency from the
undeformed state (every angle 0: mesh and engaging clearance in the middle of their gaps, all
bodies at the rigid speed): one independent run per frequency, whose attractor depends on the
start-up transient, not on the neighbouring frequency. Because T_L balances T_D,
the rigid-mode momentum is conserved exactly (``r_2 T_D - r_1 T_L = 0``), so no speed controller
is needed and none damps the vibration; step 1 is the only speed change.

:func:`run_gear_pair_sweep` runs every (configuration, direction) pair as one task in a process
pool (each direction is one continuation, so the up and down sweeps of a configuration run in
parallel too): 3 configurations x 2 directions on 2 workers is three tasks per worker.
"""

from __future__ import annotations

import math
import multiprocessing
import os
import sys
import time
from collections.abc import Callable, Mapping, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import numpy as np

from transmission_sim.analysis.odte import odte_peak_to_peak, odte_rms
from transmission_sim.model import build_simulator, compile_scenario, load_scenario
from transmission_sim.model.codes import EVENT_BACKLASH_CONTACT
from transmission_sim.model.elements import GearMesh
from transmission_sim.model.initial import initial_state
from transmission_sim.model.signals import InitialState
from transmission_sim.studies.errors import StudyError
from transmission_sim.studies.gear_pair_table import TABLE_1, engaging_clearance_damping_nms_rad

__all__ = [
    "CONFIGS",
    "DIRECTIONS",
    "DirectionResult",
    "SweepPoint",
    "SweepResult",
    "SweepSettings",
    "drive_torque_overrides",
    "load_inertia_overrides",
    "run_gear_pair_sweep",
    "sweep_direction",
]

CONFIGS: tuple[str, ...] = ("nc", "ci", "co")
"""Clearance configurations of 003: none, at the input shaft, at the output shaft."""

DIRECTIONS: tuple[str, ...] = ("up", "down")

Direction = Literal["up", "down"]


@dataclass(frozen=True)
class SweepSettings:
    """Frequency grid and integration per frequency (defaults: the numbers of 003).

    Attributes:
        start_hz: lowest mesh frequency (Hz).
        step_hz: spacing (Hz), 003: 25 Hz.
        count: number of frequencies; 237 from 100 Hz reaches 6000 Hz.
        steps_per_frequency: RK4 substeps per frequency, 003: 1e5.
        skip_steps: substeps before the DTE is acquired, 003: 5e4.
        sample_every: DTE sampled every this many substeps (1: every step, as 003 eq. 8).
        chunk_steps: substeps per Simulator exchange step (bookkeeping only; must divide
            steps_per_frequency and skip_steps, adjusted down to their common divisor).
    """

    start_hz: float = 100.0
    step_hz: float = 25.0
    count: int = 237
    steps_per_frequency: int = 100_000
    skip_steps: int = 50_000
    sample_every: int = 1
    chunk_steps: int = 10_000
    start: Literal["continue", "rest"] = "continue"

    def __post_init__(self) -> None:
        if not (self.start_hz > 0 and self.step_hz > 0 and self.count >= 1):
            raise StudyError(f"sweep: need start_hz > 0, step_hz > 0, count >= 1, got {self}")
        if not 0 <= self.skip_steps < self.steps_per_frequency:
            raise StudyError(
                f"sweep: need 0 <= skip_steps ({self.skip_steps}) < steps_per_frequency ({self.steps_per_frequency})"
            )
        if self.start not in ("continue", "rest"):
            raise StudyError(f"sweep: start must be 'continue' or 'rest', got {self.start!r}")
        if self.sample_every < 1 or self.chunk_steps < 1:
            raise StudyError("sweep: sample_every and chunk_steps must be >= 1")

    @property
    def chunk(self) -> int:
        """Substeps per exchange step actually used: divides both step counts and sample_every."""
        g = math.gcd(math.gcd(self.steps_per_frequency, self.skip_steps or self.steps_per_frequency), self.chunk_steps)
        if g % self.sample_every:
            raise StudyError(
                f"sweep: sample_every ({self.sample_every}) must divide the exchange chunk ({g} substeps)"
            )
        return g

    def frequencies_hz(self, direction: str) -> np.ndarray:
        """The mesh frequencies in sweep order (Hz)."""
        f = self.start_hz + self.step_hz * np.arange(self.count)
        if direction == "up":
            return f
        if direction == "down":
            return f[::-1].copy()
        raise StudyError(f"sweep: unknown direction {direction!r} (choices: {', '.join(DIRECTIONS)})")


@dataclass(frozen=True)
class SweepPoint:
    """Response at one mesh frequency (one row of the results table).

    Attributes:
        config, direction: configuration key and sweep direction.
        index: position in the sweep order (0 = first frequency run).
        frequency_hz: commanded mesh frequency (Hz).
        measured_frequency_hz: mean mesh frequency over the acquisition, teeth_a * mean driver
            speed / 2 pi (Hz); equals frequency_hz while the speed holds.
        driver_speed_rpm: commanded speed of the mesh driver (rpm).
        odte_rms_m: ODTE, RMS of the DTE about its mean (m), 003 eq. 8.
        odte_peak_to_peak_m: max - min of the DTE (m).
        dte_mean_m: mean DTE (m), includes the half backlash.
        gap_fraction: share of samples with |DTE| <= b (teeth apart: contact loss).
        coast_fraction: share of samples with DTE < -b (back-side contact: double-sided impacts).
        events: contact switches located by the kernel at this frequency (all exact elements).
        clearance_events: of these, the switches of torsional backlash elements (the engaging
            clearance of CI / CO opening or closing); 0 while it stays closed, always 0 for NC.
    """

    config: str
    direction: str
    index: int
    frequency_hz: float
    measured_frequency_hz: float
    driver_speed_rpm: float
    odte_rms_m: float
    odte_peak_to_peak_m: float
    dte_mean_m: float
    gap_fraction: float
    coast_fraction: float
    events: int
    clearance_events: int = 0


@dataclass(frozen=True)
class DirectionResult:
    """One continuation: a configuration swept in one direction."""

    config: str
    direction: str
    scenario_path: str
    points: tuple[SweepPoint, ...]
    substeps: int
    wall_time_s: float
    cpu_time_s: float

    def peak(self) -> SweepPoint:
        """The point of largest ODTE RMS."""
        return max(self.points, key=lambda p: p.odte_rms_m)


@dataclass(frozen=True)
class SweepResult:
    """All continuations of one sweep run."""

    settings: SweepSettings
    runs: tuple[DirectionResult, ...]
    workers: int
    wall_time_s: float
    overrides: Mapping[str, Mapping[str, Any]] = field(default_factory=dict)

    @property
    def points(self) -> tuple[SweepPoint, ...]:
        return tuple(p for r in self.runs for p in r.points)

    @property
    def substeps(self) -> int:
        return sum(r.substeps for r in self.runs)

    @property
    def cpu_time_s(self) -> float:
        """CPU time of all continuations (s): the wall time on ``workers`` free cores is about
        ``cpu_time_s / workers`` when the tasks balance."""
        return sum(r.cpu_time_s for r in self.runs)

    def run(self, config: str, direction: str) -> DirectionResult:
        for r in self.runs:
            if r.config == config and r.direction == direction:
                return r
        raise KeyError((config, direction))


def load_inertia_overrides(config: str, ratio: float) -> dict[str, float]:
    """Scenario overrides for load inertia ratio ``i_L = I_L / I_D`` (003 Figures 9-13).

    NC and CI: the output body is gear 2 + load, ``I_2 + i_L I_D``. CO: the load body is
    ``i_L I_D`` and the engaging clearance's eq. 5 damping is recomputed with it.
    """
    if not ratio > 0:
        raise StudyError(f"load inertia ratio must be > 0, got {ratio!r}")
    i_gear = TABLE_1.gear_inertia_kg_m2  # I_1 = I_2 = I_D
    if config in ("nc", "ci"):
        return {"model.bodies.output.inertia_kg_m2": i_gear * (1.0 + ratio)}
    if config == "co":
        i_load = ratio * i_gear
        c2 = engaging_clearance_damping_nms_rad(
            TABLE_1.clearance_stiffness_n_m, TABLE_1.base_radius_m, i_gear, i_load, TABLE_1.damping_ratio
        )
        return {"model.bodies.load.inertia_kg_m2": i_load, "model.couplings.clearance.damping_nms_rad": c2}
    raise StudyError(f"unknown configuration {config!r} (choices: {', '.join(CONFIGS)})")


def drive_torque_overrides(torque_nm: float) -> dict[str, float]:
    """Scenario overrides for drive torque T_D (003 Figures 14-16: 100, 200, 300 N m) with the
    load torque that balances it, T_L = T_D * r_2 / r_1 = T_D (equal gears, every configuration)."""
    ratio = 1.0  # r_2 / r_1 of Table 1 (50/50 teeth)
    return {"engine.mean_torque_nm": torque_nm, "model.couplings.load_torque.torque_nm": torque_nm * ratio}


def _sim_for(scenario_path: Path, settings: SweepSettings, overrides: Mapping[str, Any]):
    """(scenario, compiled model, simulator) with the sweep's exchange chunk and sample rate."""
    first = load_scenario(scenario_path, overrides)
    h = first.run.substep_s
    run_ovr = {
        "run.exchange_step_s": settings.chunk * h,
        "run.output_rate_hz": 1.0 / (settings.sample_every * h),
    }
    scn = load_scenario(scenario_path, {**overrides, **run_ovr})
    cm = compile_scenario(scn)
    if cm.n_meshes != 1:
        raise StudyError(f"{scenario_path}: the gear-pair sweep needs exactly one gear mesh, found {cm.n_meshes}")
    return scn, cm, build_simulator(scn, cm)


def sweep_direction(
    scenario_path: str | Path,
    config: str,
    direction: str,
    settings: SweepSettings,
    overrides: Mapping[str, Any] | None = None,
) -> DirectionResult:
    """One continuation sweep of one scenario (module docstring, steps 1-3).

    Raises:
        StudyError: more than one mesh, bodies not all tied to the mesh, or drive and load
            torques that do not balance (the mean speed would drift).
    """
    t0 = time.perf_counter()
    c0 = time.process_time()
    path = Path(scenario_path)
    scn, cm, sim = _sim_for(path, settings, dict(overrides or {}))
    mesh_name = cm.mesh_names[0]
    mesh = scn.model.coupling(mesh_name)
    assert isinstance(mesh, GearMesh)
    if not mesh.teeth_a:
        raise StudyError(f"{path}: mesh {mesh_name!r} needs teeth_a (the mesh frequency is teeth_a * speed)")
    n = cm.n_bodies
    ia = cm.body_index(mesh.body_a)
    if np.any(cm.rigid_group != cm.rigid_group[ia]):
        raise StudyError(f"{path}: every body must be tied to the mesh for the rigid speed (groups {cm.rigid_group})")
    ratio = cm.rigid_ratio / cm.rigid_ratio[ia]  # body speed per unit driver speed
    inertia = cm.inertia_kg_m2
    e = cm.body_index(scn.engine.body)
    xb = float(cm.mesh_half_backlash_m[0])

    freqs = settings.frequencies_hz(direction)
    chunk = settings.chunk
    n_chunks = settings.steps_per_frequency // chunk
    n_skip = settings.skip_steps // chunk
    ex = scn.engine_input(step=0, time_s=0.0)
    cmd = scn.tcu_input(step=0, time_s=0.0)
    points = []
    for idx, f in enumerate(freqs):
        w = 2.0 * math.pi * float(f) / mesh.teeth_a  # driver speed for mesh frequency f (003 eq. 4)
        if idx == 0:
            init = initial_state(cm, scn.engine.body, w * ratio[e], scn.engine.mean_torque_nm,
                                 scn.initial.static_equilibrium)  # fmt: skip
            scale = abs(scn.engine.mean_torque_nm) + 1.0
            if abs(init.rigid_acceleration_rad_s2) * float(inertia @ (ratio / ratio[e]) ** 2) > 1e-9 * scale:
                raise StudyError(
                    f"{path}: drive and load torques do not balance (rigid acceleration "
                    f"{init.rigid_acceleration_rad_s2:.6g} rad/s^2): the mean speed would drift; set the "
                    f"load torque to T_D * r_2 / r_1"
                )
        if settings.start == "rest":  # every frequency from the undeformed state at the rigid speed
            sim.reset(InitialState(np.zeros(n), w * ratio), step=sim.step_index)
        elif idx == 0:
            sim.reset(init, step=sim.step_index)
        else:
            y = sim.state
            speed = y[n:]
            w_mean = float(inertia @ (ratio * speed) / (inertia @ ratio**2))  # momentum-weighted driver speed
            sim.reset(InitialState(y[:n], speed + ratio * (w - w_mean)), step=sim.step_index)
        disp = []
        events = 0
        clearance0 = int(sim.event_counts[EVENT_BACKLASH_CONTACT])
        theta0 = math.nan
        for k in range(n_chunks):
            if k == n_skip:
                theta0 = float(sim.state[ia])
            out = sim.step(ex, cmd)
            events += out.n_events
            if k >= n_skip:
                disp.append(out.mesh_displacement_m[:, 0])
        theta1 = float(out.angle_rad[ia])
        d = np.concatenate(disp)
        t_acq = (n_chunks - n_skip) * chunk * sim.substep_s
        absd = np.abs(d)
        points.append(
            SweepPoint(
                config=config,
                direction=direction,
                index=idx,
                frequency_hz=float(f),
                measured_frequency_hz=mesh.teeth_a * (theta1 - theta0) / t_acq / (2.0 * math.pi),
                driver_speed_rpm=w * 30.0 / math.pi,
                odte_rms_m=odte_rms(d),
                odte_peak_to_peak_m=odte_peak_to_peak(d),
                dte_mean_m=float(d.mean()),
                gap_fraction=float(np.count_nonzero(absd <= xb)) / d.size,
                coast_fraction=float(np.count_nonzero(d < -xb)) / d.size,
                events=int(events),
                clearance_events=int(sim.event_counts[EVENT_BACKLASH_CONTACT]) - clearance0,
            )
        )
    return DirectionResult(
        config=config,
        direction=direction,
        scenario_path=str(path),
        points=tuple(points),
        substeps=len(freqs) * n_chunks * chunk,
        wall_time_s=time.perf_counter() - t0,
        cpu_time_s=time.process_time() - c0,
    )


def _task(args: tuple[str, str, str, SweepSettings, dict[str, Any]]) -> DirectionResult:
    path, config, direction, settings, overrides = args
    return sweep_direction(path, config, direction, settings, overrides)


def _context() -> multiprocessing.context.BaseContext:
    # fork: the workers inherit the loaded numba kernels; spawn elsewhere (macOS, Windows)
    if sys.platform.startswith("linux"):
        return multiprocessing.get_context("fork")
    return multiprocessing.get_context("spawn")  # pragma: no cover


def run_gear_pair_sweep(
    scenarios: Mapping[str, str | Path],
    settings: SweepSettings | None = None,
    directions: Sequence[str] = DIRECTIONS,
    workers: int | None = 2,
    overrides: Mapping[str, Mapping[str, Any]] | None = None,
    progress: Callable[[DirectionResult], None] | None = None,
) -> SweepResult:
    """Sweep every configuration of ``scenarios`` (key -> scenario file) in every direction.

    Args:
        scenarios: configuration key (e.g. ``"nc"``) -> scenario path.
        settings: frequency grid and steps (default: 003's).
        directions: any of ``"up"``, ``"down"``.
        workers: processes (``None``: all cores); 1 runs in this process.
        overrides: per configuration key, scenario overrides (e.g. :func:`load_inertia_overrides`).
        progress: called with each finished continuation (in completion order).

    Returns:
        The results in the order configuration x direction of the arguments.
    """
    settings = settings or SweepSettings()
    for d in directions:
        settings.frequencies_hz(d)  # validates the name
    overrides = {k: dict(v) for k, v in (overrides or {}).items()}
    tasks = [
        (str(Path(p)), c, d, settings, overrides.get(c, {})) for c, p in scenarios.items() for d in directions
    ]
    n_workers = max(1, min(workers or os.cpu_count() or 1, len(tasks)))
    t0 = time.perf_counter()
    done: dict[tuple[str, str], DirectionResult] = {}
    if n_workers == 1:
        for t in tasks:
            r = _task(t)
            done[(r.config, r.direction)] = r
            if progress is not None:
                progress(r)
    else:
        with ProcessPoolExecutor(max_workers=n_workers, mp_context=_context()) as pool:
            futures = [pool.submit(_task, t) for t in tasks]
            for fut in as_completed(futures):
                r = fut.result()
                done[(r.config, r.direction)] = r
                if progress is not None:
                    progress(r)
    runs = tuple(done[(t[1], t[2])] for t in tasks)
    return SweepResult(settings=settings, runs=runs, workers=n_workers, wall_time_s=time.perf_counter() - t0,
                       overrides=overrides)  # fmt: skip
