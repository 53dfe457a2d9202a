"""Benchmark ``housing``: housing-estimator cost per 1 ms exchange step (issue 4).

Case (issue 4): 16 bearings x 3 directions = 48 force inputs into 3 acceleration outputs, impulse
responses of 8,192 taps, 20 kHz (20 samples per exchange step). The FRF set is synthetic and
modal (two random modes per path, 400-4000 Hz, 1-5 % damping, decayed within 8,192 taps);
``HousingEstimator`` gets input names equal to the set's inputs (``brg00_x`` ... ``brg15_z``).

Measured: ``HousingEstimator.process`` (its core is the non-uniformly partitioned overlap-save
convolution of ``transmission_sim/model/convolution.py``: head 19 taps direct, stages of 20 x 3,
80 x 3, 320 x 3, 1280 x 6 partitions). Checked against the offline FFT convolution
(``housing_acceleration``) on a 1 s record fed in uneven batches (max relative error, target 1e-9).

Timing: warm-up (numba cache load, one full partition cycle), then ``repeats`` runs of ``steps``
exchange steps; the best run's mean wall time per step is reported (CPU time and the worst single
step of that run are in the table too, the median run in the JSON).

Floor: 0.2 ms per 1 ms step (keeps up with real time on one core). ``common.Row`` floors are
lower bounds, so the row reports ``value = 0.2 ms / measured ms per step`` with floor 1.0
(>= 1 passes). The direct time-domain sum the estimator used before (20 x 8192 x 48 x 3 = 23.6 M
multiply-adds per step) measured 43 ms per step on this case.

Run alone: ``tools/ros_env.sh python benchmarks/bench_housing.py [--quick]``.
"""

from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from common import BenchResult, Row  # noqa: E402

from transmission_sim.model.housing import (  # noqa: E402
    FrfSet,
    HousingEstimator,
    frf_set_from_mapping,
    housing_acceleration,
)

SAMPLE_PERIOD_S = 5.0e-5  # 20 kHz
STEP_SAMPLES = 20  # 1 ms exchange step
TAPS = 8192
N_BEARINGS = 16
OUTPUTS = ("p1_x", "p1_y", "p1_z")
BUDGET_MS = 0.2


def bench_frf_set(seed: int = 0) -> FrfSet:
    """SYNTHETIC 48-input x 3-output modal FRF set (2 modes per path), decayed within 8192 taps."""
    rng = np.random.default_rng(seed)
    inputs = [f"brg{b:02d}_{d}" for b in range(N_BEARINGS) for d in "xyz"]
    paths = []
    for o in OUTPUTS:
        for i in inputs:
            modes = [
                {
                    "natural_frequency_hz": float(rng.uniform(400.0, 4000.0)),
                    "damping_ratio": float(rng.uniform(0.01, 0.05)),
                    "modal_constant_m_s2_n": float(rng.uniform(-0.05, 0.05)),
                }
                for _ in range(2)
            ]
            paths.append({"input": i, "output": o, "modes": modes})
    return frf_set_from_mapping({
        "name": "synthetic_bench_48x3",
        "description": "SYNTHETIC, NOT MEASURED: benchmark set, 16 bearings x 3 directions",
        "inputs": inputs, "outputs": list(OUTPUTS), "paths": paths,
    }, file="<bench_housing>")


# ----------------------------------------------------------------------------------------------
# Measurement
# ----------------------------------------------------------------------------------------------


def _forces(rng: np.random.Generator, n: int, n_in: int) -> np.ndarray:
    """Bearing forces: large means, a mesh-order tone, broadband noise (N)."""
    t = np.arange(n) * SAMPLE_PERIOD_S
    mean = rng.uniform(-3000.0, 3000.0, n_in)
    tone = 150.0 * np.sin(2 * np.pi * 640.0 * t)[:, None]
    return mean + tone + 100.0 * rng.standard_normal((n, n_in))


