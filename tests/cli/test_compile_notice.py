"""On a cold numba cache ``simulate`` says on stderr that it is compiling, once: the second run on
the same cache loads the kernels (no notice, and it is far faster than the first). Each driveline
compiles only the kernel it runs on (``kernel.integrator_for``), so a scenario of another element
set on that cache gets the notice again."""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

pytestmark = [pytest.mark.ros, pytest.mark.slow]  # the bag writer needs the built msg_defs

ROOT = Path(__file__).resolve().parents[2]
SCENARIO = ROOT / "config" / "scenarios" / "mt_rattle_3rd_overdrive.yaml"


DCT = ROOT / "config" / "scenarios" / "dct_rattle_1st.yaml"


def _simulate(out: Path, cache: Path, scenario: Path = SCENARIO) -> tuple[subprocess.CompletedProcess, float]:
    env = dict(os.environ, NUMBA_CACHE_DIR=str(cache))
    t0 = time.monotonic()
    res = subprocess.run([sys.executable, "-m", "transmission_sim.cli", "simulate", str(scenario), "--out", str(out),
                          "--duration", "0.002"], capture_output=True, text=True, env=env, timeout=900, cwd=ROOT)
    return res, time.monotonic() - t0


def test_cold_cache_notice_once(tmp_path):
    cold, t_cold = _simulate(tmp_path / "a", tmp_path / "cache")
    assert cold.returncode == 0, cold.stderr
    assert "compiling the numba kernels" in cold.stderr
    warm, t_warm = _simulate(tmp_path / "b", tmp_path / "cache")
    assert warm.returncode == 0, warm.stderr
    assert "compiling" not in warm.stderr
    assert t_warm < 0.5 * t_cold
    other, _ = _simulate(tmp_path / "c", tmp_path / "cache", DCT)  # friction rows and nl elements: the full kernel
    assert other.returncode == 0, other.stderr
    assert "compiling the numba kernels" in other.stderr
