"""`transmission-sim indices BAG --json | head`: a reader that closes the pipe ends the command
quietly with the SIGPIPE exit status 141, no traceback (issue 12)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

from transmission_sim.cli import EXIT_BROKEN_PIPE
from transmission_sim.model import load_scenario
from transmission_sim.simulate import simulate

ROOT = Path(__file__).resolve().parents[2]


def test_a_closed_stdout_ends_quietly_with_141(tmp_path):
    overrides = {"run.duration_s": 0.05, "indices.skip_s": 0.0}
    path = ROOT / "config" / "scenarios" / "mt_rattle_3rd_overdrive.yaml"
    simulate(load_scenario(path, overrides=overrides), tmp_path / "bag", overrides=overrides)
    proc = subprocess.Popen([sys.executable, "-m", "transmission_sim.cli", "indices", str(tmp_path / "bag"), "--json"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, cwd=ROOT)
    proc.stdout.close()  # as `head` does once it has its lines; the command writes after importing
    err = proc.stderr.read().decode()
    assert proc.wait(timeout=120) == EXIT_BROKEN_PIPE == 141
    assert "Traceback" not in err and "BrokenPipeError" not in err, err