def _time_steps(process, forces: np.ndarray, steps: int, repeats: int) -> dict:
    out = np.empty((STEP_SAMPLES, 3))
    runs = []
    k = 0
    n_rows = forces.shape[0] - STEP_SAMPLES
    for _ in range(repeats):
        per_step = np.empty(steps)
        c0 = time.process_time()
        w0 = time.perf_counter()
        for q in range(steps):
            t0 = time.perf_counter()
            process(forces[k : k + STEP_SAMPLES], out)
            per_step[q] = time.perf_counter() - t0
            k = (k + STEP_SAMPLES) % n_rows
        wall = time.perf_counter() - w0
        cpu = time.process_time() - c0
        runs.append({"steps": steps, "wall_ms_per_step": wall / steps * 1e3, "cpu_ms_per_step": cpu / steps * 1e3,
                     "worst_step_ms": float(per_step.max() * 1e3),
                     "p99_step_ms": float(np.percentile(per_step, 99) * 1e3)})
    best = min(runs, key=lambda r: r["wall_ms_per_step"])
    return {"best": best, "median_wall_ms_per_step": statistics.median(r["wall_ms_per_step"] for r in runs),
            "runs": runs}


def run(quick: bool) -> BenchResult:
    rng = np.random.default_rng(1)
    frf = bench_frf_set()
    t0 = time.perf_counter()
    est = HousingEstimator(frf, frf.inputs, SAMPLE_PERIOD_S, taps=TAPS, block_samples=STEP_SAMPLES)
    construct_s = time.perf_counter() - t0
    h = est.impulse_response
    n_in = len(frf.inputs)
    forces = _forces(rng, 20_000, n_in)  # 1 s

    # correctness: streaming in uneven batches vs the offline FFT convolution
    sizes = [20, 1, 0, 57, 300, 3, 2500, 20, 19, 21] + [20] * 2000
    parts, k = [], 0
    for b in sizes:
        if k >= forces.shape[0]:
            break
        parts.append(est.process(forces[k : k + b]))
        k += b
    streamed = np.concatenate(parts)
    offline = housing_acceleration(forces[:k], frf, frf.inputs, SAMPLE_PERIOD_S, taps=TAPS)
    err_offline = float(np.max(np.abs(streamed - offline)) / np.max(np.abs(offline)))

    # timing
    est.reset()
    plan = est._conv.plan
    cycle = max(block for block, _ in plan) // STEP_SAMPLES + 1
    _time_steps(est.process, forces, 2 * cycle, 1)  # warm-up: numba cache, every stage fired
    steps = 4 * cycle if quick else 16 * cycle
    repeats = 3 if quick else 7
    t_est = _time_steps(est.process, forces, steps, repeats)

    best = t_est["best"]
    res = BenchResult(data={
        "case": {"inputs": n_in, "outputs": len(frf.outputs), "taps": TAPS, "sample_period_s": SAMPLE_PERIOD_S,
                 "samples_per_step": STEP_SAMPLES},
        "plan": [{"block": b, "partitions": p} for b, p in plan], "head_taps": est._conv.head.shape[2],
        "estimator_construct_s": construct_s, "estimator": t_est,
        "estimator_vs_offline_max_rel_error": err_offline,
    })
    res.rows += [
        Row("housing 48x3 8192 taps 20 kHz: 0.2 ms / cost per step", BUDGET_MS / best["wall_ms_per_step"], "-", 1.0),
        Row("housing estimator: wall per 1 ms step (best run)", best["wall_ms_per_step"], "ms"),
        Row("housing estimator: CPU per step", best["cpu_ms_per_step"], "ms"),
        Row("housing estimator: worst single step", best["worst_step_ms"], "ms"),
        Row("housing estimator vs offline: max rel error", err_offline, "-"),
    ]
    return res


def main() -> None:
    from run import table

    res = run("--quick" in sys.argv[1:])
    print(table(res.rows))
    print("plan:", res.data["plan"], "head taps:", res.data["head_taps"])


if __name__ == "__main__":
    main()
