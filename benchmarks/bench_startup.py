"""Benchmark ``startup``: numba start-up, cold and warm.

Two subprocesses (``startup_child.py``: import transmission_sim.model, load the default
scenario, compile_model, Simulator, ``Simulator.warm_up()``) with ``NUMBA_CACHE_DIR`` set to a
fresh temporary directory: the first finds the cache empty and JIT-compiles every kernel (cold),
the second loads what the first wrote (warm). Time = from just before the process is spawned to
the line it prints after warm_up() returns (so it includes the interpreter start and imports);
the child's own split (imports / load+compile / warm_up) is in the JSON.

Each driveline compiles only the kernel it runs on (``kernel.integrator_for``), so the default
scenario (the fast right-hand side) and ``dct_upshift_1_to_4`` (the full one: friction rows, nl
elements) are measured each on its own fresh cache.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from common import DEFAULT_SCENARIO, ROOT, BenchResult, Row

CHILD = Path(__file__).resolve().parent / "startup_child.py"


DCT_SCENARIO = ROOT / "config" / "scenarios" / "dct_upshift_1_to_4.yaml"


def _one(cache_dir: str, scenario: Path = DEFAULT_SCENARIO) -> dict:
    env = dict(os.environ, NUMBA_CACHE_DIR=cache_dir)
    t0 = time.perf_counter()
    p = subprocess.Popen([sys.executable, str(CHILD), str(scenario)], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True, env=env, cwd=str(ROOT))
    line = p.stdout.readline()
    t_ready = time.perf_counter() - t0
    _, err = p.communicate(timeout=300)
    if p.returncode != 0 or not line.strip():
        raise RuntimeError(f"startup child failed (code {p.returncode}):\n{err[-2000:]}")
    return {"process_to_warm_s": t_ready, **json.loads(line)}


def run(quick: bool) -> BenchResult:  # noqa: ARG001 - nothing to shorten
    with tempfile.TemporaryDirectory(prefix="tsim_bench_numba_") as cache:
        cold = _one(cache)
        n_files = sum(len(files) for _, _, files in os.walk(cache))
        warm = _one(cache)
    with tempfile.TemporaryDirectory(prefix="tsim_bench_numba_") as cache:
        cold_dct = _one(cache, DCT_SCENARIO)
        warm_dct = _one(cache, DCT_SCENARIO)
    res = BenchResult(data={"cold": cold, "warm": warm, "cache_files_written": n_files,
                            "cold_dct_upshift_1_to_4": cold_dct, "warm_dct_upshift_1_to_4": warm_dct})
    res.rows.append(Row("startup cold (empty numba cache)", cold["process_to_warm_s"], "s"))
    res.rows.append(Row("startup cold: warm_up() alone", cold["warm_up_s"], "s"))
    res.rows.append(Row("startup warm (filled numba cache)", warm["process_to_warm_s"], "s"))
    res.rows.append(Row("startup warm: warm_up() alone", warm["warm_up_s"], "s"))
    res.rows.append(Row("startup cold, dct_upshift_1_to_4", cold_dct["process_to_warm_s"], "s"))
    res.rows.append(Row("startup warm, dct_upshift_1_to_4", warm_dct["process_to_warm_s"], "s"))
    return res
