"""The ``report`` command: writes the report, refuses an existing --out with exit 2."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SCENARIO = ROOT / "config" / "scenarios" / "mt_rattle_3rd_overdrive.yaml"


def _cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "transmission_sim.cli", *args], cwd=ROOT,
                          capture_output=True, text=True, timeout=300)


def test_report_command(tmp_path):
    bag = tmp_path / "bag"
    sim = _cli("simulate", str(SCENARIO), "--out", str(bag), "--duration", "0.1", "--set", "indices.skip_s=0.05")
    assert sim.returncode == 0, sim.stderr
    out = tmp_path / "report"
    first = _cli("report", str(bag), "--out", str(out))
    assert first.returncode == 0, first.stderr
    assert (out / "summary.html").is_file() and (out / "summary.md").is_file()
    before = sorted(p.name for p in out.iterdir())
    again = _cli("report", str(bag), "--out", str(out))
    assert again.returncode == 2
    assert "already exists" in again.stderr and len(again.stderr.strip().splitlines()) == 1
    assert sorted(p.name for p in out.iterdir()) == before
    missing = _cli("report", str(tmp_path / "no_bag"), "--out", str(tmp_path / "r2"))
    assert missing.returncode == 2 and "no_bag" in missing.stderr
    assert not (tmp_path / "r2").exists()
