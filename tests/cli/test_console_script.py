"""The installed ``transmission-sim`` executable (written by CMakeLists.txt) runs the commands that
start worker processes: the sweep pool uses the spawn start method, whose children import the
executable as ``__mp_main__``; without a ``__name__`` guard each child ran the whole command again
and the pool died before the first point."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "install" / "transmission_sim" / "lib" / "transmission_sim" / "transmission-sim"


@pytest.mark.skipif(not SCRIPT.exists(), reason="needs the colcon install of `make setup`")
def test_installed_executable_runs_an_ensemble_on_two_workers(tmp_path):
    out = tmp_path / "ens"
    proc = subprocess.run([sys.executable, str(SCRIPT), "ensemble", str(ROOT / "config" / "scenarios" / "gear_pair_nc.yaml"),
                           "--runs", "2", "--jobs", "2", "--duration", "0.06", "--out", str(out)],
                          capture_output=True, text=True, cwd=ROOT, timeout=300)
    assert proc.returncode == 0, proc.stderr[-2000:]
    doc = json.loads((out / "ensemble.json").read_text())
    assert len(doc["members"]) == 2
