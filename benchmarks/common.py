"""Shared pieces of the benchmarks: result rows, machine information, model set-up helpers."""

from __future__ import annotations

import datetime as _dt
import os
import platform
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
DEFAULT_SCENARIO = ROOT / "config" / "scenarios" / "mt_rattle_3rd_overdrive.yaml"
RATTLE_SCENARIO = ROOT / "config" / "scenarios" / "mt_rattle_td4_200.yaml"


@dataclass
class Row:
    """One line of the summary table. ``floor`` is a lower bound (value >= floor passes)."""

    name: str
    value: float
    unit: str
    floor: float | None = None

    @property
    def passed(self) -> bool | None:
        if self.floor is None:
            return None
        return bool(self.value >= self.floor)

    def to_dict(self) -> dict[str, Any]:
        return {"name": self.name, "value": _finite(self.value), "unit": self.unit,
                "floor": self.floor, "pass": self.passed}


@dataclass
class BenchResult:
    rows: list[Row] = field(default_factory=list)
    data: dict[str, Any] = field(default_factory=dict)
    text: str = ""  # an extra table printed after the summary (e.g. the contact table)


def _finite(x: Any) -> Any:
    if isinstance(x, float) and not np.isfinite(x):
        return None
    return x


def jsonable(x: Any) -> Any:
    """Plain JSON types (numpy scalars/arrays converted, NaN/inf -> None, Paths -> str)."""
    if isinstance(x, dict):
        return {str(k): jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [jsonable(v) for v in x]
    if isinstance(x, np.ndarray):
        return jsonable(x.tolist())
    if isinstance(x, (np.floating, float)):
        return _finite(float(x))
    if isinstance(x, (np.integer,)):
        return int(x)
    if isinstance(x, Path):
        return str(x)
    return x


def machine_info() -> dict[str, Any]:
    import numba
    import scipy

    cpu = ""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    try:
        commit = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "HEAD"], capture_output=True,
                                text=True, timeout=10).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        commit = ""
    return {
        "nproc": os.cpu_count(),
        "nproc_affinity": len(os.sched_getaffinity(0)),
        "cpu_model": cpu,
        "platform": platform.platform(),
        "python": sys.version.split()[0],
        "numba": numba.__version__,
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "git_commit": commit,
        "numba_cache_dir": os.environ.get("NUMBA_CACHE_DIR", ""),
        "ros_domain_id": os.environ.get("ROS_DOMAIN_ID", ""),
    }


def loadavg() -> list[float]:
    return [round(x, 2) for x in os.getloadavg()]


def utc_now() -> str:
    return _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")


def setup(scenario_path: Path, contact: str | None = None, sigma_1_m: float | None = None,
          substep_s: float | None = None, overrides: dict[str, Any] | None = None):
    """(scenario, compiled model, warmed-up Simulator reset to the initial state, EngineInput, TcuInput)."""
    from transmission_sim.model import Simulator, compile_model, load_scenario

    scn = load_scenario(scenario_path, overrides=overrides)
    run = scn.run
    cm = compile_model(scn.model, contact=contact or run.contact,
                       sigma_1_m=sigma_1_m if sigma_1_m is not None else run.sigma_1_m)
    sim = Simulator(cm, exchange_step_s=run.exchange_step_s, substep_s=substep_s or run.substep_s,
                    output_rate_hz=run.output_rate_hz, engine_body=scn.engine.body)
    sim.warm_up()  # JIT compile / cache load outside every timed section
    sim.reset(scn.initial_state(cm))
    return scn, cm, sim, scn.engine_input(0, 0.0), scn.tcu_input(0, 0.0)


def run_steps(sim, ex, cmd, n_steps: int) -> tuple[list, float]:
    """Step ``n_steps`` exchange steps (constant inputs); (outputs, wall s)."""
    t0 = time.perf_counter()
    outs = [sim.step(ex, cmd) for _ in range(n_steps)]
    return outs, time.perf_counter() - t0


def mesh_samples(outs: list) -> dict[str, np.ndarray]:
    """Concatenated high-rate mesh samples of a list of StepOutputs, each (n_samples, n_meshes)."""
    return {
        "displacement_m": np.concatenate([o.mesh_displacement_m for o in outs]),
        "velocity_m_s": np.concatenate([o.mesh_velocity_m_s for o in outs]),
        "acceleration_m_s2": np.concatenate([o.mesh_acceleration_m_s2 for o in outs]),
        "force_n": np.concatenate([o.mesh_force_n for o in outs]),
    }


def ptp(x: np.ndarray) -> float:
    return float(np.max(x) - np.min(x))


def rel_err(x: float, ref: float) -> float:
    return abs(x - ref) / abs(ref) if ref != 0 else (0.0 if x == 0 else float("inf"))
